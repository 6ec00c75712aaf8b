//! The exact null distribution of the signed-rank sum, by dynamic
//! programming over rank sums.
//!
//! Under the null each rank is equally likely to carry either sign, so `W+`
//! is the sum of a uniformly random subset of the ranks. Ranks are averages,
//! hence multiples of 1/2: doubling them makes every subset sum an integer,
//! and counting subsets per doubled sum is exact integer arithmetic.

/// Two-sided p-value `min(1, 2 min(P(W+ <= w), P(W+ >= w)))` of the observed
/// positive-rank sum `w_plus` among all `2^n` sign assignments of `ranks`.
///
/// Without ties this is scipy's exact `WilcoxonDistribution`; with ties it is
/// the complete sign-flip enumeration that scipy's permutation test does for
/// at most 13 observations (its comparisons' 1e-14 tolerance is moot here:
/// doubled sums are exact integers).
///
/// # Panics
/// If there are more than 63 ranks (the counts would overflow `u64`) or a
/// rank is not a positive multiple of 1/2.
pub(crate) fn two_sided_p(ranks: &[f64], w_plus: f64) -> f64 {
    assert!(
        ranks.len() < 64,
        "exact distribution for {} ranks",
        ranks.len()
    );
    let doubled: Vec<usize> = ranks
        .iter()
        .map(|&r| {
            let d = 2.0 * r;
            assert!(
                d >= 1.0 && d.fract() == 0.0,
                "rank {r} is not a multiple of 1/2"
            );
            d as usize
        })
        .collect();
    let total: usize = doubled.iter().sum();
    // counts[s] = number of subsets whose doubled sum is s.
    let mut counts = vec![0_u64; total + 1];
    counts[0] = 1;
    let mut reach = 0;
    for &r in &doubled {
        reach += r;
        // Descending, so each rank is used at most once per subset.
        for s in (r..=reach).rev() {
            counts[s] += counts[s - r];
        }
    }
    let observed = (2.0 * w_plus).round() as usize;
    let below: u64 = counts[..=observed].iter().sum();
    let above: u64 = counts[observed..].iter().sum();
    let all = 2.0_f64.powi(ranks.len() as i32);
    (2.0 * below.min(above) as f64 / all).min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The same p-value by listing all 2^n sign assignments.
    fn brute_force(ranks: &[f64], w_plus: f64) -> f64 {
        let sums: Vec<f64> = (0..1_u32 << ranks.len())
            .map(|mask| {
                ranks
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| mask >> i & 1 == 1)
                    .map(|(_, r)| r)
                    .sum()
            })
            .collect();
        let below = sums.iter().filter(|&&s| s <= w_plus).count();
        let above = sums.iter().filter(|&&s| s >= w_plus).count();
        (2.0 * below.min(above) as f64 / sums.len() as f64).min(1.0)
    }

    #[test]
    fn matches_enumeration_with_and_without_ties() {
        let untied: Vec<f64> = (1..=9).map(f64::from).collect();
        let tied = [1.5, 1.5, 3.0, 5.0, 5.0, 5.0, 7.5, 7.5, 9.0];
        for ranks in [&untied[..], &tied[..]] {
            let total: f64 = ranks.iter().sum();
            let mut w = 0.0;
            while w <= total {
                assert_eq!(two_sided_p(ranks, w), brute_force(ranks, w), "w+ = {w}");
                w += 0.5;
            }
        }
    }

    #[test]
    fn all_positive_is_the_smallest_p() {
        // n = 8, W+ = 36 = the maximum: 2 / 2^8.
        let ranks: Vec<f64> = (1..=8).map(f64::from).collect();
        assert_eq!(two_sided_p(&ranks, 36.0), 2.0 / 256.0);
    }
}
