//! The `palpate trials` binary under faults, on a small generated study
//! of the reference setup (fewer particles and roadmap nodes): a SIGKILL
//! mid-run leaves the finished trials in the journal and `--resume` then
//! gives the report an uninterrupted run gives; SIGINT and SIGTERM stop the
//! run after the trials in flight with the partial table and exit 130; two
//! runs cannot write the same output at once.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use palpate::report::TrialsReport;

fn test_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("cli_faults")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("test dir");
    dir
}

/// A study of `count` trials extending the shipped scenario, reduced so a
/// trial takes seconds in the dev profile.
fn study(dir: &Path, count: usize) -> PathBuf {
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/justin_mug.toml");
    let text = format!(
        r#"extends = "{}"
max_iterations = 2
trials = []

[study]
count = {count}
seed = 5
linear_m = {{ min = 0.02, max = 0.07 }}
angular = {{ min = 0.003, max = 0.06 }}

[belief]
particles = 500

[planner]
global_nodes = 100
global_max_nodes = 400
local_nodes = 30
"#,
        base.display()
    );
    let path = dir.join("study.toml");
    std::fs::write(&path, text).expect("write the study");
    path
}

fn palpate(args: &[&std::ffi::OsStr]) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_palpate"));
    command
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    command
}

fn trials_command(scenario: &Path, out: &Path, extra: &[&str]) -> Command {
    let mut args: Vec<&std::ffi::OsStr> = vec![
        "trials".as_ref(),
        "--scenario".as_ref(),
        scenario.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ];
    args.extend(extra.iter().map(std::ffi::OsStr::new));
    palpate(&args)
}

fn journal_records(journal: &Path) -> usize {
    std::fs::read_to_string(journal)
        .map(|t| t.lines().skip(1).filter(|l| l.ends_with('}')).count())
        .unwrap_or(0)
}

/// Waits until the journal holds at least `n` records.
fn wait_for_records(child: &mut Child, journal: &Path, n: usize) {
    let deadline = Instant::now() + Duration::from_secs(600);
    while journal_records(journal) < n {
        assert!(
            child.try_wait().expect("poll").is_none(),
            "the run ended before {n} trials were journaled"
        );
        assert!(Instant::now() < deadline, "no progress in 10 minutes");
        std::thread::sleep(Duration::from_millis(100));
    }
}

fn signal(child: &Child, name: &str) {
    let status = Command::new("kill")
        .args([format!("-{name}"), child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(status.success());
}

fn report(path: &Path) -> TrialsReport {
    let text = std::fs::read_to_string(path).expect("the report was written");
    serde_json::from_str(&text).expect("a report")
}

fn finish(child: Child) -> Output {
    child.wait_with_output().expect("the run ends")
}

#[test]
fn a_killed_run_resumes_to_the_uninterrupted_report() {
    let dir = test_dir("kill_resume");
    let scenario = study(&dir, 4);
    let whole = dir.join("whole.json");
    let output = trials_command(&scenario, &whole, &[])
        .output()
        .expect("runs");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );

    let killed = dir.join("killed.json");
    let journal = killed.with_extension("jsonl");
    let mut child = trials_command(&scenario, &killed, &[])
        .spawn()
        .expect("spawns");
    wait_for_records(&mut child, &journal, 1);
    child.kill().expect("SIGKILL");
    let _ = finish(child);
    assert!(!killed.exists(), "a killed run wrote a final report");
    let kept = journal_records(&journal);
    assert!((1..4).contains(&kept), "{kept} records survived the kill");

    let output = trials_command(&scenario, &killed, &["--resume"])
        .output()
        .expect("resumes");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert_eq!(journal_records(&journal), 4);
    assert_eq!(
        report(&killed).without_timings(),
        report(&whole).without_timings()
    );
}

#[test]
fn sigint_and_sigterm_leave_a_partial_table_and_the_journal() {
    for name in ["INT", "TERM"] {
        let dir = test_dir(&format!("signal_{name}"));
        let scenario = study(&dir, 6);
        let out = dir.join("r.json");
        let journal = out.with_extension("jsonl");
        let mut child = trials_command(&scenario, &out, &[])
            .spawn()
            .expect("spawns");
        wait_for_records(&mut child, &journal, 1);
        signal(&child, name);
        let output = finish(child);
        assert_eq!(output.status.code(), Some(130), "SIG{name}");
        let stdout = String::from_utf8_lossy(&output.stdout);
        assert!(stdout.contains("INCOMPLETE"), "SIG{name}: {stdout}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains("--resume"), "SIG{name}: {stderr}");
        assert!(
            !out.exists(),
            "SIG{name}: a partial final report was written"
        );
        let kept = journal_records(&journal);
        assert!((1..6).contains(&kept), "SIG{name}: {kept} journaled");
        let rows = stdout
            .lines()
            .filter(|l| {
                l.split_whitespace()
                    .next()
                    .is_some_and(|w| w.parse::<usize>().is_ok())
            })
            .count();
        assert_eq!(
            rows, kept,
            "SIG{name}: the table has one row per finished trial:\n{stdout}"
        );
    }
}

#[test]
fn two_runs_cannot_write_the_same_output() {
    let dir = test_dir("lock");
    let scenario = study(&dir, 4);
    let out = dir.join("r.json");
    let mut first = trials_command(&scenario, &out, &[])
        .spawn()
        .expect("spawns");
    let journal = out.with_extension("jsonl");
    let deadline = Instant::now() + Duration::from_secs(120);
    while !journal.exists() {
        assert!(Instant::now() < deadline, "no journal");
        std::thread::sleep(Duration::from_millis(50));
    }
    let second = trials_command(&scenario, &out, &[]).output().expect("runs");
    assert_eq!(second.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&second.stderr);
    assert!(stderr.contains("another palpate run"), "{stderr}");
    first.kill().expect("stop the first");
    let _ = finish(first);
}
