//! The immutable robot model: links, joints, limits and the configuration
//! layout, built from a URDF.
//!
//! Loading checks everything a wrong model could hide behind: unknown links,
//! two parents, several roots, zero axes, inverted limits, mimic joints that
//! follow nothing, and (through [`crate::scan`]) elements urdf-rs would drop
//! without a word. What is ignored on purpose is listed in
//! [`Model::warnings`].

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use palpate_geometry::math::{Matrix3, Pose, Real, Vector3, pose_from_xyz_rpy};

use crate::collision::{
    CollisionShape, MeshSearch, ParryShape, RawCollision, raw_collision, resolve_collision,
};
use crate::error::KinematicsError;
use crate::package_path::PackagePath;
use crate::scan::{ScannedElement, scan_elements};

/// Index of a link in a [`Model`] (document order of `<link>` elements).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct LinkId(pub usize);

/// The kinds of joints the model supports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis, within position limits.
    Revolute,
    /// Rotation about the axis without position limits.
    Continuous,
    /// Translation along the axis, within position limits.
    Prismatic,
    /// No motion.
    Fixed,
}

impl JointKind {
    /// True for revolute and continuous joints.
    #[must_use]
    pub fn is_rotational(self) -> bool {
        matches!(self, Self::Revolute | Self::Continuous)
    }
}

/// How a joint's value is obtained from the configuration vector `q`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointMotion {
    /// A fixed joint: no value.
    Fixed,
    /// An actuated joint: its value is `q[index]`.
    Actuated {
        /// Position in `q`.
        index: usize,
    },
    /// A mimic joint: its value is `multiplier * q[leader] + offset`. Chains of
    /// mimic joints are resolved at load to the actuated joint at their end.
    Mimic {
        /// Position of the (ultimate) leader in `q`.
        leader: usize,
        /// Factor on the leader's value.
        multiplier: Real,
        /// Added to the scaled leader value (rad or m).
        offset: Real,
    },
}

/// Position, velocity and effort limits of a joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Lowest position (rad or m); `-inf` for continuous joints.
    pub lower: Real,
    /// Highest position (rad or m); `+inf` for continuous joints.
    pub upper: Real,
    /// Largest speed (rad/s or m/s); `+inf` when the URDF gives none.
    pub velocity: Real,
    /// Largest effort (Nm or N); `+inf` when the URDF gives none.
    pub effort: Real,
}

/// One joint of the model.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// The joint's URDF name.
    pub name: String,
    /// Its kind.
    pub kind: JointKind,
    /// The parent link.
    pub parent: LinkId,
    /// The child link.
    pub child: LinkId,
    /// The joint frame in the parent link frame (the URDF `<origin>`).
    pub parent_from_joint: Pose,
    /// The unit axis in the joint frame (normalised from the URDF `<axis>`).
    pub axis: Vector3<Real>,
    /// Where the joint's value comes from.
    pub motion: JointMotion,
    /// The joint's own limits (for a mimic joint they are not enforced).
    pub limits: JointLimits,
}

impl Joint {
    /// The joint's value for configuration `q` (0 for a fixed joint).
    #[must_use]
    pub fn value(&self, q: &[Real]) -> Real {
        match self.motion {
            JointMotion::Fixed => 0.0,
            JointMotion::Actuated { index } => q[index],
            JointMotion::Mimic {
                leader,
                multiplier,
                offset,
            } => multiplier * q[leader] + offset,
        }
    }
}

/// Mass properties of a link (the URDF `<inertial>`), for a simulator.
#[derive(Debug, Clone, PartialEq)]
pub struct Inertial {
    /// Mass (kg), `> 0`.
    pub mass_kg: Real,
    /// The inertial frame (origin at the centre of mass) in the link frame.
    pub link_from_inertial: Pose,
    /// Inertia tensor about the centre of mass, in the inertial frame
    /// (kg m^2), symmetric.
    pub inertia: Matrix3<Real>,
}

/// One link of the model.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// The link's URDF name.
    pub name: String,
    /// The joint whose child this link is (index into [`Model::joints`]);
    /// `None` for the root.
    pub parent_joint: Option<usize>,
    /// Its mass properties; `None` when the URDF gives no `<inertial>` or a
    /// zero mass.
    pub inertial: Option<Inertial>,
}

/// Something in the URDF that the model ignores on purpose.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadWarning {
    /// The element, e.g. `joint "elbow" <dynamics>`.
    pub element: String,
    /// What is ignored and what that means.
    pub message: String,
}

impl std::fmt::Display for LoadWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.element, self.message)
    }
}

/// An immutable kinematic model of a robot (a tree of links and joints).
///
/// Shared freely between threads (`Send + Sync`); all per-query state lives
/// in caller-owned scratch ([`crate::FkScratch`]).
#[derive(Debug, Clone)]
pub struct Model {
    pub(crate) name: String,
    pub(crate) source: String,
    pub(crate) base_dir: Option<PathBuf>,
    /// Where `package://` mesh URIs resolve (empty unless the caller gave
    /// one: a model does not read the environment).
    pub(crate) package_path: PackagePath,
    pub(crate) links: Vec<Link>,
    pub(crate) link_names: Vec<String>,
    pub(crate) joints: Vec<Joint>,
    /// Joint indices such that every joint's parent link is placed before it.
    pub(crate) fk_order: Vec<usize>,
    /// `actuated[i]` is the joint index of `q[i]`.
    pub(crate) actuated: Vec<usize>,
    pub(crate) joint_names: Vec<String>,
    pub(crate) lower: Vec<Real>,
    pub(crate) upper: Vec<Real>,
    pub(crate) velocity: Vec<Real>,
    pub(crate) effort: Vec<Real>,
    pub(crate) root: LinkId,
    pub(crate) link_by_name: HashMap<String, LinkId>,
    pub(crate) joint_by_name: HashMap<String, usize>,
    pub(crate) raw_collision: Vec<Vec<RawCollision>>,
    pub(crate) collision: Vec<OnceLock<Result<Vec<CollisionShape>, KinematicsError>>>,
    pub(crate) warnings: Vec<LoadWarning>,
}

impl Model {
    /// Loads a model from a URDF file. Relative mesh paths resolve against
    /// the file's directory; `package://` URIs do not resolve (the package
    /// path is empty: [`Model::from_urdf_path_with_packages`]).
    pub fn from_urdf_path(path: &Path) -> Result<Self, KinematicsError> {
        Self::from_urdf_path_with_packages(path, &PackagePath::default())
    }

    /// [`Model::from_urdf_path`], with `package://NAME/...` mesh URIs
    /// resolved through `packages` ([`PackagePath::resolve`]) when a link's
    /// collision is first asked for.
    pub fn from_urdf_path_with_packages(
        path: &Path,
        packages: &PackagePath,
    ) -> Result<Self, KinematicsError> {
        let file = path.display().to_string();
        let xml = std::fs::read_to_string(path).map_err(|e| KinematicsError::Io {
            file: file.clone(),
            reason: e.to_string(),
        })?;
        let base_dir = path.parent().map(Path::to_path_buf);
        Self::build(&xml, file, base_dir, packages.clone())
    }

    /// Loads a model from URDF text. `base_dir` is where relative mesh paths
    /// resolve; with `None`, a relative mesh path fails at
    /// [`Model::link_collision`], as does a `package://` URI (the package
    /// path is empty: [`Model::from_urdf_str_with_packages`]). Errors name
    /// the file `<string>`.
    pub fn from_urdf_str(xml: &str, base_dir: Option<&Path>) -> Result<Self, KinematicsError> {
        Self::from_urdf_str_with_packages(xml, base_dir, &PackagePath::default())
    }

    /// [`Model::from_urdf_str`], with `package://` mesh URIs resolved
    /// through `packages`.
    pub fn from_urdf_str_with_packages(
        xml: &str,
        base_dir: Option<&Path>,
        packages: &PackagePath,
    ) -> Result<Self, KinematicsError> {
        Self::build(
            xml,
            "<string>".to_owned(),
            base_dir.map(Path::to_path_buf),
            packages.clone(),
        )
    }

    fn build(
        xml: &str,
        file: String,
        base_dir: Option<PathBuf>,
        package_path: PackagePath,
    ) -> Result<Self, KinematicsError> {
        let parse_err = |reason: String| KinematicsError::Parse {
            file: file.clone(),
            reason,
        };
        let robot = urdf_rs::read_from_string(xml).map_err(|e| parse_err(e.to_string()))?;
        let elements = scan_elements(xml).map_err(parse_err)?;
        let mut warnings = Vec::new();
        let scan = check_elements(&file, &elements, &mut warnings)?;

        let (mut links, link_by_name, raw) = read_links(&file, &robot)?;
        let (mut joints, joint_by_name, mimics) = read_joints(
            &file,
            &robot,
            &mut links,
            &link_by_name,
            &scan,
            &mut warnings,
        )?;

        let root = find_root(&file, &links)?;
        let fk_order = topological_order(&file, &links, &joints, root)?;

        // q holds the actuated joints in document order.
        let mimic_set: Vec<bool> = {
            let mut v = vec![false; joints.len()];
            for (ji, _) in &mimics {
                v[*ji] = true;
            }
            v
        };
        let mut actuated = Vec::new();
        for (ji, joint) in joints.iter_mut().enumerate() {
            if joint.kind != JointKind::Fixed && !mimic_set[ji] {
                joint.motion = JointMotion::Actuated {
                    index: actuated.len(),
                };
                actuated.push(ji);
            }
        }
        resolve_mimics(&file, &mut joints, &joint_by_name, &mimics)?;

        let joint_names = actuated.iter().map(|&j| joints[j].name.clone()).collect();
        let limit = |f: fn(&JointLimits) -> Real| -> Vec<Real> {
            actuated.iter().map(|&j| f(&joints[j].limits)).collect()
        };
        let (lower, upper) = (limit(|l| l.lower), limit(|l| l.upper));
        let (velocity, effort) = (limit(|l| l.velocity), limit(|l| l.effort));
        let collision = (0..links.len()).map(|_| OnceLock::new()).collect();
        let link_names = links.iter().map(|l| l.name.clone()).collect();
        Ok(Self {
            name: robot.name,
            source: file,
            base_dir,
            package_path,
            links,
            link_names,
            joints,
            fk_order,
            actuated,
            joint_names,
            lower,
            upper,
            velocity,
            effort,
            root,
            link_by_name,
            joint_by_name,
            raw_collision: raw,
            collision,
            warnings,
        })
    }

    /// The robot's name (`<robot name>`).
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The URDF file the model came from, or `<string>`.
    #[must_use]
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Where the model's `package://` mesh URIs resolve (empty unless it
    /// was loaded with one).
    #[must_use]
    pub fn package_path(&self) -> &PackagePath {
        &self.package_path
    }

    /// What the loader ignored on purpose (e.g. `<transmission>`,
    /// `<dynamics>`, `<safety_controller>`), one entry per element.
    #[must_use]
    pub fn warnings(&self) -> &[LoadWarning] {
        &self.warnings
    }

    /// Number of actuated joints: the length of a configuration `q`.
    #[must_use]
    pub fn dof(&self) -> usize {
        self.actuated.len()
    }

    /// Names of the actuated joints in `q` order (URDF document order).
    #[must_use]
    pub fn joint_names(&self) -> &[String] {
        &self.joint_names
    }

    /// Position in `q` of the actuated joint `name`; `None` for unknown,
    /// fixed and mimic joints.
    #[must_use]
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        let &ji = self.joint_by_name.get(name)?;
        match self.joints[ji].motion {
            JointMotion::Actuated { index } => Some(index),
            _ => None,
        }
    }

    /// Every joint (fixed and mimic too), in URDF document order.
    #[must_use]
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// The joint named `name` (any kind).
    #[must_use]
    pub fn joint(&self, name: &str) -> Option<&Joint> {
        self.joint_by_name.get(name).map(|&j| &self.joints[j])
    }

    /// The joint behind `q[index]`.
    ///
    /// # Panics
    /// If `index >= dof()`.
    #[must_use]
    pub fn actuated_joint(&self, index: usize) -> &Joint {
        &self.joints[self.actuated[index]]
    }

    /// Number of links.
    #[must_use]
    pub fn link_count(&self) -> usize {
        self.links.len()
    }

    /// Link names, indexed by [`LinkId`] (URDF document order).
    #[must_use]
    pub fn link_names(&self) -> &[String] {
        &self.link_names
    }

    /// The link named `name`.
    #[must_use]
    pub fn link_index(&self, name: &str) -> Option<LinkId> {
        self.link_by_name.get(name).copied()
    }

    /// The link named `name`, or an error naming it and the file.
    pub fn require_link(&self, name: &str) -> Result<LinkId, KinematicsError> {
        self.link_index(name)
            .ok_or_else(|| KinematicsError::UnknownLink {
                file: self.source.clone(),
                link: name.to_owned(),
            })
    }

    /// The link `id`.
    ///
    /// # Panics
    /// If `id` is not a link of this model.
    #[must_use]
    pub fn link(&self, id: LinkId) -> &Link {
        &self.links[id.0]
    }

    /// The name of link `id`.
    ///
    /// # Panics
    /// If `id` is not a link of this model.
    #[must_use]
    pub fn link_name(&self, id: LinkId) -> &str {
        &self.links[id.0].name
    }

    /// The joint whose child is `link`; `None` for the root.
    #[must_use]
    pub fn parent_joint(&self, link: LinkId) -> Option<&Joint> {
        self.links[link.0].parent_joint.map(|j| &self.joints[j])
    }

    /// The root link: the frame in which FK poses are expressed ("world").
    #[must_use]
    pub fn root_link(&self) -> LinkId {
        self.root
    }

    /// The collision shapes of `link`, in the link frame. Meshes are loaded
    /// on the first call for that link; a `package://` URI no package on
    /// the [`Model::package_path`] holds (the error names the URI and every
    /// directory searched), a relative path without a base directory, or a
    /// missing or unreadable file is an error naming the file (and returned
    /// again on every later call).
    ///
    /// # Panics
    /// If `link` is not a link of this model.
    pub fn link_collision(&self, link: LinkId) -> Result<&[CollisionShape], KinematicsError> {
        let resolved = self.collision[link.0].get_or_init(|| {
            self.raw_collision[link.0]
                .iter()
                .map(|raw| {
                    resolve_collision(
                        &self.source,
                        &self.links[link.0].name,
                        MeshSearch {
                            base_dir: self.base_dir.as_deref(),
                            packages: &self.package_path,
                        },
                        raw,
                    )
                })
                .collect()
        });
        match resolved {
            Ok(shapes) => Ok(shapes),
            Err(e) => Err(e.clone()),
        }
    }
}

impl Model {
    /// The collision shapes of `link` as parry shapes (the one conversion
    /// from URDF geometry that planner, testbed and grasp generator share).
    ///
    /// # Errors
    /// As [`Model::link_collision`], and a mesh parry cannot take.
    ///
    /// # Panics
    /// If `link` is not a link of this model.
    pub fn link_parry_shapes(&self, link: LinkId) -> Result<Vec<ParryShape>, KinematicsError> {
        let name = self.link_name(link);
        self.link_collision(link)?
            .iter()
            .map(|shape| shape.to_parry(&self.source, name))
            .collect()
    }
}

/// The links in document order, with their names and raw collisions.
type ReadLinks = (Vec<Link>, HashMap<String, LinkId>, Vec<Vec<RawCollision>>);

/// Reads the `<link>`s: names unique, inertials and collision numbers
/// checked, at least one link.
fn read_links(file: &str, robot: &urdf_rs::Robot) -> Result<ReadLinks, KinematicsError> {
    let parse_err = |reason: String| KinematicsError::Parse {
        file: file.to_owned(),
        reason,
    };
    let mut links = Vec::with_capacity(robot.links.len());
    let mut link_by_name = HashMap::new();
    let mut raw = Vec::with_capacity(robot.links.len());
    for (i, l) in robot.links.iter().enumerate() {
        if link_by_name.insert(l.name.clone(), LinkId(i)).is_some() {
            return Err(KinematicsError::Link {
                file: file.to_owned(),
                link: l.name.clone(),
                reason: "defined twice".into(),
            });
        }
        links.push(Link {
            name: l.name.clone(),
            parent_joint: None,
            inertial: read_inertial(file, &l.name, &l.inertial)?,
        });
        let shapes = l
            .collision
            .iter()
            .map(|c| raw_collision(file, &l.name, c))
            .collect::<Result<Vec<_>, _>>()?;
        raw.push(shapes);
    }
    if links.is_empty() {
        return Err(parse_err("the robot has no links".into()));
    }
    Ok((links, link_by_name, raw))
}

/// The joints in document order (all [`JointMotion::Fixed`] until the
/// configuration is laid out), with their names and mimic tags.
type ReadJoints = (
    Vec<Joint>,
    HashMap<String, usize>,
    Vec<(usize, urdf_rs::Mimic)>,
);

/// Reads the `<joint>`s: kinds, known and distinct parent and child links (a
/// link's parent joint recorded in `links`), finite origins, non-zero axes,
/// limits; warnings for what is ignored.
fn read_joints(
    file: &str,
    robot: &urdf_rs::Robot,
    links: &mut [Link],
    link_by_name: &HashMap<String, LinkId>,
    scan: &ScanFacts,
    warnings: &mut Vec<LoadWarning>,
) -> Result<ReadJoints, KinematicsError> {
    let mut joints = Vec::with_capacity(robot.joints.len());
    let mut joint_by_name = HashMap::new();
    let mut mimics = Vec::new();
    for (ji, j) in robot.joints.iter().enumerate() {
        let jerr = |reason: String| KinematicsError::Joint {
            file: file.to_owned(),
            joint: j.name.clone(),
            reason,
        };
        if joint_by_name.insert(j.name.clone(), ji).is_some() {
            return Err(jerr("defined twice".into()));
        }
        let kind = match j.joint_type {
            urdf_rs::JointType::Revolute => JointKind::Revolute,
            urdf_rs::JointType::Continuous => JointKind::Continuous,
            urdf_rs::JointType::Prismatic => JointKind::Prismatic,
            urdf_rs::JointType::Fixed => JointKind::Fixed,
            ref other => {
                return Err(KinematicsError::Unsupported {
                    file: file.to_owned(),
                    element: format!("joint name=\"{}\"", j.name),
                    reason: format!(
                        "joint type {other:?} is not supported (only revolute, continuous, \
                         prismatic and fixed)"
                    ),
                });
            }
        };
        let find = |role: &str, name: &str| {
            link_by_name
                .get(name)
                .copied()
                .ok_or_else(|| jerr(format!("unknown {role} link `{name}`")))
        };
        let parent = find("parent", &j.parent.link)?;
        let child = find("child", &j.child.link)?;
        if parent == child {
            return Err(jerr("parent and child are the same link".into()));
        }
        if let Some(other) = links[child.0].parent_joint {
            return Err(KinematicsError::Link {
                file: file.to_owned(),
                link: links[child.0].name.clone(),
                reason: format!(
                    "has two parent joints, `{}` and `{}`",
                    robot.joints[other].name, j.name
                ),
            });
        }
        links[child.0].parent_joint = Some(ji);

        let (xyz, rpy) = (j.origin.xyz.0, j.origin.rpy.0);
        if xyz.iter().chain(rpy.iter()).any(|v| !v.is_finite()) {
            return Err(jerr("<origin> has a non-finite value".into()));
        }
        let parent_from_joint = pose_from_xyz_rpy(xyz, rpy);
        let axis = if kind == JointKind::Fixed {
            Vector3::x()
        } else {
            let a = Vector3::from(j.axis.xyz.0);
            let norm = a.norm();
            if !norm.is_finite() || norm < 1e-12 {
                return Err(jerr(format!(
                    "<axis xyz> must be a non-zero finite vector, got {:?}",
                    j.axis.xyz.0
                )));
            }
            a / norm
        };
        let limits =
            joint_limits(kind, j, scan.joints_with_limit.contains(&j.name)).map_err(jerr)?;
        if kind != JointKind::Fixed && limits.lower == limits.upper {
            warnings.push(LoadWarning {
                element: format!("joint \"{}\" <limit>", j.name),
                message: "lower equals upper: the joint cannot move".into(),
            });
        }
        match (&j.mimic, kind) {
            (Some(m), JointKind::Fixed) => warnings.push(LoadWarning {
                element: format!("joint \"{}\" <mimic>", j.name),
                message: format!("ignored on a fixed joint (leader `{}`)", m.joint),
            }),
            (Some(m), _) => mimics.push((ji, m.clone())),
            (None, _) => {}
        }
        joints.push(Joint {
            name: j.name.clone(),
            kind,
            parent,
            child,
            parent_from_joint,
            axis,
            motion: JointMotion::Fixed,
            limits,
        });
    }
    Ok((joints, joint_by_name, mimics))
}

/// What the pre-scan learnt that urdf-rs does not tell.
struct ScanFacts {
    /// Joints that have a `<limit>` element.
    joints_with_limit: Vec<String>,
}

/// Rejects elements that would make the model wrong if dropped and records
/// a warning for each one that is ignored on purpose.
fn check_elements(
    file: &str,
    elements: &[ScannedElement],
    warnings: &mut Vec<LoadWarning>,
) -> Result<ScanFacts, KinematicsError> {
    let mut joints_with_limit = Vec::new();
    let label = |e: &ScannedElement| match (e.parent(), &e.owner) {
        ("robot", _) | (_, None) => match e.attribute("name") {
            Some(n) => format!("<{} name=\"{n}\">", e.name()),
            None => format!("<{}>", e.name()),
        },
        (parent, Some(owner)) => format!("{parent} \"{owner}\" <{}>", e.name()),
    };
    for e in elements {
        if e.name().contains(':') {
            return Err(KinematicsError::Unsupported {
                file: file.to_owned(),
                element: e.name().to_owned(),
                reason: "namespaced element (an unexpanded xacro macro?): run xacro first".into(),
            });
        }
        let mut warn = |message: &str| {
            warnings.push(LoadWarning {
                element: label(e),
                message: message.to_owned(),
            });
        };
        let path: Vec<&str> = e.path.iter().map(String::as_str).collect();
        match path.as_slice() {
            ["robot", "link" | "joint" | "material"] => {}
            ["robot", "transmission"] => {
                warn("ignored: transmissions and actuators are not modelled");
            }
            ["robot", "gazebo"] => warn("ignored: simulator-specific"),
            ["robot", _] => warn("unknown element, ignored"),
            [
                "robot",
                "joint",
                "origin" | "parent" | "child" | "axis" | "mimic",
            ] => {}
            ["robot", "joint", "limit"] => {
                if let Some(owner) = &e.owner {
                    joints_with_limit.push(owner.clone());
                }
            }
            ["robot", "joint", "dynamics"] => {
                warn("ignored: damping and friction are not modelled");
            }
            ["robot", "joint", "safety_controller"] => {
                warn("ignored: soft limits are not applied, only <limit> is");
            }
            ["robot", "joint", "calibration"] => warn("ignored: calibration is not modelled"),
            ["robot", "joint", _] => warn("unknown element, ignored"),
            ["robot", "link", "inertial" | "visual" | "collision"] => {}
            ["robot", "link", _] => warn("unknown element, ignored"),
            ["robot", "link", "collision", "origin" | "geometry"] => {}
            ["robot", "link", "collision", _] => warn("unknown element, ignored"),
            _ => {}
        }
    }
    Ok(ScanFacts { joints_with_limit })
}

/// A link's `<inertial>`: finite, non-negative mass; `None` for a zero mass
/// (urdf-rs reads a missing element as zero).
fn read_inertial(
    file: &str,
    link: &str,
    inertial: &urdf_rs::Inertial,
) -> Result<Option<Inertial>, KinematicsError> {
    let err = |reason: &str| KinematicsError::Link {
        file: file.to_owned(),
        link: link.to_owned(),
        reason: format!("<inertial>: {reason}"),
    };
    let mass = inertial.mass.value;
    let i = &inertial.inertia;
    let values = [mass, i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz];
    if values.iter().any(|v| !v.is_finite()) || mass < 0.0 {
        return Err(err("negative or non-finite mass or inertia"));
    }
    let (xyz, rpy) = (inertial.origin.xyz.0, inertial.origin.rpy.0);
    if xyz.iter().chain(rpy.iter()).any(|v| !v.is_finite()) {
        return Err(err("<origin> has a non-finite value"));
    }
    if mass == 0.0 {
        return Ok(None);
    }
    Ok(Some(Inertial {
        mass_kg: mass,
        link_from_inertial: pose_from_xyz_rpy(xyz, rpy),
        inertia: Matrix3::new(
            i.ixx, i.ixy, i.ixz, //
            i.ixy, i.iyy, i.iyz, //
            i.ixz, i.iyz, i.izz,
        ),
    }))
}

/// The joint's limits, following urdfdom: revolute and prismatic joints
/// need a `<limit>`; continuous joints have no position limits.
fn joint_limits(
    kind: JointKind,
    j: &urdf_rs::Joint,
    has_limit: bool,
) -> Result<JointLimits, String> {
    let l = &j.limit;
    let (velocity, effort) = if has_limit {
        (l.velocity, l.effort)
    } else {
        (Real::INFINITY, Real::INFINITY)
    };
    if velocity.is_nan() || velocity < 0.0 || effort.is_nan() || effort < 0.0 {
        return Err(format!(
            "<limit> velocity ({velocity}) and effort ({effort}) must be non-negative"
        ));
    }
    let (lower, upper) = match kind {
        JointKind::Revolute | JointKind::Prismatic => {
            if !has_limit {
                return Err("a revolute or prismatic joint needs a <limit> element".into());
            }
            if l.lower.is_nan() || l.upper.is_nan() || l.lower > l.upper {
                return Err(format!(
                    "<limit> lower ({}) must not exceed upper ({})",
                    l.lower, l.upper
                ));
            }
            (l.lower, l.upper)
        }
        JointKind::Continuous => (Real::NEG_INFINITY, Real::INFINITY),
        JointKind::Fixed => (0.0, 0.0),
    };
    Ok(JointLimits {
        lower,
        upper,
        velocity,
        effort,
    })
}

/// The single link without a parent joint.
fn find_root(file: &str, links: &[Link]) -> Result<LinkId, KinematicsError> {
    let roots: Vec<usize> = (0..links.len())
        .filter(|&i| links[i].parent_joint.is_none())
        .collect();
    match roots.as_slice() {
        [r] => Ok(LinkId(*r)),
        [] => Err(KinematicsError::Link {
            file: file.to_owned(),
            link: links[0].name.clone(),
            reason: "every link has a parent joint: the joints form a cycle".into(),
        }),
        [_, second, ..] => Err(KinematicsError::Link {
            file: file.to_owned(),
            link: links[*second].name.clone(),
            reason: format!(
                "is a second root besides `{}`: no joint connects it",
                links[roots[0]].name
            ),
        }),
    }
}

/// Joints in breadth-first order from the root, so a parent link's pose is
/// known before its children's. A link not reached lies on a cycle.
fn topological_order(
    file: &str,
    links: &[Link],
    joints: &[Joint],
    root: LinkId,
) -> Result<Vec<usize>, KinematicsError> {
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
    for (ji, j) in joints.iter().enumerate() {
        children[j.parent.0].push(ji);
    }
    let mut order = Vec::with_capacity(joints.len());
    let mut frontier = vec![root.0];
    let mut reached = vec![false; links.len()];
    reached[root.0] = true;
    while let Some(link) = frontier.pop() {
        for &ji in &children[link] {
            order.push(ji);
            reached[joints[ji].child.0] = true;
            frontier.push(joints[ji].child.0);
        }
    }
    if let Some(i) = reached.iter().position(|r| !r) {
        return Err(KinematicsError::Link {
            file: file.to_owned(),
            link: links[i].name.clone(),
            reason: "not connected to the root: its joints form a cycle".into(),
        });
    }
    Ok(order)
}

/// Points every mimic joint at the actuated joint at the end of its leader
/// chain, composing multipliers and offsets along the way.
fn resolve_mimics(
    file: &str,
    joints: &mut [Joint],
    joint_by_name: &HashMap<String, usize>,
    mimics: &[(usize, urdf_rs::Mimic)],
) -> Result<(), KinematicsError> {
    let spec: HashMap<usize, &urdf_rs::Mimic> = mimics.iter().map(|(j, m)| (*j, m)).collect();
    for &(ji, _) in mimics {
        let jerr = |reason: String| KinematicsError::Joint {
            file: file.to_owned(),
            joint: joints[ji].name.clone(),
            reason,
        };
        let (mut multiplier, mut offset) = (1.0, 0.0);
        let mut current = ji;
        let mut steps = 0;
        let leader = loop {
            let Some(m) = spec.get(&current) else {
                break current;
            };
            steps += 1;
            if steps > joints.len() {
                return Err(jerr("<mimic> leaders form a cycle".into()));
            }
            let (mm, mo) = (m.multiplier.unwrap_or(1.0), m.offset.unwrap_or(0.0));
            if !mm.is_finite() || !mo.is_finite() {
                return Err(jerr("<mimic> multiplier and offset must be finite".into()));
            }
            // value(current) = mm * value(next) + mo, and
            // value(ji) = multiplier * value(current) + offset.
            offset += multiplier * mo;
            multiplier *= mm;
            current = *joint_by_name
                .get(&m.joint)
                .ok_or_else(|| jerr(format!("<mimic> names unknown joint `{}`", m.joint)))?;
        };
        let JointMotion::Actuated { index } = joints[leader].motion else {
            return Err(jerr(format!(
                "<mimic> leader `{}` is a fixed joint",
                joints[leader].name
            )));
        };
        joints[ji].motion = JointMotion::Mimic {
            leader: index,
            multiplier,
            offset,
        };
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mimic_of_a_mimic_composes_multipliers_and_offsets() {
        // c = 2 b + 1 and b = 3 a + 0.5, so c = 6 a + 2.
        let m = Model::from_urdf_str(
            r#"<robot name="t"><link name="l0"/><link name="l1"/><link name="l2"/><link name="l3"/>
            <joint name="a" type="continuous"><parent link="l0"/><child link="l1"/></joint>
            <joint name="b" type="continuous"><parent link="l1"/><child link="l2"/>
              <mimic joint="a" multiplier="3" offset="0.5"/></joint>
            <joint name="c" type="continuous"><parent link="l2"/><child link="l3"/>
              <mimic joint="b" multiplier="2" offset="1"/></joint></robot>"#,
            None,
        )
        .unwrap();
        assert_eq!(m.dof(), 1);
        let c = m.joint("c").unwrap();
        assert_eq!(
            c.motion,
            JointMotion::Mimic {
                leader: 0,
                multiplier: 6.0,
                offset: 2.0
            }
        );
        assert_eq!(c.value(&[1.0]), 8.0);
    }

    #[test]
    fn mimic_cycles_are_errors() {
        let err = Model::from_urdf_str(
            r#"<robot name="t"><link name="l0"/><link name="l1"/><link name="l2"/>
            <joint name="a" type="continuous"><parent link="l0"/><child link="l1"/>
              <mimic joint="b"/></joint>
            <joint name="b" type="continuous"><parent link="l1"/><child link="l2"/>
              <mimic joint="a"/></joint></robot>"#,
            None,
        )
        .unwrap_err();
        assert!(err.to_string().contains("cycle"), "{err}");
    }

    #[test]
    fn model_is_send_and_sync() {
        fn assert_send_sync<T: Send + Sync>() {}
        assert_send_sync::<Model>();
    }
}
