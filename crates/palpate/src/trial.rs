//! One trial of the paper's Section V: capture, fit the belief, then run
//! each strategy from that same belief until it grasps or runs out of
//! iterations.
//!
//! The loop of one strategy (Sections III-B to III-D, [`run`]):
//! 1. draw the hypotheses `p1..pk` from the belief (`p1` its density maximum);
//! 2. plan a reach to the pre-grasp at the goal the strategy's goal choice
//!    picks, with its cost term (`crate::strategies`);
//! 3. execute it on the testbed; a guard that fires on the approach is an
//!    unexpected observation;
//! 4. at the pre-grasp, close the hand; too few contacts or no force closure
//!    is an unexpected observation too;
//! 5. on an unexpected observation, update the belief with everything
//!    observed on the way (contact and no-contact) unless the contact was
//!    with the environment, withdraw by the scenario's policy
//!    ([`withdrawal`]), and go to 1.
//!
//! Nothing that fails inside a trial aborts it: a failed setup, plan,
//! execution or update becomes the trial's recorded outcome
//! ([`crate::records::Failure`]), and so does a panic of a part (a defect,
//! caught per strategy so that a study of hundreds of trials goes on).
//!
//! The true pose is read only by the testbed and the scorer
//! ([`crate::scoring::Scorer`]), which fills the `scoring` fields of the
//! record after the decisions were made.

mod recording;
mod run;
mod setup;
mod withdrawal;

use std::panic::{AssertUnwindSafe, catch_unwind};

use palpate_belief::Belief;
use palpate_geometry::math::Pose;
use palpate_geometry::rng::derive_seed;

use recording::{failed_iteration, failure, panic_detail, timed};
use run::{FirstIteration, StrategyStart, run_strategy_traced};
pub use setup::initial_belief;

use crate::records::{PoseError, Setup, StrategyEnd, StrategyRecord, TrialRecord, TrialStep};
use crate::scoring::Scorer;
use crate::strategies::StrategySpec;
use crate::trace::{StrategyTrace, StrategyTracer, TracePose, TraceScoring, TrialTrace};
use crate::world::World;

/// Why a trial could not be run at all (the caller's mistake, checked
/// before any work): everything that fails inside a trial is recorded
/// instead.
#[derive(Debug, thiserror::Error)]
pub enum TrialError {
    /// The trial index is not in the scenario.
    #[error("trial {index} is not in the scenario (it has {count} trials)")]
    NoSuchTrial {
        /// The 0-based index asked for.
        index: usize,
        /// Trials in the scenario.
        count: usize,
    },
}

/// Runs trial `index` (0-based) of the world's scenario with each of
/// `strategies` (`crate::strategies::Registry::resolve` gives the
/// scenario's).
///
/// # Errors
/// [`TrialError::NoSuchTrial`]; anything failing inside the trial is in the
/// record.
pub fn run_trial(
    world: &World,
    strategies: &[StrategySpec],
    index: usize,
    seed: u64,
) -> Result<TrialRecord, TrialError> {
    run_trial_traced(world, strategies, index, seed, &|_| {}, false).map(|(record, _)| record)
}

/// [`run_trial`], calling `on_strategy_done` with each strategy's name
/// after its run, with the trial's trace when `traced` (`crate::trace`;
/// the record is the same either way).
///
/// # Errors
/// [`TrialError::NoSuchTrial`].
pub fn run_trial_traced(
    world: &World,
    strategies: &[StrategySpec],
    index: usize,
    seed: u64,
    on_strategy_done: &(dyn Fn(&str) + Sync),
    traced: bool,
) -> Result<(TrialRecord, Option<TrialTrace>), TrialError> {
    let scenario = world.scenario();
    let spec = *scenario.trials.get(index).ok_or(TrialError::NoSuchTrial {
        index,
        count: scenario.trials.len(),
    })?;
    let record = |setup, setup_secs| TrialRecord {
        index: index + 1,
        seed: spec.seed,
        injected_error: PoseError {
            linear_m: spec.linear_m,
            angular: spec.angular,
        },
        setup,
        setup_secs,
        strategies: Vec::new(),
    };
    let trial_seed = derive_seed(seed, spec.seed);
    let (prepared, setup_secs) = timed(|| {
        catch_unwind(AssertUnwindSafe(|| setup::setup(world, index, trial_seed)))
            .unwrap_or_else(|p| Err(failure(TrialStep::Internal)(panic_detail(p.as_ref()))))
    });
    let mut trace = traced.then(|| TrialTrace::new(world, index + 1, seed));
    let prepared = match prepared {
        Ok(prepared) => prepared,
        Err(f) => {
            for strategy in strategies {
                on_strategy_done(strategy.name);
            }
            return Ok((record(Setup::Failed(f), setup_secs), trace));
        }
    };
    if let Some(trace) = &mut trace {
        trace.cloud = prepared
            .cloud
            .points
            .iter()
            .map(|p| p.coords.into())
            .collect();
        trace.scoring = Some(TraceScoring {
            true_pose: TracePose::of(&prepared.scorer.truth()),
        });
    }
    let start = StrategyStart {
        belief: prepared.belief,
        mode: Some(prepared.mode),
        seed: derive_seed(trial_seed, 1),
        scorer: prepared.scorer,
        tracker: prepared.tracker,
    };
    let mut record = record(prepared.setup, setup_secs);
    let traced = trace.is_some();
    for (run, strategy) in run_all(world, &start, strategies, traced)
        .into_iter()
        .zip(strategies)
    {
        if let Some(trace) = &mut trace {
            trace
                .strategies
                .push(run.trace.unwrap_or_else(|| StrategyTrace {
                    strategy: strategy.name.into(),
                    iterations: Vec::new(),
                }));
        }
        record.strategies.push(run.record);
        on_strategy_done(strategy.name);
    }
    Ok((record, trace))
}

/// Every strategy's run from `start`, in the order of `strategies`.
///
/// Every strategy starts from the same belief and the same random stream,
/// so a strategy capped at one iteration whose parts are another's (the
/// single attempt and ReGrasp) is exactly that one's first iteration:
/// when both run, the other's run gives its record and trace too, one run
/// fewer (it runs on its own only when the other's run ended in a panic
/// before keeping its first iteration). Those others run first, whatever
/// the list's order: the runs are independent.
fn run_all(
    world: &World,
    start: &StrategyStart,
    strategies: &[StrategySpec],
    traced: bool,
) -> Vec<StrategyResult> {
    let source: Vec<Option<usize>> = strategies
        .iter()
        .map(|s| strategies.iter().position(|o| s.is_first_iteration_of(o)))
        .collect();
    let mut runs: Vec<Option<StrategyResult>> = strategies
        .iter()
        .enumerate()
        .map(|(i, s)| {
            source
                .contains(&Some(i))
                .then(|| run_caught(world, start, *s, traced, true))
        })
        .collect();
    let derived: Vec<Option<StrategyResult>> = source
        .iter()
        .zip(strategies)
        .map(|(src, s)| src.and_then(|p| runs[p].as_ref()?.first_iteration_as(s.name)))
        .collect();
    derived
        .into_iter()
        .zip(strategies)
        .enumerate()
        .map(|(i, (derived, s))| {
            derived
                .or_else(|| runs[i].take())
                .unwrap_or_else(|| run_caught(world, start, *s, traced, false))
        })
        .collect()
}

/// A strategy's record and trace (when traced).
struct StrategyResult {
    record: StrategyRecord,
    trace: Option<StrategyTrace>,
    /// Where the run stood after its first iteration, when asked to keep it.
    first: Option<FirstIteration>,
}

impl StrategyResult {
    /// The result of strategy `name`, this run stopped after its first
    /// iteration: that iteration, and the end, quality and simulated time
    /// the run had after it. `None` when the run did not keep them (a panic
    /// ended it).
    fn first_iteration_as(&self, name: &str) -> Option<Self> {
        let first = self.first?;
        let end = first.end;
        let record = StrategyRecord {
            strategy: name.into(),
            end,
            success: end == StrategyEnd::Grasped,
            quality: first.quality,
            simulated_secs: first.simulated_secs,
            fast_forwarded_share: first.fast_forwarded_share,
            iterations: self
                .record
                .iterations
                .first()
                .cloned()
                .into_iter()
                .collect(),
        };
        let trace = self.trace.as_ref().map(|t| StrategyTrace {
            strategy: record.strategy.clone(),
            iterations: t.iterations.iter().take(1).cloned().collect(),
        });
        Some(Self {
            record,
            trace,
            first: None,
        })
    }
}

/// [`run_strategy_traced`] from `start`, a panic caught into a failed
/// record; with `keep_first`, where the run stood after its first iteration.
fn run_caught(
    world: &World,
    start: &StrategyStart,
    strategy: StrategySpec,
    traced: bool,
    keep_first: bool,
) -> StrategyResult {
    let tracer = traced.then(|| StrategyTracer::new(world, strategy.name));
    let (record, trace, first) = catch_unwind(AssertUnwindSafe(|| {
        run_strategy_traced(
            world,
            StrategyStart {
                belief: start.belief.clone(),
                tracker: start.tracker.clone(),
                ..*start
            },
            strategy,
            tracer,
            keep_first,
        )
    }))
    .unwrap_or_else(|p| {
        let record = StrategyRecord {
            strategy: strategy.name.into(),
            end: StrategyEnd::Failed,
            success: false,
            quality: 0.0,
            simulated_secs: 0.0,
            fast_forwarded_share: None,
            iterations: vec![failed_iteration(failure(TrialStep::Internal)(
                panic_detail(p.as_ref()),
            ))],
        };
        (record, None, None)
    });
    StrategyResult {
        record,
        trace,
        first,
    }
}

/// Runs `strategy` from `belief` on a fresh testbed, scored against
/// `truth`; every failure is in the record.
#[must_use]
pub fn run_strategy(
    world: &World,
    belief: Belief,
    strategy: StrategySpec,
    seed: u64,
    truth: &Pose,
) -> StrategyRecord {
    let start = StrategyStart {
        belief,
        mode: None,
        seed,
        scorer: Scorer::new(*truth, world.object().centroid(), *world.symmetry()),
        tracker: None,
    };
    run_strategy_traced(world, start, strategy, None, false).0
}
