//! The particle set over SE(3): poses, log weights and their statistics.

use nalgebra::Matrix4;
use palpate_geometry::math::{Pose, Quaternion, Translation3, UnitQuaternion, Vector3};

use crate::error::BeliefError;
use crate::tangent::{Tangent, delta};

/// A weighted particle set over object poses (`world_from_object`).
///
/// Invariants, kept by every public method: at least one particle, every pose
/// finite, log weights normalised (`log_sum_exp == 0`), none NaN or `+inf`
/// (`-inf`, a particle of zero weight, is allowed).
#[derive(Debug, Clone, PartialEq)]
pub struct Belief {
    pub(crate) poses: Vec<Pose>,
    pub(crate) log_weights: Vec<f64>,
}

/// `ln(sum(exp(v)))` computed stably; `-inf` for an empty slice or all `-inf`.
#[must_use]
pub fn log_sum_exp(values: &[f64]) -> f64 {
    let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !max.is_finite() {
        return max;
    }
    let sum: f64 = values.iter().map(|v| (v - max).exp()).sum();
    max + sum.ln()
}

impl Belief {
    /// Equally weighted particles.
    ///
    /// # Errors
    /// [`BeliefError::NoParticles`] for an empty set,
    /// [`BeliefError::NonFinitePose`] for a pose with NaN or infinity.
    pub fn from_particles(poses: Vec<Pose>) -> Result<Self, BeliefError> {
        let n = poses.len();
        Self::from_weighted(poses, vec![0.0; n])
    }

    /// Particles with the given (unnormalised) log weights.
    ///
    /// # Errors
    /// As [`Belief::from_particles`], plus [`BeliefError::LengthMismatch`],
    /// [`BeliefError::BadLogWeight`] for NaN or `+inf`, and
    /// [`BeliefError::NoMass`] when every weight is `-inf`.
    pub fn from_weighted(poses: Vec<Pose>, log_weights: Vec<f64>) -> Result<Self, BeliefError> {
        if poses.is_empty() {
            return Err(BeliefError::NoParticles);
        }
        if poses.len() != log_weights.len() {
            return Err(BeliefError::LengthMismatch {
                poses: poses.len(),
                weights: log_weights.len(),
            });
        }
        if let Some(index) = poses
            .iter()
            .position(|p| !palpate_geometry::math::pose_is_finite(p))
        {
            return Err(BeliefError::NonFinitePose { index });
        }
        if let Some(index) = log_weights
            .iter()
            .position(|w| w.is_nan() || *w == f64::INFINITY)
        {
            return Err(BeliefError::BadLogWeight {
                index,
                value: log_weights[index],
            });
        }
        let mut belief = Self { poses, log_weights };
        if !belief.normalize() {
            return Err(BeliefError::NoMass);
        }
        Ok(belief)
    }

    /// Shifts the log weights so that they sum to one in linear space.
    /// Returns false (weights untouched) when every weight is `-inf`.
    pub(crate) fn normalize(&mut self) -> bool {
        let total = log_sum_exp(&self.log_weights);
        if !total.is_finite() {
            return false;
        }
        for w in &mut self.log_weights {
            *w -= total;
        }
        true
    }

    /// Number of particles N (at least 1).
    #[must_use]
    pub fn len(&self) -> usize {
        self.poses.len()
    }

    /// Always false: a belief is never empty. Present for API symmetry.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.poses.is_empty()
    }

    /// The particle poses, `world_from_object`.
    #[must_use]
    pub fn poses(&self) -> &[Pose] {
        &self.poses
    }

    /// The normalised log weights.
    #[must_use]
    pub fn log_weights(&self) -> &[f64] {
        &self.log_weights
    }

    /// The weights in linear space; they sum to one.
    #[must_use]
    pub fn normalized_weights(&self) -> Vec<f64> {
        self.log_weights.iter().map(|w| w.exp()).collect()
    }

    /// Effective sample size `1 / sum(w^2)`, in `[1, N]`.
    #[must_use]
    pub fn effective_sample_size(&self) -> f64 {
        let sum_sq: f64 = self.log_weights.iter().map(|w| (2.0 * w).exp()).sum();
        // Rounding can push the ratio a hair outside [1, N]; the clamp keeps
        // the documented range exact.
        (1.0 / sum_sq).clamp(1.0, self.len() as f64)
    }

    /// Index of the particle of highest weight (the first one on ties).
    #[must_use]
    pub fn best_index(&self) -> usize {
        let mut best = 0;
        for (i, w) in self.log_weights.iter().enumerate() {
            if *w > self.log_weights[best] {
                best = i;
            }
        }
        best
    }

    /// The weighted mean pose: arithmetic mean of the translations, and the
    /// quaternion mean by the eigenvector method (Markley et al. 2007): the
    /// unit eigenvector of largest eigenvalue of `sum(w q q^T)`, which is
    /// insensitive to the sign ambiguity of quaternions.
    #[must_use]
    pub fn mean_pose(&self) -> Pose {
        let mut t = Vector3::zeros();
        let mut m = Matrix4::zeros();
        for (pose, lw) in self.poses.iter().zip(&self.log_weights) {
            let w = lw.exp();
            t += w * pose.translation.vector;
            let q = pose.rotation.coords;
            m += w * q * q.transpose();
        }
        let eigen = m.symmetric_eigen();
        let mut best = 0;
        for i in 1..4 {
            if eigen.eigenvalues[i] > eigen.eigenvalues[best] {
                best = i;
            }
        }
        let v = eigen.eigenvectors.column(best);
        // nalgebra's `coords` order is [i, j, k, w].
        let q = Quaternion::new(v[3], v[0], v[1], v[2]);
        let rotation = if q.norm() > 0.5 {
            UnitQuaternion::from_quaternion(q)
        } else {
            // Unreachable for unit quaternions (the largest eigenvalue is at
            // least 1/4); kept so that a degenerate input cannot yield NaN.
            self.poses[self.best_index()].rotation
        };
        Pose::from_parts(Translation3::from(t), rotation)
    }

    /// The diagonal A of eq. (6): the weighted second moment of every particle's
    /// tangent difference from the mean pose (see `tangent`): `[x, y, z]` in
    /// m^2, then the rotation-vector components in rad^2.
    #[must_use]
    pub fn covariance_diagonal(&self) -> [f64; 6] {
        let mean = self.mean_pose();
        let mut var = [0.0; 6];
        for (pose, lw) in self.poses.iter().zip(&self.log_weights) {
            let w = lw.exp();
            let d = delta(pose, &mean);
            for (v, di) in var.iter_mut().zip(d) {
                *v += w * di * di;
            }
        }
        var
    }

    /// The covariance `A` packaged for repeated Mahalanobis queries.
    #[must_use]
    pub fn covariance(&self) -> PoseCovariance {
        PoseCovariance::new(self.covariance_diagonal())
    }

    /// `d_A(a, b)` of eq. (6) with this belief's `A`; computes `A` each call,
    /// so a planner should hold a [`PoseCovariance`] instead.
    #[must_use]
    pub fn mahalanobis(&self, a: &Pose, b: &Pose) -> f64 {
        self.covariance().mahalanobis(a, b)
    }
}

/// The diagonal covariance `A` of the particles and the distance `d_A` built
/// on it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseCovariance {
    /// `A`'s diagonal as computed, `[x, y, z]` m^2 then rotation rad^2.
    pub diagonal: [f64; 6],
    inverse: [f64; 6],
}

impl PoseCovariance {
    /// Smallest translational variance used when inverting A: (0.1 mm)^2, so
    /// that a belief collapsed onto one pose still gives a finite distance.
    pub const MIN_TRANSLATION_VARIANCE: f64 = 1e-8;
    /// Smallest rotational variance used when inverting A: (1e-4 rad)^2.
    pub const MIN_ROTATION_VARIANCE: f64 = 1e-8;

    /// Wraps a diagonal; components below the floors above (or NaN) are
    /// raised to them for the inverse.
    #[must_use]
    pub fn new(diagonal: [f64; 6]) -> Self {
        let mut inverse = [0.0; 6];
        for (i, (inv, var)) in inverse.iter_mut().zip(diagonal).enumerate() {
            let floor = if i < 3 {
                Self::MIN_TRANSLATION_VARIANCE
            } else {
                Self::MIN_ROTATION_VARIANCE
            };
            // `max` ignores NaN, so a NaN variance becomes the floor.
            *inv = 1.0 / var.max(floor);
        }
        Self { diagonal, inverse }
    }

    /// `d_A(a, b) = sqrt(delta^T A^-1 delta)` with `delta = tangent::delta(a, b)`.
    #[must_use]
    pub fn mahalanobis(&self, a: &Pose, b: &Pose) -> f64 {
        self.mahalanobis_tangent(&delta(a, b))
    }

    /// `d_A` of a tangent difference already computed.
    #[must_use]
    pub fn mahalanobis_tangent(&self, d: &Tangent) -> f64 {
        d.iter()
            .zip(self.inverse)
            .map(|(di, inv)| di * di * inv)
            .sum::<f64>()
            .sqrt()
    }

    /// The standard deviation per component, each floored as for the inverse.
    #[must_use]
    pub fn std_dev(&self) -> [f64; 6] {
        self.inverse.map(|inv| (1.0 / inv).sqrt())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use palpate_geometry::math::pose_from_xyz_rpy;

    #[test]
    fn log_sum_exp_is_stable() {
        assert_relative_eq!(log_sum_exp(&[1000.0, 1000.0]), 1000.0 + 2f64.ln());
        assert_eq!(log_sum_exp(&[f64::NEG_INFINITY; 3]), f64::NEG_INFINITY);
        assert_relative_eq!(log_sum_exp(&[f64::NEG_INFINITY, 0.0]), 0.0);
    }

    #[test]
    fn empty_and_bad_input_are_errors() {
        assert!(matches!(
            Belief::from_particles(vec![]),
            Err(BeliefError::NoParticles)
        ));
        let mut p = Pose::identity();
        p.translation.vector.x = f64::NAN;
        assert!(matches!(
            Belief::from_particles(vec![Pose::identity(), p]),
            Err(BeliefError::NonFinitePose { index: 1 })
        ));
        assert!(matches!(
            Belief::from_weighted(vec![Pose::identity()], vec![f64::NEG_INFINITY]),
            Err(BeliefError::NoMass)
        ));
    }

    #[test]
    fn mean_of_symmetric_set_is_centre() {
        let centre = pose_from_xyz_rpy([0.5, 0.1, 0.8], [0.2, -0.3, 1.0]);
        let mut poses = Vec::new();
        for s in [-1.0, 1.0] {
            let d = [0.01 * s, 0.0, -0.02 * s, 0.05 * s, 0.0, -0.03 * s];
            poses.push(crate::tangent::retract(&centre, &d));
        }
        // Flip one quaternion's sign: the eigenvector mean must not care.
        poses[1] = Pose::from_parts(
            poses[1].translation,
            UnitQuaternion::new_unchecked(-poses[1].rotation.into_inner()),
        );
        let belief = Belief::from_particles(poses).unwrap();
        let mean = belief.mean_pose();
        assert_relative_eq!(
            mean.translation.vector,
            centre.translation.vector,
            epsilon = 1e-12
        );
        assert!(mean.rotation.angle_to(&centre.rotation) < 1e-3);
        let var = belief.covariance_diagonal();
        assert_relative_eq!(var[0], 1e-4, epsilon = 1e-12);
        assert_relative_eq!(var[2], 4e-4, epsilon = 1e-12);
        assert_relative_eq!(var[3], 0.0025, epsilon = 2e-4);
    }

    #[test]
    fn mahalanobis_scales_by_std_dev() {
        let cov = PoseCovariance::new([1e-4, 1e-4, 1e-4, 0.01, 0.01, 0.01]);
        let b = Pose::identity();
        let a = pose_from_xyz_rpy([0.03, 0.0, 0.0], [0.0; 3]);
        assert_relative_eq!(cov.mahalanobis(&a, &b), 3.0, epsilon = 1e-12);
        let zero = PoseCovariance::new([0.0; 6]);
        assert!(zero.mahalanobis(&a, &b).is_finite());
    }
}
