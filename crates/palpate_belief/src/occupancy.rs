//! The robot's swept volume over the traversed configurations, as a voxel
//! grid in the world frame: each voxel counts the configurations at which
//! its centre lies inside some robot link shrunk by that link's penetration
//! tolerance. A particle's object penetrates the robot when one of its
//! surface samples lands in a counted voxel.
//!
//! Why this way round (object points in robot volume, not robot points in
//! object): the mug's walls are 5 mm thin, so no point of a finger passing
//! through a wall is ever more than 2.5 mm deep in the object, while the
//! wall's surface is a centimetre deep in the finger. Why a grid: one
//! lookup per object sample and particle, whatever the number of
//! configurations.

use palpate_geometry::math::{Matrix3, Point3, Pose, Vector3};
use palpate_kinematics::{CollisionGeometry, CollisionShape};

/// Largest number of voxels a grid may hold; beyond it the voxel edge grows
/// (documented in `BeliefParams::sweep_voxel_m`).
pub(crate) const MAX_VOXELS: usize = 1 << 23;

/// Where the voxels are: the grid's corner, voxel edge and node counts.
#[derive(Debug, Clone, Copy)]
struct Frame {
    origin: Point3<f64>,
    voxel: f64,
    dims: [usize; 3],
}

/// Edge of a block, in voxels: voxels are stored in blocks of `BLOCK^3`,
/// allocated only where the robot is, so that the lookups of a scan touch a
/// few hundred kilobytes instead of a dense grid of megabytes.
const BLOCK: usize = 8;
const BLOCK_VOXELS: usize = BLOCK * BLOCK * BLOCK;

/// A world-frame voxel grid: per voxel, the number of configurations at
/// which it lies inside the (shrunk) robot, saturating at 255.
#[derive(Debug, Clone)]
pub(crate) struct SweptOccupancy {
    frame: Frame,
    blocks: [usize; 3],
    /// Per block: 0 when empty, else 1 + its index in the pool.
    table: Vec<u32>,
    /// The pool of allocated blocks, `BLOCK_VOXELS` counts each.
    cells: Vec<u8>,
    /// Parallel to `cells`: the configuration (+1) that last counted each
    /// voxel, so that two links covering it at one configuration count once.
    stamp: Vec<u16>,
    /// Per block: true when it or one of its 26 neighbours is allocated
    /// (filled by `finish`).
    near: Vec<bool>,
}

/// One robot shape placed in the world at one configuration, to rasterise.
pub(crate) struct PlacedShape<'a> {
    pub(crate) world_from_shape: Pose,
    pub(crate) geometry: &'a CollisionGeometry,
    /// Penetration tolerance (m): the shape is shrunk by it.
    pub(crate) tolerance: f64,
}

impl<'a> PlacedShape<'a> {
    /// `shape` of a link at `world_from_link`.
    pub(crate) fn new(world_from_link: &Pose, shape: &'a CollisionShape, tolerance: f64) -> Self {
        Self {
            world_from_shape: world_from_link * shape.link_from_shape,
            geometry: &shape.geometry,
            tolerance,
        }
    }
}

impl SweptOccupancy {
    /// An empty grid covering the cube of half edge `half_extent` around
    /// `centre`, voxels of edge `voxel` (grown if the grid would exceed
    /// [`MAX_VOXELS`]).
    pub(crate) fn new(centre: Point3<f64>, half_extent: f64, voxel: f64) -> Self {
        let mut voxel = voxel;
        let n = |v: f64| ((2.0 * half_extent / v).ceil() as usize).max(1);
        while n(voxel).pow(3) > MAX_VOXELS {
            voxel *= 1.25;
        }
        let side = n(voxel);
        let origin = centre - Vector3::repeat(0.5 * side as f64 * voxel);
        let blocks = side.div_ceil(BLOCK);
        Self {
            frame: Frame {
                origin,
                voxel,
                dims: [side; 3],
            },
            blocks: [blocks; 3],
            table: vec![0; blocks * blocks * blocks],
            cells: Vec::new(),
            stamp: Vec::new(),
            near: Vec::new(),
        }
    }

    /// Edge (m) of a block: every point within this distance of a point `p`
    /// with `!is_near(p)` has count 0.
    pub(crate) fn block_m(&self) -> f64 {
        BLOCK as f64 * self.frame.voxel
    }

    /// The pool index of voxel `(i, j, k)`, allocating its block.
    fn cell_mut(&mut self, i: usize, j: usize, k: usize) -> usize {
        let [bx, by, _] = self.blocks;
        let b = ((k / BLOCK) * by + j / BLOCK) * bx + i / BLOCK;
        if self.table[b] == 0 {
            self.cells.resize(self.cells.len() + BLOCK_VOXELS, 0);
            self.stamp.resize(self.stamp.len() + BLOCK_VOXELS, 0);
            self.table[b] = u32::try_from(self.cells.len() / BLOCK_VOXELS)
                .expect("MAX_VOXELS keeps the pool within u32 blocks");
        }
        let local = ((k % BLOCK) * BLOCK + j % BLOCK) * BLOCK + i % BLOCK;
        (self.table[b] as usize - 1) * BLOCK_VOXELS + local
    }

    /// Counts the voxels inside any of `shapes` (all at configuration number
    /// `config`, counted at most once per voxel).
    pub(crate) fn add_configuration(&mut self, config: usize, shapes: &[PlacedShape<'_>]) {
        let stamp = u16::try_from(config + 1).unwrap_or(u16::MAX);
        let frame = self.frame;
        for shape in shapes {
            rasterise(&frame, shape, |i, j, k| {
                let c = self.cell_mut(i, j, k);
                if self.stamp[c] != stamp {
                    self.stamp[c] = stamp;
                    self.cells[c] = self.cells[c].saturating_add(1);
                }
            });
        }
    }

    /// Fills the neighbourhood mask once everything is added.
    pub(crate) fn finish(&mut self) {
        let [bx, by, bz] = self.blocks;
        self.near = vec![false; bx * by * bz];
        for k in 0..bz {
            for j in 0..by {
                for i in 0..bx {
                    if self.table[(k * by + j) * bx + i] == 0 {
                        continue;
                    }
                    for nk in k.saturating_sub(1)..(k + 2).min(bz) {
                        for nj in j.saturating_sub(1)..(j + 2).min(by) {
                            for ni in i.saturating_sub(1)..(i + 2).min(bx) {
                                self.near[(nk * by + nj) * bx + ni] = true;
                            }
                        }
                    }
                }
            }
        }
        // The stamps are only needed while configurations are added.
        self.stamp = Vec::new();
    }

    /// True when no voxel was counted: nothing can penetrate.
    pub(crate) fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// The affine map from a frame `b` into continuous voxel coordinates
    /// (voxel `i` spans `[i, i + 1)`), for `world_from_b`: one matrix-vector
    /// product per point instead of a pose transform, a subtraction and
    /// three divisions.
    pub(crate) fn voxel_map(&self, world_from_b: &Pose) -> VoxelMap {
        let inv = 1.0 / self.frame.voxel;
        VoxelMap {
            linear: world_from_b.rotation.to_rotation_matrix().into_inner() * inv,
            offset: (world_from_b.translation.vector - self.frame.origin.coords) * inv,
        }
    }

    /// The count of the voxel at voxel coordinates `v` (0 outside the grid
    /// or in an empty block).
    #[inline]
    pub(crate) fn at_voxel(&self, v: &Vector3<f64>) -> u8 {
        let d = self.frame.dims;
        // `!(x >= 0)` is also true for NaN: a non-finite particle reads 0.
        if !(v.x >= 0.0 && v.y >= 0.0 && v.z >= 0.0)
            || v.x >= d[0] as f64
            || v.y >= d[1] as f64
            || v.z >= d[2] as f64
        {
            return 0;
        }
        let (i, j, k) = (v.x as usize, v.y as usize, v.z as usize);
        let [bx, by, _] = self.blocks;
        let t = self.table[((k / BLOCK) * by + j / BLOCK) * bx + i / BLOCK] as usize;
        if t == 0 {
            return 0;
        }
        let local = ((k % BLOCK) * BLOCK + j % BLOCK) * BLOCK + i % BLOCK;
        self.cells[(t - 1) * BLOCK_VOXELS + local]
    }

    /// False when no counted voxel lies within [`Self::block_m`]
    /// of the point at voxel coordinates `v` (one lookup in the block
    /// mask). Valid after `finish`.
    #[inline]
    pub(crate) fn is_near_voxel(&self, v: &Vector3<f64>) -> bool {
        let b = self.blocks;
        let f = v / BLOCK as f64;
        if !(f.x >= -1.0 && f.y >= -1.0 && f.z >= -1.0)
            || f.x >= b[0] as f64 + 1.0
            || f.y >= b[1] as f64 + 1.0
            || f.z >= b[2] as f64 + 1.0
        {
            return false;
        }
        // Just outside the grid, the border block's mask answers.
        let c = |x: f64, n: usize| (x.max(0.0) as usize).min(n - 1);
        self.near[(c(f.z, b[2]) * b[1] + c(f.y, b[1])) * b[0] + c(f.x, b[0])]
    }

    /// World-point versions of the lookups: the tests' oracle for the
    /// voxel-map path.
    #[cfg(test)]
    fn voxel_of(&self, p: &Point3<f64>) -> Vector3<f64> {
        (p.coords - self.frame.origin.coords) / self.frame.voxel
    }

    /// [`Self::at_voxel`] of a world point.
    #[cfg(test)]
    pub(crate) fn at(&self, p: &Point3<f64>) -> u8 {
        self.at_voxel(&self.voxel_of(p))
    }

    /// [`Self::is_near_voxel`] of a world point.
    #[cfg(test)]
    pub(crate) fn is_near(&self, p: &Point3<f64>) -> bool {
        self.is_near_voxel(&self.voxel_of(p))
    }
}

/// An affine map into a grid's voxel coordinates (see
/// [`SweptOccupancy::voxel_map`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct VoxelMap {
    linear: Matrix3<f64>,
    offset: Vector3<f64>,
}

impl VoxelMap {
    /// The voxel coordinates of `p`.
    #[inline]
    pub(crate) fn apply(&self, p: &Point3<f64>) -> Vector3<f64> {
        self.linear * p.coords + self.offset
    }
}

/// Calls `visit(i, j, k)` for every voxel whose centre lies inside the
/// shape (scanlines along world x: one line-shape intersection per row).
fn rasterise(frame: &Frame, shape: &PlacedShape<'_>, mut visit: impl FnMut(usize, usize, usize)) {
    let Some(local) = ShrunkShape::new(shape.geometry, shape.tolerance) else {
        return;
    };
    let world_from_shape = &shape.world_from_shape;
    // World AABB of the shape from its local box's corners.
    let h = local.half_box();
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for corner in 0..8 {
        let c = Point3::new(
            if corner & 1 == 0 { -h.x } else { h.x },
            if corner & 2 == 0 { -h.y } else { h.y },
            if corner & 4 == 0 { -h.z } else { h.z },
        );
        let w = world_from_shape * c;
        lo = lo.inf(&w.coords);
        hi = hi.sup(&w.coords);
    }
    let (origin, voxel, dims) = (frame.origin, frame.voxel, frame.dims);
    // Voxel index ranges whose centres may lie inside.
    let range = |a: usize, lo: f64, hi: f64| -> Option<(usize, usize)> {
        let first = ((lo - origin[a]) / voxel - 0.5).ceil().max(0.0);
        let last = ((hi - origin[a]) / voxel - 0.5)
            .floor()
            .min(dims[a] as f64 - 1.0);
        (first <= last).then_some((first as usize, last as usize))
    };
    let (Some((j0, j1)), Some((k0, k1)), Some(_)) = (
        range(1, lo.y, hi.y),
        range(2, lo.z, hi.z),
        range(0, lo.x, hi.x),
    ) else {
        return;
    };
    let shape_from_world = world_from_shape.inverse();
    // Each row is the world line (x, y_j, z_k); in the shape frame it is
    // `o + t d` with `t` the world x.
    let d = shape_from_world.rotation * Vector3::x();
    for k in k0..=k1 {
        let z = origin.z + (k as f64 + 0.5) * voxel;
        for j in j0..=j1 {
            let y = origin.y + (j as f64 + 0.5) * voxel;
            let o = shape_from_world * Point3::new(0.0, y, z);
            let Some((t0, t1)) = local.line_interval(&o.coords, &d) else {
                continue;
            };
            let Some((first, last)) = range(0, t0, t1) else {
                continue;
            };
            for i in first..=last {
                visit(i, j, k);
            }
        }
    }
}

/// A collision primitive shrunk by a tolerance, in its own frame.
enum ShrunkShape {
    Box(Vector3<f64>),
    /// Radius, half length (z), radius of the end spheres (0 for a cylinder).
    Round {
        radius: f64,
        half_length: f64,
        capsule: bool,
    },
    Sphere(f64),
}

impl ShrunkShape {
    /// `None` when the tolerance consumes the shape. Meshes are approximated
    /// by their vertices' bounding box (conservative: see the crate doc).
    fn new(geometry: &CollisionGeometry, tol: f64) -> Option<Self> {
        let positive = |v: f64| (v > 0.0).then_some(v);
        Some(match geometry {
            CollisionGeometry::Box { half_extents } => {
                let h = half_extents.map(|v| v - tol);
                positive(h.min())?;
                Self::Box(h)
            }
            CollisionGeometry::Cylinder { radius, length } => Self::Round {
                radius: positive(radius - tol)?,
                half_length: positive(0.5 * length - tol)?,
                capsule: false,
            },
            CollisionGeometry::Capsule { radius, length } => Self::Round {
                radius: positive(radius - tol)?,
                half_length: 0.5 * length,
                capsule: true,
            },
            CollisionGeometry::Sphere { radius } => Self::Sphere(positive(radius - tol)?),
            CollisionGeometry::Mesh { mesh, .. } => {
                let (lo, hi) = mesh.bounds();
                // A box centred on the origin that holds the vertices.
                let h = lo.coords.abs().sup(&hi.coords.abs()).map(|v| v - tol);
                positive(h.min())?;
                Self::Box(h)
            }
        })
    }

    /// Half extents of a local box holding the shape.
    fn half_box(&self) -> Vector3<f64> {
        match self {
            Self::Box(h) => *h,
            Self::Round {
                radius,
                half_length,
                capsule,
            } => Vector3::new(
                *radius,
                *radius,
                half_length + if *capsule { *radius } else { 0.0 },
            ),
            Self::Sphere(r) => Vector3::repeat(*r),
        }
    }

    /// The parameter interval `[t0, t1]` where `o + t d` (|d| = 1) lies
    /// inside the shape, `None` when the line misses it.
    fn line_interval(&self, o: &Vector3<f64>, d: &Vector3<f64>) -> Option<(f64, f64)> {
        match self {
            Self::Box(h) => {
                let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
                for a in 0..3 {
                    if !slab(o[a], d[a], h[a], &mut t0, &mut t1) {
                        return None;
                    }
                }
                (t0 <= t1).then_some((t0, t1))
            }
            Self::Sphere(r) => sphere_interval(o, d, *r),
            Self::Round {
                radius,
                half_length,
                capsule,
            } => {
                let mut cylinder = disc_interval(o, d, *radius).and_then(|(mut t0, mut t1)| {
                    slab(o.z, d.z, *half_length, &mut t0, &mut t1).then_some(())?;
                    (t0 <= t1).then_some((t0, t1))
                });
                if *capsule {
                    // A capsule is convex: its interval is the hull of its
                    // parts' intervals.
                    for end in [-half_length, *half_length] {
                        let c = Vector3::new(0.0, 0.0, end);
                        if let Some((a, b)) = sphere_interval(&(o - c), d, *radius) {
                            cylinder = Some(match cylinder {
                                Some((t0, t1)) => (t0.min(a), t1.max(b)),
                                None => (a, b),
                            });
                        }
                    }
                }
                cylinder
            }
        }
    }
}

/// Narrows `[t0, t1]` to where `|o + t d| <= h` on one axis; false if empty.
fn slab(o: f64, d: f64, h: f64, t0: &mut f64, t1: &mut f64) -> bool {
    if d.abs() < 1e-12 {
        return o.abs() <= h;
    }
    let (a, b) = ((-h - o) / d, (h - o) / d);
    let (a, b) = if a < b { (a, b) } else { (b, a) };
    *t0 = t0.max(a);
    *t1 = t1.min(b);
    *t0 <= *t1
}

/// Where `|o + t d| <= r` (|d| = 1).
fn sphere_interval(o: &Vector3<f64>, d: &Vector3<f64>, r: f64) -> Option<(f64, f64)> {
    let b = o.dot(d);
    let c = o.norm_squared() - r * r;
    let disc = b * b - c;
    (disc >= 0.0).then(|| (-b - disc.sqrt(), -b + disc.sqrt()))
}

/// Where the xy-projection of `o + t d` lies within radius `r` of the z
/// axis (the whole line when it is parallel to z and inside).
fn disc_interval(o: &Vector3<f64>, d: &Vector3<f64>, r: f64) -> Option<(f64, f64)> {
    let a = d.x * d.x + d.y * d.y;
    let c = o.x * o.x + o.y * o.y - r * r;
    if a < 1e-24 {
        return (c <= 0.0).then_some((f64::NEG_INFINITY, f64::INFINITY));
    }
    let b = o.x * d.x + o.y * d.y;
    let disc = b * b - a * c;
    (disc >= 0.0).then(|| ((-b - disc.sqrt()) / a, (-b + disc.sqrt()) / a))
}

#[cfg(test)]
mod tests {
    use super::*;
    use palpate_geometry::math::pose_from_xyz_rpy;
    use palpate_geometry::rng::seeded_rng;
    use rand::RngExt;

    /// Exact point-in-shrunk-shape test, to compare the rasteriser with.
    fn inside(geometry: &CollisionGeometry, tol: f64, p: &Point3<f64>) -> bool {
        match geometry {
            CollisionGeometry::Box { half_extents } => {
                (0..3).all(|a| p[a].abs() <= half_extents[a] - tol)
            }
            CollisionGeometry::Cylinder { radius, length } => {
                (p.x * p.x + p.y * p.y).sqrt() <= radius - tol && p.z.abs() <= 0.5 * length - tol
            }
            CollisionGeometry::Capsule { radius, length } => {
                let z = p.z.clamp(-0.5 * length, 0.5 * length);
                (p.coords - Vector3::new(0.0, 0.0, z)).norm() <= radius - tol
            }
            CollisionGeometry::Sphere { radius } => p.coords.norm() <= radius - tol,
            CollisionGeometry::Mesh { .. } => unreachable!("not tested"),
        }
    }

    #[test]
    fn rasterised_voxels_match_the_exact_inside_test() {
        let shapes = [
            CollisionGeometry::Box {
                half_extents: Vector3::new(0.03, 0.011, 0.01),
            },
            CollisionGeometry::Cylinder {
                radius: 0.02,
                length: 0.06,
            },
            CollisionGeometry::Capsule {
                radius: 0.012,
                length: 0.04,
            },
            CollisionGeometry::Sphere { radius: 0.025 },
        ];
        let mut rng = seeded_rng(8);
        for geometry in &shapes {
            let shape = CollisionShape {
                link_from_shape: pose_from_xyz_rpy([0.01, -0.02, 0.005], [0.4, -0.7, 1.1]),
                geometry: geometry.clone(),
            };
            let world_from_link = pose_from_xyz_rpy([0.5, 0.1, 0.8], [0.2, 0.3, -0.5]);
            let placed = PlacedShape::new(&world_from_link, &shape, 0.003);
            let mut grid = SweptOccupancy::new(Point3::new(0.5, 0.1, 0.8), 0.06, 0.002);
            grid.add_configuration(0, std::slice::from_ref(&placed));
            assert!(!grid.is_empty());
            let mut wrong = 0;
            let trials = 4000;
            for _ in 0..trials {
                // A voxel centre near the shape.
                let idx: [usize; 3] = std::array::from_fn(|_| rng.random_range(15..45));
                let centre = Point3::from(
                    grid.frame.origin.coords
                        + Vector3::from_fn(|a, _| (idx[a] as f64 + 0.5) * grid.frame.voxel),
                );
                let local = placed.world_from_shape.inverse() * centre;
                let expected = inside(geometry, 0.003, &local);
                if (grid.at(&centre) > 0) != expected {
                    wrong += 1;
                }
            }
            // Only rounding at the boundary may differ.
            assert!(wrong * 200 < trials, "{geometry:?}: {wrong} of {trials}");
        }
    }

    #[test]
    fn far_by_the_coarse_mask_means_nothing_counted_within_a_block() {
        let shape = CollisionShape {
            link_from_shape: pose_from_xyz_rpy([0.0; 3], [0.3, 0.2, 0.1]),
            geometry: CollisionGeometry::Box {
                half_extents: Vector3::new(0.03, 0.01, 0.01),
            },
        };
        let mut grid = SweptOccupancy::new(Point3::new(0.01, 0.0, 0.0), 0.12, 0.0025);
        let placed = PlacedShape::new(&Pose::identity(), &shape, 0.002);
        grid.add_configuration(0, &[placed]);
        grid.finish();
        let block = grid.block_m();
        let mut rng = seeded_rng(3);
        let (mut far, mut near) = (0, 0);
        for _ in 0..3000 {
            let p = Point3::from(Vector3::from_fn(|_, _| rng.random_range(-0.16..0.16)));
            if grid.is_near(&p) {
                near += 1;
                continue;
            }
            far += 1;
            for _ in 0..20 {
                let d = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0));
                let q = p + d.normalize() * block * rng.random::<f64>();
                assert_eq!(grid.at(&q), 0, "{p} far, but {q} counted");
            }
        }
        assert!(far > 1000 && near > 10, "far {far}, near {near}");
    }

    #[test]
    fn voxel_map_agrees_with_world_lookups() {
        let shape = CollisionShape {
            link_from_shape: Pose::identity(),
            geometry: CollisionGeometry::Cylinder {
                radius: 0.02,
                length: 0.05,
            },
        };
        let mut grid = SweptOccupancy::new(Point3::new(0.3, 0.0, 0.1), 0.06, 0.0025);
        let at = pose_from_xyz_rpy([0.3, 0.0, 0.1], [0.5, 0.0, 0.2]);
        grid.add_configuration(0, &[PlacedShape::new(&at, &shape, 0.002)]);
        grid.finish();
        let world_from_b = pose_from_xyz_rpy([0.25, -0.05, 0.12], [0.1, -0.4, 2.0]);
        let map = grid.voxel_map(&world_from_b);
        let mut rng = seeded_rng(13);
        for _ in 0..5000 {
            let p = Point3::from(Vector3::from_fn(|_, _| rng.random_range(-0.1..0.1)));
            let w = world_from_b * p;
            let v = map.apply(&p);
            // Points within a rounding error of a voxel face may differ.
            let frac = v.map(|x| (x - x.round()).abs());
            if frac.min() > 1e-9 {
                assert_eq!(grid.at_voxel(&v), grid.at(&w));
                assert_eq!(grid.is_near_voxel(&v), grid.is_near(&w));
            }
        }
    }

    #[test]
    fn a_voxel_counts_each_configuration_once() {
        let shape = CollisionShape {
            link_from_shape: Pose::identity(),
            geometry: CollisionGeometry::Sphere { radius: 0.02 },
        };
        let mut grid = SweptOccupancy::new(Point3::origin(), 0.05, 0.004);
        let a = PlacedShape::new(&Pose::identity(), &shape, 0.0);
        let b = PlacedShape::new(&Pose::identity(), &shape, 0.0);
        grid.add_configuration(0, &[a, b]);
        let c = PlacedShape::new(&pose_from_xyz_rpy([0.01, 0.0, 0.0], [0.0; 3]), &shape, 0.0);
        grid.add_configuration(1, &[c]);
        assert_eq!(grid.at(&Point3::new(0.005, 0.0, 0.0)), 2);
        assert_eq!(grid.at(&Point3::new(-0.015, 0.0, 0.0)), 1);
        assert_eq!(grid.at(&Point3::new(0.2, 0.0, 0.0)), 0);
        assert_eq!(grid.at(&Point3::new(f64::NAN, 0.0, 0.0)), 0);
    }
}
