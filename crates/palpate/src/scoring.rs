//! What only the truth can tell: the error of an estimate and how a belief
//! sits around the true pose. The orchestrator reads the testbed's true
//! pose for these alone; nothing computed here reaches the robot.

use palpate_belief::Belief;
use palpate_geometry::math::{Point3, Pose, Real};
use palpate_geometry::symmetry::ObjectSymmetry;

use crate::records::{BeliefSpread, PoseError};

/// The one holder of the true pose in a strategy's run: scores what the
/// loop recorded, after the decisions were made (the trial's `scoring`
/// fields).
#[derive(Debug, Clone, Copy)]
pub struct Scorer {
    truth: Pose,
    centroid: Point3<Real>,
    symmetry: ObjectSymmetry,
}

impl Scorer {
    /// Scores against `truth`, errors measured at `centroid` (object
    /// frame) and taken modulo `symmetry`.
    #[must_use]
    pub fn new(truth: Pose, centroid: Point3<Real>, symmetry: ObjectSymmetry) -> Self {
        Self {
            truth,
            centroid,
            symmetry,
        }
    }

    /// The true pose, for a trace's scoring part.
    #[must_use]
    pub fn truth(&self) -> Pose {
        self.truth
    }

    /// The error of `estimate`.
    #[must_use]
    pub fn error(&self, estimate: &Pose) -> PoseError {
        pose_error(&self.centroid, &self.symmetry, estimate, &self.truth)
    }

    /// How `belief` sits around the truth.
    #[must_use]
    pub fn spread(&self, belief: &Belief) -> BeliefSpread {
        belief_spread(belief, &self.centroid, &self.symmetry, &self.truth)
    }

    /// How far the object moved from `started` to `now` (both true poses).
    #[must_use]
    pub fn displacement(&self, now: &Pose, started: &Pose) -> PoseError {
        pose_error(&self.centroid, &self.symmetry, now, started)
    }
}

/// The error of an estimate against the truth, measured at the object's
/// centroid (so a rotation about the centre shows no linear error), the
/// angular part modulo the object's `symmetry` (a symmetric solid's
/// centroid lies on its axis, so the linear part needs no such care).
#[must_use]
pub fn pose_error(
    centroid: &Point3<Real>,
    symmetry: &ObjectSymmetry,
    estimate: &Pose,
    truth: &Pose,
) -> PoseError {
    PoseError {
        linear_m: (estimate * centroid - truth * centroid).norm(),
        angular: symmetry.quaternion_distance(estimate, truth),
    }
}

/// Yaw of a pose's rotation: the heading of its x axis in the world's
/// horizontal plane (rad).
fn yaw(pose: &Pose) -> Real {
    let x = pose.rotation * nalgebra::Vector3::x();
    x.y.atan2(x.x)
}

/// The belief's spread (weighted, over all particles) and its mass near the
/// truth, with particle positions taken at the object's centroid; the yaw's
/// spread modulo the `symmetry`'s period, and none for a solid of
/// revolution, whose yaw means nothing.
#[must_use]
pub fn belief_spread(
    belief: &Belief,
    centroid: &Point3<Real>,
    symmetry: &ObjectSymmetry,
    truth: &Pose,
) -> BeliefSpread {
    // Yaw modulo a period P is the angle 2 pi yaw / P on the circle; its
    // circular spread scaled back by P / 2 pi.
    let period = symmetry.yaw_period();
    let wrap = period.map_or(1.0, |p| std::f64::consts::TAU / p);
    let weights = belief.normalized_weights();
    let true_centre = truth * centroid;
    let mut mean = nalgebra::Vector3::zeros();
    let (mut sin, mut cos) = (0.0, 0.0);
    let (mut within_1cm, mut within_2cm) = (0.0, 0.0);
    for (pose, &w) in belief.poses().iter().zip(&weights) {
        let c = pose * centroid;
        mean += w * c.coords;
        let (s, co) = (wrap * yaw(pose)).sin_cos();
        sin += w * s;
        cos += w * co;
        let d = (c - true_centre).norm();
        if d <= 0.01 {
            within_1cm += w;
        }
        if d <= 0.02 {
            within_2cm += w;
        }
    }
    let mut variance = [0.0; 3];
    for (pose, &w) in belief.poses().iter().zip(&weights) {
        let d = (pose * centroid).coords - mean;
        for (v, di) in variance.iter_mut().zip(d.iter()) {
            *v += w * di * di;
        }
    }
    // Circular standard deviation sqrt(-2 ln R) of the mean resultant
    // length R: yaw wraps, so the linear formula would see a belief
    // straddling +-pi as maximally spread.
    let resultant = sin.hypot(cos).clamp(Real::MIN_POSITIVE, 1.0);
    BeliefSpread {
        translation_std_m: variance.map(Real::sqrt),
        yaw_std_rad: period.map(|_| (-2.0 * resultant.ln()).max(0.0).sqrt() / wrap),
        ess: belief.effective_sample_size(),
        mass_within_1cm: within_1cm,
        mass_within_2cm: within_2cm,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion, Vector3};
    use palpate_geometry::symmetry::Symmetry;

    fn pose(x: Real, y: Real, yaw: Real) -> Pose {
        Pose::from_parts(
            Translation3::new(x, y, 0.0),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw),
        )
    }

    #[test]
    fn a_rotation_about_the_centroid_has_no_linear_error() {
        let c = Point3::new(0.0, 0.0, 0.05);
        let truth = Pose::identity();
        let turned = Pose::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.3),
        );
        let none = ObjectSymmetry::none();
        let e = pose_error(&c, &none, &turned, &truth);
        assert!(e.linear_m < 1e-12);
        assert!(e.angular > 0.0);
        let shifted = pose(0.03, 0.04, 0.0);
        assert!((pose_error(&c, &none, &shifted, &truth).linear_m - 0.05).abs() < 1e-12);
        // A solid of revolution turned about its axis has no error at all.
        let round = ObjectSymmetry::new(Symmetry::Revolution, c);
        assert!(pose_error(&c, &round, &turned, &truth).angular < 1e-12);
    }

    #[test]
    fn spread_of_two_particles() {
        let c = Point3::origin();
        let belief = Belief::from_particles(vec![pose(0.0, 0.0, 0.1), pose(0.03, 0.0, -0.1)])
            .expect("belief");
        let s = belief_spread(&belief, &c, &ObjectSymmetry::none(), &Pose::identity());
        assert!((s.translation_std_m[0] - 0.015).abs() < 1e-12, "{s:?}");
        assert!(s.translation_std_m[1].abs() < 1e-12);
        // Two yaws +-0.1: R = cos 0.1, sqrt(-2 ln cos 0.1) ~ 0.1.
        let yaw = s.yaw_std_rad.expect("a yaw spread");
        assert!((yaw - (-2.0 * 0.1_f64.cos().ln()).sqrt()).abs() < 1e-12);
        assert!((s.ess - 2.0).abs() < 1e-9);
        assert!((s.mass_within_1cm - 0.5).abs() < 1e-12);
        assert!((s.mass_within_2cm - 0.5).abs() < 1e-12);
    }

    #[test]
    fn yaw_spread_wraps_around_pi() {
        let belief = Belief::from_particles(vec![
            pose(0.0, 0.0, std::f64::consts::PI - 0.05),
            pose(0.0, 0.0, -std::f64::consts::PI + 0.05),
        ])
        .expect("belief");
        let s = belief_spread(
            &belief,
            &Point3::origin(),
            &ObjectSymmetry::none(),
            &Pose::identity(),
        );
        assert!(s.yaw_std_rad.is_some_and(|y| y < 0.06), "{s:?}");
    }

    #[test]
    fn yaw_spread_is_taken_modulo_the_symmetry() {
        use std::f64::consts::PI;
        // Yaws 0.05 and pi - 0.05: a half turn apart, less 0.1 rad.
        let belief = Belief::from_particles(vec![pose(0.0, 0.0, 0.05), pose(0.0, 0.0, PI - 0.05)])
            .expect("belief");
        let c = Point3::origin();
        let spread =
            |symmetry| belief_spread(&belief, &c, &symmetry, &Pose::identity()).yaw_std_rad;
        let plain = spread(ObjectSymmetry::none()).expect("a yaw spread");
        assert!(plain > 1.0, "{plain}");
        // Of order two the particles are 0.1 rad apart, as +-0.05 are.
        let half = spread(ObjectSymmetry::new(Symmetry::Order(2), c)).expect("a yaw spread");
        let expected = (-2.0 * (2.0 * 0.05_f64).cos().ln()).sqrt() / 2.0;
        assert!((half - expected).abs() < 1e-12, "{half} vs {expected}");
        // A solid of revolution has no yaw spread to report.
        assert_eq!(spread(ObjectSymmetry::new(Symmetry::Revolution, c)), None);
    }
}
