//! The withdrawal is executed on the testbed (issue 10, "withdraw
//! policies"): with `withdraw = "start"` every re-planned iteration ends
//! with the robot driven back to the start, with `retreat` it stops part of
//! the way and the next reach is planned and executed from there. Both on
//! one trial of the reduced setup (`palpate_tests::reduced_table`).

use palpate::report::{StrategyRecord, WithdrawalRecord};
use palpate::scenario::WithdrawPolicy;
use palpate::trial::{Strategy, initial_belief, run_strategy};
use palpate::withdraw::ARRIVAL_TOLERANCE_RAD;
use palpate::world::World;
use palpate_geometry::rng::{derive_seed, seeded_rng};
use palpate_tests::{reduced_table, reference_scenario_path, scenario_from_table};

const MAX_ITERATIONS: usize = 3;

/// ReGrasp's run on trial 1 of the reduced setup with `policy`, and the
/// scenario's start configuration.
fn regrasp(policy: &str) -> (StrategyRecord, Vec<f64>) {
    let mut table = reduced_table(1, MAX_ITERATIONS);
    table.insert("withdraw".into(), toml::Value::String(policy.into()));
    let scenario =
        scenario_from_table(&table, &reference_scenario_path()).unwrap_or_else(|e| panic!("{e}"));
    let world = World::from_scenario(scenario).unwrap_or_else(|e| panic!("{e}"));
    let testbed = world.new_testbed().unwrap_or_else(|e| panic!("{e}"));
    let mut rng = seeded_rng(derive_seed(11, 0));
    let (belief, _) =
        initial_belief(&world, &testbed, 0, &mut rng).unwrap_or_else(|f| panic!("{f:?}"));
    let record = run_strategy(
        &world,
        belief,
        Strategy::ReGrasp,
        derive_seed(11, 1),
        &testbed.true_object_pose(),
    );
    (record, world.start().to_vec())
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The withdrawals of the iterations that were followed by another.
fn replanned(record: &StrategyRecord) -> Vec<&WithdrawalRecord> {
    let n = record.iterations.len();
    record.iterations[..n - 1]
        .iter()
        .map(|it| {
            it.withdrawal
                .as_ref()
                .expect("a re-planned iteration withdrew")
        })
        .collect()
}

#[test]
fn start_drives_the_robot_back_to_the_start() {
    let (record, start) = regrasp("start");
    let withdrawals = replanned(&record);
    assert!(!withdrawals.is_empty(), "the trial re-plans: {record:?}");
    for w in &withdrawals {
        assert_eq!(w.policy, WithdrawPolicy::Start);
        assert!(!w.teleported, "{w:?}");
        assert!(w.executed_secs > 0.0, "{w:?}");
        let d = distance(&w.end_configuration, &start);
        assert!(d <= ARRIVAL_TOLERANCE_RAD, "{d} rad from the start");
    }
    // The simulated time holds every approach and withdrawal.
    let motion: f64 = record
        .iterations
        .iter()
        .filter_map(|it| it.plan.map(|p| p.executed_secs))
        .chain(withdrawals.iter().map(|w| w.executed_secs))
        .sum();
    assert!(
        record.simulated_secs >= motion,
        "{} < {motion}",
        record.simulated_secs
    );
}

#[test]
fn retreat_plans_the_next_reach_from_where_it_stopped() {
    let (record, start) = regrasp("retreat");
    let withdrawals = replanned(&record);
    assert!(!withdrawals.is_empty(), "the trial re-plans: {record:?}");
    for (k, w) in withdrawals.iter().enumerate() {
        assert_eq!(w.policy, WithdrawPolicy::Retreat);
        assert!(w.executed_secs > 0.0, "{w:?}");
        let d = distance(&w.end_configuration, &start);
        assert!(d > 0.05, "retreat {k} ended {d} rad from the start");
        // The testbed refuses a trajectory starting more than 0.05 rad from
        // the robot: the next plan ran, so it started where the robot was.
        let next = &record.iterations[k + 1];
        assert!(next.plan.is_some(), "{:?}", next.outcome);
    }
}
