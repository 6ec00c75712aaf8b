//! The testbed's parameters (the `[testbed]` section of a scenario), with the
//! authors' values where docs/authors.md gives them and palpate's choices otherwise.

use serde::{Deserialize, Serialize};

use crate::error::TestbedError;
use crate::faults::SensingFaults;

/// Position-control gains of one group of joints (a PD law on the joint
/// coordinate, solved implicitly by rapier's joint motor).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PdGains {
    /// Stiffness (Nm/rad, N/m for prismatic joints).
    pub stiffness: f64,
    /// Damping (Nm s/rad, N s/m).
    pub damping: f64,
    /// Torque limit of the motor (Nm, N). The URDF effort limit, when positive
    /// and smaller, wins.
    pub max_torque_nm: f64,
}

/// How gravity acts on the robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum RobotGravity {
    /// Gravity is on for the world, and the controller compensates it exactly
    /// on every robot link (what Justin's torque-controlled joints do): the
    /// robot's links are simulated without weight. Objects still fall.
    #[default]
    Compensated,
    /// Gravity acts on the robot and the PD controller alone holds it (larger
    /// tracking errors; the sensed external torque is unaffected, since it
    /// counts contact forces only).
    Uncompensated,
}

/// How the object sits in the world.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize, Default)]
#[serde(tag = "mode", rename_all = "snake_case", deny_unknown_fields)]
pub enum ObjectMode {
    /// Fixed in place at its true pose, as in the paper's experiments (the mug
    /// glued to the table).
    #[default]
    Glued,
    /// A free rigid body of the given mass resting on the table; its inertia
    /// is the mesh's, scaled to that mass.
    Dynamic {
        /// Mass (kg).
        mass_kg: f64,
    },
}

/// Parameters of the physics testbed.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct TestbedParams {
    /// Physics and control period (s). Default 0.004 (250 Hz): the joint PD
    /// law, the torque filter and the guards run at this rate. Chosen for
    /// speed (docs/testbed.md#rate-and-contact-margin); the joint motors are implicit, so smaller
    /// steps change accuracy, not stability.
    pub time_step_secs: f64,
    /// Constraint-solver iterations (substeps) per step. Default 4 (rapier's).
    pub solver_iterations: usize,
    /// Guard on the external torque of each actuated finger joint (Nm).
    /// Default 0.3, the authors' value (docs/authors.md).
    pub finger_torque_guard_nm: f64,
    /// Guard on the external torque of each arm joint (Nm). Default 6.0
    /// (palpate's choice): a fingertip force that trips a 0.3 Nm finger guard
    /// loads the proximal arm and torso joints up to ~10x more through their
    /// long lever arms, so their guards sit well above that; a palm push of
    /// ~5-10 N still trips a shoulder joint.
    pub arm_torque_guard_nm: f64,
    /// Guard on the external torque of each torso joint (Nm). Default 10.0.
    pub torso_torque_guard_nm: f64,
    /// PD gains of the finger joints. Default stiffness 20 Nm/rad, damping
    /// 0.2 Nm s/rad, torque limit 2 Nm.
    pub finger_gains: PdGains,
    /// PD gains of the arm joints. Default 3000 Nm/rad, 60 Nm s/rad, 150 Nm.
    pub arm_gains: PdGains,
    /// PD gains of the torso joints. Default 10000 Nm/rad, 400 Nm s/rad, 400 Nm.
    pub torso_gains: PdGains,
    /// Coulomb friction coefficient of every contact. Default 0.4, as the
    /// authors' grasp simulator (docs/authors.md).
    pub friction: f64,
    /// Torque limit of the finger motors while closing a grasp (Nm). Default 1.0.
    pub grasp_torque_limit_nm: f64,
    /// Speed of the finger targets while closing a grasp (rad/s). Default 0.5.
    pub grasp_closing_speed_rad_per_sec: f64,
    /// How far past the grasp configuration the finger targets go (rad), so
    /// that fingers that reach the surface press on it. Default 0.15.
    pub grasp_squeeze_rad: f64,
    /// Longest grasp closure before giving up waiting for the fingers to stop (s).
    /// Default 3.0.
    pub grasp_timeout_secs: f64,
    /// A finger has stopped when all its joint speeds stay below this (rad/s)
    /// for `grasp_settle_secs`. Default 0.02.
    pub grasp_stall_speed_rad_per_sec: f64,
    /// How long the fingers must stay still to count as stopped (s). Default 0.1.
    pub grasp_settle_secs: f64,
    /// Gravity on the robot. Default `compensated`.
    pub gravity: RobotGravity,
    /// The object: `glued` (default) or `dynamic` with a mass.
    pub object: ObjectMode,
    /// Natural frequency of the contact constraints' softness (Hz). Default
    /// 250: stiff enough that a finger pressed by its motor does not creep
    /// into the object (rapier's 30 Hz default is tuned for stacks).
    pub contact_natural_frequency_hz: f64,
    /// Damping ratio of the contact softness. Default 1 (critical).
    pub contact_damping_ratio: f64,
    /// Time constant of the first-order low-pass filter on the sensed joint
    /// torques (s), standing in for the torque sensors' and driver's
    /// bandwidth: without it a rigid impact is a one-step impulse. Default 0.01.
    pub torque_filter_secs: f64,
    /// Interval between the time-stamped configurations an execution records (s).
    /// Default 0.01; the last reached configuration is always recorded.
    pub trace_interval_secs: f64,
    /// Injected sensing faults (false and missed contacts), beyond the
    /// paper. Default none.
    pub faults: SensingFaults,
    /// Free-space fast-forward (docs/testbed.md): while every robot
    /// collider is farther from the object and the table than the robot
    /// can move in two steps (plus the contact prediction distance), the
    /// robot follows its trajectory kinematically, without the solver,
    /// and the physics takes over, in the state of that motion, before
    /// anything comes within reach. Nothing can be sensed in free space,
    /// so only the robot's tracking lag differs. Default off; left out of
    /// the serialised parameters when off, so that fingerprints stay.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub fast_forward: bool,
}

impl Default for TestbedParams {
    fn default() -> Self {
        Self {
            time_step_secs: 0.004,
            solver_iterations: 4,
            finger_torque_guard_nm: 0.3,
            arm_torque_guard_nm: 6.0,
            torso_torque_guard_nm: 10.0,
            finger_gains: PdGains {
                stiffness: 20.0,
                damping: 0.2,
                max_torque_nm: 2.0,
            },
            arm_gains: PdGains {
                stiffness: 3000.0,
                damping: 60.0,
                max_torque_nm: 150.0,
            },
            torso_gains: PdGains {
                stiffness: 10000.0,
                damping: 400.0,
                max_torque_nm: 400.0,
            },
            friction: 0.4,
            grasp_torque_limit_nm: 1.0,
            grasp_closing_speed_rad_per_sec: 0.5,
            grasp_squeeze_rad: 0.15,
            grasp_timeout_secs: 3.0,
            grasp_stall_speed_rad_per_sec: 0.02,
            grasp_settle_secs: 0.1,
            gravity: RobotGravity::Compensated,
            object: ObjectMode::Glued,
            contact_natural_frequency_hz: 250.0,
            contact_damping_ratio: 1.0,
            torque_filter_secs: 0.01,
            trace_interval_secs: 0.01,
            faults: SensingFaults::default(),
            fast_forward: false,
        }
    }
}

impl TestbedParams {
    /// Checks every value is in its domain; the error names the field.
    pub fn validate(&self) -> Result<(), TestbedError> {
        let positive = [
            ("time_step_secs", self.time_step_secs),
            ("finger_torque_guard_nm", self.finger_torque_guard_nm),
            ("arm_torque_guard_nm", self.arm_torque_guard_nm),
            ("torso_torque_guard_nm", self.torso_torque_guard_nm),
            ("grasp_torque_limit_nm", self.grasp_torque_limit_nm),
            (
                "grasp_closing_speed_rad_per_sec",
                self.grasp_closing_speed_rad_per_sec,
            ),
            ("grasp_timeout_secs", self.grasp_timeout_secs),
            (
                "grasp_stall_speed_rad_per_sec",
                self.grasp_stall_speed_rad_per_sec,
            ),
            ("grasp_settle_secs", self.grasp_settle_secs),
            ("trace_interval_secs", self.trace_interval_secs),
            (
                "contact_natural_frequency_hz",
                self.contact_natural_frequency_hz,
            ),
            ("contact_damping_ratio", self.contact_damping_ratio),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(TestbedError::invalid(name, format!("{v} is not > 0")));
            }
        }
        if !(self.grasp_squeeze_rad.is_finite() && self.grasp_squeeze_rad >= 0.0) {
            return Err(TestbedError::invalid("grasp_squeeze_rad", "must be >= 0"));
        }
        if !(self.friction.is_finite() && self.friction >= 0.0) {
            return Err(TestbedError::invalid("friction", "must be >= 0"));
        }
        if !(self.torque_filter_secs.is_finite() && self.torque_filter_secs >= 0.0) {
            return Err(TestbedError::invalid("torque_filter_secs", "must be >= 0"));
        }
        if self.solver_iterations == 0 {
            return Err(TestbedError::invalid("solver_iterations", "must be >= 1"));
        }
        for (name, g) in [
            ("finger_gains", &self.finger_gains),
            ("arm_gains", &self.arm_gains),
            ("torso_gains", &self.torso_gains),
        ] {
            let ok = [g.stiffness, g.damping, g.max_torque_nm]
                .iter()
                .all(|v| v.is_finite() && *v >= 0.0)
                && g.stiffness + g.damping > 0.0
                && g.max_torque_nm > 0.0;
            if !ok {
                return Err(TestbedError::invalid(
                    name,
                    "gains must be finite, >= 0, not both zero, with a positive torque limit",
                ));
            }
        }
        if let ObjectMode::Dynamic { mass_kg } = self.object
            && !(mass_kg.is_finite() && mass_kg > 0.0)
        {
            return Err(TestbedError::invalid("object.mass_kg", "must be > 0"));
        }
        self.faults.validate()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_hold_the_authors_values() {
        let p = TestbedParams::default();
        p.validate().unwrap();
        assert_eq!(p.finger_torque_guard_nm, 0.3);
        assert_eq!(p.friction, 0.4);
        assert_eq!(p.object, ObjectMode::Glued);
    }

    #[test]
    fn toml_fills_defaults_and_rejects_unknown_fields() {
        let p: TestbedParams =
            toml::from_str("friction = 0.5\nobject = { mode = \"dynamic\", mass_kg = 0.3 }")
                .unwrap();
        assert_eq!(p.friction, 0.5);
        assert_eq!(p.object, ObjectMode::Dynamic { mass_kg: 0.3 });
        assert_eq!(p.time_step_secs, TestbedParams::default().time_step_secs);
        let err = toml::from_str::<TestbedParams>("frction = 0.5").unwrap_err();
        assert!(err.to_string().contains("frction"), "{err}");
    }

    #[test]
    fn invalid_values_name_their_field() {
        let p = TestbedParams {
            time_step_secs: -1.0,
            ..TestbedParams::default()
        };
        assert!(
            p.validate()
                .unwrap_err()
                .to_string()
                .contains("time_step_secs")
        );
        let p = TestbedParams {
            object: ObjectMode::Dynamic { mass_kg: f64::NAN },
            ..TestbedParams::default()
        };
        assert!(p.validate().unwrap_err().to_string().contains("mass_kg"));
    }
}
