//! One strategy's run: the loop of iterations, each planning through the
//! strategy's goal choice, executing on the testbed, grasping or updating
//! the belief on what was observed, and withdrawing (`super::withdrawal`).
//! The loop owns the record: it writes each decision, observation and
//! withdrawal into it, and the [`Scorer`] adds what the truth says.

use std::time::Instant;

use palpate_belief::{Belief, Evidence};
use palpate_geometry::math::{Pose, Real};
use palpate_geometry::rng::{SeededRng, derive_seed, seeded_rng};
use palpate_kinematics::ChainId;
use palpate_planner::reach::{ReachPlan, ReachPlanner};
use palpate_testbed::{ExecutionReport, GraspReport, StepCounts, Testbed};

use super::recording::{
    chain_names, chains_with_object, failed_iteration, failure, path_length, timed,
    traversed_configurations,
};
use crate::attempt::{Attempt, AttemptError, attempt};
use crate::records::{
    ContactPhase, ContactRecord, Failure, GoalCandidate, IterationOutcome, IterationRecord,
    PlanRecord, StrategyEnd, StrategyRecord, Tracking, TrialStep, UpdateRecord,
};
use crate::scoring::Scorer;
use crate::strategies::{ChoiceContext, Decision, StrategySpec};
use crate::trace::{StrategyTrace, StrategyTracer};
use crate::tracking::ObjectTracker;
use crate::world::World;

/// The stream of a strategy's seed the testbed's sensing faults are drawn
/// from (docs/faults.md): apart from every draw the strategy makes itself.
const FAULT_STREAM: u64 = 0xFA17;

/// What every strategy of a trial starts from.
pub struct StrategyStart {
    /// The initial belief.
    pub belief: Belief,
    /// The belief's density maximum, when known.
    pub mode: Option<Pose>,
    /// The seed of every strategy's random stream.
    pub seed: u64,
    /// Scores against the true pose.
    pub scorer: Scorer,
    /// The object tracker, when the scenario tracks the object.
    pub tracker: Option<ObjectTracker>,
}

/// How a run would have ended had it stopped after its first iteration.
#[derive(Debug, Clone, Copy)]
pub struct FirstIteration {
    /// The end.
    pub end: StrategyEnd,
    /// The grasp quality then.
    pub quality: Real,
    /// The testbed time then.
    pub simulated_secs: Real,
    /// The share of steps fast-forwarded then (`None`: fast-forward off).
    pub fast_forwarded_share: Option<Real>,
}

/// What one iteration leads to.
pub(super) enum Next {
    /// Withdraw and re-plan.
    Replan,
    /// The strategy ends.
    End(StrategyEnd),
}

/// The way back to the start that a `retarget` stay after a failed grasp
/// put off: the approach it would retrace, and the goal that failed.
pub struct DeferredWithdrawal {
    pub(super) traversed: Vec<(Real, Vec<Real>)>,
    pub(super) goal: Pose,
}

/// The state one strategy's run carries from iteration to iteration.
pub(super) struct StrategyRun<'a> {
    pub(super) world: &'a World,
    pub(super) strategy: StrategySpec,
    pub(super) belief: Belief,
    pub(super) testbed: Testbed,
    pub(super) planner: ReachPlanner,
    pub(super) rng: SeededRng,
    pub(super) scorer: Scorer,
    /// The density maximum of `belief` while it is the trial's initial
    /// belief (taken by the first iteration).
    known_mode: Option<Pose>,
    quality: Real,
    /// The belief has been updated with a tactile observation.
    touched: bool,
    /// Where the next reach starts: the start configuration, or where a
    /// `retreat` withdrawal or a `retarget` stay left the robot.
    pub(super) next_start: Vec<Real>,
    /// The goal (object pose) of the last executed reach.
    pub(super) last_goal: Option<Pose>,
    /// Under `retarget`, after a failed grasp: the withdrawal to the start
    /// not yet made, made by the next iteration unless it re-targets.
    pub(super) deferred: Option<DeferredWithdrawal>,
    /// Follows the object with the camera, when the scenario asks.
    tracker: Option<ObjectTracker>,
    /// Records the run when the trial is traced (observes only).
    tracer: Option<StrategyTracer>,
}

/// Runs `strategy` from `start`, recording the run with `tracer` when
/// given; with `keep_first`, also where the run stood after its first
/// iteration (what its one-iteration variant would have ended with).
pub fn run_strategy_traced(
    world: &World,
    start: StrategyStart,
    strategy: StrategySpec,
    tracer: Option<StrategyTracer>,
    keep_first: bool,
) -> (
    StrategyRecord,
    Option<StrategyTrace>,
    Option<FirstIteration>,
) {
    let StrategyStart {
        belief,
        mode,
        seed,
        scorer,
        tracker,
    } = start;
    let mut record = StrategyRecord {
        strategy: strategy.name.into(),
        end: StrategyEnd::OutOfIterations,
        success: false,
        quality: 0.0,
        simulated_secs: 0.0,
        fast_forwarded_share: None,
        iterations: Vec::new(),
    };
    let parts = world
        .new_testbed()
        .map_err(|e| failure(TrialStep::Testbed)(e.to_string()))
        .and_then(|testbed| {
            world
                .new_planner()
                .map(|planner| (testbed, planner))
                .map_err(|e| failure(TrialStep::Plan)(e.to_string()))
        });
    let (mut testbed, planner) = match parts {
        Ok(parts) => parts,
        Err(f) => {
            record.end = StrategyEnd::Failed;
            record.iterations.push(failed_iteration(f));
            return (record, tracer.map(StrategyTracer::finish), None);
        }
    };
    testbed.seed_faults(derive_seed(seed, FAULT_STREAM));
    let clock_started = testbed.time_secs();
    let steps_started = testbed.step_counts();
    let object_started = testbed.true_object_pose();
    let mut run = StrategyRun {
        world,
        strategy,
        belief,
        testbed,
        planner,
        rng: seeded_rng(seed),
        scorer,
        known_mode: mode,
        quality: 0.0,
        touched: false,
        next_start: world.start().to_vec(),
        last_goal: None,
        deferred: None,
        tracker,
        tracer,
    };
    let max_iterations = strategy.iteration_cap(world.scenario().max_iterations);
    let mut first = None;
    while record.iterations.len() < max_iterations {
        // Overwritten by `iterate` or by its failure below.
        let mut iteration = failed_iteration(failure(TrialStep::Internal)("unfinished".into()));
        let next = run.iterate(&mut iteration).unwrap_or_else(|f| {
            iteration.outcome = IterationOutcome::Failed(f);
            Next::End(StrategyEnd::Failed)
        });
        let object_now = run.testbed.true_object_pose();
        if object_now != object_started {
            iteration.scoring.object_displacement =
                Some(run.scorer.displacement(&object_now, &object_started));
        }
        if let Some(tracer) = &mut run.tracer {
            tracer.end(&run.belief, &iteration);
        }
        record.iterations.push(iteration);
        let ended = match next {
            Next::End(end) => Some(end),
            Next::Replan => None,
        };
        if keep_first && record.iterations.len() == 1 {
            first = Some(FirstIteration {
                end: ended.unwrap_or(StrategyEnd::OutOfIterations),
                quality: run.quality,
                simulated_secs: run.testbed.time_secs() - clock_started,
                fast_forwarded_share: fast_forwarded_share(&run.testbed, steps_started),
            });
        }
        if let Some(end) = ended {
            record.end = end;
            break;
        }
    }
    record.success = record.end == StrategyEnd::Grasped;
    record.quality = run.quality;
    record.simulated_secs = run.testbed.time_secs() - clock_started;
    record.fast_forwarded_share = fast_forwarded_share(&run.testbed, steps_started);
    (record, run.tracer.map(StrategyTracer::finish), first)
}

/// The share of the steps since `started` that the testbed fast-forwarded,
/// when its fast-forward is on.
fn fast_forwarded_share(testbed: &Testbed, started: StepCounts) -> Option<Real> {
    testbed.params().fast_forward.then(|| {
        let now = testbed.step_counts();
        StepCounts {
            physics: now.physics - started.physics,
            fast_forwarded: now.fast_forwarded - started.fast_forwarded,
        }
        .fast_forwarded_share()
    })
}

impl StrategyRun<'_> {
    /// One iteration: plan, execute, grasp or update, withdraw. Fills
    /// `rec` as it goes, so that a failure keeps what was done.
    fn iterate(&mut self, rec: &mut IterationRecord) -> Result<Next, Failure> {
        let world = self.world;
        let scenario = world.scenario();
        let k = scenario.belief.hypotheses;
        let hypotheses = match self.known_mode.take() {
            Some(p1) => self.belief.hypotheses_after(p1, k, &mut self.rng),
            None => self.belief.hypotheses(k, &scenario.belief, &mut self.rng),
        };
        if let Some(tracer) = &mut self.tracer {
            tracer.begin(&self.belief, &hypotheses);
        }
        let plan = match self.deferred.take() {
            Some(deferred) => self.retarget_or_withdraw(rec, &hypotheses, &deferred)?,
            None => self.plan(rec, &hypotheses, Instant::now())?,
        };
        let Some(plan) = plan else {
            // Nothing was executed, so nothing was observed: the belief is
            // unchanged and re-planning would fail the same way.
            rec.outcome = IterationOutcome::NoPlan;
            return Ok(Next::End(StrategyEnd::NoPlan));
        };
        let duration_secs = plan.trajectory.duration_secs();
        let record_plan = |rec: &mut IterationRecord, approach: &ExecutionReport| {
            rec.plan = Some(PlanRecord {
                path_length_rad: path_length(&plan.path),
                duration_secs,
                executed_secs: approach.stopped_at_secs,
                deadline_fired: plan.stats.deadline_fired,
                touch_rise: plan.stats.touch_rise,
            });
            rec.scoring.false_contact = approach.false_contact;
            rec.scoring.missed_chains = chain_names(world.parts(), &approach.missed_chains);
        };
        let (attempted, secs) =
            timed(|| attempt(&mut self.testbed, &plan.trajectory, world.grasp()));
        rec.timing.execute_secs = secs;
        let attempted = match attempted {
            Ok(attempted) => attempted,
            Err(AttemptError::Execute(e)) => {
                return Err(failure(TrialStep::Execute)(e.to_string()));
            }
            Err(AttemptError::Grasp { approach, source }) => {
                // The approach happened: keep it in the record and the trace.
                if let Some(tracer) = &mut self.tracer {
                    tracer.executed(world, &plan.trajectory, &approach.traversed);
                }
                record_plan(rec, &approach);
                return Err(failure(TrialStep::Grasp)(source.to_string()));
            }
        };
        let approach = attempted.approach();
        if let Some(tracer) = &mut self.tracer {
            tracer.executed(world, &plan.trajectory, &approach.traversed);
        }
        record_plan(rec, approach);
        match attempted {
            Attempt::Stopped(approach) => self.after_touch(rec, &approach),
            Attempt::Closed { approach, grasp } => self.after_grasp(rec, &approach, grasp),
        }
    }

    /// The strategy's plan from `self.next_start`, by the goal choice of
    /// this iteration; the decision goes into `rec` (and is scored) even
    /// when the choice fails part-way.
    pub(super) fn plan(
        &mut self,
        rec: &mut IterationRecord,
        hypotheses: &[Pose],
        started: Instant,
    ) -> Result<Option<Box<ReachPlan>>, Failure> {
        let choice = self.strategy.goal_choice(self.touched);
        let mut decision = Decision::default();
        let mut ctx = ChoiceContext {
            world: self.world,
            belief: &self.belief,
            hypotheses,
            start: &self.next_start,
            cost: self.strategy.cost,
            planner: &mut self.planner,
            rng: &mut self.rng,
        };
        let chosen = choice.choose(&mut ctx, &mut decision);
        rec.plan_secs = started.elapsed().as_secs_f64();
        self.record_decision(rec, &decision);
        chosen?;
        Ok(decision.chosen.map(|chosen| {
            self.last_goal = Some(chosen.goal);
            chosen.plan
        }))
    }

    /// Writes `decision` into `rec`, and the scorer's view of it: the
    /// error of the goal planned to (of the last one tried when none could
    /// be) and of each candidate weighed.
    fn record_decision(&self, rec: &mut IterationRecord, decision: &Decision) {
        rec.refusals.extend(decision.refusals.iter().cloned());
        rec.candidates
            .extend(decision.candidates.iter().map(|c| GoalCandidate {
                hypothesis: c.number,
                expected_success: c.expected_success,
            }));
        if let Some(chosen) = &decision.chosen {
            rec.goal_hypothesis = Some(chosen.number);
        }
        let goal = decision
            .chosen
            .as_ref()
            .map(|c| c.goal)
            .or_else(|| decision.tried.last().copied());
        if let Some(goal) = goal {
            rec.scoring.goal_error = Some(self.scorer.error(&goal));
        }
        rec.scoring.candidate_errors.extend(
            decision
                .candidates
                .iter()
                .map(|c| self.scorer.error(&c.goal)),
        );
    }

    /// A guard stopped the approach: record the touch, update the belief
    /// when the object was touched, withdraw.
    fn after_touch(
        &mut self,
        rec: &mut IterationRecord,
        report: &ExecutionReport,
    ) -> Result<Next, Failure> {
        let parts = self.world.parts();
        rec.contacts = report
            .touches
            .iter()
            .map(|t| ContactRecord {
                phase: ContactPhase::Approach,
                chain: t
                    .chain
                    .map_or_else(|| "base".to_owned(), |c| parts.name(c).to_owned()),
                link: t.link.clone(),
                point: t.point.coords.into(),
                normal: t.normal.into(),
                normal_force_n: t.normal_force_n,
                with_object: t.with_object,
            })
            .collect();
        let object_chains = chains_with_object(
            parts,
            report.contacts.iter().map(|c| (c.chain, c.with_object)),
        );
        rec.outcome = IterationOutcome::ContactOnApproach {
            environment: report.contacts.iter().any(|c| !c.with_object),
            object_chains: chain_names(parts, &object_chains),
        };
        // A touch of the environment alone says nothing about the object:
        // no update (Section IV-D).
        if !object_chains.is_empty() {
            let (updated, secs) =
                timed(|| self.update(rec, traversed_configurations(report), object_chains));
            rec.timing.update_secs += secs;
            updated?;
        }
        let (withdrawn, secs) = timed(|| self.withdraw(rec, report, false));
        rec.timing.withdraw_secs += secs;
        withdrawn?;
        self.track(rec);
        Ok(Next::Replan)
    }

    /// The approach arrived and the hand closed: record the grasp; end on
    /// success, otherwise update the belief with the closure's contacts
    /// and withdraw.
    fn after_grasp(
        &mut self,
        rec: &mut IterationRecord,
        report: &ExecutionReport,
        grasp: GraspReport,
    ) -> Result<Next, Failure> {
        let parts = self.world.parts();
        rec.contacts = grasp
            .contacts
            .iter()
            .map(|c| ContactRecord {
                phase: ContactPhase::Grasp,
                chain: parts.name(c.chain).to_owned(),
                link: c.link.clone(),
                point: c.point.coords.into(),
                normal: c.normal.into(),
                normal_force_n: c.normal_force_n,
                with_object: true,
            })
            .collect();
        let quality = grasp.quality.map_or(0.0, |q| q.epsilon);
        self.quality = quality;
        let force_closure = grasp.quality.is_some_and(|q| q.force_closure);
        let success = force_closure && quality >= self.world.scenario().min_grasp_quality;
        let object_chains =
            chains_with_object(parts, grasp.contacts.iter().map(|c| (c.chain, true)));
        rec.outcome = IterationOutcome::Grasped {
            force_closure,
            quality,
            success,
            object_chains: chain_names(parts, &object_chains),
        };
        if success {
            return Ok(Next::End(StrategyEnd::Grasped));
        }
        let mut traversed = traversed_configurations(report);
        traversed.push(grasp.final_configuration);
        let (updated, secs) = timed(|| self.update(rec, traversed, object_chains));
        rec.timing.update_secs += secs;
        updated?;
        let (withdrawn, secs) = timed(|| self.withdraw(rec, report, true));
        rec.timing.withdraw_secs += secs;
        withdrawn?;
        self.track(rec);
        Ok(Next::Replan)
    }

    /// After a withdrawal: looks at the object again and moves the belief
    /// with it (docs/faults.md), when the scenario tracks it.
    fn track(&mut self, rec: &mut IterationRecord) {
        let Some(tracker) = &mut self.tracker else {
            return;
        };
        let (observed, secs) =
            timed(|| tracker.observe(self.world, &self.testbed, &mut self.belief));
        rec.timing.update_secs += secs;
        rec.tracking = Some(match observed {
            Ok(motion) => Tracking::Seen(motion),
            Err(detail) => Tracking::Lost { detail },
        });
    }

    /// The Bayes update on what the execution observed (Section IV-D).
    fn update(
        &mut self,
        rec: &mut IterationRecord,
        traversed: Vec<Vec<Real>>,
        contacts: Vec<ChainId>,
    ) -> Result<(), Failure> {
        let world = self.world;
        let evidence = Evidence {
            traversed,
            contacts,
        };
        let params = &world.scenario().belief;
        if let Some(tracer) = &mut self.tracer {
            // What the touch says of each particle, for the trace only: no
            // random number, no change to the belief.
            let scores = palpate_belief::score_particles(
                &self.belief,
                &evidence,
                world.observed_robot(),
                world.contact_model(),
                params,
            );
            if let Ok(scores) = scores {
                tracer.touched(&self.belief, &scores, params.penetration_log_likelihood);
            }
        }
        let report = palpate_belief::update(
            &mut self.belief,
            &evidence,
            world.observed_robot(),
            world.contact_model(),
            params,
            &mut self.rng,
        )
        .map_err(|e| failure(TrialStep::Update)(e.to_string()))?;
        rec.update = Some(UpdateRecord {
            ess_before: report.ess_before,
            ess_after: report.ess_after,
            collapsed: report.collapsed,
            resampled: report.resampled,
        });
        self.touched = true;
        rec.scoring.belief_after = Some(self.scorer.spread(&self.belief));
        Ok(())
    }
}
