//! Grasp execution: close the fingers from the pre-grasp toward the grasp
//! configuration under a torque limit until they stop, read the contacts
//! between the hand and the object from rapier's contact manifolds, and judge
//! the grasp with the Ferrari-Canny quality.
//!
//! The judgement is the testbed's, standing in for the authors' external grasp
//! simulator: it uses the object's TRUE pose (its centre of mass for the
//! torques) because it scores the real grasp. Nothing of it flows back into
//! the robot's belief.

use palpate_geometry::math::{Point3, Real, Vector3};
use palpate_grasp::{Contact, GraspQuality, QualityParams, evaluate};
use palpate_kinematics::ChainId;
use serde::{Deserialize, Serialize};

use crate::error::TestbedError;
use crate::sensing::ContactForce;
use crate::testbed::Testbed;

/// Normal forces below this (N) do not count as a grasp contact (the
/// solver's speculative contacts carry tiny forces before touching).
const MIN_CONTACT_FORCE_N: Real = 1e-3;

/// Friction-cone edges of the quality measure (GraspIt!'s 8).
const CONE_EDGES: usize = 8;

/// One hand link's contact with the object at the end of the closure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GraspContact {
    /// The robot link (`index_link_3`, `palm`, ...).
    pub link: String,
    /// Its chain (a finger or the palm).
    pub chain: ChainId,
    /// Contact point, world frame: the normal-force-weighted mean of the
    /// link's contact points.
    pub point: Point3<Real>,
    /// Unit contact normal pointing into the object, world frame.
    pub normal: Vector3<Real>,
    /// Total normal force the link applies (N).
    pub normal_force_n: Real,
}

/// How a grasp turned out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GraspOutcome {
    /// The contacts resist any external wrench.
    ForceClosure,
    /// Enough contacts, but no force closure (or the hull failed numerically).
    NoForceClosure,
    /// Fewer than two hand links touch the object.
    TooFewContacts,
}

/// What closing the hand did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GraspReport {
    /// One contact per hand link touching the object.
    pub contacts: Vec<GraspContact>,
    /// Ferrari-Canny quality (`None` with too few contacts or a failed hull).
    pub quality: Option<GraspQuality>,
    /// The verdict.
    pub outcome: GraspOutcome,
    /// True when the fingers stopped before `grasp_timeout_secs`.
    pub fingers_stopped: bool,
    /// How long the closure took (s).
    pub duration_secs: Real,
    /// The configuration the hand ended in.
    pub final_configuration: Vec<Real>,
}

impl Testbed {
    /// Closes the hand from the current (pre-grasp) configuration: every
    /// `(q index, target)` of `grasp_fingers` moves toward its target at
    /// `grasp_closing_speed_rad_per_sec`, continuing `grasp_squeeze_rad` past
    /// it so that fingers on the surface press, with the finger motors limited
    /// to `grasp_torque_limit_nm`; the other joints hold. The closure ends
    /// when the targets are reached and the listed joints have been still for
    /// `grasp_settle_secs`, or at `grasp_timeout_secs`. The hand stays closed.
    pub fn close_hand(
        &mut self,
        grasp_fingers: &[(usize, Real)],
    ) -> Result<GraspReport, TestbedError> {
        let dof = self.dof();
        for &(i, target) in grasp_fingers {
            if i >= dof || !target.is_finite() {
                return Err(TestbedError::invalid(
                    "grasp_fingers",
                    format!("({i}, {target}) is not a finite value for one of {dof} joints"),
                ));
            }
        }
        let p = self.params.clone();
        let start = self.configuration();
        let mut goal = start.clone();
        for &(i, target) in grasp_fingers {
            let joint = &self.robot.model.joints()[self.robot.actuated[i].joint];
            // Joints that do not move for the grasp (abduction) get no squeeze.
            let direction = target - start[i];
            let beyond = if direction.abs() > 1e-9 {
                target + direction.signum() * p.grasp_squeeze_rad
            } else {
                target
            };
            goal[i] = beyond.clamp(joint.limits.lower, joint.limits.upper);
        }
        let dt = p.time_step_secs;
        let max_steps = (p.grasp_timeout_secs / dt).ceil() as usize;
        let settle_steps = (p.grasp_settle_secs / dt).ceil() as usize;
        let mut q = start.clone();
        let mut qd = vec![0.0; dof];
        let mut still = 0;
        let mut steps = 0;
        let mut forces: Vec<ContactForce> = Vec::new();
        let mut stopped = false;
        let mut previous = start.clone();
        while steps < max_steps {
            let mut ramping = false;
            for &(i, _) in grasp_fingers {
                let remaining = goal[i] - q[i];
                let advance = remaining.clamp(
                    -p.grasp_closing_speed_rad_per_sec * dt,
                    p.grasp_closing_speed_rad_per_sec * dt,
                );
                q[i] += advance;
                qd[i] = advance / dt;
                ramping |= remaining.abs() > 1e-12;
            }
            forces = self.step_tracking(&q, &qd, Some(p.grasp_torque_limit_nm)).0;
            steps += 1;
            // Speeds from the measured motion: the bodies' velocities also
            // carry the solver's contact-stabilisation terms.
            let reached = self.configuration();
            let moving = grasp_fingers.iter().any(|&(i, _)| {
                ((reached[i] - previous[i]) / dt).abs() > p.grasp_stall_speed_rad_per_sec
            });
            previous = reached;
            still = if moving { 0 } else { still + 1 };
            if !ramping && still >= settle_steps {
                stopped = true;
                break;
            }
        }

        let contacts = self.hand_contacts(&forces);
        let (quality, outcome) = if contacts.len() < 2 {
            (None, GraspOutcome::TooFewContacts)
        } else {
            let world_from_object = self.true_object_pose();
            let params = QualityParams {
                mu: p.friction,
                edges: CONE_EDGES,
                center: world_from_object * self.object_centroid,
                torque_scale: self.object_radius,
            };
            let input: Vec<Contact> = contacts
                .iter()
                .map(|c| Contact::new(c.point, c.normal))
                .collect();
            match evaluate(&input, &params) {
                Ok(q) if q.force_closure => (Some(q), GraspOutcome::ForceClosure),
                Ok(q) => (Some(q), GraspOutcome::NoForceClosure),
                Err(_) => (None, GraspOutcome::NoForceClosure),
            }
        };
        Ok(GraspReport {
            contacts,
            quality,
            outcome,
            fingers_stopped: stopped,
            duration_secs: steps as Real * dt,
            final_configuration: self.configuration(),
        })
    }

    /// Contacts between hand links (fingers and palm) and the object, one per
    /// link, from the last step's solver contacts.
    fn hand_contacts(&self, forces: &[ContactForce]) -> Vec<GraspContact> {
        let n = self.robot.model.link_count();
        let mut weight = vec![0.0; n];
        let mut point = vec![Vector3::zeros(); n];
        let mut normal = vec![Vector3::zeros(); n];
        for f in forces {
            if !f.with_object || f.normal_force < MIN_CONTACT_FORCE_N || !self.is_hand_link(f.link)
            {
                continue;
            }
            weight[f.link] += f.normal_force;
            point[f.link] += f.point.coords * f.normal_force;
            normal[f.link] += f.normal_into_other * f.normal_force;
        }
        (0..n)
            .filter(|&l| weight[l] > 0.0)
            .filter_map(|l| {
                Some(GraspContact {
                    link: self.robot.model.link_names()[l].clone(),
                    chain: ChainId(self.link_source[l]),
                    point: Point3::from(point[l] / weight[l]),
                    normal: normal[l].try_normalize(1e-12)?,
                    normal_force_n: weight[l],
                })
            })
            .collect()
    }

    /// The links of the hand: those whose contact source is a finger or
    /// the palm chain.
    fn is_hand_link(&self, link: usize) -> bool {
        let parts = self.robot.parts.parts();
        parts
            .get(self.link_source[link])
            .is_some_and(|part| part.role.is_hand())
    }
}
