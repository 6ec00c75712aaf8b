//! The robot in the rapier world: one rigid body per moving link (links
//! behind fixed joints are merged into their parent's body) connected by
//! impulse joints with motors running a PD law, the base fixed, mimic joints
//! driven by a stiff motor that follows their leader, and the world frames of
//! the joint axes that the torque sensing needs.
//!
//! Impulse joints rather than rapier's reduced-coordinate multibody: the
//! multibody of this 25-DoF tree spent ~1 ms per step assembling and
//! factorising its dense mass matrix (measured, see
//! docs/results.md#testbed-physics-step),
//! twenty times over the budget; impulse joints cost linear in the joints.

use std::sync::Arc;

use palpate_geometry::convert::{pose_from_glam, pose_to_glam, rotation_to_glam, vec_to_glam};
use palpate_geometry::math::{Matrix3, Point3, Pose, Real, UnitQuaternion, Vector3};
use palpate_kinematics::{ChainId, ChainRole, JointKind, JointMotion, LinkId, Model, RobotParts};
use rapier3d_f64::parry::mass_properties::MassProperties;
use rapier3d_f64::prelude::{
    ColliderBuilder, ColliderHandle, GenericJoint, GenericJointBuilder, Group, ImpulseJointHandle,
    InteractionGroups, InteractionTestMode, JointAxesMask, JointAxis, MotorModel, PhysicsWorld,
    RigidBodyBuilder, RigidBodyHandle, RigidBodyVelocity,
};

use crate::error::TestbedError;
use crate::params::{PdGains, RobotGravity, TestbedParams};

/// Smallest mass and principal inertia given to a body whose links carry no
/// inertial: a dynamic body needs positive mass.
const MIN_MASS_KG: Real = 1e-3;
const MIN_INERTIA: Real = 2e-5;

/// A mimic joint's motor is this much stiffer (and more damped) than its
/// leader's, so that it follows the leader like the hand's rigid coupling.
const MIMIC_GAIN_FACTOR: Real = 10.0;

/// Collision group of the robot's colliders: they meet the world, not each other.
const ROBOT_GROUP: Group = Group::GROUP_1;

/// A rotation taking the x axis onto `axis` (rapier's joints move about or
/// along their frame's x axis).
fn x_onto(axis: &Vector3<Real>) -> UnitQuaternion<Real> {
    UnitQuaternion::rotation_between(&Vector3::x(), axis).unwrap_or_else(|| {
        // axis = -x: half a turn about z.
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
    })
}

/// An actuated joint of the configuration vector.
#[derive(Debug, Clone)]
pub(crate) struct Actuated {
    /// Index into `Model::joints`.
    pub joint: usize,
    /// Its chain.
    pub chain: ChainId,
    /// Its chain's role: its gains and guard group (torso, arm or finger).
    pub group: ChainRole,
    /// Its PD gains, torque limit clipped to the URDF effort.
    pub gains: PdGains,
    /// Its torque guard (Nm); infinite on an unguarded chain.
    pub guard_nm: Real,
}

/// A moving joint in the world.
#[derive(Debug, Clone)]
pub(crate) struct JointBodies {
    /// The impulse joint.
    pub handle: ImpulseJointHandle,
    /// Body of the parent link.
    pub parent: RigidBodyHandle,
    /// Body of the child link (its frame is the child link's frame).
    pub child: RigidBodyHandle,
    /// Joint frame (x = axis) in the parent body.
    pub parent_from_frame: Pose,
    /// Joint frame in the child body.
    pub child_from_frame: Pose,
}

/// The robot's bodies and joints inside a [`PhysicsWorld`].
#[derive(Debug)]
pub(crate) struct RobotBodies {
    /// The robot it was built from.
    pub model: Arc<Model>,
    /// Its parts: roles, guards and the chain of every link.
    pub parts: Arc<RobotParts>,
    /// The actuated joints, in configuration order.
    pub actuated: Vec<Actuated>,
    /// For each joint: its index in `actuated` when it is actuated.
    pub actuated_index: Vec<Option<usize>>,
    /// For each link: its body and the link's pose in that body's frame.
    pub link_body: Vec<(RigidBodyHandle, Pose)>,
    /// For each joint: its bodies and frames (moving joints only).
    pub joint_bodies: Vec<Option<JointBodies>>,
    /// For each link: the moving joints between it and the root, nearest first.
    pub ancestors: Vec<Vec<usize>>,
    /// Every robot collider with the link it belongs to, in build order.
    pub colliders: Vec<(ColliderHandle, usize)>,
    /// The pose of the root link in the world.
    pub world_from_base: Pose,
}

impl RobotBodies {
    /// Builds the robot in `world` with its base at `world_from_base`, at q = 0.
    ///
    /// # Errors
    /// A link whose collision geometry cannot be loaded or given to parry.
    pub fn build(
        model: Arc<Model>,
        parts: Arc<RobotParts>,
        world: &mut PhysicsWorld,
        world_from_base: &Pose,
        params: &TestbedParams,
    ) -> Result<Self, TestbedError> {
        let order = links_depth_first(&model);
        let (body_of_link, body_links) = body_layout(&model, &order);
        let handles = insert_bodies(
            world,
            &model,
            world_from_base,
            &body_of_link,
            &body_links,
            params,
        );
        let colliders = insert_colliders(world, &model, &body_of_link, &handles, params.friction)?;
        let joint_bodies = insert_joints(world, &model, &order, &body_of_link, &handles);
        let (actuated, actuated_index) = actuated_joints(&model, &parts, params);
        let ancestors = moving_ancestors(&model);
        let link_body = body_of_link
            .iter()
            .map(|(b, body_from_link)| (handles[*b], *body_from_link))
            .collect();
        let robot = Self {
            model,
            parts,
            actuated,
            actuated_index,
            link_body,
            joint_bodies,
            ancestors,
            colliders,
            world_from_base: *world_from_base,
        };
        let q0 = vec![0.0; robot.actuated.len()];
        robot.set_motor_targets(world, &q0, &q0, None);
        Ok(robot)
    }

    /// Sets every actuated joint's motor to track `q` with velocity `qd`
    /// (feed-forward), optionally with the finger torque limit replaced by
    /// `finger_torque_limit`; mimic joints track their leader's measured state.
    pub fn set_motor_targets(
        &self,
        world: &mut PhysicsWorld,
        q: &[Real],
        qd: &[Real],
        finger_torque_limit: Option<Real>,
    ) {
        let mut commands = Vec::with_capacity(self.model.joints().len());
        for (i, a) in self.actuated.iter().enumerate() {
            let max_torque = match (a.group, finger_torque_limit) {
                (ChainRole::Finger, Some(limit)) => limit,
                _ => a.gains.max_torque_nm,
            };
            commands.push((a.joint, q[i], qd[i], a.gains, max_torque));
        }
        for (j, joint) in self.model.joints().iter().enumerate() {
            let JointMotion::Mimic {
                leader: i,
                multiplier: m,
                offset: o,
            } = joint.motion
            else {
                continue;
            };
            // Follow the leader's measured position at its commanded speed.
            let q_leader = self.joint_coordinate(world, self.actuated[i].joint);
            let qd_leader = qd[i];
            let g = self.actuated[i].gains;
            let gains = PdGains {
                stiffness: g.stiffness * MIMIC_GAIN_FACTOR,
                damping: g.damping * MIMIC_GAIN_FACTOR,
                max_torque_nm: g.max_torque_nm,
            };
            commands.push((
                j,
                m * q_leader + o,
                m * qd_leader,
                gains,
                gains.max_torque_nm,
            ));
        }
        for (j, target, speed, gains, max_torque) in commands {
            let Some(jb) = &self.joint_bodies[j] else {
                continue;
            };
            let axis = motor_axis(self.model.joints()[j].kind);
            if let Some(joint) = world.impulse_joints.get_mut(jb.handle, false) {
                joint
                    .data
                    .set_motor(axis, target, speed, gains.stiffness, gains.damping);
                joint.data.set_motor_max_force(axis, max_torque);
            }
        }
    }

    /// The coordinate of moving joint `j`, from the simulated poses of its
    /// two bodies (the twist of their relative rotation about the joint axis,
    /// or the offset along it).
    pub fn joint_coordinate(&self, world: &PhysicsWorld, j: usize) -> Real {
        let Some(jb) = &self.joint_bodies[j] else {
            return 0.0;
        };
        let (parent, child) = (&world.bodies[jb.parent], &world.bodies[jb.child]);
        let frame1 = pose_from_glam(parent.position()) * jb.parent_from_frame;
        let frame2 = pose_from_glam(child.position()) * jb.child_from_frame;
        let relative = frame1.inverse() * frame2;
        match self.model.joints()[j].kind {
            JointKind::Prismatic => relative.translation.vector.x,
            _ => {
                let r = relative.rotation.quaternion();
                let angle = 2.0 * r.i.atan2(r.w);
                if angle > std::f64::consts::PI {
                    angle - std::f64::consts::TAU
                } else if angle <= -std::f64::consts::PI {
                    angle + std::f64::consts::TAU
                } else {
                    angle
                }
            }
        }
    }

    /// The measured configuration (actuated joints).
    pub fn configuration(&self, world: &PhysicsWorld) -> Vec<Real> {
        self.actuated
            .iter()
            .map(|a| self.joint_coordinate(world, a.joint))
            .collect()
    }

    /// The value every joint takes for configuration `q` (mimic joints follow
    /// their leader, fixed joints 0).
    pub fn joint_values(&self, q: &[Real]) -> Vec<Real> {
        self.model
            .joints()
            .iter()
            .map(|joint| joint.value(q))
            .collect()
    }

    /// Teleports the robot to `q` at rest (every body still), and holds it
    /// there with the motors.
    pub fn teleport(&self, world: &mut PhysicsWorld, q: &[Real]) {
        let world_from_link = self.world_from_links(q);
        for (l, (body, body_from_link)) in self.link_body.iter().enumerate() {
            // Each body is placed once, by the link that defines its frame.
            if *body_from_link == Pose::identity()
                && let Some(rb) = world.bodies.get_mut(*body)
                && rb.is_dynamic()
            {
                rb.set_position(pose_to_glam(&world_from_link[l]), true);
                rb.set_vels(Default::default(), true);
            }
        }
        let zeros = vec![0.0; q.len()];
        self.set_motor_targets(world, q, &zeros, None);
    }

    /// Places the robot at `q` moving at `qd` (every body at its pose for
    /// `q` with the velocity of its centre of mass and its angular velocity
    /// from the poses at `q - qd dt` and `q`), with the motors tracking `q`
    /// at `qd`: where the physics takes over from the free-space
    /// fast-forward.
    pub fn place(&self, world: &mut PhysicsWorld, q: &[Real], qd: &[Real], dt: Real) {
        let now = self.world_from_links(q);
        let before_q: Vec<Real> = q.iter().zip(qd).map(|(q, v)| q - v * dt).collect();
        let before = self.world_from_links(&before_q);
        for (l, (body, body_from_link)) in self.link_body.iter().enumerate() {
            // Each body is placed once, by the link that defines its frame.
            if *body_from_link == Pose::identity()
                && let Some(rb) = world.bodies.get_mut(*body)
                && rb.is_dynamic()
            {
                let local_com = rb.local_center_of_mass();
                let com = Point3::new(local_com.x, local_com.y, local_com.z);
                let linvel = (now[l] * com - before[l] * com) / dt;
                let turn = (now[l].rotation * before[l].rotation.inverse()).scaled_axis() / dt;
                rb.set_position(pose_to_glam(&now[l]), true);
                rb.set_vels(
                    RigidBodyVelocity {
                        linvel: vec_to_glam(&linvel),
                        angvel: vec_to_glam(&turn),
                    },
                    true,
                );
            }
        }
        self.set_motor_targets(world, q, qd, None);
    }

    /// World pose of every link at configuration `q`, as the model has it
    /// (the simulated poses differ by the joints' compliance).
    pub fn world_from_links(&self, q: &[Real]) -> Vec<Pose> {
        forward_kinematics(&self.model, &self.world_from_base, &self.joint_values(q))
    }

    /// World pose of link `l` as the simulation has it.
    pub fn world_from_link(&self, world: &PhysicsWorld, l: usize) -> Pose {
        let (body, body_from_link) = &self.link_body[l];
        pose_from_glam(world.bodies[*body].position()) * body_from_link
    }

    /// World origin and unit axis of moving joint `j`, as simulated (on the
    /// child body).
    pub fn joint_axis_world(
        &self,
        world: &PhysicsWorld,
        j: usize,
    ) -> (Point3<Real>, Vector3<Real>) {
        let joint = &self.model.joints()[j];
        let pose = self.world_from_link(world, joint.child.0);
        (
            Point3::from(pose.translation.vector),
            pose.rotation * joint.axis,
        )
    }
}

fn motor_axis(kind: JointKind) -> JointAxis {
    if kind == JointKind::Prismatic {
        JointAxis::LinX
    } else {
        JointAxis::AngX
    }
}

/// One rigid body per link that is the root or the child of a moving joint;
/// links behind fixed joints are merged into their parent's body. Returns,
/// per link, its body and the link's pose in the body, and per body the link
/// defining it (bodies in `order`, parents first).
fn body_layout(model: &Model, order: &[usize]) -> (Vec<(usize, Pose)>, Vec<usize>) {
    let joints = model.joints();
    let mut body_of_link: Vec<Option<(usize, Pose)>> = vec![None; model.link_count()];
    let mut body_links: Vec<usize> = Vec::new();
    for &l in order {
        match model.link(LinkId(l)).parent_joint {
            Some(j) if joints[j].kind == JointKind::Fixed => {
                let joint = &joints[j];
                let (b, body_from_parent) =
                    body_of_link[joint.parent.0].expect("parents precede children");
                body_of_link[l] = Some((b, body_from_parent * joint.parent_from_joint));
            }
            _ => {
                body_of_link[l] = Some((body_links.len(), Pose::identity()));
                body_links.push(l);
            }
        }
    }
    let body_of_link = body_of_link
        .into_iter()
        .map(|b| b.expect("every link is reachable from the root"))
        .collect();
    (body_of_link, body_links)
}

/// Inserts the bodies at q = 0, each with the mass properties of its merged
/// links (the root fixed, the others dynamic and never asleep).
fn insert_bodies(
    world: &mut PhysicsWorld,
    model: &Model,
    world_from_base: &Pose,
    body_of_link: &[(usize, Pose)],
    body_links: &[usize],
    params: &TestbedParams,
) -> Vec<RigidBodyHandle> {
    let gravity_scale = match params.gravity {
        RobotGravity::Compensated => 0.0,
        RobotGravity::Uncompensated => 1.0,
    };
    let mut mprops = vec![MassProperties::default(); body_links.len()];
    for (l, (b, body_from_link)) in body_of_link.iter().enumerate() {
        if let Some(inertial) = &model.link(LinkId(l)).inertial {
            let body_from_inertial = body_from_link * inertial.link_from_inertial;
            mprops[*b] += mass_properties(inertial.mass_kg, &body_from_inertial, &inertial.inertia);
        }
    }
    let world_from_link =
        forward_kinematics(model, world_from_base, &vec![0.0; model.joints().len()]);
    let mut handles = Vec::with_capacity(body_links.len());
    for (b, &l) in body_links.iter().enumerate() {
        let builder = if b == 0 {
            RigidBodyBuilder::fixed()
        } else {
            let mut mp = mprops[b];
            if mp.mass() < MIN_MASS_KG {
                mp = MassProperties::new(
                    vec_to_glam(&Vector3::zeros()),
                    MIN_MASS_KG,
                    vec_to_glam(&Vector3::repeat(MIN_INERTIA)),
                );
            }
            RigidBodyBuilder::dynamic()
                .additional_mass_properties(mp)
                .gravity_scale(gravity_scale)
                .can_sleep(false)
        };
        handles.push(world.insert_body(builder.pose(pose_to_glam(&world_from_link[l])).build()));
    }
    handles
}

/// Inserts every link's collision shapes, massless (the inertials carry the
/// mass), in a group that does not collide with itself: the planner keeps
/// the robot free of self-collision, and contacts between its own links
/// would only add internal forces. Returns each collider with its link.
fn insert_colliders(
    world: &mut PhysicsWorld,
    model: &Model,
    body_of_link: &[(usize, Pose)],
    handles: &[RigidBodyHandle],
    friction: Real,
) -> Result<Vec<(ColliderHandle, usize)>, TestbedError> {
    let groups = InteractionGroups::new(ROBOT_GROUP, !ROBOT_GROUP, InteractionTestMode::And);
    let mut colliders = Vec::new();
    for (l, (b, body_from_link)) in body_of_link.iter().enumerate() {
        for c in model.link_parry_shapes(LinkId(l))? {
            let body_from_shape = body_from_link * c.link_from_shape * c.shape_from_parry;
            let collider = ColliderBuilder::new(c.shape)
                .position(pose_to_glam(&body_from_shape))
                .density(0.0)
                .friction(friction)
                .collision_groups(groups)
                .build();
            colliders.push((world.insert_collider(collider, Some(handles[*b])), l));
        }
    }
    Ok(colliders)
}

/// Inserts an impulse joint (with a force-based motor and the URDF's limits)
/// for every moving joint, parents first: the solver order follows
/// insertion. Returns, per joint, its bodies and frames.
fn insert_joints(
    world: &mut PhysicsWorld,
    model: &Model,
    order: &[usize],
    body_of_link: &[(usize, Pose)],
    handles: &[RigidBodyHandle],
) -> Vec<Option<JointBodies>> {
    let joints = model.joints();
    let mut joint_bodies = vec![None; joints.len()];
    for &l in order.iter().rev() {
        let Some(j) = model.link(LinkId(l)).parent_joint else {
            continue;
        };
        let joint = &joints[j];
        if joint.kind == JointKind::Fixed {
            continue;
        }
        let (pb, body_from_parent) = &body_of_link[joint.parent.0];
        let frame = Pose::from_parts(Vector3::zeros().into(), x_onto(&joint.axis));
        let parent_from_frame = body_from_parent * joint.parent_from_joint * frame;
        let axis = motor_axis(joint.kind);
        let locked = match joint.kind {
            JointKind::Prismatic => JointAxesMask::LOCKED_PRISMATIC_AXES,
            _ => JointAxesMask::LOCKED_REVOLUTE_AXES,
        };
        let mut data: GenericJoint = GenericJointBuilder::new(locked)
            .local_frame1(pose_to_glam(&parent_from_frame))
            .local_frame2(pose_to_glam(&frame))
            .contacts_enabled(false)
            .build();
        if matches!(joint.kind, JointKind::Revolute | JointKind::Prismatic) {
            data.set_limits(axis, [joint.limits.lower, joint.limits.upper]);
        }
        data.set_motor_model(axis, MotorModel::ForceBased);
        let (parent, child) = (handles[*pb], handles[body_of_link[l].0]);
        let handle = world.impulse_joints.insert(parent, child, data, true);
        joint_bodies[j] = Some(JointBodies {
            handle,
            parent,
            child,
            parent_from_frame,
            child_from_frame: frame,
        });
    }
    joint_bodies
}

/// The actuated joints in configuration order, each with its chain's gains
/// and guard (the torque limit clipped to the URDF effort), and per joint
/// its index among them.
fn actuated_joints(
    model: &Model,
    parts: &RobotParts,
    params: &TestbedParams,
) -> (Vec<Actuated>, Vec<Option<usize>>) {
    let joints = model.joints();
    let mut actuated = Vec::with_capacity(model.dof());
    let mut actuated_index = vec![None; joints.len()];
    for (j, joint) in joints.iter().enumerate() {
        let JointMotion::Actuated { index } = joint.motion else {
            continue;
        };
        let chain = parts.chain_of_joint(index);
        let part = parts.part(chain);
        let (mut gains, guard_nm) = match part.role {
            ChainRole::Torso => (params.torso_gains, params.torso_torque_guard_nm),
            ChainRole::Arm => (params.arm_gains, params.arm_torque_guard_nm),
            // A palm chain has no actuated joint (RobotParts checks it).
            ChainRole::Finger | ChainRole::Palm => {
                (params.finger_gains, params.finger_torque_guard_nm)
            }
        };
        let guard_nm = if part.guarded {
            guard_nm
        } else {
            Real::INFINITY
        };
        // A joint without a URDF effort (0 or none) keeps its group's limit.
        let effort = joint.limits.effort;
        if effort > 0.0 {
            gains.max_torque_nm = gains.max_torque_nm.min(effort);
        }
        debug_assert_eq!(index, actuated.len(), "q follows document order");
        actuated_index[j] = Some(index);
        actuated.push(Actuated {
            joint: j,
            chain,
            group: part.role,
            gains,
            guard_nm,
        });
    }
    (actuated, actuated_index)
}

/// For each link: the moving joints between it and the root, nearest first.
fn moving_ancestors(model: &Model) -> Vec<Vec<usize>> {
    let joints = model.joints();
    (0..model.link_count())
        .map(|l| {
            let mut list = Vec::new();
            let mut link = LinkId(l);
            while let Some(j) = model.link(link).parent_joint {
                if joints[j].kind != JointKind::Fixed {
                    list.push(j);
                }
                link = joints[j].parent;
            }
            list
        })
        .collect()
}

/// Link indices ordered so that every parent precedes its children: depth
/// first from the root, children in document order. The order fixes the
/// rigid bodies' insertion order, and so the solver's.
fn links_depth_first(model: &Model) -> Vec<usize> {
    let mut order = Vec::with_capacity(model.link_count());
    let mut stack = vec![model.root_link().0];
    while let Some(l) = stack.pop() {
        order.push(l);
        // Children in reverse document order so they pop in document order.
        for j in model.joints().iter().rev() {
            if j.parent.0 == l {
                stack.push(j.child.0);
            }
        }
    }
    order
}

/// World pose of every link for the joint values `values` (one per joint).
fn forward_kinematics(model: &Model, world_from_base: &Pose, values: &[Real]) -> Vec<Pose> {
    let joints = model.joints();
    let mut out = vec![*world_from_base; model.link_count()];
    for l in links_depth_first(model) {
        let Some(j) = model.link(LinkId(l)).parent_joint else {
            continue;
        };
        let joint = &joints[j];
        let motion = match joint.kind {
            JointKind::Fixed => Pose::identity(),
            JointKind::Prismatic => {
                Pose::from_parts((joint.axis * values[j]).into(), UnitQuaternion::identity())
            }
            JointKind::Revolute | JointKind::Continuous => Pose::from_parts(
                Vector3::zeros().into(),
                UnitQuaternion::from_axis_angle(
                    &nalgebra::Unit::new_normalize(joint.axis),
                    values[j],
                ),
            ),
        };
        out[l] = out[joint.parent.0] * joint.parent_from_joint * motion;
    }
    out
}

/// Mass properties of `mass` with `inertia` (about the centre of mass, in the
/// inertial frame) placed at `body_from_inertial`, through a principal-axis
/// decomposition so that only rotations and vectors cross into parry's types.
fn mass_properties(
    mass: Real,
    body_from_inertial: &Pose,
    inertia: &Matrix3<Real>,
) -> MassProperties {
    let eigen = inertia.symmetric_eigen();
    let mut axes = eigen.eigenvectors;
    let mut principal = eigen.eigenvalues;
    if axes.determinant() < 0.0 {
        axes.swap_columns(1, 2);
        principal.swap_rows(1, 2);
    }
    let frame = UnitQuaternion::from_matrix(&axes);
    let principal = principal.map(|v| v.max(MIN_INERTIA));
    MassProperties::with_principal_inertia_frame(
        vec_to_glam(&body_from_inertial.translation.vector),
        mass.max(MIN_MASS_KG),
        vec_to_glam(&principal),
        rotation_to_glam(&(body_from_inertial.rotation * frame)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn x_onto_maps_x_to_the_axis() {
        for axis in [Vector3::x(), -Vector3::x(), Vector3::y(), -Vector3::z()] {
            assert!((x_onto(&axis) * Vector3::x() - axis).norm() < 1e-12);
        }
    }

    #[test]
    fn principal_decomposition_keeps_the_inertia() {
        let inertia = Matrix3::new(2.0, 0.1, 0.0, 0.1, 3.0, 0.2, 0.0, 0.2, 4.0);
        let mp = mass_properties(1.5, &Pose::identity(), &inertia);
        assert!((mp.mass() - 1.5).abs() < 1e-12);
        let back = mp.reconstruct_inertia_matrix();
        let cols = back.to_cols_array();
        for r in 0..3 {
            for c in 0..3 {
                assert!((cols[c * 3 + r] - inertia[(r, c)]).abs() < 1e-9);
            }
        }
    }
}
