//! `palpate._native`, the compiled half of the Python package `palpate`:
//! loading a scenario, running a trial or a study with the GIL released,
//! and drawing figures. Everything crosses the boundary as the library's
//! own JSON and CSV (docs/records.md, docs/trace.md), which the pure-Python
//! half (`palpate/*.py`) turns into objects, numpy arrays and DataFrames:
//! the records a Python user reads are the CLI's, field for field.

mod errors;
mod figures;
mod records;
mod scenario;
mod study;
mod trial;

use pyo3::prelude::*;

/// The module: its functions and the scenario class.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<scenario::Scenario>()?;
    m.add_function(wrap_pyfunction!(scenario::load_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(trial::run_trial, m)?)?;
    m.add_function(wrap_pyfunction!(study::run_study, m)?)?;
    m.add_function(wrap_pyfunction!(records::record_without_timings, m)?)?;
    m.add_function(wrap_pyfunction!(records::report_without_timings, m)?)?;
    m.add_function(wrap_pyfunction!(figures::plot_trace, m)?)?;
    m.add_function(wrap_pyfunction!(figures::plot_report, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
