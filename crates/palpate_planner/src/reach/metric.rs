//! The state spaces of the reach planner: a workspace-displacement bound
//! used to step motion checks, and the tube around a path the local planner
//! samples in.

use palpate_geometry::rng::SeededRng;
use rand::RngExt;

use crate::space::{RealVectorSpace, StateSpace, euclidean, lerp};

/// Joint space whose distance bounds how far any collision point of the
/// robot moves (m) along the straight motion between two states:
/// `sum_i w_i |b_i - a_i| + c |<b - a, u>|`.
///
/// The weights `w` are the robot's displacement radii of the joints the
/// state holds ([`super::RobotGeometry::displacement_radii`]). The coupling
/// term `(u, c)` covers joints the state does not hold but that follow it:
/// the global planner's hand joints move by `s(x) (goal - start)` with `s`
/// affine in `x` (slope `u`) before clamping, so a step moves them by at most
/// `|<dx, u>|` times their total displacement radius `c`. A
/// [`crate::DiscreteMotionValidator`] over this space at resolution `0.01`
/// therefore checks states no more than 1 cm apart in the workspace.
#[derive(Debug, Clone)]
pub struct WorkspaceBound {
    bounds: RealVectorSpace,
    weights: Vec<f64>,
    coupling: Option<(Vec<f64>, f64)>,
}

impl WorkspaceBound {
    /// The bound with per-coordinate `weights` and an optional coupling
    /// `(u, c)`, over the box `bounds` (used for sampling and `contains`).
    #[must_use]
    pub fn new(
        bounds: RealVectorSpace,
        weights: Vec<f64>,
        coupling: Option<(Vec<f64>, f64)>,
    ) -> Self {
        Self {
            bounds,
            weights,
            coupling,
        }
    }
}

impl StateSpace for WorkspaceBound {
    fn dimension(&self) -> usize {
        self.bounds.dimension()
    }

    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        let direct: f64 = a
            .iter()
            .zip(b)
            .zip(&self.weights)
            .map(|((x, y), w)| w * (y - x).abs())
            .sum();
        let coupled = self.coupling.as_ref().map_or(0.0, |(u, c)| {
            let along: f64 = a.iter().zip(b).zip(u).map(|((x, y), u)| (y - x) * u).sum();
            c * along.abs()
        });
        direct + coupled
    }

    fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        lerp(a, b, t, out);
    }

    fn sample_uniform(&self, rng: &mut SeededRng, out: &mut [f64]) {
        self.bounds.sample_uniform(rng, out);
    }

    fn contains(&self, state: &[f64]) -> bool {
        self.bounds.contains(state)
    }
}

/// Joint space restricted, for sampling, to a tube around a path: a sample
/// is a point drawn uniformly along the path (by arc length) plus a uniform
/// offset in `[-radius, radius]` per joint, clamped into the joint limits
/// (the local PRM of Section IV-C). Distance and interpolation are those of
/// joint space (Euclidean, linear).
#[derive(Debug, Clone)]
pub struct TubeSpace {
    bounds: RealVectorSpace,
    path: Vec<Vec<f64>>,
    /// Cumulative arc length at each waypoint.
    arc: Vec<f64>,
    radius: f64,
}

impl TubeSpace {
    /// The tube of `radius` (rad) around `path` within `bounds`.
    ///
    /// # Panics
    /// If `path` is empty (a code invariant: the local planner refines a
    /// path it found).
    #[must_use]
    pub fn new(bounds: RealVectorSpace, path: Vec<Vec<f64>>, radius: f64) -> Self {
        assert!(!path.is_empty(), "a tube needs a path");
        let mut arc = vec![0.0];
        for pair in path.windows(2) {
            let last = arc[arc.len() - 1];
            arc.push(last + euclidean(&pair[0], &pair[1]));
        }
        Self {
            bounds,
            path,
            arc,
            radius,
        }
    }
}

impl StateSpace for TubeSpace {
    fn dimension(&self) -> usize {
        self.bounds.dimension()
    }

    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        euclidean(a, b)
    }

    fn is_euclidean(&self) -> bool {
        true
    }

    fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        lerp(a, b, t, out);
    }

    fn sample_uniform(&self, rng: &mut SeededRng, out: &mut [f64]) {
        let total = self.arc[self.arc.len() - 1];
        let at = if total > 0.0 {
            rng.random_range(0.0..total)
        } else {
            0.0
        };
        let i = self
            .arc
            .partition_point(|&s| s <= at)
            .clamp(1, self.path.len().max(2) - 1);
        if self.path.len() == 1 {
            out.copy_from_slice(&self.path[0]);
        } else {
            let span = self.arc[i] - self.arc[i - 1];
            let t = if span > 0.0 {
                (at - self.arc[i - 1]) / span
            } else {
                0.0
            };
            lerp(&self.path[i - 1], &self.path[i], t, out);
        }
        for v in out.iter_mut() {
            *v += rng.random_range(-self.radius..=self.radius);
        }
        self.bounds.clamp(out);
    }

    fn contains(&self, state: &[f64]) -> bool {
        self.bounds.contains(state)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::check_interpolation_laws;
    use palpate_geometry::rng::seeded_rng;

    fn square() -> RealVectorSpace {
        RealVectorSpace::new(vec![-1.0; 2], vec![1.0; 2]).unwrap()
    }

    #[test]
    fn workspace_bound_is_weighted_l1_plus_coupling() {
        let space = WorkspaceBound::new(square(), vec![2.0, 1.0], Some((vec![1.0, 0.0], 0.5)));
        let (a, b) = ([0.0, 0.0], [0.5, -0.25]);
        assert!((space.distance(&a, &b) - (1.0 + 0.25 + 0.25)).abs() < 1e-12);
        assert!(check_interpolation_laws(&space, &a, &b, 1e-12).is_ok());
    }

    #[test]
    fn tube_samples_stay_near_the_path_and_inside() {
        let path = vec![vec![-0.8, 0.0], vec![0.8, 0.0]];
        let tube = TubeSpace::new(square(), path, 0.1);
        assert!(check_interpolation_laws(&tube, &[0.0, 0.1], &[0.3, -0.2], 1e-12).is_ok());
        let mut rng = seeded_rng(1);
        let mut out = [0.0; 2];
        for _ in 0..500 {
            tube.sample_uniform(&mut rng, &mut out);
            assert!(
                out[1].abs() <= 0.1 + 1e-12 && out[0].abs() <= 0.9 + 1e-12,
                "{out:?}"
            );
            assert!(tube.contains(&out));
        }
    }
}
