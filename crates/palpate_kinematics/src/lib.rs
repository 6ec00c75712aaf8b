//! Robot kinematics from URDF: forward kinematics, Jacobians, chains,
//! limits, inverse kinematics and joint trajectories.
//!
//! - [`Model`]: an immutable tree of links and joints loaded from a URDF
//!   ([`Model::from_urdf_path`], [`Model::from_urdf_str`], and their
//!   `_with_packages` forms taking a [`PackagePath`]); the configuration
//!   `q` holds the actuated joints (revolute, continuous, prismatic, not
//!   mimic) in URDF document order. `Send + Sync`: share one between threads.
//! - [`FkScratch`] ([`Model::new_scratch`]): caller-owned state;
//!   [`Model::forward_kinematics`] fills the world pose of every link and the
//!   world axis of every joint without allocating. "World" is the root link.
//! - [`Model::jacobian`]: the geometric Jacobian (6 x dof, world frame, rows
//!   `[linear; angular]`) of any point on any link.
//! - [`Chain`]: named paths (an arm, each finger) with their indices in `q`
//!   ([`Model::chain_between`], [`Model::chains_by_prefix`]).
//! - [`RobotParts`]: the scenario's names for the robot's parts (chains with
//!   their roles, pads, guards, the palm link) resolved once into typed ids
//!   ([`ChainId`]) that contacts and evidence carry.
//! - [`PackagePath`]: the ROS package path where a URDF's
//!   `package://NAME/...` mesh URIs resolve (the caller's directories,
//!   [`PackagePath::from_env`] for `ROS_PACKAGE_PATH`).
//! - [`ik::solve_ik`]: damped least squares on chosen joints, within limits,
//!   with seeded random restarts; unreachable targets are an outcome.
//! - [`trajectory::JointTrajectory`]: time-stamped waypoints, linearly
//!   interpolated.
//!
//! ```
//! use palpate_kinematics::Model;
//! let urdf = r#"<robot name="r">
//!   <link name="base"/><link name="arm"/>
//!   <joint name="shoulder" type="revolute">
//!     <parent link="base"/><child link="arm"/>
//!     <origin xyz="0 0 0.5"/><axis xyz="0 0 1"/>
//!     <limit lower="-1" upper="1" effort="10" velocity="1"/>
//!   </joint></robot>"#;
//! let model = Model::from_urdf_str(urdf, None).unwrap();
//! let mut scratch = model.new_scratch();
//! model.forward_kinematics(&[0.3], &mut scratch).unwrap();
//! let arm = model.link_index("arm").unwrap();
//! assert!((scratch.world_from_link(arm).translation.z - 0.5).abs() < 1e-12);
//! ```
//!
//! # Limitations
//! - Fixed-base robots only: the root link is the world frame. A floating
//!   base is the caller's pose composed in front of every FK pose.
//! - [`Model::jacobian`] uses the configuration last computed into the
//!   scratch ([`FkScratch::configuration`]); it does not take `q`.
//! - Joint types: revolute, continuous, prismatic, fixed (and mimic on the
//!   first three). `planar`, `floating` and `spherical` joints are an error,
//!   not approximated.
//! - Ignored with a [`LoadWarning`] in [`Model::warnings`]: `<transmission>`,
//!   `<gazebo>`, unknown top-level elements, and per joint `<dynamics>`,
//!   `<safety_controller>` (soft limits are not applied) and `<calibration>`.
//!   Ignored silently: `<visual>`, `<material>`. `<inertial>` is read
//!   (checked finite) into [`Link::inertial`] for a simulator; kinematics
//!   does not use it. Namespaced elements (unexpanded `xacro:` macros) are an error.
//! - A mimic joint's own `<limit>` is not enforced; only `q` is limited.
//!   Mimic chains (a mimic of a mimic) are resolved to the actuated joint at
//!   their end.
//! - Revolute and prismatic joints need a `<limit>` (as in urdfdom). A
//!   continuous joint without `<limit>` gets infinite velocity and effort
//!   limits.
//! - `package://NAME/rest` mesh URIs resolve only through the
//!   [`PackagePath`] the model was loaded with (a model never reads
//!   `ROS_PACKAGE_PATH` itself), one level of nesting deep: `D/NAME`, `D`
//!   itself, or `D/*/NAME` with a `package.xml` (not rospack's full crawl).
//!   An unresolved URI is an error of [`Model::link_collision`] naming the
//!   URI and every directory searched, as a missing file is one naming the
//!   file. Meshes load as OBJ or STL only (no DAE, which ROS packages often
//!   use for visuals and sometimes for collisions).
//! - [`Model::configuration_distance`] is Euclidean in `q`, mixing radians
//!   and metres, and does not wrap continuous joints.
//! - The pre-scan of elements is lexical (see the `scan` module): it relies
//!   on urdf-rs having accepted the XML first.

mod chain;
mod collision;
mod error;
mod fk;
pub mod ik;
mod jacobian;
mod limits;
mod link_samples;
mod model;
mod package_path;
mod parts;
mod scan;
pub mod trajectory;

pub use chain::Chain;
pub use collision::{CollisionGeometry, CollisionShape, ParryShape};
pub use error::KinematicsError;
pub use fk::FkScratch;
pub use ik::{IkOptions, IkOutcome, IkProblem, solve_ik};
pub use link_samples::LinkSamples;
pub use model::{
    Inertial, Joint, JointKind, JointLimits, JointMotion, Link, LinkId, LoadWarning, Model,
};
pub use package_path::{PackagePath, PackageUriError, ROS_PACKAGE_PATH};
pub use parts::{ChainId, ChainRole, ChainSpec, Part, RobotParts};
pub use trajectory::JointTrajectory;
