//! Point samples grouped in small cubic cells, for the two per-particle
//! scans of an update: the object's surface samples against the robot's
//! swept volume, and a contacted chain's link samples against the object's
//! signed distance. A whole cell is skipped when its centre rules it out.

use std::collections::HashSet;

use palpate_geometry::math::{Point3, Pose, Vector3};
use palpate_geometry::object_model::ObjectModel;
use palpate_geometry::rng::seeded_rng;

use crate::occupancy::SweptOccupancy;

/// Surface samples of the object (object frame), grouped in clusters that
/// each fit in a ball of radius `0.87 * cluster_edge` around the cluster
/// centre: a particle skips a cluster whose centre the swept volume's block
/// mask calls far, and reads its points in memory order otherwise.
#[derive(Default)]
pub(crate) struct ObjectSamples {
    clusters: Clusters,
}

impl ObjectSamples {
    /// Samples about `spacing` apart (area-uniform draws from a fixed seed,
    /// thinned to one per cubic cell of that edge; deterministic), grouped
    /// by cubic cells of edge `cluster_edge`.
    pub(crate) fn new(object: &ObjectModel, spacing: f64, cluster_edge: f64) -> Self {
        let target = (object.surface_area() / (spacing * spacing)).ceil() as usize;
        let draws = object.sample_surface(4 * target.max(1), &mut seeded_rng(0x5EED));
        let mut seen = HashSet::new();
        let points = draws
            .into_iter()
            .map(|(p, _)| p)
            .filter(|p| seen.insert(p.coords.map(|v| (v / spacing).floor() as i64)))
            .collect();
        Self {
            clusters: Clusters::new(points, cluster_edge),
        }
    }

    /// The largest count of `grid` over the samples of the object at
    /// `world_from_object`.
    pub(crate) fn max_count(&self, grid: &SweptOccupancy, world_from_object: &Pose) -> u8 {
        let mut count = 0;
        let map = grid.voxel_map(world_from_object);
        for (centre, range) in self.clusters.centres.iter().zip(&self.clusters.ranges) {
            if !grid.is_near_voxel(&map.apply(centre)) {
                continue;
            }
            for p in &self.clusters.points[range.clone()] {
                count = count.max(grid.at_voxel(&map.apply(p)));
            }
        }
        count
    }
}

/// Edge (m) of the cells that group a contacted chain's link samples for
/// the touch test.
pub(crate) const TOUCH_CLUSTER_M: f64 = 0.01;

/// Points grouped by cubic cells: each cell's points lie within
/// `radius` of its centre, and are contiguous in `points`.
#[derive(Default)]
pub(crate) struct Clusters {
    centres: Vec<Point3<f64>>,
    ranges: Vec<std::ops::Range<usize>>,
    points: Vec<Point3<f64>>,
    radius: f64,
}

impl Clusters {
    /// Groups `points` by cubic cells of edge `edge` (deterministic order).
    pub(crate) fn new(points: Vec<Point3<f64>>, edge: f64) -> Self {
        let cell = |p: &Point3<f64>| p.coords.map(|v| (v / edge).floor() as i64);
        let mut keyed: Vec<(Vector3<i64>, Point3<f64>)> =
            points.into_iter().map(|p| (cell(&p), p)).collect();
        // Stable sort by cell: deterministic, each cell contiguous.
        keyed.sort_by_key(|(c, _)| (c.z, c.y, c.x));
        let mut out = Self {
            radius: 0.5 * 3f64.sqrt() * edge,
            ..Self::default()
        };
        let mut start = 0;
        while start < keyed.len() {
            let key = keyed[start].0;
            let end = start + keyed[start..].iter().take_while(|(c, _)| *c == key).count();
            out.centres
                .push(Point3::from(key.map(|v| (v as f64 + 0.5) * edge)));
            out.ranges.push(start..end);
            start = end;
        }
        out.points = keyed.into_iter().map(|(_, p)| p).collect();
        out
    }

    /// True when some point (world) lies within `tolerance` of the surface
    /// of the object at `object_from_world`, or inside it.
    pub(crate) fn touches(
        &self,
        object: &ObjectModel,
        object_from_world: &Pose,
        tolerance: f64,
    ) -> bool {
        let bounds = MeshBox::of(object);
        for (centre, range) in self.centres.iter().zip(&self.ranges) {
            if self.cell_beyond(object, &bounds, &(object_from_world * centre), tolerance) {
                continue;
            }
            let hit = self.points[range.clone()].iter().any(|p| {
                let q = object_from_world * p;
                bounds.contains(&q, tolerance) && object.signed_distance(&q) <= tolerance
            });
            if hit {
                return true;
            }
        }
        false
    }

    /// The smallest distance (m) from a point (world) to the surface of the
    /// object at `object_from_world`, 0 for a point inside it; `None` when
    /// every point is further than `reach`.
    pub(crate) fn nearest_distance(
        &self,
        object: &ObjectModel,
        object_from_world: &Pose,
        reach: f64,
    ) -> Option<f64> {
        let bounds = MeshBox::of(object);
        let mut best = reach;
        let mut found = false;
        for (centre, range) in self.centres.iter().zip(&self.ranges) {
            // A cell that holds no point within `best` holds no nearer one.
            if self.cell_beyond(object, &bounds, &(object_from_world * centre), best) {
                continue;
            }
            for p in &self.points[range.clone()] {
                let q = object_from_world * p;
                if !bounds.contains(&q, best) {
                    continue;
                }
                let d = object.signed_distance(&q).max(0.0);
                if d <= best {
                    best = d;
                    found = true;
                }
            }
        }
        found.then_some(best)
    }

    /// True when no point of the cell centred at `c` (object frame) can lie
    /// within `reach` of the surface. Outside the mesh's box inflated by the
    /// cell's radius and the reach, every point of the cell is further; the
    /// signed distance is 1-Lipschitz, so a centre further than the radius
    /// and the reach (plus a grid cell of interpolation slack) rules the
    /// cell out too.
    fn cell_beyond(
        &self,
        object: &ObjectModel,
        bounds: &MeshBox,
        c: &Point3<f64>,
        reach: f64,
    ) -> bool {
        let slack = self.radius + reach;
        !bounds.contains(c, slack)
            || (object.grid_contains(c) && object.signed_distance(c) > slack + object.cell_size_m())
    }
}

/// The object's mesh box (object frame), which the cluster queries test
/// points against before any distance query.
struct MeshBox {
    lo: Point3<f64>,
    hi: Point3<f64>,
}

impl MeshBox {
    fn of(object: &ObjectModel) -> Self {
        let (lo, hi) = object.mesh_bounds();
        Self { lo, hi }
    }

    /// True when `q` lies in the box inflated by `slack`.
    fn contains(&self, q: &Point3<f64>, slack: f64) -> bool {
        (0..3).all(|a| q[a] >= self.lo[a] - slack && q[a] <= self.hi[a] + slack)
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use palpate_geometry::math::pose_from_xyz_rpy;
    use palpate_geometry::object_model::{SdfOptions, primitives};
    use rand::RngExt;

    use super::*;

    /// The nearest distance equals the brute-force minimum over the points
    /// (0 inside), and is `None` exactly when every point is beyond reach.
    #[test]
    fn the_nearest_distance_is_the_brute_force_minimum() {
        let options = SdfOptions {
            cell_size_m: 0.004,
            ..SdfOptions::default()
        };
        let object = ObjectModel::from_mesh(
            primitives::cylinder(0.04, 0.1, 48),
            Path::new("<cylinder>"),
            &options,
        )
        .expect("a cylinder model");
        // The object's frame is the world's shifted: the points' centres
        // fall within 12 cm of the cylinder's axis.
        let object_from_world = pose_from_xyz_rpy([-0.5, 0.1, -0.05], [0.0, 0.0, 0.0]);
        let mut rng = seeded_rng(17);
        let (mut within, mut beyond) = (0, 0);
        for trial in 0..40 {
            let centre: [f64; 3] =
                std::array::from_fn(|a| [0.5, -0.1, 0.05][a] + rng.random_range(-0.12..0.12));
            let points: Vec<Point3<f64>> = (0..60)
                .map(|_| {
                    Point3::from(std::array::from_fn::<f64, 3, _>(|a| {
                        centre[a] + rng.random_range(-0.03..0.03)
                    }))
                })
                .collect();
            let brute = points
                .iter()
                .map(|p| object.signed_distance(&(object_from_world * p)).max(0.0))
                .fold(f64::INFINITY, f64::min);
            let reach = 0.05;
            let clusters = Clusters::new(points, 0.01);
            let nearest = clusters.nearest_distance(&object, &object_from_world, reach);
            if brute <= reach {
                let d = nearest.unwrap_or_else(|| panic!("trial {trial}: none, brute {brute}"));
                assert!(
                    (d - brute).abs() < 1e-12,
                    "trial {trial}: {d} against {brute}"
                );
                within += 1;
            } else {
                assert_eq!(nearest, None, "trial {trial}: brute {brute}");
                beyond += 1;
            }
        }
        assert!(
            within >= 10 && beyond >= 5,
            "{within} within reach, {beyond} beyond"
        );
    }
}
