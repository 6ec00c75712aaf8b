//! Why an observation model could not be built: a typed error naming the
//! offending parameter or sensor.

use palpate_geometry::math::Real;

/// Errors of `palpate_observation`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ObservationError {
    /// A numeric parameter is out of its range (or NaN).
    #[error("observation parameter {field} = {value}: {reason}")]
    InvalidParameter {
        /// The field of `ObservationParams`, e.g. `eta`.
        field: &'static str,
        /// The value given.
        value: Real,
        /// The range it must lie in.
        reason: &'static str,
    },
    /// The sensor list is empty or names a sensor twice.
    #[error("observation sensors: {reason}")]
    InvalidSensors {
        /// What is wrong with the list.
        reason: String,
    },
    /// A sensor's link does not exist in the robot model.
    #[error("observation sensor {sensor}: link {link} is not in robot model {model}")]
    UnknownLink {
        /// The sensor's name.
        sensor: String,
        /// The link it names.
        link: String,
        /// The robot model's source (file).
        model: String,
    },
}
