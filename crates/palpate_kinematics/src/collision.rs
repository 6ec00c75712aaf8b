//! Collision geometry of links: the URDF primitives and meshes, with meshes
//! resolved to files (relative to the URDF, or `package://` through the
//! model's [`PackagePath`]) and loaded only when a link's geometry is asked for,
//! and their one conversion to parry shapes ([`CollisionShape::to_parry`]),
//! which the planner's collision checks, the testbed's colliders and the
//! grasp generator all use.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use palpate_geometry::convert::vec_to_glam;
use palpate_geometry::math::{Pose, Real, UnitQuaternion, Vector3, pose_from_xyz_rpy};
use palpate_geometry::mesh::TriangleMesh;
use parry3d_f64::shape::{Ball, Capsule, Cuboid, Cylinder, SharedShape};

use crate::error::KinematicsError;
use crate::package_path::PackagePath;

/// The shape of one `<collision>` element, in its own frame.
#[derive(Debug, Clone, PartialEq)]
pub enum CollisionGeometry {
    /// A box centred on the origin.
    Box {
        /// Half the URDF `size` along x, y, z (m).
        half_extents: Vector3<Real>,
    },
    /// A cylinder centred on the origin, its axis along z (URDF convention).
    Cylinder {
        /// Radius (m).
        radius: Real,
        /// Full length along z (m).
        length: Real,
    },
    /// A capsule centred on the origin, its axis along z (URDF 1.2): a
    /// cylinder of `length` capped by two hemispheres.
    Capsule {
        /// Radius (m).
        radius: Real,
        /// Length of the cylindrical part along z (m).
        length: Real,
    },
    /// A sphere centred on the origin.
    Sphere {
        /// Radius (m).
        radius: Real,
    },
    /// A triangle mesh, already scaled.
    Mesh {
        /// The file it was loaded from.
        file: PathBuf,
        /// The URDF `scale` (already applied to the vertices).
        scale: Vector3<Real>,
        /// The scaled mesh, shared between clones.
        mesh: Arc<TriangleMesh>,
    },
}

/// One collision shape of a link.
#[derive(Debug, Clone, PartialEq)]
pub struct CollisionShape {
    /// The shape frame in the link frame (the `<collision><origin>`).
    pub link_from_shape: Pose,
    /// The shape.
    pub geometry: CollisionGeometry,
}

/// A collision shape as parry holds it.
///
/// URDF cylinders and capsules run along their frame's z axis, parry's
/// cylinders along y: `shape_from_parry` turns one onto the other, so the
/// parry shape sits at `link_from_shape * shape_from_parry` in the link.
/// The two are kept apart so that callers compose poses in a fixed order
/// (floating-point products do not associate).
#[derive(Clone)]
pub struct ParryShape {
    /// The URDF shape frame in the link frame.
    pub link_from_shape: Pose,
    /// The parry shape's frame in the URDF shape frame (identity except for
    /// cylinders).
    pub shape_from_parry: Pose,
    /// The shape.
    pub shape: SharedShape,
    /// Radius of a ball about the shape frame's origin enclosing the shape (m).
    pub bounding_radius: Real,
}

impl std::fmt::Debug for ParryShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ParryShape")
            .field("link_from_shape", &self.link_from_shape)
            .field("shape_type", &self.shape.shape_type())
            .field("bounding_radius", &self.bounding_radius)
            .finish_non_exhaustive()
    }
}

impl CollisionShape {
    /// The parry shape of this collision element of `link` in the URDF
    /// `file` (both for errors); see [`crate::Model::link_parry_shapes`].
    ///
    /// # Errors
    /// [`KinematicsError::Mesh`] when a mesh is not a valid triangle mesh for
    /// parry (e.g. no triangles).
    pub fn to_parry(&self, file: &str, link: &str) -> Result<ParryShape, KinematicsError> {
        let identity = Pose::identity();
        let y_to_z = Pose::from_parts(
            Vector3::zeros().into(),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
        );
        let (shape_from_parry, shape, bounding_radius) = match &self.geometry {
            CollisionGeometry::Box { half_extents } => (
                identity,
                SharedShape::new(Cuboid::new(vec_to_glam(half_extents))),
                half_extents.norm(),
            ),
            CollisionGeometry::Cylinder { radius, length } => (
                y_to_z,
                SharedShape::new(Cylinder::new(length / 2.0, *radius)),
                radius.hypot(length / 2.0),
            ),
            CollisionGeometry::Capsule { radius, length } => (
                identity,
                SharedShape::new(Capsule::new_z(length / 2.0, *radius)),
                length / 2.0 + radius,
            ),
            CollisionGeometry::Sphere { radius } => {
                (identity, SharedShape::new(Ball::new(*radius)), *radius)
            }
            CollisionGeometry::Mesh {
                file: path, mesh, ..
            } => {
                let trimesh = mesh.to_parry(path).map_err(|e| KinematicsError::Mesh {
                    file: file.to_owned(),
                    link: link.to_owned(),
                    mesh: path.clone(),
                    reason: e.to_string(),
                })?;
                let radius = mesh
                    .vertices
                    .iter()
                    .map(|v| v.coords.norm())
                    .fold(0.0, Real::max);
                (identity, SharedShape::new(trimesh), radius)
            }
        };
        Ok(ParryShape {
            link_from_shape: self.link_from_shape,
            shape_from_parry,
            shape,
            bounding_radius,
        })
    }
}

/// A `<collision>` as read: everything checked except the mesh file.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RawCollision {
    link_from_shape: Pose,
    geometry: RawGeometry,
}

#[derive(Debug, Clone, PartialEq)]
enum RawGeometry {
    Ready(CollisionGeometry),
    Mesh {
        filename: String,
        scale: Vector3<Real>,
    },
}

/// Checks a `<collision>` element's numbers (positive finite dimensions,
/// finite origin); the mesh file is left for [`resolve_collision`].
pub(crate) fn raw_collision(
    file: &str,
    link: &str,
    c: &urdf_rs::Collision,
) -> Result<RawCollision, KinematicsError> {
    let err = |reason: String| KinematicsError::Link {
        file: file.to_owned(),
        link: link.to_owned(),
        reason: format!("<collision>: {reason}"),
    };
    let (xyz, rpy) = (c.origin.xyz.0, c.origin.rpy.0);
    if xyz.iter().chain(rpy.iter()).any(|v| !v.is_finite()) {
        return Err(err("<origin> has a non-finite value".into()));
    }
    let positive = |what: &str, v: &[Real]| {
        if v.iter().all(|x| x.is_finite() && *x > 0.0) {
            Ok(())
        } else {
            Err(err(format!(
                "{what} must be positive and finite, got {v:?}"
            )))
        }
    };
    let geometry = match &c.geometry {
        urdf_rs::Geometry::Box { size } => {
            positive("box size", &size.0)?;
            RawGeometry::Ready(CollisionGeometry::Box {
                half_extents: Vector3::from(size.0) * 0.5,
            })
        }
        urdf_rs::Geometry::Cylinder { radius, length } => {
            positive("cylinder radius and length", &[*radius, *length])?;
            RawGeometry::Ready(CollisionGeometry::Cylinder {
                radius: *radius,
                length: *length,
            })
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            positive("capsule radius and length", &[*radius, *length])?;
            RawGeometry::Ready(CollisionGeometry::Capsule {
                radius: *radius,
                length: *length,
            })
        }
        urdf_rs::Geometry::Sphere { radius } => {
            positive("sphere radius", &[*radius])?;
            RawGeometry::Ready(CollisionGeometry::Sphere { radius: *radius })
        }
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let scale = scale.map_or([1.0; 3], |s| s.0);
            positive("mesh scale", &scale)?;
            RawGeometry::Mesh {
                filename: filename.clone(),
                scale: Vector3::from(scale),
            }
        }
    };
    Ok(RawCollision {
        link_from_shape: pose_from_xyz_rpy(xyz, rpy),
        geometry,
    })
}

/// Where a URDF's mesh file names resolve: relative paths against
/// `base_dir`, `package://` URIs through `packages`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct MeshSearch<'a> {
    pub(crate) base_dir: Option<&'a Path>,
    pub(crate) packages: &'a PackagePath,
}

/// Resolves the mesh file of a collision (if any) and loads and scales it.
pub(crate) fn resolve_collision(
    file: &str,
    link: &str,
    search: MeshSearch<'_>,
    raw: &RawCollision,
) -> Result<CollisionShape, KinematicsError> {
    let geometry = match &raw.geometry {
        RawGeometry::Ready(g) => g.clone(),
        RawGeometry::Mesh { filename, scale } => {
            let err = |mesh: PathBuf, reason: String| KinematicsError::Mesh {
                file: file.to_owned(),
                link: link.to_owned(),
                mesh,
                reason,
            };
            let path = mesh_path(filename, search).map_err(|r| err(filename.into(), r))?;
            let mut mesh =
                TriangleMesh::load(&path).map_err(|e| err(path.clone(), e.to_string()))?;
            for v in &mut mesh.vertices {
                v.coords.component_mul_assign(scale);
            }
            CollisionGeometry::Mesh {
                file: path,
                scale: *scale,
                mesh: Arc::new(mesh),
            }
        }
    };
    Ok(CollisionShape {
        link_from_shape: raw.link_from_shape,
        geometry,
    })
}

/// The file a URDF mesh `filename` names: a `package://` URI through the
/// package path (the error names every directory searched; the caller's
/// error names the URI), `file://` and plain paths as paths.
fn mesh_path(filename: &str, search: MeshSearch<'_>) -> Result<PathBuf, String> {
    if filename.starts_with("package://") {
        return search.packages.resolve(filename).map_err(|e| e.reason());
    }
    let path = Path::new(filename.strip_prefix("file://").unwrap_or(filename));
    if path.is_absolute() {
        return Ok(path.to_path_buf());
    }
    match search.base_dir {
        Some(dir) => Ok(dir.join(path)),
        None => Err(
            "relative mesh path, but the URDF was given as text without a base \
                     directory"
                .into(),
        ),
    }
}
