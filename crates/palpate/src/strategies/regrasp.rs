//! `regrasp`: the paper's ReGrasp, re-planning towards the updated most
//! likely pose with the plain cost of eq. (5) after every unexpected
//! observation.

use super::spec::{CostTerm, GoalChoice, StrategySpec};
use crate::records::strategy_names::REGRASP;

/// ReGrasp.
pub const SPEC: StrategySpec = StrategySpec {
    name: REGRASP,
    cost: CostTerm::Plain,
    before_touch: GoalChoice::MostLikely,
    after_touch: GoalChoice::MostLikely,
    max_iterations: None,
};
