//! Solids of revolution with holes for tubes: a profile `(r, z)` from a
//! pole on the axis to a pole on the axis, swept around `z` on an
//! (angle x profile) grid with one vertex at each pole, and `k x k`
//! patches of grid cells left out on vertical stretches of the wall so that
//! tubes (handles, nozzles: [`super::tube`]) can be stitched into their
//! boundary loops. This is the construction of `xtask/src/mug.rs`,
//! generalised to any profile and any number of patches, so that a vessel
//! and its handle are one closed manifold without a mesh boolean.
//!
//! Walking the profile from the first pole to the last with the angle
//! increasing gives outward normals (angle tangent x profile tangent points
//! out of the solid) when the profile starts at the bottom and runs
//! outwards, as every profile here does.

use std::f64::consts::PI;

use anyhow::bail;
use palpate_geometry::math::Point3;
use palpate_geometry::mesh::TriangleMesh;

/// A swept profile whose patches are open, waiting for their tubes.
#[derive(Debug, Clone)]
pub struct Lathe {
    /// Grid vertices first (pole, rings, pole), then whatever tubes add.
    pub vertices: Vec<Point3<f64>>,
    /// Counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
    profile: Vec<(f64, f64)>,
    segments: usize,
    k: usize,
    /// Profile index of the lower edge of each open patch.
    patches: Vec<usize>,
}

/// Where a patch is and how big its hole is: what a tube's centre line
/// starts from and what its section must match.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PatchFrame {
    /// The wall's radius at the patch (the patch is centred on `+x`).
    pub radius_m: f64,
    /// Height of the patch's centre.
    pub centre_z_m: f64,
    /// Half the chord across the patch's columns (along `y`).
    pub half_width_m: f64,
    /// Half the patch's height (along `z`).
    pub half_height_m: f64,
}

/// The loop around a `k x k` patch: `4k` grid points `(column, row)` on the
/// square `[0, k]^2`, counter-clockwise in (column, row) seen from outside.
/// A tube's rings are generated in the same order, so ring `j` and loop
/// point `j` correspond.
#[must_use]
pub fn square_loop(k: usize) -> Vec<(usize, usize)> {
    (0..k)
        .map(|m| (m, 0))
        .chain((0..k).map(|m| (k, m)))
        .chain((0..k).map(|m| (k - m, k)))
        .chain((0..k).map(|m| (0, k - m)))
        .collect()
}

impl Lathe {
    /// Sweeps `profile` (first and last point on the axis, the others off
    /// it) with `segments` around, leaving open the `k x k` patches whose
    /// lower edges are the profile indices `patches`, all centred on `+x`.
    /// With no patches the first vertex of every ring lies on `+x`.
    pub fn new(
        profile: Vec<(f64, f64)>,
        segments: usize,
        k: usize,
        patches: &[usize],
    ) -> anyhow::Result<Self> {
        let last = profile.len().saturating_sub(1);
        if last < 2 || profile[0].0 != 0.0 || profile[last].0 != 0.0 {
            bail!("a profile runs from a pole on the axis to a pole on the axis");
        }
        if profile
            .iter()
            .any(|&(r, z)| !(r.is_finite() && z.is_finite()))
        {
            bail!("profile points must be finite");
        }
        if profile[1..last].iter().any(|&(r, _)| r <= 1e-6) {
            bail!("only the poles may lie on the axis");
        }
        if profile.windows(2).any(|w| w[0] == w[1]) {
            bail!("repeated profile point");
        }
        if segments < 8 {
            bail!("at least 8 segments around the axis");
        }
        if !patches.is_empty() && (k < 1 || k >= segments / 2) {
            bail!("patch size k must be in 1..segments/2");
        }
        let mut sorted = patches.to_vec();
        sorted.sort_unstable();
        for &first in &sorted {
            if first < 1 || first + k >= last {
                bail!("patch at profile index {first} leaves the wall");
            }
            let r = profile[first].0;
            if profile[first..=first + k]
                .iter()
                .any(|&(ri, _)| (ri - r).abs() > 1e-12)
            {
                bail!("patch at profile index {first} is not on a vertical wall");
            }
        }
        // Two patches sharing a row of vertices would make those vertices
        // non-manifold (two tubes meeting at a point): keep a row between.
        if sorted.windows(2).any(|w| w[1] <= w[0] + k) {
            bail!("patches must be apart, with a row of cells between them");
        }

        let n = segments;
        let phi0 = if patches.is_empty() {
            0.0
        } else {
            // Half a patch back, so that patches are centred on +x and the
            // grid is mirror-symmetric about the xz plane.
            -PI * k as f64 / n as f64
        };
        let mut vertices = vec![Point3::new(0.0, 0.0, profile[0].1)];
        for &(r, z) in &profile[1..last] {
            for i in 0..n {
                let a = phi0 + 2.0 * PI * i as f64 / n as f64;
                vertices.push(Point3::new(r * a.cos(), r * a.sin(), z));
            }
        }
        vertices.push(Point3::new(0.0, 0.0, profile[last].1));
        let pole_end = (vertices.len() - 1) as u32;
        let v = |prof: usize, i: usize| ((prof - 1) * n + i % n + 1) as u32;
        let in_patch = |seg: usize, col: usize| {
            col < k
                && sorted
                    .iter()
                    .any(|&first| (first..first + k).contains(&seg))
        };
        let mut triangles = Vec::with_capacity(2 * n * last);
        for seg in 0..last {
            for i in 0..n {
                if seg == 0 {
                    triangles.push([0, v(1, i + 1), v(1, i)]);
                } else if seg + 1 == last {
                    triangles.push([v(seg, i), v(seg, i + 1), pole_end]);
                } else if !in_patch(seg, i) {
                    let (v00, v10, v11, v01) =
                        (v(seg, i), v(seg, i + 1), v(seg + 1, i + 1), v(seg + 1, i));
                    triangles.push([v00, v10, v11]);
                    triangles.push([v00, v11, v01]);
                }
            }
        }
        Ok(Self {
            vertices,
            triangles,
            profile,
            segments,
            k,
            patches: sorted,
        })
    }

    /// The patch size `k` (tubes have `4k` vertices per ring).
    #[must_use]
    pub fn k(&self) -> usize {
        self.k
    }

    /// The vertex of grid column `i` on the ring of profile point `prof`.
    fn grid_vertex(&self, prof: usize, i: usize) -> u32 {
        ((prof - 1) * self.segments + i % self.segments + 1) as u32
    }

    fn require_patch(&self, first: usize) -> anyhow::Result<()> {
        if !self.patches.contains(&first) {
            bail!("no open patch at profile index {first}");
        }
        Ok(())
    }

    /// The position and size of the patch whose lower edge is profile
    /// point `first`.
    pub fn patch_frame(&self, first: usize) -> anyhow::Result<PatchFrame> {
        self.require_patch(first)?;
        let (r, z0) = self.profile[first];
        let z1 = self.profile[first + self.k].1;
        Ok(PatchFrame {
            radius_m: r,
            centre_z_m: (z0 + z1) / 2.0,
            half_width_m: r * (PI * self.k as f64 / self.segments as f64).sin(),
            half_height_m: (z1 - z0).abs() / 2.0,
        })
    }

    /// The patch's boundary loop in [`square_loop`] order, for a tube that
    /// leaves it with its section's second axis along `+z` (`mirrored =
    /// false`, a tube's start) or arrives with it along `-z` (`mirrored =
    /// true`, the end of a handle coming back to the wall: its rows are
    /// read top down so the tube's orientation stays consistent).
    pub fn patch_loop(&self, first: usize, mirrored: bool) -> anyhow::Result<Vec<u32>> {
        self.require_patch(first)?;
        let k = self.k;
        Ok(square_loop(k)
            .into_iter()
            .map(|(a, b)| {
                let row = if mirrored { k - b } else { b };
                self.grid_vertex(first + row, a)
            })
            .collect())
    }

    /// Moves every vertex present so far (the grid: call it before adding
    /// tubes) by `f(angle, vertex)`, `angle` the vertex's grid angle in
    /// `(-pi, pi]` (0 at the poles). For smooth deformations such as a
    /// jug's spout; the caller keeps the patches where `f` is the identity.
    pub fn deform(&mut self, f: impl Fn(f64, Point3<f64>) -> Point3<f64>) {
        for p in &mut self.vertices {
            let angle = if p.x == 0.0 && p.y == 0.0 {
                0.0
            } else {
                p.y.atan2(p.x)
            };
            *p = f(angle, *p);
        }
    }

    /// The finished mesh: vertices no triangle uses (the patch interiors)
    /// dropped, the rest renumbered in order.
    #[must_use]
    pub fn into_mesh(self) -> TriangleMesh {
        crate::mesh_topology::compact(TriangleMesh {
            vertices: self.vertices,
            triangles: self.triangles,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh_topology::check_closed_oriented;

    fn cylinder_profile() -> Vec<(f64, f64)> {
        let mut p = vec![(0.0, 0.0), (0.02, 0.0)];
        p.extend((1..=10).map(|j| (0.02, 0.01 * f64::from(j))));
        p.push((0.0, 0.1));
        p
    }

    #[test]
    fn a_swept_cylinder_is_closed_and_outward() {
        let mesh = Lathe::new(cylinder_profile(), 16, 0, &[])
            .unwrap()
            .into_mesh();
        let topo = check_closed_oriented(&mesh).unwrap();
        assert_eq!(topo.genus(), 0);
        assert!(mesh.signed_volume() > 0.0);
    }

    #[test]
    fn patches_leave_holes_of_4k_edges() {
        let lathe = Lathe::new(cylinder_profile(), 16, 2, &[2, 6]).unwrap();
        assert_eq!(lathe.patch_loop(2, false).unwrap().len(), 8);
        let frame = lathe.patch_frame(6).unwrap();
        assert!((frame.centre_z_m - 0.06).abs() < 1e-12);
        assert!((frame.half_height_m - 0.01).abs() < 1e-12);
        assert!(lathe.patch_frame(3).is_err());
        // Open: the check finds the holes.
        assert!(check_closed_oriented(&lathe.into_mesh()).is_err());
    }

    #[test]
    fn bad_profiles_and_patches_are_rejected() {
        let mut off_axis = cylinder_profile();
        off_axis[0].0 = 0.01;
        assert!(Lathe::new(off_axis, 16, 0, &[]).is_err());
        // Touching patches, a patch over the bottom corner, a patch too wide.
        assert!(Lathe::new(cylinder_profile(), 16, 2, &[2, 4]).is_err());
        assert!(Lathe::new(cylinder_profile(), 16, 2, &[0]).is_err());
        assert!(Lathe::new(cylinder_profile(), 16, 8, &[2]).is_err());
    }
}
