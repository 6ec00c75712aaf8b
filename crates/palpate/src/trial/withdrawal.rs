//! Withdrawing after an unexpected observation, by the scenario's policy
//! (`crate::withdraw` computes the way back): executed on the testbed with
//! the guards off, since it leads away from the contact; under `retarget`
//! a failed grasp's hand may stay at the pre-grasp for the next reach.

use std::time::Instant;

use palpate_geometry::math::{Pose, Real};
use palpate_planner::reach::{ReachPlan, time_parameterise};
use palpate_testbed::ExecutionReport;

use super::recording::{failure, timed};
use super::run::{DeferredWithdrawal, StrategyRun};
use crate::records::{
    Failure, IterationRecord, RetargetRecord, TrialStep, WithdrawPolicy, WithdrawalRecord,
};

impl StrategyRun<'_> {
    /// Under `retarget`, after a failed grasp with the hand re-opened at
    /// the pre-grasp: plans from there when the new `p1` moved less than
    /// the scenario's `retarget_within_m` from the failed goal; otherwise,
    /// or when nothing can be planned from there, withdraws to the start
    /// along `deferred`'s approach and plans from the start.
    pub(super) fn retarget_or_withdraw(
        &mut self,
        rec: &mut IterationRecord,
        hypotheses: &[Pose],
        deferred: &DeferredWithdrawal,
    ) -> Result<Option<Box<ReachPlan>>, Failure> {
        let centroid = self.world.object().centroid();
        let goal_moved_m = (deferred.goal * centroid - hypotheses[0] * centroid).norm();
        if goal_moved_m < self.world.scenario().retarget_within_m
            && let Some(plan) = self.plan(rec, hypotheses, Instant::now())?
        {
            rec.retarget = Some(RetargetRecord {
                goal_moved_m,
                retargeted: true,
                withdrawal: None,
            });
            return Ok(Some(plan));
        }
        let tried_secs = rec.plan_secs;
        let (withdrawn, secs) =
            timed(|| self.withdraw_along(&deferred.traversed, WithdrawPolicy::Start, 0.0));
        rec.timing.withdraw_secs += secs;
        rec.retarget = Some(RetargetRecord {
            goal_moved_m,
            retargeted: false,
            withdrawal: Some(withdrawn?),
        });
        let plan = self.plan(rec, hypotheses, Instant::now())?;
        rec.plan_secs += tried_secs;
        Ok(plan)
    }

    /// The measured configuration within the joint limits: fingers that
    /// closed on the object are pressed up to a few mrad past their limits,
    /// where the testbed refuses a trajectory's waypoint and the planner a
    /// start.
    fn measured(&self) -> Vec<Real> {
        let mut q = self.testbed.configuration();
        self.world.model().clamp_to_limits(&mut q);
        q
    }

    /// Withdraws by the scenario's policy: re-opens the hand to the
    /// pre-grasp when it `closed`, then goes back along the configurations
    /// `approach` traversed ([`Self::withdraw_along`]); under `retarget`
    /// after a failed grasp it stays with the hand open and leaves the way
    /// back to the next iteration. Sets where the next reach starts.
    pub(super) fn withdraw(
        &mut self,
        rec: &mut IterationRecord,
        approach: &ExecutionReport,
        closed: bool,
    ) -> Result<(), Failure> {
        let world = self.world;
        let policy = world.scenario().withdraw;
        if policy == WithdrawPolicy::Teleport {
            self.testbed
                .set_configuration(world.start())
                .map_err(|e| failure(TrialStep::Withdraw)(e.to_string()))?;
            self.next_start = world.start().to_vec();
            rec.withdrawal = Some(WithdrawalRecord {
                policy,
                executed_secs: 0.0,
                teleported: true,
                end_configuration: world.start().to_vec(),
            });
            return Ok(());
        }
        let mut executed_secs = 0.0;
        if closed {
            let current = self.measured();
            let mut open = current.clone();
            for &(i, v) in world.pregrasp() {
                open[i] = v;
            }
            executed_secs += self.execute_unguarded(&[current, open])?;
        }
        if policy == WithdrawPolicy::Retarget
            && closed
            && let Some(goal) = self.last_goal
        {
            self.deferred = Some(DeferredWithdrawal {
                traversed: approach.traversed.clone(),
                goal,
            });
            let end_configuration = self.measured();
            self.next_start = end_configuration.clone();
            rec.withdrawal = Some(WithdrawalRecord {
                policy,
                executed_secs,
                teleported: false,
                end_configuration,
            });
            return Ok(());
        }
        rec.withdrawal = Some(self.withdraw_along(&approach.traversed, policy, executed_secs)?);
        Ok(())
    }

    /// Goes back along `traversed` (an approach's executed configurations)
    /// to `policy`'s target, timed with the planner's motion limits. When
    /// the robot does not end within
    /// [`crate::withdraw::ARRIVAL_TOLERANCE_RAD`] of the target it is set
    /// there, and the record says so. `executed_secs` is the trajectory
    /// time already spent on this withdrawal (re-opening the hand).
    fn withdraw_along(
        &mut self,
        traversed: &[(Real, Vec<Real>)],
        policy: WithdrawPolicy,
        executed_secs: f64,
    ) -> Result<WithdrawalRecord, Failure> {
        let world = self.world;
        let (path, target) =
            crate::withdraw::path_back(traversed, policy, &self.measured(), world.start());
        let executed_secs = executed_secs + self.execute_unguarded(&path)?;
        let teleported = !crate::withdraw::arrived(&self.testbed.configuration(), &target);
        if teleported {
            self.testbed
                .set_configuration(&target)
                .map_err(|e| failure(TrialStep::Withdraw)(e.to_string()))?;
        }
        let end_configuration = self.measured();
        self.next_start = match policy {
            // The paper plans every reach from the start.
            WithdrawPolicy::Teleport | WithdrawPolicy::Start | WithdrawPolicy::Retarget => {
                world.start().to_vec()
            }
            WithdrawPolicy::Retreat => end_configuration.clone(),
        };
        Ok(WithdrawalRecord {
            policy,
            executed_secs,
            teleported,
            end_configuration,
        })
    }

    /// Executes `path` with the guards off, timed with the planner's motion
    /// limits; returns its trajectory time (0 for a path whose states all
    /// coincide, which needs no motion).
    fn execute_unguarded(&mut self, path: &[Vec<Real>]) -> Result<f64, Failure> {
        let limits = self.planner.motion_limits();
        let trajectory =
            time_parameterise(path, &limits, self.planner.params().samples_per_segment);
        if trajectory.configurations.len() < 2 {
            return Ok(0.0);
        }
        let report = self
            .testbed
            .execute_unguarded(&trajectory)
            .map_err(|e| failure(TrialStep::Withdraw)(e.to_string()))?;
        Ok(report.stopped_at_secs - trajectory.times_secs[0])
    }
}
