//! Percentile bootstrap interval of a mean, seeded and deterministic.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::interval::Interval;
use crate::quantile::check_confidence;

/// Percentile bootstrap interval of the mean of `values`: `resamples`
/// resamples with replacement, each of `values.len()` draws, and the
/// `(1 - confidence)/2` and `(1 + confidence)/2` quantiles of their means
/// (linearly interpolated between order statistics, numpy's default
/// `percentile` method).
///
/// It makes no normality assumption, which matters for skewed iteration
/// counts. The generator is `ChaCha8Rng::seed_from_u64(seed)`, so the same
/// inputs and seed give the same interval on every platform; the draws
/// differ from scipy's `bootstrap`, so only its distribution, not its
/// digits, is comparable.
///
/// # Panics
/// If `values` is empty, `resamples` is 0 or `confidence` is not in (0, 1).
pub fn mean_interval(values: &[f64], resamples: usize, confidence: f64, seed: u64) -> Interval {
    check_confidence(confidence);
    assert!(!values.is_empty(), "bootstrap of no values");
    assert!(resamples > 0, "bootstrap with no resamples");
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = values.len();
    let mut means: Vec<f64> = (0..resamples)
        .map(|_| (0..n).map(|_| values[rng.random_range(0..n)]).sum::<f64>() / n as f64)
        .collect();
    means.sort_by(f64::total_cmp);
    let tail = 0.5 * (1.0 - confidence);
    Interval {
        lo: percentile(&means, tail),
        hi: percentile(&means, 1.0 - tail),
    }
}

/// The `q`-quantile of non-empty ascending `sorted`, interpolating linearly
/// between the order statistics at `q (len - 1)`.
fn percentile(sorted: &[f64], q: f64) -> f64 {
    let h = q * (sorted.len() - 1) as f64;
    let below = h.floor() as usize;
    let above = (below + 1).min(sorted.len() - 1);
    sorted[below] + (h - below as f64) * (sorted[above] - sorted[below])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentile_interpolates_like_numpy() {
        let sorted = [1.0, 2.0, 4.0, 8.0];
        assert_eq!(percentile(&sorted, 0.0), 1.0);
        assert_eq!(percentile(&sorted, 1.0), 8.0);
        // numpy.percentile([1, 2, 4, 8], 50) == 3.0, 25 -> 1.75.
        assert_eq!(percentile(&sorted, 0.5), 3.0);
        assert_eq!(percentile(&sorted, 0.25), 1.75);
        assert_eq!(percentile(&[5.0], 0.3), 5.0);
    }
}
