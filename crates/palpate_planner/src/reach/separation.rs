//! Separating-axis rejections that spare the collision checker parry's
//! exact tests: two convex shapes whose projections on some axis are
//! disjoint do not intersect.
//!
//! Measured at the authors' roadmap sizes, one configuration check sent
//! about 1.1 primitives to an exact test against the table and 0.85 pairs to
//! an exact self-collision test past the enclosing-ball rejection, and 94-96%
//! of those tests found the shapes apart: a link's enclosing ball is far
//! larger than the link (a 0.2 m forearm cylinder of radius 0.06 m has a ball
//! of radius 0.117 m). The extent of a ball, a cuboid or a cylinder along a
//! direction is exact and costs a few products, so a check first tries the
//! axes that usually separate (the table's faces, the line between two
//! shapes' centres, a cuboid's own faces) and calls parry only when none
//! does.
//!
//! The rejection never changes an answer: an axis is taken as separating only
//! when the gap along it exceeds [`SEPARATION_SLACK_M`], far above the
//! tolerance of parry's GJK and SAT, so parry would have found the shapes
//! apart too.

use palpate_geometry::math::{Matrix3, Real, Vector3};
use parry3d_f64::math::{Matrix as GlamMatrix, Vector as GlamVec};
use parry3d_f64::shape::{SharedShape, Triangle};

/// Smallest gap (m) along an axis taken as a separation: 1 um, many orders
/// above the rounding of the projections (about 1e-16 m at the robot's
/// scale) and above parry's GJK tolerance, so that a pair rejected here is
/// one parry reports apart.
pub(crate) const SEPARATION_SLACK_M: Real = 1e-6;

/// What the separation tests know of a collision primitive's shape: its
/// exact extent along any direction, or the enclosing ball about its frame's
/// origin when the shape is none of those below.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Extent {
    /// A ball of this radius about the origin.
    Ball(Real),
    /// A cuboid of these half-extents along the frame's axes.
    Cuboid(Vector3<Real>),
    /// A solid cylinder about the frame's y axis (parry's convention).
    Cylinder { radius: Real, half_height: Real },
    /// Any other shape, by the radius of a ball about the origin enclosing it.
    Enclosing(Real),
}

impl Extent {
    /// The extent of `shape`, whose enclosing ball about its frame's origin
    /// has radius `bounding_radius`.
    pub(crate) fn of(shape: &SharedShape, bounding_radius: Real) -> Self {
        if let Some(ball) = shape.as_ball() {
            Self::Ball(ball.radius)
        } else if let Some(cuboid) = shape.as_cuboid() {
            let h = cuboid.half_extents;
            Self::Cuboid(Vector3::new(h.x, h.y, h.z))
        } else if let Some(cylinder) = shape.as_cylinder() {
            Self::Cylinder {
                radius: cylinder.radius,
                half_height: cylinder.half_height,
            }
        } else {
            Self::Enclosing(bounding_radius)
        }
    }

    /// Half-width of the shape along the unit direction `n`, given in the
    /// shape's frame: its support distance from the frame's origin, which
    /// is the same both ways for these origin-symmetric shapes.
    #[inline]
    pub(crate) fn along(&self, n: &Vector3<Real>) -> Real {
        match *self {
            Self::Ball(r) | Self::Enclosing(r) => r,
            Self::Cuboid(h) => h.x * n.x.abs() + h.y * n.y.abs() + h.z * n.z.abs(),
            Self::Cylinder {
                radius,
                half_height,
            } => half_height * n.y.abs() + radius * (1.0 - n.y * n.y).max(0.0).sqrt(),
        }
    }
}

/// A primitive placed in the world: its extent, the rotation of its frame
/// and the position of its origin.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Placed<'a> {
    pub(crate) extent: &'a Extent,
    pub(crate) rotation: Matrix3<Real>,
    pub(crate) centre: Vector3<Real>,
}

impl Placed<'_> {
    /// Half-width along the unit world direction `n`.
    #[inline]
    fn along_world(&self, n: &Vector3<Real>) -> Real {
        match *self.extent {
            Extent::Ball(r) | Extent::Enclosing(r) => r,
            extent => extent.along(&self.rotation.tr_mul(n)),
        }
    }
}

/// True when `a` and `b` are provably apart: separated along the line
/// between their origins or along a face normal of either (when a cuboid).
/// `false` says nothing: the shapes may or may not intersect.
#[must_use]
pub(crate) fn apart(a: &Placed<'_>, b: &Placed<'_>) -> bool {
    let offset = b.centre - a.centre;
    let gap = offset.norm();
    if gap > 0.0 {
        let n = offset / gap;
        if gap - a.along_world(&n) - b.along_world(&n) > SEPARATION_SLACK_M {
            return true;
        }
    }
    face_normals_separate(a, b, &offset) || face_normals_separate(b, a, &offset)
}

/// Whether a face normal of `faces` (when a cuboid) separates it from
/// `other`; `offset` joins the two origins (its sign does not matter).
fn face_normals_separate(faces: &Placed<'_>, other: &Placed<'_>, offset: &Vector3<Real>) -> bool {
    let Extent::Cuboid(half) = *faces.extent else {
        return false;
    };
    (0..3).any(|j| {
        let axis: Vector3<Real> = faces.rotation.column(j).into_owned();
        axis.dot(offset).abs() - half[j] - other.along_world(&axis) > SEPARATION_SLACK_M
    })
}

/// True when the triangle (in some frame) is provably apart from a
/// primitive of extent `extent` whose frame has rotation `rotation` and
/// origin `centre` in that frame: separated along the triangle's normal or
/// along one of the primitive's own axes ([`own_axes_separate`]). `false`
/// says nothing.
#[must_use]
pub(crate) fn triangle_apart(
    triangle: &Triangle,
    extent: &Extent,
    rotation: &GlamMatrix,
    centre: GlamVec,
) -> bool {
    let (a, b, c) = (
        triangle.a - centre,
        triangle.b - centre,
        triangle.c - centre,
    );
    let normal = (b - a).cross(c - a);
    let length = normal.length();
    if length > 0.0 {
        let n = normal / length;
        let local = rotation.transpose() * n;
        let half_width = extent.along(&Vector3::new(local.x, local.y, local.z));
        if n.dot(a).abs() - half_width > SEPARATION_SLACK_M {
            return true;
        }
    }
    own_axes_separate(extent, rotation, (a + b + c) / 3.0, |axis| {
        let (pa, pb, pc) = (axis.dot(a), axis.dot(b), axis.dot(c));
        (pa.min(pb).min(pc), pa.max(pb).max(pc))
    })
}

/// True when the box `[mins, maxs]` (in some frame) is provably apart from
/// the primitive placed as in [`triangle_apart`]: then so is everything
/// inside the box. `false` says nothing.
#[must_use]
pub(crate) fn box_apart(
    mins: GlamVec,
    maxs: GlamVec,
    extent: &Extent,
    rotation: &GlamMatrix,
    centre: GlamVec,
) -> bool {
    let middle = (mins + maxs) * 0.5 - centre;
    let half = (maxs - mins) * 0.5;
    own_axes_separate(extent, rotation, middle, |axis| {
        let at = axis.dot(middle);
        let reach = half.dot(axis.abs());
        (at - reach, at + reach)
    })
}

/// Whether an axis of the primitive separates it from a target whose
/// interval along a unit axis `interval` gives (relative to the
/// primitive's origin), `toward` being a point of the target: a cuboid's
/// face normals; a cylinder's axis and the direction across its axis
/// toward the target; a ball's direction toward the target.
fn own_axes_separate(
    extent: &Extent,
    rotation: &GlamMatrix,
    toward: GlamVec,
    interval: impl Fn(GlamVec) -> (Real, Real),
) -> bool {
    let separates = |axis: GlamVec, half: Real| {
        let (lo, hi) = interval(axis);
        lo > half + SEPARATION_SLACK_M || hi < -half - SEPARATION_SLACK_M
    };
    match *extent {
        Extent::Cuboid(half) => (0..3).any(|j| separates(rotation.col(j), half[j])),
        Extent::Cylinder {
            radius,
            half_height,
        } => {
            let axis = rotation.col(1);
            let across = toward - axis * axis.dot(toward);
            separates(axis, half_height)
                || across
                    .try_normalize()
                    .is_some_and(|across| separates(across, radius))
        }
        Extent::Ball(radius) | Extent::Enclosing(radius) => toward
            .try_normalize()
            .is_some_and(|direction| separates(direction, radius)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use palpate_geometry::convert::pose_to_glam;
    use palpate_geometry::math::Pose;
    use palpate_geometry::rng::seeded_rng;
    use parry3d_f64::query::intersection_test;
    use rand::RngExt;

    fn shapes() -> Vec<SharedShape> {
        vec![
            SharedShape::ball(0.03),
            SharedShape::cuboid(0.05, 0.02, 0.01),
            SharedShape::cylinder(0.08, 0.03),
            SharedShape::cuboid(0.3, 0.3, 0.05),
        ]
    }

    fn random_pose(rng: &mut impl RngExt) -> Pose {
        let axis = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let t = Vector3::new(
            rng.random_range(-0.2..0.2),
            rng.random_range(-0.2..0.2),
            rng.random_range(-0.2..0.2),
        );
        Pose::new(t, axis * rng.random_range(0.0..3.0))
    }

    /// The rejection never contradicts parry: over random pairs of every
    /// kind, a pair found apart is one parry finds apart, and a fair share
    /// of parry's apart pairs are found (the test would pass vacuously
    /// otherwise).
    #[test]
    fn a_pair_found_apart_is_apart_for_parry() {
        let shapes = shapes();
        let radius = |s: &SharedShape| {
            let aabb = s.compute_local_aabb();
            aabb.maxs.length().max(aabb.mins.length())
        };
        let mut rng = seeded_rng(5);
        let (mut apart_for_parry, mut found) = (0, 0);
        for _ in 0..20_000 {
            let (i, j) = (rng.random_range(0..4), rng.random_range(0..4));
            let (pa, pb) = (random_pose(&mut rng), random_pose(&mut rng));
            let (ea, eb) = (
                Extent::of(&shapes[i], radius(&shapes[i])),
                Extent::of(&shapes[j], radius(&shapes[j])),
            );
            let (ra, rb) = (
                pa.rotation.to_rotation_matrix().into_inner(),
                pb.rotation.to_rotation_matrix().into_inner(),
            );
            let a = Placed {
                extent: &ea,
                rotation: ra,
                centre: pa.translation.vector,
            };
            let b = Placed {
                extent: &eb,
                rotation: rb,
                centre: pb.translation.vector,
            };
            let hit = intersection_test(
                &pose_to_glam(&pa),
                shapes[i].as_ref(),
                &pose_to_glam(&pb),
                shapes[j].as_ref(),
            )
            .unwrap()
            .intersecting;
            let rejected = apart(&a, &b);
            assert!(!(rejected && hit), "pair {i}-{j} at {pa} / {pb}");
            apart_for_parry += usize::from(!hit);
            found += usize::from(rejected);
        }
        assert!(apart_for_parry > 5_000, "{apart_for_parry}");
        assert!(
            found * 10 > apart_for_parry * 7,
            "{found} of {apart_for_parry}"
        );
    }

    /// The triangle rejection never contradicts parry either, and finds
    /// most of the triangles parry finds apart.
    #[test]
    fn a_triangle_found_apart_is_apart_for_parry() {
        let shapes = shapes();
        let mut rng = seeded_rng(6);
        let (mut apart_for_parry, mut found) = (0, 0);
        for _ in 0..20_000 {
            let i = rng.random_range(0..3);
            let pose = pose_to_glam(&random_pose(&mut rng));
            let mut corner = || {
                GlamVec::new(
                    rng.random_range(-0.15..0.15),
                    rng.random_range(-0.15..0.15),
                    rng.random_range(-0.15..0.15),
                )
            };
            let triangle = Triangle::new(corner(), corner(), corner());
            let extent = Extent::of(&shapes[i], 1.0);
            let rotation = GlamMatrix::from_quat(pose.rotation);
            let hit = intersection_test(
                &parry3d_f64::math::Pose::IDENTITY,
                &triangle,
                &pose,
                shapes[i].as_ref(),
            )
            .unwrap()
            .intersecting;
            let rejected = triangle_apart(&triangle, &extent, &rotation, pose.translation);
            assert!(!(rejected && hit), "shape {i} at {pose:?}, {triangle:?}");
            apart_for_parry += usize::from(!hit);
            found += usize::from(rejected);
        }
        assert!(apart_for_parry > 5_000, "{apart_for_parry}");
        assert!(found * 2 > apart_for_parry, "{found} of {apart_for_parry}");
    }

    /// A box found apart is apart for parry (then so is all it holds), and
    /// most boxes parry finds apart are found.
    #[test]
    fn a_box_found_apart_is_apart_for_parry() {
        let shapes = shapes();
        let mut rng = seeded_rng(7);
        let (mut apart_for_parry, mut found) = (0, 0);
        for _ in 0..20_000 {
            let i = rng.random_range(0..3);
            let pose = pose_to_glam(&random_pose(&mut rng));
            let mut coordinate = || rng.random_range(-0.15..0.15);
            let (x, y, z) = (coordinate(), coordinate(), coordinate());
            let mins = GlamVec::new(x, y, z);
            let maxs =
                mins + GlamVec::new(coordinate().abs(), coordinate().abs(), coordinate().abs());
            let cuboid = parry3d_f64::shape::Cuboid::new((maxs - mins) * 0.5);
            let box_pose = parry3d_f64::math::Pose::from_translation((mins + maxs) * 0.5);
            let extent = Extent::of(&shapes[i], 1.0);
            let rotation = GlamMatrix::from_quat(pose.rotation);
            let hit = intersection_test(&box_pose, &cuboid, &pose, shapes[i].as_ref())
                .unwrap()
                .intersecting;
            let rejected = box_apart(mins, maxs, &extent, &rotation, pose.translation);
            assert!(
                !(rejected && hit),
                "shape {i} at {pose:?}, box {mins} {maxs}"
            );
            apart_for_parry += usize::from(!hit);
            found += usize::from(rejected);
        }
        assert!(apart_for_parry > 5_000, "{apart_for_parry}");
        assert!(found * 2 > apart_for_parry, "{found} of {apart_for_parry}");
    }

    /// The extents are the shapes' support distances: a cuboid's along a
    /// diagonal is its half-diagonal, a cylinder's along its axis its half
    /// height and across it its radius.
    #[test]
    fn extents_are_support_distances() {
        let cuboid = Extent::Cuboid(Vector3::new(0.3, 0.2, 0.1));
        let half: Vector3<Real> = Vector3::new(0.3, 0.2, 0.1);
        assert!((cuboid.along(&half.normalize()) - half.norm()).abs() < 1e-15);
        let cylinder = Extent::Cylinder {
            radius: 0.05,
            half_height: 0.2,
        };
        assert_eq!(cylinder.along(&Vector3::y()), 0.2);
        assert_eq!(cylinder.along(&-Vector3::x()), 0.05);
    }
}
