//! The results of a set of trials: the typed records (`crate::records`), their
//! summary with the statistics that compare the strategies ([`summary`]),
//! the table in the layout of the paper's Table I ([`table`]) and the CSV
//! ([`csv`]).
//!
//! Everything in a [`TrialsReport`] except its [`Timing`] and the records'
//! `plan_secs` is a function of the scenario and the seed: the same seed
//! gives the same report, and the shards of a study merged give the report
//! one process would have written.

pub mod csv;
pub mod summary;
pub mod table;

use serde::{Deserialize, Serialize};

pub use crate::records::{
    BeliefSpread, ContactPhase, ContactRecord, Failure, GoalCandidate, GoalRefusal,
    IterationOutcome, IterationRecord, IterationScoring, IterationTiming, PlanRecord, PlanRefusal,
    PoseError, RetargetRecord, SCHEMA_VERSION, Setup, Shard, StrategyEnd, StrategyRecord,
    TrialRecord, TrialStep, UpdateRecord, WithdrawalRecord,
};
pub use summary::{NominalQuality, PhaseSecs, Summary, Timing};

/// The name serde writes for a unit variant (`fit`, `out_of_iterations`) or
/// the `kind` tag of a tagged one (`no_path`): how tables and CSV name an
/// enum value, so that they say what the JSON says.
pub(crate) fn variant_name<T: Serialize>(value: &T) -> String {
    match serde_json::to_value(value) {
        Ok(serde_json::Value::String(name)) => name,
        Ok(serde_json::Value::Object(map)) => map
            .get("kind")
            .and_then(serde_json::Value::as_str)
            .unwrap_or_default()
            .to_owned(),
        _ => String::new(),
    }
}

/// Everything `palpate trials --out` writes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrialsReport {
    /// [`SCHEMA_VERSION`] of the writer.
    pub schema_version: u32,
    /// The scenario file the trials came from.
    pub scenario: String,
    /// Fingerprint of the effective scenario (after `--set`), so that
    /// shards and resumed runs are only combined with their own kind.
    pub scenario_fingerprint: String,
    /// The master seed.
    pub seed: u64,
    /// The strategies, in the order of each record's `strategies`.
    pub strategies: Vec<String>,
    /// 1-based numbers of the trials the run was asked for (the whole
    /// selection, before sharding).
    pub selection: Vec<usize>,
    /// The share of the selection this report covers, if sharded.
    pub shard: Option<Shard>,
    /// True when every trial of the selection (or of the shard) is in
    /// `trials`; false after an interruption.
    pub complete: bool,
    /// One record per trial, in trial order.
    pub trials: Vec<TrialRecord>,
    /// Aggregates and statistics.
    pub summary: Summary,
    /// Wall-clock figures (the only part that varies between runs).
    pub timing: Timing,
}

impl TrialsReport {
    /// The report with every wall-clock figure set to zero (the records'
    /// and the summary's): what two runs of the same seed, or a sharded run
    /// merged and a single run, must agree on bit for bit.
    #[must_use]
    pub fn without_timings(mut self) -> Self {
        self.trials = self
            .trials
            .into_iter()
            .map(TrialRecord::without_timings)
            .collect();
        self.timing = Timing {
            median_plan_secs: std::collections::BTreeMap::new(),
            wall_secs: 0.0,
            phase_secs: PhaseSecs::default(),
        };
        self
    }
}
