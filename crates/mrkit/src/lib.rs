//! mrkit: the mathematics of *Modern Robotics* (Lynch & Park, 2017) in Rust.
//!
//! Conventions (book conventions throughout): twists are (ω, v), wrenches are (m, f); `T_sb` is
//! the frame {b} relative to {s}; SI units and radians; f64 everywhere.
//!
//! | module | book | contents |
//! |---|---|---|
//! | [`lie`] | ch. 3 | SO(3), SE(3): exp, log, hat, vee, adjoint, projection |
//! | [`spatial`] | ch. 3, 8 | twists, wrenches, screws, spatial inertias |
//! | [`model`] | ch. 4, 8 | [`model::OpenChain`], the constant robot description |
//! | [`kinematics`] | ch. 4-6 | FK, Jacobians, manipulability, IK |
//! | [`closed_chains`] | ch. 7 | parallel mechanisms: assembly modes, Jacobians, singularities |
//! | [`dynamics`] | ch. 8 | RNEA, CRBA, ABA, dynamics terms, integrators |
//! | [`trajectory`] | ch. 9 | time scalings, paths, time-optimal scaling |
//! | [`planning`] | ch. 10 | collision checking, grid and sampling planners, smoothing |
//! | [`control`] | ch. 11 | controllers and closed-loop simulation |
//! | [`mobile`] | ch. 13 | wheeled bases, odometry, Dubins/Reeds-Shepp, mobile manipulation |
//! | [`compat`] | | reference-compatible behaviour behind the drop-in `mrkit.modern_robotics` |

// `!(x > 0.0)` and friends are deliberate: they reject NaN together with the out-of-range values.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Nested `if let`s stay nested: let-chains would raise the minimum Rust version to 1.88.
#![allow(clippy::collapsible_if)]
pub mod closed_chains;
pub mod compat;
pub mod control;
pub mod dynamics;
pub mod error;
pub mod kinematics;
pub mod lie;
pub mod linalg;
pub mod mobile;
pub mod model;
pub mod planning;
pub mod spatial;
pub mod tol;
pub mod trajectory;

pub use error::{MrError, Result};
