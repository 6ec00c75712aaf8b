//! Helpers shared by the integration tests: fixture paths and loading.

#![allow(dead_code, reason = "each test binary uses a different subset")]

use std::path::PathBuf;

use palpate_kinematics::Model;

/// Path of a file in `tests/fixtures`.
pub fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

/// Loads a fixture URDF.
pub fn load(name: &str) -> Model {
    Model::from_urdf_path(&fixture(name)).expect("fixture loads")
}

/// The fixture URDFs with every joint type among them.
pub const FIXTURES: [&str; 3] = ["panda_like.urdf", "ur5_like.urdf", "tree_hand.urdf"];
