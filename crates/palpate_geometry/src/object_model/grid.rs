//! The signed-distance grid of an object in its own frame: node values on a
//! regular lattice, trilinear lookup of the distance and of its gradient.
//!
//! The grid is built coarse-to-fine so that it costs a fraction of one exact
//! mesh query per node: the exact signed distance is evaluated on a lattice
//! [`COARSE_STRIDE`] times coarser, then exactly again at every fine node of
//! the coarse blocks the surface may cross, or across which the coarse field
//! is visibly not trilinear (a medial surface, strong curvature), with the
//! Lipschitz bound of the coarse values as the query's search radius (which
//! lets the mesh's BVH prune early); elsewhere by trilinear interpolation of
//! the coarse values, where the distance field is smooth.

use rayon::prelude::*;

use crate::math::{Point3, Real, Vector3};

/// Fine cells per coarse block along each axis.
pub(crate) const COARSE_STRIDE: usize = 4;

/// A coarse block whose centre value departs from the trilinear
/// interpolation of its corners by more than this many fine cells is
/// evaluated exactly at every node.
const KINK_TOLERANCE: Real = 0.25;

/// Bytes per stored node value.
pub(crate) const BYTES_PER_NODE: usize = std::mem::size_of::<f32>();

/// A dense signed-distance lattice (node values in metres, `x` fastest).
#[derive(Debug, Clone)]
pub(crate) struct SdfGrid {
    /// Position of node `(0, 0, 0)`.
    origin: Point3<Real>,
    /// Edge length of a cell (m).
    cell: Real,
    /// `1 / cell`.
    inv_cell: Real,
    /// Node counts along x, y, z (each `COARSE_STRIDE * blocks + 1 >= 5`).
    dims: [usize; 3],
    /// `dims - 1` in cell units: the largest valid lattice coordinate.
    upper: [Real; 3],
    /// Signed distances at the nodes. f32 keeps 1e-8 m resolution at 0.1 m
    /// and halves the memory (and cache misses) of f64.
    values: Vec<f32>,
}

impl SdfGrid {
    /// The node counts a grid over `(lo, hi)` expanded by `margin` would
    /// have at cell size `cell`.
    pub(crate) fn dims_for(
        lo: &Point3<Real>,
        hi: &Point3<Real>,
        margin: Real,
        cell: Real,
    ) -> [usize; 3] {
        let block = cell * COARSE_STRIDE as Real;
        std::array::from_fn(|a| {
            let extent = hi[a] - lo[a] + 2.0 * margin;
            // Saturated so the arithmetic cannot overflow: a grid anywhere
            // near 2^20 blocks per axis is refused by the node cap anyway.
            let blocks = ((extent / block).ceil() as usize).clamp(1, 1 << 20);
            COARSE_STRIDE * blocks + 1
        })
    }

    /// Builds the grid over the box `(lo, hi)` expanded by `margin` on every
    /// side, centred on the box. `exact(p, bound)` returns the exact signed
    /// distance at `p`, given that `|d(p)| <= bound` (`bound` may be
    /// infinite). Deterministic: every node is a pure function of its index.
    pub(crate) fn build<F>(
        lo: &Point3<Real>,
        hi: &Point3<Real>,
        margin: Real,
        cell: Real,
        exact: F,
    ) -> Self
    where
        F: Fn(&Point3<Real>, Real) -> Real + Sync,
    {
        let dims = Self::dims_for(lo, hi, margin, cell);
        let centre = lo + (hi - lo) * 0.5;
        let half = Vector3::from_fn(|a, _| (dims[a] - 1) as Real * cell * 0.5);
        let origin = centre - half;
        let node = |i: usize, j: usize, k: usize| {
            origin + Vector3::new(i as Real, j as Real, k as Real) * cell
        };

        // Coarse pass: the exact distance every COARSE_STRIDE nodes.
        let s = COARSE_STRIDE;
        let blocks = dims.map(|n| (n - 1) / s);
        let cdims = blocks.map(|b| b + 1);
        let coarse: Vec<Real> = (0..cdims[0] * cdims[1] * cdims[2])
            .into_par_iter()
            .map(|c| {
                let (i, j, k) = (
                    c % cdims[0],
                    (c / cdims[0]) % cdims[1],
                    c / (cdims[0] * cdims[1]),
                );
                exact(&node(i * s, j * s, k * s), Real::INFINITY)
            })
            .collect();
        let coarse_at = |i: usize, j: usize, k: usize| coarse[i + cdims[0] * (j + cdims[1] * k)];

        // A block is refined when a corner lies within its diagonal of the
        // surface: every block the surface passes through has such a corner,
        // so the nodes of every cell the surface crosses are exact.
        let block_len = s as Real * cell;
        let diagonal = block_len * Real::sqrt(3.0);
        let band = diagonal;
        // Per block: whether its fine nodes are evaluated exactly. A block
        // outside the band is refined too
        // when the coarse field is not trilinear across it: the exact value
        // at its centre departs from the interpolated one by more than
        // `KINK_TOLERANCE` cells, the mark of a medial surface (a kink of
        // the distance, e.g. on the axis of a mug's cavity) passing through.
        let refined: Vec<bool> = (0..blocks[0] * blocks[1] * blocks[2])
            .into_par_iter()
            .map(|b| {
                let (i, j, k) = (
                    b % blocks[0],
                    (b / blocks[0]) % blocks[1],
                    b / (blocks[0] * blocks[1]),
                );
                let corners: [Real; 8] = std::array::from_fn(|c| {
                    coarse_at(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2))
                });
                let nearest = corners.iter().fold(Real::INFINITY, |m, v| m.min(v.abs()));
                if nearest <= band {
                    return true;
                }
                // 1-Lipschitz: |d(p)| <= |d(corner)| + |p - corner|.
                let centre = node(i * s + s / 2, j * s + s / 2, k * s + s / 2);
                let exact_centre = exact(&centre, nearest + 0.5 * diagonal + 1e-9);
                let interpolated = corners.iter().sum::<Real>() / 8.0;
                (exact_centre - interpolated).abs() > KINK_TOLERANCE * cell
            })
            .collect();
        let refined_at =
            |i: usize, j: usize, k: usize| refined[i + blocks[0] * (j + blocks[1] * k)];

        // The blocks a node belongs to along one axis: its own, and the one
        // below when it sits on a block face.
        let owners = |n: usize, axis: usize| {
            let own = (n / s).min(blocks[axis] - 1);
            let below = if n.is_multiple_of(s) && n > 0 && n / s < blocks[axis] {
                Some(n / s - 1)
            } else {
                None
            };
            (own, below)
        };

        let mut values = vec![0.0f32; dims[0] * dims[1] * dims[2]];
        values
            .par_chunks_mut(dims[0] * dims[1])
            .enumerate()
            .for_each(|(k, slab)| {
                for j in 0..dims[1] {
                    for i in 0..dims[0] {
                        let value =
                            if i.is_multiple_of(s) && j.is_multiple_of(s) && k.is_multiple_of(s) {
                                coarse_at(i / s, j / s, k / s)
                            } else {
                                let (oi, bi) = owners(i, 0);
                                let (oj, bj) = owners(j, 1);
                                let (ok, bk) = owners(k, 2);
                                let exact_here = std::iter::once(oi).chain(bi).any(|bx| {
                                    std::iter::once(oj).chain(bj).any(|by| {
                                        std::iter::once(ok)
                                            .chain(bk)
                                            .any(|bz| refined_at(bx, by, bz))
                                    })
                                });
                                if exact_here {
                                    // The tightest Lipschitz bound from the
                                    // owning block's corners: a small search
                                    // radius lets the BVH prune early.
                                    let p = node(i, j, k);
                                    let bound = (0..8)
                                        .map(|c| {
                                            let (a, b, e) =
                                                (oi + (c & 1), oj + ((c >> 1) & 1), ok + (c >> 2));
                                            coarse_at(a, b, e).abs()
                                                + (p - node(a * s, b * s, e * s)).norm()
                                        })
                                        .fold(Real::INFINITY, Real::min);
                                    exact(&p, bound + 1e-9)
                                } else {
                                    // Far field: trilinear in the owning block.
                                    let f = |n: usize, o: usize| (n - o * s) as Real / s as Real;
                                    let (fx, fy, fz) = (f(i, oi), f(j, oj), f(k, ok));
                                    let c = |a: usize, b: usize, c: usize| {
                                        coarse_at(oi + a, oj + b, ok + c)
                                    };
                                    let lerp = |a: Real, b: Real, t: Real| a + (b - a) * t;
                                    let x00 = lerp(c(0, 0, 0), c(1, 0, 0), fx);
                                    let x10 = lerp(c(0, 1, 0), c(1, 1, 0), fx);
                                    let x01 = lerp(c(0, 0, 1), c(1, 0, 1), fx);
                                    let x11 = lerp(c(0, 1, 1), c(1, 1, 1), fx);
                                    lerp(lerp(x00, x10, fy), lerp(x01, x11, fy), fz)
                                }
                            };
                        slab[i + dims[0] * j] = value as f32;
                    }
                }
            });

        Self {
            origin,
            cell,
            inv_cell: 1.0 / cell,
            dims,
            upper: dims.map(|n| (n - 1) as Real),
            values,
        }
    }

    /// Node counts along x, y, z.
    pub(crate) fn dims(&self) -> [usize; 3] {
        self.dims
    }

    /// The box the grid covers: `(min corner, max corner)`.
    pub(crate) fn bounds(&self) -> (Point3<Real>, Point3<Real>) {
        let extent = Vector3::from_fn(|a, _| self.upper[a] * self.cell);
        (self.origin, self.origin + extent)
    }

    /// Edge length of a cell (m).
    pub(crate) fn cell(&self) -> Real {
        self.cell
    }

    /// Bytes held by the node values.
    pub(crate) fn memory_bytes(&self) -> usize {
        self.values.len() * BYTES_PER_NODE
    }

    /// The base node index and the fractional position in its cell, or
    /// `None` outside the grid (and for NaN).
    #[inline]
    fn locate(&self, p: &Point3<Real>) -> Option<(usize, [Real; 3])> {
        let u = (p - self.origin) * self.inv_cell;
        let inside = (0..3).all(|a| u[a] >= 0.0 && u[a] <= self.upper[a]);
        if !inside {
            return None;
        }
        let mut base = 0;
        let mut frac = [0.0; 3];
        let mut stride = 1;
        for a in 0..3 {
            // Clamp so that the far face uses the last cell. Through `i64`:
            // `u` lies in [0, dims - 1] here, where it converts to the same
            // integer as to `usize` and back to the same float, in one
            // instruction each instead of the unsigned range's several.
            let i = (u[a] as i64).min(self.dims[a] as i64 - 2);
            frac[a] = u[a] - i as Real;
            base += i as usize * stride;
            stride *= self.dims[a];
        }
        Some((base, frac))
    }

    /// The 8 corner values of the cell at `base`, `x` fastest.
    #[inline]
    fn corners(&self, base: usize) -> [Real; 8] {
        let sy = self.dims[0];
        let sz = self.dims[0] * self.dims[1];
        // The cell's four x-edges, each a pair of adjacent values: four
        // bound checks, and plain loads the compiler inlines (an array
        // `map` over eight offsets was left as a call in the hot loops).
        let edge = |start: usize| -> [Real; 2] {
            let pair = &self.values[start..start + 2];
            [Real::from(pair[0]), Real::from(pair[1])]
        };
        let [a, b] = edge(base);
        let [c, d] = edge(base + sy);
        let [e, f] = edge(base + sz);
        let [g, h] = edge(base + sz + sy);
        [a, b, c, d, e, f, g, h]
    }

    /// Trilinear signed distance, or `None` outside the grid.
    #[inline]
    pub(crate) fn distance(&self, p: &Point3<Real>) -> Option<Real> {
        let (base, [fx, fy, fz]) = self.locate(p)?;
        let v = self.corners(base);
        let lerp = |a: Real, b: Real, t: Real| a + (b - a) * t;
        let x00 = lerp(v[0], v[1], fx);
        let x10 = lerp(v[2], v[3], fx);
        let x01 = lerp(v[4], v[5], fx);
        let x11 = lerp(v[6], v[7], fx);
        Some(lerp(lerp(x00, x10, fy), lerp(x01, x11, fy), fz))
    }

    /// Trilinear signed distance and the gradient of the trilinear
    /// interpolant (not normalised), or `None` outside the grid.
    #[inline]
    pub(crate) fn distance_and_gradient(&self, p: &Point3<Real>) -> Option<(Real, Vector3<Real>)> {
        let (base, [fx, fy, fz]) = self.locate(p)?;
        let v = self.corners(base);
        let (gy, gz) = (1.0 - fy, 1.0 - fz);
        // Differences along x on the four x-edges, then interpolated.
        let dx = (v[1] - v[0]) * gy * gz
            + (v[3] - v[2]) * fy * gz
            + (v[5] - v[4]) * gy * fz
            + (v[7] - v[6]) * fy * fz;
        let x00 = v[0] + (v[1] - v[0]) * fx;
        let x10 = v[2] + (v[3] - v[2]) * fx;
        let x01 = v[4] + (v[5] - v[4]) * fx;
        let x11 = v[6] + (v[7] - v[6]) * fx;
        let dy = (x10 - x00) * gz + (x11 - x01) * fz;
        let y0 = x00 + (x10 - x00) * fy;
        let y1 = x01 + (x11 - x01) * fy;
        let dz = y1 - y0;
        let d = y0 + dz * fz;
        Some((d, Vector3::new(dx, dy, dz) * self.inv_cell))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A grid of an analytic field must reproduce it where trilinear
    /// interpolation is exact (an affine field), gradient included.
    #[test]
    fn affine_field_is_reproduced_with_its_gradient() {
        let lo = Point3::new(-0.1, -0.2, 0.0);
        let hi = Point3::new(0.1, 0.1, 0.05);
        let plane = |p: &Point3<Real>, _: Real| 0.3 * p.x - 0.5 * p.y + 0.2 * p.z + 0.01;
        let grid = SdfGrid::build(&lo, &hi, 0.02, 0.01, plane);
        for p in [
            Point3::new(0.013, -0.071, 0.0333),
            Point3::new(-0.09, 0.09, 0.001),
        ] {
            let (d, g) = grid.distance_and_gradient(&p).unwrap();
            assert!((d - plane(&p, 0.0)).abs() < 1e-6, "{d}");
            assert!((g - Vector3::new(0.3, -0.5, 0.2)).norm() < 1e-5, "{g}");
            assert!((grid.distance(&p).unwrap() - d).abs() < 1e-12);
        }
    }

    #[test]
    fn outside_and_nan_are_none() {
        let grid = SdfGrid::build(
            &Point3::origin(),
            &Point3::new(0.1, 0.1, 0.1),
            0.0,
            0.01,
            |p, _| p.x,
        );
        let (lo, hi) = grid.bounds();
        assert!(
            grid.distance(&(lo - Vector3::new(1e-6, 0.0, 0.0)))
                .is_none()
        );
        assert!(
            grid.distance(&(hi + Vector3::new(0.0, 0.0, 1e-6)))
                .is_none()
        );
        assert!(
            grid.distance(&hi).is_some(),
            "the far corner belongs to the grid"
        );
        assert!(grid.distance(&Point3::new(Real::NAN, 0.0, 0.0)).is_none());
    }

    #[test]
    fn grid_covers_box_plus_margin() {
        let lo = Point3::new(0.0, 0.0, 0.0);
        let hi = Point3::new(0.1, 0.05, 0.02);
        let grid = SdfGrid::build(&lo, &hi, 0.03, 0.004, |_, _| 0.0);
        let (glo, ghi) = grid.bounds();
        for a in 0..3 {
            assert!(glo[a] <= lo[a] - 0.03 + 1e-12 && ghi[a] >= hi[a] + 0.03 - 1e-12);
        }
    }
}
