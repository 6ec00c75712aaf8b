//! Generated trial sets: a scenario's `[study]` section draws `count`
//! initial pose errors from a distribution instead of listing them as
//! `[[trials]]` rows (docs/scenarios.md).
//!
//! Trial `i` of a study is a function of the study's seed and `i` alone
//! (its own generator, seeded with `derive_seed(seed, i)`), not the `i`-th
//! draw of one sequential stream: growing `count` appends trials without
//! changing the ones before, and the same seed gives the same trials bit
//! for bit. A development set and a report set are the same file with
//! different study seeds.

use palpate_geometry::math::Real;
use palpate_geometry::rng::{SeededRng, derive_seed, seeded_rng};
use rand::RngExt;
use serde::{Deserialize, Serialize};

use super::TrialSpec;

/// The largest `count` a study may ask for. A trial takes seconds to
/// minutes; a larger count is a typo, not a study.
pub const MAX_STUDY_TRIALS: usize = 100_000;

/// A `[study]` section: how many trials to generate, from which seed, and
/// the distributions of the injected initial error.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct StudySpec {
    /// Number of generated trials (1 ..= [`MAX_STUDY_TRIALS`]).
    pub count: usize,
    /// The study's master seed: every generated trial derives from it and
    /// its index.
    pub seed: u64,
    /// Distribution of the translational error (m), within `[0,
    /// MAX_LINEAR_ERROR_M]` (1 m).
    pub linear_m: ErrorDistribution,
    /// Distribution of the angular error, `1 - |<q1, q2>|` (within [0, 1]).
    pub angular: ErrorDistribution,
}

/// The distribution of one component of the injected error. Written as a
/// table with an optional `kind` (default `"uniform"`), so that another
/// kind can be added later without changing the files that exist.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(from = "DistributionToml", into = "DistributionToml")]
pub enum ErrorDistribution {
    /// Uniform on `[min, max)` (`min` itself when `min == max`).
    Uniform {
        /// Lower bound.
        min: Real,
        /// Upper bound.
        max: Real,
    },
}

/// The TOML form of [`ErrorDistribution`]: serde's tagged enums cannot
/// default their tag, and `{ min = .., max = .. }` without a `kind` must
/// mean uniform.
#[derive(Debug, Clone, Copy, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct DistributionToml {
    #[serde(default)]
    kind: DistributionKind,
    min: Real,
    max: Real,
}

/// The `kind` of a distribution.
#[derive(Debug, Clone, Copy, Default, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
enum DistributionKind {
    #[default]
    Uniform,
}

impl From<DistributionToml> for ErrorDistribution {
    fn from(raw: DistributionToml) -> Self {
        match raw.kind {
            DistributionKind::Uniform => Self::Uniform {
                min: raw.min,
                max: raw.max,
            },
        }
    }
}

impl From<ErrorDistribution> for DistributionToml {
    fn from(d: ErrorDistribution) -> Self {
        match d {
            ErrorDistribution::Uniform { min, max } => Self {
                kind: DistributionKind::Uniform,
                min,
                max,
            },
        }
    }
}

impl ErrorDistribution {
    /// Checks that the distribution lies within `[0, upper]` and is
    /// ordered; the error is `(field below this one, reason)`.
    fn validate(&self, upper: Real) -> Result<(), (&'static str, String)> {
        match *self {
            Self::Uniform { min, max } => {
                for (field, v) in [("min", min), ("max", max)] {
                    if !(v.is_finite() && (0.0..=upper).contains(&v)) {
                        return Err((field, format!("{v} must be finite and in [0, {upper}]")));
                    }
                }
                if min > max {
                    return Err(("min", format!("{min} must be <= max ({max})")));
                }
                Ok(())
            }
        }
    }

    /// One draw. The arithmetic is written out (not `random_range`) so that
    /// an unchecked distribution cannot panic and the draws do not depend on
    /// rand's sampling algorithms, only on the generator's stream.
    fn sample(&self, rng: &mut SeededRng) -> Real {
        match *self {
            Self::Uniform { min, max } => min + (max - min) * rng.random::<Real>(),
        }
    }
}

impl StudySpec {
    /// Checks the count and the distributions; the error is `(dotted field
    /// inside the study, reason)`.
    pub fn validate(&self) -> Result<(), (String, String)> {
        if !(1..=MAX_STUDY_TRIALS).contains(&self.count) {
            return Err((
                "count".into(),
                format!("{} must be in [1, {MAX_STUDY_TRIALS}]", self.count),
            ));
        }
        let distributions = [
            ("linear_m", &self.linear_m, super::MAX_LINEAR_ERROR_M),
            ("angular", &self.angular, 1.0),
        ];
        for (name, d, upper) in distributions {
            d.validate(upper)
                .map_err(|(field, reason)| (format!("{name}.{field}"), reason))?;
        }
        Ok(())
    }

    /// Generated trial `index` (0-based within the study): its error drawn
    /// from a generator of its own, and its own seed.
    #[must_use]
    pub fn trial(&self, index: usize) -> TrialSpec {
        let stream = derive_seed(self.seed, index as u64);
        let mut rng = seeded_rng(derive_seed(stream, 0));
        let linear_m = self.linear_m.sample(&mut rng);
        let angular = self.angular.sample(&mut rng);
        TrialSpec {
            linear_m,
            angular,
            // A separate stream from the one the error was drawn from, so
            // the trial's own randomness is not correlated with its error.
            // 63 bits: TOML integers are i64, so the seed can be copied
            // into a `[[trials]]` row.
            seed: derive_seed(stream, 1) & (i64::MAX as u64),
        }
    }

    /// All `count` generated trials, in order.
    #[must_use]
    pub fn trials(&self) -> Vec<TrialSpec> {
        (0..self.count).map(|i| self.trial(i)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn study(count: usize, seed: u64) -> StudySpec {
        StudySpec {
            count,
            seed,
            linear_m: ErrorDistribution::Uniform {
                min: 0.02,
                max: 0.07,
            },
            angular: ErrorDistribution::Uniform {
                min: 0.003,
                max: 0.06,
            },
        }
    }

    #[test]
    fn equal_bounds_give_the_bound() {
        let mut s = study(3, 5);
        s.angular = ErrorDistribution::Uniform {
            min: 0.01,
            max: 0.01,
        };
        assert!(s.trials().iter().all(|t| t.angular == 0.01));
    }

    #[test]
    fn the_validation_names_the_field() {
        let mut s = study(0, 1);
        assert_eq!(s.validate().unwrap_err().0, "count");
        s.count = MAX_STUDY_TRIALS + 1;
        assert_eq!(s.validate().unwrap_err().0, "count");
        s.count = 1;
        s.linear_m = ErrorDistribution::Uniform { min: 0.1, max: 0.0 };
        assert_eq!(s.validate().unwrap_err().0, "linear_m.min");
        s.linear_m = ErrorDistribution::Uniform {
            min: 0.0,
            max: Real::INFINITY,
        };
        assert_eq!(s.validate().unwrap_err().0, "linear_m.max");
        s.linear_m = ErrorDistribution::Uniform { min: 0.0, max: 0.1 };
        s.angular = ErrorDistribution::Uniform { min: 0.0, max: 1.5 };
        assert_eq!(s.validate().unwrap_err().0, "angular.max");
        s.angular = ErrorDistribution::Uniform { min: 0.0, max: 1.0 };
        assert!(s.validate().is_ok());
    }

    #[test]
    fn seeds_fit_a_toml_integer_and_differ() {
        let trials = study(50, 9).trials();
        assert!(trials.iter().all(|t| i64::try_from(t.seed).is_ok()));
        let seeds: std::collections::BTreeSet<u64> = trials.iter().map(|t| t.seed).collect();
        assert_eq!(seeds.len(), 50);
    }
}
