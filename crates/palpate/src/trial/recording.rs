//! Small conversions from what the testbed and the planner report into
//! the record's fields, and the timing and failure helpers of the loop.

use std::time::Instant;

use palpate_geometry::math::Real;
use palpate_kinematics::{ChainId, RobotParts};
use palpate_testbed::ExecutionReport;

use crate::records::{
    Failure, IterationOutcome, IterationRecord, IterationScoring, IterationTiming, TrialStep,
};

/// A failure of `step` with the detail it is given.
pub fn failure(step: TrialStep) -> impl Fn(String) -> Failure {
    move |detail| Failure { step, detail }
}

/// The text of a caught panic's payload.
pub fn panic_detail(payload: &(dyn std::any::Any + Send)) -> String {
    let text = payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".into());
    format!("panic: {text}")
}

/// What `work` returns and its wall-clock seconds (the records' timings).
pub fn timed<T>(work: impl FnOnce() -> T) -> (T, f64) {
    let started = Instant::now();
    let value = work();
    (value, started.elapsed().as_secs_f64())
}

/// An iteration that failed before doing anything else.
pub fn failed_iteration(failure: Failure) -> IterationRecord {
    IterationRecord {
        goal_hypothesis: None,
        refusals: Vec::new(),
        candidates: Vec::new(),
        plan_secs: 0.0,
        timing: IterationTiming::default(),
        plan: None,
        outcome: IterationOutcome::Failed(failure),
        contacts: Vec::new(),
        update: None,
        withdrawal: None,
        tracking: None,
        retarget: None,
        scoring: IterationScoring::default(),
    }
}

/// The chains among `contacts` that touched the object, each once, in the
/// order of their names (the order records list them in).
pub fn chains_with_object(
    parts: &RobotParts,
    contacts: impl Iterator<Item = (ChainId, bool)>,
) -> Vec<ChainId> {
    let mut chains: Vec<ChainId> = contacts
        .filter(|(_, with_object)| *with_object)
        .map(|(chain, _)| chain)
        .collect();
    chains.sort_by(|a, b| parts.name(*a).cmp(parts.name(*b)));
    chains.dedup();
    chains
}

/// The names of `chains`, for a record.
pub fn chain_names(parts: &RobotParts, chains: &[ChainId]) -> Vec<String> {
    chains.iter().map(|&c| parts.name(c).to_owned()).collect()
}

/// The configurations an execution reached, in order.
pub fn traversed_configurations(report: &ExecutionReport) -> Vec<Vec<Real>> {
    report.traversed.iter().map(|(_, q)| q.clone()).collect()
}

/// Joint-space length of a piecewise-straight path.
pub fn path_length(path: &[Vec<Real>]) -> Real {
    path.windows(2)
        .map(|w| {
            w[0].iter()
                .zip(&w[1])
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<Real>()
                .sqrt()
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_path_is_as_long_as_its_segments() {
        let path = vec![vec![0.0, 0.0], vec![3.0, 4.0], vec![3.0, 5.0]];
        assert!((path_length(&path) - 6.0).abs() < 1e-12);
        assert_eq!(path_length(&path[..1]), 0.0);
    }

    #[test]
    fn a_panic_says_its_message() {
        let caught = std::panic::catch_unwind(|| panic!("boom {}", 1)).unwrap_err();
        assert_eq!(panic_detail(caught.as_ref()), "panic: boom 1");
        let caught = std::panic::catch_unwind(|| std::panic::panic_any(7_u8)).unwrap_err();
        assert_eq!(panic_detail(caught.as_ref()), "panic: (no message)");
    }

    #[test]
    fn a_failed_iteration_says_only_its_failure() {
        let record = failed_iteration(failure(TrialStep::Plan)("no planner".into()));
        assert_eq!(
            record.outcome,
            IterationOutcome::Failed(Failure {
                step: TrialStep::Plan,
                detail: "no planner".into()
            })
        );
        assert!(record.plan.is_none() && record.contacts.is_empty());
    }
}
