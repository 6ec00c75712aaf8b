//! Every function checked against scipy.stats values that
//! `tests/reference/make_reference.py` wrote into `tests/reference/reference.json`
//! (inputs included), so this test needs no Python.
//!
//! Tolerance: 1e-12 relative (the largest difference seen is ~5e-14, in the
//! t quantile, the accuracy of statrs' incomplete beta), plus 1e-15 absolute
//! for values that are zero only up to rounding (Wilson's lower end at 0/n is
//! `center - half_width` of two equal numbers in scipy).

use palpate_stats::equivalence::tost_paired;
use palpate_stats::paired::{
    PairedComparison, WilcoxonMethod, mcnemar_exact, sign_test, wilcoxon_signed_rank,
};
use palpate_stats::{mean, proportion};
use serde::Deserialize;

const REL: f64 = 1e-12;
const ABS: f64 = 1e-15;

#[derive(Deserialize)]
struct Reference {
    scipy_version: String,
    wilson: Vec<WilsonCase>,
    mean: Vec<MeanCase>,
    mcnemar: Vec<McNemarCase>,
    sign: Vec<SignCase>,
    wilcoxon: Vec<WilcoxonCase>,
    paired: Vec<PairedCase>,
    tost: Vec<TostCase>,
}

#[derive(Deserialize)]
struct TostCase {
    differences: Vec<f64>,
    margin: f64,
    alpha: f64,
    mean: f64,
    p_lower: f64,
    p_upper: f64,
    p_value: f64,
    lo: f64,
    hi: f64,
}

#[derive(Deserialize)]
struct WilsonCase {
    successes: u64,
    trials: u64,
    confidence: f64,
    lo: f64,
    hi: f64,
}

#[derive(Deserialize)]
struct MeanCase {
    values: Vec<f64>,
    confidence: f64,
    mean: f64,
    std_dev: f64,
    lo: f64,
    hi: f64,
}

#[derive(Deserialize)]
struct McNemarCase {
    b: u64,
    c: u64,
    p_value: f64,
}

#[derive(Deserialize)]
struct SignCase {
    differences: Vec<f64>,
    positive: u64,
    negative: u64,
    zeros: u64,
    p_value: f64,
}

#[derive(Deserialize)]
struct WilcoxonCase {
    differences: Vec<f64>,
    n: usize,
    w_plus: f64,
    w_minus: f64,
    statistic: f64,
    p_value: f64,
    method: String,
    abs_z: Option<f64>,
}

#[derive(Deserialize)]
struct PairedCase {
    a_success: Vec<bool>,
    b_success: Vec<bool>,
    a_iterations: Vec<f64>,
    b_iterations: Vec<f64>,
    both: u64,
    only_a: u64,
    only_b: u64,
    neither: u64,
    mcnemar_p: f64,
    mean_difference: f64,
    wilcoxon: WilcoxonCase,
    sign: SignCase,
}

fn reference() -> Reference {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/reference/reference.json"
    );
    let text = std::fs::read_to_string(path).expect("reference.json is committed");
    serde_json::from_str(&text).expect("reference.json parses")
}

#[track_caller]
fn close(actual: f64, expected: f64, what: &str) {
    let tolerance = REL * actual.abs().max(expected.abs()) + ABS;
    assert!(
        (actual - expected).abs() <= tolerance,
        "{what}: got {actual:e}, scipy {expected:e} (difference {:e})",
        (actual - expected).abs()
    );
}

#[test]
fn reference_was_made_with_scipy_1_17() {
    assert!(reference().scipy_version.starts_with("1.17."));
}

#[test]
fn wilson_matches_binomtest_proportion_ci() {
    let cases = reference().wilson;
    assert!(!cases.is_empty());
    for c in cases {
        let what = format!("wilson {}/{} at {}", c.successes, c.trials, c.confidence);
        let got = proportion::wilson_interval(c.successes, c.trials, c.confidence);
        close(got.lo, c.lo, &format!("{what} lo"));
        close(got.hi, c.hi, &format!("{what} hi"));
    }
}

#[test]
fn mean_interval_matches_ttest_1samp() {
    let cases = reference().mean;
    assert!(!cases.is_empty());
    for c in cases {
        let what = format!("mean of {} values at {}", c.values.len(), c.confidence);
        let got = mean::mean_interval(&c.values, c.confidence);
        assert_eq!(got.n, c.values.len());
        close(got.mean, c.mean, &format!("{what}: mean"));
        close(got.std_dev, c.std_dev, &format!("{what}: std_dev"));
        // The ends are mean -+ half-width; comparing the half-width keeps the
        // check relative to the quantity computed (the ends can sit near 0).
        close(
            got.hi - got.mean,
            c.hi - c.mean,
            &format!("{what}: upper half-width"),
        );
        close(
            got.mean - got.lo,
            c.mean - c.lo,
            &format!("{what}: lower half-width"),
        );
        close(got.lo, c.lo, &format!("{what}: lo"));
        close(got.hi, c.hi, &format!("{what}: hi"));
    }
}

#[test]
fn mcnemar_matches_binomtest() {
    let cases = reference().mcnemar;
    assert!(!cases.is_empty());
    for c in cases {
        close(
            mcnemar_exact(c.b, c.c),
            c.p_value,
            &format!("mcnemar b={} c={}", c.b, c.c),
        );
    }
}

fn check_sign(c: &SignCase) {
    let got = sign_test(&c.differences);
    let what = format!("sign test of {} differences", c.differences.len());
    assert_eq!(
        (got.positive, got.negative, got.zeros),
        (c.positive, c.negative, c.zeros),
        "{what}"
    );
    close(got.p_value, c.p_value, &what);
}

#[test]
fn sign_test_matches_binomtest() {
    let cases = reference().sign;
    assert!(!cases.is_empty());
    cases.iter().for_each(check_sign);
}

fn check_wilcoxon(c: &WilcoxonCase) {
    let got = wilcoxon_signed_rank(&c.differences);
    let what = format!(
        "wilcoxon of {} differences ({})",
        c.differences.len(),
        c.method
    );
    let method = match c.method.as_str() {
        "exact" => WilcoxonMethod::Exact,
        "exact_permutation" => WilcoxonMethod::ExactPermutation,
        "normal" => WilcoxonMethod::Normal,
        other => panic!("unknown method {other}"),
    };
    assert_eq!(got.method, method, "{what}");
    assert_eq!(got.n, c.n, "{what}");
    // Rank sums are multiples of 1/2: exact.
    assert_eq!(
        (got.w_plus, got.w_minus, got.statistic),
        (c.w_plus, c.w_minus, c.statistic)
    );
    match (got.z, c.abs_z) {
        (Some(z), Some(abs_z)) => close(z.abs(), abs_z, &format!("{what}: |z|")),
        (None, None) => {}
        (z, abs_z) => panic!("{what}: z {z:?}, scipy |z| {abs_z:?}"),
    }
    close(got.p_value, c.p_value, &format!("{what}: p"));
}

#[test]
fn wilcoxon_matches_scipy_auto_rule() {
    let cases = reference().wilcoxon;
    for method in ["exact", "exact_permutation", "normal"] {
        assert!(cases.iter().any(|c| c.method == method), "no {method} case");
    }
    cases.iter().for_each(check_wilcoxon);
}

#[test]
fn paired_comparison_matches_scipy_on_the_same_trials() {
    for c in reference().paired {
        let got = PairedComparison::new(
            &c.a_success,
            &c.b_success,
            &c.a_iterations,
            &c.b_iterations,
            2000,
            7,
        )
        .expect("equal lengths");
        let o = &got.outcomes;
        assert_eq!(
            (o.both, o.only_a, o.only_b, o.neither),
            (c.both, c.only_a, c.only_b, c.neither)
        );
        assert_eq!(got.trials, c.a_success.len());
        close(got.mcnemar_p, c.mcnemar_p, "paired mcnemar");
        let it = got.iterations.expect("some trials solved by both");
        assert_eq!(it.n as u64, c.both);
        close(
            it.mean_difference,
            c.mean_difference,
            "paired mean difference",
        );
        assert!(it.bootstrap.contains(it.mean_difference));
        check_wilcoxon(&c.wilcoxon);
        assert_eq!(it.wilcoxon, wilcoxon_signed_rank(&c.wilcoxon.differences));
        check_sign(&c.sign);
        assert_eq!(it.sign, sign_test(&c.sign.differences));
    }
}

#[test]
fn tost_matches_two_one_sided_ttest_1samp() {
    let cases = reference().tost;
    assert!(cases.len() >= 5);
    for c in &cases {
        let t = tost_paired(&c.differences, c.margin, c.alpha).expect("valid parameters");
        let what = format!("tost n={} margin={}", c.differences.len(), c.margin);
        close(t.mean_difference, c.mean, &what);
        close(t.p_lower, c.p_lower, &what);
        close(t.p_upper, c.p_upper, &what);
        close(t.p_value, c.p_value, &what);
        // The interval's ends are checked as its centre and half width: an
        // end near zero is the difference of two larger numbers, and its
        // own relative error says nothing of the t quantile's.
        close((t.hi - t.lo) / 2.0, (c.hi - c.lo) / 2.0, &what);
        close((t.hi + t.lo) / 2.0, (c.hi + c.lo) / 2.0, &what);
        assert_eq!(t.equivalent, c.p_value < c.alpha, "{what}");
    }
    // The cases include both decisions.
    assert!(cases.iter().any(|c| c.p_value < c.alpha));
    assert!(cases.iter().any(|c| c.p_value >= c.alpha));
}
