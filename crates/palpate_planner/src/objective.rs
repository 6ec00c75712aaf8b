//! What a path costs: the cost of a straight motion plus an admissible
//! heuristic for A* (OMPL's `OptimizationObjective`).

use crate::space::euclidean;

/// The cost a planner minimises, summed over the motions of a path.
///
/// # Laws
/// - `motion_cost(a, b) >= 0`; `f64::INFINITY` means "these states are not
///   connected" (e.g. the motion leaves the paper's `d_bound` balls), and a
///   planner never uses such a motion.
/// - `heuristic(s, goal) >= 0`, and `heuristic(goal, goal) == 0`.
/// - For A* to return a minimum-cost path, `heuristic` must be admissible:
///   no larger than the cost of the cheapest path from `s` to `goal`. An
///   inadmissible heuristic still yields a valid path, only possibly a more
///   expensive one (weighted A*); objectives say which they are.
pub trait Objective: Sync {
    /// Per-thread working memory (e.g. forward-kinematics buffers).
    type Scratch: Send;

    /// A fresh scratch value for one thread.
    fn new_scratch(&self) -> Self::Scratch;

    /// Cost of the straight motion from `a` to `b`.
    fn motion_cost(&self, a: &[f64], b: &[f64], scratch: &mut Self::Scratch) -> f64;

    /// Estimated cost from `state` to `goal`.
    fn heuristic(&self, state: &[f64], goal: &[f64], scratch: &mut Self::Scratch) -> f64;
}

/// Path length in the Euclidean distance of the coordinates, with the
/// straight-line distance as heuristic (admissible and consistent).
#[derive(Debug, Clone, Copy, Default)]
pub struct PathLength;

impl Objective for PathLength {
    type Scratch = ();

    fn new_scratch(&self) {}

    fn motion_cost(&self, a: &[f64], b: &[f64], (): &mut ()) -> f64 {
        euclidean(a, b)
    }

    fn heuristic(&self, state: &[f64], goal: &[f64], (): &mut ()) -> f64 {
        euclidean(state, goal)
    }
}
