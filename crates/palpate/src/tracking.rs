//! Following an object that moves (beyond the paper, whose mug is glued;
//! docs/faults.md): after each withdrawal the camera captures the scene
//! again, the object's last tracked pose is refined by ICP against the new
//! cloud ([`palpate_belief::fit::track_pose`]), and when the object moved
//! more than the tracking noise, every particle of the belief is moved by
//! the same rigid motion. What the touches taught about the object stays
//! with it, since the particles keep their weights.
//!
//! Only the camera's view is used: the motion is measured through the same
//! miscalibrated camera as the first capture, never read from the testbed.

use palpate_belief::Belief;
use palpate_belief::fit::track_pose;
use palpate_geometry::math::{Point3, Pose, Real};
use palpate_geometry::point_cloud::PointCloud;
use palpate_geometry::rng::{derive_seed, seeded_rng};
use palpate_testbed::{CameraParams, Testbed};

use crate::records::TrackedMotion;
use crate::world::World;

/// A motion shorter than this at the object's centroid (m) is taken for
/// tracking noise and not applied.
pub const MIN_TRACKED_TRANSLATION_M: Real = 0.003;
/// A rotation smaller than this (rad) is taken for tracking noise: the spin
/// of a mug whose handle is barely visible varies by 0.01-0.03 rad between
/// two captures of a still scene (measured on development set 5).
pub const MIN_TRACKED_ROTATION_RAD: Real = 0.05;
/// A tracked pose explaining fewer of the new cloud's object points than
/// this is a lost track (a mug knocked over is no small motion of the
/// upright one): the belief is left alone.
pub const MIN_TRACKED_INLIER_FRACTION: Real = 0.5;

/// A capture through the camera miscalibrated by `world_from_camera_error`:
/// the cloud in the world frame as the robot believes it, and where it
/// believes the camera is.
///
/// # Errors
/// The testbed's, for a camera it cannot use.
pub fn capture_believed(
    testbed: &Testbed,
    camera: &CameraParams,
    world_from_camera_error: &Pose,
) -> Result<(PointCloud, Point3<Real>), palpate_testbed::TestbedError> {
    let capture = testbed.capture(camera, world_from_camera_error)?;
    let cloud = capture
        .cloud_in_camera
        .transformed(&capture.world_from_camera_believed);
    let viewpoint = Point3::from(capture.world_from_camera_believed.translation.vector);
    Ok((cloud, viewpoint))
}

/// The camera and the last tracked pose of one strategy run.
#[derive(Debug, Clone)]
pub struct ObjectTracker {
    camera: CameraParams,
    world_from_camera_error: Pose,
    /// The pose that explains the last capture the belief was aligned with.
    reference: Pose,
    /// Seeds each re-capture's depth noise.
    seed: u64,
    captures: u64,
}

impl ObjectTracker {
    /// A tracker whose reference is `estimate` (the belief's most likely
    /// pose) refined against the setup's `cloud` seen from `viewpoint`.
    /// `camera` and `world_from_camera_error` are the setup capture's.
    ///
    /// # Errors
    /// The refinement's error, as text.
    pub fn new(
        world: &World,
        cloud: &PointCloud,
        viewpoint: &Point3<Real>,
        camera: CameraParams,
        world_from_camera_error: Pose,
        estimate: &Pose,
        seed: u64,
    ) -> Result<Self, String> {
        let mut rng = seeded_rng(derive_seed(seed, 0));
        let tracked = track_pose(
            cloud,
            viewpoint,
            world.object().as_ref(),
            estimate,
            &world.scenario().fit,
            &mut rng,
        )
        .map_err(|e| e.to_string())?;
        Ok(Self {
            camera,
            world_from_camera_error,
            reference: tracked.pose,
            seed,
            captures: 0,
        })
    }

    /// Captures the scene from `testbed`, tracks the object from the
    /// reference, and moves `belief` when the object moved.
    ///
    /// # Errors
    /// The capture's or the tracking's error, or a track that explains too
    /// few points ([`MIN_TRACKED_INLIER_FRACTION`]), as text; the belief is
    /// then unchanged.
    pub fn observe(
        &mut self,
        world: &World,
        testbed: &Testbed,
        belief: &mut Belief,
    ) -> Result<TrackedMotion, String> {
        self.captures += 1;
        let seed = derive_seed(self.seed, self.captures);
        let camera = CameraParams {
            seed,
            ..self.camera.clone()
        };
        let (cloud, viewpoint) = capture_believed(testbed, &camera, &self.world_from_camera_error)
            .map_err(|e| e.to_string())?;
        let tracked = track_pose(
            &cloud,
            &viewpoint,
            world.object().as_ref(),
            &self.reference,
            &world.scenario().fit,
            &mut seeded_rng(derive_seed(seed, 1)),
        )
        .map_err(|e| e.to_string())?;
        if tracked.inlier_fraction < MIN_TRACKED_INLIER_FRACTION {
            return Err(format!(
                "the tracked pose explains {:.0}% of the object points, fewer than {:.0}%",
                100.0 * tracked.inlier_fraction,
                100.0 * MIN_TRACKED_INLIER_FRACTION
            ));
        }
        let motion = tracked.pose * self.reference.inverse();
        let centroid = world.object().centroid();
        let translation_m = (tracked.pose * centroid - self.reference * centroid).norm();
        let rotation_rad = motion.rotation.angle();
        let applied =
            translation_m >= MIN_TRACKED_TRANSLATION_M || rotation_rad >= MIN_TRACKED_ROTATION_RAD;
        if applied {
            let moved: Vec<Pose> = belief.poses().iter().map(|p| motion * p).collect();
            *belief = Belief::from_weighted(moved, belief.log_weights().to_vec())
                .map_err(|e| e.to_string())?;
            self.reference = tracked.pose;
        }
        Ok(TrackedMotion {
            translation_m,
            rotation_rad,
            inlier_fraction: tracked.inlier_fraction,
            applied,
        })
    }
}
