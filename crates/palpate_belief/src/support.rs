//! The support prior: an object standing on a table rests on it. A fit
//! from one partial view can leave the object's height (a can seen from the
//! side slides along its axis) and so its depth into the table free; a
//! robot sees the table and knows the object cannot be inside it or float
//! above it. [`rest_on_plane`] moves each pose vertically, keeping its
//! rotation and its horizontal position, until the object's lowest point
//! lies on the plane.

use palpate_geometry::math::{Point3, Pose, Real, Vector3};
use rayon::prelude::*;

/// Moves each of `poses` (`world_from_object`) along world `z` so that the
/// lowest of `points` (object frame: the object's mesh vertices) lies at
/// height `plane_z`. Exact for any rotation: the lowest point of a rotated
/// object is the vertex of least `z` after the rotation.
pub fn rest_on_plane(poses: &mut [Pose], points: &[Point3<Real>], plane_z: Real) {
    if points.is_empty() {
        return;
    }
    poses.par_iter_mut().for_each(|pose| {
        // World z of a point p is (R p).z + t.z = (R^T e_z) . p + t.z.
        let up = pose.rotation.inverse() * Vector3::z();
        let lowest = points
            .iter()
            .map(|p| up.dot(&p.coords))
            .fold(Real::INFINITY, Real::min);
        pose.translation.vector.z = plane_z - lowest;
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use palpate_geometry::math::{Translation3, UnitQuaternion};

    fn cube() -> Vec<Point3<Real>> {
        let mut v = Vec::new();
        for x in [-0.05, 0.05] {
            for y in [-0.05, 0.05] {
                for z in [0.0, 0.1] {
                    v.push(Point3::new(x, y, z));
                }
            }
        }
        v
    }

    #[test]
    fn an_upright_object_sits_on_the_plane_and_keeps_its_place() {
        let mut poses = vec![
            Pose::from_parts(
                Translation3::new(0.4, 0.1, 0.93),
                UnitQuaternion::identity(),
            ),
            Pose::from_parts(
                Translation3::new(0.5, -0.2, 0.6),
                UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.7),
            ),
        ];
        let before = poses.clone();
        rest_on_plane(&mut poses, &cube(), 0.75);
        for (p, b) in poses.iter().zip(&before) {
            assert!((p.translation.vector.z - 0.75).abs() < 1e-12, "{p}");
            assert_eq!(p.translation.vector.x, b.translation.vector.x);
            assert_eq!(p.translation.vector.y, b.translation.vector.y);
            assert_eq!(p.rotation, b.rotation);
        }
    }

    #[test]
    fn a_tilted_object_rests_on_its_lowest_corner() {
        let tilt = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.3);
        let mut poses = vec![Pose::from_parts(Translation3::new(0.0, 0.0, 2.0), tilt)];
        let points = cube();
        rest_on_plane(&mut poses, &points, 0.75);
        let lowest = points
            .iter()
            .map(|p| (poses[0] * p).z)
            .fold(Real::INFINITY, Real::min);
        assert!((lowest - 0.75).abs() < 1e-12, "{lowest}");
    }
}
