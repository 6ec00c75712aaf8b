//! The exact two-sided binomial test at probability 1/2, the kernel of the
//! McNemar and sign tests.

/// Two-sided p-value of `k` successes in `n` trials under `p = 1/2`, as
/// `scipy.stats.binomtest(k, n, 0.5).pvalue`; `n = 0` gives 1.
///
/// At 1/2 the distribution is symmetric, so scipy's "sum of all outcomes no
/// more likely than the observed one" is `2 P(X <= min(k, n - k))`, capped
/// at 1 (exactly 1 when `k = n / 2`).
///
/// # Panics
/// If `k > n`.
pub(crate) fn two_sided_half(k: u64, n: u64) -> f64 {
    assert!(k <= n, "{k} successes out of {n} trials");
    let m = k.min(n - k);
    if 2 * m >= n.saturating_sub(1) {
        // The observed count is (one of) the most likely: p-value 1.
        return 1.0;
    }
    (2.0 * lower_tail(m, n)).min(1.0)
}

/// `P(X <= m)` for `X ~ Binomial(n, 1/2)`, `m < n / 2`.
fn lower_tail(m: u64, n: u64) -> f64 {
    // log pmf(m) = log C(n, m) - n log 2, with log C(n, m) summed term by
    // term: the rounding grows like sqrt(m) ulps of log(n), far below the
    // absolute error of a log-gamma of n (hundreds of ulps of n log n).
    let log_choose: f64 = (0..m).map(|i| ((n - i) as f64 / (i + 1) as f64).ln()).sum();
    let log_pmf = log_choose - n as f64 * std::f64::consts::LN_2;
    // The tail relative to pmf(m): pmf(j - 1) / pmf(j) = j / (n - j + 1),
    // below 1 for j <= m < n / 2, so the terms shrink geometrically.
    let mut term = 1.0_f64;
    let mut sum = 1.0_f64;
    for j in (1..=m).rev() {
        term *= j as f64 / (n - j + 1) as f64;
        sum += term;
        if term < f64::EPSILON * 1e-3 * sum {
            break;
        }
    }
    log_pmf.exp() * sum
}
