//! Grasp execution on the scenario's mug: the precomputed grasp, closed at
//! the object's true pose, reaches force closure with contacts from rapier's
//! manifolds; without the object there are too few contacts.

mod common;

use std::path::Path;

use palpate_geometry::convert::point_to_glam;
use palpate_geometry::math::{Point3, Pose, pose_from_xyz_rpy};
use palpate_geometry::mesh::TriangleMesh;
use palpate_testbed::{GraspOutcome, Testbed, TestbedParams};
use parry3d_f64::query::PointQuery;

struct Scenario {
    /// The start configuration with the pre-grasp fingers.
    pregrasp: Vec<f64>,
    /// `(q index, value)` of the grasp fingers.
    grasp: Vec<(usize, f64)>,
    object_from_palm: Pose,
}

fn pose_of(table: &toml::Value) -> Pose {
    let v = |k: &str| -> [f64; 3] {
        let a = table[k].as_array().unwrap();
        [0, 1, 2].map(|i| a[i].as_float().unwrap())
    };
    pose_from_xyz_rpy(v("xyz"), v("rpy"))
}

fn scenario(testbed: &Testbed) -> Scenario {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = std::fs::read_to_string(root.join("scenarios/justin_mug.toml")).unwrap();
    let doc: toml::Value = toml::from_str(&text).unwrap();
    let model = testbed.model();
    let mut pregrasp = vec![0.0; model.dof()];
    for section in [&doc["robot"]["start"], &doc["grasp"]["pregrasp"]] {
        for (name, value) in section.as_table().unwrap() {
            pregrasp[model.joint_index(name).unwrap()] = value.as_float().unwrap();
        }
    }
    let grasp = doc["grasp"]["grasp"]
        .as_table()
        .unwrap()
        .iter()
        .map(|(name, value)| (model.joint_index(name).unwrap(), value.as_float().unwrap()))
        .collect();
    Scenario {
        pregrasp,
        grasp,
        object_from_palm: pose_of(&doc["grasp"]["object_from_palm"]),
    }
}

fn mug() -> TriangleMesh {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    TriangleMesh::load(&root.join("scenarios/objects/mug.obj")).unwrap()
}

/// The robot at the pre-grasp, with the mug placed where the grasp expects
/// it relative to the palm (`offset` moves it in the world).
fn at_pregrasp(offset: [f64; 3]) -> (Testbed, Scenario) {
    let probe = common::justin_with_cube(pose_from_xyz_rpy([5.0, 0.0, 0.0], [0.0; 3]), 0.02);
    let s = scenario(&probe);
    let mut probe = probe;
    probe.set_configuration(&s.pregrasp).unwrap();
    let world_from_palm = probe.link_pose("palm").unwrap();
    let world_from_object =
        pose_from_xyz_rpy(offset, [0.0; 3]) * world_from_palm * s.object_from_palm.inverse();
    let mut testbed = Testbed::new(common::setup(
        &common::justin_urdf(),
        mug(),
        world_from_object,
        common::far_table(),
        TestbedParams::default(),
    ))
    .unwrap();
    testbed.set_configuration(&s.pregrasp).unwrap();
    (testbed, s)
}

#[test]
fn the_scenario_grasp_closes_to_force_closure() {
    let (mut testbed, s) = at_pregrasp([0.0; 3]);
    let report = testbed.close_hand(&s.grasp).unwrap();
    assert!(report.fingers_stopped);
    assert!(report.contacts.len() >= 3, "{:?}", report.contacts);
    assert_eq!(report.outcome, GraspOutcome::ForceClosure);
    let quality = report.quality.unwrap();
    assert!(quality.force_closure && quality.epsilon > 0.0);
    // Contacts sit on the mug's surface, their normals point into it.
    let object_from_world = testbed.true_object_pose().inverse();
    let shape = mug().to_parry(Path::new("mug")).unwrap();
    let inside = |p: Point3<f64>| {
        shape
            .project_local_point(point_to_glam(&(object_from_world * p)), true)
            .is_inside
    };
    for c in &report.contacts {
        let local = point_to_glam(&(object_from_world * c.point));
        assert!(shape.distance_to_local_point(local, false) < 0.002, "{c:?}");
        assert!(inside(c.point + c.normal * 0.003), "{c:?}");
        assert!(!inside(c.point - c.normal * 0.003), "{c:?}");
        assert!(c.normal_force_n > 0.0);
    }
    let chains: Vec<&str> = report
        .contacts
        .iter()
        .map(|c| common::chain_name(&testbed, c.chain))
        .collect();
    assert!(chains.contains(&"thumb"), "the thumb opposes: {chains:?}");
}

#[test]
fn closing_on_nothing_reports_too_few_contacts() {
    let (mut testbed, s) = at_pregrasp([0.0, 0.0, 1.0]);
    let report = testbed.close_hand(&s.grasp).unwrap();
    assert!(report.contacts.is_empty());
    assert_eq!(report.outcome, GraspOutcome::TooFewContacts);
    assert!(report.quality.is_none());
    assert!(report.fingers_stopped);
}

#[test]
fn the_same_closure_gives_the_same_report() {
    let run = || {
        let (mut testbed, s) = at_pregrasp([0.0; 3]);
        testbed.close_hand(&s.grasp).unwrap()
    };
    assert_eq!(run(), run());
}
