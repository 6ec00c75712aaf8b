//! A trial's setup, shared by every strategy: the capture through the
//! miscalibrated camera, the initial fit of the belief spread by the
//! calibration prior, and the first `p1`.

use palpate_belief::support::rest_on_plane;
use palpate_belief::{Belief, fit::fit_particles};
use palpate_geometry::math::{Point3, Pose, Real};
use palpate_geometry::point_cloud::PointCloud;
use palpate_geometry::rng::{SeededRng, derive_seed, seeded_rng};
use palpate_testbed::Testbed;
use rand::RngExt;

use super::recording::failure;
use crate::calibration;
use crate::records::{Failure, Setup, TrialStep};
use crate::scoring::Scorer;
use crate::tracking::{ObjectTracker, capture_believed};
use crate::world::World;

/// The stream of a trial's seed the object tracker's re-captures are drawn
/// from.
const TRACK_STREAM: u64 = 0x7AC4;

/// Captures a cloud through the miscalibrated camera, fits the initial
/// belief and spreads it by the calibration prior: the setup of trial
/// `index` (0-based), which `run_trial` runs with
/// `seeded_rng(derive_seed(derive_seed(seed, spec.seed), 0))`. Returns the
/// belief and the number of cloud points.
///
/// # Errors
/// A [`Failure`] of the capture or the fit.
pub fn initial_belief(
    world: &World,
    testbed: &Testbed,
    index: usize,
    rng: &mut SeededRng,
) -> Result<(Belief, usize), Failure> {
    fitted_belief(world, testbed, index, rng).map(|f| (f.belief, f.cloud.len()))
}

/// What the setup's capture and fit give.
struct Fitted {
    belief: Belief,
    /// The cloud, in the world frame as believed.
    cloud: PointCloud,
    /// Where the camera is believed to be.
    viewpoint: Point3<Real>,
    /// The camera, and its miscalibration, for a re-capture.
    camera: palpate_testbed::CameraParams,
    world_from_camera_error: Pose,
}

/// [`initial_belief`], with the cloud and the camera.
fn fitted_belief(
    world: &World,
    testbed: &Testbed,
    index: usize,
    rng: &mut SeededRng,
) -> Result<Fitted, Failure> {
    let scenario = world.scenario();
    let spec = &scenario.trials[index];
    let centre = scenario.world_from_object() * world.object().centroid();
    let error = calibration::error_transform(spec.linear_m, spec.angular, &centre, rng);
    let camera = scenario.camera_with_seed(rng.random::<u64>());
    let (cloud_world, viewpoint) = capture_believed(testbed, &camera, &error)
        .map_err(|e| failure(TrialStep::Capture)(e.to_string()))?;
    let fit = fit_particles(
        &cloud_world,
        &viewpoint,
        world.object().as_ref(),
        scenario.belief.particles,
        &scenario.fit,
        rng,
    )
    .map_err(|e| failure(TrialStep::Fit)(e.to_string()))?;
    let mut particles =
        scenario
            .calibration
            .spread(&fit.particles, &world.object().centroid(), rng);
    if scenario.rest_on_table {
        rest_on_plane(
            &mut particles,
            &world.object().mesh().vertices,
            scenario.table.top_z(),
        );
    }
    let belief =
        Belief::from_particles(particles).map_err(|e| failure(TrialStep::Fit)(e.to_string()))?;
    Ok(Fitted {
        belief,
        cloud: cloud_world,
        viewpoint,
        camera,
        world_from_camera_error: error,
    })
}

/// What the setup gives every strategy of a trial.
pub struct Prepared {
    /// The setup's record.
    pub setup: Setup,
    /// The initial belief.
    pub belief: Belief,
    /// Its density maximum, `p1` of every strategy's first iteration
    /// (computed once: the mean shift over every particle is not cheap).
    pub mode: Pose,
    /// Scores against the true pose.
    pub scorer: Scorer,
    /// The cloud, for the trace.
    pub cloud: PointCloud,
    /// When the scenario tracks the object, the tracker every strategy
    /// starts from.
    pub tracker: Option<ObjectTracker>,
}

/// The capture and fit every strategy shares.
pub fn setup(world: &World, index: usize, trial_seed: u64) -> Result<Prepared, Failure> {
    let scenario = world.scenario();
    let mut rng = seeded_rng(derive_seed(trial_seed, 0));
    let testbed = world
        .new_testbed()
        .map_err(|e| failure(TrialStep::Testbed)(e.to_string()))?;
    let fitted = fitted_belief(world, &testbed, index, &mut rng)?;
    let (belief, cloud) = (fitted.belief, fitted.cloud);
    let cloud_points = cloud.len();
    let truth = testbed.true_object_pose();
    let scorer = Scorer::new(truth, world.object().centroid(), *world.symmetry());
    let p1 = belief.hypotheses(scenario.belief.hypotheses, &scenario.belief, &mut rng)[0];
    let setup = Setup::Fitted {
        cloud_points,
        initial_error: scorer.error(&p1),
        belief: scorer.spread(&belief),
    };
    let tracker = if scenario.track_object {
        let tracker = ObjectTracker::new(
            world,
            &cloud,
            &fitted.viewpoint,
            fitted.camera,
            fitted.world_from_camera_error,
            &p1,
            derive_seed(trial_seed, TRACK_STREAM),
        )
        .map_err(failure(TrialStep::Fit))?;
        Some(tracker)
    } else {
        None
    };
    Ok(Prepared {
        setup,
        belief,
        mode: p1,
        scorer,
        cloud,
        tracker,
    })
}
