//! A thick-walled bowl as one closed solid of revolution: a flat base, an
//! outer wall curving up along a quarter ellipse to vertical at the rim, a
//! half-round rim, and the inner surface the same quarter ellipse moved
//! in by the wall and up by the bottom (so, point for point, the inner
//! surface lies inside the outer one and the wall cannot cross itself).
//!
//! The object frame: origin at the centre of the base, `z` up.

use std::f64::consts::{FRAC_PI_2, PI};

use anyhow::bail;
use palpate_geometry::mesh::TriangleMesh;

use super::revolve::Lathe;

/// The bowl's shape and tessellation. Lengths in metres.
#[derive(Debug, Clone, PartialEq)]
pub struct BowlParams {
    /// Outer radius at the rim. Default 0.045 (a 9 cm rice bowl).
    pub rim_radius_m: f64,
    /// Height of the rim's top. Default 0.050.
    pub height_m: f64,
    /// Radius of the flat base it stands on. Default 0.022.
    pub base_radius_m: f64,
    /// Wall thickness (the rim is a half-round of this diameter).
    /// Default 0.005.
    pub wall_m: f64,
    /// Bottom thickness. Default 0.006.
    pub bottom_m: f64,
    /// Segments around the axis. Default 64.
    pub segments: usize,
    /// Rings of each bottom disc. Default 4.
    pub bottom_rings: usize,
    /// Rows of each curved wall. Default 16.
    pub wall_rows: usize,
    /// Segments of the rim's half-round. Default 4.
    pub rim_segments: usize,
}

impl Default for BowlParams {
    fn default() -> Self {
        Self {
            rim_radius_m: 0.045,
            height_m: 0.050,
            base_radius_m: 0.022,
            wall_m: 0.005,
            bottom_m: 0.006,
            segments: 64,
            bottom_rings: 4,
            wall_rows: 16,
            rim_segments: 4,
        }
    }
}

impl BowlParams {
    /// The closed profile from the base's centre to the inside's centre.
    pub fn profile(&self) -> anyhow::Result<Vec<(f64, f64)>> {
        crate::generated::require_positive(&[
            ("rim_radius_m", self.rim_radius_m),
            ("height_m", self.height_m),
            ("base_radius_m", self.base_radius_m),
            ("wall_m", self.wall_m),
            ("bottom_m", self.bottom_m),
        ])?;
        let (r, w, b) = (self.rim_radius_m, self.wall_m, self.bottom_m);
        let top = self.height_m - w / 2.0;
        let (base, inner_base) = (self.base_radius_m, self.base_radius_m - w);
        if inner_base <= 0.0 || base >= r || b >= top {
            bail!(
                "the base must be wider than the wall and narrower than the rim, the bottom below it"
            );
        }
        if self.segments < 8 || self.bottom_rings < 1 || self.wall_rows < 1 || self.rim_segments < 1
        {
            bail!("tessellation too coarse");
        }
        let (nb, rows) = (self.bottom_rings as f64, self.wall_rows as f64);
        let mut out: Vec<(f64, f64)> = (0..=self.bottom_rings)
            .map(|i| (base * i as f64 / nb, 0.0))
            .collect();
        // Outer wall: horizontal tangent at the base, vertical at the rim.
        for j in 1..=self.wall_rows {
            let a = FRAC_PI_2 * j as f64 / rows;
            out.push((base + (r - base) * a.sin(), top * (1.0 - a.cos())));
        }
        for i in 1..self.rim_segments {
            let a = PI * i as f64 / self.rim_segments as f64;
            out.push((r - w / 2.0 + w / 2.0 * a.cos(), top + w / 2.0 * a.sin()));
        }
        // Inner wall: the outer one's ellipse, in by w and up by b cos(a).
        for j in 0..=self.wall_rows {
            let a = FRAC_PI_2 * (1.0 - j as f64 / rows);
            out.push((
                inner_base + (r - base) * a.sin(),
                b + (top - b) * (1.0 - a.cos()),
            ));
        }
        for i in 1..=self.bottom_rings {
            out.push((inner_base * (1.0 - i as f64 / nb), b));
        }
        Ok(out)
    }
}

/// Builds the bowl.
pub fn build_bowl(p: &BowlParams) -> anyhow::Result<TriangleMesh> {
    Ok(Lathe::new(p.profile()?, p.segments, 0, &[])?.into_mesh())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_inner_surface_stays_a_wall_inside_the_outer_one() {
        let p = BowlParams::default();
        let profile = p.profile().unwrap();
        let rows = p.wall_rows;
        let outer = &profile[p.bottom_rings..=p.bottom_rings + rows];
        let inner_start = p.bottom_rings + rows + p.rim_segments - 1 + 1;
        let inner: Vec<_> = profile[inner_start..=inner_start + rows]
            .iter()
            .rev()
            .collect();
        for (o, i) in outer.iter().zip(inner) {
            assert!((o.0 - i.0 - p.wall_m).abs() < 1e-12, "{o:?} {i:?}");
            assert!(i.1 >= o.1 - 1e-12, "{o:?} {i:?}");
        }
    }
}
