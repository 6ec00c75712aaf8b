//! The 3-D replay: `tools/trace_to_rrd.py` turns a trace into a
//! rerun recording that rerun's own reader verifies (`rerun rrd verify`)
//! and that holds the robot, the belief, the object (named after its
//! mesh) and the contacts; the URDF and the mesh a trace names relatively
//! are read from the trace file's directory, whatever the working
//! directory; a malformed trace, or one naming a file that is not there, is
//! refused with exit code 2.
//!
//! Runs only where the `rerun-sdk` Python package is importable (`.ci/run`
//! installs it); elsewhere it says so on standard error and passes.

use std::path::Path;
use std::process::{Command, Output};

use palpate::trial::run_trial_traced;
use palpate::world::World;
use palpate_tests::{reduced_table, scenario_from_table, workspace_root, write_scenario};

fn python(args: &[&str]) -> Output {
    python_in(Path::new("."), args)
}

/// `python3 ARGS` run from the directory `cwd`.
fn python_in(cwd: &Path, args: &[&str]) -> Output {
    Command::new("python3")
        .args(args)
        .current_dir(cwd)
        .output()
        .unwrap_or_else(|e| panic!("cannot run python3 {args:?}: {e}"))
}

fn text(output: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    )
}

#[test]
fn a_trace_becomes_a_recording_rerun_reads_back() {
    let has_rerun = Command::new("python3")
        .args(["-c", "import rerun"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !has_rerun {
        eprintln!("skipped: the rerun-sdk Python package is not installed (pip install rerun-sdk)");
        return;
    }
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("replay");
    let _ = std::fs::remove_dir_all(&dir);
    let table = reduced_table(1, 2);
    let scenario = write_scenario(&table, &dir, "reduced.toml");
    let world = World::from_scenario(
        scenario_from_table(&table, &scenario).unwrap_or_else(|e| panic!("{e}")),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let (_, trace) = run_trial_traced(
        &world,
        &palpate_tests::scenario_strategies(world.scenario()),
        0,
        11,
        &|_| {},
        true,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let mut trace = trace.expect("a traced trial has a trace");
    // The trace moved with copies of its files, named relatively: the
    // replay finds them beside the trace, run from another directory, and
    // names the object after its mesh (a mug under another name).
    let moved = dir.join("moved");
    std::fs::create_dir_all(&moved).expect("a directory");
    std::fs::copy(&trace.robot_urdf, moved.join("robot.urdf")).expect("copy the URDF");
    std::fs::copy(&trace.object_mesh, moved.join("cup.obj")).expect("copy the mesh");
    trace.robot_urdf = "robot.urdf".into();
    trace.object_mesh = "cup.obj".into();
    let trace_path = moved.join("trial-1.trace.json");
    trace.write(&trace_path).unwrap_or_else(|e| panic!("{e}"));
    let iterations: usize = trace.strategies.iter().map(|s| s.iterations.len()).sum();

    let script = workspace_root().join("tools/trace_to_rrd.py");
    let script = script.to_str().expect("a UTF-8 path");
    let rrd = dir.join("trial-1.rrd");
    let rrd = rrd.to_str().expect("a UTF-8 path");
    let trace_arg = trace_path.to_str().expect("a UTF-8 path");
    let converted = python_in(&dir, &[script, trace_arg, rrd]);
    assert!(converted.status.success(), "{}", text(&converted));
    assert!(
        text(&converted).contains(&format!("{iterations} iterations")),
        "{}",
        text(&converted)
    );

    let verified = python(&["-m", "rerun", "rrd", "verify", rrd]);
    assert!(verified.status.success(), "{}", text(&verified));
    let stats = python(&["-m", "rerun", "rrd", "stats", rrd]);
    assert!(stats.status.success(), "{}", text(&stats));
    let stats = text(&stats);
    for entity in [
        "/world/table",
        "/world/cloud",
        "/world/cup_true",
        "/world/cup_p1",
        "/world/belief/particles",
        "/world/belief/hypotheses",
        "/world/contacts",
        "/world/paths/executed/palm",
        "/robot_joints/arm_joint_1",
        "/justin/collision_geometries",
    ] {
        assert!(
            stats.contains(entity),
            "no {entity} in the recording:\n{stats}"
        );
    }

    let bad = dir.join("bad.json");
    std::fs::write(&bad, r#"{"format": "palpate-trace", "format_version": 99}"#).expect("write");
    let refused = python(&[script, bad.to_str().expect("UTF-8"), rrd]);
    assert_eq!(refused.status.code(), Some(2), "{}", text(&refused));
    assert!(
        text(&refused).contains("format_version"),
        "{}",
        text(&refused)
    );

    // A relative path is never read from the working directory.
    std::fs::copy(moved.join("cup.obj"), dir.join("cup.obj")).expect("copy the mesh");
    std::fs::remove_file(moved.join("cup.obj")).expect("remove the mesh");
    let refused = python_in(&dir, &[script, trace_arg, rrd]);
    assert_eq!(refused.status.code(), Some(2), "{}", text(&refused));
    for part in ["trial-1.trace.json", "object_mesh", "cup.obj"] {
        assert!(
            text(&refused).contains(part),
            "`{part}` not in: {}",
            text(&refused)
        );
    }
}
