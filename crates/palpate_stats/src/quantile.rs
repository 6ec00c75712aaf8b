//! Two-sided critical values and tail probabilities of the normal and
//! Student t distributions, on top of statrs' special functions.
//!
//! statrs (0.19, without default features, so no nalgebra and no rand)
//! supplies the inverse normal CDF (a port of Boost's `erfc_inv`), the
//! regularised incomplete beta and the Student t quantile (AS 64/109 inverse
//! incomplete beta). The t quantile is polished by Newton steps on the t
//! tail: AS 109 alone lands up to ~3e-13 (relative) from scipy's `t.ppf`
//! (Boost), the polished root within ~5e-14, the accuracy of statrs'
//! incomplete beta. The complementary error function is libm's (musl's,
//! within an ulp): statrs 0.19's `erfc` is off by about 5e-11 relative above
//! 0.5, which showed against scipy.

use statrs::distribution::{ContinuousCDF, Normal, StudentsT};
use statrs::function::beta::beta_reg;

/// Panics unless `confidence` is a level strictly between 0 and 1.
pub(crate) fn check_confidence(confidence: f64) {
    assert!(
        confidence > 0.0 && confidence < 1.0,
        "confidence must be in (0, 1), got {confidence}"
    );
}

/// `z` such that `P(|Z| <= z) = confidence` for a standard normal `Z`
/// (scipy: `ndtri(0.5 + 0.5 * confidence)`).
///
/// # Panics
/// If `confidence` is not in (0, 1).
pub(crate) fn normal_critical(confidence: f64) -> f64 {
    check_confidence(confidence);
    let standard = Normal::standard();
    standard.inverse_cdf(0.5 + 0.5 * confidence)
}

/// Two-sided p-value `P(|Z| >= |z|)` of a standard normal statistic.
pub(crate) fn normal_two_sided_p(z: f64) -> f64 {
    // erfc keeps relative precision deep in the tail, where 1 - cdf would
    // cancel to zero.
    libm::erfc(z.abs() / std::f64::consts::SQRT_2)
}

/// Upper tail `P(T >= t)` of Student t with `df` degrees of freedom, `t >= 0`,
/// as the regularised incomplete beta `I_{df/(df+t^2)}(df/2, 1/2) / 2`, which
/// keeps relative precision for small tails.
fn t_upper_tail(t: f64, df: f64) -> f64 {
    0.5 * beta_reg(0.5 * df, 0.5, df / (df + t * t))
}

/// `P(T >= t)` for Student t with `df` degrees of freedom, any `t`
/// (scipy: `t.sf(t, df)`): the tail itself on the side it is small, so
/// that a small p-value keeps its relative precision.
pub(crate) fn t_survival(t: f64, df: f64) -> f64 {
    if t >= 0.0 {
        t_upper_tail(t, df)
    } else {
        1.0 - t_upper_tail(-t, df)
    }
}

/// `t` such that `P(|T| <= t) = confidence` for Student t with `df` degrees
/// of freedom (scipy: `t.ppf(0.5 + 0.5 * confidence, df)`).
///
/// # Panics
/// If `confidence` is not in (0, 1) or `df` is not positive.
pub(crate) fn t_critical(confidence: f64, df: f64) -> f64 {
    check_confidence(confidence);
    assert!(df > 0.0, "degrees of freedom must be positive, got {df}");
    let tail = 0.5 * (1.0 - confidence);
    let dist = StudentsT::new(0.0, 1.0, df).expect("df > 0 was checked");
    let mut t = dist.inverse_cdf(1.0 - tail);
    // Newton on log(tail), whose derivative is -pdf / tail; from AS 109's
    // start one or two steps reach the precision of the tail itself.
    for _ in 0..4 {
        let upper = t_upper_tail(t, df);
        let density = statrs::distribution::Continuous::pdf(&dist, t);
        if !(density > 0.0 && upper > 0.0) {
            break;
        }
        let step = upper * (upper / tail).ln() / density;
        t += step;
        if step.abs() <= 1e-15 * t.abs() {
            break;
        }
    }
    t
}
