//! The free-space fast-forward: a fast sweep of the arm into a box is
//! stopped by the same guards, at about the same moment, with or without
//! it, and most of the way is fast-forwarded; motion in free space is
//! fast-forwarded whole and ends on its command, the physics alone a
//! tracking error away; with the
//! switch off nothing is fast-forwarded. In debug builds every
//! fast-forwarded step also checks, with exact distances, that no robot
//! collider came within the contact prediction distance of anything.

mod common;

use palpate_geometry::math::{Pose, Translation3, UnitQuaternion, pose_from_xyz_rpy};
use palpate_kinematics::trajectory::JointTrajectory;
use palpate_testbed::{ExecutionReport, Testbed, TestbedParams};

const HALF: f64 = 0.03;

fn testbed(object: Pose, fast_forward: bool) -> Testbed {
    let params = TestbedParams {
        fast_forward,
        ..TestbedParams::default()
    };
    Testbed::new(common::setup(
        &common::justin_urdf(),
        common::cube_mesh(HALF),
        object,
        common::far_table(),
        params,
    ))
    .expect("the testbed builds")
}

/// The shoulder and elbow swung by 0.9 rad in 0.6 s (1.5 rad/s, faster
/// than any planned reach), from q = 0.
fn swing(testbed: &Testbed) -> JointTrajectory {
    let start = testbed.configuration();
    let mut end = start.clone();
    for (name, delta) in [("arm_joint_2", 0.9), ("arm_joint_4", -0.9)] {
        end[testbed.model().joint_index(name).expect("a Justin joint")] += delta;
    }
    JointTrajectory {
        times_secs: vec![0.0, 0.6],
        configurations: vec![start, end],
    }
}

/// Where the palm is at the end of the swing: the box goes there, so the
/// hand runs into it on the way.
fn palm_at_the_end_of_the_swing() -> Pose {
    let mut probe = testbed(pose_from_xyz_rpy([5.0, 0.0, 0.0], [0.0; 3]), false);
    let end = swing(&probe).configurations[1].clone();
    probe.set_configuration(&end).expect("within the limits");
    let palm = probe.link_pose("palm").expect("Justin has a palm link");
    Pose::from_parts(
        Translation3::from(palm.translation.vector),
        UnitQuaternion::identity(),
    )
}

fn run(object: Pose, fast_forward: bool) -> (ExecutionReport, Testbed) {
    let mut bed = testbed(object, fast_forward);
    let trajectory = swing(&bed);
    let report = bed.execute(&trajectory).expect("a valid trajectory");
    (report, bed)
}

#[test]
fn a_fast_swing_into_a_box_is_stopped_by_the_same_guards_about_when() {
    let object = palm_at_the_end_of_the_swing();
    let (physics, bed_physics) = run(object, false);
    let (fast, bed_fast) = run(object, true);
    assert!(
        !physics.completed && !fast.completed,
        "the box is in the way"
    );
    let chains = |r: &ExecutionReport| {
        let mut c: Vec<_> = r.contacts.iter().map(|c| c.chain).collect();
        c.sort();
        c.dedup();
        c
    };
    assert_eq!(chains(&fast), chains(&physics), "{fast:?}\n{physics:?}");
    let dt = TestbedParams::default().time_step_secs;
    assert!(
        (fast.stopped_at_secs - physics.stopped_at_secs).abs() <= 3.0 * dt,
        "stopped at {} with the fast-forward, {} without",
        fast.stopped_at_secs,
        physics.stopped_at_secs
    );
    assert_eq!(bed_physics.step_counts().fast_forwarded, 0);
    let counts = bed_fast.step_counts();
    assert!(
        counts.fast_forwarded_share() > 0.3,
        "{counts:?}: most of the swing is in free space"
    );
}

#[test]
fn a_swing_in_free_space_is_fast_forwarded_whole_and_ends_where_the_physics_ends_it() {
    let far = pose_from_xyz_rpy([5.0, 0.0, 0.0], [0.0; 3]);
    let (physics, _) = run(far, false);
    let (fast, bed) = run(far, true);
    assert!(physics.completed && fast.completed);
    let counts = bed.step_counts();
    assert_eq!(counts.physics, 0, "{counts:?}");
    let (_, q_physics) = physics.traversed.last().expect("a trace");
    let q_fast = bed.configuration();
    let command = &swing(&testbed(far, true)).configurations[1];
    // The fast-forward hands over exactly on the command; the physics ends
    // its tracking error away from it (the fingers' weak gains let this
    // fast a swing deflect them by up to ~0.05 rad): that error is what
    // the fast-forward changes.
    for ((fast, physics), command) in q_fast.iter().zip(q_physics).zip(command) {
        assert!((fast - command).abs() < 1e-9, "{q_fast:?}\n{command:?}");
        assert!(
            (physics - command).abs() < 0.06,
            "{q_physics:?}\n{command:?}"
        );
    }
}
