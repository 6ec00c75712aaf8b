//! What the fit needs to know of the object: its surface, sampled, and the
//! signed distance to it.

use palpate_geometry::object_model::ObjectModel;
use palpate_geometry::rng::SeededRng;
use palpate_geometry::{Point3, Real, Vector3};

/// A rigid object's surface in its own frame, as the fit queries it.
///
/// `palpate_geometry::object_model::ObjectModel` implements it; the trait
/// keeps the fit independent of how the distance is computed (grid, exact
/// mesh, analytic shape in a test).
pub trait SurfaceModel: Sync {
    /// The signed distance (m, negative inside) from `p` (object frame) to
    /// the surface, and the outward unit normal there (the distance's
    /// gradient).
    fn distance_and_normal(&self, p: &Point3<Real>) -> (Real, Vector3<Real>);

    /// Like [`Self::distance_and_normal`], but may answer `None` when `p` is
    /// known to be further than `max_dist` from the surface, which lets a
    /// model skip an expensive far-field query. The default always answers.
    fn distance_and_normal_within(
        &self,
        p: &Point3<Real>,
        max_dist: Real,
    ) -> Option<(Real, Vector3<Real>)> {
        let _ = max_dist;
        Some(self.distance_and_normal(p))
    }

    /// `n` points on the surface, area-weighted, with their outward unit
    /// normals, in the object frame.
    fn sample_surface(&self, n: usize, rng: &mut SeededRng) -> Vec<(Point3<Real>, Vector3<Real>)>;
}

impl SurfaceModel for ObjectModel {
    fn distance_and_normal(&self, p: &Point3<Real>) -> (Real, Vector3<Real>) {
        ObjectModel::distance_and_normal(self, p)
    }

    fn distance_and_normal_within(
        &self,
        p: &Point3<Real>,
        max_dist: Real,
    ) -> Option<(Real, Vector3<Real>)> {
        ObjectModel::distance_and_normal_within(self, p, max_dist)
    }

    fn sample_surface(&self, n: usize, rng: &mut SeededRng) -> Vec<(Point3<Real>, Vector3<Real>)> {
        ObjectModel::sample_surface(self, n, rng)
    }
}

/// A point with a unit normal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Oriented {
    /// The position (m).
    pub point: Point3<Real>,
    /// The unit normal.
    pub normal: Vector3<Real>,
}

/// Keeps, per cubic voxel of side `step`, the first point of each distinct
/// normal direction (normals within 30 deg of a kept one are dropped).
///
/// Averaging a voxel would cancel the opposite normals of a thin wall (a mug
/// is 3-5 mm thick, a voxel ~8 mm), so representatives are kept instead. The
/// output order follows the input order, hence is deterministic.
pub(crate) fn voxel_subsample(points: &[Oriented], step: Real) -> Vec<Oriented> {
    use std::collections::HashMap;
    const SAME_DIRECTION_COS: Real = 0.866; // cos 30 deg
    let mut kept_by_voxel: HashMap<[i64; 3], Vec<Vector3<Real>>> = HashMap::new();
    let mut out = Vec::new();
    for o in points {
        let key = [0, 1, 2].map(|k| (o.point[k] / step).floor() as i64);
        let kept = kept_by_voxel.entry(key).or_default();
        if kept.iter().all(|n| n.dot(&o.normal) < SAME_DIRECTION_COS) {
            kept.push(o.normal);
            out.push(*o);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thin_wall_keeps_both_sides() {
        let a = Oriented {
            point: Point3::new(0.001, 0.0, 0.0),
            normal: Vector3::x(),
        };
        let b = Oriented {
            point: Point3::new(0.002, 0.0, 0.0),
            normal: -Vector3::x(),
        };
        let c = Oriented {
            point: Point3::new(0.003, 0.0, 0.0),
            normal: Vector3::x(),
        };
        let out = voxel_subsample(&[a, b, c], 0.01);
        assert_eq!(out, vec![a, b]);
    }
}
