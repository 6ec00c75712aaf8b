//! Collision checking of a robot configuration: joint limits, every link
//! primitive against the table box and the object at `p1`, and the
//! self-collision pairs.
//!
//! Each test has cheap rejections first (the primitive's enclosing ball
//! against the table box, against the object's bounding ball, and against
//! the object's signed-distance grid; then the separating axes of
//! [`super::separation`], against the table, between self-collision pairs,
//! and on the object mesh's hierarchy and triangles) and an exact parry
//! intersection test only when those fail. The grid's distance carries
//! interpolation error, so its rejection keeps a margin of
//! [`SDF_MARGIN_M`]; the separating axes are exact and change no answer.

use palpate_geometry::convert::{pose_to_glam, rotation_to_glam, vec_to_glam};
use palpate_geometry::math::{Point3, Pose, Real};
use palpate_kinematics::FkScratch;
use parry3d_f64::bounding_volume::BoundingVolume;
use parry3d_f64::math::{Matrix as GlamMatrix, Pose as GlamPose};
use parry3d_f64::partitioning::BvhNode;
use parry3d_f64::query::intersection_test;
use parry3d_f64::shape::Cuboid;
use std::sync::Arc;

use super::environment::Environment;
use super::robot::RobotGeometry;
use super::separation::{Extent, Placed, apart, box_apart, triangle_apart};
use crate::validity::ValidityChecker;

/// Allowance for the signed-distance grid's interpolation error (m) in the
/// cheap rejection against the object: a primitive is sent to the exact test
/// unless the grid says it is clear by more than this.
pub const SDF_MARGIN_M: Real = 0.003;

/// Per-thread scratch of [`RobotChecker`]: forward kinematics, the world
/// pose of every collision primitive and, once a separation test has needed
/// it, the rotation matrix of that pose.
#[derive(Debug, Clone)]
pub struct RobotScratch {
    pub(crate) fk: FkScratch,
    shape_poses: Vec<Pose>,
    shape_rotations: Vec<Option<GlamMatrix>>,
}

impl RobotScratch {
    /// Primitive `index` of the pose last computed, for the separation tests.
    fn placed(&mut self, geometry: &RobotGeometry, index: usize) -> Placed {
        let pose = &self.shape_poses[index];
        let rotation = *self.shape_rotations[index]
            .get_or_insert_with(|| GlamMatrix::from_quat(rotation_to_glam(&pose.rotation)));
        Placed {
            extent: geometry.shapes[index].extent,
            rotation,
            centre: vec_to_glam(&pose.translation.vector),
        }
    }
}

/// The validity checker of full robot configurations (see the module doc).
#[derive(Debug, Clone)]
pub struct RobotChecker {
    geometry: Arc<RobotGeometry>,
    environment: Environment,
    table: Cuboid,
    /// The table in the world, for the separation tests.
    table_placed: Placed,
    object_from_world: Pose,
}

impl RobotChecker {
    /// A checker of `geometry`'s robot in `environment`.
    #[must_use]
    pub fn new(geometry: Arc<RobotGeometry>, environment: Environment) -> Self {
        let table = Cuboid::new(vec_to_glam(&environment.table_half_extents));
        let table_placed = Placed::at(
            Extent::Cuboid(table.half_extents),
            &pose_to_glam(&environment.world_from_table),
        );
        let object_from_world = environment.world_from_object.inverse();
        Self {
            geometry,
            environment,
            table,
            table_placed,
            object_from_world,
        }
    }

    /// The environment checked against.
    #[must_use]
    pub fn environment(&self) -> &Environment {
        &self.environment
    }

    fn hits_table(&self, scratch: &mut RobotScratch, index: usize) -> bool {
        let world_from_shape = &scratch.shape_poses[index];
        let shape = &self.geometry.shapes[index];
        let centre = self
            .environment
            .world_from_table
            .inverse_transform_point(&Point3::from(world_from_shape.translation.vector));
        let h = &self.environment.table_half_extents;
        let outside = (centre.coords.abs() - h).map(|v| v.max(0.0));
        if outside.norm() > shape.radius {
            return false;
        }
        if apart(&self.table_placed, &scratch.placed(&self.geometry, index)) {
            return false;
        }
        // An unsupported pair is reported as a collision: never claim free
        // what was not checked.
        intersection_test(
            &pose_to_glam(&self.environment.world_from_table),
            &self.table,
            &pose_to_glam(&scratch.shape_poses[index]),
            shape.shape.as_ref(),
        )
        .map_or(true, |hit| hit.intersecting)
    }

    fn hits_object(&self, world_from_shape: &Pose, index: usize) -> bool {
        let shape = &self.geometry.shapes[index];
        let object = &self.environment.object;
        let centre = self
            .object_from_world
            .transform_point(&Point3::from(world_from_shape.translation.vector));
        if (centre - object.centroid()).norm() > shape.radius + object.bounding_radius() {
            return false;
        }
        let distance = object.signed_distance(&centre);
        if distance > shape.radius + SDF_MARGIN_M {
            return false;
        }
        if distance < 0.0 {
            return true; // The primitive's centre is inside the object.
        }
        self.hits_object_mesh(world_from_shape, index)
    }

    /// parry's intersection test of primitive `index` with the object's
    /// triangle mesh, with separating-axis rejections of the hierarchy's
    /// boxes and of each triangle before its test: the triangles tested are
    /// among parry's own (those whose box meets the primitive's box in the
    /// object frame), the ones skipped are provably apart, and each is
    /// tested as parry tests it, so the answer is parry's.
    fn hits_object_mesh(&self, world_from_shape: &Pose, index: usize) -> bool {
        let shape = &self.geometry.shapes[index];
        let trimesh = self.environment.object.trimesh();
        let object_from_shape = pose_to_glam(&self.environment.world_from_object)
            .inv_mul(&pose_to_glam(world_from_shape));
        let placed = Placed::at(shape.extent, &object_from_shape);
        let aabb = shape.shape.compute_aabb(&object_from_shape);
        trimesh
            .bvh()
            .leaves(|node: &BvhNode| {
                node.aabb().intersects(&aabb) && !box_apart(node.mins(), node.maxs(), &placed)
            })
            .any(|part| {
                let triangle = trimesh.triangle(part);
                !triangle_apart(&triangle, &placed)
                    && intersection_test(
                        &GlamPose::IDENTITY,
                        &triangle,
                        &object_from_shape,
                        shape.shape.as_ref(),
                    )
                    // An unsupported pair is a collision, as in parry's own
                    // mesh test.
                    .map_or(true, |hit| hit.intersecting)
            })
    }

    fn hits_self(&self, scratch: &mut RobotScratch, a: usize, b: usize) -> bool {
        let (sa, sb) = (&self.geometry.shapes[a], &self.geometry.shapes[b]);
        let poses = &scratch.shape_poses;
        let gap = (poses[a].translation.vector - poses[b].translation.vector).norm();
        if gap > sa.radius + sb.radius {
            return false;
        }
        let placed_a = scratch.placed(&self.geometry, a);
        if apart(&placed_a, &scratch.placed(&self.geometry, b)) {
            return false;
        }
        let poses = &scratch.shape_poses;
        intersection_test(
            &pose_to_glam(&poses[a]),
            sa.shape.as_ref(),
            &pose_to_glam(&poses[b]),
            sb.shape.as_ref(),
        )
        .map_or(true, |hit| hit.intersecting)
    }

    /// What, if anything, `q` collides with (for outcomes, diagnostics and
    /// tests).
    pub fn first_collision(&self, q: &[f64], scratch: &mut RobotScratch) -> Option<Collision> {
        let model = &self.geometry.model;
        let name = |i: usize| model.link_name(self.geometry.shapes[i].link).to_owned();
        self.collision(q, scratch).map(|hit| match hit {
            Hit::Limits => Collision::Limits,
            Hit::Table(i) => Collision::Table { link: name(i) },
            Hit::Object(i) => Collision::Object { link: name(i) },
            Hit::SelfCollision(a, b) => Collision::SelfCollision {
                link: name(a),
                other: name(b),
            },
        })
    }

    /// The first collision of `q`, without allocating.
    fn collision(&self, q: &[f64], scratch: &mut RobotScratch) -> Option<Hit> {
        let model = &self.geometry.model;
        if q.len() != model.dof()
            || !model.within_limits(q)
            || model.forward_kinematics(q, &mut scratch.fk).is_err()
        {
            return Some(Hit::Limits);
        }
        scratch.shape_rotations.fill(None);
        for (i, shape) in self.geometry.shapes.iter().enumerate() {
            let pose = scratch.fk.world_from_link(shape.link) * shape.link_from_shape;
            scratch.shape_poses[i] = pose;
            if self.hits_table(scratch, i) {
                return Some(Hit::Table(i));
            }
            if self.hits_object(&pose, i) {
                return Some(Hit::Object(i));
            }
        }
        self.geometry
            .self_pairs
            .iter()
            .find(|&&(a, b)| self.hits_self(scratch, a, b))
            .map(|&(a, b)| Hit::SelfCollision(a, b))
    }
}

/// What a configuration collides with, by link name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Collision {
    /// The configuration leaves the joint limits or is not finite.
    Limits,
    /// `link` hits the table.
    Table {
        /// The robot link.
        link: String,
    },
    /// `link` hits the object (at `p1`).
    Object {
        /// The robot link.
        link: String,
    },
    /// `link` hits `other`, a link of the robot itself.
    SelfCollision {
        /// One robot link.
        link: String,
        /// The other.
        other: String,
    },
}

impl std::fmt::Display for Collision {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Limits => write!(f, "outside the joint limits or not finite"),
            Self::Table { link } => write!(f, "{link} hits the table"),
            Self::Object { link } => write!(f, "{link} hits the object"),
            Self::SelfCollision { link, other } => write!(f, "{link} hits {other}"),
        }
    }
}

/// What a configuration collides with (indices into the robot's shapes).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Hit {
    Limits,
    Table(usize),
    Object(usize),
    SelfCollision(usize, usize),
}

impl ValidityChecker for RobotChecker {
    type Scratch = RobotScratch;

    fn new_scratch(&self) -> RobotScratch {
        RobotScratch {
            fk: self.geometry.model.new_scratch(),
            shape_poses: vec![Pose::identity(); self.geometry.shapes.len()],
            shape_rotations: vec![None; self.geometry.shapes.len()],
        }
    }

    fn is_valid(&self, state: &[f64], scratch: &mut RobotScratch) -> bool {
        self.collision(state, scratch).is_none()
    }
}
