//! Errors of the belief crate: bad input is reported, never a panic.

use palpate_kinematics::KinematicsError;
use thiserror::Error;

/// What can go wrong when building or updating a belief.
#[derive(Debug, Error)]
pub enum BeliefError {
    /// A belief needs at least one particle.
    #[error("a belief needs at least one particle, got none")]
    NoParticles,
    /// A particle pose has a NaN or infinite component.
    #[error("particle {index} has a non-finite pose")]
    NonFinitePose {
        /// Index of the offending particle.
        index: usize,
    },
    /// A log weight is NaN or `+inf`.
    #[error("log weight {index} is {value}, expected a finite number or -inf")]
    BadLogWeight {
        /// Index of the offending weight.
        index: usize,
        /// The value found.
        value: f64,
    },
    /// Every log weight is `-inf`: the set carries no probability mass.
    #[error("every log weight is -inf")]
    NoMass,
    /// The number of log weights differs from the number of poses.
    #[error("{poses} poses but {weights} log weights")]
    LengthMismatch {
        /// Number of poses.
        poses: usize,
        /// Number of log weights.
        weights: usize,
    },
    /// A parameter is out of its valid range.
    #[error("belief parameter `{field}` = {value} is invalid: {reason}")]
    BadParameter {
        /// The field name in `BeliefParams` (and the scenario's `[belief]` table).
        field: &'static str,
        /// The value found.
        value: f64,
        /// What the field must satisfy.
        reason: &'static str,
    },
    /// A contact report names a chain that is not one of the robot's
    /// contact chains.
    #[error("chain {chain} is not a contact chain (contact chains: {known:?})")]
    UnknownChain {
        /// The chain id found.
        chain: usize,
        /// The robot's contact chains.
        known: Vec<String>,
    },
    /// The evidence has no traversed configuration.
    #[error("the evidence has no traversed configuration")]
    NoConfigurations,
    /// A traversed configuration is invalid (wrong length, not finite).
    #[error("traversed configuration {index}: {source}")]
    Configuration {
        /// Index in `Evidence::traversed`.
        index: usize,
        /// What the kinematics said.
        source: KinematicsError,
    },
    /// The robot model failed (a chain or a collision mesh).
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
}
