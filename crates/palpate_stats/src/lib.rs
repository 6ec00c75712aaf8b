//! Statistics for comparing grasping strategies over hundreds of paired
//! trials: every trial (object, initial pose error, seed) is run under each
//! strategy, so the tests are paired.
//!
//! - [`proportion::wilson_interval`]: success rate interval.
//! - [`mean::mean_interval`]: mean with its Student t interval.
//! - [`bootstrap::mean_interval`]: seeded percentile bootstrap of a mean.
//! - [`binned::binned_rate`]: success rate against a covariate, per bin.
//! - [`paired`]: exact McNemar on paired successes, sign and Wilcoxon
//!   signed-rank tests on paired differences, and
//!   [`paired::PairedComparison`], which composes them for two strategies.
//! - [`equivalence`]: TOST (two one-sided tests) on paired differences and
//!   paired successes: equivalence within a margin, not the absence of a
//!   difference.
//!
//! All result types serialise with serde for JSON reports. Pure functions,
//! no I/O; the normal and t quantiles come from statrs, erfc from libm
//! (statrs' is off by about 5e-11), the binomial and signed-rank distributions are computed here.
//!
//! # Checked against scipy
//! `tests/reference/make_reference.py` computes reference values with
//! `scipy.stats` (1.17.1: `binomtest`, `wilcoxon`, `ttest_1samp`,
//! `proportion_ci(method="wilson")`) for inputs it writes beside them into
//! `tests/reference/reference.json`; `tests/against_scipy.rs` checks every
//! value without Python. docs/statistics.md states each convention.
//!
//! # Example
//! ```
//! use palpate_stats::paired::PairedComparison;
//!
//! // Strategy b re-plans with tactile information gain; a does not.
//! let a_success = [true, true, false, true, false, true];
//! let b_success = [true, true, true, true, false, true];
//! let a_iterations = [12.0, 9.0, 30.0, 15.0, 30.0, 11.0];
//! let b_iterations = [8.0, 9.0, 14.0, 10.0, 30.0, 7.0];
//! let c = PairedComparison::new(&a_success, &b_success, &a_iterations, &b_iterations, 2000, 1)
//!     .unwrap();
//! assert_eq!((c.outcomes.both, c.outcomes.only_b), (4, 1));
//! let iterations = c.iterations.unwrap();
//! assert_eq!(iterations.mean_difference, -3.25);
//! println!("{}", serde_json::to_string(&iterations.wilcoxon).unwrap());
//! ```

pub mod binned;
pub mod bootstrap;
pub mod equivalence;
pub mod interval;
pub mod mean;
pub mod paired;
pub mod proportion;

mod binomial;
mod error;
mod quantile;
mod rank;

pub use error::StatsError;
pub use interval::Interval;
