//! The typed record of one trial: its setup, and for each strategy every
//! iteration with its outcome, the contacts, the plan and, marked as scoring
//! only, what the truth says about the goal and the belief.
//!
//! Outcomes are serde-tagged enums (`"kind": "..."`), so a reader matches
//! on a tag rather than on text; free text appears only where a lower crate
//! explains a failure in words (`detail`). The schema is versioned by
//! [`super::SCHEMA_VERSION`] and described in `docs/records.md`.

use serde::{Deserialize, Serialize};

/// An error between an estimated and the true object pose.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseError {
    /// Distance between the estimated and true object centres (m).
    pub linear_m: f64,
    /// `1 - |<q_est, q_true>|` of the unit quaternions.
    pub angular: f64,
}

/// The step of a trial where something failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TrialStep {
    /// Building the trial's testbed.
    Testbed,
    /// The depth capture.
    Capture,
    /// The initial fit of the belief.
    Fit,
    /// Planning a reach.
    Plan,
    /// Executing a trajectory on the testbed.
    Execute,
    /// Closing the hand at the pre-grasp.
    Grasp,
    /// The belief update.
    Update,
    /// Moving back to the start.
    Withdraw,
    /// A defect in palpate (a panic), caught so that the run goes on.
    Internal,
}

/// Something inside a trial that failed: the step and the lower crate's
/// explanation. Counted in the summary; never aborts the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Failure {
    /// Where it failed.
    pub step: TrialStep,
    /// What the failing part said.
    pub detail: String,
}

/// The trial's setup: the capture and fit every strategy shares.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Setup {
    /// The belief was fitted.
    Fitted {
        /// Points of the captured cloud.
        cloud_points: usize,
        /// Scoring only: the error of the initial estimate (the belief's
        /// most likely pose) against the truth.
        initial_error: PoseError,
        /// Scoring only: the initial belief's spread against the truth.
        belief: BeliefSpread,
    },
    /// The setup failed; no strategy ran.
    Failed(Failure),
}

/// Where a reported contact was: on the approach (a guard fired) or when the
/// hand closed at the pre-grasp.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactPhase {
    /// A guard fired while moving to the pre-grasp.
    Approach,
    /// The hand closed on the object at the pre-grasp.
    Grasp,
}

/// A contact point the testbed reported (world frame): on the approach, each
/// solver contact at the step the guard fired; at a grasp, one per hand link
/// (force-weighted). The belief sees only which chains touched the object:
/// a robot sensing by joint torque does not measure points and normals, so
/// they are the testbed's ground truth, for analysis only.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactRecord {
    /// When it happened.
    pub phase: ContactPhase,
    /// The chain that touched: its name in the scenario's `[[robot.chains]]`,
    /// or `base` for a link in no chain.
    pub chain: String,
    /// The robot link that touched.
    pub link: String,
    /// World point of the contact (m).
    pub point: [f64; 3],
    /// Unit normal, world frame, pointing from the robot into the touched
    /// body.
    pub normal: [f64; 3],
    /// Normal force (N).
    pub normal_force_n: f64,
    /// True for the object, false for the environment (the table).
    pub with_object: bool,
}

/// Why the planner could not reach one goal hypothesis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum PlanRefusal {
    /// The start configuration collides or leaves the joint limits.
    StartInCollision {
        /// What collides.
        detail: String,
    },
    /// IK found no configuration reaching the pre-grasp palm pose.
    GoalUnreachable {
        /// Best position error found (m).
        position_error_m: f64,
        /// Best angle error found (rad).
        angle_error_rad: f64,
    },
    /// Every IK solution of the pre-grasp collides.
    GoalInCollision {
        /// What collides in the last solution tried.
        detail: String,
    },
    /// The roadmap at full size holds no path.
    NoPath,
    /// A deterministic search budget ran out.
    BudgetExhausted {
        /// Which budget: `expansions` or `motion_checks`.
        budget: String,
    },
    /// The wall-clock safety net fired (the result depends on the machine).
    DeadlineExceeded,
}

/// A goal hypothesis the planner refused, and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GoalRefusal {
    /// 1-based hypothesis: 1 is `p1`, the density maximum.
    pub hypothesis: usize,
    /// Why.
    pub reason: PlanRefusal,
}

/// A goal hypothesis planned to, and how likely its plan was to succeed
/// under the belief.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GoalCandidate {
    /// 1-based hypothesis.
    pub hypothesis: usize,
    /// Expected success of its plan (see `palpate::trial`).
    pub expected_success: f64,
}

/// How one iteration ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum IterationOutcome {
    /// A guard fired on the approach: an unexpected observation.
    ContactOnApproach {
        /// The chains that touched the object (sorted, empty when only the
        /// environment was touched).
        object_chains: Vec<String>,
        /// True when something other than the object was touched.
        environment: bool,
    },
    /// The pre-grasp was reached and the hand closed.
    Grasped {
        /// The grasp is force closure.
        force_closure: bool,
        /// Ferrari-Canny epsilon (0 when not force closure).
        quality: f64,
        /// Force closure with at least the scenario's minimum quality.
        success: bool,
        /// Chains that touched the object when closing (sorted).
        object_chains: Vec<String>,
    },
    /// No goal hypothesis could be planned to; nothing moved.
    NoPlan,
    /// A step failed inside the iteration; the strategy ended.
    Failed(Failure),
}

/// What the belief update did.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UpdateRecord {
    /// Effective sample size of the reweighted set, before resampling.
    pub ess_before: f64,
    /// Effective sample size of the belief returned.
    pub ess_after: f64,
    /// Every particle contradicted the evidence (recovered).
    pub collapsed: bool,
    /// The set was resampled.
    pub resampled: bool,
}

/// How far a belief is from the truth and how spread it is. Scoring only:
/// the robot never sees these.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeliefSpread {
    /// Weighted standard deviation of the particles' centres along world
    /// x, y, z (m).
    pub translation_std_m: [f64; 3],
    /// Weighted circular standard deviation of the particles' yaw (rad),
    /// modulo the object's symmetry (`2 pi / n` for order `n`); absent for
    /// a solid of revolution, whose yaw means nothing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yaw_std_rad: Option<f64>,
    /// Effective sample size `1 / sum w^2`.
    pub ess: f64,
    /// Particle mass whose centre lies within 1 cm of the true centre.
    pub mass_within_1cm: f64,
    /// Particle mass whose centre lies within 2 cm of the true centre.
    pub mass_within_2cm: f64,
}

/// What only the truth can say about an iteration (never seen by the robot).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IterationScoring {
    /// Error of the goal hypothesis planned to (of the last one tried when
    /// none could be); `None` when the iteration failed before any goal was
    /// tried.
    pub goal_error: Option<PoseError>,
    /// Error of each goal candidate the goal choice weighed, in the order
    /// of the iteration's `candidates` (empty when it weighed none): to
    /// tell a choice that missed a better candidate from candidates that
    /// were all far.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub candidate_errors: Vec<PoseError>,
    /// The belief after this iteration's update (none when no update ran).
    pub belief_after: Option<BeliefSpread>,
    /// Injected sensing fault (docs/faults.md): the approach stopped on a
    /// false contact, a guard that tripped with nothing there.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub false_contact: bool,
    /// Injected sensing fault: the chains whose real touch on the approach
    /// went unreported (missed contacts).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub missed_chains: Vec<String>,
    /// How far the object had moved from where it stood when the strategy
    /// began, at the end of this iteration (after the withdrawal, or after
    /// the grasp that held); absent when it did not move at all (a glued
    /// object).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub object_displacement: Option<PoseError>,
}

/// The plan an iteration executed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanRecord {
    /// Joint-space length of the planned path (rad, Euclidean over all
    /// actuated joints).
    pub path_length_rad: f64,
    /// Duration of the timed trajectory (s).
    pub duration_secs: f64,
    /// Trajectory time at which the execution stopped (s): the duration
    /// when the pre-grasp was reached, the guard's time otherwise.
    pub executed_secs: f64,
    /// The planner's wall-clock safety net cut the plan's refinement short
    /// (the plan then depends on the machine's speed).
    pub deadline_fired: bool,
    /// `regrasp-tr`: the rise of the touched fraction along the planned
    /// path against the hypotheses it was planned with (the probability
    /// the plan predicts of touching the object on the way, read at 100
    /// states; `palpate_planner::reach::ReachStats::touch_rise`); absent
    /// for the other strategies.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub touch_rise: Option<f64>,
}

/// The withdrawal that ended a re-planned iteration, executed on the
/// testbed (docs/information.md, "Withdraw policies").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WithdrawalRecord {
    /// Where the robot withdrew to (the scenario's `withdraw`).
    pub policy: super::withdraw_policy::WithdrawPolicy,
    /// Trajectory time of the executed withdrawal (s): re-opening the hand
    /// after a failed grasp, then back along the approach.
    pub executed_secs: f64,
    /// The executed withdrawal did not end within the tolerance of its
    /// target, and the robot was set there (teleported) instead.
    pub teleported: bool,
    /// The measured configuration the robot ended in (the order of the
    /// model's actuated joints): where the next reach starts under
    /// `retreat`.
    pub end_configuration: Vec<f64>,
}

/// Wall-clock seconds of an iteration's phases besides planning: where a
/// study's time goes (the report's phase breakdown).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IterationTiming {
    /// The physics testbed: the approach and the hand's closure.
    pub execute_secs: f64,
    /// The belief update from the touch or the grasp, and the re-fit of a
    /// tracked object after the withdrawal.
    pub update_secs: f64,
    /// The withdrawal (executed in the testbed, or set for `teleport`).
    pub withdraw_secs: f64,
}

/// One (re-)planning iteration of a strategy.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IterationRecord {
    /// 1-based number of the goal planned to: a hypothesis (1 = `p1`;
    /// higher when the earlier ones were refused) or, for a capture
    /// choice, a draw from the belief numbered after them. `None` when
    /// none could be planned to.
    pub goal_hypothesis: Option<usize>,
    /// Goals refused before the one planned to (all of them for `no_plan`).
    pub refusals: Vec<GoalRefusal>,
    /// Every goal planned to and its expected success, when the goal
    /// choice weighs several plans (a capture choice of more than one
    /// plan); empty otherwise (every shipped strategy).
    pub candidates: Vec<GoalCandidate>,
    /// Wall-clock time of planning, all goals tried (s). Timing: the only
    /// field besides the report's wall time that varies between runs.
    pub plan_secs: f64,
    /// Wall-clock time of the iteration's other phases (timing, like
    /// `plan_secs`). Zero in records written before it existed.
    #[serde(default)]
    pub timing: IterationTiming,
    /// The executed plan, when one was found.
    pub plan: Option<PlanRecord>,
    /// How the iteration ended.
    pub outcome: IterationOutcome,
    /// Contacts the testbed reported in this iteration.
    pub contacts: Vec<ContactRecord>,
    /// The belief update, when one ran.
    pub update: Option<UpdateRecord>,
    /// The withdrawal after an unexpected observation (none when the
    /// iteration grasped, found no plan or failed before it; the last
    /// iteration of a run out of iterations withdrew too). Missing in
    /// records written before it existed.
    #[serde(default)]
    pub withdrawal: Option<WithdrawalRecord>,
    /// What the camera saw of the object after the withdrawal, when the
    /// scenario tracks it (`track_object`, docs/faults.md).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tracking: Option<super::tracking::Tracking>,
    /// Under the `retarget` policy, after a failed grasp: whether this
    /// iteration re-targeted from where the hand was, or withdrew to the
    /// start first. Absent otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub retarget: Option<RetargetRecord>,
    /// Scoring only.
    pub scoring: IterationScoring,
}

/// How an iteration under the `retarget` withdraw policy began, after the
/// previous one's grasp failed and the robot stayed with the hand re-opened
/// at the pre-grasp.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RetargetRecord {
    /// How far the goal moved (m): the distance between the object's
    /// centroid at the failed grasp's goal and at the new `p1`.
    pub goal_moved_m: f64,
    /// The reach was planned from where the hand was. False when the goal
    /// moved by the scenario's `retarget_within_m` or more, or when no goal
    /// could be planned to from there (those refusals are in the
    /// iteration's `refusals`); the robot then withdrew to the start first.
    pub retargeted: bool,
    /// That withdrawal to the start, when it was made.
    pub withdrawal: Option<WithdrawalRecord>,
}

/// How a strategy's run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StrategyEnd {
    /// A grasp of at least the scenario's quality.
    Grasped,
    /// The last allowed iteration ended without one.
    OutOfIterations,
    /// No goal hypothesis could be planned to.
    NoPlan,
    /// A step failed (see the last iteration's outcome).
    Failed,
}

/// One strategy's run from the trial's initial belief.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StrategyRecord {
    /// The strategy's name (`single`, `regrasp`, `regrasp-ig`).
    pub strategy: String,
    /// How it ended.
    pub end: StrategyEnd,
    /// Ended with a grasp (`end == grasped`).
    pub success: bool,
    /// Ferrari-Canny epsilon of the last grasp closed (0 when none).
    pub quality: f64,
    /// Simulated time the testbed ran for this strategy (s): the
    /// approaches, the holds after a guard stop, the hand closures and the
    /// withdrawals. 0 in records written before it existed.
    #[serde(default)]
    pub simulated_secs: f64,
    /// The share of the run's control steps the testbed's free-space
    /// fast-forward took without the physics (`[testbed] fast_forward`);
    /// absent when it is off.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fast_forwarded_share: Option<f64>,
    /// Every iteration, in order.
    pub iterations: Vec<IterationRecord>,
}

impl StrategyRecord {
    /// Iterations used (plans made, the successful one included).
    #[must_use]
    pub fn iteration_count(&self) -> usize {
        self.iterations.len()
    }

    /// Iterations that ended in a touch on the approach.
    #[must_use]
    pub fn approach_contacts(&self) -> usize {
        self.iterations
            .iter()
            .filter(|i| matches!(i.outcome, IterationOutcome::ContactOnApproach { .. }))
            .count()
    }

    /// Plan time of every iteration (s).
    #[must_use]
    pub fn plan_secs(&self) -> Vec<f64> {
        self.iterations.iter().map(|i| i.plan_secs).collect()
    }

    /// Sum of the executed trajectory time (s): the robot's motion time to
    /// the stops, not counting withdrawals.
    #[must_use]
    pub fn executed_secs(&self) -> f64 {
        self.iterations
            .iter()
            .filter_map(|i| i.plan.map(|p| p.executed_secs))
            .sum()
    }

    /// The failure that ended the run, if one did.
    #[must_use]
    pub fn failure(&self) -> Option<&Failure> {
        self.iterations.last().and_then(|i| match &i.outcome {
            IterationOutcome::Failed(f) => Some(f),
            _ => None,
        })
    }
}

/// One trial: its injected error, its setup and every strategy's run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrialRecord {
    /// 1-based trial number, in the scenario's trial list.
    pub index: usize,
    /// The trial's own seed (the scenario's `trials[i].seed`).
    pub seed: u64,
    /// The error the trial asked the camera calibration to inject.
    pub injected_error: PoseError,
    /// The capture and fit.
    pub setup: Setup,
    /// Wall-clock time of the capture and fit (s; timing). Zero in records
    /// written before it existed.
    #[serde(default)]
    pub setup_secs: f64,
    /// One record per strategy, in the report's strategy order (empty when
    /// the setup failed).
    pub strategies: Vec<StrategyRecord>,
}

impl TrialRecord {
    /// The record of `strategy`, if it ran.
    #[must_use]
    pub fn strategy(&self, strategy: &str) -> Option<&StrategyRecord> {
        self.strategies.iter().find(|s| s.strategy == strategy)
    }

    /// The initial error, when the setup succeeded.
    #[must_use]
    pub fn initial_error(&self) -> Option<PoseError> {
        match &self.setup {
            Setup::Fitted { initial_error, .. } => Some(*initial_error),
            Setup::Failed(_) => None,
        }
    }

    /// The record with every wall-clock timing set to 0: what two runs of
    /// the same seed must agree on bit for bit.
    #[must_use]
    pub fn without_timings(mut self) -> Self {
        self.setup_secs = 0.0;
        for s in &mut self.strategies {
            for i in &mut s.iterations {
                i.clear_timing();
            }
        }
        self
    }
}

impl IterationRecord {
    /// Sets the wall-clock figures (`plan_secs`, `timing`) to zero: what
    /// is left is what two runs of the same seed agree on.
    pub fn clear_timing(&mut self) {
        self.plan_secs = 0.0;
        self.timing = IterationTiming::default();
    }

    /// The record with [`Self::clear_timing`] applied.
    #[must_use]
    pub fn without_timing(mut self) -> Self {
        self.clear_timing();
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A strategy that failed before trying any goal (as a caught panic
    /// does) must read back from the journal: a NaN error would be written
    /// as `null` and refused when read.
    #[test]
    fn a_strategy_that_failed_before_planning_round_trips() {
        let record = StrategyRecord {
            strategy: "regrasp".into(),
            end: StrategyEnd::Failed,
            success: false,
            quality: 0.0,
            simulated_secs: 0.0,
            fast_forwarded_share: None,
            iterations: vec![IterationRecord {
                goal_hypothesis: None,
                refusals: Vec::new(),
                candidates: Vec::new(),
                plan_secs: 0.0,
                timing: IterationTiming::default(),
                plan: None,
                outcome: IterationOutcome::Failed(Failure {
                    step: TrialStep::Internal,
                    detail: "panic: test".into(),
                }),
                contacts: Vec::new(),
                update: None,
                withdrawal: None,
                tracking: None,
                retarget: None,
                scoring: IterationScoring::default(),
            }],
        };
        let json = serde_json::to_string(&record).expect("serialises");
        let back: StrategyRecord = serde_json::from_str(&json).expect("reads back");
        assert_eq!(back, record);
        assert_eq!(back.failure().map(|f| f.step), Some(TrialStep::Internal));
    }
}
