//! The inputs of a quality evaluation: contacts and the quality parameters.

use palpate_geometry::math::{Point3, Vector3};

/// A point contact between a finger and the object.
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct Contact {
    /// Contact point, in the frame of [`QualityParams::center`] (metres).
    pub point: Point3<f64>,
    /// Surface normal at the contact, pointing INTO the object (the direction
    /// the finger pushes). Need not be unit length: it is normalised.
    pub normal: Vector3<f64>,
}

impl Contact {
    /// A contact at `point` pushing along `normal` (into the object).
    #[must_use]
    pub fn new(point: Point3<f64>, normal: Vector3<f64>) -> Self {
        Self { point, normal }
    }
}

/// Parameters of the Ferrari-Canny quality.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct QualityParams {
    /// Coulomb friction coefficient, `>= 0`. Default 0.4: the friction the
    /// authors' grasp simulator used (docs/authors.md).
    pub mu: f64,
    /// Number of edges of the linearised friction cone, `>= 3`. Default 8, as
    /// GraspIt! uses for point contacts with friction.
    pub edges: usize,
    /// Point torques are taken about, in the contacts' frame (metres): the
    /// object's centre of mass. Default the origin (the object frame's
    /// origin).
    pub center: Point3<f64>,
    /// Length dividing torques so that they are commensurate with forces,
    /// metres, `> 0`. palpate's convention is GraspIt!'s: the object's
    /// radius, the largest distance from the centre of mass to the object's
    /// surface; then a unit force at the farthest surface point can produce
    /// at most a unit scaled torque. Default 0.05 m, a stand-in for a mug:
    /// callers should pass the radius of their object.
    pub torque_scale: f64,
}

impl Default for QualityParams {
    fn default() -> Self {
        Self {
            mu: 0.4,
            edges: 8,
            center: Point3::origin(),
            torque_scale: 0.05,
        }
    }
}
