//! `palpate_belief`: the 6-D particle belief over the object pose.
//!
//! What it is: a weighted set of `world_from_object` poses ([`Belief`]) with
//! log weights, the statistics the planner needs (mean, the diagonal
//! covariance `A` and the Mahalanobis distance `d_A` of eq. (6), the
//! hypotheses `p1..pk` of Section III-A), the Bayes update of Section IV-D
//! from what an execution reports ([`update`] with an [`Evidence`] and an
//! [`ObservedRobot`]), the initial fit from a point cloud ([`fit`]), and the
//! support prior that sets a fitted object on its table ([`support`]).
//!
//! How:
//! - Weights live in log space and are normalised by log-sum-exp; resampling
//!   is systematic (low variance) and only when the effective sample size
//!   drops below a fraction of N, followed by roughening: Gaussian jitter in
//!   the tangent space of SE(3) scaled to the belief's own spread ([`tangent`]
//!   fixes how a pose difference becomes a 6-vector).
//! - `p1` is the density maximum found by mean shift over the particles in
//!   the 6-D space scaled by `A`; `p2..pk` are drawn by weight, unjittered.
//! - An update scores every particle in parallel (rayon, no randomness
//!   inside): sensor readings `1 - h` / `h` from the observation model, a
//!   penetration test of the object's surface samples against the robot's
//!   swept volume (a sparse voxel grid built once per update), and a touch
//!   test for the chains that sensed contact. Then [`Belief::apply_scores`]
//!   normalises, detects a collapse (every particle contradicts the
//!   evidence), and resamples.
//!
//! # Limitations
//! - The belief is over rigid poses of one known object; the object is
//!   assumed not to move when touched (the paper's assumption).
//! - Contacts with the environment must not be passed in: they do not update
//!   the belief (Section IV-D); telling them apart is the orchestrator's job.
//! - The rotation part of `A` and of the jitter is a tangent-space
//!   approximation, accurate for spreads well below a half turn.
//! - The no-contact terms `1 - h` are only as good as the observation
//!   model's `h`: with `eta = 1`, `1 - h` is about `lambda d` near a pad and
//!   pushes the belief away from every pad that passed close by; the
//!   authors' `eta` (or `no_contact_exponent = 0`) avoids that
//!   (docs/belief.md#the-1---h-terms-and-eta).
//! - Penetration is resolved to the voxel size (2.5 mm) and the object's
//!   sample spacing (7 mm); mesh collision geometry of robot links is
//!   approximated by its bounding box (the shipped robot has primitives only).
//! - Readings and the sweep use subsampled configurations (by the motion of
//!   the pads and links), not every traversed one.

mod belief;
mod draw;
mod error;
pub mod fit;
mod mode;
mod occupancy;
mod params;
mod resample;
mod reweight;
mod robot;
mod samples;
pub mod support;
pub mod tangent;
mod update;

pub use belief::{Belief, PoseCovariance, log_sum_exp};
pub use draw::draw_particles;
pub use error::BeliefError;
pub use params::{BeliefParams, MAX_PARTICLES, MAX_PER_UPDATE, TouchReading};
pub use reweight::{ParticleScore, UpdateReport};
pub use robot::ObservedRobot;
pub use update::{Evidence, score_particles, update};
