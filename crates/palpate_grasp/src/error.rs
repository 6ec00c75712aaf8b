//! The error of a quality evaluation.

use crate::hull::HullError;

/// Bad input to [`crate::evaluate`], or a failure of the hull construction.
///
/// Input errors name the field (and the contact index): fix the input. A
/// [`GraspError::Hull`] is a numerical failure of the hull construction on
/// valid input, never seen in the tests; treat the grasp as unevaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GraspError {
    /// A contact's point or normal is unusable.
    #[error("contacts[{index}].{field}: {problem}")]
    Contact {
        /// Index of the contact in the input slice.
        index: usize,
        /// `"point"` or `"normal"`.
        field: &'static str,
        /// What is wrong with it.
        problem: &'static str,
    },
    /// A quality parameter is out of range.
    #[error("{field} = {value}: {problem}")]
    Param {
        /// Name of the [`crate::QualityParams`] field.
        field: &'static str,
        /// Its value (the first non-finite coordinate for `center`).
        value: f64,
        /// What is wrong with it.
        problem: &'static str,
    },
    /// The 6-D hull construction failed numerically.
    #[error(transparent)]
    Hull(HullError),
}
