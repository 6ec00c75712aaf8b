//! `cargo xtask mug`: generates `scenarios/objects/mug.obj` from the
//! parameters in [`MugParams`] (documented in `docs/mug.md`).
//!
//! Construction, chosen so that the result is one closed, consistently
//! oriented 2-manifold of genus 1 with no overlapping parts (a signed-distance
//! field is built from it):
//! - the body is a surface of revolution of a closed profile (outer bottom,
//!   outer wall, rim annulus, inner wall, inner bottom) on an
//!   (angle x profile) grid, with a single vertex at each pole of the axis;
//! - the handle is a tube of `4k` vertices per ring swept along a circular
//!   arc in the `xz` plane; its end rings ARE the boundary loops of two
//!   `k x k` patches removed from the outer-wall grid, so tube and body share
//!   edges and nothing overlaps.
//!
//! The object frame: origin at the centre of the mug's outer bottom, `z` up
//! along the axis, handle towards `+x`.

use std::f64::consts::PI;
use std::path::PathBuf;

use anyhow::{Context, bail};
use palpate_geometry::math::Point3;
use palpate_geometry::mesh::TriangleMesh;

use crate::mesh_topology::check_closed_oriented;

/// Arguments of `cargo xtask mug`.
#[derive(Debug, clap::Args)]
pub struct MugArgs {
    /// Where to write the OBJ file (relative paths are taken from the
    /// workspace root).
    #[arg(long, default_value = "scenarios/objects/mug.obj")]
    out: PathBuf,
}

/// The mug's shape and tessellation. Lengths in metres.
#[derive(Debug, Clone, PartialEq)]
pub struct MugParams {
    /// Outer radius of the body. Default 0.040 (8 cm diameter).
    pub outer_radius_m: f64,
    /// Height of the body. Default 0.100.
    pub height_m: f64,
    /// Wall thickness. Default 0.005.
    pub wall_m: f64,
    /// Bottom thickness. Default 0.006.
    pub bottom_m: f64,
    /// Segments around the axis. Default 48.
    pub segments: usize,
    /// Grid rows of the outer wall (the handle patches live in them).
    /// Default 30 (3.3 mm each).
    pub outer_rows: usize,
    /// Grid rows of the inner wall. Default 12.
    pub inner_rows: usize,
    /// Rings of each bottom disc, from the axis to the wall. Default 3.
    pub bottom_rings: usize,
    /// Handle patch size `k` in grid cells (the tube has `4k` vertices per
    /// ring). Default 3: a 15.7 mm x 10 mm cross-section.
    pub handle_k: usize,
    /// Outer-wall row of the lower edge of the upper handle patch.
    /// Default 22 (patch centre at z = 0.078).
    pub handle_top_row: usize,
    /// Outer-wall row of the lower edge of the lower handle patch.
    /// Default 5 (patch centre at z = 0.022).
    pub handle_bottom_row: usize,
    /// How far the handle's centre line reaches beyond the outer wall.
    /// Default 0.025 (the outer surface reaches 0.030, the finger gap
    /// between wall and handle is 0.020).
    pub handle_reach_m: f64,
    /// Tube segments along the handle arc. Default 24.
    pub handle_segments: usize,
}

impl Default for MugParams {
    fn default() -> Self {
        Self {
            outer_radius_m: 0.040,
            height_m: 0.100,
            wall_m: 0.005,
            bottom_m: 0.006,
            segments: 48,
            outer_rows: 30,
            inner_rows: 12,
            bottom_rings: 3,
            handle_k: 3,
            handle_top_row: 22,
            handle_bottom_row: 5,
            handle_reach_m: 0.025,
            handle_segments: 24,
        }
    }
}

impl MugParams {
    /// Rejects parameters for which the construction would not give a
    /// closed manifold without self-intersection.
    pub fn validate(&self) -> anyhow::Result<()> {
        let lengths = [
            ("outer_radius_m", self.outer_radius_m),
            ("height_m", self.height_m),
            ("wall_m", self.wall_m),
            ("bottom_m", self.bottom_m),
            ("handle_reach_m", self.handle_reach_m),
        ];
        crate::generated::require_positive(&lengths)?;
        if self.wall_m >= self.outer_radius_m || self.bottom_m >= self.height_m {
            bail!("wall and bottom must be thinner than the body");
        }
        if self.segments < 8 || self.bottom_rings < 1 || self.inner_rows < 1 {
            bail!("tessellation too coarse");
        }
        let k = self.handle_k;
        if k < 1 || k >= self.segments / 2 {
            bail!("handle_k must be in 1..segments/2");
        }
        if self.handle_bottom_row == 0
            || self.handle_bottom_row + k >= self.handle_top_row
            || self.handle_top_row + k >= self.outer_rows
        {
            bail!("handle patches must lie inside the outer wall, apart, with a row between them");
        }
        if self.handle_segments < 4 {
            bail!("handle_segments must be at least 4");
        }
        Ok(())
    }

    /// Height of outer-wall row `j`.
    fn row_z(&self, j: usize) -> f64 {
        self.height_m * j as f64 / self.outer_rows as f64
    }

    /// Centre line of the handle: a circle in the `xz` plane through the
    /// centres of both patches, reaching `handle_reach_m` beyond the wall.
    /// Returns (centre x, centre z, radius, angle at the upper patch).
    pub fn handle_arc(&self) -> (f64, f64, f64, f64) {
        let half = self.handle_k as f64 / 2.0;
        let z_top = self.row_z(self.handle_top_row) + half * self.row_height();
        let z_bottom = self.row_z(self.handle_bottom_row) + half * self.row_height();
        let half_span = (z_top - z_bottom) / 2.0;
        let d = self.handle_reach_m;
        // (u + d)^2 = u^2 + half_span^2, u = R - centre_x.
        let u = (half_span * half_span - d * d) / (2.0 * d);
        let radius = u + d;
        (
            self.outer_radius_m - u,
            (z_top + z_bottom) / 2.0,
            radius,
            half_span.atan2(u),
        )
    }

    fn row_height(&self) -> f64 {
        self.height_m / self.outer_rows as f64
    }
}

/// Writes the mug with the default parameters to `args.out`.
pub fn run(args: &MugArgs) -> anyhow::Result<()> {
    let (text, summary) = obj_text(&MugParams::default())?;
    crate::generated::write(&args.out, &text, &summary)
}

/// The OBJ text of the mug (header with the parameters and checks) and a
/// one-line summary. Fails if the mesh is not a closed oriented manifold.
pub fn obj_text(params: &MugParams) -> anyhow::Result<(String, String)> {
    let mesh = build(params)?;
    let topo = check_closed_oriented(&mesh).context("generated mug is not a closed manifold")?;
    let summary = format!(
        "{} vertices, {} triangles, genus {}, volume {:.4e} m^3",
        topo.vertices,
        topo.faces,
        topo.genus(),
        mesh.signed_volume()
    );
    let header = format!(
        "palpate mug, generated by `cargo xtask mug` (docs/mug.md); do not edit.\n\
         Object frame: origin at the centre of the outer bottom, z up, handle towards +x.\n\
         {params:?}\n{summary}"
    );
    Ok((mesh.to_obj_string(&header), summary))
}

/// Builds the mug mesh (counter-clockwise triangles seen from outside).
pub fn build(p: &MugParams) -> anyhow::Result<TriangleMesh> {
    p.validate()?;
    let n = p.segments;
    let k = p.handle_k;
    let r_out = p.outer_radius_m;
    let r_in = r_out - p.wall_m;
    let nb = p.bottom_rings;

    // The closed profile (r, z), from the outer-bottom pole to the
    // inner-bottom pole. Walking it with the angle increasing gives outward
    // normals (angle tangent x profile tangent points out of the solid).
    let mut profile: Vec<(f64, f64)> = Vec::new();
    for i in 0..=nb {
        profile.push((r_out * i as f64 / nb as f64, 0.0));
    }
    let outer_first = profile.len() - 1; // profile index of outer-wall row 0
    for j in 1..=p.outer_rows {
        profile.push((r_out, p.row_z(j)));
    }
    profile.push((r_in, p.height_m));
    for j in 1..=p.inner_rows {
        let z = p.height_m - (p.height_m - p.bottom_m) * j as f64 / p.inner_rows as f64;
        profile.push((r_in, z));
    }
    for i in 1..=nb {
        profile.push((r_in * (1.0 - i as f64 / nb as f64), p.bottom_m));
    }
    let last = profile.len() - 1;

    // Angles offset by half a patch so the handle patches are centred on +x.
    let phi0 = -PI * k as f64 / n as f64;
    let angle = |i: usize| phi0 + 2.0 * PI * i as f64 / n as f64;

    let mut vertices = vec![Point3::new(0.0, 0.0, 0.0)];
    for &(r, z) in &profile[1..last] {
        for i in 0..n {
            let a = angle(i);
            vertices.push(Point3::new(r * a.cos(), r * a.sin(), z));
        }
    }
    vertices.push(Point3::new(0.0, 0.0, profile[last].1));
    let pole_end = (vertices.len() - 1) as u32;
    let v = |prof: usize, i: usize| -> u32 {
        debug_assert!(prof >= 1 && prof < last);
        ((prof - 1) * n + i % n + 1) as u32
    };

    // Outer-wall grid cells removed for the handle: (row, column).
    let in_patch = |row: usize, col: usize| {
        col < k
            && ((p.handle_top_row..p.handle_top_row + k).contains(&row)
                || (p.handle_bottom_row..p.handle_bottom_row + k).contains(&row))
    };

    let mut triangles: Vec<[u32; 3]> = Vec::new();
    for seg in 0..last {
        for i in 0..n {
            if seg == 0 {
                triangles.push([0, v(1, i + 1), v(1, i)]);
            } else if seg + 1 == last {
                triangles.push([v(seg, i), v(seg, i + 1), pole_end]);
            } else {
                let outer_row = seg.checked_sub(outer_first).filter(|&j| j < p.outer_rows);
                if outer_row.is_some_and(|j| in_patch(j, i)) {
                    continue;
                }
                let (v00, v10, v11, v01) =
                    (v(seg, i), v(seg, i + 1), v(seg + 1, i + 1), v(seg + 1, i));
                triangles.push([v00, v10, v11]);
                triangles.push([v00, v11, v01]);
            }
        }
    }

    // The loop around a patch: 4k points (a, b) in grid units on the square
    // [0, k]^2, counter-clockwise in (column, row) seen from outside.
    let square: Vec<(usize, usize)> = (0..k)
        .map(|m| (m, 0))
        .chain((0..k).map(|m| (k, m)))
        .chain((0..k).map(|m| (k - m, k)))
        .chain((0..k).map(|m| (0, k - m)))
        .collect();
    // Upper patch: the tube leaves it with the arc's radial direction
    // pointing up; at the lower patch that direction points down, so rows
    // are mirrored there and the tube's orientation stays consistent.
    let top_loop: Vec<u32> = square
        .iter()
        .map(|&(a, b)| v(outer_first + p.handle_top_row + b, a))
        .collect();
    let bottom_loop: Vec<u32> = square
        .iter()
        .map(|&(a, b)| v(outer_first + p.handle_bottom_row + (k - b), a))
        .collect();

    let (cx, cz, radius, phi_top) = p.handle_arc();
    let half_width = r_out * (PI * k as f64 / n as f64).sin();
    let half_thickness = k as f64 / 2.0 * p.row_height();
    let segs = p.handle_segments;
    let mut rings: Vec<Vec<u32>> = vec![top_loop];
    for s in 1..segs {
        let phi = phi_top - 2.0 * phi_top * s as f64 / segs as f64;
        let (radial_x, radial_z) = (phi.cos(), phi.sin());
        // Square at the wall, rounded (superellipse, exponent 4) one ring
        // away from it: blends the patch into a comfortable handle.
        let rounding = (s.min(segs - s) as f64 / 2.0).min(1.0);
        let ring = square
            .iter()
            .map(|&(a, b)| {
                let u = 2.0 * a as f64 / k as f64 - 1.0;
                let w = 2.0 * b as f64 / k as f64 - 1.0;
                let scale = 1.0 / (u.powi(4) + w.powi(4)).powf(0.25);
                let blend = 1.0 + rounding * (scale - 1.0);
                let (u, w) = (u * blend, w * blend);
                let along_y = half_width * u;
                let along_radial = radius + half_thickness * w;
                vertices.push(Point3::new(
                    cx + along_radial * radial_x,
                    along_y,
                    cz + along_radial * radial_z,
                ));
                (vertices.len() - 1) as u32
            })
            .collect();
        rings.push(ring);
    }
    rings.push(bottom_loop);
    let m = 4 * k;
    for pair in rings.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        for j in 0..m {
            let j1 = (j + 1) % m;
            triangles.push([a[j], a[j1], b[j1]]);
            triangles.push([a[j], b[j1], b[j]]);
        }
    }

    Ok(crate::mesh_topology::compact(TriangleMesh {
        vertices,
        triangles,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh_topology::{check_closed_oriented, self_intersections};
    use palpate_geometry::math::Vector3;

    fn mug() -> TriangleMesh {
        build(&MugParams::default()).unwrap()
    }

    #[test]
    fn is_closed_oriented_genus_one() {
        let mesh = mug();
        let topo = check_closed_oriented(&mesh).unwrap();
        assert_eq!(topo.euler_characteristic(), 0, "{topo:?}");
        assert_eq!(topo.genus(), 1);
        assert!(
            (2_000..=6_000).contains(&topo.faces),
            "{} triangles",
            topo.faces
        );
    }

    #[test]
    fn volume_is_positive_and_as_designed() {
        let p = MugParams::default();
        let mesh = mug();
        let n = p.segments as f64;
        // Polygonal body: area factor of an n-gon inscribed in the circle.
        let ngon = n / (2.0 * PI) * (2.0 * PI / n).sin();
        let r_in = p.outer_radius_m - p.wall_m;
        let body = PI
            * ngon
            * (p.outer_radius_m.powi(2) * p.height_m - r_in.powi(2) * (p.height_m - p.bottom_m));
        let (_, _, radius, phi_top) = p.handle_arc();
        let section = 2.0
            * p.outer_radius_m
            * (PI * p.handle_k as f64 / n).sin()
            * p.handle_k as f64
            * p.row_height();
        let handle_max = section * radius * 2.0 * phi_top;
        let volume = mesh.signed_volume();
        assert!(volume > 0.0, "faces point inwards: {volume}");
        // The rounded tube loses at most 1 - 2^(-1/2) of its square section.
        assert!(
            volume > body + 0.7 * handle_max && volume < body + 1.02 * handle_max,
            "volume {volume:.4e}, body {body:.4e}, handle <= {handle_max:.4e}"
        );
    }

    #[test]
    fn dimensions_and_frame() {
        let p = MugParams::default();
        let (lo, hi) = mug().bounds();
        let eps = 1e-9;
        assert!(lo.z.abs() < eps && (hi.z - p.height_m).abs() < eps);
        assert!((lo.x + p.outer_radius_m).abs() < 1e-3, "{lo}");
        // Handle towards +x: centre line reach plus half the tube thickness.
        let handle_x =
            p.outer_radius_m + p.handle_reach_m + p.handle_k as f64 / 2.0 * p.row_height();
        assert!((hi.x - handle_x).abs() < 1e-3, "{hi} vs {handle_x}");
        assert!((hi.y - p.outer_radius_m).abs() < 1e-3 && (lo.y + p.outer_radius_m).abs() < 1e-3);
    }

    #[test]
    fn outward_normals_point_away_from_the_axis_on_the_outer_wall() {
        let p = MugParams::default();
        let mesh = mug();
        for t in 0..mesh.triangles.len() {
            let c = mesh.triangles[t]
                .iter()
                .map(|&i| mesh.vertices[i as usize].coords)
                .sum::<Vector3<f64>>()
                / 3.0;
            let radial = Vector3::new(c.x, c.y, 0.0);
            let on_outer_wall = (radial.norm() - p.outer_radius_m).abs() < 2e-3
                && c.z > 0.001
                && c.z < p.height_m - 0.001
                && c.x < p.outer_radius_m * 0.9;
            if on_outer_wall {
                assert!(mesh.triangle_normal(t).dot(&radial) > 0.0, "triangle {t}");
            }
        }
    }

    #[test]
    fn no_two_triangles_intersect() {
        let mesh = mug();
        let hits = self_intersections(&mesh);
        assert!(
            hits.is_empty(),
            "intersecting triangle pairs: {:?}",
            &hits[..hits.len().min(5)]
        );
    }

    #[test]
    fn the_intersection_check_finds_a_crossing() {
        // The same mug twice, the copy shifted by a millimetre: its walls
        // cross the original's everywhere.
        let mut mesh = mug();
        let n = mesh.vertices.len() as u32;
        let shifted: Vec<_> = mesh
            .vertices
            .iter()
            .map(|v| v + Vector3::new(0.001, 0.0, 0.0))
            .collect();
        mesh.vertices.extend(shifted);
        let copy: Vec<_> = mesh.triangles.iter().map(|t| t.map(|i| i + n)).collect();
        mesh.triangles.extend(copy);
        assert!(!self_intersections(&mesh).is_empty());
    }

    #[test]
    fn committed_mesh_is_up_to_date_and_loads_closed() {
        let path = crate::workspace::project_root().join("scenarios/objects/mug.obj");
        let committed = std::fs::read_to_string(&path).unwrap();
        let (generated, _) = obj_text(&MugParams::default()).unwrap();
        assert!(
            committed == generated,
            "{} is stale: run `cargo xtask mug`",
            path.display()
        );
        let loaded = TriangleMesh::load(&path).unwrap();
        let topo = check_closed_oriented(&loaded).unwrap();
        assert_eq!(topo.genus(), 1);
        assert!(loaded.signed_volume() > 0.0);
    }

    #[test]
    fn invalid_parameters_are_rejected() {
        let bad = MugParams {
            handle_top_row: 29,
            ..MugParams::default()
        };
        assert!(build(&bad).is_err());
        let bad = MugParams {
            wall_m: f64::NAN,
            ..MugParams::default()
        };
        assert!(build(&bad).is_err());
    }
}
