//! A set of trials run in parallel, the nominal grasp quality the table
//! compares against, shards of a study, and the report built from the
//! finished records.
//!
//! A run never sinks on one trial: what fails inside a trial is in its
//! record. A stop flag (set by SIGINT/SIGTERM in the binary) lets the
//! trials in flight finish and starts no new one, so that every finished
//! trial reaches the journal and the partial table.

use std::sync::atomic::{AtomicBool, Ordering};

use palpate_geometry::rng::{derive_seed, seeded_rng};
use palpate_planner::reach::ReachOutcome;
use rayon::prelude::*;

use crate::attempt::{Attempt, attempt};
use crate::report::{
    NominalQuality, SCHEMA_VERSION, Shard, Summary, Timing, TrialRecord, TrialsReport,
};
use crate::strategies::StrategySpec;
use crate::trace::TrialTrace;
use crate::trial::{TrialError, run_trial_traced};
use crate::world::World;

/// Planner seeds the nominal quality is averaged over.
pub const NOMINAL_RUNS: u64 = 5;

/// One run of the nominal grasp: planned and closed with the object's true
/// pose known exactly (the paper's "nominal quality for the goal grasp
/// configuration with the object in the nominal pose"). Reads the true
/// pose, which is what scoring is for. A run that cannot plan, is stopped on
/// the way or does not close in force closure scores 0.
fn nominal_run(world: &World, planner_seed: u64) -> f64 {
    let Ok(mut testbed) = world.new_testbed() else {
        return 0.0;
    };
    let truth = testbed.true_object_pose();
    let Ok(mut planner) = world.new_planner() else {
        return 0.0;
    };
    let query = world.reach_query(world.start().to_vec(), truth, [], [1e-6; 6]);
    let outcome = planner.plan(
        &query,
        &world.environment(truth),
        &mut seeded_rng(planner_seed),
    );
    let Ok(ReachOutcome::Planned(plan)) = outcome else {
        return 0.0;
    };
    match attempt(&mut testbed, &plan.trajectory, world.grasp()) {
        Ok(Attempt::Closed { grasp, .. }) => grasp
            .quality
            .filter(|q| q.force_closure)
            .map_or(0.0, |q| q.epsilon),
        Ok(Attempt::Stopped(_)) | Err(_) => 0.0,
    }
}

/// The nominal quality over [`NOMINAL_RUNS`] planner seeds derived from the
/// scenario's own seed: a property of the scenario, whatever the run's
/// `--seed` (the planner's path changes where the fingers land, so one run
/// alone would vary with the seed).
#[must_use]
pub fn nominal_quality(world: &World) -> NominalQuality {
    let seed = world.scenario().seed;
    let runs = (0..NOMINAL_RUNS)
        .into_par_iter()
        .map(|k| nominal_run(world, derive_seed(seed, u64::MAX - k)))
        .collect();
    NominalQuality::from_runs(runs)
}

/// What the caller hears of a run while it goes.
pub struct RunHooks<'a> {
    /// After each strategy run: the 1-based trial and the strategy's name.
    pub on_strategy_done: &'a (dyn Fn(usize, &str) + Sync),
    /// Each finished trial's record, as it finishes (the journal writer).
    pub on_trial_done: &'a (dyn Fn(&TrialRecord) + Sync),
    /// Checked before each trial starts: once set, no new trial starts.
    pub stop: &'a AtomicBool,
    /// When given, trials are traced (`crate::trace`) and each trace is
    /// handed here as its trial finishes, before `on_trial_done`.
    pub on_trace: Option<&'a (dyn Fn(&TrialTrace) + Sync)>,
}

/// Runs the trials `indices` (0-based) in parallel; returns the records of
/// the trials that ran, in trial order (all of them unless `hooks.stop` was
/// set).
///
/// # Errors
/// [`TrialError::NoSuchTrial`] before anything runs.
pub fn run_trials(
    world: &World,
    strategies: &[StrategySpec],
    indices: &[usize],
    seed: u64,
    hooks: &RunHooks<'_>,
) -> Result<Vec<TrialRecord>, TrialError> {
    let count = world.scenario().trials.len();
    if let Some(&index) = indices.iter().find(|&&i| i >= count) {
        return Err(TrialError::NoSuchTrial { index, count });
    }
    let mut records: Vec<TrialRecord> = indices
        .par_iter()
        .filter_map(|&index| {
            if hooks.stop.load(Ordering::SeqCst) {
                return None;
            }
            let on_strategy = |strategy: &str| (hooks.on_strategy_done)(index + 1, strategy);
            let (record, trace) = run_trial_traced(
                world,
                strategies,
                index,
                seed,
                &on_strategy,
                hooks.on_trace.is_some(),
            )
            .ok()?;
            if let (Some(on_trace), Some(trace)) = (hooks.on_trace, &trace) {
                on_trace(trace);
            }
            (hooks.on_trial_done)(&record);
            Some(record)
        })
        .collect();
    records.sort_by_key(|r| r.index);
    Ok(records)
}

/// The names of `strategies`, in order: what a report's `strategies` holds.
#[must_use]
pub fn strategy_names(strategies: &[StrategySpec]) -> Vec<String> {
    strategies.iter().map(|s| s.name.to_owned()).collect()
}

/// What a report is about, besides its trials.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportHeader {
    /// The scenario file.
    pub scenario: String,
    /// Its fingerprint (`crate::fingerprint`).
    pub scenario_fingerprint: String,
    /// The master seed.
    pub seed: u64,
    /// 1-based trial numbers asked for, before sharding.
    pub selection: Vec<usize>,
    /// The shard, if any.
    pub shard: Option<Shard>,
    /// Names of the strategies each trial ran, in order.
    pub strategies: Vec<String>,
}

impl ReportHeader {
    /// 1-based numbers of the trials this run covers (its shard of the
    /// selection).
    #[must_use]
    pub fn covered(&self) -> Vec<usize> {
        match self.shard {
            Some(shard) => crate::records::shard_of(&self.selection, shard),
            None => self.selection.clone(),
        }
    }

    /// The report of `trials` (any order; sorted here) under this header.
    #[must_use]
    pub fn report(
        &self,
        mut trials: Vec<TrialRecord>,
        nominal: NominalQuality,
        wall_secs: f64,
    ) -> TrialsReport {
        trials.sort_by_key(|t| t.index);
        let strategies = self.strategies.clone();
        let covered = self.covered();
        let complete = covered.len() == trials.len()
            && covered.iter().zip(&trials).all(|(&n, t)| n == t.index);
        TrialsReport {
            schema_version: SCHEMA_VERSION,
            scenario: self.scenario.clone(),
            scenario_fingerprint: self.scenario_fingerprint.clone(),
            seed: self.seed,
            summary: Summary::from_trials(&trials, &strategies, nominal, self.seed),
            timing: Timing::from_trials(&trials, &strategies, wall_secs),
            strategies,
            selection: self.selection.clone(),
            shard: self.shard,
            complete,
            trials,
        }
    }
}
