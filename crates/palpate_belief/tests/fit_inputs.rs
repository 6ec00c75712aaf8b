//! The initial fit on bad or awkward input: typed errors instead of panics,
//! non-finite points ignored, and results independent of the thread count.

mod fit_support;

use fit_support::{BODY_HEIGHT, Camera, Scene, mug, mug_on_table};
use palpate_belief::fit::{FitError, FitParams, SurfaceModel, fit_particles};
use palpate_geometry::point_cloud::PointCloud;
use palpate_geometry::rng::{SeededRng, seeded_rng};
use palpate_geometry::{Point3, Real, Vector3};

/// Few fits: these tests are about the plumbing, not the accuracy.
fn params() -> FitParams {
    FitParams {
        max_full_fits: 8,
        ..FitParams::default()
    }
}

fn mug_cloud() -> (PointCloud, Point3<Real>) {
    let truth = mug_on_table(0.6, 0.0, 1.0);
    let target = truth * Point3::new(0.0, 0.0, BODY_HEIGHT / 2.0);
    let camera = Camera::looking_at(target, 0.8, 30.0_f64.to_radians(), 2.5);
    let scene = Scene {
        mesh: mug().mesh(),
        world_from_object: truth,
    };
    (scene.render(&camera, 7), camera.eye)
}

#[test]
fn empty_and_table_only_clouds_are_too_few_points() {
    let eye = Point3::new(0.0, 0.0, 1.2);
    let err = fit_particles(
        &PointCloud::default(),
        &eye,
        mug(),
        10,
        &params(),
        &mut seeded_rng(1),
    )
    .unwrap_err();
    assert!(
        matches!(err, FitError::TooFewScenePoints { found: 0, .. }),
        "{err}"
    );
    let table: Vec<Point3<Real>> = (0..10_000)
        .map(|i| {
            Point3::new(
                0.3 + (i % 100) as Real * 0.005,
                -0.25 + (i / 100) as Real * 0.005,
                0.72,
            )
        })
        .collect();
    let err = fit_particles(
        &PointCloud::new(table),
        &eye,
        mug(),
        10,
        &params(),
        &mut seeded_rng(1),
    )
    .unwrap_err();
    assert!(matches!(err, FitError::TooFewScenePoints { .. }), "{err}");
}

#[test]
fn bad_arguments_and_params_are_named() {
    let (cloud, eye) = mug_cloud();
    let mut rng = seeded_rng(2);
    let err = fit_particles(&cloud, &eye, mug(), 0, &params(), &mut rng).unwrap_err();
    assert!(err.to_string().contains("n_particles"), "{err}");
    let nan_eye = Point3::new(Real::NAN, 0.0, 1.0);
    let err = fit_particles(&cloud, &nan_eye, mug(), 5, &params(), &mut rng).unwrap_err();
    assert!(err.to_string().contains("viewpoint"), "{err}");
    let bad = FitParams {
        min_success_fraction: 1.5,
        ..params()
    };
    let err = fit_particles(&cloud, &eye, mug(), 5, &bad, &mut rng).unwrap_err();
    assert!(err.to_string().contains("min_success_fraction"), "{err}");
}

#[test]
fn fits_that_explain_nothing_are_reported() {
    let (cloud, eye) = mug_cloud();
    // No point can lie within a nanometre of the surface: every fit fails.
    let strict = FitParams {
        accept_distance_m: 1e-9,
        ..params()
    };
    let err = fit_particles(&cloud, &eye, mug(), 5, &strict, &mut seeded_rng(3)).unwrap_err();
    assert!(
        matches!(
            err,
            FitError::TooFewFits {
                explained: 0,
                tried: 5,
                ..
            }
        ),
        "{err}"
    );
}

/// A model whose sampler returns nothing.
struct Hollow;

impl SurfaceModel for Hollow {
    fn distance_and_normal(&self, _: &Point3<Real>) -> (Real, Vector3<Real>) {
        (1.0, Vector3::z())
    }

    fn sample_surface(&self, _: usize, _: &mut SeededRng) -> Vec<(Point3<Real>, Vector3<Real>)> {
        Vec::new()
    }
}

#[test]
fn a_model_without_surface_is_an_error() {
    let (cloud, eye) = mug_cloud();
    let err = fit_particles(&cloud, &eye, &Hollow, 5, &params(), &mut seeded_rng(4)).unwrap_err();
    assert!(matches!(err, FitError::InvalidModel { .. }), "{err}");
}

#[test]
fn non_finite_points_are_ignored() {
    let (cloud, eye) = mug_cloud();
    let mut dirty = cloud.clone();
    dirty.points.insert(0, Point3::new(Real::NAN, 0.0, 0.0));
    dirty.points.push(Point3::new(0.0, Real::INFINITY, 0.0));
    let clean = fit_particles(&cloud, &eye, mug(), 12, &params(), &mut seeded_rng(5)).unwrap();
    let with_nan = fit_particles(&dirty, &eye, mug(), 12, &params(), &mut seeded_rng(5)).unwrap();
    assert_eq!(clean.particles, with_nan.particles);
    assert!(clean.particles.iter().all(palpate_geometry::pose_is_finite));
}

#[test]
fn result_does_not_depend_on_the_thread_count() {
    let (cloud, eye) = mug_cloud();
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("thread pool")
            .install(|| fit_particles(&cloud, &eye, mug(), 40, &params(), &mut seeded_rng(6)))
            .expect("fit")
            .particles
    };
    assert_eq!(run(1), run(3));
}
