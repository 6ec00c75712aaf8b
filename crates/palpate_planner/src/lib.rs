//! Motion planning for palpate: a generic core shaped like OMPL and the
//! hierarchical reach-to-grasp planner of Zito et al. (Sections IV-B, IV-C).
//!
//! # Generic core
//! - [`space`]: [`StateSpace`] (distance, interpolation, sampling; its laws
//!   are written on the trait and checked by
//!   [`space::check_interpolation_laws`]) and [`RealVectorSpace`].
//! - [`validity`]: [`ValidityChecker`] (`Sync`, per-thread scratch),
//!   [`MotionValidator`] and [`DiscreteMotionValidator`].
//! - [`objective`]: [`Objective`] (motion cost plus heuristic).
//! - [`problem`]: [`Problem`], [`Termination`] (deterministic budgets
//!   [`Budget`] and a wall-clock deadline, [`Limit`]), [`PlanOutcome`],
//!   [`Planner`].
//! - [`astar`]: lazy A* as a free function over a [`astar::Graph`].
//! - [`prm`]: [`Prm`], a multi-query roadmap (`grow_roadmap`,
//!   `clear_query`) whose edges are connected and validated lazily during
//!   the query, with node validity and motion checks run in parallel (rayon)
//!   and the same result for any thread count.
//!
//! # Reach-to-grasp
//! [`reach::ReachPlanner`] plans the approach to a pre-grasp palm pose: IK
//! goal, global PRM over torso + arm, local PRM passes over all joints,
//! smoothing (shortcuts + simulated annealing), trapezoidal timing, with the
//! costs of eqs. (4)-(7) and collision checking against the table and the
//! object at `p1`. See the module documentation.
//!
//! `cargo bench -p palpate_planner --bench plan` times one plain and one IG
//! plan from the same belief, each from a fresh planner: an earlier session
//! measured medians of 109 ms and 139 ms (IG/plain 1.27). That is not the
//! trials' `timing:` line, a median over iterations with the roadmap reused
//! and each plan from its own belief (a different ratio on Table I); see
//! `docs/results.md#plan-times-the-planners-bench-and-the-trials`.
//!
//! # Limitations
//! - States are `f64` vectors; there is no SO(3) or SE(3) state space.
//! - Motions are validated at discrete states; obstacles thinner than the
//!   validator's resolution (in its space's distance) can be missed. The
//!   reach planner's resolution bounds workspace displacement (1 cm).
//! - [`PlanOutcome::NoPath`] from a sampling planner means "none in a roadmap
//!   of the configured capacity", not a proof that none exists.
//! - A* is unidirectional (the authors' code searched bidirectionally) and
//!   closes nodes on first expansion: optimal only for consistent
//!   heuristics. The reach planner's heuristic is not admissible with its
//!   default weights (weighted A*).
//! - The reach planner samples its global roadmap in the joint box spanned
//!   by start and goal (plus a margin), not the whole arm space: a reach that
//!   must swing far outside that box is reported as `NoPath`.
//! - Self-collision ignores links fewer than 3 joints apart and every
//!   hand-hand pair; finger-finger contact is never checked.
//! - The trajectory stops at every waypoint (rest-to-rest segments), and URDF
//!   gives no acceleration limits: they are a multiple of the velocity limits.
//! - J is read at the end of each roadmap edge (the paper's `h_t(x, x', p) =
//!   h(x', p)`), not along it.

pub mod astar;
pub mod nearest;
pub mod objective;
pub mod prm;
pub mod problem;
pub mod reach;
pub mod space;
pub mod validity;

pub use objective::{Objective, PathLength};
pub use prm::{Prm, PrmParams, PrmStats};
pub use problem::{Budget, Limit, PlanOutcome, Planner, Problem, Termination};
pub use space::{RealVectorSpace, StateSpace};
pub use validity::{DiscreteMotionValidator, MotionValidator, ValidityChecker};
