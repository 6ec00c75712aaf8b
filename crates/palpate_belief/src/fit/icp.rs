//! Point-to-plane ICP against the model's signed distance.
//!
//! The model answers, for a scene point `x` in the object frame, its signed
//! distance `d(x)` and the surface normal `n` (the gradient). Moving the
//! object by a small twist `(w, v)` moves `x` to `x + w x x + v`, so to first
//! order `d` becomes `d + (x x n) . w + n . v`: one linear residual per point,
//! a 6x6 Gauss-Newton system per iteration. This is point-to-plane ICP whose
//! closest-point search is the distance query itself, with no k-d tree of the
//! model.

use palpate_geometry::{
    Matrix6, Point3, Pose, Real, Translation3, UnitQuaternion, Vector3, Vector6,
};

use super::surface::{Oriented, SurfaceModel};

/// Largest translation step per iteration (m): keeps a bad linearisation
/// from throwing the pose away.
const MAX_STEP_TRANSLATION: Real = 0.02;
/// Largest rotation step per iteration (rad).
const MAX_STEP_ROTATION: Real = 0.2;
/// Levenberg damping, relative to a well-constrained direction's curvature:
/// a direction the data do not constrain (a cylinder's spin about its axis)
/// keeps its start value instead of drifting on noise.
const DAMPING: Real = 1e-3;

/// What one ICP run is told.
#[derive(Debug, Clone, Copy)]
pub(crate) struct IcpSettings {
    /// Gauss-Newton iterations at most.
    pub iterations: usize,
    /// Correspondences farther than this from the surface are outliers (m).
    pub max_distance: Real,
    /// Huber threshold of the residual (m).
    pub huber: Real,
    /// A point within this distance of the surface is an inlier (m).
    pub accept_distance: Real,
    /// Centre of a sphere holding the model (object frame).
    pub centre: Point3<Real>,
    /// Radius of that sphere (m); also the typical lever arm of rotations.
    pub radius: Real,
    /// A correspondence whose model normal and scene normal make a larger
    /// angle than this is rejected (and is no inlier): cosine of the angle.
    pub min_normal_cos: Real,
    /// Free space: a point whose line of sight passes deeper than this inside
    /// the model contradicts the pose (m).
    pub free_space_tolerance: Real,
}

/// The refined pose and how well it explains the points.
#[derive(Debug, Clone, Copy)]
pub(crate) struct IcpResult {
    /// `world_from_object`.
    pub pose: Pose,
    /// Fraction of the points within `accept_distance` of the surface with
    /// a compatible normal.
    pub inlier_fraction: Real,
    /// Fraction of the points whose line of sight from the viewpoint passes
    /// through the model: the camera could not have seen them.
    pub occluded_fraction: Real,
}

/// Refines `world_from_object` so that `points` (world frame) lie on the
/// model's surface. Correspondences on surfaces facing away from `viewpoint`
/// are ignored: the camera cannot have seen them. So are those whose normals
/// disagree: a point of a mug's rim that falls inside the wall of a pose
/// slid along the axis is near the wall's faces, but not on them. `None`
/// when the result is not finite or too few points had a correspondence.
pub(crate) fn refine<M: SurfaceModel + ?Sized>(
    model: &M,
    points: &[Oriented],
    viewpoint: &Point3<Real>,
    start: &Pose,
    settings: &IcpSettings,
) -> Option<IcpResult> {
    let mut object_from_world = start.inverse();
    for _ in 0..settings.iterations {
        let eye = object_from_world * viewpoint;
        let mut h = Matrix6::zeros();
        let mut g = Vector6::zeros();
        let mut used = 0usize;
        for o in points {
            let x = object_from_world * o.point;
            let (d, n) = model.distance_and_normal(&x);
            if !d.is_finite()
                || d.abs() > settings.max_distance
                || n.dot(&(x - eye)) > 0.0
                || n.dot(&(object_from_world.rotation * o.normal)) < settings.min_normal_cos
            {
                continue;
            }
            let w = if d.abs() <= settings.huber {
                1.0
            } else {
                settings.huber / d.abs()
            };
            let j = Vector6::new(0.0, 0.0, 0.0, n.x, n.y, n.z);
            let lever = x.coords.cross(&n);
            let j = Vector6::new(lever.x, lever.y, lever.z, j[3], j[4], j[5]);
            h += w * j * j.transpose();
            g += w * d * j;
            used += 1;
        }
        if used < 6 {
            return None;
        }
        let scale = used as Real * DAMPING;
        for k in 0..3 {
            h[(k, k)] += scale * settings.radius * settings.radius;
            h[(k + 3, k + 3)] += scale;
        }
        let step = h.cholesky()?.solve(&(-g));
        let mut w = Vector3::new(step[0], step[1], step[2]);
        let mut v = Vector3::new(step[3], step[4], step[5]);
        if w.norm() > MAX_STEP_ROTATION {
            w *= MAX_STEP_ROTATION / w.norm();
        }
        if v.norm() > MAX_STEP_TRANSLATION {
            v *= MAX_STEP_TRANSLATION / v.norm();
        }
        let delta = Pose::from_parts(Translation3::from(v), UnitQuaternion::from_scaled_axis(w));
        object_from_world = delta * object_from_world;
        if v.norm() < 1e-7 && w.norm() < 1e-6 {
            break;
        }
    }
    let pose = object_from_world.inverse();
    if !palpate_geometry::pose_is_finite(&pose) {
        return None;
    }
    let eye = object_from_world * viewpoint;
    let mut inliers = 0usize;
    let mut occluded = 0usize;
    for o in points {
        let x = object_from_world * o.point;
        let (d, n) = model.distance_and_normal(&x);
        if d.abs() <= settings.accept_distance
            && n.dot(&(object_from_world.rotation * o.normal)) >= settings.min_normal_cos
        {
            inliers += 1;
        }
        if line_of_sight_blocked(model, &x, &eye, settings) {
            occluded += 1;
        }
    }
    let n = points.len().max(1) as Real;
    Some(IcpResult {
        pose,
        inlier_fraction: inliers as Real / n,
        occluded_fraction: occluded as Real / n,
    })
}

/// Steps of the free-space march at most: the march leaves the model's
/// bounding sphere in a few sphere-tracing steps unless it grazes a surface.
const MAX_MARCH_STEPS: usize = 48;

/// True when the segment from `x` (a seen point, object frame) towards
/// `eye` enters the model deeper than the tolerance, i.e. the model at this
/// pose would hide the point. Sphere tracing: a step of the distance to the
/// surface cannot jump over it; the walk starts two accept distances off the
/// point (the point itself is on the surface) and ends where the segment
/// leaves the model's bounding sphere (or reaches the eye).
fn line_of_sight_blocked<M: SurfaceModel + ?Sized>(
    model: &M,
    x: &Point3<Real>,
    eye: &Point3<Real>,
    settings: &IcpSettings,
) -> bool {
    let to_eye = eye - x;
    let length = to_eye.norm();
    if length <= 0.0 {
        return false;
    }
    let u = to_eye / length;
    // Exit of x + s u from the bounding sphere: the larger root of
    // |x - c + s u|^2 = r^2.
    let w = x - settings.centre;
    let b = w.dot(&u);
    let disc = b * b - (w.norm_squared() - settings.radius * settings.radius);
    if disc <= 0.0 {
        return false;
    }
    let exit = (-b + disc.sqrt()).min(length);
    let min_step = 0.5 * settings.free_space_tolerance;
    let mut s = 2.0 * settings.accept_distance;
    for _ in 0..MAX_MARCH_STEPS {
        if s > exit {
            return false;
        }
        let (d, _) = model.distance_and_normal(&(x + s * u));
        if d < -settings.free_space_tolerance {
            return true;
        }
        s += d.abs().max(min_step);
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use palpate_geometry::pose_from_xyz_rpy;
    use palpate_geometry::rng::SeededRng;

    /// An axis-aligned box of half extents `h`, exact signed distance.
    struct Box3 {
        h: Vector3<Real>,
    }

    impl SurfaceModel for Box3 {
        fn distance_and_normal(&self, p: &Point3<Real>) -> (Real, Vector3<Real>) {
            let q = p.coords.abs() - self.h;
            let outside = q.sup(&Vector3::zeros());
            if outside.norm() > 0.0 {
                let n = outside.component_mul(&p.coords.map(Real::signum));
                (outside.norm(), n.normalize())
            } else {
                let k = q.imax();
                let mut n = Vector3::zeros();
                n[k] = p[k].signum();
                (q[k], n)
            }
        }

        fn sample_surface(
            &self,
            _: usize,
            _: &mut SeededRng,
        ) -> Vec<(Point3<Real>, Vector3<Real>)> {
            Vec::new()
        }
    }

    #[test]
    fn converges_from_a_small_offset() {
        let model = Box3 {
            h: Vector3::new(0.05, 0.03, 0.02),
        };
        // Points on the three faces seen from +x +y +z, object at `truth`.
        let truth = pose_from_xyz_rpy([0.4, 0.1, 0.7], [0.1, 0.2, 0.3]);
        let mut points = Vec::new();
        let mut push = |p: Point3<Real>, n: Vector3<Real>| {
            points.push(Oriented {
                point: truth * p,
                normal: truth * n,
            });
        };
        for i in 0..10 {
            for j in 0..10 {
                // Inside the faces: on an edge the normal is ambiguous.
                let (u, v) = (i as Real / 9.0 * 1.8 - 0.9, j as Real / 9.0 * 1.8 - 0.9);
                push(Point3::new(0.05, 0.03 * u, 0.02 * v), Vector3::x());
                push(Point3::new(0.05 * u, 0.03, 0.02 * v), Vector3::y());
                push(Point3::new(0.05 * u, 0.03 * v, 0.02), Vector3::z());
            }
        }
        let viewpoint = truth * Point3::new(1.0, 1.0, 1.0);
        let start = truth * pose_from_xyz_rpy([0.004, -0.003, 0.002], [0.05, -0.04, 0.06]);
        let settings = IcpSettings {
            iterations: 30,
            max_distance: 0.02,
            huber: 0.002,
            accept_distance: 0.001,
            centre: Point3::origin(),
            radius: 0.07,
            min_normal_cos: 0.5,
            free_space_tolerance: 0.001,
        };
        let result = refine(&model, &points, &viewpoint, &start, &settings).unwrap();
        let error = result.pose.inverse() * truth;
        assert!(error.translation.vector.norm() < 1e-4, "{error}");
        assert!(error.rotation.angle() < 2e-3, "{error}");
        assert!(result.inlier_fraction > 0.99);
        assert_eq!(result.occluded_fraction, 0.0);
        // Seen from behind the box, every point would be hidden by it.
        let behind = truth * Point3::new(-1.0, -1.0, -1.0);
        let hidden = refine(
            &model,
            &points,
            &behind,
            &truth,
            &IcpSettings {
                iterations: 0,
                ..settings
            },
        );
        assert!(hidden.unwrap().occluded_fraction > 0.9);
    }
}
