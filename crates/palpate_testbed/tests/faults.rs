//! Injected sensing faults: a false contact stops free motion on a finger
//! guard and says so; a missed contact lets a finger sweep on through a box
//! it touched; with both probabilities 0 the seed changes nothing; the same
//! seed gives the same faults.

mod common;

use palpate_geometry::math::{Pose, Translation3, UnitQuaternion, pose_from_xyz_rpy};
use palpate_kinematics::trajectory::JointTrajectory;
use palpate_testbed::{ExecutionReport, SensingFaults, Testbed, TestbedParams};

/// Justin with a glued cube `gap` in front of the index pad (or far away).
fn testbed(faults: SensingFaults, cube_in_front: bool) -> Testbed {
    let half = 0.008;
    let far = pose_from_xyz_rpy([5.0, 0.0, 0.0], [0.0; 3]);
    let pose = if cube_in_front {
        let probe = common::justin_with_cube(far, half);
        let tip = probe.link_pose("index_tip").unwrap();
        let normal = tip.rotation * palpate_geometry::math::Vector3::z();
        let centre = tip.translation.vector + normal * (0.012 + half);
        Pose::from_parts(Translation3::from(centre), UnitQuaternion::identity())
    } else {
        far
    };
    let params = TestbedParams {
        faults,
        ..TestbedParams::default()
    };
    Testbed::new(common::setup(
        &common::justin_urdf(),
        common::cube_mesh(half),
        pose,
        common::far_table(),
        params,
    ))
    .unwrap()
}

/// The index finger's middle joint swept by 0.8 rad in 1 s.
fn sweep_index(testbed: &mut Testbed) -> ExecutionReport {
    let start = testbed.configuration();
    let mut end = start.clone();
    end[testbed.model().joint_index("index_joint_1").unwrap()] += 0.8;
    let trajectory = JointTrajectory {
        times_secs: vec![0.0, 1.0],
        configurations: vec![start, end],
    };
    testbed.execute(&trajectory).unwrap()
}

#[test]
fn a_false_contact_stops_free_motion_on_a_finger_guard() {
    let faults = SensingFaults {
        false_contact_probability: 1.0,
        ..SensingFaults::default()
    };
    let mut bed = testbed(faults, false);
    bed.seed_faults(3);
    let report = sweep_index(&mut bed);
    assert!(!report.completed && report.false_contact, "{report:?}");
    assert!(report.stopped_at_secs > 0.0 && report.stopped_at_secs <= 1.0);
    assert_eq!(report.contacts.len(), 1);
    let contact = &report.contacts[0];
    assert!(contact.with_object, "reported as a touch of the object");
    // The finger guards are the most sensitive (0.3 Nm against the arm's 6).
    assert!(
        ["thumb", "index", "middle", "ring"].contains(&common::chain_name(&bed, contact.chain)),
        "{contact:?}"
    );
    assert!(report.touches.is_empty(), "nothing was there: {report:?}");
}

#[test]
fn a_missed_contact_lets_the_finger_sweep_on() {
    let faults = SensingFaults {
        missed_contact_probability: 1.0,
        ..SensingFaults::default()
    };
    let mut missed = testbed(faults, true);
    let report = sweep_index(&mut missed);
    let index = missed.parts().id("index").expect("an index finger");
    assert_eq!(report.missed_chains, vec![index], "{report:?}");
    assert!(report.contacts.iter().all(|c| c.chain != index));
    let mut sensed = testbed(SensingFaults::default(), true);
    let baseline = sweep_index(&mut sensed);
    assert!(!baseline.completed && baseline.missed_chains.is_empty());
    assert!(
        report.stopped_at_secs > baseline.stopped_at_secs,
        "the unreported touch did not stop the finger: {} vs {}",
        report.stopped_at_secs,
        baseline.stopped_at_secs
    );
}

#[test]
fn no_faults_no_change_and_same_seed_same_faults() {
    let mut plain = testbed(SensingFaults::default(), true);
    let mut seeded = testbed(SensingFaults::default(), true);
    seeded.seed_faults(99);
    assert_eq!(sweep_index(&mut plain), sweep_index(&mut seeded));

    let faults = SensingFaults {
        false_contact_probability: 0.5,
        missed_contact_probability: 0.5,
    };
    let runs: Vec<Vec<ExecutionReport>> = (0..2)
        .map(|_| {
            (0..4)
                .map(|k| {
                    let mut bed = testbed(faults, k % 2 == 0);
                    bed.seed_faults(7 + k);
                    sweep_index(&mut bed)
                })
                .collect()
        })
        .collect();
    assert_eq!(runs[0], runs[1]);
}
