//! The parts a strategy is made of ([`CostTerm`], [`GoalChoice`]) and the
//! strategy itself ([`StrategySpec`]).

/// The cost a strategy's reaches are planned with (the A* edge cost of
/// eqs. 5-6).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CostTerm {
    /// The plain cost of eq. (5).
    Plain,
    /// The paper's information-gain cost: J of eq. (7) scales each edge
    /// (eq. 6).
    InformationGain,
    /// Beyond the paper: eq. (5) plus the touch risk, the probability over
    /// a draw from the belief that the robot newly touches the object on
    /// the edge, priced at the scenario's `touch_risk.metres_per_touch`
    /// (docs/information.md).
    TouchRisk,
}

/// How a strategy chooses the object pose it plans its grasp at.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GoalChoice {
    /// The paper's: the grasp at `p1`, the belief's density maximum; when
    /// it cannot be reached, the next hypotheses in turn.
    MostLikely,
    /// The goals of a pool (the hypotheses, then draws from the belief)
    /// ranked by the probability that the grasp there holds under the
    /// belief (the scenario's `[capture]` model); plans to the best
    /// `plans` that can be planned to and executes the one of highest
    /// expected success (no touch on the approach, and the grasp holds).
    BestCapture {
        /// Plans made per iteration (at least 1).
        plans: usize,
    },
}

/// A strategy: its name and its parts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StrategySpec {
    /// The name in scenarios, records and on the command line.
    pub name: &'static str,
    /// The cost its reaches are planned with.
    pub cost: CostTerm,
    /// The goal choice while the belief holds no tactile observation.
    pub before_touch: GoalChoice,
    /// The goal choice once it holds one.
    pub after_touch: GoalChoice,
    /// At most this many iterations; `None`: the scenario's
    /// `max_iterations`.
    pub max_iterations: Option<usize>,
}

impl StrategySpec {
    /// The goal choice of an iteration, `touched` when the belief holds a
    /// tactile observation.
    #[must_use]
    pub fn goal_choice(&self, touched: bool) -> GoalChoice {
        if touched {
            self.after_touch
        } else {
            self.before_touch
        }
    }

    /// Its iteration cap under a scenario allowing `scenario_max`.
    #[must_use]
    pub fn iteration_cap(&self, scenario_max: usize) -> usize {
        self.max_iterations
            .map_or(scenario_max, |m| m.min(scenario_max))
    }

    /// True when it is `other` stopped after one iteration: the same
    /// parts, so its run is `other`'s first iteration (the single attempt
    /// is ReGrasp's), and a trial running both runs it once.
    #[must_use]
    pub fn is_first_iteration_of(&self, other: &Self) -> bool {
        self.max_iterations == Some(1)
            && other.max_iterations != Some(1)
            && self.cost == other.cost
            && self.before_touch == other.before_touch
    }

    /// True when a goal choice of it reads the scenario's capture model.
    pub(super) fn uses_capture(&self) -> bool {
        [self.before_touch, self.after_touch]
            .iter()
            .any(|c| matches!(c, GoalChoice::BestCapture { .. }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PLAIN: StrategySpec = StrategySpec {
        name: "plain",
        cost: CostTerm::Plain,
        before_touch: GoalChoice::MostLikely,
        after_touch: GoalChoice::MostLikely,
        max_iterations: None,
    };

    #[test]
    fn a_strategy_capped_at_one_iteration_is_the_first_of_one_with_its_parts() {
        let once = StrategySpec {
            name: "once",
            max_iterations: Some(1),
            ..PLAIN
        };
        assert!(once.is_first_iteration_of(&PLAIN));
        assert!(!PLAIN.is_first_iteration_of(&once));
        let ig = StrategySpec {
            name: "ig",
            cost: CostTerm::InformationGain,
            ..PLAIN
        };
        assert!(!once.is_first_iteration_of(&ig));
        // The first iteration never uses the after-touch choice.
        let capture_later = StrategySpec {
            name: "capture-later",
            after_touch: GoalChoice::BestCapture { plans: 1 },
            ..PLAIN
        };
        assert!(once.is_first_iteration_of(&capture_later));
    }

    #[test]
    fn the_cap_is_the_smaller_of_the_strategys_and_the_scenarios() {
        let once = StrategySpec {
            max_iterations: Some(1),
            ..PLAIN
        };
        assert_eq!(once.iteration_cap(10), 1);
        assert_eq!(PLAIN.iteration_cap(10), 10);
    }

    #[test]
    fn the_goal_choice_follows_the_touch() {
        let tr = StrategySpec {
            after_touch: GoalChoice::BestCapture { plans: 1 },
            ..PLAIN
        };
        assert_eq!(tr.goal_choice(false), GoalChoice::MostLikely);
        assert_eq!(tr.goal_choice(true), GoalChoice::BestCapture { plans: 1 });
        assert!(tr.uses_capture() && !PLAIN.uses_capture());
    }
}
