//! The sign test on paired differences.

use serde::{Deserialize, Serialize};

use crate::binomial::two_sided_half;

/// Counts of the signs of the differences and the two-sided p-value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SignTest {
    /// Differences above zero.
    pub positive: u64,
    /// Differences below zero.
    pub negative: u64,
    /// Differences equal to zero (dropped from the test).
    pub zeros: u64,
    /// Two-sided p-value.
    pub p_value: f64,
}

/// Two-sided sign test of median difference 0: zeros are dropped and the
/// number of positive differences is tested against `Binomial(positive +
/// negative, 1/2)`, as `scipy.stats.binomtest(positive, positive + negative,
/// 0.5).pvalue`. No non-zero difference gives p = 1.
///
/// # Panics
/// If a difference is NaN.
pub fn sign_test(differences: &[f64]) -> SignTest {
    assert!(differences.iter().all(|d| !d.is_nan()), "NaN difference");
    let count = |keep: fn(&f64) -> bool| differences.iter().filter(|d| keep(d)).count() as u64;
    let positive = count(|d| *d > 0.0);
    let negative = count(|d| *d < 0.0);
    let zeros = differences.len() as u64 - positive - negative;
    SignTest {
        positive,
        negative,
        zeros,
        p_value: two_sided_half(positive, positive + negative),
    }
}
