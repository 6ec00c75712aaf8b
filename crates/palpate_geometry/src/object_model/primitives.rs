//! Closed, outward-oriented primitive meshes built in code: test objects for
//! every crate that needs an `ObjectModel` without a mesh file; and the
//! analytic signed distance of a box, for obstacles kept as boxes (the
//! table).

use crate::math::{Point3, Real, Vector3};
use crate::mesh::TriangleMesh;

/// Signed distance (m) from `p` to the axis-aligned box at `centre` with
/// `half_extents`, negative inside.
#[must_use]
pub fn box_signed_distance(centre: &[Real; 3], half_extents: &[Real; 3], p: &Point3<Real>) -> Real {
    let q = Vector3::from_fn(|i, _| (p[i] - centre[i]).abs() - half_extents[i]);
    let outside = q.map(|v| v.max(0.0)).norm();
    let inside = q.max().min(0.0);
    outside + inside
}

/// An axis-aligned box centred on the origin with the given half extents
/// (m), 12 triangles facing outwards.
#[must_use]
pub fn cuboid(half_extents: [Real; 3]) -> TriangleMesh {
    let [hx, hy, hz] = half_extents;
    let v = |x: Real, y: Real, z: Real| Point3::new(x * hx, y * hy, z * hz);
    TriangleMesh {
        vertices: vec![
            v(-1., -1., -1.),
            v(1., -1., -1.),
            v(1., 1., -1.),
            v(-1., 1., -1.),
            v(-1., -1., 1.),
            v(1., -1., 1.),
            v(1., 1., 1.),
            v(-1., 1., 1.),
        ],
        triangles: vec![
            [0, 2, 1],
            [0, 3, 2],
            [4, 5, 6],
            [4, 6, 7],
            [0, 1, 5],
            [0, 5, 4],
            [1, 2, 6],
            [1, 6, 5],
            [2, 3, 7],
            [2, 7, 6],
            [3, 0, 4],
            [3, 4, 7],
        ],
    }
}

/// A closed cylinder around the z axis, base at `z = 0`, top at
/// `z = height` (like an object standing on a table), its round side
/// approximated by `segments >= 3` flat faces, caps fanned from their centre.
#[must_use]
pub fn cylinder(radius: Real, height: Real, segments: usize) -> TriangleMesh {
    let n = segments.max(3);
    let mut vertices = vec![Point3::new(0.0, 0.0, 0.0), Point3::new(0.0, 0.0, height)];
    for z in [0.0, height] {
        for s in 0..n {
            let angle = std::f64::consts::TAU * s as Real / n as Real;
            vertices.push(Point3::new(radius * angle.cos(), radius * angle.sin(), z));
        }
    }
    let bottom = |s: usize| (2 + s % n) as u32;
    let top = |s: usize| (2 + n + s % n) as u32;
    let mut triangles = Vec::with_capacity(4 * n);
    for s in 0..n {
        triangles.push([0, bottom(s + 1), bottom(s)]);
        triangles.push([1, top(s), top(s + 1)]);
        triangles.push([bottom(s), bottom(s + 1), top(s + 1)]);
        triangles.push([bottom(s), top(s + 1), top(s)]);
    }
    TriangleMesh {
        vertices,
        triangles,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn box_distance_inside_outside_and_corner() {
        let (c, h) = ([0.0, 0.0, 0.0], [1.0, 2.0, 3.0]);
        assert!((box_signed_distance(&c, &h, &Point3::new(0.0, 0.0, 0.0)) + 1.0).abs() < 1e-12);
        assert!((box_signed_distance(&c, &h, &Point3::new(3.0, 0.0, 0.0)) - 2.0).abs() < 1e-12);
        let corner = box_signed_distance(&c, &h, &Point3::new(2.0, 3.0, 3.0));
        assert!((corner - 2.0_f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn primitives_are_closed_with_the_right_volume() {
        let b = cuboid([0.1, 0.2, 0.3]);
        super::super::closed::check_closed_and_oriented(&b, Path::new("<box>")).unwrap();
        assert!((b.signed_volume() - 0.048).abs() < 1e-12);
        let c = cylinder(0.04, 0.1, 64);
        super::super::closed::check_closed_and_oriented(&c, Path::new("<cylinder>")).unwrap();
        // A 64-gon's area is (n/2) r^2 sin(2 pi / n).
        let expected = 32.0 * 0.04f64.powi(2) * (std::f64::consts::TAU / 64.0).sin() * 0.1;
        assert!((c.signed_volume() - expected).abs() < 1e-12);
    }
}
