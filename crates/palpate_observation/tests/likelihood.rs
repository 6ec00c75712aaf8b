//! The contact likelihood of Section IV-A on a box whose distances are known
//! in closed form: its value at the surface, its range, its normal test,
//! its monotonicity, its bounds, and its invariance to a common motion of
//! pad and object.

use std::f64::consts::PI;

use std::path::Path;
use std::sync::Arc;

use palpate_geometry::math::{Pose, Real, pose_from_xyz_rpy};
use palpate_geometry::object_model::{ObjectModel, SdfOptions, primitives};
use palpate_observation::{ContactModel, ObservationParams};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

mod common;

use common::cube;

fn model(params: ObservationParams) -> ContactModel {
    ContactModel::new(cube(), params).unwrap()
}

/// A pad at height `z` above the cube's centre, facing down (its +z is -z).
fn pad_facing_down(z: Real) -> Pose {
    pose_from_xyz_rpy([0.01, -0.02, z], [PI, 0.0, 0.0])
}

#[test]
fn is_eta_at_the_surface_with_opposing_normals() {
    for eta in [1.0, 0.3] {
        let m = model(ObservationParams {
            eta,
            ..ObservationParams::default()
        });
        let p = m.contact_likelihood(&pad_facing_down(0.05), &Pose::identity());
        assert!((p - eta).abs() < 1e-6 * eta, "{p}");
    }
}

#[test]
fn penetration_is_the_surest_contact() {
    let m = model(ObservationParams::default());
    let p = m.contact_likelihood(&pad_facing_down(0.03), &Pose::identity());
    assert_eq!(p, 1.0, "a pad 2 cm inside reads eta exactly");
}

#[test]
fn follows_the_exponential_within_range_and_is_zero_beyond() {
    let m = model(ObservationParams {
        lambda: 20.0,
        ..ObservationParams::default()
    });
    let at = |d: Real| m.contact_likelihood(&pad_facing_down(0.05 + d), &Pose::identity());
    for d in [0.01, 0.05, 0.099] {
        assert!(
            (at(d) - (-20.0 * d).exp()).abs() < 1e-5,
            "d = {d}: {}",
            at(d)
        );
    }
    assert_eq!(at(0.101), 0.0);
    assert_eq!(at(0.5), 0.0, "beyond the grid");
}

#[test]
fn is_zero_when_the_pad_faces_away() {
    let m = model(ObservationParams::default());
    let facing_up = pose_from_xyz_rpy([0.0, 0.0, 0.06], [0.0, 0.0, 0.0]);
    assert_eq!(m.contact_likelihood(&facing_up, &Pose::identity()), 0.0);
    // Sideways (normal along +x, orthogonal to the face normal): not opposing.
    let sideways = pose_from_xyz_rpy([0.0, 0.0, 0.06], [0.0, PI / 2.0, 0.0]);
    assert_eq!(m.contact_likelihood(&sideways, &Pose::identity()), 0.0);
}

#[test]
fn decreases_monotonically_with_distance() {
    let m = model(ObservationParams {
        lambda: 10.0,
        ..ObservationParams::default()
    });
    let mut previous = Real::INFINITY;
    for step in 0..=250 {
        let d = -0.02 + 0.0005 * Real::from(step);
        let p = m.contact_likelihood(&pad_facing_down(0.05 + d), &Pose::identity());
        assert!(p <= previous, "d = {d}: {p} > {previous}");
        previous = p;
    }
    assert_eq!(previous, 0.0, "0.105 m is beyond the range");
}

#[test]
fn batched_equals_one_at_a_time_and_moves_the_pad_into_each_hypothesis() {
    let m = model(ObservationParams::default());
    let pad = pad_facing_down(0.08);
    let hypotheses = [
        Pose::identity(),
        pose_from_xyz_rpy([0.0, 0.0, 0.02], [0.0, 0.0, 0.0]),
        pose_from_xyz_rpy([0.0, 0.0, -0.2], [0.0, 0.0, 0.0]),
        pose_from_xyz_rpy([0.0, 0.0, 0.0], [PI, 0.0, 0.0]),
        pose_from_xyz_rpy([0.3, 0.0, 0.0], [0.0, 0.0, 1.0]),
    ];
    let mut out = [0.0; 5];
    m.likelihoods(&pad, &hypotheses, &mut out);
    for (h, &o) in hypotheses.iter().zip(&out) {
        assert_eq!(o, m.contact_likelihood(&pad, h));
    }
    assert!((out[0] - (-0.03f64).exp()).abs() < 1e-5);
    assert!(
        (out[1] - (-0.01f64).exp()).abs() < 1e-5,
        "the cube raised 2 cm"
    );
    assert_eq!(out[2], 0.0, "the cube lowered out of range");
    assert!(
        (out[3] - out[0]).abs() < 1e-6,
        "a cube flipped over is the same cube"
    );
    assert_eq!(out[4], 0.0);
}

#[test]
fn expected_observation_stacks_the_pads() {
    let m = model(ObservationParams::default());
    let pads = [
        pad_facing_down(0.06),
        pose_from_xyz_rpy([0.0, 0.0, 0.06], [0.0, 0.0, 0.0]),
    ];
    let mut h = [0.0; 2];
    m.expected_observation(&pads, &Pose::identity(), &mut h);
    assert!((h[0] - (-0.01f64).exp()).abs() < 1e-5);
    assert_eq!(h[1], 0.0);
}

#[test]
fn non_finite_poses_read_no_contact() {
    let m = model(ObservationParams::default());
    let nan = pose_from_xyz_rpy([Real::NAN, 0.0, 0.0], [0.0; 3]);
    assert_eq!(m.contact_likelihood(&nan, &Pose::identity()), 0.0);
    assert_eq!(m.contact_likelihood(&pad_facing_down(0.06), &nan), 0.0);
}

#[test]
fn invalid_params_are_refused() {
    let err = ContactModel::new(
        cube(),
        ObservationParams {
            d_max_m: -1.0,
            ..ObservationParams::default()
        },
    )
    .unwrap_err();
    assert!(err.to_string().contains("d_max_m"), "{err}");
}

#[test]
fn contact_model_is_send_and_sync() {
    fn shareable<T: Send + Sync>() {}
    shareable::<ContactModel>();
}

fn pose_strategy(range: Real) -> impl Strategy<Value = Pose> {
    (
        prop::array::uniform3(-range..range),
        prop::array::uniform3(-PI..PI),
    )
        .prop_map(|(xyz, rpy)| pose_from_xyz_rpy(xyz, rpy))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, rng_seed: RngSeed::Fixed(41), ..ProptestConfig::default() })]

    #[test]
    fn likelihood_is_a_probability(
        pad in pose_strategy(0.2),
        object in pose_strategy(0.1),
        eta in 0.01..=1.0f64,
        lambda in 0.0..100.0f64,
    ) {
        let m = model(ObservationParams { eta, lambda, ..ObservationParams::default() });
        let p = m.contact_likelihood(&pad, &object);
        prop_assert!((0.0..=1.0).contains(&p), "{p}");
        prop_assert!(p <= eta);
    }

    #[test]
    fn a_common_motion_of_pad_and_object_changes_nothing(
        pad in pose_strategy(0.12),
        object in pose_strategy(0.05),
        motion in pose_strategy(1.0),
    ) {
        let m = model(ObservationParams::default());
        let before = m.contact_likelihood(&pad, &object);
        let after = m.contact_likelihood(&(motion * pad), &(motion * object));
        prop_assert!((before - after).abs() < 1e-9, "{before} vs {after}");
    }
}

#[test]
fn a_grid_narrower_than_d_max_falls_back_to_the_exact_distance() {
    let options = SdfOptions {
        cell_size_m: 0.004,
        margin_m: 0.01,
        ..SdfOptions::default()
    };
    let object =
        ObjectModel::from_mesh(primitives::cuboid([0.05; 3]), Path::new("<cube>"), &options)
            .unwrap();
    let m = ContactModel::new(
        Arc::new(object),
        ObservationParams {
            lambda: 10.0,
            ..ObservationParams::default()
        },
    )
    .unwrap();
    let p = m.contact_likelihood(&pad_facing_down(0.05 + 0.06), &Pose::identity());
    assert!(
        !m.object()
            .grid_contains(&pad_facing_down(0.11).translation.vector.into())
    );
    assert!((p - (-0.6f64).exp()).abs() < 1e-12, "{p}");
    assert_eq!(
        m.contact_likelihood(&pad_facing_down(0.05 + 0.11), &Pose::identity()),
        0.0
    );
}
