//! `palpate trials [--scenario FILE] [--trials LIST] [--seed S] [--out
//! FILE]`: runs the scenario's trials (all, or the 1-based `LIST` such as
//! `1,3,5-8`) with the three strategies, prints the table in the layout of
//! the paper's Table I and, with `--out`, writes the report as JSON to
//! `FILE` and as CSV beside it (same stem, `.csv`).
//!
//! Everything that can be wrong with the input (the scenario file, the
//! list, the output path) is checked by [`prepare`] before any trial runs:
//! a run of the twelve trials takes minutes, and a typo must not cost them.

use std::path::{Path, PathBuf};
use std::time::Duration;

use indicatif::{ProgressBar, ProgressStyle};

use super::{CliError, Outcome};
use crate::report::TrialsReport;
use crate::scenario::Scenario;
use crate::trial::TrialError;
use crate::world::World;

/// The scenario `palpate trials` runs when `--scenario` is not given
/// (relative to the current directory).
pub const DEFAULT_SCENARIO: &str = "scenarios/justin_mug.toml";

/// The command's arguments.
#[derive(Debug, Clone, PartialEq, Eq, clap::Args)]
pub struct TrialsArgs {
    /// The scenario file (TOML).
    #[arg(long, default_value = DEFAULT_SCENARIO)]
    pub scenario: PathBuf,
    /// The trials to run, 1-based as in Table I: `1,3,5-8` (default: all).
    #[arg(long, value_name = "LIST")]
    pub trials: Option<String>,
    /// Master seed (default: the scenario's `seed`).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Write the report as JSON to this file and as CSV beside it (same
    /// stem, `.csv`).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

impl TrialsArgs {
    /// The arguments of a run of every trial of `scenario` with its seed
    /// and no output file.
    #[must_use]
    pub fn for_scenario(scenario: impl Into<PathBuf>) -> Self {
        Self {
            scenario: scenario.into(),
            trials: None,
            seed: None,
            out: None,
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

/// A checked run: everything [`execute`] needs, with nothing left to fail
/// on the input's account except what only building the world can find
/// (the URDF, the mesh).
#[derive(Debug, Clone)]
pub struct Prepared {
    /// The loaded, validated scenario.
    pub scenario: Scenario,
    /// The 0-based indices of the trials to run, ascending.
    pub indices: Vec<usize>,
    /// The master seed.
    pub seed: u64,
    /// Where to write the JSON and the CSV, if anywhere.
    pub out: Option<OutputFiles>,
}

/// The files `--out` writes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputFiles {
    /// The JSON report (the `--out` argument).
    pub json: PathBuf,
    /// The CSV beside it: same stem, `.csv`.
    pub csv: PathBuf,
}

impl OutputFiles {
    /// The output files of `--out json`; the JSON file must not itself be
    /// a `.csv` file (the CSV would overwrite it) and its directory must
    /// exist.
    pub fn new(json: &Path) -> Result<Self, CliError> {
        let csv = json.with_extension("csv");
        if csv == json {
            return Err(CliError::BadInput(format!(
                "--out {}: the JSON file must not end in .csv (the CSV is written beside it)",
                json.display()
            )));
        }
        let dir = json.parent().filter(|d| !d.as_os_str().is_empty());
        if let Some(dir) = dir
            && !dir.is_dir()
        {
            return Err(CliError::BadInput(format!(
                "--out {}: directory {} does not exist",
                json.display(),
                dir.display()
            )));
        }
        Ok(Self {
            json: json.to_path_buf(),
            csv,
        })
    }

    /// Writes the report as pretty JSON and as CSV.
    pub fn write(&self, report: &TrialsReport) -> Result<(), CliError> {
        let json = serde_json::to_string_pretty(report)
            .map_err(|e| CliError::BadInput(format!("cannot serialise the report: {e}")))?;
        for (path, text) in [(&self.json, json + "\n"), (&self.csv, report.to_csv())] {
            std::fs::write(path, text).map_err(|e| {
                CliError::BadInput(format!("{}: cannot write: {e}", path.display()))
            })?;
        }
        Ok(())
    }
}

/// Checks the arguments and loads the scenario, without running anything.
/// Errors name the file and the field (scenario errors) or the flag.
pub fn prepare(args: &TrialsArgs) -> Result<Prepared, CliError> {
    let scenario = Scenario::load(&args.scenario).map_err(|e| CliError::BadInput(e.to_string()))?;
    let count = scenario.trials.len();
    let indices = match &args.trials {
        Some(list) => parse_trial_list(list, count).map_err(|e| {
            CliError::BadInput(format!(
                "--trials {list}: {e} (scenario {})",
                args.scenario.display()
            ))
        })?,
        None => (0..count).collect(),
    };
    let out = args.out.as_deref().map(OutputFiles::new).transpose()?;
    Ok(Prepared {
        seed: args.seed.unwrap_or(scenario.seed),
        scenario,
        indices,
        out,
    })
}

/// Runs a prepared set of trials in parallel with a progress bar on
/// standard error (hidden when standard error is not a terminal) and
/// writes the output files. Returns the report.
pub fn execute(prepared: Prepared) -> Result<TrialsReport, CliError> {
    let Prepared {
        scenario,
        indices,
        seed,
        out,
    } = prepared;
    let source = scenario.source.clone();
    let world = World::from_scenario(scenario).map_err(|e| CliError::BadInput(e.to_string()))?;
    let bar = ProgressBar::new(indices.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("trials {pos}/{len} [{bar:30}] {elapsed_precise}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    // The elapsed time must advance while the first (long) trials run.
    bar.enable_steady_tick(Duration::from_secs(1));
    let result = crate::trials::run_trials(&world, &indices, seed, &|_| bar.inc(1));
    bar.finish_and_clear();
    let report = result.map_err(|e| trial_error(&source, e))?;
    if let Some(out) = &out {
        out.write(&report)?;
    }
    Ok(report)
}

/// A trial that cannot run is the scenario's fault (values no part can use,
/// an unreachable grasp): unusable input, exit code 2, the message naming
/// the scenario file (a world error names it already).
pub(super) fn trial_error(scenario: &Path, error: TrialError) -> CliError {
    match error {
        TrialError::World(e) => CliError::BadInput(e.to_string()),
        e => CliError::BadInput(format!("{}: {e}", scenario.display())),
    }
}

/// The command: prepares (every input check), runs, and returns the table.
pub fn run(args: &TrialsArgs) -> Result<(String, Outcome), CliError> {
    let report = execute(prepare(args)?)?;
    Ok((report.to_table(), Outcome::Ok))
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
        assert_eq!(
            parse_trial_list("10-13", 12),
            Err(OutOfRange {
                number: 13,
                count: 12
            })
        );
        assert_eq!(parse_trial_list("1-3,2", 12), Err(Duplicate(2)));
    }

    #[test]
    fn out_must_not_be_a_csv_or_in_a_missing_directory() {
        assert!(OutputFiles::new(Path::new("table.csv")).is_err());
        assert!(OutputFiles::new(Path::new("/nonexistent-palpate-dir/t.json")).is_err());
        let files = OutputFiles::new(Path::new("table.json")).unwrap();
        assert_eq!(files.csv, Path::new("table.csv"));
        let files = OutputFiles::new(Path::new("table")).unwrap();
        assert_eq!(files.csv, Path::new("table.csv"));
    }
}
