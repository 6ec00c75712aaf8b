//! The contact observation model of Zito et al. (Section IV-A) and the
//! information-gain factor J of eq. (7).
//!
//! - [`ObservationParams`]: `lambda`, `d_max_m`, `eta`, the [`JVariant`]
//!   and the fault probabilities.
//! - [`Sensor`]: an observed pad, one per pad of the robot's parts
//!   ([`Sensor::pads`]; the scenario's `pad` of a chain). Each sensor's pad
//!   is its link's origin, its outward normal the link's +z.
//! - [`ContactModel`]: for a pad pose and an object hypothesis pose,
//!   `p(y = 1 | x, p) = eta exp(-lambda d)` if `d <= d_max` and the pad's
//!   normal opposes the surface normal, else 0
//!   ([`ContactModel::contact_likelihood`], batched over hypotheses by
//!   [`ContactModel::likelihoods`]); `h(x, p)` stacks it over the pads
//!   ([`ContactModel::expected_observation`]); J of eq. (7)
//!   ([`ContactModel::information_gain_factor`], or [`JAccumulator`] for
//!   observations computed elsewhere).
//! - [`SensorLinks`]: the sensors' links in a kinematic model and their pad
//!   poses from forward kinematics.
//!
//! `d` is the signed distance of the pad origin to the object surface, read
//! from the object's signed-distance grid
//! ([`palpate_geometry::object_model::ObjectModel`]) after moving the pad
//! into the hypothesis' object frame: one grid lookup per pad and
//! hypothesis, no allocation. [`ContactModel`] is immutable and
//! `Send + Sync`; share it between threads.
//!
//! ```
//! use std::{path::Path, sync::Arc};
//! use palpate_geometry::math::{pose_from_xyz_rpy, Pose};
//! use palpate_geometry::object_model::{primitives, ObjectModel, SdfOptions};
//! use palpate_observation::{ContactModel, ObservationParams};
//!
//! let mesh = primitives::cuboid([0.05, 0.05, 0.05]);
//! let object = ObjectModel::from_mesh(mesh, Path::new("<box>"), &SdfOptions::default()).unwrap();
//! let model = ContactModel::new(Arc::new(object), ObservationParams::default()).unwrap();
//! // A pad 2 cm above the box's top face, facing down (+z of the pad = -z world).
//! let pad = pose_from_xyz_rpy([0.0, 0.0, 0.07], [std::f64::consts::PI, 0.0, 0.0]);
//! let p = model.contact_likelihood(&pad, &Pose::identity());
//! assert!((p - (-0.02f64).exp()).abs() < 1e-4);
//! ```
//!
//! # Limitations
//! - Only the pad origin is tested, not the pad's area or the rest of the
//!   link: the paper's model of contacts on the inner surface of fingers.
//! - `h_t(x, x', p) = h(x', p)`, as in the paper's implementation: J looks at
//!   the configuration x' only, not along the motion from x (use
//!   [`JAccumulator`] to build J from sequences).
//! - Penetration (`d < 0`) is clamped to the surface (`d = 0`): the
//!   likelihood saturates at `eta`, it does not grow with depth.
//! - With the authors' `lambda = 1 / m` the likelihood falls only to
//!   `exp(-0.1) = 0.905 eta` at `d_max`: the model is close to an indicator
//!   of "within 10 cm and facing the object".
//! - Distances carry the grid's interpolation error (below half a grid cell
//!   near the surface, measured in `palpate_geometry`'s tests), so `d` near
//!   `d_max` decides the cut-off to within that error.

mod error;
mod information_gain;
mod likelihood;
mod params;
mod sensors;

pub use error::ObservationError;
pub use information_gain::JAccumulator;
pub use likelihood::ContactModel;
pub use params::{JVariant, ObservationParams, Sensor};
pub use sensors::SensorLinks;
