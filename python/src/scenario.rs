//! `load_scenario` and the `Scenario` class: a scenario file loaded and
//! checked as `palpate check` and `palpate trials` load it (with `--set`
//! overrides and a `package://` search path), with its strategies resolved
//! among the shipped ones.

use std::path::PathBuf;

use palpate::scenario::{PackagePath, Scenario as LibraryScenario, ScenarioOverride};
use palpate::strategies::{Registry, StrategySpec};
use pyo3::prelude::*;

use crate::errors::{scenario_error, study_error};

/// A loaded scenario and its strategies. Immutable: overrides are given
/// when it is loaded.
#[pyclass(frozen, module = "palpate._native")]
pub struct Scenario {
    /// The scenario, validated.
    pub scenario: LibraryScenario,
    /// Its strategies, resolved among the shipped ones.
    pub strategies: Vec<StrategySpec>,
    /// The path as the user gave it (how reports name the scenario).
    pub label: String,
}

#[pymethods]
impl Scenario {
    /// The same scenario running only the strategies `names`, in that order
    /// (as `--set strategies=[...]` would).
    fn with_strategies(&self, py: Python<'_>, names: Vec<String>) -> PyResult<Self> {
        let mut scenario = self.scenario.clone();
        scenario.strategies = names;
        let strategies = Registry::shipped()
            .resolve(&scenario)
            .map_err(|e| scenario_error(py, &e))?;
        Ok(Self {
            scenario,
            strategies,
            label: self.label.clone(),
        })
    }

    /// The scenario file.
    #[getter]
    fn path(&self) -> String {
        self.scenario.source.display().to_string()
    }

    /// The master seed.
    #[getter]
    fn seed(&self) -> u64 {
        self.scenario.seed
    }

    /// How many trials the scenario defines (numbered from 1).
    #[getter]
    fn trial_count(&self) -> usize {
        self.scenario.trials.len()
    }

    /// The names of the strategies every trial runs, in order.
    #[getter]
    fn strategies(&self) -> Vec<String> {
        palpate::trials::strategy_names(&self.strategies)
    }

    /// The robot's URDF, as the scenario resolved it.
    #[getter]
    fn robot_urdf(&self) -> String {
        self.scenario.robot.urdf.display().to_string()
    }

    /// The object's mesh, as the scenario resolved it.
    #[getter]
    fn object_mesh(&self) -> String {
        self.scenario.object.mesh.display().to_string()
    }

    /// The scenario's fingerprint (the one the reports carry).
    fn fingerprint(&self, py: Python<'_>) -> PyResult<String> {
        palpate::fingerprint::scenario_fingerprint(&self.scenario).map_err(|e| study_error(py, e))
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario({:?}, trials={}, strategies={:?})",
            self.label,
            self.scenario.trials.len(),
            self.strategies()
        )
    }
}

/// Loads `path` with `overrides` (`section.key=value` texts, as `--set`
/// takes them) and `package_path` (directories searched before
/// `ROS_PACKAGE_PATH` for `package://` meshes).
#[pyfunction]
#[pyo3(signature = (path, overrides = Vec::new(), package_path = Vec::new()))]
pub fn load_scenario(
    py: Python<'_>,
    path: PathBuf,
    overrides: Vec<String>,
    package_path: Vec<PathBuf>,
) -> PyResult<Scenario> {
    let overrides = overrides
        .iter()
        .map(|text| text.parse::<ScenarioOverride>())
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| study_error(py, format!("{}: overrides: {e}", path.display())))?;
    let loaded = py.detach(|| {
        let mut scenario = LibraryScenario::load_with_overrides(&path, &overrides)?;
        scenario.package_path =
            PackagePath::with_dirs(package_path).followed_by(PackagePath::from_env());
        let strategies = Registry::shipped().resolve(&scenario)?;
        Ok::<_, palpate::scenario::ScenarioError>((scenario, strategies))
    });
    let (scenario, strategies) = loaded.map_err(|e| scenario_error(py, &e))?;
    Ok(Scenario {
        scenario,
        strategies,
        label: path.display().to_string(),
    })
}
