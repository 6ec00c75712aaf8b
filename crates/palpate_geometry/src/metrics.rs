//! Distances in SE(3).
//!
//! Table I of the paper reports an "angular (quaternion)" error. palpate uses
//! [`quaternion_distance`] `= 1 - |<q1, q2>|` for it (the authors' code; see
//! `docs/geometry.md#angular-error-metric-table-i`), and offers
//! [`rotation_angle`] in radians beside it.

use crate::math::{Pose, Real, UnitQuaternion};

/// Euclidean distance between the translations of two poses (m).
#[must_use]
pub fn translation_distance(a: &Pose, b: &Pose) -> Real {
    (a.translation.vector - b.translation.vector).norm()
}

/// `1 - |<q1, q2>|` for unit quaternions: 0 for equal rotations, 1 for a
/// half-turn apart; insensitive to the sign of either quaternion. For a
/// rotation of angle `theta` between them it equals `1 - cos(theta / 2)`.
#[must_use]
pub fn quaternion_distance(a: &UnitQuaternion<Real>, b: &UnitQuaternion<Real>) -> Real {
    let dot = a.coords.dot(&b.coords).abs().min(1.0);
    1.0 - dot
}

/// The rotation angle (rad, in `[0, pi]`) that takes `a` onto `b`.
#[must_use]
pub fn rotation_angle(a: &UnitQuaternion<Real>, b: &UnitQuaternion<Real>) -> Real {
    a.angle_to(b)
}

/// The rotation angle whose [`quaternion_distance`] from the identity is `d`:
/// the inverse of `d = 1 - cos(theta / 2)`.
#[must_use]
pub fn angle_from_quaternion_distance(d: Real) -> Real {
    2.0 * (1.0 - d.clamp(0.0, 1.0)).acos()
}

/// The SE(3) distance the planner mixes: translation (m) plus
/// `angular_weight` times [`quaternion_distance`].
#[must_use]
pub fn pose_distance(a: &Pose, b: &Pose, angular_weight: Real) -> Real {
    translation_distance(a, b) + angular_weight * quaternion_distance(&a.rotation, &b.rotation)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{Vector3, pose_from_xyz_rpy};
    use proptest::prelude::*;

    #[test]
    fn half_turn_is_one_minus_cos_quarter_turn() {
        let a = UnitQuaternion::identity();
        let b = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI);
        assert!((quaternion_distance(&a, &b) - 1.0).abs() < 1e-12);
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(11), ..ProptestConfig::default() })]
        #[test]
        fn angle_and_quaternion_distance_agree(theta in 0.0..3.1f64, r in -3.0..3.0f64) {
            let a = pose_from_xyz_rpy([0.0; 3], [r, 0.2, -r]).rotation;
            let b = a * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), theta);
            let d = quaternion_distance(&a, &b);
            prop_assert!((angle_from_quaternion_distance(d) - theta).abs() < 1e-6);
            prop_assert!((quaternion_distance(&a, &b) - quaternion_distance(&b, &a)).abs() < 1e-15);
        }
    }
}
