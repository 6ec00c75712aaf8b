//! Joint-space trajectories: what the planner produces and the testbed
//! executes.

use palpate_geometry::math::Real;

use crate::error::KinematicsError;

/// A trajectory as waypoints in time, linearly interpolated between them.
///
/// Invariants (checked by [`JointTrajectory::validate`]): at least one
/// waypoint, as many times as configurations, finite times strictly
/// increasing, every configuration of length `dof` and finite.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct JointTrajectory {
    /// Time of each waypoint (s), strictly increasing.
    pub times_secs: Vec<Real>,
    /// Configuration `q` at each waypoint.
    pub configurations: Vec<Vec<Real>>,
}

impl JointTrajectory {
    /// Checks the invariants for a robot with `dof` actuated joints.
    pub fn validate(&self, dof: usize) -> Result<(), KinematicsError> {
        let err = |reason: String| KinematicsError::Trajectory { reason };
        if self.times_secs.is_empty() {
            return Err(err("no waypoints".into()));
        }
        if self.times_secs.len() != self.configurations.len() {
            return Err(err(format!(
                "{} times but {} configurations",
                self.times_secs.len(),
                self.configurations.len()
            )));
        }
        if let Some(i) = self.times_secs.iter().position(|t| !t.is_finite()) {
            return Err(err(format!("time {i} is not finite")));
        }
        if let Some(i) = self.times_secs.windows(2).position(|w| w[1] <= w[0]) {
            return Err(err(format!(
                "times must increase strictly: waypoint {} at {} s follows {} s",
                i + 1,
                self.times_secs[i + 1],
                self.times_secs[i]
            )));
        }
        for (i, q) in self.configurations.iter().enumerate() {
            crate::error::check_vector(&format!("trajectory waypoint {i}"), q, dof)?;
        }
        Ok(())
    }

    /// Number of waypoints.
    #[must_use]
    pub fn len(&self) -> usize {
        self.times_secs.len()
    }

    /// True when there are no waypoints.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.times_secs.is_empty()
    }

    /// Time from the first to the last waypoint (s); 0 when empty.
    #[must_use]
    pub fn duration_secs(&self) -> Real {
        match (self.times_secs.first(), self.times_secs.last()) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        }
    }

    /// Writes the configuration at time `t` (s) into `out`: linear
    /// interpolation between the waypoints around `t`, held at the first
    /// waypoint before the start and at the last one after the end.
    ///
    /// # Panics
    /// If the trajectory is empty or `out` has another length than the
    /// waypoints: call [`JointTrajectory::validate`] on trajectories from
    /// outside.
    pub fn sample(&self, t: Real, out: &mut [Real]) {
        assert!(!self.is_empty(), "sample of an empty trajectory");
        let last = self.len() - 1;
        // Index of the first waypoint strictly after t.
        let after = self.times_secs.partition_point(|&ti| ti <= t);
        if after == 0 {
            out.copy_from_slice(&self.configurations[0]);
        } else if after > last {
            out.copy_from_slice(&self.configurations[last]);
        } else {
            let (t0, t1) = (self.times_secs[after - 1], self.times_secs[after]);
            let s = (t - t0) / (t1 - t0);
            let (a, b) = (&self.configurations[after - 1], &self.configurations[after]);
            assert_eq!(out.len(), a.len(), "output of another length");
            for ((o, x), y) in out.iter_mut().zip(a).zip(b) {
                *o = x + s * (y - x);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_joint() -> JointTrajectory {
        JointTrajectory {
            times_secs: vec![0.0, 1.0, 3.0],
            configurations: vec![vec![0.0, 0.0], vec![1.0, -1.0], vec![2.0, 1.0]],
        }
    }

    #[test]
    fn samples_interpolate_and_hold_the_ends() {
        let traj = two_joint();
        traj.validate(2).unwrap();
        let mut q = [0.0; 2];
        traj.sample(0.5, &mut q);
        assert_eq!(q, [0.5, -0.5]);
        traj.sample(2.0, &mut q);
        assert_eq!(q, [1.5, 0.0]);
        traj.sample(1.0, &mut q);
        assert_eq!(q, [1.0, -1.0]);
        traj.sample(-1.0, &mut q);
        assert_eq!(q, [0.0, 0.0]);
        traj.sample(9.0, &mut q);
        assert_eq!(q, [2.0, 1.0]);
        assert_eq!(traj.duration_secs(), 3.0);
        assert_eq!(traj.len(), 3);
    }

    #[test]
    fn invalid_trajectories_are_errors() {
        let mut t = two_joint();
        assert!(t.validate(3).is_err());
        t.times_secs[2] = 1.0;
        assert!(t.validate(2).unwrap_err().to_string().contains("increase"));
        let mut t = two_joint();
        t.configurations[1][0] = f64::NAN;
        assert!(t.validate(2).is_err());
        let mut t = two_joint();
        t.times_secs.pop();
        assert!(t.validate(2).is_err());
        assert!(JointTrajectory::default().validate(2).is_err());
    }
}
