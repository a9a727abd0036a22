//! Paden-Kahan subproblems: the small geometric problems that closed-form inverse kinematics
//! reduces to (book section 6.1; Murray, Li and Sastry, *A Mathematical Introduction to Robotic
//! Manipulation*, section 3.3.2).
//!
//! A revolute axis is a unit direction `ω` through a point `r`; rotating a point `p` about it by
//! `θ` gives `r + exp([ω]θ)(p − r)` (eq. 3.51 applied to `p − r`). Each function returns every
//! solution (0, 1 or 2 angles); a problem that has no exact solution within `tol` returns none,
//! one that is slightly inconsistent within `tol` returns the least-squares angle (the caller
//! checks the final answer by forward kinematics).
use nalgebra::Vector3;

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

/// Subproblem 1, rotation about one axis: the `θ` with `exp([ω]θ)(p − r) = q − r`,
/// `θ = atan2(ωᵀ(u′ × v′), u′ᵀv′)` with `u′`, `v′` the components of `p − r`, `q − r`
/// perpendicular to `ω`. Least squares when `p` and `q` are not at the same distance from the
/// axis; `θ = 0` when `p` lies on the axis (every angle solves it).
pub fn sp1(axis: &Axis, p: &Vector3<f64>, q: &Vector3<f64>) -> f64 {
    let u = perp(&axis.w, &(p - axis.r));
    let v = perp(&axis.w, &(q - axis.r));
    axis.w.dot(&u.cross(&v)).atan2(u.dot(&v))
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
    let u = perp(&axis.w, &(p - axis.r));
    let v = perp(&axis.w, &(q - axis.r));
    let dp = axis.w.dot(&(p - q));
    let d2 = delta * delta - dp * dp;
    let (nu, nv) = (u.norm(), v.norm());
    if nu < tol || nv < tol {
        return Vec::new();
    }
    let theta0 = axis.w.dot(&u.cross(&v)).atan2(u.dot(&v));
    let c = (nu * nu + nv * nv - d2) / (2.0 * nu * nv);
    arc_pair(theta0, c, tol)
}

/// Subproblem 4 (Elias and Wen's numbering), rotation to a plane: every `θ` with
/// `hᵀ exp([ω]θ) p = d` (vectors, the axis through the origin). With `p′ = p − (ωᵀp)ω`,
/// `hᵀ exp([ω]θ) p = A cos θ + B sin θ + (ωᵀp)(hᵀω)`, `A = hᵀp′`, `B = hᵀ(ω × p′)` (eq. 3.51),
/// so `θ = φ ± acos(c/ρ)` with `ρ = √(A² + B²)`, `φ = atan2(B, A)`, `c = d − (ωᵀp)(hᵀω)`.
pub fn sp4(w: &Vector3<f64>, h: &Vector3<f64>, p: &Vector3<f64>, d: f64, tol: f64) -> Vec<f64> {
    let pp = perp(w, p);
    let a = h.dot(&pp);
    let b = h.dot(&w.cross(&pp));
    let rho = a.hypot(b);
    if rho < tol {
        return Vec::new();
    }
    let c = (d - w.dot(p) * h.dot(w)) / rho;
    arc_pair(b.atan2(a), c, tol)
}

/// The angles `θ0 ± acos(c)`: none when `|c| > 1 + tol`, one when `|c|` is within `tol` of 1.
fn arc_pair(theta0: f64, c: f64, tol: f64) -> Vec<f64> {
    if c.abs() > 1.0 + tol {
        return Vec::new();
    }
    let b = c.clamp(-1.0, 1.0).acos();
    if b == 0.0 {
        return vec![theta0];
    }
    vec![theta0 + b, theta0 - b]
}
