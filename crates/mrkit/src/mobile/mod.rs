//! Wheeled mobile robots and mobile manipulation (book chapter 13).
//!
//! Chassis configurations are `q = (φ, x, y)` and planar body twists `V_b = (ω_bz, v_bx, v_by)`,
//! in the book's order.
//!
//! | file | book | contents |
//! |---|---|---|
//! | [`omni`] | 13.2 | wheeled bases from geometry: H(0), H(φ), F = H(0)⁺; diff drive |
//! | [`odometry`] | 13.4 | exact integral of the body twist, batched over time steps |
//! | [`nonholonomic`] | 13.3 | unicycle, diff drive, car canonical forms; Lie brackets |
//! | [`dubins`] | 13.3.3 | shortest forward paths with a minimum turning radius |
//! | [`reeds_shepp`] | 13.3.3 | shortest forward-and-reverse paths |
//! | [`mobile_manipulator`] | 13.5 | base + arm: T_se, J_e, next state, task-space feedback |

pub mod dubins;
pub mod mobile_manipulator;
pub mod nonholonomic;
pub mod odometry;
pub mod omni;
pub mod path;
pub mod reeds_shepp;

use crate::error::{MrError, Result};

/// Reject non-finite entries of an argument.
pub(crate) fn check_finite(arg: &str, x: &[f64]) -> Result<()> {
    if x.iter().any(|v| !v.is_finite()) {
        return Err(MrError::non_finite(arg));
    }
    Ok(())
}

/// Reject a length other than `n`.
pub(crate) fn check_len(arg: &str, x: &[f64], n: usize) -> Result<()> {
    if x.len() != n {
        return Err(MrError::shape(
            arg,
            format!("({n},)"),
            format!("({},)", x.len()),
        ));
    }
    check_finite(arg, x)
}

/// Reject a radius, step or duration that is not finite and > 0.
pub(crate) fn check_positive(arg: &str, x: f64) -> Result<()> {
    if !(x > 0.0) || !x.is_finite() {
        return Err(MrError::invalid(
            arg,
            format!("expected a finite value > 0, got {x}"),
        ));
    }
    Ok(())
}
