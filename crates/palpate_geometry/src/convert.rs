//! Conversions between palpate's nalgebra types and the glam types spoken by
//! parry 0.31 and rapier 0.36. No other crate converts by hand: keep every
//! crossing of that boundary here.

use crate::math::{Point3, Pose, Real, Translation3, UnitQuaternion, Vector3};
use parry3d_f64::math::{Pose3 as GlamPose, Rot3 as GlamRot, Vector as GlamVec};

/// A nalgebra vector as a glam vector.
#[must_use]
pub fn vec_to_glam(v: &Vector3<Real>) -> GlamVec {
    GlamVec::new(v.x, v.y, v.z)
}

/// A nalgebra point as a glam vector (parry represents points as vectors).
#[must_use]
pub fn point_to_glam(p: &Point3<Real>) -> GlamVec {
    GlamVec::new(p.x, p.y, p.z)
}

/// A glam vector as a nalgebra vector.
#[must_use]
pub fn vec_from_glam(v: GlamVec) -> Vector3<Real> {
    Vector3::new(v.x, v.y, v.z)
}

/// A glam vector as a nalgebra point.
#[must_use]
pub fn point_from_glam(v: GlamVec) -> Point3<Real> {
    Point3::new(v.x, v.y, v.z)
}

/// A nalgebra unit quaternion as a glam rotation.
#[must_use]
pub fn rotation_to_glam(q: &UnitQuaternion<Real>) -> GlamRot {
    let c = q.quaternion();
    GlamRot::from_xyzw(c.i, c.j, c.k, c.w)
}

/// A glam rotation as a nalgebra unit quaternion (renormalised).
#[must_use]
pub fn rotation_from_glam(q: GlamRot) -> UnitQuaternion<Real> {
    UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z))
}

/// A palpate pose as a parry/rapier pose.
#[must_use]
pub fn pose_to_glam(pose: &Pose) -> GlamPose {
    GlamPose::from_parts(
        vec_to_glam(&pose.translation.vector),
        rotation_to_glam(&pose.rotation),
    )
}

/// A parry/rapier pose as a palpate pose.
#[must_use]
pub fn pose_from_glam(pose: &GlamPose) -> Pose {
    Pose::from_parts(
        Translation3::from(vec_from_glam(pose.translation)),
        rotation_from_glam(pose.rotation),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::pose_from_xyz_rpy;

    #[test]
    fn pose_round_trips_through_glam() {
        let pose = pose_from_xyz_rpy([0.1, -0.2, 0.3], [0.4, -0.5, 0.6]);
        let back = pose_from_glam(&pose_to_glam(&pose));
        assert!((back.translation.vector - pose.translation.vector).norm() < 1e-15);
        assert!(back.rotation.angle_to(&pose.rotation) < 1e-12);
    }

    #[test]
    fn glam_pose_transforms_like_nalgebra() {
        let pose = pose_from_xyz_rpy([0.1, -0.2, 0.3], [0.4, -0.5, 0.6]);
        let p = Point3::new(0.3, 0.2, -0.1);
        let expected = pose * p;
        let got = point_from_glam(pose_to_glam(&pose) * point_to_glam(&p));
        assert!((expected - got).norm() < 1e-12);
    }
}
