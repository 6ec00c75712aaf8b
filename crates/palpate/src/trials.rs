//! A set of trials run in parallel, and the nominal grasp quality the table
//! compares against.

use std::time::Instant;

use palpate_geometry::rng::{derive_seed, seeded_rng};
use palpate_planner::reach::{HandGoal, ReachOutcome, ReachPlanner, ReachQuery};
use rayon::prelude::*;

use crate::report::{Summary, TrialsReport};
use crate::trial::{TrialError, run_trial};
use crate::world::World;

/// The quality of the nominal grasp: planned and closed with the object's
/// true pose known exactly (the paper's "nominal quality for the goal grasp
/// configuration with the object in the nominal pose"). Reads the true pose,
/// which is what scoring is for.
///
/// # Errors
/// [`TrialError`] when a part fails; a grasp that does not close is 0.
pub fn nominal_quality(world: &World, seed: u64) -> Result<f64, TrialError> {
    let step = |step: &'static str| {
        move |reason: String| TrialError::Step {
            trial: 0,
            strategy: "nominal",
            step,
            reason,
        }
    };
    let scenario = world.scenario();
    let mut testbed = world.new_testbed()?;
    let truth = testbed.true_object_pose();
    let mut planner = ReachPlanner::new(world.model().clone(), scenario.planner.clone())
        .map_err(|e| step("plan")(e.to_string()))?;
    let query = ReachQuery {
        start: world.start().to_vec(),
        world_from_palm_goal: truth * scenario.grasp.object_from_palm.pose(),
        pregrasp: HandGoal::Joints(world.pregrasp().to_vec()),
        hypotheses: vec![truth],
        covariance_diagonal: [1e-6; 6],
        information_gain: None,
    };
    let outcome = planner
        .plan(
            &query,
            &world.environment(truth),
            &mut seeded_rng(derive_seed(seed, u64::MAX)),
        )
        .map_err(|e| step("plan")(e.to_string()))?;
    let ReachOutcome::Planned(plan) = outcome else {
        return Ok(0.0);
    };
    let report = testbed
        .execute(&plan.trajectory)
        .map_err(|e| step("execute")(e.to_string()))?;
    if !report.completed {
        return Ok(0.0);
    }
    let grasp = testbed
        .close_hand(world.grasp())
        .map_err(|e| step("grasp")(e.to_string()))?;
    Ok(grasp
        .quality
        .filter(|q| q.force_closure)
        .map_or(0.0, |q| q.epsilon))
}

/// Runs the trials `indices` (0-based) in parallel and summarises them.
/// `on_trial_done` is called with the 1-based trial number as each ends.
///
/// # Errors
/// The first [`TrialError`] in trial order.
pub fn run_trials(
    world: &World,
    indices: &[usize],
    seed: u64,
    on_trial_done: &(dyn Fn(usize) + Sync),
) -> Result<TrialsReport, TrialError> {
    let started = Instant::now();
    for &index in indices {
        if index >= world.scenario().trials.len() {
            return Err(TrialError::NoSuchTrial {
                index,
                count: world.scenario().trials.len(),
            });
        }
    }
    let nominal = nominal_quality(world, seed)?;
    let results: Vec<_> = indices
        .par_iter()
        .map(|&index| {
            let record = run_trial(world, index, seed);
            on_trial_done(index + 1);
            record
        })
        .collect();
    let trials = results.into_iter().collect::<Result<Vec<_>, _>>()?;
    let summary = Summary::from_trials(&trials, nominal, started.elapsed().as_secs_f64());
    Ok(TrialsReport {
        scenario: world.scenario().source.display().to_string(),
        seed,
        trials,
        summary,
    })
}
