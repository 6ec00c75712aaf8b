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
/// A step shorter than this (m) ends the iterations.
const CONVERGED_TRANSLATION: Real = 1e-5;
/// A rotation step smaller than this (rad) ends the iterations (0.006 deg,
/// 10 um at the mug's rim).
const CONVERGED_ROTATION: Real = 1e-4;
/// The free-space march runs on at most this many of the points: the hidden
/// fraction of 100 points is known to a few percent, and a march costs up to
/// [`MAX_MARCH_STEPS`] distance queries.
const FREE_SPACE_SAMPLES: usize = 100;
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
    /// Run the free-space check (else the hidden fraction is reported as 0).
    pub check_free_space: bool,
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
    /// The same fraction of the context points (the surroundings seen past
    /// the object): the model would cover what the camera saw beyond it.
    pub context_occluded_fraction: Real,
}

/// Refines `world_from_object` so that `points` (world frame) lie on the
/// model's surface. Correspondences on surfaces facing away from `viewpoint`
/// are ignored: the camera cannot have seen them. So are those whose normals
/// disagree: a point of a mug's rim that falls inside the wall of a pose
/// slid along the axis is near the wall's faces, but not on them. `None`
/// when the result is not finite or too few points had a correspondence.
/// With the free-space check on, `context` (points seen past the object,
/// world frame) must stay visible too.
pub(crate) fn refine<M: SurfaceModel + ?Sized>(
    model: &M,
    points: &[Oriented],
    context: &[Point3<Real>],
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
            let Some((d, n)) = model.distance_and_normal_within(&x, settings.max_distance) else {
                continue;
            };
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
        // Converged: the step moves the surface by well under the noise.
        if v.norm() < CONVERGED_TRANSLATION && w.norm() < CONVERGED_ROTATION {
            break;
        }
    }
    let pose = object_from_world.inverse();
    if !palpate_geometry::pose_is_finite(&pose) {
        return None;
    }
    let eye = object_from_world * viewpoint;
    let stride = points.len().div_ceil(FREE_SPACE_SAMPLES).max(1);
    let mut inliers = 0usize;
    let (mut marched, mut occluded) = (0usize, 0usize);
    for (i, o) in points.iter().enumerate() {
        let x = object_from_world * o.point;
        let near = model.distance_and_normal_within(&x, settings.accept_distance);
        if let Some((d, n)) = near
            && d.abs() <= settings.accept_distance
            && n.dot(&(object_from_world.rotation * o.normal)) >= settings.min_normal_cos
        {
            inliers += 1;
        }
        if settings.check_free_space && i % stride == 0 {
            marched += 1;
            if line_of_sight_blocked(model, &x, &eye, settings) {
                occluded += 1;
            }
        }
    }
    let context_hidden = if settings.check_free_space {
        context
            .iter()
            .filter(|p| line_of_sight_blocked(model, &(object_from_world * *p), &eye, settings))
            .count()
    } else {
        0
    };
    Some(IcpResult {
        pose,
        inlier_fraction: inliers as Real / points.len().max(1) as Real,
        occluded_fraction: occluded as Real / marched.max(1) as Real,
        context_occluded_fraction: context_hidden as Real / context.len().max(1) as Real,
    })
}

/// Steps of the free-space march at most: the march leaves the model's
/// bounding sphere in a few sphere-tracing steps unless it grazes a surface.
const MAX_MARCH_STEPS: usize = 48;

/// True when the segment from `x` (a seen point, object frame) towards
/// `eye` enters the model deeper than the tolerance, i.e. the model at this
/// pose would hide the point. Sphere tracing: a step of the distance to the
/// surface cannot jump over it; the walk starts where the segment enters the
/// model's bounding sphere, at least two accept distances off the point (a
/// seen point is on the surface), and ends where it leaves the sphere (or
/// reaches the eye).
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
    let entry = -b - disc.sqrt();
    let min_step = 0.5 * settings.free_space_tolerance;
    let mut s = entry.max(2.0 * settings.accept_distance);
    for _ in 0..MAX_MARCH_STEPS {
        if s > exit {
            return false;
        }
        // Inside the bounding sphere; a model may skip points further than
        // its radius from the surface, and then the step is that radius.
        let d = model
            .distance_and_normal_within(&(x + s * u), settings.radius)
            .map_or(settings.radius, |(d, _)| d);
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
            check_free_space: true,
        };
        let result = refine(&model, &points, &[], &viewpoint, &start, &settings).unwrap();
        let error = result.pose.inverse() * truth;
        assert!(error.translation.vector.norm() < 1e-4, "{error}");
        assert!(error.rotation.angle() < 2e-3, "{error}");
        assert!(result.inlier_fraction > 0.99);
        assert_eq!(result.occluded_fraction, 0.0);
        // Seen from behind the box, every point would be hidden by it.
        let behind = truth * Point3::new(-1.0, -1.0, -1.0);
        // A point beyond the box, on the line of sight through it.
        let beyond = [truth * Point3::new(2.0, 2.0, 2.0)];
        let hidden = refine(
            &model,
            &points,
            &beyond,
            &behind,
            &truth,
            &IcpSettings {
                iterations: 0,
                ..settings
            },
        );
        let hidden = hidden.unwrap();
        // Near an edge the line of sight leaves through the next face less
        // than the tolerance deep: those few are not counted.
        assert!(hidden.occluded_fraction > 0.8, "{hidden:?}");
        assert_eq!(hidden.context_occluded_fraction, 1.0);
        let front = refine(&model, &points, &beyond, &viewpoint, &truth, &settings).unwrap();
        assert_eq!(front.context_occluded_fraction, 0.0);
        let covered = [truth * Point3::new(-1.0, -1.0, -1.0)];
        let through = refine(&model, &points, &covered, &viewpoint, &truth, &settings).unwrap();
        assert_eq!(through.context_occluded_fraction, 1.0);
    }
}
