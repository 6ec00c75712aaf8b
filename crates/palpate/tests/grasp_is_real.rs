//! The grasp of `scenarios/justin_mug.toml` is real: with the mug
//! at its nominal pose, the grasp puts the four fingertip frames on the
//! mug's surface (within 2 mm), the pre-grasp cages the mug without
//! touching it, IK reaches the palm pose from the start configuration, and
//! no link intersects the table at the start, pre-grasp or grasp.

use std::path::Path;

use palpate::scenario::Scenario;
use palpate::scenario::verify::{GraspCheckOptions, check_grasp, fingertip_quality};
use palpate_geometry::metrics::rotation_angle;
use palpate_geometry::object_model::{ObjectModel, SdfOptions};
use palpate_kinematics::IkOutcome;

#[test]
fn the_reference_grasp_is_real() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/justin_mug.toml");
    let scenario = Scenario::load(&path).unwrap();
    let model = scenario.robot_model().unwrap();
    let sdf = SdfOptions {
        cell_size_m: 0.005,
        margin_m: 0.01,
        ..SdfOptions::default()
    };
    let object =
        ObjectModel::from_mesh(scenario.object_mesh().unwrap(), &scenario.object.mesh, &sdf)
            .unwrap();
    let options = GraspCheckOptions::default();
    let check = check_grasp(&scenario, &model, &object, &options).unwrap();

    // IK reaches the palm pose; re-check the solution by FK, independently
    // of the solver's own report, and that it respects the limits.
    let IkOutcome::Converged { q, .. } = &check.ik else {
        panic!("IK failed: {:?}", check.ik)
    };
    assert!(model.within_limits(q));
    let palm = model.link_index("palm").unwrap();
    let reached = model.world_from_link(&check.q_grasp, palm).unwrap();
    let target = scenario.world_from_grasp_palm();
    assert!((reached.translation.vector - target.translation.vector).norm() < 1e-3);
    assert!(rotation_angle(&reached.rotation, &target.rotation) < 1e-2);
    // Only the arm moved: the torso stays at the start.
    let start = scenario.start_configuration(&model);
    assert_eq!(&check.q_grasp[..2], &start[..2]);

    // Grasp: all four tips on the surface, pads facing it, and no link of
    // the hand inside the mug.
    assert_eq!(check.grasp_tips.len(), 4);
    for tip in &check.grasp_tips {
        assert!(tip.distance_m.abs() <= 0.002, "{tip:?}");
        assert!(tip.pad_alignment > 0.9, "{tip:?}");
    }
    let grasp_clearance = check.grasp_clearance.clone().unwrap();
    assert!(
        grasp_clearance.distance_m > -options.grasp_penetration_tolerance_m,
        "{grasp_clearance:?}"
    );

    // Pre-grasp: the open hand surrounds the mug and touches nothing.
    let pregrasp_clearance = check.pregrasp_clearance.clone().unwrap();
    assert!(
        pregrasp_clearance.distance_m > 0.01,
        "{pregrasp_clearance:?}"
    );
    assert!(check.pregrasp_cages);
    for tip in &check.pregrasp_tips {
        assert!(tip.distance_m > 0.01, "{tip:?}");
    }

    // No link in the table at start, pre-grasp or grasp.
    for (phase, clearance) in &check.table_clearance {
        let c = clearance.as_ref().unwrap();
        assert!(c.distance_m > 0.005, "{phase}: {c:?}");
    }

    // The fingertip contacts hold the mug: force closure with the
    // scenario's friction.
    let quality = fingertip_quality(&check.grasp_tips, &object, scenario.object.friction).unwrap();
    assert!(
        quality.force_closure && quality.epsilon > 0.0,
        "{quality:?}"
    );

    assert!(
        check.problems(&options).is_empty(),
        "{:?}",
        check.problems(&options)
    );
}

#[test]
fn a_grasp_off_the_mug_is_caught() {
    // The same scenario with the palm 3 cm further from the mug: the
    // fingertips end in the air, and the check says so.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/justin_mug.toml");
    let mut scenario = Scenario::load(&path).unwrap();
    scenario.grasp.object_from_palm.xyz[0] -= 0.03;
    let model = scenario.robot_model().unwrap();
    let sdf = SdfOptions {
        cell_size_m: 0.005,
        margin_m: 0.01,
        ..SdfOptions::default()
    };
    let object =
        ObjectModel::from_mesh(scenario.object_mesh().unwrap(), &scenario.object.mesh, &sdf)
            .unwrap();
    let options = GraspCheckOptions::default();
    let check = check_grasp(&scenario, &model, &object, &options).unwrap();
    let problems = check.problems(&options);
    assert!(
        problems.iter().any(|p| p.contains("tip is")),
        "{problems:?}"
    );
}

#[test]
fn the_planner_finds_start_pregrasp_and_grasp_free() {
    // The reach planner's own validity checker (table, object at the
    // nominal pose, self-collision) must accept the start, the pre-grasp
    // and the grasp, or no plan can begin or end there.
    use palpate_planner::ValidityChecker;
    use palpate_planner::reach::{Environment, RobotChecker, RobotGeometry};
    use std::sync::Arc;

    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/justin_mug.toml");
    let scenario = Scenario::load(&path).unwrap();
    let model = Arc::new(scenario.robot_model().unwrap());
    // A coarser grid than the default keeps the test short; outside it the
    // checker falls back to exact distances.
    let sdf = SdfOptions {
        cell_size_m: 0.004,
        margin_m: 0.03,
        ..SdfOptions::default()
    };
    let object = Arc::new(
        ObjectModel::from_mesh(scenario.object_mesh().unwrap(), &scenario.object.mesh, &sdf)
            .unwrap(),
    );
    let check = check_grasp(&scenario, &model, &object, &GraspCheckOptions::default()).unwrap();
    let params = &scenario.planner;
    let geometry = Arc::new(
        RobotGeometry::new(
            model.clone(),
            &scenario.robot_parts(&model).unwrap(),
            params.self_collision_min_joints,
        )
        .unwrap(),
    );
    let table = scenario.table.testbed_box();
    let checker = RobotChecker::new(
        geometry,
        Environment {
            world_from_table: table.world_from_table,
            table_half_extents: table.half_extents,
            object,
            world_from_object: scenario.world_from_object(),
        },
    );
    let mut scratch = checker.new_scratch();
    let start = scenario.start_configuration(&model);
    let configurations = [
        ("start", &start),
        ("pre-grasp", &check.q_pregrasp),
        (
            "grasp (fingers stop 1 um short of touching)",
            &check.q_grasp,
        ),
    ];
    for (name, q) in configurations {
        assert_eq!(checker.first_collision(q, &mut scratch), None, "{name}");
    }
}
