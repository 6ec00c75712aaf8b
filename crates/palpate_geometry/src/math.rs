//! Scalar, vector and pose types shared by every palpate crate.
//!
//! Frames compose by name: `world_from_object * object_from_hand =
//! world_from_hand`. A pose named `a_from_b` maps coordinates expressed in
//! frame `b` into frame `a`.

pub use nalgebra::{
    self, DMatrix, DVector, Isometry3, Matrix3, Matrix6, Point3, Quaternion, Rotation3,
    Translation3, Unit, UnitQuaternion, Vector3, Vector6,
};

/// The scalar type of all geometry in palpate.
pub type Real = f64;

/// A rigid transform in SE(3).
pub type Pose = Isometry3<Real>;

/// A unit-length 3-D direction.
pub type Direction = Unit<Vector3<Real>>;

/// Builds a pose from a translation (m) and roll-pitch-yaw angles (rad), in the
/// URDF convention: `R = Rz(yaw) * Ry(pitch) * Rx(roll)`.
#[must_use]
pub fn pose_from_xyz_rpy(xyz: [Real; 3], rpy: [Real; 3]) -> Pose {
    Pose::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

/// Builds a pose from a translation and a unit quaternion given as
/// `[w, x, y, z]`; the quaternion is normalised.
#[must_use]
pub fn pose_from_xyz_wxyz(xyz: [Real; 3], wxyz: [Real; 4]) -> Pose {
    Pose::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_quaternion(Quaternion::new(wxyz[0], wxyz[1], wxyz[2], wxyz[3])),
    )
}

/// The quaternion of a pose as `[w, x, y, z]`, with `w >= 0` so that the
/// output is unique.
#[must_use]
pub fn quaternion_wxyz(rotation: &UnitQuaternion<Real>) -> [Real; 4] {
    let q = rotation.quaternion();
    let s = if q.w < 0.0 { -1.0 } else { 1.0 };
    [s * q.w, s * q.i, s * q.j, s * q.k]
}

/// True when every component of the pose is finite.
#[must_use]
pub fn pose_is_finite(pose: &Pose) -> bool {
    pose.translation.vector.iter().all(|v| v.is_finite())
        && pose.rotation.coords.iter().all(|v| v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    #[test]
    fn rpy_matches_urdf_convention() {
        // A pure yaw of 90 degrees maps x onto y.
        let pose = pose_from_xyz_rpy([0.0; 3], [0.0, 0.0, std::f64::consts::FRAC_PI_2]);
        let v = pose * Vector3::x();
        assert_relative_eq!(v, Vector3::y(), epsilon = 1e-12);
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(7), ..ProptestConfig::default() })]
        #[test]
        fn pose_inverse_composes_to_identity(
            x in -1.0..1.0f64, y in -1.0..1.0f64, z in -1.0..1.0f64,
            r in -3.0..3.0f64, p in -1.5..1.5f64, w in -3.0..3.0f64,
        ) {
            let pose = pose_from_xyz_rpy([x, y, z], [r, p, w]);
            let identity = pose * pose.inverse();
            prop_assert!(identity.translation.vector.norm() < 1e-12);
            prop_assert!(identity.rotation.angle() < 1e-9);
        }

        #[test]
        fn wxyz_round_trips(
            x in -1.0..1.0f64, r in -3.0..3.0f64, p in -1.5..1.5f64, w in -3.0..3.0f64,
        ) {
            let pose = pose_from_xyz_rpy([x, 0.5, -x], [r, p, w]);
            let q = quaternion_wxyz(&pose.rotation);
            let back = pose_from_xyz_wxyz([x, 0.5, -x], q);
            prop_assert!(back.rotation.angle_to(&pose.rotation) < 1e-9);
        }
    }
}
