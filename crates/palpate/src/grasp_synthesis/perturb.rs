//! Random rigid motions of an object about its centroid: the draws the
//! closure's robustness and the reach are measured over.

use palpate_geometry::math::{Point3, Pose, Real, Translation3, UnitQuaternion, Vector3};
use palpate_geometry::rng::SeededRng;
use rand::RngExt;

/// A rigid motion of the object about its `centroid` (object frame):
/// the centroid displaced uniformly within a ball of `linear_m`, turned by
/// up to `angular_rad` about a uniform axis.
pub(super) fn perturbation(
    rng: &mut SeededRng,
    linear_m: Real,
    angular_rad: Real,
    centroid: &Point3<Real>,
) -> Pose {
    let mut unit = || loop {
        let v = Vector3::new(
            rng.random_range(-1.0..=1.0),
            rng.random_range(-1.0..=1.0),
            rng.random_range(-1.0..=1.0),
        );
        let n = v.norm();
        if n > 1e-6 && n <= 1.0 {
            break v;
        }
    };
    let shift = unit() * linear_m;
    let axis = unit();
    let angle = angular_rad * rng.random::<Real>();
    let turn = UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle);
    let about = Translation3::from(centroid.coords);
    Pose::from_parts(Translation3::from(shift), UnitQuaternion::identity())
        * about
        * Pose::from_parts(Translation3::identity(), turn)
        * about.inverse()
}
