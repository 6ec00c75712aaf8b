//! The Justin scenario as the reach tests and benches use it: robot, table,
//! mug, start configuration and pre-grasp read from
//! `scenarios/justin_mug.toml`, and a hand-built belief with spread.

#![allow(dead_code)] // Shared by several test and bench targets; each uses a part.

use palpate_geometry::math::{Pose, Vector3, pose_from_xyz_rpy};
use palpate_geometry::object_model::{ObjectModel, SdfOptions};
use palpate_geometry::rng::seeded_rng;
use palpate_kinematics::{ChainSpec, Model, RobotParts};
use palpate_observation::{ContactModel, ObservationParams, Sensor, SensorLinks};
use palpate_planner::reach::{
    Environment, HandGoal, InformationGain, ReachOutcome, ReachPlan, ReachPlanner, ReachQuery,
};
use std::path::PathBuf;
use std::sync::Arc;

/// Everything a reach query on the Justin scenario needs.
pub struct Justin {
    pub model: Arc<Model>,
    pub parts: RobotParts,
    pub environment: Environment,
    pub start: Vec<f64>,
    pub object_from_palm: Pose,
    pub pregrasp: Vec<(usize, f64)>,
    pub information: InformationGain,
}

fn scenarios() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

fn pose(value: &toml::Value) -> Pose {
    let triple = |key: &str| -> [f64; 3] {
        let a = value[key]
            .as_array()
            .unwrap_or_else(|| panic!("pose field {key}"));
        [0, 1, 2].map(|i| {
            a[i].as_float()
                .or(a[i].as_integer().map(|v| v as f64))
                .unwrap()
        })
    };
    pose_from_xyz_rpy(triple("xyz"), triple("rpy"))
}

fn joints(model: &Model, table: &toml::Value) -> Vec<(usize, f64)> {
    table
        .as_table()
        .unwrap()
        .iter()
        .map(|(name, v)| {
            let i = model
                .joint_index(name)
                .unwrap_or_else(|| panic!("joint {name}"));
            (i, v.as_float().unwrap())
        })
        .collect()
}

/// Loads the scenario. `cell_size_m` sets the object's signed-distance grid
/// (tests use a coarser grid than the default 2 mm to build faster).
pub fn justin(cell_size_m: f64) -> Justin {
    let dir = scenarios();
    let text = std::fs::read_to_string(dir.join("justin_mug.toml")).unwrap();
    let scenario: toml::Value = toml::from_str(&text).unwrap();
    let model = Arc::new(Model::from_urdf_path(&dir.join("robots/justin.urdf")).unwrap());
    let chains: Vec<ChainSpec> = scenario["robot"]["chains"].clone().try_into().unwrap();
    let palm = scenario["robot"]["palm"].as_str().unwrap();
    let parts = RobotParts::resolve(&model, palm, &chains).unwrap();
    let mut start = vec![0.0; model.dof()];
    for (i, v) in joints(&model, &scenario["robot"]["start"]) {
        start[i] = v;
    }
    let options = SdfOptions {
        cell_size_m,
        ..SdfOptions::default()
    };
    let object = Arc::new(ObjectModel::load(&dir.join("objects/mug.obj"), &options).unwrap());
    let table = &scenario["table"];
    let vec3 = |v: &toml::Value| {
        let a = v.as_array().unwrap();
        Vector3::new(
            a[0].as_float().unwrap(),
            a[1].as_float().unwrap(),
            a[2].as_float().unwrap(),
        )
    };
    let environment = Environment {
        world_from_table: Pose::from_parts(vec3(&table["centre"]).into(), Default::default()),
        table_half_extents: vec3(&table["half_extents"]),
        object: object.clone(),
        world_from_object: pose(&scenario["object"]["world_from_object"]),
    };
    let contact_model = ContactModel::new(object, ObservationParams::default()).unwrap();
    let sensors = SensorLinks::resolve(&model, &Sensor::pads(&model, &parts)).unwrap();
    Justin {
        start,
        object_from_palm: pose(&scenario["grasp"]["object_from_palm"]),
        pregrasp: joints(&model, &scenario["grasp"]["pregrasp"]),
        information: InformationGain {
            contact_model,
            sensors,
        },
        environment,
        model,
        parts,
    }
}

/// A belief with spread, built by hand: p1 the nominal pose, then four poses
/// 4-5 cm away on the table plane, each turned about the vertical.
pub fn spread_hypotheses(nominal: &Pose) -> Vec<Pose> {
    let offsets = [
        ([0.0, 0.0], 0.0),
        ([0.045, 0.02], 0.3),
        ([-0.04, 0.03], -0.25),
        ([0.02, -0.045], 0.4),
        ([-0.03, -0.04], -0.35),
    ];
    offsets
        .iter()
        .map(|&([dx, dy], yaw)| {
            let shift = pose_from_xyz_rpy([dx, dy, 0.0], [0.0, 0.0, 0.0]);
            let turn = pose_from_xyz_rpy([0.0; 3], [0.0, 0.0, yaw]);
            shift * nominal * turn
        })
        .collect()
}

/// The diagonal covariance of `poses` (translation and rotation vector
/// relative to the first, world axes).
pub fn covariance(poses: &[Pose]) -> [f64; 6] {
    let p1 = poses[0];
    let vectors: Vec<[f64; 6]> = poses
        .iter()
        .map(|p| {
            let t = p.translation.vector - p1.translation.vector;
            let r = (p.rotation * p1.rotation.inverse()).scaled_axis();
            [t.x, t.y, t.z, r.x, r.y, r.z]
        })
        .collect();
    let n = vectors.len() as f64;
    std::array::from_fn(|k| {
        let mean = vectors.iter().map(|v| v[k]).sum::<f64>() / n;
        vectors.iter().map(|v| (v[k] - mean).powi(2)).sum::<f64>() / n
    })
}

/// The reach query of the scenario for `hypotheses` (p1 first), plain or
/// with information gain.
pub fn query(justin: &Justin, hypotheses: Vec<Pose>, information_gain: bool) -> ReachQuery {
    ReachQuery {
        start: justin.start.clone(),
        world_from_palm_goal: hypotheses[0] * justin.object_from_palm,
        pregrasp: HandGoal::Joints(justin.pregrasp.clone()),
        covariance_diagonal: covariance(&hypotheses),
        hypotheses,
        information_gain: information_gain.then(|| justin.information.clone()),
        touch_risk: None,
    }
}

/// The plan `planner` makes for `query` in `environment` from `seed`;
/// panics (the test fails) when it answers anything but a plan.
pub fn planned(
    planner: &mut ReachPlanner,
    query: &ReachQuery,
    environment: &Environment,
    seed: u64,
) -> ReachPlan {
    match planner
        .plan(query, environment, &mut seeded_rng(seed))
        .unwrap()
    {
        ReachOutcome::Planned(plan) => *plan,
        other => panic!("no plan: {other:?}"),
    }
}
