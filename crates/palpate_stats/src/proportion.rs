//! Confidence interval for a success rate: the Wilson score interval.

use crate::interval::Interval;
use crate::quantile::normal_critical;

/// Wilson score interval (no continuity correction) for `successes` out of
/// `trials` at the two-sided `confidence` level, as scipy's
/// `binomtest(successes, trials).proportion_ci(confidence, method="wilson")`.
///
/// Chosen over the normal (Wald) interval because it stays inside [0, 1] and
/// keeps its coverage at 0/n and n/n, which grasp success rates reach.
/// `trials = 0` says nothing about the rate and gives [0, 1]. The ends are
/// clamped to [0, 1]: at 0/n and n/n the formula lands on the bound only up
/// to rounding.
///
/// # Panics
/// If `successes > trials` or `confidence` is not in (0, 1).
pub fn wilson_interval(successes: u64, trials: u64, confidence: f64) -> Interval {
    wilson_with_z(successes, trials, normal_critical(confidence))
}

/// [`wilson_interval`] with the two-sided normal critical value `z` already
/// computed, for callers that need many intervals at one confidence.
pub(crate) fn wilson_with_z(successes: u64, trials: u64, z: f64) -> Interval {
    assert!(
        successes <= trials,
        "{successes} successes out of {trials} trials"
    );
    if trials == 0 {
        return Interval { lo: 0.0, hi: 1.0 };
    }
    let n = trials as f64;
    let p = successes as f64 / n;
    let z2 = z * z;
    // scipy's arrangement of the formula, so the rounding matches too.
    let denom = 2.0 * (n + z2);
    let center = (2.0 * n * p + z2) / denom;
    let half_width = z * (z2 + 4.0 * n * p * (1.0 - p)).sqrt() / denom;
    Interval {
        lo: (center - half_width).max(0.0),
        hi: (center + half_width).min(1.0),
    }
}
