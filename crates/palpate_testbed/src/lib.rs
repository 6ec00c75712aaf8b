//! The physics testbed (rapier): executes trajectories with per-joint torque contact sensing, a depth camera, grasp execution.

mod camera;
mod error;
mod grasp;
mod params;
mod robot;
mod robot_spec;
mod sensing;
mod testbed;

pub use camera::{CameraParams, Capture, DepthNoise};
pub use error::TestbedError;
pub use grasp::{GraspContact, GraspOutcome, GraspReport};
pub use palpate_grasp::GraspQuality;
pub use params::{ObjectMode, PdGains, RobotGravity, TestbedParams};
pub use sensing::SensedContact;
pub use testbed::{ExecutionReport, TableBox, Testbed, TestbedSetup};
