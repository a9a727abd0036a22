//! mrkit: the mathematics of *Modern Robotics* (Lynch & Park, 2017) in Rust.
//!
//! Conventions (book conventions throughout): twists are (ω, v), wrenches are (m, f); `T_sb` is
//! the frame {b} relative to {s}; SI units and radians; f64 everywhere.
pub mod error;
pub mod lie;
pub mod tol;

pub use error::{MrError, Result};
