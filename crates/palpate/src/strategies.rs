//! Strategies from parts. A strategy is a value, [`StrategySpec`]: a name,
//! the cost term its reaches are planned with ([`CostTerm`]), how it
//! chooses its goal before and after the belief holds a tactile
//! observation ([`GoalChoice`]), and an optional cap on its iterations.
//! The split follows OMPL's planner / space / objective: the planner and
//! the belief are the same for every strategy, only the parts differ.
//!
//! Each shipped strategy is one small file here and one line of
//! [`Registry::shipped`]; a program registers its own with
//! [`Registry::register`] and runs it by name like a shipped one.
//!
//! A goal choice sees the belief, the hypotheses and the planner, never
//! the record nor the truth: it fills a [`Decision`] that the trial loop
//! writes into the record, and that the scorer (`crate::scoring::Scorer`,
//! the one holder of the true pose) scores afterwards.

pub mod capture;
mod choice;
mod cost;
mod registry;
mod regrasp;
mod regrasp_ig;
mod regrasp_tr;
mod single;
mod spec;

pub use choice::{Candidate, ChoiceContext, Chosen, Decision};
pub use registry::{Registry, RegistryError};
pub use spec::{CostTerm, GoalChoice, StrategySpec};
