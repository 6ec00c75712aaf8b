//! `palpate check`: runs the built binary on the reference scenario and on
//! broken copies of it.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn scenarios_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

fn check(path: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_palpate"))
        .arg("check")
        .arg(path)
        .output()
        .unwrap()
}

/// The reference scenario with `from` replaced by `to`, written to a temp
/// file whose relative paths point back at `scenarios/`.
fn mutated(name: &str, from: &str, to: &str) -> PathBuf {
    let reference = std::fs::read_to_string(scenarios_dir().join("justin_mug.toml")).unwrap();
    assert!(reference.contains(from), "{from}");
    let dir = scenarios_dir().canonicalize().unwrap();
    let text = reference
        .replacen(from, to, 1)
        .replace("\"robots/", &format!("\"{}/robots/", dir.display()))
        .replace("\"objects/", &format!("\"{}/objects/", dir.display()));
    let path = std::env::temp_dir().join(format!(
        "palpate-cli-check-{}-{name}.toml",
        std::process::id()
    ));
    std::fs::write(&path, text).unwrap();
    path
}

fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn the_reference_scenario_is_well() {
    let out = check(&scenarios_dir().join("justin_mug.toml"));
    assert_eq!(out.status.code(), Some(0), "{}", stdout(&out));
    assert!(stdout(&out).contains("ok: the grasp is real and reachable"));
    assert!(!stdout(&out).contains("problem"));
}

#[test]
fn a_bad_field_is_a_problem_that_names_it() {
    let out = check(&mutated("field", "mass_kg = 0.35", "mass = 0.35"));
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stdout(&out).contains("problem:") && stdout(&out).contains("object.mass"),
        "{}",
        stdout(&out)
    );
}

#[test]
fn a_missing_mesh_is_a_problem() {
    let out = check(&mutated("mesh", "objects/mug.obj", "objects/missing.obj"));
    assert_eq!(out.status.code(), Some(1));
    assert!(stdout(&out).contains("missing.obj"), "{}", stdout(&out));
}

#[test]
fn an_unreachable_grasp_is_a_problem() {
    // The palm 2 m behind the robot, out of the arm's reach.
    let reference = std::fs::read_to_string(scenarios_dir().join("justin_mug.toml")).unwrap();
    let line = reference
        .lines()
        .find(|l| l.starts_with("object_from_palm"))
        .unwrap();
    let far = "object_from_palm = { xyz = [-2.0, 0.0, 0.5], rpy = [0.0, 0.0, 0.0] }";
    let out = check(&mutated("reach2", line, far));
    assert_eq!(out.status.code(), Some(1), "{}", stdout(&out));
    assert!(
        stdout(&out).contains("IK does not reach"),
        "{}",
        stdout(&out)
    );
}

#[test]
fn a_start_in_the_table_is_a_problem() {
    let out = check(&mutated(
        "table",
        "centre = [0.75, 0.0, 0.375]",
        "centre = [0.25, -0.3, 1.0]",
    ));
    assert_eq!(out.status.code(), Some(1), "{}", stdout(&out));
    assert!(stdout(&out).contains("start: link"), "{}", stdout(&out));
    assert!(
        stdout(&out).contains("intersects the table"),
        "{}",
        stdout(&out)
    );
}

#[test]
fn unusable_input_is_exit_code_2() {
    let out = check(Path::new("/nonexistent/scenario.toml"));
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/scenario.toml"));

    let path = std::env::temp_dir().join(format!(
        "palpate-cli-check-{}-garbage.toml",
        std::process::id()
    ));
    std::fs::write(&path, "this is [not toml").unwrap();
    let out = check(&path);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("not a TOML file"));
}
