//! Vessels with handles: the mugs, the espresso cup, the jug (a spout
//! pressed out of the rim) and the saucepan (a long stub handle). Each is a
//! thick-walled vessel swept from one closed profile (outer bottom, a
//! rounded foot, the straight outer wall, a half-round rim, the inner wall,
//! the inner bottom) with its handle stitched into patches of the outer
//! wall ([`super::revolve`], [`super::tube`]): one closed manifold, as the
//! mug of `xtask/src/mug.rs`, whose construction this generalises.
//!
//! The object frame: origin at the centre of the outer bottom, `z` up along
//! the axis, the handle towards `+x` (the jug's spout towards `-x`).

use std::f64::consts::{FRAC_PI_2, PI};

use anyhow::bail;
use palpate_geometry::math::Point3;
use palpate_geometry::mesh::TriangleMesh;

use super::revolve::{Lathe, PatchFrame};
use super::tube::{CentreLine, Piece, stitch_handle, stitch_stub};

/// A thick-walled vessel open at the top. Lengths in metres.
#[derive(Debug, Clone, PartialEq)]
pub struct VesselParams {
    /// Outer radius of the straight wall.
    pub outer_radius_m: f64,
    /// Height of the top of the rim.
    pub height_m: f64,
    /// Wall thickness (the rim is a half-round of this diameter).
    pub wall_m: f64,
    /// Bottom thickness.
    pub bottom_m: f64,
    /// Radius of the rounded edge between the outer bottom and the wall
    /// (the flat bottom the vessel stands on ends there).
    pub bottom_fillet_m: f64,
    /// Segments around the axis.
    pub segments: usize,
    /// Rings of each bottom disc.
    pub bottom_rings: usize,
    /// Segments of the foot's quarter circle.
    pub fillet_segments: usize,
    /// Rows of the straight outer wall (handle patches are cut from them).
    pub outer_rows: usize,
    /// Rows of the inner wall.
    pub inner_rows: usize,
    /// Segments of the rim's half-round.
    pub rim_segments: usize,
}

impl VesselParams {
    /// Rejects parameters for which the profile would cross itself.
    pub fn validate(&self) -> anyhow::Result<()> {
        crate::generated::require_positive(&[
            ("outer_radius_m", self.outer_radius_m),
            ("height_m", self.height_m),
            ("wall_m", self.wall_m),
            ("bottom_m", self.bottom_m),
            ("bottom_fillet_m", self.bottom_fillet_m),
        ])?;
        let (r, w, f) = (self.outer_radius_m, self.wall_m, self.bottom_fillet_m);
        if w >= r / 2.0 || self.bottom_m >= self.wall_top() - f {
            bail!("wall and bottom must be thinner than the vessel");
        }
        if f >= r - w || f >= self.wall_top() {
            bail!("the foot's fillet must be smaller than the vessel");
        }
        // The cavity's bottom corner (r - w, bottom) must lie above the
        // rounded foot there.
        let foot_at_cavity = if f > w {
            f - (f * f - (f - w) * (f - w)).sqrt()
        } else {
            0.0
        };
        if self.bottom_m <= foot_at_cavity {
            bail!("the bottom is too thin for the foot's fillet");
        }
        if self.segments < 8
            || self.bottom_rings < 1
            || self.fillet_segments < 1
            || self.outer_rows < 1
            || self.inner_rows < 1
            || self.rim_segments < 1
        {
            bail!("tessellation too coarse");
        }
        Ok(())
    }

    /// Height where the straight walls end and the half-round rim begins.
    fn wall_top(&self) -> f64 {
        self.height_m - self.wall_m / 2.0
    }

    /// Height of outer-wall row `j` (row 0 at the top of the foot).
    #[must_use]
    pub fn row_z(&self, j: usize) -> f64 {
        let f = self.bottom_fillet_m;
        f + (self.wall_top() - f) * j as f64 / self.outer_rows as f64
    }

    /// The closed profile (r, z) from the outer-bottom pole to the
    /// inner-bottom pole, and the profile index of outer-wall row 0.
    #[must_use]
    pub fn profile(&self) -> (Vec<(f64, f64)>, usize) {
        let (r, w, f) = (self.outer_radius_m, self.wall_m, self.bottom_fillet_m);
        let (nb, top) = (self.bottom_rings, self.wall_top());
        let mut out: Vec<(f64, f64)> = (0..=nb)
            .map(|i| ((r - f) * i as f64 / nb as f64, 0.0))
            .collect();
        for i in 1..=self.fillet_segments {
            let a = -FRAC_PI_2 + FRAC_PI_2 * i as f64 / self.fillet_segments as f64;
            out.push((r - f + f * a.cos(), f + f * a.sin()));
        }
        // The quarter circle's end, exactly on the wall (no rounding off
        // the vertical the handle patches need).
        if let Some(end) = out.last_mut() {
            *end = (r, f);
        }
        let outer_first = out.len() - 1;
        for j in 1..=self.outer_rows {
            out.push((r, self.row_z(j)));
        }
        for i in 1..self.rim_segments {
            let a = PI * i as f64 / self.rim_segments as f64;
            out.push((r - w / 2.0 + w / 2.0 * a.cos(), top + w / 2.0 * a.sin()));
        }
        out.push((r - w, top));
        for j in 1..=self.inner_rows {
            let t = j as f64 / self.inner_rows as f64;
            out.push((r - w, top - (top - self.bottom_m) * t));
        }
        for i in 1..=nb {
            out.push(((r - w) * (1.0 - i as f64 / nb as f64), self.bottom_m));
        }
        (out, outer_first)
    }
}

/// A loop handle from an upper to a lower patch of the outer wall: out of
/// the wall, a bend down, straight down, a bend back, into the wall. With
/// a corner radius of half the span or more it is a round (D-shaped) loop,
/// with a small one a square-ish one.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopHandleParams {
    /// Patch size `k` in grid cells (the section is `k` columns by `k`
    /// rows of the outer wall; the tube has `4k` vertices per ring).
    pub k: usize,
    /// Outer-wall row of the lower edge of the lower patch.
    pub bottom_row: usize,
    /// Outer-wall row of the lower edge of the upper patch.
    pub top_row: usize,
    /// Length of the straight stubs out of and back into the wall (m).
    pub stub_m: f64,
    /// Radius of the two bends (m); at least half the patches' span makes
    /// them one half circle.
    pub corner_radius_m: f64,
    /// Tube segments along the handle.
    pub segments: usize,
}

/// A pouring lip: the top of the wall around `-x` pressed outwards and
/// lifted, smoothly (a raised cosine in the angle, a square ramp in the
/// height), so the cross-sections stay star-shaped about the axis and the
/// walls cannot cross.
#[derive(Debug, Clone, PartialEq)]
pub struct SpoutParams {
    /// Half the angle the lip spans about `-x` (rad).
    pub half_width_rad: f64,
    /// Radial growth at the rim on `-x`, a fraction of the radius.
    pub flare: f64,
    /// How much the rim rises on `-x` (m).
    pub lift_m: f64,
    /// Height where the lip starts (m).
    pub from_z_m: f64,
}

impl SpoutParams {
    fn validate(&self, vessel: &VesselParams) -> anyhow::Result<()> {
        crate::generated::require_positive(&[
            ("half_width_rad", self.half_width_rad),
            ("flare", self.flare),
            ("lift_m", self.lift_m),
            ("from_z_m", self.from_z_m),
        ])?;
        // Clear of the handle on +x (its patches span far less than pi/2).
        if self.half_width_rad >= FRAC_PI_2 || self.from_z_m >= vessel.height_m {
            bail!("the spout must lie on the side opposite the handle, below the rim");
        }
        Ok(())
    }

    /// The lip's shape at `angle` (1 on `-x`, 0 beyond the half width)
    /// times its ramp at height `z` (0 below `from_z_m`, 1 at the rim).
    fn weight(&self, angle: f64, z: f64, height: f64) -> f64 {
        let off = PI - angle.abs();
        if off >= self.half_width_rad || z <= self.from_z_m {
            return 0.0;
        }
        let across = 0.5 * (1.0 + (PI * off / self.half_width_rad).cos());
        let up = ((z - self.from_z_m) / (height - self.from_z_m)).min(1.0);
        across * up * up
    }
}

/// A mug, cup or jug: a vessel with a loop handle on `+x` and, for a jug,
/// a spout on `-x`.
#[derive(Debug, Clone, PartialEq)]
pub struct CupParams {
    /// The body.
    pub vessel: VesselParams,
    /// The handle.
    pub handle: LoopHandleParams,
    /// The pouring lip, if any.
    pub spout: Option<SpoutParams>,
}

impl CupParams {
    /// A tall mug (8.2 cm across, 12.5 cm tall) with a round handle:
    /// patches of 3 x 3 cells (a 16 x 10 mm section) centred at z = 0.035
    /// and 0.095, joined by a half circle of radius 3.0 cm after 3 mm
    /// stubs (a 2.8 cm finger gap).
    #[must_use]
    pub fn tall_mug() -> Self {
        Self {
            vessel: VesselParams {
                outer_radius_m: 0.041,
                height_m: 0.125,
                wall_m: 0.005,
                bottom_m: 0.007,
                bottom_fillet_m: 0.004,
                segments: 48,
                bottom_rings: 3,
                fillet_segments: 3,
                outer_rows: 36,
                inner_rows: 14,
                rim_segments: 4,
            },
            handle: LoopHandleParams {
                k: 3,
                bottom_row: 8,
                top_row: 26,
                stub_m: 0.003,
                corner_radius_m: 1.0,
                segments: 32,
            },
            spout: None,
        }
    }

    /// An espresso cup (6 cm across, 6.2 cm tall) with a small loop
    /// handle: 2 x 2 cell patches (an 8 x 5 mm section) centred at
    /// z = 0.018 and 0.044, a half circle of radius 1.3 cm (a 1.4 cm gap).
    #[must_use]
    pub fn espresso_cup() -> Self {
        Self {
            vessel: VesselParams {
                outer_radius_m: 0.030,
                height_m: 0.062,
                wall_m: 0.004,
                bottom_m: 0.006,
                bottom_fillet_m: 0.004,
                segments: 48,
                bottom_rings: 3,
                fillet_segments: 3,
                outer_rows: 24,
                inner_rows: 10,
                rim_segments: 3,
            },
            handle: LoopHandleParams {
                k: 2,
                bottom_row: 5,
                top_row: 16,
                stub_m: 0.003,
                corner_radius_m: 1.0,
                segments: 24,
            },
            spout: None,
        }
    }

    /// A wide, low mug (9 cm across, 9 cm tall) with a square-ish handle:
    /// 3 x 3 cell patches (a 15 x 9.5 mm section) centred at z = 0.022
    /// and 0.070, 1.8 cm stubs, bends of radius 8 mm and a straight
    /// upright between (a 2.1 cm gap).
    #[must_use]
    pub fn wide_mug() -> Self {
        Self {
            vessel: VesselParams {
                outer_radius_m: 0.045,
                height_m: 0.090,
                wall_m: 0.005,
                bottom_m: 0.007,
                bottom_fillet_m: 0.005,
                segments: 56,
                bottom_rings: 3,
                fillet_segments: 3,
                outer_rows: 26,
                inner_rows: 10,
                rim_segments: 4,
            },
            handle: LoopHandleParams {
                k: 3,
                bottom_row: 4,
                top_row: 19,
                stub_m: 0.018,
                corner_radius_m: 0.008,
                segments: 36,
            },
            spout: None,
        }
    }

    /// A jug (9 cm across, 17 cm tall) with a big handle, 4 x 4 cell
    /// patches (a 20 x 15 mm section) centred at z = 0.039 and 0.142, 2 cm
    /// stubs and bends (a 3.3 cm gap), and a lip on `-x` over 0.7 rad to
    /// either side, 22 % wider and 6 mm higher at the rim.
    #[must_use]
    pub fn jug() -> Self {
        Self {
            vessel: VesselParams {
                outer_radius_m: 0.045,
                height_m: 0.170,
                wall_m: 0.005,
                bottom_m: 0.008,
                bottom_fillet_m: 0.006,
                segments: 56,
                bottom_rings: 3,
                fillet_segments: 3,
                outer_rows: 44,
                inner_rows: 16,
                rim_segments: 4,
            },
            handle: LoopHandleParams {
                k: 4,
                bottom_row: 7,
                top_row: 35,
                stub_m: 0.020,
                corner_radius_m: 0.020,
                segments: 40,
            },
            spout: Some(SpoutParams {
                half_width_rad: 0.7,
                flare: 0.22,
                lift_m: 0.006,
                from_z_m: 0.115,
            }),
        }
    }
}

/// Checks a patch's rows lie on the straight outer wall and returns its
/// profile index.
fn patch_index(
    vessel: &VesselParams,
    outer_first: usize,
    row: usize,
    k: usize,
) -> anyhow::Result<usize> {
    if row < 1 || row + k >= vessel.outer_rows {
        bail!("a handle patch at row {row} must lie inside the outer wall's rows");
    }
    Ok(outer_first + row)
}

/// The loop handle's centre line from the upper patch's centre to the
/// lower one's.
fn loop_line(
    top: PatchFrame,
    bottom: PatchFrame,
    h: &LoopHandleParams,
) -> anyhow::Result<CentreLine> {
    crate::generated::require_positive(&[
        ("stub_m", h.stub_m),
        ("corner_radius_m", h.corner_radius_m),
    ])?;
    let span = top.centre_z_m - bottom.centre_z_m;
    let corner = h.corner_radius_m.min(span / 2.0);
    // Exactly 0 when the corner is clamped (halving and doubling are exact).
    let upright = span - 2.0 * corner;
    let bend = Piece::Arc {
        radius_m: corner,
        angle_rad: -FRAC_PI_2,
    };
    let mut pieces = vec![Piece::Straight(h.stub_m), bend];
    if upright > 0.0 {
        pieces.push(Piece::Straight(upright));
    }
    pieces.extend([bend, Piece::Straight(h.stub_m)]);
    Ok(CentreLine {
        start: (top.radius_m, top.centre_z_m),
        pieces,
    })
}

/// Builds a mug, cup or jug (counter-clockwise triangles seen from outside).
pub fn build_cup(p: &CupParams) -> anyhow::Result<TriangleMesh> {
    let v = &p.vessel;
    v.validate()?;
    let h = &p.handle;
    if h.bottom_row + h.k >= h.top_row {
        bail!("the handle's patches must be apart, the upper above the lower");
    }
    let (profile, outer_first) = v.profile();
    let top = patch_index(v, outer_first, h.top_row, h.k)?;
    let bottom = patch_index(v, outer_first, h.bottom_row, h.k)?;
    let mut lathe = Lathe::new(profile, v.segments, h.k, &[bottom, top])?;
    if let Some(spout) = &p.spout {
        spout.validate(v)?;
        let height = v.height_m;
        // The same factor for inner and outer wall at a height, and a lift
        // that grows with height: the map is one-to-one, so nothing the
        // sweep kept apart can meet.
        lathe.deform(|angle, q| {
            let wgt = spout.weight(angle, q.z, height);
            let scale = 1.0 + spout.flare * wgt;
            Point3::new(q.x * scale, q.y * scale, q.z + spout.lift_m * wgt)
        });
    }
    let line = loop_line(lathe.patch_frame(top)?, lathe.patch_frame(bottom)?, h)?;
    stitch_handle(&mut lathe, top, bottom, &line, h.segments)?;
    Ok(lathe.into_mesh())
}

/// A saucepan's handle: a flat stub out of one patch, bending up a little,
/// then straight, with a flat end.
#[derive(Debug, Clone, PartialEq)]
pub struct StubHandleParams {
    /// Patch size `k` in grid cells.
    pub k: usize,
    /// Outer-wall row of the patch's lower edge.
    pub row: usize,
    /// Straight length out of the wall (m).
    pub stub_m: f64,
    /// Radius of the upward bend (m).
    pub bend_radius_m: f64,
    /// How far the handle turns up (rad).
    pub rise_rad: f64,
    /// Straight length after the bend (m).
    pub length_m: f64,
    /// Tube segments along the handle.
    pub segments: usize,
}

/// A saucepan: a low, wide vessel with a long handle on `+x`.
#[derive(Debug, Clone, PartialEq)]
pub struct SaucepanParams {
    /// The pan.
    pub vessel: VesselParams,
    /// The handle.
    pub handle: StubHandleParams,
}

impl Default for SaucepanParams {
    /// 14 cm across, 7.5 cm tall, 4 mm walls; a 31 x 13 mm handle
    /// (4 x 4 cells) from z = 0.057, out 1.2 cm, up 15 degrees over a bend
    /// of 4 cm radius, then 12 cm straight: 28 cm long in all.
    fn default() -> Self {
        Self {
            vessel: VesselParams {
                outer_radius_m: 0.070,
                height_m: 0.075,
                wall_m: 0.004,
                bottom_m: 0.005,
                bottom_fillet_m: 0.008,
                segments: 56,
                bottom_rings: 4,
                fillet_segments: 4,
                outer_rows: 20,
                inner_rows: 10,
                rim_segments: 3,
            },
            handle: StubHandleParams {
                k: 4,
                row: 13,
                stub_m: 0.012,
                bend_radius_m: 0.040,
                rise_rad: 15f64.to_radians(),
                length_m: 0.120,
                segments: 24,
            },
        }
    }
}

/// Builds the saucepan.
pub fn build_saucepan(p: &SaucepanParams) -> anyhow::Result<TriangleMesh> {
    let v = &p.vessel;
    v.validate()?;
    let h = &p.handle;
    crate::generated::require_positive(&[
        ("stub_m", h.stub_m),
        ("bend_radius_m", h.bend_radius_m),
        ("rise_rad", h.rise_rad),
        ("length_m", h.length_m),
    ])?;
    if h.rise_rad >= FRAC_PI_2 {
        bail!("the handle must point outwards, rise_rad < pi/2");
    }
    let (profile, outer_first) = v.profile();
    let first = patch_index(v, outer_first, h.row, h.k)?;
    let mut lathe = Lathe::new(profile, v.segments, h.k, &[first])?;
    let frame = lathe.patch_frame(first)?;
    let line = CentreLine {
        start: (frame.radius_m, frame.centre_z_m),
        pieces: vec![
            Piece::Straight(h.stub_m),
            Piece::Arc {
                radius_m: h.bend_radius_m,
                angle_rad: h.rise_rad,
            },
            Piece::Straight(h.length_m),
        ],
    };
    stitch_stub(&mut lathe, first, &line, h.segments)?;
    Ok(lathe.into_mesh())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profiles_start_and_end_on_the_axis_with_the_wall_rows_vertical() {
        let v = CupParams::tall_mug().vessel;
        let (profile, outer_first) = v.profile();
        assert_eq!(profile[0], (0.0, 0.0));
        assert_eq!(*profile.last().unwrap(), (0.0, v.bottom_m));
        for j in 0..=v.outer_rows {
            assert_eq!(profile[outer_first + j].0, v.outer_radius_m);
        }
        let top = profile.iter().map(|p| p.1).fold(0.0, f64::max);
        assert!((top - v.height_m).abs() < 1e-12, "{top}");
    }

    #[test]
    fn the_handle_reaches_out_on_plus_x_and_the_spout_on_minus_x() {
        let p = CupParams::jug();
        let (lo, hi) = build_cup(&p).unwrap().bounds();
        let v = &p.vessel;
        let frame_hh = 2.0 * (v.row_z(1) - v.row_z(0));
        let reach = v.outer_radius_m + p.handle.stub_m + p.handle.corner_radius_m + frame_hh;
        assert!((hi.x - reach).abs() < 1e-3, "{hi} vs {reach}");
        let spout = p.spout.unwrap();
        let lip = v.outer_radius_m * (1.0 + spout.flare);
        assert!((lo.x + lip).abs() < 2e-3, "{lo} vs {lip}");
        assert!((hi.z - v.height_m - spout.lift_m).abs() < 1e-9, "{hi}");
    }

    #[test]
    fn bad_handles_are_rejected() {
        let mut p = CupParams::wide_mug();
        p.handle.top_row = 6;
        assert!(build_cup(&p).is_err());
        let mut p = CupParams::wide_mug();
        p.handle.corner_radius_m = 0.004;
        assert!(build_cup(&p).is_err(), "a bend tighter than the section");
        let mut p = CupParams::tall_mug();
        p.handle.top_row = 34;
        assert!(build_cup(&p).is_err(), "a patch over the rim");
        let mut vessel = SaucepanParams::default().vessel;
        vessel.bottom_m = 0.0005;
        let p = SaucepanParams {
            vessel,
            ..SaucepanParams::default()
        };
        assert!(build_saucepan(&p).is_err(), "the foot cuts into the cavity");
    }
}
