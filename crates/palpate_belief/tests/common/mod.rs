//! Shared fixture of the integration tests: a cylinder object (mug-sized)
//! and a one-finger robot whose fingertip box moves on three prismatic
//! joints, so that a configuration is simply the box centre `[x, y, z]`.

#![allow(dead_code, reason = "each test binary uses part of the fixture")]

pub mod justin;

use std::path::Path;
use std::sync::{Arc, LazyLock};

use palpate_belief::{BeliefParams, ObservedRobot};
use palpate_geometry::math::{Pose, pose_from_xyz_rpy};
use palpate_geometry::object_model::{ObjectModel, SdfOptions, primitives};
use palpate_kinematics::{ChainId, ChainRole, ChainSpec, Model, RobotParts};
use palpate_observation::{ContactModel, ObservationParams};

/// Radius and height of the cylinder object (m), axis along its z.
pub const RADIUS: f64 = 0.04;
/// Height of the cylinder (m), centred on its origin.
pub const HEIGHT: f64 = 0.10;
/// Half edge of the fingertip box (m); the pad is on its +x face.
pub const HALF_BOX: f64 = 0.01;

const URDF: &str = r#"<robot name="finger">
  <link name="base_link"/>
  <link name="index_slider_x"/>
  <link name="index_slider_y"/>
  <link name="index_link_1">
    <collision><geometry><box size="0.02 0.02 0.02"/></geometry></collision>
  </link>
  <link name="index_tip"/>
  <joint name="index_joint_x" type="prismatic">
    <parent link="base_link"/><child link="index_slider_x"/>
    <axis xyz="1 0 0"/><limit lower="-2" upper="2" effort="10" velocity="1"/>
  </joint>
  <joint name="index_joint_y" type="prismatic">
    <parent link="index_slider_x"/><child link="index_slider_y"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="10" velocity="1"/>
  </joint>
  <joint name="index_joint_z" type="prismatic">
    <parent link="index_slider_y"/><child link="index_link_1"/>
    <axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="10" velocity="1"/>
  </joint>
  <joint name="index_tip_joint" type="fixed">
    <parent link="index_link_1"/><child link="index_tip"/>
    <origin xyz="0.01 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
</robot>"#;

/// The finger's one chain, `index`, as contacts name it.
pub const INDEX: ChainId = ChainId(0);

/// The object, the robot and the contact model of the tests.
pub struct Fixture {
    /// The contact model (holds the object).
    pub contact_model: ContactModel,
    /// The one-finger robot.
    pub robot: ObservedRobot,
}

/// The fixture, built once per test binary.
pub fn fixture() -> &'static Fixture {
    static FIXTURE: LazyLock<Fixture> = LazyLock::new(build);
    &FIXTURE
}

/// Builds the fixture (a coarse 4 mm grid keeps the tests fast).
fn build() -> Fixture {
    let mesh = primitives::cylinder(RADIUS, HEIGHT, 48);
    let options = SdfOptions {
        cell_size_m: 0.004,
        ..SdfOptions::default()
    };
    let object = ObjectModel::from_mesh(mesh, Path::new("<cylinder>"), &options).unwrap();
    let mut observation = ObservationParams::default();
    // The authors' normaliser: with it `1 - h` is the nearly flat "nothing
    // within reach" likelihood of Section IV-D (with eta = 1 it would say
    // that a surface 5 cm away is sensed 95 % of the time; see
    // docs/belief.md#the-1---h-terms-and-eta).
    observation.eta = observation.authors_eta();
    let contact_model = ContactModel::new(Arc::new(object), observation).unwrap();
    let model = Arc::new(Model::from_urdf_str(URDF, None).unwrap());
    let index = ChainSpec {
        name: "index".into(),
        base: "base_link".into(),
        tip: "index_tip".into(),
        role: ChainRole::Finger,
        pad: Some("index_tip".into()),
        guarded: true,
        contact: true,
    };
    let parts = Arc::new(RobotParts::resolve(&model, "base_link", &[index]).unwrap());
    let robot =
        ObservedRobot::new(model, parts, BeliefParams::default().link_sample_spacing_m).unwrap();
    Fixture {
        contact_model,
        robot,
    }
}

/// An object pose with its axis vertical, at `xyz`, turned by `yaw`.
pub fn object_at(xyz: [f64; 3], yaw: f64) -> Pose {
    pose_from_xyz_rpy(xyz, [0.0, 0.0, yaw])
}

/// Box-centre configurations from `from` to `to`, `steps + 1` of them.
pub fn straight(from: [f64; 3], to: [f64; 3], steps: usize) -> Vec<Vec<f64>> {
    (0..=steps)
        .map(|i| {
            let t = i as f64 / steps as f64;
            (0..3).map(|a| from[a] + t * (to[a] - from[a])).collect()
        })
        .collect()
}

/// Parameters that never resample, so that tests can read the weights the
/// evidence produced.
pub fn no_resampling() -> BeliefParams {
    BeliefParams {
        resample_ess_fraction: 0.0,
        ..BeliefParams::default()
    }
}
