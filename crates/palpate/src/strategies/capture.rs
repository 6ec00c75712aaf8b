//! The capture model of a goal: the probability that a grasp planned with
//! the object believed at goal `g` holds when the object is at `b`
//! (`[capture]`, [`CaptureSpec`]), and its expectation under a sample of
//! the belief, with or without the chance that the approach is stopped
//! on the way. What [`super::GoalChoice::BestCapture`] ranks goals and
//! plans by.
//!
//! The approach's chance is the update's own likelihood
//! ([`palpate_belief::score_particles`]) of the evidence the approach
//! would give if it went as hoped: the planned trajectory with no contact.

use palpate_belief::{Belief, BeliefError, Evidence, draw_particles};
use palpate_geometry::math::{Point3, Pose, Real};
use palpate_geometry::metrics::quaternion_distance;
use palpate_geometry::rng::SeededRng;
use palpate_kinematics::JointTrajectory;
use palpate_planner::reach::ReachPlan;

use crate::scenario::CaptureSpec;
use crate::world::World;

/// Particles of the belief the expectations are taken over.
pub const CAPTURE_SAMPLE_PARTICLES: usize = 1_000;
/// Configurations of a planned trajectory the approach's chance reads.
pub const APPROACH_CONFIGURATIONS: usize = 40;
/// Goals ranked per iteration: the hypotheses, then draws from the belief.
pub const CAPTURE_POOL: usize = 32;

/// The probability that the grasp at `goal` holds the object at `pose`
/// under `model`; `centroid` in the object frame.
#[must_use]
pub fn probability(model: &CaptureSpec, goal: &Pose, pose: &Pose, centroid: &Point3<Real>) -> f64 {
    let linear = (goal * centroid - pose * centroid).norm();
    let angular = quaternion_distance(&goal.rotation, &pose.rotation);
    let z = model.intercept + model.per_metre * linear + model.per_angular * angular;
    1.0 / (1.0 + (-z).exp())
}

/// A sample of the belief and the capture model to score goals with.
pub struct CaptureSample<'w> {
    world: &'w World,
    model: &'w CaptureSpec,
    sample: Belief,
}

impl<'w> CaptureSample<'w> {
    /// [`CAPTURE_SAMPLE_PARTICLES`] particles of `belief`, drawn with one
    /// uniform draw of `rng`, scored with `model`.
    ///
    /// # Errors
    /// When `belief` has no particles.
    pub fn new(
        world: &'w World,
        model: &'w CaptureSpec,
        belief: &Belief,
        rng: &mut SeededRng,
    ) -> Result<Self, BeliefError> {
        Ok(Self {
            world,
            model,
            sample: draw_particles(belief, CAPTURE_SAMPLE_PARTICLES, rng)?,
        })
    }

    /// `mean_b p(the grasp at goal holds | b)`.
    #[must_use]
    pub fn capture_value(&self, goal: &Pose) -> f64 {
        let centroid = self.world.object().centroid();
        let n = self.sample.len().max(1) as f64;
        self.sample
            .poses()
            .iter()
            .map(|b| probability(self.model, goal, b, &centroid))
            .sum::<f64>()
            / n
    }

    /// Expected success of executing `plan` to `goal`: `mean_b p(no touch
    /// on the approach | b) p(the grasp at goal holds | b)`.
    ///
    /// # Errors
    /// As [`palpate_belief::score_particles`].
    pub fn plan_value(&self, plan: &ReachPlan, goal: &Pose) -> Result<f64, BeliefError> {
        let centroid = self.world.object().centroid();
        let evidence = Evidence {
            traversed: sample_trajectory(&plan.trajectory, APPROACH_CONFIGURATIONS),
            contacts: Vec::new(),
        };
        let approach = palpate_belief::score_particles(
            &self.sample,
            &evidence,
            self.world.observed_robot(),
            self.world.contact_model(),
            &self.world.scenario().belief,
        )?;
        let n = approach.len().max(1) as f64;
        Ok(approach
            .iter()
            .zip(self.sample.poses())
            .map(|(a, b)| a.log_likelihood.exp() * probability(self.model, goal, b, &centroid))
            .sum::<f64>()
            / n)
    }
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

    /// The Justin/mug fit the shipped scenario carries.
    fn model() -> CaptureSpec {
        CaptureSpec {
            intercept: 3.215,
            per_metre: -84.40,
            per_angular: -16.03,
            provenance: "test".into(),
        }
    }

    #[test]
    fn at_zero_error_it_is_the_intercepts_probability() {
        let pose = pose_from_xyz_rpy([0.6, -0.2, 0.75], [0.0, 0.0, 1.0]);
        let m = model();
        let p = probability(&m, &pose, &pose, &centroid());
        assert!((p - 1.0 / (1.0 + (-m.intercept).exp())).abs() < 1e-12);
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(7), ..ProptestConfig::default() })]

        /// A probability, and it falls as the goal moves away from the pose
        /// or turns from it.
        #[test]
        fn it_falls_with_the_error(
            x in -0.1f64..0.1,
            more in 0.001f64..0.05,
            yaw in 0.0f64..1.0,
            turn in 0.01f64..1.0,
        ) {
            let pose = Pose::identity();
            let c = centroid();
            let m = model();
            let at = |dx: f64, dyaw: f64| {
                probability(&m, &pose_from_xyz_rpy([dx, 0.0, 0.0], [0.0, 0.0, dyaw]), &pose, &c)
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
