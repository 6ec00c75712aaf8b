//! State spaces: what a state is, how far apart two states are, how to move
//! between them and how to draw one at random.
//!
//! A state is a plain `[f64]` of [`StateSpace::dimension`] coordinates
//! (OMPL's type-erased `State*` is not copied: every palpate space is a vector
//! space, possibly restricted). The laws every implementation must obey are
//! written on the trait and checked by [`check_interpolation_laws`].

use palpate_geometry::rng::SeededRng;
use rand::RngExt;

/// A space of states the planners search.
///
/// # Laws
/// For all states `a`, `b` of the space:
/// - `interpolate(a, b, 0) == a` and `interpolate(a, b, 1) == b`
///   (up to rounding);
/// - `distance(a, b) >= 0`, `distance(a, a) == 0`,
///   `distance(a, b) == distance(b, a)`;
/// - `sample_uniform` writes a state for which `contains` holds.
///
/// [`check_interpolation_laws`] checks the first two on given states; the
/// crate's tests run it on every space it ships (and on a deliberately broken
/// one to show that it fires).
pub trait StateSpace: Sync {
    /// Number of coordinates of a state.
    fn dimension(&self) -> usize;

    /// Distance between two states.
    fn distance(&self, a: &[f64], b: &[f64]) -> f64;

    /// True when [`Self::distance`] is the Euclidean distance of the
    /// coordinates: the PRM then finds neighbours with a kd-tree
    /// ([`crate::nearest::KdTree`]) instead of a scan. Default false.
    fn is_euclidean(&self) -> bool {
        false
    }

    /// Writes into `out` the state a fraction `t` in `[0, 1]` of the way from
    /// `a` to `b`.
    fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]);

    /// Writes into `out` a state drawn from the space's sampling
    /// distribution (uniform over the space unless the space says otherwise).
    fn sample_uniform(&self, rng: &mut SeededRng, out: &mut [f64]);

    /// True when `state` has the right dimension, is finite and lies inside
    /// the space's bounds.
    fn contains(&self, state: &[f64]) -> bool;
}

/// An axis-aligned box of `R^n` with the Euclidean distance and linear
/// interpolation (OMPL's `RealVectorStateSpace`).
#[derive(Debug, Clone, PartialEq)]
pub struct RealVectorSpace {
    lower: Vec<f64>,
    upper: Vec<f64>,
}

/// Why a [`RealVectorSpace`] could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpaceError {
    /// The lower and upper bound vectors differ in length.
    #[error("bounds have different lengths: {lower} lower, {upper} upper")]
    DimensionMismatch {
        /// Length of the lower bounds.
        lower: usize,
        /// Length of the upper bounds.
        upper: usize,
    },
    /// A bound is not finite or the lower bound exceeds the upper one.
    #[error("bounds of coordinate {index} are invalid: [{lower}, {upper}]")]
    InvalidBounds {
        /// Coordinate index.
        index: usize,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
}

impl RealVectorSpace {
    /// The box `[lower_i, upper_i]` per coordinate.
    ///
    /// # Errors
    /// [`SpaceError`] when the lengths differ or a bound is not finite or
    /// reversed.
    pub fn new(lower: Vec<f64>, upper: Vec<f64>) -> Result<Self, SpaceError> {
        if lower.len() != upper.len() {
            return Err(SpaceError::DimensionMismatch {
                lower: lower.len(),
                upper: upper.len(),
            });
        }
        for (index, (&l, &u)) in lower.iter().zip(&upper).enumerate() {
            if !(l.is_finite() && u.is_finite() && l <= u) {
                return Err(SpaceError::InvalidBounds {
                    index,
                    lower: l,
                    upper: u,
                });
            }
        }
        Ok(Self { lower, upper })
    }

    /// Lower bounds per coordinate.
    #[must_use]
    pub fn lower(&self) -> &[f64] {
        &self.lower
    }

    /// Upper bounds per coordinate.
    #[must_use]
    pub fn upper(&self) -> &[f64] {
        &self.upper
    }

    /// Clamps `state` into the bounds, coordinate by coordinate.
    pub fn clamp(&self, state: &mut [f64]) {
        for ((v, &l), &u) in state.iter_mut().zip(&self.lower).zip(&self.upper) {
            *v = v.clamp(l, u);
        }
    }
}

impl StateSpace for RealVectorSpace {
    fn dimension(&self) -> usize {
        self.lower.len()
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
        for ((v, &l), &u) in out.iter_mut().zip(&self.lower).zip(&self.upper) {
            *v = if u > l { rng.random_range(l..=u) } else { l };
        }
    }

    fn contains(&self, state: &[f64]) -> bool {
        state.len() == self.lower.len()
            && state
                .iter()
                .zip(&self.lower)
                .zip(&self.upper)
                .all(|((v, &l), &u)| v.is_finite() && l <= *v && *v <= u)
    }
}

/// Euclidean distance between two equally long vectors.
#[must_use]
pub fn euclidean(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// Linear interpolation written so that `t = 0` gives `a` and `t = 1` gives
/// `b` exactly (not `a + t (b - a)`, which can miss `b` by rounding).
pub fn lerp(a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
    for ((o, &x), &y) in out.iter_mut().zip(a).zip(b) {
        *o = (1.0 - t) * x + t * y;
    }
}

/// A violated law of [`StateSpace`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LawViolation {
    /// `interpolate(a, b, 0)` is farther than the tolerance from `a`.
    #[error("interpolate(a, b, 0) is {distance} from a")]
    StartNotA {
        /// Distance found.
        distance: f64,
    },
    /// `interpolate(a, b, 1)` is farther than the tolerance from `b`.
    #[error("interpolate(a, b, 1) is {distance} from b")]
    EndNotB {
        /// Distance found.
        distance: f64,
    },
    /// The distance is negative, not symmetric, or not zero on equal states.
    #[error("distance is not a semi-metric on these states: {detail}")]
    Distance {
        /// What failed.
        detail: String,
    },
}

/// Checks the laws of [`StateSpace`] on the states `a` and `b`, comparing with
/// the space's own distance up to `tolerance`.
///
/// # Errors
/// The first [`LawViolation`] found.
pub fn check_interpolation_laws<S: StateSpace + ?Sized>(
    space: &S,
    a: &[f64],
    b: &[f64],
    tolerance: f64,
) -> Result<(), LawViolation> {
    let mut out = vec![0.0; space.dimension()];
    space.interpolate(a, b, 0.0, &mut out);
    let distance = euclidean(&out, a).max(space.distance(&out, a));
    if distance.is_nan() || distance > tolerance {
        return Err(LawViolation::StartNotA { distance });
    }
    space.interpolate(a, b, 1.0, &mut out);
    let distance = euclidean(&out, b).max(space.distance(&out, b));
    if distance.is_nan() || distance > tolerance {
        return Err(LawViolation::EndNotB { distance });
    }
    let (ab, ba, aa) = (
        space.distance(a, b),
        space.distance(b, a),
        space.distance(a, a),
    );
    if !(ab >= 0.0 && (ab - ba).abs() <= tolerance && aa.abs() <= tolerance) {
        return Err(LawViolation::Distance {
            detail: format!("d(a,b) = {ab}, d(b,a) = {ba}, d(a,a) = {aa}"),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use palpate_geometry::rng::seeded_rng;
    use proptest::prelude::*;
    use proptest::test_runner::RngSeed;

    /// Deliberately broken: interpolation overshoots by 10 % at the end.
    struct Overshooting(RealVectorSpace);

    impl StateSpace for Overshooting {
        fn dimension(&self) -> usize {
            self.0.dimension()
        }
        fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
            self.0.distance(a, b)
        }
        fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
            lerp(a, b, 1.1 * t, out);
        }
        fn sample_uniform(&self, rng: &mut SeededRng, out: &mut [f64]) {
            self.0.sample_uniform(rng, out);
        }
        fn contains(&self, state: &[f64]) -> bool {
            self.0.contains(state)
        }
    }

    /// Deliberately broken: `t` is used backwards.
    struct Reversed(RealVectorSpace);

    impl StateSpace for Reversed {
        fn dimension(&self) -> usize {
            self.0.dimension()
        }
        fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
            self.0.distance(a, b)
        }
        fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
            lerp(a, b, 1.0 - t, out);
        }
        fn sample_uniform(&self, rng: &mut SeededRng, out: &mut [f64]) {
            self.0.sample_uniform(rng, out);
        }
        fn contains(&self, state: &[f64]) -> bool {
            self.0.contains(state)
        }
    }

    fn unit_square() -> RealVectorSpace {
        RealVectorSpace::new(vec![0.0; 2], vec![1.0; 2]).unwrap()
    }

    #[test]
    fn broken_spaces_are_caught() {
        let (a, b) = ([0.1, 0.2], [0.9, 0.4]);
        assert!(matches!(
            check_interpolation_laws(&Overshooting(unit_square()), &a, &b, 1e-12),
            Err(LawViolation::EndNotB { .. })
        ));
        assert!(matches!(
            check_interpolation_laws(&Reversed(unit_square()), &a, &b, 1e-12),
            Err(LawViolation::StartNotA { .. })
        ));
    }

    #[test]
    fn bad_bounds_are_errors() {
        assert!(matches!(
            RealVectorSpace::new(vec![0.0], vec![1.0, 2.0]),
            Err(SpaceError::DimensionMismatch { .. })
        ));
        assert!(matches!(
            RealVectorSpace::new(vec![0.0, 2.0], vec![1.0, 1.0]),
            Err(SpaceError::InvalidBounds { index: 1, .. })
        ));
        assert!(RealVectorSpace::new(vec![f64::NAN], vec![1.0]).is_err());
    }

    #[test]
    fn samples_lie_inside() {
        let space = RealVectorSpace::new(vec![-1.0, 2.0, 0.5], vec![1.0, 3.0, 0.5]).unwrap();
        let mut rng = seeded_rng(4);
        let mut out = [0.0; 3];
        for _ in 0..1000 {
            space.sample_uniform(&mut rng, &mut out);
            assert!(space.contains(&out), "{out:?}");
        }
        assert!(!space.contains(&[0.0, f64::NAN, 0.5]));
        assert!(!space.contains(&[0.0, 2.5]));
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 128, rng_seed: RngSeed::Fixed(5), ..ProptestConfig::default() })]
        #[test]
        fn real_vector_space_obeys_laws(
            a in proptest::collection::vec(-1e3..1e3f64, 4),
            b in proptest::collection::vec(-1e3..1e3f64, 4),
        ) {
            let space = RealVectorSpace::new(vec![-1e3; 4], vec![1e3; 4]).unwrap();
            prop_assert!(check_interpolation_laws(&space, &a, &b, 1e-9).is_ok());
        }
    }
}
