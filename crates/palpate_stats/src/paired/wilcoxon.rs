//! The Wilcoxon signed-rank test on paired differences, following
//! `scipy.stats.wilcoxon(d, zero_method="wilcox", correction=False,
//! method="auto")` of scipy 1.17.1.

use serde::{Deserialize, Serialize};

use super::rank_sum_null;
use crate::quantile::normal_two_sided_p;
use crate::rank::average_ranks;

/// How the p-value was computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum WilcoxonMethod {
    /// Exact null distribution of `W+` (no ties, no zeros, at most 50
    /// differences).
    Exact,
    /// Exact enumeration of all sign flips with the tied ranks as they are
    /// (ties or zeros, at most 13 differences): scipy's permutation test,
    /// which is complete, hence deterministic, at that size.
    ExactPermutation,
    /// Normal approximation with tie-corrected variance, no continuity
    /// correction.
    Normal,
}

/// Result of [`wilcoxon_signed_rank`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Wilcoxon {
    /// Number of non-zero differences (the ones ranked).
    pub n: usize,
    /// Sum of the ranks of the positive differences.
    pub w_plus: f64,
    /// Sum of the ranks of the negative differences.
    pub w_minus: f64,
    /// `min(w_plus, w_minus)`, scipy's two-sided statistic.
    pub statistic: f64,
    /// Signed z-score `(w_plus - n(n+1)/4) / sd` for [`WilcoxonMethod::Normal`]
    /// with `n > 0`, positive when the positive differences dominate (scipy
    /// reports `-|z|`); `None` otherwise.
    pub z: Option<f64>,
    /// Two-sided p-value.
    pub p_value: f64,
    /// How `p_value` was computed.
    pub method: WilcoxonMethod,
}

/// Two-sided Wilcoxon signed-rank test of symmetry about 0 of the paired
/// `differences`.
///
/// Zeros are dropped before ranking (scipy's `zero_method="wilcox"`) and
/// tied `|d|` share their average rank. The method is scipy 1.17.1's
/// `method="auto"` rule, in which the size tested is the number of
/// differences INCLUDING zeros, `len`:
/// - `len <= 50`, no zeros and no ties in `|d|`: [`WilcoxonMethod::Exact`];
/// - otherwise `len <= 13`: [`WilcoxonMethod::ExactPermutation`];
/// - otherwise: [`WilcoxonMethod::Normal`], with variance
///   `(n(n+1)(2n+1) - sum(t^3 - t)/2) / 24` over tie groups of size `t`.
///
/// No non-zero difference gives p = 1 (scipy gives NaN above 13 zeros).
///
/// # Panics
/// If a difference is NaN.
pub fn wilcoxon_signed_rank(differences: &[f64]) -> Wilcoxon {
    let nonzero: Vec<f64> = differences.iter().copied().filter(|&d| d != 0.0).collect();
    let magnitudes: Vec<f64> = nonzero.iter().map(|d| d.abs()).collect();
    let (ranks, groups) = average_ranks(&magnitudes);
    // Folded from +0.0: an empty f64 sum is -0.0, which would print as a
    // negative rank sum in reports.
    let rank_sum = |positive: bool| {
        nonzero
            .iter()
            .zip(&ranks)
            .filter(|(d, _)| (**d > 0.0) == positive)
            .fold(0.0, |sum, (_, r)| sum + r)
    };
    let (w_plus, w_minus) = (rank_sum(true), rank_sum(false));
    let n = nonzero.len();
    let has_ties = groups.iter().any(|&t| t > 1);
    let has_zeros = n < differences.len();
    let method = match differences.len() {
        len if len <= 50 && !has_ties && !has_zeros => WilcoxonMethod::Exact,
        len if len <= 13 => WilcoxonMethod::ExactPermutation,
        _ => WilcoxonMethod::Normal,
    };
    let (z, p_value) = match method {
        _ if n == 0 => (None, 1.0),
        WilcoxonMethod::Exact | WilcoxonMethod::ExactPermutation => {
            (None, rank_sum_null::two_sided_p(&ranks, w_plus))
        }
        WilcoxonMethod::Normal => {
            let z = normal_z(n, &groups, w_plus);
            (Some(z), normal_two_sided_p(z))
        }
    };
    Wilcoxon {
        n,
        w_plus,
        w_minus,
        statistic: w_plus.min(w_minus),
        z,
        p_value,
        method,
    }
}

/// z-score of `w_plus` under the null, with the tie correction of the
/// variance; `n > 0`.
fn normal_z(n: usize, groups: &[usize], w_plus: f64) -> f64 {
    let n = n as f64;
    let mean = n * (n + 1.0) / 4.0;
    let tie_correction: f64 = groups.iter().map(|&t| (t as f64).powi(3) - t as f64).sum();
    let variance = (n * (n + 1.0) * (2.0 * n + 1.0) - tie_correction / 2.0) / 24.0;
    (w_plus - mean) / variance.sqrt()
}
