//! The expected success of a reach under the belief: what `regrasp-es`,
//! `regrasp-esc` and `regrasp-esp` choose their goal and path by
//! (docs/information.md).
//!
//! A reach succeeds when its approach touches nothing and every sensed
//! fingertip closes on the object. Under a particle `b` the probability of
//! each is the update's own likelihood
//! ([`palpate_belief::score_particles`]) of the evidence the reach would
//! give if it went as hoped: the planned trajectory with no contact, and the
//! closed hand at the goal with a contact on every sensed chain. The
//! expected success is their product averaged over a sample of the
//! particles drawn by weight.
//!
//! [`SuccessModel::capture_value`] is the other model of the grasp, for
//! `regrasp-esc`: the probability that a grasp planned at goal `g` holds
//! when the object is at `b`, as a logistic function of the goal's error
//! against `b` ([`CAPTURE_MODEL`], fitted to the grasps of a development
//! study). It needs no plan, so it can rank many goals.

use palpate_belief::{Belief, BeliefError, Evidence, ParticleScore};
use palpate_geometry::math::{Point3, Pose, Real};
use palpate_geometry::metrics::quaternion_distance;
use palpate_geometry::rng::SeededRng;
use palpate_kinematics::{ChainId, JointTrajectory};
use palpate_planner::reach::ReachPlan;
use rand::RngExt;

use crate::world::World;

/// Particles the expected success of a plan is computed over.
pub const EXPECTED_SUCCESS_PARTICLES: usize = 1_000;
/// Configurations of a planned trajectory the expected success reads.
pub const EXPECTED_SUCCESS_CONFIGURATIONS: usize = 40;
/// The probability that a grasp planned at a goal holds, against the
/// goal's error to the object's pose: `1 / (1 + exp(-(intercept + per_metre
/// * e_lin + per_angular * e_ang)))`, with `e_lin` the distance between the
/// object's centroid at the goal and at the pose (m) and `e_ang` their
/// quaternion distance `1 - |q1 . q2|` (the report's pose error).
///
/// Fitted by maximum likelihood to the 250 grasps (hand closed at the
/// pre-grasp) of the first 50 trials of the development study seed 3
/// (`regrasp`, `regrasp-es` and the first `regrasp-esc`; 59.6% held) with
/// `tools/fit_capture.py`: at zero error 0.96, at 1 cm 0.91, at 3 cm 0.66,
/// at 5 cm 0.27; an angular error of 0.1 (about 50 degrees) at 1 cm gives
/// 0.68 (docs/information.md).
pub const CAPTURE_MODEL: CaptureModel = CaptureModel {
    intercept: 3.215,
    per_metre: -84.40,
    per_angular: -16.03,
};

/// A logistic model of a grasp's success against its goal's error
/// ([`CAPTURE_MODEL`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaptureModel {
    /// Log-odds at zero error.
    pub intercept: f64,
    /// Log-odds per metre of centroid distance.
    pub per_metre: f64,
    /// Log-odds per unit of quaternion distance.
    pub per_angular: f64,
}

impl CaptureModel {
    /// The probability that the grasp at `goal` holds the object at `pose`;
    /// `centroid` in the object frame.
    #[must_use]
    pub fn probability(&self, goal: &Pose, pose: &Pose, centroid: &Point3<Real>) -> f64 {
        let linear = (goal * centroid - pose * centroid).norm();
        let angular = quaternion_distance(&goal.rotation, &pose.rotation);
        let z = self.intercept + self.per_metre * linear + self.per_angular * angular;
        1.0 / (1.0 + (-z).exp())
    }
}

/// The belief's sample and the evidence a successful reach would give.
pub struct SuccessModel<'w> {
    world: &'w World,
    sample: Belief,
    /// Every chain that carries a fingertip sensor, sorted, once each.
    sensed: Vec<ChainId>,
}

impl<'w> SuccessModel<'w> {
    /// A model over [`EXPECTED_SUCCESS_PARTICLES`] particles of `belief`,
    /// drawn with one uniform draw of `rng`.
    ///
    /// # Errors
    /// When `belief` has no particles.
    pub fn new(
        world: &'w World,
        belief: &Belief,
        rng: &mut SeededRng,
    ) -> Result<Self, BeliefError> {
        // The chains with a pad, in the order of their names.
        let parts = world.parts();
        let mut sensed: Vec<ChainId> = parts.pads().map(|(part, _)| part.id).collect();
        sensed.sort_by(|a, b| parts.name(*a).cmp(parts.name(*b)));
        sensed.dedup();
        Ok(Self {
            world,
            sample: draw_particles(belief, EXPECTED_SUCCESS_PARTICLES, rng)?,
            sensed,
        })
    }

    /// The goal configuration with the fingers at the grasp's closed values.
    #[must_use]
    fn closed_hand(&self, goal_configuration: &[Real]) -> Vec<Real> {
        let mut closed = goal_configuration.to_vec();
        for &(i, v) in self.world.grasp() {
            closed[i] = v;
        }
        closed
    }

    /// Expected success of executing `plan`: `mean_b p(no touch on the
    /// approach | b) p(every sensed fingertip touches at the grasp | b)`.
    ///
    /// # Errors
    /// As [`palpate_belief::score_particles`].
    pub fn plan_value(&self, plan: &ReachPlan) -> Result<f64, BeliefError> {
        let a = self.score(&self.sample, &self.approach_evidence(plan))?;
        let g = self.score(&self.sample, &self.grasp_evidence(&plan.goal_configuration))?;
        Ok(mean_likelihood(
            a.iter()
                .zip(&g)
                .map(|(a, g)| a.log_likelihood + g.log_likelihood),
        ))
    }

    /// `mean_b p(the grasp at goal holds | b)` under [`CAPTURE_MODEL`].
    #[must_use]
    pub fn capture_value(&self, goal: &Pose) -> f64 {
        let centroid = self.world.object().centroid();
        let n = self.sample.len().max(1) as f64;
        self.sample
            .poses()
            .iter()
            .map(|b| CAPTURE_MODEL.probability(goal, b, &centroid))
            .sum::<f64>()
            / n
    }

    /// Expected success of executing `plan` to `goal` with the grasp under
    /// [`CAPTURE_MODEL`]: `mean_b p(no touch on the approach | b) p(the
    /// grasp at goal holds | b)`.
    ///
    /// # Errors
    /// As [`palpate_belief::score_particles`].
    pub fn capture_plan_value(&self, plan: &ReachPlan, goal: &Pose) -> Result<f64, BeliefError> {
        let centroid = self.world.object().centroid();
        let a = self.score(&self.sample, &self.approach_evidence(plan))?;
        let n = a.len().max(1) as f64;
        Ok(a.iter()
            .zip(self.sample.poses())
            .map(|(a, b)| a.log_likelihood.exp() * CAPTURE_MODEL.probability(goal, b, &centroid))
            .sum::<f64>()
            / n)
    }

    fn approach_evidence(&self, plan: &ReachPlan) -> Evidence {
        Evidence {
            traversed: sample_trajectory(&plan.trajectory, EXPECTED_SUCCESS_CONFIGURATIONS),
            contacts: Vec::new(),
        }
    }

    fn grasp_evidence(&self, goal_configuration: &[Real]) -> Evidence {
        Evidence {
            traversed: vec![self.closed_hand(goal_configuration)],
            contacts: self.sensed.clone(),
        }
    }

    fn score(
        &self,
        particles: &Belief,
        evidence: &Evidence,
    ) -> Result<Vec<ParticleScore>, BeliefError> {
        palpate_belief::score_particles(
            particles,
            evidence,
            self.world.observed_robot(),
            self.world.contact_model(),
            &self.world.scenario().belief,
        )
    }
}

/// The mean of `exp` of the log-likelihoods (0 for none).
fn mean_likelihood(log_likelihoods: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = log_likelihoods.fold((0.0, 0usize), |(s, n), l| (s + l.exp(), n + 1));
    sum / n.max(1) as f64
}

/// `n` particles drawn from `belief` by weight (systematic: one uniform
/// offset, `n` evenly spaced points on the cumulative weights), equally
/// weighted: the belief's distribution with fewer particles.
///
/// # Errors
/// When `belief` has no particles.
pub fn draw_particles(
    belief: &Belief,
    n: usize,
    rng: &mut SeededRng,
) -> Result<Belief, BeliefError> {
    let weights = belief.normalized_weights();
    let offset: Real = rng.random::<Real>() / n as Real;
    let mut poses = Vec::with_capacity(n);
    let (mut cumulative, mut i) = (0.0, 0);
    for k in 0..n {
        let target = offset + k as Real / n as Real;
        while i + 1 < weights.len() && cumulative + weights[i] < target {
            cumulative += weights[i];
            i += 1;
        }
        poses.push(belief.poses()[i]);
    }
    Belief::from_particles(poses)
}

/// `n` configurations evenly spaced in time along `trajectory`, its last
/// waypoint included.
fn sample_trajectory(trajectory: &JointTrajectory, n: usize) -> Vec<Vec<Real>> {
    let duration = trajectory.duration_secs();
    let dof = trajectory.configurations.first().map_or(0, Vec::len);
    (1..=n)
        .map(|i| {
            let mut q = vec![0.0; dof];
            trajectory.sample(duration * i as Real / n as Real, &mut q);
            q
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use palpate_geometry::math::pose_from_xyz_rpy;
    use proptest::prelude::*;

    use super::*;

    fn centroid() -> Point3<Real> {
        Point3::new(0.01, 0.0, 0.05)
    }

    #[test]
    fn the_capture_model_at_zero_error_is_its_intercept() {
        let pose = pose_from_xyz_rpy([0.6, -0.2, 0.75], [0.0, 0.0, 1.0]);
        let p = CAPTURE_MODEL.probability(&pose, &pose, &centroid());
        assert!((p - 1.0 / (1.0 + (-CAPTURE_MODEL.intercept).exp())).abs() < 1e-12);
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(7), ..ProptestConfig::default() })]

        /// A probability, and it falls as the goal moves away from the pose
        /// or turns from it.
        #[test]
        fn the_capture_model_falls_with_the_error(
            x in -0.1f64..0.1,
            more in 0.001f64..0.05,
            yaw in 0.0f64..1.0,
            turn in 0.01f64..1.0,
        ) {
            let pose = Pose::identity();
            let c = centroid();
            let at = |dx: f64, dyaw: f64| {
                CAPTURE_MODEL.probability(&pose_from_xyz_rpy([dx, 0.0, 0.0], [0.0, 0.0, dyaw]), &pose, &c)
            };
            let p = at(x, yaw);
            prop_assert!(p > 0.0 && p < 1.0);
            let away = if x >= 0.0 { x + more } else { x - more };
            let farther = at(away, yaw);
            prop_assert!(farther <= p + 1e-15, "{farther} > {p}");
            prop_assert!(at(x, yaw + turn) <= p + 1e-15);
        }
    }
}
