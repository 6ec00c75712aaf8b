//! Forward kinematics against values computed by hand for small inline
//! URDFs, one per joint type, plus a branching tree.

use std::f64::consts::FRAC_PI_2;

use approx::assert_relative_eq;
use palpate_geometry::math::{Point3, UnitQuaternion, Vector3};
use palpate_kinematics::Model;

fn model(joints_and_links: &str) -> Model {
    let xml = format!("<robot name=\"t\">{joints_and_links}</robot>");
    Model::from_urdf_str(&xml, None).expect("inline URDF loads")
}

fn link_position(model: &Model, q: &[f64], link: &str) -> Vector3<f64> {
    let id = model.link_index(link).unwrap();
    model.world_from_link(q, id).unwrap().translation.vector
}

#[test]
fn revolute_rotates_the_child_about_the_axis() {
    // Joint 1 m above the base, rotating about z; the child's child sits
    // 0.5 m along the child's x.
    let m = model(
        r#"<link name="a"/><link name="b"/><link name="c"/>
        <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
          <origin xyz="0 0 1"/><axis xyz="0 0 1"/>
          <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
        <joint name="f" type="fixed"><parent link="b"/><child link="c"/>
          <origin xyz="0.5 0 0"/></joint>"#,
    );
    assert_eq!(m.dof(), 1);
    let p = link_position(&m, &[FRAC_PI_2], "c");
    assert_relative_eq!(p, Vector3::new(0.0, 0.5, 1.0), epsilon = 1e-12);
    let t = 0.3_f64;
    let p = link_position(&m, &[t], "c");
    assert_relative_eq!(
        p,
        Vector3::new(0.5 * t.cos(), 0.5 * t.sin(), 1.0),
        epsilon = 1e-12
    );
}

#[test]
fn continuous_turns_past_a_full_revolution() {
    let m = model(
        r#"<link name="a"/><link name="b"/><link name="c"/>
        <joint name="j" type="continuous"><parent link="a"/><child link="b"/>
          <axis xyz="1 0 0"/></joint>
        <joint name="f" type="fixed"><parent link="b"/><child link="c"/>
          <origin xyz="0 1 0"/></joint>"#,
    );
    assert_eq!(m.lower_limits(), [f64::NEG_INFINITY]);
    assert_eq!(m.upper_limits(), [f64::INFINITY]);
    assert_eq!(m.velocity_limits(), [f64::INFINITY]);
    let t = 2.0 * std::f64::consts::PI + 0.25;
    let p = link_position(&m, &[t], "c");
    assert_relative_eq!(p, Vector3::new(0.0, t.cos(), t.sin()), epsilon = 1e-12);
}

#[test]
fn prismatic_translates_along_the_normalised_axis_in_the_joint_frame() {
    // The joint frame is yawed by 90 degrees, so its x axis is world y; the
    // axis "2 0 0" must be normalised to "1 0 0".
    let m = model(
        r#"<link name="a"/><link name="b"/>
        <joint name="j" type="prismatic"><parent link="a"/><child link="b"/>
          <origin xyz="1 0 0" rpy="0 0 1.5707963267948966"/><axis xyz="2 0 0"/>
          <limit lower="0" upper="1" effort="1" velocity="1"/></joint>"#,
    );
    let p = link_position(&m, &[0.25], "b");
    assert_relative_eq!(p, Vector3::new(1.0, 0.25, 0.0), epsilon = 1e-12);
}

#[test]
fn rpy_origins_compose_as_fixed_axis_roll_pitch_yaw() {
    // URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll). With roll = pitch = yaw =
    // 90 degrees, R maps x to -z... computed column by column:
    // Rx(90) x = x, Ry(90) x = -z, Rz(90) (-z) = -z.
    // Rx(90) y = z, Ry(90) z = x, Rz(90) x = y.
    let m = model(
        r#"<link name="a"/><link name="b"/><link name="c"/>
        <joint name="f" type="fixed"><parent link="a"/><child link="b"/>
          <origin xyz="0 0 0" rpy="1.5707963267948966 1.5707963267948966 1.5707963267948966"/></joint>
        <joint name="g" type="fixed"><parent link="b"/><child link="c"/>
          <origin xyz="1 2 3"/></joint>"#,
    );
    assert_eq!(m.dof(), 0);
    let b = m.world_from_link(&[], m.link_index("b").unwrap()).unwrap();
    assert_relative_eq!(b.rotation * Vector3::x(), -Vector3::z(), epsilon = 1e-12);
    assert_relative_eq!(b.rotation * Vector3::y(), Vector3::y(), epsilon = 1e-12);
    // z maps to x: Rx z = -y, Ry (-y) = -y, Rz (-y) = x.
    assert_relative_eq!(b.rotation * Vector3::z(), Vector3::x(), epsilon = 1e-12);
    // c = b * (1, 2, 3) = 1 * (-z) + 2 * y + 3 * x.
    let p = link_position(&m, &[], "c");
    assert_relative_eq!(p, Vector3::new(3.0, 2.0, -1.0), epsilon = 1e-12);
}

#[test]
fn mimic_follows_its_leader_with_multiplier_and_offset() {
    // Two revolute joints about z, 1 m apart; the second mimics the first
    // with multiplier 2 and offset 0.1. The tip is 1 m further on.
    let m = model(
        r#"<link name="a"/><link name="b"/><link name="c"/><link name="d"/>
        <joint name="lead" type="revolute"><parent link="a"/><child link="b"/>
          <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
        <joint name="follow" type="revolute"><parent link="b"/><child link="c"/>
          <origin xyz="1 0 0"/><axis xyz="0 0 1"/>
          <limit lower="-3" upper="3" effort="1" velocity="1"/>
          <mimic joint="lead" multiplier="2" offset="0.1"/></joint>
        <joint name="tip" type="fixed"><parent link="c"/><child link="d"/>
          <origin xyz="1 0 0"/></joint>"#,
    );
    assert_eq!(m.dof(), 1);
    assert_eq!(m.joint_names(), ["lead"]);
    assert_eq!(m.joint_index("follow"), None);
    let t = 0.2_f64;
    let total = t + (2.0 * t + 0.1);
    let p = link_position(&m, &[t], "d");
    let expected = Vector3::new(t.cos() + total.cos(), t.sin() + total.sin(), 0.0);
    assert_relative_eq!(p, expected, epsilon = 1e-12);
}

#[test]
fn branching_tree_places_every_branch() {
    // A base with two arms: a revolute about y to the left, a prismatic
    // along z to the right; q order is the document order of joints.
    let m = model(
        r#"<link name="base"/><link name="left"/><link name="left_tip"/><link name="right"/>
        <joint name="right_slide" type="prismatic"><parent link="base"/><child link="right"/>
          <origin xyz="0 -1 0"/><axis xyz="0 0 1"/>
          <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
        <joint name="left_hinge" type="revolute"><parent link="base"/><child link="left"/>
          <origin xyz="0 1 0"/><axis xyz="0 1 0"/>
          <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
        <joint name="left_tip_joint" type="fixed"><parent link="left"/><child link="left_tip"/>
          <origin xyz="0 0 0.5"/></joint>"#,
    );
    assert_eq!(m.joint_names(), ["right_slide", "left_hinge"]);
    assert_eq!(m.link_count(), 4);
    assert_eq!(m.root_link(), m.link_index("base").unwrap());
    let (slide, hinge) = (0.3, FRAC_PI_2);
    let q = [slide, hinge];
    assert_relative_eq!(
        link_position(&m, &q, "right"),
        Vector3::new(0.0, -1.0, slide),
        epsilon = 1e-12
    );
    // Rotating z by +90 degrees about y gives +x.
    assert_relative_eq!(
        link_position(&m, &q, "left_tip"),
        Vector3::new(0.5, 1.0, 0.0),
        epsilon = 1e-12
    );
    let mut scratch = m.new_scratch();
    m.forward_kinematics(&q, &mut scratch).unwrap();
    let (origin, axis) = scratch.joint_axis_world(1);
    assert_relative_eq!(origin, Point3::new(0.0, 1.0, 0.0), epsilon = 1e-12);
    assert_relative_eq!(axis, Vector3::y(), epsilon = 1e-12);
    let left = scratch.world_from_link(m.link_index("left").unwrap());
    let expected = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), hinge);
    assert!(left.rotation.angle_to(&expected) < 1e-12);
}

#[test]
fn bad_configurations_are_errors_not_panics() {
    let m = model(
        r#"<link name="a"/><link name="b"/>
        <joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint>"#,
    );
    let mut scratch = m.new_scratch();
    let err = m.forward_kinematics(&[0.0, 1.0], &mut scratch).unwrap_err();
    assert!(err.to_string().contains("expected 1"), "{err}");
    let err = m.forward_kinematics(&[f64::NAN], &mut scratch).unwrap_err();
    assert!(err.to_string().contains("not finite"), "{err}");
    assert!(!scratch.is_computed());
}
