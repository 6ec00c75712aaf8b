//! The figures' words: a panel's title saying what its iteration did, and
//! a scenario's name as titles show it.

use crate::records::IterationOutcome;
use crate::trace::IterationTrace;

/// The file name of a scenario's path, so that a title does not depend on
/// the directory the run was started in.
pub(crate) fn scenario_name(path: &str) -> &str {
    path.rsplit(['/', '\\']).next().unwrap_or(path)
}

/// What an iteration did, in a few words: which chains touched (and
/// whether the table did), or the grasp and its quality, or why nothing
/// moved.
fn what_happened(outcome: &IterationOutcome) -> String {
    match outcome {
        IterationOutcome::ContactOnApproach {
            object_chains,
            environment,
        } => match (object_chains.is_empty(), environment) {
            (false, false) => format!("{} touched", object_chains.join(", ")),
            (false, true) => format!("{} and the table touched", object_chains.join(", ")),
            (true, true) => "the table touched".into(),
            (true, false) => "stopped, nothing touched".into(),
        },
        IterationOutcome::Grasped {
            force_closure,
            quality,
            success,
            ..
        } => match (success, force_closure) {
            (true, _) => format!("grasped, quality {quality:.3}"),
            (false, true) => format!("grasp too weak, quality {quality:.3}"),
            (false, false) => "grasp without force closure".into(),
        },
        IterationOutcome::NoPlan => "no plan".into(),
        IterationOutcome::Failed(f) => format!("failed ({:?})", f.step).to_lowercase(),
    }
}

/// The title of the panel of `strategy`'s iteration `iteration` (1-based):
/// what happened and the goal's error at the centroid, as far as the trace
/// says (traces written before they held the outcome give the number only).
#[must_use]
pub fn iteration_title(strategy: &str, iteration: usize, it: &IterationTrace) -> String {
    let mut title = format!("{strategy} {iteration}");
    if let Some(outcome) = &it.outcome {
        title.push_str(": ");
        title.push_str(&what_happened(outcome));
    }
    if let Some(error) = it.goal_error {
        title.push_str(&format!("; goal error {:.1} cm", 100.0 * error.linear_m));
    }
    title
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::records::{Failure, TrialStep};

    #[test]
    fn outcomes_read_as_what_happened() {
        let contact = |chains: &[&str], environment| IterationOutcome::ContactOnApproach {
            object_chains: chains.iter().map(|c| (*c).to_owned()).collect(),
            environment,
        };
        assert_eq!(
            what_happened(&contact(&["middle"], false)),
            "middle touched"
        );
        assert_eq!(
            what_happened(&contact(&["index", "ring"], true)),
            "index, ring and the table touched"
        );
        assert_eq!(what_happened(&contact(&[], true)), "the table touched");
        let grasp = |success, force_closure| IterationOutcome::Grasped {
            force_closure,
            quality: 0.031_7,
            success,
            object_chains: Vec::new(),
        };
        assert_eq!(what_happened(&grasp(true, true)), "grasped, quality 0.032");
        assert_eq!(
            what_happened(&grasp(false, true)),
            "grasp too weak, quality 0.032"
        );
        assert_eq!(
            what_happened(&grasp(false, false)),
            "grasp without force closure"
        );
        assert_eq!(what_happened(&IterationOutcome::NoPlan), "no plan");
        let failed = IterationOutcome::Failed(Failure {
            step: TrialStep::Testbed,
            detail: "x".into(),
        });
        assert_eq!(what_happened(&failed), "failed (testbed)");
    }

    #[test]
    fn a_scenario_is_named_by_its_file() {
        assert_eq!(scenario_name("/a/b/justin_mug.toml"), "justin_mug.toml");
        assert_eq!(scenario_name("justin_mug.toml"), "justin_mug.toml");
    }
}
