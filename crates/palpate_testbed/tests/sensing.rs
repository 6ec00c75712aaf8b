//! Joint-torque contact sensing measured from the simulation: a known static
//! load read within 5%, a finger swept into a fixed box trips that finger's
//! guard only and reports its touches on the box face it struck, free motion
//! trips none and touches nothing, and the same inputs give the same trace.

mod common;

use palpate_geometry::math::{Pose, Translation3, UnitQuaternion, Vector3, pose_from_xyz_rpy};
use palpate_kinematics::trajectory::JointTrajectory;
use palpate_testbed::{ObjectMode, Testbed, TestbedParams};

/// One horizontal finger link (0.2 m along x) on a joint about y at 0.5 m.
const FINGER: &str = r#"<robot name="finger">
  <link name="base"/>
  <link name="index_link_1">
    <inertial><origin xyz="0.1 0 0"/><mass value="0.1"/>
      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="4e-4" iyz="0" izz="4e-4"/></inertial>
    <collision><origin xyz="0.1 0 0"/><geometry><box size="0.2 0.04 0.02"/></geometry></collision>
  </link>
  <joint name="index_joint_1" type="revolute">
    <parent link="base"/><child link="index_link_1"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="5" velocity="2"/>
  </joint>
</robot>"#;

#[test]
fn static_load_on_a_finger_joint_reads_within_five_percent() {
    let dir = std::env::temp_dir().join(format!("palpate_testbed_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = dir.join("finger.urdf");
    std::fs::write(&urdf, FINGER).unwrap();
    let mass_kg = 0.1;
    let half = 0.01;
    // A cube resting on the link's top face (z = 0.51), its centre 0.15 m out.
    let params = TestbedParams {
        object: ObjectMode::Dynamic { mass_kg },
        ..TestbedParams::default()
    };
    let setup = common::setup(
        &urdf,
        common::cube_mesh(half),
        pose_from_xyz_rpy([0.15, 0.0, 0.51 + half], [0.0; 3]),
        common::far_table(),
        params,
    );
    let mut testbed = Testbed::new(setup).unwrap();
    for _ in 0..250 {
        testbed.external_joint_torques();
    }
    let steps = 50;
    let mut sum = 0.0;
    for _ in 0..steps {
        sum += testbed.external_joint_torques()[0];
    }
    let measured = sum / f64::from(steps);
    // Weight at the lever arm from the joint axis (y through (0, 0, 0.5)),
    // about +y: (r x F).y = r_x * m g for a downward force.
    let lever = testbed.true_object_pose().translation.x;
    let expected = mass_kg * 9.81 * lever;
    assert!(
        ((measured - expected) / expected).abs() < 0.05,
        "measured {measured} Nm, expected {expected} Nm (lever {lever} m)"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_saturated_motor_pressing_on_a_fixed_box_reads_its_torque_limit() {
    let dir = std::env::temp_dir().join(format!("palpate_testbed_sat_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = dir.join("finger.urdf");
    std::fs::write(&urdf, FINGER).unwrap();
    // A glued cube just above the link's top face, 0.15 m out: lifting the
    // link (negative angle about +y) presses it against the cube.
    let setup = common::setup(
        &urdf,
        common::cube_mesh(0.01),
        pose_from_xyz_rpy([0.15, 0.0, 0.5205], [0.0; 3]),
        common::far_table(),
        TestbedParams::default(),
    );
    let limit = setup.params.finger_gains.max_torque_nm;
    let mut testbed = Testbed::new(setup).unwrap();
    let trajectory = JointTrajectory {
        times_secs: vec![0.0, 0.5],
        configurations: vec![vec![0.0], vec![-0.5]],
    };
    let report = testbed.execute(&trajectory).unwrap();
    assert!(!report.completed, "the cube stops the link");
    // Hold the far target: the motor saturates at its limit, and the contact
    // torque balances it (the joint sees the contact pushing it back).
    testbed.set_configuration(&[0.0]).unwrap();
    let mut torque = 0.0;
    for k in 0..400 {
        let target = -(0.5f64).min(0.01 * f64::from(k));
        torque = testbed.step_toward(&[target]).unwrap()[0];
    }
    assert!(
        ((torque.abs() - limit) / limit).abs() < 0.05,
        "read {torque} Nm against a {limit} Nm motor limit"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The index fingertip at q = 0 and its pad normal.
fn index_pad(testbed: &Testbed) -> (Vector3<f64>, Vector3<f64>) {
    let tip = testbed.link_pose("index_tip").unwrap();
    (tip.translation.vector, tip.rotation * Vector3::z())
}

fn joint(testbed: &Testbed, name: &str) -> usize {
    testbed.model().joint_index(name).unwrap()
}

/// A trajectory from the current configuration moving `joints` by `delta` in `secs`.
fn sweep(testbed: &Testbed, joints: &[(&str, f64)], secs: f64) -> JointTrajectory {
    let start = testbed.configuration();
    let mut end = start.clone();
    for (name, delta) in joints {
        end[joint(testbed, name)] += delta;
    }
    JointTrajectory {
        times_secs: vec![0.0, secs],
        configurations: vec![start, end],
    }
}

fn cube_in_front_of_index(gap: f64, half: f64) -> Testbed {
    let probe = common::justin_with_cube(pose_from_xyz_rpy([5.0, 0.0, 0.0], [0.0; 3]), half);
    let (tip, normal) = index_pad(&probe);
    let centre = tip + normal * (gap + half);
    let pose = Pose::from_parts(Translation3::from(centre), UnitQuaternion::identity());
    common::justin_with_cube(pose, half)
}

#[test]
fn finger_swept_into_a_fixed_box_trips_that_finger_only() {
    let mut testbed = cube_in_front_of_index(0.012, 0.008);
    let trajectory = sweep(&testbed, &[("index_joint_1", 0.8)], 1.0);
    let report = testbed.execute(&trajectory).unwrap();
    assert!(!report.completed, "the box is in the way");
    assert!(report.stopped_at_secs < 1.0);
    assert!(!report.contacts.is_empty());
    for c in &report.contacts {
        assert_eq!(common::chain_name(&testbed, c.chain), "index", "{c:?}");
        assert!(c.joint.starts_with("index_joint_"), "{c:?}");
        assert!(c.with_object, "{c:?}");
        assert!(c.torque_nm.abs() > 0.3);
    }
    // The guard stops the finger near the box, well before the sweep's end.
    let (_, q_stop) = report.traversed.last().unwrap();
    assert!(q_stop[joint(&testbed, "index_joint_1")] < 0.6);
}

#[test]
fn an_unguarded_retreat_from_a_stop_completes_and_leaves_the_box() {
    let mut testbed = cube_in_front_of_index(0.012, 0.008);
    let start = testbed.configuration();
    let report = testbed
        .execute(&sweep(&testbed, &[("index_joint_1", 0.8)], 1.0))
        .unwrap();
    assert!(!report.completed, "the box is in the way");
    // Back to where the sweep began, the guards off: the finger starts
    // pressed on the box and moves away from it.
    let back = JointTrajectory {
        times_secs: vec![0.0, 0.5],
        configurations: vec![testbed.configuration(), start.clone()],
    };
    let retreat = testbed.execute_unguarded(&back).unwrap();
    assert!(retreat.completed);
    assert!((retreat.stopped_at_secs - 0.5).abs() < 1e-12);
    let i = joint(&testbed, "index_joint_1");
    let reached = testbed.configuration();
    assert!(
        (reached[i] - start[i]).abs() < 0.02,
        "{} vs {}",
        reached[i],
        start[i]
    );
}

#[test]
fn a_finger_swept_into_a_box_face_reports_touches_on_that_face() {
    let probe = common::justin_with_cube(pose_from_xyz_rpy([5.0, 0.0, 0.0], [0.0; 3]), 0.02);
    let (tip, pad) = index_pad(&probe);
    let (gap, half) = (0.012, 0.008);
    // The cube turned so that its +x face looks back at the pad: the face's
    // outward normal is -pad.
    let rotation = UnitQuaternion::rotation_between(&Vector3::x(), &-pad).unwrap();
    let centre = tip + pad * (gap + half);
    let mut testbed =
        common::justin_with_cube(Pose::from_parts(Translation3::from(centre), rotation), half);
    let trajectory = sweep(&testbed, &[("index_joint_1", 0.8)], 1.0);
    let report = testbed.execute(&trajectory).unwrap();
    assert!(!report.completed, "the box is in the way");
    assert!(!report.touches.is_empty());
    for t in &report.touches {
        assert_eq!(
            t.chain.map(|c| common::chain_name(&testbed, c)),
            Some("index"),
            "{t:?}"
        );
        assert!(t.link.starts_with("index_"), "{t:?}");
        assert!(t.with_object, "{t:?}");
        assert!((t.normal.norm() - 1.0).abs() < 1e-9, "{t:?}");
        // From the robot into the cube: against the face's outward normal.
        assert!(t.normal.dot(&pad) > 0.99, "{t:?}");
        // On the face's plane (up to the contact's penetration) and within
        // its square.
        let local = rotation.inverse() * (t.point.coords - centre);
        assert!((local.x - half).abs() < 1e-3, "{t:?} at {local:?}");
        assert!(
            local.y.abs() < half + 1e-3 && local.z.abs() < half + 1e-3,
            "{t:?} at {local:?}"
        );
        assert!(t.normal_force_n >= 0.0, "{t:?}");
    }
    let pressing: f64 = report.touches.iter().map(|t| t.normal_force_n).sum();
    assert!(pressing > 0.0, "the finger presses on the face");
}

#[test]
fn a_finger_swept_into_the_table_senses_the_environment() {
    let probe = common::justin_with_cube(pose_from_xyz_rpy([5.0, 0.0, 0.0], [0.0; 3]), 0.02);
    let (tip, normal) = index_pad(&probe);
    let half = 0.008;
    let table = palpate_testbed::TableBox {
        world_from_table: Pose::from_parts(
            Translation3::from(tip + normal * (0.012 + half)),
            UnitQuaternion::identity(),
        ),
        half_extents: Vector3::repeat(half),
    };
    let mut testbed = Testbed::new(common::setup(
        &common::justin_urdf(),
        common::cube_mesh(0.02),
        pose_from_xyz_rpy([5.0, 0.0, 0.0], [0.0; 3]),
        table,
        TestbedParams::default(),
    ))
    .unwrap();
    let trajectory = sweep(&testbed, &[("index_joint_1", 0.8)], 1.0);
    let report = testbed.execute(&trajectory).unwrap();
    assert!(!report.completed);
    assert!(!report.contacts.is_empty());
    for c in &report.contacts {
        assert_eq!(common::chain_name(&testbed, c.chain), "index", "{c:?}");
        assert!(!c.with_object, "the table is not the object: {c:?}");
    }
    assert!(!report.touches.is_empty());
    for t in &report.touches {
        assert_eq!(
            t.chain.map(|c| common::chain_name(&testbed, c)),
            Some("index"),
            "{t:?}"
        );
        assert!(!t.with_object, "the table is not the object: {t:?}");
    }
}

#[test]
fn the_palm_pushed_into_a_box_is_sensed_through_the_arm_as_palm() {
    let probe = common::justin_with_cube(pose_from_xyz_rpy([5.0, 0.0, 0.0], [0.0; 3]), 0.02);
    let palm = probe.link_pose("palm").unwrap().translation.vector;
    // Turning the torso about z swings the palm (1.2 m out along -y) towards +x.
    let half = 0.02;
    let centre = palm + Vector3::x() * (0.01 + 0.035 + half);
    let mut testbed = common::justin_with_cube(
        Pose::from_parts(Translation3::from(centre), UnitQuaternion::identity()),
        half,
    );
    let trajectory = sweep(&testbed, &[("torso_joint_1", 0.08)], 1.0);
    let report = testbed.execute(&trajectory).unwrap();
    assert!(!report.completed, "the box stops the palm");
    assert!(!report.contacts.is_empty());
    for c in &report.contacts {
        assert_eq!(common::chain_name(&testbed, c.chain), "palm", "{c:?}");
        assert!(
            c.joint.starts_with("arm_") || c.joint.starts_with("torso_"),
            "{c:?}"
        );
        assert!(c.with_object);
    }
}

#[test]
fn free_motion_trips_no_guard() {
    let mut testbed = common::justin_with_cube(pose_from_xyz_rpy([5.0, 0.0, 0.0], [0.0; 3]), 0.02);
    let trajectory = sweep(
        &testbed,
        &[
            ("arm_joint_2", 0.3),
            ("arm_joint_4", -0.4),
            ("index_joint_1", 0.6),
            ("thumb_joint_2", 0.5),
            ("torso_joint_1", 0.1),
        ],
        1.0,
    );
    let report = testbed.execute(&trajectory).unwrap();
    assert!(report.completed, "{:?}", report.contacts);
    assert!(report.contacts.is_empty());
    assert!(report.touches.is_empty(), "{:?}", report.touches);
    assert_eq!(report.stopped_at_secs, 1.0);
    // The PD law tracked the motion.
    let (t, q) = report.traversed.last().unwrap();
    assert_eq!(*t, 1.0);
    let goal = trajectory.configurations.last().unwrap();
    for (a, b) in q.iter().zip(goal) {
        assert!((a - b).abs() < 0.02, "{q:?} vs {goal:?}");
    }
    // Time stamps increase.
    assert!(report.traversed.windows(2).all(|w| w[1].0 > w[0].0));
}

#[test]
fn same_inputs_give_the_same_trace_bit_for_bit() {
    let run = || {
        let mut testbed = cube_in_front_of_index(0.012, 0.008);
        let trajectory = sweep(
            &testbed,
            &[("index_joint_1", 0.8), ("arm_joint_1", 0.05)],
            1.0,
        );
        testbed.execute(&trajectory).unwrap()
    };
    assert_eq!(run(), run());
}

#[test]
fn teleported_links_sit_where_the_kinematic_model_puts_them() {
    let mut testbed = common::justin_with_cube(pose_from_xyz_rpy([5.0, 0.0, 0.0], [0.0; 3]), 0.02);
    let model = testbed.model().clone();
    let q: Vec<f64> = (0..model.dof())
        .map(|i| 0.1 * ((i as f64) * 1.7).sin())
        .collect();
    testbed.set_configuration(&q).unwrap();
    let mut scratch = model.new_scratch();
    model.forward_kinematics(&q, &mut scratch).unwrap();
    for name in [
        "palm",
        "index_tip",
        "thumb_link_3",
        "arm_link_4",
        "torso_link_2",
    ] {
        let expected = scratch.world_from_link(model.link_index(name).unwrap());
        let got = testbed.link_pose(name).unwrap();
        assert!(
            (expected.translation.vector - got.translation.vector).norm() < 1e-9,
            "{name}"
        );
        assert!(expected.rotation.angle_to(&got.rotation) < 1e-9, "{name}");
    }
    let measured = testbed.configuration();
    for (a, b) in measured.iter().zip(&q) {
        assert!((a - b).abs() < 1e-9);
    }
}

#[test]
fn a_trajectory_far_from_the_robot_is_refused() {
    let mut testbed = common::justin_with_cube(pose_from_xyz_rpy([5.0, 0.0, 0.0], [0.0; 3]), 0.02);
    let mut start = testbed.configuration();
    start[0] = 0.5;
    let trajectory = JointTrajectory {
        times_secs: vec![0.0, 1.0],
        configurations: vec![start.clone(), start],
    };
    let err = testbed.execute(&trajectory).unwrap_err();
    assert!(err.to_string().contains("torso_joint_1"), "{err}");
}
