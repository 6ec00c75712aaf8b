//! Fixtures shared by the integration tests: the Justin-like robot, a cube
//! object, a far-away table.

#![allow(dead_code)] // Each test file uses its own subset of the fixtures.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use palpate_geometry::math::{Pose, Vector3, pose_from_xyz_rpy};
use palpate_geometry::mesh::TriangleMesh;
use palpate_kinematics::Model;
use palpate_testbed::{TableBox, Testbed, TestbedParams, TestbedSetup};

/// The scenario robot.
pub fn justin_urdf() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/robots/justin.urdf")
}

/// A cube of half size `h` centred on its frame's origin, faces outward.
pub fn cube_mesh(h: f64) -> TriangleMesh {
    palpate_geometry::object_model::primitives::cuboid([h, h, h])
}

/// A table far below everything, out of the way.
pub fn far_table() -> TableBox {
    TableBox {
        world_from_table: pose_from_xyz_rpy([0.0, 0.0, -10.0], [0.0; 3]),
        half_extents: Vector3::new(1.0, 1.0, 0.1),
    }
}

/// A testbed of `urdf` with `object` at `world_from_object`.
pub fn setup(
    urdf: &Path,
    object: TriangleMesh,
    world_from_object: Pose,
    table: TableBox,
    params: TestbedParams,
) -> TestbedSetup {
    TestbedSetup {
        model: Arc::new(Model::from_urdf_path(urdf).expect("fixture URDF loads")),
        urdf_path: urdf.to_path_buf(),
        world_from_base: Pose::identity(),
        object_mesh: object,
        world_from_object_true: world_from_object,
        table,
        params,
    }
}

/// The Justin robot with a small glued cube at `world_from_object`.
pub fn justin_with_cube(world_from_object: Pose, half: f64) -> Testbed {
    Testbed::new(setup(
        &justin_urdf(),
        cube_mesh(half),
        world_from_object,
        far_table(),
        TestbedParams::default(),
    ))
    .expect("fixture testbed builds")
}
