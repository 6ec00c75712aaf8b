//! The 3-D replay: `tools/trace_to_rrd.py` turns a trace into a
//! rerun recording that rerun's own reader verifies (`rerun rrd verify`)
//! and that holds the robot, the belief, the mug and the contacts; a
//! malformed trace is refused with exit code 2.
//!
//! Runs only where the `rerun-sdk` Python package is importable (`.ci/run`
//! installs it); elsewhere it says so on standard error and passes.

use std::path::Path;
use std::process::{Command, Output};

use palpate::trial::run_trial_traced;
use palpate::world::World;
use palpate_tests::{reduced_table, scenario_from_table, workspace_root, write_scenario};

fn python(args: &[&str]) -> Output {
    Command::new("python3")
        .args(args)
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
    let trace = trace.expect("a traced trial has a trace");
    let trace_path = dir.join("trial-1.trace.json");
    trace.write(&trace_path).unwrap_or_else(|e| panic!("{e}"));
    let iterations: usize = trace.strategies.iter().map(|s| s.iterations.len()).sum();

    let script = workspace_root().join("tools/trace_to_rrd.py");
    let script = script.to_str().expect("a UTF-8 path");
    let rrd = dir.join("trial-1.rrd");
    let rrd = rrd.to_str().expect("a UTF-8 path");
    let trace_arg = trace_path.to_str().expect("a UTF-8 path");
    let converted = python(&[script, trace_arg, rrd]);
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
        "/world/mug_true",
        "/world/mug_p1",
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
}
