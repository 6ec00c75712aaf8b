//! Rotational symmetry of an object about its upright axis: which object
//! poses are the same object, so that a goal, an error and a belief's
//! spread can be taken modulo the symmetry.
//!
//! The axis is the object frame's `z` through the centroid: the objects
//! palpate grasps stand upright on a table, and a symmetric solid's
//! centroid lies on its axis. Two kinds are told apart:
//!
//! - [`Symmetry::Revolution`]: every turn about the axis maps the object
//!   onto itself (a bottle, a can, a bowl). Its yaw cannot be observed and
//!   means nothing.
//! - [`Symmetry::Order`]`(n)`: turns by multiples of `2 pi / n` do (a box
//!   is of order 2).
//!
//! [`ObjectSymmetry::detect`] finds it from the mesh: the object is turned
//! about the axis and every (sampled) vertex must stay on the surface,
//! within a tolerance, at a turn no finite order explains (revolution) or
//! at `2 pi / n` (order `n`).

use crate::math::{Point3, Pose, Real, Translation3, UnitQuaternion, Vector3};
use crate::metrics::quaternion_distance;
use crate::object_model::ObjectModel;

/// The kind of rotational symmetry about the upright axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Symmetry {
    /// None: every turn changes the object.
    None,
    /// A solid of revolution: every turn maps it onto itself.
    Revolution,
    /// Turns by multiples of `2 pi / n` (`n >= 2`) map it onto itself.
    Order(u32),
}

/// Turns a revolution is searched over when a nearest equivalent is chosen
/// (1 degree apart): the residual turn is physically nothing, so the grid
/// only has to make the choice deterministic and close.
pub const REVOLUTION_STEPS: u32 = 360;

/// Largest finite order [`ObjectSymmetry::detect`] tests.
pub const MAX_DETECTED_ORDER: u32 = 12;

/// Turns (rad) at which a solid of revolution is tested: none is within
/// 2 degrees of a multiple of `2 pi / n` for any `n <= 12`, so an object of
/// finite order fails at least one.
const IRRATIONAL_TURNS: [Real; 3] = [1.0, 2.0, 2.9];

/// Vertices tested at each turn, at most (every k-th of the mesh).
const DETECTION_SAMPLES: usize = 2000;

/// An object's symmetry and its axis (object frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectSymmetry {
    symmetry: Symmetry,
    /// A point of the axis (object frame); the axis is parallel to `z`.
    axis_point: Point3<Real>,
}

impl ObjectSymmetry {
    /// No symmetry: every pose is its own and only equivalent.
    #[must_use]
    pub fn none() -> Self {
        Self {
            symmetry: Symmetry::None,
            axis_point: Point3::origin(),
        }
    }

    /// `symmetry` about the vertical through `axis_point` (object frame).
    /// An order below 2 is no symmetry.
    #[must_use]
    pub fn new(symmetry: Symmetry, axis_point: Point3<Real>) -> Self {
        let symmetry = match symmetry {
            Symmetry::Order(n) if n < 2 => Symmetry::None,
            other => other,
        };
        Self {
            symmetry,
            axis_point: Point3::new(axis_point.x, axis_point.y, 0.0),
        }
    }

    /// The symmetry of `object` about the vertical through its centroid:
    /// every tested vertex, turned, lies within `tolerance_m` of the
    /// surface. Revolution when it holds at [`IRRATIONAL_TURNS`], else the
    /// largest order up to [`MAX_DETECTED_ORDER`] whose turn it holds at,
    /// else none.
    #[must_use]
    pub fn detect(object: &ObjectModel, tolerance_m: Real) -> Self {
        let axis_point = object.centroid();
        let vertices = &object.mesh().vertices;
        let stride = vertices.len().div_ceil(DETECTION_SAMPLES).max(1);
        let samples: Vec<Point3<Real>> = vertices.iter().step_by(stride).copied().collect();
        let candidate = Self::new(Symmetry::Revolution, axis_point);
        let holds_at = |angle: Real| {
            let turn = candidate.turn(angle);
            samples
                .iter()
                .all(|v| object.exact_signed_distance(&(turn * v)).abs() <= tolerance_m)
        };
        if IRRATIONAL_TURNS.iter().all(|&a| holds_at(a)) {
            return candidate;
        }
        (2..=MAX_DETECTED_ORDER)
            .rev()
            .find(|&n| holds_at(std::f64::consts::TAU / Real::from(n)))
            .map_or_else(Self::none, |n| Self::new(Symmetry::Order(n), axis_point))
    }

    /// The kind of symmetry.
    #[must_use]
    pub fn symmetry(&self) -> Symmetry {
        self.symmetry
    }

    /// The object-frame motion turning the object by `angle` (rad) about
    /// its axis.
    #[must_use]
    pub fn turn(&self, angle: Real) -> Pose {
        let about = Translation3::from(self.axis_point.coords);
        about
            * Pose::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle),
            )
            * about.inverse()
    }

    /// Every object-frame motion that maps the object onto itself
    /// (identity first); a revolution's on a grid of
    /// [`REVOLUTION_STEPS`].
    #[must_use]
    pub fn equivalents(&self) -> Vec<Pose> {
        let steps = match self.symmetry {
            Symmetry::None => 1,
            Symmetry::Revolution => REVOLUTION_STEPS,
            Symmetry::Order(n) => n,
        };
        (0..steps)
            .map(|k| self.turn(std::f64::consts::TAU * Real::from(k) / Real::from(steps)))
            .collect()
    }

    /// Of the poses equivalent to `world_from_object`, the one that puts a
    /// frame held at `object_from_tool` (a palm) nearest to
    /// `reference` (world): position distance plus the rotation angle
    /// scaled by `length_m`, the first of equals on a tie.
    #[must_use]
    pub fn nearest_equivalent(
        &self,
        world_from_object: &Pose,
        object_from_tool: &Pose,
        reference: &Pose,
        length_m: Real,
    ) -> Pose {
        let mut best = (Real::INFINITY, *world_from_object);
        for turn in self.equivalents() {
            let candidate = world_from_object * turn;
            let tool = candidate * object_from_tool;
            let d = (tool.translation.vector - reference.translation.vector).norm()
                + length_m * tool.rotation.angle_to(&reference.rotation);
            if d < best.0 {
                best = (d, candidate);
            }
        }
        best.1
    }

    /// [`quaternion_distance`] between the rotations of `estimate` and
    /// `truth`, modulo the symmetry: the least over the equivalents of
    /// `estimate` (for a revolution exactly, the tilt between the two
    /// axes).
    #[must_use]
    pub fn quaternion_distance(&self, estimate: &Pose, truth: &Pose) -> Real {
        match self.symmetry {
            Symmetry::None => quaternion_distance(&estimate.rotation, &truth.rotation),
            Symmetry::Revolution => {
                // The least rotation over `estimate * turn(t)` is the swing
                // that takes one axis onto the other; its quaternion
                // distance is 1 - cos(swing / 2).
                let a = estimate.rotation * Vector3::z();
                let b = truth.rotation * Vector3::z();
                let swing = a.angle(&b);
                1.0 - (swing / 2.0).cos()
            }
            Symmetry::Order(_) => self
                .equivalents()
                .iter()
                .map(|turn| quaternion_distance(&(estimate * turn).rotation, &truth.rotation))
                .fold(Real::INFINITY, Real::min),
        }
    }

    /// The period of the object's yaw (rad): `2 pi / n` for order `n`,
    /// `2 pi` without symmetry, `None` for a revolution (its yaw means
    /// nothing).
    #[must_use]
    pub fn yaw_period(&self) -> Option<Real> {
        match self.symmetry {
            Symmetry::None => Some(std::f64::consts::TAU),
            Symmetry::Revolution => None,
            Symmetry::Order(n) => Some(std::f64::consts::TAU / Real::from(n)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::TriangleMesh;
    use crate::object_model::SdfOptions;
    use std::f64::consts::{PI, TAU};

    /// A closed prism of `sides` around the z axis (radius `r`, height
    /// `h`), its first corner at angle `phase`, shifted by `offset`.
    fn prism(sides: usize, r: Real, h: Real, phase: Real, offset: Vector3<Real>) -> TriangleMesh {
        let mut vertices = Vec::new();
        for z in [0.0, h] {
            for k in 0..sides {
                let a = phase + TAU * k as Real / sides as Real;
                vertices.push(Point3::new(r * a.cos(), r * a.sin(), z) + offset);
            }
        }
        vertices.push(Point3::new(0.0, 0.0, 0.0) + offset);
        vertices.push(Point3::new(0.0, 0.0, h) + offset);
        let n = sides as u32;
        let (bottom, top) = (2 * n, 2 * n + 1);
        let mut triangles = Vec::new();
        for k in 0..n {
            let next = (k + 1) % n;
            let (b0, b1, t0, t1) = (k, next, n + k, n + next);
            triangles.push([b0, b1, t1]);
            triangles.push([b0, t1, t0]);
            triangles.push([bottom, b1, b0]);
            triangles.push([top, t0, t1]);
        }
        TriangleMesh {
            vertices,
            triangles,
        }
    }

    fn model(mesh: TriangleMesh) -> ObjectModel {
        let options = SdfOptions {
            cell_size_m: 0.005,
            margin_m: 0.02,
            ..SdfOptions::default()
        };
        ObjectModel::from_mesh(mesh, std::path::Path::new("prism"), &options).expect("model")
    }

    #[test]
    fn a_fine_prism_is_a_revolution_and_a_square_one_of_order_four() {
        let offset = Vector3::new(0.03, -0.02, 0.0);
        let round = model(prism(256, 0.04, 0.1, 0.0, offset));
        let found = ObjectSymmetry::detect(&round, 0.0005);
        assert_eq!(found.symmetry(), Symmetry::Revolution);
        // The axis passes through the shifted centre.
        assert!((found.axis_point - Point3::new(0.03, -0.02, 0.0)).norm() < 1e-9);
        let square = model(prism(4, 0.04, 0.1, 0.3, Vector3::zeros()));
        assert_eq!(
            ObjectSymmetry::detect(&square, 0.0005).symmetry(),
            Symmetry::Order(4)
        );
        let hexagon = model(prism(6, 0.04, 0.1, 0.0, Vector3::zeros()));
        assert_eq!(
            ObjectSymmetry::detect(&hexagon, 0.0005).symmetry(),
            Symmetry::Order(6)
        );
    }

    #[test]
    fn a_prism_without_a_turn_that_keeps_it_has_none() {
        // An irregular pentagon's corners at uneven angles.
        let vertices: Vec<Point3<Real>> = [0.0, 1.1, 2.0, 3.5, 4.9]
            .iter()
            .flat_map(|&a: &Real| {
                [0.0, 0.1].map(|z| Point3::new(0.04 * a.cos(), 0.04 * a.sin(), z))
            })
            .collect();
        // Rebuild as a prism from those corners: bottom ring then top ring.
        let bottom: Vec<Point3<Real>> = vertices.iter().step_by(2).copied().collect();
        let top: Vec<Point3<Real>> = vertices.iter().skip(1).step_by(2).copied().collect();
        let n = bottom.len() as u32;
        let mut all = bottom;
        all.extend(top);
        let c = all.iter().fold(Vector3::zeros(), |s, p| s + p.coords) / all.len() as Real;
        all.push(Point3::new(c.x, c.y, 0.0));
        all.push(Point3::new(c.x, c.y, 0.1));
        let mut triangles = Vec::new();
        for k in 0..n {
            let next = (k + 1) % n;
            triangles.push([k, next, n + next]);
            triangles.push([k, n + next, n + k]);
            triangles.push([2 * n, next, k]);
            triangles.push([2 * n + 1, n + k, n + next]);
        }
        let mesh = TriangleMesh {
            vertices: all,
            triangles,
        };
        assert_eq!(
            ObjectSymmetry::detect(&model(mesh), 0.0005).symmetry(),
            Symmetry::None
        );
    }

    #[test]
    fn an_order_below_two_is_none() {
        assert_eq!(
            ObjectSymmetry::new(Symmetry::Order(1), Point3::origin()).symmetry(),
            Symmetry::None
        );
        assert_eq!(ObjectSymmetry::none().equivalents(), vec![Pose::identity()]);
    }

    fn yawed(x: Real, y: Real, yaw: Real, tilt: Real) -> Pose {
        Pose::from_parts(
            Translation3::new(x, y, 0.0),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw)
                * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), tilt),
        )
    }

    #[test]
    fn a_revolutions_error_is_the_tilt_alone() {
        let s = ObjectSymmetry::new(Symmetry::Revolution, Point3::origin());
        let truth = yawed(0.0, 0.0, 0.0, 0.0);
        // Any yaw: no error.
        assert!(s.quaternion_distance(&yawed(0.0, 0.0, 2.4, 0.0), &truth) < 1e-12);
        // A tilt of 0.1 rad after any yaw: the tilt's distance.
        let expected = 1.0 - (0.05 as Real).cos();
        let got = s.quaternion_distance(&yawed(0.0, 0.0, 1.3, 0.1), &truth);
        assert!((got - expected).abs() < 1e-12, "{got} vs {expected}");
        // The grid search agrees with the closed form to the grid's step.
        let grid = s
            .equivalents()
            .iter()
            .map(|t| {
                quaternion_distance(&(yawed(0.0, 0.0, 1.3, 0.1) * t).rotation, &truth.rotation)
            })
            .fold(Real::INFINITY, Real::min);
        assert!(grid >= got - 1e-12 && grid - got < 1e-4, "{grid} vs {got}");
    }

    #[test]
    fn an_order_two_error_forgives_the_half_turn_only() {
        let s = ObjectSymmetry::new(Symmetry::Order(2), Point3::origin());
        let truth = Pose::identity();
        assert!(s.quaternion_distance(&yawed(0.0, 0.0, PI, 0.0), &truth) < 1e-12);
        let quarter = s.quaternion_distance(&yawed(0.0, 0.0, PI / 2.0, 0.0), &truth);
        let plain = quaternion_distance(&yawed(0.0, 0.0, PI / 2.0, 0.0).rotation, &truth.rotation);
        assert!((quarter - plain).abs() < 1e-12);
        assert_eq!(s.yaw_period(), Some(PI));
        assert_eq!(
            ObjectSymmetry::new(Symmetry::Revolution, Point3::origin()).yaw_period(),
            None
        );
    }

    #[test]
    fn the_nearest_equivalent_undoes_a_yaw_about_the_axis() {
        let axis = Point3::new(0.01, 0.02, 0.0);
        let s = ObjectSymmetry::new(Symmetry::Revolution, axis);
        let object_from_palm = Pose::translation(0.08, 0.0, 0.05);
        let nominal = Pose::translation(0.5, 0.1, 0.7);
        let reference = nominal * object_from_palm;
        // The same object, turned by 2 rad about its axis (and moved 1 cm).
        let turned = Pose::translation(0.01, 0.0, 0.0) * nominal * s.turn(2.0);
        let chosen = s.nearest_equivalent(&turned, &object_from_palm, &reference, 0.1);
        // The axis stays where the turned pose has it ...
        assert!(((chosen * axis) - (turned * axis)).norm() < 1e-12);
        // ... and the palm comes back to within the grid step of the reference.
        let palm = chosen * object_from_palm;
        assert!(palm.rotation.angle_to(&reference.rotation) <= TAU / 360.0);
        assert!((palm.translation.vector - reference.translation.vector).norm() < 0.012);
        // Without symmetry the pose is kept.
        assert_eq!(
            ObjectSymmetry::none().nearest_equivalent(&turned, &object_from_palm, &reference, 0.1),
            turned
        );
    }
}
