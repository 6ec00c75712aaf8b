//! Closed solids of revolution: two more bottles from the bottle task's own
//! construction ([`crate::bottle`], new parameters), a drinks can, and a
//! spray bottle whose head carries a nozzle and a trigger stitched into its
//! wall ([`super::tube`]), so it is one closed manifold too.
//!
//! The object frame: origin at the centre of the bottom, `z` up along the
//! axis (the spray bottle's nozzle towards `+x`).

use std::f64::consts::{FRAC_PI_2, PI};

use anyhow::bail;
use palpate_geometry::mesh::TriangleMesh;

use super::revolve::Lathe;
use super::tube::{CentreLine, Piece, stitch_stub};
use crate::bottle::BottleParams;

/// A wine bottle: 7.4 cm across, 29.5 cm tall, a 4.5 cm shoulder from
/// z = 0.185 and a long neck 2.9 cm across.
#[must_use]
pub fn wine_bottle() -> BottleParams {
    BottleParams {
        radius_m: 0.037,
        height_m: 0.295,
        body_height_m: 0.185,
        neck_height_m: 0.230,
        neck_radius_m: 0.0145,
        bottom_fillet_m: 0.008,
        cap_fillet_m: 0.003,
        segments: 48,
        bottom_rings: 4,
        cap_rings: 2,
        fillet_segments: 4,
        body_rows: 36,
        shoulder_rows: 16,
        neck_rows: 12,
    }
}

/// A short, wide bottle (a sauce or juice bottle): 8.8 cm across, 15 cm
/// tall, the shoulder from z = 0.085 to 0.12, a 4 cm wide neck.
#[must_use]
pub fn squat_bottle() -> BottleParams {
    BottleParams {
        radius_m: 0.044,
        height_m: 0.150,
        body_height_m: 0.085,
        neck_height_m: 0.120,
        neck_radius_m: 0.020,
        bottom_fillet_m: 0.008,
        cap_fillet_m: 0.003,
        segments: 56,
        bottom_rings: 4,
        cap_rings: 2,
        fillet_segments: 4,
        body_rows: 20,
        shoulder_rows: 14,
        neck_rows: 6,
    }
}

/// A drinks can: a concave bottom standing on a flat ring, a taper into
/// the straight wall, a taper to the lid's seam, the rolled rim, and the
/// lid recessed below it. Lengths in metres.
#[derive(Debug, Clone, PartialEq)]
pub struct CanParams {
    /// Radius of the straight wall. Default 0.033 (a 0.33 l can).
    pub radius_m: f64,
    /// Height of the rim's top. Default 0.122.
    pub height_m: f64,
    /// Radius where the concave bottom meets the standing ring.
    /// Default 0.025.
    pub foot_inner_radius_m: f64,
    /// Outer radius of the standing ring. Default 0.029.
    pub foot_outer_radius_m: f64,
    /// Height of the concave bottom's apex. Default 0.008.
    pub dome_m: f64,
    /// Height where the lower taper reaches the wall. Default 0.008.
    pub taper_m: f64,
    /// Height of the upper taper, from the wall to the seam. Default 0.009.
    pub neck_m: f64,
    /// Radius at the seam, the rim's outside. Default 0.0295.
    pub seam_radius_m: f64,
    /// Radius of the rolled rim's half-round. Default 0.0012.
    pub rim_m: f64,
    /// Depth of the lid below the rim's top. Default 0.0045.
    pub lid_depth_m: f64,
    /// Segments around the axis. Default 48.
    pub segments: usize,
    /// Rows of the straight wall. Default 20 (5.3 mm).
    pub wall_rows: usize,
    /// Rings of the concave bottom and of the lid. Default 5.
    pub rings: usize,
}

impl Default for CanParams {
    fn default() -> Self {
        Self {
            radius_m: 0.033,
            height_m: 0.122,
            foot_inner_radius_m: 0.025,
            foot_outer_radius_m: 0.029,
            dome_m: 0.008,
            taper_m: 0.008,
            neck_m: 0.009,
            seam_radius_m: 0.0295,
            rim_m: 0.0012,
            lid_depth_m: 0.0045,
            segments: 48,
            wall_rows: 20,
            rings: 5,
        }
    }
}

impl CanParams {
    /// The closed profile from the bottom's apex to the lid's centre.
    pub fn profile(&self) -> anyhow::Result<Vec<(f64, f64)>> {
        crate::generated::require_positive(&[
            ("radius_m", self.radius_m),
            ("height_m", self.height_m),
            ("foot_inner_radius_m", self.foot_inner_radius_m),
            ("foot_outer_radius_m", self.foot_outer_radius_m),
            ("dome_m", self.dome_m),
            ("taper_m", self.taper_m),
            ("neck_m", self.neck_m),
            ("seam_radius_m", self.seam_radius_m),
            ("rim_m", self.rim_m),
            ("lid_depth_m", self.lid_depth_m),
        ])?;
        let (r, h) = (self.radius_m, self.height_m);
        let wall_top = h - self.rim_m - self.neck_m;
        let lid_edge = self.seam_radius_m - 2.0 * self.rim_m;
        let radii_grow = self.foot_inner_radius_m < self.foot_outer_radius_m
            && self.foot_outer_radius_m < r
            && self.seam_radius_m < r
            && lid_edge > 0.0;
        if !radii_grow {
            bail!("radii must grow from the foot to the wall, and the seam lie inside the wall");
        }
        if !(self.taper_m < wall_top && self.dome_m < h - self.lid_depth_m)
            || self.lid_depth_m <= self.rim_m
        {
            bail!("heights must rise: taper < wall top, dome < lid < rim");
        }
        if self.segments < 8 || self.wall_rows < 1 || self.rings < 1 {
            bail!("tessellation too coarse");
        }
        let n = self.rings as f64;
        let foot = self.foot_inner_radius_m;
        let mut out = vec![(0.0, self.dome_m)];
        // The concave bottom: a paraboloid down to the standing ring.
        for i in 1..=self.rings {
            let s = i as f64 / n;
            out.push((foot * s, self.dome_m * (1.0 - s * s)));
        }
        out.push((self.foot_outer_radius_m, 0.0));
        for j in 0..self.wall_rows {
            let t = j as f64 / self.wall_rows as f64;
            out.push((r, self.taper_m + (wall_top - self.taper_m) * t));
        }
        out.push((r, wall_top));
        out.push((self.seam_radius_m, h - self.rim_m));
        // The rolled rim: a half-round over the top, from outside to in.
        let centre = self.seam_radius_m - self.rim_m;
        for i in 1..4 {
            let a = PI * f64::from(i) / 4.0;
            out.push((
                centre + self.rim_m * a.cos(),
                h - self.rim_m + self.rim_m * a.sin(),
            ));
        }
        out.push((lid_edge, h - self.rim_m));
        let lid = h - self.lid_depth_m;
        for i in 0..self.rings {
            out.push((lid_edge * (1.0 - i as f64 / n), lid));
        }
        out.push((0.0, lid));
        Ok(out)
    }
}

/// Builds the can.
pub fn build_can(p: &CanParams) -> anyhow::Result<TriangleMesh> {
    Ok(Lathe::new(p.profile()?, p.segments, 0, &[])?.into_mesh())
}

/// A trigger spray bottle: a round body with a rounded foot, a cosine
/// shoulder into the neck, a wider cylindrical head with a rounded top,
/// and on `+x` a straight nozzle and a trigger bending down in front of the
/// shoulder, both square-section stubs stitched into the head's wall.
/// Lengths in metres.
#[derive(Debug, Clone, PartialEq)]
pub struct SprayBottleParams {
    /// Radius of the body. Default 0.038 (7.6 cm across).
    pub radius_m: f64,
    /// Radius of the foot's fillet. Default 0.006.
    pub bottom_fillet_m: f64,
    /// Top of the straight body. Default 0.150.
    pub body_height_m: f64,
    /// Top of the shoulder, bottom of the neck. Default 0.175.
    pub shoulder_height_m: f64,
    /// Radius of the neck. Default 0.0145.
    pub neck_radius_m: f64,
    /// Top of the neck, bottom of the head. Default 0.185.
    pub collar_height_m: f64,
    /// Radius of the head. Default 0.022.
    pub head_radius_m: f64,
    /// Total height, the head's top. Default 0.235.
    pub height_m: f64,
    /// Radius of the head's top fillet. Default 0.005.
    pub head_fillet_m: f64,
    /// Segments around the axis. Default 48.
    pub segments: usize,
    /// Rows of the body's wall. Default 24.
    pub body_rows: usize,
    /// Rows of the shoulder. Default 10.
    pub shoulder_rows: usize,
    /// Rows of the head's straight wall (the stubs' patches are cut from
    /// them). Default 15 (3 mm).
    pub head_rows: usize,
    /// Patch size `k` of both stubs. Default 4: an 11.4 x 12 mm section.
    pub k: usize,
    /// Head row of the nozzle patch's lower edge. Default 9 (centre at
    /// z = 0.218).
    pub nozzle_row: usize,
    /// Length of the nozzle. Default 0.030.
    pub nozzle_m: f64,
    /// Head row of the trigger patch's lower edge. Default 2 (centre at
    /// z = 0.197).
    pub trigger_row: usize,
    /// The trigger: straight out for this length, default 0.008 ...
    pub trigger_stub_m: f64,
    /// ... a bend down of this radius, default 0.014 ...
    pub trigger_bend_m: f64,
    /// ... by this angle, default 1.2 rad ...
    pub trigger_turn_rad: f64,
    /// ... then straight for this length, default 0.030.
    pub trigger_m: f64,
}

impl Default for SprayBottleParams {
    fn default() -> Self {
        Self {
            radius_m: 0.038,
            bottom_fillet_m: 0.006,
            body_height_m: 0.150,
            shoulder_height_m: 0.175,
            neck_radius_m: 0.0145,
            collar_height_m: 0.185,
            head_radius_m: 0.022,
            height_m: 0.235,
            head_fillet_m: 0.005,
            segments: 48,
            body_rows: 24,
            shoulder_rows: 10,
            head_rows: 15,
            k: 4,
            nozzle_row: 9,
            nozzle_m: 0.030,
            trigger_row: 2,
            trigger_stub_m: 0.008,
            trigger_bend_m: 0.014,
            trigger_turn_rad: 1.2,
            trigger_m: 0.030,
        }
    }
}

impl SprayBottleParams {
    /// The closed profile from the bottom pole to the top pole, and the
    /// profile index of head-wall row 0.
    pub fn profile(&self) -> anyhow::Result<(Vec<(f64, f64)>, usize)> {
        crate::generated::require_positive(&[
            ("radius_m", self.radius_m),
            ("bottom_fillet_m", self.bottom_fillet_m),
            ("body_height_m", self.body_height_m),
            ("shoulder_height_m", self.shoulder_height_m),
            ("neck_radius_m", self.neck_radius_m),
            ("collar_height_m", self.collar_height_m),
            ("head_radius_m", self.head_radius_m),
            ("height_m", self.height_m),
            ("head_fillet_m", self.head_fillet_m),
        ])?;
        let (r, f, rn, rh, fh) = (
            self.radius_m,
            self.bottom_fillet_m,
            self.neck_radius_m,
            self.head_radius_m,
            self.head_fillet_m,
        );
        let head_top = self.height_m - fh;
        if !(f < self.body_height_m
            && self.body_height_m < self.shoulder_height_m
            && self.shoulder_height_m < self.collar_height_m
            && self.collar_height_m < head_top)
        {
            bail!("heights must rise: foot < body < shoulder < collar < head top");
        }
        if !(rn < rh && rh < r && f < r && fh < rh) {
            bail!("radii: neck < head < body, fillets inside them");
        }
        if self.segments < 8 || self.body_rows < 1 || self.shoulder_rows < 1 || self.head_rows < 1 {
            bail!("tessellation too coarse");
        }
        let quarter = |centre: (f64, f64), radius: f64, from: f64, out: &mut Vec<(f64, f64)>| {
            for i in 1..=4 {
                let a = from + FRAC_PI_2 * f64::from(i) / 4.0;
                out.push((centre.0 + radius * a.cos(), centre.1 + radius * a.sin()));
            }
        };
        let mut out: Vec<(f64, f64)> = (0..=4)
            .map(|i| ((r - f) * f64::from(i) / 4.0, 0.0))
            .collect();
        quarter((r - f, f), f, -FRAC_PI_2, &mut out);
        for j in 1..=self.body_rows {
            let t = j as f64 / self.body_rows as f64;
            out.push((r, f + (self.body_height_m - f) * t));
        }
        let shoulder = self.shoulder_height_m - self.body_height_m;
        for j in 1..=self.shoulder_rows {
            let t = j as f64 / self.shoulder_rows as f64;
            let radius = rn + (r - rn) * (1.0 + (PI * t).cos()) / 2.0;
            out.push((radius, self.body_height_m + shoulder * t));
        }
        out.push((rn, self.collar_height_m));
        // The head's underside, an annulus out to the head's wall.
        out.push(((rn + rh) / 2.0, self.collar_height_m));
        let head_first = out.len();
        for j in 0..=self.head_rows {
            let t = j as f64 / self.head_rows as f64;
            out.push((
                rh,
                self.collar_height_m + (head_top - self.collar_height_m) * t,
            ));
        }
        quarter((rh - fh, head_top), fh, 0.0, &mut out);
        for i in 1..=3 {
            out.push(((rh - fh) * (1.0 - f64::from(i) / 3.0), self.height_m));
        }
        Ok((out, head_first))
    }
}

/// Builds the spray bottle.
pub fn build_spray_bottle(p: &SprayBottleParams) -> anyhow::Result<TriangleMesh> {
    let (profile, head_first) = p.profile()?;
    for row in [p.nozzle_row, p.trigger_row] {
        if row < 1 || row + p.k >= p.head_rows {
            bail!("a stub's patch at head row {row} must lie inside the head's wall");
        }
    }
    let (nozzle, trigger) = (head_first + p.nozzle_row, head_first + p.trigger_row);
    let mut lathe = Lathe::new(profile, p.segments, p.k, &[trigger, nozzle])?;
    let start = |first: usize, lathe: &Lathe| -> anyhow::Result<(f64, f64)> {
        let frame = lathe.patch_frame(first)?;
        Ok((frame.radius_m, frame.centre_z_m))
    };
    let nozzle_line = CentreLine {
        start: start(nozzle, &lathe)?,
        pieces: vec![Piece::Straight(p.nozzle_m)],
    };
    stitch_stub(&mut lathe, nozzle, &nozzle_line, 8)?;
    let trigger_line = CentreLine {
        start: start(trigger, &lathe)?,
        pieces: vec![
            Piece::Straight(p.trigger_stub_m),
            Piece::Arc {
                radius_m: p.trigger_bend_m,
                angle_rad: -p.trigger_turn_rad,
            },
            Piece::Straight(p.trigger_m),
        ],
    };
    // The trigger must stay in front of the shoulder it bends down to.
    let end = trigger_line.end();
    if end.at.1 <= p.body_height_m || end.at.0 <= p.radius_m + 0.005 {
        bail!("the trigger's end {:?} would reach into the body", end.at);
    }
    stitch_stub(&mut lathe, trigger, &trigger_line, 16)?;
    Ok(lathe.into_mesh())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_new_bottles_are_valid_and_not_the_old_one() {
        for p in [wine_bottle(), squat_bottle()] {
            p.validate().unwrap();
            assert_ne!(p, BottleParams::default());
        }
        assert!(wine_bottle().height_m > BottleParams::default().height_m);
        assert!(squat_bottle().radius_m > BottleParams::default().radius_m);
    }

    #[test]
    fn the_can_stands_on_its_ring_with_a_recessed_lid() {
        let p = CanParams::default();
        let mesh = build_can(&p).unwrap();
        let on_table = mesh.vertices.iter().filter(|v| v.z == 0.0).count();
        assert_eq!(on_table, 2 * p.segments, "the ring's two circles");
        let (lo, hi) = mesh.bounds();
        assert!(lo.z == 0.0 && (hi.z - p.height_m).abs() < 1e-12);
        assert!((hi.x - p.radius_m).abs() < 1e-12);
        // The lid's centre lies below the rim.
        let lid = mesh.vertices.last().unwrap();
        assert!(lid.z < p.height_m - p.rim_m, "{lid}");
    }

    #[test]
    fn the_nozzle_and_trigger_point_along_plus_x() {
        let p = SprayBottleParams::default();
        let (lo, hi) = build_spray_bottle(&p).unwrap().bounds();
        assert!((lo.x + p.radius_m).abs() < 1e-9, "{lo}");
        assert!(hi.x > p.head_radius_m + p.nozzle_m, "{hi}");
        assert!((hi.z - p.height_m).abs() < 1e-12);
        let bad = SprayBottleParams {
            trigger_turn_rad: 2.5,
            ..SprayBottleParams::default()
        };
        assert!(
            build_spray_bottle(&bad).is_err(),
            "a trigger bent into the body"
        );
    }
}
