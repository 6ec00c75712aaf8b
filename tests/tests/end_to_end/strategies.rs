//! One end-to-end trial of each shipped strategy (single, ReGrasp,
//! ReGrasp+IG and ReGrasp+TR beyond the paper) on the reduced setup
//! (`palpate_tests::reduced_table`): the typed records are internally
//! consistent and the same seed gives the same record twice (everything
//! but the plan times, which are wall-clock measurements).

use palpate::report::{IterationOutcome, Setup, StrategyEnd, StrategyRecord, TrialRecord};
use palpate::strategies::Registry;
use palpate::trial::run_trial;
use palpate::world::World;
use palpate_tests::{reduced_table, reference_scenario_path, scenario_from_table};

const MAX_ITERATIONS: usize = 3;

fn check_run(s: &StrategyRecord, max_iterations: usize) {
    let name = &s.strategy;
    let n = s.iteration_count();
    assert!((1..=max_iterations).contains(&n), "{name}: {n} iterations");
    assert!(
        s.plan_secs().iter().all(|t| t.is_finite() && *t >= 0.0),
        "{name}: {:?}",
        s.plan_secs()
    );
    assert!(
        s.quality.is_finite() && s.quality >= 0.0,
        "{name}: {}",
        s.quality
    );
    assert_eq!(s.success, s.end == StrategyEnd::Grasped, "{name}");
    // Every iteration but the last re-planned after an unexpected
    // observation: a touch on the approach or a grasp that did not hold.
    for it in &s.iterations[..n - 1] {
        match &it.outcome {
            IterationOutcome::ContactOnApproach { .. } => {}
            IterationOutcome::Grasped { success, .. } => assert!(!success, "{name}"),
            other => panic!("{name}: re-planned after {other:?}"),
        }
        assert!(
            it.plan.is_some(),
            "{name}: an executed iteration has a plan"
        );
    }
    let last = &s.iterations[n - 1];
    match (s.end, &last.outcome) {
        (
            StrategyEnd::Grasped,
            IterationOutcome::Grasped {
                success, quality, ..
            },
        ) => {
            assert!(
                *success && *quality > 0.0,
                "{name}: success without force closure"
            );
        }
        (StrategyEnd::NoPlan, IterationOutcome::NoPlan) => {
            assert!(
                !last.refusals.is_empty(),
                "{name}: no plan without a refusal"
            );
        }
        (StrategyEnd::OutOfIterations, _) => assert_eq!(n, max_iterations, "{name}"),
        (end, outcome) => panic!("{name}: ended {end:?} after {outcome:?}"),
    }
    for it in &s.iterations {
        let e = it
            .scoring
            .goal_error
            .expect("an iteration that planned has a goal");
        assert!(
            e.linear_m.is_finite() && (0.0..=1.0).contains(&e.angular),
            "{e:?}"
        );
        if let Some(spread) = it.scoring.belief_after {
            assert!(it.update.is_some(), "{name}: a spread without an update");
            assert!(spread.mass_within_1cm <= spread.mass_within_2cm + 1e-12);
            assert!((0.0..=1.0 + 1e-9).contains(&spread.mass_within_2cm));
        }
    }
}

#[test]
fn one_trial_of_each_strategy_is_consistent_and_deterministic() {
    let table = reduced_table(1, MAX_ITERATIONS);
    let mut scenario =
        scenario_from_table(&table, &reference_scenario_path()).unwrap_or_else(|e| panic!("{e}"));
    // Every shipped strategy.
    let registry = Registry::shipped();
    scenario.strategies = registry.names().map(str::to_owned).collect();
    let strategies = registry
        .resolve(&scenario)
        .unwrap_or_else(|e| panic!("{e}"));
    let spec = scenario.trials[0];
    let world = World::from_scenario(scenario).unwrap_or_else(|e| panic!("{e}"));
    let seed = 5;
    let record: TrialRecord =
        run_trial(&world, &strategies, 0, seed).unwrap_or_else(|e| panic!("{e}"));

    assert_eq!(record.index, 1);
    assert_eq!(record.seed, spec.seed);
    assert!((record.injected_error.linear_m - spec.linear_m).abs() < 1e-12);
    assert!((record.injected_error.angular - spec.angular).abs() < 1e-12);
    let Setup::Fitted {
        initial_error,
        cloud_points,
        belief,
    } = record.setup
    else {
        panic!("setup failed: {:?}", record.setup);
    };
    assert!(cloud_points > 0);
    assert!(initial_error.linear_m.is_finite() && initial_error.linear_m >= 0.0);
    assert!((0.0..=1.0).contains(&initial_error.angular));
    assert!(belief.ess > 1.0 && belief.translation_std_m.iter().all(|s| *s > 0.0));

    let names: Vec<&str> = record
        .strategies
        .iter()
        .map(|s| s.strategy.as_str())
        .collect();
    let expected: Vec<&str> = registry.names().collect();
    assert_eq!(names, expected);
    let single = record.strategy("single").expect("single ran");
    check_run(single, 1);
    check_run(record.strategy("regrasp").expect("ran"), MAX_ITERATIONS);
    check_run(record.strategy("regrasp-ig").expect("ran"), MAX_ITERATIONS);
    check_run(record.strategy("regrasp-tr").expect("ran"), MAX_ITERATIONS);
    // regrasp-tr plans once per iteration and records the touch probability
    // its plan predicts; no other strategy does. Its first goal is p1, as
    // ReGrasp's, unless p1 was refused.
    let tr = record.strategy("regrasp-tr").expect("ran");
    let first = &tr.iterations[0];
    if first.refusals.is_empty() {
        assert_eq!(first.goal_hypothesis, Some(1));
    }
    for s in &record.strategies {
        for plan in s.iterations.iter().filter_map(|it| it.plan.as_ref()) {
            let rise = plan.touch_rise;
            if s.strategy == "regrasp-tr" {
                let rise = rise.expect("regrasp-tr records its plan's touch rise");
                assert!(rise.is_finite() && rise >= 0.0, "{rise}");
            } else {
                assert_eq!(rise, None, "{}", s.strategy);
            }
        }
    }
    // No shipped strategy weighs several plans (regrasp-tr makes one plan
    // per iteration): no candidates are recorded.
    for s in &record.strategies {
        for it in &s.iterations {
            assert!(it.candidates.is_empty(), "{}", s.strategy);
            assert!(it.scoring.candidate_errors.is_empty(), "{}", s.strategy);
        }
    }
    // The single attempt is ReGrasp's first iteration.
    let regrasp = record.strategy("regrasp").expect("ran");
    assert_eq!(
        single.iterations[0].clone().without_timing(),
        regrasp.iterations[0].clone().without_timing()
    );

    let again = run_trial(&world, &strategies, 0, seed).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(again.without_timings(), record.clone().without_timings());

    // A scenario naming strategies without ReGrasp runs each alone, and its
    // record is the one it has among all: every strategy starts from the
    // same belief and random stream. Among all, the single attempt's record
    // was taken from ReGrasp's run; alone, single runs on its own testbed,
    // and the two agree (end, quality and simulated time included).
    let mut scenario = world.scenario().clone();
    scenario.strategies = vec!["single".into(), "regrasp-tr".into()];
    let strategies = registry
        .resolve(&scenario)
        .unwrap_or_else(|e| panic!("{e}"));
    let world = World::from_scenario(scenario).unwrap_or_else(|e| panic!("{e}"));
    let alone = run_trial(&world, &strategies, 0, seed).unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<&str> = alone
        .strategies
        .iter()
        .map(|s| s.strategy.as_str())
        .collect();
    assert_eq!(names, ["single", "regrasp-tr"]);
    let among_all = record.without_timings();
    let alone = alone.without_timings();
    for (i, name) in ["single", "regrasp-tr"].iter().enumerate() {
        assert_eq!(
            alone.strategies[i],
            *among_all.strategy(name).expect("ran"),
            "{name}"
        );
    }
}
