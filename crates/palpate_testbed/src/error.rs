//! Why the testbed could not be built or could not do what it was asked.

use std::path::PathBuf;

/// A testbed error. Each variant names the file, field or joint at fault.
#[derive(Debug, thiserror::Error)]
pub enum TestbedError {
    /// The URDF could not be read or parsed.
    #[error("{path}: cannot read URDF: {reason}")]
    Urdf {
        /// The URDF file.
        path: PathBuf,
        /// What urdf-rs said.
        reason: String,
    },
    /// The URDF parsed but describes something the testbed cannot simulate.
    #[error("{path}: {field}: {reason}")]
    UrdfField {
        /// The URDF file.
        path: PathBuf,
        /// The element at fault (link, joint, attribute).
        field: String,
        /// What is wrong.
        reason: String,
    },
    /// The URDF and the kinematic model disagree.
    #[error("{path}: the URDF and the kinematic model disagree: {reason}")]
    ModelMismatch {
        /// The URDF file.
        path: PathBuf,
        /// The first disagreement found.
        reason: String,
    },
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
