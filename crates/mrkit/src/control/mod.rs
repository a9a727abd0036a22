//! Robot control (book chapter 11): joint-space controllers and closed-loop simulation.
//!
//! | file | contents | book |
//! |---|---|---|
//! | [`computed_torque`] | [`Gains`], computed torque, PID, PID plus gravity compensation | eqs. 11.32, 11.35, 11.38 |
//! | [`simulate`] | closed-loop simulation of an open chain under a joint controller (torque or rate), and the plant loop shared with the task-space simulation | sections 11.3, 11.4 |
//! | [`task_space`] | task-space motion, force, hybrid motion-force and impedance control, and their closed-loop simulation | sections 11.3, 11.4.4, 11.5-11.7 |
//!
//! The controller runs on a *model* of the robot (mass properties and gravity) that may differ
//! from the *plant* integrated by the simulation, as in the reference's `SimulateControl`.
//! The task-space laws reproduce the Python controllers of `mrkit.control.controllers` term by
//! term, so `mrkit.control.simulate` runs them here in one call.

pub mod computed_torque;
pub mod simulate;
pub mod task_space;

pub use computed_torque::{Gains, JointController, computed_torque, joint_control};
pub use simulate::{
    ClosedLoop, IntegralRule, SimulationLog, simulate_control, simulate_joint_velocity,
};
pub use task_space::{
    Environment, TaskController, TaskLaw, TaskLoop, TaskReference, TaskSample, TaskSimulationLog,
    TaskState, TaskWorkspace, simulate_task_control,
};
