//! `palpate_testbed`: the robot's world, simulated with rapier (f64). It is
//! the only crate that knows where the object really is.
//!
//! - [`Testbed::new`] builds the world from a [`TestbedSetup`]: the robot
//!   from its URDF (one rigid body per moving link, impulse joints with
//!   motors running a PD law at `time_step_secs`, the base fixed), a table
//!   box, and the object's triangle mesh at its TRUE pose, glued in place by
//!   default ([`ObjectMode`]). [`Testbed::true_object_pose`] is the only way
//!   out for that pose: for scoring a trial.
//! - [`Testbed::execute`] follows a [`JointTrajectory`] as a robot driver
//!   does, watching every actuated joint's external torque against its guard
//!   (0.3 Nm on the finger joints, the authors' value) and stopping at the
//!   first that fires. The torque is MEASURED from the simulation: the
//!   solver's contact impulses on the robot's links mapped through `J^T` at
//!   the simulated joint axes (module `sensing`), never derived from the true
//!   pose by geometry. The [`ExecutionReport`] gives the time-stamped
//!   configurations reached and the [`SensedContact`]s: chain, joint, torque,
//!   and whether the touch was on the object or the environment. It also
//!   records the physical contact points at the stop ([`Touch`]: link, world
//!   point, normal, normal force), the testbed's ground truth for scoring and
//!   traces, which a torque-sensing robot does not measure.
//! - [`Testbed::close_hand`] closes the fingers under a torque limit until
//!   they stop and judges the grasp from rapier's contact manifolds with
//!   `palpate_grasp` ([`GraspReport`], [`GraspOutcome`]).
//! - [`Testbed::capture`] is a depth camera ([`CameraParams`]): parry ray
//!   casts of the object and table, noise `a z^2`, grazing dropout, and the
//!   believed camera pose `world_from_camera_error * world_from_camera`.
//! - [`SensingFaults`] (`faults` in [`TestbedParams`]) injects false and
//!   missed contacts into guarded executions at seeded probabilities
//!   ([`Testbed::seed_faults`]), beyond the paper; none by default.
//! - [`Testbed::set_configuration`] teleports the robot (resets, withdrawal
//!   to the start).
//!
//! Same inputs, same trace, bit for bit: rapier runs single-threaded (no
//! `parallel` feature) and the camera noise comes from a seed.
//!
//! # Limitations
//! What the rapier model ignores or simplifies:
//! - No self-collision: the robot's colliders do not collide with each
//!   other (the planner keeps configurations free of it).
//! - Joints are impulse joints, solved iteratively, and a finger's chain is
//!   poorly conditioned (a 0.08 kg abduction link between the palm and the
//!   finger): a finger motor held against an obstacle below its torque limit
//!   delivers only part of its PD torque (measured on the index finger
//!   blocked at the tip: 12% at rest, ~25% while the target moves; 16 solver
//!   iterations only reach ~30%), so the finger presses more gently and its
//!   guard fires later than the gains say. A saturated motor does deliver its
//!   limit (grasp closure: 6-7 N per fingertip for 1 Nm). The sensed torque
//!   is the contact's, so the guards always read true forces. Links lighter
//!   than 2e-5 kg m^2 get that principal inertia.
//! - Mimic joints are driven by a motor 10x stiffer than their leader's,
//!   tracking the leader's measured angle, not by an exact coupling.
//! - URDF: only box, cylinder and sphere collisions; `<dynamics>` damping and
//!   friction, transmissions and soft limits are ignored; continuous joints
//!   read their angle wrapped to (-pi, pi].
//! - Gravity on the robot is either perfectly compensated (default) or
//!   uncompensated; there is no model of compensation error.
//! - Contacts are rigid Coulomb contacts with one friction coefficient for
//!   every pair; no rolling or torsional friction, no soft fingertip pads.
//! - Torque sensing has no noise, only a first-order low-pass filter
//!   (`torque_filter_secs`) standing in for the sensor's bandwidth.
//! - The camera sees the object and the table only; robot links occlude
//!   (their pixels drop, like a self-filter) but return no points. No
//!   multipath, no quantisation, no lens distortion.
//!
//! [`JointTrajectory`]: palpate_kinematics::trajectory::JointTrajectory

mod camera;
mod clearance;
mod error;
mod faults;
mod grasp;
mod params;
mod robot;
mod sensing;
mod testbed;

pub use camera::{CameraParams, Capture, DepthNoise, MAX_IMAGE_SIDE};
pub use error::TestbedError;
pub use faults::SensingFaults;
pub use grasp::{GraspContact, GraspOutcome, GraspReport};
pub use palpate_grasp::GraspQuality;
pub use params::{ObjectMode, PdGains, RobotGravity, TestbedParams};
pub use sensing::{SensedContact, Touch};
pub use testbed::{ExecutionReport, StepCounts, TableBox, Testbed, TestbedSetup};
