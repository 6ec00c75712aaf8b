//! Separating-axis rejections that spare the collision checker parry's
//! exact tests: two convex shapes whose projections on some axis are
//! disjoint do not intersect.
//!
//! Counted at the authors' roadmap sizes, past the enclosing-ball
//! rejections one configuration check sent about 1.1 primitives to an exact
//! test against the table and 0.85 pairs to an exact self-collision test,
//! and 94-96% of those found the shapes apart; one check in 20 sent a
//! primitive to the mug's mesh test, which ran GJK on some 130 triangles.
//! A link's enclosing ball (and its box in the mug's frame) is far larger
//! than the link: a 0.2 m forearm cylinder of radius 0.06 m has a ball of
//! radius 0.117 m. The extent of a ball, a cuboid or a cylinder along a
//! direction is exact and costs a few products, so the checker first tries
//! the axes that usually separate and calls parry only when none does:
//!
//! - between two primitives ([`apart`], the table being a cuboid): the line
//!   between their origins and each one's [fixed axes](fixed_axes_separate);
//! - between a primitive and a box of the mug's hierarchy ([`box_apart`])
//!   or one of its triangles ([`triangle_apart`], also along the triangle's
//!   normal): the primitive's fixed axes and its
//!   [axis toward the target](toward_axis_separates).
//!
//! The rejection never changes an answer: an axis is taken as separating only
//! when the gap along it exceeds [`SEPARATION_SLACK_M`], far above the
//! tolerance of parry's GJK and SAT, so parry would have found the shapes
//! apart too.

use parry3d_f64::math::{Matrix as GlamMatrix, Pose as GlamPose, Vector as GlamVec};
use parry3d_f64::shape::{SharedShape, Triangle};

use palpate_geometry::math::Real;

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
    Cuboid(GlamVec),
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
            Self::Cuboid(cuboid.half_extents)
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
    pub(crate) fn along(&self, n: GlamVec) -> Real {
        match *self {
            Self::Ball(r) | Self::Enclosing(r) => r,
            Self::Cuboid(h) => h.dot(n.abs()),
            Self::Cylinder {
                radius,
                half_height,
            } => half_height * n.y.abs() + radius * (1.0 - n.y * n.y).max(0.0).sqrt(),
        }
    }

    /// Half-width along the unit direction `n` given in the frame that
    /// `rotation` maps the shape's frame into (a ball's without the
    /// rotation).
    #[inline]
    fn along_rotated(&self, rotation: &GlamMatrix, n: GlamVec) -> Real {
        match *self {
            Self::Ball(r) | Self::Enclosing(r) => r,
            extent => extent.along(rotation.transpose() * n),
        }
    }
}

/// A primitive placed in some frame: its extent, the rotation of its own
/// frame and the position of its origin.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Placed {
    pub(crate) extent: Extent,
    pub(crate) rotation: GlamMatrix,
    pub(crate) centre: GlamVec,
}

impl Placed {
    /// `extent` with its frame at `pose`.
    pub(crate) fn at(extent: Extent, pose: &GlamPose) -> Self {
        Self {
            extent,
            rotation: GlamMatrix::from_quat(pose.rotation),
            centre: pose.translation,
        }
    }

    /// Its interval along the unit direction `n`, relative to `origin`.
    #[inline]
    fn interval(&self, origin: GlamVec, n: GlamVec) -> (Real, Real) {
        let at = n.dot(self.centre - origin);
        let half = self.extent.along_rotated(&self.rotation, n);
        (at - half, at + half)
    }
}

/// True when `a` and `b` are provably apart: separated along the line
/// between their origins or along a fixed axis of either. `false` says
/// nothing: the shapes may or may not intersect.
#[must_use]
pub(crate) fn apart(a: &Placed, b: &Placed) -> bool {
    let offset = b.centre - a.centre;
    let gap = offset.length();
    if gap > 0.0 {
        let n = offset / gap;
        let reach = a.extent.along_rotated(&a.rotation, n) + b.extent.along_rotated(&b.rotation, n);
        if gap - reach > SEPARATION_SLACK_M {
            return true;
        }
    }
    fixed_axes_separate(&a.extent, &a.rotation, |n| b.interval(a.centre, n))
        || fixed_axes_separate(&b.extent, &b.rotation, |n| a.interval(b.centre, n))
}

/// True when the triangle is provably apart from the primitive `placed`
/// in the triangle's frame: separated along the triangle's normal or along
/// the primitive's fixed axes or its axis toward the triangle's centroid.
/// `false` says nothing.
#[must_use]
pub(crate) fn triangle_apart(triangle: &Triangle, placed: &Placed) -> bool {
    let Placed {
        extent,
        rotation,
        centre,
    } = placed;
    let centre = *centre;
    let (a, b, c) = (
        triangle.a - centre,
        triangle.b - centre,
        triangle.c - centre,
    );
    let normal = (b - a).cross(c - a);
    let length = normal.length();
    if length > 0.0 {
        let n = normal / length;
        if n.dot(a).abs() - extent.along_rotated(rotation, n) > SEPARATION_SLACK_M {
            return true;
        }
    }
    let interval = |axis: GlamVec| {
        let (pa, pb, pc) = (axis.dot(a), axis.dot(b), axis.dot(c));
        (pa.min(pb).min(pc), pa.max(pb).max(pc))
    };
    fixed_axes_separate(extent, rotation, interval)
        || toward_axis_separates(extent, rotation, (a + b + c) / 3.0, interval)
}

/// True when the box `[mins, maxs]` is provably apart from the primitive
/// `placed` in the box's frame: then so is everything inside the box.
/// `false` says nothing.
#[must_use]
pub(crate) fn box_apart(mins: GlamVec, maxs: GlamVec, placed: &Placed) -> bool {
    let Placed {
        extent,
        rotation,
        centre,
    } = placed;
    let middle = (mins + maxs) * 0.5 - centre;
    let half = (maxs - mins) * 0.5;
    let interval = |axis: GlamVec| {
        let at = axis.dot(middle);
        let reach = half.dot(axis.abs());
        (at - reach, at + reach)
    };
    fixed_axes_separate(extent, rotation, interval)
        || toward_axis_separates(extent, rotation, middle, interval)
}

/// Whether the target's interval along the unit `axis` (relative to the
/// primitive's origin) lies beyond the primitive's `[-half, half]`.
#[inline]
fn beyond(interval: impl Fn(GlamVec) -> (Real, Real), axis: GlamVec, half: Real) -> bool {
    let (lo, hi) = interval(axis);
    lo > half + SEPARATION_SLACK_M || hi < -half - SEPARATION_SLACK_M
}

/// Whether one of the primitive's fixed axes separates it from a target
/// whose interval along a unit axis `interval` gives (relative to the
/// primitive's origin): a cuboid's face normals, a cylinder's axis (a ball
/// has none).
fn fixed_axes_separate(
    extent: &Extent,
    rotation: &GlamMatrix,
    interval: impl Fn(GlamVec) -> (Real, Real),
) -> bool {
    match *extent {
        Extent::Cuboid(half) => (0..3).any(|j| beyond(&interval, rotation.col(j), half[j])),
        Extent::Cylinder { half_height, .. } => beyond(&interval, rotation.col(1), half_height),
        Extent::Ball(_) | Extent::Enclosing(_) => false,
    }
}

/// Whether the primitive's axis toward `toward` (a point of the target,
/// relative to the primitive's origin) separates it from the target, as in
/// [`fixed_axes_separate`]: for a cylinder the direction across its axis
/// toward the point, for a ball the direction to it (a cuboid's faces are
/// its only axes).
fn toward_axis_separates(
    extent: &Extent,
    rotation: &GlamMatrix,
    toward: GlamVec,
    interval: impl Fn(GlamVec) -> (Real, Real),
) -> bool {
    match *extent {
        Extent::Cylinder { radius, .. } => {
            let axis = rotation.col(1);
            (toward - axis * axis.dot(toward))
                .try_normalize()
                .is_some_and(|across| beyond(&interval, across, radius))
        }
        Extent::Ball(radius) | Extent::Enclosing(radius) => toward
            .try_normalize()
            .is_some_and(|direction| beyond(&interval, direction, radius)),
        Extent::Cuboid(_) => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use palpate_geometry::convert::pose_to_glam;
    use palpate_geometry::math::{Pose, Vector3};
    use palpate_geometry::rng::{SeededRng, seeded_rng};
    use parry3d_f64::query::intersection_test;
    use parry3d_f64::shape::Cuboid;
    use rand::RngExt;

    /// Random cases each test draws.
    const CASES: usize = 20_000;

    fn shapes() -> Vec<SharedShape> {
        vec![
            SharedShape::ball(0.03),
            SharedShape::cuboid(0.05, 0.02, 0.01),
            SharedShape::cylinder(0.08, 0.03),
            SharedShape::cuboid(0.3, 0.3, 0.05),
        ]
    }

    fn random_pose(rng: &mut SeededRng) -> GlamPose {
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
        pose_to_glam(&Pose::new(t, axis * rng.random_range(0.0..3.0)))
    }

    /// One of the first three `shapes` (not the table-sized cuboid) at a
    /// random pose, and its placement for the rejections.
    fn random_primitive<'a>(
        shapes: &'a [SharedShape],
        rng: &mut SeededRng,
    ) -> (&'a SharedShape, GlamPose, Placed) {
        let shape = &shapes[rng.random_range(0..3)];
        let pose = random_pose(rng);
        (shape, pose, Placed::at(Extent::of(shape, 1.0), &pose))
    }

    fn random_point(rng: &mut SeededRng) -> GlamVec {
        GlamVec::new(
            rng.random_range(-0.15..0.15),
            rng.random_range(-0.15..0.15),
            rng.random_range(-0.15..0.15),
        )
    }

    /// Draws [`CASES`] cases from `seed`, each `case` answering whether
    /// parry finds its shapes intersecting and whether the rejection found
    /// them apart; asserts that no case is both (the rejection never
    /// contradicts parry) and that the rejection finds more than `share` of
    /// the cases parry finds apart (else the first assertion would hold
    /// vacuously), of which there must be more than a quarter.
    fn agrees_with_parry(seed: u64, share: f64, case: impl Fn(&mut SeededRng) -> (bool, bool)) {
        let mut rng = seeded_rng(seed);
        let (mut apart_for_parry, mut found) = (0, 0);
        for k in 0..CASES {
            let (hit, rejected) = case(&mut rng);
            assert!(!(rejected && hit), "case {k} of seed {seed}");
            apart_for_parry += usize::from(!hit);
            found += usize::from(rejected);
        }
        assert!(apart_for_parry > CASES / 4, "{apart_for_parry}");
        assert!(
            found as f64 > share * apart_for_parry as f64,
            "{found} of {apart_for_parry}"
        );
    }

    #[test]
    fn a_pair_found_apart_is_apart_for_parry() {
        let shapes = shapes();
        let radius = |s: &SharedShape| {
            let aabb = s.compute_local_aabb();
            aabb.maxs.length().max(aabb.mins.length())
        };
        agrees_with_parry(5, 0.7, |rng| {
            let (i, j) = (rng.random_range(0..4), rng.random_range(0..4));
            let (pa, pb) = (random_pose(rng), random_pose(rng));
            let (ea, eb) = (
                Extent::of(&shapes[i], radius(&shapes[i])),
                Extent::of(&shapes[j], radius(&shapes[j])),
            );
            let hit = intersection_test(&pa, shapes[i].as_ref(), &pb, shapes[j].as_ref())
                .unwrap()
                .intersecting;
            (hit, apart(&Placed::at(ea, &pa), &Placed::at(eb, &pb)))
        });
    }

    #[test]
    fn a_triangle_found_apart_is_apart_for_parry() {
        let shapes = shapes();
        agrees_with_parry(6, 0.5, |rng| {
            let (shape, pose, placed) = random_primitive(&shapes, rng);
            let triangle = Triangle::new(random_point(rng), random_point(rng), random_point(rng));
            let hit = intersection_test(&GlamPose::IDENTITY, &triangle, &pose, shape.as_ref())
                .unwrap()
                .intersecting;
            (hit, triangle_apart(&triangle, &placed))
        });
    }

    /// A box found apart is apart for parry: then so is all it holds.
    #[test]
    fn a_box_found_apart_is_apart_for_parry() {
        let shapes = shapes();
        agrees_with_parry(7, 0.5, |rng| {
            let (shape, pose, placed) = random_primitive(&shapes, rng);
            let mins = random_point(rng);
            let maxs = mins + random_point(rng).abs();
            let cuboid = Cuboid::new((maxs - mins) * 0.5);
            let box_pose = GlamPose::from_translation((mins + maxs) * 0.5);
            let hit = intersection_test(&box_pose, &cuboid, &pose, shape.as_ref())
                .unwrap()
                .intersecting;
            (hit, box_apart(mins, maxs, &placed))
        });
    }

    /// The extents are the shapes' support distances: a cuboid's along a
    /// diagonal is its half-diagonal, a cylinder's along its axis its half
    /// height and across it its radius.
    #[test]
    fn extents_are_support_distances() {
        let half = GlamVec::new(0.3, 0.2, 0.1);
        let cuboid = Extent::Cuboid(half);
        assert!((cuboid.along(half.normalize()) - half.length()).abs() < 1e-15);
        let cylinder = Extent::Cylinder {
            radius: 0.05,
            half_height: 0.2,
        };
        assert_eq!(cylinder.along(GlamVec::Y), 0.2);
        assert_eq!(cylinder.along(-GlamVec::X), 0.05);
    }
}
