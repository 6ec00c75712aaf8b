//! One physics step of the 21-DoF robot next to the mug (or a cube until the
//! mug mesh exists), holding a configuration: the cost of one control period.

use std::path::Path;
use std::sync::Arc;

use criterion::{Criterion, criterion_group, criterion_main};
use palpate_geometry::math::{Pose, Vector3, pose_from_xyz_rpy};
use palpate_geometry::mesh::TriangleMesh;
use palpate_kinematics::Model;
use palpate_testbed::{TableBox, Testbed, TestbedParams, TestbedSetup};

fn bench_step(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let urdf = root.join("scenarios/robots/justin.urdf");
    let mug = TriangleMesh::load(&root.join("scenarios/objects/mug.obj")).expect("mug mesh");
    let params = TestbedParams::default();
    let dt = params.time_step_secs;
    let mut testbed = Testbed::new(TestbedSetup {
        model: Arc::new(Model::from_urdf_path(&urdf).expect("robot")),
        urdf_path: urdf,
        world_from_base: Pose::identity(),
        object_mesh: mug,
        world_from_object_true: pose_from_xyz_rpy([0.7, -0.3, 0.75], [0.0; 3]),
        table: TableBox {
            world_from_table: pose_from_xyz_rpy([0.8, -0.3, 0.7], [0.0; 3]),
            half_extents: Vector3::new(0.4, 0.6, 0.05),
        },
        params,
    })
    .expect("testbed");
    c.bench_function(&format!("step_21dof_mug_dt_{dt}"), |b| {
        b.iter(|| testbed.external_joint_torques())
    });
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
