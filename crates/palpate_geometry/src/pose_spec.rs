//! Poses as scenario files write them: a translation (m) and roll-pitch-yaw
//! angles (rad, URDF convention `R = Rz(yaw) Ry(pitch) Rx(roll)`), with
//! serde. [`PoseSpec`] keeps the written numbers; [`as_xyz_rpy`] lets a
//! params struct hold a [`Pose`] and still read and write that form.

use serde::{Deserialize, Serialize};

use crate::math::{Pose, Real, pose_from_xyz_rpy};

/// A pose written as `{ xyz = [x, y, z], rpy = [roll, pitch, yaw] }`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PoseSpec {
    /// Translation (m).
    pub xyz: [Real; 3],
    /// Roll, pitch, yaw (rad).
    pub rpy: [Real; 3],
}

impl PoseSpec {
    /// The pose.
    #[must_use]
    pub fn pose(&self) -> Pose {
        pose_from_xyz_rpy(self.xyz, self.rpy)
    }

    /// True when every number is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.xyz.iter().chain(&self.rpy).all(|v| v.is_finite())
    }

    /// The spec of `pose`: its translation and its roll-pitch-yaw angles.
    #[must_use]
    pub fn of(pose: &Pose) -> Self {
        let (roll, pitch, yaw) = pose.rotation.euler_angles();
        Self {
            xyz: pose.translation.vector.into(),
            rpy: [roll, pitch, yaw],
        }
    }
}

/// `#[serde(with = "palpate_geometry::pose_spec::as_xyz_rpy")]` on a
/// [`Pose`] field: read and written as a [`PoseSpec`].
pub mod as_xyz_rpy {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    use super::PoseSpec;
    use crate::math::Pose;

    /// Writes `pose` as a [`PoseSpec`].
    ///
    /// # Errors
    /// The serializer's.
    pub fn serialize<S: Serializer>(pose: &Pose, serializer: S) -> Result<S::Ok, S::Error> {
        PoseSpec::of(pose).serialize(serializer)
    }

    /// Reads a [`PoseSpec`] as a pose.
    ///
    /// # Errors
    /// The deserializer's, for anything but `{ xyz, rpy }`.
    pub fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Pose, D::Error> {
        PoseSpec::deserialize(deserializer).map(|spec| spec.pose())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_spec_round_trips_through_its_pose() {
        let spec = PoseSpec {
            xyz: [0.6, -0.2, 0.75],
            rpy: [0.3, -0.4, 1.2],
        };
        let back = PoseSpec::of(&spec.pose());
        for (a, b) in spec
            .xyz
            .iter()
            .chain(&spec.rpy)
            .zip(back.xyz.iter().chain(&back.rpy))
        {
            assert!((a - b).abs() < 1e-12, "{spec:?} -> {back:?}");
        }
        assert!(spec.is_finite());
        assert!(
            !PoseSpec {
                xyz: [Real::NAN; 3],
                ..spec
            }
            .is_finite()
        );
    }
}
