//! A broken scenario or flag makes `palpate trials` fail with a message
//! naming the file and the field (or the flag), exit code 2, before any
//! trial runs: the error comes out of the input checks ([`prepare`], which
//! runs nothing) and no output file is written.
//!
//! The `palpate` binary is not visible to this crate (Cargo sets
//! `CARGO_BIN_EXE_*` only for the binary's own package), so the command is
//! driven through the library function the binary calls; the binary maps
//! `CliError::exit_code` to the process exit code.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use palpate_cli::trials::{TrialsArgs, prepare, run};
use palpate_tests::{reference_table, set, write_scenario};

fn test_dir(name: &str) -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("cli_errors")
        .join(name)
}

/// Runs the command and returns its error message, checking exit code 2,
/// that the input checks alone give the same error, and that nothing was
/// written.
fn failure(args: &TrialsArgs) -> String {
    let error = match run(args, &AtomicBool::new(false)) {
        Ok((table, _)) => panic!("expected an error, got a table:\n{table}"),
        Err(e) => e,
    };
    assert_eq!(error.exit_code(), 2, "{error}");
    let message = error.to_string();
    let early = prepare(args).expect_err("the input checks find the problem");
    assert_eq!(early.to_string(), message);
    if let Some(out) = &args.out {
        assert!(!out.exists(), "{} was written", out.display());
        assert!(!out.with_extension("csv").exists());
        assert!(!out.with_extension("jsonl").exists());
    }
    message
}

fn args_for(table: &toml::Table, name: &str) -> TrialsArgs {
    let dir = test_dir(name);
    let _ = std::fs::remove_dir_all(&dir);
    let scenario = write_scenario(table, &dir, "scenario.toml");
    TrialsArgs {
        out: Some(dir.join("report.json")),
        ..TrialsArgs::for_scenario(scenario)
    }
}

fn assert_names(message: &str, parts: &[&str]) {
    for part in parts {
        assert!(message.contains(part), "`{part}` not in: {message}");
    }
}

#[test]
fn a_missing_scenario_file_is_named() {
    let dir = test_dir("missing");
    let path = dir.join("no_such_scenario.toml");
    let message = failure(&TrialsArgs::for_scenario(&path));
    assert_names(&message, &["no_such_scenario.toml", "cannot read"]);
}

#[test]
fn an_unknown_field_is_named_with_its_file() {
    let mut table = reference_table();
    set(&mut table, "camera", "field_of_view", 1.0);
    let args = args_for(&table, "unknown_field");
    let message = failure(&args);
    assert_names(
        &message,
        &["scenario.toml", "field_of_view", "unknown field"],
    );
}

#[test]
fn a_value_out_of_its_domain_is_named() {
    let mut table = reference_table();
    table.insert("max_iterations".into(), toml::Value::Integer(0));
    let message = failure(&args_for(&table, "bad_value"));
    assert_names(&message, &["scenario.toml", "max_iterations"]);
}

#[test]
fn a_missing_mesh_is_named_with_its_field() {
    let mut table = reference_table();
    set(&mut table, "object", "mesh", "/nonexistent/mug.obj");
    let message = failure(&args_for(&table, "missing_mesh"));
    assert_names(
        &message,
        &["scenario.toml", "object.mesh", "/nonexistent/mug.obj"],
    );
}

#[test]
fn a_malformed_trial_list_is_named() {
    let args = TrialsArgs {
        trials: Some("1,x".into()),
        ..args_for(&reference_table(), "bad_list")
    };
    let message = failure(&args);
    assert_names(&message, &["--trials 1,x", "`x`", "scenario.toml"]);
}

#[test]
fn a_trial_beyond_the_scenario_is_named() {
    let args = TrialsArgs {
        trials: Some("3,13".into()),
        ..args_for(&reference_table(), "out_of_range")
    };
    let message = failure(&args);
    assert_names(&message, &["trial 13", "12 trials", "scenario.toml"]);
}

#[test]
fn an_output_in_a_missing_directory_is_named() {
    let mut args = args_for(&reference_table(), "bad_out");
    let out = test_dir("bad_out").join("no_such_dir/report.json");
    args.out = Some(out);
    let message = failure(&args);
    assert_names(&message, &["--out", "no_such_dir"]);
}

#[test]
fn an_output_that_would_overwrite_the_scenario_is_refused() {
    let mut args = args_for(&reference_table(), "out_is_input");
    let scenario = args.scenario.clone();
    args.out = Some(scenario.clone());
    let before = std::fs::read_to_string(&scenario).expect("the scenario");
    let error = run(&args, &AtomicBool::new(false)).expect_err("refused");
    assert_eq!(error.exit_code(), 2);
    assert_names(&error.to_string(), &["--out", "would overwrite the input"]);
    let after = std::fs::read_to_string(&scenario).expect("the scenario is still there");
    assert_eq!(after, before, "the scenario was overwritten");
}

#[test]
fn a_malformed_shard_is_named() {
    for shard in ["3/3", "a/2", "1"] {
        let args = TrialsArgs {
            shard: Some(shard.into()),
            ..args_for(&reference_table(), "bad_shard")
        };
        let message = failure(&args);
        assert_names(&message, &["--shard", shard]);
    }
}

#[test]
fn resume_without_a_journal_is_named() {
    let args = TrialsArgs {
        resume: true,
        ..args_for(&reference_table(), "no_journal")
    };
    let message = failure(&args);
    assert_names(&message, &["--resume", "report.jsonl"]);
}
