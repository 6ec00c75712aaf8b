//! Forward kinematics of every link into caller-owned scratch.
//!
//! The model stays immutable and shareable; each thread owns an
//! [`FkScratch`] (sized once by [`Model::new_scratch`]), so FK never
//! allocates.

use palpate_geometry::math::{Point3, Pose, Real, Translation3, Unit, UnitQuaternion, Vector3};

use crate::error::{KinematicsError, check_vector};
use crate::model::{JointKind, LinkId, Model};

/// Per-query state of forward kinematics: the world pose of every link and
/// the world axis of every joint for the last configuration computed.
///
/// "World" is the root link's frame.
#[derive(Debug, Clone)]
pub struct FkScratch {
    pub(crate) world_from_link: Vec<Pose>,
    /// Per model joint: origin and unit axis of the joint frame in world.
    pub(crate) joint_origin: Vec<Point3<Real>>,
    pub(crate) joint_axis: Vec<Vector3<Real>>,
    /// `dof_joint[i]`: the model joint behind `q[i]`.
    pub(crate) dof_joint: Vec<usize>,
    pub(crate) q: Vec<Real>,
    pub(crate) computed: bool,
}

impl FkScratch {
    /// World pose of `link` for the last configuration computed.
    ///
    /// # Panics
    /// If `link` is not a link of the model the scratch was made for.
    #[must_use]
    pub fn world_from_link(&self, link: LinkId) -> &Pose {
        &self.world_from_link[link.0]
    }

    /// World poses of all links, indexed by [`LinkId`].
    #[must_use]
    pub fn world_from_links(&self) -> &[Pose] {
        &self.world_from_link
    }

    /// The axis of the actuated joint `q[joint_index]` in world: a point on
    /// it (the joint frame's origin) and its unit direction. Rotation is
    /// right-handed about, translation along, this direction.
    ///
    /// # Panics
    /// If `joint_index >= dof`.
    #[must_use]
    pub fn joint_axis_world(&self, joint_index: usize) -> (Point3<Real>, Vector3<Real>) {
        let j = self.dof_joint[joint_index];
        (self.joint_origin[j], self.joint_axis[j])
    }

    /// The configuration the scratch holds FK for (empty before the first
    /// [`Model::forward_kinematics`]).
    #[must_use]
    pub fn configuration(&self) -> &[Real] {
        if self.computed { &self.q } else { &[] }
    }

    /// True once [`Model::forward_kinematics`] has filled the scratch.
    #[must_use]
    pub fn is_computed(&self) -> bool {
        self.computed
    }
}

impl Model {
    /// Scratch sized for this model, for [`Model::forward_kinematics`].
    #[must_use]
    pub fn new_scratch(&self) -> FkScratch {
        FkScratch {
            world_from_link: vec![Pose::identity(); self.links.len()],
            joint_origin: vec![Point3::origin(); self.joints.len()],
            joint_axis: vec![Vector3::zeros(); self.joints.len()],
            dof_joint: self.actuated.clone(),
            q: vec![0.0; self.dof()],
            computed: false,
        }
    }

    /// Computes the world pose of every link and the world axis of every
    /// joint for configuration `q`, without allocating. Mimic joints take
    /// `multiplier * q[leader] + offset`. Limits are not applied: FK is
    /// defined for any finite `q`.
    ///
    /// Errors if `q` has the wrong length or a non-finite value; the scratch
    /// is then left unchanged.
    ///
    /// # Panics
    /// If `scratch` was made by another model (different sizes).
    pub fn forward_kinematics(
        &self,
        q: &[Real],
        scratch: &mut FkScratch,
    ) -> Result<(), KinematicsError> {
        check_vector("configuration q", q, self.dof())?;
        assert_eq!(
            scratch.world_from_link.len(),
            self.links.len(),
            "FkScratch made for another model"
        );
        assert_eq!(
            scratch.joint_axis.len(),
            self.joints.len(),
            "FkScratch made for another model"
        );
        scratch.world_from_link[self.root.0] = Pose::identity();
        for &ji in &self.fk_order {
            let joint = &self.joints[ji];
            let world_from_joint =
                scratch.world_from_link[joint.parent.0] * joint.parent_from_joint;
            let axis_world = world_from_joint.rotation * joint.axis;
            scratch.joint_origin[ji] = Point3::from(world_from_joint.translation.vector);
            scratch.joint_axis[ji] = axis_world;
            let value = joint.value(q);
            let joint_from_child = match joint.kind {
                JointKind::Fixed => Pose::identity(),
                JointKind::Revolute | JointKind::Continuous => Pose::from_parts(
                    Translation3::identity(),
                    UnitQuaternion::from_axis_angle(&Unit::new_unchecked(joint.axis), value),
                ),
                JointKind::Prismatic => Pose::from_parts(
                    Translation3::from(joint.axis * value),
                    UnitQuaternion::identity(),
                ),
            };
            scratch.world_from_link[joint.child.0] = world_from_joint * joint_from_child;
        }
        scratch.q.copy_from_slice(q);
        scratch.computed = true;
        Ok(())
    }

    /// World pose of `link` for `q` (allocates a scratch: for one-off use).
    pub fn world_from_link(&self, q: &[Real], link: LinkId) -> Result<Pose, KinematicsError> {
        let mut scratch = self.new_scratch();
        self.forward_kinematics(q, &mut scratch)?;
        Ok(*scratch.world_from_link(link))
    }
}
