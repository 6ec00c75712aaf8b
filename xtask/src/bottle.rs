//! `cargo xtask bottle`: generates `scenarios/objects/bottle.obj` from the
//! parameters in [`BottleParams`] (documented in `docs/bottle.md`), the
//! object of the second scenario (`scenarios/iiwa_barrett_bottle.toml`).
//!
//! The bottle is a closed solid of revolution (no opening: a capped
//! bottle), so the mesh is one closed, consistently oriented 2-manifold of
//! genus 0. Its profile, from the bottom pole on the axis to the top pole:
//! the bottom disc, a quarter-circle fillet into the body, the straight
//! body wall, a shoulder whose radius falls from the body's to the neck's
//! along half a cosine wave (no kink at either end), the straight neck, a
//! quarter-circle fillet into the flat cap, the cap disc. The profile is
//! swept on an (angle x profile) grid with a single vertex at each pole.
//!
//! The object frame: origin at the centre of the bottom, `z` up along the
//! axis; the first vertex of every ring lies on `+x`.

use std::f64::consts::PI;
use std::path::PathBuf;

use anyhow::{Context, bail};
use palpate_geometry::math::Point3;
use palpate_geometry::mesh::TriangleMesh;

use crate::mesh_topology::check_closed_oriented;

/// Arguments of `cargo xtask bottle`.
#[derive(Debug, clap::Args)]
pub struct BottleArgs {
    /// Where to write the OBJ file (relative paths are taken from the
    /// workspace root).
    #[arg(long, default_value = "scenarios/objects/bottle.obj")]
    out: PathBuf,
}

/// The bottle's shape and tessellation. Lengths in metres.
#[derive(Debug, Clone, PartialEq)]
pub struct BottleParams {
    /// Radius of the body. Default 0.033 (6.6 cm diameter, a 0.5 l bottle).
    pub radius_m: f64,
    /// Total height, bottom to cap. Default 0.22.
    pub height_m: f64,
    /// Height where the straight body wall ends and the shoulder begins.
    /// Default 0.14.
    pub body_height_m: f64,
    /// Height where the shoulder ends and the neck begins. Default 0.185.
    pub neck_height_m: f64,
    /// Radius of the neck and cap. Default 0.0135 (2.7 cm diameter).
    pub neck_radius_m: f64,
    /// Radius of the fillet between bottom and body. Default 0.006.
    pub bottom_fillet_m: f64,
    /// Radius of the fillet between neck and cap. Default 0.003.
    pub cap_fillet_m: f64,
    /// Segments around the axis. Default 48 (4.3 mm at the body).
    pub segments: usize,
    /// Rings of the bottom disc, from the axis to the fillet. Default 4.
    pub bottom_rings: usize,
    /// Rings of the cap disc. Default 2.
    pub cap_rings: usize,
    /// Segments of each fillet's quarter circle. Default 4.
    pub fillet_segments: usize,
    /// Rows of the body wall. Default 30 (4.5 mm each).
    pub body_rows: usize,
    /// Rows of the shoulder. Default 16.
    pub shoulder_rows: usize,
    /// Rows of the neck. Default 6.
    pub neck_rows: usize,
}

impl Default for BottleParams {
    fn default() -> Self {
        Self {
            radius_m: 0.033,
            height_m: 0.22,
            body_height_m: 0.14,
            neck_height_m: 0.185,
            neck_radius_m: 0.0135,
            bottom_fillet_m: 0.006,
            cap_fillet_m: 0.003,
            segments: 48,
            bottom_rings: 4,
            cap_rings: 2,
            fillet_segments: 4,
            body_rows: 30,
            shoulder_rows: 16,
            neck_rows: 6,
        }
    }
}

impl BottleParams {
    /// Rejects parameters for which the profile would not be a simple
    /// curve rising from the bottom pole to the top pole (and so the mesh
    /// not a closed manifold without self-intersection).
    pub fn validate(&self) -> anyhow::Result<()> {
        let lengths = [
            ("radius_m", self.radius_m),
            ("height_m", self.height_m),
            ("body_height_m", self.body_height_m),
            ("neck_height_m", self.neck_height_m),
            ("neck_radius_m", self.neck_radius_m),
            ("bottom_fillet_m", self.bottom_fillet_m),
            ("cap_fillet_m", self.cap_fillet_m),
        ];
        crate::generated::require_positive(&lengths)?;
        if self.neck_radius_m >= self.radius_m {
            bail!("the neck must be narrower than the body");
        }
        if self.bottom_fillet_m >= self.radius_m.min(self.body_height_m)
            || self.cap_fillet_m >= self.neck_radius_m
        {
            bail!("a fillet must be smaller than the radius it rounds");
        }
        if !(self.bottom_fillet_m < self.body_height_m
            && self.body_height_m < self.neck_height_m
            && self.neck_height_m < self.height_m - self.cap_fillet_m)
        {
            bail!("heights must rise: bottom fillet < body < neck < height - cap fillet");
        }
        if self.segments < 8
            || self.bottom_rings < 1
            || self.cap_rings < 1
            || self.fillet_segments < 1
            || self.body_rows < 1
            || self.shoulder_rows < 1
            || self.neck_rows < 1
        {
            bail!("tessellation too coarse");
        }
        Ok(())
    }

    /// The closed profile (r, z), from the bottom pole to the top pole, z
    /// never decreasing along it.
    #[must_use]
    pub fn profile(&self) -> Vec<(f64, f64)> {
        let (r, rn) = (self.radius_m, self.neck_radius_m);
        let (fb, fc) = (self.bottom_fillet_m, self.cap_fillet_m);
        let mut out = Vec::new();
        for i in 0..=self.bottom_rings {
            out.push(((r - fb) * i as f64 / self.bottom_rings as f64, 0.0));
        }
        // Bottom fillet: centre (r - fb, fb), from straight down to outwards.
        for i in 1..=self.fillet_segments {
            let a = -PI / 2.0 + PI / 2.0 * i as f64 / self.fillet_segments as f64;
            out.push((r - fb + fb * a.cos(), fb + fb * a.sin()));
        }
        for j in 1..=self.body_rows {
            let t = j as f64 / self.body_rows as f64;
            out.push((r, fb + (self.body_height_m - fb) * t));
        }
        let shoulder = self.neck_height_m - self.body_height_m;
        for j in 1..=self.shoulder_rows {
            let t = j as f64 / self.shoulder_rows as f64;
            let radius = rn + (r - rn) * (1.0 + (PI * t).cos()) / 2.0;
            out.push((radius, self.body_height_m + shoulder * t));
        }
        let neck_top = self.height_m - fc;
        for j in 1..=self.neck_rows {
            let t = j as f64 / self.neck_rows as f64;
            out.push((rn, self.neck_height_m + (neck_top - self.neck_height_m) * t));
        }
        // Cap fillet: centre (rn - fc, height - fc), from outwards to up.
        for i in 1..=self.fillet_segments {
            let a = PI / 2.0 * i as f64 / self.fillet_segments as f64;
            out.push((rn - fc + fc * a.cos(), neck_top + fc * a.sin()));
        }
        for i in 1..=self.cap_rings {
            let t = 1.0 - i as f64 / self.cap_rings as f64;
            out.push(((rn - fc) * t, self.height_m));
        }
        out
    }

    /// The volume of the smooth solid the profile approximates (m^3).
    #[must_use]
    pub fn design_volume(&self) -> f64 {
        let (r, rn) = (self.radius_m, self.neck_radius_m);
        let (fb, fc) = (self.bottom_fillet_m, self.cap_fillet_m);
        // A quarter-circle fillet of radius f whose centre is at radius a:
        // pi * int_0^f (a + sqrt(f^2 - u^2))^2 du.
        let fillet =
            |a: f64, f: f64| PI * (a * a * f + a * PI * f * f / 2.0 + 2.0 * f.powi(3) / 3.0);
        let body = PI * r * r * (self.body_height_m - fb);
        // r(t) = m + amp cos(pi t) over the shoulder: int_0^1 r^2 dt = m^2 + amp^2 / 2.
        let (m, amp) = ((r + rn) / 2.0, (r - rn) / 2.0);
        let shoulder = PI * (self.neck_height_m - self.body_height_m) * (m * m + amp * amp / 2.0);
        let neck = PI * rn * rn * (self.height_m - fc - self.neck_height_m);
        fillet(r - fb, fb) + body + shoulder + neck + fillet(rn - fc, fc)
    }

    /// The exact volume of the polygonal solid the mesh is: each profile
    /// segment sweeps a frustum of a regular `segments`-gon (its side faces
    /// are planar trapezoids, so the two triangles of each are exact).
    #[must_use]
    pub fn polygonal_volume(&self) -> f64 {
        let n = self.segments as f64;
        let ngon = n / (2.0 * PI) * (2.0 * PI / n).sin();
        self.profile()
            .windows(2)
            .map(|w| {
                let ((r0, z0), (r1, z1)) = (w[0], w[1]);
                PI * ngon * (z1 - z0) * (r0 * r0 + r0 * r1 + r1 * r1) / 3.0
            })
            .sum()
    }
}

/// Writes the bottle with the default parameters to `args.out`.
pub fn run(args: &BottleArgs) -> anyhow::Result<()> {
    let (text, summary) = obj_text(&BottleParams::default())?;
    crate::generated::write(&args.out, &text, &summary)
}

/// The OBJ text of the bottle (header with the parameters and checks) and
/// a one-line summary. Fails if the mesh is not a closed oriented manifold
/// or its volume is not the polygonal solid's of the profile.
pub fn obj_text(params: &BottleParams) -> anyhow::Result<(String, String)> {
    let mesh = build(params)?;
    let topo = check_closed_oriented(&mesh).context("generated bottle is not a closed manifold")?;
    let volume = mesh.signed_volume();
    if (volume - params.polygonal_volume()).abs() > 1e-9 {
        bail!(
            "generated bottle's volume {volume:.6e} m^3 is not its profile's {:.6e} m^3",
            params.polygonal_volume()
        );
    }
    let summary = format!(
        "{} vertices, {} triangles, genus {}, volume {volume:.4e} m^3 (smooth design {:.4e})",
        topo.vertices,
        topo.faces,
        topo.genus(),
        params.design_volume()
    );
    let header = format!(
        "palpate bottle, generated by `cargo xtask bottle` (docs/bottle.md); do not edit.\n\
         Object frame: origin at the centre of the bottom, z up along the axis.\n\
         {params:?}\n{summary}"
    );
    Ok((mesh.to_obj_string(&header), summary))
}

/// Builds the bottle mesh (counter-clockwise triangles seen from outside).
pub fn build(p: &BottleParams) -> anyhow::Result<TriangleMesh> {
    p.validate()?;
    let n = p.segments;
    let profile = p.profile();
    let last = profile.len() - 1;
    let mut vertices = vec![Point3::new(0.0, 0.0, 0.0)];
    for &(r, z) in &profile[1..last] {
        for i in 0..n {
            let a = 2.0 * PI * i as f64 / n as f64;
            vertices.push(Point3::new(r * a.cos(), r * a.sin(), z));
        }
    }
    vertices.push(Point3::new(0.0, 0.0, profile[last].1));
    let top = (vertices.len() - 1) as u32;
    // Vertex `i` (mod n) of the ring of profile point `k` (1 ..= last - 1).
    let v = |k: usize, i: usize| ((k - 1) * n + i % n + 1) as u32;
    // Walking the profile with the angle increasing gives outward normals
    // (angle tangent x profile tangent points out of the solid).
    let mut triangles = Vec::with_capacity(2 * n * last);
    for seg in 0..last {
        for i in 0..n {
            if seg == 0 {
                triangles.push([0, v(1, i + 1), v(1, i)]);
            } else if seg + 1 == last {
                triangles.push([v(seg, i), v(seg, i + 1), top]);
            } else {
                let (v00, v10, v11, v01) =
                    (v(seg, i), v(seg, i + 1), v(seg + 1, i + 1), v(seg + 1, i));
                triangles.push([v00, v10, v11]);
                triangles.push([v00, v11, v01]);
            }
        }
    }
    Ok(TriangleMesh {
        vertices,
        triangles,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh_topology::{check_closed_oriented, self_intersections};
    use palpate_geometry::math::Vector3;

    fn bottle() -> TriangleMesh {
        build(&BottleParams::default()).unwrap()
    }

    #[test]
    fn is_closed_oriented_genus_zero() {
        let topo = check_closed_oriented(&bottle()).unwrap();
        assert_eq!(topo.euler_characteristic(), 2, "{topo:?}");
        assert_eq!(topo.genus(), 0);
        assert!(
            (2_000..=10_000).contains(&topo.faces),
            "{} triangles",
            topo.faces
        );
    }

    #[test]
    fn volume_is_positive_and_as_designed() {
        let p = BottleParams::default();
        let volume = bottle().signed_volume();
        assert!(volume > 0.0, "faces point inwards: {volume}");
        // The mesh is exactly the polygonal solid of revolution ...
        let polygonal = p.polygonal_volume();
        assert!(
            (volume - polygonal).abs() < 1e-12,
            "mesh {volume:.6e} vs polygonal {polygonal:.6e}"
        );
        // ... which is the smooth bottle less the chords' area: 48 segments
        // lose 0.29 % of each disc, the fillets' and shoulder's chords less.
        let design = p.design_volume();
        let ratio = volume / design;
        assert!(
            (0.994..0.9975).contains(&ratio),
            "{volume:.6e} / {design:.6e} = {ratio}"
        );
        // A 0.5 l bottle's size.
        assert!((5.0e-4..6.5e-4).contains(&design), "{design:.4e} m^3");
    }

    #[test]
    fn dimensions_and_frame() {
        let p = BottleParams::default();
        let (lo, hi) = bottle().bounds();
        let eps = 1e-9;
        assert!(
            lo.z.abs() < eps && (hi.z - p.height_m).abs() < eps,
            "{lo} {hi}"
        );
        assert!((hi.x - p.radius_m).abs() < eps, "{hi}");
        assert!((lo.x + p.radius_m).abs() < eps, "{lo}");
        assert!(hi.y <= p.radius_m + eps && lo.y >= -p.radius_m - eps);
        assert!(hi.y > p.radius_m * 0.99 && lo.y < -p.radius_m * 0.99);
    }

    #[test]
    fn the_profile_rises_and_stays_off_the_axis() {
        let p = BottleParams::default();
        let profile = p.profile();
        assert_eq!(profile[0], (0.0, 0.0));
        assert_eq!(*profile.last().unwrap(), (0.0, p.height_m));
        for w in profile.windows(2) {
            assert!(w[1].1 >= w[0].1, "z falls: {w:?}");
            assert!(w[0] != w[1], "repeated point {w:?}");
        }
        for &(r, _) in &profile[1..profile.len() - 1] {
            assert!(r > 1e-4 && r <= p.radius_m + 1e-12, "radius {r}");
        }
    }

    #[test]
    fn outward_normals_point_away_from_the_axis_on_the_body() {
        let p = BottleParams::default();
        let mesh = bottle();
        let mut checked = 0;
        for t in 0..mesh.triangles.len() {
            let c = mesh.triangles[t]
                .iter()
                .map(|&i| mesh.vertices[i as usize].coords)
                .sum::<Vector3<f64>>()
                / 3.0;
            let radial = Vector3::new(c.x, c.y, 0.0);
            if c.z > p.bottom_fillet_m && c.z < p.body_height_m {
                assert!(mesh.triangle_normal(t).dot(&radial) > 0.0, "triangle {t}");
                checked += 1;
            }
            if c.z < 1e-9 {
                assert!(mesh.triangle_normal(t).z < -0.99, "bottom triangle {t}");
            }
        }
        assert_eq!(checked, 2 * p.segments * p.body_rows);
    }

    #[test]
    fn no_two_triangles_intersect() {
        let hits = self_intersections(&bottle());
        assert!(
            hits.is_empty(),
            "intersecting triangle pairs: {:?}",
            &hits[..hits.len().min(5)]
        );
    }

    #[test]
    fn committed_mesh_is_up_to_date_and_loads_closed() {
        let path = crate::workspace::project_root().join("scenarios/objects/bottle.obj");
        let committed = std::fs::read_to_string(&path).unwrap();
        let (generated, _) = obj_text(&BottleParams::default()).unwrap();
        assert!(
            committed == generated,
            "{} is stale: run `cargo xtask bottle`",
            path.display()
        );
        let loaded = TriangleMesh::load(&path).unwrap();
        let topo = check_closed_oriented(&loaded).unwrap();
        assert_eq!(topo.genus(), 0);
        assert!(loaded.signed_volume() > 0.0);
    }

    #[test]
    fn invalid_parameters_are_rejected() {
        let defaults = BottleParams::default;
        for bad in [
            BottleParams {
                neck_radius_m: 0.04,
                ..defaults()
            },
            BottleParams {
                body_height_m: 0.2,
                ..defaults()
            },
            BottleParams {
                radius_m: f64::NAN,
                ..defaults()
            },
            BottleParams {
                cap_fillet_m: 0.02,
                ..defaults()
            },
            BottleParams {
                segments: 3,
                ..defaults()
            },
        ] {
            assert!(build(&bad).is_err(), "{bad:?}");
        }
    }
}
