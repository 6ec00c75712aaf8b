//! Helpers of palpate's end-to-end tests (the files under `tests/tests/`):
//! where the shipped scenarios are, and scenario variants built by editing
//! the reference file's TOML (a reduced setup that runs in seconds, broken
//! files for the error paths) and written where a test wants them.

use std::path::{Path, PathBuf};

use palpate::scenario::{Scenario, ScenarioError};

/// The workspace root (the parent of this crate's directory).
#[must_use]
pub fn workspace_root() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest.parent().unwrap_or(manifest).to_path_buf()
}

/// The shipped scenario files (`scenarios/*.toml`), sorted.
pub fn scenario_files() -> std::io::Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(workspace_root().join("scenarios"))?
        .map(|entry| entry.map(|e| e.path()))
        .collect::<Result<_, _>>()?;
    files.retain(|p| p.extension().is_some_and(|e| e == "toml"));
    files.sort();
    Ok(files)
}

/// The scenarios of the object family (`scenarios/family/*.toml`, written
/// by `cargo xtask object-scenarios`), sorted.
pub fn family_scenario_files() -> std::io::Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(workspace_root().join("scenarios/family"))?
        .map(|entry| entry.map(|e| e.path()))
        .collect::<Result<_, _>>()?;
    files.retain(|p| p.extension().is_some_and(|e| e == "toml"));
    files.sort();
    Ok(files)
}

/// The reference scenario, `scenarios/justin_mug.toml`.
#[must_use]
pub fn reference_scenario_path() -> PathBuf {
    workspace_root().join("scenarios/justin_mug.toml")
}

/// The second scenario, `scenarios/iiwa_barrett_bottle.toml`: another
/// arm, a three-fingered hand and another object (docs/robot.md, "The
/// iiwa-Barrett robot").
#[must_use]
pub fn second_scenario_path() -> PathBuf {
    workspace_root().join("scenarios/iiwa_barrett_bottle.toml")
}

/// The reference scenario's TOML as a table, with the paths it names made
/// absolute so that the table can be written anywhere.
///
/// # Panics
/// If the shipped file cannot be read or is not TOML: the tests cannot run
/// without it.
#[must_use]
pub fn reference_table() -> toml::Table {
    scenario_table(&reference_scenario_path())
}

/// A shipped scenario's TOML as a table, with the paths it names (its
/// robot, its object, its `extends` bases) made absolute so that the table
/// can be written anywhere.
///
/// # Panics
/// If the file cannot be read, is not TOML, or names a path that is not a
/// string.
#[must_use]
pub fn scenario_table(path: &Path) -> toml::Table {
    let text = std::fs::read_to_string(path).expect("the scenario is readable");
    let mut table: toml::Table = text.parse().expect("the scenario is TOML");
    let dir = path.parent().expect("a file has a directory").to_path_buf();
    let absolute = |value: &mut toml::Value| {
        let relative = value.as_str().expect("a path is a string").to_owned();
        *value = toml::Value::String(dir.join(relative).to_string_lossy().into_owned());
    };
    for (section, key) in [("robot", "urdf"), ("object", "mesh")] {
        // A file that extends a base may inherit either.
        if let Some(value) = table.get_mut(section).and_then(|s| s.get_mut(key)) {
            absolute(value);
        }
    }
    match table.get_mut("extends") {
        Some(toml::Value::Array(bases)) => bases.iter_mut().for_each(absolute),
        Some(base) => absolute(base),
        None => {}
    }
    table
}

/// Sets `table[section][key] = value`, creating the section when the file
/// leaves it to its defaults.
///
/// # Panics
/// If `section` exists but is not a table.
pub fn set(table: &mut toml::Table, section: &str, key: &str, value: impl Into<toml::Value>) {
    let entry = table
        .entry(section)
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    entry
        .as_table_mut()
        .expect("a scenario section is a table")
        .insert(key.to_owned(), value.into());
}

/// Particles of the reduced setup's belief (the reference: 10,000).
pub const REDUCED_PARTICLES: i64 = 500;
/// Global PRM samples of the reduced setup (and its growth step).
pub const REDUCED_GLOBAL_NODES: i64 = 100;
/// Largest global roadmap of the reduced setup.
pub const REDUCED_GLOBAL_MAX_NODES: i64 = 400;
/// Samples of each local PRM pass of the reduced setup.
pub const REDUCED_LOCAL_NODES: i64 = 30;

/// The reduced setup of the end-to-end tests: the reference scenario with
/// its first `trials` trials only, at most `max_iterations` iterations,
/// and fewer particles and planner samples ([`REDUCED_PARTICLES`], ...):
/// the same loop on the same robot and object, in seconds rather than
/// minutes.
///
/// # Panics
/// As [`reference_table`].
#[must_use]
pub fn reduced_table(trials: usize, max_iterations: usize) -> toml::Table {
    reduced_table_of(&reference_scenario_path(), trials, max_iterations)
}

/// [`reduced_table`] of the shipped scenario at `path`.
///
/// # Panics
/// As [`scenario_table`].
#[must_use]
pub fn reduced_table_of(path: &Path, trials: usize, max_iterations: usize) -> toml::Table {
    let mut table = scenario_table(path);
    table.insert(
        "max_iterations".into(),
        toml::Value::Integer(i64::try_from(max_iterations).expect("a small count")),
    );
    if let Some(toml::Value::Array(list)) = table.get_mut("trials") {
        list.truncate(trials);
    }
    set(&mut table, "belief", "particles", REDUCED_PARTICLES);
    set(&mut table, "planner", "global_nodes", REDUCED_GLOBAL_NODES);
    set(
        &mut table,
        "planner",
        "global_max_nodes",
        REDUCED_GLOBAL_MAX_NODES,
    );
    set(&mut table, "planner", "local_nodes", REDUCED_LOCAL_NODES);
    table
}

/// Parses a scenario table as if it were the file `path` (which need not
/// exist: it only names the scenario in errors).
pub fn scenario_from_table(table: &toml::Table, path: &Path) -> Result<Scenario, ScenarioError> {
    Scenario::from_toml_str(&table.to_string(), path)
}

/// Writes a scenario table to `dir/name`, returning the path.
///
/// # Panics
/// If the file cannot be written.
#[must_use]
pub fn write_scenario(table: &toml::Table, dir: &Path, name: &str) -> PathBuf {
    std::fs::create_dir_all(dir).expect("the test directory can be created");
    let path = dir.join(name);
    std::fs::write(&path, table.to_string()).expect("the scenario can be written");
    path
}

/// The scenario's strategies, resolved among the shipped ones.
///
/// # Panics
/// When the scenario names a strategy that is not shipped.
#[must_use]
pub fn scenario_strategies(scenario: &Scenario) -> Vec<palpate::strategies::StrategySpec> {
    palpate::strategies::Registry::shipped()
        .resolve(scenario)
        .unwrap_or_else(|e| panic!("{e}"))
}

/// Asserts that `record` holds one run of each of `expected`, in order,
/// each of 1 to `max_iterations` iterations, successful exactly when it
/// grasped, with a finite non-negative quality; `label` names the scenario
/// in the messages.
///
/// # Panics
/// When any of that does not hold.
pub fn assert_every_strategy_ran(
    record: &palpate::report::TrialRecord,
    expected: &[&str],
    max_iterations: usize,
    label: &str,
) {
    let names: Vec<&str> = record
        .strategies
        .iter()
        .map(|s| s.strategy.as_str())
        .collect();
    assert_eq!(names, expected, "{label}");
    for s in &record.strategies {
        let n = s.iteration_count();
        assert!(
            (1..=max_iterations).contains(&n),
            "{label} {}: {n} iterations",
            s.strategy
        );
        assert_eq!(
            s.success,
            s.end == palpate::report::StrategyEnd::Grasped,
            "{label} {}",
            s.strategy
        );
        assert!(
            s.quality.is_finite() && s.quality >= 0.0,
            "{label} {}",
            s.strategy
        );
    }
}
