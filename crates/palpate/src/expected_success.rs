//! The expected success of a reach under the belief: what `regrasp-es` and
//! `regrasp-esc` choose their goal by (docs/information.md).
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
//! [`SuccessModel::grasp_values`] estimates the second factor for goals
//! that were not planned to, without inverse kinematics: the hand is rigid
//! about its palm, so the closed hand of a goal `g` sees the object at `b`
//! as the closed hand of a planned goal `r` sees it at `r g^-1 b`. Scoring
//! the sample moved so against the planned closed hand ranks many goals for
//! the price of one scoring each.

use palpate_belief::{Belief, BeliefError, Evidence, ParticleScore};
use palpate_geometry::math::{Pose, Real};
use palpate_geometry::rng::SeededRng;
use palpate_kinematics::JointTrajectory;
use palpate_planner::reach::ReachPlan;
use rand::RngExt;

use crate::world::World;

/// Particles the expected success of a plan is computed over.
pub const EXPECTED_SUCCESS_PARTICLES: usize = 1_000;
/// Configurations of a planned trajectory the expected success reads.
pub const EXPECTED_SUCCESS_CONFIGURATIONS: usize = 40;
/// Every this many of the sample's particles value a goal that was not
/// planned to ([`SuccessModel::grasp_values`]): the sample is in particle
/// order, so a stride keeps it the belief's distribution. Ranking goals
/// needs less precision than choosing the plan, and the pool is 10 times
/// the plans.
pub const GRASP_VALUE_STRIDE: usize = 4;

/// The belief's sample and the evidence a successful reach would give.
pub struct SuccessModel<'w> {
    world: &'w World,
    sample: Belief,
    /// Every chain that carries a fingertip sensor, sorted, once each.
    sensed: Vec<String>,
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
        let mut sensed: Vec<String> = world
            .observed_robot()
            .sensors()
            .iter()
            .map(|s| s.chain.clone())
            .collect();
        sensed.sort();
        sensed.dedup();
        Ok(Self {
            world,
            sample: draw_particles(belief, EXPECTED_SUCCESS_PARTICLES, rng)?,
            sensed,
        })
    }

    /// The goal configuration with the fingers at the grasp's closed values.
    #[must_use]
    pub fn closed_hand(&self, goal_configuration: &[Real]) -> Vec<Real> {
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
        let approach = Evidence {
            traversed: sample_trajectory(&plan.trajectory, EXPECTED_SUCCESS_CONFIGURATIONS),
            contacts: Vec::new(),
        };
        let a = self.score(&self.sample, &approach)?;
        let g = self.score(&self.sample, &self.grasp_evidence(&plan.goal_configuration))?;
        Ok(mean_likelihood(
            a.iter()
                .zip(&g)
                .map(|(a, g)| a.log_likelihood + g.log_likelihood),
        ))
    }

    /// For each of `goals`, `mean_b p(every sensed fingertip touches at the
    /// grasp | b)` of a grasp at that goal, over every
    /// [`GRASP_VALUE_STRIDE`]-th particle of the sample, estimated from the closed hand of
    /// a plan to `reference` (its `goal_configuration`): the sample moved by
    /// `reference * goal^-1` is scored against it (module doc).
    ///
    /// # Errors
    /// As [`palpate_belief::score_particles`].
    pub fn grasp_values(
        &self,
        reference: &Pose,
        goal_configuration: &[Real],
        goals: &[Pose],
    ) -> Result<Vec<f64>, BeliefError> {
        let evidence = self.grasp_evidence(goal_configuration);
        goals
            .iter()
            .map(|goal| {
                let moved = reference * goal.inverse();
                let poses = self
                    .sample
                    .poses()
                    .iter()
                    .step_by(GRASP_VALUE_STRIDE)
                    .map(|b| moved * b)
                    .collect();
                let scores = self.score(&Belief::from_particles(poses)?, &evidence)?;
                Ok(mean_likelihood(scores.iter().map(|s| s.log_likelihood)))
            })
            .collect()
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
