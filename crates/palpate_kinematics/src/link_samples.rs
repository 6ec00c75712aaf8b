//! Sample points on the surface of a link's collision geometry, in the link
//! frame: the one surface sampler of the workspace (the belief update's
//! penetration test, `palpate check`'s clearances and the planner tests'
//! oracle all use it).

use palpate_geometry::math::{Point3, Vector3};

use crate::collision::{CollisionGeometry, CollisionShape};

/// The surface samples of one link and their bounding sphere (link frame).
#[derive(Debug, Clone, PartialEq)]
pub struct LinkSamples {
    /// Sample points on the link's collision surfaces (link frame).
    pub points: Vec<Point3<f64>>,
    /// Centre of the bounding sphere of `points` (link frame).
    pub centre: Point3<f64>,
    /// Radius of that sphere (m).
    pub radius: f64,
}

impl LinkSamples {
    /// Samples every shape of a link about `spacing_m` apart (at least the
    /// corners / a few points per shape). Meshes contribute their vertices.
    /// `None` for a link without collision geometry.
    #[must_use]
    pub fn from_shapes(shapes: &[CollisionShape], spacing_m: f64) -> Option<Self> {
        let mut points = Vec::new();
        for shape in shapes {
            let start = points.len();
            sample_geometry(&shape.geometry, spacing_m, &mut points);
            for p in &mut points[start..] {
                *p = shape.link_from_shape * *p;
            }
        }
        if points.is_empty() {
            return None;
        }
        let (lo, hi) = points.iter().fold(
            (
                Vector3::repeat(f64::INFINITY),
                Vector3::repeat(f64::NEG_INFINITY),
            ),
            |(lo, hi), p| (lo.inf(&p.coords), hi.sup(&p.coords)),
        );
        let centre = Point3::from((lo + hi) * 0.5);
        let radius = points
            .iter()
            .map(|p| (p - centre).norm())
            .fold(0.0, f64::max);
        Some(Self {
            points,
            centre,
            radius,
        })
    }
}

/// How many intervals of at most `spacing` cover `length` (at least 1).
fn intervals(length: f64, spacing: f64) -> usize {
    ((length / spacing).ceil() as usize).max(1)
}

/// `n + 1` evenly spaced values from `-half` to `half`.
fn span(half: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..=n).map(move |i| -half + 2.0 * half * i as f64 / n as f64)
}

fn sample_geometry(geometry: &CollisionGeometry, s: f64, out: &mut Vec<Point3<f64>>) {
    match geometry {
        CollisionGeometry::Box { half_extents: h } => {
            // Each pair of opposite faces, a grid on each.
            for axis in 0..3 {
                let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
                let (nu, nv) = (intervals(2.0 * h[u], s), intervals(2.0 * h[v], s));
                for side in [-1.0, 1.0] {
                    for a in span(h[u], nu) {
                        for b in span(h[v], nv) {
                            let mut p = Point3::origin();
                            p[axis] = side * h[axis];
                            p[u] = a;
                            p[v] = b;
                            out.push(p);
                        }
                    }
                }
            }
        }
        CollisionGeometry::Cylinder { radius, length } => {
            sample_tube(*radius, *length, s, out);
            for z in [-0.5 * length, 0.5 * length] {
                sample_disc(*radius, z, s, out);
            }
        }
        CollisionGeometry::Capsule { radius, length } => {
            sample_tube(*radius, *length, s, out);
            for (z, sign) in [(-0.5 * length, -1.0), (0.5 * length, 1.0)] {
                sample_sphere(
                    *radius,
                    s,
                    out,
                    |d| d.z * sign >= 0.0,
                    Vector3::new(0.0, 0.0, z),
                );
            }
        }
        CollisionGeometry::Sphere { radius } => {
            sample_sphere(*radius, s, out, |_| true, Vector3::zeros());
        }
        CollisionGeometry::Mesh { mesh, .. } => {
            out.extend(mesh.vertices.iter().copied());
        }
    }
}

/// Rings on the side of a z-axis cylinder.
fn sample_tube(radius: f64, length: f64, s: f64, out: &mut Vec<Point3<f64>>) {
    let around = intervals(std::f64::consts::TAU * radius, s).max(6);
    for z in span(0.5 * length, intervals(length, s)) {
        for k in 0..around {
            let a = std::f64::consts::TAU * k as f64 / around as f64;
            out.push(Point3::new(radius * a.cos(), radius * a.sin(), z));
        }
    }
}

/// Concentric rings on a disc at height `z`, its centre included.
fn sample_disc(radius: f64, z: f64, s: f64, out: &mut Vec<Point3<f64>>) {
    out.push(Point3::new(0.0, 0.0, z));
    let rings = intervals(radius, s);
    for r in 1..=rings {
        let rr = radius * r as f64 / rings as f64;
        let around = intervals(std::f64::consts::TAU * rr, s).max(6);
        for k in 0..around {
            let a = std::f64::consts::TAU * k as f64 / around as f64;
            out.push(Point3::new(rr * a.cos(), rr * a.sin(), z));
        }
    }
}

/// A Fibonacci lattice on a sphere (about one point per `s^2` of area), the
/// directions kept by `keep`, shifted by `offset`.
fn sample_sphere(
    radius: f64,
    s: f64,
    out: &mut Vec<Point3<f64>>,
    keep: impl Fn(&Vector3<f64>) -> bool,
    offset: Vector3<f64>,
) {
    let area = 4.0 * std::f64::consts::PI * radius * radius;
    let n = ((area / (s * s)).ceil() as usize).max(12);
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    for i in 0..n {
        let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
        let r = (1.0 - z * z).sqrt();
        let a = golden * i as f64;
        let d = Vector3::new(r * a.cos(), r * a.sin(), z);
        if keep(&d) {
            out.push(Point3::from(offset + radius * d));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use palpate_geometry::math::{Pose, pose_from_xyz_rpy};

    fn shape(geometry: CollisionGeometry, link_from_shape: Pose) -> CollisionShape {
        CollisionShape {
            link_from_shape,
            geometry,
        }
    }

    #[test]
    fn box_samples_lie_on_its_surface_and_cover_it() {
        let h = Vector3::new(0.03, 0.01, 0.02);
        let offset = pose_from_xyz_rpy([0.1, 0.0, 0.0], [0.0, 0.0, 0.5]);
        let samples = LinkSamples::from_shapes(
            &[shape(CollisionGeometry::Box { half_extents: h }, offset)],
            0.005,
        )
        .unwrap();
        for p in &samples.points {
            let local = offset.inverse() * p;
            let on_face = (0..3).any(|a| (local[a].abs() - h[a]).abs() < 1e-12);
            let inside = (0..3).all(|a| local[a].abs() <= h[a] + 1e-12);
            assert!(on_face && inside);
        }
        // Every point of the top face is within half a diagonal of a sample.
        let probe = offset * Point3::new(0.0123, -0.0041, 0.02);
        let nearest = samples
            .points
            .iter()
            .map(|p| (p - probe).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(nearest <= 0.005 * std::f64::consts::FRAC_1_SQRT_2 + 1e-12);
        assert!((samples.centre - offset * Point3::origin()).norm() < 1e-12);
        assert!((samples.radius - h.norm()).abs() < 1e-12);
    }

    #[test]
    fn round_shapes_lie_on_their_surface() {
        let shapes = [
            shape(
                CollisionGeometry::Cylinder {
                    radius: 0.02,
                    length: 0.05,
                },
                Pose::identity(),
            ),
            shape(
                CollisionGeometry::Sphere { radius: 0.015 },
                Pose::identity(),
            ),
            shape(
                CollisionGeometry::Capsule {
                    radius: 0.01,
                    length: 0.04,
                },
                Pose::identity(),
            ),
        ];
        for (i, s) in shapes.iter().enumerate() {
            let samples = LinkSamples::from_shapes(std::slice::from_ref(s), 0.004).unwrap();
            assert!(samples.points.len() > 20);
            for p in &samples.points {
                let dist = match i {
                    0 => {
                        let radial = (p.x * p.x + p.y * p.y).sqrt();
                        let side = (radial - 0.02).abs() < 1e-12 && p.z.abs() <= 0.025 + 1e-12;
                        let cap = (p.z.abs() - 0.025).abs() < 1e-12 && radial <= 0.02 + 1e-12;
                        if side || cap { 0.0 } else { 1.0 }
                    }
                    1 => (p.coords.norm() - 0.015).abs(),
                    _ => {
                        let z = p.z.clamp(-0.02, 0.02);
                        ((p.coords - Vector3::new(0.0, 0.0, z)).norm() - 0.01).abs()
                    }
                };
                assert!(dist < 1e-9, "shape {i}: {p}");
            }
        }
    }

    #[test]
    fn no_shapes_no_samples() {
        assert!(LinkSamples::from_shapes(&[], 0.01).is_none());
    }
}
