//! Tracking the mug between two captures of one camera
//! (`palpate_belief::fit::track_pose`): a still mug is found where it was, a
//! pushed and turned one where it went, and a cloud without the mug is an
//! error.

mod fit_support;

use fit_support::{BODY_HEIGHT, Camera, Scene, mug, mug_on_table};
use palpate_belief::fit::{FitError, FitParams, TrackedPose, track_pose};
use palpate_geometry::point_cloud::PointCloud;
use palpate_geometry::rng::seeded_rng;
use palpate_geometry::{Point3, Pose, Real};

/// The camera of both captures: 0.8 m from the mug's first pose, 30 deg up,
/// from the side where the handle (+x of the mug) shows.
fn camera(first: &Pose) -> Camera {
    let target = first * Point3::new(0.0, 0.0, BODY_HEIGHT / 2.0);
    Camera::looking_at(target, 0.8, 30.0_f64.to_radians(), 0.6)
}

fn capture(camera: &Camera, truth: &Pose, seed: u64) -> PointCloud {
    Scene {
        mesh: mug().mesh(),
        world_from_object: *truth,
    }
    .render(camera, seed)
}

/// `start` tracked into `cloud`, seen by `camera`.
fn track(camera: &Camera, cloud: &PointCloud, start: &Pose) -> TrackedPose {
    track_pose(
        cloud,
        &camera.eye,
        mug(),
        start,
        &FitParams::default(),
        &mut seeded_rng(1),
    )
    .expect("tracked")
}

/// Distance between the poses' body centres (m) and their rotation (rad).
fn apart(a: &Pose, b: &Pose) -> (Real, Real) {
    let c = Point3::new(0.0, 0.0, BODY_HEIGHT / 2.0);
    (
        (a * c - b * c).norm(),
        (a.rotation.inverse() * b.rotation).angle(),
    )
}

#[test]
fn a_still_mug_is_found_where_it_was() {
    let first = mug_on_table(0.6, -0.2, 0.3);
    let camera = camera(&first);
    let tracked = track(&camera, &capture(&camera, &first, 2), &first);
    let (dx, dr) = apart(&tracked.pose, &first);
    assert!(dx < 0.002 && dr < 0.03, "moved {dx} m, {dr} rad");
    assert!(tracked.inlier_fraction > 0.8, "{}", tracked.inlier_fraction);
}

#[test]
fn a_pushed_and_turned_mug_is_found_where_it_went() {
    let first = mug_on_table(0.6, -0.2, 0.3);
    let pushed = mug_on_table(0.625, -0.185, 0.45);
    let camera = camera(&first);
    let tracked = track(&camera, &capture(&camera, &pushed, 3), &first);
    let (dx, dr) = apart(&tracked.pose, &pushed);
    assert!(dx < 0.003 && dr < 0.05, "off by {dx} m, {dr} rad");
    let (moved, _) = apart(&first, &pushed);
    assert!(moved > 0.025, "the push is larger than the tolerance");
}

#[test]
fn a_cloud_without_the_mug_is_an_error() {
    let first = mug_on_table(0.6, -0.2, 0.3);
    let err = track_pose(
        &PointCloud::default(),
        &Point3::new(0.0, 0.0, 1.0),
        mug(),
        &first,
        &FitParams::default(),
        &mut seeded_rng(1),
    )
    .expect_err("nothing to track");
    assert!(matches!(err, FitError::TooFewScenePoints { .. }), "{err}");
}
