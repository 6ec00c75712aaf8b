//! The hierarchical reach-to-grasp planner of Section IV-C for a robot with
//! an arm and a hand (the 21-DoF Justin of `scenarios/robots/justin.urdf`).
//!
//! [`ReachPlanner::plan`] turns a [`ReachQuery`] into a [`ReachOutcome`]:
//!
//! 1. **Goal**: IK of the torso + arm joints for the pre-grasp palm pose at
//!    `p1`, hand joints set to the pre-grasp values; a colliding solution is
//!    retried from other seeds.
//! 2. **Global PRM** over the torso + arm joints, the hand joints
//!    interpolated from start to goal ([`HandInterpolation`]), sampling the
//!    joint box spanned by start and goal widened by `global_margin_rad`. The
//!    roadmap is kept between plans while start and goal stay in its box:
//!    re-planning after a touch re-checks the same samples against the new
//!    environment instead of drawing new ones.
//! 3. **Local PRM** over all joints, sampled in a tube around the current
//!    path ([`TubeSpace`]), `local_passes` times with the tube's half-width
//!    multiplied by `local_shrink` each pass; the current path's states are
//!    in each local roadmap, so a pass never loses the path it refines.
//! 4. **Smoothing**: collision-free shortcuts that do not raise the cost,
//!    then simulated annealing of the subdivided path's waypoints under the
//!    plan's objective (every accepted move checked).
//! 5. **Timing**: trapezoidal, synchronised, rest-to-rest per segment
//!    ([`time_parameterise`]).
//!
//! Costs are those of eqs. (4)-(7) ([`ReachObjective`]); the plain plan
//! (ReGrasp) uses eq. (5), a query with [`InformationGain`] (ReGrasp+IG)
//! eq. (6). Collision checking ([`RobotChecker`]) covers the table, the
//! object at `p1` (the other hypotheses are not obstacles) and self-collision
//! between links at least `self_collision_min_joints` joints apart, except
//! hand-hand pairs. Motions are checked so that no collision point moves more
//! than `collision_resolution_m` between checked states ([`WorkspaceBound`]).
//!
//! **Budgets.** The work of a plan is bounded deterministically, so that a
//! seed gives the same plan on every machine: `max_expansions` and
//! `max_motion_checks` per PRM query (the global search and each local
//! pass), the roadmap capacities and the fixed smoothing iteration counts.
//! A global search that spends a budget answers
//! [`ReachOutcome::BudgetExhausted`]; a local pass that does is discarded
//! and counted ([`ReachStats::local_budget_exhausted`]). The wall-clock
//! `deadline_secs` is only a safety net, and says when it fires
//! ([`ReachOutcome::DeadlineExceeded`], [`ReachStats::deadline_fired`]).

mod collision;
mod costs;
mod environment;
mod lift;
mod metric;
mod params;
mod robot;
mod separation;
mod smoothing;
mod timing;
mod touch_risk;

pub use collision::{Collision, RobotChecker, RobotScratch, SDF_MARGIN_M};
pub use costs::{CostScratch, GoalTerm, InformationGain, MIN_VARIANCE, ReachObjective};
pub use environment::Environment;
pub use lift::{HandInterpolation, Lifted};
pub use metric::{TubeSpace, WorkspaceBound};
pub use params::PlannerParams;
pub use robot::RobotGeometry;
pub use timing::{MotionLimits, time_parameterise};
pub use touch_risk::{CoverSphere, TouchRisk, TouchRiskTerm, TouchScratch, sphere_cover};

use palpate_geometry::math::{Pose, Real};
use palpate_geometry::pose_is_finite;
use palpate_geometry::rng::SeededRng;
use palpate_kinematics::{IkOutcome, IkProblem, JointTrajectory, Model, RobotParts, solve_ik};
use std::sync::Arc;
use std::time::{Duration, Instant};

use crate::objective::Objective;
use crate::prm::{Prm, PrmParams};
use crate::problem::{Budget, Limit, PlanOutcome, Planner, Problem, Termination};
use crate::space::{RealVectorSpace, StateSpace, euclidean, lerp};
use crate::validity::{DiscreteMotionValidator, ValidityChecker};
use smoothing::Smoother;

/// Malformed input to the reach planner (bad data, not a planning failure).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReachError {
    /// A parameter is out of range; the message names the field.
    #[error("invalid planner parameter {0}")]
    Params(String),
    /// The robot model's collision geometry cannot be loaded.
    #[error("robot model: {0}")]
    Robot(#[from] palpate_kinematics::KinematicsError),
    /// The query is malformed; the message names the field.
    #[error("invalid reach query: {0}")]
    Query(String),
}

/// The hand's pre-grasp configuration.
#[derive(Debug, Clone, PartialEq)]
pub enum HandGoal {
    /// `(index in q, value)` pairs; joints not named keep their start value.
    Joints(Vec<(usize, Real)>),
    /// One value per hand joint, in the order of
    /// [`RobotGeometry::hand_joints`].
    Hand(Vec<Real>),
}

/// One reach-to-grasp planning query.
#[derive(Debug, Clone)]
pub struct ReachQuery {
    /// The start configuration (all joints).
    pub start: Vec<Real>,
    /// The pre-grasp palm pose at the most likely object pose `p1`.
    pub world_from_palm_goal: Pose,
    /// The pre-grasp hand joints.
    pub pregrasp: HandGoal,
    /// The object-pose hypotheses `p1..pk`, `p1` first.
    pub hypotheses: Vec<Pose>,
    /// Diagonal of the hypotheses' covariance `A`: `[x, y, z]` (m^2) and
    /// rotation vector `[rx, ry, rz]` (rad^2), world axes.
    pub covariance_diagonal: [Real; 6],
    /// With `Some`, plan ReGrasp+IG (eq. 6); with `None`, ReGrasp (eq. 5).
    pub information_gain: Option<InformationGain>,
    /// With `Some`, the path term also prices the touch risk against these
    /// hypotheses (`regrasp-tr`, [`TouchRiskTerm`]).
    pub touch_risk: Option<TouchRisk>,
}

/// Counters and timings of one plan.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ReachStats {
    /// Samples in the global roadmap, and how many of them are valid.
    pub global_samples: (usize, usize),
    /// True when the global roadmap of a previous plan was reused.
    pub reused_roadmap: bool,
    /// A* expansions over all PRMs of the plan.
    pub expansions: usize,
    /// Motions validated over all PRMs of the plan.
    pub motion_checks: usize,
    /// Local passes whose path replaced the previous one.
    pub local_improvements: usize,
    /// Path cost after the global PRM, after the local passes, after
    /// smoothing.
    pub costs: [Real; 3],
    /// Seconds spent in IK, the global PRM, the local PRMs, smoothing.
    pub phase_secs: [Real; 4],
    /// Local passes stopped by a deterministic budget (`max_expansions`,
    /// `max_motion_checks`) before reaching the goal; their partial search is
    /// discarded and the previous path kept, the same on every machine.
    pub local_budget_exhausted: usize,
    /// True when the wall-clock safety net (`deadline_secs`) cut the local
    /// passes short (a pass stopped, or the remaining ones skipped): the plan
    /// is still valid, but which path it holds depends on the machine.
    pub deadline_fired: bool,
    /// With a touch risk: the rise of its touched fraction along the plan's
    /// path, read at [`TOUCH_RISE_SAMPLES`] states (the probability the plan
    /// predicts of touching the object on the way; [`ReachPlanner::touch_rise`]).
    pub touch_rise: Option<Real>,
}

/// States along a plan's path at which [`ReachStats::touch_rise`] is read.
pub const TOUCH_RISE_SAMPLES: usize = 100;

/// A planned reach.
#[derive(Debug, Clone, PartialEq)]
pub struct ReachPlan {
    /// The timed trajectory, start to pre-grasp.
    pub trajectory: JointTrajectory,
    /// The smoothed path the trajectory follows (straight segments).
    pub path: Vec<Vec<Real>>,
    /// The goal configuration found by IK.
    pub goal_configuration: Vec<Real>,
    /// The path's cost under the plan's objective.
    pub cost: Real,
    /// Counters and timings.
    pub stats: ReachStats,
}

/// What [`ReachPlanner::plan`] answers.
#[derive(Debug, Clone, PartialEq)]
pub enum ReachOutcome {
    /// A collision-free trajectory to the pre-grasp.
    Planned(Box<ReachPlan>),
    /// The start configuration collides or leaves the joint limits.
    InvalidStart {
        /// What collides.
        collision: Collision,
    },
    /// IK found no configuration reaching the palm pose.
    GoalUnreachable {
        /// Best position error found (m).
        position_error_m: Real,
        /// Best angle error found (rad).
        angle_error_rad: Real,
    },
    /// Every IK solution collides.
    GoalInCollision {
        /// What collides in the last solution tried.
        collision: Collision,
    },
    /// The global roadmap at full size holds no path.
    NoPath,
    /// The global search spent a deterministic budget of
    /// [`PlannerParams`] (`max_expansions` or `max_motion_checks`) before
    /// reaching the goal: the same query, seed and roadmap give this outcome
    /// on every machine.
    BudgetExhausted {
        /// The budget spent.
        which: Budget,
    },
    /// The wall-clock safety net (`deadline_secs`) fired during the global
    /// search: a machine-dependent outcome, which the default budgets and
    /// deadline are meant never to produce.
    DeadlineExceeded,
}

/// The smoother over all joints, as the local passes and smoothing use it.
type FullSmoother<'a> =
    Smoother<'a, RobotChecker, DiscreteMotionValidator<WorkspaceBound>, ReachObjective>;

type GlobalPrm = Prm<
    RealVectorSpace,
    Lifted<RobotChecker>,
    DiscreteMotionValidator<WorkspaceBound>,
    Lifted<ReachObjective>,
>;

/// The global roadmap and the joint box it samples.
struct GlobalRoadmap {
    sampling: RealVectorSpace,
    prm: GlobalPrm,
}

/// The hierarchical planner; keeps its global roadmap between plans.
pub struct ReachPlanner {
    geometry: Arc<RobotGeometry>,
    params: PlannerParams,
    global: Option<GlobalRoadmap>,
}

impl std::fmt::Debug for ReachPlanner {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ReachPlanner")
            .field("geometry", &self.geometry)
            .field("params", &self.params)
            .field(
                "global_samples",
                &self.global.as_ref().map(|g| g.prm.roadmap_len()),
            )
            .finish()
    }
}

impl ReachPlanner {
    /// A planner for `model`, whose `parts` name the palm and the chains
    /// the global roadmap moves (torso and arm), with `params`.
    ///
    /// # Errors
    /// [`ReachError`] for invalid parameters or a collision mesh that does
    /// not load.
    pub fn new(
        model: Arc<Model>,
        parts: &RobotParts,
        params: PlannerParams,
    ) -> Result<Self, ReachError> {
        params.validate()?;
        let geometry = Arc::new(RobotGeometry::new(
            model,
            parts,
            params.self_collision_min_joints,
        )?);
        Ok(Self {
            geometry,
            params,
            global: None,
        })
    }

    /// The robot geometry (collision shapes, joint layout).
    #[must_use]
    pub fn geometry(&self) -> &Arc<RobotGeometry> {
        &self.geometry
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &PlannerParams {
        &self.params
    }

    /// The collision checker this planner uses in `environment`.
    #[must_use]
    pub fn checker(&self, environment: &Environment) -> RobotChecker {
        RobotChecker::new(self.geometry.clone(), environment.clone())
    }

    /// Sum of J (eq. 7) at `samples` states spread evenly (by joint-space arc
    /// length) along `path`: a path-length-independent measure of how
    /// informative a path is (lower is more informative).
    #[must_use]
    pub fn information_sum(
        &self,
        path: &[Vec<Real>],
        information: &InformationGain,
        hypotheses: &[Pose],
        samples: usize,
    ) -> Real {
        let objective = ReachObjective::new(
            self.geometry.clone(),
            self.params.clone(),
            Pose::identity(),
            GoalTerm::Se3,
            Some((information.clone(), hypotheses.into())),
        );
        let mut scratch = objective.new_scratch();
        resample(path, samples)
            .iter()
            .map(|q| objective.information_at(q, &mut scratch))
            .sum()
    }

    /// The touch risk's rise along `path` at `samples` states spread evenly
    /// (by joint-space arc length): `sum max(0, T(x_i+1) - T(x_i))`, the
    /// probability under `risk`'s hypotheses that the path touches the
    /// object when the touched sets are nested ([`TouchRiskTerm`]), without
    /// `kappa`.
    #[must_use]
    pub fn touch_rise(&self, path: &[Vec<Real>], risk: &TouchRisk, samples: usize) -> Real {
        self.rise_along(
            &TouchRiskTerm::new(&self.geometry, risk.clone()),
            path,
            samples,
        )
    }

    /// [`Self::touch_rise`] for a term already made for this robot.
    fn rise_along(&self, term: &TouchRiskTerm, path: &[Vec<Real>], samples: usize) -> Real {
        let mut fk = self.geometry.model.new_scratch();
        let mut scratch = TouchScratch::default();
        let touched: Vec<Real> = resample(path, samples)
            .iter()
            .map(|q| {
                if self.geometry.model.forward_kinematics(q, &mut fk).is_err() {
                    return 0.0;
                }
                term.touched_fraction(&fk, &mut scratch)
            })
            .collect();
        touched.windows(2).map(|w| (w[1] - w[0]).max(0.0)).sum()
    }

    /// Plans a reach (see the module documentation). Deterministic for the
    /// state of `rng` (and the planner's roadmap), whatever the number of
    /// threads.
    ///
    /// # Errors
    /// [`ReachError::Query`] for a malformed query (wrong lengths, non-finite
    /// values, bad joint indices, no hypothesis, non-positive variances).
    /// Planning failures are [`ReachOutcome`]s.
    pub fn plan(
        &mut self,
        query: &ReachQuery,
        environment: &Environment,
        rng: &mut SeededRng,
    ) -> Result<ReachOutcome, ReachError> {
        // A plan starts hundreds of small parallel tasks (each expansion's
        // edge costs, each batch of checks). From a thread outside rayon's
        // pool every one of them is handed to the pool and waited for, a
        // pair of context switches each; from inside the pool it is pushed
        // on the thread's own queue. So a caller outside the pool (a
        // program's main thread) enters it once, for the whole plan.
        if rayon::current_thread_index().is_none() {
            return rayon::scope(|_| self.plan_in_pool(query, environment, rng));
        }
        self.plan_in_pool(query, environment, rng)
    }

    /// [`Self::plan`], on a thread of rayon's pool.
    fn plan_in_pool(
        &mut self,
        query: &ReachQuery,
        environment: &Environment,
        rng: &mut SeededRng,
    ) -> Result<ReachOutcome, ReachError> {
        let started = Instant::now();
        // Budgets bound the work deterministically; the deadline is only a
        // safety net against pathological inputs, reported when it fires.
        let termination = Termination {
            deadline: started.checked_add(Duration::from_secs_f64(self.params.deadline_secs)),
            max_iterations: Some(self.params.max_expansions),
            max_motion_checks: Some(self.params.max_motion_checks),
        };
        let goal_hand = self.validate(query, environment)?;
        let checker = self.checker(environment);
        let mut check_scratch = checker.new_scratch();
        if let Some(collision) = checker.first_collision(&query.start, &mut check_scratch) {
            return Ok(ReachOutcome::InvalidStart { collision });
        }
        let mut stats = ReachStats::default();

        // 1. Goal configuration.
        let goal = match self.goal_configuration(query, &goal_hand, &checker, rng)? {
            Ok(goal) => goal,
            Err(outcome) => return Ok(outcome),
        };
        stats.phase_secs[0] = started.elapsed().as_secs_f64();

        // 2. Global PRM.
        let information = query
            .information_gain
            .clone()
            .map(|gain| (gain, Arc::<[Pose]>::from(query.hypotheses.as_slice())));
        let goal_term = if information.is_some() {
            self.mahalanobis_goal(&query.covariance_diagonal)
        } else {
            GoalTerm::Se3
        };
        let touch_term = query
            .touch_risk
            .clone()
            .map(|risk| Arc::new(TouchRiskTerm::new(&self.geometry, risk)));
        let objective = ReachObjective::new(
            self.geometry.clone(),
            self.params.clone(),
            query.world_from_palm_goal,
            goal_term,
            information,
        )
        .with_touch_risk(touch_term.clone());
        let phase = Instant::now();
        let global_path = match self.global_path(
            &query.start,
            &goal,
            &checker,
            &objective,
            &termination,
            rng,
            &mut stats,
        ) {
            Ok(path) => path,
            Err(outcome) => return Ok(outcome),
        };
        stats.phase_secs[1] = phase.elapsed().as_secs_f64();

        // 3. Local PRM passes over all joints.
        let phase = Instant::now();
        let motion = self.full_motion_validator();
        let smoother = Smoother {
            checker: &checker,
            motion: &motion,
            objective: &objective,
            piece_rad: self.params.cost_piece_rad.min(self.params.joint_radius_rad),
        };
        let (path, cost) = self.local_passes(global_path, &smoother, &termination, rng, &mut stats);
        stats.costs[1] = cost;
        stats.phase_secs[2] = phase.elapsed().as_secs_f64();

        // 4. Smoothing.
        let phase = Instant::now();
        let (path, _) = smoother.shortcut(path, self.params.smoothing_iterations, rng);
        let full = self.full_space();
        let (path, cost) = smoother.anneal(
            path,
            self.params.annealing_iterations,
            self.params.annealing_segment_rad,
            self.params.annealing_step_rad,
            self.params.annealing_temperature,
            |q| full.clamp(q),
            rng,
        );
        stats.costs[2] = cost;
        stats.phase_secs[3] = phase.elapsed().as_secs_f64();
        stats.touch_rise = touch_term
            .as_deref()
            .map(|term| self.rise_along(term, &path, TOUCH_RISE_SAMPLES));

        // 5. Timing.
        let trajectory = time_parameterise(
            &path,
            &self.motion_limits(),
            self.params.samples_per_segment,
        );
        Ok(ReachOutcome::Planned(Box::new(ReachPlan {
            trajectory,
            path,
            goal_configuration: goal,
            cost,
            stats,
        })))
    }

    /// The Mahalanobis goal term of ReGrasp+IG for the hypotheses'
    /// covariance diagonal (variances floored at [`MIN_VARIANCE`]).
    fn mahalanobis_goal(&self, covariance_diagonal: &[Real; 6]) -> GoalTerm {
        let variances = covariance_diagonal.map(|v| v.max(MIN_VARIANCE));
        let scale = if self.params.mahalanobis_in_metres {
            (variances[..3].iter().sum::<Real>() / 3.0).sqrt()
        } else {
            1.0
        };
        GoalTerm::Mahalanobis {
            inverse_variances: variances.map(|v| 1.0 / v),
            scale,
        }
    }

    /// The local PRM passes over all joints around `path`, each in a tube
    /// shrunk by `local_shrink`; a pass's path is kept when it costs less
    /// (both under the same piecewise cost: A*'s edge costs read J only at
    /// each edge's end). Returns the path and its cost.
    fn local_passes(
        &mut self,
        path: Vec<Vec<Real>>,
        smoother: &FullSmoother<'_>,
        termination: &Termination,
        rng: &mut SeededRng,
        stats: &mut ReachStats,
    ) -> (Vec<Vec<Real>>, Real) {
        let mut cost_scratch = smoother.objective.new_scratch();
        let mut path = path;
        let mut cost = smoother.path_cost(&path, &mut cost_scratch);
        stats.costs[0] = cost;
        let mut radius = self.params.local_radius_rad;
        for _ in 0..self.params.local_passes {
            if termination.deadline_passed() {
                stats.deadline_fired = true;
                break;
            }
            let refined = self.local_pass(
                &path,
                radius,
                smoother.checker,
                smoother.motion,
                smoother.objective,
                termination,
                rng,
                stats,
            );
            if let Some(refined) = refined {
                let refined_cost = smoother.path_cost(&refined, &mut cost_scratch);
                if refined_cost < cost {
                    path = refined;
                    cost = refined_cost;
                    stats.local_improvements += 1;
                }
            }
            radius *= self.params.local_shrink;
        }
        (path, cost)
    }

    /// Checks the query; returns the full hand goal (start configuration
    /// with the pre-grasp hand joints).
    fn validate(
        &self,
        query: &ReachQuery,
        environment: &Environment,
    ) -> Result<Vec<Real>, ReachError> {
        let bad = |what: String| Err(ReachError::Query(what));
        let dof = self.geometry.model.dof();
        if query.start.len() != dof {
            return bad(format!(
                "start has {} joints, the robot {dof}",
                query.start.len()
            ));
        }
        if let Some(i) = query.start.iter().position(|v| !v.is_finite()) {
            return bad(format!("start[{i}] is not finite"));
        }
        if !pose_is_finite(&query.world_from_palm_goal) {
            return bad("world_from_palm_goal is not finite".into());
        }
        if query.hypotheses.is_empty() {
            return bad("hypotheses is empty (p1 is needed)".into());
        }
        if let Some(i) = query.hypotheses.iter().position(|p| !pose_is_finite(p)) {
            return bad(format!("hypotheses[{i}] is not finite"));
        }
        if let Some(risk) = &query.touch_risk {
            if !(risk.metres_per_touch.is_finite() && risk.metres_per_touch > 0.0) {
                return bad("touch_risk.metres_per_touch must be finite and > 0".into());
            }
            if let Some(i) = risk
                .world_from_objects
                .iter()
                .position(|p| !pose_is_finite(p))
            {
                return bad(format!("touch_risk.world_from_objects[{i}] is not finite"));
            }
        }
        if let Some(i) = query
            .covariance_diagonal
            .iter()
            .position(|v| !(v.is_finite() && *v >= 0.0))
        {
            return bad(format!("covariance_diagonal[{i}] must be finite and >= 0"));
        }
        if !(pose_is_finite(&environment.world_from_table)
            && pose_is_finite(&environment.world_from_object)
            && environment
                .table_half_extents
                .iter()
                .all(|v| v.is_finite() && *v >= 0.0))
        {
            return bad("environment: table or object pose not finite".into());
        }
        let mut goal = query.start.clone();
        match &query.pregrasp {
            HandGoal::Joints(pairs) => {
                for &(i, v) in pairs {
                    if i >= dof || !v.is_finite() {
                        return bad(format!(
                            "pregrasp joint ({i}, {v}) is not a finite value of a joint"
                        ));
                    }
                    goal[i] = v;
                }
            }
            HandGoal::Hand(values) => {
                let hand = &self.geometry.hand_joints;
                if values.len() != hand.len() || values.iter().any(|v| !v.is_finite()) {
                    return bad(format!(
                        "pregrasp hand has {} values, the hand {} joints (all finite)",
                        values.len(),
                        hand.len()
                    ));
                }
                for (&i, &v) in hand.iter().zip(values) {
                    goal[i] = v;
                }
            }
        }
        Ok(goal)
    }

    /// IK of the torso + arm for the palm goal, hand at the pre-grasp.
    fn goal_configuration(
        &self,
        query: &ReachQuery,
        goal_hand: &[Real],
        checker: &RobotChecker,
        rng: &mut SeededRng,
    ) -> Result<Result<Vec<Real>, ReachOutcome>, ReachError> {
        let model = &self.geometry.model;
        let mut scratch = checker.new_scratch();
        let mut best = (f64::INFINITY, f64::INFINITY);
        let mut collision = None;
        for attempt in 0..self.params.ik_attempts {
            let mut seed = goal_hand.to_vec();
            if attempt > 0 {
                let mut random = vec![0.0; model.dof()];
                model.random_configuration(rng, &mut random);
                for &i in &self.geometry.global_joints {
                    seed[i] = random[i];
                }
            }
            let problem = IkProblem {
                link: self.geometry.palm,
                link_from_tool: Pose::identity(),
                world_from_target: query.world_from_palm_goal,
                active_joints: self.geometry.global_joints.clone(),
                seed,
            };
            let outcome = solve_ik(model, &problem, &self.params.ik, rng)
                .map_err(|e| ReachError::Query(format!("inverse kinematics: {e}")))?;
            match outcome {
                IkOutcome::Converged { q, .. } => match checker.first_collision(&q, &mut scratch) {
                    None => return Ok(Ok(q)),
                    Some(hit) => collision = Some(hit),
                },
                IkOutcome::Unreachable {
                    position_error_m,
                    angle_error_rad,
                    ..
                } => {
                    if position_error_m < best.0 {
                        best = (position_error_m, angle_error_rad);
                    }
                }
            }
        }
        Ok(Err(match collision {
            Some(collision) => ReachOutcome::GoalInCollision { collision },
            None => ReachOutcome::GoalUnreachable {
                position_error_m: best.0,
                angle_error_rad: best.1,
            },
        }))
    }

    /// The global path (full configurations), or the outcome that ends the
    /// plan.
    #[allow(clippy::too_many_arguments)] // One call site; a struct would only rename them.
    fn global_path(
        &mut self,
        start: &[Real],
        goal: &[Real],
        checker: &RobotChecker,
        objective: &ReachObjective,
        termination: &Termination,
        rng: &mut SeededRng,
        stats: &mut ReachStats,
    ) -> Result<Vec<Vec<Real>>, ReachOutcome> {
        let geometry = &self.geometry;
        let Some(lift) =
            HandInterpolation::new(&geometry.global_joints, &geometry.hand_joints, start, goal)
        else {
            // The torso and arm do not move: the local planner moves the hand.
            return Ok(vec![start.to_vec(), goal.to_vec()]);
        };
        let lift = Arc::new(lift);
        let (x_start, x_goal) = (lift.project(start), lift.project(goal));
        let radii = &geometry.displacement_radii;
        let hand_reach: Real = geometry
            .hand_joints
            .iter()
            .map(|&i| radii[i] * (goal[i] - start[i]).abs())
            .sum();
        let weights: Vec<Real> = geometry.global_joints.iter().map(|&i| radii[i]).collect();
        let reuse = self
            .global
            .as_ref()
            .is_some_and(|g| g.sampling.contains(&x_start) && g.sampling.contains(&x_goal));
        if !reuse {
            let sampling = self.global_box(&x_start, &x_goal);
            let params = PrmParams {
                batch_nodes: self.params.global_nodes,
                max_nodes: self.params.global_max_nodes,
                neighbours: self.params.neighbours,
                max_edge_distance: self.params.joint_radius_rad,
                validate_paths_only: self.params.validate_paths_only,
            };
            let motion = DiscreteMotionValidator::new(
                WorkspaceBound::new(sampling.clone(), weights.clone(), None),
                self.params.collision_resolution_m,
            );
            let prm = Prm::new(
                sampling.clone(),
                Lifted {
                    inner: checker.clone(),
                    lift: lift.clone(),
                },
                motion,
                Lifted {
                    inner: objective.clone(),
                    lift: lift.clone(),
                },
                params,
            );
            self.global = Some(GlobalRoadmap { sampling, prm });
        }
        stats.reused_roadmap = reuse;
        let global = self
            .global
            .as_mut()
            .expect("the global roadmap was just ensured");
        let motion = DiscreteMotionValidator::new(
            WorkspaceBound::new(
                global.sampling.clone(),
                weights,
                Some((lift.slope().to_vec(), hand_reach)),
            ),
            self.params.collision_resolution_m,
        );
        global.prm.set_motion_validator(motion);
        global.prm.set_objective(Lifted {
            inner: objective.clone(),
            lift: lift.clone(),
        });
        global.prm.set_validity_checker(Lifted {
            inner: checker.clone(),
            lift: lift.clone(),
        });
        let before = global.prm.stats();
        let outcome = global.prm.solve(
            &Problem {
                start: x_start,
                goal: x_goal,
            },
            termination,
            rng,
        );
        let after = global.prm.stats();
        stats.expansions += after.expansions - before.expansions;
        stats.motion_checks += after.motion_checks - before.motion_checks;
        stats.global_samples = (global.prm.roadmap_len(), global.prm.valid_len());
        match outcome {
            PlanOutcome::Found { path, .. } => {
                // The lifted ends equal start and goal up to rounding of the
                // progress; use the exact configurations.
                let mut full = lift.lift_path(&path);
                let last = full.len() - 1;
                full[0] = start.to_vec();
                full[last] = goal.to_vec();
                Ok(full)
            }
            PlanOutcome::NoPath => Err(ReachOutcome::NoPath),
            PlanOutcome::Stopped { limit } | PlanOutcome::Approximate { limit, .. } => {
                Err(match limit {
                    Limit::Budget(which) => ReachOutcome::BudgetExhausted { which },
                    Limit::Deadline => ReachOutcome::DeadlineExceeded,
                })
            }
            // Start and goal were checked as full configurations already;
            // a lifted state equals them exactly, so these cannot happen
            // unless the box excludes them, which `global_box` prevents.
            PlanOutcome::InvalidStart | PlanOutcome::InvalidGoal => Err(ReachOutcome::NoPath),
        }
    }

    /// The joint box spanned by the global start and goal, widened by the
    /// margin and clipped to the joint limits.
    fn global_box(&self, x_start: &[Real], x_goal: &[Real]) -> RealVectorSpace {
        let model = &self.geometry.model;
        let margin = self.params.global_margin_rad;
        let (mut lower, mut upper) = (Vec::new(), Vec::new());
        for (k, &i) in self.geometry.global_joints.iter().enumerate() {
            let (lo, hi) = model.sampling_bounds(i);
            let (a, b) = (x_start[k].min(x_goal[k]), x_start[k].max(x_goal[k]));
            lower.push((a - margin).max(lo).min(a));
            upper.push((b + margin).min(hi).max(b));
        }
        RealVectorSpace::new(lower, upper).expect("bounds built from finite, ordered values")
    }

    /// All joints within their sampling bounds.
    fn full_space(&self) -> RealVectorSpace {
        let model = &self.geometry.model;
        let (lower, upper) = (0..model.dof()).map(|i| model.sampling_bounds(i)).unzip();
        RealVectorSpace::new(lower, upper).expect("the model's limits are finite and ordered")
    }

    fn full_motion_validator(&self) -> DiscreteMotionValidator<WorkspaceBound> {
        DiscreteMotionValidator::new(
            WorkspaceBound::new(
                self.full_space(),
                self.geometry.displacement_radii.clone(),
                None,
            ),
            self.params.collision_resolution_m,
        )
    }

    /// One local PRM pass in the tube of `radius` around `path`: the path's
    /// states (densified) plus `local_nodes` samples. Returns the path found.
    #[allow(clippy::too_many_arguments)] // One call site; a struct would only rename them.
    fn local_pass(
        &self,
        path: &[Vec<Real>],
        radius: Real,
        checker: &RobotChecker,
        motion: &DiscreteMotionValidator<WorkspaceBound>,
        objective: &ReachObjective,
        termination: &Termination,
        rng: &mut SeededRng,
        stats: &mut ReachStats,
    ) -> Option<Vec<Vec<Real>>> {
        let p = &self.params;
        let interior = densify(
            path,
            p.joint_radius_rad / 2.0,
            p.palm_radius_m / 2.0,
            motion.space(),
        );
        let params = PrmParams {
            batch_nodes: p.local_nodes,
            max_nodes: p.local_nodes + interior.len(),
            neighbours: p.neighbours,
            max_edge_distance: p.joint_radius_rad,
            validate_paths_only: p.validate_paths_only,
        };
        let tube = TubeSpace::new(self.full_space(), path.to_vec(), radius);
        let mut prm = Prm::new(
            tube,
            checker.clone(),
            motion.clone(),
            objective.clone(),
            params,
        );
        prm.add_states(interior);
        prm.grow_roadmap(p.local_nodes, rng);
        let outcome = prm.solve(
            &Problem {
                start: path[0].clone(),
                goal: path[path.len() - 1].clone(),
            },
            termination,
            rng,
        );
        stats.expansions += prm.stats().expansions;
        stats.motion_checks += prm.stats().motion_checks;
        match outcome {
            PlanOutcome::Found { path, .. } => Some(path),
            PlanOutcome::Stopped { limit } | PlanOutcome::Approximate { limit, .. } => {
                match limit {
                    Limit::Budget(_) => stats.local_budget_exhausted += 1,
                    Limit::Deadline => stats.deadline_fired = true,
                }
                None
            }
            PlanOutcome::NoPath | PlanOutcome::InvalidStart | PlanOutcome::InvalidGoal => None,
        }
    }

    /// Per-joint velocity and acceleration limits the planner times its
    /// trajectories with: public so that a caller timing a motion of its
    /// own (a withdrawal) moves as fast as the planned ones.
    #[must_use]
    pub fn motion_limits(&self) -> MotionLimits {
        let velocity: Vec<Real> = self
            .geometry
            .model
            .velocity_limits()
            .iter()
            .map(|&v| if v.is_finite() && v > 0.0 { v } else { 1.0 } * self.params.velocity_scale)
            .collect();
        let acceleration = velocity
            .iter()
            .map(|v| v * self.params.acceleration_per_velocity)
            .collect();
        MotionLimits {
            velocity,
            acceleration,
        }
    }
}

/// The interior states of `path` (start and goal excluded) with extra states
/// on each segment so that consecutive states are at most `joint_step` apart
/// in joint space and `bound_step` apart in the workspace bound `bound`.
fn densify(
    path: &[Vec<Real>],
    joint_step: Real,
    bound_step: Real,
    bound: &WorkspaceBound,
) -> Vec<Vec<Real>> {
    let mut out = Vec::new();
    for (k, pair) in path.windows(2).enumerate() {
        let (a, b) = (&pair[0], &pair[1]);
        let n = (euclidean(a, b) / joint_step)
            .max(bound.distance(a, b) / bound_step)
            .ceil()
            .max(1.0) as usize;
        let last = if k + 2 == path.len() { n - 1 } else { n };
        for i in 1..=last {
            let mut state = vec![0.0; a.len()];
            lerp(a, b, i as f64 / n as f64, &mut state);
            out.push(state);
        }
    }
    out
}

/// `samples` states spread evenly along `path` by joint-space arc length
/// (both ends included).
fn resample(path: &[Vec<Real>], samples: usize) -> Vec<Vec<Real>> {
    let Some(first) = path.first() else {
        return Vec::new();
    };
    let lengths: Vec<Real> = path.windows(2).map(|w| euclidean(&w[0], &w[1])).collect();
    let total: Real = lengths.iter().sum();
    if samples < 2 || total <= 0.0 {
        return vec![first.clone(); samples.min(1)];
    }
    let mut out = Vec::with_capacity(samples);
    let (mut segment, mut before) = (0, 0.0);
    for s in 0..samples {
        let at = total * s as Real / (samples - 1) as Real;
        while segment + 1 < lengths.len() && before + lengths[segment] < at {
            before += lengths[segment];
            segment += 1;
        }
        let t = if lengths[segment] > 0.0 {
            ((at - before) / lengths[segment]).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let mut state = vec![0.0; first.len()];
        lerp(&path[segment], &path[segment + 1], t, &mut state);
        out.push(state);
    }
    out
}
