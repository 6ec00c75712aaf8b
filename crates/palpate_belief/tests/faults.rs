//! The update under a model of sensing faults (docs/faults.md): a contact
//! report costs the particles it contradicts a bounded factor (the chance
//! of a false trip there), not the floor; a touch the sensors missed costs
//! the particles the robot reached without sensing them a factor of about
//! the missed-contact probability; a sweep through particles still removes
//! them; a report no particle explains moves no weight.

mod common;

use common::{HALF_BOX, RADIUS, fixture, no_resampling, object_at, straight};
use palpate_belief::{Belief, Evidence, update};
use palpate_geometry::math::Pose;
use palpate_geometry::rng::seeded_rng;
use palpate_observation::{ContactModel, ObservationParams};

/// 40 poses around `centre`, 1 cm apart on a grid in x and y, any yaw.
fn cluster(centre: [f64; 3]) -> Vec<Pose> {
    (0..40)
        .map(|i| {
            let dx = f64::from(i % 5) * 0.0025 - 0.005;
            let dy = f64::from(i / 5) * 0.0025 - 0.01;
            object_at([centre[0] + dx, centre[1] + dy, centre[2]], f64::from(i))
        })
        .collect()
}

/// The fixture's contact model with the given fault probabilities.
fn model(false_p: f64, missed: f64) -> ContactModel {
    model_with_eta(false_p, missed, fixture().contact_model.params().eta)
}

/// [`model`] with the normaliser `eta`.
fn model_with_eta(false_p: f64, missed: f64, eta: f64) -> ContactModel {
    let f = fixture();
    let params = ObservationParams {
        false_contact_probability: false_p,
        missed_contact_probability: missed,
        eta,
        ..f.contact_model.params().clone()
    };
    ContactModel::new(f.contact_model.object().clone(), params).unwrap()
}

/// The share of weight left on the first 40 particles after `evidence`.
fn share_of_first_cluster(poses: Vec<Pose>, evidence: &Evidence, model: &ContactModel) -> f64 {
    let mut belief = Belief::from_particles(poses).unwrap();
    let report = update(
        &mut belief,
        evidence,
        &fixture().robot,
        model,
        &no_resampling(),
        &mut seeded_rng(4),
    )
    .unwrap();
    assert!(!report.collapsed, "{report:?}");
    assert!(belief.log_weights().iter().all(|w| w.is_finite()));
    belief.normalized_weights()[..40].iter().sum()
}

#[test]
fn a_contact_report_no_longer_wipes_out_the_particles_it_contradicts() {
    // Cluster A (first) 0.3 m to the side of the finger's stop; cluster B
    // right where the pad stopped, so that B explains the report.
    let touched = [0.45, 0.0, 0.1];
    let stop_x = touched[0] - RADIUS - HALF_BOX;
    let evidence = Evidence {
        traversed: straight([stop_x - 0.15, 0.0, 0.1], [stop_x, 0.0, 0.1], 60),
        contacts: vec![common::INDEX],
    };
    let mut poses = cluster([0.45, 0.3, 0.1]);
    poses.extend(cluster(touched));
    let face_value = share_of_first_cluster(poses.clone(), &evidence, &model(0.0, 0.0));
    let robust = share_of_first_cluster(poses, &evidence, &model(0.05, 0.0));
    assert!(face_value < 1e-4, "face value keeps {face_value}");
    // A keeps about 0.05 per particle against B's contact likelihood (at
    // most the fixture's eta, 0.095): alive, and still below half, so the
    // touch still moves weight to B.
    assert!((1e-4..0.5).contains(&robust), "robust keeps {robust}");
}

/// 40 poses around `centre`, spread on y only, any yaw: their surfaces on
/// the line y = centre.y all lie at or beyond `centre.x - RADIUS`.
fn row(centre: [f64; 3]) -> Vec<Pose> {
    (0..40)
        .map(|i| {
            let dy = f64::from(i) * 0.0005 - 0.01;
            object_at([centre[0], centre[1] + dy, centre[2]], f64::from(i))
        })
        .collect()
}

#[test]
fn a_missed_touch_no_longer_wipes_out_the_particles_touched() {
    // The finger moves up to the surface of row A (first) and reports
    // nothing: face value, A would have been sensed, so it is not there;
    // with a missed-touch probability A keeps a share. Row B is 0.3 m to
    // the side.
    let stop_x = 0.45 - RADIUS - HALF_BOX;
    let evidence = Evidence {
        traversed: straight([stop_x - 0.15, 0.0, 0.1], [stop_x, 0.0, 0.1], 60),
        contacts: vec![],
    };
    let mut poses = row([0.45, 0.0, 0.1]);
    poses.extend(row([0.45, 0.3, 0.1]));
    // eta = 1: a pad on the surface is sure to sense it (the fixture's
    // authors' eta, 0.095, would only thin A).
    let face_value =
        share_of_first_cluster(poses.clone(), &evidence, &model_with_eta(0.0, 0.0, 1.0));
    let robust = share_of_first_cluster(poses, &evidence, &model_with_eta(0.0, 0.05, 1.0));
    assert!(face_value < 1e-4, "face value keeps {face_value}");
    // About 0.05 / (1 + 0.05).
    assert!((0.02..0.1).contains(&robust), "robust keeps {robust}");
}

#[test]
fn a_sweep_through_particles_still_removes_them_under_faults() {
    // The configurations are measured: a missed touch cannot put the robot
    // inside the real object, so a sweep through row A still removes it.
    let evidence = Evidence {
        traversed: straight([0.25, 0.0, 0.1], [0.65, 0.0, 0.1], 80),
        contacts: vec![],
    };
    let mut poses = cluster([0.45, 0.0, 0.1]);
    poses.extend(cluster([0.45, 0.3, 0.1]));
    let robust = share_of_first_cluster(poses, &evidence, &model(0.05, 0.05));
    assert!(robust < 1e-4, "robust keeps {robust}");
}

#[test]
fn a_report_no_particle_explains_moves_no_weight_under_faults() {
    // Every particle 0.5 m from the reported touch: face value, every one
    // contradicts it alike; with faults the report is most likely false and
    // the relative weights barely move.
    let evidence = Evidence {
        traversed: straight([0.0, 0.5, 0.1], [0.1, 0.5, 0.1], 10),
        contacts: vec![common::INDEX],
    };
    let mut belief = Belief::from_particles(cluster([0.45, 0.0, 0.1])).unwrap();
    let model = model(0.05, 0.05);
    let scores = palpate_belief::score_particles(
        &belief,
        &evidence,
        &fixture().robot,
        &model,
        &no_resampling(),
    )
    .unwrap();
    let (lo, hi) = scores.iter().fold((f64::MAX, f64::MIN), |(lo, hi), s| {
        (lo.min(s.log_likelihood), hi.max(s.log_likelihood))
    });
    assert!(hi - lo < 1e-9, "spread {lo}..{hi}");
    // The false branch, where nothing was in the way: 0.05 over the
    // readings (one chain), the stop being one of them.
    assert!(hi < 0.05f64.ln() && hi > (0.05f64 / 100.0).ln(), "{hi}");
    belief.apply_scores(&scores, &no_resampling(), &mut seeded_rng(1));
    assert!(belief.log_weights().iter().all(|w| w.is_finite()));
}
