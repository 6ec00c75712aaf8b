//! `regrasp-tr`, beyond the paper: A* prices the touch risk, so the first
//! approach goes where it is least likely to be stopped; once the belief
//! holds a touch, the goal is the one whose grasp most likely holds under
//! the belief (the scenario's capture model), one plan per iteration
//! (docs/information.md).

use super::spec::{CostTerm, GoalChoice, StrategySpec};
use crate::records::strategy_names::REGRASP_TR;

/// ReGrasp+TR.
pub const SPEC: StrategySpec = StrategySpec {
    name: REGRASP_TR,
    cost: CostTerm::TouchRisk,
    before_touch: GoalChoice::MostLikely,
    after_touch: GoalChoice::BestCapture { plans: 1 },
    max_iterations: None,
};
