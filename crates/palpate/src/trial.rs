//! One trial of the paper's Section V: capture, fit the belief, then run each
//! strategy from that same belief until it grasps or runs out of iterations.
//!
//! The loop of one strategy (Sections III-B to III-D):
//! 1. draw the hypotheses `p1..pk` from the belief (`p1` its density maximum);
//! 2. plan a reach to the pre-grasp at `p1` (plain cost, or the
//!    information-gain cost for ReGrasp+IG);
//! 3. execute it on the testbed; a guard that fires on the approach is an
//!    unexpected observation;
//! 4. at the pre-grasp, close the hand; too few contacts or no force closure
//!    is an unexpected observation too;
//! 5. on an unexpected observation, update the belief with everything
//!    observed on the way (contact and no-contact) unless the contact was
//!    with the environment, withdraw to the start, and go to 1.
//!
//! The orchestrator reads the true pose only to score: the initial error of
//! the estimate, reported in the table.

use std::time::Instant;

use palpate_belief::{Belief, Evidence, fit::fit_particles};
use palpate_geometry::math::{Point3, Pose, Real};
use palpate_geometry::metrics::quaternion_distance;
use palpate_geometry::rng::{SeededRng, derive_seed, seeded_rng};
use palpate_planner::reach::{HandGoal, InformationGain, ReachOutcome, ReachPlanner, ReachQuery};
use palpate_testbed::Testbed;
use rand::RngExt;

use crate::calibration;
use crate::report::{PoseError, SingleRecord, StrategyRecord, TrialRecord};
use crate::world::{World, WorldError};

/// A way of reaching for the object.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Strategy {
    /// One open-loop attempt at the most likely pose; no re-planning.
    Single,
    /// Re-plan towards the updated most likely pose with the plain cost
    /// (eq. 5).
    ReGrasp,
    /// Re-plan with the information-gain cost (eqs. 6-7).
    ReGraspIg,
}

impl Strategy {
    /// The name used on the command line and in reports.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Single => "single",
            Self::ReGrasp => "regrasp",
            Self::ReGraspIg => "regrasp-ig",
        }
    }
}

/// Why a trial could not be run (bad data or a broken part, not a failed
/// grasp: that is a result).
#[derive(Debug, thiserror::Error)]
pub enum TrialError {
    /// The world could not provide a part.
    #[error(transparent)]
    World(#[from] WorldError),
    /// The trial index is not in the scenario.
    #[error("trial {index} is not in the scenario (it has {count} trials)")]
    NoSuchTrial {
        /// The 0-based index asked for.
        index: usize,
        /// Trials in the scenario.
        count: usize,
    },
    /// A step of the loop failed on malformed data.
    #[error("trial {trial}, {strategy}: {step}: {reason}")]
    Step {
        /// 1-based trial number.
        trial: usize,
        /// Strategy name, or `setup` (capture and fit).
        strategy: &'static str,
        /// The step (capture, fit, plan, execute, grasp, update).
        step: &'static str,
        /// What went wrong.
        reason: String,
    },
}

/// What one strategy's run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct StrategyRun {
    /// Ended with a force-closure grasp of at least the scenario's quality.
    pub success: bool,
    /// Iterations used.
    pub iterations: usize,
    /// Epsilon of the last grasp closed (0 when none).
    pub quality: Real,
    /// Plan time of each iteration (s).
    pub plan_secs: Vec<Real>,
    /// How each iteration ended.
    pub outcomes: Vec<String>,
    /// Error of each iteration's goal hypothesis against the truth.
    pub errors: Vec<PoseError>,
}

struct Context<'a> {
    world: &'a World,
    trial: usize,
    /// The strategy's name, or `setup` for the capture and fit all
    /// strategies share.
    label: &'static str,
}

impl Context<'_> {
    fn err(&self, step: &'static str) -> impl Fn(String) -> TrialError + '_ {
        move |reason| TrialError::Step {
            trial: self.trial,
            strategy: self.label,
            step,
            reason,
        }
    }
}

/// The error of an estimate against the truth, measured at the object's
/// centroid (so a rotation about the centre shows no linear error).
#[must_use]
pub fn pose_error(world: &World, estimate: &Pose, truth: &Pose) -> PoseError {
    let c = world.object().centroid();
    PoseError {
        linear_m: (estimate * c - truth * c).norm(),
        angular: quaternion_distance(&estimate.rotation, &truth.rotation),
    }
}

/// Captures a cloud through the miscalibrated camera, fits the initial
/// belief and spreads it by the calibration prior: the setup of trial
/// `index` (0-based), which [`run_trial`] runs with
/// `seeded_rng(derive_seed(derive_seed(seed, spec.seed), 0))`.
///
/// # Errors
/// [`TrialError::Step`] (`setup`) when the capture or the fit fails.
pub fn initial_belief(
    world: &World,
    testbed: &Testbed,
    index: usize,
    rng: &mut SeededRng,
) -> Result<Belief, TrialError> {
    let scenario = world.scenario();
    let spec = &scenario.trials[index];
    let ctx = Context {
        world,
        trial: index + 1,
        label: "setup",
    };
    let centre = scenario.world_from_object() * world.object().centroid();
    let error = calibration::error_transform(spec.linear_m, spec.angular, &centre, rng);
    let camera = scenario.camera.testbed_params(rng.random::<u64>());
    let capture = testbed
        .capture(&camera, &error)
        .map_err(|e| ctx.err("capture")(e.to_string()))?;
    let cloud_world = capture
        .cloud_in_camera
        .transformed(&capture.world_from_camera_believed);
    let viewpoint = Point3::from(capture.world_from_camera_believed.translation.vector);
    let fit = fit_particles(
        &cloud_world,
        &viewpoint,
        world.object().as_ref(),
        scenario.belief.particles,
        &scenario.fit,
        rng,
    )
    .map_err(|e| ctx.err("fit")(e.to_string()))?;
    let particles = scenario
        .calibration
        .spread(&fit.particles, &world.object().centroid(), rng);
    Belief::from_particles(particles).map_err(|e| ctx.err("fit")(e.to_string()))
}

/// Runs trial `index` (0-based) of the world's scenario with every strategy.
///
/// # Errors
/// [`TrialError`] for a missing trial or a part failing on malformed data.
pub fn run_trial(world: &World, index: usize, seed: u64) -> Result<TrialRecord, TrialError> {
    let scenario = world.scenario();
    let spec = scenario.trials.get(index).ok_or(TrialError::NoSuchTrial {
        index,
        count: scenario.trials.len(),
    })?;
    let trial_seed = derive_seed(seed, spec.seed);
    let mut rng = seeded_rng(derive_seed(trial_seed, 0));
    let testbed = world.new_testbed()?;
    let belief = initial_belief(world, &testbed, index, &mut rng)?;
    let truth = testbed.true_object_pose();
    let p1 = belief.hypotheses(scenario.belief.hypotheses, &scenario.belief, &mut rng)[0];
    let initial_error = pose_error(world, &p1, &truth);

    // Every strategy starts from the same belief and the same random stream,
    // so the single attempt is exactly ReGrasp's first iteration and the two
    // re-planning strategies differ only by their cost.
    let strategy_seed = derive_seed(trial_seed, 1);
    let run = |strategy| run_strategy(world, index, belief.clone(), strategy, strategy_seed);
    let single = run(Strategy::Single)?;
    let regrasp = run(Strategy::ReGrasp)?;
    let regrasp_ig = run(Strategy::ReGraspIg)?;
    let record = |r: StrategyRun| StrategyRecord {
        success: r.success,
        iterations: r.iterations,
        quality: r.quality,
        plan_secs: r.plan_secs,
        iteration_outcomes: r.outcomes,
        iteration_errors: r.errors,
    };
    Ok(TrialRecord {
        index: index + 1,
        initial_error,
        injected_error: PoseError {
            linear_m: spec.linear_m,
            angular: spec.angular,
        },
        single: SingleRecord {
            success: single.success,
            quality: single.quality,
            plan_secs: single.plan_secs,
            outcome: single.outcomes.join("; "),
        },
        regrasp: record(regrasp),
        regrasp_ig: record(regrasp_ig),
    })
}

/// Runs one strategy from `belief` on a fresh testbed.
///
/// # Errors
/// [`TrialError`] when a part fails on malformed data.
pub fn run_strategy(
    world: &World,
    index: usize,
    mut belief: Belief,
    strategy: Strategy,
    seed: u64,
) -> Result<StrategyRun, TrialError> {
    let scenario = world.scenario();
    let ctx = Context {
        world,
        trial: index + 1,
        label: strategy.name(),
    };
    let mut rng = seeded_rng(seed);
    let mut testbed = world.new_testbed()?;
    let mut planner = ReachPlanner::new(world.model().clone(), scenario.planner.clone())
        .map_err(|e| ctx.err("plan")(e.to_string()))?;
    let max_iterations = match strategy {
        Strategy::Single => 1,
        _ => scenario.max_iterations,
    };
    let mut run = StrategyRun {
        success: false,
        iterations: 0,
        quality: 0.0,
        plan_secs: Vec::new(),
        outcomes: Vec::new(),
        errors: Vec::new(),
    };
    // Scoring only: the error of each goal hypothesis, for the report.
    let truth = testbed.true_object_pose();
    while run.iterations < max_iterations {
        run.iterations += 1;
        let hypotheses = belief.hypotheses(scenario.belief.hypotheses, &scenario.belief, &mut rng);
        let covariance = belief.covariance_diagonal();
        let started = Instant::now();
        // The goal is the grasp at p1. When it cannot be reached (the
        // pre-grasp at p1 collides with the table, say), the next hypotheses
        // are tried in turn as the goal, each moved to the front so that J
        // compares against it: the robot still learns by moving.
        let mut plan = None;
        let mut refusals = Vec::new();
        for goal in 0..hypotheses.len() {
            let mut ordered = hypotheses.clone();
            ordered.swap(0, goal);
            let p1 = ordered[0];
            let query = ReachQuery {
                start: world.start().to_vec(),
                world_from_palm_goal: p1 * scenario.grasp.object_from_palm.pose(),
                pregrasp: HandGoal::Joints(world.pregrasp().to_vec()),
                covariance_diagonal: covariance,
                hypotheses: ordered,
                information_gain: (strategy == Strategy::ReGraspIg).then(|| InformationGain {
                    contact_model: world.contact_model().clone(),
                    sensors: world.sensors().clone(),
                }),
            };
            if goal == 0 {
                run.errors.push(pose_error(world, &p1, &truth));
            } else if let Some(last) = run.errors.last_mut() {
                *last = pose_error(world, &p1, &truth);
            }
            match planner
                .plan(&query, &world.environment(p1), &mut rng)
                .map_err(|e| ctx.err("plan")(e.to_string()))?
            {
                ReachOutcome::Planned(found) => {
                    plan = Some(found);
                    break;
                }
                other => refusals.push(format!("p{}: {}", goal + 1, describe(&other))),
            }
        }
        run.plan_secs.push(started.elapsed().as_secs_f64());
        let Some(plan) = plan else {
            // Nothing was executed, so nothing was observed: the belief is
            // unchanged and re-planning would fail the same way.
            run.outcomes
                .push(format!("no plan: {}", refusals.join("; ")));
            break;
        };
        let prefix = if refusals.is_empty() {
            String::new()
        } else {
            format!("[{}] ", refusals.join("; "))
        };
        let report = testbed
            .execute(&plan.trajectory)
            .map_err(|e| ctx.err("execute")(e.to_string()))?;
        let traversed: Vec<Vec<Real>> = report.traversed.iter().map(|(_, q)| q.clone()).collect();
        if !report.completed {
            let object_chains = chains_with_object(
                report
                    .contacts
                    .iter()
                    .map(|c| (c.chain.as_str(), c.with_object)),
            );
            if object_chains.is_empty() {
                run.outcomes.push(format!(
                    "{prefix}environment contact on approach (no update)"
                ));
            } else {
                let chains = object_chains.join(", ");
                let updated = update(&ctx, &mut belief, traversed, object_chains, &mut rng)?;
                run.outcomes
                    .push(format!("{prefix}contact on approach: {chains}; {updated}"));
            }
            withdraw(&ctx, &mut testbed)?;
            continue;
        }
        let grasp = testbed
            .close_hand(world.grasp())
            .map_err(|e| ctx.err("grasp")(e.to_string()))?;
        let quality = grasp.quality.map_or(0.0, |q| q.epsilon);
        run.quality = quality;
        let force_closure = grasp.quality.is_some_and(|q| q.force_closure);
        if force_closure && quality >= scenario.min_grasp_quality {
            run.success = true;
            run.outcomes
                .push(format!("{prefix}force closure, epsilon {quality:.6}"));
            break;
        }
        let object_chains =
            chains_with_object(grasp.contacts.iter().map(|c| (c.chain.as_str(), true)));
        let description = format!(
            "no force closure at the grasp ({} contacts: {})",
            grasp.contacts.len(),
            object_chains.join(", ")
        );
        let mut traversed = traversed;
        traversed.push(grasp.final_configuration.clone());
        let updated = update(&ctx, &mut belief, traversed, object_chains, &mut rng)?;
        run.outcomes
            .push(format!("{prefix}{description}; {updated}"));
        withdraw(&ctx, &mut testbed)?;
    }
    Ok(run)
}

fn chains_with_object<'a>(contacts: impl Iterator<Item = (&'a str, bool)>) -> Vec<String> {
    let mut chains: Vec<String> = contacts
        .filter(|(_, with_object)| *with_object)
        .map(|(chain, _)| chain.to_owned())
        .collect();
    chains.sort();
    chains.dedup();
    chains
}

fn update(
    ctx: &Context<'_>,
    belief: &mut Belief,
    traversed: Vec<Vec<Real>>,
    contacts: Vec<String>,
    rng: &mut SeededRng,
) -> Result<String, TrialError> {
    let world = ctx.world;
    let evidence = Evidence {
        traversed,
        contacts,
    };
    let report = palpate_belief::update(
        belief,
        &evidence,
        world.observed_robot(),
        world.contact_model(),
        &world.scenario().belief,
        rng,
    )
    .map_err(|e| ctx.err("update")(e.to_string()))?;
    Ok(if report.collapsed {
        format!(
            "every particle contradicted (ESS {:.0}): recovered",
            report.ess_after
        )
    } else {
        format!("ESS {:.0}", report.ess_before)
    })
}

/// Back to the start configuration, as in the paper's experiments.
fn withdraw(ctx: &Context<'_>, testbed: &mut Testbed) -> Result<(), TrialError> {
    testbed
        .set_configuration(ctx.world.start())
        .map_err(|e| ctx.err("withdraw")(e.to_string()))
}

fn describe(outcome: &ReachOutcome) -> String {
    match outcome {
        ReachOutcome::Planned(_) => "planned".into(),
        ReachOutcome::InvalidStart { reason } => format!("start in collision ({reason})"),
        ReachOutcome::GoalUnreachable {
            position_error_m, ..
        } => {
            format!("pre-grasp unreachable ({position_error_m:.3} m off)")
        }
        ReachOutcome::GoalInCollision { reason } => format!("pre-grasp in collision ({reason})"),
        ReachOutcome::NoPath => "no path".into(),
        ReachOutcome::Timeout => "timeout".into(),
    }
}
