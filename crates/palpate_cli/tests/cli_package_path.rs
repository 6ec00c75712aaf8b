//! `--package-path` as a user runs it: the shipped Justin URDF (primitives
//! only) given one extra collision mesh through `package://`, in a fake ROS
//! workspace (`ws/src/NAME/package.xml`), under a scenario that extends the
//! shipped one with nothing but that URDF. `palpate check` passes with the
//! workspace on `--package-path` or on `ROS_PACKAGE_PATH`; without it, the
//! problem names the URI and the directories searched (`check` reports a
//! mesh that does not load as a problem, exit 1); a trial refuses the
//! scenario before running (exit 2).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The package the test URDF names.
const PACKAGE: &str = "palpate_pkg_test_description";
/// The URI of its mesh.
const URI: &str = "package://palpate_pkg_test_description/meshes/block.obj";

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `palpate ARGS` from the workspace root, with `ros_package_path` as the
/// child's `ROS_PACKAGE_PATH` (`None`: unset, whatever the test's own
/// environment holds).
fn palpate(args: &[&str], ros_package_path: Option<&str>) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_palpate"));
    command.args(args).current_dir(workspace());
    match ros_package_path {
        Some(value) => command.env("ROS_PACKAGE_PATH", value),
        None => command.env_remove("ROS_PACKAGE_PATH"),
    };
    command.output().expect("palpate runs")
}

fn test_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("palpate_cli_pkg_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    dir
}

/// A closed cube `size` on a side centred on the origin, faces
/// counter-clockwise seen from outside, as OBJ.
fn cube_obj(size: f64) -> String {
    let h = size / 2.0;
    let mut obj = String::from("# a test block\n");
    for [x, y, z] in [
        [-h, -h, -h],
        [h, -h, -h],
        [h, h, -h],
        [-h, h, -h],
        [-h, -h, h],
        [h, -h, h],
        [h, h, h],
        [-h, h, h],
    ] {
        obj.push_str(&format!("v {x} {y} {z}\n"));
    }
    for [a, b, c] in [
        [1, 3, 2],
        [1, 4, 3],
        [5, 6, 7],
        [5, 7, 8],
        [1, 2, 6],
        [1, 6, 5],
        [2, 3, 7],
        [2, 7, 6],
        [3, 4, 8],
        [3, 8, 7],
        [4, 1, 5],
        [4, 5, 8],
    ] {
        obj.push_str(&format!("f {a} {b} {c}\n"));
    }
    obj
}

/// Under `dir`: the workspace `ws/src/PACKAGE` holding the block mesh, the
/// URDF `robot/justin_pkg.urdf` and the scenario `pkg.toml`; returns the
/// workspace root and the scenario.
fn setup(dir: &Path) -> (PathBuf, PathBuf) {
    let ws = dir.join("ws");
    let package = ws.join("src").join(PACKAGE);
    std::fs::create_dir_all(package.join("meshes")).expect("created");
    std::fs::write(
        package.join("package.xml"),
        format!("<package format=\"3\"><name>{PACKAGE}</name></package>\n"),
    )
    .expect("written");
    std::fs::write(package.join("meshes/block.obj"), cube_obj(0.1)).expect("written");

    // The block sits inside the base's 0.6 x 0.6 x 0.7 m box (centred at
    // z = 0.35): every clearance `check` measures stays the shipped one.
    let shipped =
        std::fs::read_to_string(workspace().join("scenarios/robots/justin.urdf")).expect("read");
    let base = shipped.find("<link name=\"base_link\">").expect("a base");
    let end = base + shipped[base..].find("</collision>").expect("a collision");
    assert!(
        shipped[base..end].contains("<box size=\"0.6 0.6 0.7\"/>"),
        "the base's box changed: the block may no longer be inside it"
    );
    let block = format!(
        "</collision>\n    <collision>\n      <origin xyz=\"0 0 0.35\" rpy=\"0 0 0\"/>\n      \
         <geometry><mesh filename=\"{URI}\"/></geometry>\n    </collision>"
    );
    let urdf = format!(
        "{}{block}{}",
        &shipped[..end],
        &shipped[end + "</collision>".len()..]
    );
    let robot = dir.join("robot");
    std::fs::create_dir_all(&robot).expect("created");
    std::fs::write(robot.join("justin_pkg.urdf"), urdf).expect("written");

    let scenario = dir.join("pkg.toml");
    std::fs::write(
        &scenario,
        format!(
            "extends = \"{}\"\n\n[robot]\nurdf = \"robot/justin_pkg.urdf\"\n",
            workspace().join("scenarios/justin_mug.toml").display()
        ),
    )
    .expect("written");
    (ws, scenario)
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn package_meshes_resolve_through_the_package_path() {
    let dir = test_dir("check");
    let (ws, scenario) = setup(&dir);
    let scenario = scenario.display().to_string();
    let elsewhere = dir.join("elsewhere");
    std::fs::create_dir_all(&elsewhere).expect("created");
    // Colon-separated, a directory without the package first.
    let list = format!("{}:{}", elsewhere.display(), ws.display());

    let out = palpate(&["check", "--package-path", &list, &scenario], None);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{stdout}{}", text(&out.stderr));
    assert!(
        stdout.contains("ok: the grasp is real and reachable"),
        "{stdout}"
    );

    // Not found: the problem names the URI and every directory searched.
    let out = palpate(
        &[
            "check",
            "--package-path",
            &elsewhere.display().to_string(),
            &scenario,
        ],
        Some("/nonexistent/ros/share"),
    );
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}{}", text(&out.stderr));
    assert!(stdout.contains("ok: robot justin loads"), "{stdout}");
    for needle in [
        URI.to_owned(),
        elsewhere.display().to_string(),
        "/nonexistent/ros/share".to_owned(),
    ] {
        assert!(
            stdout.contains("problem:") && stdout.contains(&needle),
            "{needle} not in: {stdout}"
        );
    }

    // No search path at all: the same problem, saying the path is empty.
    let out = palpate(&["check", &scenario], None);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(
        stdout.contains(URI) && stdout.contains("package path is empty"),
        "{stdout}"
    );

    // A trial cannot run on it: refused before any trial starts.
    let out = palpate(&["trial", "--scenario", &scenario, "1"], None);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains(URI), "{stderr}");
    std::fs::remove_dir_all(&dir).expect("cleaned up");
}

#[test]
fn ros_package_path_alone_finds_the_package() {
    let dir = test_dir("env");
    let (ws, scenario) = setup(&dir);
    let out = palpate(
        &["check", &scenario.display().to_string()],
        Some(&format!("/nonexistent/ros/share:{}", ws.display())),
    );
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{stdout}{}", text(&out.stderr));
    assert!(
        stdout.contains("ok: the grasp is real and reachable"),
        "{stdout}"
    );
    std::fs::remove_dir_all(&dir).expect("cleaned up");
}
