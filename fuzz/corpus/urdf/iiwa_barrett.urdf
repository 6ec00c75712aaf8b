<?xml version="1.0"?>
<!-- A KUKA LBR iiwa 7 R800-like 7-DoF arm on a fixed pedestal with a Barrett BH8-282-like three-fingered hand, for palpate.
     Arm: KUKA's published iiwa 7 R800 data (joint-axis offsets 0.34 / 0.40 / 0.40 / 0.126 m, limits +-170/120/170/120/170/120/175 deg,
     torques 176/176/110/110/110/40/40 Nm, speeds 98/98/100/130/140/180/180 deg/s, ~22 kg). Hand: Barrett's published BH8 kinematics
     (knuckles 50 mm from the palm centre, proximal link 70 mm, distal ~58 mm, flexion 0-140 deg, distal 0-48 deg), its spread fixed at 60 deg:
     the three fingers 120 deg apart, each closing towards the palm axis.
     Layout, the choices made here and the sources: docs/robot.md, "The iiwa-Barrett robot". World = base_link (z up, x forward towards the table).
     Collision geometry is primitives only; every moving link has an inertial (of its collision primitive, uniform density). -->
<robot name="iiwa_barrett">
  <!-- Pedestal: 0.4 x 0.4 m, 0.6 m high, standing on the floor (z = 0). -->
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.3" rpy="0 0 0"/>
      <mass value="60"/>
      <inertia ixx="2.6000e+00" ixy="0" ixz="0" iyy="2.6000e+00" iyz="0" izz="1.6000e+00"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.3" rpy="0 0 0"/>
      <geometry><box size="0.4 0.4 0.6"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_mount_joint" type="fixed">
    <parent link="base_link"/>
    <child link="iiwa_link_0"/>
    <origin xyz="0 0 0.6" rpy="0 0 0"/>
  </joint>
  <!-- The arm's base (fixed to the pedestal top): joint 1's axis is vertical, joint 2's 0.34 m above the mounting flange. -->
  <link name="iiwa_link_0">
    <inertial>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="1.3900e-02" ixy="0" ixz="0" iyy="1.3900e-02" iyz="0" izz="1.2800e-02"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.15"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_1" type="revolute">
    <parent link="iiwa_link_0"/>
    <child link="iiwa_link_1"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967059728" upper="2.967059728" effort="176" velocity="1.710422667"/>
  </joint>
  <link name="iiwa_link_1">
    <inertial>
      <origin xyz="0 0 0.095" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="1.6258e-02" ixy="0" ixz="0" iyy="1.6258e-02" iyz="0" izz="8.4500e-03"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.095" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.19"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_2" type="revolute">
    <parent link="iiwa_link_1"/>
    <child link="iiwa_link_2"/>
    <origin xyz="0 0 0.19" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094395102" upper="2.094395102" effort="176" velocity="1.710422667"/>
  </joint>
  <link name="iiwa_link_2">
    <inertial>
      <origin xyz="0 0 0.105" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="1.8925e-02" ixy="0" ixz="0" iyy="1.8925e-02" iyz="0" izz="8.4500e-03"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.105" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.21"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_3" type="revolute">
    <parent link="iiwa_link_2"/>
    <child link="iiwa_link_3"/>
    <origin xyz="0 0 0.21" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967059728" upper="2.967059728" effort="110" velocity="1.745329252"/>
  </joint>
  <link name="iiwa_link_3">
    <inertial>
      <origin xyz="0 0 0.095" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="1.1725e-02" ixy="0" ixz="0" iyy="1.1725e-02" iyz="0" izz="5.4000e-03"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.095" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.19"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_4" type="revolute">
    <parent link="iiwa_link_3"/>
    <child link="iiwa_link_4"/>
    <origin xyz="0 0 0.19" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.094395102" upper="2.094395102" effort="110" velocity="2.268928028"/>
  </joint>
  <link name="iiwa_link_4">
    <inertial>
      <origin xyz="0 0 0.105" rpy="0 0 0"/>
      <mass value="2.7"/>
      <inertia ixx="1.2352e-02" ixy="0" ixz="0" iyy="1.2352e-02" iyz="0" izz="4.8600e-03"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.105" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.21"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_5" type="revolute">
    <parent link="iiwa_link_4"/>
    <child link="iiwa_link_5"/>
    <origin xyz="0 0 0.21" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967059728" upper="2.967059728" effort="110" velocity="2.443460953"/>
  </joint>
  <link name="iiwa_link_5">
    <inertial>
      <origin xyz="0 0 0.095" rpy="0 0 0"/>
      <mass value="1.7"/>
      <inertia ixx="6.3998e-03" ixy="0" ixz="0" iyy="6.3998e-03" iyz="0" izz="2.5713e-03"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.095" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.19"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_6" type="revolute">
    <parent link="iiwa_link_5"/>
    <child link="iiwa_link_6"/>
    <origin xyz="0 0 0.19" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094395102" upper="2.094395102" effort="40" velocity="3.141592654"/>
  </joint>
  <link name="iiwa_link_6">
    <inertial>
      <origin xyz="0 0 0.0405" rpy="0 0 0"/>
      <mass value="1.8"/>
      <inertia ixx="2.1092e-03" ixy="0" ixz="0" iyy="2.1092e-03" iyz="0" izz="2.2500e-03"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0405" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.081"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_7" type="revolute">
    <parent link="iiwa_link_6"/>
    <child link="iiwa_link_7"/>
    <origin xyz="0 0 0.081" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.054326191" upper="3.054326191" effort="40" velocity="3.141592654"/>
  </joint>
  <link name="iiwa_link_7">
    <inertial>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="1.7062e-04" ixy="0" ixz="0" iyy="1.7062e-04" iyz="0" izz="2.4000e-04"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.045"/></geometry>
    </collision>
  </link>
  <!-- The hand on the flange: the palm normal is the flange axis (the Barrett hand approaches along the wrist axis). -->
  <joint name="palm_joint" type="fixed">
    <parent link="iiwa_link_7"/>
    <child link="palm"/>
    <origin xyz="0 0 0.125" rpy="0 0 0"/>
  </joint>
  <!-- Palm frame: origin at the centre of the inner palm surface, x from the thumb towards the two fingers, z = palm normal (out of the palm). -->
  <link name="palm">
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="9.2667e-04" ixy="0" ixz="0" iyy="9.2667e-04" iyz="0" izz="1.0000e-03"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.08"/></geometry>
    </collision>
  </link>
  <!-- thumb (Barrett's F3, fixed opposite the other two): proximal and distal flexion. -->
  <joint name="thumb_joint_1" type="revolute">
    <parent link="palm"/>
    <child link="thumb_link_1"/>
    <origin xyz="-0.05 0 0.012" rpy="0 0 3.141592654"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="2.443460953" effort="2" velocity="2.4"/>
  </joint>
  <link name="thumb_link_1">
    <inertial>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="6.5067e-06" ixy="0" ixz="0" iyy="2.8293e-05" iyz="0" izz="2.9467e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <geometry><box size="0.062 0.024 0.02"/></geometry>
    </collision>
  </link>
  <joint name="thumb_joint_2" type="revolute">
    <parent link="thumb_link_1"/>
    <child link="thumb_link_2"/>
    <origin xyz="0.07 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.837758041" effort="0.9" velocity="2.4"/>
  </joint>
  <link name="thumb_link_2">
    <inertial>
      <origin xyz="0.026 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="3.0250e-06" ixy="0" ixz="0" iyy="9.5792e-06" iyz="0" izz="9.5792e-06"/>
    </inertial>
    <collision>
      <origin xyz="0.026 0 0" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.011" length="0.044"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.048 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
  </link>
  <joint name="thumb_tip_joint" type="fixed">
    <parent link="thumb_link_2"/>
    <child link="thumb_tip"/>
    <origin xyz="0.045 0 0.011" rpy="0 0 0"/>
  </joint>
  <!-- thumb fingertip frame: on the pad, +z = outward pad normal. -->
  <link name="thumb_tip">
  </link>
  <!-- finger 1 (Barrett's F1, spread fixed at 60 deg: the three fingers 120 deg apart, each closing towards the palm axis). -->
  <joint name="finger_1_joint_1" type="revolute">
    <parent link="palm"/>
    <child link="finger_1_link_1"/>
    <origin xyz="0.025 0.04330127 0.012" rpy="0 0 1.047197551"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="2.443460953" effort="2" velocity="2.4"/>
  </joint>
  <link name="finger_1_link_1">
    <inertial>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="6.5067e-06" ixy="0" ixz="0" iyy="2.8293e-05" iyz="0" izz="2.9467e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <geometry><box size="0.062 0.024 0.02"/></geometry>
    </collision>
  </link>
  <joint name="finger_1_joint_2" type="revolute">
    <parent link="finger_1_link_1"/>
    <child link="finger_1_link_2"/>
    <origin xyz="0.07 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.837758041" effort="0.9" velocity="2.4"/>
  </joint>
  <link name="finger_1_link_2">
    <inertial>
      <origin xyz="0.026 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="3.0250e-06" ixy="0" ixz="0" iyy="9.5792e-06" iyz="0" izz="9.5792e-06"/>
    </inertial>
    <collision>
      <origin xyz="0.026 0 0" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.011" length="0.044"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.048 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
  </link>
  <joint name="finger_1_tip_joint" type="fixed">
    <parent link="finger_1_link_2"/>
    <child link="finger_1_tip"/>
    <origin xyz="0.045 0 0.011" rpy="0 0 0"/>
  </joint>
  <!-- finger_1 fingertip frame: on the pad, +z = outward pad normal. -->
  <link name="finger_1_tip">
  </link>
  <!-- finger 2 (Barrett's F2, spread fixed at 60 deg). -->
  <joint name="finger_2_joint_1" type="revolute">
    <parent link="palm"/>
    <child link="finger_2_link_1"/>
    <origin xyz="0.025 -0.04330127 0.012" rpy="0 0 -1.047197551"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="2.443460953" effort="2" velocity="2.4"/>
  </joint>
  <link name="finger_2_link_1">
    <inertial>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="6.5067e-06" ixy="0" ixz="0" iyy="2.8293e-05" iyz="0" izz="2.9467e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <geometry><box size="0.062 0.024 0.02"/></geometry>
    </collision>
  </link>
  <joint name="finger_2_joint_2" type="revolute">
    <parent link="finger_2_link_1"/>
    <child link="finger_2_link_2"/>
    <origin xyz="0.07 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.837758041" effort="0.9" velocity="2.4"/>
  </joint>
  <link name="finger_2_link_2">
    <inertial>
      <origin xyz="0.026 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="3.0250e-06" ixy="0" ixz="0" iyy="9.5792e-06" iyz="0" izz="9.5792e-06"/>
    </inertial>
    <collision>
      <origin xyz="0.026 0 0" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.011" length="0.044"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.048 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
  </link>
  <joint name="finger_2_tip_joint" type="fixed">
    <parent link="finger_2_link_2"/>
    <child link="finger_2_tip"/>
    <origin xyz="0.045 0 0.011" rpy="0 0 0"/>
  </joint>
  <!-- finger_2 fingertip frame: on the pad, +z = outward pad normal. -->
  <link name="finger_2_tip">
  </link>
</robot>
