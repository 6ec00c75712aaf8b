//! Tracking the object between two captures of the same camera: the pose
//! that explains an earlier cloud, refined by ICP against a new cloud, tells
//! how far the object moved in between (beyond the paper, whose mug is
//! glued; docs/faults.md).
//!
//! Both clouds come through the same miscalibrated camera, so the motion
//! `tracked * start^-1` is measured in the believed world frame. Its
//! translation is the true one turned by the calibration's rotation error.
//! The errors do not cancel, but a push of a few centimetres is still seen
//! as one.

use palpate_geometry::rng::SeededRng;
use palpate_geometry::{Point3, Pose, Real};

use super::icp::{IcpSettings, refine};
use super::params::FitParams;
use super::scene;
use super::surface::SurfaceModel;
use super::{FitError, sample_model, validate};
use palpate_geometry::point_cloud::PointCloud;

/// Correspondence range of the coarse pass (m): a push of several
/// centimetres leaves most points farther from the start pose's surface than
/// the fit's 1 cm.
const COARSE_MAX_DISTANCE_M: Real = 0.05;
/// Huber threshold of the coarse pass (m).
const COARSE_HUBER_M: Real = 0.005;
/// Gauss-Newton iterations of each pass (a fit's ICP starts within a few
/// millimetres and needs fewer).
const TRACK_ITERATIONS: usize = 30;

/// The result of [`track_pose`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackedPose {
    /// `world_from_object` explaining the new cloud.
    pub pose: Pose,
    /// Fraction of the new cloud's object points on the model's surface at
    /// `pose` (within `accept_distance_m`, normals agreeing).
    pub inlier_fraction: Real,
}

/// Refines `start` (a pose that explained an earlier cloud) against
/// `cloud_world`, seen from `viewpoint`: the table is removed and the
/// object's cluster kept as for a fit, then point-to-plane ICP runs from
/// `start`, first with a wide correspondence range, then with the fit's
/// settings (no free-space check). Directions the
/// points do not constrain, such as the spin of a mug whose handle is hidden,
/// keep their start value.
///
/// # Errors
/// Invalid params, too few object points, or an ICP that did not converge
/// to a finite pose ([`FitError::InvalidInput`] naming `start`).
pub fn track_pose<M: SurfaceModel + ?Sized>(
    cloud_world: &PointCloud,
    viewpoint: &Point3<Real>,
    model: &M,
    start: &Pose,
    params: &FitParams,
    rng: &mut SeededRng,
) -> Result<TrackedPose, FitError> {
    validate(params)?;
    let (_, centre, diameter) = sample_model(model, params, rng)?;
    let scene = scene::prepare(&cloud_world.points, viewpoint, params, rng);
    if scene.oriented.len() < params.min_scene_points {
        return Err(FitError::TooFewScenePoints {
            found: scene.oriented.len(),
            required: params.min_scene_points,
        });
    }
    let fine = IcpSettings {
        iterations: TRACK_ITERATIONS.max(params.icp_iterations),
        max_distance: params.icp_max_distance_m,
        huber: params.icp_huber_m,
        accept_distance: params.accept_distance_m,
        centre,
        radius: diameter / 2.0,
        min_normal_cos: params.icp_normal_max_angle_rad.cos(),
        free_space_tolerance: params.free_space_tolerance_m,
        check_free_space: false,
    };
    let coarse = IcpSettings {
        max_distance: COARSE_MAX_DISTANCE_M.max(params.icp_max_distance_m),
        huber: COARSE_HUBER_M.max(params.icp_huber_m),
        ..fine
    };
    let lost = || FitError::InvalidInput {
        field: "start",
        reason: "ICP from this pose found too few correspondences in the new cloud".into(),
    };
    let near = refine(model, &scene.oriented, &[], viewpoint, start, &coarse).ok_or_else(lost)?;
    let result =
        refine(model, &scene.oriented, &[], viewpoint, &near.pose, &fine).ok_or_else(lost)?;
    Ok(TrackedPose {
        pose: result.pose,
        inlier_fraction: result.inlier_fraction,
    })
}
