//! The robot as the reach planner sees it: which joints the global planner
//! moves, the collision shapes of every link, the self-collision pairs, and
//! a bound on how far any point of the robot moves for a joint motion.

use palpate_geometry::math::{Pose, Real};
use palpate_kinematics::{ChainRole, JointKind, JointMotion, LinkId, Model, RobotParts};
use parry3d_f64::shape::SharedShape;
use std::sync::Arc;

use super::ReachError;
use super::separation::Extent;

/// One collision primitive of one link.
#[derive(Clone)]
pub(crate) struct RobotShape {
    pub(crate) link: LinkId,
    /// The parry shape's frame in the link frame (URDF cylinders, along z,
    /// are turned onto parry's y axis here).
    pub(crate) link_from_shape: Pose,
    pub(crate) shape: SharedShape,
    /// Radius of a ball about the shape frame's origin enclosing the shape.
    pub(crate) radius: Real,
    /// Its extent along any direction, for the separating-axis rejections.
    pub(crate) extent: Extent,
}

/// Everything about the robot that does not change between queries.
pub struct RobotGeometry {
    pub(crate) model: Arc<Model>,
    pub(crate) palm: LinkId,
    /// Indices in `q` of the joints the global planner moves (torso + arm).
    pub(crate) global_joints: Vec<usize>,
    /// The other indices (hand).
    pub(crate) hand_joints: Vec<usize>,
    pub(crate) shapes: Vec<RobotShape>,
    /// Pairs of indices into `shapes` checked for self-collision.
    pub(crate) self_pairs: Vec<(usize, usize)>,
    /// Per joint of `q`: an upper bound on the distance any collision point
    /// moves per radian (or metre) of that joint, whatever the other joints.
    pub(crate) displacement_radii: Vec<Real>,
}

impl std::fmt::Debug for RobotGeometry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RobotGeometry")
            .field("model", &self.model.name())
            .field("shapes", &self.shapes.len())
            .field("self_pairs", &self.self_pairs.len())
            .field("global_joints", &self.global_joints)
            .finish_non_exhaustive()
    }
}

impl RobotGeometry {
    /// Reads the robot's collision shapes and joint layout.
    ///
    /// - `parts`: the palm link (whose pose the goal gives; every link below
    ///   it belongs to the hand, and pairs of hand links are not checked for
    ///   self-collision: the fingers' pre-grasp comes from the grasp) and the
    ///   chains; the global planner moves the torso and arm chains' joints.
    /// - `self_collision_min_joints`: two links are checked against each
    ///   other only when at least this many joints separate them in the tree.
    ///
    /// # Errors
    /// [`ReachError`] for a collision mesh that does not load.
    pub fn new(
        model: Arc<Model>,
        parts: &RobotParts,
        self_collision_min_joints: usize,
    ) -> Result<Self, ReachError> {
        let palm = parts.palm();
        let global_joints = parts.joints_where(ChainRole::is_arm);
        let hand_joints = (0..model.dof())
            .filter(|i| !global_joints.contains(i))
            .collect();
        let mut shapes = Vec::new();
        for link in 0..model.link_count() {
            let link = LinkId(link);
            let link_shapes = model.link_parry_shapes(link)?;
            for s in link_shapes {
                shapes.push(RobotShape {
                    link,
                    link_from_shape: s.link_from_shape * s.shape_from_parry,
                    extent: Extent::of(&s.shape, s.bounding_radius),
                    shape: s.shape,
                    radius: s.bounding_radius,
                });
            }
        }
        let tree = Tree::new(&model);
        let in_hand = |l: LinkId| tree.is_below(l, palm);
        let mut self_pairs = Vec::new();
        for i in 0..shapes.len() {
            for j in i + 1..shapes.len() {
                let (a, b) = (shapes[i].link, shapes[j].link);
                if in_hand(a) && in_hand(b) {
                    continue;
                }
                if tree.joints_between(a, b) >= self_collision_min_joints {
                    self_pairs.push((i, j));
                }
            }
        }
        let displacement_radii = displacement_radii(&model, &tree, &shapes);
        Ok(Self {
            model,
            palm,
            global_joints,
            hand_joints,
            shapes,
            self_pairs,
            displacement_radii,
        })
    }

    /// The robot model.
    #[must_use]
    pub fn model(&self) -> &Arc<Model> {
        &self.model
    }

    /// The palm link.
    #[must_use]
    pub fn palm(&self) -> LinkId {
        self.palm
    }

    /// Indices in `q` of the joints the global planner moves.
    #[must_use]
    pub fn global_joints(&self) -> &[usize] {
        &self.global_joints
    }

    /// Indices in `q` of the hand joints (interpolated by the global planner).
    #[must_use]
    pub fn hand_joints(&self) -> &[usize] {
        &self.hand_joints
    }

    /// Per joint of `q`, the bound on collision-point displacement per unit
    /// of joint motion (m/rad): a straight joint motion `dq` moves no point
    /// of any collision shape farther than `sum_i radii[i] |dq_i|`.
    #[must_use]
    pub fn displacement_radii(&self) -> &[Real] {
        &self.displacement_radii
    }

    /// Number of collision primitives and of self-collision pairs checked.
    #[must_use]
    pub fn collision_counts(&self) -> (usize, usize) {
        (self.shapes.len(), self.self_pairs.len())
    }
}

/// Parent/child structure of the link tree.
struct Tree {
    /// Per link: the joints whose parent it is.
    children: Vec<Vec<usize>>,
    /// Per link: the chain of links up to the root (itself first).
    ancestors: Vec<Vec<LinkId>>,
}

impl Tree {
    fn new(model: &Model) -> Self {
        let mut children = vec![Vec::new(); model.link_count()];
        for (j, joint) in model.joints().iter().enumerate() {
            children[joint.parent.0].push(j);
        }
        let ancestors = (0..model.link_count())
            .map(|l| {
                let mut chain = vec![LinkId(l)];
                let mut at = LinkId(l);
                while let Some(joint) = model.parent_joint(at) {
                    at = joint.parent;
                    chain.push(at);
                }
                chain
            })
            .collect();
        Self {
            children,
            ancestors,
        }
    }

    fn is_below(&self, link: LinkId, ancestor: LinkId) -> bool {
        self.ancestors[link.0].contains(&ancestor)
    }

    /// Number of joints (fixed ones included) on the tree path from `a` to
    /// `b`.
    fn joints_between(&self, a: LinkId, b: LinkId) -> usize {
        let (up_a, up_b) = (&self.ancestors[a.0], &self.ancestors[b.0]);
        for (i, l) in up_a.iter().enumerate() {
            if let Some(j) = up_b.iter().position(|m| m == l) {
                return i + j;
            }
        }
        usize::MAX
    }
}

/// For each joint of `q`, the bound described at
/// [`RobotGeometry::displacement_radii`].
///
/// A revolute joint moves a point at speed `|dq| * dist(point, axis)`; the
/// distance from the joint's origin to any point of its subtree is at most
/// the sum of the joint-origin offsets down to the point's link plus the
/// point's distance from that link's origin, whatever the joint values
/// (the triangle inequality across each rotation). A prismatic joint moves
/// its subtree by exactly `|dq|`; a prismatic joint further down lengthens
/// the lever by its largest travel. A mimic joint adds `|multiplier|` times
/// its own radius to its leader's.
fn displacement_radii(model: &Model, tree: &Tree, shapes: &[RobotShape]) -> Vec<Real> {
    let joints = model.joints();
    // Largest distance from a link's origin to any collision point at or
    // below it, computed leaves first.
    let mut reach = vec![0.0; model.link_count()];
    fn below(
        link: usize,
        joints: &[palpate_kinematics::Joint],
        tree: &Tree,
        shapes: &[RobotShape],
        reach: &mut [Real],
    ) -> Real {
        let own = shapes
            .iter()
            .filter(|s| s.link.0 == link)
            .map(|s| s.link_from_shape.translation.vector.norm() + s.radius)
            .fold(0.0, Real::max);
        let mut best = own;
        for &j in &tree.children[link] {
            let joint = &joints[j];
            let travel = match joint.kind {
                JointKind::Prismatic => joint.limits.lower.abs().max(joint.limits.upper.abs()),
                _ => 0.0,
            };
            let child = below(joint.child.0, joints, tree, shapes, reach);
            best = best.max(joint.parent_from_joint.translation.vector.norm() + travel + child);
        }
        reach[link] = best;
        best
    }
    below(model.root_link().0, joints, tree, shapes, &mut reach);
    let mut radii = vec![0.0; model.dof()];
    for joint in joints {
        let own = match joint.kind {
            JointKind::Fixed => continue,
            JointKind::Prismatic => 1.0,
            JointKind::Revolute | JointKind::Continuous => reach[joint.child.0],
        };
        match joint.motion {
            JointMotion::Fixed => {}
            JointMotion::Actuated { index } => radii[index] += own,
            JointMotion::Mimic {
                leader, multiplier, ..
            } => radii[leader] += multiplier.abs() * own,
        }
    }
    radii
}
