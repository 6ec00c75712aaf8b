//! Reach robustness: whether the arm still gets a plan to a grasp when the
//! object stands where a fitted belief's hypotheses put it, not at its
//! nominal pose.
//!
//! A trial plans to the grasp at a hypothesis `p1..pk` of the belief the
//! camera's fit gave, centimetres from the nominal pose. A grasp whose
//! pre-grasp skims the table, or that the arm reaches only at the edge of
//! its workspace, is refused there (`goal_in_collision`,
//! `goal_unreachable`, `no_path`) although it is reachable at the nominal
//! pose. So each shortlisted grasp is planned to, with the scenario's own
//! planner from the start configuration, at [`ReachRobustness::draws`]
//! object poses perturbed at that scale, and the fraction planned is its
//! reach. For a symmetric object each perturbed pose is first taken to its
//! equivalent nearest the grasp, as a trial's goal is.

use std::sync::Arc;

use palpate_geometry::math::{Point3, Pose, Real};
use palpate_geometry::object_model::ObjectModel;
use palpate_geometry::rng::seeded_rng;
use palpate_geometry::symmetry::ObjectSymmetry;
use palpate_kinematics::{Model, RobotParts};
use palpate_planner::reach::{
    Environment, HandGoal, ReachError, ReachOutcome, ReachPlanner, ReachQuery,
};

use super::perturb::perturbation;
use crate::scenario::Scenario;

/// How the grasps' reach is measured.
#[derive(Debug, Clone, PartialEq)]
pub struct ReachRobustness {
    /// Perturbed object poses planned to per grasp (0: reach not measured,
    /// every grasp's reach counted as 1).
    pub draws: usize,
    /// Largest displacement of the object's centroid (m), uniform in a
    /// ball: a fitted belief's hypotheses lie a few centimetres from the
    /// truth, itself a few from the nominal pose.
    pub linear_m: Real,
    /// Largest rotation about the centroid (rad), about a uniform axis.
    pub angular_rad: Real,
    /// Verified grasps (the best by robustness) whose reach is measured;
    /// the best `top` of them by robustness times reach are kept.
    pub candidates: usize,
}

impl Default for ReachRobustness {
    fn default() -> Self {
        Self {
            draws: 8,
            linear_m: 0.05,
            angular_rad: 0.1,
            candidates: 8,
        }
    }
}

/// What every reach measurement of one search shares.
pub(super) struct ReachCheck<'a> {
    scenario: &'a Scenario,
    model: Arc<Model>,
    parts: &'a RobotParts,
    object: Arc<ObjectModel>,
    symmetry: ObjectSymmetry,
    start: &'a [Real],
    spec: &'a ReachRobustness,
}

impl<'a> ReachCheck<'a> {
    pub(super) fn new(
        scenario: &'a Scenario,
        model: &Model,
        parts: &'a RobotParts,
        object: Arc<ObjectModel>,
        start: &'a [Real],
        spec: &'a ReachRobustness,
    ) -> Self {
        Self {
            scenario,
            model: Arc::new(model.clone()),
            parts,
            symmetry: scenario.object_symmetry(&object),
            object,
            start,
            spec,
        }
    }

    /// The fraction of the draws at which the planner finds a reach to the
    /// grasp's pre-grasp (`object_from_palm`, the hand at `pregrasp`), each
    /// with a fresh planner and a stream from `seed`.
    pub(super) fn fraction(
        &self,
        object_from_palm: &Pose,
        pregrasp: &[(usize, Real)],
        seed: u64,
    ) -> Result<Real, ReachError> {
        let spec = self.spec;
        if spec.draws == 0 {
            return Ok(1.0);
        }
        let mut rng = seeded_rng(seed);
        let nominal = self.scenario.world_from_object();
        let reference = nominal * object_from_palm;
        let centroid: Point3<Real> = self.object.centroid();
        let mut planner = ReachPlanner::new(
            self.model.clone(),
            self.parts,
            self.scenario.planner.clone(),
        )?;
        let table = self.scenario.table.testbed_box();
        let mut planned = 0;
        for _ in 0..spec.draws {
            let moved =
                nominal * perturbation(&mut rng, spec.linear_m, spec.angular_rad, &centroid);
            let goal = self.symmetry.nearest_equivalent(
                &moved,
                object_from_palm,
                &reference,
                self.object.bounding_radius(),
            );
            let query = ReachQuery {
                start: self.start.to_vec(),
                world_from_palm_goal: goal * object_from_palm,
                pregrasp: HandGoal::Joints(pregrasp.to_vec()),
                hypotheses: vec![goal],
                // Only the information-gain cost reads it.
                covariance_diagonal: [0.0; 6],
                information_gain: None,
                touch_risk: None,
            };
            let environment = Environment {
                world_from_table: table.world_from_table,
                table_half_extents: table.half_extents,
                object: self.object.clone(),
                world_from_object: goal,
            };
            if matches!(
                planner.plan(&query, &environment, &mut rng)?,
                ReachOutcome::Planned(_)
            ) {
                planned += 1;
            }
        }
        Ok(planned as Real / spec.draws as Real)
    }
}
