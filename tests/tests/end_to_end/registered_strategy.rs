//! A strategy that palpate does not ship, built from parts in this one
//! file, registered and run like a shipped one: the paper's
//! information-gain cost, with the goal chosen among three plans by the
//! capture model once the belief holds a touch. On the reduced setup
//! (`palpate_tests::reduced_table`) it runs, its record is consistent, its
//! first iteration is ReGrasp+IG's (the same parts before a touch, the
//! same belief and random stream), and where it weighed several plans it
//! executed the one of highest expected success.

use palpate::records::strategy_names::REGRASP_IG;
use palpate::report::StrategyEnd;
use palpate::strategies::{CostTerm, GoalChoice, Registry, StrategySpec};
use palpate::trial::run_trial;
use palpate::world::World;
use palpate_tests::{reduced_table, reference_scenario_path, scenario_from_table};

/// The strategy under test.
const IG_CAPTURE: StrategySpec = StrategySpec {
    name: "regrasp-ig-capture",
    cost: CostTerm::InformationGain,
    before_touch: GoalChoice::MostLikely,
    after_touch: GoalChoice::BestCapture { plans: 3 },
    max_iterations: None,
};

#[test]
fn a_registered_strategy_runs_like_a_shipped_one() {
    let mut registry = Registry::shipped();
    registry
        .register(IG_CAPTURE)
        .unwrap_or_else(|e| panic!("{e}"));
    let mut scenario = scenario_from_table(&reduced_table(2, 3), &reference_scenario_path())
        .unwrap_or_else(|e| panic!("{e}"));
    scenario.strategies = vec![REGRASP_IG.into(), IG_CAPTURE.name.into()];
    let strategies = registry
        .resolve(&scenario)
        .unwrap_or_else(|e| panic!("{e}"));
    // The shipped registry does not know it: the scenario is refused,
    // naming the field.
    let refused = Registry::shipped()
        .resolve(&scenario)
        .expect_err("not shipped");
    assert!(
        refused.to_string().contains("strategies") && refused.to_string().contains(IG_CAPTURE.name),
        "{refused}"
    );
    let world = World::from_scenario(scenario).unwrap_or_else(|e| panic!("{e}"));
    let mut weighed = 0;
    for index in 0..2 {
        let record = run_trial(&world, &strategies, index, 3).unwrap_or_else(|e| panic!("{e}"));
        let ig = record.strategy(REGRASP_IG).expect("ran");
        let mine = record.strategy(IG_CAPTURE.name).expect("ran");
        assert_eq!(mine.success, mine.end == StrategyEnd::Grasped);
        assert!((1..=3).contains(&mine.iteration_count()));
        let first = |s: &palpate::report::StrategyRecord| s.iterations[0].clone().without_timing();
        assert_eq!(first(mine), first(ig), "trial {}", index + 1);
        for it in &mine.iterations {
            assert_eq!(it.candidates.len(), it.scoring.candidate_errors.len());
            assert!(it.candidates.len() <= 3 && it.candidates.len() != 1);
            if it.candidates.is_empty() {
                continue;
            }
            weighed += 1;
            let best = it
                .candidates
                .iter()
                .map(|c| c.expected_success)
                .fold(f64::NEG_INFINITY, f64::max);
            assert!(
                it.candidates
                    .iter()
                    .all(|c| (0.0..=1.0).contains(&c.expected_success))
            );
            let chosen = it.goal_hypothesis.expect("a candidate was executed");
            assert!(
                it.candidates
                    .iter()
                    .any(|c| c.hypothesis == chosen && c.expected_success == best),
                "{:?}",
                it.candidates
            );
        }
    }
    // Seeded: these two trials touch, and two of their later iterations
    // weigh several plans, so the weighing above was exercised.
    assert!(weighed >= 1, "no iteration weighed several plans");
}

#[test]
fn a_strategy_needing_the_capture_model_is_refused_without_one() {
    let mut registry = Registry::shipped();
    registry
        .register(IG_CAPTURE)
        .unwrap_or_else(|e| panic!("{e}"));
    let mut scenario = scenario_from_table(&reduced_table(1, 3), &reference_scenario_path())
        .unwrap_or_else(|e| panic!("{e}"));
    scenario.strategies = vec![IG_CAPTURE.name.into()];
    scenario.capture = None;
    let refused = registry.resolve(&scenario).expect_err("no [capture]");
    assert!(refused.to_string().contains("capture"), "{refused}");
}
