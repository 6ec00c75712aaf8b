//! Records and reports with their wall-clock figures set to zero
//! (`without_timings`): what two runs of the same seed, or shards merged
//! and one run, agree on bit for bit.

use palpate::report::{TrialRecord, TrialsReport};
use pyo3::prelude::*;

use crate::errors::study_error;

/// A record's or a report's JSON and CSV, without its timings.
type Texts = (String, String);

/// The record (its JSON) without its timings, as JSON and CSV rows.
#[pyfunction]
pub fn record_without_timings(py: Python<'_>, record_json: &str) -> PyResult<Texts> {
    let record: TrialRecord = serde_json::from_str(record_json)
        .map_err(|e| study_error(py, format!("not a palpate trial record: {e}")))?;
    let record = record.without_timings();
    let csv = record
        .to_csv()
        .map_err(|e| study_error(py, e.to_string()))?;
    let json = serde_json::to_string(&record).map_err(|e| study_error(py, e.to_string()))?;
    Ok((json, csv))
}

/// The report (its JSON) without its timings, as JSON and CSV.
#[pyfunction]
pub fn report_without_timings(py: Python<'_>, report_json: &str) -> PyResult<Texts> {
    let report: TrialsReport = serde_json::from_str(report_json)
        .map_err(|e| study_error(py, format!("not a palpate report: {e}")))?;
    let report = report.without_timings();
    let csv = report
        .to_csv()
        .map_err(|e| study_error(py, e.to_string()))?;
    let json = serde_json::to_string(&report).map_err(|e| study_error(py, e.to_string()))?;
    Ok((json, csv))
}
