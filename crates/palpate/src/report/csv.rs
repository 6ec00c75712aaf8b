//! The report as CSV for a spreadsheet: one row per trial and strategy
//! (long format, so a new strategy adds rows, not columns), with the setup's
//! outcome, the injected and initial errors, how the run ended and why, the
//! iterations, touches, final goal error, quality and times.

use serde::Serialize;

use super::{TrialsReport, variant_name};
use crate::records::{IterationOutcome, Setup, TrialRecord};

/// One CSV row.
#[derive(Debug, Serialize)]
struct Row<'a> {
    trial: usize,
    trial_seed: u64,
    injected_linear_m: f64,
    injected_angular: f64,
    setup: &'static str,
    setup_failure: String,
    initial_linear_m: Option<f64>,
    initial_angular: Option<f64>,
    cloud_points: Option<usize>,
    strategy: &'a str,
    success: Option<bool>,
    end: String,
    end_detail: String,
    iterations: Option<usize>,
    approach_contacts: Option<usize>,
    quality: Option<f64>,
    final_goal_linear_m: Option<f64>,
    final_goal_angular: Option<f64>,
    executed_secs: Option<f64>,
    simulated_secs: Option<f64>,
    total_plan_secs: Option<f64>,
}

fn rows<'a>(t: &'a TrialRecord) -> Vec<Row<'a>> {
    let base = |strategy: &'a str| Row {
        trial: t.index,
        trial_seed: t.seed,
        injected_linear_m: t.injected_error.linear_m,
        injected_angular: t.injected_error.angular,
        setup: "fitted",
        setup_failure: String::new(),
        initial_linear_m: None,
        initial_angular: None,
        cloud_points: None,
        strategy,
        success: None,
        end: String::new(),
        end_detail: String::new(),
        iterations: None,
        approach_contacts: None,
        quality: None,
        final_goal_linear_m: None,
        final_goal_angular: None,
        executed_secs: None,
        simulated_secs: None,
        total_plan_secs: None,
    };
    let (initial_error, cloud_points) = match &t.setup {
        Setup::Failed(f) => {
            return vec![Row {
                setup: "failed",
                setup_failure: format!("{}: {}", variant_name(&f.step), f.detail),
                ..base("")
            }];
        }
        Setup::Fitted {
            initial_error,
            cloud_points,
            ..
        } => (*initial_error, *cloud_points),
    };
    t.strategies
        .iter()
        .map(|s| {
            let last = s.iterations.last();
            let end_detail = match last.map(|i| &i.outcome) {
                Some(IterationOutcome::Failed(f)) => {
                    format!("{}: {}", variant_name(&f.step), f.detail)
                }
                Some(IterationOutcome::NoPlan) => last
                    .map(|i| {
                        i.refusals
                            .iter()
                            .map(|r| format!("p{}: {}", r.hypothesis, variant_name(&r.reason)))
                            .collect::<Vec<_>>()
                            .join("; ")
                    })
                    .unwrap_or_default(),
                _ => String::new(),
            };
            Row {
                initial_linear_m: Some(initial_error.linear_m),
                initial_angular: Some(initial_error.angular),
                cloud_points: Some(cloud_points),
                success: Some(s.success),
                end: variant_name(&s.end),
                end_detail,
                iterations: Some(s.iteration_count()),
                approach_contacts: Some(s.approach_contacts()),
                quality: Some(s.quality),
                final_goal_linear_m: last.and_then(|i| i.scoring.goal_error).map(|e| e.linear_m),
                final_goal_angular: last.and_then(|i| i.scoring.goal_error).map(|e| e.angular),
                executed_secs: Some(s.executed_secs()),
                simulated_secs: Some(s.simulated_secs),
                total_plan_secs: Some(s.plan_secs().iter().sum()),
                ..base(s.strategy.as_str())
            }
        })
        .collect()
}

/// The CSV text of `trials`' rows, with the header.
fn csv_of<'a>(trials: impl IntoIterator<Item = &'a TrialRecord>) -> Result<String, csv::Error> {
    let mut writer = csv::Writer::from_writer(Vec::new());
    for t in trials {
        for row in rows(t) {
            writer.serialize(row)?;
        }
    }
    let bytes = writer
        .into_inner()
        .map_err(|e| csv::Error::from(e.into_error()))?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

impl TrialsReport {
    /// The CSV text: a header, then one row per trial and strategy (one row
    /// with `setup = failed` for a trial whose setup failed).
    ///
    /// # Errors
    /// A [`csv::Error`] if a row cannot be serialised (it cannot, for these
    /// types; the error is passed on rather than hidden).
    pub fn to_csv(&self) -> Result<String, csv::Error> {
        csv_of(&self.trials)
    }
}

impl TrialRecord {
    /// This trial's rows of a report's CSV ([`TrialsReport::to_csv`]), with
    /// the header: what the Python package's `to_dataframe()` reads.
    ///
    /// # Errors
    /// As [`TrialsReport::to_csv`].
    pub fn to_csv(&self) -> Result<String, csv::Error> {
        csv_of([self])
    }
}
