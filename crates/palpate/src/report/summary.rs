//! The summary below the table: per strategy the success rate with a Wilson
//! interval and the mean iterations with a t interval; for each pair of
//! strategies, on the same trials, McNemar on success and Wilcoxon, sign
//! test and a bootstrap interval on iterations (`palpate_stats`); and the
//! single attempt's success against the initial error. Deterministic: the
//! bootstrap is seeded from the report's seed.

use std::collections::BTreeMap;

use palpate_geometry::rng::derive_seed;
use palpate_stats::Interval;
use palpate_stats::binned::{Bin, binned_rate};
use palpate_stats::mean::{MeanEstimate, mean_interval};
use palpate_stats::paired::PairedComparison;
use palpate_stats::proportion::wilson_interval;
use serde::{Deserialize, Serialize};

use super::variant_name;
use crate::records::TrialRecord;
use crate::records::strategy_names::{REGRASP, SINGLE};

/// Confidence of every interval in the summary.
pub const CONFIDENCE: f64 = 0.95;
/// Bootstrap resamples of the paired mean difference.
pub const BOOTSTRAP_RESAMPLES: usize = 10_000;
/// Width of the initial-error bins of the single attempt's success (m).
pub const ERROR_BIN_M: f64 = 0.01;

/// The nominal grasp quality: the grasp planned and closed with the true
/// pose known, over several planner seeds derived from the scenario's own
/// seed (not the run's), so it is a property of the scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NominalQuality {
    /// Mean Ferrari-Canny epsilon over the runs (0 for a run that did not
    /// close in force closure).
    pub mean: f64,
    /// Sample standard deviation over the runs.
    pub std_dev: f64,
    /// Smallest epsilon.
    pub min: f64,
    /// Largest epsilon.
    pub max: f64,
    /// The epsilon of every run.
    pub runs: Vec<f64>,
}

impl NominalQuality {
    /// Aggregates the epsilons of the nominal runs.
    #[must_use]
    pub fn from_runs(runs: Vec<f64>) -> Self {
        let estimate = mean_interval(&runs, CONFIDENCE);
        Self {
            mean: estimate.mean,
            std_dev: estimate.std_dev,
            min: runs.iter().copied().fold(f64::INFINITY, f64::min),
            max: runs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            runs,
        }
    }
}

/// Aggregates of one strategy over the trials whose setup succeeded.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StrategySummary {
    /// The strategy's name.
    pub strategy: String,
    /// Runs (trials whose setup succeeded).
    pub runs: usize,
    /// Runs ending in a grasp.
    pub successes: usize,
    /// Wilson interval of the success rate.
    pub success_interval: Interval,
    /// How the runs ended, by [`super::StrategyEnd`] (snake_case names).
    pub ends: BTreeMap<String, usize>,
    /// Iterations over every run.
    pub iterations_all: MeanEstimate,
    /// Iterations over the successful runs.
    pub iterations_successful: MeanEstimate,
    /// Iterations that ended in a touch on the approach, per run.
    pub approach_contacts: MeanEstimate,
    /// Final quality over the successful runs.
    pub quality: MeanEstimate,
    /// `quality.mean / nominal_quality.mean` (0 without a nominal).
    pub quality_ratio_to_nominal: f64,
}

/// Two strategies compared on the same trials.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Comparison {
    /// The first strategy (`a`).
    pub a: String,
    /// The second strategy (`b`); differences are `b - a`.
    pub b: String,
    /// The tests.
    pub paired: PairedComparison,
}

/// The single attempt's success in bins of the initial linear error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ErrorBins {
    /// The strategy.
    pub strategy: String,
    /// Bins of [`ERROR_BIN_M`] of the initial linear error (m).
    pub bins: Vec<Bin>,
}

/// The summary below the table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Summary {
    /// Trials recorded.
    pub trials: usize,
    /// Trials whose setup (capture, fit) failed, by step.
    pub setup_failures: BTreeMap<String, usize>,
    /// Quality of the nominal grasp (the grasp closed at the true pose).
    pub nominal_quality: NominalQuality,
    /// One entry per strategy, in the report's order.
    pub strategies: Vec<StrategySummary>,
    /// Every pair of strategies, in the report's order.
    pub comparisons: Vec<Comparison>,
    /// Success of the first strategy (the single attempt) against the
    /// initial error.
    pub success_by_initial_error: ErrorBins,
}

/// Wall-clock figures: the only part of a report that differs between two
/// runs of the same seed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Timing {
    /// Median plan time per strategy (s), over every plan it made.
    pub median_plan_secs: BTreeMap<String, f64>,
    /// Wall time of the run (s); for a merged report, the sum over shards.
    pub wall_secs: f64,
    /// Where the trials' time went, summed over every trial and strategy.
    /// Zero in reports written before it existed.
    #[serde(default)]
    pub phase_secs: PhaseSecs,
}

/// Wall-clock seconds by phase, summed over trials (each trial's thread
/// counts its own time, so on several threads the sum exceeds the wall
/// time).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseSecs {
    /// Capture and fit of each trial's initial belief (shared by its
    /// strategies).
    pub setup: f64,
    /// Planning, every goal tried.
    pub plan: f64,
    /// The testbed's approaches and hand closures.
    pub execute: f64,
    /// Belief updates (and re-fits of a tracked object).
    pub update: f64,
    /// Withdrawals.
    pub withdraw: f64,
}

impl PhaseSecs {
    /// The totals of `trials`. A trial that ran ReGrasp gave the single
    /// attempt ReGrasp's first iteration (`palpate::trial`): its times are
    /// counted once, under ReGrasp.
    #[must_use]
    pub fn of(trials: &[TrialRecord]) -> Self {
        let mut total = Self::default();
        for t in trials {
            total.setup += t.setup_secs;
            let shared = t.strategy(REGRASP).is_some();
            let counted = t
                .strategies
                .iter()
                .filter(|s| !(shared && s.strategy == SINGLE));
            for i in counted.flat_map(|s| &s.iterations) {
                total.plan += i.plan_secs;
                total.execute += i.timing.execute_secs;
                total.update += i.timing.update_secs;
                total.withdraw += i.timing.withdraw_secs;
            }
        }
        total
    }

    /// The phases, named, in the order the report prints them.
    #[must_use]
    pub fn named(&self) -> [(&'static str, f64); 5] {
        [
            ("setup", self.setup),
            ("plan", self.plan),
            ("execute", self.execute),
            ("update", self.update),
            ("withdraw", self.withdraw),
        ]
    }
}

fn median(mut values: Vec<f64>) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    values.sort_by(f64::total_cmp);
    let mid = values.len() / 2;
    if values.len() % 2 == 1 {
        values[mid]
    } else {
        0.5 * (values[mid - 1] + values[mid])
    }
}

impl Timing {
    /// Timings of `trials` and the run's wall time.
    #[must_use]
    pub fn from_trials(trials: &[TrialRecord], strategies: &[String], wall_secs: f64) -> Self {
        let median_plan_secs = strategies
            .iter()
            .map(|name| {
                let secs = trials
                    .iter()
                    .filter_map(|t| t.strategy(name))
                    .flat_map(|s| s.plan_secs())
                    .collect();
                (name.clone(), median(secs))
            })
            .collect();
        Self {
            median_plan_secs,
            wall_secs,
            phase_secs: PhaseSecs::of(trials),
        }
    }
}

impl Summary {
    /// Aggregates the trial records (in trial order) of `strategies`; `seed`
    /// seeds the bootstrap.
    #[must_use]
    pub fn from_trials(
        trials: &[TrialRecord],
        strategies: &[String],
        nominal_quality: NominalQuality,
        seed: u64,
    ) -> Self {
        let mut setup_failures = BTreeMap::new();
        for t in trials {
            if let super::Setup::Failed(f) = &t.setup {
                *setup_failures.entry(variant_name(&f.step)).or_insert(0) += 1;
            }
        }
        // Only trials in which every strategy ran are compared, so that the
        // pairs are truly paired.
        let fitted: Vec<&TrialRecord> = trials
            .iter()
            .filter(|t| strategies.iter().all(|s| t.strategy(s).is_some()))
            .collect();
        let per_strategy = strategies
            .iter()
            .map(|name| summarise(name, &fitted, nominal_quality.mean))
            .collect();
        let mut comparisons = Vec::new();
        for (i, a) in strategies.iter().enumerate() {
            for (j, b) in strategies.iter().enumerate().skip(i + 1) {
                let column = |name: &str| -> (Vec<bool>, Vec<f64>) {
                    fitted
                        .iter()
                        .filter_map(|t| t.strategy(name))
                        .map(|s| (s.success, s.iteration_count() as f64))
                        .unzip()
                };
                let (a_success, a_iterations) = column(a);
                let (b_success, b_iterations) = column(b);
                let pair_seed = derive_seed(seed, (i * strategies.len() + j) as u64);
                if let Ok(paired) = PairedComparison::new(
                    &a_success,
                    &b_success,
                    &a_iterations,
                    &b_iterations,
                    BOOTSTRAP_RESAMPLES,
                    pair_seed,
                ) {
                    comparisons.push(Comparison {
                        a: a.clone(),
                        b: b.clone(),
                        paired,
                    });
                }
            }
        }
        let first = strategies.first().cloned().unwrap_or_default();
        let points: Vec<(f64, bool)> = fitted
            .iter()
            .filter_map(|t| Some((t.initial_error()?.linear_m, t.strategy(&first)?.success)))
            .collect();
        let top = points.iter().map(|p| p.0).fold(0.0, f64::max);
        let bins = (top / ERROR_BIN_M).floor() as usize + 1;
        let edges: Vec<f64> = (0..=bins).map(|k| k as f64 * ERROR_BIN_M).collect();
        Self {
            trials: trials.len(),
            setup_failures,
            nominal_quality,
            strategies: per_strategy,
            comparisons,
            success_by_initial_error: ErrorBins {
                strategy: first,
                bins: binned_rate(&points, &edges, CONFIDENCE),
            },
        }
    }

    /// The summary of `strategy`.
    #[must_use]
    pub fn strategy(&self, strategy: &str) -> Option<&StrategySummary> {
        self.strategies.iter().find(|s| s.strategy == strategy)
    }
}

fn summarise(name: &str, trials: &[&TrialRecord], nominal: f64) -> StrategySummary {
    let runs: Vec<_> = trials.iter().filter_map(|t| t.strategy(name)).collect();
    let successes = runs.iter().filter(|s| s.success).count();
    let mut ends = BTreeMap::new();
    for s in &runs {
        *ends.entry(variant_name(&s.end)).or_insert(0) += 1;
    }
    let iterations = |only_successes: bool| -> Vec<f64> {
        runs.iter()
            .filter(|s| s.success || !only_successes)
            .map(|s| s.iteration_count() as f64)
            .collect()
    };
    let quality: Vec<f64> = runs
        .iter()
        .filter(|s| s.success)
        .map(|s| s.quality)
        .collect();
    let quality = mean_interval(&quality, CONFIDENCE);
    let contacts: Vec<f64> = runs.iter().map(|s| s.approach_contacts() as f64).collect();
    StrategySummary {
        strategy: name.to_owned(),
        runs: runs.len(),
        successes,
        success_interval: wilson_interval(successes as u64, runs.len() as u64, CONFIDENCE),
        ends,
        iterations_all: mean_interval(&iterations(false), CONFIDENCE),
        iterations_successful: mean_interval(&iterations(true), CONFIDENCE),
        approach_contacts: mean_interval(&contacts, CONFIDENCE),
        quality_ratio_to_nominal: if nominal > 0.0 && quality.n > 0 {
            quality.mean / nominal
        } else {
            0.0
        },
        quality,
    }
}
