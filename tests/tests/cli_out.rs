//! `palpate trials --out FILE` on the reduced setup: the JSON it writes has
//! the documented shape, parses back into the report that printed the
//! table (the table re-printed from the file is the table printed), and
//! re-serialises to the same text; the CSV beside it has one line per
//! trial and matches the report. The trials, run in parallel by the
//! command, give the records that running each alone gives (timings
//! aside): results do not depend on scheduling.
//!
//! Driven through the library function the binary calls (the binary is not
//! visible to this crate, see `cli_errors.rs`).

use std::path::Path;

use palpate::cli::Outcome;
use palpate::cli::trials::{TrialsArgs, run};
use palpate::report::{TrialRecord, TrialsReport};
use palpate::trial::run_trial;
use palpate::world::World;
use palpate_tests::{reduced_table, scenario_from_table, write_scenario};

/// The record without its wall-clock timings.
fn without_timings(mut record: TrialRecord) -> TrialRecord {
    record.single.plan_secs.clear();
    record.regrasp.plan_secs.clear();
    record.regrasp_ig.plan_secs.clear();
    record
}

#[test]
fn the_json_report_round_trips_through_out() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli_out");
    let _ = std::fs::remove_dir_all(&dir);
    let scenario_table = reduced_table(3, 2);
    let scenario = write_scenario(&scenario_table, &dir, "reduced.toml");
    let json_path = dir.join("report.json");
    let args = TrialsArgs {
        trials: Some("3,2".into()),
        seed: Some(11),
        out: Some(json_path.clone()),
        ..TrialsArgs::for_scenario(&scenario)
    };
    let (table, outcome) = run(&args).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(outcome, Outcome::Ok);

    let text = std::fs::read_to_string(&json_path).expect("the JSON was written");
    let report: TrialsReport = serde_json::from_str(&text).expect("the JSON is a report");
    assert_eq!(report.to_table(), table);
    assert_eq!(
        serde_json::to_string_pretty(&report).expect("serialises"),
        text.trim_end()
    );
    assert_eq!(report.seed, 11);
    let indices: Vec<usize> = report.trials.iter().map(|t| t.index).collect();
    assert_eq!(indices, [2, 3], "in trial order");

    // The documented shape, as a reader without palpate's types sees it.
    let value: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    for key in ["scenario", "seed", "trials", "summary"] {
        assert!(value.get(key).is_some(), "no `{key}` in {text}");
    }
    let trial = &value["trials"][0];
    for pointer in [
        "/index",
        "/initial_error/linear_m",
        "/initial_error/angular",
        "/single/success",
        "/single/quality",
        "/regrasp/success",
        "/regrasp/iterations",
        "/regrasp/quality",
        "/regrasp/plan_secs",
        "/regrasp_ig/success",
        "/regrasp_ig/iterations",
        "/regrasp_ig/quality",
        "/regrasp_ig/plan_secs",
    ] {
        assert!(trial.pointer(pointer).is_some(), "no {pointer} in {trial}");
    }

    let csv = std::fs::read_to_string(dir.join("report.csv")).expect("the CSV was written");
    assert_eq!(csv, report.to_csv());
    assert_eq!(csv.lines().count(), 3, "header and two trials:\n{csv}");
    assert!(csv.lines().nth(1).is_some_and(|l| l.starts_with("2,")));

    let world = World::from_scenario(
        scenario_from_table(&scenario_table, &scenario).unwrap_or_else(|e| panic!("{e}")),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    for record in report.trials {
        let alone = run_trial(&world, record.index - 1, 11).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(without_timings(alone), without_timings(record));
    }
}
