//! `regrasp-ig`: the paper's ReGrasp+IG, ReGrasp with the information-gain
//! cost of eqs. (6)-(7).

use super::spec::{CostTerm, GoalChoice, StrategySpec};
use crate::records::strategy_names::REGRASP_IG;

/// ReGrasp+IG.
pub const SPEC: StrategySpec = StrategySpec {
    name: REGRASP_IG,
    cost: CostTerm::InformationGain,
    before_touch: GoalChoice::MostLikely,
    after_touch: GoalChoice::MostLikely,
    max_iterations: None,
};
