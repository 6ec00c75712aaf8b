//! Success rate per bin of a continuous covariate (e.g. initial pose error),
//! each with its Wilson interval.

use serde::{Deserialize, Serialize};

use crate::interval::Interval;
use crate::proportion::wilson_with_z;
use crate::quantile::{check_confidence, normal_critical};

/// One bin of [`binned_rate`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Bin {
    /// Lower edge (included).
    pub lo: f64,
    /// Upper edge (excluded, except in the last bin).
    pub hi: f64,
    /// Successful points in the bin.
    pub successes: u64,
    /// Points in the bin.
    pub trials: u64,
    /// Wilson interval of the bin's success rate ([0, 1] when empty).
    pub interval: Interval,
}

/// Counts `(x, success)` points into the bins between consecutive `edges`
/// and gives each bin's success count and Wilson interval at `confidence`.
///
/// Bins are half-open `[lo, hi)` except the last, `[lo, hi]`, so the full
/// range is covered once; points outside it (or with NaN `x`) are not
/// counted. Fewer than two edges give no bins.
///
/// # Panics
/// If `edges` is not strictly increasing or `confidence` is not in (0, 1).
pub fn binned_rate(points: &[(f64, bool)], edges: &[f64], confidence: f64) -> Vec<Bin> {
    check_confidence(confidence);
    assert!(
        edges.windows(2).all(|w| w[0] < w[1]),
        "bin edges must be strictly increasing: {edges:?}"
    );
    // One critical value for every bin.
    let z = normal_critical(confidence);
    let bins = edges.len().saturating_sub(1);
    let mut counts = vec![(0_u64, 0_u64); bins];
    for &(x, success) in points {
        if let Some(i) = bin_index(edges, x) {
            counts[i].0 += u64::from(success);
            counts[i].1 += 1;
        }
    }
    edges
        .windows(2)
        .zip(counts)
        .map(|(w, (successes, trials))| Bin {
            lo: w[0],
            hi: w[1],
            successes,
            trials,
            interval: wilson_with_z(successes, trials, z),
        })
        .collect()
}

/// The bin of `x` among increasing `edges`, if any.
fn bin_index(edges: &[f64], x: f64) -> Option<usize> {
    let (&first, &last) = (edges.first()?, edges.last()?);
    if !(first <= x && x <= last) || edges.len() < 2 {
        return None;
    }
    // Number of edges <= x, minus one; x == last falls into the last bin.
    let above = edges.partition_point(|&e| e <= x);
    Some((above - 1).min(edges.len() - 2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bin_index_is_half_open_except_the_last() {
        let edges = [0.0, 1.0, 2.0];
        assert_eq!(bin_index(&edges, 0.0), Some(0));
        assert_eq!(bin_index(&edges, 0.999), Some(0));
        assert_eq!(bin_index(&edges, 1.0), Some(1));
        assert_eq!(bin_index(&edges, 2.0), Some(1));
        assert_eq!(bin_index(&edges, 2.001), None);
        assert_eq!(bin_index(&edges, -0.1), None);
        assert_eq!(bin_index(&edges, f64::NAN), None);
        assert_eq!(bin_index(&[1.0], 1.0), None);
    }
}
