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

use palpate_geometry::convert::{pose_from_glam, pose_to_glam, rotation_to_glam, vec_to_glam};
use palpate_geometry::math::{Matrix3, Point3, Pose, Real, UnitQuaternion, Vector3};
use rapier3d_f64::parry::mass_properties::MassProperties;
use rapier3d_f64::prelude::{
    ColliderBuilder, ColliderHandle, GenericJoint, GenericJointBuilder, Group, ImpulseJointHandle,
    InteractionGroups, InteractionTestMode, JointAxesMask, JointAxis, MotorModel, PhysicsWorld,
    RigidBodyBuilder, RigidBodyHandle,
};

use crate::params::{PdGains, RobotGravity, TestbedParams};
use crate::robot_spec::{JointKind, Primitive, RobotSpec};

/// Which guard and gains an actuated joint gets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum JointGroup {
    /// A torso joint.
    Torso,
    /// An arm joint.
    Arm,
    /// A finger joint.
    Finger,
}

/// The chain a joint belongs to, from the robot contract's names:
/// `torso_joint_1` -> `torso`, `arm_joint_3` -> `arm`, `index_joint_2` -> `index`.
/// A name without `_joint` is its own chain.
pub(crate) fn chain_of_joint(name: &str) -> &str {
    name.find("_joint").map_or(name, |i| &name[..i])
}

/// The group of a chain: `torso`, `arm`, anything else is a finger.
pub(crate) fn group_of_chain(chain: &str) -> JointGroup {
    match chain {
        "torso" => JointGroup::Torso,
        "arm" => JointGroup::Arm,
        _ => JointGroup::Finger,
    }
}

/// Smallest mass and principal inertia given to a body whose links carry no
/// inertial: a dynamic body needs positive mass.
const MIN_MASS_KG: Real = 1e-3;
const MIN_INERTIA: Real = 2e-5;

/// A mimic joint's motor is this much stiffer (and more damped) than its
/// leader's, so that it follows the leader like the hand's rigid coupling.
const MIMIC_GAIN_FACTOR: Real = 10.0;

/// Collision group of the robot's colliders: they meet the world, not each other.
const ROBOT_GROUP: Group = Group::GROUP_1;

/// Rapier's cylinder axis is y; URDF's is z.
fn y_to_z() -> Pose {
    Pose::from_parts(
        Vector3::zeros().into(),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
    )
}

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
    /// Index into `RobotSpec::joints`.
    pub joint: usize,
    /// Its guard and gains group.
    pub group: JointGroup,
    /// Its PD gains, torque limit clipped to the URDF effort.
    pub gains: PdGains,
    /// Its torque guard (Nm).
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
    /// The description it was built from.
    pub spec: RobotSpec,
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
    pub fn build(
        spec: RobotSpec,
        world: &mut PhysicsWorld,
        world_from_base: &Pose,
        params: &TestbedParams,
    ) -> Self {
        let n_links = spec.links.len();
        let gravity_scale = match params.gravity {
            RobotGravity::Compensated => 0.0,
            RobotGravity::Uncompensated => 1.0,
        };
        let order = spec.links_depth_first();

        // Bodies: one per link that is the root or the child of a moving joint.
        let mut body_of_link: Vec<Option<(usize, Pose)>> = vec![None; n_links];
        let mut body_links: Vec<usize> = Vec::new(); // the link defining each body
        for &l in &order {
            match spec.links[l].parent_joint {
                Some(j) if !spec.joints[j].is_moving() => {
                    let joint = &spec.joints[j];
                    let (b, body_from_parent) =
                        body_of_link[joint.parent_link].expect("parents precede children");
                    body_of_link[l] = Some((b, body_from_parent * joint.parent_from_joint));
                }
                _ => {
                    body_of_link[l] = Some((body_links.len(), Pose::identity()));
                    body_links.push(l);
                }
            }
        }
        let body_of_link: Vec<(usize, Pose)> = body_of_link
            .into_iter()
            .map(|b| b.expect("every link is reachable from the root"))
            .collect();

        // Mass properties per body, summed over its merged links.
        let mut mprops = vec![MassProperties::default(); body_links.len()];
        for (link, (b, body_from_link)) in spec.links.iter().zip(&body_of_link) {
            if let Some(inertial) = &link.inertial {
                let body_from_inertial = body_from_link * inertial.link_from_inertial;
                mprops[*b] +=
                    mass_properties(inertial.mass, &body_from_inertial, &inertial.inertia);
            }
        }

        let world_from_link =
            forward_kinematics(&spec, world_from_base, &vec![0.0; spec.joints.len()]);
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
            handles
                .push(world.insert_body(builder.pose(pose_to_glam(&world_from_link[l])).build()));
        }

        // Colliders, massless (the inertials above carry the mass), in a
        // group that does not collide with itself: the planner keeps the robot
        // free of self-collision, and contacts between its own links would
        // only add internal forces.
        let groups = InteractionGroups::new(ROBOT_GROUP, !ROBOT_GROUP, InteractionTestMode::And);
        let mut colliders = Vec::new();
        for (l, (link, (b, body_from_link))) in spec.links.iter().zip(&body_of_link).enumerate() {
            for c in &link.collisions {
                let (builder, shape_from_rapier) = match c.primitive {
                    Primitive::Cuboid { half_extents: h } => {
                        (ColliderBuilder::cuboid(h.x, h.y, h.z), Pose::identity())
                    }
                    Primitive::Cylinder { radius, length } => {
                        (ColliderBuilder::cylinder(0.5 * length, radius), y_to_z())
                    }
                    Primitive::Sphere { radius } => {
                        (ColliderBuilder::ball(radius), Pose::identity())
                    }
                };
                let body_from_shape = body_from_link * c.link_from_shape * shape_from_rapier;
                let collider = builder
                    .position(pose_to_glam(&body_from_shape))
                    .density(0.0)
                    .friction(params.friction)
                    .collision_groups(groups)
                    .build();
                colliders.push((world.insert_collider(collider, Some(handles[*b])), l));
            }
        }

        // Impulse joints, parents first (the solver order follows insertion).
        let mut joint_bodies = vec![None; spec.joints.len()];
        for &l in order.iter().rev() {
            let Some(j) = spec.links[l].parent_joint else {
                continue;
            };
            let joint = &spec.joints[j];
            if !joint.is_moving() {
                continue;
            }
            let (pb, body_from_parent) = &body_of_link[joint.parent_link];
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
            if let Some((lo, hi)) = joint.limits {
                data.set_limits(axis, [lo, hi]);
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

        // Actuated joints: motors with their group's gains.
        let mut actuated = Vec::with_capacity(spec.actuated.len());
        let mut actuated_index = vec![None; spec.joints.len()];
        for (i, &j) in spec.actuated.iter().enumerate() {
            let joint = &spec.joints[j];
            let group = group_of_chain(chain_of_joint(&joint.name));
            let (mut gains, guard_nm) = match group {
                JointGroup::Torso => (params.torso_gains, params.torso_torque_guard_nm),
                JointGroup::Arm => (params.arm_gains, params.arm_torque_guard_nm),
                JointGroup::Finger => (params.finger_gains, params.finger_torque_guard_nm),
            };
            if joint.effort > 0.0 {
                gains.max_torque_nm = gains.max_torque_nm.min(joint.effort);
            }
            actuated_index[j] = Some(i);
            actuated.push(Actuated {
                joint: j,
                group,
                gains,
                guard_nm,
            });
        }

        let mut ancestors = vec![Vec::new(); n_links];
        for (l, list) in ancestors.iter_mut().enumerate() {
            let mut link = l;
            while let Some(j) = spec.links[link].parent_joint {
                if spec.joints[j].is_moving() {
                    list.push(j);
                }
                link = spec.joints[j].parent_link;
            }
        }

        let link_body = body_of_link
            .iter()
            .map(|(b, body_from_link)| (handles[*b], *body_from_link))
            .collect();
        let robot = Self {
            spec,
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
        robot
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
        let mut commands = Vec::with_capacity(self.spec.joints.len());
        for (i, a) in self.actuated.iter().enumerate() {
            let max_torque = match (a.group, finger_torque_limit) {
                (JointGroup::Finger, Some(limit)) => limit,
                _ => a.gains.max_torque_nm,
            };
            commands.push((a.joint, q[i], qd[i], a.gains, max_torque));
        }
        for (j, joint) in self.spec.joints.iter().enumerate() {
            let Some((leader, m, o)) = joint.mimic else {
                continue;
            };
            let Some(i) = self.actuated_index[leader] else {
                continue;
            };
            // Follow the leader's measured position at its commanded speed.
            let q_leader = self.joint_coordinate(world, leader);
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
            let axis = motor_axis(self.spec.joints[j].kind);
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
        match self.spec.joints[j].kind {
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
        let value = |j: usize| self.actuated_index[j].map_or(0.0, |i| q[i]);
        self.spec
            .joints
            .iter()
            .enumerate()
            .map(|(j, joint)| match (joint.is_moving(), joint.mimic) {
                (false, _) => 0.0,
                (true, Some((leader, m, o))) => m * value(leader) + o,
                (true, None) => value(j),
            })
            .collect()
    }

    /// Teleports the robot to `q` at rest (every body still), and holds it
    /// there with the motors.
    pub fn teleport(&self, world: &mut PhysicsWorld, q: &[Real]) {
        let world_from_link =
            forward_kinematics(&self.spec, &self.world_from_base, &self.joint_values(q));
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
        let joint = &self.spec.joints[j];
        let pose = self.world_from_link(world, joint.child_link);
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

/// World pose of every link for the joint values `values` (one per joint).
fn forward_kinematics(spec: &RobotSpec, world_from_base: &Pose, values: &[Real]) -> Vec<Pose> {
    let mut out = vec![*world_from_base; spec.links.len()];
    for l in spec.links_depth_first() {
        let Some(j) = spec.links[l].parent_joint else {
            continue;
        };
        let joint = &spec.joints[j];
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
        out[l] = out[joint.parent_link] * joint.parent_from_joint * motion;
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
    fn chains_follow_the_contract_names() {
        assert_eq!(chain_of_joint("torso_joint_1"), "torso");
        assert_eq!(chain_of_joint("arm_joint_7"), "arm");
        assert_eq!(chain_of_joint("index_joint_2"), "index");
        assert_eq!(group_of_chain("thumb"), JointGroup::Finger);
        assert_eq!(group_of_chain("arm"), JointGroup::Arm);
    }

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
