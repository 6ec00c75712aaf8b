//! Tubes stitched into a [`Lathe`]'s open patches: a handle from one patch
//! back to another (both ends are patch loops, as the mug's handle is), or
//! a stub from one patch ending in a flat cap (a nozzle, a trigger, a pan's
//! handle). The centre line is a chain of straight pieces and circular arcs
//! in the `xz` plane starting at the patch centre; each ring is the
//! section perpendicular to it, a rectangle the size of the patch blended
//! over two rings into a superellipse (exponent 4), so the tube starts
//! exactly on the patch's loop and is comfortable away from the wall.
//!
//! The section's axes are `y` (`u`) and the centre line's normal `n` in the
//! `xz` plane (`w`, the tangent turned a quarter towards `+z` at the start):
//! `y x n` is the tangent, so rings in [`square_loop`] order run
//! counter-clockwise about it and the quads between them face outwards.

use std::f64::consts::PI;

use anyhow::bail;
use palpate_geometry::math::Point3;

use super::revolve::{Lathe, square_loop};

/// A piece of a centre line in the `xz` plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Piece {
    /// Straight ahead for this length (m).
    Straight(f64),
    /// A circular arc of this radius (m) turning by this angle (rad):
    /// positive turns towards `+z` when heading along `+x` (anticlockwise
    /// in the `xz` plane seen from `-y`), negative towards `-z`.
    Arc {
        /// Radius of the centre line's arc.
        radius_m: f64,
        /// Signed turn.
        angle_rad: f64,
    },
}

impl Piece {
    fn length(self) -> f64 {
        match self {
            Self::Straight(l) => l,
            Self::Arc {
                radius_m,
                angle_rad,
            } => radius_m * angle_rad.abs(),
        }
    }
}

/// A centre line: pieces from a start point heading along `+x`.
#[derive(Debug, Clone, PartialEq)]
pub struct CentreLine {
    /// Start `(x, z)`: the patch centre.
    pub start: (f64, f64),
    /// The pieces, in order.
    pub pieces: Vec<Piece>,
}

/// A point of the centre line: position `(x, z)` and heading (the
/// tangent's angle from `+x` towards `+z`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Station {
    /// Position in the `xz` plane.
    pub at: (f64, f64),
    /// Heading (rad).
    pub heading: f64,
}

impl Station {
    /// The unit normal in the `xz` plane: the tangent turned a quarter
    /// towards `+z` (anticlockwise).
    fn normal(&self) -> (f64, f64) {
        (-self.heading.sin(), self.heading.cos())
    }
}

impl CentreLine {
    /// Total length (m).
    #[must_use]
    pub fn length(&self) -> f64 {
        self.pieces.iter().map(|p| p.length()).sum()
    }

    /// The station at arc length `s` from the start (clamped to the line).
    #[must_use]
    pub fn at(&self, s: f64) -> Station {
        let mut st = Station {
            at: self.start,
            heading: 0.0,
        };
        let mut left = s.max(0.0);
        for &piece in &self.pieces {
            let l = left.min(piece.length());
            st = advance(st, piece, l);
            left -= l;
            if left <= 0.0 {
                break;
            }
        }
        st
    }

    /// The end of the line.
    #[must_use]
    pub fn end(&self) -> Station {
        self.at(self.length())
    }

    /// The smallest arc radius (infinite for a straight line): a section
    /// must stay inside it or the tube folds on its inner side.
    fn min_radius(&self) -> f64 {
        self.pieces
            .iter()
            .filter_map(|p| match *p {
                Piece::Arc { radius_m, .. } => Some(radius_m),
                Piece::Straight(_) => None,
            })
            .fold(f64::INFINITY, f64::min)
    }

    fn validate(&self) -> anyhow::Result<()> {
        for p in &self.pieces {
            let ok = match *p {
                Piece::Straight(l) => l.is_finite() && l > 0.0,
                Piece::Arc {
                    radius_m,
                    angle_rad,
                } => {
                    radius_m.is_finite()
                        && radius_m > 0.0
                        && angle_rad.is_finite()
                        && angle_rad != 0.0
                }
            };
            if !ok {
                bail!("centre line piece {p:?} must have a positive length");
            }
        }
        if self.pieces.is_empty() {
            bail!("a centre line needs a piece");
        }
        // The first ring must clear the wall: leave it straight.
        if !matches!(self.pieces[0], Piece::Straight(_)) {
            bail!("a centre line starts straight out of the wall");
        }
        Ok(())
    }
}

/// `st` moved `l` along `piece`.
fn advance(st: Station, piece: Piece, l: f64) -> Station {
    let (x, z) = st.at;
    let h = st.heading;
    match piece {
        Piece::Straight(_) => Station {
            at: (x + l * h.cos(), z + l * h.sin()),
            heading: h,
        },
        Piece::Arc {
            radius_m,
            angle_rad,
        } => {
            let turn = angle_rad.signum() * l / radius_m;
            // The arc's centre lies along the normal on the side it turns
            // to; the point is the centre minus that side's normal.
            let side = angle_rad.signum() * radius_m;
            let (nx, nz) = (-h.sin(), h.cos());
            let (cx, cz) = (x + side * nx, z + side * nz);
            let h1 = h + turn;
            Station {
                at: (cx + side * h1.sin(), cz - side * h1.cos()),
                heading: h1,
            }
        }
    }
}

/// One ring of the tube at station `st`: the section of half sizes
/// `(hw, hh)` (along `y` and the normal), `rounding` 0 (the patch's
/// rectangle) to 1 (the superellipse), pushed onto `lathe`'s vertices.
fn ring(lathe: &mut Lathe, st: Station, hw: f64, hh: f64, rounding: f64) -> Vec<u32> {
    let k = lathe.k();
    let (nx, nz) = st.normal();
    square_loop(k)
        .into_iter()
        .map(|(a, b)| {
            let u = 2.0 * a as f64 / k as f64 - 1.0;
            let w = 2.0 * b as f64 / k as f64 - 1.0;
            let scale = 1.0 / (u.powi(4) + w.powi(4)).powf(0.25);
            let blend = 1.0 + rounding * (scale - 1.0);
            let (u, w) = (u * blend, w * blend);
            lathe.vertices.push(Point3::new(
                st.at.0 + hh * w * nx,
                hw * u,
                st.at.1 + hh * w * nz,
            ));
            (lathe.vertices.len() - 1) as u32
        })
        .collect()
}

/// Quads between consecutive rings (same order, same length).
fn join(lathe: &mut Lathe, rings: &[Vec<u32>]) {
    for pair in rings.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        let m = a.len();
        for j in 0..m {
            let j1 = (j + 1) % m;
            lathe.triangles.push([a[j], a[j1], b[j1]]);
            lathe.triangles.push([a[j], b[j1], b[j]]);
        }
    }
}

/// Checks the section against the line's bends and returns the patch's
/// half sizes.
fn section(lathe: &Lathe, first: usize, line: &CentreLine) -> anyhow::Result<(f64, f64)> {
    line.validate()?;
    let frame = lathe.patch_frame(first)?;
    let start_ok = (line.start.0 - frame.radius_m).abs() < 1e-9
        && (line.start.1 - frame.centre_z_m).abs() < 1e-9;
    if !start_ok {
        bail!(
            "the centre line starts at {:?}, not at the patch centre ({}, {})",
            line.start,
            frame.radius_m,
            frame.centre_z_m
        );
    }
    // The section reaches half_height along the normal (half_width along y
    // never meets the bend).
    if line.min_radius() <= frame.half_height_m * 1.05 {
        bail!(
            "a bend of radius {} m is too tight for a section {} m thick",
            line.min_radius(),
            2.0 * frame.half_height_m
        );
    }
    Ok((frame.half_width_m, frame.half_height_m))
}

/// Stitches a handle from the patch at profile index `top` along `line`
/// back into the patch at `bottom`, with `segments` tube segments. The
/// line must end at the lower patch's centre heading back into the wall
/// (along `-x`), and both patches be the same size.
pub fn stitch_handle(
    lathe: &mut Lathe,
    top: usize,
    bottom: usize,
    line: &CentreLine,
    segments: usize,
) -> anyhow::Result<()> {
    let (hw, hh) = section(lathe, top, line)?;
    let end_frame = lathe.patch_frame(bottom)?;
    let end = line.end();
    let heading = end.heading.rem_euclid(2.0 * PI);
    if (end.at.0 - end_frame.radius_m).abs() > 1e-9
        || (end.at.1 - end_frame.centre_z_m).abs() > 1e-9
        || (heading - PI).abs() > 1e-9
    {
        bail!(
            "the handle's centre line ends at {:?} heading {heading}, not into the lower patch",
            end.at
        );
    }
    if (end_frame.half_height_m - hh).abs() > 1e-9 || (end_frame.half_width_m - hw).abs() > 1e-9 {
        bail!("the handle's two patches differ in size");
    }
    if segments < 4 {
        bail!("a handle needs at least 4 segments");
    }
    let mut rings = vec![lathe.patch_loop(top, false)?];
    let length = line.length();
    for s in 1..segments {
        // Square at the wall, rounded one ring away from it.
        let rounding = (s.min(segments - s) as f64 / 2.0).min(1.0);
        let st = line.at(length * s as f64 / segments as f64);
        rings.push(ring(lathe, st, hw, hh, rounding));
    }
    rings.push(lathe.patch_loop(bottom, true)?);
    join(lathe, &rings);
    Ok(())
}

/// Stitches a stub from the patch at profile index `first` along `line`,
/// `segments` tube segments, closed by a flat cap (a fan about the last
/// ring's centre, perpendicular to the line).
pub fn stitch_stub(
    lathe: &mut Lathe,
    first: usize,
    line: &CentreLine,
    segments: usize,
) -> anyhow::Result<()> {
    let (hw, hh) = section(lathe, first, line)?;
    if segments < 2 {
        bail!("a stub needs at least 2 segments");
    }
    let mut rings = vec![lathe.patch_loop(first, false)?];
    let length = line.length();
    for s in 1..=segments {
        let rounding = (s as f64 / 2.0).min(1.0);
        let st = line.at(length * s as f64 / segments as f64);
        rings.push(ring(lathe, st, hw, hh, rounding));
    }
    join(lathe, &rings);
    let end = line.end();
    lathe.vertices.push(Point3::new(end.at.0, 0.0, end.at.1));
    let centre = (lathe.vertices.len() - 1) as u32;
    let last = rings.last().cloned().unwrap_or_default();
    let m = last.len();
    // The ring runs anticlockwise about the tangent: fan triangles in its
    // order face along it, out of the tube's end.
    for j in 0..m {
        lathe.triangles.push([last[j], last[(j + 1) % m], centre]);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arcs_turn_the_right_way_and_keep_their_length() {
        let line = CentreLine {
            start: (0.0, 0.0),
            pieces: vec![
                Piece::Straight(0.01),
                Piece::Arc {
                    radius_m: 0.02,
                    angle_rad: -PI / 2.0,
                },
            ],
        };
        let end = line.end();
        // Out 1 cm, then a quarter turn down of radius 2 cm.
        assert!((end.at.0 - 0.03).abs() < 1e-12, "{end:?}");
        assert!((end.at.1 + 0.02).abs() < 1e-12, "{end:?}");
        assert!((end.heading + PI / 2.0).abs() < 1e-12);
        assert!((line.length() - (0.01 + 0.01 * PI)).abs() < 1e-12);
        let mid = line.at(0.01 + 0.005 * PI);
        let r = ((mid.at.0 - 0.01).powi(2) + (mid.at.1 + 0.02).powi(2)).sqrt();
        assert!((r - 0.02).abs() < 1e-12);
        let up = CentreLine {
            start: (0.0, 0.0),
            pieces: vec![
                Piece::Straight(0.01),
                Piece::Arc {
                    radius_m: 0.02,
                    angle_rad: PI / 2.0,
                },
            ],
        };
        assert!((up.end().at.1 - 0.02).abs() < 1e-12);
    }

    #[test]
    fn lines_must_start_straight_with_positive_pieces() {
        let bent = CentreLine {
            start: (0.0, 0.0),
            pieces: vec![Piece::Arc {
                radius_m: 0.02,
                angle_rad: 1.0,
            }],
        };
        assert!(bent.validate().is_err());
        let empty = CentreLine {
            start: (0.0, 0.0),
            pieces: vec![Piece::Straight(0.0)],
        };
        assert!(empty.validate().is_err());
    }
}
