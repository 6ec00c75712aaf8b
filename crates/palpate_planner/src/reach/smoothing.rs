//! Smoothing in two steps, both keeping the path collision-free by
//! construction (every change is checked before it is made):
//!
//! 1. **Shortcutting**: replace a stretch of the path by the straight motion
//!    between two of its states when that motion is valid and costs no more
//!    under the planner's objective.
//! 2. **Simulated annealing** of the waypoints (the authors' optimiser,
//!    docs/authors.md): the path is subdivided, then random perturbations of one
//!    waypoint are accepted when they lower the cost, or raise it by `d` with
//!    probability `exp(-d / T)` with `T` falling linearly to 0. Under the
//!    information-gain objective this bends the path towards where touching
//!    is informative; under the plain one it straightens it.

use palpate_geometry::rng::SeededRng;
use rand::RngExt;

use crate::objective::Objective;
use crate::space::{euclidean, lerp};
use crate::validity::{MotionValidator, ValidityChecker};

/// What smoothing needs: the validity of motions and their cost.
pub(crate) struct Smoother<'a, V: ValidityChecker, M, O: Objective> {
    pub(crate) checker: &'a V,
    pub(crate) motion: &'a M,
    pub(crate) objective: &'a O,
    /// Longest joint-space piece whose cost the objective is asked for
    /// (costs of longer motions are summed over pieces, because the
    /// objective's `d_bound` is infinite beyond its balls).
    pub(crate) piece_rad: f64,
}

impl<V: ValidityChecker, M: MotionValidator, O: Objective> Smoother<'_, V, M, O> {
    /// Cost of the straight motion from `a` to `b` as a sum over pieces no
    /// longer than `piece_rad`, halving them (up to 64 pieces per `piece_rad`)
    /// while a piece leaves the objective's balls.
    pub(crate) fn segment_cost(&self, a: &[f64], b: &[f64], scratch: &mut O::Scratch) -> f64 {
        let base = (euclidean(a, b) / self.piece_rad).ceil().max(1.0) as usize;
        let (mut from, mut to) = (a.to_vec(), a.to_vec());
        for refine in [1, 2, 4, 8, 16, 32, 64] {
            let n = base * refine;
            let mut total = 0.0;
            from.copy_from_slice(a);
            for k in 1..=n {
                lerp(a, b, k as f64 / n as f64, &mut to);
                total += self.objective.motion_cost(&from, &to, scratch);
                if !total.is_finite() {
                    break;
                }
                from.copy_from_slice(&to);
            }
            if total.is_finite() {
                return total;
            }
        }
        f64::INFINITY
    }

    /// Cost of a whole path.
    pub(crate) fn path_cost(&self, path: &[Vec<f64>], scratch: &mut O::Scratch) -> f64 {
        path.windows(2)
            .map(|w| self.segment_cost(&w[0], &w[1], scratch))
            .sum()
    }

    /// Shortcuts `path` with `iterations` random attempts. Returns the
    /// smoothed path and its cost.
    pub(crate) fn shortcut(
        &self,
        mut path: Vec<Vec<f64>>,
        iterations: usize,
        rng: &mut SeededRng,
    ) -> (Vec<Vec<f64>>, f64) {
        let mut cost_scratch = self.objective.new_scratch();
        let mut check_scratch = self.checker.new_scratch();
        let mut costs: Vec<f64> = path
            .windows(2)
            .map(|w| self.segment_cost(&w[0], &w[1], &mut cost_scratch))
            .collect();
        for _ in 0..iterations {
            if path.len() < 3 {
                break;
            }
            let i = rng.random_range(0..path.len() - 2);
            let j = rng.random_range(i + 2..path.len());
            let old: f64 = costs[i..j].iter().sum();
            let new = self.segment_cost(&path[i], &path[j], &mut cost_scratch);
            if new.is_nan() || new > old {
                continue;
            }
            if !self
                .motion
                .check_motion(self.checker, &path[i], &path[j], &mut check_scratch)
            {
                continue;
            }
            path.drain(i + 1..j);
            costs.splice(i..j, [new]);
        }
        let total = costs.iter().sum();
        (path, total)
    }

    /// Simulated annealing of `path` (see the module documentation): the
    /// path is first subdivided into segments of at most `segment_rad`, then
    /// `iterations` perturbations of up to `step_rad` per joint are tried on
    /// random interior waypoints, starting at temperature `temperature`.
    /// `clamp` keeps a perturbed state within the joint limits. Returns the
    /// path and its cost.
    #[allow(clippy::too_many_arguments)] // Each argument is one knob of the annealing.
    pub(crate) fn anneal(
        &self,
        path: Vec<Vec<f64>>,
        iterations: usize,
        segment_rad: f64,
        step_rad: f64,
        temperature: f64,
        clamp: impl Fn(&mut [f64]),
        rng: &mut SeededRng,
    ) -> (Vec<Vec<f64>>, f64) {
        let mut cost_scratch = self.objective.new_scratch();
        let mut check_scratch = self.checker.new_scratch();
        let mut fine = vec![path[0].clone()];
        for w in path.windows(2) {
            let n = (euclidean(&w[0], &w[1]) / segment_rad).ceil().max(1.0) as usize;
            for k in 1..=n {
                let mut state = w[0].clone();
                lerp(&w[0], &w[1], k as f64 / n as f64, &mut state);
                fine.push(state);
            }
        }
        let mut path = fine;
        let mut costs: Vec<f64> = path
            .windows(2)
            .map(|w| self.segment_cost(&w[0], &w[1], &mut cost_scratch))
            .collect();
        if path.len() < 3 {
            let total = costs.iter().sum();
            return (path, total);
        }
        let mut candidate = path[0].clone();
        for it in 0..iterations {
            let t = temperature * (1.0 - it as f64 / iterations as f64);
            let i = rng.random_range(1..path.len() - 1);
            candidate.copy_from_slice(&path[i]);
            for v in candidate.iter_mut() {
                *v += rng.random_range(-step_rad..=step_rad);
            }
            clamp(&mut candidate);
            let before = self.segment_cost(&path[i - 1], &candidate, &mut cost_scratch);
            let after = self.segment_cost(&candidate, &path[i + 1], &mut cost_scratch);
            let delta = before + after - costs[i - 1] - costs[i];
            let threshold: f64 = rng.random();
            let accept = delta < 0.0 || (t > 0.0 && threshold < (-delta / t).exp());
            if !(accept && delta.is_finite()) {
                continue;
            }
            let valid = self.checker.is_valid(&candidate, &mut check_scratch)
                && self.motion.check_motion(
                    self.checker,
                    &path[i - 1],
                    &candidate,
                    &mut check_scratch,
                )
                && self.motion.check_motion(
                    self.checker,
                    &candidate,
                    &path[i + 1],
                    &mut check_scratch,
                );
            if valid {
                path[i].copy_from_slice(&candidate);
                costs[i - 1] = before;
                costs[i] = after;
            }
        }
        let total = costs.iter().sum();
        (path, total)
    }
}
