//! Robot control (book chapter 11): joint-space controllers and closed-loop simulation.
//!
//! | file | contents | book |
//! |---|---|---|
//! | [`computed_torque`] | [`Gains`], computed torque, PID, PID plus gravity compensation | eqs. 11.32, 11.35, 11.38 |
//! | [`simulate`] | closed-loop simulation of an open chain under a joint controller | section 11.4 |
//!
//! The controller runs on a *model* of the robot (mass properties and gravity) that may differ
//! from the *plant* integrated by the simulation, as in the reference's `SimulateControl`.
//! Task-space, force, hybrid and impedance controllers live in the Python package
//! (`mrkit.control.controllers`); they are built from the core's kinematics and dynamics calls.

pub mod computed_torque;
pub mod simulate;

pub use computed_torque::{Gains, JointController, computed_torque, joint_control};
pub use simulate::{ClosedLoop, IntegralRule, SimulationLog, simulate_control};
