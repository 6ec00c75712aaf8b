//! `single`: the paper's single attempt, an open-loop reach to the grasp at
//! the most likely pose with no re-planning: ReGrasp capped at one
//! iteration.

use super::spec::{CostTerm, GoalChoice, StrategySpec};
use crate::records::strategy_names::SINGLE;

/// The single attempt.
pub const SPEC: StrategySpec = StrategySpec {
    name: SINGLE,
    cost: CostTerm::Plain,
    before_touch: GoalChoice::MostLikely,
    after_touch: GoalChoice::MostLikely,
    max_iterations: Some(1),
};
