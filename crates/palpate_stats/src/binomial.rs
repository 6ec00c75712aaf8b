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
    // pmf(m) = C(n, m) 2^-n, with C(n, m) built as a product of the ratios
    // (n - i) / (i + 1): each step rounds once, so the error grows like
    // sqrt(m) ulps, where log-space (log C - n log 2, two numbers of size
    // n) would lose ~n ulps to cancellation. Powers of two are kept apart
    // so nothing overflows, and applied exactly at the end.
    let mut choose = 1.0_f64;
    let mut exponent: i64 = 0;
    for i in 0..m {
        choose *= (n - i) as f64 / (i + 1) as f64;
        if choose > 2.0_f64.powi(512) {
            choose *= 2.0_f64.powi(-512);
            exponent += 512;
        }
    }
    let pmf = scale_by_power_of_two(choose, exponent - n as i64);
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
    pmf * sum
}

/// `x 2^e`, exactly unless the result is subnormal; 0 when it underflows
/// (as scipy's p-value does).
fn scale_by_power_of_two(x: f64, e: i64) -> f64 {
    libm::scalbn(x, e.clamp(i32::MIN as i64, i32::MAX as i64) as i32)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `P(X <= m)` by summing exact integer binomial coefficients (n <= 60).
    fn exact_lower_tail(m: u64, n: u64) -> f64 {
        let mut choose = 1_u128;
        let mut sum = 0_u128;
        for i in 0..=m {
            sum += choose;
            choose = choose * (n - i) as u128 / (i + 1) as u128;
        }
        sum as f64 / 2.0_f64.powi(n as i32)
    }

    #[test]
    fn small_cases_by_hand() {
        assert_eq!(two_sided_half(0, 0), 1.0);
        assert_eq!(two_sided_half(0, 1), 1.0);
        assert_eq!(two_sided_half(0, 2), 0.5);
        assert_eq!(two_sided_half(3, 3), 0.25);
        assert_eq!(two_sided_half(2, 4), 1.0);
        assert_eq!(two_sided_half(2, 5), 1.0);
        // P(X <= 1) for n = 10 is 11 / 1024.
        assert_eq!(two_sided_half(1, 10), 22.0 / 1024.0);
    }

    #[test]
    fn tail_matches_integer_arithmetic() {
        for n in 1..=60_u64 {
            for m in 0..n.div_ceil(2) {
                if 2 * m >= n - 1 {
                    continue;
                }
                let (got, exact) = (lower_tail(m, n), exact_lower_tail(m, n));
                assert!(
                    (got - exact).abs() <= 1e-14 * exact,
                    "m={m} n={n}: {got} vs {exact}"
                );
            }
        }
    }

    #[test]
    fn far_tail_underflows_to_zero_without_overflow() {
        assert_eq!(two_sided_half(0, 5000), 0.0);
        let p = two_sided_half(2000, 5000);
        assert!(p > 0.0 && p < 1e-40, "{p}");
    }
}
