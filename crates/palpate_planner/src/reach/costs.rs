//! The costs of eqs. (4)-(7): what A* minimises when it plans a reach.
//!
//! For an edge from `x` to a neighbour `x'` the path term is
//! `alpha J(x, x') d_bound(x, x') + gamma d_cfg(x')` and the goal term, A*'s
//! heuristic, is `beta d(x', goal)` (eq. 5) or `beta d_A(x', goal)` (eq. 6).
//! The cost-to-come `c1` of eq. (4) is the sum of the path terms along the
//! path (no discount: the paper does not give one). `W(x)` is the palm pose.
//!
//! - `d(W, W') = |p - p'| + w_rot (1 - |<q, q'>|)`: translation (m) plus
//!   `rotation_weight_m` times the quaternion distance
//!   ([`palpate_geometry::metrics::pose_distance`]).
//! - `d_bound(x, x') = psi(x, x') = zeta d(W(x), W(x')) + (1 - zeta) |x - x'|`
//!   when `|x - x'| <= r`, `|p - p'| <= r_l` and `1 - |<q, q'>| <= r_a^2`,
//!   else infinite (the motion is not an edge).
//! - `d_cfg(x) = mean_i max(0, 1 - u_i / m)^2` with `u_i` the distance of
//!   joint `i` to its nearer limit as a fraction of its range and `m` the
//!   `joint_limit_margin`: 0 away from the limits, 1 on a limit.
//! - `d_A(W, W_goal) = sqrt(e^T A^-1 e)` with `e = [p - p_goal; log(R
//!   R_goal^T)]`, translation (m) and rotation vector (rad) both in world
//!   axes, and `A` the diagonal covariance of the object-pose hypotheses in
//!   the same coordinates: a palm offset counts in standard deviations of the
//!   object's uncertainty along each axis. With
//!   [`PlannerParams::mahalanobis_in_metres`] (the default) `d_A` is then
//!   multiplied by the RMS translational standard deviation `sqrt(tr(A_t) /
//!   3)`: the same shape, but in metres for an isotropic belief, so that
//!   `beta` weighs the goal term of eq. (6) as it weighs `d` in eq. (5).
//!   Without it, a belief with a 3 cm spread makes `d_A` ~30 times `d` and
//!   the IG search pure greedy, blind to J (docs/deviations.md#d-13).
//! - `J(x, x')` is [`palpate_observation::ContactModel::information_gain_factor`]
//!   at `x'` (the paper's `h_t(x, x', p) = h(x', p)`), the pads being the
//!   world poses of the sensors' links.
//! - With a touch risk (`regrasp-tr`, beyond the paper) the path term also
//!   has `kappa max(0, T(x') - T(x))`, `T` the fraction of a belief sample
//!   the robot touches ([`super::TouchRiskTerm`]): metres of path per
//!   expected touch, additive, able to pay for a detour.
//!
//! Admissibility: `beta d(x', goal)` is a lower bound on the remaining path
//! cost only when `beta <= alpha zeta J_min` and `rotation_weight_m = 0` (the
//! quaternion distance has no triangle inequality). The defaults are greedier
//! than that on purpose (weighted A*): the paper's linear combination trades
//! optimality for fewer expansions.

use palpate_geometry::math::{Pose, Real};
use palpate_geometry::metrics::{pose_distance, quaternion_distance, translation_distance};
use palpate_kinematics::FkScratch;
use palpate_observation::{ContactModel, SensorLinks};
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::sync::{Arc, Mutex};

use super::params::PlannerParams;
use super::robot::RobotGeometry;
use super::touch_risk::{TouchRiskTerm, TouchScratch};
use crate::objective::Objective;
use crate::space::euclidean;

/// Smallest variance used in `d_A` (m^2 or rad^2), so that a collapsed belief
/// does not divide by zero.
pub const MIN_VARIANCE: Real = 1e-8;

/// The information-gain term: the contact model, the sensors whose pads it
/// reads and the hypotheses `p1..pk` (p1 first).
#[derive(Debug, Clone)]
pub struct InformationGain {
    /// The contact observation model of the object.
    pub contact_model: ContactModel,
    /// The observed sensors' links, in the order of `h`.
    pub sensors: SensorLinks,
}

/// The goal term of the heuristic.
#[derive(Debug, Clone, PartialEq)]
pub enum GoalTerm {
    /// `d(W(x'), goal)` of eq. (5).
    Se3,
    /// `d_A(W(x'), goal)` of eq. (6) with the inverse variances of `A`.
    Mahalanobis {
        /// `1 / A_ii` for `[x, y, z, rx, ry, rz]`.
        inverse_variances: [Real; 6],
        /// Factor on `d_A` (1 for the paper's form, in standard deviations;
        /// the RMS translational standard deviation to express it in metres,
        /// see [`PlannerParams::mahalanobis_in_metres`]).
        scale: Real,
    },
}

/// Per-thread scratch of [`ReachObjective`]: forward kinematics, the pads'
/// poses, the touch risk's buffers and the node cache's lookup key.
#[derive(Debug, Clone)]
pub struct CostScratch {
    fk: FkScratch,
    pads: Vec<Pose>,
    touch: TouchScratch,
    /// The bits of the configuration last looked up in the node cache (one
    /// buffer, so that a lookup allocates nothing).
    key: Vec<u64>,
}

/// What the path and goal terms read of one configuration: its palm pose,
/// J there and `T` there.
#[derive(Debug, Clone, Copy)]
struct NodeTerms {
    palm: Pose,
    information: Real,
    touched: Real,
}

/// Node terms by configuration (its bits), shared by every clone of one
/// objective: a roadmap node is the end of a motion from each neighbour
/// that A* expands, and its FK, J and `T` (the costly part of a motion's
/// cost, and the same numbers every time) are computed once. `None` marks
/// a configuration the kinematics refused. At most [`NODE_CACHE_ENTRIES`]
/// are kept (the smoother's intermediate states are seldom met twice).
#[derive(Debug, Default)]
struct NodeCache(Mutex<HashMap<Vec<u64>, Option<NodeTerms>, BuildHasherDefault<BitsHasher>>>);

/// Entries a [`NodeCache`] keeps: a plan at the authors' sizes meets some
/// 10,000 roadmap nodes.
const NODE_CACHE_ENTRIES: usize = 1 << 16;

/// A fast hash of configuration bits (FxHash's multiply-rotate): the keys
/// are no adversary's.
#[derive(Debug, Default)]
struct BitsHasher(u64);

impl Hasher for BitsHasher {
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut word = [0u8; 8];
            word[..chunk.len()].copy_from_slice(chunk);
            self.write_u64(u64::from_le_bytes(word));
        }
    }

    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x517c_c1b7_2722_0a95);
    }

    fn finish(&self) -> u64 {
        self.0
    }
}

/// The objective of eqs. (5) and (6) over full configurations.
#[derive(Debug, Clone)]
pub struct ReachObjective {
    geometry: Arc<RobotGeometry>,
    params: PlannerParams,
    world_from_goal: Pose,
    goal_term: GoalTerm,
    information: Option<(InformationGain, Arc<[Pose]>)>,
    touch_risk: Option<Arc<TouchRiskTerm>>,
    /// Per joint: `(lower, 1 / range)`, or `None` for an unbounded joint.
    limits: Vec<Option<(Real, Real)>>,
    /// The node terms computed so far (fresh for each objective: J depends
    /// on its hypotheses, `T` on its touch risk).
    nodes: Arc<NodeCache>,
}

impl ReachObjective {
    /// The objective for reaching the palm pose `world_from_goal`. With
    /// `information` the path term is weighted by J over `hypotheses`.
    #[must_use]
    pub fn new(
        geometry: Arc<RobotGeometry>,
        params: PlannerParams,
        world_from_goal: Pose,
        goal_term: GoalTerm,
        information: Option<(InformationGain, Arc<[Pose]>)>,
    ) -> Self {
        let model = &geometry.model;
        let limits = model
            .lower_limits()
            .iter()
            .zip(model.upper_limits())
            .map(|(&lo, &hi)| {
                (lo.is_finite() && hi.is_finite() && hi > lo).then(|| (lo, 1.0 / (hi - lo)))
            })
            .collect();
        Self {
            geometry,
            params,
            world_from_goal,
            goal_term,
            information,
            touch_risk: None,
            limits,
            nodes: Arc::default(),
        }
    }

    /// The objective with the touch-risk path term `kappa max(0, T(x') -
    /// T(x))` added (see the `touch_risk` module).
    #[must_use]
    pub fn with_touch_risk(mut self, term: Option<Arc<TouchRiskTerm>>) -> Self {
        self.touch_risk = term;
        self.nodes = Arc::default();
        self
    }

    /// `d_cfg(x)`.
    #[must_use]
    pub fn d_cfg(&self, q: &[Real]) -> Real {
        let m = self.params.joint_limit_margin;
        let sum: Real = q
            .iter()
            .zip(&self.limits)
            .filter_map(|(&v, lim)| {
                let (lo, inv) = (*lim)?;
                let u = ((v - lo) * inv).min(1.0 - (v - lo) * inv).max(0.0);
                Some((1.0 - u / m).max(0.0).powi(2))
            })
            .sum();
        sum / q.len().max(1) as Real
    }

    /// The goal term (without `beta`) for a palm pose.
    #[must_use]
    pub fn goal_distance(&self, world_from_palm: &Pose) -> Real {
        match &self.goal_term {
            GoalTerm::Se3 => pose_distance(
                world_from_palm,
                &self.world_from_goal,
                self.params.rotation_weight_m,
            ),
            GoalTerm::Mahalanobis {
                inverse_variances,
                scale,
            } => {
                let dp =
                    world_from_palm.translation.vector - self.world_from_goal.translation.vector;
                let dr = (world_from_palm.rotation * self.world_from_goal.rotation.inverse())
                    .scaled_axis();
                let e = [dp.x, dp.y, dp.z, dr.x, dr.y, dr.z];
                scale
                    * e.iter()
                        .zip(inverse_variances)
                        .map(|(v, w)| v * v * w)
                        .sum::<Real>()
                        .sqrt()
            }
        }
    }

    /// J at the configuration `scratch` holds FK for (1 without the
    /// information-gain term).
    fn information_factor(&self, scratch: &mut CostScratch) -> Real {
        match &self.information {
            None => 1.0,
            Some((gain, hypotheses)) => {
                gain.sensors.pad_poses(&scratch.fk, &mut scratch.pads);
                gain.contact_model
                    .information_gain_factor(&scratch.pads, hypotheses)
            }
        }
    }

    /// J at configuration `q` (1 without the information-gain term, or when
    /// `q` is not a valid configuration vector).
    pub fn information_at(&self, q: &[Real], scratch: &mut CostScratch) -> Real {
        if !self.kinematics_at(q, scratch) {
            return 1.0;
        }
        self.information_factor(scratch)
    }

    /// Fills `scratch`'s forward kinematics for `q`; false when `q` is not a
    /// valid configuration vector.
    fn kinematics_at(&self, q: &[Real], scratch: &mut CostScratch) -> bool {
        self.geometry
            .model
            .forward_kinematics(q, &mut scratch.fk)
            .is_ok()
    }

    /// `T(x)` at the configuration `scratch` holds FK for (0 without the
    /// touch-risk term).
    fn touched_fraction(&self, scratch: &mut CostScratch) -> Real {
        self.touch_risk.as_ref().map_or(0.0, |term| {
            term.touched_fraction(&scratch.fk, &mut scratch.touch)
        })
    }

    fn palm(&self, q: &[Real], scratch: &mut CostScratch) -> Option<Pose> {
        self.kinematics_at(q, scratch)
            .then(|| *scratch.fk.world_from_link(self.geometry.palm))
    }

    /// The palm pose, J and `T` at `q`, from the node cache or computed
    /// (and cached); `None` when `q` is not a valid configuration vector.
    fn node_terms(&self, q: &[Real], scratch: &mut CostScratch) -> Option<NodeTerms> {
        scratch.key.clear();
        scratch.key.extend(q.iter().map(|v| v.to_bits()));
        if let Some(&terms) = self.lock_nodes().get(scratch.key.as_slice()) {
            return terms;
        }
        let terms = self.palm(q, scratch).map(|palm| NodeTerms {
            palm,
            information: self.information_factor(scratch),
            touched: self.touched_fraction(scratch),
        });
        let mut nodes = self.lock_nodes();
        if nodes.len() < NODE_CACHE_ENTRIES {
            nodes.insert(scratch.key.clone(), terms);
        }
        terms
    }

    /// The node cache, whatever a panicking thread left in it (its entries
    /// are complete values or absent).
    fn lock_nodes(
        &self,
    ) -> std::sync::MutexGuard<
        '_,
        HashMap<Vec<u64>, Option<NodeTerms>, BuildHasherDefault<BitsHasher>>,
    > {
        self.nodes
            .0
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }
}

impl Objective for ReachObjective {
    type Scratch = CostScratch;

    fn new_scratch(&self) -> CostScratch {
        let sensors = self
            .information
            .as_ref()
            .map_or(0, |(g, _)| g.sensors.len());
        CostScratch {
            fk: self.geometry.model.new_scratch(),
            pads: vec![Pose::identity(); sensors],
            touch: TouchScratch::default(),
            key: Vec::new(),
        }
    }

    fn motion_cost(&self, a: &[f64], b: &[f64], scratch: &mut CostScratch) -> f64 {
        let p = &self.params;
        let joint_step = euclidean(a, b);
        if joint_step.is_nan() || joint_step > p.joint_radius_rad {
            return f64::INFINITY;
        }
        let Some(start) = self.node_terms(a, scratch) else {
            return f64::INFINITY;
        };
        let Some(end) = self.node_terms(b, scratch) else {
            return f64::INFINITY;
        };
        let linear = translation_distance(&start.palm, &end.palm);
        let angular = quaternion_distance(&start.palm.rotation, &end.palm.rotation);
        if linear > p.palm_radius_m || angular > p.palm_radius_angular * p.palm_radius_angular {
            return f64::INFINITY;
        }
        let psi = p.zeta * (linear + p.rotation_weight_m * angular) + (1.0 - p.zeta) * joint_step;
        // J is read at x'.
        let j = end.information;
        let risk = self.touch_risk.as_ref().map_or(0.0, |term| {
            term.metres_per_touch() * (end.touched - start.touched).max(0.0)
        });
        p.alpha * j * psi + p.gamma * self.d_cfg(b) + risk
    }

    fn heuristic(&self, state: &[f64], _goal: &[f64], scratch: &mut CostScratch) -> f64 {
        match self.node_terms(state, scratch) {
            Some(terms) => self.params.beta * self.goal_distance(&terms.palm),
            None => f64::INFINITY,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use palpate_geometry::math::pose_from_xyz_rpy;
    use palpate_kinematics::{ChainRole, ChainSpec, Model, RobotParts};

    const URDF: &str = r#"<robot name="r">
      <link name="base"/><link name="palm"/>
      <joint name="arm_joint_1" type="revolute">
        <parent link="base"/><child link="palm"/>
        <origin xyz="0 0 0"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="10" velocity="1"/>
      </joint></robot>"#;

    fn objective(goal_term: GoalTerm) -> ReachObjective {
        let model = Arc::new(Model::from_urdf_str(URDF, None).unwrap());
        let arm = ChainSpec {
            name: "arm".into(),
            base: "base".into(),
            tip: "palm".into(),
            role: ChainRole::Arm,
            pad: None,
            guarded: true,
            contact: true,
        };
        let parts = RobotParts::resolve(&model, "palm", &[arm]).unwrap();
        let geometry = Arc::new(RobotGeometry::new(model, &parts, 3).unwrap());
        ReachObjective::new(
            geometry,
            PlannerParams::default(),
            Pose::identity(),
            goal_term,
            None,
        )
    }

    #[test]
    fn d_cfg_is_zero_inside_and_one_on_a_limit() {
        let o = objective(GoalTerm::Se3);
        assert_eq!(o.d_cfg(&[0.0]), 0.0);
        assert!((o.d_cfg(&[1.0]) - 1.0).abs() < 1e-12);
        assert!((o.d_cfg(&[-1.0]) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn motion_cost_is_infinite_outside_the_balls() {
        let o = objective(GoalTerm::Se3);
        let mut scratch = o.new_scratch();
        let near = o.motion_cost(&[0.0], &[0.1], &mut scratch);
        assert!(near.is_finite() && near > 0.0);
        // 1.8 rad is beyond the default joint-space ball r = 1 rad.
        assert!(o.motion_cost(&[-0.9], &[0.9], &mut scratch).is_infinite());
        assert_eq!(o.heuristic(&[0.0], &[0.0], &mut scratch), 0.0);
    }

    #[test]
    fn mahalanobis_scales_by_standard_deviations() {
        let o = objective(GoalTerm::Mahalanobis {
            inverse_variances: [1e4, 1e4, 1e4, 1.0, 1.0, 1.0],
            scale: 1.0,
        });
        // 1 cm at a 1 cm standard deviation is one unit.
        let palm = pose_from_xyz_rpy([0.01, 0.0, 0.0], [0.0; 3]);
        assert!((o.goal_distance(&palm) - 1.0).abs() < 1e-9);
        let turned = pose_from_xyz_rpy([0.0; 3], [0.0, 0.0, 0.5]);
        assert!((o.goal_distance(&turned) - 0.5).abs() < 1e-9);
    }
}
