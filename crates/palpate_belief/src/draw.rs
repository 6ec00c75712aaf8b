//! A smaller belief with the same distribution: `n` particles drawn by
//! weight, for the parts of a strategy that score a sample of the belief
//! rather than every particle (the touch-risk term, the capture model).

use palpate_geometry::math::Real;
use palpate_geometry::rng::SeededRng;
use rand::RngExt;

use crate::{Belief, BeliefError};

/// `n` particles drawn from `belief` by weight (systematic: one uniform
/// offset, `n` evenly spaced points on the cumulative weights), equally
/// weighted: the belief's distribution with fewer particles. Uses exactly
/// one draw of `rng`.
///
/// # Errors
/// When `belief` has no particles or `n` is 0.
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

#[cfg(test)]
mod tests {
    use palpate_geometry::math::pose_from_xyz_rpy;
    use palpate_geometry::rng::seeded_rng;

    use super::*;

    fn two_poses(weight_of_second: Real) -> Belief {
        let a = pose_from_xyz_rpy([0.0, 0.0, 0.0], [0.0, 0.0, 0.0]);
        let b = pose_from_xyz_rpy([0.1, 0.0, 0.0], [0.0, 0.0, 0.0]);
        Belief::from_weighted(
            vec![a, b],
            vec![(1.0 - weight_of_second).ln(), weight_of_second.ln()],
        )
        .expect("two weighted particles")
    }

    #[test]
    fn draws_follow_the_weights() {
        let belief = two_poses(0.25);
        let drawn = draw_particles(&belief, 100, &mut seeded_rng(3)).expect("drawn");
        let second = drawn
            .poses()
            .iter()
            .filter(|p| p.translation.vector.x > 0.05)
            .count();
        // Systematic sampling puts within one particle of n * w on each.
        assert!((24..=26).contains(&second), "{second} of 100");
        let sum: Real = drawn.normalized_weights().iter().sum();
        assert!((sum - 1.0).abs() < 1e-12);
    }

    #[test]
    fn the_same_seed_draws_the_same_particles() {
        let belief = two_poses(0.5);
        let a = draw_particles(&belief, 7, &mut seeded_rng(11)).expect("drawn");
        let b = draw_particles(&belief, 7, &mut seeded_rng(11)).expect("drawn");
        assert_eq!(a.poses(), b.poses());
    }
}
