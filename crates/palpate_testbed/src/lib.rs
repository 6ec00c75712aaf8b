//! The physics testbed (rapier): executes trajectories with per-joint torque contact sensing, a depth camera, grasp execution.
