//! `run_study`: a study as `palpate trials` runs it (`palpate::study`),
//! with the same checks, journal, resume, shards and output files, the GIL
//! released while the trials run, and progress and Ctrl-C heard through
//! the GIL between strategy runs.

use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use palpate::study::{self, ArgumentNames, StudyProgress, StudyRequest};
use pyo3::prelude::*;

use crate::errors::study_error;
use crate::scenario::Scenario;

/// How the Python package names the study's arguments in messages.
const PYTHON_NAMES: ArgumentNames = ArgumentNames {
    out: "out=",
    resume: "resume=",
    trace: "trace_dir=",
};

/// What a study gives Python: the report as JSON, its CSV, whether a stop
/// (Ctrl-C) cut it short, and the first output that could not be written.
type StudyTexts = (String, String, bool, Option<String>);

/// Progress through a Python callable `callback(done, total)`, and the stop
/// flag raised when Python has a signal pending (Ctrl-C): the trials in
/// flight finish, no new one starts, and the journal keeps them all.
struct PythonProgress<'a> {
    callback: Option<Py<PyAny>>,
    done: AtomicU64,
    total: AtomicU64,
    stop: &'a AtomicBool,
    /// The first error the callback or the signal check raised.
    error: Mutex<Option<PyErr>>,
}

impl PythonProgress<'_> {
    fn keep(&self, error: PyErr) {
        self.stop.store(true, Ordering::SeqCst);
        let mut slot = self
            .error
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        slot.get_or_insert(error);
    }

    fn report(&self) {
        let (done, total) = (
            self.done.load(Ordering::SeqCst),
            self.total.load(Ordering::SeqCst),
        );
        let heard = Python::attach(|py| {
            py.check_signals()?;
            if let Some(callback) = &self.callback {
                callback.call1(py, (done, total))?;
            }
            Ok::<_, PyErr>(())
        });
        if let Err(e) = heard {
            self.keep(e);
        }
    }
}

impl StudyProgress for PythonProgress<'_> {
    fn begin(&self, strategy_runs: u64) {
        self.total.store(strategy_runs, Ordering::SeqCst);
        self.report();
    }
    fn strategy_done(&self, _: usize, _: &str) {
        self.done.fetch_add(1, Ordering::SeqCst);
        self.report();
    }
    fn finish(&self) {}
}

/// Runs the study: `trials` is a 1-based list such as `1,3,5-8` (all when
/// `None`) and `shard` is `I/N`, both read as the CLI reads them, and `progress` is called as `progress(done, total)`
/// after each strategy run.
#[pyfunction]
#[pyo3(signature = (scenario, trials = None, seed = None, shard = None, out = None, resume = false, trace_dir = None, progress = None))]
#[allow(clippy::too_many_arguments)] // Python's keyword arguments, one each.
pub fn run_study(
    py: Python<'_>,
    scenario: &Scenario,
    trials: Option<String>,
    seed: Option<u64>,
    shard: Option<String>,
    out: Option<PathBuf>,
    resume: bool,
    trace_dir: Option<PathBuf>,
    progress: Option<Py<PyAny>>,
) -> PyResult<StudyTexts> {
    let shard = shard
        .as_deref()
        .map(study::parse_shard)
        .transpose()
        .map_err(|e| study_error(py, e.replace("--shard", "shard=")))?;
    let count = scenario.scenario.trials.len();
    let selection = trials
        .as_deref()
        .map(|list| {
            study::parse_trial_list(list, count).map_err(|e| {
                study_error(
                    py,
                    format!("trials={list:?}: {e} (scenario {})", scenario.label),
                )
            })
        })
        .transpose()?;
    let request = StudyRequest {
        label: scenario.label.clone(),
        selection,
        seed,
        shard,
        out,
        resume,
        trace_dir,
        argument_names: PYTHON_NAMES,
    };
    let prepared = study::prepare(
        scenario.scenario.clone(),
        scenario.strategies.clone(),
        request,
    )
    .map_err(|e| study_error(py, e.to_string()))?;
    let stop = AtomicBool::new(false);
    let heard = PythonProgress {
        callback: progress,
        done: AtomicU64::new(0),
        total: AtomicU64::new(0),
        stop: &stop,
        error: Mutex::new(None),
    };
    let executed = py
        .detach(|| study::execute(prepared, &heard, &stop))
        .map_err(|e| study_error(py, e.to_string()))?;
    let csv = executed
        .report
        .to_csv()
        .map_err(|e| study_error(py, format!("cannot write the CSV: {e}")))?;
    let json = serde_json::to_string(&executed.report)
        .map_err(|e| study_error(py, format!("cannot serialise the report: {e}")))?;
    // A Ctrl-C is raised again once the trials in flight have finished
    // and reached the journal; the callback's own errors likewise.
    if let Some(error) = heard
        .error
        .into_inner()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
        && !error.is_instance_of::<pyo3::exceptions::PyKeyboardInterrupt>(py)
    {
        return Err(error);
    }
    Ok((json, csv, executed.interrupted, executed.write_error))
}
