//! The simulated depth camera: points lie on the true surfaces, noise grows
//! with the square of depth, grazing pixels drop out, the believed pose
//! carries the calibration error, and the same seed gives the same cloud.

mod common;

use palpate_geometry::convert::{point_to_glam, pose_to_glam};
use palpate_geometry::math::{Point3, Pose, Vector3, pose_from_xyz_rpy};
use palpate_testbed::{CameraParams, DepthNoise, TableBox, Testbed, TestbedParams};
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::Cuboid;

const TABLE_TOP: f64 = 0.75;
const CUBE_HALF: f64 = 0.04;

/// A cube on a table 3 m in front of the robot, out of its reach and view.
fn scene() -> (Testbed, Pose, TableBox) {
    let table = TableBox {
        world_from_table: pose_from_xyz_rpy([3.0, 0.0, TABLE_TOP - 0.05], [0.0; 3]),
        half_extents: Vector3::new(0.5, 0.5, 0.05),
    };
    let object = pose_from_xyz_rpy([3.0, 0.0, TABLE_TOP + CUBE_HALF], [0.0, 0.0, 0.3]);
    let testbed = Testbed::new(common::setup(
        &common::justin_urdf(),
        common::cube_mesh(CUBE_HALF),
        object,
        table.clone(),
        TestbedParams::default(),
    ))
    .unwrap();
    (testbed, object, table)
}

fn camera_above(height: f64, noise: f64) -> CameraParams {
    CameraParams {
        world_from_camera: CameraParams::look_at(
            &Point3::new(3.0, 0.0, TABLE_TOP + height),
            &Point3::new(3.0, 0.0, TABLE_TOP),
            &Vector3::x(),
        ),
        noise: DepthNoise {
            depth_noise_per_m: noise,
            ..DepthNoise::default()
        },
        subsample: 4,
        ..CameraParams::default()
    }
}

/// Distance from a world point to the nearest true surface (cube or table).
fn surface_distance(p: &Point3<f64>, object: &Pose, table: &TableBox) -> f64 {
    let cube = Cuboid::new(palpate_geometry::convert::vec_to_glam(&Vector3::repeat(
        CUBE_HALF,
    )));
    let slab = Cuboid::new(palpate_geometry::convert::vec_to_glam(&table.half_extents));
    let d_cube = cube.distance_to_point(&pose_to_glam(object), point_to_glam(p), false);
    let d_table = slab.distance_to_point(
        &pose_to_glam(&table.world_from_table),
        point_to_glam(p),
        false,
    );
    d_cube.min(d_table)
}

#[test]
fn noise_free_points_lie_on_the_true_surfaces() {
    let (testbed, object, table) = scene();
    let camera = camera_above(1.0, 0.0);
    let capture = testbed.capture(&camera, &Pose::identity()).unwrap();
    assert!(
        capture.cloud_in_camera.len() > 1000,
        "{}",
        capture.cloud_in_camera.len()
    );
    let mut on_cube = 0;
    for p in &capture.cloud_in_camera.points {
        let w = camera.world_from_camera * p;
        assert!(surface_distance(&w, &object, &table) < 1e-6, "{w}");
        if w.z > TABLE_TOP + 1e-3 {
            on_cube += 1;
        }
    }
    assert!(on_cube > 50, "the cube is seen: {on_cube}");
}

/// Standard deviation of the depth error on the table top around the image centre.
fn table_depth_std(height: f64) -> f64 {
    let (testbed, _, _) = scene();
    let camera = camera_above(height, 0.0015);
    let capture = testbed.capture(&camera, &Pose::identity()).unwrap();
    let errors: Vec<f64> = capture
        .cloud_in_camera
        .points
        .iter()
        .map(|p| camera.world_from_camera * p)
        .filter(|w| (w.x - 3.0).abs() > 0.1 || w.y.abs() > 0.1) // off the cube
        .map(|w| w.z - TABLE_TOP)
        .collect();
    assert!(errors.len() > 500);
    let n = errors.len() as f64;
    (errors.iter().map(|e| e * e).sum::<f64>() / n).sqrt()
}

#[test]
fn depth_noise_grows_with_the_square_of_depth() {
    let near = table_depth_std(0.8);
    let far = table_depth_std(1.6);
    let expected_near = 0.0015 * 0.8 * 0.8;
    assert!(
        (near / expected_near - 1.0).abs() < 0.15,
        "near std {near} vs {expected_near}"
    );
    let ratio = far / near;
    assert!(
        (ratio - 4.0).abs() < 0.6,
        "std ratio {ratio} for twice the depth"
    );
}

#[test]
fn grazing_pixels_drop_out() {
    let (testbed, _, _) = scene();
    // 1 m away, 70 degrees from the table normal.
    let eye = Point3::new(3.0 - 0.94, 0.0, TABLE_TOP + 0.34);
    let look = |max_incidence_rad| CameraParams {
        world_from_camera: CameraParams::look_at(
            &eye,
            &Point3::new(3.3, 0.0, TABLE_TOP),
            &Vector3::z(),
        ),
        noise: DepthNoise {
            max_incidence_rad,
            ..DepthNoise::default()
        },
        subsample: 4,
        ..CameraParams::default()
    };
    // Angles from the table normal of the table points each camera keeps.
    let angles = |camera: &CameraParams| -> Vec<f64> {
        let capture = testbed.capture(camera, &Pose::identity()).unwrap();
        capture
            .cloud_in_camera
            .points
            .iter()
            .map(|p| camera.world_from_camera * p)
            .filter(|w| w.z < TABLE_TOP + 1e-3)
            .map(|w| (eye - w).normalize().z.acos())
            .collect()
    };
    let wide = angles(&look(85f64.to_radians()));
    let strict = angles(&look(60f64.to_radians()));
    assert!(
        wide.iter().any(|&a| a > 62f64.to_radians()),
        "the view has grazing pixels"
    );
    assert!(!strict.is_empty());
    assert!(strict.iter().all(|&a| a <= 60f64.to_radians() + 1e-9));
    assert!(strict.len() < wide.len());
}

#[test]
fn believed_pose_carries_the_calibration_error() {
    let (testbed, object, table) = scene();
    let camera = camera_above(1.0, 0.0);
    let error = pose_from_xyz_rpy([0.03, -0.02, 0.01], [0.05, 0.0, -0.1]);
    let capture = testbed.capture(&camera, &error).unwrap();
    assert_eq!(
        capture.world_from_camera_believed,
        error * camera.world_from_camera
    );
    // Mapped with the believed pose, the scene is moved by exactly the error.
    for p in capture.cloud_in_camera.points.iter().take(200) {
        let believed = capture.world_from_camera_believed * p;
        assert!(surface_distance(&(error.inverse() * believed), &object, &table) < 1e-6);
    }
}

#[test]
fn same_seed_same_cloud_other_seed_other_noise() {
    let (testbed, _, _) = scene();
    let camera = camera_above(1.0, 0.0015);
    let a = testbed.capture(&camera, &Pose::identity()).unwrap();
    let b = testbed.capture(&camera, &Pose::identity()).unwrap();
    assert_eq!(a, b);
    let other = CameraParams { seed: 7, ..camera };
    let c = testbed.capture(&other, &Pose::identity()).unwrap();
    assert_ne!(a.cloud_in_camera, c.cloud_in_camera);
}

#[test]
fn bad_camera_parameters_name_the_field() {
    let (testbed, _, _) = scene();
    let camera = CameraParams {
        fx: f64::NAN,
        ..CameraParams::default()
    };
    let err = testbed.capture(&camera, &Pose::identity()).unwrap_err();
    assert!(err.to_string().contains("camera.fx"), "{err}");
}
