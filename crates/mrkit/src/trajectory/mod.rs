//! Trajectory generation (book chapter 9): time scalings, paths, via points and time-optimal time
//! scaling along a path under torque limits.
//!
//! | file | book | contents |
//! |---|---|---|
//! | [`poly`] | 9.2, 9.3 | piecewise polynomials, Hermite boundary-value polynomials |
//! | [`time_scaling`] | 9.2 | cubic, quintic, trapezoidal, S-curve, general polynomial |
//! | [`path`] | 9.1 | constant-screw and decoupled Cartesian paths with twists |
//! | [`via_points`] | 9.3 | cubic and quintic via-point interpolation |
//! | [`time_optimal`] | 9.4 | motion cone, velocity limit curve, bang-bang algorithm |
//! | [`chain_path`] | 9.4 | m(s), c(s), g(s) of an `OpenChain` along a joint path (RNEA) |
pub mod chain_path;
pub mod path;
pub mod poly;
pub mod time_optimal;
pub mod time_scaling;
pub mod via_points;
