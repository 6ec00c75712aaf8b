//! The testbed world: the robot, the table and the object at its true pose,
//! stepped at a fixed rate with the joint PD law and the torque guards.

use std::sync::Arc;

use palpate_geometry::convert::{pose_from_glam, pose_to_glam, vec_to_glam};
use palpate_geometry::math::{Point3, Pose, Real, Vector3, pose_is_finite};
use palpate_geometry::mesh::TriangleMesh;
use palpate_kinematics::trajectory::JointTrajectory;
use palpate_kinematics::{ChainId, LinkId, Model, RobotParts};
use rapier3d_f64::parry::mass_properties::MassProperties;
use rapier3d_f64::parry::shape::{Shape, TriMesh};
use rapier3d_f64::prelude::{
    ColliderBuilder, ColliderHandle, FrictionModel, IntegrationParameters, PhysicsWorld,
    RigidBodyBuilder, RigidBodyHandle, SharedShape, SpringCoefficients,
};
use serde::{Deserialize, Serialize};

use crate::clearance::{Clearance, Surroundings};
use crate::error::TestbedError;
use crate::faults::{FalseTrip, FaultInjector};
use crate::params::{ObjectMode, TestbedParams};
use crate::robot::RobotBodies;
use crate::sensing::{
    ContactForce, JointTorques, SensedContact, Touch, external_torques, robot_contact_forces,
    touches, tripped_guards,
};

/// Standard gravity (m/s^2), along -z of the world (z up).
const GRAVITY: Real = 9.81;

/// rapier's length unit (m): its contact slop and corrective speeds scale
/// with it. Hand-sized parts want 0.1 (0.5 mm slop) rather than rapier's
/// metre-sized default.
const LENGTH_UNIT_M: Real = 0.1;

/// Speculative contact margin (m). rapier's default (2 mm at this length
/// unit) takes in ~150 triangles of the finely tessellated mug per fingertip
/// and makes the grasping step 1.6x slower; a finger moves ~0.4 mm per step.
const PREDICTION_DISTANCE_M: Real = 0.0005;

/// Largest gap (rad or m, per joint) between the robot and the first waypoint
/// of a trajectory it is asked to execute: a driver refuses to jump.
const START_TOLERANCE: Real = 0.05;

/// After a guard stops the motion, the robot holds still this long (s) so the
/// contact relaxes before the next command.
const STOP_HOLD_SECS: Real = 0.05;

/// The table: a box.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TableBox {
    /// Pose of the box centre in the world.
    pub world_from_table: Pose,
    /// Half extents along the box axes (m).
    pub half_extents: Vector3<Real>,
}

/// Everything the testbed is built from.
#[derive(Debug, Clone)]
pub struct TestbedSetup {
    /// The robot: links, joints, inertials and collision shapes (the testbed
    /// builds its bodies from it).
    pub model: Arc<Model>,
    /// The robot's parts: each joint's gains and guard, each link's chain.
    pub parts: Arc<RobotParts>,
    /// Pose of the robot's root link in the world.
    pub world_from_base: Pose,
    /// The object's mesh, in the object frame.
    pub object_mesh: TriangleMesh,
    /// Where the object really is. Only the testbed knows it.
    pub world_from_object_true: Pose,
    /// The table.
    pub table: TableBox,
    /// Physics, control and sensing parameters.
    pub params: TestbedParams,
}

/// What an execution did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExecutionReport {
    /// True when the whole trajectory ran without a guard firing.
    pub completed: bool,
    /// Trajectory time at which the motion ended (s): the last waypoint's
    /// time when completed, the moment a guard fired otherwise.
    pub stopped_at_secs: Real,
    /// Time-stamped configurations the robot actually reached (trajectory
    /// time, measured `q`), every `trace_interval_secs` and at the end.
    pub traversed: Vec<(Real, Vec<Real>)>,
    /// The guards that fired at the stop (empty when completed).
    pub contacts: Vec<SensedContact>,
    /// Every robot-object and robot-table contact point of the physics step
    /// at which the motion stopped (the step a guard fired, or the last
    /// step of a completed trajectory, where a light touch below the guards
    /// may remain; empty for a trajectory that took no step). Ground truth
    /// for scoring and traces only: a robot sensing by joint torque does not
    /// measure it, and the belief must never see it.
    pub touches: Vec<Touch>,
    /// Ground truth of the injected faults ([`crate::SensingFaults`]): true
    /// when the stop was a false contact (the guard in `contacts` tripped
    /// with nothing there). For scoring only.
    #[serde(default)]
    pub false_contact: bool,
    /// Ground truth: the chains whose guards tripped on a real touch that was
    /// not reported (missed contacts), in the order they were missed. For
    /// scoring only.
    #[serde(default)]
    pub missed_chains: Vec<ChainId>,
}

/// How many control steps the testbed ran, and how many of them the
/// free-space fast-forward took without the physics.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct StepCounts {
    /// Steps the physics solved.
    pub physics: u64,
    /// Steps the robot followed its trajectory kinematically, with every
    /// collider out of reach of the object and the table.
    pub fast_forwarded: u64,
}

impl StepCounts {
    /// The share of steps fast-forwarded (0 when none ran).
    #[must_use]
    pub fn fast_forwarded_share(&self) -> Real {
        let all = self.physics + self.fast_forwarded;
        if all == 0 {
            0.0
        } else {
            self.fast_forwarded as Real / all as Real
        }
    }
}

/// The physics testbed.
pub struct Testbed {
    pub(crate) world: PhysicsWorld,
    pub(crate) robot: RobotBodies,
    pub(crate) model: Arc<Model>,
    pub(crate) params: TestbedParams,
    pub(crate) object_collider: ColliderHandle,
    pub(crate) object_body: RigidBodyHandle,
    /// The object's mesh in the object frame, for the camera.
    pub(crate) object_shape: TriMesh,
    /// The convex hull of the object's mesh (object frame): the
    /// fast-forward's distances are to it, a lower bound on those to the
    /// mesh at a fraction of their cost. `None` for a flat mesh.
    pub(crate) object_hull: Option<SharedShape>,
    /// Volume centroid of the object, object frame.
    pub(crate) object_centroid: Point3<Real>,
    /// Largest distance from the centroid to the mesh (m).
    pub(crate) object_radius: Real,
    pub(crate) table: TableBox,
    /// Contact source of each robot link: its chain's id, or the number of
    /// chains for links fixed to the root ([`link_sources`]).
    pub(crate) link_source: Vec<usize>,
    /// Number of contact sources: the chains and the base.
    pub(crate) n_sources: usize,
    /// The motor targets currently commanded.
    pub(crate) target: Vec<Real>,
    /// The low-pass filtered external torques: what the guards compare.
    pub(crate) sensed: JointTorques,
    pub(crate) time_secs: Real,
    /// The source of injected sensing faults.
    pub(crate) faults: FaultInjector,
    /// The robot's colliders and speed levers, for the fast-forward.
    pub(crate) clearance: Clearance,
    /// Steps run so far.
    pub(crate) steps: StepCounts,
}

impl std::fmt::Debug for Testbed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Testbed")
            .field("dof", &self.robot.actuated.len())
            .field("time_secs", &self.time_secs)
            .field("params", &self.params)
            .finish_non_exhaustive()
    }
}

impl Testbed {
    /// Builds the world: the robot at q = 0 (base fixed), the table, and the
    /// object at its true pose.
    pub fn new(setup: TestbedSetup) -> Result<Self, TestbedError> {
        let TestbedSetup {
            model,
            parts,
            world_from_base,
            object_mesh,
            world_from_object_true,
            table,
            params,
        } = setup;
        params.validate()?;
        for (name, pose) in [
            ("world_from_base", &world_from_base),
            ("world_from_object_true", &world_from_object_true),
            ("table.world_from_table", &table.world_from_table),
        ] {
            if !pose_is_finite(pose) {
                return Err(TestbedError::invalid(name, "pose is not finite"));
            }
        }
        if !table.half_extents.iter().all(|h| h.is_finite() && *h > 0.0) {
            return Err(TestbedError::invalid(
                "table.half_extents",
                "must be finite and > 0",
            ));
        }
        let mut world = physics_world(&params);
        let robot = RobotBodies::build(
            Arc::clone(&model),
            parts,
            &mut world,
            &world_from_base,
            &params,
        )?;

        insert_table(&mut world, &table, params.friction);
        let object_shape = object_mesh
            .to_parry(std::path::Path::new("<object mesh>"))
            .map_err(|e| TestbedError::ObjectMesh {
                reason: e.to_string(),
            })?;
        let object_hull = SharedShape::convex_hull(object_shape.vertices());
        let object_centroid = object_mesh.volume_centroid();
        let object_radius = object_mesh.radius_about(&object_centroid);
        let (object_body, object_collider) =
            insert_object(&mut world, &object_shape, &world_from_object_true, &params)?;

        let clearance = Clearance::new(&model, &robot, &world);
        let link_source = link_sources(&robot);
        let n_sources = robot.parts.parts().len() + 1;
        let target = vec![0.0; robot.actuated.len()];
        let sensed = JointTorques::zeros(robot.actuated.len(), n_sources);
        let faults = FaultInjector::new(params.faults, 0);
        Ok(Self {
            world,
            robot,
            model,
            params,
            object_collider,
            object_body,
            object_shape,
            object_hull,
            object_centroid,
            object_radius,
            table,
            link_source,
            n_sources,
            target,
            sensed,
            time_secs: 0.0,
            faults,
            clearance,
            steps: StepCounts::default(),
        })
    }

    /// Seeds the stream the sensing faults are drawn from (stream 0 until
    /// called). Only the faults read it, so the seed changes nothing when
    /// both fault probabilities are 0.
    pub fn seed_faults(&mut self, seed: u64) {
        self.faults = FaultInjector::new(self.params.faults, seed);
    }

    /// The object's true pose in the world, for scoring a trial. Nothing the
    /// robot perceives or plans with may read it.
    #[must_use]
    pub fn true_object_pose(&self) -> Pose {
        pose_from_glam(self.world.bodies[self.object_body].position())
    }

    /// The parameters the testbed runs with.
    #[must_use]
    pub fn params(&self) -> &TestbedParams {
        &self.params
    }

    /// The kinematic model of the robot.
    #[must_use]
    pub fn model(&self) -> &Arc<Model> {
        &self.model
    }

    /// The robot's parts: what a contact's [`ChainId`] names.
    #[must_use]
    pub fn parts(&self) -> &Arc<RobotParts> {
        &self.robot.parts
    }

    /// Number of actuated joints (length of `q`).
    #[must_use]
    pub fn dof(&self) -> usize {
        self.robot.actuated.len()
    }

    /// Simulated time since the testbed was built (s).
    #[must_use]
    pub fn time_secs(&self) -> Real {
        self.time_secs
    }

    /// The measured configuration.
    #[must_use]
    pub fn configuration(&self) -> Vec<Real> {
        self.robot.configuration(&self.world)
    }

    /// The table the testbed was built with.
    #[must_use]
    pub fn table(&self) -> &TableBox {
        &self.table
    }

    /// World pose of a robot link as simulated, `None` for an unknown name.
    #[must_use]
    pub fn link_pose(&self, link: &str) -> Option<Pose> {
        let l = self.model.link_index(link)?;
        Some(self.robot.world_from_link(&self.world, l.0))
    }

    /// Teleports the robot to `q` at rest and holds it there: for resets and
    /// for the withdrawal to the start configuration between re-planning
    /// steps (the paper's robot withdraws before re-planning). Collisions are
    /// not checked on the way: the caller gives a collision-free `q`.
    pub fn set_configuration(&mut self, q: &[Real]) -> Result<(), TestbedError> {
        self.check_configuration("q", q)?;
        self.robot.teleport(&mut self.world, q);
        q.clone_into(&mut self.target);
        self.sensed = JointTorques::zeros(self.dof(), self.n_sources);
        Ok(())
    }

    /// `q` with every limited joint clamped into its position limits.
    fn clamped_to_limits(&self, q: &[Real]) -> Vec<Real> {
        self.robot
            .actuated
            .iter()
            .zip(q)
            .map(|(a, &v)| {
                let limits = &self.robot.model.joints()[a.joint].limits;
                // Continuous joints have infinite limits: clamping keeps them.
                v.clamp(limits.lower, limits.upper)
            })
            .collect()
    }

    fn check_configuration(&self, field: &str, q: &[Real]) -> Result<(), TestbedError> {
        if q.len() != self.dof() {
            return Err(TestbedError::invalid(
                field,
                format!("{} values for {} joints", q.len(), self.dof()),
            ));
        }
        for (i, a) in self.robot.actuated.iter().enumerate() {
            let joint = &self.robot.model.joints()[a.joint];
            if !q[i].is_finite() {
                return Err(TestbedError::invalid(
                    field,
                    format!("joint `{}` is not finite", joint.name),
                ));
            }
            let (lo, hi) = (joint.limits.lower, joint.limits.upper);
            if !(lo - 1e-9..=hi + 1e-9).contains(&q[i]) {
                return Err(TestbedError::invalid(
                    field,
                    format!("joint `{}` = {} outside [{lo}, {hi}]", joint.name, q[i]),
                ));
            }
        }
        Ok(())
    }

    /// One physics step with the motors tracking `q` at speed `qd`; returns
    /// the contact forces on the robot and the sensed (filtered) external
    /// joint torques.
    pub(crate) fn step_tracking(
        &mut self,
        q: &[Real],
        qd: &[Real],
        finger_torque_limit: Option<Real>,
    ) -> (Vec<ContactForce>, JointTorques) {
        self.robot
            .set_motor_targets(&mut self.world, q, qd, finger_torque_limit);
        q.clone_into(&mut self.target);
        self.world.step();
        self.steps.physics += 1;
        self.time_secs += self.params.time_step_secs;
        let forces = robot_contact_forces(
            &self.world,
            &self.robot,
            self.object_collider,
            self.params.time_step_secs,
        );
        let raw = external_torques(
            &self.world,
            &self.robot,
            &forces,
            &self.link_source,
            self.n_sources,
        );
        let dt = self.params.time_step_secs;
        self.sensed
            .low_pass(&raw, dt / (self.params.torque_filter_secs + dt));
        (forces, self.sensed.clone())
    }

    /// One fast-forwarded step toward `q`: no solver, no contact (every
    /// collider is out of reach), so the raw external torque is zero and
    /// the filtered one decays as the physics would have it. Returns the
    /// sensed torques.
    fn step_kinematic(&mut self, q: &[Real]) -> JointTorques {
        q.clone_into(&mut self.target);
        self.steps.fast_forwarded += 1;
        self.time_secs += self.params.time_step_secs;
        let dt = self.params.time_step_secs;
        let silence = JointTorques::zeros(self.dof(), self.n_sources);
        self.sensed
            .low_pass(&silence, dt / (self.params.torque_filter_secs + dt));
        self.sensed.clone()
    }

    /// The control steps run so far, solved and fast-forwarded.
    #[must_use]
    pub fn step_counts(&self) -> StepCounts {
        self.steps
    }

    /// Holds the measured configuration for `secs`.
    pub(crate) fn hold(&mut self, secs: Real) {
        let q = self.configuration();
        let zeros = vec![0.0; q.len()];
        let steps = (secs / self.params.time_step_secs).ceil() as usize;
        for _ in 0..steps {
            self.step_tracking(&q, &zeros, None);
        }
    }

    /// Steps once holding the commanded configuration and returns the sensed
    /// external torque of every actuated joint (Nm, low-pass filtered as the
    /// guards see it): for tests, calibration and diagnostics.
    pub fn external_joint_torques(&mut self) -> Vec<Real> {
        let q = self.target.clone();
        let zeros = vec![0.0; q.len()];
        self.step_tracking(&q, &zeros, None).1.tau
    }

    /// Steps once with the motors tracking `q` (no velocity feed-forward) and
    /// returns the sensed external torques, as [`Testbed::external_joint_torques`].
    /// No guard is watched: this is the low-level command a driver's own loop
    /// would send.
    pub fn step_toward(&mut self, q: &[Real]) -> Result<Vec<Real>, TestbedError> {
        self.check_configuration("q", q)?;
        let zeros = vec![0.0; q.len()];
        Ok(self.step_tracking(q, &zeros, None).1.tau)
    }

    /// Follows a time-parameterised trajectory the way a robot driver does:
    /// at every step the joint PD law tracks the trajectory (position and its
    /// velocity as feed-forward) and the external torque of every actuated
    /// joint is compared with its guard; the first step where a guard fires
    /// stops the motion, and the robot holds where it is.
    ///
    /// The trajectory must start within 0.05 rad of the current configuration.
    pub fn execute(
        &mut self,
        trajectory: &JointTrajectory,
    ) -> Result<ExecutionReport, TestbedError> {
        self.follow(trajectory, true)
    }

    /// [`Testbed::execute`] with the guards off: the whole trajectory runs
    /// (the report is always `completed`). For a withdrawal back along a
    /// path the robot came by: it starts in the contact that stopped the
    /// approach (or with the hand on the object), so a guard would fire at
    /// once and keep the robot where the contact is, although the motion
    /// leads away from it. The PD law and the physics still act, so a real
    /// obstruction shows as a robot that did not reach the trajectory's end.
    pub fn execute_unguarded(
        &mut self,
        trajectory: &JointTrajectory,
    ) -> Result<ExecutionReport, TestbedError> {
        self.follow(trajectory, false)
    }

    fn follow(
        &mut self,
        trajectory: &JointTrajectory,
        guarded: bool,
    ) -> Result<ExecutionReport, TestbedError> {
        let dof = self.dof();
        trajectory
            .validate(dof)
            .map_err(|e| TestbedError::invalid("trajectory", e.to_string()))?;
        let q_now = self.configuration();
        // Compared with the robot clamped into its joint limits: a finger
        // that closed on the object is pressed past its soft limit (by up to
        // 0.08 rad was seen), and the limit, not the trajectory, is what
        // pushes it back. A waypoint must lie within the limits, so without
        // the clamp no trajectory could start from such a hand.
        let within_limits = self.clamped_to_limits(&q_now);
        for (i, (a, b)) in trajectory.configurations[0]
            .iter()
            .zip(&within_limits)
            .enumerate()
        {
            if (a - b).abs() > START_TOLERANCE {
                let name = &self.robot.model.joints()[self.robot.actuated[i].joint].name;
                return Err(TestbedError::invalid(
                    "trajectory",
                    format!(
                        "starts {:.3} away from the robot at joint `{name}`",
                        (a - b).abs()
                    ),
                ));
            }
        }
        for (k, q) in trajectory.configurations.iter().enumerate() {
            self.check_configuration(&format!("trajectory waypoint {k}"), q)?;
        }

        let dt = self.params.time_step_secs;
        let t0 = trajectory.times_secs[0];
        let t_end = *trajectory.times_secs.last().unwrap_or(&t0);
        let steps = ((t_end - t0) / dt).ceil() as usize;
        let mut traversed = vec![(t0, q_now)];
        let mut last_record = t0;
        let mut q_prev = vec![0.0; dof];
        trajectory.sample(t0, &mut q_prev);
        let mut q_t = vec![0.0; dof];
        let mut qd = vec![0.0; dof];
        let mut last_forces = Vec::new();
        let false_trip = if guarded {
            let candidates = self.most_sensitive_guards();
            self.faults
                .false_trip(t0, t_end, candidates.len())
                .map(|FalseTrip { at_secs, candidate }| (at_secs, candidates[candidate]))
        } else {
            None
        };
        let mut missed_chains: Vec<ChainId> = Vec::new();
        let free_space = self
            .params
            .fast_forward
            .then(|| FreeSpace::new(self, trajectory));
        // Fast-forwarded steps left before the next look around, and
        // whether the robot is being moved kinematically now.
        let mut free_steps = 0usize;
        let mut kinematic = false;
        let mut qd_prev = vec![0.0; dof];
        for k in 1..=steps {
            let t = (t0 + k as Real * dt).min(t_end);
            trajectory.sample(t, &mut q_t);
            for i in 0..dof {
                qd[i] = (q_t[i] - q_prev[i]) / dt;
            }
            if let Some(free) = &free_space
                && free_steps == 0
            {
                free_steps = free.steps_clear(self, &q_prev, kinematic);
                if free_steps == 0 && kinematic {
                    // Hand back to the physics in the state of the motion.
                    self.robot.place(&mut self.world, &q_prev, &qd_prev, dt);
                }
                kinematic = free_steps > 0;
            }
            let (forces, torques) = if kinematic {
                free_steps -= 1;
                // The claim the fast-forward rests on, checked exactly in
                // debug builds: no collider is within the solver's reach.
                debug_assert!(
                    FreeSpace::gap(self, &q_t, Real::INFINITY) > PREDICTION_DISTANCE_M,
                    "a fast-forwarded step at t = {t} came within {} m of a surface",
                    PREDICTION_DISTANCE_M
                );
                (Vec::new(), self.step_kinematic(&q_t))
            } else {
                self.step_tracking(&q_t, &qd, None)
            };
            let mut tripped = if guarded {
                tripped_guards(&self.robot, &torques)
            } else {
                Vec::new()
            };
            self.drop_missed(&mut tripped, &mut missed_chains);
            let mut false_contact = false;
            if tripped.is_empty()
                && let Some((at_secs, actuated)) = false_trip
                && t >= at_secs
            {
                tripped.push(self.false_contact_on(actuated));
                false_contact = true;
            }
            let reached = if kinematic {
                q_t.clone()
            } else {
                self.configuration()
            };
            if !tripped.is_empty() {
                if kinematic {
                    self.robot.place(&mut self.world, &q_t, &qd, dt);
                }
                traversed.push((t, reached));
                // Read before the hold: the touch as it was when the guard
                // fired, not after the contact relaxed.
                let touches = touches(&self.robot, &forces, &self.link_source);
                self.hold(STOP_HOLD_SECS);
                return Ok(ExecutionReport {
                    completed: false,
                    stopped_at_secs: t,
                    traversed,
                    contacts: tripped,
                    touches,
                    false_contact,
                    missed_chains,
                });
            }
            last_forces = forces;
            if k == steps || t - last_record >= self.params.trace_interval_secs - 1e-12 {
                traversed.push((t, reached));
                last_record = t;
            }
            std::mem::swap(&mut q_prev, &mut q_t);
            qd_prev.clone_from(&qd);
        }
        if kinematic {
            // The trajectory ended in free space: the physics goes on from
            // its last configuration.
            self.robot.place(&mut self.world, &q_prev, &qd_prev, dt);
        }
        Ok(ExecutionReport {
            completed: true,
            stopped_at_secs: t_end,
            traversed,
            contacts: Vec::new(),
            touches: touches(&self.robot, &last_forces, &self.link_source),
            false_contact: false,
            missed_chains,
        })
    }

    /// The actuated joints with the smallest guard (within 1e-9): where a
    /// false contact trips.
    fn most_sensitive_guards(&self) -> Vec<usize> {
        let smallest = self
            .robot
            .actuated
            .iter()
            .map(|a| a.guard_nm)
            .fold(Real::INFINITY, Real::min);
        (0..self.robot.actuated.len())
            .filter(|&i| self.robot.actuated[i].guard_nm <= smallest + 1e-9)
            .collect()
    }

    /// A guard of actuated joint `actuated` tripping with nothing there,
    /// reported as a touch of the object: the robot cannot tell it from one.
    fn false_contact_on(&self, actuated: usize) -> SensedContact {
        let a = &self.robot.actuated[actuated];
        SensedContact {
            chain: a.chain,
            joint: self.robot.model.joints()[a.joint].name.clone(),
            torque_nm: a.guard_nm,
            with_object: true,
        }
    }

    /// Removes from `tripped` the guards of chains that miss their touch:
    /// each chain is drawn once per execution, the first time it trips, and
    /// a chain that missed stays unreported (its name goes to `missed`). A
    /// chain that trips and is reported stops the execution, so the chains
    /// already drawn are exactly those in `missed`.
    fn drop_missed(&mut self, tripped: &mut Vec<SensedContact>, missed: &mut Vec<ChainId>) {
        for (i, contact) in tripped.iter().enumerate() {
            let first_this_step = tripped[..i].iter().all(|c| c.chain != contact.chain);
            if first_this_step && !missed.contains(&contact.chain) && self.faults.misses() {
                missed.push(contact.chain);
            }
        }
        tripped.retain(|c| !missed.contains(&c.chain));
    }
}

/// An empty world with the testbed's gravity, time step, solver and
/// contact settings.
fn physics_world(params: &TestbedParams) -> PhysicsWorld {
    let mut world = PhysicsWorld::new();
    world.gravity = vec_to_glam(&Vector3::new(0.0, 0.0, -GRAVITY));
    world.integration_parameters = IntegrationParameters {
        dt: params.time_step_secs,
        num_solver_iterations: params.solver_iterations,
        length_unit: LENGTH_UNIT_M,
        contact_softness: SpringCoefficients::new(
            params.contact_natural_frequency_hz,
            params.contact_damping_ratio,
        ),
        static_contact_softness: SpringCoefficients::new(
            params.contact_natural_frequency_hz,
            params.contact_damping_ratio,
        ),
        // The simplified model writes no friction impulse back: the
        // torque sensing needs every contact's friction force.
        friction_model: FrictionModel::Coulomb,
        warmstart_joints: true,
        normalized_prediction_distance: PREDICTION_DISTANCE_M / LENGTH_UNIT_M,
        ..IntegrationParameters::default()
    };
    world
}

/// What the fast-forward knows of one trajectory: how fast the robot's
/// colliders can move along it, and the gap it keeps from every surface.
struct FreeSpace {
    /// Upper bound on the speed of any robot collider point (m/s).
    speed: Real,
    /// The gap at which the physics takes over (m): the contact prediction
    /// distance plus two steps of the fastest motion, so that the solver
    /// sees every contact from before it begins.
    margin: Real,
    /// Beyond this bounding-sphere gap no exact distance is computed (m).
    near: Real,
}

impl FreeSpace {
    fn new(testbed: &Testbed, trajectory: &JointTrajectory) -> Self {
        let dof = testbed.dof();
        let mut qd_max = vec![0.0; dof];
        for (w, t) in trajectory
            .configurations
            .windows(2)
            .zip(trajectory.times_secs.windows(2))
        {
            let span = t[1] - t[0];
            if span > 0.0 {
                for i in 0..dof {
                    qd_max[i] = Real::max(qd_max[i], (w[1][i] - w[0][i]).abs() / span);
                }
            }
        }
        let speed = testbed.clearance.speed_bound(&testbed.model, &qd_max);
        let dt = testbed.params.time_step_secs;
        let margin = PREDICTION_DISTANCE_M + 2.0 * speed * dt;
        Self {
            speed,
            margin,
            near: margin + FREE_SPACE_EXACT_BAND_M,
        }
    }

    /// How many steps the robot, at the commanded `q` (and, unless it is
    /// already kinematic, at its measured configuration, a jump away), can
    /// follow the trajectory with every collider farther than the margin
    /// from the object and the table. 0 means: the physics now.
    fn steps_clear(&self, testbed: &Testbed, q: &[Real], kinematic: bool) -> usize {
        let gap = Self::gap(testbed, q, self.near);
        // Leaving the physics puts the robot from where it is onto its
        // command: that jump must fit in the gap too.
        let jump = if kinematic {
            0.0
        } else {
            let offsets: Vec<Real> = testbed
                .configuration()
                .iter()
                .zip(q)
                .map(|(a, b)| a - b)
                .collect();
            testbed.clearance.speed_bound(&testbed.model, &offsets)
        };
        let room = gap - jump - self.margin;
        // A NaN gap (a degenerate pose) is no room either.
        if room.is_nan() || room <= 0.0 {
            return 0;
        }
        let per_step = self.speed * testbed.params.time_step_secs;
        if per_step > 0.0 {
            // Truncation leaves the last step's motion inside the room.
            (room / per_step).floor().min(1e9) as usize
        } else {
            usize::MAX
        }
    }
}

impl FreeSpace {
    /// A lower bound on the gap between the robot at `q` and the object and
    /// the table, exact where a bounding sphere comes within `near`.
    fn gap(testbed: &Testbed, q: &[Real], near: Real) -> Real {
        let around = Surroundings {
            world_from_object: testbed.true_object_pose(),
            object_shape: testbed
                .object_hull
                .as_ref()
                .map_or(&testbed.object_shape as &dyn Shape, |hull| hull.as_ref()),
            object_sphere: (testbed.object_centroid, testbed.object_radius),
            world_from_table: testbed.table.world_from_table,
            table_half_extents: testbed.table.half_extents,
        };
        testbed
            .clearance
            .distance(&testbed.robot.world_from_links(q), &around, near)
    }
}

/// Bounding-sphere gaps below `margin` plus this get an exact distance (m).
const FREE_SPACE_EXACT_BAND_M: Real = 0.05;

/// The table: a fixed box.
fn insert_table(world: &mut PhysicsWorld, table: &TableBox, friction: Real) {
    let table_body = world.insert_body(
        RigidBodyBuilder::fixed()
            .pose(pose_to_glam(&table.world_from_table))
            .build(),
    );
    let h = table.half_extents;
    world.insert_collider(
        ColliderBuilder::cuboid(h.x, h.y, h.z)
            .friction(friction)
            .build(),
        Some(table_body),
    );
}

/// The object at its true pose: glued (a fixed body) or free with its mass
/// spread over its closed mesh's volume.
fn insert_object(
    world: &mut PhysicsWorld,
    shape: &TriMesh,
    world_from_object: &Pose,
    params: &TestbedParams,
) -> Result<(RigidBodyHandle, ColliderHandle), TestbedError> {
    let builder = match params.object {
        ObjectMode::Glued => RigidBodyBuilder::fixed(),
        ObjectMode::Dynamic { mass_kg } => {
            let mut mp = MassProperties::from_trimesh(1.0, shape.vertices(), shape.indices());
            // A unit-density volume: zero or negative for an open or
            // inside-out mesh, which cannot carry a dynamic object's inertia.
            if !(mp.mass() > 0.0 && mp.mass().is_finite()) {
                return Err(TestbedError::ObjectMesh {
                    reason: "a dynamic object needs a closed, outward-facing mesh".into(),
                });
            }
            mp.set_mass(mass_kg, true);
            RigidBodyBuilder::dynamic()
                .additional_mass_properties(mp)
                .can_sleep(false)
        }
    };
    let body = world.insert_body(builder.pose(pose_to_glam(world_from_object)).build());
    let collider = world.insert_collider(
        ColliderBuilder::new(SharedShape::new(shape.clone()))
            .density(0.0)
            .friction(params.friction)
            .build(),
        Some(body),
    );
    Ok((body, collider))
}

/// The contact source of every link (an index into the sensed torques'
/// sources): its chain's id ([`RobotParts::chain_of_link`]), or `n_chains`
/// ("base") for links fixed to the root, whose forces load no joint.
fn link_sources(robot: &RobotBodies) -> Vec<usize> {
    let n_chains = robot.parts.parts().len();
    (0..robot.model.link_count())
        .map(|l| {
            robot
                .parts
                .chain_of_link(LinkId(l))
                .map_or(n_chains, |ChainId(c)| c)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use palpate_geometry::math::pose_from_xyz_rpy;

    use super::*;

    fn justin_far_from_a_cube() -> (Testbed, Arc<Model>) {
        let scenarios = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
        let urdf = scenarios.join("robots/justin.urdf");
        let model = Arc::new(Model::from_urdf_path(&urdf).expect("the scenario URDF loads"));
        let text = std::fs::read_to_string(scenarios.join("justin_mug.toml")).expect("scenario");
        let doc: toml::Value = toml::from_str(&text).expect("scenario TOML");
        let chains: Vec<palpate_kinematics::ChainSpec> =
            doc["robot"]["chains"].clone().try_into().expect("chains");
        let palm = doc["robot"]["palm"].as_str().expect("palm");
        let parts = Arc::new(RobotParts::resolve(&model, palm, &chains).expect("parts"));
        let testbed = Testbed::new(TestbedSetup {
            model: model.clone(),
            parts,
            world_from_base: Pose::identity(),
            object_mesh: palpate_geometry::object_model::primitives::cuboid([0.02; 3]),
            world_from_object_true: pose_from_xyz_rpy([2.0, 2.0, 0.0], [0.0; 3]),
            table: TableBox {
                world_from_table: pose_from_xyz_rpy([0.0, 0.0, -10.0], [0.0; 3]),
                half_extents: Vector3::new(1.0, 1.0, 0.1),
            },
            params: TestbedParams::default(),
        })
        .expect("the fixture testbed builds");
        (testbed, model)
    }

    /// A joint pressed past its limit by more than the start tolerance (as a
    /// finger closed on the object is) can still be driven away: the
    /// trajectory starts at the limit, which is where the clamp puts it.
    #[test]
    fn a_trajectory_starts_at_the_limit_of_a_joint_pressed_past_it() {
        let (mut testbed, model) = justin_far_from_a_cube();
        let upper = model.upper_limits();
        let lower = model.lower_limits();
        let finger = (0..testbed.dof())
            .rev()
            .find(|&i| upper[i] - lower[i] > 0.5)
            .expect("a joint with a range");
        let mut at_limit: Vec<Real> = (0..testbed.dof())
            .map(|i| 0.5 * (lower[i] + upper[i]))
            .collect();
        at_limit[finger] = upper[finger];
        let mut pressed = at_limit.clone();
        pressed[finger] += 2.0 * START_TOLERANCE;
        testbed.robot.teleport(&mut testbed.world, &pressed);
        let mut away = at_limit.clone();
        away[finger] -= 0.1;
        let trajectory = JointTrajectory {
            times_secs: vec![0.0, 0.5],
            configurations: vec![at_limit, away],
        };
        testbed
            .execute_unguarded(&trajectory)
            .expect("starts within the tolerance of the clamped robot");
        // Farther than the tolerance from the clamped robot is still refused.
        let mut elsewhere = trajectory.clone();
        elsewhere.configurations[0][finger] -= 6.0 * START_TOLERANCE;
        assert!(testbed.execute(&elsewhere).is_err());
    }
}
