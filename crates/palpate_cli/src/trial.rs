//! `palpate trial [--scenario FILE] [--set KEY=VALUE]... [--package-path DIRS]...
//! [--seed S] [--trace FILE] N`: runs trial `N` (1-based, as in Table I) with each of the
//! scenario's strategies and prints its typed record as JSON (`docs/records.md`): every
//! iteration's outcome, contacts, plan and scoring. The command to look
//! into one row of the table; `--trace` also writes what happened in
//! detail (`docs/trace.md`), for `palpate plot`.

use std::path::PathBuf;

use crate::package_path::PackagePathArgs;
use crate::progress::Progress;
use crate::trials::{DEFAULT_SCENARIO, load_scenario};
use crate::{CliError, Outcome};
use palpate::study::parse_trial_list;
use palpate::trial::run_trial_traced;
use palpate::world::World;

/// The command's arguments.
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct TrialArgs {
    /// The scenario file (TOML).
    #[arg(long, default_value = DEFAULT_SCENARIO)]
    pub scenario: PathBuf,
    /// Override a scenario field: `section.key=value` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub overrides: Vec<palpate::scenario::ScenarioOverride>,
    /// Where the URDF's `package://` meshes are found.
    #[command(flatten)]
    pub packages: PackagePathArgs,
    /// Master seed (default: the scenario's `seed`).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Write the trial's trace (docs/trace.md) to this file.
    #[arg(long, value_name = "FILE")]
    pub trace: Option<PathBuf>,
    /// The trial, 1-based as in Table I.
    pub trial: String,
}

/// Runs the trial and returns its record as pretty JSON. The scenario and
/// the trial number are checked (as by `palpate trials`) before anything
/// runs.
pub fn run(args: &TrialArgs) -> Result<(String, Outcome), CliError> {
    let (scenario, strategies) =
        load_scenario(&args.scenario, &args.overrides, args.packages.search_path())?;
    let count = scenario.trials.len();
    let index = match parse_trial_list(&args.trial, count).as_deref() {
        Ok([index]) => *index,
        Ok(_) => {
            return Err(CliError::BadInput(format!(
                "trial {}: give one trial number (`palpate trials --trials` runs several)",
                args.trial
            )));
        }
        Err(e) => {
            return Err(CliError::BadInput(format!(
                "trial {}: {e} (scenario {})",
                args.trial,
                args.scenario.display()
            )));
        }
    };
    let seed = args.seed.unwrap_or(scenario.seed);
    let world = World::from_scenario(scenario).map_err(|e| CliError::BadInput(e.to_string()))?;
    let progress = Progress::new(strategies.len() as u64, &format!("trial {}", index + 1));
    let (record, trace) = run_trial_traced(
        &world,
        &strategies,
        index,
        seed,
        &|_| progress.inc(),
        args.trace.is_some(),
    )
    .map_err(|e| CliError::BadInput(e.to_string()))?;
    progress.finish();
    let json = serde_json::to_string_pretty(&record)
        .map_err(|e| CliError::BadInput(format!("cannot serialise the record: {e}")))?;
    let mut outcome = Outcome::Ok;
    if let (Some(path), Some(trace)) = (&args.trace, &trace)
        && let Err(e) = trace.write(path)
    {
        eprintln!("palpate: {e}");
        outcome = Outcome::OutputFailed;
    }
    Ok((json, outcome))
}
