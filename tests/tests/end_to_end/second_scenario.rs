//! The second scenario, `scenarios/iiwa_barrett_bottle.toml`: a 7-DoF iiwa-like arm with a three-fingered Barrett-like hand
//! grasping a bottle, described by the scenario alone. It passes
//! `palpate check` (its grasp is real at the nominal pose, with force
//! closure at the fingertips), and one trial of it runs every strategy end
//! to end on the reduced setup (`palpate_tests::reduced_table_of`).

use palpate::report::Setup;
use palpate::scenario::verify::{GraspCheckOptions, check_grasp, fingertip_quality};
use palpate::scenario::{PackagePath, Scenario};
use palpate::strategies::Registry;
use palpate::trial::run_trial;
use palpate::world::World;
use palpate_cli::Outcome;
use palpate_geometry::object_model::{ObjectModel, SdfOptions};
use palpate_tests::{
    assert_every_strategy_ran, reduced_table_of, scenario_from_table, second_scenario_path,
};

#[test]
fn the_second_scenario_passes_check() {
    let path = second_scenario_path();
    let (report, outcome) =
        palpate_cli::check::run(&path, &[], &PackagePath::default()).expect("check runs");
    assert_eq!(outcome, Outcome::Ok, "{report}");
    assert!(
        report.contains("ok: the grasp is real and reachable"),
        "{report}"
    );
    // The bottle is a solid of revolution, found from its mesh.
    assert!(
        report.contains("symmetry about its upright axis: revolution (detected from the mesh)"),
        "{report}"
    );
}

#[test]
fn the_second_grasp_holds_the_bottle_with_three_fingertips() {
    let scenario = Scenario::load(&second_scenario_path()).unwrap_or_else(|e| panic!("{e}"));
    let model = scenario.robot_model().unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(model.dof(), 13, "7 arm joints and 2 per finger");
    let sdf = SdfOptions {
        cell_size_m: 0.005,
        margin_m: 0.01,
        ..SdfOptions::default()
    };
    let mesh = scenario.object_mesh().unwrap_or_else(|e| panic!("{e}"));
    assert!(scenario.setup_problems(&mesh).is_empty());
    let object =
        ObjectModel::from_mesh(mesh, &scenario.object.mesh, &sdf).unwrap_or_else(|e| panic!("{e}"));
    let options = GraspCheckOptions::default();
    let check = check_grasp(&scenario, &model, &object, &options).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        check.problems(&options).is_empty(),
        "{:?}",
        check.problems(&options)
    );
    let fingers: Vec<&str> = check.grasp_tips.iter().map(|t| t.finger.as_str()).collect();
    assert_eq!(fingers, ["thumb", "finger_1", "finger_2"]);
    for tip in &check.grasp_tips {
        assert!(tip.distance_m.abs() <= 0.001, "{tip:?}");
        assert!(tip.pad_alignment > 0.95, "{tip:?}");
    }
    assert!(check.pregrasp_cages);
    let clear = check
        .pregrasp_clearance
        .clone()
        .expect("the hand has geometry");
    assert!(clear.distance_m > 0.015, "{clear:?}");
    let quality = fingertip_quality(&check.grasp_tips, &object, scenario.object.friction)
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(
        quality.force_closure && quality.epsilon > 0.01,
        "{quality:?}"
    );
}

#[test]
fn one_reduced_trial_of_the_second_scenario_runs_every_strategy() {
    let path = second_scenario_path();
    let table = reduced_table_of(&path, 1, 3);
    let scenario = scenario_from_table(&table, &path).unwrap_or_else(|e| panic!("{e}"));
    let registry = Registry::shipped();
    let mut scenario = scenario;
    scenario.strategies = registry.names().map(str::to_owned).collect();
    let strategies = registry
        .resolve(&scenario)
        .unwrap_or_else(|e| panic!("{e}"));
    let world = World::from_scenario(scenario).unwrap_or_else(|e| panic!("{e}"));
    let record = run_trial(&world, &strategies, 0, 7).unwrap_or_else(|e| panic!("{e}"));
    let Setup::Fitted {
        cloud_points,
        belief,
        initial_error,
    } = record.setup
    else {
        panic!("setup failed: {:?}", record.setup);
    };
    assert!(cloud_points > 0);
    // A bottle's yaw means nothing: no yaw spread, and its angular errors
    // are the tilt between the axes alone, which the fit gets to within
    // a few hundredths of a radian (quaternion distance 1 - cos(tilt / 2)).
    assert_eq!(belief.yaw_std_rad, None);
    assert!(initial_error.angular < 1e-3, "{initial_error:?}");
    for s in &record.strategies {
        for it in &s.iterations {
            if let Some(e) = &it.scoring.goal_error {
                assert!(e.angular < 1e-3, "{}: {e:?}", s.strategy);
            }
        }
    }
    let expected: Vec<&str> = registry.names().collect();
    assert_every_strategy_ran(&record, &expected, 3, "the bottle");
}
