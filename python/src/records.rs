//! Records and reports with their wall-clock figures set to zero
//! (`without_timings`): what two runs of the same seed, or shards merged
//! and one run, agree on bit for bit.

use palpate::report::{TrialRecord, TrialsReport};
use pyo3::prelude::*;

use crate::errors::study_error;

/// A record's or a report's JSON and CSV, without its timings.
type Texts = (String, String);

/// `json` read as a `T` (named `what` in the error), passed through
/// `strip`, and written back as JSON and as CSV by `to_csv`.
fn without_timings<T, E>(
    py: Python<'_>,
    json: &str,
    what: &str,
    strip: fn(T) -> T,
    to_csv: fn(&T) -> Result<String, E>,
) -> PyResult<Texts>
where
    T: serde::de::DeserializeOwned + serde::Serialize,
    E: std::fmt::Display,
{
    let value: T = serde_json::from_str(json)
        .map_err(|e| study_error(py, format!("not a palpate {what}: {e}")))?;
    let value = strip(value);
    let csv = to_csv(&value).map_err(|e| study_error(py, e.to_string()))?;
    let json = serde_json::to_string(&value).map_err(|e| study_error(py, e.to_string()))?;
    Ok((json, csv))
}

/// The record (its JSON) without its timings, as JSON and CSV rows.
#[pyfunction]
pub fn record_without_timings(py: Python<'_>, record_json: &str) -> PyResult<Texts> {
    without_timings(
        py,
        record_json,
        "trial record",
        TrialRecord::without_timings,
        TrialRecord::to_csv,
    )
}

/// The report (its JSON) without its timings, as JSON and CSV.
#[pyfunction]
pub fn report_without_timings(py: Python<'_>, report_json: &str) -> PyResult<Texts> {
    without_timings(
        py,
        report_json,
        "report",
        TrialsReport::without_timings,
        TrialsReport::to_csv,
    )
}
