//! Robot control (book chapter 11): joint-space controllers and closed-loop simulation.
//!
//! | file | contents | book |
//! |---|---|---|
//! | [`computed_torque`] | [`Gains`], computed torque, PID, PID plus gravity compensation | eqs. 11.32, 11.35, 11.38 |
//! | [`simulate`] | closed-loop simulation of an open chain: the plant loop, run under a joint controller (torque or rate), a task-space law or a command called back from Python | sections 11.3, 11.4 |
//! | [`task_space`] | the task-space motion, force, hybrid motion-force and impedance control laws | sections 11.3, 11.4.4, 11.5-11.7 |
//!
//! The controller runs on a *model* of the robot (mass properties and gravity) that may differ
//! from the *plant* integrated by the simulation, as in the reference's `SimulateControl`.
//! Each law exists once, here: the controller classes of `mrkit.control` hold a law and its
//! gains, and `mrkit.control.simulate` runs them in the plant loop of [`simulate`]; a
//! user-written controller runs in the same loop as a callback ([`CallbackController`]).

pub mod computed_torque;
pub mod simulate;
pub mod task_space;

pub use computed_torque::{Gains, JointController, computed_torque, joint_control};
pub use simulate::{
    CallbackController, ClosedLoop, Environment, IntegralRule, LoopController, SimulationLog,
    TaskLoop, TaskReference, TaskRun, TaskSimulationLog, simulate_control, simulate_joint_velocity,
    simulate_task_control,
};
pub use task_space::{TaskController, TaskLaw, TaskSample, TaskState, TaskWorkspace};
