//! Every shipped scenario parses and names real joints; malformed scenario
//! files give errors that name the file and the field.

use std::path::{Path, PathBuf};

use palpate::scenario::{Scenario, ScenarioError};

fn scenarios_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

fn reference_text() -> String {
    std::fs::read_to_string(scenarios_dir().join("justin_mug.toml")).unwrap()
}

/// Parses `text` as if it were `scenarios/mutated.toml` (relative paths
/// resolve as in the reference file; the file itself is never written).
fn parse(text: &str) -> Result<Scenario, ScenarioError> {
    Scenario::from_toml_str(text, &scenarios_dir().join("mutated.toml"))
}

#[test]
fn every_shipped_scenario_loads_with_its_robot() {
    let mut count = 0;
    for entry in std::fs::read_dir(scenarios_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let scenario = Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"));
            let model = scenario.robot_model().unwrap_or_else(|e| panic!("{e}"));
            scenario.object_mesh().unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(scenario.start_configuration(&model).len(), model.dof());
            count += 1;
        }
    }
    assert!(count >= 1);
}

#[test]
fn the_reference_scenario_holds_table_one() {
    let scenario = Scenario::load(&scenarios_dir().join("justin_mug.toml")).unwrap();
    assert_eq!(scenario.trials.len(), 12);
    // First and last rows of Table I, copied exactly.
    assert_eq!(
        (scenario.trials[0].linear_m, scenario.trials[0].angular),
        (0.055909, 0.006344)
    );
    assert_eq!(
        (scenario.trials[11].linear_m, scenario.trials[11].angular),
        (0.059935, 0.054883)
    );
    let seeds: std::collections::BTreeSet<u64> = scenario.trials.iter().map(|t| t.seed).collect();
    assert_eq!(seeds.len(), 12, "every trial has its own seed");
    assert!(scenario.robot.urdf.is_absolute() && scenario.object.mesh.is_absolute());
    assert_eq!((scenario.camera.width, scenario.camera.height), (640, 480));
}

#[test]
fn an_unknown_field_names_file_line_and_field() {
    let text = reference_text().replace("fx = 570.3", "fx = 570.3\nfocal = 1.0");
    let err = parse(&text).unwrap_err();
    let message = err.to_string();
    assert!(message.contains("mutated.toml"), "{message}");
    assert!(message.contains("camera.focal"), "{message}");
    assert!(message.contains("unknown field"), "{message}");
    let ScenarioError::Parse { line, field, .. } = err else {
        panic!("{err:?}")
    };
    let expected_line = text.lines().position(|l| l.starts_with("focal")).unwrap() + 1;
    assert_eq!((line, field.as_str()), (expected_line, "camera.focal"));
}

#[test]
fn a_malformed_value_names_the_field() {
    let text = reference_text().replace("seed = 7\n", "seed = \"seven\"\n");
    let message = parse(&text).unwrap_err().to_string();
    assert!(
        message.contains("mutated.toml") && message.contains("trials[6].seed"),
        "{message}"
    );

    let text = reference_text().replace("rpy = [0.0, 0.0, 0.0] }", "rpy = [0.0, 0.0] }");
    let message = parse(&text).unwrap_err().to_string();
    assert!(
        message.contains("object.world_from_object.rpy"),
        "{message}"
    );
}

#[test]
fn a_missing_field_names_its_table() {
    let text = reference_text().replace("subsample = 2\n", "");
    let message = parse(&text).unwrap_err().to_string();
    assert!(
        message.contains("mutated.toml") && message.contains("subsample"),
        "{message}"
    );
}

#[test]
fn out_of_domain_values_name_the_field() {
    let cases = [
        ("mass_kg = 0.35", "mass_kg = -1.0", "object.mass_kg"),
        ("fx = 570.3", "fx = 0.0", "camera.fx"),
        ("angular = 0.054883", "angular = 1.5", "trials[11].angular"),
        (
            "max_iterations = 10",
            "max_iterations = 0",
            "max_iterations",
        ),
        (
            "half_extents = [0.3, 0.6, 0.375]",
            "half_extents = [0.3, 0.0, 0.375]",
            "table.half_extents[1]",
        ),
        (
            "max_range_m = 3.5",
            "max_range_m = 0.1",
            "camera.noise.max_range_m",
        ),
        (
            "arm_joint_4 = 2.0",
            "arm_joint_4 = nan",
            "robot.start.arm_joint_4",
        ),
    ];
    for (from, to, field) in cases {
        let text = reference_text().replacen(from, to, 1);
        assert!(text != reference_text(), "{from} not in the reference file");
        let err = parse(&text).unwrap_err();
        assert!(
            matches!(&err, ScenarioError::Invalid { field: f, .. } if f == field),
            "{to}: {err}"
        );
        assert!(err.to_string().contains("mutated.toml"), "{err}");
    }
}

#[test]
fn a_missing_file_is_named() {
    let text = reference_text().replace("objects/mug.obj", "objects/no_such_mug.obj");
    let err = parse(&text).unwrap_err();
    assert!(
        matches!(err, ScenarioError::MissingFile { ref field, .. } if field == "object.mesh"),
        "{err}"
    );
    assert!(err.to_string().contains("no_such_mug.obj"), "{err}");
}

#[test]
fn joint_names_are_checked_against_the_urdf() {
    let text = reference_text().replace("arm_joint_7 = 2.5", "arm_joint_8 = 2.5");
    let err = parse(&text).unwrap().robot_model().unwrap_err();
    assert!(err.to_string().contains("robot.start.arm_joint_8"), "{err}");

    // A mimic joint is not part of the configuration.
    let text = reference_text().replace("[grasp.grasp]\n", "[grasp.grasp]\nindex_joint_3 = 0.1\n");
    let err = parse(&text).unwrap().robot_model().unwrap_err();
    assert!(
        err.to_string().contains("grasp.grasp.index_joint_3"),
        "{err}"
    );
    assert!(err.to_string().contains("mimic"), "{err}");

    let text = reference_text().replace("arm_joint_4 = 2.0", "arm_joint_4 = 3.0");
    let err = parse(&text).unwrap().robot_model().unwrap_err();
    assert!(
        err.to_string().contains("outside the joint limits"),
        "{err}"
    );
}

#[test]
fn a_file_that_does_not_exist_is_a_read_error() {
    let err = Scenario::load(Path::new("/nonexistent/scenario.toml")).unwrap_err();
    assert!(matches!(err, ScenarioError::Read { .. }));
    assert!(err.to_string().contains("/nonexistent/scenario.toml"));
}

#[test]
fn the_parameter_sections_reject_unknown_and_bad_fields() {
    let text = reference_text().replace("hypotheses = 5", "hypotheses = 5\nhypothesis = 3");
    let message = parse(&text).unwrap_err().to_string();
    assert!(
        message.contains("mutated.toml") && message.contains("belief.hypothesis"),
        "{message}"
    );

    let text = reference_text().replace("particles = 10000", "particles = 0");
    let err = parse(&text).unwrap_err();
    assert!(
        matches!(&err, ScenarioError::Invalid { field, .. } if field == "belief"),
        "{err}"
    );
    assert!(err.to_string().contains("particles"), "{err}");

    let text = reference_text().replace("d_max_m = 0.10", "d_max_m = -0.1");
    let err = parse(&text).unwrap_err();
    assert!(
        err.to_string().contains("observation") && err.to_string().contains("d_max_m"),
        "{err}"
    );
}

#[test]
fn the_parameter_sections_hold_the_authors_values() {
    let scenario = Scenario::load(&scenarios_dir().join("justin_mug.toml")).unwrap();
    assert_eq!(
        // lambda is 100 /m, not the authors' 1: docs/decisions.md, "palpate:
        // the trial loop", says why and what it measured.
        (scenario.observation.lambda, scenario.observation.d_max_m),
        (100.0, 0.10)
    );
    assert_eq!(
        (scenario.belief.particles, scenario.belief.hypotheses),
        (10_000, 5)
    );
    assert_eq!(
        (scenario.planner.local_passes, scenario.planner.local_shrink),
        (3, 0.7)
    );
    assert_eq!(scenario.testbed.finger_torque_guard_nm, 0.3);
    assert_eq!(scenario.testbed.friction, scenario.object.friction);
}

#[test]
fn the_camera_sees_the_mug_and_converts_for_the_testbed() {
    let scenario = Scenario::load(&scenarios_dir().join("justin_mug.toml")).unwrap();
    let camera = &scenario.camera;
    let params = camera.testbed_params(7);
    assert_eq!(params.world_from_camera, camera.world_from_camera.pose());
    assert_eq!(
        (params.fx, params.width, params.subsample, params.seed),
        (camera.fx, 640, 2, 7)
    );
    // The mug's centre projects inside the image, in front of the camera
    // and within the sensor's range.
    let centre = scenario.world_from_object() * palpate_geometry::math::Point3::new(0.0, 0.0, 0.05);
    let in_camera = camera.world_from_camera.pose().inverse() * centre;
    assert!(in_camera.z > camera.noise.min_range_m && in_camera.z < camera.noise.max_range_m);
    let u = camera.fx * in_camera.x / in_camera.z + camera.cx;
    let v = camera.fy * in_camera.y / in_camera.z + camera.cy;
    assert!(
        (0.0..640.0).contains(&u) && (0.0..480.0).contains(&v),
        "({u}, {v})"
    );
    let table = scenario.table.testbed_box();
    assert_eq!(table.world_from_table.translation.vector.z, 0.375);
    assert_eq!(
        scenario.table.top_z(),
        scenario.object.world_from_object.xyz[2]
    );
}

#[test]
fn a_urdf_that_does_not_load_names_the_field_and_the_file() {
    // The mesh exists but is not a URDF.
    let text = reference_text().replace("robots/justin.urdf", "objects/mug.obj");
    let err = parse(&text).unwrap().robot_model().unwrap_err();
    assert!(matches!(err, ScenarioError::Robot { .. }), "{err}");
    let message = err.to_string();
    assert!(
        message.contains("robot.urdf") && message.contains("mug.obj"),
        "{message}"
    );
}
