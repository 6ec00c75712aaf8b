//! Fixtures of the initial-fit tests and bench: the scenario's mug, and a
//! ray-casting depth camera with a table, a floor and depth noise growing
//! with the square of the depth.

#![allow(dead_code)] // Each test binary uses a different part of the fixtures.

use std::f64::consts::PI;

use std::path::Path;
use std::sync::LazyLock;

use palpate_geometry::mesh::TriangleMesh;
use palpate_geometry::object_model::{ObjectModel, SdfOptions};
use palpate_geometry::point_cloud::PointCloud;
use palpate_geometry::rng::seeded_rng;
use palpate_geometry::{Point3, Pose, Real, Vector3, pose_from_xyz_rpy};

use rand_distr::{Distribution, Normal};

/// Height of the mug (m), from `docs/mug.md`.
pub const BODY_HEIGHT: Real = 0.10;
/// Table top height in the world (m).
pub const TABLE_Z: Real = 0.72;

/// The scenario's mug, `scenarios/objects/mug.obj` (object frame: origin at
/// the centre of the outer bottom, z up, handle towards +x), with the
/// scenario's 2 mm grid (a 3 mm grid's interpolation error, up to 1.5 mm at
/// edges, trips the 1 mm free-space tolerance near the handle) and a 5 cm
/// margin that holds the mug's bounding sphere (the fit's free-space march
/// stays in the grid) and builds quickly. Built once per test binary.
pub fn mug() -> &'static ObjectModel {
    static MUG: LazyLock<ObjectModel> = LazyLock::new(load_mug);
    &MUG
}

fn load_mug() -> ObjectModel {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/objects/mug.obj");
    let options = SdfOptions {
        cell_size_m: 0.002,
        margin_m: 0.05,
        ..SdfOptions::default()
    };
    ObjectModel::load(&path, &options).expect("scenarios/objects/mug.obj")
}

/// A pinhole depth camera looking at a target; depth noise `a z^2` and
/// dropout beyond 75 deg incidence as in `palpate_testbed`'s camera.
#[derive(Debug, Clone, Copy)]
pub struct Camera {
    /// Optical centre in the world (m).
    pub eye: Point3<Real>,
    /// The point the optical axis passes through.
    pub target: Point3<Real>,
    /// Image width and height (px).
    pub size: (usize, usize),
    /// Horizontal field of view (rad).
    pub fov_x: Real,
    /// Depth noise standard deviation at 1 m (m); it grows with depth^2.
    pub noise_at_1m: Real,
}

impl Camera {
    /// A 320x240 camera with a 58 deg field of view (an Xtion's) at
    /// `distance` from `target`, `elevation` above the horizontal, seen from
    /// the world direction `azimuth` (rad, about z).
    pub fn looking_at(
        target: Point3<Real>,
        distance: Real,
        elevation: Real,
        azimuth: Real,
    ) -> Self {
        let dir = Vector3::new(
            elevation.cos() * azimuth.cos(),
            elevation.cos() * azimuth.sin(),
            elevation.sin(),
        );
        Self {
            eye: target + distance * dir,
            target,
            size: (320, 240),
            fov_x: 58.0_f64.to_radians(),
            noise_at_1m: 0.0015,
        }
    }
}

/// A scene: the object at `world_from_object` on a 1.2 x 0.8 m table whose
/// top is at [`TABLE_Z`], centred under the object, over a floor at z = 0.
pub struct Scene<'a> {
    /// The object's mesh.
    pub mesh: &'a TriangleMesh,
    /// Its pose.
    pub world_from_object: Pose,
}

impl Scene<'_> {
    /// The cloud the camera sees, world frame, with depth noise drawn from
    /// `seed`.
    pub fn render(&self, camera: &Camera, seed: u64) -> PointCloud {
        let mut rng = seeded_rng(seed);
        let triangles: Vec<[Point3<Real>; 3]> = self
            .mesh
            .triangles
            .iter()
            .map(|t| t.map(|i| self.world_from_object * self.mesh.vertices[i as usize]))
            .collect();
        let centre = self.world_from_object * Point3::new(0.0, 0.0, BODY_HEIGHT / 2.0);
        let bound = 0.1;
        let forward = (camera.target - camera.eye).normalize();
        let right = forward.cross(&Vector3::z()).normalize();
        let down = forward.cross(&right);
        let (w, h) = camera.size;
        let focal = (w as Real / 2.0) / (camera.fov_x / 2.0).tan();
        let table_centre = self.world_from_object.translation.vector;
        let mut points = Vec::new();
        for v in 0..h {
            for u in 0..w {
                let x = (u as Real + 0.5 - w as Real / 2.0) / focal;
                let y = (v as Real + 0.5 - h as Real / 2.0) / focal;
                let dir = (forward + x * right + y * down).normalize();
                let mut best = Real::INFINITY;
                let mut normal = Vector3::z();
                // Table top, a finite rectangle, over the floor.
                if dir.z < 0.0 {
                    let t = (TABLE_Z - camera.eye.z) / dir.z;
                    let p = camera.eye + t * dir;
                    if (p.x - table_centre.x).abs() < 0.6 && (p.y - table_centre.y).abs() < 0.4 {
                        best = t;
                    }
                    let floor = -camera.eye.z / dir.z;
                    best = best.min(floor);
                }
                // The mug, only for rays near its bounding sphere.
                let to_centre = centre - camera.eye;
                let along = to_centre.dot(&dir);
                if (to_centre - along * dir).norm() < bound {
                    for tri in &triangles {
                        if let Some(t) = ray_triangle(&camera.eye, &dir, tri)
                            && t < best
                        {
                            best = t;
                            normal = (tri[1] - tri[0]).cross(&(tri[2] - tri[0])).normalize();
                        }
                    }
                }
                // A structured-light sensor loses surfaces seen at grazing
                // incidence (beyond 75 deg from the normal), like the
                // testbed's camera.
                let grazing = dir.dot(&normal).abs() < 75.0_f64.to_radians().cos();
                if best.is_finite() && !grazing {
                    let depth = best * dir.dot(&forward);
                    let sigma = camera.noise_at_1m * depth * depth;
                    let noise = Normal::new(0.0, sigma)
                        .expect("finite sigma")
                        .sample(&mut rng);
                    points.push(camera.eye + (best + noise / dir.dot(&forward)) * dir);
                }
            }
        }
        PointCloud::new(points)
    }
}

/// Moller-Trumbore: the ray parameter of the hit, if any (both faces).
fn ray_triangle(o: &Point3<Real>, d: &Vector3<Real>, tri: &[Point3<Real>; 3]) -> Option<Real> {
    let e1 = tri[1] - tri[0];
    let e2 = tri[2] - tri[0];
    let p = d.cross(&e2);
    let det = e1.dot(&p);
    if det.abs() < 1e-14 {
        return None;
    }
    let s = o - tri[0];
    let u = s.dot(&p) / det;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(&e1);
    let v = d.dot(&q) / det;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = e2.dot(&q) / det;
    (t > 1e-9).then_some(t)
}

/// The mug standing on the table at `(x, y)` with yaw `yaw` (rad).
pub fn mug_on_table(x: Real, y: Real, yaw: Real) -> Pose {
    pose_from_xyz_rpy([x, y, TABLE_Z], [0.0, 0.0, yaw])
}

/// The yaw of a particle: the heading of its object x axis (the handle) in
/// the world's horizontal plane.
pub fn yaw_of(pose: &Pose) -> Real {
    let x = pose.rotation * Vector3::x();
    x.y.atan2(x.x)
}

/// Circular standard deviation (rad) of angles: `sqrt(-2 ln R)` with `R` the
/// mean resultant length; 0 for identical angles, unbounded for uniform ones.
pub fn circular_std(angles: &[Real]) -> Real {
    let n = angles.len() as Real;
    let (s, c) = angles
        .iter()
        .fold((0.0, 0.0), |(s, c), a| (s + a.sin(), c + a.cos()));
    let r = (s * s + c * c).sqrt() / n;
    (-2.0 * r.max(1e-12).ln()).sqrt()
}

/// Wraps an angle to (-pi, pi].
pub fn wrap(a: Real) -> Real {
    let w = a.rem_euclid(2.0 * PI);
    if w > PI { w - 2.0 * PI } else { w }
}
