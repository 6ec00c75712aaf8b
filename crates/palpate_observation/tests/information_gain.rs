//! The information-gain factor J of eq. (7) on a 10 cm cube: 1 where no
//! hypothesis is in reach or all agree, below 1 where they disagree near a
//! pad, within its range for any poses, and the paper's and the authors'
//! forms agreeing for k = 2 (one difference: exp(-||d||) either way).

use std::f64::consts::PI;

use palpate_geometry::math::{Pose, Real, pose_from_xyz_rpy};
use palpate_observation::{ContactModel, JVariant, ObservationParams};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

mod common;

use common::cube;

fn model(j_variant: JVariant) -> ContactModel {
    ContactModel::new(
        cube(),
        ObservationParams {
            j_variant,
            ..ObservationParams::default()
        },
    )
    .unwrap()
}

/// Four pads 2 cm above the cube's top face, facing down.
fn pads_over_the_cube() -> Vec<Pose> {
    [[0.02, 0.02], [-0.02, 0.02], [0.02, -0.02], [-0.02, -0.02]]
        .map(|[x, y]| pose_from_xyz_rpy([x, y, 0.07], [PI, 0.0, 0.0]))
        .to_vec()
}

fn shifted(x: Real, y: Real, z: Real) -> Pose {
    pose_from_xyz_rpy([x, y, z], [0.0; 3])
}

#[test]
fn is_one_when_no_hypothesis_is_in_reach() {
    let m = model(JVariant::Paper);
    let far: Vec<Pose> = (0..5)
        .map(|i| shifted(1.0 + 0.1 * Real::from(i), 0.0, 0.0))
        .collect();
    assert_eq!(m.information_gain_factor(&pads_over_the_cube(), &far), 1.0);
}

#[test]
fn is_one_for_identical_hypotheses() {
    for variant in [JVariant::Paper, JVariant::AuthorsCode] {
        let m = model(variant);
        let same = vec![shifted(0.0, 0.0, 0.01); 2];
        assert_eq!(m.information_gain_factor(&pads_over_the_cube(), &same), 1.0);
    }
}

#[test]
fn is_below_one_when_hypotheses_differ_near_the_pads() {
    let m = model(JVariant::Paper);
    let pads = pads_over_the_cube();
    // p1: the cube under the pads; p2: lowered out of range; p3: as p1.
    let hypotheses = [
        Pose::identity(),
        shifted(0.0, 0.0, -0.2),
        shifted(0.0, 0.0, 0.0),
    ];
    let j = m.information_gain_factor(&pads, &hypotheses);
    // Under p1 all four pads read exp(-0.02), under p2 none: ||diff|| = 2 exp(-0.02).
    let expected = ((-2.0 * (-0.02f64).exp()).exp() + 1.0) / 2.0;
    assert!((j - expected).abs() < 1e-5, "{j} vs {expected}");
    assert!(j < 1.0);
}

#[test]
fn closer_hypotheses_are_less_informative() {
    let m = model(JVariant::Paper);
    let pads = pads_over_the_cube();
    let j_out = m.information_gain_factor(&pads, &[Pose::identity(), shifted(0.0, 0.0, -0.2)]);
    let j_near = m.information_gain_factor(&pads, &[Pose::identity(), shifted(0.0, 0.0, -0.01)]);
    assert!(j_out < j_near && j_near < 1.0, "{j_out} {j_near}");
}

#[test]
fn fewer_than_two_hypotheses_give_one() {
    let m = model(JVariant::Paper);
    assert_eq!(m.information_gain_factor(&pads_over_the_cube(), &[]), 1.0);
    assert_eq!(
        m.information_gain_factor(&pads_over_the_cube(), &[Pose::identity()]),
        1.0
    );
}

#[test]
fn authors_variant_is_one_exponential_over_k_minus_1() {
    let pads = pads_over_the_cube();
    let hypotheses = [
        Pose::identity(),
        shifted(0.0, 0.0, -0.2),
        shifted(0.0, 0.0, -0.2),
        shifted(2.0, 0.0, 0.0),
    ];
    let j = model(JVariant::AuthorsCode).information_gain_factor(&pads, &hypotheses);
    // Each far hypothesis differs by exp(-0.02) on each of 4 pads.
    let stacked = (3.0 * 4.0 * (-0.02f64).exp().powi(2)).sqrt();
    assert!((j - (-stacked).exp() / 3.0).abs() < 1e-5, "{j}");
    // Far from everything it is 1/(k-1), not 1.
    let far = [
        shifted(3.0, 0.0, 0.0),
        shifted(4.0, 0.0, 0.0),
        shifted(5.0, 0.0, 0.0),
    ];
    assert_eq!(
        model(JVariant::AuthorsCode).information_gain_factor(&pads, &far),
        0.5
    );
}

#[test]
fn more_hypotheses_than_one_batch_match_the_definition() {
    // 70 hypotheses span three internal batches of 32.
    let m = model(JVariant::Paper);
    let pads = pads_over_the_cube();
    let hypotheses: Vec<Pose> = (0..70)
        .map(|i| shifted(0.0, 0.0, -0.003 * Real::from(i)))
        .collect();
    let mut h1 = [0.0; 4];
    m.expected_observation(&pads, &hypotheses[0], &mut h1);
    let mut expected = 0.0;
    for p in &hypotheses[1..] {
        let mut h = [0.0; 4];
        m.expected_observation(&pads, p, &mut h);
        let norm = h
            .iter()
            .zip(&h1)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<Real>()
            .sqrt();
        expected += (-norm).exp();
    }
    expected /= 69.0;
    let j = m.information_gain_factor(&pads, &hypotheses);
    assert!((j - expected).abs() < 1e-12, "{j} vs {expected}");
}

fn pose_strategy(range: Real) -> impl Strategy<Value = Pose> {
    (
        prop::array::uniform3(-range..range),
        prop::array::uniform3(-PI..PI),
    )
        .prop_map(|(xyz, rpy)| pose_from_xyz_rpy(xyz, rpy))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, rng_seed: RngSeed::Fixed(43), ..ProptestConfig::default() })]

    #[test]
    fn j_lies_in_its_range(
        pads in prop::collection::vec(pose_strategy(0.15), 1..6),
        hypotheses in prop::collection::vec(pose_strategy(0.05), 2..8),
    ) {
        let paper = model(JVariant::Paper).information_gain_factor(&pads, &hypotheses);
        prop_assert!(paper > 0.0 && paper <= 1.0, "{paper}");
        let authors = model(JVariant::AuthorsCode).information_gain_factor(&pads, &hypotheses);
        let k = hypotheses.len() as Real;
        prop_assert!(authors > 0.0 && authors <= 1.0 / (k - 1.0) + 1e-15, "{authors}");
        prop_assert!(authors <= paper + 1e-15, "exp(-sqrt(sum)) <= mean of exp(-sqrt(each))");
    }

    #[test]
    fn variants_agree_for_two_hypotheses(
        pads in prop::collection::vec(pose_strategy(0.15), 1..6),
        p1 in pose_strategy(0.05),
        p2 in pose_strategy(0.05),
    ) {
        let hypotheses = [p1, p2];
        let paper = model(JVariant::Paper).information_gain_factor(&pads, &hypotheses);
        let authors = model(JVariant::AuthorsCode).information_gain_factor(&pads, &hypotheses);
        prop_assert!((paper - authors).abs() < 1e-15, "{paper} vs {authors}");
    }
}
