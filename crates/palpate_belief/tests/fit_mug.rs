//! The initial belief on rendered clouds of a mug on a table: accuracy
//! without calibration error, following an injected calibration error,
//! determinism, and the handle ambiguity when the handle is hidden.

mod fit_support;

use fit_support::{BODY_HEIGHT, Camera, Scene, circular_std, mug, mug_on_table, wrap, yaw_of};
use palpate_belief::fit::{FitOutcome, FitParams, fit_particles};
use palpate_geometry::object_model::ObjectModel;
use palpate_geometry::point_cloud::PointCloud;
use palpate_geometry::rng::seeded_rng;
use palpate_geometry::{Point3, Pose, Real, pose_from_xyz_rpy};

/// Particles per test belief: enough for the statistics asserted, few
/// enough for a quick debug-build test.
const PARTICLES: usize = 120;

/// Test fits: all particles from full fits (no refits), as the accuracy is
/// the fits' own.
fn params() -> FitParams {
    FitParams {
        max_full_fits: 60,
        ..FitParams::default()
    }
}

/// Renders the mug at `truth` from 0.8 m, 30 deg above the horizontal,
/// seen from the world azimuth `azimuth`.
fn render(
    model: &ObjectModel,
    truth: &Pose,
    azimuth: Real,
    seed: u64,
) -> (PointCloud, Point3<Real>) {
    render_from(model, truth, 0.8, 30.0_f64.to_radians(), azimuth, seed)
}

/// Renders the mug at `truth` from `distance`, `elevation` above the
/// horizontal, seen from the world azimuth `azimuth`.
fn render_from(
    model: &ObjectModel,
    truth: &Pose,
    distance: Real,
    elevation: Real,
    azimuth: Real,
    seed: u64,
) -> (PointCloud, Point3<Real>) {
    let target = truth * Point3::new(0.0, 0.0, BODY_HEIGHT / 2.0);
    let camera = Camera::looking_at(target, distance, elevation, azimuth);
    let scene = Scene {
        mesh: model.mesh(),
        world_from_object: *truth,
    };
    (scene.render(&camera, seed), camera.eye)
}

fn fit(model: &ObjectModel, cloud: &PointCloud, eye: &Point3<Real>, seed: u64) -> FitOutcome {
    fit_particles(
        cloud,
        eye,
        model,
        PARTICLES,
        &params(),
        &mut seeded_rng(seed),
    )
    .expect("fit")
}

/// Translation (m) and rotation (rad) between two poses.
fn error(a: &Pose, b: &Pose) -> (Real, Real) {
    (
        (a.translation.vector - b.translation.vector).norm(),
        a.rotation.angle_to(&b.rotation),
    )
}

#[test]
fn belief_mean_is_within_1cm_5deg_without_calibration_error() {
    let model = mug();
    let side_on = std::f64::consts::FRAC_PI_2;
    // (yaw, distance, elevation, camera azimuth): three yaws with the handle
    // side-on from 0.8 m, and the testbed's default view (camera at
    // (0, 0, 1.6) looking at (0.7, 0, 0.7): 1.14 m away, 52 deg down).
    let views = [
        (0.7, 0.8, 30.0_f64, 0.7 + side_on),
        (2.9, 0.8, 30.0, 2.9 + side_on),
        (-2.0, 0.8, 30.0, -2.0 + side_on),
        (1.9, 1.14, 52.0, std::f64::consts::PI),
        (3.1, 1.14, 52.0, std::f64::consts::PI),
    ];
    for (k, (yaw, distance, elevation, azimuth)) in views.into_iter().enumerate() {
        let truth = mug_on_table(0.6, -0.1, yaw);
        let (cloud, eye) = render_from(
            model,
            &truth,
            distance,
            elevation.to_radians(),
            azimuth,
            10 + k as u64,
        );
        let outcome = fit(model, &cloud, &eye, 20 + k as u64);
        assert_eq!(outcome.particles.len(), PARTICLES);
        assert!(outcome.table.is_some());
        let belief = outcome.into_belief().expect("belief");
        assert_eq!(belief.len(), PARTICLES);
        let (dt, dr) = error(&belief.mean_pose(), &truth);
        assert!(dt < 0.01, "view {k}: mean {dt} m from the truth");
        assert!(
            dr < 5.0_f64.to_radians(),
            "view {k}: mean {} deg from the truth",
            dr.to_degrees()
        );
    }
}

#[test]
fn belief_follows_an_injected_calibration_error() {
    let model = mug();
    let truth = mug_on_table(0.55, 0.05, 1.3);
    let (cloud, eye) = render(model, &truth, 1.3 + std::f64::consts::FRAC_PI_2, 3);
    // A wrong camera pose moves the whole cloud (and the viewpoint) by
    // `error_pose`: the object then appears at error_pose * truth.
    let error_pose = pose_from_xyz_rpy([0.03, -0.04, 0.015], [0.06, -0.08, 0.2]);
    let wrong = cloud.transformed(&error_pose);
    let outcome = fit(model, &wrong, &(error_pose * eye), 4);
    let mean = outcome.into_belief().expect("belief").mean_pose();
    let (dt, dr) = error(&mean, &(error_pose * truth));
    assert!(
        dt < 0.01 && dr < 5.0_f64.to_radians(),
        "{dt} m, {} deg from the erroneous pose",
        dr.to_degrees()
    );
    let (dt_true, _) = error(&mean, &truth);
    assert!(
        dt_true > 0.04,
        "the mean should carry the error, is {dt_true} m from the truth"
    );
}

#[test]
fn same_seed_same_particles() {
    let model = mug();
    let truth = mug_on_table(0.6, 0.0, 0.3);
    let (cloud, eye) = render(model, &truth, 2.0, 5);
    let small = FitParams {
        max_full_fits: 10,
        ..FitParams::default()
    };
    let run = |seed| {
        fit_particles(&cloud, &eye, model, 30, &small, &mut seeded_rng(seed))
            .expect("fit")
            .particles
    };
    let a = run(77);
    assert_eq!(a, run(77));
    assert_ne!(a, run(78));
}

/// Yaw errors (rad, wrapped) of the particles about the truth's yaw.
fn yaw_errors(particles: &[Pose], yaw: Real) -> Vec<Real> {
    particles.iter().map(|p| wrap(yaw_of(p) - yaw)).collect()
}

#[test]
fn hidden_handle_spreads_the_yaw() {
    let model = mug();
    let yaw = 0.4;
    let truth = mug_on_table(0.6, 0.0, yaw);
    let deg = |d: Real| d.to_radians();
    // Handle side-on: the data pin the yaw.
    let (cloud, eye) = render(model, &truth, yaw + std::f64::consts::FRAC_PI_2, 40);
    let visible = circular_std(&yaw_errors(&fit(model, &cloud, &eye, 50).particles, yaw));
    // Handle behind the mug: any yaw that keeps it hidden fits the cloud.
    let (cloud, eye) = render(model, &truth, yaw + std::f64::consts::PI, 41);
    let hidden = circular_std(&yaw_errors(&fit(model, &cloud, &eye, 51).particles, yaw));
    assert!(
        visible < deg(5.0),
        "visible handle: yaw std {} deg",
        visible.to_degrees()
    );
    assert!(
        hidden > 5.0 * visible && hidden > deg(20.0),
        "hidden handle: yaw std {} deg vs {} deg visible",
        hidden.to_degrees(),
        visible.to_degrees()
    );
    // The fits themselves (no jitter): spread over the yaws that hide the
    // handle, none with the handle towards the camera (the free-space check
    // rejects a handle the camera would have seen).
    let unjittered = FitParams {
        jitter_scale: 0.0,
        min_jitter_translation_m: 0.0,
        min_jitter_rotation_rad: 0.0,
        ..params()
    };
    let fits = fit_particles(
        &cloud,
        &eye,
        model,
        PARTICLES,
        &unjittered,
        &mut seeded_rng(51),
    )
    .expect("fit")
    .particles;
    let errors = yaw_errors(&fits, yaw);
    let spread = circular_std(&errors);
    assert!(
        spread > deg(15.0),
        "the fits' yaw std is only {} deg",
        spread.to_degrees()
    );
    let beyond_120 = errors.iter().filter(|e| e.abs() > deg(120.0)).count();
    assert_eq!(beyond_120, 0, "a fit turned the handle towards the camera");
}
