//! One end-to-end trial of each strategy (single, ReGrasp, ReGrasp+IG) on
//! the reduced setup (`palpate_tests::reduced_table`): the records are
//! internally consistent and the same seed gives the same record twice
//! (everything but the plan times, which are wall-clock measurements).

use palpate::report::{StrategyRecord, TrialRecord};
use palpate::trial::run_trial;
use palpate::world::World;
use palpate_tests::{reduced_table, reference_scenario_path, scenario_from_table};

const MAX_ITERATIONS: usize = 3;

/// The record without its wall-clock timings.
fn without_timings(mut record: TrialRecord) -> TrialRecord {
    record.single.plan_secs.clear();
    record.regrasp.plan_secs.clear();
    record.regrasp_ig.plan_secs.clear();
    record
}

fn check_replanning(name: &str, s: &StrategyRecord) {
    assert!(
        (1..=MAX_ITERATIONS).contains(&s.iterations),
        "{name}: {} iterations",
        s.iterations
    );
    assert_eq!(
        s.plan_secs.len(),
        s.iterations,
        "{name}: one plan per iteration"
    );
    assert_eq!(s.iteration_outcomes.len(), s.iterations, "{name}");
    assert!(
        s.plan_secs.iter().all(|t| t.is_finite() && *t >= 0.0),
        "{name}: {:?}",
        s.plan_secs
    );
    assert!(
        s.quality.is_finite() && s.quality >= 0.0,
        "{name}: {}",
        s.quality
    );
    if s.success {
        // A positive Ferrari-Canny epsilon is force closure.
        assert!(s.quality > 0.0, "{name}: success without force closure");
    } else {
        // A strategy ends on success, after the scenario's maximum, or when
        // no hypothesis can be planned to (nothing moved, so nothing new
        // was observed and re-planning would fail the same way).
        let no_plan = s
            .iteration_outcomes
            .last()
            .is_some_and(|o| o.starts_with("no plan"));
        assert!(
            s.iterations == MAX_ITERATIONS || no_plan,
            "{name}: gave up early: {:?}",
            s.iteration_outcomes
        );
    }
}

#[test]
fn one_trial_of_each_strategy_is_consistent_and_deterministic() {
    let table = reduced_table(1, MAX_ITERATIONS);
    let scenario =
        scenario_from_table(&table, &reference_scenario_path()).unwrap_or_else(|e| panic!("{e}"));
    let spec = scenario.trials[0];
    let world = World::from_scenario(scenario).unwrap_or_else(|e| panic!("{e}"));
    let seed = 5;
    let record = run_trial(&world, 0, seed).unwrap_or_else(|e| panic!("{e}"));

    assert_eq!(record.index, 1);
    let injected = record.injected_error;
    assert!(
        (injected.linear_m - spec.linear_m).abs() < 1e-6,
        "{injected:?}"
    );
    assert!(
        (injected.angular - spec.angular).abs() < 1e-6,
        "{injected:?}"
    );
    let initial = record.initial_error;
    assert!(
        initial.linear_m.is_finite() && initial.linear_m >= 0.0,
        "{initial:?}"
    );
    assert!((0.0..=1.0).contains(&initial.angular), "{initial:?}");

    let single = &record.single;
    assert_eq!(single.plan_secs.len(), 1, "a single attempt plans once");
    assert!(single.quality.is_finite() && single.quality >= 0.0);
    if single.success {
        assert!(
            single.quality > 0.0,
            "single: success without force closure"
        );
    }
    check_replanning("regrasp", &record.regrasp);
    check_replanning("regrasp_ig", &record.regrasp_ig);

    let again = run_trial(&world, 0, seed).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(without_timings(again), without_timings(record));
}
