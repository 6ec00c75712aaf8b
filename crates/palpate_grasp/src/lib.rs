//! Grasp quality: the Ferrari-Canny epsilon (L1) and force closure from
//! contact points and normals.
//!
//! [`evaluate`] takes point contacts with friction ([`Contact`]: a point and
//! the surface normal pointing INTO the object) and [`QualityParams`], builds
//! the primitive wrenches of the linearised friction cones ([`wrench`]), takes
//! their 6-D convex hull ([`hull`], pure Rust) and returns [`GraspQuality`]:
//! epsilon, the radius of the largest ball around the origin inside the hull,
//! and whether the grasp is force closure (origin strictly inside). The
//! [`json`] module is the `palpate quality` command's whole job.
//!
//! # Conventions
//! - Friction-cone edges as GraspIt! builds them: `f_i = n + mu (cos a_i t1 +
//!   sin a_i t2)`, `a_i = 2 pi i / m`, not normalised, with `n` the unit
//!   inward normal and `(t1, t2)` from [`wrench::tangent_basis`]. Normals are
//!   normalised first.
//! - Wrench `[f, (p - c) x f / torque_scale]`, `c` =
//!   [`QualityParams::center`]. palpate's torque-scale convention is
//!   GraspIt!'s: the object's radius, the largest distance from the centre of
//!   mass to the object's surface (metres).
//! - epsilon is in units of force (an edge's normal component is 1); 0 when
//!   the origin is not strictly inside the hull, i.e. unless epsilon exceeds
//!   [`FORCE_CLOSURE_REL_TOLERANCE`] times the largest wrench norm.
//! - Wrenches that do not span 6-D (affine rank below 6, measured by SVD)
//!   give epsilon 0 and no force closure.
//!
//! # Example
//! ```
//! use palpate_geometry::math::{Point3, Vector3};
//! use palpate_grasp::{Contact, QualityParams, evaluate};
//!
//! // Contacts at +-x and +-y of a sphere of radius 5 cm, pushing inward.
//! let contacts: Vec<Contact> = [Vector3::x(), -Vector3::x(), Vector3::y(), -Vector3::y()]
//!     .into_iter()
//!     .map(|d| Contact::new(Point3::from(d * 0.05), -d))
//!     .collect();
//! let params = QualityParams { mu: 0.5, edges: 8, torque_scale: 0.05, ..Default::default() };
//! let quality = evaluate(&contacts, &params).unwrap();
//! assert!(quality.force_closure && quality.epsilon > 0.0);
//! ```
//!
//! # Limitations
//! - Point contacts with friction only (hard fingers): no soft-finger
//!   torsional friction, so two antipodal contacts are never force closure
//!   (nothing resists torque about the line through them).
//! - The friction cone is linearised; with `m` edges the cone is the inscribed
//!   pyramid, and the result depends on the tangent frame's rotation about
//!   the normal (e.g. for `m = 4`).
//! - Only the L1 quality (hull of the union of the cones' edges), not the
//!   L-infinity (Minkowski sum) variant; no task wrench space.
//! - Tolerances are relative (`1e-10` of the largest coordinate in the hull,
//!   `1e-9` for the rank and for force closure): grasps closer than that to
//!   the force-closure boundary are reported as not force closure.
//! - The hull is built from scratch on every call, lazily (only the facets
//!   near the origin); its cost grows with the number of wrenches
//!   (contacts times edges): about 80 us for 4 contacts x 8 edges
//!   (release, `docs/results.md#ferrari-canny-hull`), while the full hull of
//!   6 contacts x 64 edges has 357,000 facets and takes about 2 s.
//!   [`wrench::MAX_EDGES`] caps the edges per contact at 64.

pub mod contact;
pub mod error;
pub mod hull;
pub mod json;
pub mod quality;
pub mod wrench;

pub use contact::{Contact, QualityParams};
pub use error::GraspError;
pub use quality::{FORCE_CLOSURE_REL_TOLERANCE, GraspQuality, evaluate, quality_of_wrenches};
