//! What the reach planner must not touch: the table and the object at its
//! most likely pose `p1`.
//!
//! The other hypotheses are deliberately not obstacles: touching the object
//! where it might be is how the robot learns (Section IV-B).

use palpate_geometry::math::{Pose, Real, Vector3};
use palpate_geometry::object_model::ObjectModel;
use std::sync::Arc;

/// The obstacles of one planning query.
#[derive(Debug, Clone)]
pub struct Environment {
    /// Pose of the table box's centre in the world (robot base) frame.
    pub world_from_table: Pose,
    /// Half extents of the table box along its own axes (m).
    pub table_half_extents: Vector3<Real>,
    /// The object model (signed distance in its own frame, mesh).
    pub object: Arc<ObjectModel>,
    /// The object's pose at hypothesis `p1`.
    pub world_from_object: Pose,
}
