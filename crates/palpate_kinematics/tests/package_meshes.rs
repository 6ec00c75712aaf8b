//! `package://` collision meshes through a [`PackagePath`]: a fake ROS
//! package in a temporary directory (a `package.xml` and the fixture cube
//! under `meshes/`), found directly on the path and nested in a workspace's
//! `src/`; an unresolved URI is an error of `link_collision` naming the
//! URI, the link and every directory searched.

mod common;

use std::path::{Path, PathBuf};

use palpate_kinematics::{CollisionGeometry, KinematicsError, Model, PackagePath};

/// A fresh directory for one test (nextest runs each test in its own
/// process, in parallel: the process id keeps them apart).
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "palpate_kinematics_pkg_{name}_{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The package `name` under `parent`, with the fixture's unit cube as
/// `meshes/cube.obj`; returns the package directory.
fn fake_package(parent: &Path, name: &str) -> PathBuf {
    let dir = parent.join(name);
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    std::fs::write(
        dir.join("package.xml"),
        format!("<package format=\"3\"><name>{name}</name></package>\n"),
    )
    .unwrap();
    std::fs::copy(
        common::fixture("meshes/unit_cube.obj"),
        dir.join("meshes/cube.obj"),
    )
    .unwrap();
    dir
}

/// A one-link robot whose collision is `package://{package}/meshes/cube.obj`
/// scaled by 0.1.
fn urdf(package: &str) -> String {
    format!(
        r#"<robot name="r"><link name="base"><collision><geometry>
             <mesh filename="package://{package}/meshes/cube.obj" scale="0.1 0.1 0.1"/>
           </geometry></collision></link></robot>"#
    )
}

/// The one collision shape of the root link: its mesh file and vertex count.
fn mesh_of(model: &Model) -> Result<(PathBuf, usize), KinematicsError> {
    let shapes = model.link_collision(model.root_link())?;
    assert_eq!(shapes.len(), 1);
    match &shapes[0].geometry {
        CollisionGeometry::Mesh { file, mesh, scale } => {
            assert_eq!(scale.x, 0.1);
            // The scale is applied: the unit cube's corners at +-0.05.
            assert!(
                mesh.vertices
                    .iter()
                    .all(|v| (v.x.abs() - 0.05).abs() < 1e-12)
            );
            Ok((file.clone(), mesh.vertices.len()))
        }
        other => panic!("not a mesh: {other:?}"),
    }
}

#[test]
fn a_package_mesh_loads_through_the_package_path() {
    let root = scratch("direct");
    let pkg = fake_package(&root, "fake_description");
    let packages = PackagePath::with_dirs([&root]);
    let model =
        Model::from_urdf_str_with_packages(&urdf("fake_description"), None, &packages).unwrap();
    assert_eq!(model.package_path(), &packages);
    let (file, vertices) = mesh_of(&model).unwrap();
    assert_eq!(file, pkg.join("meshes/cube.obj"));
    assert_eq!(vertices, 8);

    // From a file too: the URDF's own directory plays no part.
    let urdf_file = scratch("direct_file").join("robot.urdf");
    std::fs::write(&urdf_file, urdf("fake_description")).unwrap();
    let model = Model::from_urdf_path_with_packages(&urdf_file, &packages).unwrap();
    assert_eq!(mesh_of(&model).unwrap().0, pkg.join("meshes/cube.obj"));
}

#[test]
fn a_package_nested_in_a_workspace_loads_from_the_workspace_root() {
    let ws = scratch("workspace");
    let pkg = fake_package(&ws.join("src"), "nested_description");
    // The environment's list, given as its value (the process environment
    // is left alone).
    let packages = PackagePath::from_env_value(Some(
        format!("{}:{}", scratch("empty_entry").display(), ws.display()).as_ref(),
    ));
    let model =
        Model::from_urdf_str_with_packages(&urdf("nested_description"), None, &packages).unwrap();
    assert_eq!(mesh_of(&model).unwrap().0, pkg.join("meshes/cube.obj"));
}

#[test]
fn an_unresolved_package_mesh_names_the_uri_and_the_directories_searched() {
    let (a, b) = (scratch("searched_a"), scratch("searched_b"));
    let packages = PackagePath::with_dirs([&a, &b]);
    let model = Model::from_urdf_str_with_packages(&urdf("absent_pkg"), None, &packages).unwrap();
    // Kinematics does not need the mesh: the model loads.
    assert_eq!(model.link_count(), 1);
    let err = mesh_of(&model).unwrap_err();
    assert!(matches!(err, KinematicsError::Mesh { .. }), "{err:?}");
    let text = err.to_string();
    for needle in [
        "package://absent_pkg/meshes/cube.obj".to_owned(),
        "`base`".to_owned(),
        "`absent_pkg`".to_owned(),
        a.display().to_string(),
        b.display().to_string(),
    ] {
        assert!(text.contains(&needle), "{needle} not in: {text}");
    }
    // Cached: the same error again, not a panic or a second search.
    assert_eq!(mesh_of(&model).unwrap_err(), err);

    // Without a package path (the old constructors) the error says so.
    let model = Model::from_urdf_str(&urdf("absent_pkg"), None).unwrap();
    assert!(model.package_path().is_empty());
    let text = mesh_of(&model).unwrap_err().to_string();
    assert!(
        text.contains("package://absent_pkg/meshes/cube.obj") && text.contains("empty"),
        "{text}"
    );
}
