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
//!    with the environment, withdraw (executed on the testbed: re-open the
//!    hand, then back along the approach, to the start or, with the
//!    `retreat` policy, part of the way, [`crate::withdraw`]; with the
//!    `retarget` policy a failed grasp's hand stays at the pre-grasp when
//!    the updated goal moved less than the cage), and go to 1.
//!
//! Nothing that fails inside a trial aborts it: a failed setup, plan,
//! execution or update becomes the trial's recorded outcome
//! ([`crate::report::Failure`]), and so does a panic of a part (a defect,
//! caught per strategy so that a study of hundreds of trials goes on).
//!
//! The orchestrator reads the true pose only to score (the `scoring`
//! fields of the record).

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::time::Instant;

use palpate_belief::{Belief, Evidence, fit::fit_particles};
use palpate_geometry::math::{Point3, Pose, Real};
use palpate_geometry::point_cloud::PointCloud;
use palpate_geometry::rng::{SeededRng, derive_seed, seeded_rng};
use palpate_kinematics::{ChainId, RobotParts};
use palpate_planner::Budget;
use palpate_planner::reach::{
    InformationGain, ReachOutcome, ReachPlan, ReachPlanner, ReachQuery, TouchRisk,
    time_parameterise,
};
use palpate_testbed::{ExecutionReport, GraspReport, Testbed};
use rand::RngExt;

use crate::attempt::{Attempt, AttemptError, attempt};
use crate::calibration;
use crate::expected_success::{SuccessModel, draw_particles};
use crate::report::{
    ContactPhase, ContactRecord, Failure, GoalCandidate, GoalRefusal, IterationOutcome,
    IterationRecord, IterationScoring, IterationTiming, PlanRecord, PlanRefusal, PoseError,
    RetargetRecord, Setup, StrategyEnd, StrategyRecord, TrialRecord, TrialStep, UpdateRecord,
    WithdrawalRecord,
};
use crate::scenario::WithdrawPolicy;
use crate::scoring::{belief_spread, pose_error};
use crate::trace::{StrategyTrace, StrategyTracer, TracePose, TraceScoring, TrialTrace};
use crate::tracking::{ObjectTracker, Tracking, capture_believed};
use crate::world::World;

/// A way of reaching for the object. In a scenario's `strategies` by its
/// [`Strategy::name`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Strategy {
    /// One open-loop attempt at the most likely pose; no re-planning.
    #[serde(rename = "single")]
    Single,
    /// Re-plan towards the updated most likely pose with the plain cost
    /// (eq. 5).
    #[serde(rename = "regrasp")]
    ReGrasp,
    /// Re-plan with the information-gain cost (eqs. 6-7).
    #[serde(rename = "regrasp-ig")]
    ReGraspIg,
    /// Beyond the paper: ReGrasp's cost, but once the belief holds a
    /// tactile observation every hypothesis is planned to and the plan with
    /// the highest expected success under the belief is executed (the
    /// approach touches nothing and every fingertip closes on the object;
    /// docs/information.md). Before the first observation it plans to `p1`
    /// as ReGrasp does.
    #[serde(rename = "regrasp-es")]
    ReGraspExpected,
    /// Beyond the paper: on every iteration, the goals of a pool (the
    /// hypotheses and draws from the belief) are ranked by the probability
    /// that a grasp there holds under the belief, with a model of the
    /// grasp's success against its goal's error fitted on a development
    /// study; the best [`CAPTURE_PLANS`] that can be planned to are, and the
    /// plan of highest expected success (no touch on the approach, and the
    /// grasp holds) is executed (docs/information.md).
    #[serde(rename = "regrasp-esc")]
    ReGraspCapture,
    /// Beyond the paper: [`Strategy::ReGraspCapture`]'s choice once the
    /// belief holds a tactile observation; before it, [`CAPTURE_PLANS`]
    /// plans to `p1` (each over its own local roadmaps), of which the one
    /// of highest expected success (no touch on the approach, and the grasp
    /// holds) is executed. The goal stays `p1`; the path is the one least
    /// likely to be stopped on the way, so that more first attempts end at
    /// the pre-grasp, in a grasp or in a failed grasp, the most informative
    /// failure (docs/information.md).
    #[serde(rename = "regrasp-esp")]
    ReGraspPaths,
    /// Beyond the paper: ReGrasp's goal choice before the first touch
    /// (`p1`) and [`Strategy::ReGraspCapture`]'s after it, with one plan
    /// per iteration whose A* path term also prices the touch risk: the
    /// probability, over a draw from the belief, that the robot newly
    /// touches the object, at the scenario's `touch_risk.metres_per_touch`
    /// (docs/information.md). One search chooses the approach that
    /// [`Strategy::ReGraspPaths`] picks from several plans.
    #[serde(rename = "regrasp-tr")]
    ReGraspTouchRisk,
}

impl Strategy {
    /// Every strategy, in the order of the report and the table.
    pub const ALL: [Self; 7] = [
        Self::Single,
        Self::ReGrasp,
        Self::ReGraspIg,
        Self::ReGraspExpected,
        Self::ReGraspCapture,
        Self::ReGraspPaths,
        Self::ReGraspTouchRisk,
    ];

    /// The name used on the command line and in reports.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Single => "single",
            Self::ReGrasp => "regrasp",
            Self::ReGraspIg => "regrasp-ig",
            Self::ReGraspExpected => "regrasp-es",
            Self::ReGraspCapture => "regrasp-esc",
            Self::ReGraspPaths => "regrasp-esp",
            Self::ReGraspTouchRisk => "regrasp-tr",
        }
    }

    /// The strategy of a [`Strategy::name`].
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }

    /// Its column heading in the per-trial table (at most 7 characters).
    #[must_use]
    pub fn short_label(self) -> &'static str {
        match self {
            Self::Single => "single",
            Self::ReGrasp => "ReGrasp",
            Self::ReGraspIg => "ReG+IG",
            Self::ReGraspExpected => "ReG+ES",
            Self::ReGraspCapture => "ReG+ESC",
            Self::ReGraspPaths => "ReG+ESP",
            Self::ReGraspTouchRisk => "ReG+TR",
        }
    }

    /// The name in the paper's Table I.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::Single => "single",
            Self::ReGrasp => "ReGrasp",
            Self::ReGraspIg => "ReGrasp+IG",
            Self::ReGraspExpected => "ReGrasp+ES",
            Self::ReGraspCapture => "ReGrasp+ESC",
            Self::ReGraspPaths => "ReGrasp+ESP",
            Self::ReGraspTouchRisk => "ReGrasp+TR",
        }
    }
}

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

fn failure(step: TrialStep) -> impl Fn(String) -> Failure {
    move |detail| Failure { step, detail }
}

/// The text of a caught panic's payload.
fn panic_detail(payload: &(dyn std::any::Any + Send)) -> String {
    let text = payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".into());
    format!("panic: {text}")
}

/// Captures a cloud through the miscalibrated camera, fits the initial
/// belief and spreads it by the calibration prior: the setup of trial
/// `index` (0-based), which [`run_trial`] runs with
/// `seeded_rng(derive_seed(derive_seed(seed, spec.seed), 0))`. Returns the
/// belief and the number of cloud points.
///
/// # Errors
/// A [`Failure`] of the capture or the fit.
pub fn initial_belief(
    world: &World,
    testbed: &Testbed,
    index: usize,
    rng: &mut SeededRng,
) -> Result<(Belief, usize), Failure> {
    fitted_belief(world, testbed, index, rng).map(|f| (f.belief, f.cloud.len()))
}

/// What the setup's capture and fit give.
struct Fitted {
    belief: Belief,
    /// The cloud, in the world frame as believed.
    cloud: PointCloud,
    /// Where the camera is believed to be.
    viewpoint: Point3<Real>,
    /// The camera, and its miscalibration, for a re-capture.
    camera: palpate_testbed::CameraParams,
    world_from_camera_error: Pose,
}

/// [`initial_belief`], with the cloud and the camera.
fn fitted_belief(
    world: &World,
    testbed: &Testbed,
    index: usize,
    rng: &mut SeededRng,
) -> Result<Fitted, Failure> {
    let scenario = world.scenario();
    let spec = &scenario.trials[index];
    let centre = scenario.world_from_object() * world.object().centroid();
    let error = calibration::error_transform(spec.linear_m, spec.angular, &centre, rng);
    let camera = scenario.camera_with_seed(rng.random::<u64>());
    let (cloud_world, viewpoint) = capture_believed(testbed, &camera, &error)
        .map_err(|e| failure(TrialStep::Capture)(e.to_string()))?;
    let fit = fit_particles(
        &cloud_world,
        &viewpoint,
        world.object().as_ref(),
        scenario.belief.particles,
        &scenario.fit,
        rng,
    )
    .map_err(|e| failure(TrialStep::Fit)(e.to_string()))?;
    let particles = scenario
        .calibration
        .spread(&fit.particles, &world.object().centroid(), rng);
    let belief =
        Belief::from_particles(particles).map_err(|e| failure(TrialStep::Fit)(e.to_string()))?;
    Ok(Fitted {
        belief,
        cloud: cloud_world,
        viewpoint,
        camera,
        world_from_camera_error: error,
    })
}

/// Runs trial `index` (0-based) of the world's scenario with each of its
/// `strategies`.
///
/// # Errors
/// [`TrialError::NoSuchTrial`]; anything failing inside the trial is in the
/// record.
pub fn run_trial(world: &World, index: usize, seed: u64) -> Result<TrialRecord, TrialError> {
    run_trial_with_progress(world, index, seed, &|_| {})
}

/// [`run_trial`], calling `on_strategy_done` after each strategy's run.
///
/// # Errors
/// [`TrialError::NoSuchTrial`].
pub fn run_trial_with_progress(
    world: &World,
    index: usize,
    seed: u64,
    on_strategy_done: &(dyn Fn(Strategy) + Sync),
) -> Result<TrialRecord, TrialError> {
    run_trial_traced(world, index, seed, on_strategy_done, false).map(|(record, _)| record)
}

/// [`run_trial_with_progress`], with the trial's trace when `traced`
/// (`crate::trace`; the record is the same either way).
///
/// # Errors
/// [`TrialError::NoSuchTrial`].
pub fn run_trial_traced(
    world: &World,
    index: usize,
    seed: u64,
    on_strategy_done: &(dyn Fn(Strategy) + Sync),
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
    let (setup, setup_secs) = timed(|| {
        catch_unwind(AssertUnwindSafe(|| setup(world, index, trial_seed)))
            .unwrap_or_else(|p| Err(failure(TrialStep::Internal)(panic_detail(p.as_ref()))))
    });
    let mut trace = traced.then(|| TrialTrace::new(world, index + 1, seed));
    let (mut record, start) = match setup {
        Ok(Prepared {
            setup,
            belief,
            mode,
            truth,
            cloud,
            tracker,
        }) => {
            if let Some(trace) = &mut trace {
                trace.cloud = cloud.points.iter().map(|p| p.coords.into()).collect();
                trace.scoring = Some(TraceScoring {
                    true_pose: TracePose::of(&truth),
                });
            }
            let start = StrategyStart {
                belief,
                mode: Some(mode),
                seed: derive_seed(trial_seed, 1),
                truth,
                tracker,
            };
            (record(setup, setup_secs), start)
        }
        Err(f) => {
            for &strategy in &scenario.strategies {
                on_strategy_done(strategy);
            }
            return Ok((record(Setup::Failed(f), setup_secs), trace));
        }
    };

    // Every strategy starts from the same belief and the same random stream,
    // so the single attempt is exactly ReGrasp's first iteration and the
    // re-planning strategies differ only by how they plan. When both run,
    // ReGrasp's run gives the single attempt's record and trace too: the
    // same values, one run fewer (single runs on its own only when
    // ReGrasp's run ended in a panic before keeping its first iteration).
    // ReGrasp runs first then, whatever the list's order: the runs are
    // independent, and the records keep the list's order.
    let traced = trace.is_some();
    let shares_single = scenario.strategies.contains(&Strategy::Single)
        && scenario.strategies.contains(&Strategy::ReGrasp);
    let (mut regrasp_run, mut single_run) = if shares_single {
        let run = run_caught(world, &start, Strategy::ReGrasp, traced, true);
        let single = run.single_from_first();
        (Some(run), single)
    } else {
        (None, None)
    };
    for &strategy in &scenario.strategies {
        let taken = match strategy {
            Strategy::Single => single_run.take(),
            Strategy::ReGrasp => regrasp_run.take(),
            _ => None,
        };
        let StrategyResult {
            record: run,
            trace: strategy_trace,
            ..
        } = taken.unwrap_or_else(|| run_caught(world, &start, strategy, traced, false));
        if let Some(trace) = &mut trace {
            trace
                .strategies
                .push(strategy_trace.unwrap_or_else(|| StrategyTrace {
                    strategy: strategy.name().into(),
                    iterations: Vec::new(),
                }));
        }
        record.strategies.push(run);
        on_strategy_done(strategy);
    }
    Ok((record, trace))
}

/// What every strategy of a trial starts from.
struct StrategyStart {
    belief: Belief,
    /// The belief's density maximum, when known.
    mode: Option<Pose>,
    /// The seed of every strategy's random stream.
    seed: u64,
    truth: Pose,
    tracker: Option<ObjectTracker>,
}

/// A strategy's record and trace (when traced).
struct StrategyResult {
    record: StrategyRecord,
    trace: Option<StrategyTrace>,
    /// Where the run stood after its first iteration, when asked to keep it.
    first: Option<FirstIteration>,
}

/// How a run would have ended had it stopped after its first iteration.
#[derive(Debug, Clone, Copy)]
struct FirstIteration {
    end: StrategyEnd,
    quality: Real,
    simulated_secs: Real,
}

impl StrategyResult {
    /// The single attempt's result, from a ReGrasp run that kept its first
    /// iteration: that iteration, and the end, quality and simulated time
    /// the run had after it. `None` when the run did not keep them (a panic
    /// ended it).
    fn single_from_first(&self) -> Option<Self> {
        let first = self.first?;
        let end = first.end;
        let record = StrategyRecord {
            strategy: Strategy::Single.name().into(),
            end,
            success: end == StrategyEnd::Grasped,
            quality: first.quality,
            simulated_secs: first.simulated_secs,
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
    strategy: Strategy,
    traced: bool,
    keep_first: bool,
) -> StrategyResult {
    let tracer = traced.then(|| StrategyTracer::new(world, strategy.name()));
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
            strategy: strategy.name().into(),
            end: StrategyEnd::Failed,
            success: false,
            quality: 0.0,
            simulated_secs: 0.0,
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

/// What the setup gives every strategy of a trial.
struct Prepared {
    /// The setup's record.
    setup: Setup,
    /// The initial belief.
    belief: Belief,
    /// Its density maximum, `p1` of every strategy's first iteration
    /// (computed once: the mean shift over every particle is not cheap).
    mode: Pose,
    /// The true pose, for scoring.
    truth: Pose,
    /// The cloud, for the trace.
    cloud: PointCloud,
    /// When the scenario tracks the object, the tracker every strategy
    /// starts from.
    tracker: Option<ObjectTracker>,
}

/// The capture and fit every strategy shares.
fn setup(world: &World, index: usize, trial_seed: u64) -> Result<Prepared, Failure> {
    let scenario = world.scenario();
    let mut rng = seeded_rng(derive_seed(trial_seed, 0));
    let testbed = world
        .new_testbed()
        .map_err(|e| failure(TrialStep::Testbed)(e.to_string()))?;
    let fitted = fitted_belief(world, &testbed, index, &mut rng)?;
    let (belief, cloud) = (fitted.belief, fitted.cloud);
    let cloud_points = cloud.len();
    let truth = testbed.true_object_pose();
    let centroid = world.object().centroid();
    let p1 = belief.hypotheses(scenario.belief.hypotheses, &scenario.belief, &mut rng)[0];
    let setup = Setup::Fitted {
        cloud_points,
        initial_error: pose_error(&centroid, &p1, &truth),
        belief: belief_spread(&belief, &centroid, &truth),
    };
    let tracker = if scenario.track_object {
        let tracker = ObjectTracker::new(
            world,
            &cloud,
            &fitted.viewpoint,
            fitted.camera,
            fitted.world_from_camera_error,
            &p1,
            derive_seed(trial_seed, TRACK_STREAM),
        )
        .map_err(failure(TrialStep::Fit))?;
        Some(tracker)
    } else {
        None
    };
    Ok(Prepared {
        setup,
        belief,
        mode: p1,
        truth,
        cloud,
        tracker,
    })
}

/// What `work` returns and its wall-clock seconds (the records' timings).
fn timed<T>(work: impl FnOnce() -> T) -> (T, f64) {
    let started = Instant::now();
    let value = work();
    (value, started.elapsed().as_secs_f64())
}

fn failed_iteration(failure: Failure) -> IterationRecord {
    IterationRecord {
        goal_hypothesis: None,
        refusals: Vec::new(),
        candidates: Vec::new(),
        plan_secs: 0.0,
        timing: IterationTiming::default(),
        plan: None,
        outcome: IterationOutcome::Failed(failure),
        contacts: Vec::new(),
        update: None,
        withdrawal: None,
        tracking: None,
        retarget: None,
        scoring: IterationScoring::default(),
    }
}

/// What one iteration leads to.
enum Next {
    /// Withdraw and re-plan.
    Replan,
    /// The strategy ends.
    End(StrategyEnd),
}

/// The state one strategy's run carries from iteration to iteration.
struct StrategyRun<'a> {
    world: &'a World,
    strategy: Strategy,
    belief: Belief,
    testbed: Testbed,
    planner: ReachPlanner,
    rng: SeededRng,
    truth: Pose,
    /// The density maximum of `belief` while it is the trial's initial
    /// belief (taken by the first iteration).
    known_mode: Option<Pose>,
    quality: Real,
    /// The belief has been updated with a tactile observation.
    touched: bool,
    /// Where the next reach starts: the start configuration, or where a
    /// `retreat` withdrawal or a `retarget` stay left the robot.
    next_start: Vec<Real>,
    /// The goal (object pose) of the last executed reach.
    last_goal: Option<Pose>,
    /// Under `retarget`, after a failed grasp: the withdrawal to the start
    /// not yet made, made by the next iteration unless it re-targets.
    deferred: Option<DeferredWithdrawal>,
    /// Follows the object with the camera, when the scenario asks.
    tracker: Option<ObjectTracker>,
    /// Records the run when the trial is traced (observes only).
    tracer: Option<StrategyTracer>,
}

/// Runs one strategy from `belief` on a fresh testbed; every failure is in
/// the record.
#[must_use]
pub fn run_strategy(
    world: &World,
    belief: Belief,
    strategy: Strategy,
    seed: u64,
    truth: &Pose,
) -> StrategyRecord {
    let start = StrategyStart {
        belief,
        mode: None,
        seed,
        truth: *truth,
        tracker: None,
    };
    run_strategy_traced(world, start, strategy, None, false).0
}

/// [`run_strategy`] from `start`, recording the run with `tracer` when
/// given; with `keep_first`, also where the run stood after its first
/// iteration (what the single attempt would have ended with).
fn run_strategy_traced(
    world: &World,
    start: StrategyStart,
    strategy: Strategy,
    tracer: Option<StrategyTracer>,
    keep_first: bool,
) -> (
    StrategyRecord,
    Option<StrategyTrace>,
    Option<FirstIteration>,
) {
    let StrategyStart {
        belief,
        mode,
        seed,
        truth,
        tracker,
    } = start;
    let mut record = StrategyRecord {
        strategy: strategy.name().into(),
        end: StrategyEnd::OutOfIterations,
        success: false,
        quality: 0.0,
        simulated_secs: 0.0,
        iterations: Vec::new(),
    };
    let scenario = world.scenario();
    let parts = world
        .new_testbed()
        .map_err(|e| failure(TrialStep::Testbed)(e.to_string()))
        .and_then(|testbed| {
            world
                .new_planner()
                .map(|planner| (testbed, planner))
                .map_err(|e| failure(TrialStep::Plan)(e.to_string()))
        });
    let (mut testbed, planner) = match parts {
        Ok(parts) => parts,
        Err(f) => {
            record.end = StrategyEnd::Failed;
            record.iterations.push(failed_iteration(f));
            return (record, tracer.map(StrategyTracer::finish), None);
        }
    };
    testbed.seed_faults(derive_seed(seed, FAULT_STREAM));
    let clock_started = testbed.time_secs();
    let object_started = testbed.true_object_pose();
    let mut run = StrategyRun {
        world,
        strategy,
        belief,
        testbed,
        planner,
        rng: seeded_rng(seed),
        truth,
        known_mode: mode,
        quality: 0.0,
        touched: false,
        next_start: world.start().to_vec(),
        last_goal: None,
        deferred: None,
        tracker,
        tracer,
    };
    let max_iterations = match strategy {
        Strategy::Single => 1,
        _ => scenario.max_iterations,
    };
    let mut first = None;
    while record.iterations.len() < max_iterations {
        // Overwritten by `iterate` or by its failure below.
        let mut iteration = failed_iteration(failure(TrialStep::Internal)("unfinished".into()));
        let next = run.iterate(&mut iteration).unwrap_or_else(|f| {
            iteration.outcome = IterationOutcome::Failed(f);
            Next::End(StrategyEnd::Failed)
        });
        let object_now = run.testbed.true_object_pose();
        if object_now != object_started {
            let centroid = world.object().centroid();
            iteration.scoring.object_displacement =
                Some(pose_error(&centroid, &object_now, &object_started));
        }
        if let Some(tracer) = &mut run.tracer {
            tracer.end(&run.belief, &iteration);
        }
        record.iterations.push(iteration);
        let ended = match next {
            Next::End(end) => Some(end),
            Next::Replan => None,
        };
        if keep_first && record.iterations.len() == 1 {
            first = Some(FirstIteration {
                end: ended.unwrap_or(StrategyEnd::OutOfIterations),
                quality: run.quality,
                simulated_secs: run.testbed.time_secs() - clock_started,
            });
        }
        if let Some(end) = ended {
            record.end = end;
            break;
        }
    }
    record.success = record.end == StrategyEnd::Grasped;
    record.quality = run.quality;
    record.simulated_secs = run.testbed.time_secs() - clock_started;
    (record, run.tracer.map(StrategyTracer::finish), first)
}

impl<'a> StrategyRun<'a> {
    /// One iteration: plan, execute, grasp or update, withdraw. Fills
    /// `rec` as it goes, so that a failure keeps what was done.
    fn iterate(&mut self, rec: &mut IterationRecord) -> Result<Next, Failure> {
        let world = self.world;
        let scenario = world.scenario();
        let k = scenario.belief.hypotheses;
        let hypotheses = match self.known_mode.take() {
            Some(p1) => self.belief.hypotheses_after(p1, k, &mut self.rng),
            None => self.belief.hypotheses(k, &scenario.belief, &mut self.rng),
        };
        if let Some(tracer) = &mut self.tracer {
            tracer.begin(&self.belief, &hypotheses);
        }
        let plan = match self.deferred.take() {
            Some(deferred) => self.retarget_or_withdraw(rec, &hypotheses, &deferred)?,
            None => self.plan(rec, &hypotheses, Instant::now())?,
        };
        let Some(plan) = plan else {
            // Nothing was executed, so nothing was observed: the belief is
            // unchanged and re-planning would fail the same way.
            rec.outcome = IterationOutcome::NoPlan;
            return Ok(Next::End(StrategyEnd::NoPlan));
        };
        let duration_secs = plan.trajectory.duration_secs();
        let record_plan = |rec: &mut IterationRecord, approach: &ExecutionReport| {
            rec.plan = Some(PlanRecord {
                path_length_rad: path_length(&plan.path),
                duration_secs,
                executed_secs: approach.stopped_at_secs,
                deadline_fired: plan.stats.deadline_fired,
                touch_rise: plan.stats.touch_rise,
            });
            rec.scoring.false_contact = approach.false_contact;
            rec.scoring.missed_chains = chain_names(world.parts(), &approach.missed_chains);
        };
        let (attempted, secs) =
            timed(|| attempt(&mut self.testbed, &plan.trajectory, world.grasp()));
        rec.timing.execute_secs = secs;
        let attempted = match attempted {
            Ok(attempted) => attempted,
            Err(AttemptError::Execute(e)) => {
                return Err(failure(TrialStep::Execute)(e.to_string()));
            }
            Err(AttemptError::Grasp { approach, source }) => {
                // The approach happened: keep it in the record and the trace.
                if let Some(tracer) = &mut self.tracer {
                    tracer.executed(world, &plan.trajectory, &approach.traversed);
                }
                record_plan(rec, &approach);
                return Err(failure(TrialStep::Grasp)(source.to_string()));
            }
        };
        let approach = attempted.approach();
        if let Some(tracer) = &mut self.tracer {
            tracer.executed(world, &plan.trajectory, &approach.traversed);
        }
        record_plan(rec, approach);
        match attempted {
            Attempt::Stopped(approach) => self.after_touch(rec, &approach),
            Attempt::Closed { approach, grasp } => self.after_grasp(rec, &approach, grasp),
        }
    }

    /// A guard stopped the approach: record the touch, update the belief
    /// when the object was touched, withdraw.
    fn after_touch(
        &mut self,
        rec: &mut IterationRecord,
        report: &ExecutionReport,
    ) -> Result<Next, Failure> {
        let parts = self.world.parts();
        rec.contacts = report
            .touches
            .iter()
            .map(|t| ContactRecord {
                phase: ContactPhase::Approach,
                chain: t
                    .chain
                    .map_or_else(|| "base".to_owned(), |c| parts.name(c).to_owned()),
                link: t.link.clone(),
                point: t.point.coords.into(),
                normal: t.normal.into(),
                normal_force_n: t.normal_force_n,
                with_object: t.with_object,
            })
            .collect();
        let object_chains = chains_with_object(
            parts,
            report.contacts.iter().map(|c| (c.chain, c.with_object)),
        );
        rec.outcome = IterationOutcome::ContactOnApproach {
            environment: report.contacts.iter().any(|c| !c.with_object),
            object_chains: chain_names(parts, &object_chains),
        };
        // A touch of the environment alone says nothing about the object:
        // no update (Section IV-D).
        if !object_chains.is_empty() {
            let (updated, secs) =
                timed(|| self.update(rec, traversed_configurations(report), object_chains));
            rec.timing.update_secs += secs;
            updated?;
        }
        let (withdrawn, secs) = timed(|| self.withdraw(rec, report, false));
        rec.timing.withdraw_secs += secs;
        withdrawn?;
        self.track(rec);
        Ok(Next::Replan)
    }

    /// The approach arrived and the hand closed: record the grasp; end on
    /// success, otherwise update the belief with the closure's contacts
    /// and withdraw.
    fn after_grasp(
        &mut self,
        rec: &mut IterationRecord,
        report: &ExecutionReport,
        grasp: GraspReport,
    ) -> Result<Next, Failure> {
        let parts = self.world.parts();
        rec.contacts = grasp
            .contacts
            .iter()
            .map(|c| ContactRecord {
                phase: ContactPhase::Grasp,
                chain: parts.name(c.chain).to_owned(),
                link: c.link.clone(),
                point: c.point.coords.into(),
                normal: c.normal.into(),
                normal_force_n: c.normal_force_n,
                with_object: true,
            })
            .collect();
        let quality = grasp.quality.map_or(0.0, |q| q.epsilon);
        self.quality = quality;
        let force_closure = grasp.quality.is_some_and(|q| q.force_closure);
        let success = force_closure && quality >= self.world.scenario().min_grasp_quality;
        let object_chains =
            chains_with_object(parts, grasp.contacts.iter().map(|c| (c.chain, true)));
        rec.outcome = IterationOutcome::Grasped {
            force_closure,
            quality,
            success,
            object_chains: chain_names(parts, &object_chains),
        };
        if success {
            return Ok(Next::End(StrategyEnd::Grasped));
        }
        let mut traversed = traversed_configurations(report);
        traversed.push(grasp.final_configuration);
        let (updated, secs) = timed(|| self.update(rec, traversed, object_chains));
        rec.timing.update_secs += secs;
        updated?;
        let (withdrawn, secs) = timed(|| self.withdraw(rec, report, true));
        rec.timing.withdraw_secs += secs;
        withdrawn?;
        self.track(rec);
        Ok(Next::Replan)
    }

    /// After a withdrawal: looks at the object again and moves the belief
    /// with it (docs/faults.md), when the scenario tracks it.
    fn track(&mut self, rec: &mut IterationRecord) {
        let Some(tracker) = &mut self.tracker else {
            return;
        };
        let (observed, secs) =
            timed(|| tracker.observe(self.world, &self.testbed, &mut self.belief));
        rec.timing.update_secs += secs;
        rec.tracking = Some(match observed {
            Ok(motion) => Tracking::Seen(motion),
            Err(detail) => Tracking::Lost { detail },
        });
    }

    /// The strategy's plan from `self.next_start`.
    fn plan(
        &mut self,
        rec: &mut IterationRecord,
        hypotheses: &[Pose],
        started: Instant,
    ) -> Result<Option<Box<ReachPlan>>, Failure> {
        match self.strategy {
            Strategy::ReGraspCapture | Strategy::ReGraspPaths if self.touched => {
                self.plan_by_capture(rec, hypotheses, started, CAPTURE_PLANS)
            }
            Strategy::ReGraspTouchRisk if self.touched => {
                self.plan_by_capture(rec, hypotheses, started, 1)
            }
            Strategy::ReGraspPaths => self.plan_paths_to_p1(rec, hypotheses, started),
            _ => self.plan_by_hypotheses(rec, hypotheses, started),
        }
    }

    /// Under `retarget`, after a failed grasp with the hand re-opened at
    /// the pre-grasp: plans from there when the new `p1` moved less than
    /// the scenario's `retarget_within_m` from the failed goal; otherwise,
    /// or when nothing can be planned from there, withdraws to the start
    /// along `deferred`'s approach and plans from the start.
    fn retarget_or_withdraw(
        &mut self,
        rec: &mut IterationRecord,
        hypotheses: &[Pose],
        deferred: &DeferredWithdrawal,
    ) -> Result<Option<Box<ReachPlan>>, Failure> {
        let centroid = self.world.object().centroid();
        let goal_moved_m = (deferred.goal * centroid - hypotheses[0] * centroid).norm();
        if goal_moved_m < self.world.scenario().retarget_within_m
            && let Some(plan) = self.plan(rec, hypotheses, Instant::now())?
        {
            rec.retarget = Some(RetargetRecord {
                goal_moved_m,
                retargeted: true,
                withdrawal: None,
            });
            return Ok(Some(plan));
        }
        let tried_secs = rec.plan_secs;
        let (withdrawn, secs) =
            timed(|| self.withdraw_along(&deferred.traversed, WithdrawPolicy::Start, 0.0));
        rec.timing.withdraw_secs += secs;
        rec.retarget = Some(RetargetRecord {
            goal_moved_m,
            retargeted: false,
            withdrawal: Some(withdrawn?),
        });
        let plan = self.plan(rec, hypotheses, Instant::now())?;
        rec.plan_secs += tried_secs;
        Ok(plan)
    }

    /// Plans to `goal`, the others of `hypotheses` after it (J compares
    /// against them), and records the goal's error and, when it is refused,
    /// why under 1-based `number`.
    fn plan_to(
        &mut self,
        rec: &mut IterationRecord,
        goal: Pose,
        number: usize,
        others: impl Iterator<Item = Pose>,
    ) -> Result<Option<Box<ReachPlan>>, Failure> {
        let world = self.world;
        let touch_risk = self.touch_risk()?;
        let query = ReachQuery {
            information_gain: (self.strategy == Strategy::ReGraspIg).then(|| InformationGain {
                contact_model: world.contact_model().clone(),
                sensors: world.sensors().clone(),
            }),
            touch_risk,
            ..world.reach_query(
                self.next_start.clone(),
                goal,
                others,
                self.belief.covariance_diagonal(),
            )
        };
        rec.scoring.goal_error = Some(pose_error(&world.object().centroid(), &goal, &self.truth));
        let outcome = self
            .planner
            .plan(&query, &world.environment(goal), &mut self.rng)
            .map_err(|e| failure(TrialStep::Plan)(e.to_string()))?;
        Ok(match outcome {
            ReachOutcome::Planned(found) => Some(found),
            other => {
                rec.refusals.push(GoalRefusal {
                    hypothesis: number,
                    reason: refusal(other),
                });
                None
            }
        })
    }

    /// [`Strategy::ReGraspTouchRisk`]'s touch risk against a fresh draw from
    /// the belief ([`World::touch_risk`]); `None` for the other strategies.
    fn touch_risk(&mut self) -> Result<Option<TouchRisk>, Failure> {
        if self.strategy != Strategy::ReGraspTouchRisk {
            return Ok(None);
        }
        self.world
            .touch_risk(&self.belief, &mut self.rng)
            .map(Some)
            .map_err(|e| failure(TrialStep::Plan)(e.to_string()))
    }

    /// The goal is the grasp at `p1`. When it cannot be reached (the
    /// pre-grasp at `p1` collides with the table, say), the next hypotheses
    /// are tried in turn as the goal, each moved to the front so that J
    /// compares against it: the robot still learns by moving. When this
    /// iteration weighs candidates, every hypothesis is planned to and the
    /// plan most likely to succeed is kept.
    fn plan_by_hypotheses(
        &mut self,
        rec: &mut IterationRecord,
        hypotheses: &[Pose],
        started: Instant,
    ) -> Result<Option<Box<ReachPlan>>, Failure> {
        let mut planned = Vec::new();
        for goal in 0..hypotheses.len() {
            let mut ordered = hypotheses.to_vec();
            ordered.swap(0, goal);
            let found = self.plan_to(rec, ordered[0], goal + 1, ordered.into_iter().skip(1))?;
            rec.plan_secs = started.elapsed().as_secs_f64();
            match found {
                Some(found) if self.weighs_candidates() => {
                    planned.push((goal + 1, hypotheses[goal], found));
                }
                Some(found) => {
                    self.chose(rec, goal + 1, hypotheses[goal]);
                    return Ok(Some(found));
                }
                None => {}
            }
        }
        if planned.is_empty() {
            return Ok(None);
        }
        let model = self.success_model()?;
        let chosen = self.most_likely_to_succeed(rec, planned, |plan, _| model.plan_value(plan))?;
        rec.plan_secs = started.elapsed().as_secs_f64();
        Ok(Some(chosen))
    }

    /// [`Strategy::ReGraspCapture`]: ranks the goals of the pool (the
    /// hypotheses, then draws from the belief; a draw is numbered after the
    /// hypotheses) by the probability that a grasp there holds under the
    /// belief ([`SuccessModel::capture_value`]), plans to them in that order
    /// until `plans` plans are made, and keeps the plan of highest expected
    /// success with that grasp model ([`SuccessModel::capture_plan_value`]).
    fn plan_by_capture(
        &mut self,
        rec: &mut IterationRecord,
        hypotheses: &[Pose],
        started: Instant,
        plans: usize,
    ) -> Result<Option<Box<ReachPlan>>, Failure> {
        let model = self.success_model()?;
        let extra = CAPTURE_POOL.saturating_sub(hypotheses.len()).max(1);
        let draws = draw_particles(&self.belief, extra, &mut self.rng)
            .map_err(|e| failure(TrialStep::Plan)(e.to_string()))?;
        let pool: Vec<Pose> = hypotheses.iter().chain(draws.poses()).copied().collect();
        let values: Vec<f64> = pool.iter().map(|g| model.capture_value(g)).collect();
        let mut order: Vec<usize> = (0..pool.len()).collect();
        // Stable: equal values keep pool order.
        order.sort_by(|&a, &b| values[b].total_cmp(&values[a]));
        let mut planned = Vec::new();
        for i in order {
            if planned.len() >= plans {
                break;
            }
            if let Some(found) = self.plan_to(rec, pool[i], i + 1, hypotheses.iter().copied())? {
                planned.push((i + 1, pool[i], found));
            }
        }
        rec.plan_secs = started.elapsed().as_secs_f64();
        let chosen = self.choose_by_capture(rec, planned, &model)?;
        rec.plan_secs = started.elapsed().as_secs_f64();
        Ok(chosen)
    }

    /// [`Strategy::ReGraspPaths`] before the first touch: up to
    /// [`CAPTURE_PLANS`] plans to `p1` (the random stream moves on between
    /// them, so each has its own local roadmaps), and the one of highest
    /// expected success with the grasp model
    /// ([`SuccessModel::capture_plan_value`]: the goal is the same, so the
    /// approach decides). When `p1` is refused, the hypotheses are tried as
    /// ReGrasp tries them.
    fn plan_paths_to_p1(
        &mut self,
        rec: &mut IterationRecord,
        hypotheses: &[Pose],
        started: Instant,
    ) -> Result<Option<Box<ReachPlan>>, Failure> {
        let mut planned = Vec::new();
        while planned.len() < CAPTURE_PLANS {
            let others = hypotheses.iter().skip(1).copied();
            match self.plan_to(rec, hypotheses[0], 1, others)? {
                Some(found) => planned.push((1, hypotheses[0], found)),
                None => break,
            }
        }
        if planned.is_empty() {
            return self.plan_by_hypotheses(rec, hypotheses, started);
        }
        let model = self.success_model()?;
        let chosen = self.choose_by_capture(rec, planned, &model)?;
        rec.plan_secs = started.elapsed().as_secs_f64();
        Ok(chosen)
    }

    /// Of the planned candidates, the one of highest expected success with
    /// the grasp model ([`Self::most_likely_to_succeed`]); a lone one is
    /// taken without scoring.
    fn choose_by_capture(
        &mut self,
        rec: &mut IterationRecord,
        mut planned: Vec<(usize, Pose, Box<ReachPlan>)>,
        model: &SuccessModel<'_>,
    ) -> Result<Option<Box<ReachPlan>>, Failure> {
        if planned.len() <= 1 {
            return Ok(planned.pop().map(|(number, goal, plan)| {
                self.chose(rec, number, goal);
                plan
            }));
        }
        self.most_likely_to_succeed(rec, planned, |plan, goal| {
            model.capture_plan_value(plan, goal)
        })
        .map(Some)
    }

    fn success_model(&mut self) -> Result<SuccessModel<'a>, Failure> {
        SuccessModel::new(self.world, &self.belief, &mut self.rng)
            .map_err(|e| failure(TrialStep::Plan)(e.to_string()))
    }

    /// True when this iteration chooses among the plans to every hypothesis
    /// ([`Strategy::ReGraspExpected`] once the belief holds a tactile
    /// observation). Before the first, the belief is the fit spread by the
    /// calibration prior: its hypotheses are draws of that prior around
    /// `p1`, and a 1,000-particle estimate of a sharp criterion only adds
    /// noise to the choice of `p1` (docs/information.md).
    fn weighs_candidates(&self) -> bool {
        self.strategy == Strategy::ReGraspExpected && self.touched
    }

    /// Of the planned candidates `(number, goal, plan)`, the one of highest
    /// `value` (ties: the earlier): the expected success of its execution
    /// under the belief. Records each candidate's value and, for scoring,
    /// its goal's error; sets the goal's number and error.
    fn most_likely_to_succeed(
        &mut self,
        rec: &mut IterationRecord,
        planned: Vec<(usize, Pose, Box<ReachPlan>)>,
        value: impl Fn(&ReachPlan, &Pose) -> Result<f64, palpate_belief::BeliefError>,
    ) -> Result<Box<ReachPlan>, Failure> {
        let centroid = self.world.object().centroid();
        let mut best: Option<(f64, usize)> = None;
        for (k, (number, goal, plan)) in planned.iter().enumerate() {
            let value = value(plan, goal).map_err(|e| failure(TrialStep::Plan)(e.to_string()))?;
            rec.candidates.push(GoalCandidate {
                hypothesis: *number,
                expected_success: value,
            });
            rec.scoring
                .candidate_errors
                .push(pose_error(&centroid, goal, &self.truth));
            if best.is_none_or(|(v, _)| value > v) {
                best = Some((value, k));
            }
        }
        let (number, goal, plan) = planned
            .into_iter()
            .nth(best.map_or(0, |(_, k)| k))
            .unwrap_or_else(|| unreachable!("a candidate was planned"));
        self.chose(rec, number, goal);
        Ok(plan)
    }

    /// The plan to `goal`, numbered `number` among the goals tried, is the
    /// one executed: its number and goal error go in the record, and the
    /// goal is kept for a `retarget` stay.
    fn chose(&mut self, rec: &mut IterationRecord, number: usize, goal: Pose) {
        rec.goal_hypothesis = Some(number);
        rec.scoring.goal_error = Some(pose_error(
            &self.world.object().centroid(),
            &goal,
            &self.truth,
        ));
        self.last_goal = Some(goal);
    }

    fn update(
        &mut self,
        rec: &mut IterationRecord,
        traversed: Vec<Vec<Real>>,
        contacts: Vec<ChainId>,
    ) -> Result<(), Failure> {
        let world = self.world;
        let evidence = Evidence {
            traversed,
            contacts,
        };
        let report = palpate_belief::update(
            &mut self.belief,
            &evidence,
            world.observed_robot(),
            world.contact_model(),
            &world.scenario().belief,
            &mut self.rng,
        )
        .map_err(|e| failure(TrialStep::Update)(e.to_string()))?;
        rec.update = Some(UpdateRecord {
            ess_before: report.ess_before,
            ess_after: report.ess_after,
            collapsed: report.collapsed,
            resampled: report.resampled,
        });
        self.touched = true;
        rec.scoring.belief_after = Some(belief_spread(
            &self.belief,
            &world.object().centroid(),
            &self.truth,
        ));
        Ok(())
    }

    /// The measured configuration within the joint limits: fingers that
    /// closed on the object are pressed up to a few mrad past their limits,
    /// where the testbed refuses a trajectory's waypoint and the planner a
    /// start.
    fn measured(&self) -> Vec<Real> {
        let mut q = self.testbed.configuration();
        self.world.model().clamp_to_limits(&mut q);
        q
    }

    /// Withdraws by the scenario's policy, executing the motion with the
    /// guards off (it leads away from the contact): re-opens the hand to
    /// the pre-grasp when it `closed`, then goes back along the
    /// configurations `approach` traversed ([`Self::withdraw_along`]);
    /// under `retarget` after a failed grasp it stays with the hand open
    /// and leaves the way back to the next iteration. Sets where the next
    /// reach starts.
    fn withdraw(
        &mut self,
        rec: &mut IterationRecord,
        approach: &ExecutionReport,
        closed: bool,
    ) -> Result<(), Failure> {
        let world = self.world;
        let policy = world.scenario().withdraw;
        if policy == WithdrawPolicy::Teleport {
            self.testbed
                .set_configuration(world.start())
                .map_err(|e| failure(TrialStep::Withdraw)(e.to_string()))?;
            self.next_start = world.start().to_vec();
            rec.withdrawal = Some(WithdrawalRecord {
                policy,
                executed_secs: 0.0,
                teleported: true,
                end_configuration: world.start().to_vec(),
            });
            return Ok(());
        }
        let mut executed_secs = 0.0;
        if closed {
            let current = self.measured();
            let mut open = current.clone();
            for &(i, v) in world.pregrasp() {
                open[i] = v;
            }
            executed_secs += self.execute_unguarded(&[current, open])?;
        }
        if policy == WithdrawPolicy::Retarget
            && closed
            && let Some(goal) = self.last_goal
        {
            self.deferred = Some(DeferredWithdrawal {
                traversed: approach.traversed.clone(),
                goal,
            });
            let end_configuration = self.measured();
            self.next_start = end_configuration.clone();
            rec.withdrawal = Some(WithdrawalRecord {
                policy,
                executed_secs,
                teleported: false,
                end_configuration,
            });
            return Ok(());
        }
        rec.withdrawal = Some(self.withdraw_along(&approach.traversed, policy, executed_secs)?);
        Ok(())
    }

    /// Goes back along `traversed` (an approach's executed configurations)
    /// to `policy`'s target, timed with the planner's motion limits. When
    /// the robot does not end within
    /// [`crate::withdraw::ARRIVAL_TOLERANCE_RAD`] of the target it is set
    /// there, and the record says so. `executed_secs` is the trajectory
    /// time already spent on this withdrawal (re-opening the hand).
    fn withdraw_along(
        &mut self,
        traversed: &[(Real, Vec<Real>)],
        policy: WithdrawPolicy,
        executed_secs: f64,
    ) -> Result<WithdrawalRecord, Failure> {
        let world = self.world;
        let (path, target) =
            crate::withdraw::path_back(traversed, policy, &self.measured(), world.start());
        let executed_secs = executed_secs + self.execute_unguarded(&path)?;
        let teleported = !crate::withdraw::arrived(&self.testbed.configuration(), &target);
        if teleported {
            self.testbed
                .set_configuration(&target)
                .map_err(|e| failure(TrialStep::Withdraw)(e.to_string()))?;
        }
        let end_configuration = self.measured();
        self.next_start = match policy {
            // The paper plans every reach from the start.
            WithdrawPolicy::Teleport | WithdrawPolicy::Start | WithdrawPolicy::Retarget => {
                world.start().to_vec()
            }
            WithdrawPolicy::Retreat => end_configuration.clone(),
        };
        Ok(WithdrawalRecord {
            policy,
            executed_secs,
            teleported,
            end_configuration,
        })
    }

    /// Executes `path` with the guards off, timed with the planner's motion
    /// limits; returns its trajectory time (0 for a path whose states all
    /// coincide, which needs no motion).
    fn execute_unguarded(&mut self, path: &[Vec<Real>]) -> Result<f64, Failure> {
        let limits = self.planner.motion_limits();
        let trajectory =
            time_parameterise(path, &limits, self.planner.params().samples_per_segment);
        if trajectory.configurations.len() < 2 {
            return Ok(0.0);
        }
        let report = self
            .testbed
            .execute_unguarded(&trajectory)
            .map_err(|e| failure(TrialStep::Withdraw)(e.to_string()))?;
        Ok(report.stopped_at_secs - trajectory.times_secs[0])
    }
}

/// The way back to the start that a `retarget` stay after a failed grasp
/// put off: the approach it would retrace, and the goal that failed.
struct DeferredWithdrawal {
    traversed: Vec<(Real, Vec<Real>)>,
    goal: Pose,
}

/// The stream of a trial's seed the object tracker's re-captures are drawn
/// from.
const TRACK_STREAM: u64 = 0x7AC4;

/// The stream of a strategy's seed the testbed's sensing faults are drawn
/// from (docs/faults.md): apart from every draw the strategy makes itself.
const FAULT_STREAM: u64 = 0xFA17;

/// Goals [`Strategy::ReGraspCapture`] ranks by their grasp: the
/// hypotheses, then draws from the belief.
pub const CAPTURE_POOL: usize = 32;
/// Plans [`Strategy::ReGraspCapture`] makes per iteration (to the best goals
/// by their grasp that can be planned to), of which it executes the most
/// likely to succeed.
pub const CAPTURE_PLANS: usize = 3;

/// The chains among `contacts` that touched the object, each once, in the
/// order of their names (the order records list them in).
fn chains_with_object(
    parts: &RobotParts,
    contacts: impl Iterator<Item = (ChainId, bool)>,
) -> Vec<ChainId> {
    let mut chains: Vec<ChainId> = contacts
        .filter(|(_, with_object)| *with_object)
        .map(|(chain, _)| chain)
        .collect();
    chains.sort_by(|a, b| parts.name(*a).cmp(parts.name(*b)));
    chains.dedup();
    chains
}

/// The names of `chains`, for a record.
fn chain_names(parts: &RobotParts, chains: &[ChainId]) -> Vec<String> {
    chains.iter().map(|&c| parts.name(c).to_owned()).collect()
}

/// The configurations an execution reached, in order.
fn traversed_configurations(report: &ExecutionReport) -> Vec<Vec<Real>> {
    report.traversed.iter().map(|(_, q)| q.clone()).collect()
}

/// Joint-space length of a piecewise-straight path.
fn path_length(path: &[Vec<Real>]) -> Real {
    path.windows(2)
        .map(|w| {
            w[0].iter()
                .zip(&w[1])
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<Real>()
                .sqrt()
        })
        .sum()
}

fn refusal(outcome: ReachOutcome) -> PlanRefusal {
    match outcome {
        ReachOutcome::Planned(_) => unreachable!("a planned reach is not a refusal"),
        ReachOutcome::InvalidStart { collision } => PlanRefusal::StartInCollision {
            detail: collision.to_string(),
        },
        ReachOutcome::GoalUnreachable {
            position_error_m,
            angle_error_rad,
        } => PlanRefusal::GoalUnreachable {
            position_error_m,
            angle_error_rad,
        },
        ReachOutcome::GoalInCollision { collision } => PlanRefusal::GoalInCollision {
            detail: collision.to_string(),
        },
        ReachOutcome::NoPath => PlanRefusal::NoPath,
        ReachOutcome::BudgetExhausted { which } => PlanRefusal::BudgetExhausted {
            budget: match which {
                Budget::Iterations => "expansions",
                Budget::MotionChecks => "motion_checks",
            }
            .into(),
        },
        ReachOutcome::DeadlineExceeded => PlanRefusal::DeadlineExceeded,
    }
}
