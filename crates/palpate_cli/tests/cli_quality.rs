//! `palpate quality`: runs the built binary on inline requests, from a file
//! and from standard input.

use std::io::Write;
use std::process::{Command, Stdio};

/// Four contacts around a sphere of radius 5 cm, pushing inward.
const REQUEST: &str = r#"{"contacts": [
  {"point": [0.05, 0, 0], "normal": [-1, 0, 0]},
  {"point": [-0.05, 0, 0], "normal": [1, 0, 0]},
  {"point": [0, 0.05, 0], "normal": [0, -1, 0]},
  {"point": [0, -0.05, 0], "normal": [0, 1, 0]}],
  "mu": 0.5, "edges": 8, "center": [0, 0, 0], "torque_scale": 0.05}"#;

fn quality_stdin(input: &str) -> std::process::Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_palpate"))
        .args(["quality", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    child.wait_with_output().unwrap()
}

#[test]
fn evaluates_a_request_from_stdin_and_from_a_file() {
    let out = quality_stdin(REQUEST);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["force_closure"], true);
    assert!(json["epsilon"].as_f64().unwrap() > 0.0);

    let path =
        std::env::temp_dir().join(format!("palpate-cli-quality-{}.json", std::process::id()));
    std::fs::write(&path, REQUEST).unwrap();
    let from_file = Command::new(env!("CARGO_BIN_EXE_palpate"))
        .arg("quality")
        .arg(&path)
        .output()
        .unwrap();
    assert!(from_file.status.success());
    assert_eq!(from_file.stdout, out.stdout);
}

#[test]
fn bad_input_is_exit_code_2_naming_the_field() {
    let out = quality_stdin(&REQUEST.replace("\"mu\": 0.5", "\"mu\": \"high\""));
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("mu"));
    assert!(out.stdout.is_empty());

    let out = quality_stdin("not json");
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn a_contact_point_at_1e300_is_exit_code_2() {
    let far = REQUEST.replace("[0.05, 0, 0]", "[1e300, 0, 0]");
    let out = quality_stdin(&far);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("contacts[0].point"), "{stderr}");
    assert!(out.stdout.is_empty());
}
