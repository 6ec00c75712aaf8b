//! The goal choices ([`GoalChoice`]) and what they decide ([`Decision`]).
//!
//! A choice plans through a [`ChoiceContext`]: the belief, the hypotheses
//! `p1..pk`, where the reach starts, the cost term, the planner and the
//! random stream. It records into the decision every goal it tried, every
//! refusal and, when it weighed several plans, each candidate's expected
//! success. It never sees the record nor the truth; the decision is
//! filled as the choice goes, so a failure part-way keeps what was tried.
//! Every goal is first taken to its equivalent nearest the designed grasp
//! under the object's symmetry ([`World::equivalent_goal`]).

use palpate_belief::{Belief, draw_particles};
use palpate_geometry::math::{Pose, Real};
use palpate_geometry::rng::SeededRng;
use palpate_planner::Budget;
use palpate_planner::reach::{ReachOutcome, ReachPlan, ReachPlanner};

use super::capture::{CAPTURE_POOL, CaptureSample};
use super::cost;
use super::spec::{CostTerm, GoalChoice};
use crate::records::{Failure, GoalRefusal, PlanRefusal, TrialStep};
use crate::world::World;

/// What a goal choice works with.
pub struct ChoiceContext<'a> {
    /// The trial's shared parts.
    pub world: &'a World,
    /// The current belief.
    pub belief: &'a Belief,
    /// `p1..pk` of this iteration, `p1` first.
    pub hypotheses: &'a [Pose],
    /// Where the reach starts.
    pub start: &'a [Real],
    /// The strategy's cost term.
    pub cost: CostTerm,
    /// The strategy's planner (its roadmaps persist across iterations).
    pub planner: &'a mut ReachPlanner,
    /// The strategy's random stream.
    pub rng: &'a mut SeededRng,
}

/// The plan a choice picked.
pub struct Chosen {
    /// 1-based number of its goal among the goals tried (the hypotheses'
    /// numbers; a draw from the belief is numbered after them).
    pub number: usize,
    /// The object pose the grasp is planned at.
    pub goal: Pose,
    /// The reach.
    pub plan: Box<ReachPlan>,
}

/// A plan a choice weighed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    /// Its goal's number, as [`Chosen::number`].
    pub number: usize,
    /// Its goal.
    pub goal: Pose,
    /// Its expected success under the belief.
    pub expected_success: f64,
}

/// What a goal choice decided.
#[derive(Default)]
pub struct Decision {
    /// The plan to execute; `None` when no goal could be planned to.
    pub chosen: Option<Chosen>,
    /// The plans weighed, when the choice weighed several.
    pub candidates: Vec<Candidate>,
    /// The goals refused by the planner, and why.
    pub refusals: Vec<GoalRefusal>,
    /// Every goal planned to, in order.
    pub tried: Vec<Pose>,
}

impl GoalChoice {
    /// Chooses the goal and its plan into `decision`.
    ///
    /// # Errors
    /// A [`Failure`] of the plan step when the planner or the belief fails
    /// (what was tried before is in `decision`).
    pub fn choose(
        self,
        ctx: &mut ChoiceContext<'_>,
        decision: &mut Decision,
    ) -> Result<(), Failure> {
        match self {
            Self::MostLikely => most_likely(ctx, decision),
            Self::BestCapture { plans } => best_capture(ctx, decision, plans),
        }
    }
}

fn plan_failure(detail: impl ToString) -> Failure {
    Failure {
        step: TrialStep::Plan,
        detail: detail.to_string(),
    }
}

impl ChoiceContext<'_> {
    /// `poses` each as the goal the grasp is planned at: the equivalent
    /// under the object's symmetry nearest the designed grasp
    /// ([`World::equivalent_goal`]); unchanged without symmetry.
    fn equivalent_goals(&self, poses: impl Iterator<Item = Pose>) -> Vec<Pose> {
        poses.map(|p| self.world.equivalent_goal(p)).collect()
    }

    /// Plans to `goal` (number `number`), `others` the hypotheses J
    /// compares against; a refusal goes into `decision`.
    fn plan_to(
        &mut self,
        decision: &mut Decision,
        goal: Pose,
        number: usize,
        others: impl Iterator<Item = Pose>,
    ) -> Result<Option<Box<ReachPlan>>, Failure> {
        let world = self.world;
        let query = cost::reach_query(
            self.cost,
            world,
            self.belief,
            self.rng,
            self.start,
            goal,
            others,
        )
        .map_err(plan_failure)?;
        decision.tried.push(goal);
        let outcome = self
            .planner
            .plan(&query, &world.environment(goal), self.rng)
            .map_err(plan_failure)?;
        Ok(match outcome {
            ReachOutcome::Planned(found) => Some(found),
            other => {
                decision.refusals.push(GoalRefusal {
                    hypothesis: number,
                    reason: refusal(other),
                });
                None
            }
        })
    }
}

/// [`GoalChoice::MostLikely`]: the grasp at `p1`; when it cannot be
/// reached (its pre-grasp collides with the table, say) the next
/// hypotheses in turn, each moved to the front so that J compares against
/// it: the robot still learns by moving.
fn most_likely(ctx: &mut ChoiceContext<'_>, decision: &mut Decision) -> Result<(), Failure> {
    let hypotheses = ctx.equivalent_goals(ctx.hypotheses.iter().copied());
    for goal in 0..hypotheses.len() {
        let mut ordered = hypotheses.clone();
        ordered.swap(0, goal);
        if let Some(plan) =
            ctx.plan_to(decision, ordered[0], goal + 1, ordered.into_iter().skip(1))?
        {
            decision.chosen = Some(Chosen {
                number: goal + 1,
                goal: hypotheses[goal],
                plan,
            });
            return Ok(());
        }
    }
    Ok(())
}

/// [`GoalChoice::BestCapture`]: ranks the pool by
/// [`CaptureSample::capture_value`], plans in that order until `plans`
/// plans are made, and keeps the one of highest
/// [`CaptureSample::plan_value`] (a lone plan without scoring it).
fn best_capture(
    ctx: &mut ChoiceContext<'_>,
    decision: &mut Decision,
    plans: usize,
) -> Result<(), Failure> {
    let world = ctx.world;
    let model = world
        .scenario()
        .capture
        .as_ref()
        .ok_or_else(|| plan_failure("the scenario has no [capture] model"))?;
    let sample = CaptureSample::new(world, model, ctx.belief, ctx.rng).map_err(plan_failure)?;
    let hypotheses = ctx.equivalent_goals(ctx.hypotheses.iter().copied());
    let extra = CAPTURE_POOL.saturating_sub(hypotheses.len()).max(1);
    let draws = draw_particles(ctx.belief, extra, ctx.rng).map_err(plan_failure)?;
    let pool: Vec<Pose> = hypotheses
        .iter()
        .copied()
        .chain(ctx.equivalent_goals(draws.poses().iter().copied()))
        .collect();
    let values: Vec<f64> = pool.iter().map(|g| sample.capture_value(g)).collect();
    let mut order: Vec<usize> = (0..pool.len()).collect();
    // Stable: equal values keep pool order.
    order.sort_by(|&a, &b| values[b].total_cmp(&values[a]));
    let mut planned = Vec::new();
    for i in order {
        if planned.len() >= plans {
            break;
        }
        if let Some(plan) = ctx.plan_to(decision, pool[i], i + 1, hypotheses.iter().copied())? {
            planned.push(Chosen {
                number: i + 1,
                goal: pool[i],
                plan,
            });
        }
    }
    if planned.len() <= 1 {
        decision.chosen = planned.pop();
        return Ok(());
    }
    let mut best: Option<(f64, usize)> = None;
    for (k, candidate) in planned.iter().enumerate() {
        let value = sample
            .plan_value(&candidate.plan, &candidate.goal)
            .map_err(plan_failure)?;
        decision.candidates.push(Candidate {
            number: candidate.number,
            goal: candidate.goal,
            expected_success: value,
        });
        if best.is_none_or(|(v, _)| value > v) {
            best = Some((value, k));
        }
    }
    decision.chosen = planned.into_iter().nth(best.map_or(0, |(_, k)| k));
    Ok(())
}

/// A refused reach as the record names it.
fn refusal(outcome: ReachOutcome) -> PlanRefusal {
    match outcome {
        ReachOutcome::Planned(_) => unreachable!("a planned reach is not a refusal"),
        ReachOutcome::InvalidStart { collision } => PlanRefusal::StartInCollision {
            detail: collision.to_string(),
        },
        ReachOutcome::GoalUnreachable {
            position_error_m,
            angle_error_rad,
        } => PlanRefusal::GoalUnreachable {
            position_error_m,
            angle_error_rad,
        },
        ReachOutcome::GoalInCollision { collision } => PlanRefusal::GoalInCollision {
            detail: collision.to_string(),
        },
        ReachOutcome::NoPath => PlanRefusal::NoPath,
        ReachOutcome::BudgetExhausted { which } => PlanRefusal::BudgetExhausted {
            budget: match which {
                Budget::Iterations => "expansions",
                Budget::MotionChecks => "motion_checks",
            }
            .into(),
        },
        ReachOutcome::DeadlineExceeded => PlanRefusal::DeadlineExceeded,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_refusal_keeps_its_reason() {
        assert_eq!(refusal(ReachOutcome::NoPath), PlanRefusal::NoPath);
        assert_eq!(
            refusal(ReachOutcome::BudgetExhausted {
                which: Budget::MotionChecks
            }),
            PlanRefusal::BudgetExhausted {
                budget: "motion_checks".into()
            }
        );
        assert_eq!(
            refusal(ReachOutcome::GoalUnreachable {
                position_error_m: 0.1,
                angle_error_rad: 0.2
            }),
            PlanRefusal::GoalUnreachable {
                position_error_m: 0.1,
                angle_error_rad: 0.2
            }
        );
    }
}
