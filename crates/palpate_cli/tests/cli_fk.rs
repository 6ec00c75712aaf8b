//! `palpate fk`: runs the built binary on small inline URDFs and joint
//! files.

use std::path::PathBuf;
use std::process::{Command, Output};

/// A two-link arm with a mimic joint: `shoulder` (revolute about z at
/// height 0.5), `elbow` (revolute about y, 0.3 along x), `wrist` mimics
/// the elbow with multiplier 2, and a fixed `tool` 0.1 along x.
const URDF: &str = r#"<robot name="two">
  <link name="base"/><link name="upper"/><link name="fore"/><link name="hand"/><link name="tool"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="wrist" type="revolute"><parent link="fore"/><child link="hand"/>
    <origin xyz="0.2 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/>
    <mimic joint="elbow" multiplier="2" offset="0"/></joint>
  <joint name="tool_joint" type="fixed"><parent link="hand"/><child link="tool"/>
    <origin xyz="0.1 0 0"/></joint>
</robot>"#;

/// Writes `files` into a fresh directory for the test `name`.
fn scratch(name: &str, files: &[(&str, &str)]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("palpate-cli-fk-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (file, text) in files {
        std::fs::write(dir.join(file), text).unwrap();
    }
    dir
}

fn fk(dir: &std::path::Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_palpate"))
        .arg("fk")
        .arg("--urdf")
        .arg(dir.join("robot.urdf"))
        .arg("--joints")
        .arg(dir.join("joints.json"))
        .output()
        .unwrap()
}

fn position(sample: &serde_json::Value, link: &str) -> [f64; 3] {
    let p = &sample["links"][link]["position"];
    [0, 1, 2].map(|i| p[i].as_f64().unwrap())
}

#[test]
fn prints_every_link_for_every_sample() {
    let dir = scratch(
        "ok",
        &[
            ("robot.urdf", URDF),
            // Sample 0: all zero. Sample 1: shoulder 90 deg (elbow not named: 0).
            // Sample 2: elbow -90 deg, the wrist follows with -180 deg.
            (
                "joints.json",
                r#"{"joint_names": ["shoulder", "elbow"], "q": [[0, 0], [1.5707963267948966, 0], [0, -1.5707963267948966]]}"#,
            ),
        ],
    );
    let out = fk(&dir);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let samples = json["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 3);
    assert_eq!(samples[0]["links"].as_object().unwrap().len(), 5);
    let close = |a: [f64; 3], b: [f64; 3]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12);
    assert!(close(position(&samples[0], "tool"), [0.6, 0.0, 0.5]));
    assert!(close(position(&samples[1], "tool"), [0.0, 0.6, 0.5]));
    // Elbow -90 deg about y turns the forearm up: hand at (0.3, 0, 0.7).
    // The wrist (mimic x2) adds -180 deg: -270 deg in all, so the tool
    // points down, 0.1 below the hand.
    assert!(
        close(position(&samples[2], "hand"), [0.3, 0.0, 0.7]),
        "{:?}",
        position(&samples[2], "hand")
    );
    assert!(
        close(position(&samples[2], "tool"), [0.3, 0.0, 0.6]),
        "{:?}",
        position(&samples[2], "tool")
    );
    let q = &samples[1]["links"]["upper"]["quaternion_wxyz"];
    let half = std::f64::consts::FRAC_PI_4;
    assert!((q[0].as_f64().unwrap() - half.cos()).abs() < 1e-12);
    assert!((q[3].as_f64().unwrap() - half.sin()).abs() < 1e-12);
}

fn assert_bad_input(name: &str, joints: &str, expected: &str) {
    let dir = scratch(name, &[("robot.urdf", URDF), ("joints.json", joints)]);
    let out = fk(&dir);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains(expected), "{stderr}");
    assert!(stderr.contains("joints.json"), "{stderr}");
    assert!(out.stdout.is_empty());
}

#[test]
fn an_unknown_joint_is_exit_code_2() {
    assert_bad_input(
        "unknown",
        r#"{"joint_names": ["knee"], "q": [[0]]}"#,
        "`knee` is not a joint",
    );
}

#[test]
fn a_mimic_joint_that_disagrees_with_its_leader_is_named() {
    assert_bad_input(
        "mimic",
        r#"{"joint_names": ["elbow", "wrist"], "q": [[0.5, 1.0], [0.5, 0.3]]}"#,
        "q[1][1]: mimic joint `wrist` = 0.3 disagrees with its leader `elbow` (2 * 0.5 + 0 = 1)",
    );
}

#[test]
fn a_mimic_joint_that_agrees_with_its_leader_is_accepted() {
    // As a ROS joint state names both joints: the same poses as without it.
    let with = scratch(
        "mimic_agrees",
        &[
            ("robot.urdf", URDF),
            (
                "joints.json",
                r#"{"joint_names": ["wrist", "elbow"], "q": [[1.0, 0.5]]}"#,
            ),
        ],
    );
    let without = scratch(
        "mimic_omitted",
        &[
            ("robot.urdf", URDF),
            ("joints.json", r#"{"joint_names": ["elbow"], "q": [[0.5]]}"#),
        ],
    );
    let (a, b) = (fk(&with), fk(&without));
    assert_eq!(
        a.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&a.stderr)
    );
    assert_eq!(a.stdout, b.stdout);
}

#[test]
fn a_fixed_joint_cannot_be_set() {
    assert_bad_input(
        "fixed",
        r#"{"joint_names": ["tool_joint"], "q": [[0]]}"#,
        "`tool_joint` is a fixed joint",
    );
}

#[test]
fn a_joint_beyond_its_limits_is_named() {
    assert_bad_input(
        "limits",
        r#"{"joint_names": ["shoulder", "elbow"], "q": [[0, 0], [0, 103]]}"#,
        "q[1][1]: `elbow` = 103 is outside the joint limits [-3, 3]",
    );
}

#[test]
fn a_wrong_vector_length_is_exit_code_2() {
    assert_bad_input(
        "length",
        r#"{"joint_names": ["shoulder", "elbow"], "q": [[0, 0], [1]]}"#,
        "q[1] has 1 values but joint_names has 2",
    );
}

#[test]
fn nan_is_exit_code_2() {
    assert_bad_input(
        "nan",
        r#"{"joint_names": ["shoulder"], "q": [[NaN]]}"#,
        "invalid joints JSON",
    );
}

#[test]
fn an_unknown_field_is_exit_code_2() {
    assert_bad_input(
        "field",
        r#"{"joint_names": [], "q": [], "extra": 1}"#,
        "unknown field `extra`",
    );
}

#[test]
fn a_missing_urdf_is_exit_code_2() {
    let dir = scratch(
        "nourdf",
        &[("joints.json", r#"{"joint_names": [], "q": [[]]}"#)],
    );
    let out = fk(&dir);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("robot.urdf"));
}
