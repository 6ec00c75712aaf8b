//! Errors of the paired comparison.

use thiserror::Error;

/// Why a [`crate::paired::PairedComparison`] could not be built.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum StatsError {
    /// A per-trial slice does not have one entry per trial.
    #[error("{name} has {found} entries, but a_success has {expected} (one per trial)")]
    LengthMismatch {
        /// Which argument.
        name: &'static str,
        /// `a_success.len()`, the number of trials.
        expected: usize,
        /// Its length.
        found: usize,
    },
}
