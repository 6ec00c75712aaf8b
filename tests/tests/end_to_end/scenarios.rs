//! Every shipped scenario (`scenarios/*.toml` and the object family's
//! `scenarios/family/*.toml`) loads: the file parses and passes its value
//! checks, its strategies resolve, its URDF loads with every joint it
//! names, and its mesh loads.

use palpate::scenario::Scenario;
use palpate::strategies::Registry;
use palpate_tests::{family_scenario_files, scenario_files};

#[test]
fn every_shipped_scenario_loads() {
    let files = scenario_files().expect("scenarios/ is readable");
    assert!(
        files.iter().any(|f| f.ends_with("justin_mug.toml")),
        "the reference scenario is among {files:?}"
    );
    assert!(
        files.contains(&palpate_tests::second_scenario_path()),
        "the second scenario is among {files:?}"
    );
    for file in &files {
        let scenario = Scenario::load(file).unwrap_or_else(|e| panic!("{e}"));
        assert!(!scenario.trials.is_empty(), "{}", file.display());
        scenario.robot_model().unwrap_or_else(|e| panic!("{e}"));
        let mesh = scenario.object_mesh().unwrap_or_else(|e| panic!("{e}"));
        assert!(!mesh.triangles.is_empty(), "{}", file.display());
    }
}

#[test]
fn the_reference_scenario_holds_table_one() {
    let scenario =
        Scenario::load(&palpate_tests::reference_scenario_path()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scenario.trials.len(), 12);
    // Table I's first and last rows.
    assert_eq!(scenario.trials[0].linear_m, 0.055909);
    assert_eq!(scenario.trials[11].angular, 0.054883);
}

#[test]
fn the_study_scenario_generates_its_trials_from_the_reference() {
    let files = scenario_files().expect("scenarios/ is readable");
    let study = files
        .iter()
        .find(|f| f.ends_with("justin_mug_study.toml"))
        .expect("the study scenario is shipped");
    let scenario = Scenario::load(study).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scenario.trials.len(), 200);
    assert_eq!(scenario.generated_trials(), 0..200);
    assert_eq!(scenario.bases, [palpate_tests::reference_scenario_path()]);
}

#[test]
fn every_family_scenario_loads_with_its_synthesised_grasp() {
    let files = family_scenario_files().expect("scenarios/family/ is readable");
    // Of 13 objects x 2 robots, the pairs `palpate grasp` found a grasp for
    // (`cargo xtask object-scenarios` removes the others; docs/objects.md
    // lists them).
    assert!(files.len() >= 20, "{files:?}");
    for file in &files {
        let scenario = Scenario::load(file).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(scenario.trials.len(), 20, "{}", file.display());
        Registry::shipped()
            .resolve(&scenario)
            .unwrap_or_else(|e| panic!("{e}"));
        scenario.robot_model().unwrap_or_else(|e| panic!("{e}"));
        let mesh = scenario.object_mesh().unwrap_or_else(|e| panic!("{e}"));
        assert!(!mesh.triangles.is_empty(), "{}", file.display());
        // The grasp is its own, not the base's: `palpate grasp --write`
        // appended it.
        let text = std::fs::read_to_string(file).expect("readable");
        assert!(
            text.contains("# BEGIN grasp: written by `palpate grasp --write`"),
            "{}",
            file.display()
        );
    }
}
