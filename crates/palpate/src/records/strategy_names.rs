//! The names strategies go by in scenarios, records and tables: what a
//! report needs to know of a strategy without the strategies themselves
//! (`crate::strategies` builds each from its parts under one of these
//! names).

/// The single open-loop attempt: ReGrasp capped at one iteration.
pub const SINGLE: &str = "single";
/// Re-planning with the plain cost (eq. 5).
pub const REGRASP: &str = "regrasp";
/// Re-planning with the paper's information-gain cost (eqs. 6-7).
pub const REGRASP_IG: &str = "regrasp-ig";
/// Beyond the paper: re-planning with the touch-risk cost.
pub const REGRASP_TR: &str = "regrasp-tr";

/// What a scenario without `strategies` runs: the paper's three and the
/// recommended strategy beyond it, in the order of the table.
pub const DEFAULT_STRATEGIES: [&str; 4] = [SINGLE, REGRASP, REGRASP_IG, REGRASP_TR];

/// The shipped names with their heading in the summary (the paper's Table I
/// names) and in the per-trial table (at most 7 characters).
const LABELS: [(&str, &str, &str); 4] = [
    (SINGLE, "single", "single"),
    (REGRASP, "ReGrasp", "ReGrasp"),
    (REGRASP_IG, "ReGrasp+IG", "ReG+IG"),
    (REGRASP_TR, "ReGrasp+TR", "ReG+TR"),
];

/// The heading of strategy `name` in the summary: the paper's name for its
/// strategies, the name itself for any other.
#[must_use]
pub fn label(name: &str) -> &str {
    LABELS
        .iter()
        .find(|(n, _, _)| *n == name)
        .map_or(name, |(_, label, _)| label)
}

/// The heading of strategy `name` in the per-trial table.
#[must_use]
pub fn short_label(name: &str) -> &str {
    LABELS
        .iter()
        .find(|(n, _, _)| *n == name)
        .map_or(name, |(_, _, short)| short)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_default_strategy_has_a_label_of_at_most_seven_characters() {
        for name in DEFAULT_STRATEGIES {
            assert_ne!(label(name), "", "{name}");
            assert!(short_label(name).len() <= 7, "{name}");
        }
    }

    #[test]
    fn an_unknown_name_is_its_own_label() {
        assert_eq!(label("my-strategy"), "my-strategy");
        assert_eq!(short_label("my-strategy"), "my-strategy");
    }
}
