//! The touch risk of a configuration: the fraction of a sample of
//! object-pose hypotheses whose object the robot would touch there, and the
//! path term it gives A* (`regrasp-tr`, docs/information.md).
//!
//! The robot is covered by spheres ([`sphere_cover`]: each collision
//! primitive by balls as thick as its thinnest half-extent, spaced no more
//! than a radius apart) and a sphere touches the object at a hypothesis when
//! the object's signed distance at its centre is below its radius. A
//! configuration touches a hypothesis when one of its spheres does: the
//! touched fraction `T(x)` over equally weighted hypotheses (particles
//! drawn from the belief by weight) is the probability, under the belief,
//! that the robot is in contact at `x`.
//!
//! The path term of a motion from `x` to `x'` is `kappa max(0, T(x') -
//! T(x))`: the probability mass the motion newly enters, priced at `kappa`
//! metres of path per touch. Summed along a path it is the total rise of
//! `T`, which equals the probability that the path touches at all when the
//! touched sets are nested (an approach that only ever goes deeper into the
//! belief) and bounds it from above otherwise. It is additive, so A* and
//! the smoother can minimise it with the path length; the plain objective
//! is `kappa = 0`.

use palpate_geometry::convert::point_from_glam;
use palpate_geometry::math::{Point3, Pose, Real, Vector3};
use palpate_geometry::object_model::ObjectModel;
use palpate_kinematics::{FkScratch, LinkId};
use parry3d_f64::shape::SharedShape;
use std::sync::Arc;

use super::robot::RobotGeometry;

/// The object-pose hypotheses the touch risk is read against, and its price.
#[derive(Debug, Clone)]
pub struct TouchRisk {
    /// The object model (its signed-distance grid is read).
    pub object: Arc<ObjectModel>,
    /// Equally weighted object poses in the world (a draw from the belief).
    pub world_from_objects: Vec<Pose>,
    /// `kappa`: metres of path one expected touch is worth (> 0).
    pub metres_per_touch: Real,
}

/// A ball of the robot's sphere cover, in its primitive's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoverSphere {
    /// Centre in the primitive's (parry shape's) frame.
    pub centre: Point3<Real>,
    /// Radius (m).
    pub radius: Real,
}

/// Balls covering `shape` approximately: a ball as itself; a cuboid, a
/// cylinder or a capsule by balls of radius `r`, its thinnest half-extent,
/// centred inside it on a grid spaced at most `r` apart per axis, so that
/// every point of a cuboid lies within `sqrt(3) r` of a centre (a corner;
/// a face within `sqrt(1.5) r`): the cover misses at most `0.73 r` at the
/// corners, 7 mm for Justin's finger links. Any other shape is covered by
/// its enclosing ball of `bounding_radius`.
#[must_use]
pub fn sphere_cover(shape: &SharedShape, bounding_radius: Real) -> Vec<CoverSphere> {
    if let Some(ball) = shape.as_ball() {
        return vec![CoverSphere {
            centre: Point3::origin(),
            radius: ball.radius,
        }];
    }
    if let Some(cuboid) = shape.as_cuboid() {
        let h = cuboid.half_extents;
        let r = h.min_element();
        let [xs, ys, zs] = [h.x, h.y, h.z].map(|half| axis_positions(half, r));
        return grid_cover([&xs, &ys, &zs], r, |_| true);
    }
    if let Some(cylinder) = shape.as_cylinder() {
        // Parry's cylinder stands on its y axis.
        let (r, hh) = (cylinder.radius, cylinder.half_height);
        let thickness = r.min(hh);
        let inner = r - thickness;
        // Centred on the axis: a lattice that straddled it could miss the
        // disc of centres altogether when that disc is thinner than a step.
        let across = centred_positions(inner, thickness);
        let along = axis_positions(hh, thickness);
        return grid_cover([&across, &along, &across], thickness, |c| {
            (c.x * c.x + c.z * c.z).sqrt() <= inner + 1e-12
        });
    }
    if let Some(capsule) = shape.as_capsule() {
        let (a, b) = (
            point_from_glam(capsule.segment.a),
            point_from_glam(capsule.segment.b),
        );
        let r = capsule.radius;
        let steps = (((b - a).norm() / r).ceil() as usize).max(1);
        return (0..=steps)
            .map(|i| CoverSphere {
                centre: a + (b - a) * (i as Real / steps as Real),
                radius: r,
            })
            .collect();
    }
    vec![CoverSphere {
        centre: Point3::origin(),
        radius: bounding_radius,
    }]
}

/// Positions along an axis of half-length `half` for balls of radius `r`:
/// from `-(half - r)` to `half - r`, at most `r` apart.
fn axis_positions(half: Real, r: Real) -> Vec<Real> {
    let span = (half - r).max(0.0);
    if span == 0.0 {
        return vec![0.0];
    }
    let steps = ((2.0 * span / r).ceil() as usize).max(1);
    (0..=steps)
        .map(|i| -span + 2.0 * span * i as Real / steps as Real)
        .collect()
}

/// Positions from `-extent` to `extent` at most `r` apart, 0 among them.
fn centred_positions(extent: Real, r: Real) -> Vec<Real> {
    let n = (extent / r).ceil() as i64;
    if n <= 0 {
        return vec![0.0];
    }
    let step = extent / n as Real;
    (-n..=n).map(|k| k as Real * step).collect()
}

/// Balls of radius `r` centred on the grid of the three axes' positions,
/// keeping the centres `keep` accepts.
fn grid_cover(
    [xs, ys, zs]: [&[Real]; 3],
    r: Real,
    keep: impl Fn(&Point3<Real>) -> bool,
) -> Vec<CoverSphere> {
    let mut cover = Vec::new();
    for &x in xs {
        for &y in ys {
            for &z in zs {
                let centre = Point3::new(x, y, z);
                if keep(&centre) {
                    cover.push(CoverSphere { centre, radius: r });
                }
            }
        }
    }
    cover
}

/// One primitive's link and frame, its cover and the ball enclosing it
/// (for a cheap rejection).
#[derive(Debug, Clone)]
struct CoveredShape {
    link: LinkId,
    link_from_shape: Pose,
    balls: Vec<CoverSphere>,
    enclosing_radius: Real,
}

/// The touched fraction `T(x)` of a [`TouchRisk`] for one robot, ready to
/// evaluate (see the module doc).
#[derive(Debug, Clone)]
pub struct TouchRiskTerm {
    risk: TouchRisk,
    /// Per hypothesis: object-from-world and the object's centroid in world.
    hypotheses: Vec<(Pose, Point3<Real>)>,
    covered: Vec<CoveredShape>,
    /// A ball enclosing the object at every hypothesis.
    cloud_centre: Point3<Real>,
    cloud_radius: Real,
}

/// Per-thread scratch of [`TouchRiskTerm::touched_fraction`]: the world
/// poses of the primitives near the hypotheses, with their index in the
/// term's covered primitives.
#[derive(Debug, Clone, Default)]
pub struct TouchScratch {
    shapes: Vec<(Pose, usize)>,
}

impl TouchRiskTerm {
    /// The term of `risk` for `geometry`'s robot.
    #[must_use]
    pub fn new(geometry: &RobotGeometry, risk: TouchRisk) -> Self {
        let centroid = risk.object.centroid();
        let hypotheses: Vec<(Pose, Point3<Real>)> = risk
            .world_from_objects
            .iter()
            .map(|p| (p.inverse(), p * centroid))
            .collect();
        let n = hypotheses.len().max(1) as Real;
        let mean: Vector3<Real> = hypotheses
            .iter()
            .map(|(_, c)| c.coords)
            .sum::<Vector3<Real>>()
            / n;
        let cloud_centre = Point3::from(mean);
        let spread = hypotheses
            .iter()
            .map(|(_, c)| (c - cloud_centre).norm())
            .fold(0.0, Real::max);
        let covered = geometry
            .shapes
            .iter()
            .map(|s| {
                let balls = sphere_cover(&s.shape, s.radius);
                let enclosing_radius = balls
                    .iter()
                    .map(|b| b.centre.coords.norm() + b.radius)
                    .fold(0.0, Real::max);
                CoveredShape {
                    link: s.link,
                    link_from_shape: s.link_from_shape,
                    balls,
                    enclosing_radius,
                }
            })
            .collect();
        Self {
            cloud_radius: spread + risk.object.bounding_radius(),
            risk,
            hypotheses,
            covered,
            cloud_centre,
        }
    }

    /// `kappa` (m per touch).
    #[must_use]
    pub fn metres_per_touch(&self) -> Real {
        self.risk.metres_per_touch
    }

    /// `T(x)` for the configuration whose forward kinematics `fk` holds (of
    /// the robot the term was made for).
    pub fn touched_fraction(&self, fk: &FkScratch, scratch: &mut TouchScratch) -> Real {
        if self.hypotheses.is_empty() {
            return 0.0;
        }
        scratch.shapes.clear();
        for (k, c) in self.covered.iter().enumerate() {
            let world_from_shape = fk.world_from_link(c.link) * c.link_from_shape;
            let origin = Point3::from(world_from_shape.translation.vector);
            if (origin - self.cloud_centre).norm() <= self.cloud_radius + c.enclosing_radius {
                scratch.shapes.push((world_from_shape, k));
            }
        }
        if scratch.shapes.is_empty() {
            return 0.0;
        }
        let object = &self.risk.object;
        let reach = object.bounding_radius();
        let shapes = &scratch.shapes;
        // A primitive whose origin is farther from the surface than its
        // enclosing radius has no ball that touches (the signed distance
        // changes by at most the distance moved): one lookup rules out all
        // its balls, which are only then placed in the object's frame.
        let touched = self
            .hypotheses
            .iter()
            .filter(|(object_from_world, centroid)| {
                shapes.iter().any(|(world_from_shape, k)| {
                    let cover = &self.covered[*k];
                    let origin = Point3::from(world_from_shape.translation.vector);
                    if (origin - centroid).norm() > reach + cover.enclosing_radius {
                        return false;
                    }
                    let object_from_shape = object_from_world * world_from_shape;
                    let local = Point3::from(object_from_shape.translation.vector);
                    object.signed_distance(&local) < cover.enclosing_radius
                        && cover.balls.iter().any(|b| {
                            object.signed_distance(&(object_from_shape * b.centre)) < b.radius
                        })
                })
            })
            .count();
        touched as Real / self.hypotheses.len() as Real
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use palpate_geometry::convert::{point_to_glam, vec_to_glam};
    use parry3d_f64::shape::{Ball, Capsule, Cuboid, Cylinder};

    /// Within `sqrt(3)` radii of some ball's centre (the cover's guarantee).
    fn covers(cover: &[CoverSphere], p: Point3<Real>) -> bool {
        cover
            .iter()
            .any(|b| (p - b.centre).norm() <= 3.0_f64.sqrt() * b.radius + 1e-12)
    }

    fn inside_all(cover: &[CoverSphere], shape: &SharedShape) -> bool {
        cover.iter().all(|b| {
            let d = shape.distance_to_local_point(point_to_glam(&b.centre), true);
            d <= 1e-12
        })
    }

    #[test]
    fn a_ball_is_its_own_cover() {
        let shape = SharedShape::new(Ball::new(0.02));
        assert_eq!(
            sphere_cover(&shape, 0.02),
            vec![CoverSphere {
                centre: Point3::origin(),
                radius: 0.02
            }]
        );
    }

    #[test]
    fn a_box_is_covered_along_its_axes_and_its_centres_lie_inside() {
        let shape = SharedShape::new(Cuboid::new(vec_to_glam(&Vector3::new(0.0335, 0.011, 0.01))));
        let cover = sphere_cover(&shape, 0.04);
        assert!(cover.iter().all(|b| b.radius == 0.01));
        assert!(inside_all(&cover, &shape));
        // Every point of the box, corners included, on a 1 mm lattice.
        let lattice =
            |h: Real| (0..=(2000.0 * h).round() as usize).map(move |i| -h + i as Real * 0.001);
        for x in lattice(0.0335) {
            for y in lattice(0.011) {
                for z in lattice(0.01) {
                    assert!(covers(&cover, Point3::new(x, y, z)), "({x}, {y}, {z})");
                }
            }
        }
    }

    #[test]
    fn cylinders_and_capsules_are_covered_along_their_axes() {
        let long = SharedShape::new(Cylinder::new(0.1, 0.06));
        let cover = sphere_cover(&long, 0.12);
        assert!(inside_all(&cover, &long));
        for y in [-0.1, -0.05, 0.0, 0.07, 0.1] {
            assert!(covers(&cover, Point3::new(0.0, y, 0.0)), "y = {y}");
        }
        let disc = SharedShape::new(Cylinder::new(0.02, 0.1));
        let cover = sphere_cover(&disc, 0.11);
        assert!(inside_all(&cover, &disc));
        assert!(covers(&cover, Point3::new(0.1, 0.0, 0.0)));
        assert!(covers(&cover, Point3::new(0.0, 0.0, -0.1)));
        // A disc of centres thinner than a step (the Barrett-like palm,
        // radius 5 cm, 8 cm long): every point within sqrt(3) radii.
        for (half_height, radius) in [(0.04, 0.05), (0.075, 0.08), (0.075, 0.12)] {
            let palm = SharedShape::new(Cylinder::new(half_height, radius));
            let cover = sphere_cover(&palm, 0.1);
            assert!(!cover.is_empty() && inside_all(&cover, &palm));
            for i in 0..=20 {
                for j in 0..=8 {
                    let angle = std::f64::consts::TAU * j as f64 / 8.0;
                    let y = -half_height + 2.0 * half_height * i as f64 / 20.0;
                    for rho in [0.0, 0.5 * radius, radius] {
                        let p = Point3::new(rho * angle.cos(), y, rho * angle.sin());
                        assert!(covers(&cover, p), "{p:?} of r {radius} h {half_height}");
                    }
                }
            }
        }
        let capsule = SharedShape::new(Capsule::new_y(0.05, 0.01));
        let cover = sphere_cover(&capsule, 0.06);
        for y in [-0.06, -0.03, 0.0, 0.04, 0.06] {
            assert!(covers(&cover, Point3::new(0.0, y, 0.0)), "y = {y}");
        }
    }
}
