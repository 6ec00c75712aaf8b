//! The sample mean with its Student t confidence interval.

use serde::{Deserialize, Serialize};

use crate::quantile::{check_confidence, t_critical};

/// Sample mean, sample standard deviation and t confidence interval.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeanEstimate {
    /// Number of values.
    pub n: usize,
    /// Arithmetic mean (0 for no values).
    pub mean: f64,
    /// Sample standard deviation, divisor `n - 1` (0 for fewer than 2 values).
    pub std_dev: f64,
    /// Lower end of the interval.
    pub lo: f64,
    /// Upper end of the interval.
    pub hi: f64,
}

/// Mean of `values` with the two-sided Student t interval
/// `mean -+ t_{(1+confidence)/2, n-1} s / sqrt(n)`, as scipy's
/// `ttest_1samp(values, 0).confidence_interval(confidence)`.
///
/// With fewer than 2 values there is no spread to estimate; rather than
/// scipy's NaNs the estimate stays NaN-free so it can go into a JSON report:
/// `std_dev = 0` and `lo = hi = mean` (and `mean = 0` for no values). Read
/// `n` before trusting such an interval.
///
/// # Panics
/// If `confidence` is not in (0, 1).
pub fn mean_interval(values: &[f64], confidence: f64) -> MeanEstimate {
    check_confidence(confidence);
    let n = values.len();
    if n < 2 {
        let mean = values.first().copied().unwrap_or(0.0);
        return MeanEstimate {
            n,
            mean,
            std_dev: 0.0,
            lo: mean,
            hi: mean,
        };
    }
    let count = n as f64;
    let mean = values.iter().sum::<f64>() / count;
    // Two-pass variance: no cancellation between sum of squares and mean.
    let variance = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (count - 1.0);
    let std_dev = variance.sqrt();
    let half_width = t_critical(confidence, count - 1.0) * std_dev / count.sqrt();
    MeanEstimate {
        n,
        mean,
        std_dev,
        lo: mean - half_width,
        hi: mean + half_width,
    }
}
