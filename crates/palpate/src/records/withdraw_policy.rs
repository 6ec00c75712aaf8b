//! Where the robot goes after an unexpected observation: the scenario's
//! `withdraw` and the records' `withdrawal.policy` name it alike.

use serde::{Deserialize, Serialize};

/// Where the robot goes after an unexpected observation, before it plans
/// again (docs/information.md, "Withdraw policies"). Either way the motion
/// is executed on the testbed back along the approach it came by.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum WithdrawPolicy {
    /// The robot is set back onto the start configuration without moving
    /// there (the testbed's clock does not advance), and the next reach is
    /// planned from the start: how the studies in docs/results.md were run,
    /// kept as the default so that they stay reproducible.
    #[default]
    Teleport,
    /// The paper's, executed: all the way back to the start configuration
    /// along the way the robot came, and the next reach is planned from the
    /// start.
    Start,
    /// Back along the last `RETREAT_FRACTION` (`crate::withdraw`) of the
    /// approach's executed time only, and the next reach is planned from
    /// where the robot then is.
    Retreat,
    /// After a failed grasp the hand re-opens and the robot stays at the
    /// pre-grasp; when the updated `p1` moved less than the scenario's
    /// `retarget_within_m` (the pre-grasp cage's clearance) the next reach
    /// is planned from there, otherwise (or when nothing can be planned
    /// from there) the robot withdraws as under `start` first. After a touch
    /// on the approach it withdraws as under `start`: a reach planned from a
    /// configuration in contact would trip the guard at once.
    Retarget,
}

impl WithdrawPolicy {
    /// The name in the scenario file and the records.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Teleport => "teleport",
            Self::Start => "start",
            Self::Retreat => "retreat",
            Self::Retarget => "retarget",
        }
    }
}
