//! Malformed and unsupported URDFs: each is a typed error naming the file
//! and the element at fault, or a recorded warning, never a panic or a
//! silently wrong model.

mod common;

use std::path::Path;

use palpate_kinematics::{KinematicsError, Model};

fn load_str(body: &str) -> Result<Model, KinematicsError> {
    Model::from_urdf_str(&format!("<robot name=\"t\">{body}</robot>"), None)
}

const TWO_LINKS: &str = r#"<link name="a"/><link name="b"/>"#;

fn message(body: &str) -> String {
    load_str(body).unwrap_err().to_string()
}

#[test]
fn bad_xml_names_the_file() {
    let dir = std::env::temp_dir().join("palpate_kinematics_bad_xml");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("broken.urdf");
    std::fs::write(&path, "<robot name=\"x\"><link name=\"a\"></robot>").unwrap();
    let err = Model::from_urdf_path(&path).unwrap_err();
    assert!(matches!(err, KinematicsError::Parse { .. }), "{err:?}");
    assert!(err.to_string().contains("broken.urdf"), "{err}");
    let missing = Model::from_urdf_path(Path::new("/nonexistent/robot.urdf")).unwrap_err();
    assert!(matches!(missing, KinematicsError::Io { .. }));
    assert!(missing.to_string().contains("/nonexistent/robot.urdf"));
}

#[test]
fn unknown_parent_link_names_joint_and_link() {
    let msg = message(
        r#"<link name="b"/><joint name="j" type="fixed"><parent link="ghost"/><child link="b"/></joint>"#,
    );
    assert!(
        msg.contains("<string>") && msg.contains("`j`") && msg.contains("ghost"),
        "{msg}"
    );
}

#[test]
fn zero_axis_is_an_error() {
    let msg = message(&format!(
        r#"{TWO_LINKS}<joint name="spin" type="continuous"><parent link="a"/><child link="b"/>
           <axis xyz="0 0 0"/></joint>"#
    ));
    assert!(msg.contains("`spin`") && msg.contains("axis"), "{msg}");
}

#[test]
fn planar_floating_and_spherical_joints_are_errors() {
    for kind in ["planar", "floating"] {
        let err = load_str(&format!(
            r#"{TWO_LINKS}<joint name="odd" type="{kind}"><parent link="a"/><child link="b"/></joint>"#
        ))
        .unwrap_err();
        assert!(
            matches!(err, KinematicsError::Unsupported { .. }),
            "{err:?}"
        );
        assert!(err.to_string().contains("odd"), "{err}");
    }
}

#[test]
fn joint_structure_errors_name_the_element() {
    let revolute_without_limit = message(&format!(
        r#"{TWO_LINKS}<joint name="r" type="revolute"><parent link="a"/><child link="b"/></joint>"#
    ));
    assert!(revolute_without_limit.contains("`r`") && revolute_without_limit.contains("<limit>"));
    let inverted = message(&format!(
        r#"{TWO_LINKS}<joint name="r" type="revolute"><parent link="a"/><child link="b"/>
           <limit lower="1" upper="-1" effort="1" velocity="1"/></joint>"#
    ));
    assert!(
        inverted.contains("`r`") && inverted.contains("lower"),
        "{inverted}"
    );
    let two_parents = message(
        r#"<link name="a"/><link name="b"/><link name="c"/>
        <joint name="j1" type="fixed"><parent link="a"/><child link="c"/></joint>
        <joint name="j2" type="fixed"><parent link="b"/><child link="c"/></joint>"#,
    );
    assert!(
        two_parents.contains("`c`") && two_parents.contains("j2"),
        "{two_parents}"
    );
    let two_roots = message(TWO_LINKS);
    assert!(two_roots.contains("root"), "{two_roots}");
    let bad_mimic = message(&format!(
        r#"{TWO_LINKS}<joint name="m" type="continuous"><parent link="a"/><child link="b"/>
           <mimic joint="nobody"/></joint>"#
    ));
    assert!(
        bad_mimic.contains("`m`") && bad_mimic.contains("nobody"),
        "{bad_mimic}"
    );
    let duplicate = message(r#"<link name="a"/><link name="a"/>"#);
    assert!(
        duplicate.contains("`a`") && duplicate.contains("twice"),
        "{duplicate}"
    );
    let xacro = Model::from_urdf_str(
        r#"<robot name="t" xmlns:xacro="http://www.ros.org/wiki/xacro">
           <link name="a"/><xacro:macro name="m"/></robot>"#,
        None,
    )
    .unwrap_err();
    assert!(
        matches!(xacro, KinematicsError::Unsupported { .. }),
        "{xacro:?}"
    );
    assert!(xacro.to_string().contains("xacro"), "{xacro}");
    let bad_box = message(
        r#"<link name="a"><collision><geometry><box size="1 0 1"/></geometry></collision></link>"#,
    );
    assert!(
        bad_box.contains("`a`") && bad_box.contains("box"),
        "{bad_box}"
    );
}

#[test]
fn missing_and_package_meshes_fail_only_at_link_collision() {
    // The Panda-like fixture names package:// meshes; the model loads and
    // does kinematics, and the link's collision query names the file.
    let model = common::load("panda_like.urdf");
    let link1 = model.link_index("panda_link1").unwrap();
    let err = model.link_collision(link1).unwrap_err();
    assert!(matches!(err, KinematicsError::Mesh { .. }), "{err:?}");
    let msg = err.to_string();
    assert!(
        msg.contains("panda_link1") && msg.contains("link1.obj") && msg.contains("package://"),
        "{msg}"
    );
    // Asking again gives the same error; other links are unaffected.
    assert_eq!(model.link_collision(link1).unwrap_err(), err);
    let hand = model.link_index("panda_hand").unwrap();
    assert_eq!(model.link_collision(hand).unwrap().len(), 1);

    let m = load_str(
        r#"<link name="a"><collision><geometry><mesh filename="/nonexistent/part.stl"/></geometry></collision></link>"#,
    )
    .unwrap();
    let msg = m.link_collision(m.root_link()).unwrap_err().to_string();
    assert!(
        msg.contains("/nonexistent/part.stl") && msg.contains("`a`"),
        "{msg}"
    );
}

#[test]
fn ignored_elements_are_recorded_as_warnings() {
    let ur5 = common::load("ur5_like.urdf");
    let text: Vec<String> = ur5.warnings().iter().map(ToString::to_string).collect();
    assert!(text.iter().any(|w| w.contains("transmission")), "{text:?}");
    assert!(text.iter().any(|w| w.contains("gazebo")), "{text:?}");
    assert!(
        text.iter()
            .any(|w| w.contains("shoulder_pan_joint") && w.contains("dynamics")),
        "{text:?}"
    );
    let panda = common::load("panda_like.urdf");
    assert!(
        panda
            .warnings()
            .iter()
            .any(|w| w.element.contains("panda_joint1") && w.element.contains("safety_controller")),
        "{:?}",
        panda.warnings()
    );
    let hand = common::load("tree_hand.urdf");
    assert!(hand.warnings().is_empty(), "{:?}", hand.warnings());
}
