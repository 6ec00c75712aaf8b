//! Robot kinematics from URDF: forward kinematics, Jacobians, chains, limits, inverse kinematics.
