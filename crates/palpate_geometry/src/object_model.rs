//! A known rigid object: its mesh, and fast signed-distance and surface-normal
//! queries in the object's own frame.
//!
//! Built once per object ([`ObjectModel::from_mesh`]) from a closed,
//! consistently oriented [`TriangleMesh`]. Queries inside a signed-distance
//! grid (the mesh's bounding box expanded by [`SdfOptions::margin_m`]) cost
//! one trilinear lookup; outside it they fall back to an exact mesh query
//! (the closest triangle by a bounding-volume hierarchy of the mesh's own,
//! `closest.rs`, the sign from parry's pseudo-normals). The normal is the normalised
//! gradient of the signed distance: the outward surface normal at the closest
//! surface point.
//!
//! # Limitations
//! - Inside the grid, distances carry the trilinear interpolation error: at
//!   most about half a cell near edges and creases of the mesh, far less on
//!   smooth parts; in coarse blocks the surface does not cross (see
//!   `grid.rs`) the nodes themselves are interpolated where that looks
//!   harmless (within 0.5 mm at the block's centre). The tests measure both
//!   on the mug (`tests/object_model_grid_error.rs`).
//! - Building costs about 0.4 s of CPU for the 5,148-triangle mug at the
//!   default options (release; more in an unoptimised build): build once
//!   per object and share the model.
//! - The grid's normal is the gradient of the interpolant, so it turns
//!   piecewise-linearly across a cell rather than jumping at the medial axis.
//! - The grid costs `4 bytes` per node; [`SdfOptions::max_grid_nodes`]
//!   bounds it and `from_mesh` refuses a grid that would exceed it.

mod closed;
mod closest;
mod grid;
pub mod primitives;

use std::fmt;
use std::path::{Path, PathBuf};

use parry3d_f64::shape::{TriMesh, TrianglePointLocation};
use rand::RngExt;

use crate::convert::{point_from_glam, point_to_glam, vec_from_glam};
use crate::math::{Point3, Real, Vector3};
use crate::mesh::{MeshError, TriangleMesh};
use crate::rng::SeededRng;
use closest::ClosestPoint;
use grid::SdfGrid;

/// How the signed-distance grid of an [`ObjectModel`] is built.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct SdfOptions {
    /// Edge length of a grid cell (m). Default 0.002 (2 mm): the trilinear
    /// error near the surface stays below 1 mm, the grid of a mug with a
    /// 0.10 m margin holds about 3-4 million nodes (13-16 MB).
    pub cell_size_m: Real,
    /// How far the grid extends beyond the mesh's bounding box on every side
    /// (m). Default 0.10, the observation model's `d_max`: every point within
    /// 0.10 m of the surface lies inside the grid, so a contact likelihood
    /// never needs the (slow) exact query, and a point outside the grid is
    /// known to be further than the margin from the surface.
    pub margin_m: Real,
    /// Largest number of grid nodes allowed (4 bytes each). Default
    /// 16,777,216 (2^24 nodes, 64 MiB).
    pub max_grid_nodes: usize,
}

impl Default for SdfOptions {
    fn default() -> Self {
        Self {
            cell_size_m: 0.002,
            margin_m: 0.10,
            max_grid_nodes: 1 << 24,
        }
    }
}

/// A rigid object: its mesh, its parry `TriMesh`, and a signed-distance grid
/// in the object frame. Immutable once built; share it with `Arc`.
pub struct ObjectModel {
    source: PathBuf,
    mesh: TriangleMesh,
    trimesh: TriMesh,
    /// The exact query's hierarchy over `trimesh`'s triangles.
    closest: ClosestPoint,
    grid: SdfGrid,
    mesh_bounds: (Point3<Real>, Point3<Real>),
    centroid: Point3<Real>,
    bounding_radius: Real,
    /// Cumulative triangle areas, for area-weighted surface sampling.
    cumulative_area: Vec<Real>,
}

impl fmt::Debug for ObjectModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // The mesh and the grid are megabytes: summarise them.
        f.debug_struct("ObjectModel")
            .field("source", &self.source)
            .field("triangles", &self.mesh.triangles.len())
            .field("grid_dims", &self.grid.dims())
            .field("cell_size_m", &self.grid.cell())
            .field("centroid", &self.centroid)
            .field("bounding_radius", &self.bounding_radius)
            .finish_non_exhaustive()
    }
}

impl ObjectModel {
    /// Loads a mesh file (`.obj` / `.stl`) and builds its model.
    pub fn load(path: &Path, options: &SdfOptions) -> Result<Self, MeshError> {
        Self::from_mesh(TriangleMesh::load(path)?, path, options)
    }

    /// Builds the model of `mesh` (object frame = the mesh's frame).
    /// `source_path` names the mesh in errors (`<memory>` for a mesh built
    /// in code).
    ///
    /// # Errors
    /// [`MeshError::Invalid`] if the mesh is empty, non-finite, open,
    /// non-manifold or inside out, if an option is not a positive finite
    /// number, or if the grid would exceed [`SdfOptions::max_grid_nodes`].
    pub fn from_mesh(
        mesh: TriangleMesh,
        source_path: &Path,
        options: &SdfOptions,
    ) -> Result<Self, MeshError> {
        let invalid = |reason: String| MeshError::Invalid {
            path: source_path.to_path_buf(),
            reason,
        };
        if !(options.cell_size_m.is_finite() && options.cell_size_m > 0.0) {
            return Err(invalid(format!(
                "sdf option cell_size_m = {} must be positive and finite",
                options.cell_size_m
            )));
        }
        if !(options.margin_m.is_finite() && options.margin_m >= 0.0) {
            return Err(invalid(format!(
                "sdf option margin_m = {} must be non-negative and finite",
                options.margin_m
            )));
        }
        mesh.validate(source_path)?;
        closed::check_closed_and_oriented(&mesh, source_path)?;
        let trimesh = mesh.to_parry(source_path)?;
        let closest = ClosestPoint::new(&trimesh);
        let (lo, hi) = mesh.bounds();
        let dims = SdfGrid::dims_for(&lo, &hi, options.margin_m, options.cell_size_m);
        let nodes = dims.iter().try_fold(1usize, |acc, &n| acc.checked_mul(n));
        if nodes.is_none_or(|n| n > options.max_grid_nodes) {
            return Err(invalid(format!(
                "sdf grid of {}x{}x{} nodes exceeds max_grid_nodes = {} \
                 (raise cell_size_m or max_grid_nodes)",
                dims[0], dims[1], dims[2], options.max_grid_nodes
            )));
        }
        let grid = SdfGrid::build(
            &lo,
            &hi,
            options.margin_m,
            options.cell_size_m,
            |p, bound| {
                // The bound is a proof, so the bounded query always answers; the
                // unbounded one is only a guard against rounding at the bound.
                exact_query(&trimesh, &closest, p, bound.min(Real::MAX))
                    .or_else(|| exact_query(&trimesh, &closest, p, Real::MAX))
                    .map_or(Real::NAN, |(d, _)| d)
            },
        );
        let centroid = mesh.volume_centroid();
        let bounding_radius = mesh.radius_about(&centroid);
        let mut total = 0.0;
        let cumulative_area = (0..mesh.triangles.len())
            .map(|t| {
                let [a, b, c] = mesh.triangles[t].map(|i| mesh.vertices[i as usize]);
                total += 0.5 * (b - a).cross(&(c - a)).norm();
                total
            })
            .collect();
        Ok(Self {
            source: source_path.to_path_buf(),
            mesh,
            trimesh,
            closest,
            grid,
            mesh_bounds: (lo, hi),
            centroid,
            bounding_radius,
            cumulative_area,
        })
    }

    /// Signed distance (m) from `p` (object frame) to the surface, negative
    /// inside: trilinear grid lookup inside the grid, exact outside.
    #[inline]
    #[must_use]
    pub fn signed_distance(&self, p: &Point3<Real>) -> Real {
        self.grid
            .distance(p)
            .unwrap_or_else(|| self.exact_signed_distance(p))
    }

    /// Signed distance (m) and outward unit normal at the closest surface
    /// point: the normalised gradient of the grid inside the grid, the exact
    /// mesh query outside it (or where the grid's gradient vanishes).
    #[inline]
    #[must_use]
    pub fn distance_and_normal(&self, p: &Point3<Real>) -> (Real, Vector3<Real>) {
        self.grid_distance_and_normal(p)
            .unwrap_or_else(|| self.exact_distance_and_normal(p))
    }

    /// Like [`Self::distance_and_normal`], but `None` when `p` is known to be
    /// further than `max_dist` from the surface. Inside the grid this is one
    /// lookup; outside it, a point further than `max_dist` from the mesh's
    /// bounding box is rejected without a mesh query, and otherwise the exact
    /// query is bounded by `max_dist` (cheap). The contact likelihood's path.
    #[inline]
    #[must_use]
    pub fn distance_and_normal_within(
        &self,
        p: &Point3<Real>,
        max_dist: Real,
    ) -> Option<(Real, Vector3<Real>)> {
        if let Some(hit) = self.grid_distance_and_normal(p) {
            return (hit.0 <= max_dist).then_some(hit);
        }
        self.exact_within(p, max_dist)
    }

    /// Like [`Self::distance_and_normal_within`], but inside the grid the
    /// second value is the gradient of the interpolant, not normalised
    /// (outside the grid, the exact unit normal). Its direction is the
    /// outward normal's, so it serves wherever only the sign of a dot
    /// product with it matters, a square root and a division cheaper. Where
    /// the gradient vanishes (a medial point, no defined normal) it is zero.
    #[inline]
    #[must_use]
    pub fn distance_and_gradient_within(
        &self,
        p: &Point3<Real>,
        max_dist: Real,
    ) -> Option<(Real, Vector3<Real>)> {
        match self.grid.distance_and_gradient(p) {
            Some(hit) => (hit.0 <= max_dist).then_some(hit),
            None => self.exact_within(p, max_dist),
        }
    }

    /// The exact query for a point outside the grid (or where its gradient
    /// vanishes), skipped when the mesh's bounding box alone shows the
    /// surface is further than `max_dist`.
    fn exact_within(&self, p: &Point3<Real>, max_dist: Real) -> Option<(Real, Vector3<Real>)> {
        if !p.coords.iter().all(|c| c.is_finite()) {
            return None;
        }
        let (lo, hi) = &self.mesh_bounds;
        let outside = Vector3::from_fn(|a, _| (lo[a] - p[a]).max(p[a] - hi[a]).max(0.0));
        if outside.norm_squared() > max_dist * max_dist {
            return None;
        }
        exact_query(&self.trimesh, &self.closest, p, max_dist)
    }

    /// Grid lookup with a normalised gradient, `None` outside the grid or
    /// where the gradient vanishes (a flat spot of the interpolant).
    #[inline]
    fn grid_distance_and_normal(&self, p: &Point3<Real>) -> Option<(Real, Vector3<Real>)> {
        let (d, g) = self.grid.distance_and_gradient(p)?;
        let norm = g.norm();
        (norm > 1e-9).then(|| (d, g / norm))
    }

    /// Exact signed distance (m) by a mesh query (about 1.5 us near the
    /// mug): for tests, and for the far field.
    #[must_use]
    pub fn exact_signed_distance(&self, p: &Point3<Real>) -> Real {
        self.exact_distance_and_normal(p).0
    }

    /// Exact signed distance (m) and outward unit normal at the closest
    /// surface point, by a mesh query. On the surface the normal is the
    /// face normal or the angle-weighted pseudo-normal of the edge/vertex.
    /// A non-finite `p` gives `(NaN, 0)`.
    #[must_use]
    pub fn exact_distance_and_normal(&self, p: &Point3<Real>) -> (Real, Vector3<Real>) {
        exact_query(&self.trimesh, &self.closest, p, Real::MAX)
            .unwrap_or((Real::NAN, Vector3::zeros()))
    }

    /// True when `p` lies inside the signed-distance grid.
    #[must_use]
    pub fn grid_contains(&self, p: &Point3<Real>) -> bool {
        self.grid.distance(p).is_some()
    }

    /// How far the grid reaches beyond the mesh's bounding box on its
    /// nearest side (m): a point outside the grid is at least this far from
    /// the surface.
    #[must_use]
    pub fn grid_margin_m(&self) -> Real {
        let (grid_lo, grid_hi) = self.grid_bounds();
        let (mesh_lo, mesh_hi) = self.mesh_bounds();
        (0..3)
            .map(|i| (mesh_lo[i] - grid_lo[i]).min(grid_hi[i] - mesh_hi[i]))
            .fold(Real::INFINITY, Real::min)
            .max(0.0)
    }

    /// The grid's signed distance at `p` (trilinear), `None` outside the
    /// grid, where a point is at least [`Self::grid_margin_m`] from the surface:
    /// for callers that only care about points near the surface and must
    /// not pay for the exact query far from it.
    #[inline]
    #[must_use]
    pub fn grid_distance(&self, p: &Point3<Real>) -> Option<Real> {
        self.grid.distance(p)
    }

    /// The box the grid covers, `(min corner, max corner)`, object frame.
    #[must_use]
    pub fn grid_bounds(&self) -> (Point3<Real>, Point3<Real>) {
        self.grid.bounds()
    }

    /// Node counts of the grid along x, y, z.
    #[must_use]
    pub fn grid_dims(&self) -> [usize; 3] {
        self.grid.dims()
    }

    /// Edge length of a grid cell (m).
    #[must_use]
    pub fn cell_size_m(&self) -> Real {
        self.grid.cell()
    }

    /// Bytes held by the grid's node values.
    #[must_use]
    pub fn grid_memory_bytes(&self) -> usize {
        self.grid.memory_bytes()
    }

    /// The file (or `<memory>`) the model was built from.
    #[must_use]
    pub fn source_path(&self) -> &Path {
        &self.source
    }

    /// The triangle mesh, object frame.
    #[must_use]
    pub fn mesh(&self) -> &TriangleMesh {
        &self.mesh
    }

    /// The parry `TriMesh` (pseudo-normals on), for ray casts and collision.
    #[must_use]
    pub fn trimesh(&self) -> &TriMesh {
        &self.trimesh
    }

    /// Axis-aligned bounds of the mesh, `(min, max)`, object frame.
    #[must_use]
    pub fn mesh_bounds(&self) -> (Point3<Real>, Point3<Real>) {
        self.mesh_bounds
    }

    /// Centre of mass of the enclosed volume at uniform density (object
    /// frame).
    #[must_use]
    pub fn centroid(&self) -> Point3<Real> {
        self.centroid
    }

    /// Largest distance (m) from [`Self::centroid`] to the surface: the
    /// torque scale of grasp quality (GraspIt!'s convention).
    #[must_use]
    pub fn bounding_radius(&self) -> Real {
        self.bounding_radius
    }

    /// Total surface area (m^2).
    #[must_use]
    pub fn surface_area(&self) -> Real {
        self.cumulative_area.last().copied().unwrap_or(0.0)
    }

    /// `n` points drawn uniformly by area on the surface, each with the
    /// outward unit normal of its triangle (object frame).
    pub fn sample_surface(
        &self,
        n: usize,
        rng: &mut SeededRng,
    ) -> Vec<(Point3<Real>, Vector3<Real>)> {
        let total = self.surface_area();
        (0..n)
            .map(|_| {
                let target = rng.random::<Real>() * total;
                let t = self
                    .cumulative_area
                    .partition_point(|&c| c <= target)
                    .min(self.cumulative_area.len() - 1);
                let [a, b, c] = self.mesh.triangles[t].map(|i| self.mesh.vertices[i as usize]);
                // Uniform on the triangle: fold the unit square onto it.
                let (mut u, mut v) = (rng.random::<Real>(), rng.random::<Real>());
                if u + v > 1.0 {
                    (u, v) = (1.0 - u, 1.0 - v);
                }
                let point = a + (b - a) * u + (c - a) * v;
                (point, self.mesh.triangle_normal(t))
            })
            .collect()
    }
}

/// The exact signed distance and outward normal at `p`, or `None` if the
/// surface is further than `max_dist` (or `p` is not finite). The closest
/// point of `closest`'s triangles, signed as parry's `TriMesh` projection
/// signs it: inside when `p` lies behind the pseudo-normal of the closest
/// feature (the face normal, or the angle-weighted normal of an edge or a
/// vertex), which is exact on a closed, oriented mesh.
fn exact_query(
    trimesh: &TriMesh,
    closest: &ClosestPoint,
    p: &Point3<Real>,
    max_dist: Real,
) -> Option<(Real, Vector3<Real>)> {
    let glam_p = point_to_glam(p);
    let (part, proj, location) = closest.closest(glam_p, max_dist)?;
    let pseudo = trimesh.pseudo_normals_if_oriented();
    let feature_normal = match (location, pseudo) {
        (TrianglePointLocation::OnEdge(i, _), Some(pn)) => {
            pn.edges_pseudo_normal[part as usize][i as usize]
        }
        (TrianglePointLocation::OnVertex(i), Some(pn)) => {
            pn.vertices_pseudo_normal[trimesh.indices()[part as usize][i as usize] as usize]
        }
        _ => trimesh.triangle(part).scaled_normal(),
    };
    let is_inside = (glam_p - proj.point).dot(feature_normal) <= 0.0;
    let offset = p - point_from_glam(proj.point);
    let unsigned = offset.norm();
    let d = if is_inside { -unsigned } else { unsigned };
    if unsigned > 1e-10 {
        return Some((d, offset / d));
    }
    // On the surface: the pseudo-normal of the feature, as the inside test
    // uses it.
    Some((
        d,
        vec_from_glam(feature_normal)
            .try_normalize(0.0)
            .unwrap_or_else(Vector3::zeros),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::seeded_rng;

    fn box_model() -> ObjectModel {
        let options = SdfOptions {
            cell_size_m: 0.004,
            margin_m: 0.05,
            ..SdfOptions::default()
        };
        ObjectModel::from_mesh(
            primitives::cuboid([0.05, 0.03, 0.02]),
            Path::new("<box>"),
            &options,
        )
        .unwrap()
    }

    #[test]
    fn the_grid_margin_bounds_every_point_outside_the_grid() {
        let model = box_model();
        let margin = model.grid_margin_m();
        assert!((0.05..0.05 + 0.004 + 1e-9).contains(&margin), "{margin}");
        let mut rng = seeded_rng(9);
        for _ in 0..2000 {
            let p = Point3::new(
                rng.random_range(-0.3..0.3),
                rng.random_range(-0.3..0.3),
                rng.random_range(-0.3..0.3),
            );
            if model.grid_distance(&p).is_none() {
                assert!(model.exact_signed_distance(&p) >= margin - 1e-12, "{p:?}");
            }
        }
    }

    #[test]
    fn object_model_is_send_and_sync() {
        fn shareable<T: Send + Sync>() {}
        shareable::<ObjectModel>();
    }

    #[test]
    fn box_distances_and_normals_are_exact_where_analytic() {
        let model = box_model();
        // In front of the +x face, inside, and beyond the grid.
        let cases = [
            (Point3::new(0.07, 0.0, 0.0), 0.02, Vector3::x()),
            (Point3::new(0.04, 0.0, 0.0), -0.01, Vector3::x()),
            (Point3::new(0.0, 0.0, -0.03), 0.01, -Vector3::z()),
            (Point3::new(0.5, 0.0, 0.0), 0.45, Vector3::x()),
        ];
        for (p, d, n) in cases {
            let (got_d, got_n) = model.distance_and_normal(&p);
            assert!((got_d - d).abs() < 1e-6, "{p}: {got_d} vs {d}");
            assert!((got_n - n).norm() < 1e-6, "{p}: {got_n}");
            assert!((model.exact_signed_distance(&p) - d).abs() < 1e-12);
        }
        assert!(!model.grid_contains(&Point3::new(0.5, 0.0, 0.0)));
    }

    #[test]
    fn exact_normal_on_the_surface_is_the_face_or_pseudo_normal() {
        let model = box_model();
        let (d, n) = model.exact_distance_and_normal(&Point3::new(0.05, 0.01, 0.0));
        assert!(
            d.abs() < 1e-12 && (n - Vector3::x()).norm() < 1e-12,
            "{d} {n}"
        );
        let (_, corner) = model.exact_distance_and_normal(&Point3::new(0.05, 0.03, 0.02));
        assert!(
            (corner.norm() - 1.0).abs() < 1e-12 && corner.iter().all(|&c| c > 0.0),
            "{corner}"
        );
    }

    #[test]
    fn within_rejects_far_points_without_a_query() {
        let model = box_model();
        assert!(
            model
                .distance_and_normal_within(&Point3::new(0.5, 0.0, 0.0), 0.1)
                .is_none()
        );
        assert!(
            model
                .distance_and_normal_within(&Point3::new(0.07, 0.0, 0.0), 0.01)
                .is_none()
        );
        let (d, _) = model
            .distance_and_normal_within(&Point3::new(0.07, 0.0, 0.0), 0.1)
            .unwrap();
        assert!((d - 0.02).abs() < 1e-6);
        // Beyond the grid but within max_dist: the bounded exact query.
        let (d, n) = model
            .distance_and_normal_within(&Point3::new(0.12, 0.0, 0.0), 0.1)
            .unwrap();
        assert!((d - 0.07).abs() < 1e-12 && (n - Vector3::x()).norm() < 1e-12);
        assert!(
            model
                .distance_and_normal_within(&Point3::new(Real::NAN, 0.0, 0.0), 0.1)
                .is_none()
        );
        // The raw gradient points the same way as the normal.
        let q = Point3::new(0.06, 0.025, 0.015);
        let (d, g) = model.distance_and_gradient_within(&q, 0.1).unwrap();
        let (dn, n) = model.distance_and_normal_within(&q, 0.1).unwrap();
        assert_eq!(d, dn);
        assert!((g.normalize() - n).norm() < 1e-12);
        assert!(model.distance_and_gradient_within(&q, 0.001).is_none());
    }

    #[test]
    fn centroid_radius_and_area_of_a_box() {
        let options = SdfOptions {
            cell_size_m: 0.01,
            margin_m: 0.0,
            ..SdfOptions::default()
        };
        let mut mesh = primitives::cuboid([0.05, 0.03, 0.02]);
        for v in &mut mesh.vertices {
            v.x += 1.0;
        }
        let model = ObjectModel::from_mesh(mesh, Path::new("<box>"), &options).unwrap();
        assert!((model.centroid() - Point3::new(1.0, 0.0, 0.0)).norm() < 1e-12);
        let radius = (0.05f64.powi(2) + 0.03f64.powi(2) + 0.02f64.powi(2)).sqrt();
        assert!((model.bounding_radius() - radius).abs() < 1e-12);
        let area = 8.0 * (0.05 * 0.03 + 0.05 * 0.02 + 0.03 * 0.02);
        assert!((model.surface_area() - area).abs() < 1e-12);
    }

    #[test]
    fn surface_samples_lie_on_the_surface_with_outward_normals_and_repeat() {
        let model = box_model();
        let a = model.sample_surface(500, &mut seeded_rng(5));
        let b = model.sample_surface(500, &mut seeded_rng(5));
        assert_eq!(a, b);
        for (p, n) in &a {
            let (d, exact_n) = model.exact_distance_and_normal(&(p + n * 1e-4));
            assert!((d - 1e-4).abs() < 1e-9, "{p} {d}");
            assert!((exact_n - n).norm() < 1e-6);
        }
        // Area weighting: the +-x faces hold 0.03*0.02/(0.0031) of the area.
        let share = a.iter().filter(|(_, n)| n.x.abs() > 0.5).count() as Real / a.len() as Real;
        assert!((share - 0.006 / 0.031).abs() < 0.05, "{share}");
    }

    #[test]
    fn bad_options_and_open_meshes_are_errors_naming_the_source() {
        let bad = SdfOptions {
            cell_size_m: Real::NAN,
            ..SdfOptions::default()
        };
        let err = ObjectModel::from_mesh(primitives::cuboid([0.1; 3]), Path::new("a.obj"), &bad)
            .unwrap_err();
        assert!(
            err.to_string().contains("a.obj") && err.to_string().contains("cell_size_m"),
            "{err}"
        );
        let huge = SdfOptions {
            max_grid_nodes: 1000,
            ..SdfOptions::default()
        };
        let err = ObjectModel::from_mesh(primitives::cuboid([0.1; 3]), Path::new("b.obj"), &huge)
            .unwrap_err();
        assert!(err.to_string().contains("max_grid_nodes"), "{err}");
        let tiny = SdfOptions {
            cell_size_m: 1e-300,
            ..SdfOptions::default()
        };
        let err = ObjectModel::from_mesh(primitives::cuboid([0.1; 3]), Path::new("d.obj"), &tiny)
            .unwrap_err();
        assert!(err.to_string().contains("max_grid_nodes"), "{err}");
        let mut open = primitives::cuboid([0.1; 3]);
        open.triangles.pop();
        assert!(ObjectModel::from_mesh(open, Path::new("c.obj"), &SdfOptions::default()).is_err());
    }
}
