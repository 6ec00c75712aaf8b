//! The Bayes step shared by every update: per-particle log-likelihoods in,
//! normalised, resampled and roughened belief out, with collapse recovery.

use rand::Rng;

use crate::belief::Belief;
use crate::params::BeliefParams;

/// What the evidence says about one particle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ParticleScore {
    /// `ln p(y | x, particle)`, finite (floored terms included).
    pub log_likelihood: f64,
    /// How many terms hit a floor or penalty: readings the particle cannot
    /// explain (a contact it puts out of reach, a link passing through it).
    pub contradictions: u32,
}

impl ParticleScore {
    /// Adds `other`'s log-likelihood and contradictions to this one.
    pub fn add(&mut self, other: ParticleScore) {
        self.log_likelihood += other.log_likelihood;
        self.contradictions += other.contradictions;
    }
}

/// What an update did, for logs and for the orchestrator's decisions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UpdateReport {
    /// Effective sample size of the reweighted set, before any resampling.
    pub ess_before: f64,
    /// Effective sample size of the belief returned (N after resampling).
    pub ess_after: f64,
    /// True when every particle contradicted the evidence (see
    /// [`Belief::apply_scores`] for the recovery).
    pub collapsed: bool,
    /// True when the set was resampled and roughened.
    pub resampled: bool,
    /// Traversed configurations whose sensor readings entered the update
    /// (after subsampling).
    pub configurations_used: usize,
    /// Traversed configurations swept for the penetration test.
    pub sweep_configurations_used: usize,
}

impl Belief {
    /// Multiplies every particle's weight by its likelihood (adds the log),
    /// normalises by log-sum-exp, and resamples systematically + roughens when
    /// the ESS falls below `resample_ess_fraction * N`.
    ///
    /// Collapse recovery: when every particle has at least one contradiction,
    /// the evidence explains none of them, so the set is probably too
    /// narrow or in the wrong place. The posterior is still formed from the
    /// finite floored likelihoods (so particles that contradict fewer or
    /// milder readings win), but the set is always resampled and the jitter
    /// multiplied by `collapse_jitter_factor` to search around the
    /// survivors; the report says `collapsed`. A non-finite log-likelihood
    /// (which no scorer in this crate produces) counts as one contradiction
    /// with `penetration_log_likelihood`, so no NaN can enter the weights.
    ///
    /// # Panics
    /// When `scores.len() != self.len()` (a caller bug, not bad input).
    pub fn apply_scores<R: Rng + ?Sized>(
        &mut self,
        scores: &[ParticleScore],
        params: &BeliefParams,
        rng: &mut R,
    ) -> UpdateReport {
        assert_eq!(scores.len(), self.len(), "one score per particle");
        let mut collapsed = true;
        let prior = self.log_weights.clone();
        for (w, s) in self.log_weights.iter_mut().zip(scores) {
            let (ll, contradictions) = if s.log_likelihood.is_finite() {
                (s.log_likelihood, s.contradictions)
            } else {
                (params.penetration_log_likelihood, s.contradictions.max(1))
            };
            collapsed &= contradictions > 0;
            *w += ll;
        }
        if !self.normalize() {
            // Only reachable when every prior weight was -inf, which the
            // invariants exclude; restore the prior rather than lose the set.
            self.log_weights = prior;
            self.normalize();
        }
        let ess_before = self.effective_sample_size();
        let threshold = params.resample_ess_fraction * self.len() as f64;
        let resampled = collapsed || ess_before < threshold;
        if resampled {
            let factor = if collapsed {
                params.collapse_jitter_factor
            } else {
                1.0
            };
            self.resample_and_roughen(params, factor, rng);
        }
        UpdateReport {
            ess_before,
            ess_after: self.effective_sample_size(),
            collapsed,
            resampled,
            configurations_used: 0,
            sweep_configurations_used: 0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use palpate_geometry::math::{Pose, pose_from_xyz_rpy};
    use palpate_geometry::rng::seeded_rng;

    fn line(n: usize) -> Belief {
        Belief::from_particles(
            (0..n)
                .map(|i| pose_from_xyz_rpy([i as f64 * 0.001, 0.0, 0.0], [0.0; 3]))
                .collect::<Vec<Pose>>(),
        )
        .unwrap()
    }

    #[test]
    fn collapse_is_reported_and_recovered() {
        let mut belief = line(100);
        let scores: Vec<ParticleScore> = (0..100)
            .map(|i| ParticleScore {
                log_likelihood: -13.8 * (1 + i % 3) as f64,
                contradictions: 1 + (i % 3) as u32,
            })
            .collect();
        let report = belief.apply_scores(&scores, &BeliefParams::default(), &mut seeded_rng(2));
        assert!(report.collapsed && report.resampled);
        assert_eq!(belief.len(), 100);
        let sum: f64 = belief.normalized_weights().iter().sum();
        assert!((sum - 1.0).abs() < 1e-12);
    }

    #[test]
    fn nan_scores_do_not_poison_weights() {
        let mut belief = line(10);
        let mut scores = vec![ParticleScore::default(); 10];
        scores[3].log_likelihood = f64::NAN;
        scores[4].log_likelihood = f64::NEG_INFINITY;
        let report = belief.apply_scores(&scores, &BeliefParams::default(), &mut seeded_rng(2));
        assert!(!report.collapsed);
        assert!(belief.log_weights().iter().all(|w| !w.is_nan()));
        assert!(belief.normalized_weights()[3] < 1e-5);
    }
}
