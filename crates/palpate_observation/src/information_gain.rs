//! The information-gain factor J of eq. (7): how alike the observations
//! expected under the most likely pose p_1 and under the other hypotheses
//! p_2..p_k are. Small J = informative (the planner multiplies its motion
//! cost by J).

use palpate_geometry::math::{Pose, Real};

use crate::likelihood::ContactModel;
use crate::params::JVariant;

/// Hypotheses evaluated per batch inside J: stack buffers of this size keep
/// J allocation-free for any `k` (p_1's likelihoods are recomputed once per
/// further batch, i.e. never for `k <= 33`).
const BATCH: usize = 32;

/// Combines the squared distances `Phi_i^2 = ||h(x', p_i) - h(x', p_1)||^2`
/// (i = 2..k, in any order) into J. Use it directly when the expected
/// observations come from elsewhere (e.g. whole sequences `h_t`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JAccumulator {
    variant: JVariant,
    /// Hypotheses pushed (`k - 1`).
    count: usize,
    /// Paper: the sum of `exp(-Phi_i)`. AuthorsCode: the sum of `Phi_i^2`.
    sum: Real,
}

impl JAccumulator {
    /// An empty accumulator for `variant`.
    #[must_use]
    pub fn new(variant: JVariant) -> Self {
        Self {
            variant,
            count: 0,
            sum: 0.0,
        }
    }

    /// Adds one hypothesis' `||h(x', p_i) - h(x', p_1)||_2^2`.
    #[inline]
    pub fn push(&mut self, squared_difference: Real) {
        self.count += 1;
        self.sum += match self.variant {
            JVariant::Paper => (-squared_difference.sqrt()).exp(),
            JVariant::AuthorsCode => squared_difference,
        };
    }

    /// J. With no hypothesis beyond p_1 (`k < 2`) nothing can be told apart
    /// and J is 1, the value that leaves the planner's cost unchanged.
    #[must_use]
    pub fn finish(&self) -> Real {
        if self.count == 0 {
            return 1.0;
        }
        let n = self.count as Real;
        match self.variant {
            JVariant::Paper => self.sum / n,
            JVariant::AuthorsCode => (-self.sum.sqrt()).exp() / n,
        }
    }
}

impl ContactModel {
    /// J of eq. (7) for the pads at `pads` (the sensors' world poses at the
    /// configuration x', in sensor order) and `hypotheses` (`[p_1, p_2, ...,
    /// p_k]`, world poses of the object, p_1 the most likely), in the form
    /// [`crate::ObservationParams::j_variant`] selects. Paper form: in
    /// `(0, 1]`, 1 when no hypothesis is within reach of any pad (every `h`
    /// zero), and 1 when `k < 2`. Allocation-free.
    #[must_use]
    pub fn information_gain_factor(&self, pads: &[Pose], hypotheses: &[Pose]) -> Real {
        let mut acc = JAccumulator::new(self.params.j_variant);
        let Some((p1, others)) = hypotheses.split_first() else {
            return acc.finish();
        };
        for batch in others.chunks(BATCH) {
            let mut squared = [0.0; BATCH];
            let mut likelihood = [0.0; BATCH];
            let (squared, likelihood) =
                (&mut squared[..batch.len()], &mut likelihood[..batch.len()]);
            for pad in pads {
                let h1 = self.contact_likelihood(pad, p1);
                self.likelihoods(pad, batch, likelihood);
                for (s, &h) in squared.iter_mut().zip(likelihood.iter()) {
                    *s += (h - h1) * (h - h1);
                }
            }
            for &s in squared.iter() {
                acc.push(s);
            }
        }
        acc.finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accumulator_forms() {
        let mut paper = JAccumulator::new(JVariant::Paper);
        let mut authors = JAccumulator::new(JVariant::AuthorsCode);
        assert_eq!(paper.finish(), 1.0);
        for s in [0.0, 1.0, 4.0] {
            paper.push(s);
            authors.push(s);
        }
        let expected_paper = (1.0 + (-1.0f64).exp() + (-2.0f64).exp()) / 3.0;
        assert!((paper.finish() - expected_paper).abs() < 1e-15);
        let expected_authors = (-(5.0f64).sqrt()).exp() / 3.0;
        assert!((authors.finish() - expected_authors).abs() < 1e-15);
    }
}
