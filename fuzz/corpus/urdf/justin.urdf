<?xml version="1.0"?>
<!-- Justin-like 21-DoF robot for palpate. Layout, numbers and their sources: docs/robot.md.
     Frames follow the frame contract of docs/robot.md ("Frames"): world = base_link (z up, x forward towards the table).
     Collision geometry is primitives only; every moving link has an inertial. -->
<robot name="justin">
  <!-- Mobile platform stand-in: 0.6 x 0.6 m footprint, 0.70 m high, standing on the floor (z = 0). -->
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.35" rpy="0 0 0"/>
      <mass value="150"/>
      <inertia ixx="1.0625e+01" ixy="0" ixz="0" iyy="1.0625e+01" iyz="0" izz="9.0000e+00"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.35" rpy="0 0 0"/>
      <geometry><box size="0.6 0.6 0.7"/></geometry>
    </collision>
  </link>
  <joint name="torso_joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="torso_link_1"/>
    <origin xyz="0 0 0.7" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.570796327" upper="1.570796327" effort="500" velocity="1"/>
  </joint>
  <!-- Hip: pan about the vertical axis. -->
  <link name="torso_link_1">
    <inertial>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <mass value="8"/>
      <inertia ixx="4.3800e-02" ixy="0" ixz="0" iyy="4.3800e-02" iyz="0" izz="5.7600e-02"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.15"/></geometry>
    </collision>
  </link>
  <joint name="torso_joint_2" type="revolute">
    <parent link="torso_link_1"/>
    <child link="torso_link_2"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.34906585" upper="1.047197551" effort="500" velocity="1"/>
  </joint>
  <!-- Upper body: pitch forward (positive about +y leans the shoulders towards +x). -->
  <link name="torso_link_2">
    <inertial>
      <origin xyz="0 0 0.3" rpy="0 0 0"/>
      <mass value="20"/>
      <inertia ixx="7.2017e-01" ixy="0" ixz="0" iyy="6.0017e-01" iyz="0" izz="3.1200e-01"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.3" rpy="0 0 0"/>
      <geometry><box size="0.24 0.36 0.55"/></geometry>
    </collision>
  </link>
  <joint name="arm_joint_1" type="revolute">
    <parent link="torso_link_2"/>
    <child link="arm_link_1"/>
    <origin xyz="0 -0.1 0.45" rpy="1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967059728" upper="2.967059728" effort="176" velocity="1.919862177"/>
  </joint>
  <link name="arm_link_1">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="2.7"/>
      <inertia ixx="1.1430e-02" ixy="0" ixz="0" iyy="1.1430e-02" iyz="0" izz="4.8600e-03"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="arm_joint_2" type="revolute">
    <parent link="arm_link_1"/>
    <child link="arm_link_2"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.094395102" upper="2.094395102" effort="176" velocity="1.919862177"/>
  </joint>
  <link name="arm_link_2">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="2.7"/>
      <inertia ixx="1.1430e-02" ixy="0" ixz="0" iyy="1.1430e-02" iyz="0" izz="4.8600e-03"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="arm_joint_3" type="revolute">
    <parent link="arm_link_2"/>
    <child link="arm_link_3"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967059728" upper="2.967059728" effort="100" velocity="2.234021443"/>
  </joint>
  <link name="arm_link_3">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="2.3"/>
      <inertia ixx="9.7367e-03" ixy="0" ixz="0" iyy="9.7367e-03" iyz="0" izz="4.1400e-03"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="arm_joint_4" type="revolute">
    <parent link="arm_link_3"/>
    <child link="arm_link_4"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094395102" upper="2.094395102" effort="100" velocity="2.234021443"/>
  </joint>
  <link name="arm_link_4">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="2.3"/>
      <inertia ixx="9.4060e-03" ixy="0" ixz="0" iyy="9.4060e-03" iyz="0" izz="3.4788e-03"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="arm_joint_5" type="revolute">
    <parent link="arm_link_4"/>
    <child link="arm_link_5"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967059728" upper="2.967059728" effort="100" velocity="3.560471674"/>
  </joint>
  <link name="arm_link_5">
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
  <joint name="arm_joint_6" type="revolute">
    <parent link="arm_link_5"/>
    <child link="arm_link_6"/>
    <origin xyz="0 0 0.19" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.094395102" upper="2.094395102" effort="38" velocity="3.211405824"/>
  </joint>
  <link name="arm_link_6">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="8.5750e-04" ixy="0" ixz="0" iyy="8.5750e-04" iyz="0" izz="1.2150e-03"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="arm_joint_7" type="revolute">
    <parent link="arm_link_6"/>
    <child link="arm_link_7"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967059728" upper="2.967059728" effort="38" velocity="3.211405824"/>
  </joint>
  <link name="arm_link_7">
    <inertial>
      <origin xyz="0 0 0.014" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="1.4863e-04" ixy="0" ixz="0" iyy="1.4863e-04" iyz="0" izz="2.4500e-04"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.014" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.028"/></geometry>
    </collision>
  </link>
  <joint name="palm_joint" type="fixed">
    <parent link="arm_link_7"/>
    <child link="palm"/>
    <origin xyz="0.0175 0 0.083" rpy="3.141592654 -1.570796327 0"/>
  </joint>
  <!-- Palm frame: origin at the centre of the inner palm surface, x towards the fingers, z = palm normal (out of the palm). -->
  <link name="palm">
    <inertial>
      <origin xyz="0 0 -0.0175" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="2.3313e-04" ixy="0" ixz="0" iyy="3.3313e-04" iyz="0" izz="5.0500e-04"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.0175" rpy="0 0 0"/>
      <geometry><box size="0.11 0.09 0.035"/></geometry>
    </collision>
  </link>
  <!-- thumb: knuckle (abduction + proximal flexion), medial flexion, distal flexion coupled 1:1. -->
  <joint name="thumb_joint_0" type="revolute">
    <parent link="palm"/>
    <child link="thumb_link_0"/>
    <origin xyz="-0.045 0 0.025" rpy="0 -0.523598776 3.141592654"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.523598776" upper="0.523598776" effort="2" velocity="6.283185307"/>
  </joint>
  <link name="thumb_link_0">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="4.6080e-06" ixy="0" ixz="0" iyy="4.6080e-06" iyz="0" izz="4.6080e-06"/>
    </inertial>
  </link>
  <joint name="thumb_joint_1" type="revolute">
    <parent link="thumb_link_0"/>
    <child link="thumb_link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.34906585" upper="1.308996939" effort="4.5" velocity="6.283185307"/>
  </joint>
  <link name="thumb_link_1">
    <inertial>
      <origin xyz="0.0375 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="1.1050e-05" ixy="0" ixz="0" iyy="6.1113e-05" iyz="0" izz="6.2163e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.0375 0 0" rpy="0 0 0"/>
      <geometry><box size="0.067 0.022 0.02"/></geometry>
    </collision>
  </link>
  <joint name="thumb_joint_2" type="revolute">
    <parent link="thumb_link_1"/>
    <child link="thumb_link_2"/>
    <origin xyz="0.075 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.34906585" upper="1.832595715" effort="2.4" velocity="6.283185307"/>
  </joint>
  <link name="thumb_link_2">
    <inertial>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="5.8933e-06" ixy="0" ixz="0" iyy="9.4933e-06" iyz="0" izz="1.0053e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <geometry><box size="0.032 0.022 0.02"/></geometry>
    </collision>
  </link>
  <joint name="thumb_joint_3" type="revolute">
    <parent link="thumb_link_2"/>
    <child link="thumb_link_3"/>
    <origin xyz="0.04 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.34906585" upper="1.832595715" effort="2.4" velocity="6.283185307"/>
    <mimic joint="thumb_joint_2" multiplier="1" offset="0"/>
  </joint>
  <link name="thumb_link_3">
    <inertial>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="3.0000e-06" ixy="0" ixz="0" iyy="9.5000e-06" iyz="0" izz="9.5000e-06"/>
    </inertial>
    <collision>
      <origin xyz="0.017 0 0" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.01" length="0.026"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
  <joint name="thumb_tip_joint" type="fixed">
    <parent link="thumb_link_3"/>
    <child link="thumb_tip"/>
    <origin xyz="0.028 0 0.01" rpy="0 0 0"/>
  </joint>
  <!-- thumb fingertip frame: on the pad, +z = outward pad normal. -->
  <link name="thumb_tip">
  </link>
  <!-- index: knuckle (abduction + proximal flexion), medial flexion, distal flexion coupled 1:1. -->
  <joint name="index_joint_0" type="revolute">
    <parent link="palm"/>
    <child link="index_link_0"/>
    <origin xyz="0.045 0.032 0.015" rpy="0 -0.34906585 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.645771823" upper="0.645771823" effort="2" velocity="6.283185307"/>
  </joint>
  <link name="index_link_0">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="4.6080e-06" ixy="0" ixz="0" iyy="4.6080e-06" iyz="0" izz="4.6080e-06"/>
    </inertial>
  </link>
  <joint name="index_joint_1" type="revolute">
    <parent link="index_link_0"/>
    <child link="index_link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.34906585" upper="1.308996939" effort="4.5" velocity="6.283185307"/>
  </joint>
  <link name="index_link_1">
    <inertial>
      <origin xyz="0.0375 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="1.1050e-05" ixy="0" ixz="0" iyy="6.1113e-05" iyz="0" izz="6.2163e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.0375 0 0" rpy="0 0 0"/>
      <geometry><box size="0.067 0.022 0.02"/></geometry>
    </collision>
  </link>
  <joint name="index_joint_2" type="revolute">
    <parent link="index_link_1"/>
    <child link="index_link_2"/>
    <origin xyz="0.075 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.34906585" upper="1.832595715" effort="2.4" velocity="6.283185307"/>
  </joint>
  <link name="index_link_2">
    <inertial>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="5.8933e-06" ixy="0" ixz="0" iyy="9.4933e-06" iyz="0" izz="1.0053e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <geometry><box size="0.032 0.022 0.02"/></geometry>
    </collision>
  </link>
  <joint name="index_joint_3" type="revolute">
    <parent link="index_link_2"/>
    <child link="index_link_3"/>
    <origin xyz="0.04 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.34906585" upper="1.832595715" effort="2.4" velocity="6.283185307"/>
    <mimic joint="index_joint_2" multiplier="1" offset="0"/>
  </joint>
  <link name="index_link_3">
    <inertial>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="3.0000e-06" ixy="0" ixz="0" iyy="9.5000e-06" iyz="0" izz="9.5000e-06"/>
    </inertial>
    <collision>
      <origin xyz="0.017 0 0" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.01" length="0.026"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
  <joint name="index_tip_joint" type="fixed">
    <parent link="index_link_3"/>
    <child link="index_tip"/>
    <origin xyz="0.028 0 0.01" rpy="0 0 0"/>
  </joint>
  <!-- index fingertip frame: on the pad, +z = outward pad normal. -->
  <link name="index_tip">
  </link>
  <!-- middle: knuckle (abduction + proximal flexion), medial flexion, distal flexion coupled 1:1. -->
  <joint name="middle_joint_0" type="revolute">
    <parent link="palm"/>
    <child link="middle_link_0"/>
    <origin xyz="0.045 0 0.015" rpy="0 -0.34906585 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.645771823" upper="0.645771823" effort="2" velocity="6.283185307"/>
  </joint>
  <link name="middle_link_0">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="4.6080e-06" ixy="0" ixz="0" iyy="4.6080e-06" iyz="0" izz="4.6080e-06"/>
    </inertial>
  </link>
  <joint name="middle_joint_1" type="revolute">
    <parent link="middle_link_0"/>
    <child link="middle_link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.34906585" upper="1.308996939" effort="4.5" velocity="6.283185307"/>
  </joint>
  <link name="middle_link_1">
    <inertial>
      <origin xyz="0.0375 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="1.1050e-05" ixy="0" ixz="0" iyy="6.1113e-05" iyz="0" izz="6.2163e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.0375 0 0" rpy="0 0 0"/>
      <geometry><box size="0.067 0.022 0.02"/></geometry>
    </collision>
  </link>
  <joint name="middle_joint_2" type="revolute">
    <parent link="middle_link_1"/>
    <child link="middle_link_2"/>
    <origin xyz="0.075 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.34906585" upper="1.832595715" effort="2.4" velocity="6.283185307"/>
  </joint>
  <link name="middle_link_2">
    <inertial>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="5.8933e-06" ixy="0" ixz="0" iyy="9.4933e-06" iyz="0" izz="1.0053e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <geometry><box size="0.032 0.022 0.02"/></geometry>
    </collision>
  </link>
  <joint name="middle_joint_3" type="revolute">
    <parent link="middle_link_2"/>
    <child link="middle_link_3"/>
    <origin xyz="0.04 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.34906585" upper="1.832595715" effort="2.4" velocity="6.283185307"/>
    <mimic joint="middle_joint_2" multiplier="1" offset="0"/>
  </joint>
  <link name="middle_link_3">
    <inertial>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="3.0000e-06" ixy="0" ixz="0" iyy="9.5000e-06" iyz="0" izz="9.5000e-06"/>
    </inertial>
    <collision>
      <origin xyz="0.017 0 0" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.01" length="0.026"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
  <joint name="middle_tip_joint" type="fixed">
    <parent link="middle_link_3"/>
    <child link="middle_tip"/>
    <origin xyz="0.028 0 0.01" rpy="0 0 0"/>
  </joint>
  <!-- middle fingertip frame: on the pad, +z = outward pad normal. -->
  <link name="middle_tip">
  </link>
  <!-- ring: knuckle (abduction + proximal flexion), medial flexion, distal flexion coupled 1:1. -->
  <joint name="ring_joint_0" type="revolute">
    <parent link="palm"/>
    <child link="ring_link_0"/>
    <origin xyz="0.045 -0.032 0.015" rpy="0 -0.34906585 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.645771823" upper="0.645771823" effort="2" velocity="6.283185307"/>
  </joint>
  <link name="ring_link_0">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="4.6080e-06" ixy="0" ixz="0" iyy="4.6080e-06" iyz="0" izz="4.6080e-06"/>
    </inertial>
  </link>
  <joint name="ring_joint_1" type="revolute">
    <parent link="ring_link_0"/>
    <child link="ring_link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.34906585" upper="1.308996939" effort="4.5" velocity="6.283185307"/>
  </joint>
  <link name="ring_link_1">
    <inertial>
      <origin xyz="0.0375 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="1.1050e-05" ixy="0" ixz="0" iyy="6.1113e-05" iyz="0" izz="6.2163e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.0375 0 0" rpy="0 0 0"/>
      <geometry><box size="0.067 0.022 0.02"/></geometry>
    </collision>
  </link>
  <joint name="ring_joint_2" type="revolute">
    <parent link="ring_link_1"/>
    <child link="ring_link_2"/>
    <origin xyz="0.075 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.34906585" upper="1.832595715" effort="2.4" velocity="6.283185307"/>
  </joint>
  <link name="ring_link_2">
    <inertial>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="5.8933e-06" ixy="0" ixz="0" iyy="9.4933e-06" iyz="0" izz="1.0053e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <geometry><box size="0.032 0.022 0.02"/></geometry>
    </collision>
  </link>
  <joint name="ring_joint_3" type="revolute">
    <parent link="ring_link_2"/>
    <child link="ring_link_3"/>
    <origin xyz="0.04 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.34906585" upper="1.832595715" effort="2.4" velocity="6.283185307"/>
    <mimic joint="ring_joint_2" multiplier="1" offset="0"/>
  </joint>
  <link name="ring_link_3">
    <inertial>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="3.0000e-06" ixy="0" ixz="0" iyy="9.5000e-06" iyz="0" izz="9.5000e-06"/>
    </inertial>
    <collision>
      <origin xyz="0.017 0 0" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.01" length="0.026"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
  <joint name="ring_tip_joint" type="fixed">
    <parent link="ring_link_3"/>
    <child link="ring_tip"/>
    <origin xyz="0.028 0 0.01" rpy="0 0 0"/>
  </joint>
  <!-- ring fingertip frame: on the pad, +z = outward pad normal. -->
  <link name="ring_tip">
  </link>
</robot>
