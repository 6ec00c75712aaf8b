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
use std::sync::OnceLock;
use std::sync::atomic::AtomicBool;

use crate::package_path::PackagePathArgs;
use crate::progress::Progress;
use crate::{CliError, Outcome};
use palpate::scenario::{PackagePath, Scenario, ScenarioOverride};
use palpate::strategies::{Registry, StrategySpec};
use palpate::study::{
    self, ArgumentNames, Executed, Prepared, StudyProgress, StudyRequest, parse_shard,
    parse_trial_list,
};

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

/// Checks the arguments and loads the scenario, without running anything.
/// Errors name the file and the field (scenario errors) or the flag.
pub fn prepare(args: &TrialsArgs) -> Result<Prepared, CliError> {
    let (scenario, strategies) =
        load_scenario(&args.scenario, &args.overrides, args.packages.search_path())?;
    let count = scenario.trials.len();
    let selection = args
        .trials
        .as_deref()
        .map(|list| {
            parse_trial_list(list, count).map_err(|e| {
                CliError::BadInput(format!(
                    "--trials {list}: {e} (scenario {})",
                    args.scenario.display()
                ))
            })
        })
        .transpose()?;
    let shard = args
        .shard
        .as_deref()
        .map(parse_shard)
        .transpose()
        .map_err(CliError::BadInput)?;
    let request = StudyRequest {
        label: args.scenario.display().to_string(),
        selection,
        seed: args.seed,
        shard,
        out: args.out.clone(),
        resume: args.resume,
        trace_dir: args.trace.clone(),
        argument_names: ArgumentNames::CLI,
    };
    study::prepare(scenario, strategies, request).map_err(|e| CliError::BadInput(e.to_string()))
}

/// Runs a prepared set of trials in parallel with progress on standard
/// error, journaling each finished trial, and writes the output files.
/// `stop` is checked before each trial starts.
pub fn execute(prepared: Prepared, stop: &AtomicBool) -> Result<Executed, CliError> {
    let progress = ProgressOnStderr::default();
    study::execute(prepared, &progress, stop).map_err(|e| CliError::BadInput(e.to_string()))
}

/// The study's progress as [`Progress`] shows it, made once the run knows
/// how many strategy runs are left.
#[derive(Default)]
struct ProgressOnStderr(OnceLock<Progress>);

impl StudyProgress for ProgressOnStderr {
    fn begin(&self, strategy_runs: u64) {
        let _ = self.0.set(Progress::new(strategy_runs, "trials"));
    }
    fn strategy_done(&self, _: usize, _: &str) {
        if let Some(progress) = self.0.get() {
            progress.inc();
        }
    }
    fn finish(&self) {
        if let Some(progress) = self.0.get() {
            progress.finish();
        }
    }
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
