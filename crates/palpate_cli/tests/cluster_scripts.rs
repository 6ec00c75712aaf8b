//! The cluster examples as a user runs them: every shell script parses
//! (`bash -n`) and passes shellcheck when it is installed, and
//! `cluster/parallel_study.sh` with 2 shards on this machine, merged, gives
//! the report of one process running the same trials, bit for bit but for
//! the wall-clock figures.

use std::path::{Path, PathBuf};
use std::process::Command;

use palpate::report::TrialsReport;

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scripts() -> Vec<PathBuf> {
    let mut scripts: Vec<PathBuf> = std::fs::read_dir(workspace().join("cluster"))
        .expect("cluster/ is there")
        .map(|entry| entry.expect("a directory entry").path())
        .filter(|path| path.extension().is_some_and(|e| e == "sh"))
        .collect();
    scripts.push(workspace().join(".ci/run"));
    scripts.sort();
    scripts
}

fn succeeds(command: &mut Command) -> bool {
    command.status().is_ok_and(|status| status.success())
}

#[test]
fn every_script_parses_and_passes_shellcheck_when_it_is_installed() {
    let scripts = scripts();
    assert!(scripts.len() >= 3, "{scripts:?}");
    let shellcheck = succeeds(
        Command::new("shellcheck")
            .arg("--version")
            .stdout(std::process::Stdio::null()),
    );
    for script in &scripts {
        assert!(
            succeeds(Command::new("bash").arg("-n").arg(script)),
            "bash -n {}",
            script.display()
        );
        if shellcheck {
            let output = Command::new("shellcheck")
                .arg(script)
                .output()
                .expect("shellcheck runs");
            assert!(
                output.status.success(),
                "shellcheck {}:\n{}",
                script.display(),
                String::from_utf8_lossy(&output.stdout)
            );
        }
    }
    if !shellcheck {
        eprintln!("shellcheck is not installed: only bash -n was checked");
    }
}

/// The flags of a small, fast study: 4 trials of the shipped scenario
/// with fewer particles and planner samples, two strategies.
const STUDY_FLAGS: &[&str] = &[
    "--trials",
    "1-4",
    "--set",
    "max_iterations=2",
    "--set",
    "belief.particles=500",
    "--set",
    "planner.global_nodes=100",
    "--set",
    "planner.global_max_nodes=400",
    "--set",
    "planner.local_nodes=30",
    // A value with quotes and a space: the script must pass it on as is.
    "--set",
    "strategies=[\"single\", \"regrasp\"]",
];

const SCENARIO: &str = "scenarios/justin_mug.toml";

fn read_report(path: &Path) -> TrialsReport {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str::<TrialsReport>(&text)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .without_timings()
}

#[test]
fn two_local_shards_merged_equal_the_single_process_report() {
    let out = std::env::temp_dir().join(format!("palpate_cluster_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out).expect("a temporary directory");
    let palpate = env!("CARGO_BIN_EXE_palpate");
    let sharded = Command::new("bash")
        .arg("cluster/parallel_study.sh")
        .arg("2")
        .args(STUDY_FLAGS)
        .env("SCENARIO", SCENARIO)
        .env("OUT", &out)
        .env("PALPATE", palpate)
        .env("THREADS", "1")
        .current_dir(workspace())
        .output()
        .expect("bash runs");
    assert!(
        sharded.status.success(),
        "parallel_study.sh 2 failed:\n{}\n{}",
        String::from_utf8_lossy(&sharded.stdout),
        String::from_utf8_lossy(&sharded.stderr)
    );
    for shard in 0..2 {
        assert!(out.join(format!("shards/study_{shard}.json")).is_file());
    }
    let single = out.join("single.json");
    let status = Command::new(palpate)
        .args(["trials", "--scenario", SCENARIO, "--out"])
        .arg(&single)
        .args(STUDY_FLAGS)
        .current_dir(workspace())
        .output()
        .expect("palpate runs");
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let merged = read_report(&out.join("study.json"));
    let single = read_report(&single);
    assert_eq!(merged.trials.len(), 4);
    assert_eq!(merged.strategies, ["single", "regrasp"]);
    assert_eq!(
        merged, single,
        "the merged shards differ from one process's report"
    );
    let _ = std::fs::remove_dir_all(&out);
}
