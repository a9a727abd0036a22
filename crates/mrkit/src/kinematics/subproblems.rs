//! Paden-Kahan subproblems: the small geometric problems that closed-form inverse kinematics
//! reduces to (book section 6.1; Murray, Li and Sastry, *A Mathematical Introduction to Robotic
//! Manipulation*, section 3.3.2).
//!
//! A revolute axis is a unit direction `ω` through a point `r`; rotating a point `p` about it by
//! `θ` gives `r + exp([ω]θ)(p − r)` (eq. 3.51 applied to `p − r`). Each function returns every
//! solution (0, 1 or 2 angles); a problem that has no exact solution within `tol` returns none,
//! one that is slightly inconsistent within `tol` returns the least-squares angle (the caller
//! checks the final answer by forward kinematics).
use std::f64::consts::{PI, TAU};

use nalgebra::{Matrix3, Vector3};

use crate::lie::so3;

/// A revolute joint axis in space: unit direction `w` through the point `r`.
#[derive(Clone, Copy, Debug)]
pub struct Axis {
    pub w: Vector3<f64>,
    pub r: Vector3<f64>,
}

impl Axis {
    /// The point `p` rotated about the axis by `theta`: `r + exp([ω]θ)(p − r)`.
    pub fn rotate(&self, theta: f64, p: &Vector3<f64>) -> Vector3<f64> {
        self.r + so3::exp(&(self.w * theta)) * (p - self.r)
    }
}

/// Component of `u` perpendicular to the unit vector `w`.
fn perp(w: &Vector3<f64>, u: &Vector3<f64>) -> Vector3<f64> {
    u - w * w.dot(u)
}

/// An angle with its cosine and sine, all three from the same formula (an `atan2` argument
/// pair, an `acos` argument, or the angle-sum identities), so that the closed-form solvers and
/// their forward-kinematics check need no `sin`/`cos` call. `cos`, `sin` equal `cos θ`,
/// `sin θ` to rounding.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Angle {
    pub theta: f64,
    pub cos: f64,
    pub sin: f64,
}

impl Angle {
    /// The angle of `θ` (one `sin_cos` call).
    pub fn of(theta: f64) -> Self {
        let (sin, cos) = theta.sin_cos();
        Angle { theta, cos, sin }
    }

    /// `θ = atan2(y, x)` with `cos θ = x/ρ`, `sin θ = y/ρ`, `ρ = √(x² + y²)`; θ = 0 when
    /// `x = y = 0`. (`ρ` without `hypot`'s overflow guard: the arguments are products of
    /// lengths and unit vectors of a robot model.)
    pub fn atan2(y: f64, x: f64) -> Self {
        let rho = (x * x + y * y).sqrt();
        if rho == 0.0 {
            return Angle::of(0.0);
        }
        Angle {
            theta: atan2_by_atan(y, x),
            cos: x / rho,
            sin: y / rho,
        }
    }

    /// `θ ± φ`: `cos(θ ± φ) = cos θ cos φ ∓ sin θ sin φ`, `sin(θ ± φ) = sin θ cos φ ± cos θ sin φ`;
    /// the angle shifted by 2π into (−π, π] when both are in it (the joint range callers
    /// wrap into anyway).
    fn add(self, b: Angle, sign: f64) -> Self {
        let mut theta = self.theta + sign * b.theta;
        if theta > PI && theta <= 3.0 * PI {
            theta -= TAU;
        } else if theta <= -PI && theta > -3.0 * PI {
            theta += TAU;
        }
        Angle {
            theta,
            cos: self.cos * b.cos - sign * self.sin * b.sin,
            sin: self.sin * b.cos + sign * self.cos * b.sin,
        }
    }

    /// `σθ` for a sign `σ = ±1`.
    pub fn signed(self, sigma: f64) -> Self {
        Angle {
            theta: sigma * self.theta,
            cos: self.cos,
            sin: sigma * self.sin,
        }
    }

    /// `θ + φ` (angle-sum identities).
    pub fn plus(self, b: Angle) -> Self {
        self.add(b, 1.0)
    }

    /// `θ − φ` (angle-sum identities).
    pub fn minus(self, b: Angle) -> Self {
        self.add(b, -1.0)
    }
}

/// `atan2(y, x)` in [−π, π] for finite `(x, y) ≠ 0` from one `atan` of a ratio at most 1 in
/// magnitude: `atan(y/x)`, shifted by ±π (the sign of `y`, as `atan2`) when `x < 0`, for
/// `|y| ≤ |x|`, and `±π/2 − atan(x/y)` otherwise. Within 2 ulp of π of [`f64::atan2`] (the ratio's
/// rounding, `atan`'s and the shift's) at about half its cost.
fn atan2_by_atan(y: f64, x: f64) -> f64 {
    use std::f64::consts::FRAC_PI_2;
    if x.abs() >= y.abs() {
        let a = (y / x).atan();
        if x >= 0.0 {
            a
        } else if y.is_sign_negative() {
            a - PI
        } else {
            a + PI
        }
    } else {
        FRAC_PI_2.copysign(y) - (x / y).atan()
    }
}

/// The 0, 1 or 2 angles of a subproblem, without allocation.
#[derive(Clone, Copy, Debug)]
pub struct Angles {
    items: [Angle; 2],
    len: usize,
}

impl Angles {
    const NONE: Angles = Angles {
        items: [Angle {
            theta: 0.0,
            cos: 1.0,
            sin: 0.0,
        }; 2],
        len: 0,
    };

    /// The angles found.
    pub fn as_slice(&self) -> &[Angle] {
        &self.items[..self.len]
    }
}

impl Axis {
    /// The rotation `exp([ω]θ) = cos θ I + sin θ [ω] + (1 − cos θ) ω ωᵀ` (eq. 3.51 with
    /// `[ω]² = ω ωᵀ − I`) from the angle's cosine and sine.
    pub fn rotation(&self, a: Angle) -> Matrix3<f64> {
        let w = self.w;
        let c1 = 1.0 - a.cos;
        let (s, c) = (a.sin, a.cos);
        #[rustfmt::skip]
        let r = Matrix3::new(
            c + c1 * w.x * w.x,       c1 * w.x * w.y - s * w.z, c1 * w.x * w.z + s * w.y,
            c1 * w.x * w.y + s * w.z, c + c1 * w.y * w.y,       c1 * w.y * w.z - s * w.x,
            c1 * w.x * w.z - s * w.y, c1 * w.y * w.z + s * w.x, c + c1 * w.z * w.z,
        );
        r
    }

    /// The rigid motion `(R, r − R r)` of the rotation about the axis by `a`.
    pub fn motion(&self, a: Angle) -> (Matrix3<f64>, Vector3<f64>) {
        let r = self.rotation(a);
        let p = self.r - r * self.r;
        (r, p)
    }
}

/// [`sp1`] with the angle's cosine and sine (no `sin`/`cos` call).
pub fn sp1_angle(axis: &Axis, p: &Vector3<f64>, q: &Vector3<f64>) -> Angle {
    Subproblem1::from_point(axis, p).angle(q)
}

/// Subproblem 1 ([`sp1`]) with one of its points given, prepared for any other: with `u′` the
/// component of `p − r` perpendicular to `ω` and `d = q − r`, `ωᵀ(u′ × d) = dᵀ(ω × u′)` and
/// `u′ᵀd` are the `atan2` arguments (the parts of `d` along `ω` drop out), and likewise with
/// `v′` from `q` for a given end point: `ωᵀ(d × v′) = dᵀ(v′ × ω)`, `d = p − r`.
#[derive(Clone, Copy, Debug)]
pub struct Subproblem1 {
    r: Vector3<f64>,
    /// The directions whose dot products with `d` are the cosine and sine arguments.
    x: Vector3<f64>,
    y: Vector3<f64>,
}

impl Subproblem1 {
    /// Prepared on the start point `p`: [`Subproblem1::angle`]`(q)` rotates `p` to `q`.
    pub fn from_point(axis: &Axis, p: &Vector3<f64>) -> Self {
        let u = perp(&axis.w, &(p - axis.r));
        Subproblem1 {
            r: axis.r,
            x: u,
            y: axis.w.cross(&u),
        }
    }

    /// Prepared on the end point `q`: [`Subproblem1::angle`]`(p)` rotates `p` to `q`.
    pub fn to_point(axis: &Axis, q: &Vector3<f64>) -> Self {
        let v = perp(&axis.w, &(q - axis.r));
        Subproblem1 {
            r: axis.r,
            x: v,
            y: v.cross(&axis.w),
        }
    }

    /// The angle for the other point.
    pub fn angle(&self, other: &Vector3<f64>) -> Angle {
        let d = other - self.r;
        Angle::atan2(self.y.dot(&d), self.x.dot(&d))
    }
}

/// [`sp3`] with the angles' cosines and sines.
pub fn sp3_angles(axis: &Axis, p: &Vector3<f64>, q: &Vector3<f64>, delta: f64, tol: f64) -> Angles {
    Subproblem3::new(axis, p, q, tol).angles(delta, tol)
}

/// [`sp4`] with the angles' cosines and sines.
pub fn sp4_angles(
    w: &Vector3<f64>,
    h: &Vector3<f64>,
    p: &Vector3<f64>,
    d: f64,
    tol: f64,
) -> Angles {
    Subproblem4::new(w, h, p, tol).angles(d, tol)
}

/// Subproblem 3 ([`sp3`]) for a given axis and points, prepared for any distance `δ`: the parts
/// of the formula that do not depend on `δ` (`θ0`, `|u′|`, `|v′|`, `ωᵀ(p − q)`), computed once.
#[derive(Clone, Copy, Debug)]
pub struct Subproblem3 {
    theta0: Angle,
    nu: f64,
    nv: f64,
    dp: f64,
    /// Whether `p` or `q` lies on the axis (then no angle is returned).
    degenerate: bool,
}

impl Subproblem3 {
    /// Prepare subproblem 3 about `axis` for the points `p`, `q`.
    pub fn new(axis: &Axis, p: &Vector3<f64>, q: &Vector3<f64>, tol: f64) -> Self {
        let u = perp(&axis.w, &(p - axis.r));
        let v = perp(&axis.w, &(q - axis.r));
        let (nu, nv) = (u.norm(), v.norm());
        Subproblem3 {
            theta0: Angle::atan2(axis.w.dot(&u.cross(&v)), u.dot(&v)),
            nu,
            nv,
            dp: axis.w.dot(&(p - q)),
            degenerate: nu < tol || nv < tol,
        }
    }

    /// Every angle that puts the rotated `p` at distance `delta` from `q`.
    pub fn angles(&self, delta: f64, tol: f64) -> Angles {
        if self.degenerate {
            return Angles::NONE;
        }
        let d2 = delta * delta - self.dp * self.dp;
        let (nu, nv) = (self.nu, self.nv);
        let c = (nu * nu + nv * nv - d2) / (2.0 * nu * nv);
        arc_pair(self.theta0, c, tol)
    }
}

/// Subproblem 4 ([`sp4`]) for given `ω`, `h`, `p`, prepared for any `d`: `φ = atan2(B, A)`,
/// `ρ` and `(ωᵀp)(hᵀω)`, computed once.
#[derive(Clone, Copy, Debug)]
pub struct Subproblem4 {
    phi: Angle,
    rho: f64,
    offset: f64,
    /// Whether `hᵀ exp([ω]θ) p` does not depend on θ (ρ = 0; then no angle is returned).
    degenerate: bool,
}

impl Subproblem4 {
    /// Prepare subproblem 4 for the rotation axis `w`, the plane normal `h` and the point `p`.
    pub fn new(w: &Vector3<f64>, h: &Vector3<f64>, p: &Vector3<f64>, tol: f64) -> Self {
        let pp = perp(w, p);
        let a = h.dot(&pp);
        let b = h.dot(&w.cross(&pp));
        let rho = (a * a + b * b).sqrt();
        Subproblem4 {
            phi: Angle::atan2(b, a),
            rho,
            offset: w.dot(p) * h.dot(w),
            degenerate: rho < tol,
        }
    }

    /// Every angle with `hᵀ exp([ω]θ) p = d`.
    pub fn angles(&self, d: f64, tol: f64) -> Angles {
        if self.degenerate {
            return Angles::NONE;
        }
        arc_pair(self.phi, (d - self.offset) / self.rho, tol)
    }
}

/// Subproblem 1, rotation about one axis: the `θ` with `exp([ω]θ)(p − r) = q − r`,
/// `θ = atan2(ωᵀ(u′ × v′), u′ᵀv′)` with `u′`, `v′` the components of `p − r`, `q − r`
/// perpendicular to `ω`. Least squares when `p` and `q` are not at the same distance from the
/// axis; `θ = 0` when `p` lies on the axis (every angle solves it).
pub fn sp1(axis: &Axis, p: &Vector3<f64>, q: &Vector3<f64>) -> f64 {
    sp1_angle(axis, p, q).theta
}

/// Subproblem 2, rotation about two intersecting axes: every `(θ1, θ2)` with
/// `exp([ω1]θ1) exp([ω2]θ2)(p − r) = q − r`, `r` the intersection point (`a1.r` is used).
/// The intermediate point `c = r + αω1 + βω2 ± γ(ω1 × ω2)` satisfies `exp([ω2]θ2) p = c` and
/// `exp([−ω1]θ1) q = c`; with `u = p − r`, `v = q − r`, `k = ω1ᵀω2`:
/// `α = (k ω2ᵀu − ω1ᵀv)/(k² − 1)`, `β = (k ω1ᵀv − ω2ᵀu)/(k² − 1)`,
/// `γ² = (|u|² − α² − β² − 2αβk)/|ω1 × ω2|²`. Then each angle is subproblem 1.
/// Needs non-parallel axes; returns nothing when they are parallel or when `|u| ≠ |v|`.
pub fn sp2(a1: &Axis, a2: &Axis, p: &Vector3<f64>, q: &Vector3<f64>, tol: f64) -> Vec<(f64, f64)> {
    let r = a1.r;
    let (w1, w2) = (a1.w, a2.w);
    let (u, v) = (p - r, q - r);
    let k = w1.dot(&w2);
    let x = w1.cross(&w2);
    let x2 = x.norm_squared();
    if x2 < tol {
        return Vec::new();
    }
    let den = k * k - 1.0;
    let alpha = (k * w2.dot(&u) - w1.dot(&v)) / den;
    let beta = (k * w1.dot(&v) - w2.dot(&u)) / den;
    let g2 = (u.norm_squared() - alpha * alpha - beta * beta - 2.0 * alpha * beta * k) / x2;
    let scale = u.norm_squared().max(v.norm_squared()).max(1.0);
    // Rotations about axes through r keep the distance to r.
    if g2 < -tol * scale || (u.norm() - v.norm()).abs() > tol.sqrt() * scale.sqrt() {
        return Vec::new();
    }
    let a1r = Axis { w: w1, r };
    let a2r = Axis { w: w2, r };
    let solve = |gamma: f64| {
        let c = r + alpha * w1 + beta * w2 + gamma * x;
        (sp1(&a1r, &c, q), sp1(&a2r, p, &c))
    };
    if g2 <= tol * tol * scale {
        return vec![solve(0.0)];
    }
    let g = g2.sqrt();
    vec![solve(g), solve(-g)]
}

/// Subproblem 3, rotation to a given distance: every `θ` with
/// `|q − (r + exp([ω]θ)(p − r))| = δ`. With `u′`, `v′` the components of `p − r`, `q − r`
/// perpendicular to `ω`, `δ′² = δ² − (ωᵀ(p − q))²` and `θ0 = atan2(ωᵀ(u′ × v′), u′ᵀv′)`:
/// `θ = θ0 ± acos((|u′|² + |v′|² − δ′²) / (2|u′||v′|))`.
pub fn sp3(axis: &Axis, p: &Vector3<f64>, q: &Vector3<f64>, delta: f64, tol: f64) -> Vec<f64> {
    thetas(sp3_angles(axis, p, q, delta, tol))
}

/// Subproblem 4 (Elias and Wen's numbering), rotation to a plane: every `θ` with
/// `hᵀ exp([ω]θ) p = d` (vectors, the axis through the origin). With `p′ = p − (ωᵀp)ω`,
/// `hᵀ exp([ω]θ) p = A cos θ + B sin θ + (ωᵀp)(hᵀω)`, `A = hᵀp′`, `B = hᵀ(ω × p′)` (eq. 3.51),
/// so `θ = φ ± acos(c/ρ)` with `ρ = √(A² + B²)`, `φ = atan2(B, A)`, `c = d − (ωᵀp)(hᵀω)`.
pub fn sp4(w: &Vector3<f64>, h: &Vector3<f64>, p: &Vector3<f64>, d: f64, tol: f64) -> Vec<f64> {
    thetas(sp4_angles(w, h, p, d, tol))
}

fn thetas(a: Angles) -> Vec<f64> {
    a.as_slice().iter().map(|a| a.theta).collect()
}

/// The angles `θ0 ± acos(c)`: none when `|c| > 1 + tol`, one when `|c|` is within `tol` of 1.
/// With `b = acos(c)`, `sin b = √((1 − c)(1 + c))` (accurate near `|c| = 1`) and the
/// angle-sum identities give the cosines and sines.
fn arc_pair(theta0: Angle, c: f64, tol: f64) -> Angles {
    if c.abs() > 1.0 + tol {
        return Angles::NONE;
    }
    let c = c.clamp(-1.0, 1.0);
    let b = Angle {
        theta: c.acos(),
        cos: c,
        sin: ((1.0 - c) * (1.0 + c)).sqrt(),
    };
    if b.theta == 0.0 {
        return Angles {
            items: [theta0; 2],
            len: 1,
        };
    }
    Angles {
        items: [theta0.plus(b), theta0.minus(b)],
        len: 2,
    }
}

#[cfg(test)]
mod tests {
    use super::atan2_by_atan;

    /// Against `f64::atan2` on the axes, the diagonals, signed zeros and 10⁶ pseudo-random
    /// pairs over twelve decades of ratio: within 2 ulp of π, and the same branch (sign).
    #[test]
    fn atan2_by_atan_matches_atan2() {
        // ulp(π) = 2ε.
        let tol = 2.0 * (2.0 * f64::EPSILON);
        let mut pairs = vec![
            (0.0, 1.0),
            (-0.0, 1.0),
            (0.0, -1.0),
            (-0.0, -1.0),
            (1.0, 0.0),
            (-1.0, 0.0),
            (1.0, -0.0),
            (1.0, 1.0),
            (-1.0, -1.0),
            (1.0, -1.0),
            (-1.0, 1.0),
            (1e-300, -1.0),
            (-1e-300, -1.0),
            (1.0, 1e-300),
            (3.0, -4.0),
        ];
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..1_000_000 {
            let mag = 10f64.powf(12.0 * next() - 6.0);
            let (a, b) = (next() * 2.0 - 1.0, next() * 2.0 - 1.0);
            pairs.push((a * mag, b));
        }
        for (y, x) in pairs {
            let (want, got) = (y.atan2(x), atan2_by_atan(y, x));
            assert!(
                (want - got).abs() <= tol,
                "atan2({y}, {x}): {want} vs {got}"
            );
            assert_eq!(
                want.is_sign_negative(),
                got.is_sign_negative(),
                "atan2({y}, {x})"
            );
        }
    }
}
