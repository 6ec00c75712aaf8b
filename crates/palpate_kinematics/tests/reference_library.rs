//! FK and Jacobians against pinocchio, an established rigid-body library, to
//! 1e-9 on the fixture URDFs. The reference values were computed by
//! `tests/fixtures/reference_fk.py` (see its docstring for how mimic joints
//! and joint order are bridged) and committed as `<robot>_reference.json`.

mod common;

use nalgebra::{Matrix3, Matrix6xX};
use palpate_geometry::math::{Point3, Vector3};
use serde::Deserialize;

const TOLERANCE: f64 = 1e-9;

#[derive(Deserialize)]
struct Reference {
    library: String,
    urdf: String,
    joint_names: Vec<String>,
    samples: Vec<Sample>,
}

#[derive(Deserialize)]
struct Sample {
    q: Vec<f64>,
    links: std::collections::BTreeMap<String, LinkPose>,
    jacobians: Vec<PointJacobian>,
}

#[derive(Deserialize)]
struct LinkPose {
    position: [f64; 3],
    rotation: [[f64; 3]; 3],
}

#[derive(Deserialize)]
struct PointJacobian {
    link: String,
    point: [f64; 3],
    rows: Vec<Vec<f64>>,
}

fn compare(robot: &str) {
    let text = std::fs::read_to_string(common::fixture(&format!("{robot}_reference.json")))
        .expect("reference JSON (run tests/fixtures/reference_fk.py)");
    let reference: Reference = serde_json::from_str(&text).expect("reference JSON parses");
    assert!(
        reference.library.starts_with("pinocchio"),
        "{}",
        reference.library
    );
    let model = common::load(&reference.urdf);
    assert_eq!(model.joint_names(), reference.joint_names.as_slice());
    let mut scratch = model.new_scratch();
    let mut jacobian = Matrix6xX::zeros(model.dof());
    let mut worst: f64 = 0.0;
    for sample in &reference.samples {
        model.forward_kinematics(&sample.q, &mut scratch).unwrap();
        assert_eq!(
            sample.links.len(),
            model.link_count(),
            "{robot}: every link compared"
        );
        for (name, expected) in &sample.links {
            let pose = scratch.world_from_link(model.link_index(name).expect("link exists"));
            let p_err = (pose.translation.vector - Vector3::from(expected.position))
                .abs()
                .max();
            let r = Matrix3::from_fn(|i, j| expected.rotation[i][j]);
            let r_err = (pose.rotation.to_rotation_matrix().matrix() - r)
                .abs()
                .max();
            assert!(
                p_err < TOLERANCE && r_err < TOLERANCE,
                "{robot} {name}: {p_err:e} {r_err:e}"
            );
            worst = worst.max(p_err).max(r_err);
        }
        assert_eq!(sample.jacobians.len(), model.link_count());
        for expected in &sample.jacobians {
            let link = model.link_index(&expected.link).unwrap();
            model.jacobian(&scratch, link, &Point3::from(expected.point), &mut jacobian);
            for (r, row) in expected.rows.iter().enumerate() {
                for (c, v) in row.iter().enumerate() {
                    let err = (jacobian[(r, c)] - v).abs();
                    assert!(
                        err < TOLERANCE,
                        "{robot} {} J[{r},{c}]: {err:e}",
                        expected.link
                    );
                    worst = worst.max(err);
                }
            }
        }
    }
    eprintln!(
        "{robot}: worst deviation from {} {worst:e}",
        reference.library
    );
}

#[test]
fn panda_like_matches_pinocchio() {
    compare("panda_like");
}

#[test]
fn ur5_like_matches_pinocchio() {
    compare("ur5_like");
}

#[test]
fn tree_hand_matches_pinocchio() {
    compare("tree_hand");
}
