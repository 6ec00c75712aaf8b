//! The withdrawal is executed on the testbed (docs/information.md,
//! "Withdraw policies"): with `withdraw = "start"` every re-planned iteration ends
//! with the robot driven back to the start, with `retreat` it stops part of
//! the way and the next reach is planned and executed from there. Both on
//! one trial of the reduced setup (`palpate_tests::reduced_table`). With
//! `retarget` a failed grasp's hand stays at the pre-grasp, and the next
//! reach starts there or after a withdrawal to the start (trials 12 and 2,
//! as `palpate trials` runs them).

use palpate::records::WithdrawPolicy;
use palpate::report::{IterationOutcome, StrategyRecord, WithdrawalRecord};
use palpate::trial::{initial_belief, run_strategy, run_trial};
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
        palpate::strategies::Registry::shipped()
            .get("regrasp")
            .copied()
            .expect("shipped"),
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

/// ReGrasp's run, under `retarget`, on trial `number` (1-based) of the
/// reduced setup as `palpate trials` runs it.
fn regrasp_retargeting(number: usize) -> (StrategyRecord, Vec<f64>) {
    let mut table = reduced_table(number, MAX_ITERATIONS);
    table.insert("withdraw".into(), toml::Value::String("retarget".into()));
    table.insert(
        "strategies".into(),
        toml::Value::Array(vec![toml::Value::String("regrasp".into())]),
    );
    let scenario =
        scenario_from_table(&table, &reference_scenario_path()).unwrap_or_else(|e| panic!("{e}"));
    let seed = scenario.seed;
    let world = World::from_scenario(scenario).unwrap_or_else(|e| panic!("{e}"));
    let mut record = run_trial(
        &world,
        &palpate_tests::scenario_strategies(world.scenario()),
        number - 1,
        seed,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    (record.strategies.remove(0), world.start().to_vec())
}

/// What the `retarget` policy promises, iteration by iteration: after a
/// failed grasp the robot stays with the hand open, and the next iteration
/// either plans from there or first withdraws to the start; after a touch
/// on the approach it withdraws to the start at once.
fn check_retarget(record: &StrategyRecord, start: &[f64]) -> (usize, usize) {
    let (mut stayed, mut withdrew) = (0, 0);
    for (k, it) in record.iterations.iter().enumerate().skip(1) {
        let before = &record.iterations[k - 1];
        let failed_grasp = matches!(
            before.outcome,
            IterationOutcome::Grasped { success: false, .. }
        );
        let stay = before
            .withdrawal
            .as_ref()
            .expect("a re-planned iteration withdrew");
        assert_eq!(stay.policy, WithdrawPolicy::Retarget);
        let Some(retarget) = &it.retarget else {
            assert!(
                !failed_grasp,
                "iteration {k} follows a failed grasp: {it:?}"
            );
            assert!(distance(&stay.end_configuration, start) <= ARRIVAL_TOLERANCE_RAD);
            continue;
        };
        assert!(failed_grasp, "iteration {k}: {:?}", before.outcome);
        assert!(distance(&stay.end_configuration, start) > 0.05, "{stay:?}");
        if retarget.retargeted {
            assert!(retarget.goal_moved_m < 0.035, "{retarget:?}");
            assert!(retarget.withdrawal.is_none());
            // Executed from where the hand stayed (the testbed refuses a
            // trajectory more than 0.05 rad from the robot).
            assert!(it.plan.is_some(), "{:?}", it.outcome);
            stayed += 1;
        } else {
            let back = retarget.withdrawal.as_ref().expect("withdrew first");
            assert!(back.executed_secs > 0.0, "{back:?}");
            assert!(distance(&back.end_configuration, start) <= ARRIVAL_TOLERANCE_RAD);
            withdrew += 1;
        }
    }
    (stayed, withdrew)
}

#[test]
fn retarget_plans_from_the_pregrasp_when_the_goal_moved_little() {
    let (record, start) = regrasp_retargeting(12);
    assert!(record.success, "{record:?}");
    assert_eq!(check_retarget(&record, &start), (1, 0), "{record:?}");
}

#[test]
fn retarget_withdraws_first_when_the_goal_moved_beyond_the_cage() {
    let (record, start) = regrasp_retargeting(2);
    assert_eq!(check_retarget(&record, &start), (0, 1), "{record:?}");
}
