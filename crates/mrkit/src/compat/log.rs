//! The reference's matrix logarithms (`MatrixLog3`, `MatrixLog6` of `modern_robotics` 1.1.1),
//! computed on the matrix as given, with the exact logarithm at the reference's hard points.
//!
//! On an exact rotation the reference's formula and [`so3::log`] agree to rounding away from the
//! hard points. On a matrix that is only nearly a rotation (a pose typed with 3 or 4 decimals)
//! they differ by up to a few 1e-3 rad: the exact log measures the skew part and the trace
//! together (atan2), the reference takes the angle from the trace alone (arccos). Code written
//! against the reference (IK loops that stop when the log's norm is below a tolerance) depends
//! on the reference's numbers, so the drop-in reproduces them:
//!
//! With `c = (tr R − 1)/2`:
//!
//! - `−0.999 ≤ c < 1`: the reference's formula, `θ = arccos c`,
//!   `ω = θ/(2 sin θ) vee(R − Rᵀ)` (book section 3.2.3.3), step for step.
//! - `c < −0.999` (within 0.045 rad of a half turn): the exact [`so3::log`]. The reference's
//!   formula divides the skew part by sin θ → 0 there and loses every digit (or returns NaN when
//!   the trace rounds below −1); at and very near π its own branch is off by up to 2.8.
//! - `c ≥ 1`: the reference returns zero. For a rotation by less than [`TINY_ROTATION`] rad (an
//!   exact rotation whose trace rounds to 3) that drops the rotation, and mrkit returns
//!   `vee(R)`, exact to rounding there. A larger skew part with `c ≥ 1` is not a rotation (its
//!   trace is too large for its skew part: a nearly-identity rotation typed with few decimals);
//!   the reference's zero is kept for it.

use nalgebra::{Matrix3, Matrix4, Vector3, Vector6};

use crate::lie::{se3, so3};

/// Below this `cos θ = (tr R − 1)/2` (θ within 0.045 rad of π) the exact logarithm is used: the
/// reference's `θ/(2 sin θ)` amplifies the rounding of the skew part by more than 20 there.
pub const NEAR_PI_COS: f64 = -0.999;

/// A trace that rounds to 3 or more with a skew part `‖vee(R)‖` below this (rad) is an exact
/// rotation by that small angle: `c = cos θ` rounds to 1 only for θ below about 3e-8, and 1e-7
/// leaves room for the rounding of the trace of a computed rotation.
pub const TINY_ROTATION: f64 = 1e-7;

/// The reference's `θ/(2 sin θ)` and θ when its formula applies (see the module docs), or
/// `None` at the hard points.
#[inline]
fn reference_angle(c: f64) -> Option<(f64, f64)> {
    if (NEAR_PI_COS..1.0).contains(&c) {
        let theta = c.acos();
        Some((theta, theta / 2.0 / theta.sin()))
    } else {
        None
    }
}

/// `MatrixLog3` as exponential coordinates ω (the reference returns `[ω]`).
pub fn log3(r: &Matrix3<f64>) -> Vector3<f64> {
    let c = (r.trace() - 1.0) / 2.0;
    if let Some((_, k)) = reference_angle(c) {
        // θ/(2 sin θ) (R − Rᵀ), read off as a vector: (R − Rᵀ) is exactly antisymmetric.
        return Vector3::new(
            k * (r[(2, 1)] - r[(1, 2)]),
            k * (r[(0, 2)] - r[(2, 0)]),
            k * (r[(1, 0)] - r[(0, 1)]),
        );
    }
    if c < NEAR_PI_COS {
        return so3::log(r);
    }
    let s = so3::vee(r);
    if so3::norm3(&s) < TINY_ROTATION {
        s
    } else {
        Vector3::zeros()
    }
}

/// `MatrixLog6` as a twist (ω, v) (the reference returns `[V]`): ω from [`log3`]; where the
/// reference's formula applies, `v = (I − [ω]/2 + (1/θ − cot(θ/2)/2) [ω]²/θ) p` with
/// `θ = arccos c`, as the reference computes it (and `v = p` when ω is exactly zero); at the hard
/// points the exact [`se3::log`] of the same rotation part.
pub fn log6(t: &Matrix4<f64>) -> Vector6<f64> {
    let (r, p) = se3::to_rp(t);
    let c = (r.trace() - 1.0) / 2.0;
    let w = log3(&r);
    if w == Vector3::zeros() {
        return se3::join(&w, &p);
    }
    match reference_angle(c) {
        Some((theta, _)) => {
            let k = so3::hat(&w);
            let a = 1.0 / theta - 1.0 / (theta / 2.0).tan() / 2.0;
            let g = Matrix3::identity() - k / 2.0 + (k * k) * a / theta;
            se3::join(&w, &(g * p))
        }
        // Half turns, and tiny exact rotations (whose ω = vee(R) is what se3::log returns).
        None => se3::log(t),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// The reference's MatrixLog3 written out as in its Python source (θ/2/sin θ (R − Rᵀ)).
    fn reference_log3(r: &Matrix3<f64>) -> Vector3<f64> {
        let c = (r.trace() - 1.0) / 2.0;
        let theta = c.acos();
        so3::vee(&((r - r.transpose()) * (theta / 2.0 / theta.sin())))
    }

    #[test]
    // 0.7071 is the rounded cos 45° a user types, not a misspelt FRAC_1_SQRT_2.
    #[allow(clippy::approx_constant)]
    fn reproduces_the_reference_on_a_rounded_rotation() {
        // Rotation by 45° about z typed with 4 digits: not exactly a rotation.
        let r = Matrix3::new(0.7071, -0.7071, 0.0, 0.7071, 0.7071, 0.0, 0.0, 0.0, 1.0);
        assert_eq!(log3(&r), reference_log3(&r));
        // The exact log sees a slightly different angle.
        assert!((so3::log(&r) - log3(&r)).norm() > 1e-6);
    }

    #[test]
    fn exact_on_exact_rotations() {
        for w in [
            Vector3::new(0.3, -0.2, 0.1),
            Vector3::new(1.0, 2.0, -0.5).normalize() * 2.9,
            Vector3::new(0.0, 0.0, PI),
            Vector3::new(1.0, 1.0, 0.0).normalize() * (PI - 1e-9),
            Vector3::new(2e-8, 0.0, -1e-8),
        ] {
            let r = so3::exp(&w);
            assert!((log3(&r) - w).norm() < 1e-12, "{w}");
            let t = se3::from_rp(&r, &Vector3::new(1.0, -2.0, 0.5));
            assert!((log6(&t) - se3::log(&t)).norm() < 1e-11, "{w}");
        }
    }

    #[test]
    fn trace_at_three_with_a_large_skew_part_is_the_reference_zero() {
        // A 0.02 rad turn typed with 2 decimals: cos rounds to 1, the reference returns zero.
        let r = Matrix3::new(1.0, -0.02, 0.0, 0.02, 1.0, 0.0, 0.0, 0.0, 1.0);
        assert_eq!(log3(&r), Vector3::zeros());
        let t = se3::from_rp(&r, &Vector3::new(1.0, 2.0, 3.0));
        assert_eq!(log6(&t), Vector6::new(0.0, 0.0, 0.0, 1.0, 2.0, 3.0));
    }
}
