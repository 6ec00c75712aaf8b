//! `palpate trials --out FILE` on the reduced setup: the JSON it writes has
//! the documented shape (schema version, typed records), parses back into
//! the report that printed the table (the table re-printed from the file is
//! the table printed), and re-serialises to the same text; the CSV beside it
//! has one row per trial and strategy and matches the report; the journal
//! holds every trial. The trials, run in parallel by the command, give the
//! records that running each alone gives (timings aside): results do not
//! depend on scheduling.
//!
//! Driven through the library function the binary calls (the binary is not
//! visible to this crate, see `cli_errors.rs`).

use std::path::Path;
use std::sync::atomic::AtomicBool;

use palpate::report::{SCHEMA_VERSION, TrialRecord, TrialsReport};
use palpate::trial::run_trial;
use palpate::world::World;
use palpate_cli::Outcome;
use palpate_cli::trials::{TrialsArgs, run};
use palpate_tests::{reduced_table, scenario_from_table, write_scenario};

#[test]
fn the_json_report_round_trips_through_out() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli_out");
    let _ = std::fs::remove_dir_all(&dir);
    let scenario_table = reduced_table(3, 2);
    let scenario = write_scenario(&scenario_table, &dir, "reduced.toml");
    let json_path = dir.join("report.json");
    // A leftover report of an earlier run must not survive the new one.
    std::fs::write(dir.join("report.csv"), "stale").expect("write");
    let args = TrialsArgs {
        trials: Some("3,2".into()),
        seed: Some(11),
        out: Some(json_path.clone()),
        ..TrialsArgs::for_scenario(&scenario)
    };
    let (table, outcome) = run(&args, &AtomicBool::new(false)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(outcome, Outcome::Ok);

    let text = std::fs::read_to_string(&json_path).expect("the JSON was written");
    let report: TrialsReport = serde_json::from_str(&text).expect("the JSON is a report");
    assert_eq!(report.to_table(), table);
    assert_eq!(
        serde_json::to_string_pretty(&report).expect("serialises"),
        text.trim_end()
    );
    assert_eq!(report.seed, 11);
    assert!(report.complete);
    assert_eq!(report.selection, [2, 3]);
    let indices: Vec<usize> = report.trials.iter().map(|t| t.index).collect();
    assert_eq!(indices, [2, 3], "in trial order");

    // The documented shape, as a reader without palpate's types sees it.
    let value: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    assert_eq!(value["schema_version"], SCHEMA_VERSION);
    for key in [
        "scenario",
        "scenario_fingerprint",
        "seed",
        "strategies",
        "trials",
        "summary",
        "timing",
    ] {
        assert!(value.get(key).is_some(), "no `{key}` in {text}");
    }
    let trial = &value["trials"][0];
    for pointer in [
        "/index",
        "/seed",
        "/injected_error/linear_m",
        "/setup/kind",
        "/setup/initial_error/linear_m",
        "/setup/belief/ess",
        "/strategies/0/strategy",
        "/strategies/0/success",
        "/strategies/0/end",
        "/strategies/1/iterations/0/outcome/kind",
        "/strategies/1/iterations/0/plan_secs",
        "/strategies/1/iterations/0/scoring/goal_error/linear_m",
        "/strategies/2/quality",
    ] {
        assert!(trial.pointer(pointer).is_some(), "no {pointer} in {trial}");
    }
    let summary = &value["summary"];
    for pointer in [
        "/nominal_quality/mean",
        "/strategies/1/success_interval/lo",
        "/strategies/1/iterations_successful/hi",
        "/comparisons/2/paired/mcnemar_p",
        "/success_by_initial_error/bins",
    ] {
        assert!(
            summary.pointer(pointer).is_some(),
            "no {pointer} in {summary}"
        );
    }

    let csv = std::fs::read_to_string(dir.join("report.csv")).expect("the CSV was written");
    assert_eq!(csv, report.to_csv().expect("CSV"));
    let strategies = report.strategies.len();
    assert_eq!(
        csv.lines().count(),
        1 + 2 * strategies,
        "header and a row per strategy and trial:\n{csv}"
    );
    assert!(csv.lines().nth(1).is_some_and(|l| l.starts_with("2,")));

    let journal = std::fs::read_to_string(dir.join("report.jsonl")).expect("the journal");
    let journaled: Vec<TrialRecord> = journal
        .lines()
        .skip(1)
        .map(|l| serde_json::from_str(l).expect("a record per line"))
        .collect();
    assert_eq!(journaled.len(), 2);
    for record in &journaled {
        assert!(report.trials.contains(record), "journal and report differ");
    }

    let world = World::from_scenario(
        scenario_from_table(&scenario_table, &scenario).unwrap_or_else(|e| panic!("{e}")),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    for record in report.trials {
        let alone = run_trial(
            &world,
            &palpate_tests::scenario_strategies(world.scenario()),
            record.index - 1,
            11,
        )
        .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(alone.without_timings(), record.without_timings());
    }
}
