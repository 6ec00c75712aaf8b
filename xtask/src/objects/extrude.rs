//! Prisms: a simple 2-D outline extruded into a closed solid. The side
//! walls are quads in `rows` bands along the extrusion; each cap is the
//! outline triangulated by ear clipping (the outline's own vertices only,
//! so the caps and the walls share every edge). One extrusion is one
//! closed manifold of genus 0, whatever the outline's shape (L, T, a pan
//! seen from above), which is why the non-round objects are built this way.

use anyhow::bail;
use palpate_geometry::math::Point3;
use palpate_geometry::mesh::TriangleMesh;

/// Twice the signed area of the triangle `a b c` (positive anticlockwise).
fn cross(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> f64 {
    (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0)
}

/// Twice the outline's signed area.
fn signed_area2(outline: &[(f64, f64)]) -> f64 {
    let n = outline.len();
    (0..n)
        .map(|i| {
            let (a, b) = (outline[i], outline[(i + 1) % n]);
            a.0 * b.1 - b.0 * a.1
        })
        .sum()
}

/// Triangles `[i, j, k]` (anticlockwise) covering the anticlockwise simple
/// polygon `outline`, by ear clipping: always the first ear in order, so
/// the result is deterministic. An ear is strictly convex and holds no
/// other outline vertex, inside or on its border.
pub fn triangulate(outline: &[(f64, f64)]) -> anyhow::Result<Vec<[usize; 3]>> {
    let eps = 1e-14;
    let mut left: Vec<usize> = (0..outline.len()).collect();
    let mut out = Vec::with_capacity(outline.len().saturating_sub(2));
    while left.len() > 3 {
        let m = left.len();
        let ear = (0..m).find(|&i| {
            let (a, b, c) = (left[(i + m - 1) % m], left[i], left[(i + 1) % m]);
            let (pa, pb, pc) = (outline[a], outline[b], outline[c]);
            cross(pa, pb, pc) > eps
                && left.iter().all(|&j| {
                    j == a
                        || j == b
                        || j == c
                        || !(cross(pa, pb, outline[j]) >= -eps
                            && cross(pb, pc, outline[j]) >= -eps
                            && cross(pc, pa, outline[j]) >= -eps)
                })
        });
        let Some(i) = ear else {
            bail!("outline is not a simple anticlockwise polygon: no ear left");
        };
        out.push([left[(i + m - 1) % m], left[i], left[(i + 1) % m]]);
        left.remove(i);
    }
    if cross(outline[left[0]], outline[left[1]], outline[left[2]]) <= eps {
        bail!("outline ends in a degenerate triangle");
    }
    out.push([left[0], left[1], left[2]]);
    Ok(out)
}

/// The outline (anticlockwise in `(u, v)`, no two consecutive edges
/// collinear) extruded along `w` from 0 to `depth_m` in `rows` bands, each
/// local point mapped to the object frame by `place`. `place` must be a
/// rigid motion (a rotation, not a reflection: it keeps the faces
/// pointing out).
pub fn extrude(
    outline: &[(f64, f64)],
    depth_m: f64,
    rows: usize,
    place: impl Fn(f64, f64, f64) -> Point3<f64>,
) -> anyhow::Result<TriangleMesh> {
    let n = outline.len();
    if n < 3 || rows < 1 || !(depth_m.is_finite() && depth_m > 0.0) {
        bail!("an extrusion needs 3 outline points, a band and a positive depth");
    }
    if outline
        .iter()
        .any(|p| !(p.0.is_finite() && p.1.is_finite()))
    {
        bail!("outline points must be finite");
    }
    if signed_area2(outline) <= 0.0 {
        bail!("the outline must run anticlockwise");
    }
    for i in 0..n {
        let (a, b, c) = (outline[(i + n - 1) % n], outline[i], outline[(i + 1) % n]);
        if cross(a, b, c).abs() < 1e-14 {
            bail!("outline point {i} is on a straight line with its neighbours");
        }
    }
    let caps = triangulate(outline)?;
    let mut vertices = Vec::with_capacity(n * (rows + 1));
    for r in 0..=rows {
        let w = depth_m * r as f64 / rows as f64;
        vertices.extend(outline.iter().map(|&(u, v)| place(u, v, w)));
    }
    let v = |i: usize, r: usize| (r * n + i % n) as u32;
    let mut triangles = Vec::with_capacity(2 * n * rows + 2 * caps.len());
    // Edge direction x w points out of an anticlockwise outline.
    for r in 0..rows {
        for i in 0..n {
            let (v00, v10, v11, v01) = (v(i, r), v(i + 1, r), v(i + 1, r + 1), v(i, r + 1));
            triangles.push([v00, v10, v11]);
            triangles.push([v00, v11, v01]);
        }
    }
    for &[a, b, c] in &caps {
        // The far cap faces +w (anticlockwise), the near one -w.
        triangles.push([v(a, rows), v(b, rows), v(c, rows)]);
        triangles.push([v(a, 0), v(c, 0), v(b, 0)]);
    }
    Ok(TriangleMesh {
        vertices,
        triangles,
    })
}

/// A rectangle `[-a, a] x [-b, b]` with its corners rounded by quarter
/// circles of radius `corner_m` in `segments` pieces, anticlockwise,
/// starting where the bottom edge meets the corner at `(+a, -b)`.
pub fn rounded_rectangle(
    half_x: f64,
    half_y: f64,
    corner_m: f64,
    segments: usize,
) -> anyhow::Result<Vec<(f64, f64)>> {
    if !(corner_m > 0.0 && corner_m < half_x.min(half_y)) || segments < 1 {
        bail!("a corner radius must be positive and less than the half sides");
    }
    let centres = [
        (
            half_x - corner_m,
            -half_y + corner_m,
            -std::f64::consts::FRAC_PI_2,
        ),
        (half_x - corner_m, half_y - corner_m, 0.0),
        (
            -half_x + corner_m,
            half_y - corner_m,
            std::f64::consts::FRAC_PI_2,
        ),
        (-half_x + corner_m, -half_y + corner_m, std::f64::consts::PI),
    ];
    let mut out = Vec::with_capacity(4 * (segments + 1));
    for (cx, cy, a0) in centres {
        for s in 0..=segments {
            let a = a0 + std::f64::consts::FRAC_PI_2 * s as f64 / segments as f64;
            out.push((cx + corner_m * a.cos(), cy + corner_m * a.sin()));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh_topology::{check_closed_oriented, self_intersections};

    /// An L: the ear clipper must not cut across the notch.
    fn l_outline() -> Vec<(f64, f64)> {
        vec![
            (0.0, 0.0),
            (0.1, 0.0),
            (0.1, 0.03),
            (0.03, 0.03),
            (0.03, 0.1),
            (0.0, 0.1),
        ]
    }

    #[test]
    fn the_caps_cover_the_outline_exactly() {
        let outline = l_outline();
        let tris = triangulate(&outline).unwrap();
        assert_eq!(tris.len(), outline.len() - 2);
        let area: f64 = tris
            .iter()
            .map(|t| cross(outline[t[0]], outline[t[1]], outline[t[2]]) / 2.0)
            .sum();
        assert!((area - signed_area2(&outline) / 2.0).abs() < 1e-15);
        assert!(
            tris.iter()
                .all(|t| cross(outline[t[0]], outline[t[1]], outline[t[2]]) > 0.0)
        );
    }

    #[test]
    fn an_extruded_l_is_a_closed_outward_solid() {
        let mesh = extrude(&l_outline(), 0.04, 3, |u, v, w| Point3::new(u, -w, v)).unwrap();
        let topo = check_closed_oriented(&mesh).unwrap();
        assert_eq!(topo.genus(), 0);
        let area = signed_area2(&l_outline()) / 2.0;
        assert!((mesh.signed_volume() - area * 0.04).abs() < 1e-15);
        assert!(self_intersections(&mesh).is_empty());
    }

    #[test]
    fn clockwise_or_straight_outlines_are_rejected() {
        let mut cw = l_outline();
        cw.reverse();
        assert!(extrude(&cw, 0.04, 1, Point3::new).is_err());
        let straight = vec![(0.0, 0.0), (0.05, 0.0), (0.1, 0.0), (0.0, 0.1)];
        assert!(extrude(&straight, 0.04, 1, Point3::new).is_err());
    }

    #[test]
    fn rounded_rectangles_run_anticlockwise() {
        let r = rounded_rectangle(0.05, 0.02, 0.005, 3).unwrap();
        assert_eq!(r.len(), 16);
        let exact = 0.1 * 0.04 - (4.0 - std::f64::consts::PI) * 0.005f64.powi(2);
        let area = signed_area2(&r) / 2.0;
        assert!(area > 0.0 && area < exact && area > 0.99 * exact, "{area}");
    }
}
