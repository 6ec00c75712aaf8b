//! A simulated depth camera: rays through the (subsampled) pixels of a pinhole
//! camera cast with parry against the object at its true pose and the table,
//! with the robot's own links as occluders (their pixels are dropped, as a
//! robot's self-filter does). Depth noise grows with the square of depth and
//! pixels seen at grazing angles drop out, like a structured-light sensor.
//!
//! The caller gets the cloud in the camera frame and the camera pose the
//! robot BELIEVES: `world_from_camera_believed = world_from_camera_error *
//! world_from_camera`. The error is a world-frame transform applied on the
//! left, so a cloud mapped into the world with the believed pose shows the
//! scene moved by exactly `world_from_camera_error`: the object appears at
//! `world_from_camera_error * world_from_object_true`. That is how a trial
//! injects its initial pose error (see `palpate::calibration`).

use palpate_geometry::convert::{pose_to_glam, vec_from_glam, vec_to_glam};
use palpate_geometry::math::{Point3, Pose, Real, Translation3, UnitQuaternion, Vector3};
use palpate_geometry::point_cloud::PointCloud;
use palpate_geometry::rng::seeded_rng;
use parry3d_f64::query::{Ray, RayCast};
use parry3d_f64::shape::Cuboid;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::error::TestbedError;
use crate::testbed::Testbed;

/// The depth sensor's error model: noise, grazing dropout and range.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct DepthNoise {
    /// Depth noise: standard deviation `a * z^2` with `a` in 1/m. Default
    /// 0.0015 (about 1.5 mm at 1 m, 4 cm at 5 m, as measured for Kinect-class
    /// sensors by Khoshelham and Elberink, 2012).
    pub depth_noise_per_m: Real,
    /// Pixels whose ray meets the surface at more than this angle from the
    /// surface normal return nothing (rad). Default 1.31 (75 degrees).
    pub max_incidence_rad: Real,
    /// Nearest measurable depth (m). Default 0.5.
    pub min_range_m: Real,
    /// Farthest measurable depth (m). Default 3.5 (the Xtion's range).
    pub max_range_m: Real,
}

impl Default for DepthNoise {
    fn default() -> Self {
        Self {
            depth_noise_per_m: 0.0015,
            max_incidence_rad: 75f64.to_radians(),
            min_range_m: 0.5,
            max_range_m: 3.5,
        }
    }
}

/// Largest image width and height of the camera (pixels): every pixel is a
/// ray cast each time the camera is read.
pub const MAX_IMAGE_SIDE: u32 = 16_384;

/// A pinhole depth camera: pose, intrinsics, sampling and sensor noise. A
/// scenario's `[camera]` section is this struct (the pose written as
/// `{ xyz, rpy }`).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct CameraParams {
    /// True pose of the camera in the world: optical axis +z, x right, y down.
    /// Default: at (0, 0, 1.6) m looking at (0.7, 0, 0.7) m, above and behind
    /// a table in front of the robot (set it in the scenario).
    #[serde(with = "palpate_geometry::pose_spec::as_xyz_rpy")]
    pub world_from_camera: Pose,
    /// Focal length along x (pixels). Default 570.3 (Asus Xtion / Kinect at 640x480).
    pub fx: Real,
    /// Focal length along y (pixels). Default 570.3.
    pub fy: Real,
    /// Principal point x (pixels). Default 319.5.
    pub cx: Real,
    /// Principal point y (pixels). Default 239.5.
    pub cy: Real,
    /// Image width (pixels). Default 640.
    pub width: u32,
    /// Image height (pixels). Default 480.
    pub height: u32,
    /// Keep every `subsample`-th pixel along both axes. Default 2 (320x240 rays).
    pub subsample: u32,
    /// Sensor noise, dropout and range.
    pub noise: DepthNoise,
    /// Seed of the depth noise. Default 0. Not read from a file: a trial
    /// sets it from its own seed.
    #[serde(skip)]
    pub seed: u64,
}

impl Default for CameraParams {
    fn default() -> Self {
        Self {
            world_from_camera: CameraParams::look_at(
                &Point3::new(0.0, 0.0, 1.6),
                &Point3::new(0.7, 0.0, 0.7),
                &Vector3::z(),
            ),
            fx: 570.3,
            fy: 570.3,
            cx: 319.5,
            cy: 239.5,
            width: 640,
            height: 480,
            subsample: 2,
            noise: DepthNoise::default(),
            seed: 0,
        }
    }
}

impl CameraParams {
    /// The pose of a camera at `eye` whose optical axis (+z) points at
    /// `target`, with image "up" (-y) as close to `up` as possible.
    #[must_use]
    pub fn look_at(eye: &Point3<Real>, target: &Point3<Real>, up: &Vector3<Real>) -> Pose {
        let z = (target - eye).normalize();
        let x = z.cross(up).try_normalize(1e-12).unwrap_or_else(|| {
            // Looking along `up`: any x orthogonal to z.
            z.cross(&Vector3::x()).normalize()
        });
        let y = z.cross(&x);
        let rotation = nalgebra::Rotation3::from_basis_unchecked(&[x, y, z]);
        Pose::from_parts(
            Translation3::from(eye.coords),
            UnitQuaternion::from_rotation_matrix(&rotation),
        )
    }

    /// Every value out of its domain, as `(field, what it must be)`, in
    /// field order: the one set of rules for a camera (the scenario lists
    /// them all, [`CameraParams::validate`] stops at the first).
    #[must_use]
    pub fn problems(&self) -> Vec<(&'static str, String)> {
        let mut out = Vec::new();
        let mut check = |field: &'static str, ok: bool, value: String, rule: &str| {
            if !ok {
                out.push((field, format!("{value} must be {rule}")));
            }
        };
        let positive = |v: Real| v.is_finite() && v > 0.0;
        let non_negative = |v: Real| v.is_finite() && v >= 0.0;
        check(
            "camera.world_from_camera",
            palpate_geometry::math::pose_is_finite(&self.world_from_camera),
            "the pose".into(),
            "finite",
        );
        for (field, v) in [("camera.fx", self.fx), ("camera.fy", self.fy)] {
            check(field, positive(v), v.to_string(), "finite and > 0");
        }
        for (field, v) in [("camera.cx", self.cx), ("camera.cy", self.cy)] {
            check(field, non_negative(v), v.to_string(), "finite and >= 0");
        }
        for (field, v) in [("camera.width", self.width), ("camera.height", self.height)] {
            check(
                field,
                (1..=MAX_IMAGE_SIDE).contains(&v),
                v.to_string(),
                "in [1, 16384] (MAX_IMAGE_SIDE)",
            );
        }
        check(
            "camera.subsample",
            self.subsample >= 1,
            self.subsample.to_string(),
            "at least 1",
        );
        let n = &self.noise;
        check(
            "camera.noise.depth_noise_per_m",
            non_negative(n.depth_noise_per_m),
            n.depth_noise_per_m.to_string(),
            "finite and >= 0",
        );
        check(
            "camera.noise.max_incidence_rad",
            n.max_incidence_rad > 0.0 && n.max_incidence_rad <= std::f64::consts::FRAC_PI_2,
            n.max_incidence_rad.to_string(),
            "in (0, pi/2]",
        );
        check(
            "camera.noise.min_range_m",
            non_negative(n.min_range_m),
            n.min_range_m.to_string(),
            "finite and >= 0",
        );
        check(
            "camera.noise.max_range_m",
            n.max_range_m.is_finite() && n.max_range_m > n.min_range_m,
            n.max_range_m.to_string(),
            "finite and > min_range_m",
        );
        out
    }

    /// Checks every value is in its domain ([`CameraParams::problems`]);
    /// the error names the first field out of it.
    pub fn validate(&self) -> Result<(), TestbedError> {
        match self.problems().into_iter().next() {
            None => Ok(()),
            Some((field, reason)) => Err(TestbedError::invalid(field, reason)),
        }
    }
}

/// What the camera returns.
#[derive(Debug, Clone, PartialEq)]
pub struct Capture {
    /// The measured points, in the camera frame (m).
    pub cloud_in_camera: PointCloud,
    /// The camera pose the robot believes (true pose with the calibration
    /// error composed on the left, see the module doc).
    pub world_from_camera_believed: Pose,
}

/// What a ray hit first.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Hit {
    Scene,
    Robot,
}

impl Testbed {
    /// A depth image of the scene as the camera `camera` sees it, with the
    /// believed camera pose carrying `world_from_camera_error` (identity for
    /// a perfectly calibrated camera).
    pub fn capture(
        &self,
        camera: &CameraParams,
        world_from_camera_error: &Pose,
    ) -> Result<Capture, TestbedError> {
        camera.validate()?;
        if !palpate_geometry::math::pose_is_finite(world_from_camera_error) {
            return Err(TestbedError::invalid(
                "world_from_camera_error",
                "pose is not finite",
            ));
        }
        let object_pose = pose_to_glam(&self.true_object_pose());
        let table_pose = pose_to_glam(&self.table.world_from_table);
        let table = Cuboid::new(vec_to_glam(&self.table.half_extents));
        // Robot shapes at their simulated poses (bodies may have moved since
        // the last collision update, so poses come from the bodies).
        let robot: Vec<_> = self
            .robot
            .colliders
            .iter()
            .filter_map(|(handle, _)| {
                let collider = self.world.colliders.get(*handle)?;
                let body = &self.world.bodies[collider.parent()?];
                let pose = *body.position() * *collider.position_wrt_parent()?;
                let aabb = collider.shape().compute_aabb(&pose);
                Some((collider.shape(), pose, aabb))
            })
            .collect();

        let world_from_camera = &camera.world_from_camera;
        let origin = vec_to_glam(&world_from_camera.translation.vector);
        let noise = &camera.noise;
        let cos_max = noise.max_incidence_rad.cos();
        let mut rng = seeded_rng(camera.seed);
        let mut points = Vec::new();
        let step = camera.subsample as usize;
        for v in (0..camera.height).step_by(step) {
            for u in (0..camera.width).step_by(step) {
                // Direction with unit z in the camera frame: the time of impact is the depth.
                let d_cam = Vector3::new(
                    (Real::from(u) - camera.cx) / camera.fx,
                    (Real::from(v) - camera.cy) / camera.fy,
                    1.0,
                );
                let d_world = world_from_camera.rotation * d_cam;
                let ray = Ray::new(origin, vec_to_glam(&d_world));
                let mut best: Option<(Real, Vector3<Real>, Hit)> = None;
                let max_toi = noise.max_range_m;
                let mut consider = |hit: Option<parry3d_f64::query::RayIntersection>, what: Hit| {
                    if let Some(h) = hit
                        && best.is_none_or(|(t, _, _)| h.time_of_impact < t)
                    {
                        best = Some((h.time_of_impact, vec_from_glam(h.normal), what));
                    }
                };
                consider(
                    self.object_shape
                        .cast_ray_and_get_normal(&object_pose, &ray, max_toi, true),
                    Hit::Scene,
                );
                consider(
                    table.cast_ray_and_get_normal(&table_pose, &ray, max_toi, true),
                    Hit::Scene,
                );
                for (shape, pose, aabb) in &robot {
                    if aabb.intersects_local_ray(&ray, max_toi) {
                        consider(
                            shape.cast_ray_and_get_normal(pose, &ray, max_toi, true),
                            Hit::Robot,
                        );
                    }
                }
                let Some((depth, normal, Hit::Scene)) = best else {
                    continue;
                };
                if depth < noise.min_range_m || depth > noise.max_range_m {
                    continue;
                }
                let incidence = normal.dot(&d_world).abs() / d_world.norm();
                if incidence < cos_max {
                    continue;
                }
                let gaussian: Real = StandardNormal.sample(&mut rng);
                let z = depth + noise.depth_noise_per_m * depth * depth * gaussian;
                points.push(Point3::from(d_cam * z));
            }
        }
        Ok(Capture {
            cloud_in_camera: PointCloud::new(points),
            world_from_camera_believed: world_from_camera_error * world_from_camera,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use proptest::test_runner::RngSeed;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 64, rng_seed: RngSeed::Fixed(11), ..ProptestConfig::default() })]
        #[test]
        fn look_at_points_the_optical_axis_at_the_target(
            ex in -2.0..2.0f64, ey in -2.0..2.0f64, ez in 0.5..2.5f64,
            tx in -1.0..1.0f64, ty in -1.0..1.0f64, tz in -0.5..0.4f64,
        ) {
            let eye = Point3::new(ex, ey, ez);
            let target = Point3::new(tx, ty, tz);
            let pose = CameraParams::look_at(&eye, &target, &Vector3::z());
            let axis = pose.rotation * Vector3::z();
            prop_assert!((axis - (target - eye).normalize()).norm() < 1e-9);
            prop_assert!((pose.translation.vector - eye.coords).norm() < 1e-12);
            // Image x stays horizontal, image "up" (-y) points upwards.
            prop_assert!((pose.rotation * Vector3::x()).z.abs() < 1e-9);
            prop_assert!((pose.rotation * -Vector3::y()).z >= -1e-9);
        }
    }

    #[test]
    fn default_camera_is_valid() {
        CameraParams::default().validate().unwrap();
    }
}
