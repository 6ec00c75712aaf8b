//! How a trial injects Table I's initial pose error: through the camera's
//! calibration, the way a real robot gets a wrong pose estimate.
//!
//! The trial asks for an error of magnitude (`linear_m`, `angular`) on the
//! object's estimated pose, in a direction drawn from its seed. palpate builds
//! a world-frame transform `T` that turns by the angle about the vertical axis
//! through the object's nominal centre and then translates by `linear_m` in a
//! random horizontal direction, and the believed camera pose becomes
//! `world_from_camera_believed = T * world_from_camera_true`. A cloud seen by
//! that camera and mapped into the world with the believed pose shows the
//! object exactly at `T * world_from_object`: the fitted belief then carries
//! the requested error (plus the fit's own noise, which the table reports as
//! measured).
//!
//! Why horizontal and about the vertical: the mug stands on a table the robot
//! knows. An error with a vertical or tilting part would put the estimate
//! into the table or tip the mug over, which a robot that knows its table
//! rejects outright; the error that survives that check, and that touch has
//! to resolve, is the one in the table plane (docs/deviations.md#d-05).
//!
//! The robot knows its calibration is uncertain: [`CalibrationPrior`] spreads
//! the fitted particles by that uncertainty, in the same three degrees of
//! freedom, so that the belief covers poses the camera cannot tell apart.
//!
//! This uses the scenario's nominal object pose, which is experiment design
//! (where the experimenter put the mug), not something the robot's belief,
//! observation model or planner ever see.

use palpate_geometry::math::{Point3, Pose, Real, Translation3, UnitQuaternion, Vector3};
use palpate_geometry::metrics::angle_from_quaternion_distance;
use palpate_geometry::rng::SeededRng;
use rand::RngExt;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

/// How uncertain the robot knows its camera calibration to be, in the table
/// plane: the fitted particles are spread by it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CalibrationPrior {
    /// Standard deviation of the horizontal position error along each of x
    /// and y (m). Default 0.03: Table I's errors (5.3-6.4 cm) are about two
    /// standard deviations of the planar distance.
    pub translation_std_m: Real,
    /// Standard deviation of the yaw error (rad). Default 0.3 (17 degrees):
    /// Table I's angular errors are 13-38 degrees.
    pub yaw_std_rad: Real,
}

impl Default for CalibrationPrior {
    fn default() -> Self {
        Self {
            translation_std_m: 0.03,
            yaw_std_rad: 0.3,
        }
    }
}

impl CalibrationPrior {
    /// Checks that both deviations are finite and non-negative; the error
    /// names the field.
    ///
    /// # Errors
    /// The name of the field at fault.
    pub fn validate(&self) -> Result<(), String> {
        for (field, v) in [
            ("calibration.translation_std_m", self.translation_std_m),
            ("calibration.yaw_std_rad", self.yaw_std_rad),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{field} = {v}: must be finite and >= 0"));
            }
        }
        Ok(())
    }

    /// Each particle turned about the vertical through its own centre (the
    /// object-frame point `centre`) and shifted horizontally by one draw of
    /// the prior.
    #[must_use]
    pub fn spread(
        &self,
        particles: &[Pose],
        centre: &Point3<Real>,
        rng: &mut SeededRng,
    ) -> Vec<Pose> {
        particles
            .iter()
            .map(|p| {
                let dx: Real = StandardNormal.sample(rng);
                let dy: Real = StandardNormal.sample(rng);
                let dyaw: Real = StandardNormal.sample(rng);
                let error = planar_error(
                    Vector3::new(dx, dy, 0.0) * self.translation_std_m,
                    dyaw * self.yaw_std_rad,
                    &(p * centre),
                );
                error * p
            })
            .collect()
    }
}

/// `x -> R (x - c) + c + t` with `R` a turn of `yaw` about the vertical.
fn planar_error(translation: Vector3<Real>, yaw: Real, pivot: &Point3<Real>) -> Pose {
    let rotation = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw);
    let c = pivot.coords;
    Pose::from_parts(Translation3::from(c - rotation * c + translation), rotation)
}

/// The world-frame error transform `T` of the module doc: a turn about the
/// vertical through `object_centre` by the angle whose `1 - |<q1,q2>|` is
/// `angular` (sign drawn), then a horizontal translation of `linear_m` in a
/// drawn direction.
#[must_use]
pub fn error_transform(
    linear_m: Real,
    angular: Real,
    object_centre: &Point3<Real>,
    rng: &mut SeededRng,
) -> Pose {
    let sign = if rng.random::<bool>() { 1.0 } else { -1.0 };
    let yaw = sign * angle_from_quaternion_distance(angular);
    let heading: Real = rng.random_range(0.0..std::f64::consts::TAU);
    let direction = Vector3::new(heading.cos(), heading.sin(), 0.0);
    planar_error(direction * linear_m, yaw, object_centre)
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
            let error = error_transform(linear, angular, &centre, &mut rng);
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
        let a = error_transform(0.05, 0.01, &c, &mut seeded_rng(9));
        let b = error_transform(0.05, 0.01, &c, &mut seeded_rng(9));
        assert_eq!(a, b);
    }
}
