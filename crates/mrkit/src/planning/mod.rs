//! Motion planning (book chapter 10): collision checking, configuration spaces, grid and
//! sampling planners, potential fields and path smoothing.
//!
//! The planners see a robot and its obstacles only through [`StateValidity`]: a configuration
//! is free or not, and a straight C-space segment is cut into enough steps that no point of
//! the robot moves more than the checker's resolution between two checks (section 10.3).

pub mod collision;
mod validity;

pub use validity::StateValidity;
