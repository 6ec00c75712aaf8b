//! Sensing faults, beyond the paper (which assumes that every touch trips a
//! guard and that nothing else does): false contacts and missed contacts,
//! injected into guarded executions at configurable probabilities from a
//! seeded stream of their own, so that turning them on changes nothing else
//! a trial draws.
//!
//! - A **false contact** is a guard that trips with nothing there (sensor
//!   noise over the threshold, a cable pulling on a finger). With
//!   probability `false_contact_probability` a guarded execution gets one,
//!   at a time drawn uniformly over the trajectory, on a joint drawn
//!   uniformly among the most sensitive guards (the smallest threshold: the
//!   finger joints on Justin, where noise crosses a threshold first). It is
//!   reported like a touch of the object, since a robot cannot tell it from
//!   one; if a real guard trips first, it does not happen.
//! - A **missed contact** is a real touch that trips no guard (a joint whose
//!   sensor reads low). Each chain whose guard first trips in an execution
//!   is, with probability `missed_contact_probability`, blind for the rest of
//!   that execution: the robot keeps moving and pushes on, and only another
//!   chain's guard can stop it.
//!
//! The hand's closing (`Testbed::close_hand`) reads its contacts from the
//! solver and is not affected. The report says which faults happened
//! ([`crate::ExecutionReport::false_contact`],
//! [`crate::ExecutionReport::missed_chains`]), as ground truth for scoring:
//! nothing the belief update reads may use it.

use palpate_geometry::math::Real;
use palpate_geometry::rng::{SeededRng, seeded_rng};
use rand::RngExt;
use serde::{Deserialize, Serialize};

use crate::error::TestbedError;

/// How often the guards lie. Both 0 by default: the paper's sensing.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensingFaults {
    /// Probability in `[0, 1]` that a guarded execution has one false
    /// contact (a guard tripping with nothing there). Default 0.
    pub false_contact_probability: Real,
    /// Probability in `[0, 1]` that a chain whose guard trips is not
    /// reported, and stays unreported for the rest of the execution.
    /// Default 0.
    pub missed_contact_probability: Real,
}

impl SensingFaults {
    /// Checks both probabilities lie in `[0, 1]`; the error names the field.
    pub fn validate(&self) -> Result<(), TestbedError> {
        for (name, p) in [
            (
                "faults.false_contact_probability",
                self.false_contact_probability,
            ),
            (
                "faults.missed_contact_probability",
                self.missed_contact_probability,
            ),
        ] {
            if !(0.0..=1.0).contains(&p) {
                return Err(TestbedError::invalid(
                    name,
                    format!("{p} is not a probability in [0, 1]"),
                ));
            }
        }
        Ok(())
    }
}

/// A false contact planned for one execution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct FalseTrip {
    /// Trajectory time at which the guard trips (s).
    pub at_secs: Real,
    /// Which of the candidate joints trips (index into the candidates).
    pub candidate: usize,
}

/// The seeded source of the faults of one testbed.
#[derive(Debug, Clone)]
pub(crate) struct FaultInjector {
    faults: SensingFaults,
    rng: SeededRng,
}

impl FaultInjector {
    /// Faults at `faults`' rates, drawn from the stream `seed`.
    pub fn new(faults: SensingFaults, seed: u64) -> Self {
        Self {
            faults,
            rng: seeded_rng(seed),
        }
    }

    /// Draws whether the execution over `[t0, t_end]` has a false contact,
    /// when, and on which of `candidates` joints. No draw when the
    /// probability is 0.
    pub fn false_trip(&mut self, t0: Real, t_end: Real, candidates: usize) -> Option<FalseTrip> {
        let p = self.faults.false_contact_probability;
        if p <= 0.0 || candidates == 0 {
            return None;
        }
        let happens = self.rng.random::<Real>() < p;
        let at = self.rng.random::<Real>();
        let candidate = self.rng.random_range(0..candidates);
        happens.then_some(FalseTrip {
            at_secs: t0 + at * (t_end - t0),
            candidate,
        })
    }

    /// Draws whether a chain's first trip in an execution goes unreported.
    /// No draw when the probability is 0.
    pub fn misses(&mut self) -> bool {
        let p = self.faults.missed_contact_probability;
        p > 0.0 && self.rng.random::<Real>() < p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn probabilities_outside_zero_one_are_named() {
        for (faults, field) in [
            (
                SensingFaults {
                    false_contact_probability: 1.5,
                    ..SensingFaults::default()
                },
                "false_contact_probability",
            ),
            (
                SensingFaults {
                    missed_contact_probability: Real::NAN,
                    ..SensingFaults::default()
                },
                "missed_contact_probability",
            ),
        ] {
            let err = faults.validate().unwrap_err().to_string();
            assert!(err.contains(field), "{err}");
        }
        SensingFaults::default().validate().unwrap();
    }

    #[test]
    fn rates_are_what_was_asked_and_zero_draws_nothing() {
        let faults = SensingFaults {
            false_contact_probability: 0.05,
            missed_contact_probability: 0.2,
        };
        let mut injector = FaultInjector::new(faults, 11);
        let n = 20_000;
        let trips: Vec<FalseTrip> = (0..n)
            .filter_map(|_| injector.false_trip(1.0, 3.0, 12))
            .collect();
        let missed = (0..n).filter(|_| injector.misses()).count();
        let rate = trips.len() as f64 / f64::from(n);
        assert!((rate - 0.05).abs() < 0.006, "{rate}");
        assert!((missed as f64 / f64::from(n) - 0.2).abs() < 0.01);
        assert!(trips.iter().all(|t| (1.0..=3.0).contains(&t.at_secs)));
        assert!(trips.iter().all(|t| t.candidate < 12));

        let mut none = FaultInjector::new(SensingFaults::default(), 11);
        assert!((0..100).all(|_| none.false_trip(0.0, 1.0, 12).is_none() && !none.misses()));
    }
}
