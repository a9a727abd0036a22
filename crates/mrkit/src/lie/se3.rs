//! SE(3): homogeneous transforms and their Lie algebra se(3) (book sections 3.3.1 to 3.3.3).
//!
//! The 4×4-matrix API of SE(3) (what the bindings and the drop-in take and return) and the
//! algebra se(3) on 6-vectors. Twists and screw axes are 6-vectors (ω, v), wrenches (m, f), as in
//! the book. `exp` is book eq. 3.88 generalised to any (ω, v); `log` is the algorithm of section
//! 3.3.3.2, exact near θ = 0 and π. The group operations are those of the rotation–translation
//! type [`Se3`] (`lie/transform.rs`), where each formula is written once; this module holds the
//! conversions, the algebra (`hat`, `vee`, `split`, `join`, `ad`, [`bracket`],
//! [`dual_bracket`]), membership checks and the projection.

use nalgebra::{Matrix3, Matrix4, Matrix6, RowVector4, Vector3, Vector6};

use super::so3;
pub use super::transform::Se3;
use crate::error::{MrError, Result};
use crate::tol::GROUP_MEMBERSHIP;

/// Split a twist into its angular and linear parts (ω, v).
#[inline]
pub fn split(v: &Vector6<f64>) -> (Vector3<f64>, Vector3<f64>) {
    (
        Vector3::new(v[0], v[1], v[2]),
        Vector3::new(v[3], v[4], v[5]),
    )
}

/// Join (ω, v) into a twist.
#[inline]
pub fn join(w: &Vector3<f64>, v: &Vector3<f64>) -> Vector6<f64> {
    Vector6::new(w.x, w.y, w.z, v.x, v.y, v.z)
}

/// The rotation R and translation p of a transform (`TransToRp`).
#[inline]
pub fn to_rp(t: &Matrix4<f64>) -> (Matrix3<f64>, Vector3<f64>) {
    (
        t.fixed_view::<3, 3>(0, 0).into_owned(),
        t.fixed_view::<3, 1>(0, 3).into_owned(),
    )
}

/// The transform `[[R, p], [0, 1]]` (book eq. 3.62, `RpToTrans`).
#[inline]
pub fn from_rp(r: &Matrix3<f64>, p: &Vector3<f64>) -> Matrix4<f64> {
    let mut t = Matrix4::identity();
    t.fixed_view_mut::<3, 3>(0, 0).copy_from(r);
    t.fixed_view_mut::<3, 1>(0, 3).copy_from(p);
    t
}

/// `[V]`: the 4×4 se(3) matrix `[[ [ω], v ], [0, 0]]` of a twist (book eq. 3.70, `VecTose3`).
#[inline]
pub fn hat(v: &Vector6<f64>) -> Matrix4<f64> {
    let (w, lin) = split(v);
    let mut m = Matrix4::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&so3::hat(&w));
    m.fixed_view_mut::<3, 1>(0, 3).copy_from(&lin);
    m
}

/// The twist of an se(3) matrix (`se3ToVec`); the rotational block is antisymmetrised.
#[inline]
pub fn vee(m: &Matrix4<f64>) -> Vector6<f64> {
    let w = so3::vee(&m.fixed_view::<3, 3>(0, 0).into_owned());
    join(&w, &Vector3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]))
}

/// Check that `m` is (to [`GROUP_MEMBERSHIP`], relative to its size) an element of se(3): a
/// skew-symmetric rotational block and a zero last row.
pub fn check_algebra(m: &Matrix4<f64>, arg: &str) -> Result<()> {
    let w = m.fixed_view::<3, 3>(0, 0).into_owned();
    let scale = m.norm().max(1.0);
    let sym = (w + w.transpose()) * 0.5;
    let d = (sym.norm().powi(2) + m.row(3).norm_squared()).sqrt() / scale;
    if d.is_nan() || d > GROUP_MEMBERSHIP {
        return Err(MrError::invalid(
            arg,
            format!(
                "expected a (4, 4) matrix in se(3): skew-symmetric top-left block and zero last row \
                 (defect {d:.3e})"
            ),
        ));
    }
    Ok(())
}

/// `T⁻¹ = [[Rᵀ, −Rᵀp], [0, 1]]` (book eq. 3.64, `TransInv`).
#[inline]
pub fn inverse(t: &Matrix4<f64>) -> Matrix4<f64> {
    Se3::from_matrix(t).inverse().to_matrix()
}

/// `[Ad_T] = [[R, 0], [[p]R, R]]`, the 6×6 adjoint of T (book definition 3.20, `Adjoint`), so that
/// `V_a = [Ad_{T_ab}] V_b`.
#[inline]
pub fn adjoint(t: &Matrix4<f64>) -> Matrix6<f64> {
    Se3::from_matrix(t).adjoint()
}

/// `Ad_T V` without forming the 6×6 matrix: `(R ω, p × (R ω) + R v)` ([`Se3::act`]).
#[inline]
pub fn adjoint_apply(t: &Matrix4<f64>, v: &Vector6<f64>) -> Vector6<f64> {
    Se3::from_matrix(t).act(v)
}

/// `[ad_V] = [[ [ω], 0 ], [ [v], [ω] ]]` (book eq. 8.38, `ad`), so that `[ad_V1] V2` is the Lie
/// bracket `[V1, V2]`.
#[inline]
pub fn ad(v: &Vector6<f64>) -> Matrix6<f64> {
    let (w, lin) = split(v);
    let wh = so3::hat(&w);
    let mut a = Matrix6::zeros();
    a.fixed_view_mut::<3, 3>(0, 0).copy_from(&wh);
    a.fixed_view_mut::<3, 3>(3, 3).copy_from(&wh);
    a.fixed_view_mut::<3, 3>(3, 0).copy_from(&so3::hat(&lin));
    a
}

/// The Lie bracket `[V1, V2] = ad_{V1} V2 = (ω₁ × ω₂, ω₁ × v₂ + v₁ × ω₂)` of two twists
/// (book eq. 8.38); `[[V1], [V2]] = [V1][V2] − [V2][V1]`.
#[inline]
pub fn bracket(v1: &Vector6<f64>, v2: &Vector6<f64>) -> Vector6<f64> {
    let (w1, l1) = split(v1);
    let (w2, l2) = split(v2);
    join(&w1.cross(&w2), &(w1.cross(&l2) + l1.cross(&w2)))
}

/// `−[ad_V]ᵀ F = (ω × m + v × f, ω × f)` for a twist V = (ω, v) and a wrench F = (m, f):
/// the velocity-product wrench `−[ad_V]ᵀ G V` of book eq. 8.41 (Featherstone's `V ×* F`).
#[inline]
pub fn dual_bracket(v: &Vector6<f64>, f: &Vector6<f64>) -> Vector6<f64> {
    let (w, lin) = split(v);
    let (m, fl) = split(f);
    join(&(w.cross(&m) + lin.cross(&fl)), &w.cross(&fl))
}

/// `exp([V])` for a twist V = (ω, v) (book eq. 3.88, `MatrixExp6`; [`Se3::exp`]).
/// For ω = 0 this is the pure translation by v; tiny ω is kept (series, no threshold).
pub fn exp(v: &Vector6<f64>) -> Matrix4<f64> {
    Se3::exp(v).to_matrix()
}

/// `e^{[S]θ}` as a 4×4 matrix for a screw axis S (any ‖ω‖; [`Se3::screw_exp`], the
/// unit-axis expansion of the chain algorithms).
#[inline]
pub fn screw_exp(s: &Vector6<f64>, theta: f64) -> Matrix4<f64> {
    Se3::screw_exp(s, theta).to_matrix()
}

/// `log(T)`: the twist V = (ω̂θ, vθ) with θ ∈ [0, π] and exp([V]) = T (book section 3.3.3.2,
/// `MatrixLog6`; [`Se3::log`]).
pub fn log(t: &Matrix4<f64>) -> Vector6<f64> {
    Se3::from_matrix(t).log()
}

/// Split exponential coordinates Sθ into a normalized screw axis S and θ (`AxisAng6`):
/// θ = ‖ω‖ when ω ≠ 0, otherwise θ = ‖v‖ (a pure translation). For Sθ = 0 both are zero.
/// No threshold: any nonzero rotation counts (the reference switches to ‖v‖ below 1e-6 rad).
pub fn axis_angle(expc: &Vector6<f64>) -> (Vector6<f64>, f64) {
    let (w, lin) = split(expc);
    let theta = so3::norm3(&w);
    if theta > 0.0 {
        let s = expc / theta;
        // ‖v‖/θ overflows only for rotations far below 1e-300 rad: then the rotation is not
        // representable next to the translation and the pure translation is returned.
        if s.iter().all(|x| x.is_finite()) {
            return (s, theta);
        }
    }
    let theta = so3::norm3(&lin);
    if theta == 0.0 {
        (Vector6::zeros(), 0.0)
    } else {
        (join(&Vector3::zeros(), &(lin / theta)), theta)
    }
}

/// The reference library's measure of distance from SE(3) (`DistanceToSE3`, `TestIfSE3`):
/// `‖[[RᵀR, 0], [last row of T]] − I‖_F` when det R > 0, +∞ otherwise.
pub fn orthogonality_defect(t: &Matrix4<f64>) -> f64 {
    let r = t.fixed_view::<3, 3>(0, 0).into_owned();
    if !(r.determinant() > 0.0) {
        return f64::INFINITY;
    }
    let mut m = Matrix4::zeros();
    m.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(r.transpose() * r));
    m.set_row(3, &t.row(3));
    (m - Matrix4::identity()).norm()
}

/// Whether T is within `tol` of SE(3) in the sense of [`orthogonality_defect`] (the reference's
/// `TestIfSE3` with `tol = 1e-3`).
pub fn is_member(t: &Matrix4<f64>, tol: f64) -> bool {
    orthogonality_defect(t) < tol
}

/// Check that `t` is a rigid transform to [`GROUP_MEMBERSHIP`]; `arg` names it in the error.
pub fn check(t: &Matrix4<f64>, arg: &str) -> Result<()> {
    let d = orthogonality_defect(t);
    if d < GROUP_MEMBERSHIP {
        Ok(())
    } else if d.is_infinite() {
        let det = t.fixed_view::<3, 3>(0, 0).determinant();
        Err(MrError::invalid(
            arg,
            format!("rotation block: {}", so3::not_a_rotation(det)),
        ))
    } else {
        Err(MrError::NotInGroup {
            arg: arg.to_string(),
            group: "SE(3)",
            distance: d,
        })
    }
}

/// The transform nearest to `m` in the Frobenius norm: its rotation block projected onto SO(3)
/// ([`so3::project`]), its translation kept, its last row set to (0, 0, 0, 1) (`ProjectToSE3`).
pub fn project(m: &Matrix4<f64>) -> Matrix4<f64> {
    let (r, p) = to_rp(m);
    from_rp(&so3::project(&r), &p)
}

/// The true distance from `m` to SE(3): `‖m − project(m)‖_F` (finite for every finite `m`, from
/// subnormal to 1e300 entries: no squares are formed unscaled).
pub fn distance(m: &Matrix4<f64>) -> f64 {
    let (r, _) = to_rp(m);
    let dr = so3::distance(&r);
    let last = m.row(3) - RowVector4::new(0.0, 0.0, 0.0, 1.0);
    so3::scaled_norm([dr, last[0], last[1], last[2], last[3]].iter())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn exp_log_round_trip_generic() {
        let v = Vector6::new(0.3, -1.2, 0.7, 1.0, 2.0, -3.0);
        let t = exp(&v);
        assert!((log(&t) - v).norm() < 1e-13);
    }

    #[test]
    fn adjoint_of_product_is_product_of_adjoints() {
        let a = exp(&Vector6::new(0.1, 0.2, 0.3, 0.4, 0.5, 0.6));
        let b = exp(&Vector6::new(-0.7, 0.2, 1.3, 0.1, -0.5, 2.6));
        assert!((adjoint(&(a * b)) - adjoint(&a) * adjoint(&b)).norm() < 1e-12);
        let v = Vector6::new(1.0, -2.0, 0.5, 3.0, 0.1, -1.0);
        assert!((adjoint(&a) * v - adjoint_apply(&a, &v)).norm() < 1e-14);
    }

    #[test]
    fn book_example_matrix_log6() {
        // T = [[1,0,0,0],[0,0,-1,0],[0,1,0,3],[0,0,0,1]]: rotation π/2 about x, log has
        // ω = (π/2, 0, 0), v = (0, 3π/4, 3π/4) (reference docstring example).
        let t = Matrix4::new(
            1.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 1.0, 0.0, 3.0, 0.0, 0.0, 0.0, 1.0,
        );
        let v = log(&t);
        let want = Vector6::new(PI / 2.0, 0.0, 0.0, 0.0, 3.0 * PI / 4.0, 3.0 * PI / 4.0);
        assert!((v - want).norm() < 1e-14);
    }

    #[test]
    fn bracket_matches_matrix_commutator() {
        let a = Vector6::new(0.3, -1.0, 2.0, 0.5, 0.25, -4.0);
        let b = Vector6::new(-1.5, 0.2, 0.7, 1.0, -2.0, 3.0);
        let comm = hat(&a) * hat(&b) - hat(&b) * hat(&a);
        assert!((hat(&bracket(&a, &b)) - comm).norm() < 1e-13);
        assert!((ad(&a) * b - bracket(&a, &b)).norm() < 1e-14);
    }
}
