//! Systematic (low-variance) resampling and roughening of the particle set.

use rand::{Rng, RngExt};
use rand_distr::StandardNormal;

use crate::belief::Belief;
use crate::params::BeliefParams;
use crate::tangent::retract;

impl Belief {
    /// Systematic resampling: one uniform offset `u ~ U[0, 1/N)`, then the
    /// particle covering each of `u + i/N` in the cumulative weights is
    /// copied. O(N), and the number of copies of particle `z` differs from
    /// `N w_z` by less than one. Weights become uniform.
    pub fn resample_systematic<R: Rng + ?Sized>(&mut self, rng: &mut R) {
        let n = self.len();
        let weights = self.normalized_weights();
        let step = 1.0 / n as f64;
        let mut target = rng.random::<f64>() * step;
        let mut cumulative = weights[0];
        let mut source = 0;
        let mut poses = Vec::with_capacity(n);
        for _ in 0..n {
            // `source < n - 1` guards against rounding leaving the last
            // cumulative sum a hair below the last target.
            while target > cumulative && source < n - 1 {
                source += 1;
                cumulative += weights[source];
            }
            poses.push(self.poses[source]);
            target += step;
        }
        self.poses = poses;
        self.log_weights = vec![-(n as f64).ln(); n];
    }

    /// Roughening: perturbs every particle by `retract(p, e)` with
    /// `e ~ N(0, diag(sigma^2))`, where `sigma` is `jitter_scale` times
    /// `spread_std` (the standard deviation per tangent component, usually
    /// taken before resampling), floored by the `jitter_min_*` fields, and
    /// multiplied by `factor` (1, or `collapse_jitter_factor` after a
    /// collapse). Weights are unchanged.
    pub fn roughen<R: Rng + ?Sized>(
        &mut self,
        spread_std: &[f64; 6],
        params: &BeliefParams,
        factor: f64,
        rng: &mut R,
    ) {
        let mut sigma = [0.0; 6];
        for (i, s) in sigma.iter_mut().enumerate() {
            let floor = if i < 3 {
                params.jitter_min_translation_m
            } else {
                params.jitter_min_rotation_rad
            };
            let spread = if spread_std[i].is_finite() {
                spread_std[i]
            } else {
                0.0
            };
            *s = factor * (params.jitter_scale * spread).max(floor);
        }
        for pose in &mut self.poses {
            let mut e = [0.0; 6];
            for (ei, si) in e.iter_mut().zip(sigma) {
                *ei = si * rng.sample::<f64, _>(StandardNormal);
            }
            *pose = retract(pose, &e);
        }
    }

    /// Resamples systematically, then roughens with the spread measured
    /// before resampling (the posterior's spread; duplicates would
    /// understate it).
    pub fn resample_and_roughen<R: Rng + ?Sized>(
        &mut self,
        params: &BeliefParams,
        factor: f64,
        rng: &mut R,
    ) {
        let spread = self.covariance_diagonal().map(f64::sqrt);
        self.resample_systematic(rng);
        self.roughen(&spread, params, factor, rng);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use palpate_geometry::math::pose_from_xyz_rpy;
    use palpate_geometry::rng::seeded_rng;

    fn line(n: usize) -> Vec<palpate_geometry::math::Pose> {
        (0..n)
            .map(|i| pose_from_xyz_rpy([i as f64 * 0.01, 0.0, 0.0], [0.0; 3]))
            .collect()
    }

    #[test]
    fn systematic_copies_match_weights() {
        let n = 10;
        let mut logw = vec![f64::NEG_INFINITY; n];
        logw[2] = 0.7f64.ln();
        logw[7] = 0.3f64.ln();
        let mut belief = Belief::from_weighted(line(n), logw).unwrap();
        belief.resample_systematic(&mut seeded_rng(4));
        let count = |x: f64| {
            belief
                .poses()
                .iter()
                .filter(|p| (p.translation.vector.x - x).abs() < 1e-12)
                .count()
        };
        assert_eq!(count(0.02), 7);
        assert_eq!(count(0.07), 3);
        assert!((belief.normalized_weights().iter().sum::<f64>() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn roughening_respects_floors() {
        let mut belief = Belief::from_particles(vec![Default::default(); 2000]).unwrap();
        let params = BeliefParams::default();
        belief.roughen(&[0.0; 6], &params, 1.0, &mut seeded_rng(9));
        let var = belief.covariance_diagonal();
        let expected = params.jitter_min_translation_m.powi(2);
        assert!((var[0] / expected - 1.0).abs() < 0.15, "{var:?}");
        let expected = params.jitter_min_rotation_rad.powi(2);
        assert!((var[4] / expected - 1.0).abs() < 0.15, "{var:?}");
    }
}
