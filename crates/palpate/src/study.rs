//! A study as `palpate trials` and the Python package run it: the run is
//! checked whole before any trial starts ([`prepare`]), then runs in
//! parallel with its journal, its traces and its final report
//! ([`execute`]).
//!
//! Everything that can be wrong with the request (the selection, the
//! output path, a journal to resume that is not there, the trace folder)
//! is found by [`prepare`]: a study takes minutes, and a typo must not cost
//! them. Then nothing sinks the run:
//! - a trial that fails inside (setup, planning, execution) is recorded as
//!   such and counted in the summary;
//! - each finished trial is appended to the journal (the output's stem
//!   with `.jsonl`) as it finishes, so a kill loses only the trials in
//!   flight, and a resumed run gives the report an uninterrupted run would
//!   have given;
//! - a stop flag starts no new trial and lets those in flight finish;
//! - the final JSON and CSV are written to temporary names and renamed; a
//!   failed write is reported beside the report, the journal keeping the
//!   records.

pub mod output;
pub mod selection;

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

pub use output::OutputFiles;
pub use selection::{TrialListError, parse_shard, parse_trial_list};

use crate::fingerprint::scenario_fingerprint;
use crate::journal::{Journal, JournalHeader};
use crate::report::{Shard, TrialRecord, TrialsReport};
use crate::scenario::Scenario;
use crate::strategies::StrategySpec;
use crate::trace::TrialTrace;
use crate::trials::{ReportHeader, RunHooks, nominal_quality, run_trials, strategy_names};
use crate::world::World;

/// What to run, besides the scenario and its strategies. The names of the
/// arguments in messages are the caller's (`--out` or `out=`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StudyRequest {
    /// How the report names the scenario (the path as the user gave it).
    pub label: String,
    /// The 0-based trials asked for, ascending (`None`: all of them).
    pub selection: Option<Vec<usize>>,
    /// The master seed (`None`: the scenario's `seed`).
    pub seed: Option<u64>,
    /// The share of the selection this run covers, if any.
    pub shard: Option<Shard>,
    /// Where the JSON report goes, the CSV and the journal beside it.
    pub out: Option<PathBuf>,
    /// Continue the journal beside `out` rather than start a new one.
    pub resume: bool,
    /// Write each trial's trace to `DIR/trial-N.trace.json` (created if
    /// missing).
    pub trace_dir: Option<PathBuf>,
    /// How the caller names `out`, `resume` and `trace_dir` in messages.
    pub argument_names: ArgumentNames,
}

/// How a caller spells the study's arguments, for its messages.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ArgumentNames {
    /// The output file's argument.
    pub out: &'static str,
    /// The resume switch.
    pub resume: &'static str,
    /// The trace folder's argument.
    pub trace: &'static str,
}

impl ArgumentNames {
    /// The command line's flags.
    pub const CLI: Self = Self {
        out: "--out",
        resume: "--resume",
        trace: "--trace",
    };
}

impl Default for ArgumentNames {
    fn default() -> Self {
        Self::CLI
    }
}

/// A study that cannot run, or whose world cannot be built. The message
/// names the file, the field or the argument.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct StudyError(pub String);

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

/// The files a run reads: the scenario and the files it names. The output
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

/// Checks the request against the scenario, without running anything.
///
/// # Errors
/// A [`StudyError`] naming the argument and what is wrong with it.
pub fn prepare(
    scenario: Scenario,
    strategies: Vec<StrategySpec>,
    request: StudyRequest,
) -> Result<Prepared, StudyError> {
    let names = &request.argument_names;
    let count = scenario.trials.len();
    let selection = request.selection.unwrap_or_else(|| (0..count).collect());
    if let Some(&index) = selection.iter().find(|&&i| i >= count) {
        return Err(StudyError(format!(
            "trial {} does not exist: the scenario {} has {count} trials",
            index + 1,
            scenario.source.display()
        )));
    }
    let inputs = input_files(&scenario);
    let out = request
        .out
        .as_deref()
        .map(|json| OutputFiles::new(json, &inputs, names.out))
        .transpose()
        .map_err(StudyError)?;
    if request.resume {
        match &out {
            None => {
                return Err(StudyError(format!(
                    "{}: needs {}, the report whose journal it finishes",
                    names.resume, names.out
                )));
            }
            Some(out) if !out.journal.is_file() => {
                return Err(StudyError(format!(
                    "{}: no journal {} to resume",
                    names.resume,
                    out.journal.display()
                )));
            }
            Some(_) => {}
        }
    }
    let header = ReportHeader {
        scenario: request.label,
        scenario_fingerprint: scenario_fingerprint(&scenario).map_err(StudyError)?,
        seed: request.seed.unwrap_or(scenario.seed),
        selection: selection.iter().map(|i| i + 1).collect(),
        shard: request.shard,
        strategies: strategy_names(&strategies),
    };
    let indices = header.covered().into_iter().map(|n| n - 1).collect();
    let trace_dir = request
        .trace_dir
        .as_deref()
        .map(|dir| trace_directory(dir, names.trace))
        .transpose()?;
    Ok(Prepared {
        scenario,
        strategies,
        indices,
        header,
        out,
        resume: request.resume,
        trace_dir,
    })
}

/// The trace folder, created if missing: it must be (or become) a
/// directory.
fn trace_directory(dir: &Path, argument: &str) -> Result<PathBuf, StudyError> {
    std::fs::create_dir_all(dir).map_err(|e| {
        StudyError(format!(
            "{argument} {}: not a directory: {e}",
            dir.display()
        ))
    })?;
    Ok(dir.to_path_buf())
}

/// The file of trial `trial`'s (1-based) trace in `dir`.
#[must_use]
pub fn trace_file(dir: &Path, trial: usize) -> PathBuf {
    dir.join(format!("trial-{trial}.trace.json"))
}

/// What the caller hears of a study while it runs: a progress display in
/// the command line, a callback in Python.
pub trait StudyProgress: Sync {
    /// The run starts: `strategy_runs` strategy runs are left to do (one
    /// per strategy and trial not yet in the journal).
    fn begin(&self, strategy_runs: u64);
    /// One strategy run of the 1-based `trial` finished.
    fn strategy_done(&self, trial: usize, strategy: &str);
    /// The run is over (finished or stopped).
    fn finish(&self);
}

/// A study heard by no one.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl StudyProgress for Silent {
    fn begin(&self, _: u64) {}
    fn strategy_done(&self, _: usize, _: &str) {}
    fn finish(&self) {}
}

/// How a run ended.
#[derive(Debug)]
pub struct Executed {
    /// The report of the finished trials (those of the journal included).
    pub report: TrialsReport,
    /// A stop was requested: the report is partial.
    pub interrupted: bool,
    /// Why an output could not be written (the journal, a trace or the
    /// final files), if one could not.
    pub write_error: Option<String>,
}

/// Runs a prepared study in parallel, journaling each finished trial, and
/// writes the output files. `stop` is checked before each trial starts.
///
/// # Errors
/// A [`StudyError`] when the world cannot be built from the scenario, or
/// the journal cannot be created or resumed; nothing has run then.
pub fn execute(
    prepared: Prepared,
    progress: &dyn StudyProgress,
    stop: &AtomicBool,
) -> Result<Executed, StudyError> {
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
    let world = World::from_scenario(scenario).map_err(|e| StudyError(e.to_string()))?;
    let journal_header = JournalHeader::of(&header);
    let journal_error = |e: crate::journal::JournalError| StudyError(e.to_string());
    let (journal, done) = match &out {
        None => (None, Vec::new()),
        Some(files) if resume => {
            let (journal, done) =
                Journal::resume(&files.journal, &journal_header).map_err(journal_error)?;
            (Some(journal), done)
        }
        Some(files) => {
            let journal =
                Journal::create(&files.journal, &journal_header).map_err(journal_error)?;
            files.remove_stale().map_err(StudyError)?;
            (Some(journal), Vec::new())
        }
    };
    let remaining: Vec<usize> = indices
        .iter()
        .copied()
        .filter(|&i| done.iter().all(|r: &TrialRecord| r.index != i + 1))
        .collect();
    let nominal = nominal_quality(&world);
    progress.begin((remaining.len() * strategies.len()) as u64);
    // The first journal or trace write that failed.
    let first_write_error = Mutex::new(None::<String>);
    let keep_error = |e: String| {
        let mut slot = first_write_error
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        slot.get_or_insert(e);
    };
    let on_trial_done = |record: &TrialRecord| {
        if let Some(journal) = &journal
            && let Err(e) = journal.append(record)
        {
            keep_error(e.to_string());
        }
    };
    let on_trace = |trace: &TrialTrace| {
        if let Some(dir) = &trace_dir
            && let Err(e) = trace.write(&trace_file(dir, trace.trial))
        {
            keep_error(e);
        }
    };
    let hooks = RunHooks {
        on_strategy_done: &|trial, strategy| progress.strategy_done(trial, strategy),
        on_trial_done: &on_trial_done,
        stop,
        on_trace: trace_dir
            .is_some()
            .then_some(&on_trace as &(dyn Fn(&TrialTrace) + Sync)),
    };
    let fresh = run_trials(&world, &strategies, &remaining, header.seed, &hooks)
        .map_err(|e| StudyError(e.to_string()))?;
    progress.finish();
    let interrupted = stop.load(Ordering::SeqCst) && fresh.len() < remaining.len();
    let mut trials = done;
    trials.extend(fresh);
    let report = header.report(trials, nominal, started.elapsed().as_secs_f64());
    let mut write_error = first_write_error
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
