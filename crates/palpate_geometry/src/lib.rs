//! `palpate_geometry`: the one math module every palpate crate imports.
//!
//! - [`math`]: scalar, vector and pose types (`Pose = Isometry3<f64>`), and the
//!   frame-naming convention `a_from_b`.
//! - [`convert`]: the only place that speaks parry/rapier's glam types.
//! - [`metrics`]: SE(3) distances, including Table I's angular metric.
//! - [`mesh`]: triangle meshes loaded from OBJ and STL.
//! - [`point_cloud`]: point clouds, read and written as PLY.
//! - [`pose_spec`]: poses as scenario files write them (`{ xyz, rpy }`).
//! - [`object_model`]: a known rigid object with fast signed-distance and
//!   surface-normal queries.
//! - [`rng`]: the seeded random-number generator every random choice uses.
//! - [`symmetry`]: rotational symmetry about the upright axis: equivalent
//!   poses, errors and yaw modulo the symmetry.
//! - [`topology`]: closed-and-oriented edge check, Euler characteristic.
//!
//! # Limitations
//! - Meshes must be closed and consistently oriented for signed distance to
//!   have a meaningful sign; open meshes load but their inside is undefined.

pub mod convert;
pub mod math;
pub mod mesh;
pub mod metrics;
pub mod object_model;
pub mod point_cloud;
pub mod pose_spec;
pub mod rng;
pub mod symmetry;
pub mod topology;

pub use math::*;
