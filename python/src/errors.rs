//! The library's errors as the Python exceptions of `palpate.errors`, each
//! carrying what it names: the scenario file and field, or the argument.
//! The classes are defined in Python (so that they pickle and print as
//! Python users expect); this module only builds them.

use palpate::scenario::ScenarioError;
use pyo3::prelude::*;

/// An instance of `palpate.errors.<class>` built from `args`, as a `PyErr`.
fn python_error<'py, A>(py: Python<'py>, class: &str, args: A) -> PyErr
where
    A: pyo3::call::PyCallArgs<'py>,
{
    let made = py
        .import("palpate.errors")
        .and_then(|module| module.getattr(class))
        .and_then(|class| class.call1(args));
    match made {
        Ok(error) => PyErr::from_value(error),
        Err(e) => e,
    }
}

/// `palpate.errors.ScenarioError(message, file, field)`.
pub fn scenario_error(py: Python<'_>, error: &ScenarioError) -> PyErr {
    let file = error.file().display().to_string();
    python_error(
        py,
        "ScenarioError",
        (error.to_string(), file, error.field().map(str::to_owned)),
    )
}

/// `palpate.errors.StudyError(message)`: an argument of a run, or a world
/// that cannot be built; the message names the argument or the file.
pub fn study_error(py: Python<'_>, message: impl Into<String>) -> PyErr {
    python_error(py, "StudyError", (message.into(),))
}
