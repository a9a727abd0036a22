//! Reference-compatible behaviour behind the drop-in `mrkit.modern_robotics`, kept apart from
//! the exact mathematics of [`crate::lie`].
//!
//! The drop-in promises that existing Modern Robotics code runs unchanged: it computes with the
//! matrices users give it, as the reference `modern_robotics` 1.1.1 does, including poses typed
//! with 3 decimals, and it reproduces the reference's formulas wherever their results are what
//! such code was written against. Where the reference is wrong at a hard point (a half turn, a
//! rotation too small for its trace test) the exact functions of [`crate::lie`] are used.
//!
//! - [`log`]: the reference's matrix logarithms (`MatrixLog3`, `MatrixLog6`).
//! - [`pose`]: which matrices the drop-in accepts as rotations and transforms.
pub mod log;
pub mod pose;
