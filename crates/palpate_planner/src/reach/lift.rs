//! The global planner's states: torso + arm joints only, the hand joints
//! interpolated from start to goal (Section IV-C), and adapters that let
//! full-configuration checkers and objectives judge such states.

use std::sync::Arc;

use crate::objective::Objective;
use crate::validity::ValidityChecker;

/// Maps a state of the global joints to a full configuration.
///
/// The hand joints follow the progress `s(x) = clamp(<x - x_s, x_g - x_s> /
/// |x_g - x_s|^2, 0, 1)` of the global joints `x` from start `x_s` to goal
/// `x_g` (the projection on the start-goal segment): `hand = (1 - s) start +
/// s goal`. `s` is affine in `x` before clamping, so a straight global motion
/// lifts to a piecewise-straight full motion with at most two kinks (where
/// the clamp engages), and `s` is exactly 0 at the start and 1 at the goal.
#[derive(Debug, Clone)]
pub struct HandInterpolation {
    global: Vec<usize>,
    hand: Vec<usize>,
    start: Vec<f64>,
    goal: Vec<f64>,
    /// `(x_g - x_s) / |x_g - x_s|^2` over the global joints.
    slope: Vec<f64>,
}

impl HandInterpolation {
    /// The interpolation between the full configurations `start` and `goal`.
    /// Returns `None` when their global joints coincide (no progress to
    /// interpolate along).
    #[must_use]
    pub fn new(global: &[usize], hand: &[usize], start: &[f64], goal: &[f64]) -> Option<Self> {
        let delta: Vec<f64> = global.iter().map(|&i| goal[i] - start[i]).collect();
        let norm2: f64 = delta.iter().map(|d| d * d).sum();
        (norm2 > 1e-18).then(|| Self {
            global: global.to_vec(),
            hand: hand.to_vec(),
            start: start.to_vec(),
            goal: goal.to_vec(),
            slope: delta.iter().map(|d| d / norm2).collect(),
        })
    }

    /// `u` of the coupling term of [`super::WorkspaceBound`]: the slope of
    /// the unclamped progress.
    #[must_use]
    pub fn slope(&self) -> &[f64] {
        &self.slope
    }

    /// The global part of a full configuration.
    #[must_use]
    pub fn project(&self, full: &[f64]) -> Vec<f64> {
        self.global.iter().map(|&i| full[i]).collect()
    }

    /// Unclamped progress of the global state `x`.
    #[must_use]
    pub fn raw_progress(&self, x: &[f64]) -> f64 {
        self.global
            .iter()
            .zip(x)
            .zip(&self.slope)
            .map(|((&i, v), u)| (v - self.start[i]) * u)
            .sum()
    }

    /// Writes the full configuration of global state `x` into `out`.
    pub fn lift(&self, x: &[f64], out: &mut [f64]) {
        let s = self.raw_progress(x).clamp(0.0, 1.0);
        for (&i, &v) in self.global.iter().zip(x) {
            out[i] = v;
        }
        for &i in &self.hand {
            out[i] = (1.0 - s) * self.start[i] + s * self.goal[i];
        }
    }

    /// The full configuration of global state `x`.
    #[must_use]
    pub fn lifted(&self, x: &[f64]) -> Vec<f64> {
        let mut out = self.start.clone();
        self.lift(x, &mut out);
        out
    }

    /// The full path of a global path: every state lifted, with the kinks
    /// where the progress clamp engages inserted, so that straight full
    /// segments between the returned states are exactly the lifted motions.
    #[must_use]
    pub fn lift_path(&self, path: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let mut out: Vec<Vec<f64>> = Vec::with_capacity(path.len() + 2);
        for (k, x) in path.iter().enumerate() {
            if k > 0 {
                let prev = &path[k - 1];
                let (s0, s1) = (self.raw_progress(prev), self.raw_progress(x));
                let mut kinks: Vec<f64> = [0.0, 1.0]
                    .into_iter()
                    .filter(|&edge| (s0 - edge) * (s1 - edge) < 0.0)
                    .map(|edge| (edge - s0) / (s1 - s0))
                    .collect();
                kinks.sort_by(f64::total_cmp);
                for t in kinks {
                    let mid: Vec<f64> = prev
                        .iter()
                        .zip(x)
                        .map(|(a, b)| (1.0 - t) * a + t * b)
                        .collect();
                    out.push(self.lifted(&mid));
                }
            }
            out.push(self.lifted(x));
        }
        out
    }
}

/// A full-configuration checker or objective applied to lifted global
/// states.
#[derive(Debug, Clone)]
pub struct Lifted<T> {
    /// The full-configuration checker or objective.
    pub inner: T,
    /// How global states become full configurations.
    pub lift: Arc<HandInterpolation>,
}

impl<T: ValidityChecker> ValidityChecker for Lifted<T> {
    type Scratch = (T::Scratch, Vec<f64>);

    fn new_scratch(&self) -> Self::Scratch {
        (self.inner.new_scratch(), self.lift.start.clone())
    }

    fn is_valid(&self, state: &[f64], (inner, full): &mut Self::Scratch) -> bool {
        self.lift.lift(state, full);
        self.inner.is_valid(full, inner)
    }
}

impl<T: Objective> Objective for Lifted<T> {
    type Scratch = (T::Scratch, Vec<f64>, Vec<f64>);

    fn new_scratch(&self) -> Self::Scratch {
        (
            self.inner.new_scratch(),
            self.lift.start.clone(),
            self.lift.start.clone(),
        )
    }

    fn motion_cost(&self, a: &[f64], b: &[f64], (inner, fa, fb): &mut Self::Scratch) -> f64 {
        self.lift.lift(a, fa);
        self.lift.lift(b, fb);
        self.inner.motion_cost(fa, fb, inner)
    }

    fn heuristic(&self, state: &[f64], goal: &[f64], (inner, fa, fb): &mut Self::Scratch) -> f64 {
        self.lift.lift(state, fa);
        self.lift.lift(goal, fb);
        self.inner.heuristic(fa, fb, inner)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn start_and_goal_lift_exactly_and_kinks_are_inserted() {
        let start = [0.0, 0.0, 1.0];
        let goal = [1.0, 0.0, 3.0];
        let lift = HandInterpolation::new(&[0, 1], &[2], &start, &goal).unwrap();
        assert_eq!(lift.lifted(&[0.0, 0.0]), start);
        assert_eq!(lift.lifted(&[1.0, 0.0]), goal);
        assert_eq!(lift.lifted(&[0.5, 7.0]), vec![0.5, 7.0, 2.0]);
        // From s = -0.5 to s = 0.5: a kink at s = 0.
        let path = lift.lift_path(&[vec![-0.5, 0.0], vec![0.5, 0.0]]);
        assert_eq!(path.len(), 3);
        assert!((path[1][0]).abs() < 1e-12 && (path[1][2] - 1.0).abs() < 1e-12);
        assert!(HandInterpolation::new(&[0, 1], &[2], &start, &start).is_none());
    }
}
