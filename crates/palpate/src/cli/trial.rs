//! `palpate trial [--scenario FILE] [--seed S] N`: runs trial `N` (1-based,
//! as in Table I) with the three strategies and prints its record as JSON,
//! with what every iteration ended in: the command to look into one row of
//! the table.

use std::path::PathBuf;

use super::trials::{DEFAULT_SCENARIO, TrialsArgs, parse_trial_list, prepare, trial_error};
use super::{CliError, Outcome};
use crate::world::World;

/// The command's arguments.
#[derive(Debug, Clone, PartialEq, Eq, clap::Args)]
pub struct TrialArgs {
    /// The scenario file (TOML).
    #[arg(long, default_value = DEFAULT_SCENARIO)]
    pub scenario: PathBuf,
    /// Master seed (default: the scenario's `seed`).
    #[arg(long)]
    pub seed: Option<u64>,
    /// The trial, 1-based as in Table I.
    pub trial: String,
}

/// Runs the trial and returns its record as pretty JSON. The scenario and
/// the trial number are checked (as by `palpate trials`) before anything
/// runs.
pub fn run(args: &TrialArgs) -> Result<(String, Outcome), CliError> {
    let prepared = prepare(&TrialsArgs {
        seed: args.seed,
        ..TrialsArgs::for_scenario(&args.scenario)
    })?;
    let count = prepared.scenario.trials.len();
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
    let source = prepared.scenario.source.clone();
    let world =
        World::from_scenario(prepared.scenario).map_err(|e| CliError::BadInput(e.to_string()))?;
    let record = crate::trial::run_trial(&world, index, prepared.seed)
        .map_err(|e| trial_error(&source, e))?;
    let json = serde_json::to_string_pretty(&record)
        .map_err(|e| CliError::BadInput(format!("cannot serialise the record: {e}")))?;
    Ok((json, Outcome::Ok))
}
