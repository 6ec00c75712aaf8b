//! Time parameterisation of a piecewise-straight joint path: rest-to-rest
//! trapezoidal velocity profiles per segment, synchronised across joints.
//!
//! On a segment from `a` to `b` every joint follows `a + s(t) (b - a)` with
//! one profile `s` from 0 to 1: trapezoidal with peak rate `s'_max = min_i
//! v_i / |b_i - a_i|` and `s''_max = min_i a_i / |b_i - a_i|`, so that no
//! joint exceeds its velocity limit `v_i` or acceleration limit `a_i`, and
//! the slowest joint sets the segment's duration. Stopping at every waypoint
//! keeps the motion on the straight segments the planner checked.

use palpate_kinematics::JointTrajectory;

/// Velocity and acceleration limits per joint.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionLimits {
    /// Largest speed per joint (rad/s), positive.
    pub velocity: Vec<f64>,
    /// Largest acceleration per joint (rad/s^2), positive.
    pub acceleration: Vec<f64>,
}

/// The trapezoidal profile of unit length with peak rate `v` and
/// acceleration `a`: its duration and `s(t)`.
#[derive(Debug, Clone, Copy)]
struct Profile {
    v: f64,
    a: f64,
    /// Duration of the acceleration (and of the deceleration) phase.
    ramp: f64,
    total: f64,
}

impl Profile {
    fn new(v: f64, a: f64) -> Self {
        if v * v / a >= 1.0 {
            // Triangle: the peak rate is never reached.
            let ramp = (1.0 / a).sqrt();
            Self {
                v: a * ramp,
                a,
                ramp,
                total: 2.0 * ramp,
            }
        } else {
            let ramp = v / a;
            Self {
                v,
                a,
                ramp,
                total: 1.0 / v + ramp,
            }
        }
    }

    fn at(&self, t: f64) -> f64 {
        let t = t.clamp(0.0, self.total);
        let s = if t < self.ramp {
            0.5 * self.a * t * t
        } else if t <= self.total - self.ramp {
            0.5 * self.a * self.ramp * self.ramp + self.v * (t - self.ramp)
        } else {
            let left = self.total - t;
            1.0 - 0.5 * self.a * left * left
        };
        s.clamp(0.0, 1.0)
    }
}

/// The trajectory through `path` (at least one state) with `samples` time
/// samples per segment on its profile. Consecutive identical states are
/// merged.
///
/// # Panics
/// If `path` is empty or `limits` has fewer joints than the states (code
/// invariants of the planner).
#[must_use]
pub fn time_parameterise(
    path: &[Vec<f64>],
    limits: &MotionLimits,
    samples: usize,
) -> JointTrajectory {
    assert!(!path.is_empty(), "time parameterisation of an empty path");
    let mut trajectory = JointTrajectory {
        times_secs: vec![0.0],
        configurations: vec![path[0].clone()],
    };
    let mut now = 0.0;
    for pair in path.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        let mut rate = f64::INFINITY;
        let mut accel = f64::INFINITY;
        for i in 0..a.len() {
            let d = (b[i] - a[i]).abs();
            if d > 0.0 {
                rate = rate.min(limits.velocity[i] / d);
                accel = accel.min(limits.acceleration[i] / d);
            }
        }
        if !rate.is_finite() {
            continue; // No joint moves.
        }
        let profile = Profile::new(rate, accel);
        let steps = samples.max(1);
        for k in 1..=steps {
            let t = profile.total * k as f64 / steps as f64;
            let s = if k == steps { 1.0 } else { profile.at(t) };
            trajectory.times_secs.push(now + t);
            trajectory.configurations.push(
                a.iter()
                    .zip(b)
                    .map(|(x, y)| (1.0 - s) * x + s * y)
                    .collect(),
            );
        }
        now += profile.total;
    }
    trajectory
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn respects_limits_and_ends_on_the_path() {
        let path = vec![
            vec![0.0, 0.0],
            vec![1.0, 0.2],
            vec![1.0, -0.5],
            vec![1.0, -0.5],
        ];
        let limits = MotionLimits {
            velocity: vec![0.5, 1.0],
            acceleration: vec![1.0, 2.0],
        };
        let traj = time_parameterise(&path, &limits, 50);
        traj.validate(2).unwrap();
        assert_eq!(traj.configurations.last().unwrap(), &path[2]);
        // Finite-difference speeds within limits (+ rounding).
        for w in traj
            .times_secs
            .windows(2)
            .zip(traj.configurations.windows(2))
        {
            let ((t0, t1), (q0, q1)) = ((w.0[0], w.0[1]), (&w.1[0], &w.1[1]));
            for i in 0..2 {
                assert!((q1[i] - q0[i]).abs() / (t1 - t0) <= limits.velocity[i] * (1.0 + 1e-9));
            }
        }
        // Joint 0 moves 1 rad at 0.5 rad/s with 1 rad/s^2: 2 s cruise + 0.5 s.
        let first_segment_end = traj.times_secs[50];
        assert!(
            (first_segment_end - 2.5).abs() < 1e-9,
            "{first_segment_end}"
        );
    }

    #[test]
    fn short_moves_are_triangles() {
        let p = Profile::new(10.0, 1.0);
        assert!((p.total - 2.0).abs() < 1e-12);
        assert!((p.at(1.0) - 0.5).abs() < 1e-12);
        assert_eq!(p.at(2.0), 1.0);
    }
}
