//! McNemar's exact test for paired success/failure outcomes.

use crate::binomial::two_sided_half;

/// Two-sided exact McNemar p-value from the discordant pairs: `b` trials
/// where only the first strategy succeeded, `c` where only the second did.
///
/// Under the null of equal success rates each discordant pair is a fair
/// coin, so this is the binomial test of `b` in `b + c` at 1/2, as
/// `scipy.stats.binomtest(b, b + c, 0.5).pvalue`. Concordant pairs carry no
/// information about the difference and do not enter. `b + c = 0` gives 1.
pub fn mcnemar_exact(b: u64, c: u64) -> f64 {
    two_sided_half(b, b + c)
}
