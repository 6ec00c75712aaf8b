//! `plot_trace` and `plot_report`: the SVG figures of `palpate plot`, from
//! a trace's or a report's JSON.

use palpate::plot::{report_figure, trace_figure};
use palpate::report::TrialsReport;
use palpate::trace::TrialTrace;
use pyo3::prelude::*;

use crate::errors::study_error;

/// The figure of a trial's trace (its JSON), the panels of `strategies`
/// only when given.
#[pyfunction]
#[pyo3(signature = (trace_json, strategies = Vec::new()))]
pub fn plot_trace(py: Python<'_>, trace_json: &str, strategies: Vec<String>) -> PyResult<String> {
    let trace = TrialTrace::parse(trace_json).map_err(|e| study_error(py, e))?;
    Ok(trace_figure(&trace, &strategies).to_svg())
}

/// The figure of a study's report (its JSON).
#[pyfunction]
pub fn plot_report(py: Python<'_>, report_json: &str) -> PyResult<String> {
    let report: TrialsReport = serde_json::from_str(report_json)
        .map_err(|e| study_error(py, format!("not a palpate report: {e}")))?;
    Ok(report_figure(&report).to_svg())
}
