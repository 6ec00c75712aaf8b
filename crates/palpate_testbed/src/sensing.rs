//! Joint-torque contact sensing, measured from the simulation.
//!
//! After each physics step the contact impulses the solver applied to the
//! robot's links are read from rapier's narrow phase (solver manifolds, normal
//! and friction impulses of every contact point, divided by the step), and
//! mapped to joint torques with the transpose of the geometric Jacobian at the
//! simulated joint axes: `tau_j = a_j . ((p - o_j) x f)` for every moving
//! joint between the touched link and the root. Contact forces are the only
//! external forces on a gravity-compensated robot, so this is the external
//! torque "measured minus what the motion alone needs", without modelling the
//! motion's own torques. A coupled (mimic) joint's torque loads its leader's
//! actuator through the coupling (virtual work): `tau_leader += m tau_mimic`.
//!
//! rapier 0.36 writes no motor impulse back for multibody joints (docs/dependencies.md),
//! which is why the torque is assembled from the contact impulses.

use palpate_geometry::convert::{point_from_glam, pose_from_glam, vec_from_glam};
use palpate_geometry::math::{Point3, Real, Vector3};
use palpate_kinematics::{ChainId, JointKind, JointMotion};
use rapier3d_f64::prelude::{ColliderHandle, PhysicsWorld};
use rapier3d_f64::utils::OrthonormalBasis;
use serde::{Deserialize, Serialize};

use crate::robot::RobotBodies;

/// One contact point's force on a robot link, as the solver applied it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ContactForce {
    /// The touched robot link.
    pub link: usize,
    /// The collider on the other side.
    pub other: ColliderHandle,
    /// True when the other side is the object.
    pub with_object: bool,
    /// Contact point on the robot's surface (world frame).
    pub point: Point3<Real>,
    /// Unit contact normal pointing from the robot into the other body (world frame).
    pub normal_into_other: Vector3<Real>,
    /// Force on the robot (N), normal and friction (world frame).
    pub force_on_robot: Vector3<Real>,
    /// Magnitude of the normal part of that force (N).
    pub normal_force: Real,
}

/// Reads every contact force on the robot from the last step's solver
/// impulses. `dt` is the step that produced them.
pub(crate) fn robot_contact_forces(
    world: &PhysicsWorld,
    robot: &RobotBodies,
    object: ColliderHandle,
    dt: Real,
) -> Vec<ContactForce> {
    let mut out = Vec::new();
    for &(collider, link) in &robot.colliders {
        for pair in world.narrow_phase.contact_pairs_with(collider) {
            let robot_is_first = pair.collider1 == collider;
            let other = if robot_is_first {
                pair.collider2
            } else {
                pair.collider1
            };
            let (Some(c1), Some(c2)) = (
                world.colliders.get(pair.collider1),
                world.colliders.get(pair.collider2),
            ) else {
                continue;
            };
            let robot_pose = pose_from_glam(if robot_is_first {
                c1.position()
            } else {
                c2.position()
            });
            for manifold in pair.solver_manifolds() {
                // rapier's force direction on the first body is minus the
                // manifold normal, and its friction basis is built from it
                // (generic_contact_constraint.rs, compute_tangent_contact_directions).
                let dir1 = -manifold.data.normal;
                let t1 = dir1.orthonormal_vector();
                let t2 = dir1.cross(t1);
                let (dir1, t1, t2) = (vec_from_glam(dir1), vec_from_glam(t1), vec_from_glam(t2));
                let sign = if robot_is_first { 1.0 } else { -1.0 };
                for point in &manifold.points {
                    let d = &point.data;
                    if d.impulse == 0.0 && d.tangent_impulse.x == 0.0 && d.tangent_impulse.y == 0.0
                    {
                        continue;
                    }
                    let impulse_on_first =
                        dir1 * d.impulse + t1 * d.tangent_impulse.x + t2 * d.tangent_impulse.y;
                    let local = if robot_is_first {
                        point.local_p1
                    } else {
                        point.local_p2
                    };
                    out.push(ContactForce {
                        link,
                        other,
                        with_object: other == object,
                        point: robot_pose * point_from_glam(local),
                        normal_into_other: -dir1 * sign,
                        force_on_robot: impulse_on_first * (sign / dt),
                        normal_force: d.impulse / dt,
                    });
                }
            }
        }
    }
    out
}

/// External torque on every actuated joint, with its contributions split by
/// where they came from.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct JointTorques {
    /// External torque per actuated joint (Nm, N for prismatic joints).
    pub tau: Vec<Real>,
    /// Per actuated joint, per source `(label, with_object)`: the part of
    /// `tau` that source contributed, joint-major in one buffer (two
    /// allocations per step rather than one per joint): joint `i`'s entries
    /// are [`JointTorques::sources`]`(i)`, index `2 * label + with_object`.
    by_source: Vec<Real>,
    /// Entries per joint in `by_source`: twice the number of sources.
    stride: usize,
}

impl JointTorques {
    /// All zero, for `n` joints and `n_sources` contact sources.
    pub fn zeros(n: usize, n_sources: usize) -> Self {
        Self {
            tau: vec![0.0; n],
            by_source: vec![0.0; n * 2 * n_sources],
            stride: 2 * n_sources,
        }
    }

    /// Actuated joint `i`'s contribution of every source.
    pub fn sources(&self, i: usize) -> &[Real] {
        &self.by_source[i * self.stride..(i + 1) * self.stride]
    }

    /// One step of a first-order low-pass filter towards `raw` with gain
    /// `alpha` in (0, 1] (1 = no filtering).
    pub fn low_pass(&mut self, raw: &Self, alpha: Real) {
        for (f, r) in self.tau.iter_mut().zip(&raw.tau) {
            *f += alpha * (r - *f);
        }
        for (f, r) in self.by_source.iter_mut().zip(&raw.by_source) {
            *f += alpha * (r - *f);
        }
    }
}

/// `tau = J^T f` over the contact forces, at the simulated joint axes.
/// `link_source[l]` is the contact source of link `l`; `n_sources` their count.
pub(crate) fn external_torques(
    world: &PhysicsWorld,
    robot: &RobotBodies,
    forces: &[ContactForce],
    link_source: &[usize],
    n_sources: usize,
) -> JointTorques {
    let mut torques = JointTorques::zeros(robot.actuated.len(), n_sources);
    if forces.is_empty() {
        return torques;
    }
    let stride = torques.stride;
    // Each joint's world axis once per step, not once per contact point
    // below it: a grasp has tens of points on the same few chains.
    let mut axes: Vec<Option<(Point3<Real>, Vector3<Real>)>> =
        vec![None; robot.model.joints().len()];
    for f in forces {
        let source = 2 * link_source[f.link] + usize::from(f.with_object);
        for &j in &robot.ancestors[f.link] {
            let joint = &robot.model.joints()[j];
            let (origin, axis) = *axes[j].get_or_insert_with(|| robot.joint_axis_world(world, j));
            let t = match joint.kind {
                JointKind::Prismatic => axis.dot(&f.force_on_robot),
                _ => axis.dot(&(f.point - origin).cross(&f.force_on_robot)),
            };
            let (i, weight) = match joint.motion {
                JointMotion::Mimic {
                    leader, multiplier, ..
                } => (Some(leader), multiplier),
                _ => (robot.actuated_index[j], 1.0),
            };
            if let Some(i) = i {
                torques.tau[i] += weight * t;
                torques.by_source[i * stride + source] += weight * t;
            }
        }
    }
    torques
}

/// A joint whose external torque exceeded its guard.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SensedContact {
    /// Where the touch was: the chain of the link that contributed most of
    /// this joint's torque.
    pub chain: ChainId,
    /// The actuated joint whose guard fired.
    pub joint: String,
    /// Its external torque (Nm), signed about the joint axis.
    pub torque_nm: Real,
    /// True when the dominant contribution came from the object, false from
    /// the environment (table). The paper assumes the robot tells them apart.
    pub with_object: bool,
}

/// One physical contact point between the robot and the object or the table,
/// as the physics solver had it: the testbed's ground truth of where the
/// robot touched, for scoring and traces. A robot sensing by joint torque
/// does not measure it (it has only the [`SensedContact`]s); nothing the
/// belief update reads may use it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Touch {
    /// The touched link's chain, as [`SensedContact::chain`] gives it;
    /// `None` for links fixed to the root (the base).
    pub chain: Option<ChainId>,
    /// The touched robot link (`index_tip`, `palm`, ...).
    pub link: String,
    /// The contact point on the robot link's surface (world frame).
    pub point: Point3<Real>,
    /// Unit contact normal pointing from the robot into the touched body
    /// (the object or the table), world frame: the push on the robot is
    /// along its negative.
    pub normal: Vector3<Real>,
    /// Magnitude of the normal force at this point (N), from the solver's
    /// normal impulse over the step.
    pub normal_force_n: Real,
    /// True on the object, false on the table (the robot's colliders touch
    /// nothing else: no self-collision).
    pub with_object: bool,
}

/// The contact forces as [`Touch`]es, in the order the solver gave them.
pub(crate) fn touches(
    robot: &RobotBodies,
    forces: &[ContactForce],
    link_source: &[usize],
) -> Vec<Touch> {
    let n_chains = robot.parts.parts().len();
    forces
        .iter()
        .map(|f| Touch {
            chain: (link_source[f.link] < n_chains).then_some(ChainId(link_source[f.link])),
            link: robot.model.link_names()[f.link].clone(),
            point: f.point,
            normal: f.normal_into_other,
            normal_force_n: f.normal_force,
            with_object: f.with_object,
        })
        .collect()
}

/// The joints whose external torque exceeds their guard.
pub(crate) fn tripped_guards(robot: &RobotBodies, torques: &JointTorques) -> Vec<SensedContact> {
    let n_chains = robot.parts.parts().len();
    let mut out = Vec::new();
    for (i, a) in robot.actuated.iter().enumerate() {
        if torques.tau[i].abs() <= a.guard_nm {
            continue;
        }
        let sources = torques.sources(i);
        let dominant = (0..sources.len())
            .max_by(|&x, &y| sources[x].abs().total_cmp(&sources[y].abs()))
            .unwrap_or(0);
        // Forces on links fixed to the root load no joint, so the dominant
        // source is a chain; the joint's own chain stands in otherwise.
        let chain = if dominant / 2 < n_chains {
            ChainId(dominant / 2)
        } else {
            a.chain
        };
        out.push(SensedContact {
            chain,
            joint: robot.model.joints()[a.joint].name.clone(),
            torque_nm: torques.tau[i],
            with_object: dominant % 2 == 1,
        });
    }
    out
}
