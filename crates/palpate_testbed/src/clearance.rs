//! How far the robot is from anything it could touch, and how fast it can
//! close that gap: what the free-space fast-forward (docs/testbed.md,
//! "Free-space fast-forward") decides with.
//!
//! A touch needs some robot collider within reach of the object or the
//! table. [`Clearance::distance`] is a lower bound on the gap between every
//! robot collider and both, at a configuration: a cheap bound from each
//! collider's bounding sphere first, an exact parry distance only for the
//! colliders whose sphere comes near. [`Clearance::speed_bound`] bounds the
//! speed of every point of every robot collider for given joint speeds: a
//! revolute joint moves a point at most its speed times its distance from
//! the joint's origin, and that distance is at most the sum of the link
//! offsets on the way to the point (the triangle inequality), whatever the
//! configuration. Gap over speed is the time the robot can move without
//! any chance of a contact.

use palpate_geometry::convert::{pose_from_glam, pose_to_glam, vec_to_glam};
use palpate_geometry::math::{Point3, Pose, Real, Vector3};
use palpate_kinematics::{JointKind, JointMotion, LinkId, Model};
use rapier3d_f64::parry::query;
use rapier3d_f64::parry::shape::{Cuboid, Shape, SharedShape};
use rapier3d_f64::prelude::PhysicsWorld;

use crate::robot::RobotBodies;

/// One robot collider: its link, its pose in the link frame, its shape and
/// its bounding sphere (centre in the collider frame).
#[derive(Debug, Clone)]
struct RobotCollider {
    link: usize,
    link_from_collider: Pose,
    shape: SharedShape,
    centre: Point3<Real>,
    radius: Real,
}

/// What is near: the object (at its current true pose) and the table.
pub(crate) struct Surroundings<'a> {
    /// The object's pose in the world.
    pub world_from_object: Pose,
    /// Its shape, or a convex shape around it (the distances to it are
    /// then lower bounds, which is all the fast-forward needs).
    pub object_shape: &'a dyn Shape,
    /// Its bounding sphere: centre (object frame) and radius.
    pub object_sphere: (Point3<Real>, Real),
    /// The table box's pose (its centre) in the world.
    pub world_from_table: Pose,
    /// Its half extents (m).
    pub table_half_extents: Vector3<Real>,
}

/// The robot's colliders and, per joint, the lever bound of its speed.
#[derive(Debug, Clone)]
pub(crate) struct Clearance {
    colliders: Vec<RobotCollider>,
    /// For each model joint: the largest distance from its origin to any
    /// point of a collider it moves, bounded configuration-free (m).
    levers: Vec<Real>,
}

impl Clearance {
    /// The colliders of `robot` in `world` and the joints' levers.
    pub fn new(model: &Model, robot: &RobotBodies, world: &PhysicsWorld) -> Self {
        let colliders: Vec<RobotCollider> = robot
            .colliders
            .iter()
            .filter_map(|&(handle, link)| {
                let collider = world.colliders.get(handle)?;
                let body_from_collider = collider
                    .position_wrt_parent()
                    .map_or_else(Pose::identity, pose_from_glam);
                let (_, body_from_link) = robot.link_body[link];
                let link_from_collider = body_from_link.inverse() * body_from_collider;
                let sphere = collider.shape().compute_local_bounding_sphere();
                let c = sphere.center();
                Some(RobotCollider {
                    link,
                    link_from_collider,
                    shape: collider.shared_shape().clone(),
                    centre: Point3::new(c.x, c.y, c.z),
                    radius: sphere.radius(),
                })
            })
            .collect();
        let mut levers = vec![0.0; model.joints().len()];
        for c in &colliders {
            // From the link's origin (its parent joint's origin) to the
            // farthest point of the collider, then up the tree adding each
            // joint's offset in its parent link.
            let mut reach = (c.link_from_collider * c.centre).coords.norm() + c.radius;
            let mut link = LinkId(c.link);
            while let Some(j) = model.link(link).parent_joint {
                levers[j] = Real::max(levers[j], reach);
                let joint = &model.joints()[j];
                reach += joint.parent_from_joint.translation.vector.norm();
                link = joint.parent;
            }
        }
        Self { colliders, levers }
    }

    /// An upper bound on the speed (m/s) of any point of any robot
    /// collider while each actuated joint `i` moves at most `qd_max[i]`.
    pub fn speed_bound(&self, model: &Model, qd_max: &[Real]) -> Real {
        model
            .joints()
            .iter()
            .zip(&self.levers)
            .map(|(joint, &lever)| {
                let speed = match joint.motion {
                    JointMotion::Fixed => 0.0,
                    JointMotion::Actuated { index } => qd_max[index].abs(),
                    JointMotion::Mimic {
                        leader, multiplier, ..
                    } => (multiplier * qd_max[leader]).abs(),
                };
                match joint.kind {
                    JointKind::Fixed => 0.0,
                    JointKind::Prismatic => speed,
                    JointKind::Revolute | JointKind::Continuous => speed * lever,
                }
            })
            .sum()
    }

    /// A lower bound on the distance (m) from every robot collider, with
    /// its links at `world_from_link`, to the object and the table: the
    /// bounding spheres' gap, and the exact distance where a sphere comes
    /// within `near` of either (0 where parry cannot tell).
    pub fn distance(
        &self,
        world_from_link: &[Pose],
        around: &Surroundings<'_>,
        near: Real,
    ) -> Real {
        let object_centre = around.world_from_object * around.object_sphere.0;
        let object_pose = pose_to_glam(&around.world_from_object);
        let table_pose = pose_to_glam(&around.world_from_table);
        let table_shape = Cuboid::new(vec_to_glam(&around.table_half_extents));
        let mut least = Real::INFINITY;
        for c in &self.colliders {
            let world_from_collider = world_from_link[c.link] * c.link_from_collider;
            let centre = world_from_collider * c.centre;
            let to_object = (centre - object_centre).norm() - c.radius - around.object_sphere.1;
            let to_table = box_distance(
                &around.world_from_table,
                &around.table_half_extents,
                &centre,
            ) - c.radius;
            let collider_pose = pose_to_glam(&world_from_collider);
            let exact = |pose, shape: &dyn Shape| {
                query::distance(&collider_pose, c.shape.as_ref(), pose, shape)
                    .map_or(0.0, |d| d.distance)
            };
            let gap_object = if to_object < near {
                exact(&object_pose, around.object_shape)
            } else {
                to_object
            };
            let gap_table = if to_table < near {
                exact(&table_pose, &table_shape)
            } else {
                to_table
            };
            least = least.min(gap_object).min(gap_table);
        }
        least
    }
}

/// Distance from `point` to the box at `world_from_box` with half extents
/// `half` (0 inside it).
fn box_distance(world_from_box: &Pose, half: &Vector3<Real>, point: &Point3<Real>) -> Real {
    let local = world_from_box.inverse_transform_point(point);
    let outside: Vector3<Real> = local.coords.abs().zip_map(half, |p, h| (p - h).max(0.0));
    // A point inside the box is at 0: a bound, not a signed distance.
    outside.norm()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_point_outside_the_box_is_at_its_euclidean_gap() {
        let (pose, half) = (Pose::identity(), Vector3::new(1.0, 1.0, 0.5));
        assert_eq!(box_distance(&pose, &half, &Point3::new(0.0, 0.0, 1.5)), 1.0);
        let corner = box_distance(&pose, &half, &Point3::new(2.0, 2.0, 0.0));
        assert!((corner - 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(
            box_distance(&pose, &half, &Point3::new(0.2, -0.3, 0.1)),
            0.0
        );
    }
}
