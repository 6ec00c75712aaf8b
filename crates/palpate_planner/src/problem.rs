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

/// When a planner stops searching. Either limit may be absent; with both
/// absent a planner stops only when it finds a path or exhausts its own
/// capacity (e.g. the PRM's maximum number of samples).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Termination {
    /// Wall-clock instant after which the planner stops.
    pub deadline: Option<Instant>,
    /// Maximum number of search iterations (A* node expansions for the
    /// planners of this crate).
    pub max_iterations: Option<usize>,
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
            max_iterations: None,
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

    /// True when `iterations` iterations have been spent or the deadline has
    /// passed.
    #[must_use]
    pub fn reached(&self, iterations: usize) -> bool {
        self.max_iterations.is_some_and(|m| iterations >= m)
            || self.deadline.is_some_and(|d| Instant::now() >= d)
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
    },
    /// The planner stopped before it got anywhere from the start.
    Timeout,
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
