//! The strategies a program can run, by name: the shipped ones, one line
//! each, and any a program registers.

use super::spec::{GoalChoice, StrategySpec};
use super::{regrasp, regrasp_ig, regrasp_tr, single};
use crate::scenario::{Scenario, ScenarioError};

/// The strategies a program can run, by name.
#[derive(Debug, Clone)]
pub struct Registry {
    specs: Vec<StrategySpec>,
}

/// Why a strategy could not be registered.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum RegistryError {
    /// The name is taken.
    #[error("a strategy named `{0}` is already registered")]
    Duplicate(&'static str),
    /// A part's parameter is out of its domain.
    #[error("strategy `{name}`: {reason}")]
    Invalid {
        /// The strategy.
        name: &'static str,
        /// What is wrong.
        reason: &'static str,
    },
}

impl Registry {
    /// The shipped strategies, in the order of the table.
    #[must_use]
    pub fn shipped() -> Self {
        Self {
            specs: vec![
                single::SPEC,
                regrasp::SPEC,
                regrasp_ig::SPEC,
                regrasp_tr::SPEC,
            ],
        }
    }

    /// Adds `spec`.
    ///
    /// # Errors
    /// [`RegistryError`] when its name is taken or a part is invalid.
    pub fn register(&mut self, spec: StrategySpec) -> Result<(), RegistryError> {
        if self.get(spec.name).is_some() {
            return Err(RegistryError::Duplicate(spec.name));
        }
        let invalid = |reason| RegistryError::Invalid {
            name: spec.name,
            reason,
        };
        if spec.max_iterations == Some(0) {
            return Err(invalid("max_iterations is 0"));
        }
        if [spec.before_touch, spec.after_touch].contains(&GoalChoice::BestCapture { plans: 0 }) {
            return Err(invalid("a capture goal choice makes 0 plans"));
        }
        self.specs.push(spec);
        Ok(())
    }

    /// The strategy named `name`.
    #[must_use]
    pub fn get(&self, name: &str) -> Option<&StrategySpec> {
        self.specs.iter().find(|s| s.name == name)
    }

    /// Every registered name, in registration order.
    pub fn names(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.specs.iter().map(|s| s.name)
    }

    /// The scenario's `strategies`, in its order.
    ///
    /// # Errors
    /// A [`ScenarioError`] on the field `strategies` for a name that is not
    /// registered, and on `capture` when a strategy needs the capture model
    /// and the scenario has none.
    pub fn resolve(&self, scenario: &Scenario) -> Result<Vec<StrategySpec>, ScenarioError> {
        let path = scenario.source.as_path();
        scenario
            .strategies
            .iter()
            .map(|name| {
                let spec = self.get(name).ok_or_else(|| {
                    let known: Vec<&str> = self.names().collect();
                    ScenarioError::invalid(
                        path,
                        "strategies",
                        format!("no strategy `{name}` (known: {})", known.join(", ")),
                    )
                })?;
                if spec.uses_capture() && scenario.capture.is_none() {
                    return Err(ScenarioError::invalid(
                        path,
                        "capture",
                        format!(
                            "strategy `{name}` ranks goals by the capture model, and the \
                             scenario has no [capture] (docs/scenarios.md)"
                        ),
                    ));
                }
                Ok(*spec)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::records::strategy_names::DEFAULT_STRATEGIES;
    use crate::strategies::spec::GoalChoice;

    #[test]
    fn every_default_strategy_is_shipped() {
        let registry = Registry::shipped();
        for name in DEFAULT_STRATEGIES {
            assert!(registry.get(name).is_some(), "{name}");
        }
    }

    #[test]
    fn the_single_attempt_is_regrasps_first_iteration() {
        let registry = Registry::shipped();
        let single = registry.get("single").expect("shipped");
        let regrasp = registry.get("regrasp").expect("shipped");
        assert!(single.is_first_iteration_of(regrasp));
        assert!(!regrasp.is_first_iteration_of(single));
        let ig = registry.get("regrasp-ig").expect("shipped");
        assert!(!single.is_first_iteration_of(ig));
    }

    #[test]
    fn a_taken_name_or_a_zero_cap_is_refused() {
        let mut registry = Registry::shipped();
        assert_eq!(
            registry.register(regrasp::SPEC),
            Err(RegistryError::Duplicate("regrasp"))
        );
        let zero = StrategySpec {
            name: "never",
            max_iterations: Some(0),
            ..regrasp::SPEC
        };
        assert!(matches!(
            registry.register(zero),
            Err(RegistryError::Invalid { .. })
        ));
        let no_plans = StrategySpec {
            name: "no-plans",
            after_touch: GoalChoice::BestCapture { plans: 0 },
            ..regrasp::SPEC
        };
        assert!(registry.register(no_plans).is_err());
    }
}
