//! SO(3): rotation matrices and their Lie algebra so(3) (book sections 3.2.1 to 3.2.3.3).
//!
//! Exponential coordinates ω̂θ ∈ R³ map to rotations by Rodrigues' formula (book eq. 3.51)
//! `R = I + sin θ [ω̂] + (1 − cos θ)[ω̂]²`. The logarithm inverts it on the closed ball θ ≤ π.
//!
//! Every function is total on finite input: no panics, no NaN for finite arguments. Functions
//! that need a rotation (`log`, `inverse`) assume one; callers validate with [`check`].

use nalgebra::{Matrix3, Vector3};

use crate::error::{MrError, Result};
use crate::tol::{GROUP_MEMBERSHIP, TAYLOR_ANGLE};

/// `[ω]`: the 3×3 skew-symmetric matrix with `[ω] x = ω × x` (book eq. 3.30, `VecToso3`).
#[inline]
pub fn hat(w: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
}

/// The vector ω of a skew-symmetric matrix (`so3ToVec`). Uses the antisymmetric part, so a
/// slightly non-skew input gives the vector of its nearest skew matrix.
#[inline]
pub fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        0.5 * (m[(2, 1)] - m[(1, 2)]),
        0.5 * (m[(0, 2)] - m[(2, 0)]),
        0.5 * (m[(1, 0)] - m[(0, 1)]),
    )
}

/// Euclidean norm of a 3-vector without overflow or underflow for any finite input
/// (scaled by the largest magnitude; exact for finite vectors whose plain norm would overflow).
#[inline]
pub fn norm3(w: &Vector3<f64>) -> f64 {
    let m = w.x.abs().max(w.y.abs()).max(w.z.abs());
    if m == 0.0 || !m.is_finite() {
        return m;
    }
    if !(1e-150..=1e150).contains(&m) {
        let s = w / m;
        m * s.norm()
    } else {
        w.norm()
    }
}

/// How far `m` is from skew-symmetric, relative to its size: `‖m + mᵀ‖_F / (2 max(1, ‖m‖_F))`.
#[inline]
pub fn skew_defect(m: &Matrix3<f64>) -> f64 {
    let sym = (m + m.transpose()) * 0.5;
    sym.norm() / m.norm().max(1.0)
}

/// Check that `m` is (to [`GROUP_MEMBERSHIP`]) an element of so(3); `arg` names it in the error.
pub fn check_algebra(m: &Matrix3<f64>, arg: &str) -> Result<()> {
    let d = skew_defect(m);
    if d.is_nan() || d > GROUP_MEMBERSHIP {
        return Err(MrError::invalid(
            arg,
            format!("expected a skew-symmetric (3, 3) matrix in so(3) (symmetric part {d:.3e})"),
        ));
    }
    Ok(())
}

/// `exp([ω])`: the rotation by angle θ = ‖ω‖ about ω̂ = ω/θ (Rodrigues, book eq. 3.51,
/// `MatrixExp3`): `R = I + sin θ [ω̂] + (1 − cos θ) [ω̂]²`.
///
/// For θ < [`TAYLOR_ANGLE`] the series `I + [ω] + [ω]²/2` is exact to rounding. Using the unit
/// axis keeps huge angles finite (no θ² overflow).
pub fn exp(w: &Vector3<f64>) -> Matrix3<f64> {
    let theta = norm3(w);
    if theta < TAYLOR_ANGLE {
        let k = hat(w);
        return Matrix3::identity() + k + k * k * 0.5;
    }
    let k = hat(&(w / theta));
    let half = 0.5 * theta;
    let sh = half.sin();
    // 1 − cos θ = 2 sin²(θ/2): no cancellation for small θ.
    Matrix3::identity() + k * theta.sin() + k * k * (2.0 * sh * sh)
}

/// `log(R)`: exponential coordinates ω̂θ with θ ∈ [0, π] (book section 3.2.3.3, `MatrixLog3`,
/// made exact everywhere).
///
/// With `c = (tr R − 1)/2 = cos θ` and `s = vee(R) = sin θ ω̂` the angle is `atan2(‖s‖, c)`, so a
/// trace that rounds outside [−1, 3] is harmless. For c ≥ 0 (θ ≤ π/2) the axis comes from the
/// skew part: `ω̂θ = s θ/‖s‖` (series `s (1 + θ²/6)` for θ < 1e-8). For c < 0, where sin θ is
/// small, the axis comes from the symmetric part `(R + Rᵀ)/2 − c I = (1 − c) ω̂ω̂ᵀ` (the column of
/// its largest diagonal entry), its sign from `ω̂·s ≥ 0`, and θ = atan2(ω̂·s, c). At exactly
/// θ = π (s = 0) both ±ω̂π are logarithms; the one whose last nonzero component is positive is
/// returned (the reference library's choice on exact half turns).
pub fn log(r: &Matrix3<f64>) -> Vector3<f64> {
    let s = vee(r);
    let c = 0.5 * (r.trace() - 1.0);
    if c >= 0.0 {
        let sn = norm3(&s);
        let theta = sn.atan2(c);
        if theta < TAYLOR_ANGLE {
            // θ / sin θ = 1 + θ²/6 + O(θ⁴)
            return s * (1.0 + theta * theta / 6.0);
        }
        return s * (theta / sn);
    }
    let mut sym = (r + r.transpose()) * 0.5;
    for i in 0..3 {
        sym[(i, i)] -= c;
    }
    let mut k = 0;
    for i in 1..3 {
        if sym[(i, i)] > sym[(k, k)] {
            k = i;
        }
    }
    let col: Vector3<f64> = sym.column(k).into_owned();
    let cn = norm3(&col);
    if !(cn > 0.0) {
        // Not reachable for a rotation (the largest diagonal is ≥ (1 − c)/3 > 1/3); keep the
        // function total for arbitrary finite input.
        return Vector3::zeros();
    }
    let mut axis = col / cn;
    let mut proj = axis.dot(&s);
    if proj < 0.0 {
        axis = -axis;
        proj = -proj;
    }
    if proj == 0.0 {
        let lead = if axis.z != 0.0 {
            axis.z
        } else if axis.y != 0.0 {
            axis.y
        } else {
            axis.x
        };
        if lead < 0.0 {
            axis = -axis;
        }
    }
    axis * proj.atan2(c)
}

/// `Rᵀ`, the inverse of a rotation (book eq. 3.20 ff., `RotInv`).
#[inline]
pub fn inverse(r: &Matrix3<f64>) -> Matrix3<f64> {
    r.transpose()
}

/// Split exponential coordinates ω̂θ into the unit axis ω̂ and the angle θ ≥ 0 (`AxisAng3`).
/// For θ = 0 the axis is undefined; the zero vector is returned with θ = 0.
pub fn axis_angle(expc: &Vector3<f64>) -> (Vector3<f64>, f64) {
    let theta = norm3(expc);
    if theta == 0.0 {
        (Vector3::zeros(), 0.0)
    } else {
        (expc / theta, theta)
    }
}

/// The reference library's measure of distance from SO(3) (`DistanceToSO3`, `TestIfSO3`):
/// `‖mᵀm − I‖_F` when det m > 0, +∞ otherwise (a reflection or a singular matrix is not near
/// any rotation in the sense of this test). It is zero exactly on SO(3) and about twice the true
/// distance ([`distance`]) near it.
pub fn orthogonality_defect(m: &Matrix3<f64>) -> f64 {
    if m.determinant() > 0.0 {
        (m.transpose() * m - Matrix3::identity()).norm()
    } else {
        f64::INFINITY
    }
}

/// Whether `m` is within `tol` of SO(3) in the sense of [`orthogonality_defect`] (the reference's
/// `TestIfSO3` with `tol = 1e-3`).
pub fn is_member(m: &Matrix3<f64>, tol: f64) -> bool {
    orthogonality_defect(m) < tol
}

/// Why a matrix with determinant `det ≤ 0` is not a rotation, for error messages.
pub fn not_a_rotation(det: f64) -> String {
    // Three decimals without trailing zeros: "-1", "-0.25", "0".
    let mut d = format!("{det:.3}");
    if d.contains('.') {
        d = d.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    if d == "-0" {
        d = "0".into();
    }
    let why = if d.starts_with('-') {
        "a reflection"
    } else {
        "the matrix is singular"
    };
    format!("not a rotation: determinant {d} ({why}; a rotation has determinant 1)")
}

/// Check that `m` is a rotation to [`GROUP_MEMBERSHIP`]; `arg` names it in the error.
pub fn check(m: &Matrix3<f64>, arg: &str) -> Result<()> {
    let d = orthogonality_defect(m);
    if d < GROUP_MEMBERSHIP {
        Ok(())
    } else if d.is_infinite() {
        Err(MrError::invalid(arg, not_a_rotation(m.determinant())))
    } else {
        Err(MrError::NotInGroup {
            arg: arg.to_string(),
            group: "SO(3)",
            distance: d,
        })
    }
}

/// The rotation nearest to `m` in the Frobenius norm (the orthogonal Procrustes solution,
/// `ProjectToSO3`): `U diag(1, 1, det(UVᵀ)) Vᵀ` from the SVD `m = U Σ Vᵀ`, σ₁ ≥ σ₂ ≥ σ₃.
///
/// When det m > 0 this is the orthogonal polar factor of m, computed here without an SVD by
/// Newton's iteration `X ← (γX + (γX)⁻ᵀ)/2` (Higham, *Functions of Matrices*, ch. 8), which
/// converges quadratically and needs only 3×3 cofactors: `X⁻ᵀ = cof(X)/det X`; a nearly
/// orthogonal m takes one scaled step and one division-free Newton–Schulz step
/// `X(3I − XᵀX)/2`. Singular, badly conditioned (det m / ‖m‖³_F below [`POLAR_DET_MIN`]) and
/// reflected (det m ≤ 0) inputs, or an iteration that has not converged in
/// [`POLAR_MAX_STEPS`], take the SVD route ([`project_svd`]), which also puts the sign flip of
/// det m < 0 on the direction of the smallest singular value.
pub fn project(m: &Matrix3<f64>) -> Matrix3<f64> {
    polar_newton(m).unwrap_or_else(|| project_svd(m))
}

/// Below this `det m / ‖m‖³_F` [`project`] uses the SVD (a rotation has 3^(−3/2) ≈ 0.19).
pub const POLAR_DET_MIN: f64 = 1e-4;
/// Newton steps [`project`] allows before falling back to the SVD.
pub const POLAR_MAX_STEPS: usize = 16;

/// `cof(X)`, the cofactor matrix: `X cof(X)ᵀ = det(X) I`, so `X⁻ᵀ = cof(X) / det X`.
#[inline]
fn cofactor(x: &Matrix3<f64>) -> Matrix3<f64> {
    let c0 = x.column(0);
    let c1 = x.column(1);
    let c2 = x.column(2);
    // The columns of cof(X) are the cross products of pairs of columns of X.
    Matrix3::from_columns(&[c1.cross(&c2), c2.cross(&c0), c0.cross(&c1)])
}

/// The orthogonal polar factor of `m` by scaled Newton iteration, or `None` when `m` is not
/// safely in the domain where it is also the nearest rotation (see [`project`]).
fn polar_newton(m: &Matrix3<f64>) -> Option<Matrix3<f64>> {
    // The polar factor is invariant under positive scaling. ‖m‖²_F within 1e±60 keeps the
    // products below (up to det² ‖X‖² ~ ‖X‖⁸) far from overflow and underflow; other matrices
    // (whose ‖m‖²_F may itself under- or overflow) are normalised to max |xᵢⱼ| = 1.
    let n2 = m.norm_squared();
    let (mut x, n2) = if (1e-60..=1e60).contains(&n2) {
        (*m, n2)
    } else {
        let x = normalised(m)?;
        (x, x.norm_squared())
    };
    // det(X) / ‖X‖³_F below POLAR_DET_MIN: leave it to the SVD (off the critical path).
    if !(x.determinant() > POLAR_DET_MIN * n2 * n2.sqrt()) {
        return None;
    }
    // First step, scaled by the Frobenius-norm factor γ = sqrt(‖X⁻¹‖ / ‖X‖) = r^¼ with
    // r = ‖cof X‖² / (det² ‖X‖²). Any γ > 0 keeps the limit (only the speed depends on it): near
    // r = 1 the series γ = 1 + e/4 − 3e²/32, 1/γ = 1 − e/4 + 5e²/32 (e = r − 1, relative
    // error < 1e-7) spare the square roots and a division.
    let cof = cofactor(&x);
    let det = x.column(0).dot(&cof.column(0));
    let inv_det = 1.0 / det;
    let r = cof.norm_squared() * (inv_det * inv_det) / n2;
    let e = r - 1.0;
    let (g, inv_g) = if e.abs() < 1e-2 {
        (
            1.0 + e * (0.25 - e * (3.0 / 32.0)),
            1.0 - e * (0.25 - e * (5.0 / 32.0)),
        )
    } else {
        let g = r.sqrt().sqrt();
        (g, 1.0 / g)
    };
    let mut next = (x * g + cof * (inv_det * inv_g)) * 0.5;
    let mut step2 = (next - x).norm_squared();
    x = next;
    for _ in 1..POLAR_MAX_STEPS {
        // With X = Q H (polar form), a Newton step maps H to (H + H⁻¹)/2, so the new error is
        // ‖H' − I‖ ≈ ‖H − I‖²/2 ≈ step²/2: a step below 2e-8 leaves an error of 2e-16.
        if step2 < 4e-16 {
            return Some(x);
        }
        if step2 < 1e-10 {
            // Error ≈ step²/2 < 5e-11: one division-free Newton–Schulz step
            // X (3I − XᵀX) / 2, whose error is ≈ 1.5 (error)² < 4e-21, finishes.
            let mut k = -(x.transpose() * x);
            for i in 0..3 {
                k[(i, i)] += 3.0;
            }
            return Some(x * k * 0.5);
        }
        let cof = cofactor(&x);
        let det = x.column(0).dot(&cof.column(0));
        if !(det > 0.5) {
            // After a step every singular value is ≥ 1 (σ ↦ (γσ + 1/(γσ))/2), so det ≥ 1.
            return None;
        }
        next = if step2 > 1e-4 {
            // Still far from orthogonal: keep scaling.
            let r = cof.norm_squared() / (det * det * x.norm_squared());
            let g = r.sqrt().sqrt();
            (x * g + cof * (1.0 / (g * det))) * 0.5
        } else {
            // Plain Newton near convergence, where scaling would only blur its quadratic rate.
            (x + cof * (1.0 / det)) * 0.5
        };
        step2 = (next - x).norm_squared();
        x = next;
    }
    None
}

/// [`project`] by the SVD, for every finite `m` (the reference algorithm, plus the correct sign
/// flip for det m < 0). `m` is first scaled to max |mᵢⱼ| = 1 (the projection does not change):
/// the 3×3 SVD works on mᵀm, which would lose every digit to underflow for entries near 1e-160.
pub fn project_svd(m: &Matrix3<f64>) -> Matrix3<f64> {
    let m = normalised(m).unwrap_or(*m);
    let svd = m.svd(true, true);
    let (Some(mut u), Some(v_t)) = (svd.u, svd.v_t) else {
        return Matrix3::identity();
    };
    let sv = svd.singular_values;
    let r = u * v_t;
    if r.determinant() < 0.0 {
        let mut last = 0;
        for i in 1..3 {
            if sv[i] < sv[last] {
                last = i;
            }
        }
        let col = -u.column(last);
        u.set_column(last, &col);
        return u * v_t;
    }
    r
}

/// `m / max |mᵢⱼ|` (the projection onto SO(3) is invariant under positive scaling), or `None`
/// for a zero or non-finite `m`. A division rather than a product with `1 / max |mᵢⱼ|`, which
/// overflows to infinity for subnormal matrices (`5e-324`, whose reciprocal exceeds `f64::MAX`).
fn normalised(m: &Matrix3<f64>) -> Option<Matrix3<f64>> {
    let a = m.amax();
    if a > 0.0 && a.is_finite() {
        Some(m.map(|x| x / a))
    } else {
        None
    }
}

/// The Euclidean norm of `x` without overflow or underflow in the squares (for entries near
/// 1e±200): `s ‖x / s‖` with s = max |xᵢ|.
pub(crate) fn scaled_norm<'a>(x: impl IntoIterator<Item = &'a f64> + Clone) -> f64 {
    let s = x.clone().into_iter().fold(0.0f64, |s, v| s.max(v.abs()));
    if !(s > 0.0) || !s.is_finite() {
        // Zero, or non-finite (then the plain sum gives the right inf/NaN).
        return x.into_iter().map(|v| v * v).sum::<f64>().sqrt();
    }
    s * x.into_iter().map(|v| (v / s) * (v / s)).sum::<f64>().sqrt()
}

/// The true distance from `m` to SO(3): `‖m − project(m)‖_F` (finite for every finite `m`, from
/// subnormal to 1e300 entries).
pub fn distance(m: &Matrix3<f64>) -> f64 {
    scaled_norm((m - project(m)).iter())
}

/// A rotation R ∈ SO(3) as a type: the [`LieGroup`](super::LieGroup) vocabulary on the
/// functions of this module (tangent vectors ω, `Ad_R ω = R ω`, `[Ad_R] = R`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct So3 {
    /// The rotation matrix.
    pub r: Matrix3<f64>,
}

impl Default for So3 {
    fn default() -> Self {
        So3 {
            r: Matrix3::identity(),
        }
    }
}

impl super::LieGroup for So3 {
    type Tangent = Vector3<f64>;
    type Matrix = Matrix3<f64>;
    type Adjoint = Matrix3<f64>;
    const NAME: &'static str = "SO(3)";

    fn identity() -> Self {
        So3::default()
    }
    fn exp(xi: &Vector3<f64>) -> Self {
        So3 { r: exp(xi) }
    }
    fn log(&self) -> Vector3<f64> {
        log(&self.r)
    }
    fn inverse(&self) -> Self {
        So3 {
            r: inverse(&self.r),
        }
    }
    fn compose(&self, other: &Self) -> Self {
        So3 {
            r: self.r * other.r,
        }
    }
    fn act(&self, xi: &Vector3<f64>) -> Vector3<f64> {
        self.r * xi
    }
    fn adjoint(&self) -> Matrix3<f64> {
        self.r
    }
    fn to_matrix(&self) -> Matrix3<f64> {
        self.r
    }
    fn from_matrix(m: &Matrix3<f64>) -> Self {
        So3 { r: *m }
    }
    fn hat(xi: &Vector3<f64>) -> Matrix3<f64> {
        hat(xi)
    }
    fn orthogonality_defect(&self) -> f64 {
        orthogonality_defect(&self.r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn projection_and_distance_are_finite_from_subnormal_to_huge_matrices() {
        // The projection is invariant under positive scaling: every scale of m has the
        // projection of m. Its distance ‖s m − R‖ tends to ‖R‖ = √3 for tiny s and to s ‖m‖
        // for huge s.
        let m = Matrix3::new(1.0, 0.2, -0.1, 0.3, 0.9, 0.0, 0.1, -0.2, 1.2);
        let p = project(&m);
        for s in [5e-324, 1e-310, 1e-300, 1e300, 0.25e308] {
            let ms = m.map(|x| x * s);
            let (ps, ds) = (project(&ms), distance(&ms));
            if ms.amax() < 1e-300 {
                // Subnormal entries hold few digits: s m is not exactly m scaled.
                assert!((ps.transpose() * ps - Matrix3::identity()).amax() < 1e-14);
                assert!(ps.determinant() > 0.0, "scale {s:e}");
            } else {
                assert!((ps - p).amax() < 1e-14, "scale {s:e}: {ps} vs {p}");
            }
            let want = if s < 1.0 { 3f64.sqrt() } else { s * m.norm() };
            assert!(
                (ds / want - 1.0).abs() < 1e-12,
                "scale {s:e}: {ds:e} vs {want:e}"
            );
        }
        // All entries 5e-324: the projection of the all-ones matrix (rank 1).
        let tiny = Matrix3::from_element(5e-324);
        assert!((project(&tiny) - project(&Matrix3::from_element(1.0))).amax() < 1e-14);
    }

    #[test]
    fn log_at_pi_about_each_axis() {
        for axis in [Vector3::x(), Vector3::y(), Vector3::z()] {
            let r = exp(&(axis * PI));
            let w = log(&r);
            assert!((w.norm() - PI).abs() < 1e-15);
            assert!((exp(&w) - r).norm() < 1e-15);
        }
    }

    #[test]
    fn exact_half_turn_sign_convention() {
        // diag(-1, -1, 1): half turn about z, skew part exactly zero.
        let r = Matrix3::from_diagonal(&Vector3::new(-1.0, -1.0, 1.0));
        assert_eq!(log(&r), Vector3::new(0.0, 0.0, PI));
        let r = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0));
        assert_eq!(log(&r), Vector3::new(PI, 0.0, 0.0));
    }

    #[test]
    fn tiny_rotation_is_kept() {
        let w = Vector3::new(1e-9, -2e-9, 3e-10);
        let back = log(&exp(&w));
        assert!((back - w).norm() < 1e-24);
    }

    #[test]
    fn huge_angle_stays_finite_and_orthogonal() {
        let r = exp(&Vector3::new(1e200, -3e200, 2e199));
        assert!(r.iter().all(|x| x.is_finite()));
        assert!(orthogonality_defect(&r) < 1e-12);
    }

    #[test]
    fn projection_of_reflection_is_rotation() {
        let m = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -0.9);
        let r = project(&m);
        assert!((r.determinant() - 1.0).abs() < 1e-12);
        // The nearest rotation flips the direction of the smallest singular value (0.9).
        assert!((r - Matrix3::identity()).norm() < 1e-12);
        assert!((distance(&m) - 1.9).abs() < 1e-12);
    }

    #[test]
    fn newton_projection_equals_svd_projection() {
        // Deterministic pseudo-random matrices: near rotations, general, ill-conditioned,
        // reflected, scaled far up and down; every route must give the SVD's rotation.
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for k in 0..4000 {
            let r = exp(&Vector3::new(3.0 * next(), 3.0 * next(), 3.0 * next()));
            let noise = Matrix3::from_fn(|_, _| next());
            let m = match k % 5 {
                0 => r + noise * 1e-4,
                1 => r + noise * 0.3,
                2 => noise,
                3 => r * Matrix3::from_diagonal(&Vector3::new(1.0, 0.5 + next(), 1e-3 * next())),
                _ => (r + noise * 0.1) * 10f64.powi((k % 600) - 300),
            };
            if k % 5 == 0 || k % 5 == 4 {
                // Near rotations (at any scale) take the Newton route.
                assert!(polar_newton(&m).is_some(), "{m}");
            }
            let (a, b) = (project(&m), project_svd(&m));
            // The nearest rotation is unique unless σ₂ + sign(det) σ₃ = 0; the tolerance
            // scales with the polar factor's condition number 1 / (σ₂ + sign(det) σ₃).
            let sv = m.singular_values();
            let mut s = [sv[0], sv[1], sv[2]];
            s.sort_by(|x, y| y.total_cmp(x));
            let gap = (s[1] + m.determinant().signum() * s[2]) / s[0];
            let tol = 1e-14 / gap.max(1e-300);
            assert!((a - b).norm() <= tol.max(1e-13), "{m} {a} {b}");
            assert!((a.determinant() - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn check_rejects_far_and_reflections() {
        assert!(check(&Matrix3::identity(), "R").is_ok());
        assert!(check(&(Matrix3::identity() * 1.01), "R").is_err());
        assert!(check(&(-Matrix3::identity()), "R").is_err());
    }
}
