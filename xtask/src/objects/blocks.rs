//! Prisms ([`super::extrude`]): a cereal box (a rounded rectangle extruded
//! up), a T-block (a T extruded up, lying flat) and a drill (its side
//! silhouette, a battery base, a grip tilted back and a barrel with a
//! chuck, extruded sideways). Each is one closed manifold of genus 0.
//!
//! The object frame: origin at the centre of the bottom face's bounding
//! rectangle, `z` up; the box's long side along `x`, the T's bar towards
//! `+y`, the drill's chuck towards `+x`.

use anyhow::bail;
use palpate_geometry::math::Point3;
use palpate_geometry::mesh::TriangleMesh;

use super::extrude::{extrude, rounded_rectangle};

/// A cereal box with rounded upright edges. Lengths in metres.
#[derive(Debug, Clone, PartialEq)]
pub struct BoxParams {
    /// Width along `x`. Default 0.190.
    pub length_m: f64,
    /// Depth along `y`, what a hand closes around. Default 0.064.
    pub depth_m: f64,
    /// Height. Default 0.280.
    pub height_m: f64,
    /// Radius of the four upright edges. Default 0.005.
    pub corner_m: f64,
    /// Segments of each rounded edge. Default 4.
    pub corner_segments: usize,
    /// Bands up the sides. Default 14 (2 cm).
    pub rows: usize,
}

impl Default for BoxParams {
    fn default() -> Self {
        Self {
            length_m: 0.190,
            depth_m: 0.064,
            height_m: 0.280,
            corner_m: 0.005,
            corner_segments: 4,
            rows: 14,
        }
    }
}

/// Builds the box.
pub fn build_box(p: &BoxParams) -> anyhow::Result<TriangleMesh> {
    crate::generated::require_positive(&[
        ("length_m", p.length_m),
        ("depth_m", p.depth_m),
        ("height_m", p.height_m),
        ("corner_m", p.corner_m),
    ])?;
    let outline = rounded_rectangle(
        p.length_m / 2.0,
        p.depth_m / 2.0,
        p.corner_m,
        p.corner_segments,
    )?;
    extrude(&outline, p.height_m, p.rows, Point3::new)
}

/// A T-block lying flat: a bar along `x` on top of a stem along `y`.
/// Lengths in metres.
#[derive(Debug, Clone, PartialEq)]
pub struct TBlockParams {
    /// Length of the bar along `x`. Default 0.160.
    pub bar_length_m: f64,
    /// Width of the bar along `y`. Default 0.040.
    pub bar_width_m: f64,
    /// Length of the stem along `y`, below the bar. Default 0.120.
    pub stem_length_m: f64,
    /// Width of the stem along `x`. Default 0.040.
    pub stem_width_m: f64,
    /// Thickness along `z`. Default 0.040.
    pub height_m: f64,
    /// Bands up the sides. Default 2.
    pub rows: usize,
}

impl Default for TBlockParams {
    fn default() -> Self {
        Self {
            bar_length_m: 0.160,
            bar_width_m: 0.040,
            stem_length_m: 0.120,
            stem_width_m: 0.040,
            height_m: 0.040,
            rows: 2,
        }
    }
}

/// Builds the T-block.
pub fn build_t_block(p: &TBlockParams) -> anyhow::Result<TriangleMesh> {
    crate::generated::require_positive(&[
        ("bar_length_m", p.bar_length_m),
        ("bar_width_m", p.bar_width_m),
        ("stem_length_m", p.stem_length_m),
        ("stem_width_m", p.stem_width_m),
        ("height_m", p.height_m),
    ])?;
    if p.stem_width_m >= p.bar_length_m {
        bail!("the stem must be narrower than the bar");
    }
    let (b, s) = (p.bar_length_m / 2.0, p.stem_width_m / 2.0);
    let y0 = -(p.stem_length_m + p.bar_width_m) / 2.0;
    let (y1, y2) = (y0 + p.stem_length_m, -y0);
    let outline = [
        (-s, y0),
        (s, y0),
        (s, y1),
        (b, y1),
        (b, y2),
        (-b, y2),
        (-b, y1),
        (-s, y1),
    ];
    extrude(&outline, p.height_m, p.rows, Point3::new)
}

/// A cordless drill's silhouette in the `xz` plane, extruded along `y`.
/// Lengths in metres, `x` from the centre of the battery base.
#[derive(Debug, Clone, PartialEq)]
pub struct DrillParams {
    /// Length of the battery base along `x`. Default 0.100.
    pub base_length_m: f64,
    /// Height of the battery base. Default 0.035.
    pub base_height_m: f64,
    /// Horizontal width of the grip, what a hand closes around.
    /// Default 0.045.
    pub grip_width_m: f64,
    /// Height of the grip between base and barrel. Default 0.115.
    pub grip_height_m: f64,
    /// How far the grip leans back from upright (rad). Default 0.26
    /// (15 degrees).
    pub grip_tilt_rad: f64,
    /// `x` of the grip's front where it meets the base. Default 0.025.
    pub grip_front_x_m: f64,
    /// Height of the barrel (the motor housing). Default 0.065.
    pub barrel_height_m: f64,
    /// `x` of the barrel's back. Default -0.063.
    pub barrel_back_x_m: f64,
    /// `x` of the barrel's front, where the chuck starts. Default 0.125.
    pub barrel_front_x_m: f64,
    /// Length of the chuck. Default 0.040.
    pub chuck_length_m: f64,
    /// Height of the chuck, centred on the barrel. Default 0.035.
    pub chuck_height_m: f64,
    /// Thickness along `y`. Default 0.050.
    pub thickness_m: f64,
    /// Bands across the thickness. Default 4.
    pub rows: usize,
}

impl Default for DrillParams {
    fn default() -> Self {
        Self {
            base_length_m: 0.100,
            base_height_m: 0.035,
            grip_width_m: 0.045,
            grip_height_m: 0.115,
            grip_tilt_rad: 0.26,
            grip_front_x_m: 0.025,
            barrel_height_m: 0.065,
            barrel_back_x_m: -0.063,
            barrel_front_x_m: 0.125,
            chuck_length_m: 0.040,
            chuck_height_m: 0.035,
            thickness_m: 0.050,
            rows: 4,
        }
    }
}

impl DrillParams {
    /// The silhouette, anticlockwise in `(x, z)`.
    pub fn outline(&self) -> anyhow::Result<Vec<(f64, f64)>> {
        crate::generated::require_positive(&[
            ("base_length_m", self.base_length_m),
            ("base_height_m", self.base_height_m),
            ("grip_width_m", self.grip_width_m),
            ("grip_height_m", self.grip_height_m),
            ("barrel_height_m", self.barrel_height_m),
            ("chuck_length_m", self.chuck_length_m),
            ("chuck_height_m", self.chuck_height_m),
            ("thickness_m", self.thickness_m),
        ])?;
        let half = self.base_length_m / 2.0;
        let bh = self.base_height_m;
        let lean = self.grip_height_m * self.grip_tilt_rad.tan();
        let (front0, back0) = (self.grip_front_x_m, self.grip_front_x_m - self.grip_width_m);
        let (front1, back1) = (front0 - lean, back0 - lean);
        let zb = bh + self.grip_height_m;
        let zt = zb + self.barrel_height_m;
        let zc = (zb + zt) / 2.0;
        let (xf, xr) = (self.barrel_front_x_m, self.barrel_back_x_m);
        let hc = self.chuck_height_m / 2.0;
        let ok = self.grip_tilt_rad.is_finite()
            && (0.0..1.0).contains(&self.grip_tilt_rad)
            && -half < back0
            && front0 < half
            && xr < back1
            && front1 < xf
            && hc < self.barrel_height_m / 2.0;
        if !ok {
            bail!(
                "the grip must stand on the base, under the barrel, the chuck be smaller than it"
            );
        }
        Ok(vec![
            (-half, 0.0),
            (half, 0.0),
            (half, bh),
            (front0, bh),
            (front1, zb),
            (xf, zb),
            (xf, zc - hc),
            (xf + self.chuck_length_m, zc - hc),
            (xf + self.chuck_length_m, zc + hc),
            (xf, zc + hc),
            (xf, zt),
            (xr, zt),
            (xr, zb),
            (back1, zb),
            (back0, bh),
            (-half, bh),
        ])
    }
}

/// Builds the drill.
pub fn build_drill(p: &DrillParams) -> anyhow::Result<TriangleMesh> {
    let outline = p.outline()?;
    let t = p.thickness_m;
    // The rotation about x by +90 degrees takes the outline's plane to xz
    // (a rotation, so faces keep pointing out), centred across y.
    extrude(&outline, t, p.rows, |u, v, w| {
        Point3::new(u, t / 2.0 - w, v)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_drill_leans_back_and_stands_on_its_base() {
        let p = DrillParams::default();
        let mesh = build_drill(&p).unwrap();
        let (lo, hi) = mesh.bounds();
        assert!((hi.y - p.thickness_m / 2.0).abs() < 1e-12 && (lo.y + hi.y).abs() < 1e-12);
        assert!((hi.x - p.barrel_front_x_m - p.chuck_length_m).abs() < 1e-12);
        assert!(lo.z == 0.0);
        // The centre of mass lies over the base.
        let c = mesh.volume_centroid();
        assert!(c.x.abs() < p.base_length_m / 2.0 - 0.01, "{c}");
    }

    #[test]
    fn the_t_block_is_heavier_towards_its_bar() {
        let p = TBlockParams::default();
        let mesh = build_t_block(&p).unwrap();
        let (lo, hi) = mesh.bounds();
        assert!((lo.y + hi.y).abs() < 1e-12 && (lo.x + hi.x).abs() < 1e-12);
        let c = mesh.volume_centroid();
        assert!(c.y > 0.02 && c.x.abs() < 1e-9, "{c}");
    }

    #[test]
    fn a_grip_off_the_base_is_rejected() {
        let p = DrillParams {
            grip_front_x_m: 0.07,
            ..DrillParams::default()
        };
        assert!(build_drill(&p).is_err());
    }
}
