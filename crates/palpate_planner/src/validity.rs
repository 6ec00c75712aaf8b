//! Which states and straight motions are allowed.
//!
//! A [`ValidityChecker`] is shared by all threads (`Sync`) and keeps its
//! mutable working memory in a per-thread scratch value the caller owns
//! (Drake's "one context per thread"): parallel collision checks share one
//! immutable robot model. A [`MotionValidator`] decides whether the straight
//! motion between two states is valid by asking a checker.

use crate::space::StateSpace;

/// Decides whether a state is valid (e.g. collision-free).
///
/// Implementations must be thread safe: `is_valid` takes `&self` and is
/// called from several threads at once, each with its own `Scratch`.
/// `is_valid` must be a pure function of the state (the same answer for the
/// same state and checker, whatever the scratch held before), which is what
/// makes parallel planning deterministic.
pub trait ValidityChecker: Sync {
    /// Per-thread working memory (e.g. forward-kinematics buffers).
    type Scratch: Send;

    /// A fresh scratch value for one thread.
    fn new_scratch(&self) -> Self::Scratch;

    /// True when `state` is valid.
    fn is_valid(&self, state: &[f64], scratch: &mut Self::Scratch) -> bool;
}

/// Decides whether the straight motion between two valid states is valid.
pub trait MotionValidator: Sync {
    /// True when every state of the motion from `a` to `b` is valid for
    /// `checker`, at the validator's documented resolution. The endpoints are
    /// the caller's responsibility: planners only call this between states
    /// they have already checked.
    fn check_motion<V: ValidityChecker>(
        &self,
        checker: &V,
        a: &[f64],
        b: &[f64],
        scratch: &mut V::Scratch,
    ) -> bool;
}

/// Checks a motion at discrete states no more than `resolution` apart in the
/// distance of the space `S` (OMPL's `DiscreteMotionValidator`).
///
/// The motion from `a` to `b` is split into `n = ceil(distance(a, b) /
/// resolution)` equal steps and the `n - 1` interior states are checked, in
/// bisection order (midpoint first) so that a blocked motion is usually
/// rejected after few checks. Obstacles thinner than `resolution` (in the
/// space's distance) can be missed: choose the distance so that it bounds
/// what matters (the robot planner uses a bound on workspace displacement).
#[derive(Debug, Clone)]
pub struct DiscreteMotionValidator<S> {
    space: S,
    resolution: f64,
}

impl<S: StateSpace> DiscreteMotionValidator<S> {
    /// A validator stepping at most `resolution` in `space`'s distance.
    ///
    /// # Panics
    /// When `resolution` is not finite and positive (a code invariant: the
    /// value comes from validated parameters).
    #[must_use]
    pub fn new(space: S, resolution: f64) -> Self {
        assert!(
            resolution.is_finite() && resolution > 0.0,
            "motion resolution must be positive, got {resolution}"
        );
        Self { space, resolution }
    }

    /// The step bound, in the space's distance.
    #[must_use]
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// The space whose distance bounds a step.
    #[must_use]
    pub fn space(&self) -> &S {
        &self.space
    }

    /// Number of equal steps the motion from `a` to `b` is split into.
    #[must_use]
    pub fn steps(&self, a: &[f64], b: &[f64]) -> usize {
        let d = self.space.distance(a, b);
        if d.is_finite() {
            // Bounded by the caller's data; a NaN or infinite distance is
            // rejected by `check_motion` before this is used for a loop.
            ((d / self.resolution).ceil() as usize).max(1)
        } else {
            usize::MAX
        }
    }
}

impl<S: StateSpace> MotionValidator for DiscreteMotionValidator<S> {
    fn check_motion<V: ValidityChecker>(
        &self,
        checker: &V,
        a: &[f64],
        b: &[f64],
        scratch: &mut V::Scratch,
    ) -> bool {
        let n = self.steps(a, b);
        if n == usize::MAX {
            return false;
        }
        let mut state = vec![0.0; a.len()];
        // Bisection order over the interior indices 1..n: a queue of
        // half-open index ranges, midpoint of each checked first.
        let mut ranges = std::collections::VecDeque::from([(0usize, n)]);
        while let Some((lo, hi)) = ranges.pop_front() {
            if hi - lo < 2 {
                continue;
            }
            let mid = lo + (hi - lo) / 2;
            self.space
                .interpolate(a, b, mid as f64 / n as f64, &mut state);
            if !checker.is_valid(&state, scratch) {
                return false;
            }
            ranges.push_back((lo, mid));
            ranges.push_back((mid, hi));
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::RealVectorSpace;
    use std::cell::Cell;

    /// Valid left of x = 0.5 minus a slab, counting its calls.
    struct Slab {
        lo: f64,
        hi: f64,
    }

    impl ValidityChecker for Slab {
        type Scratch = Cell<usize>;
        fn new_scratch(&self) -> Cell<usize> {
            Cell::new(0)
        }
        fn is_valid(&self, state: &[f64], calls: &mut Cell<usize>) -> bool {
            calls.set(calls.get() + 1);
            !(self.lo..=self.hi).contains(&state[0])
        }
    }

    fn validator(resolution: f64) -> DiscreteMotionValidator<RealVectorSpace> {
        let space = RealVectorSpace::new(vec![0.0; 2], vec![1.0; 2]).unwrap();
        DiscreteMotionValidator::new(space, resolution)
    }

    #[test]
    fn checks_every_interior_step() {
        let v = validator(0.1);
        let free = Slab { lo: 2.0, hi: 3.0 };
        let mut calls = free.new_scratch();
        assert!(v.check_motion(&free, &[0.0, 0.0], &[1.0, 0.0], &mut calls));
        // 10 steps -> 9 interior states.
        assert_eq!(calls.get(), 9);
    }

    #[test]
    fn finds_an_obstacle_wider_than_the_resolution() {
        let v = validator(0.01);
        let wall = Slab {
            lo: 0.731,
            hi: 0.742,
        };
        let mut calls = wall.new_scratch();
        assert!(!v.check_motion(&wall, &[0.0, 0.5], &[1.0, 0.5], &mut calls));
        assert!(v.check_motion(&wall, &[0.0, 0.5], &[0.7, 0.5], &mut calls));
    }

    #[test]
    fn non_finite_motion_is_invalid() {
        let v = validator(0.01);
        let free = Slab { lo: 2.0, hi: 3.0 };
        let mut calls = free.new_scratch();
        assert!(!v.check_motion(&free, &[0.0, 0.5], &[f64::NAN, 0.5], &mut calls));
        assert_eq!(calls.get(), 0);
    }
}
