//! One attempt at the grasp: the reach executed with the torque guards on
//! and, when it arrives, the hand closed. The trial loop and the nominal
//! quality both attempt through [`attempt`], so the two cannot drift apart.

use palpate_geometry::math::Real;
use palpate_kinematics::JointTrajectory;
use palpate_testbed::{ExecutionReport, GraspReport, Testbed, TestbedError};

/// What an attempt did.
#[derive(Debug, Clone)]
pub enum Attempt {
    /// A guard stopped the reach: the hand was not closed.
    Stopped(ExecutionReport),
    /// The reach arrived and the hand closed.
    Closed {
        /// The reach.
        approach: ExecutionReport,
        /// The closure and its quality.
        grasp: GraspReport,
    },
}

impl Attempt {
    /// The reach, stopped or completed.
    #[must_use]
    pub fn approach(&self) -> &ExecutionReport {
        match self {
            Self::Stopped(approach) | Self::Closed { approach, .. } => approach,
        }
    }
}

/// Which step of an attempt the testbed refused.
#[derive(Debug, thiserror::Error)]
pub enum AttemptError {
    /// Executing the reach.
    #[error("execute: {0}")]
    Execute(#[source] TestbedError),
    /// Closing the hand, after the reach arrived.
    #[error("grasp: {source}")]
    Grasp {
        /// The reach, which completed.
        approach: Box<ExecutionReport>,
        /// What the testbed said.
        #[source]
        source: TestbedError,
    },
}

/// Executes `trajectory` on `testbed` with the guards on and, when it
/// completes, closes the hand toward `grasp` (`(q index, value)` pairs).
///
/// # Errors
/// [`AttemptError`] naming the step the testbed refused (a trajectory that
/// does not start at the robot, a non-finite target).
pub fn attempt(
    testbed: &mut Testbed,
    trajectory: &JointTrajectory,
    grasp: &[(usize, Real)],
) -> Result<Attempt, AttemptError> {
    let approach = testbed.execute(trajectory).map_err(AttemptError::Execute)?;
    if !approach.completed {
        return Ok(Attempt::Stopped(approach));
    }
    match testbed.close_hand(grasp) {
        Ok(grasp) => Ok(Attempt::Closed { approach, grasp }),
        Err(source) => Err(AttemptError::Grasp {
            approach: Box::new(approach),
            source,
        }),
    }
}
