//! One physics step (one control period, 4 ms by default) of the 21-DoF robot beside the
//! mug: holding the pre-grasp in free space, and holding a closed grasp with
//! the four fingertips on the mug's triangle mesh. The real-time factor is
//! `time_step_secs / median`.

use std::path::Path;
use std::sync::Arc;

use criterion::{Criterion, criterion_group, criterion_main};
use palpate_geometry::math::{Pose, Vector3, pose_from_xyz_rpy};
use palpate_geometry::mesh::TriangleMesh;
use palpate_kinematics::{ChainSpec, Model, RobotParts};
use palpate_testbed::{TableBox, Testbed, TestbedParams, TestbedSetup};

/// A pose written `{ xyz = [..], rpy = [..] }` in the scenario file.
fn pose_of(table: &toml::Value) -> Pose {
    let v = |k: &str| -> [f64; 3] {
        let a = table[k].as_array().expect("xyz/rpy");
        [0, 1, 2].map(|i| a[i].as_float().expect("number"))
    };
    pose_from_xyz_rpy(v("xyz"), v("rpy"))
}

fn testbed() -> (Testbed, Vec<f64>, Vec<(usize, f64)>) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let urdf = root.join("scenarios/robots/justin.urdf");
    let model = Arc::new(Model::from_urdf_path(&urdf).expect("robot"));
    // The scenario's start configuration with the pre-grasp fingers, and its grasp.
    let text = std::fs::read_to_string(root.join("scenarios/justin_mug.toml")).expect("scenario");
    let doc: toml::Value = toml::from_str(&text).expect("scenario TOML");
    let mut q = vec![0.0; model.dof()];
    for section in [&doc["robot"]["start"], &doc["grasp"]["pregrasp"]] {
        for (name, value) in section.as_table().expect("joint table") {
            q[model.joint_index(name).expect("joint")] = value.as_float().expect("number");
        }
    }
    let grasp = doc["grasp"]["grasp"]
        .as_table()
        .expect("grasp joints")
        .iter()
        .map(|(name, value)| {
            (
                model.joint_index(name).expect("joint"),
                value.as_float().expect("number"),
            )
        })
        .collect();
    // The mug where the grasp expects it relative to the palm.
    let object_from_palm = pose_of(&doc["grasp"]["object_from_palm"]);
    let mut scratch = model.new_scratch();
    model.forward_kinematics(&q, &mut scratch).expect("fk");
    let world_from_palm = *scratch.world_from_link(model.link_index("palm").expect("palm"));
    let world_from_object = world_from_palm * object_from_palm.inverse();
    let mug = TriangleMesh::load(&root.join("scenarios/objects/mug.obj")).expect("mug mesh");
    let top = world_from_object.translation.z;
    let chains: Vec<ChainSpec> = doc["robot"]["chains"]
        .clone()
        .try_into()
        .expect("the scenario's chains");
    let palm = doc["robot"]["palm"].as_str().expect("the scenario's palm");
    let parts = Arc::new(RobotParts::resolve(&model, palm, &chains).expect("parts"));
    let mut testbed = Testbed::new(TestbedSetup {
        model,
        parts,
        world_from_base: Pose::identity(),
        object_mesh: mug,
        world_from_object_true: world_from_object,
        table: TableBox {
            world_from_table: pose_from_xyz_rpy(
                [
                    world_from_object.translation.x,
                    world_from_object.translation.y,
                    top - 0.05,
                ],
                [0.0; 3],
            ),
            half_extents: Vector3::new(0.3, 0.3, 0.05),
        },
        params: TestbedParams::default(),
    })
    .expect("testbed");
    testbed.set_configuration(&q).expect("pre-grasp");
    (testbed, q, grasp)
}

fn bench_step(c: &mut Criterion) {
    let dt = TestbedParams::default().time_step_secs;
    let (mut free, _, _) = testbed();
    c.bench_function(&format!("step_free_21dof_mug_dt_{dt}"), |b| {
        b.iter(|| free.external_joint_torques())
    });
    let (mut grasping, _, grasp) = testbed();
    let report = grasping.close_hand(&grasp).expect("grasp");
    assert!(report.contacts.len() >= 3, "the bench grasps the mug");
    c.bench_function(&format!("step_grasping_21dof_mug_dt_{dt}"), |b| {
        b.iter(|| grasping.external_joint_torques())
    });
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
