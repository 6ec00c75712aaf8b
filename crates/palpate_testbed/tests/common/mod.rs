//! Fixtures shared by the integration tests: the Justin-like robot, a cube
//! object, a far-away table.

#![allow(dead_code)] // Each test file uses its own subset of the fixtures.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use palpate_geometry::math::{Pose, Vector3, pose_from_xyz_rpy};
use palpate_geometry::mesh::TriangleMesh;
use palpate_kinematics::{ChainId, ChainSpec, Model, RobotParts};
use palpate_testbed::{TableBox, Testbed, TestbedParams, TestbedSetup};

/// The parts of the one-link finger robots of these tests (`<robot
/// name="finger">`): one finger chain `index` on the base.
const FINGER_PARTS: &str = r#"
palm = "base"
[[chains]]
name = "index"
base = "base"
tip = "index_link_1"
role = "finger"
"#;

#[derive(serde::Deserialize)]
struct PartsTable {
    palm: String,
    chains: Vec<ChainSpec>,
}

/// The parts of `model`: the shipped scenario's `[robot]` parts for the
/// Justin robot, [`FINGER_PARTS`] for the test finger.
pub fn parts_of(model: &Model) -> RobotParts {
    let table: PartsTable = match model.name() {
        "justin" => {
            let path =
                Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/justin_mug.toml");
            let doc: toml::Value =
                toml::from_str(&std::fs::read_to_string(path).expect("scenario")).expect("TOML");
            doc["robot"]
                .clone()
                .try_into()
                .expect("the scenario's robot parts")
        }
        "finger" => toml::from_str(FINGER_PARTS).expect("finger parts"),
        other => panic!("no parts for the test robot `{other}`"),
    };
    RobotParts::resolve(model, &table.palm, &table.chains).expect("parts fit the robot")
}

/// The name of chain `id` of `testbed`'s robot.
pub fn chain_name(testbed: &Testbed, id: ChainId) -> &str {
    testbed.parts().name(id)
}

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
    let model = Model::from_urdf_path(urdf).expect("fixture URDF loads");
    let parts = Arc::new(parts_of(&model));
    TestbedSetup {
        model: Arc::new(model),
        parts,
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
