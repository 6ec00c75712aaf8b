//! Values that parse but mean nothing (a value accepted silently, or one
//! that would abort a run): each is an error naming the file and the field, from
//! `palpate check` (exit 1, every problem listed) and from `palpate trials`
//! (exit 2, before any trial runs), never an abort or a silent run.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use palpate::scenario::{PackagePath, ScenarioOverride};
use palpate_cli::Outcome;
use palpate_cli::trials::{TrialsArgs, run};
use palpate_tests::{reference_table, set, write_scenario};

fn scenario_in(name: &str, table: &toml::Table) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("bad_values")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    write_scenario(table, &dir, "scenario.toml")
}

fn overrides(sets: &[&str]) -> Vec<ScenarioOverride> {
    sets.iter()
        .map(|s| s.parse().expect("a well-formed --set"))
        .collect()
}

/// `palpate check`'s report, which must find problems (exit 1).
fn check_problems(path: &Path, sets: &[&str]) -> String {
    let (report, outcome) =
        palpate_cli::check::run(path, &overrides(sets), &PackagePath::default())
            .expect("check runs");
    assert_eq!(outcome, Outcome::ProblemsFound, "{report}");
    report
}

/// `palpate trials`' error, which must be bad input (exit 2).
fn trials_error(path: &Path, sets: &[&str]) -> String {
    let args = TrialsArgs {
        overrides: overrides(sets),
        ..TrialsArgs::for_scenario(path.to_path_buf())
    };
    match run(&args, &AtomicBool::new(false)) {
        Ok((table, _)) => panic!("expected an error, got a table:\n{table}"),
        Err(e) => {
            assert_eq!(e.exit_code(), 2, "{e}");
            e.to_string()
        }
    }
}

fn assert_names(message: &str, parts: &[&str]) {
    for part in parts {
        assert!(message.contains(part), "`{part}` not in: {message}");
    }
}

/// Both commands reject the reference scenario with `sets`, naming `parts`.
fn rejected_everywhere(name: &str, sets: &[&str], parts: &[&str]) {
    let path = scenario_in(name, &reference_table());
    assert_names(&check_problems(&path, sets), parts);
    assert_names(&trials_error(&path, sets), parts);
}

#[test]
fn two_hundred_million_particles_is_a_stated_limit_not_an_abort() {
    rejected_everywhere(
        "particles_2e8",
        &["belief.particles=200000000"],
        &["belief", "particles", "at most 1000000"],
    );
}

#[test]
fn particles_written_as_1e12_is_an_error() {
    let path = scenario_in("particles_1e12", &reference_table());
    let message = check_problems(&path, &["belief.particles=1e12"]);
    assert_names(&message, &["belief.particles"]);
    assert_names(
        &trials_error(&path, &["belief.particles=1e12"]),
        &["belief.particles"],
    );
}

#[test]
fn more_hypotheses_than_particles_is_an_error() {
    rejected_everywhere(
        "hypotheses",
        &["belief.particles=4", "belief.hypotheses=5"],
        &["belief", "hypotheses", "at most `particles`"],
    );
}

#[test]
fn zero_lambda_is_an_error() {
    rejected_everywhere(
        "lambda",
        &["observation.lambda=0"],
        &["observation", "lambda", "> 0"],
    );
}

#[test]
fn a_trial_error_of_a_thousand_kilometres_is_an_error() {
    let mut table = reference_table();
    let Some(toml::Value::Array(trials)) = table.get_mut("trials") else {
        panic!("the reference has [[trials]] rows");
    };
    trials[0]
        .as_table_mut()
        .expect("a trial row")
        .insert("linear_m".into(), toml::Value::Float(1e6));
    let path = scenario_in("linear_error", &table);
    assert_names(
        &check_problems(&path, &[]),
        &["trials[0].linear_m", "[0, 1] m"],
    );
    assert_names(&trials_error(&path, &[]), &["trials[0].linear_m"]);
}

#[test]
fn a_study_error_beyond_a_metre_is_an_error() {
    let path = scenario_in("study_error", &reference_table());
    let study = "study={ count = 2, seed = 1, linear_m = { min = 0.0, max = 5.0 }, \
                 angular = { min = 0.0, max = 0.01 } }";
    assert_names(&check_problems(&path, &[study]), &["study.linear_m.max"]);
}

#[test]
fn a_camera_that_cannot_see_the_object_fails_check_and_setup() {
    // Looking straight up from below the table top, away from the mug.
    let mut table = reference_table();
    let mut pose = toml::Table::new();
    pose.insert(
        "xyz".into(),
        toml::Value::try_from([0.9, -1.0, 1.2]).unwrap(),
    );
    pose.insert(
        "rpy".into(),
        toml::Value::try_from([0.0, 0.0, 0.0]).unwrap(),
    );
    set(&mut table, "camera", "world_from_camera", pose);
    let path = scenario_in("blind_camera", &table);
    let parts = ["camera.world_from_camera", "does not see the object"];
    assert_names(&check_problems(&path, &[]), &parts);
    assert_names(&trials_error(&path, &[]), &parts);
}

#[test]
fn an_object_sunk_into_the_table_is_named_as_such() {
    let mut table = reference_table();
    let mut pose = toml::Table::new();
    pose.insert(
        "xyz".into(),
        toml::Value::try_from([0.6, -0.2, 0.70]).unwrap(),
    );
    pose.insert(
        "rpy".into(),
        toml::Value::try_from([0.0, 0.0, 0.0]).unwrap(),
    );
    set(&mut table, "object", "world_from_object", pose);
    let path = scenario_in("sunk", &table);
    let parts = ["object.world_from_object", "sunk into the table"];
    assert_names(&check_problems(&path, &[]), &parts);
    assert_names(&trials_error(&path, &[]), &parts);
}

#[test]
fn check_lists_every_value_problem_not_only_the_first() {
    let path = scenario_in("many", &reference_table());
    let report = check_problems(
        &path,
        &[
            "max_iterations=0",
            "camera.fx=-1",
            "observation.lambda=0",
            "belief.particles=200000000",
        ],
    );
    let problems = report.lines().filter(|l| l.starts_with("problem:")).count();
    assert_eq!(problems, 4, "{report}");
    assert_names(
        &report,
        &["max_iterations", "camera.fx", "lambda", "particles"],
    );
}

#[test]
fn the_reference_scenario_still_passes_check() {
    let path = palpate_tests::reference_scenario_path();
    let (report, outcome) =
        palpate_cli::check::run(&path, &[], &PackagePath::default()).expect("check runs");
    assert_eq!(outcome, Outcome::Ok, "{report}");
}

#[test]
fn a_symmetry_that_is_no_name_nor_order_is_an_error() {
    rejected_everywhere(
        "symmetry_name",
        &["object.symmetry=\"spherical\""],
        &["object", "symmetry", "spherical"],
    );
    rejected_everywhere(
        "symmetry_order",
        &["object.symmetry=1"],
        &["object", "symmetry", "at least 2"],
    );
}
