//! Kinematics of closed chains (book chapter 7): parallel mechanisms, every real assembly mode,
//! differential kinematics, statics and singularities.
//!
//! | file | mechanism | book |
//! |---|---|---|
//! | [`stewart_gough`] | 6×UPS Stewart-Gough platform | 7.1.2, 7.3.2 |
//! | [`four_bar`] | planar four-bar linkage | 7.1, 7.2 |
//! | [`three_rpr`] | planar 3×RPR platform | 7.1.1 |
//! | [`three_rrr`] | planar 3×RRR platform | 7.1.1 |
//! | [`delta`] | Delta robot (3×RUU) | 7.1.3 |
//! | [`loops`] | general loops of joints with screw axes | 7.2, 7.3 |
//! | [`singularity`] | actuator, configuration-space and end-effector singularities | 7.4 |
//!
//! Every mechanism is a constant description validated once at construction; the methods are
//! total on finite input: unreachable configurations give an empty solution set or a flagged
//! result, never NaN and never a panic.

pub mod delta;
pub mod four_bar;
pub mod loops;
pub mod singularity;
pub mod stewart_gough;
pub mod three_rpr;
pub mod three_rrr;

use nalgebra::{Vector2, Vector3};

use crate::error::{MrError, Result};

/// Relative tolerance under which two anchor points count as the same point (a fraction of the
/// mechanism's size): well above rounding, far below any real design dimension.
pub const COINCIDENT: f64 = 1e-9;

/// Default stopping tolerance of the Newton solvers on the loop-closure residual, relative to
/// the mechanism's size: two orders of magnitude above rounding of the residual itself.
pub const CLOSURE_TOL: f64 = 1e-12;

/// Relative singular-value threshold for the rank decisions of [`singularity`].
pub const RANK_TOL: f64 = 1e-9;

pub(crate) fn check_finite(x: &[f64], arg: &str) -> Result<()> {
    if x.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(MrError::non_finite(arg))
    }
}

/// A strictly positive, finite length.
pub(crate) fn check_length(x: f64, arg: &str) -> Result<()> {
    if !(x > 0.0) || !x.is_finite() {
        return Err(MrError::invalid(
            arg,
            format!("expected a positive finite length, got {x}"),
        ));
    }
    Ok(())
}

/// The largest distance of a set of points from the origin, at least 1 (the scale against which
/// relative tolerances are applied).
pub(crate) fn scale3(points: &[Vector3<f64>]) -> f64 {
    points.iter().map(|p| p.norm()).fold(1.0, f64::max)
}

/// The two intersections of the circle about `c1` with radius `r1` and the circle about `c2`
/// with radius `r2`, the first on the left of the direction c1 → c2 (counterclockwise), or
/// `None` when the circles do not meet (or are concentric). Tangent circles give the same point
/// twice.
pub(crate) fn circle_intersection(
    c1: &Vector2<f64>,
    r1: f64,
    c2: &Vector2<f64>,
    r2: f64,
) -> Option<[Vector2<f64>; 2]> {
    // Work in units of the largest dimension so that squares cannot overflow or underflow.
    let s = c1.amax().max(c2.amax()).max(r1).max(r2);
    if !(s > 0.0) || !s.is_finite() {
        return None;
    }
    let (c1, c2, r1, r2) = (c1 / s, c2 / s, r1 / s, r2 / s);
    let e = c2 - c1;
    let d = e.norm();
    if d <= 1e-15 {
        return None;
    }
    let e = e / d;
    let x = (r1 * r1 - r2 * r2 + d * d) / (2.0 * d);
    let h2 = r1 * r1 - x * x;
    // Tangency up to rounding: the computed h² may be a few ulps below zero.
    let h = if h2 >= 0.0 {
        h2.sqrt()
    } else if h2 > -1e-12 {
        0.0
    } else {
        return None;
    };
    let perp = Vector2::new(-e.y, e.x);
    let m = c1 + e * x;
    Some([(m + perp * h) * s, (m - perp * h) * s])
}

/// Reject matrices with non-finite entries before a factorisation (an SVD or eigenvalue
/// iteration on infinities does not terminate meaningfully): the configuration overflowed.
pub(crate) fn check_finite_matrix(m: &[f64], arg: &str) -> Result<()> {
    if m.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(MrError::invalid(
            arg,
            "the configuration is too large for the mechanism's size (overflow)",
        ))
    }
}

/// splitmix64: a small, seedable, portable generator for the random starts of the multi-start
/// searches (reproducible across platforms; no dependency).
pub(crate) struct SplitMix64(pub u64);

impl SplitMix64 {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// Wrap an angle into (-π, π].
pub(crate) fn wrap_angle(a: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let mut w = a.rem_euclid(tau);
    if w > std::f64::consts::PI {
        w -= tau;
    }
    w
}
