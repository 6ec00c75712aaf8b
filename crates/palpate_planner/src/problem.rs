//! A planning query, when to give up, and what a planner answers.

use palpate_geometry::rng::SeededRng;
use std::time::{Duration, Instant};

/// A query: from `start` to `goal`, both states of the planner's space.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// The start state.
    pub start: Vec<f64>,
    /// The goal state.
    pub goal: Vec<f64>,
}

/// A deterministic work budget of a [`Termination`]: the same query, seed and
/// budget stop at the same point on every machine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Budget {
    /// [`Termination::max_iterations`] (A* node expansions).
    Iterations,
    /// [`Termination::max_motion_checks`] (motions validated).
    MotionChecks,
}

/// The limit of a [`Termination`] that stopped a planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Limit {
    /// A deterministic budget was spent.
    Budget(Budget),
    /// The wall-clock deadline passed: where the planner stopped depends on
    /// the machine and its load.
    Deadline,
}

/// When a planner stops searching. Every limit may be absent; with all
/// absent a planner stops only when it finds a path or exhausts its own
/// capacity (e.g. the PRM's maximum number of samples). Counts are per
/// query (per call of [`Planner::solve`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Termination {
    /// Wall-clock instant after which the planner stops.
    pub deadline: Option<Instant>,
    /// Maximum number of search iterations (A* node expansions for the
    /// planners of this crate).
    pub max_iterations: Option<usize>,
    /// Maximum number of motions validated (cached validations are free).
    pub max_motion_checks: Option<usize>,
}

impl Termination {
    /// No limit.
    #[must_use]
    pub fn none() -> Self {
        Self::default()
    }

    /// A deadline `duration` from now.
    #[must_use]
    pub fn after(duration: Duration) -> Self {
        Self {
            deadline: Instant::now().checked_add(duration),
            ..Self::default()
        }
    }

    /// The same termination with an iteration cap.
    #[must_use]
    pub fn with_max_iterations(self, max_iterations: usize) -> Self {
        Self {
            max_iterations: Some(max_iterations),
            ..self
        }
    }

    /// The same termination with a cap on motion validations.
    #[must_use]
    pub fn with_max_motion_checks(self, max_motion_checks: usize) -> Self {
        Self {
            max_motion_checks: Some(max_motion_checks),
            ..self
        }
    }

    /// The limit reached after `iterations` iterations and `motion_checks`
    /// motion validations, if any. The budgets are tested before the
    /// deadline, so that a search stopped by both reports the deterministic
    /// reason.
    #[must_use]
    pub fn reached(&self, iterations: usize, motion_checks: usize) -> Option<Limit> {
        if self.max_iterations.is_some_and(|m| iterations >= m) {
            Some(Limit::Budget(Budget::Iterations))
        } else if self.max_motion_checks.is_some_and(|m| motion_checks >= m) {
            Some(Limit::Budget(Budget::MotionChecks))
        } else if self.deadline_passed() {
            Some(Limit::Deadline)
        } else {
            None
        }
    }

    /// True when the deadline is set and has passed.
    #[must_use]
    pub fn deadline_passed(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }
}

/// What a planner answers. Failing to find a path is an outcome, not a panic
/// or an error.
#[derive(Debug, Clone, PartialEq)]
pub enum PlanOutcome {
    /// A path from the start to the goal: its first state is the start, its
    /// last the goal, every motion between consecutive states is valid.
    Found {
        /// The states of the path.
        path: Vec<Vec<f64>>,
        /// Its cost under the planner's objective.
        cost: f64,
    },
    /// The planner stopped (termination) before reaching the goal; `path`
    /// leads from the start to the reached state closest to the goal.
    Approximate {
        /// The states of the partial path (valid motions throughout).
        path: Vec<Vec<f64>>,
        /// Distance, in the planner's space, from its last state to the goal.
        distance_to_goal: f64,
        /// The limit that stopped it.
        limit: Limit,
    },
    /// The planner stopped (termination) before it got anywhere from the
    /// start.
    Stopped {
        /// The limit that stopped it.
        limit: Limit,
    },
    /// The start state is invalid, outside the space, of the wrong dimension
    /// or not finite.
    InvalidStart,
    /// The goal state is invalid, outside the space, of the wrong dimension
    /// or not finite.
    InvalidGoal,
    /// The search exhausted the planner's capacity without connecting start
    /// and goal. For a sampling planner this is not a proof that no path
    /// exists, only that none exists in its roadmap at full size.
    NoPath,
}

impl PlanOutcome {
    /// The path when one was found.
    #[must_use]
    pub fn path(&self) -> Option<&[Vec<f64>]> {
        match self {
            Self::Found { path, .. } => Some(path),
            _ => None,
        }
    }
}

/// A planner answering queries (OMPL's `Planner::solve`).
pub trait Planner {
    /// Searches a path for `problem` until it finds one, exhausts its
    /// capacity or `termination` is reached. Every random choice comes from
    /// `rng`, so the same generator state gives the same outcome.
    fn solve(
        &mut self,
        problem: &Problem,
        termination: &Termination,
        rng: &mut SeededRng,
    ) -> PlanOutcome;
}
