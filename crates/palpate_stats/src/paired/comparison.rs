//! Two strategies compared on the same trials: success by McNemar,
//! iterations on the trials both solved.

use serde::{Deserialize, Serialize};

use super::{SignTest, Wilcoxon, mcnemar_exact, sign_test, wilcoxon_signed_rank};
use crate::bootstrap;
use crate::error::StatsError;
use crate::interval::Interval;

/// Confidence level of [`IterationComparison::bootstrap`].
pub const BOOTSTRAP_CONFIDENCE: f64 = 0.95;

/// The 2x2 table of paired outcomes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OutcomeCounts {
    /// Trials both strategies solved.
    pub both: u64,
    /// Trials only strategy a solved.
    pub only_a: u64,
    /// Trials only strategy b solved.
    pub only_b: u64,
    /// Trials neither solved.
    pub neither: u64,
}

/// Iterations of b against a on the trials both solved, differences `b - a`
/// (negative: b needed fewer).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IterationComparison {
    /// Trials both solved, the pairs compared.
    pub n: usize,
    /// Mean of `b - a`.
    pub mean_difference: f64,
    /// Percentile bootstrap interval of that mean at [`BOOTSTRAP_CONFIDENCE`].
    pub bootstrap: Interval,
    /// Wilcoxon signed-rank test of `b - a`.
    pub wilcoxon: Wilcoxon,
    /// Sign test of `b - a`.
    pub sign: SignTest,
}

/// Strategy b against strategy a on the same trials.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PairedComparison {
    /// Number of trials.
    pub trials: usize,
    /// Paired success table.
    pub outcomes: OutcomeCounts,
    /// Exact McNemar p-value of `only_a` against `only_b`.
    pub mcnemar_p: f64,
    /// Iteration comparison; `None` when no trial was solved by both, since
    /// a mean of no differences has no value.
    pub iterations: Option<IterationComparison>,
}

impl PairedComparison {
    /// Compares b with a, trial `i` being `a_success[i]`, `b_success[i]`,
    /// `a_iterations[i]`, `b_iterations[i]`. Iterations count only where
    /// both succeeded: a failed run's iteration count is where it gave up,
    /// not a cost to compare. The bootstrap uses `bootstrap_resamples`
    /// resamples seeded with `seed`.
    ///
    /// # Errors
    /// [`StatsError::LengthMismatch`] unless all four slices have the same
    /// length.
    ///
    /// # Panics
    /// If `bootstrap_resamples` is 0 while some trial was solved by both, or
    /// an iteration count of such a trial is NaN.
    pub fn new(
        a_success: &[bool],
        b_success: &[bool],
        a_iterations: &[f64],
        b_iterations: &[f64],
        bootstrap_resamples: usize,
        seed: u64,
    ) -> Result<Self, StatsError> {
        let expected = a_success.len();
        for (name, found) in [
            ("b_success", b_success.len()),
            ("a_iterations", a_iterations.len()),
            ("b_iterations", b_iterations.len()),
        ] {
            if found != expected {
                return Err(StatsError::LengthMismatch {
                    name,
                    expected,
                    found,
                });
            }
        }
        let mut outcomes = OutcomeCounts {
            both: 0,
            only_a: 0,
            only_b: 0,
            neither: 0,
        };
        let mut differences = Vec::new();
        for i in 0..expected {
            match (a_success[i], b_success[i]) {
                (true, true) => {
                    outcomes.both += 1;
                    differences.push(b_iterations[i] - a_iterations[i]);
                }
                (true, false) => outcomes.only_a += 1,
                (false, true) => outcomes.only_b += 1,
                (false, false) => outcomes.neither += 1,
            }
        }
        let iterations = (!differences.is_empty()).then(|| IterationComparison {
            n: differences.len(),
            mean_difference: differences.iter().sum::<f64>() / differences.len() as f64,
            bootstrap: bootstrap::mean_interval(
                &differences,
                bootstrap_resamples,
                BOOTSTRAP_CONFIDENCE,
                seed,
            ),
            wilcoxon: wilcoxon_signed_rank(&differences),
            sign: sign_test(&differences),
        });
        Ok(Self {
            trials: expected,
            mcnemar_p: mcnemar_exact(outcomes.only_a, outcomes.only_b),
            outcomes,
            iterations,
        })
    }
}
