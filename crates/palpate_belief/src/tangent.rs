//! How a pose difference becomes a 6-vector, and back.
//!
//! palpate's convention, used by the covariance `A`, the Mahalanobis distance
//! `d_A` of eq. (6), mean shift and the roughening jitter alike:
//!
//! `delta(a, b) = [a.t - b.t ; log(a.R * b.R^-1)]`
//!
//! the translation difference in metres (world axes) followed by the rotation
//! vector (axis times angle, radians, in `[0, pi]`) of the rotation that takes
//! `b`'s orientation onto `a`'s, expressed in world axes. World axes rather
//! than the object's body axes because the particles are `world_from_object`
//! poses whose spread the planner compares with world-frame hand motion; the
//! two conventions agree to first order for small spreads.
//! [`retract`] is the exact inverse: `retract(b, delta(a, b)) == a`.

use palpate_geometry::math::{Pose, Translation3, UnitQuaternion, Vector3};

/// A tangent 6-vector: `[x, y, z]` in m, then `[rx, ry, rz]` in rad.
pub type Tangent = [f64; 6];

/// The 6-vector difference `a - b` (see the module doc).
#[must_use]
pub fn delta(a: &Pose, b: &Pose) -> Tangent {
    let t = a.translation.vector - b.translation.vector;
    let r = (a.rotation * b.rotation.inverse()).scaled_axis();
    [t.x, t.y, t.z, r.x, r.y, r.z]
}

/// The pose `b + delta`: translation added, rotation `exp(delta_r) * b.R`.
#[must_use]
pub fn retract(b: &Pose, delta: &Tangent) -> Pose {
    let t = b.translation.vector + Vector3::new(delta[0], delta[1], delta[2]);
    let r = UnitQuaternion::from_scaled_axis(Vector3::new(delta[3], delta[4], delta[5]));
    Pose::from_parts(Translation3::from(t), r * b.rotation)
}

#[cfg(test)]
mod tests {
    use super::*;
    use palpate_geometry::math::pose_from_xyz_rpy;
    use proptest::prelude::*;
    use proptest::test_runner::RngSeed;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 128, rng_seed: RngSeed::Fixed(21), ..ProptestConfig::default() })]
        #[test]
        fn retract_inverts_delta(
            x in -1.0..1.0f64, r in -3.0..3.0f64, p in -1.5..1.5f64, w in -3.0..3.0f64,
            dx in -0.2..0.2f64, dr in -1.0..1.0f64, dp in -1.0..1.0f64,
        ) {
            let b = pose_from_xyz_rpy([x, -x, 0.3], [r, p, w]);
            let a = pose_from_xyz_rpy([x + dx, 0.1, 0.0], [r + dr, p * 0.5 + dp, w]);
            let back = retract(&b, &delta(&a, &b));
            prop_assert!((back.translation.vector - a.translation.vector).norm() < 1e-12);
            prop_assert!(back.rotation.angle_to(&a.rotation) < 1e-9);
        }
    }

    #[test]
    fn small_rotation_about_world_z() {
        let b = pose_from_xyz_rpy([0.0; 3], [0.3, 0.0, 0.0]);
        let a = Pose::from_parts(
            b.translation,
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.1) * b.rotation,
        );
        let d = delta(&a, &b);
        assert!((d[5] - 0.1).abs() < 1e-12 && d[3].abs() < 1e-12 && d[4].abs() < 1e-12);
    }
}
