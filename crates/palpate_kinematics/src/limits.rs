//! Joint limits of the configuration vector and the configuration-space
//! distance.

use palpate_geometry::math::Real;
use rand::RngExt;

use crate::model::Model;

/// Half-width of the interval in which an unbounded revolute/continuous
/// joint is sampled (rad): one full turn.
const UNBOUNDED_ANGLE_RAD: Real = std::f64::consts::PI;
/// Half-width of the interval in which an unbounded prismatic joint is
/// sampled (m).
const UNBOUNDED_TRANSLATION_M: Real = 1.0;

impl Model {
    /// Lower position limit of each joint of `q` (rad or m; `-inf` for
    /// continuous joints).
    #[must_use]
    pub fn lower_limits(&self) -> &[Real] {
        &self.lower
    }

    /// Upper position limit of each joint of `q` (rad or m; `+inf` for
    /// continuous joints).
    #[must_use]
    pub fn upper_limits(&self) -> &[Real] {
        &self.upper
    }

    /// Velocity limit of each joint of `q` (rad/s or m/s; `+inf` if none).
    #[must_use]
    pub fn velocity_limits(&self) -> &[Real] {
        &self.velocity
    }

    /// Effort limit of each joint of `q` (Nm or N; `+inf` if none).
    #[must_use]
    pub fn effort_limits(&self) -> &[Real] {
        &self.effort
    }

    /// Clamps every entry of `q` into its position limits. A NaN entry is
    /// left NaN (there is no right value to put there).
    ///
    /// # Panics
    /// If `q.len() != dof()`.
    pub fn clamp_to_limits(&self, q: &mut [Real]) {
        assert_eq!(q.len(), self.dof(), "configuration of another model");
        for ((v, lo), hi) in q.iter_mut().zip(&self.lower).zip(&self.upper) {
            *v = v.clamp(*lo, *hi);
        }
    }

    /// True when `q` has length `dof()`, is finite, and every entry lies
    /// within its position limits (inclusive).
    #[must_use]
    pub fn within_limits(&self, q: &[Real]) -> bool {
        q.len() == self.dof()
            && q.iter()
                .zip(&self.lower)
                .zip(&self.upper)
                .all(|((v, lo), hi)| v.is_finite() && *lo <= *v && *v <= *hi)
    }

    /// Configuration-space distance: the Euclidean norm of `a - b`, mixing
    /// radians and metres as they are. Continuous joints are not wrapped,
    /// because trajectories interpolate linearly in `q` and the distance
    /// must measure the motion that interpolation makes.
    ///
    /// # Panics
    /// If `a` and `b` differ in length.
    #[must_use]
    pub fn configuration_distance(&self, a: &[Real], b: &[Real]) -> Real {
        assert_eq!(a.len(), b.len(), "configurations of different lengths");
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y) * (x - y))
            .sum::<Real>()
            .sqrt()
    }

    /// The interval joint `q[index]` is sampled from: its limits, or for an
    /// unbounded side `+-pi` rad (rotational) or `+-1` m (prismatic).
    ///
    /// # Panics
    /// If `index >= dof()`.
    #[must_use]
    pub fn sampling_bounds(&self, index: usize) -> (Real, Real) {
        let half = if self.actuated_joint(index).kind.is_rotational() {
            UNBOUNDED_ANGLE_RAD
        } else {
            UNBOUNDED_TRANSLATION_M
        };
        let lo = self.lower[index];
        let hi = self.upper[index];
        (
            if lo.is_finite() { lo } else { -half },
            if hi.is_finite() { hi } else { half },
        )
    }

    /// Fills `q` with a configuration drawn uniformly within
    /// [`Model::sampling_bounds`].
    ///
    /// # Panics
    /// If `q.len() != dof()`.
    pub fn random_configuration<R: rand::Rng + ?Sized>(&self, rng: &mut R, q: &mut [Real]) {
        assert_eq!(q.len(), self.dof(), "configuration of another model");
        for (i, v) in q.iter_mut().enumerate() {
            let (lo, hi) = self.sampling_bounds(i);
            *v = if hi > lo {
                rng.random_range(lo..=hi)
            } else {
                lo
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use palpate_geometry::rng::seeded_rng;

    use crate::Model;

    /// A revolute joint in [-1, 2] and a continuous joint.
    fn model() -> Model {
        Model::from_urdf_str(
            r#"<robot name="t"><link name="a"/><link name="b"/><link name="c"/>
            <joint name="r" type="revolute"><parent link="a"/><child link="b"/>
              <limit lower="-1" upper="2" effort="3" velocity="4"/></joint>
            <joint name="c" type="continuous"><parent link="b"/><child link="c"/></joint>
            </robot>"#,
            None,
        )
        .unwrap()
    }

    #[test]
    fn clamp_and_within_limits_agree() {
        let m = model();
        assert_eq!(m.effort_limits(), [3.0, f64::INFINITY]);
        assert_eq!(m.velocity_limits(), [4.0, f64::INFINITY]);
        let mut q = [5.0, 100.0];
        assert!(!m.within_limits(&q));
        m.clamp_to_limits(&mut q);
        assert_eq!(q, [2.0, 100.0]);
        assert!(m.within_limits(&q));
        assert!(!m.within_limits(&[0.0]));
        assert!(!m.within_limits(&[0.0, f64::NAN]));
    }

    #[test]
    fn distance_is_euclidean_without_wrapping() {
        let m = model();
        assert_eq!(m.configuration_distance(&[0.0, 0.0], &[3.0, 4.0]), 5.0);
        let turn = 2.0 * std::f64::consts::PI;
        assert_eq!(m.configuration_distance(&[0.0, 0.0], &[0.0, turn]), turn);
    }

    #[test]
    fn random_configurations_stay_within_sampling_bounds() {
        let m = model();
        assert_eq!(m.sampling_bounds(0), (-1.0, 2.0));
        let pi = std::f64::consts::PI;
        assert_eq!(m.sampling_bounds(1), (-pi, pi));
        let mut rng = seeded_rng(3);
        let mut q = [0.0; 2];
        for _ in 0..100 {
            m.random_configuration(&mut rng, &mut q);
            assert!(m.within_limits(&q) && q[1].abs() <= pi);
        }
    }
}
