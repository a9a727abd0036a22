//! The `kinematics` domain of the core.
