//! Why the testbed could not be built or could not do what it was asked.

/// A testbed error. Each variant names the file, field or joint at fault.
#[derive(Debug, thiserror::Error)]
pub enum TestbedError {
    /// The robot model cannot be built into bodies (a link's collision
    /// geometry fails to load or to become a parry shape).
    #[error("robot: {0}")]
    Robot(#[from] palpate_kinematics::KinematicsError),
    /// A parameter or input value is out of its domain.
    #[error("invalid `{field}`: {reason}")]
    InvalidInput {
        /// The parameter or argument name.
        field: String,
        /// What is wrong.
        reason: String,
    },
    /// The object mesh cannot be used as a collider.
    #[error("object mesh: {reason}")]
    ObjectMesh {
        /// What parry or the mesh check said.
        reason: String,
    },
}

impl TestbedError {
    /// Shorthand for [`TestbedError::InvalidInput`].
    pub(crate) fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::InvalidInput {
            field: field.into(),
            reason: reason.into(),
        }
    }
}
