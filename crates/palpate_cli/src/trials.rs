//! `palpate trials [--scenario FILE] [--set KEY=VALUE]... [--package-path DIRS]...
//! [--trials LIST] [--seed S] [--shard I/N] [--out FILE [--resume]] [--trace DIR]`: runs the scenario's
//! trials (all, or the 1-based `LIST` such as `1,3,5-8`; with `--shard`, a
//! deterministic share of them) with each of the scenario's strategies, prints the table in the
//! layout of the paper's Table I with the summary's statistics and, with
//! `--out`, writes the report as JSON and CSV.
//!
//! Everything that can be wrong with the input (the scenario file and its
//! overrides, the list, the shard, the output path) is checked by
//! [`prepare`] before any trial runs (exit 2): a study takes minutes, and a
//! typo must not cost them. Then nothing sinks the run:
//! - a trial that fails inside (setup, planning, execution) is recorded as
//!   such and counted in the summary;
//! - each finished trial is appended to the journal (`FILE` with `.jsonl`)
//!   as it finishes, so a kill loses only the trials in flight;
//! - SIGINT or SIGTERM (the binary sets [`crate::STOP`]) starts no new
//!   trial, lets those in flight finish, prints the partial table and exits
//!   130; `--resume` finishes the run and gives the report an uninterrupted
//!   run would have given;
//! - the final JSON and CSV are written to temporary names and renamed; a
//!   failed write still prints the table (exit 3), the journal keeping the
//!   records.

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use crate::output::OutputFiles;
use crate::package_path::PackagePathArgs;
use crate::progress::Progress;
use crate::{CliError, Outcome};
use palpate::fingerprint::scenario_fingerprint;
use palpate::journal::{Journal, JournalHeader};
use palpate::report::{Shard, TrialRecord, TrialsReport};
use palpate::scenario::{PackagePath, Scenario, ScenarioOverride};
use palpate::strategies::{Registry, StrategySpec};
use palpate::trace::TrialTrace;
use palpate::trials::{ReportHeader, RunHooks, nominal_quality, run_trials};
use palpate::world::World;

/// The scenario `palpate trials` runs when `--scenario` is not given
/// (relative to the current directory).
pub const DEFAULT_SCENARIO: &str = "scenarios/justin_mug.toml";

/// The command's arguments.
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct TrialsArgs {
    /// The scenario file (TOML).
    #[arg(long, default_value = DEFAULT_SCENARIO)]
    pub scenario: PathBuf,
    /// Override a scenario field: `section.key=value` (repeatable), checked
    /// as the file is, e.g. `--set study.count=50 --set belief.particles=5000`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub overrides: Vec<ScenarioOverride>,
    /// Where the URDF's `package://` meshes are found.
    #[command(flatten)]
    pub packages: PackagePathArgs,
    /// The trials to run, 1-based: `1,3,5-8` (default: all).
    #[arg(long, value_name = "LIST")]
    pub trials: Option<String>,
    /// Master seed (default: the scenario's `seed`).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Run share `I` of `N` of the selected trials (`0 <= I < N`; trial
    /// positions `I`, `I + N`, ...), for a cluster; `palpate merge` combines
    /// the shards' reports.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Write the report as JSON to this file, the CSV and the journal beside
    /// it (same stem, `.csv`, `.jsonl`).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Finish the interrupted run whose journal is beside `--out`.
    #[arg(long, requires = "out")]
    pub resume: bool,
    /// Write each trial's trace (docs/trace.md) to `DIR/trial-N.trace.json`
    /// (the directory is created if missing).
    #[arg(long, value_name = "DIR")]
    pub trace: Option<PathBuf>,
}

impl TrialsArgs {
    /// The arguments of a run of every trial of `scenario` with its seed,
    /// no output file, and only `ROS_PACKAGE_PATH` for `package://` meshes.
    #[must_use]
    pub fn for_scenario(scenario: impl Into<PathBuf>) -> Self {
        Self {
            scenario: scenario.into(),
            overrides: Vec::new(),
            packages: PackagePathArgs::default(),
            trials: None,
            seed: None,
            shard: None,
            out: None,
            resume: false,
            trace: None,
        }
    }
}

/// What is wrong with a `--trials` list.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TrialListError {
    /// The list (or one of its comma-separated items) is empty.
    #[error("empty item in the trial list")]
    Empty,
    /// An item is neither a number nor a range `a-b` of numbers.
    #[error("`{0}` is not a trial number or a range `a-b`")]
    NotANumber(String),
    /// Trials are numbered from 1, as in Table I.
    #[error("trial numbers start at 1 (got 0)")]
    Zero,
    /// A range whose end comes before its start.
    #[error("range `{0}` is reversed")]
    Reversed(String),
    /// A trial number beyond the scenario's trials.
    #[error("trial {number} does not exist: the scenario has {count} trials")]
    OutOfRange {
        /// The 1-based trial number asked for.
        number: usize,
        /// The number of trials in the scenario.
        count: usize,
    },
    /// A trial named twice (directly or through overlapping ranges).
    #[error("trial {0} is listed twice")]
    Duplicate(usize),
}

/// Parses a trial list such as `1,3,5-8` (1-based, as in Table I) against
/// a scenario of `count` trials into sorted 0-based indices. Whitespace
/// around items is ignored; duplicates are an error rather than silently
/// merged, since they usually mean a typo in the list.
pub fn parse_trial_list(list: &str, count: usize) -> Result<Vec<usize>, TrialListError> {
    let number = |text: &str| -> Result<usize, TrialListError> {
        let text = text.trim();
        let n: usize = text
            .parse()
            .map_err(|_| TrialListError::NotANumber(text.to_owned()))?;
        match n {
            0 => Err(TrialListError::Zero),
            n if n > count => Err(TrialListError::OutOfRange { number: n, count }),
            n => Ok(n),
        }
    };
    let mut numbers = Vec::new();
    for item in list.split(',') {
        let item = item.trim();
        if item.is_empty() {
            return Err(TrialListError::Empty);
        }
        match item.split_once('-') {
            Some((a, b)) => {
                let (a, b) = (number(a)?, number(b)?);
                if b < a {
                    return Err(TrialListError::Reversed(item.to_owned()));
                }
                numbers.extend(a..=b);
            }
            None => numbers.push(number(item)?),
        }
    }
    numbers.sort_unstable();
    if let Some(w) = numbers.windows(2).find(|w| w[0] == w[1]) {
        return Err(TrialListError::Duplicate(w[0]));
    }
    Ok(numbers.into_iter().map(|n| n - 1).collect())
}

/// Parses `--shard I/N` (`0 <= I < N`).
pub fn parse_shard(text: &str) -> Result<Shard, String> {
    let (i, n) = text
        .split_once('/')
        .ok_or_else(|| format!("--shard {text}: expected I/N, e.g. 0/4"))?;
    let parse = |s: &str| {
        s.trim()
            .parse::<usize>()
            .map_err(|_| format!("--shard {text}: `{s}` is not a number"))
    };
    let (index, count) = (parse(i)?, parse(n)?);
    if count == 0 || index >= count {
        return Err(format!(
            "--shard {text}: needs 0 <= I < N (shards are numbered from 0, as JOB_COMPLETION_INDEX)"
        ));
    }
    Ok(Shard { index, count })
}

/// Loads the scenario with the `--set` overrides, as `palpate trials`,
/// `trial` and `grasp` do, sets where its URDF's `package://` meshes
/// resolve, and resolves its strategies among the shipped ones.
pub fn load_scenario(
    path: &Path,
    overrides: &[ScenarioOverride],
    package_path: PackagePath,
) -> Result<(Scenario, Vec<StrategySpec>), CliError> {
    let bad = |e: palpate::scenario::ScenarioError| CliError::BadInput(e.to_string());
    let mut scenario = Scenario::load_with_overrides(path, overrides).map_err(bad)?;
    scenario.package_path = package_path;
    let strategies = Registry::shipped().resolve(&scenario).map_err(bad)?;
    Ok((scenario, strategies))
}

/// The files a run reads: the scenario and the files it names. `--out`
/// must not overwrite any of them.
#[must_use]
pub fn input_files(scenario: &Scenario) -> Vec<PathBuf> {
    let mut files = vec![
        scenario.source.clone(),
        scenario.robot.urdf.clone(),
        scenario.object.mesh.clone(),
    ];
    files.extend(scenario.bases.iter().cloned());
    files
}

/// A checked run: everything [`execute`] needs, with nothing left to fail
/// on the input's account except what only building the world can find
/// (the URDF, the mesh).
#[derive(Debug, Clone)]
pub struct Prepared {
    /// The loaded, validated scenario.
    pub scenario: Scenario,
    /// Its strategies.
    pub strategies: Vec<StrategySpec>,
    /// The 0-based indices of the trials this run covers (its shard of the
    /// selection), ascending.
    pub indices: Vec<usize>,
    /// What the report is about.
    pub header: ReportHeader,
    /// Where to write the JSON, the CSV and the journal, if anywhere.
    pub out: Option<OutputFiles>,
    /// Continue the journal rather than start a new one.
    pub resume: bool,
    /// Where each trial's trace goes, if anywhere (an existing directory).
    pub trace_dir: Option<PathBuf>,
}

/// Checks the arguments and loads the scenario, without running anything.
/// Errors name the file and the field (scenario errors) or the flag.
pub fn prepare(args: &TrialsArgs) -> Result<Prepared, CliError> {
    let (scenario, strategies) =
        load_scenario(&args.scenario, &args.overrides, args.packages.search_path())?;
    let count = scenario.trials.len();
    let selection = match &args.trials {
        Some(list) => parse_trial_list(list, count).map_err(|e| {
            CliError::BadInput(format!(
                "--trials {list}: {e} (scenario {})",
                args.scenario.display()
            ))
        })?,
        None => (0..count).collect(),
    };
    let shard = args
        .shard
        .as_deref()
        .map(parse_shard)
        .transpose()
        .map_err(CliError::BadInput)?;
    let inputs = input_files(&scenario);
    let out = args
        .out
        .as_deref()
        .map(|json| OutputFiles::new(json, &inputs))
        .transpose()?;
    if args.resume
        && let Some(out) = &out
        && !out.journal.is_file()
    {
        return Err(CliError::BadInput(format!(
            "--resume: no journal {} to resume",
            out.journal.display()
        )));
    }
    let header = ReportHeader {
        scenario: args.scenario.display().to_string(),
        scenario_fingerprint: scenario_fingerprint(&scenario).map_err(CliError::BadInput)?,
        seed: args.seed.unwrap_or(scenario.seed),
        selection: selection.iter().map(|i| i + 1).collect(),
        shard,
        strategies: palpate::trials::strategy_names(&strategies),
    };
    let indices = header.covered().into_iter().map(|n| n - 1).collect();
    let trace_dir = args.trace.as_deref().map(trace_directory).transpose()?;
    Ok(Prepared {
        scenario,
        strategies,
        indices,
        header,
        out,
        resume: args.resume,
        trace_dir,
    })
}

/// `--trace DIR`, created if missing: it must be (or become) a directory.
fn trace_directory(dir: &Path) -> Result<PathBuf, CliError> {
    std::fs::create_dir_all(dir).map_err(|e| {
        CliError::BadInput(format!("--trace {}: not a directory: {e}", dir.display()))
    })?;
    Ok(dir.to_path_buf())
}

/// The file of trial `trial`'s (1-based) trace in `dir`.
#[must_use]
pub fn trace_file(dir: &Path, trial: usize) -> PathBuf {
    dir.join(format!("trial-{trial}.trace.json"))
}

/// How a run ended.
#[derive(Debug)]
pub struct Executed {
    /// The report of the finished trials.
    pub report: TrialsReport,
    /// A stop was requested: the report is partial.
    pub interrupted: bool,
    /// Why an output could not be written (the journal or the final
    /// files), if one could not.
    pub write_error: Option<String>,
}

/// Runs a prepared set of trials in parallel with progress on standard
/// error, journaling each finished trial, and writes the output files.
/// `stop` is checked before each trial starts.
pub fn execute(prepared: Prepared, stop: &AtomicBool) -> Result<Executed, CliError> {
    let Prepared {
        scenario,
        strategies,
        indices,
        header,
        out,
        resume,
        trace_dir,
    } = prepared;
    let started = Instant::now();
    let world = World::from_scenario(scenario).map_err(|e| CliError::BadInput(e.to_string()))?;
    let journal_header = JournalHeader::of(&header);
    let (journal, done) = match &out {
        None => (None, Vec::new()),
        Some(files) if resume => {
            let (journal, done) = Journal::resume(&files.journal, &journal_header)
                .map_err(|e| CliError::BadInput(e.to_string()))?;
            (Some(journal), done)
        }
        Some(files) => {
            let journal = Journal::create(&files.journal, &journal_header)
                .map_err(|e| CliError::BadInput(e.to_string()))?;
            files.remove_stale()?;
            (Some(journal), Vec::new())
        }
    };
    let remaining: Vec<usize> = indices
        .iter()
        .copied()
        .filter(|&i| done.iter().all(|r: &TrialRecord| r.index != i + 1))
        .collect();
    let nominal = nominal_quality(&world);
    let progress = Progress::new((remaining.len() * strategies.len()) as u64, "trials");
    // The first journal or trace write that failed.
    let journal_error = Mutex::new(None::<String>);
    let on_trial_done = |record: &TrialRecord| {
        if let Some(journal) = &journal
            && let Err(e) = journal.append(record)
        {
            let mut slot = journal_error
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            slot.get_or_insert(e.to_string());
        }
    };
    let on_trace = |trace: &TrialTrace| {
        if let Some(dir) = &trace_dir
            && let Err(e) = trace.write(&trace_file(dir, trace.trial))
        {
            let mut slot = journal_error
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            slot.get_or_insert(e);
        }
    };
    let hooks = RunHooks {
        on_strategy_done: &|_, _| progress.inc(),
        on_trial_done: &on_trial_done,
        stop,
        on_trace: trace_dir
            .is_some()
            .then_some(&on_trace as &(dyn Fn(&TrialTrace) + Sync)),
    };
    let fresh = run_trials(&world, &strategies, &remaining, header.seed, &hooks)
        .map_err(|e| CliError::BadInput(e.to_string()))?;
    progress.finish();
    let interrupted = stop.load(Ordering::SeqCst) && fresh.len() < remaining.len();
    let mut trials = done;
    trials.extend(fresh);
    let report = header.report(trials, nominal, started.elapsed().as_secs_f64());
    let mut write_error = journal_error
        .into_inner()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    // An interrupted run leaves only its journal: a final report of part of
    // the trials could be taken for the whole.
    if let Some(files) = &out
        && !interrupted
        && let Err(e) = files.write(&report)
    {
        write_error.get_or_insert(e);
    }
    Ok(Executed {
        report,
        interrupted,
        write_error,
    })
}

/// The command: prepares (every input check), runs, and returns the table.
/// An interruption or a failed write is reported on standard error; the
/// table is returned all the same.
pub fn run(args: &TrialsArgs, stop: &AtomicBool) -> Result<(String, Outcome), CliError> {
    let executed = execute(prepare(args)?, stop)?;
    let table = executed.report.to_table();
    let outcome = if executed.interrupted {
        eprintln!(
            "palpate: interrupted: {} of {} trials finished{}",
            executed.report.trials.len(),
            executed.report.expected_trials(),
            args.out.as_ref().map_or(String::new(), |out| format!(
                "; finish with the same command and --resume (journal {})",
                out.with_extension("jsonl").display()
            ))
        );
        Outcome::Interrupted
    } else {
        Outcome::Ok
    };
    if let Some(e) = executed.write_error {
        eprintln!("palpate: {e}");
        return Ok((table, Outcome::OutputFailed));
    }
    Ok((table, outcome))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_and_ranges_become_sorted_zero_based_indices() {
        assert_eq!(parse_trial_list("1,3,5-8", 12), Ok(vec![0, 2, 4, 5, 6, 7]));
        assert_eq!(parse_trial_list(" 12 , 2-2 ", 12), Ok(vec![1, 11]));
        assert_eq!(parse_trial_list("9-10,1", 12), Ok(vec![0, 8, 9]));
        assert_eq!(
            parse_trial_list("1-12", 12),
            Ok((0..12).collect::<Vec<_>>())
        );
    }

    #[test]
    fn malformed_lists_are_errors() {
        use TrialListError::*;
        assert_eq!(parse_trial_list("", 12), Err(Empty));
        assert_eq!(parse_trial_list("1,,2", 12), Err(Empty));
        assert_eq!(parse_trial_list("1,x", 12), Err(NotANumber("x".into())));
        assert_eq!(parse_trial_list("-3", 12), Err(NotANumber("".into())));
        assert_eq!(parse_trial_list("1-2-3", 12), Err(NotANumber("2-3".into())));
        assert_eq!(parse_trial_list("0", 12), Err(Zero));
        assert_eq!(parse_trial_list("5-3", 12), Err(Reversed("5-3".into())));
        assert_eq!(
            parse_trial_list("13", 12),
            Err(OutOfRange {
                number: 13,
                count: 12
            })
        );
        assert_eq!(parse_trial_list("1-3,2", 12), Err(Duplicate(2)));
    }

    #[test]
    fn shards_parse_and_are_checked() {
        assert_eq!(parse_shard("0/3"), Ok(Shard { index: 0, count: 3 }));
        assert_eq!(parse_shard(" 2 / 3 "), Ok(Shard { index: 2, count: 3 }));
        for bad in ["3/3", "1/0", "x/2", "1", "-1/2"] {
            assert!(parse_shard(bad).is_err(), "{bad}");
        }
    }
}
