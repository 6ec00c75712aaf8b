//! `run_trial`: one trial of a scenario with each of its strategies, as
//! `palpate trial N` runs it, with the GIL released while it runs.

use palpate::trial::run_trial_traced;
use palpate::world::World;
use pyo3::prelude::*;

use crate::errors::study_error;
use crate::scenario::Scenario;

/// What a trial gives Python: the record as JSON, its rows of the report's
/// CSV, and the trace as JSON when one was asked for.
type TrialTexts = (String, String, Option<String>);

/// Runs trial `number` (1-based, as in Table I and the records) with the
/// master seed `seed` (the scenario's when `None`).
#[pyfunction]
#[pyo3(signature = (scenario, number, seed = None, trace = false))]
pub fn run_trial(
    py: Python<'_>,
    scenario: &Scenario,
    number: usize,
    seed: Option<u64>,
    trace: bool,
) -> PyResult<TrialTexts> {
    let count = scenario.scenario.trials.len();
    if number == 0 || number > count {
        return Err(study_error(
            py,
            format!(
                "trial {number} does not exist: the scenario {} has trials 1 to {count}",
                scenario.label
            ),
        ));
    }
    let seed = seed.unwrap_or(scenario.scenario.seed);
    let texts = py.detach(|| {
        let world = World::from_scenario(scenario.scenario.clone()).map_err(|e| e.to_string())?;
        let (record, traced) = run_trial_traced(
            &world,
            &scenario.strategies,
            number - 1,
            seed,
            &|_| {},
            trace,
        )
        .map_err(|e| e.to_string())?;
        let json = serde_json::to_string(&record).map_err(|e| e.to_string())?;
        let csv = record.to_csv().map_err(|e| e.to_string())?;
        let trace_json = traced
            .map(|t| serde_json::to_string(&t))
            .transpose()
            .map_err(|e| e.to_string())?;
        Ok::<_, String>((json, csv, trace_json))
    });
    texts.map_err(|e| study_error(py, e))
}
