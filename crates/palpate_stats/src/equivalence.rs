//! Equivalence by two one-sided tests (TOST): are two conditions' paired
//! outcomes the same within a margin? "No significant difference" is not
//! that: a small study finds no difference in anything. TOST rejects
//! both "the mean difference is at most `-margin`" and "it is at least
//! `+margin`"; equivalence holds at level `alpha` when both are rejected,
//! which is the same as the `1 - 2 alpha` t interval of the mean difference
//! lying inside `(-margin, +margin)`.
//!
//! Each one-sided test is Student's t on the paired differences, as
//! scipy's `ttest_1samp(d, -margin, alternative="greater")` and
//! `ttest_1samp(d, margin, alternative="less")`
//! (`tests/reference/make_reference.py`); the TOST p-value is the larger
//! of the two. On success, the differences are the per-trial `b - a` in
//! {-1, 0, 1}: the t test of the paired difference of success rates.

use serde::{Deserialize, Serialize};

use crate::quantile::{t_critical, t_survival};

/// The outcome of a TOST on paired differences.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Tost {
    /// Number of pairs.
    pub n: usize,
    /// Mean of the differences (`b - a`).
    pub mean_difference: f64,
    /// The equivalence margin: equivalence means `|mean| < margin`.
    pub margin: f64,
    /// The level of each one-sided test.
    pub alpha: f64,
    /// p-value of the test against "mean <= -margin".
    pub p_lower: f64,
    /// p-value of the test against "mean >= +margin".
    pub p_upper: f64,
    /// The TOST p-value, `max(p_lower, p_upper)`.
    pub p_value: f64,
    /// Lower end of the `1 - 2 alpha` t interval of the mean difference.
    pub lo: f64,
    /// Upper end of that interval.
    pub hi: f64,
    /// Both one-sided tests reject at `alpha`: equivalent within `margin`.
    pub equivalent: bool,
}

/// What makes a TOST unanswerable: its parameters, never its data.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TostError {
    /// The margin must be finite and positive.
    #[error("the equivalence margin must be finite and > 0, got {0}")]
    Margin(f64),
    /// Each one-sided level must be in (0, 0.5).
    #[error("alpha must be in (0, 0.5), got {0}")]
    Alpha(f64),
    /// A difference is NaN or infinite.
    #[error("difference {index} is not finite ({value})")]
    NotFinite {
        /// Its position.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The two conditions' outcome lists differ in length.
    #[error("the paired lists have {a} and {b} entries")]
    Unpaired {
        /// Entries of the first.
        a: usize,
        /// Entries of the second.
        b: usize,
    },
}

/// TOST of the paired `differences` (`b - a`) within `+-margin`, each
/// one-sided test at level `alpha`.
///
/// Where scipy gives NaN the result stays a decision:
/// - fewer than 2 differences: nothing is shown, `p = 1`, not equivalent;
/// - all differences equal (no spread): the mean is known exactly, so
///   `p = 0` on each side it lies strictly inside and `1` otherwise.
///
/// # Errors
/// [`TostError`] for a margin that is not finite and positive, an `alpha`
/// outside (0, 0.5), or a difference that is not finite.
pub fn tost_paired(differences: &[f64], margin: f64, alpha: f64) -> Result<Tost, TostError> {
    if !(margin.is_finite() && margin > 0.0) {
        return Err(TostError::Margin(margin));
    }
    if !(alpha > 0.0 && alpha < 0.5) {
        return Err(TostError::Alpha(alpha));
    }
    if let Some((index, &value)) = differences.iter().enumerate().find(|(_, d)| !d.is_finite()) {
        return Err(TostError::NotFinite { index, value });
    }
    let n = differences.len();
    let count = n as f64;
    let mean = if n == 0 {
        0.0
    } else {
        differences.iter().sum::<f64>() / count
    };
    let variance = if n < 2 {
        0.0
    } else {
        differences.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / (count - 1.0)
    };
    let se = (variance / count).sqrt();
    let (p_lower, p_upper, lo, hi) = if n < 2 {
        (1.0, 1.0, mean, mean)
    } else if se == 0.0 {
        // A one-sided null is rejected with certainty when the exactly
        // known mean lies strictly on the far side of its bound.
        let p_of = |rejected: bool| if rejected { 0.0 } else { 1.0 };
        (p_of(mean > -margin), p_of(mean < margin), mean, mean)
    } else {
        let df = count - 1.0;
        let half_width = t_critical(1.0 - 2.0 * alpha, df) * se;
        (
            t_survival((mean + margin) / se, df),
            t_survival((margin - mean) / se, df),
            mean - half_width,
            mean + half_width,
        )
    };
    let p_value = p_lower.max(p_upper);
    Ok(Tost {
        n,
        mean_difference: mean,
        margin,
        alpha,
        p_lower,
        p_upper,
        p_value,
        lo,
        hi,
        equivalent: p_value < alpha,
    })
}

/// TOST of paired successes: the per-trial differences `b - a` (1 when
/// only `b` succeeded, -1 when only `a` did, 0 otherwise) within
/// `+-margin` of success rate.
///
/// # Errors
/// As [`tost_paired`], and [`TostError::Unpaired`] when the lists differ in
/// length.
pub fn tost_paired_success(
    a: &[bool],
    b: &[bool],
    margin: f64,
    alpha: f64,
) -> Result<Tost, TostError> {
    if a.len() != b.len() {
        return Err(TostError::Unpaired {
            a: a.len(),
            b: b.len(),
        });
    }
    let differences: Vec<f64> = a
        .iter()
        .zip(b)
        .map(|(&a, &b)| f64::from(u8::from(b)) - f64::from(u8::from(a)))
        .collect();
    tost_paired(&differences, margin, alpha)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tight_difference_inside_the_margin_is_equivalent_and_a_wide_one_is_not() {
        let tight: Vec<f64> = (0..400).map(|i| f64::from(i % 3 - 1) * 0.2).collect();
        let t = tost_paired(&tight, 0.15, 0.05).expect("valid");
        assert!(t.equivalent, "{t:?}");
        assert!(t.lo > -0.15 && t.hi < 0.15);
        let wide: Vec<f64> = (0..20).map(|i| f64::from(i % 3 - 1) * 3.0).collect();
        let w = tost_paired(&wide, 0.15, 0.05).expect("valid");
        assert!(!w.equivalent && w.p_value > 0.05, "{w:?}");
    }

    #[test]
    fn the_decision_is_the_interval_inside_the_margin() {
        for shift in [-0.2, -0.1, 0.0, 0.05, 0.12, 0.3] {
            let d: Vec<f64> = (0..200)
                .map(|i| shift + f64::from(i % 5 - 2) * 0.3)
                .collect();
            let t = tost_paired(&d, 0.15, 0.05).expect("valid");
            assert_eq!(t.equivalent, t.lo > -0.15 && t.hi < 0.15, "{t:?}");
        }
    }

    #[test]
    fn degenerate_data_give_decisions_and_bad_parameters_errors() {
        assert_eq!(tost_paired(&[], 0.1, 0.05).expect("valid").p_value, 1.0);
        assert!(!tost_paired(&[0.0], 0.1, 0.05).expect("valid").equivalent);
        let zeros = tost_paired(&[0.0; 10], 0.1, 0.05).expect("valid");
        assert!(zeros.equivalent && zeros.p_value == 0.0);
        assert!(
            !tost_paired(&[0.5; 10], 0.1, 0.05)
                .expect("valid")
                .equivalent
        );
        assert!(matches!(
            tost_paired(&[1.0], 0.0, 0.05),
            Err(TostError::Margin(_))
        ));
        assert!(matches!(
            tost_paired(&[1.0], f64::NAN, 0.05),
            Err(TostError::Margin(_))
        ));
        assert!(matches!(
            tost_paired(&[1.0], 0.1, 0.5),
            Err(TostError::Alpha(_))
        ));
        assert!(matches!(
            tost_paired(&[1.0, f64::NAN], 0.1, 0.05),
            Err(TostError::NotFinite { index: 1, .. })
        ));
        assert!(matches!(
            tost_paired_success(&[true], &[], 0.1, 0.05),
            Err(TostError::Unpaired { a: 1, b: 0 })
        ));
    }

    #[test]
    fn success_differences_are_b_minus_a() {
        let a = [true, false, true, true];
        let b = [true, true, false, true];
        let t = tost_paired_success(&a, &b, 0.5, 0.05).expect("valid");
        assert_eq!(t.mean_difference, 0.0);
        assert_eq!(t.n, 4);
    }
}
