//! Spatial vectors of chapter 3: twists (ω, v), wrenches (m, f), screw axes, and their changes of
//! frame; spatial inertias (chapter 8) in `inertia.rs`.
pub mod inertia;
pub mod screw;
pub mod twist;
pub mod wrench;

pub use screw::{screw_axis, screw_parameters};
pub use twist::Twist;
pub use wrench::Wrench;
