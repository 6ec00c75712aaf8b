//! The geometric Jacobian against central finite differences of forward
//! kinematics, for random configurations, links and points on the fixture
//! robots (every joint type, mimic included).

mod common;

use nalgebra::Matrix6xX;
use palpate_geometry::math::{Point3, Vector3};
use palpate_kinematics::{LinkId, Model};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

/// Finite-difference step (rad or m): central differences err by O(h^2).
const H: f64 = 1e-6;

/// Jacobian column by central differences: linear velocity of the world
/// point, and the angular velocity from the rotation difference.
fn numeric_jacobian(model: &Model, q: &[f64], link: LinkId, point: &Point3<f64>) -> Matrix6xX<f64> {
    let mut out = Matrix6xX::zeros(model.dof());
    let mut scratch = model.new_scratch();
    for i in 0..model.dof() {
        let mut plus = q.to_vec();
        let mut minus = q.to_vec();
        plus[i] += H;
        minus[i] -= H;
        model.forward_kinematics(&plus, &mut scratch).unwrap();
        let pose_plus = *scratch.world_from_link(link);
        model.forward_kinematics(&minus, &mut scratch).unwrap();
        let pose_minus = *scratch.world_from_link(link);
        let linear = (pose_plus * point - pose_minus * point) / (2.0 * H);
        let angular: Vector3<f64> =
            (pose_plus.rotation * pose_minus.rotation.inverse()).scaled_axis() / (2.0 * H);
        out.fixed_view_mut::<3, 1>(0, i).copy_from(&linear);
        out.fixed_view_mut::<3, 1>(3, i).copy_from(&angular);
    }
    out
}

fn check(
    model: &Model,
    unit: &[f64],
    link_pick: usize,
    point: [f64; 3],
) -> Result<(), TestCaseError> {
    let mut q = vec![0.0; model.dof()];
    for (i, u) in unit.iter().take(model.dof()).enumerate() {
        let (lo, hi) = model.sampling_bounds(i);
        q[i] = lo + u * (hi - lo);
    }
    let link = LinkId(link_pick % model.link_count());
    let point = Point3::from(point);
    let mut scratch = model.new_scratch();
    model.forward_kinematics(&q, &mut scratch).unwrap();
    let mut analytic = Matrix6xX::zeros(model.dof());
    model.jacobian(&scratch, link, &point, &mut analytic);
    let numeric = numeric_jacobian(model, &q, link, &point);
    let diff = (&analytic - &numeric).abs().max();
    prop_assert!(
        diff < 1e-6,
        "{}: link {} q {:?}: max |J - J_fd| = {diff:e}",
        model.name(),
        model.link_name(link),
        q
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 96,
        rng_seed: RngSeed::Fixed(0x5eed_1ac0),
        ..ProptestConfig::default()
    })]

    #[test]
    fn jacobian_matches_finite_differences(
        robot in 0usize..3,
        unit in prop::collection::vec(0.0..1.0f64, 10),
        link in 0usize..64,
        point in prop::array::uniform3(-0.2..0.2f64),
    ) {
        let model = common::load(common::FIXTURES[robot]);
        check(&model, &unit, link, point)?;
    }
}

#[test]
fn jacobian_does_not_resize_a_correct_output() {
    let model = common::load("tree_hand.urdf");
    let mut scratch = model.new_scratch();
    model
        .forward_kinematics(&vec![0.1; model.dof()], &mut scratch)
        .unwrap();
    let mut out = Matrix6xX::from_element(model.dof(), 7.0);
    let before = out.as_ptr();
    let tip = model.link_index("index_tip").unwrap();
    model.jacobian(&scratch, tip, &Point3::origin(), &mut out);
    assert_eq!(out.as_ptr(), before);
    // Columns of joints not above the index tip are zero (the thumb's).
    let thumb = model.joint_index("thumb_joint_1").unwrap();
    assert!(out.column(thumb).iter().all(|v| *v == 0.0));
    // A wrongly sized output is resized.
    let mut small = Matrix6xX::zeros(1);
    model.jacobian(&scratch, tip, &Point3::origin(), &mut small);
    assert_eq!(small, out);
}
