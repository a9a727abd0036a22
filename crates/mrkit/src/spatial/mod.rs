//! The `spatial` domain of the core.
pub mod inertia;
