//! `palpate grasp` as a user runs it: on a scenario that extends the
//! shipped one with nothing but its own object (a mesh named relative to
//! the scenario), `--write` appends a grasp block that `palpate check`
//! accepts, the rest of the file byte for byte, and trials run on it;
//! an object no open hand can surround is exit 1 with the reason; a
//! scenario that does not load is exit 2.

use std::path::{Path, PathBuf};
use std::process::Command;

fn palpate(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_palpate"))
        .args(args)
        .current_dir(workspace())
        .output()
        .expect("palpate runs")
}

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn test_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("palpate_cli_grasp_{name}_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    dir
}

/// A scenario extending the shipped one, with `mesh` as its object.
fn own_object_scenario(dir: &Path, mesh: &str) -> PathBuf {
    let base = workspace().join("scenarios/justin_mug.toml");
    // Tables merge deeply: only the mesh changes; the pose, mass and
    // friction are the base's.
    let text = format!(
        "extends = \"{}\"\n\n[object]\nmesh = \"{mesh}\"\n",
        base.display()
    );
    let path = dir.join("own.toml");
    std::fs::write(&path, text).expect("written");
    path
}

/// An axis-aligned box `size` on a side, its bottom face at z = 0.
fn write_box(path: &Path, size: f64) {
    let h = size / 2.0;
    let mut obj = String::new();
    for i in 0..8 {
        let x = if i & 1 == 0 { -h } else { h };
        let y = if i & 2 == 0 { -h } else { h };
        let z = if i & 4 == 0 { 0.0 } else { size };
        obj.push_str(&format!("v {x} {y} {z}\n"));
    }
    for f in [
        [1, 3, 4],
        [1, 4, 2],
        [5, 6, 8],
        [5, 8, 7],
        [1, 2, 6],
        [1, 6, 5],
        [3, 7, 8],
        [3, 8, 4],
        [1, 5, 7],
        [1, 7, 3],
        [2, 4, 8],
        [2, 8, 6],
    ] {
        obj.push_str(&format!("f {} {} {}\n", f[0], f[1], f[2]));
    }
    std::fs::write(path, obj).expect("written");
}

#[test]
fn write_appends_a_grasp_that_check_accepts() {
    let dir = test_dir("write");
    // The mesh beside the scenario, named by a relative path.
    std::fs::copy(
        workspace().join("scenarios/objects/tall_mug.obj"),
        dir.join("cup.obj"),
    )
    .expect("copied");
    let scenario = own_object_scenario(&dir, "cup.obj");
    let before = std::fs::read_to_string(&scenario).expect("readable");
    let path = scenario.display().to_string();
    let out = palpate(&[
        "grasp",
        "--scenario",
        &path,
        "--directions",
        "24",
        "--rolls",
        "4",
        "--top",
        "1",
        "--write",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("wrote the best grasp"), "{stdout}");
    let after = std::fs::read_to_string(&scenario).expect("readable");
    assert!(
        after.starts_with(&before),
        "the file's text before the block changed"
    );
    assert!(after[before.len()..].contains("# BEGIN grasp"));
    let check = palpate(&["check", &path]);
    assert_eq!(
        check.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&check.stdout)
    );
    // And it runs trials, with no code and no design file: one, on a
    // reduced setup.
    let trials = palpate(&[
        "trials",
        "--scenario",
        &path,
        "--trials",
        "1",
        "--set",
        "strategies=[\"regrasp\"]",
        "--set",
        "max_iterations=2",
        "--set",
        "belief.particles=500",
        "--set",
        "planner.global_nodes=100",
        "--set",
        "planner.local_nodes=30",
    ]);
    let report = String::from_utf8_lossy(&trials.stdout);
    assert_eq!(
        trials.status.code(),
        Some(0),
        "{report}{}",
        String::from_utf8_lossy(&trials.stderr)
    );
    assert!(report.contains("ReGrasp"), "{report}");
    std::fs::remove_dir_all(&dir).expect("cleaned up");
}

#[test]
fn an_object_wider_than_the_hand_is_exit_1_with_the_reason() {
    let dir = test_dir("wide");
    let mesh = dir.join("crate.obj");
    write_box(&mesh, 0.4);
    let scenario = own_object_scenario(&dir, &mesh.display().to_string());
    let out = palpate(&[
        "grasp",
        "--scenario",
        &scenario.display().to_string(),
        "--directions",
        "16",
        "--rolls",
        "2",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(
        stdout.contains("no grasp") && stdout.contains("wider than the hand opens"),
        "{stdout}"
    );
    std::fs::remove_dir_all(&dir).expect("cleaned up");
}

#[test]
fn a_scenario_that_does_not_load_is_exit_2() {
    let dir = test_dir("bad");
    let scenario = own_object_scenario(&dir, "/nonexistent/object.obj");
    let out = palpate(&["grasp", "--scenario", &scenario.display().to_string()]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("object.mesh") || stderr.contains("/nonexistent/object.obj"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).expect("cleaned up");
}
