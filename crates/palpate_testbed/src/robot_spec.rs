//! The robot as the physics needs it, read from its URDF: the link tree, joint
//! frames, axes, limits, mimic couplings, inertials and primitive collision
//! shapes.
//!
//! `palpate_kinematics::Model` describes the same robot for planning but not
//! its inertials; the testbed reads the URDF itself (with urdf-rs) so that the
//! physics model is complete; the testbed checks that both agree on the
//! joints and the order of the configuration vector.

use std::path::{Path, PathBuf};

use palpate_geometry::math::{Matrix3, Pose, Real, Vector3, pose_from_xyz_rpy};

use crate::error::TestbedError;

/// The kind of a URDF joint, as far as the physics is concerned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum JointKind {
    /// Rigid: the child link is merged into its parent's body.
    Fixed,
    /// Rotation about the axis, with position limits.
    Revolute,
    /// Rotation about the axis without limits.
    Continuous,
    /// Translation along the axis, with position limits.
    Prismatic,
}

/// A collision primitive in its link frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Primitive {
    /// A box with the given half extents (m).
    Cuboid { half_extents: Vector3<Real> },
    /// A cylinder along the link-local z axis (URDF convention).
    Cylinder { radius: Real, length: Real },
    /// A sphere.
    Sphere { radius: Real },
}

/// One collision shape of a link.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CollisionSpec {
    /// Pose of the shape in the link frame.
    pub link_from_shape: Pose,
    /// The shape.
    pub primitive: Primitive,
}

/// Mass properties of a link, in its link frame.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct InertialSpec {
    /// Mass (kg).
    pub mass: Real,
    /// Pose of the inertial frame (origin at the centre of mass) in the link frame.
    pub link_from_inertial: Pose,
    /// Inertia tensor about the centre of mass, in the inertial frame (kg m^2).
    pub inertia: Matrix3<Real>,
}

/// A link of the tree.
#[derive(Debug, Clone)]
pub(crate) struct LinkSpec {
    /// URDF name.
    pub name: String,
    /// Index of the joint whose child this link is (`None` for the root).
    pub parent_joint: Option<usize>,
    /// Mass properties, `None` when the URDF gives none (or a zero mass).
    pub inertial: Option<InertialSpec>,
    /// Primitive collision shapes.
    pub collisions: Vec<CollisionSpec>,
}

/// A joint of the tree.
#[derive(Debug, Clone)]
pub(crate) struct JointSpec {
    /// URDF name.
    pub name: String,
    /// Kind.
    pub kind: JointKind,
    /// Index of the parent link.
    pub parent_link: usize,
    /// Index of the child link.
    pub child_link: usize,
    /// Pose of the joint frame (= child link frame at q = 0) in the parent link frame.
    pub parent_from_joint: Pose,
    /// Unit axis in the joint frame.
    pub axis: Vector3<Real>,
    /// Position limits `(lower, upper)` for revolute and prismatic joints.
    pub limits: Option<(Real, Real)>,
    /// Effort limit (Nm or N); 0 when the URDF gives none.
    pub effort: Real,
    /// `(leader joint index, multiplier, offset)` when this joint mimics another.
    pub mimic: Option<(usize, Real, Real)>,
}

impl JointSpec {
    /// True for joints with a degree of freedom (not fixed).
    pub fn is_moving(&self) -> bool {
        self.kind != JointKind::Fixed
    }
}

/// The whole robot.
#[derive(Debug, Clone)]
pub(crate) struct RobotSpec {
    /// Links, in URDF document order.
    pub links: Vec<LinkSpec>,
    /// Joints, in URDF document order.
    pub joints: Vec<JointSpec>,
    /// Index of the root link.
    pub root: usize,
    /// Joint indices of the configuration vector: moving, non-mimic joints
    /// in URDF document order.
    pub actuated: Vec<usize>,
    /// The URDF file, for error messages.
    pub path: PathBuf,
}

impl RobotSpec {
    /// Reads and validates a URDF file.
    pub fn from_urdf_file(path: &Path) -> Result<Self, TestbedError> {
        let robot = urdf_rs::read_file(path).map_err(|e| TestbedError::Urdf {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        Self::from_urdf(&robot, path)
    }

    /// Reads and validates a URDF document held in memory; `origin` names it in errors.
    #[cfg(test)]
    pub fn from_urdf_str(text: &str, origin: &Path) -> Result<Self, TestbedError> {
        let robot = urdf_rs::read_from_string(text).map_err(|e| TestbedError::Urdf {
            path: origin.to_path_buf(),
            reason: e.to_string(),
        })?;
        Self::from_urdf(&robot, origin)
    }

    fn from_urdf(robot: &urdf_rs::Robot, path: &Path) -> Result<Self, TestbedError> {
        let field = |field: String, reason: String| TestbedError::UrdfField {
            path: path.to_path_buf(),
            field,
            reason,
        };
        let link_index = |name: &str, what: &str| {
            robot
                .links
                .iter()
                .position(|l| l.name == name)
                .ok_or_else(|| field(what.to_string(), format!("unknown link `{name}`")))
        };

        let mut links = Vec::with_capacity(robot.links.len());
        for link in &robot.links {
            links.push(LinkSpec {
                name: link.name.clone(),
                parent_joint: None,
                inertial: read_inertial(&link.inertial, &link.name, path)?,
                collisions: read_collisions(link, path)?,
            });
        }

        let mut joints = Vec::with_capacity(robot.joints.len());
        for (j, joint) in robot.joints.iter().enumerate() {
            let at = |what: &str| format!("joint `{}`: {what}", joint.name);
            let kind = match joint.joint_type {
                urdf_rs::JointType::Fixed => JointKind::Fixed,
                urdf_rs::JointType::Revolute => JointKind::Revolute,
                urdf_rs::JointType::Continuous => JointKind::Continuous,
                urdf_rs::JointType::Prismatic => JointKind::Prismatic,
                ref other => {
                    return Err(field(
                        at("type"),
                        format!("{other:?} joints are not supported by the testbed"),
                    ));
                }
            };
            let parent_link = link_index(&joint.parent.link, &at("parent"))?;
            let child_link = link_index(&joint.child.link, &at("child"))?;
            if links[child_link].parent_joint.is_some() {
                return Err(field(
                    at("child"),
                    format!("link `{}` has two parent joints", joint.child.link),
                ));
            }
            links[child_link].parent_joint = Some(j);
            let axis = Vector3::from(joint.axis.xyz.0);
            let axis = if kind == JointKind::Fixed {
                Vector3::x()
            } else {
                axis.try_normalize(1e-9)
                    .filter(|a| a.iter().all(|c| c.is_finite()))
                    .ok_or_else(|| field(at("axis"), "zero or non-finite axis".into()))?
            };
            let limits = match kind {
                JointKind::Revolute | JointKind::Prismatic => {
                    let (lo, hi) = (joint.limit.lower, joint.limit.upper);
                    if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                        return Err(field(at("limit"), format!("invalid limits [{lo}, {hi}]")));
                    }
                    Some((lo, hi))
                }
                JointKind::Fixed | JointKind::Continuous => None,
            };
            let parent_from_joint = read_pose(&joint.origin, &at("origin"), path)?;
            joints.push(JointSpec {
                name: joint.name.clone(),
                kind,
                parent_link,
                child_link,
                parent_from_joint,
                axis,
                limits,
                effort: joint.limit.effort.max(0.0),
                mimic: None,
            });
        }
        for (j, joint) in robot.joints.iter().enumerate() {
            if let Some(mimic) = &joint.mimic {
                let at = format!("joint `{}`: mimic", joint.name);
                let leader = robot
                    .joints
                    .iter()
                    .position(|o| o.name == mimic.joint)
                    .ok_or_else(|| field(at.clone(), format!("unknown joint `{}`", mimic.joint)))?;
                if robot.joints[leader].mimic.is_some() || !joints[leader].is_moving() {
                    return Err(field(
                        at,
                        format!("leader `{}` must be a moving, non-mimic joint", mimic.joint),
                    ));
                }
                joints[j].mimic = Some((
                    leader,
                    mimic.multiplier.unwrap_or(1.0),
                    mimic.offset.unwrap_or(0.0),
                ));
            }
        }

        let roots: Vec<usize> = (0..links.len())
            .filter(|&l| links[l].parent_joint.is_none())
            .collect();
        let root = match roots.as_slice() {
            [root] => *root,
            _ => {
                return Err(field(
                    "robot".into(),
                    format!("expected exactly one root link, found {}", roots.len()),
                ));
            }
        };
        let actuated = (0..joints.len())
            .filter(|&j| joints[j].is_moving() && joints[j].mimic.is_none())
            .collect();
        let spec = Self {
            links,
            joints,
            root,
            actuated,
            path: path.to_path_buf(),
        };
        // A cycle would leave some link unreachable from the root.
        let reachable = spec.links_depth_first().len();
        if reachable != spec.links.len() {
            return Err(field(
                "robot".into(),
                "the joints do not form a tree rooted at one link".into(),
            ));
        }
        Ok(spec)
    }

    /// Link indices ordered so that every parent precedes its children.
    pub fn links_depth_first(&self) -> Vec<usize> {
        let mut order = Vec::with_capacity(self.links.len());
        let mut stack = vec![self.root];
        while let Some(l) = stack.pop() {
            order.push(l);
            // Children in reverse document order so they pop in document order.
            for j in self.joints.iter().rev() {
                if j.parent_link == l {
                    stack.push(j.child_link);
                }
            }
            if order.len() > self.links.len() {
                break;
            }
        }
        order
    }

    /// Names of the actuated joints, in configuration order.
    pub fn actuated_names(&self) -> Vec<String> {
        self.actuated
            .iter()
            .map(|&j| self.joints[j].name.clone())
            .collect()
    }
}

fn read_pose(pose: &urdf_rs::Pose, what: &str, path: &Path) -> Result<Pose, TestbedError> {
    let (xyz, rpy) = (pose.xyz.0, pose.rpy.0);
    if xyz.iter().chain(rpy.iter()).any(|v| !v.is_finite()) {
        return Err(TestbedError::UrdfField {
            path: path.to_path_buf(),
            field: what.to_string(),
            reason: "non-finite origin".into(),
        });
    }
    Ok(pose_from_xyz_rpy(xyz, rpy))
}

fn read_inertial(
    inertial: &urdf_rs::Inertial,
    link: &str,
    path: &Path,
) -> Result<Option<InertialSpec>, TestbedError> {
    let what = format!("link `{link}`: inertial");
    let mass = inertial.mass.value;
    let i = &inertial.inertia;
    let values = [mass, i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz];
    if values.iter().any(|v| !v.is_finite()) || mass < 0.0 {
        return Err(TestbedError::UrdfField {
            path: path.to_path_buf(),
            field: what,
            reason: "negative or non-finite mass or inertia".into(),
        });
    }
    if mass == 0.0 {
        return Ok(None);
    }
    let inertia = Matrix3::new(
        i.ixx, i.ixy, i.ixz, //
        i.ixy, i.iyy, i.iyz, //
        i.ixz, i.iyz, i.izz,
    );
    Ok(Some(InertialSpec {
        mass,
        link_from_inertial: read_pose(&inertial.origin, &what, path)?,
        inertia,
    }))
}

fn read_collisions(link: &urdf_rs::Link, path: &Path) -> Result<Vec<CollisionSpec>, TestbedError> {
    let mut out = Vec::with_capacity(link.collision.len());
    for (k, c) in link.collision.iter().enumerate() {
        let what = format!("link `{}`: collision {k}", link.name);
        let bad = |reason: String| TestbedError::UrdfField {
            path: path.to_path_buf(),
            field: what.clone(),
            reason,
        };
        let positive = |v: f64| v.is_finite() && v > 0.0;
        let primitive = match &c.geometry {
            urdf_rs::Geometry::Box { size } => {
                if !size.0.iter().all(|&s| positive(s)) {
                    return Err(bad(format!("invalid box size {:?}", size.0)));
                }
                Primitive::Cuboid {
                    half_extents: Vector3::from(size.0) * 0.5,
                }
            }
            urdf_rs::Geometry::Cylinder { radius, length } => {
                if !(positive(*radius) && positive(*length)) {
                    return Err(bad(format!("invalid cylinder r={radius} l={length}")));
                }
                Primitive::Cylinder {
                    radius: *radius,
                    length: *length,
                }
            }
            urdf_rs::Geometry::Sphere { radius } => {
                if !positive(*radius) {
                    return Err(bad(format!("invalid sphere radius {radius}")));
                }
                Primitive::Sphere { radius: *radius }
            }
            other => {
                return Err(bad(format!(
                    "only box, cylinder and sphere collisions are simulated, found {other:?}"
                )));
            }
        };
        out.push(CollisionSpec {
            link_from_shape: read_pose(&c.origin, &what, path)?,
            primitive,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TWO_LINKS: &str = r#"<robot name="r">
      <link name="base"/>
      <link name="a"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
        <collision><geometry><box size="0.1 0.2 0.3"/></geometry></collision></link>
      <link name="b"/>
      <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 2"/>
        <limit lower="-1" upper="1" effort="5" velocity="1"/></joint>
      <joint name="j2" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="5" velocity="1"/><mimic joint="j1" multiplier="2"/></joint>
    </robot>"#;

    #[test]
    fn reads_tree_axes_mimic_and_actuated_order() {
        let spec = RobotSpec::from_urdf_str(TWO_LINKS, Path::new("<two>")).unwrap();
        assert_eq!(spec.links[spec.root].name, "base");
        assert_eq!(spec.actuated_names(), vec!["j1".to_string()]);
        assert!((spec.joints[0].axis - Vector3::z()).norm() < 1e-12);
        assert_eq!(spec.joints[1].mimic, Some((0, 2.0, 0.0)));
        assert!(spec.links[1].inertial.is_some());
        assert!(spec.links[2].inertial.is_none());
        assert_eq!(spec.links_depth_first(), vec![0, 1, 2]);
    }

    #[test]
    fn unknown_mimic_leader_names_the_joint() {
        let text = TWO_LINKS.replace(r#"mimic joint="j1""#, r#"mimic joint="nope""#);
        let err = RobotSpec::from_urdf_str(&text, Path::new("<two>")).unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains("j2") && msg.contains("nope"), "{msg}");
    }

    #[test]
    fn mesh_collisions_are_rejected_with_the_link_name() {
        let text = TWO_LINKS.replace(
            r#"<box size="0.1 0.2 0.3"/>"#,
            r#"<mesh filename="a.stl"/>"#,
        );
        let err = RobotSpec::from_urdf_str(&text, Path::new("<two>")).unwrap_err();
        assert!(err.to_string().contains("link `a`"), "{err}");
    }
}
