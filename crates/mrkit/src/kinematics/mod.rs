//! Kinematics of open chains (book chapters 4 to 6): forward kinematics, Jacobians,
//! manipulability and statics, inverse kinematics (numerical, and closed form with the
//! Paden-Kahan subproblems).
//!
//! Every algorithm has a *raw* form on slices of screw axes (it backs the drop-in
//! `modern_robotics` functions, which accept any screw list the reference accepts) and a form on
//! a validated [`crate::model::OpenChain`].
pub mod fk;
pub mod ik;
pub mod ik_closed_form;
mod ik_closed_form_6r;
mod ik_closed_form_parallel;
mod ik_closed_form_redundant;
mod ik_closed_form_wrist;
pub mod jacobian;
pub mod jacobian_derivatives;
pub mod manipulability;
pub mod subproblems;

pub use fk::{fk_body, fk_space, link_frames};
pub use ik::{IkOptions, IkResult, IkWorkspace, ik, ik_mr_body, ik_mr_space};
pub use jacobian::{jacobian_body, jacobian_position, jacobian_space};
pub use manipulability::{Ellipsoid, ellipsoid, joint_torques, rank, singular_values};
