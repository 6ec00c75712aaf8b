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
//! - [`problem`]: [`Problem`], [`Termination`], [`PlanOutcome`], [`Planner`].
//! - [`astar`]: A* as a free function over a [`astar::Graph`].
//! - [`prm`]: [`Prm`], a multi-query roadmap with lazy, parallel, cached
//!   motion validation.
//!
//! # Limitations
//! - States are `f64` vectors; there is no SO(3) or SE(3) state space.
//! - Motions are validated at discrete states; obstacles thinner than the
//!   validator's resolution (in its space's distance) can be missed.
//! - [`PlanOutcome::NoPath`] from a sampling planner means "none in a roadmap
//!   of the configured capacity", not a proof that none exists.
//! - A* is unidirectional (the authors' code searched bidirectionally).

pub mod astar;
pub mod objective;
pub mod prm;
pub mod problem;
pub mod reach;
pub mod space;
pub mod validity;

pub use objective::{Objective, PathLength};
pub use prm::{Prm, PrmParams, PrmStats};
pub use problem::{PlanOutcome, Planner, Problem, Termination};
pub use space::{RealVectorSpace, StateSpace};
pub use validity::{DiscreteMotionValidator, MotionValidator, ValidityChecker};
