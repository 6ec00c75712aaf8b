//! Planning hypotheses: p1 the density maximum (mean shift), p2..k drawn by weight.

use kiddo::{ImmutableKdTree, SquaredEuclidean};
use palpate_geometry::math::Pose;
use rand::{Rng, RngExt};

use crate::belief::Belief;
use crate::params::BeliefParams;
use crate::tangent::{Tangent, delta, retract};

/// Mean-shift iterations stop after this many steps at the latest.
const MAX_ITERATIONS: usize = 100;
/// ... or when a step is shorter than this fraction of the bandwidth.
const STEP_TOLERANCE: f64 = 1e-6;
/// The Gaussian kernel is truncated at this many bandwidths (its value there
/// is exp(-4.5) = 1 %), which is what makes the kd-tree radius query exact
/// enough.
const KERNEL_CUTOFF: f64 = 3.0;

impl Belief {
    /// The density maximum of the weighted particles, by mean shift.
    ///
    /// Every particle is mapped to the 6-D tangent space at the mean pose
    /// (`tangent::delta`) and each component divided by the belief's standard
    /// deviation (floored as in [`crate::PoseCovariance`]), so that the
    /// Gaussian kernel of bandwidth `params.mode_bandwidth` is isotropic.
    /// Mean shift starts from the `params.mode_starts` highest-weight
    /// particles (neighbours from a kiddo kd-tree, kernel truncated at 3
    /// bandwidths); the converged point of highest kernel density wins and is
    /// mapped back to a pose. Deterministic: no randomness involved.
    #[must_use]
    pub fn density_maximum(&self, params: &BeliefParams) -> Pose {
        let mean = self.mean_pose();
        let std = self.covariance().std_dev();
        let points: Vec<Tangent> = self
            .poses
            .iter()
            .map(|p| {
                let mut d = delta(p, &mean);
                for (di, si) in d.iter_mut().zip(std) {
                    *di /= si;
                }
                d
            })
            .collect();
        let weights = self.normalized_weights();
        let h = params.mode_bandwidth;
        let Ok(tree) = ImmutableKdTree::<f64, 6>::new_from_slice(&points) else {
            // Construction fails only for sets kiddo cannot index (e.g. more
            // than u32::MAX points); the best particle is the fallback.
            return self.poses[self.best_index()];
        };
        let radius_sq = (KERNEL_CUTOFF * h).powi(2);
        let shift = |x: &Tangent| -> (Tangent, f64) {
            let mut num = [0.0; 6];
            let mut den = 0.0;
            for hit in tree
                .query(x)
                .within::<SquaredEuclidean<f64>>(radius_sq)
                .execute()
            {
                let i = hit.item as usize;
                let k = weights[i] * (-0.5 * hit.distance / (h * h)).exp();
                den += k;
                for (n, p) in num.iter_mut().zip(points[i]) {
                    *n += k * p;
                }
            }
            if den > 0.0 {
                (num.map(|n| n / den), den)
            } else {
                (*x, 0.0)
            }
        };

        let mut order: Vec<usize> = (0..self.len()).collect();
        // Stable sort: equal weights keep index order, so the choice of
        // starts is deterministic.
        order.sort_by(|&a, &b| self.log_weights[b].total_cmp(&self.log_weights[a]));
        let mut best: Option<(Tangent, f64)> = None;
        for &start in order.iter().take(params.mode_starts) {
            let mut x = points[start];
            for _ in 0..MAX_ITERATIONS {
                let (next, _) = shift(&x);
                let step: f64 = next
                    .iter()
                    .zip(x)
                    .map(|(a, b)| (a - b) * (a - b))
                    .sum::<f64>()
                    .sqrt();
                x = next;
                if step < STEP_TOLERANCE * h {
                    break;
                }
            }
            // Density at the converged point itself, for a fair comparison.
            let density = shift(&x).1;
            if best.is_none_or(|(_, d)| density > d) {
                best = Some((x, density));
            }
        }
        let Some((x, _)) = best else {
            return self.poses[self.best_index()];
        };
        let mut d = x;
        for (di, si) in d.iter_mut().zip(std) {
            *di *= si;
        }
        retract(&mean, &d)
    }

    /// The k planning hypotheses: `p1 = ` [`Belief::density_maximum`], then
    /// `p2..pk` drawn independently by weight (with replacement) and not
    /// jittered, as the authors did. Returns `k` poses (none for `k = 0`).
    pub fn hypotheses<R: Rng + ?Sized>(
        &self,
        k: usize,
        params: &BeliefParams,
        rng: &mut R,
    ) -> Vec<Pose> {
        if k == 0 {
            return Vec::new();
        }
        self.hypotheses_after(self.density_maximum(params), k, rng)
    }

    /// [`Belief::hypotheses`] with `p1` given: `p1` (which should be this
    /// belief's [`Belief::density_maximum`], computed once by a caller that
    /// needs it several times), then `p2..pk` drawn by weight from the same
    /// random stream as `hypotheses` draws them. Returns `k` poses (none for
    /// `k = 0`).
    pub fn hypotheses_after<R: Rng + ?Sized>(&self, p1: Pose, k: usize, rng: &mut R) -> Vec<Pose> {
        if k == 0 {
            return Vec::new();
        }
        let mut out = Vec::with_capacity(k);
        out.push(p1);
        let mut cumulative = Vec::with_capacity(self.len());
        let mut total = 0.0;
        for w in self.normalized_weights() {
            total += w;
            cumulative.push(total);
        }
        for _ in 1..k {
            let u = rng.random::<f64>() * total;
            let i = cumulative.partition_point(|c| *c <= u).min(self.len() - 1);
            out.push(self.poses[i]);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use palpate_geometry::math::pose_from_xyz_rpy;
    use palpate_geometry::rng::seeded_rng;
    use rand_distr::StandardNormal;

    /// A bimodal set: 70 % of the particles around `a`, 30 % around `b`.
    fn bimodal() -> (Belief, Pose, Pose) {
        let a = pose_from_xyz_rpy([0.6, 0.0, 0.8], [0.0, 0.0, 0.3]);
        let b = pose_from_xyz_rpy([0.66, 0.02, 0.8], [0.0, 0.0, -0.5]);
        let mut rng = seeded_rng(5);
        let mut poses = Vec::new();
        for i in 0..1000 {
            let centre = if i % 10 < 7 { a } else { b };
            let e: Tangent = std::array::from_fn(|j| {
                let s = if j < 3 { 0.003 } else { 0.03 };
                s * rng.sample::<f64, _>(StandardNormal)
            });
            poses.push(retract(&centre, &e));
        }
        (Belief::from_particles(poses).unwrap(), a, b)
    }

    #[test]
    fn density_maximum_finds_the_heavier_mode_not_the_mean() {
        let (belief, a, _) = bimodal();
        let p1 = belief.density_maximum(&BeliefParams::default());
        assert!((p1.translation.vector - a.translation.vector).norm() < 0.004);
        assert!(p1.rotation.angle_to(&a.rotation) < 0.05);
        let mean = belief.mean_pose();
        assert!((mean.translation.vector - a.translation.vector).norm() > 0.01);
    }

    #[test]
    fn hypotheses_are_particles_after_the_first() {
        let (belief, _, _) = bimodal();
        let hyps = belief.hypotheses(5, &BeliefParams::default(), &mut seeded_rng(1));
        assert_eq!(hyps.len(), 5);
        for h in &hyps[1..] {
            assert!(belief.poses().contains(h));
        }
        let again = belief.hypotheses(5, &BeliefParams::default(), &mut seeded_rng(1));
        assert_eq!(hyps, again);
    }

    #[test]
    fn hypotheses_after_the_mode_equal_hypotheses() {
        let (belief, _, _) = bimodal();
        let params = BeliefParams::default();
        let p1 = belief.density_maximum(&params);
        for k in [0, 1, 5] {
            let (mut a, mut b) = (seeded_rng(7), seeded_rng(7));
            assert_eq!(
                belief.hypotheses(k, &params, &mut a),
                belief.hypotheses_after(p1, k, &mut b)
            );
            // The streams are left in the same state too.
            assert_eq!(a.random::<u64>(), b.random::<u64>());
        }
    }
}
