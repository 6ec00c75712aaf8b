//! The one error type of the crate: every variant names the file and the
//! element (link, joint, mesh) at fault, so a message alone locates the bug.

use std::path::PathBuf;

/// Why a robot model could not be built or queried.
///
/// `file` is the URDF path, or `<string>` for a model built from text.
/// The type is `Clone` so a per-link collision error, resolved once, can be
/// handed out on every query.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KinematicsError {
    /// The URDF file could not be read.
    #[error("{file}: cannot read URDF: {reason}")]
    Io {
        /// The URDF file.
        file: String,
        /// What the file system said.
        reason: String,
    },
    /// The text is not well-formed XML or not a URDF urdf-rs understands.
    #[error("{file}: cannot parse URDF: {reason}")]
    Parse {
        /// The URDF file.
        file: String,
        /// What the parser said.
        reason: String,
    },
    /// An element the crate does not model, where ignoring it would give a
    /// wrong model (planar or floating joints, unexpanded xacro macros).
    #[error("{file}: unsupported <{element}>: {reason}")]
    Unsupported {
        /// The URDF file.
        file: String,
        /// The element, with its `name` attribute when it has one.
        element: String,
        /// Why it is not supported.
        reason: String,
    },
    /// A joint is malformed (zero axis, bad limits, unknown link, bad mimic).
    #[error("{file}: joint `{joint}`: {reason}")]
    Joint {
        /// The URDF file.
        file: String,
        /// The joint's name.
        joint: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A link is malformed, or the links do not form one tree.
    #[error("{file}: link `{link}`: {reason}")]
    Link {
        /// The URDF file.
        file: String,
        /// The link's name.
        link: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A link's collision mesh could not be resolved or loaded.
    #[error("{file}: link `{link}`: collision mesh `{mesh}`: {reason}")]
    Mesh {
        /// The URDF file.
        file: String,
        /// The link owning the mesh.
        link: String,
        /// The mesh file name as written in the URDF, or as resolved.
        mesh: PathBuf,
        /// What went wrong.
        reason: String,
    },
    /// No link of that name in the model.
    #[error("{file}: no link named `{link}`")]
    UnknownLink {
        /// The URDF file.
        file: String,
        /// The name asked for.
        link: String,
    },
    /// The scenario's robot parts (`[robot] palm`, `[[robot.chains]]`) do
    /// not fit the model.
    #[error("{file}: field `{field}`: {reason}")]
    Part {
        /// The URDF file.
        file: String,
        /// The scenario field, e.g. `robot.chains[2].tip`.
        field: String,
        /// What is wrong.
        reason: String,
    },
    /// A chain could not be formed (tip not below base, no joint matches).
    #[error("{file}: chain `{chain}`: {reason}")]
    Chain {
        /// The URDF file.
        file: String,
        /// The chain's name.
        chain: String,
        /// What is wrong.
        reason: String,
    },
    /// A vector has the wrong length (a configuration of another robot).
    #[error("{what}: expected {expected} values, got {actual}")]
    DimensionMismatch {
        /// Which vector.
        what: String,
        /// The length the model needs.
        expected: usize,
        /// The length given.
        actual: usize,
    },
    /// A value is NaN or infinite where a finite number is needed.
    #[error("{what}: value {index} is not finite ({value})")]
    NonFinite {
        /// Which vector or pose.
        what: String,
        /// The position of the bad value.
        index: usize,
        /// The bad value.
        value: f64,
    },
    /// An inverse-kinematics problem is malformed (not: unreachable, which
    /// is an outcome, not an error).
    #[error("IK problem: {reason}")]
    IkProblem {
        /// What is wrong with the problem.
        reason: String,
    },
    /// A trajectory is malformed.
    #[error("trajectory: {reason}")]
    Trajectory {
        /// What is wrong.
        reason: String,
    },
}

/// Checks that `values` has `expected` entries, all finite.
pub(crate) fn check_vector(
    what: &str,
    values: &[f64],
    expected: usize,
) -> Result<(), KinematicsError> {
    if values.len() != expected {
        return Err(KinematicsError::DimensionMismatch {
            what: what.to_owned(),
            expected,
            actual: values.len(),
        });
    }
    if let Some((index, &value)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(KinematicsError::NonFinite {
            what: what.to_owned(),
            index,
            value,
        });
    }
    Ok(())
}
