//! The geometric Jacobian of a point on a link.

use nalgebra::Matrix6xX;
use palpate_geometry::math::{Point3, Real};

use crate::fk::FkScratch;
use crate::model::{JointKind, JointMotion, LinkId, Model};

impl Model {
    /// The geometric Jacobian of the point `point_in_link` (link
    /// coordinates) of `link`, at the configuration last computed into
    /// `scratch`, written into `out` (6 x dof). In world (root) coordinates:
    /// rows 0..3 map `dq` to the point's linear velocity, rows 3..6 to the
    /// link's angular velocity. A mimic joint adds `multiplier` times its own
    /// column to its leader's column. Columns of joints not between the
    /// root and `link` are zero.
    ///
    /// `out` is resized only if it is not already 6 x dof (the one case that
    /// allocates).
    ///
    /// # Panics
    /// If `scratch` has not been filled by [`Model::forward_kinematics`] of
    /// this model, or `link` is not a link of this model.
    pub fn jacobian(
        &self,
        scratch: &FkScratch,
        link: LinkId,
        point_in_link: &Point3<Real>,
        out: &mut Matrix6xX<Real>,
    ) {
        assert!(scratch.computed, "jacobian needs forward_kinematics first");
        assert_eq!(
            scratch.world_from_link.len(),
            self.links.len(),
            "FkScratch made for another model"
        );
        if out.ncols() != self.dof() {
            *out = Matrix6xX::zeros(self.dof());
        } else {
            out.fill(0.0);
        }
        let point = scratch.world_from_link[link.0] * point_in_link;
        let mut current = link;
        while let Some(ji) = self.links[current.0].parent_joint {
            let joint = &self.joints[ji];
            current = joint.parent;
            let (column, factor) = match joint.motion {
                JointMotion::Fixed => continue,
                JointMotion::Actuated { index } => (index, 1.0),
                JointMotion::Mimic {
                    leader, multiplier, ..
                } => (leader, multiplier),
            };
            let axis = scratch.joint_axis[ji];
            let mut col = out.column_mut(column);
            if joint.kind == JointKind::Prismatic {
                for r in 0..3 {
                    col[r] += factor * axis[r];
                }
            } else {
                let linear = axis.cross(&(point - scratch.joint_origin[ji]));
                for r in 0..3 {
                    col[r] += factor * linear[r];
                    col[r + 3] += factor * axis[r];
                }
            }
        }
    }
}
