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
fn the_withdraw_policy_defaults_to_teleport_and_a_bad_one_is_named() {
    use palpate::records::WithdrawPolicy;
    let reference = reference_text();
    assert_eq!(
        parse(&reference).unwrap().withdraw,
        WithdrawPolicy::Teleport
    );
    let text = reference.replace("withdraw = \"teleport\"\n", "");
    assert_ne!(text, reference, "the reference scenario sets withdraw");
    assert_eq!(parse(&text).unwrap().withdraw, WithdrawPolicy::Teleport);
    for (name, policy) in [
        ("start", WithdrawPolicy::Start),
        ("retreat", WithdrawPolicy::Retreat),
        ("retarget", WithdrawPolicy::Retarget),
    ] {
        let text = reference.replace("withdraw = \"teleport\"", &format!("withdraw = \"{name}\""));
        assert_eq!(parse(&text).unwrap().withdraw, policy);
    }

    let text = reference.replace("withdraw = \"teleport\"", "withdraw = \"home\"");
    let err = parse(&text).unwrap_err();
    let message = err.to_string();
    assert!(
        message.contains("mutated.toml") && message.contains("home"),
        "{message}"
    );
    let ScenarioError::Parse { line, field, .. } = err else {
        panic!("{err:?}")
    };
    let expected_line = text
        .lines()
        .position(|l| l.starts_with("withdraw"))
        .unwrap()
        + 1;
    assert_eq!((line, field.as_str()), (expected_line, "withdraw"));
}

#[test]
fn the_retarget_distance_defaults_to_the_cage_and_a_negative_one_is_named() {
    let reference = reference_text();
    assert!((parse(&reference).unwrap().retarget_within_m - 0.035).abs() < 1e-15);
    let text = reference.replace(
        "withdraw = \"teleport\"",
        "withdraw = \"retarget\"\nretarget_within_m = -0.01",
    );
    let message = parse(&text).unwrap_err().to_string();
    assert!(
        message.contains("mutated.toml") && message.contains("retarget_within_m"),
        "{message}"
    );
}

#[test]
fn a_missing_field_names_its_table() {
    let text = reference_text().replace("mass_kg = 0.35\n", "");
    let message = parse(&text).unwrap_err().to_string();
    assert!(
        message.contains("mutated.toml") && message.contains("mass_kg"),
        "{message}"
    );
}

#[test]
fn a_camera_field_left_out_takes_the_testbeds_default() {
    let text = reference_text().replace("subsample = 2\n", "subsample = 3\n");
    assert_eq!(parse(&text).unwrap().camera.subsample, 3);
    let text = reference_text().replace("subsample = 2\n", "");
    assert_eq!(
        parse(&text).unwrap().camera.subsample,
        palpate_testbed::CameraParams::default().subsample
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
        // lambda is 100 /m, not the authors' 1: docs/deviations.md#d-01
        // says why and what it measured.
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
fn the_camera_sees_the_mug_and_is_seeded_per_trial() {
    let scenario = Scenario::load(&scenarios_dir().join("justin_mug.toml")).unwrap();
    let camera = &scenario.camera;
    let params = scenario.camera_with_seed(7);
    assert_eq!(params.world_from_camera, camera.world_from_camera);
    assert_eq!(
        (params.fx, params.width, params.subsample, params.seed),
        (camera.fx, 640, 2, 7)
    );
    // The written pose, read as the URDF convention does.
    let written =
        palpate_geometry::math::pose_from_xyz_rpy([0.9, -1.0, 1.2], [-2.008653, 0.0, 0.358771]);
    assert_eq!(camera.world_from_camera, written);
    // The mug's centre projects inside the image, in front of the camera
    // and within the sensor's range.
    let centre = scenario.world_from_object() * palpate_geometry::math::Point3::new(0.0, 0.0, 0.05);
    let in_camera = camera.world_from_camera.inverse() * centre;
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

// ---- Generated trial sets, --set overrides and extends (docs/scenarios.md).

use palpate::scenario::{ErrorDistribution, ScenarioOverride, TrialSpec};

fn study_path() -> PathBuf {
    scenarios_dir().join("justin_mug_study.toml")
}

fn overrides(sets: &[&str]) -> Vec<ScenarioOverride> {
    sets.iter()
        .map(|s| s.parse().unwrap_or_else(|e| panic!("{e}")))
        .collect()
}

fn load_study(sets: &[&str]) -> Result<Scenario, ScenarioError> {
    Scenario::load_with_overrides(&study_path(), &overrides(sets))
}

/// A fresh directory for one test's files.
fn test_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("scenarios_{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn write(path: &Path, text: &str) -> PathBuf {
    std::fs::write(path, text).unwrap();
    path.to_path_buf()
}

/// `extends = "<reference file>"` then `rest`: a file anywhere that builds
/// on the reference scenario.
fn extending_reference(rest: &str) -> String {
    let base = scenarios_dir().join("justin_mug.toml");
    format!("extends = {:?}\n{rest}", base.display().to_string())
}

#[test]
fn the_study_scenario_generates_its_trials_within_the_ranges() {
    let scenario = load_study(&[]).unwrap_or_else(|e| panic!("{e}"));
    let reference = Scenario::load(&scenarios_dir().join("justin_mug.toml")).unwrap();
    assert_eq!(
        scenario.trials.len(),
        200,
        "the base's Table I rows are dropped"
    );
    assert_eq!(scenario.generated_trials(), 0..200);
    assert_eq!(reference.generated_trials(), 12..12);
    assert_eq!(scenario.bases, [scenarios_dir().join("justin_mug.toml")]);
    // Everything but the trials is the base's, paths relative to the base.
    assert_eq!(scenario.grasp, reference.grasp);
    assert_eq!(scenario.robot, reference.robot);
    assert_eq!(scenario.object, reference.object);
    assert_eq!(scenario.seed, reference.seed);
    let study = scenario.study.as_ref().unwrap();
    assert_eq!(
        study.linear_m,
        ErrorDistribution::Uniform {
            min: 0.02,
            max: 0.07
        }
    );
    for t in &scenario.trials {
        assert!((0.02..0.07).contains(&t.linear_m), "{t:?}");
        assert!((0.003..0.06).contains(&t.angular), "{t:?}");
    }
    // The draws spread over the range rather than sitting at one end.
    let mean = scenario.trials.iter().map(|t| t.linear_m).sum::<f64>() / 200.0;
    assert!((0.04..0.05).contains(&mean), "{mean}");
    let seeds: std::collections::BTreeSet<u64> = scenario.trials.iter().map(|t| t.seed).collect();
    assert_eq!(seeds.len(), 200);
}

#[test]
fn a_study_is_deterministic_and_prefix_stable() {
    let a = load_study(&[]).unwrap().trials;
    let b = load_study(&[]).unwrap().trials;
    assert_eq!(a, b, "same seed, same trials bit for bit");
    let fewer = load_study(&["study.count=50"]).unwrap().trials;
    let more = load_study(&["study.count=300"]).unwrap().trials;
    assert_eq!(fewer[..], a[..50]);
    assert_eq!(more[..200], a[..]);
    let other = load_study(&["study.seed=1"]).unwrap().trials;
    assert_eq!(other.len(), 200);
    assert!(
        other.iter().zip(&a).all(|(x, y)| x != y),
        "another seed is another set"
    );
}

#[test]
fn generated_trials_follow_the_explicit_rows() {
    let text = format!(
        "{}\n[study]\ncount = 5\nseed = 3\nlinear_m = {{ min = 0.01, max = 0.02 }}\n\
         angular = {{ kind = \"uniform\", min = 0.5, max = 0.5 }}\n",
        reference_text()
    );
    let scenario = parse(&text).unwrap_or_else(|e| panic!("{e}"));
    let reference = Scenario::load(&scenarios_dir().join("justin_mug.toml")).unwrap();
    assert_eq!(scenario.trials.len(), 17);
    assert_eq!(scenario.trials[..12], reference.trials[..]);
    assert_eq!(scenario.generated_trials(), 12..17);
    let generated: &[TrialSpec] = &scenario.trials[12..];
    assert!(generated.iter().all(|t| t.angular == 0.5));
    assert!(generated.iter().all(|t| (0.01..0.02).contains(&t.linear_m)));
}

#[test]
fn a_study_replaces_the_trial_rows_but_some_trial_is_needed() {
    let study = "[study]\ncount = 2\nseed = 1\nlinear_m = { min = 0.0, max = 0.1 }\n\
                 angular = { min = 0.0, max = 0.1 }\n";
    let rows_start = reference_text().find("[[trials]]").unwrap();
    let without_rows = &reference_text()[..rows_start];
    let scenario = parse(&format!("{without_rows}{study}")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scenario.trials.len(), 2);

    let err = parse(without_rows).unwrap_err();
    assert!(
        matches!(&err, ScenarioError::Invalid { field, .. } if field == "trials"),
        "{err}"
    );
}

#[test]
fn study_values_out_of_their_domain_name_the_field() {
    let study = |count: &str, linear: &str, angular: &str| {
        format!(
            "{}\n[study]\ncount = {count}\nseed = 1\nlinear_m = {linear}\nangular = {angular}\n",
            reference_text()
        )
    };
    let range = "{ min = 0.0, max = 0.1 }";
    let cases = [
        (study("0", range, range), "study.count"),
        (study("1000000", range, range), "study.count"),
        (
            study("3", "{ min = 0.2, max = 0.1 }", range),
            "study.linear_m.min",
        ),
        (
            study("3", "{ min = -0.1, max = 0.1 }", range),
            "study.linear_m.min",
        ),
        (
            study("3", "{ min = 0.0, max = inf }", range),
            "study.linear_m.max",
        ),
        (
            study("3", range, "{ min = 0.0, max = 1.5 }"),
            "study.angular.max",
        ),
    ];
    for (text, field) in cases {
        let err = parse(&text).unwrap_err();
        assert!(
            matches!(&err, ScenarioError::Invalid { field: f, .. } if f == field),
            "{field}: {err}"
        );
        assert!(err.to_string().contains("mutated.toml"), "{err}");
    }
    // The schema: an unknown distribution, an unknown key.
    let err = parse(&study(
        "3",
        "{ kind = \"normal\", min = 0.0, max = 0.1 }",
        range,
    ))
    .unwrap_err();
    let message = err.to_string();
    assert!(
        message.contains("study.linear_m") && message.contains("unknown variant"),
        "{message}"
    );
    let err = parse(&study("3", "{ min = 0.0, max = 0.1, mean = 0.05 }", range)).unwrap_err();
    let message = err.to_string();
    assert!(
        message.contains("study.linear_m") && message.contains("unknown field"),
        "{message}"
    );
}

#[test]
fn overrides_change_the_values() {
    let path = scenarios_dir().join("justin_mug.toml");
    let sets = overrides(&[
        "planner.global_nodes=400",
        "seed=7",
        "observation.j_variant=authors_code",
        "camera.noise.min_range_m=0.4",
        "trials=[{ linear_m = 0.01, angular = 0.02, seed = 3 }]",
    ]);
    let scenario = Scenario::load_with_overrides(&path, &sets).unwrap_or_else(|e| panic!("{e}"));
    let reference = Scenario::load(&path).unwrap();
    assert_eq!(scenario.planner.global_nodes, 400);
    assert_ne!(reference.planner.global_nodes, 400);
    assert_eq!(scenario.seed, 7);
    assert_eq!(
        serde_json::to_value(scenario.observation.j_variant).unwrap(),
        "authors_code"
    );
    assert_eq!(scenario.camera.noise.min_range_m, 0.4);
    assert_eq!(
        scenario.trials,
        [TrialSpec {
            linear_m: 0.01,
            angular: 0.02,
            seed: 3
        }]
    );
    // Untouched values stay the file's.
    assert_eq!(
        scenario.camera.noise.max_range_m,
        reference.camera.noise.max_range_m
    );
    assert_eq!(scenario.overrides, sets);
    // The later of two overrides of one key wins.
    let scenario = Scenario::load_with_overrides(&path, &overrides(&["seed=7", "seed=8"])).unwrap();
    assert_eq!(scenario.seed, 8);
}

/// The error `sets` give on the study scenario, checked to be an override
/// error naming the override and `field`.
fn override_error(sets: &[&str], field: &str) -> String {
    let err = load_study(sets).unwrap_err();
    let message = err.to_string();
    let ScenarioError::Override {
        set,
        field: f,
        path,
        ..
    } = &err
    else {
        panic!("{sets:?}: {err:?}")
    };
    assert_eq!(
        (set.as_str(), f.as_str()),
        (*sets.last().unwrap(), field),
        "{message}"
    );
    assert_eq!(path, &study_path());
    let prefix = format!(
        "{}: --set {}: field `{field}`: ",
        study_path().display(),
        sets.last().unwrap()
    );
    assert!(message.starts_with(&prefix), "{message}");
    message
}

#[test]
fn bad_overrides_name_the_set_key() {
    let message = override_error(&["planner.global_nodez=400"], "planner.global_nodez");
    assert!(message.contains("unknown field"), "{message}");
    let message = override_error(&["planner.global_nodes=abc"], "planner.global_nodes");
    assert!(message.contains("invalid type"), "{message}");
    let message = override_error(&["study.seed=-1"], "study.seed");
    assert!(message.contains("invalid value"), "{message}");
    let message = override_error(&["observation.j_variant=author"], "observation.j_variant");
    assert!(message.contains("unknown variant"), "{message}");
    // Out of the domain: the scenario's checks and a section's own.
    override_error(&["study.count=0"], "study.count");
    override_error(&["max_iterations=0"], "max_iterations");
    override_error(&["camera.fx=-1"], "camera.fx");
    let message = override_error(&["belief.particles=0"], "belief");
    assert!(message.contains("particles"), "{message}");
    // Only the override at fault is named.
    override_error(
        &["seed=3", "planner.global_nodes=abc"],
        "planner.global_nodes",
    );
    // Inside an array of tables, or inside a number.
    let message = override_error(&["trials.seed=1"], "trials");
    assert!(message.contains("an array, not a table"), "{message}");
    let message = override_error(&["seed.x=1"], "seed");
    assert!(message.contains("not a table"), "{message}");
    override_error(&["extends=other.toml"], "extends");
}

#[test]
fn an_overridden_path_is_relative_to_the_scenario_file() {
    // The study file's robot.urdf comes from its base, relative to the
    // base; an override is relative to the study file (here the same
    // directory).
    let scenario = load_study(&["robot.urdf=robots/justin.urdf"]).unwrap();
    assert_eq!(
        scenario.robot.urdf,
        scenarios_dir().join("robots/justin.urdf")
    );
    let message = override_error(&["object.mesh=objects/no_such.obj"], "object.mesh");
    assert!(
        message.contains(
            &scenarios_dir()
                .join("objects/no_such.obj")
                .display()
                .to_string()
        ),
        "{message}"
    );

    let dir = test_dir("override_path");
    let file = write(&dir.join("child.toml"), &extending_reference(""));
    let err = Scenario::load_with_overrides(&file, &overrides(&["robot.urdf=robots/justin.urdf"]))
        .unwrap_err();
    assert!(
        matches!(&err, ScenarioError::Override { field, message, .. }
            if field == "robot.urdf" && message.contains(&dir.join("robots/justin.urdf").display().to_string())),
        "{err}"
    );
}

#[test]
fn extends_merges_tables_and_replaces_arrays() {
    let dir = test_dir("extends_merge");
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    write(
        &dir.join("mid.toml"),
        &extending_reference("max_iterations = 3\n[camera]\nfx = 600.0\n"),
    );
    let child = write(
        &dir.join("sub/child.toml"),
        "extends = \"../mid.toml\"\n\
         trials = [{ linear_m = 0.01, angular = 0.0, seed = 1 }]\n\
         [camera]\nfy = 601.0\n[belief]\nparticles = 500\n",
    );
    let scenario = Scenario::load(&child).unwrap_or_else(|e| panic!("{e}"));
    let reference = Scenario::load(&scenarios_dir().join("justin_mug.toml")).unwrap();
    assert_eq!((scenario.camera.fx, scenario.camera.fy), (600.0, 601.0));
    assert_eq!(scenario.camera.cx, reference.camera.cx);
    assert_eq!(scenario.max_iterations, 3);
    assert_eq!(scenario.belief.particles, 500);
    assert_eq!(scenario.belief.hypotheses, reference.belief.hypotheses);
    assert_eq!(scenario.trials.len(), 1);
    assert_eq!(
        scenario.robot.urdf, reference.robot.urdf,
        "relative to the base"
    );
    assert_eq!(
        scenario.bases,
        [
            dir.join("sub/../mid.toml"),
            scenarios_dir().join("justin_mug.toml")
        ]
    );
    assert_eq!(scenario.source, child);
}

#[test]
fn extends_cycles_and_missing_bases_are_errors_naming_the_file() {
    let dir = test_dir("extends_errors");
    let a = write(&dir.join("a.toml"), "extends = \"b.toml\"\n");
    let b = write(&dir.join("b.toml"), "extends = \"a.toml\"\n");
    let err = Scenario::load(&a).unwrap_err();
    let ScenarioError::ExtendsCycle { path, chain } = &err else {
        panic!("{err:?}")
    };
    assert_eq!(
        (path, chain),
        (&b, &vec![a.clone(), b.clone(), dir.join("a.toml")])
    );
    assert!(err.to_string().contains("cycle"), "{err}");

    let own = write(&dir.join("own.toml"), "extends = \"own.toml\"\n");
    assert!(matches!(
        Scenario::load(&own),
        Err(ScenarioError::ExtendsCycle { .. })
    ));

    let orphan = write(
        &dir.join("orphan.toml"),
        "extends = \"no_such_base.toml\"\n",
    );
    let err = Scenario::load(&orphan).unwrap_err();
    assert!(matches!(err, ScenarioError::MissingBase { .. }), "{err:?}");
    let message = err.to_string();
    assert!(
        message.contains("orphan.toml") && message.contains("no_such_base.toml"),
        "{message}"
    );

    let typed = write(&dir.join("typed.toml"), "extends = 3\n");
    let err = Scenario::load(&typed).unwrap_err();
    assert!(
        matches!(&err, ScenarioError::Invalid { field, .. } if field == "extends"),
        "{err}"
    );
}

#[test]
fn errors_in_a_composed_scenario_name_the_file_that_wrote_the_field() {
    let dir = test_dir("extends_blame");
    // In the extending file: its line.
    let text = extending_reference("[camera]\nfx = 600.0\nfocal = 1.0\n");
    let child = write(&dir.join("child.toml"), &text);
    let err = Scenario::load(&child).unwrap_err();
    let ScenarioError::Parse {
        path, line, field, ..
    } = &err
    else {
        panic!("{err:?}")
    };
    let focal_line = text.lines().position(|l| l.starts_with("focal")).unwrap() + 1;
    assert_eq!(
        (path, *line, field.as_str()),
        (&child, focal_line, "camera.focal")
    );

    // In the base: the base's line.
    let base_text = reference_text()
        .replace(
            "robots/justin.urdf",
            &scenarios_dir()
                .join("robots/justin.urdf")
                .display()
                .to_string(),
        )
        .replace(
            "objects/mug.obj",
            &scenarios_dir()
                .join("objects/mug.obj")
                .display()
                .to_string(),
        )
        .replace("fx = 570.3", "fx = \"wide\"");
    let base = write(&dir.join("base.toml"), &base_text);
    let child = write(
        &dir.join("child2.toml"),
        "extends = \"base.toml\"\nmax_iterations = 4\n",
    );
    let err = Scenario::load(&child).unwrap_err();
    let ScenarioError::Parse {
        path, line, field, ..
    } = &err
    else {
        panic!("{err:?}")
    };
    let fx_line = base_text
        .lines()
        .position(|l| l.starts_with("fx ="))
        .unwrap()
        + 1;
    assert_eq!((path, *line, field.as_str()), (&base, fx_line, "camera.fx"));

    // A domain error the extending file makes.
    let child = write(
        &dir.join("child3.toml"),
        &extending_reference("max_iterations = 0\n"),
    );
    let err = Scenario::load(&child).unwrap_err();
    assert!(
        matches!(&err, ScenarioError::Invalid { path, field, .. } if *path == child && field == "max_iterations"),
        "{err}"
    );
}
