//! How a trial injects Table I's initial pose error: through the camera's
//! calibration, the way a real robot gets a wrong pose estimate.
//!
//! The trial asks for an error of magnitude (`linear_m`, `angular`) on the
//! object's estimated pose, in a direction drawn from its seed. palpate builds
//! a world-frame transform `T` that rotates by the angle about a random axis
//! through the object's nominal centre and then translates by `linear_m` along
//! a random direction, and the believed camera pose becomes
//! `world_from_camera_believed = T * world_from_camera_true`. A cloud seen by
//! that camera and mapped into the world with the believed pose shows the
//! object exactly at `T * world_from_object`: the fitted belief then carries
//! the requested error (plus the fit's own noise, which the table reports as
//! measured).
//!
//! This uses the scenario's nominal object pose, which is experiment design
//! (where the experimenter put the mug), not something the robot's belief,
//! observation model or planner ever see.

use palpate_geometry::math::{Point3, Pose, Real, Translation3, UnitQuaternion, Vector3};
use palpate_geometry::metrics::angle_from_quaternion_distance;
use palpate_geometry::rng::SeededRng;
use rand::RngExt;

/// A uniformly distributed unit vector.
fn random_unit_vector(rng: &mut SeededRng) -> Vector3<Real> {
    // Marsaglia's method: uniform on the sphere, no rejection loop on NaN.
    loop {
        let a: Real = rng.random_range(-1.0..1.0);
        let b: Real = rng.random_range(-1.0..1.0);
        let s = a * a + b * b;
        if s < 1.0 && s > 1e-12 {
            let f = 2.0 * (1.0 - s).sqrt();
            return Vector3::new(a * f, b * f, 1.0 - 2.0 * s);
        }
    }
}

/// The world-frame error transform `T` of the module doc: rotation by the
/// angle whose `1 - |<q1,q2>|` is `angular`, about a random axis through
/// `object_centre`, then a translation of `linear_m` in a random direction.
#[must_use]
pub fn pose_error(
    linear_m: Real,
    angular: Real,
    object_centre: &Point3<Real>,
    rng: &mut SeededRng,
) -> Pose {
    let axis = nalgebra::Unit::new_normalize(random_unit_vector(rng));
    let angle = angle_from_quaternion_distance(angular);
    let rotation = UnitQuaternion::from_axis_angle(&axis, angle);
    let direction = random_unit_vector(rng);
    // x -> R (x - c) + c + t
    let c = object_centre.coords;
    let translation = c - rotation * c + direction * linear_m;
    Pose::from_parts(Translation3::from(translation), rotation)
}

/// The believed camera pose for a true camera pose and an error transform.
#[must_use]
pub fn believed_camera_pose(world_from_camera_true: &Pose, error: &Pose) -> Pose {
    error * world_from_camera_true
}

#[cfg(test)]
mod tests {
    use super::*;
    use palpate_geometry::math::pose_from_xyz_rpy;
    use palpate_geometry::metrics::{quaternion_distance, translation_distance};
    use palpate_geometry::rng::seeded_rng;

    #[test]
    fn object_seen_through_the_believed_camera_has_the_requested_error() {
        let world_from_object = pose_from_xyz_rpy([0.6, 0.1, 0.75], [0.0, 0.0, 0.4]);
        let centre = world_from_object * Point3::new(0.0, 0.0, 0.05);
        let world_from_camera = pose_from_xyz_rpy([0.2, 0.0, 1.5], [-2.3, 0.0, -1.57]);
        let mut rng = seeded_rng(5);
        for (linear, angular) in [(0.055909, 0.006344), (0.059935, 0.054883)] {
            let error = pose_error(linear, angular, &centre, &mut rng);
            let believed = believed_camera_pose(&world_from_camera, &error);
            // What the camera measures is camera_from_object; the robot maps it
            // through the believed camera pose.
            let camera_from_object = world_from_camera.inverse() * world_from_object;
            let estimated = believed * camera_from_object;
            let centre_estimated = estimated * Point3::new(0.0, 0.0, 0.05);
            assert!(((centre_estimated - centre).norm() - linear).abs() < 1e-9);
            let d = quaternion_distance(&estimated.rotation, &world_from_object.rotation);
            assert!((d - angular).abs() < 1e-9, "{d} vs {angular}");
            // The object's origin moves by more than the centre when rotated.
            assert!(translation_distance(&estimated, &world_from_object) > 0.0);
        }
    }

    #[test]
    fn same_seed_same_error() {
        let c = Point3::new(0.5, 0.0, 0.8);
        let a = pose_error(0.05, 0.01, &c, &mut seeded_rng(9));
        let b = pose_error(0.05, 0.01, &c, &mut seeded_rng(9));
        assert_eq!(a, b);
    }
}
