//! The particles' own spread, and the jitter drawn from it.
//!
//! The spread is diagonal: the standard deviation of each world axis of the
//! translation, and of each world axis of the rotation vector
//! `log(R_i R_mean^-1)` about the mean rotation. Jitter moves a particle by a
//! translation and a world-frame rotation about the object's origin, each
//! component normal with that standard deviation (times a scale, with a
//! floor).

use palpate_geometry::rng::SeededRng;
use palpate_geometry::{Pose, Real, Translation3, UnitQuaternion, Vector3};
use rand_distr::{Distribution, StandardNormal};

/// The mean and diagonal standard deviations of a set of poses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseSpread {
    /// Mean translation; rotation by the quaternion average (the principal
    /// eigenvector of the sum of `q q^T`, insensitive to quaternion signs).
    pub mean: Pose,
    /// Standard deviation of the translation along world x, y, z (m).
    pub sigma_translation: Vector3<Real>,
    /// Standard deviation of the world-frame rotation vector about the mean
    /// rotation, per world axis (rad).
    pub sigma_rotation: Vector3<Real>,
}

/// The quaternion average of rotations.
pub(crate) fn mean_rotation(poses: &[Pose]) -> UnitQuaternion<Real> {
    let m = poses
        .iter()
        .fold(palpate_geometry::nalgebra::Matrix4::zeros(), |m, p| {
            let q = p.rotation.coords;
            m + q * q.transpose()
        });
    let eigen = m.symmetric_eigen();
    let q = eigen
        .eigenvectors
        .column(eigen.eigenvalues.imax())
        .into_owned();
    UnitQuaternion::from_quaternion(palpate_geometry::Quaternion::from(q))
}

/// The spread of a non-empty set of poses.
pub(crate) fn pose_spread(poses: &[Pose]) -> PoseSpread {
    let n = poses.len().max(1) as Real;
    let mean_t = poses
        .iter()
        .fold(Vector3::zeros(), |s, p| s + p.translation.vector)
        / n;
    let mean_r = mean_rotation(poses);
    let deviations: Vec<Vector3<Real>> = poses
        .iter()
        .map(|p| (p.rotation * mean_r.inverse()).scaled_axis())
        .collect();
    let mean_w = deviations.iter().fold(Vector3::zeros(), |s, w| s + w) / n;
    let var_t = poses.iter().fold(Vector3::zeros(), |s, p| {
        s + (p.translation.vector - mean_t).map(|c| c * c)
    }) / n;
    let var_w = deviations
        .iter()
        .fold(Vector3::zeros(), |s, w| s + (w - mean_w).map(|c| c * c))
        / n;
    PoseSpread {
        mean: Pose::from_parts(Translation3::from(mean_t), mean_r),
        sigma_translation: var_t.map(Real::sqrt),
        sigma_rotation: var_w.map(Real::sqrt),
    }
}

/// Moves every pose by a random translation and world-frame rotation with
/// per-axis standard deviations `sigma_translation` and `sigma_rotation`.
pub(crate) fn jitter(
    poses: &mut [Pose],
    sigma_translation: &Vector3<Real>,
    sigma_rotation: &Vector3<Real>,
    rng: &mut SeededRng,
) {
    let normal3 = |rng: &mut SeededRng| {
        Vector3::from_fn(|_, _| {
            <StandardNormal as Distribution<Real>>::sample(&StandardNormal, rng)
        })
    };
    for pose in poses {
        let dt = normal3(rng).component_mul(sigma_translation);
        let dw = normal3(rng).component_mul(sigma_rotation);
        pose.translation.vector += dt;
        pose.rotation = UnitQuaternion::from_scaled_axis(dw) * pose.rotation;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use palpate_geometry::pose_from_xyz_rpy;
    use palpate_geometry::rng::seeded_rng;

    #[test]
    fn spread_of_jittered_copies_matches_sigma() {
        let base = pose_from_xyz_rpy([0.5, 0.0, 0.7], [0.0, 0.0, 1.0]);
        let mut poses = vec![base; 20_000];
        let st = Vector3::new(0.01, 0.002, 0.0);
        let sr = Vector3::new(0.0, 0.05, 0.1);
        jitter(&mut poses, &st, &sr, &mut seeded_rng(4));
        let spread = pose_spread(&poses);
        assert!((spread.mean.translation.vector - base.translation.vector).norm() < 5e-4);
        assert!(spread.mean.rotation.angle_to(&base.rotation) < 0.01);
        assert!(
            (spread.sigma_translation - st).norm() < 5e-4,
            "{}",
            spread.sigma_translation
        );
        assert!(
            (spread.sigma_rotation - sr).norm() < 5e-3,
            "{}",
            spread.sigma_rotation
        );
    }

    #[test]
    fn mean_rotation_ignores_quaternion_sign() {
        let a = pose_from_xyz_rpy([0.0; 3], [0.0, 0.0, 0.2]);
        let mut b = pose_from_xyz_rpy([0.0; 3], [0.0, 0.0, 0.4]);
        b.rotation = UnitQuaternion::new_unchecked(-b.rotation.into_inner());
        let mean = mean_rotation(&[a, b]);
        let expected = UnitQuaternion::from_euler_angles(0.0, 0.0, 0.3);
        assert!(mean.angle_to(&expected) < 1e-9);
    }
}
