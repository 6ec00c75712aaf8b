//! Grasp synthesis on the shipped scenarios' hands and objects, on reduced
//! grids of palm poses around where each hand grasps (the full grid is
//! `palpate grasp`'s, and finds them unaided): the
//! best grasp is one `palpate check` accepts, the search is deterministic,
//! and the reported figures are in their ranges.

use palpate::grasp_synthesis::{
    PoseGrid, ReachRobustness, Robustness, SynthesisOptions, synthesize,
};
use palpate::scenario::Scenario;
use palpate::scenario::verify::{GraspCheckOptions, check_grasp};
use palpate_geometry::object_model::{ObjectModel, SdfOptions};
use palpate_geometry::pose_spec::PoseSpec;
use palpate_tests::{reference_scenario_path, second_scenario_path};

/// `poses` (a few hundred palm poses) with a few robustness and reach
/// draws.
fn reduced(poses: PoseGrid) -> SynthesisOptions {
    SynthesisOptions {
        poses,
        robustness: Robustness {
            draws: 4,
            ..Robustness::default()
        },
        reach: ReachRobustness {
            draws: 2,
            candidates: 3,
            ..ReachRobustness::default()
        },
        shortlist: 8,
        seed: 3,
        ..SynthesisOptions::default()
    }
}

fn accepted_by_check(scenario: &Scenario, poses: PoseGrid) {
    let options = reduced(poses);
    let found = synthesize(scenario, &options, 2).unwrap_or_else(|e| panic!("{e}"));
    let best = found
        .grasps
        .first()
        .unwrap_or_else(|| panic!("no grasp: {}", found.tally.why_none()));
    assert!(best.epsilon > 0.0);
    assert!((0.0..=1.0).contains(&best.robustness));
    assert!((0.0..=1.0).contains(&best.reach));
    assert!(best.clearance_m >= 0.005);
    // Ranked by robustness times reach first.
    for pair in found.grasps.windows(2) {
        assert!(pair[0].robustness * pair[0].reach >= pair[1].robustness * pair[1].reach);
    }
    let mut with = scenario.clone();
    with.grasp.object_from_palm = PoseSpec::of(&best.palm.object_from_palm);
    with.grasp.pregrasp = best.pregrasp.clone();
    with.grasp.grasp = best.grasp.clone();
    let model = with.robot_model().unwrap_or_else(|e| panic!("{e}"));
    let object = ObjectModel::load(
        &with.object.mesh,
        &SdfOptions {
            cell_size_m: 0.005,
            margin_m: 0.01,
            ..SdfOptions::default()
        },
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let check_options = GraspCheckOptions::default();
    let check =
        check_grasp(&with, &model, &object, &check_options).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(check.problems(&check_options), Vec::<String>::new());
    // The same seed gives the same grasp.
    let again = synthesize(scenario, &options, 2).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(again.grasps, found.grasps);
}

#[test]
fn the_mug_gets_a_grasp_that_check_accepts() {
    let scenario = Scenario::load(&reference_scenario_path()).unwrap_or_else(|e| panic!("{e}"));
    // Justin's long fingers close on the mug's body from 11-13 cm off it.
    let poses = PoseGrid {
        directions: 32,
        heights: vec![0.55],
        gaps_m: vec![0.11, 0.13],
        ..PoseGrid::default()
    };
    accepted_by_check(&scenario, poses);
}

#[test]
fn the_bottle_gets_a_grasp_that_check_accepts() {
    let scenario = Scenario::load(&second_scenario_path()).unwrap_or_else(|e| panic!("{e}"));
    // The Barrett hand closes on the bottle's body from above its cap.
    let poses = PoseGrid {
        directions: 24,
        rolls: 4,
        heights: vec![0.55, 0.9],
        gaps_m: vec![0.01, 0.03, 0.07, 0.11],
        ..PoseGrid::default()
    };
    accepted_by_check(&scenario, poses);
}

#[test]
fn the_reach_is_found_at_the_nominal_pose_and_not_metres_away() {
    let scenario = Scenario::load(&second_scenario_path()).unwrap_or_else(|e| panic!("{e}"));
    let poses = PoseGrid {
        directions: 24,
        rolls: 4,
        heights: vec![0.9],
        gaps_m: vec![0.03, 0.07],
        ..PoseGrid::default()
    };
    let reach_at = |linear_m| {
        let mut options = reduced(poses.clone());
        options.reach = ReachRobustness {
            draws: 2,
            linear_m,
            angular_rad: 0.0,
            candidates: 1,
        };
        let found = synthesize(&scenario, &options, 1).unwrap_or_else(|e| panic!("{e}"));
        found
            .grasps
            .first()
            .unwrap_or_else(|| panic!("no grasp: {}", found.tally.why_none()))
            .reach
    };
    // Unmoved, the object is where `palpate check` verified the grasp, and
    // the planner reaches it (not at every draw: each plan's IK picks its
    // own arm configuration, and some lie where the roadmap holds no path,
    // as in a trial); moved anywhere in a 10 m ball, nearly always beyond
    // the arm's reach of about a metre, never at these draws.
    assert!(reach_at(0.0) > 0.0);
    assert_eq!(reach_at(10.0), 0.0);
}
