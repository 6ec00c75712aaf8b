//! Studies through the library the binary calls, on the reduced setup:
//! three shards merged give the report one process gives (timings aside);
//! merge refuses shards that do not belong together; a failed final write
//! still returns the table, the journal keeping the records.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use palpate::report::TrialsReport;
use palpate::study::OutputFiles;
use palpate_cli::Outcome;
use palpate_cli::merge::{MergeArgs, merge};
use palpate_cli::trials::{TrialsArgs, execute, prepare, run};
use palpate_tests::{reduced_table, write_scenario};

fn test_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("studies")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("test dir");
    dir
}

fn read(path: &Path) -> TrialsReport {
    serde_json::from_str(&std::fs::read_to_string(path).expect("written")).expect("a report")
}

#[test]
fn three_shards_merge_into_the_single_run() {
    let dir = test_dir("shards");
    let scenario = write_scenario(&reduced_table(3, 2), &dir, "reduced.toml");
    let args = |out: &str, shard: Option<&str>| TrialsArgs {
        seed: Some(3),
        shard: shard.map(str::to_owned),
        out: Some(dir.join(out)),
        ..TrialsArgs::for_scenario(&scenario)
    };
    let stop = AtomicBool::new(false);
    run(&args("whole.json", None), &stop).unwrap_or_else(|e| panic!("{e}"));
    let mut shards = Vec::new();
    for i in 0..3 {
        let name = format!("shard{i}.json");
        run(&args(&name, Some(&format!("{i}/3"))), &stop).unwrap_or_else(|e| panic!("{e}"));
        let shard = read(&dir.join(&name));
        assert_eq!(shard.trials.len(), 1, "shard {i}");
        assert_eq!(shard.trials[0].index, i + 1, "round robin");
        shards.push(dir.join(name));
    }
    // Shards given in any order.
    shards.reverse();
    let merged = merge(&shards).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        merged.without_timings(),
        read(&dir.join("whole.json")).without_timings()
    );

    // Through the command, with --out.
    let (table, outcome) = palpate_cli::merge::run(&MergeArgs {
        out: Some(dir.join("merged.json")),
        shards: shards.clone(),
    })
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(outcome, Outcome::Ok);
    assert!(table.contains("ReGrasp+IG"));
    assert!(dir.join("merged.csv").is_file());

    // A missing shard, a shard twice, another seed: refused, naming why.
    let missing = merge(&shards[..2]).expect_err("a shard is missing");
    assert!(missing.to_string().contains("is missing"), "{missing}");
    let twice = merge(&[shards[0].clone(), shards[0].clone(), shards[1].clone()])
        .expect_err("a shard twice");
    assert!(twice.to_string().contains("as is"), "{twice}");
    let mut other = read(&shards[0]);
    other.seed += 1;
    let other_path = dir.join("other.json");
    std::fs::write(&other_path, serde_json::to_string(&other).expect("json")).expect("write");
    let err = merge(&[other_path, shards[1].clone(), shards[2].clone()]).expect_err("another seed");
    assert!(err.to_string().contains("another seed"), "{err}");
}

#[test]
fn a_failed_final_write_keeps_the_table_and_the_journal() {
    let dir = test_dir("failed_write");
    let scenario = write_scenario(&reduced_table(1, 1), &dir, "reduced.toml");
    let mut prepared = prepare(&TrialsArgs {
        out: Some(dir.join("r.json")),
        ..TrialsArgs::for_scenario(&scenario)
    })
    .unwrap_or_else(|e| panic!("{e}"));
    // The CSV's directory disappears while the trials run.
    let gone = dir.join("gone");
    prepared.out = Some(OutputFiles {
        csv: gone.join("r.csv"),
        ..prepared.out.expect("--out was given")
    });
    let executed = execute(prepared, &AtomicBool::new(false)).unwrap_or_else(|e| panic!("{e}"));
    let error = executed.write_error.expect("the CSV could not be written");
    assert!(error.contains("r.csv"), "{error}");
    assert_eq!(executed.report.trials.len(), 1);
    assert!(executed.report.to_table().contains("ReGrasp"));
    let journal = std::fs::read_to_string(dir.join("r.jsonl")).expect("the journal");
    assert_eq!(journal.lines().count(), 2, "header and the trial");
}
