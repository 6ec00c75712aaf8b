//! Inverse kinematics of one link: damped least squares (Levenberg-Marquardt
//! damping) on chosen joints, within joint limits, with seeded random
//! restarts.
//!
//! Each iteration solves `(J J^T + lambda^2 I) y = e`, steps `dq = J^T y` on
//! the active joints, clamps the result into the limits and keeps it only if
//! the error falls; otherwise `lambda` grows and the step is retried. Joints
//! pressed against a limit by the step are frozen for that step so the
//! others carry the motion. An unreachable target is an outcome
//! ([`IkOutcome::Unreachable`]), not an error.

use nalgebra::{Matrix6, Matrix6xX, Vector6};
use palpate_geometry::math::{Pose, Real};
use palpate_geometry::pose_is_finite;
use palpate_geometry::rng::SeededRng;

use crate::error::{KinematicsError, check_vector};
use crate::fk::FkScratch;
use crate::model::{LinkId, Model};

/// What to solve: put the tool frame of `link` on the target.
#[derive(Debug, Clone, PartialEq)]
pub struct IkProblem {
    /// The link that carries the tool.
    pub link: LinkId,
    /// The tool frame in the link frame (identity: the link frame itself).
    pub link_from_tool: Pose,
    /// Where the tool frame should be, in world (root) coordinates.
    pub world_from_target: Pose,
    /// Indices into `q` of the joints IK may move; the others stay at `seed`.
    pub active_joints: Vec<usize>,
    /// The start configuration (length `dof`); clamped into the limits.
    pub seed: Vec<Real>,
}

/// How to solve. Defaults suit a 7-DoF arm reaching in metres.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct IkOptions {
    /// Iterations per attempt (default 200).
    pub max_iterations: usize,
    /// Converged when the tool origin is this close to the target (m;
    /// default 1e-4).
    pub position_tolerance_m: Real,
    /// Converged when the tool's rotation is this close to the target's
    /// (rad; default 1e-3). Ignored when `orientation_weight` is 0.
    pub angle_tolerance_rad: Real,
    /// Initial damping `lambda` (default 0.05); it adapts between 1e-6 and
    /// 1e6 during the solve.
    pub damping: Real,
    /// Attempts from random configurations after the one from the seed
    /// (default 20).
    pub restarts: usize,
    /// Largest change of one joint per iteration (rad or m; default 0.3).
    pub max_step: Real,
    /// Weight of the orientation error against the position error (m per
    /// rad; default 1). 0 solves for position only.
    pub orientation_weight: Real,
}

impl Default for IkOptions {
    fn default() -> Self {
        Self {
            max_iterations: 200,
            position_tolerance_m: 1e-4,
            angle_tolerance_rad: 1e-3,
            damping: 0.05,
            restarts: 20,
            max_step: 0.3,
            orientation_weight: 1.0,
        }
    }
}

/// The result of [`solve_ik`].
#[derive(Debug, Clone, PartialEq)]
pub enum IkOutcome {
    /// Within both tolerances.
    Converged {
        /// The solution (length `dof`, within limits).
        q: Vec<Real>,
        /// Distance of the tool origin from the target (m).
        position_error_m: Real,
        /// Rotation angle between the tool and the target (rad).
        angle_error_rad: Real,
        /// Iterations used, summed over all attempts.
        iterations: usize,
    },
    /// No attempt met the tolerances; the best one found.
    Unreachable {
        /// The configuration with the smallest weighted error.
        best_q: Vec<Real>,
        /// Its position error (m).
        position_error_m: Real,
        /// Its angle error (rad).
        angle_error_rad: Real,
    },
}

impl IkOutcome {
    /// The solution if converged.
    #[must_use]
    pub fn converged(&self) -> Option<&[Real]> {
        match self {
            Self::Converged { q, .. } => Some(q),
            Self::Unreachable { .. } => None,
        }
    }
}

const LAMBDA_MIN: Real = 1e-6;
const LAMBDA_MAX: Real = 1e6;

/// Solves `problem` (see the module doc). Errors only for a malformed
/// problem or options (wrong lengths, non-finite values, unknown link or
/// joint, no active joint); any well-formed problem returns an outcome
/// after at most `(1 + restarts) * max_iterations` iterations.
pub fn solve_ik(
    model: &Model,
    problem: &IkProblem,
    options: &IkOptions,
    rng: &mut SeededRng,
) -> Result<IkOutcome, KinematicsError> {
    validate(model, problem, options)?;
    let mut solver = Solver::new(model, problem, options);
    let mut start = problem.seed.clone();
    model.clamp_to_limits(&mut start);
    let mut best: Option<(Real, Vec<Real>, Real, Real)> = None;
    let mut iterations = 0;
    for attempt in 0..=options.restarts {
        if attempt > 0 {
            start.copy_from_slice(&problem.seed);
            model.clamp_to_limits(&mut start);
            for &j in &problem.active_joints {
                let (lo, hi) = model.sampling_bounds(j);
                start[j] = if hi > lo {
                    rand::RngExt::random_range(rng, lo..=hi)
                } else {
                    lo
                };
            }
        }
        let (q, used, pos, ang) = solver.attempt(&start);
        iterations += used;
        if solver.converged(pos, ang) {
            return Ok(IkOutcome::Converged {
                q,
                position_error_m: pos,
                angle_error_rad: ang,
                iterations,
            });
        }
        let cost = pos + options.orientation_weight * ang;
        if best.as_ref().is_none_or(|b| cost < b.0) {
            best = Some((cost, q, pos, ang));
        }
    }
    let (_, best_q, position_error_m, angle_error_rad) =
        best.expect("at least one attempt is made");
    Ok(IkOutcome::Unreachable {
        best_q,
        position_error_m,
        angle_error_rad,
    })
}

fn validate(model: &Model, p: &IkProblem, o: &IkOptions) -> Result<(), KinematicsError> {
    let err = |reason: String| Err(KinematicsError::IkProblem { reason });
    check_vector("IK seed", &p.seed, model.dof())?;
    if p.link.0 >= model.link_count() {
        return err(format!("link {} is not a link of the model", p.link.0));
    }
    if p.active_joints.is_empty() {
        return err("no active joint".into());
    }
    for (k, &j) in p.active_joints.iter().enumerate() {
        if j >= model.dof() {
            return err(format!("active joint {j} beyond dof {}", model.dof()));
        }
        if p.active_joints[..k].contains(&j) {
            return err(format!("active joint {j} listed twice"));
        }
    }
    if !pose_is_finite(&p.link_from_tool) || !pose_is_finite(&p.world_from_target) {
        return err("a pose is not finite".into());
    }
    let positive = |v: Real| v.is_finite() && v > 0.0;
    if !positive(o.position_tolerance_m) || !positive(o.angle_tolerance_rad) {
        return err("tolerances must be positive and finite".into());
    }
    let non_negative = |v: Real| v.is_finite() && v >= 0.0;
    if !positive(o.max_step) || !non_negative(o.damping) {
        return err("max_step must be positive and damping non-negative".into());
    }
    if !non_negative(o.orientation_weight) {
        return err("orientation_weight must be non-negative and finite".into());
    }
    Ok(())
}

/// Buffers reused across the attempts of one solve.
struct Solver<'a> {
    model: &'a Model,
    problem: &'a IkProblem,
    options: &'a IkOptions,
    scratch: FkScratch,
    jacobian: Matrix6xX<Real>,
    active: Matrix6xX<Real>,
    masked: Matrix6xX<Real>,
    trial: Vec<Real>,
    step: Vec<Real>,
}

impl<'a> Solver<'a> {
    fn new(model: &'a Model, problem: &'a IkProblem, options: &'a IkOptions) -> Self {
        let n = problem.active_joints.len();
        Self {
            model,
            problem,
            options,
            scratch: model.new_scratch(),
            jacobian: Matrix6xX::zeros(model.dof()),
            active: Matrix6xX::zeros(n),
            masked: Matrix6xX::zeros(n),
            trial: vec![0.0; model.dof()],
            step: vec![0.0; n],
        }
    }

    fn converged(&self, pos: Real, ang: Real) -> bool {
        pos <= self.options.position_tolerance_m
            && (self.options.orientation_weight == 0.0 || ang <= self.options.angle_tolerance_rad)
    }

    /// The weighted error 6-vector `[dp; w * dtheta]` (world frame) at `q`,
    /// plus the position and angle errors; leaves FK of `q` in the scratch.
    fn error(&mut self, q: &[Real]) -> (Vector6<Real>, Real, Real) {
        self.model
            .forward_kinematics(q, &mut self.scratch)
            .expect("validated configuration");
        let world_from_tool =
            self.scratch.world_from_link(self.problem.link) * self.problem.link_from_tool;
        let target = &self.problem.world_from_target;
        let dp = target.translation.vector - world_from_tool.translation.vector;
        let dtheta = (target.rotation * world_from_tool.rotation.inverse()).scaled_axis();
        let w = self.options.orientation_weight;
        let e = Vector6::new(dp.x, dp.y, dp.z, w * dtheta.x, w * dtheta.y, w * dtheta.z);
        (e, dp.norm(), dtheta.norm())
    }

    /// One damped-least-squares descent from `start`: the final q, the
    /// iterations used and its errors.
    fn attempt(&mut self, start: &[Real]) -> (Vec<Real>, usize, Real, Real) {
        let mut q = start.to_vec();
        let (mut e, mut pos, mut ang) = self.error(&q);
        let mut lambda = self.options.damping.max(LAMBDA_MIN);
        let point = self.problem.link_from_tool.translation.vector.into();
        let mut iterations = 0;
        while iterations < self.options.max_iterations && !self.converged(pos, ang) {
            iterations += 1;
            // The scratch holds FK of q here (error() was last called on q).
            self.model
                .jacobian(&self.scratch, self.problem.link, &point, &mut self.jacobian);
            let w = self.options.orientation_weight;
            for (k, &j) in self.problem.active_joints.iter().enumerate() {
                let mut col = self.active.column_mut(k);
                col.copy_from(&self.jacobian.column(j));
                for r in 3..6 {
                    col[r] *= w;
                }
            }
            let mut accepted = false;
            while lambda <= LAMBDA_MAX {
                if self.damped_step(&q, &e, lambda) {
                    let trial = std::mem::take(&mut self.trial);
                    let (e_new, pos_new, ang_new) = self.error(&trial);
                    self.trial = trial;
                    if e_new.norm_squared() < e.norm_squared() {
                        q.copy_from_slice(&self.trial);
                        (e, pos, ang) = (e_new, pos_new, ang_new);
                        lambda = (lambda * 0.5).max(LAMBDA_MIN);
                        accepted = true;
                        break;
                    }
                }
                lambda *= 4.0;
            }
            if !accepted {
                // No damping makes progress: a local minimum or a limit.
                break;
            }
        }
        (q, iterations, pos, ang)
    }

    /// Writes `clamp(q + dq)` into `self.trial` for damping `lambda`; false
    /// if the step is not finite or zero.
    fn damped_step(&mut self, q: &[Real], e: &Vector6<Real>, lambda: Real) -> bool {
        let (lower, upper) = (self.model.lower_limits(), self.model.upper_limits());
        if !solve_damped(&self.active, e, lambda, &mut self.step) {
            return false;
        }
        // Joints the step pushes further into a limit they sit on are
        // frozen and the step solved again, so that the free joints carry
        // the whole motion instead of clamping eating it.
        self.masked.copy_from(&self.active);
        let mut frozen = false;
        for (k, &j) in self.problem.active_joints.iter().enumerate() {
            let dq = self.step[k];
            if (q[j] <= lower[j] && dq < 0.0) || (q[j] >= upper[j] && dq > 0.0) {
                self.masked.column_mut(k).fill(0.0);
                frozen = true;
            }
        }
        if frozen && !solve_damped(&self.masked, e, lambda, &mut self.step) {
            return false;
        }
        let largest = self.step.iter().fold(0.0, |m: Real, s| m.max(s.abs()));
        if largest == 0.0 {
            return false;
        }
        let scale = (self.options.max_step / largest).min(1.0);
        self.trial.copy_from_slice(q);
        for (k, &j) in self.problem.active_joints.iter().enumerate() {
            self.trial[j] = (q[j] + scale * self.step[k]).clamp(lower[j], upper[j]);
        }
        true
    }
}

/// `step = J^T (J J^T + lambda^2 I)^-1 e`; false if not finite.
fn solve_damped(j: &Matrix6xX<Real>, e: &Vector6<Real>, lambda: Real, step: &mut [Real]) -> bool {
    let a: Matrix6<Real> = j * j.transpose() + Matrix6::identity() * (lambda * lambda);
    let Some(chol) = a.cholesky() else {
        return false;
    };
    let y = chol.solve(e);
    for (k, s) in step.iter_mut().enumerate() {
        *s = j.column(k).dot(&y);
    }
    step.iter().all(|s| s.is_finite())
}
