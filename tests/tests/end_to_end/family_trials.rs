//! One trial of every shipped strategy on each scenario of the object
//! family (`scenarios/family/*.toml`, docs/objects.md), on the reduced
//! setup (`palpate_tests::reduced_table_of`, at most two iterations): each
//! object's scenario runs end to end, and its records are consistent.
//! The scenarios are split into four shares, one test each, so that the
//! runner spreads them over the cores.

use palpate::report::Setup;
use palpate::strategies::Registry;
use palpate::trial::run_trial;
use palpate::world::World;
use palpate_tests::{
    assert_every_strategy_ran, family_scenario_files, reduced_table_of, scenario_from_table, set,
};

const SHARES: usize = 4;

/// Runs one reduced trial of every shipped strategy on the family
/// scenarios at positions `share`, `share + SHARES`, ...
fn run_share(share: usize) {
    let files = family_scenario_files().expect("scenarios/family/ is readable");
    assert!(!files.is_empty());
    let registry = Registry::shipped();
    let expected: Vec<&str> = registry.names().collect();
    for path in files.iter().skip(share).step_by(SHARES) {
        let name = path.display();
        let mut table = reduced_table_of(path, 1, 2);
        set(&mut table, "study", "count", 1);
        let mut scenario = scenario_from_table(&table, path).unwrap_or_else(|e| panic!("{e}"));
        scenario.strategies = expected.iter().map(|s| (*s).to_owned()).collect();
        let strategies = registry
            .resolve(&scenario)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let world = World::from_scenario(scenario).unwrap_or_else(|e| panic!("{name}: {e}"));
        let record =
            run_trial(&world, &strategies, 0, 11).unwrap_or_else(|e| panic!("{name}: {e}"));
        let Setup::Fitted { cloud_points, .. } = record.setup else {
            panic!("{name}: setup failed: {:?}", record.setup);
        };
        assert!(cloud_points > 0, "{name}");
        assert_every_strategy_ran(&record, &expected, 2, &name.to_string());
        for s in &record.strategies {
            // `single` is one attempt by definition.
            if s.strategy == "single" {
                assert_eq!(s.iteration_count(), 1, "{name}");
            }
            assert!(
                s.failure().is_none(),
                "{name} {}: {:?}",
                s.strategy,
                s.failure()
            );
        }
    }
}

#[test]
fn family_share_0_runs_every_strategy() {
    run_share(0);
}

#[test]
fn family_share_1_runs_every_strategy() {
    run_share(1);
}

#[test]
fn family_share_2_runs_every_strategy() {
    run_share(2);
}

#[test]
fn family_share_3_runs_every_strategy() {
    run_share(3);
}
