//! Parameters of the reach-to-grasp planner, as the scenario file gives them.

use palpate_geometry::math::Real;
use palpate_kinematics::IkOptions;

use super::ReachError;

/// Parameters of [`super::ReachPlanner`]. Defaults are stated per field; the
/// paper gives none of alpha, beta, gamma, zeta or the radii, so those are
/// palpate's choices (docs/deviations.md#d-15). Node counts are far below the
/// authors' 10000 global / 1000 local: see `global_nodes`.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlannerParams {
    /// Weight of the path term `d_bound` (eqs. 5-6). Default 1.
    pub alpha: Real,
    /// Weight of the goal term `d` or `d_A` (A*'s heuristic). Default 1.
    pub beta: Real,
    /// Weight of the joint-limit penalty `d_cfg`. Default 0.1.
    pub gamma: Real,
    /// Mix of palm (workspace) and joint distance in `psi`, in (0, 1).
    /// Default 0.5.
    pub zeta: Real,
    /// Metres per unit of quaternion distance `1 - |<q, q'>|` in the SE(3)
    /// distance `d`. Default 1 (a 60 degree turn, distance 0.134, counts as
    /// 13.4 cm).
    pub rotation_weight_m: Real,
    /// Joint-space ball `r` of `d_bound` (rad). Default 1.
    pub joint_radius_rad: Real,
    /// Translational part `r_l` of the SE(3) ball of `d_bound` (m): the palm
    /// moves at most this far along one edge. Default 0.3.
    pub palm_radius_m: Real,
    /// Angular part `r_a` of the SE(3) ball, in (0, 1): `1 - |<q, q'>| <=
    /// r_a^2` along one edge. Default 0.5 (turns up to 82.8 degrees).
    pub palm_radius_angular: Real,
    /// Fraction of a joint's range near either limit that `d_cfg` penalises.
    /// Default 0.1.
    pub joint_limit_margin: Real,
    /// Express `d_A` of eq. (6) in metres (multiply it by the RMS
    /// translational standard deviation of the hypotheses) rather than in
    /// standard deviations as printed. Default true (see the `costs` module
    /// documentation and docs/deviations.md#d-13).
    pub mahalanobis_in_metres: bool,
    /// Samples of the global PRM. Default 200 (the authors used 10000 over
    /// the whole arm space; palpate samples only the joint box spanned by
    /// start and goal widened by `global_margin_rad`, where 200 give a
    /// comparable density near the motion and keep a plan within the
    /// benchmark targets).
    pub global_nodes: usize,
    /// Largest global roadmap: when A* exhausts `global_nodes` samples the
    /// roadmap grows by `global_nodes` up to this size before reporting no
    /// path. Default 800.
    pub global_max_nodes: usize,
    /// Widening of the global sampling box beyond start and goal, per joint
    /// (rad). Default 0.5.
    pub global_margin_rad: Real,
    /// Nearest neighbours tried per expanded node (global and local PRMs).
    /// Default 10.
    pub neighbours: usize,
    /// Check only the motions of the paths A* finds, searching again
    /// without the invalid ones (Lazy PRM), in the global and local PRMs,
    /// rather than each motion when A* selects its node. Default true: the
    /// same plans in all but one of the 200 strategy runs compared
    /// (docs/planner.md#lazy-path-validation) for about a twelfth of the
    /// motion checks; false is the search the results before it were
    /// measured with.
    pub validate_paths_only: bool,
    /// Samples of each local PRM pass. Default 60 (authors: 1000).
    pub local_nodes: usize,
    /// Local PRM passes. Default 3 (authors: 3).
    pub local_passes: usize,
    /// Half-width per joint of the tube the first local pass samples in
    /// (rad). Default 0.15.
    pub local_radius_rad: Real,
    /// Factor on the tube's half-width from one pass to the next. Default
    /// 0.7 (authors: 0.7).
    pub local_shrink: Real,
    /// Motion-check resolution in the workspace (m): along a checked motion,
    /// no point of the robot's collision shapes moves farther than this
    /// between two checked states. Default 0.01.
    pub collision_resolution_m: Real,
    /// Two links are checked for self-collision when at least this many
    /// joints separate them in the tree (hand-hand pairs never). Default 3.
    pub self_collision_min_joints: usize,
    /// Longest joint-space piece over which a path's cost is evaluated
    /// (rad): the cost of a longer straight motion (a shortcut, a local-pass
    /// comparison) is summed over pieces this long, so that J is read densely
    /// along it rather than only at its end. Default 0.1.
    pub cost_piece_rad: Real,
    /// Shortcut attempts of the smoothing pass, before the annealing.
    /// Default 40.
    pub smoothing_iterations: usize,
    /// Simulated-annealing iterations after shortcutting. Default 150
    /// (authors: 500).
    pub annealing_iterations: usize,
    /// Longest segment of the path annealing works on (rad): the path is
    /// subdivided to this first. Default 0.25.
    pub annealing_segment_rad: Real,
    /// Largest perturbation per joint of one annealing move (rad). Default
    /// 0.05.
    pub annealing_step_rad: Real,
    /// Initial annealing temperature (cost units), falling linearly to 0.
    /// Default 0.002.
    pub annealing_temperature: Real,
    /// Fraction of each joint's URDF velocity limit the trajectory may use.
    /// Default 0.5.
    pub velocity_scale: Real,
    /// Acceleration limit per unit of (scaled) velocity limit (1/s): URDF has
    /// no acceleration limits. Default 2 (full speed after 0.5 s).
    pub acceleration_per_velocity: Real,
    /// Trajectory samples per path segment (on the trapezoidal profile).
    /// Default 8.
    pub samples_per_segment: usize,
    /// Inverse kinematics of the goal palm pose.
    pub ik: IkOptions,
    /// IK solutions tried when one collides. Default 4.
    pub ik_attempts: usize,
    /// Deterministic budget: A* node expansions per PRM query (the global
    /// search, including its roadmap growths, and each local pass). A
    /// global search that spends it ends the plan with
    /// [`super::ReachOutcome::BudgetExhausted`]; a local pass that spends it
    /// is discarded (counted in `ReachStats::local_budget_exhausted`).
    /// Default 20000: the shipped scenario's largest search expands 244
    /// nodes, and a search over the default capacity (`global_max_nodes`
    /// 800, grown 200 at a time) at most about 2000.
    pub max_expansions: usize,
    /// Deterministic budget: motions validated per PRM query (cached
    /// validations are free), with the same consequences as
    /// `max_expansions`. Default 100000: the shipped scenario's largest
    /// search validates 482 motions.
    pub max_motion_checks: usize,
    /// Wall-clock safety net of one plan (s), measured from the start of
    /// [`super::ReachPlanner::plan`]. The budgets above, not this, bound a
    /// plan: it only stops a pathological plan, and says so
    /// ([`super::ReachOutcome::DeadlineExceeded`] during the global search,
    /// `ReachStats::deadline_fired` during the local passes). Default 60.
    pub deadline_secs: Real,
}

impl Default for PlannerParams {
    fn default() -> Self {
        Self {
            alpha: 1.0,
            beta: 1.0,
            gamma: 0.1,
            zeta: 0.5,
            rotation_weight_m: 1.0,
            joint_radius_rad: 1.0,
            palm_radius_m: 0.3,
            palm_radius_angular: 0.5,
            joint_limit_margin: 0.1,
            mahalanobis_in_metres: true,
            global_nodes: 200,
            global_max_nodes: 800,
            global_margin_rad: 0.5,
            neighbours: 10,
            validate_paths_only: true,
            local_nodes: 60,
            local_passes: 3,
            local_radius_rad: 0.15,
            local_shrink: 0.7,
            collision_resolution_m: 0.01,
            self_collision_min_joints: 3,
            cost_piece_rad: 0.1,
            smoothing_iterations: 40,
            annealing_iterations: 150,
            annealing_segment_rad: 0.25,
            annealing_step_rad: 0.05,
            annealing_temperature: 0.002,
            velocity_scale: 0.5,
            acceleration_per_velocity: 2.0,
            samples_per_segment: 8,
            ik: IkOptions::default(),
            ik_attempts: 4,
            max_expansions: 20_000,
            max_motion_checks: 100_000,
            deadline_secs: 60.0,
        }
    }
}

impl PlannerParams {
    /// Checks every value's range.
    ///
    /// # Errors
    /// [`ReachError::Params`] naming the first bad field.
    pub fn validate(&self) -> Result<(), ReachError> {
        let bad =
            |field: &str, why: &str| Err(ReachError::Params(format!("planner.{field}: {why}")));
        let non_negative = [
            ("alpha", self.alpha),
            ("beta", self.beta),
            ("gamma", self.gamma),
            ("rotation_weight_m", self.rotation_weight_m),
            ("global_margin_rad", self.global_margin_rad),
            ("annealing_temperature", self.annealing_temperature),
        ];
        for (field, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return bad(field, "must be finite and >= 0");
            }
        }
        let positive = [
            ("joint_radius_rad", self.joint_radius_rad),
            ("palm_radius_m", self.palm_radius_m),
            ("joint_limit_margin", self.joint_limit_margin),
            ("local_radius_rad", self.local_radius_rad),
            ("cost_piece_rad", self.cost_piece_rad),
            ("annealing_segment_rad", self.annealing_segment_rad),
            ("annealing_step_rad", self.annealing_step_rad),
            ("collision_resolution_m", self.collision_resolution_m),
            ("velocity_scale", self.velocity_scale),
            ("acceleration_per_velocity", self.acceleration_per_velocity),
            ("deadline_secs", self.deadline_secs),
        ];
        for (field, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return bad(field, "must be finite and > 0");
            }
        }
        let open_unit = [
            ("zeta", self.zeta),
            ("palm_radius_angular", self.palm_radius_angular),
            ("local_shrink", self.local_shrink),
        ];
        for (field, v) in open_unit {
            if !(v > 0.0 && v < 1.0) {
                return bad(field, "must lie in (0, 1)");
            }
        }
        if self.global_nodes == 0 || self.global_max_nodes < self.global_nodes {
            return bad("global_nodes", "must be > 0 and <= global_max_nodes");
        }
        if self.max_expansions == 0 {
            return bad("max_expansions", "must be > 0");
        }
        if self.max_motion_checks == 0 {
            return bad("max_motion_checks", "must be > 0");
        }
        if self.neighbours == 0 {
            return bad("neighbours", "must be > 0");
        }
        if self.samples_per_segment == 0 {
            return bad("samples_per_segment", "must be > 0");
        }
        if self.ik_attempts == 0 {
            return bad("ik_attempts", "must be > 0");
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_values_are_named() {
        assert!(PlannerParams::default().validate().is_ok());
        let p = PlannerParams {
            zeta: 1.5,
            ..PlannerParams::default()
        };
        let err = p.validate().unwrap_err().to_string();
        assert!(err.contains("zeta"), "{err}");
        for p in [
            PlannerParams {
                max_expansions: 0,
                ..PlannerParams::default()
            },
            PlannerParams {
                max_motion_checks: 0,
                ..PlannerParams::default()
            },
            PlannerParams {
                deadline_secs: 0.0,
                ..PlannerParams::default()
            },
        ] {
            assert!(p.validate().is_err(), "{p:?}");
        }
    }

    #[test]
    fn unknown_fields_are_rejected_and_missing_ones_default() {
        let p: PlannerParams =
            serde_json::from_str(r#"{"alpha": 2.0, "global_nodes": 300}"#).unwrap();
        assert_eq!((p.alpha, p.global_nodes, p.beta), (2.0, 300, 1.0));
        let err = serde_json::from_str::<PlannerParams>(r#"{"alpah": 2.0}"#).unwrap_err();
        assert!(err.to_string().contains("alpah"), "{err}");
    }
}
