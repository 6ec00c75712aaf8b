//! The update on the real robot and object: Justin's index finger
//! approaches the mug along its pad normal and stops on its wall
//! (`common/justin.rs`). The true pose explains the evidence; a pose the
//! finger would have passed through, or one the finger cannot reach, does
//! not; and the update does not collapse.

mod common;

use common::justin::workload;
use palpate_belief::tangent::retract;
use palpate_belief::{Belief, BeliefParams, score_particles, update};
use palpate_geometry::rng::seeded_rng;

#[test]
fn the_true_pose_explains_a_touch_and_displaced_poses_do_not() {
    let w = workload(200, 0.004);
    let params = BeliefParams::default();
    // The nominal pose, the mug 2 cm towards the finger (the finger would
    // have gone through its wall), and 3 cm away from it (out of touch).
    // The object's x axis is the pad normal, pointing into the mug.
    let towards = retract(&w.nominal, &{
        let n = w.nominal.rotation * palpate_geometry::math::Vector3::x();
        [-0.02 * n.x, -0.02 * n.y, -0.02 * n.z, 0.0, 0.0, 0.0]
    });
    let away = retract(&w.nominal, &{
        let n = w.nominal.rotation * palpate_geometry::math::Vector3::x();
        [0.03 * n.x, 0.03 * n.y, 0.03 * n.z, 0.0, 0.0, 0.0]
    });
    let belief = Belief::from_particles(vec![w.nominal, towards, away]).unwrap();
    let scores =
        score_particles(&belief, &w.evidence, &w.robot, &w.contact_model, &params).unwrap();
    assert_eq!(scores[0].contradictions, 0, "{scores:?}");
    assert!(scores[1].contradictions > 0, "{scores:?}");
    assert!(scores[2].contradictions > 0, "{scores:?}");
    assert!(scores[0].log_likelihood > scores[1].log_likelihood + 10.0);
    assert!(scores[0].log_likelihood > scores[2].log_likelihood + 10.0);
}

#[test]
fn a_jittered_belief_updates_without_collapse() {
    let mut w = workload(400, 0.004);
    // Spread of the mug's position along the pad normal (the object's x).
    let normal = w.nominal.rotation * palpate_geometry::math::Vector3::x();
    let spread = |b: &Belief| {
        let weights = b.normalized_weights();
        let along: Vec<f64> = b
            .poses()
            .iter()
            .map(|p| (p.translation.vector - w.nominal.translation.vector).dot(&normal))
            .collect();
        let mean: f64 = along.iter().zip(&weights).map(|(a, w)| a * w).sum();
        along
            .iter()
            .zip(&weights)
            .map(|(a, w)| w * (a - mean).powi(2))
            .sum::<f64>()
    };
    let before = spread(&w.belief);
    let report = update(
        &mut w.belief,
        &w.evidence,
        &w.robot,
        &w.contact_model,
        &BeliefParams::default(),
        &mut seeded_rng(9),
    )
    .unwrap();
    assert!(!report.collapsed, "{report:?}");
    assert!(report.resampled);
    // The touch pins the mug's wall to the pad: the spread along the pad
    // normal collapses from (1.5 cm)^2 to about that of the tolerances.
    let after = spread(&w.belief);
    assert!(after < 0.25 * before, "{before} -> {after}");
}
