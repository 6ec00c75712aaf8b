//! The bodies of palpate's fuzz targets: one function per loader of user
//! input, each taking arbitrary bytes and returning normally whatever they
//! hold. A panic, an abort or a hang in one of them is a bug: bad input must
//! be an error naming the file and the field (ARCHITECTURE.md, invariant 5).
//!
//! `fuzz/` (cargo-fuzz, nightly) wraps each in a libFuzzer target; the tests
//! of this crate replay the committed corpora (`fuzz/corpus/<target>/`) and
//! every crash found so far on the stable toolchain, so CI runs them in
//! seconds. `docs/fuzzing.md` says how to run the fuzzers.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use palpate_geometry::mesh::{MeshFormat, TriangleMesh};
use palpate_geometry::point_cloud::PointCloud;
use palpate_kinematics::Model;

/// A fuzz target: its name (the folder of its corpus) and its body.
pub type Target = (&'static str, fn(&[u8]));

/// Every target, by the name of its corpus folder and cargo-fuzz binary.
pub const TARGETS: [Target; 7] = [
    ("scenario", scenario),
    ("urdf", urdf),
    ("obj", obj),
    ("stl", stl),
    ("ply", ply),
    ("fk_json", fk_json),
    ("quality_json", quality_json),
];

/// The repository's root (the scenarios and the corpora live there).
#[must_use]
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A scenario file's text, loaded as if it were `scenarios/justin_mug.toml`
/// (so that its relative paths reach the real robot and mug and the value
/// checks past the file checks are exercised), then put through the checks
/// `palpate check` runs before it loads the robot.
pub fn scenario(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = repo_root().join("scenarios/justin_mug.toml");
    let _ = palpate::scenario::Scenario::from_toml_str(text, &path);
}

/// A URDF document, then the forward kinematics of its zero configuration.
pub fn urdf(data: &[u8]) {
    let Ok(xml) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(model) = Model::from_urdf_str(xml, None) {
        let mut scratch = model.new_scratch();
        let _ = model.forward_kinematics(&vec![0.0; model.dof()], &mut scratch);
    }
}

/// A Wavefront OBJ mesh.
pub fn obj(data: &[u8]) {
    let _ = TriangleMesh::from_bytes(data, MeshFormat::Obj, Path::new("fuzz.obj"));
}

/// An STL mesh (ASCII or binary).
pub fn stl(data: &[u8]) {
    let _ = TriangleMesh::from_bytes(data, MeshFormat::Stl, Path::new("fuzz.stl"));
}

/// A PLY point cloud (ASCII or binary).
pub fn ply(data: &[u8]) {
    let _ = PointCloud::from_ply_bytes(data, Path::new("fuzz.ply"));
}

/// The joints file of `palpate fk`, on the reference robot.
pub fn fk_json(data: &[u8]) {
    static MODEL: OnceLock<Model> = OnceLock::new();
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let model = MODEL.get_or_init(|| {
        Model::from_urdf_path(&repo_root().join("scenarios/robots/justin.urdf"))
            .expect("the reference robot loads")
    });
    let _ = palpate_cli::fk::fk_json(model, text);
}

/// The request of `palpate quality`.
pub fn quality_json(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let _ = palpate_grasp::json::evaluate_json(text);
}
