//! The closed interval `[lo, hi]` that every interval estimate returns.

use serde::{Deserialize, Serialize};

/// A closed interval `[lo, hi]`, `lo <= hi`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Interval {
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
}

impl Interval {
    /// Whether `x` lies in `[lo, hi]`.
    pub fn contains(&self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }
}
