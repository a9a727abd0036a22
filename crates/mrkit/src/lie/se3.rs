//! SE(3): homogeneous transforms and their Lie algebra se(3) (book sections 3.3.1 to 3.3.3).
//!
//! Twists and screw axes are 6-vectors (ω, v), as in the book. `exp` is book eq. 3.88
//! generalised to any (ω, v); `log` is the algorithm of section 3.3.3.2, exact near θ = 0 and π.

use nalgebra::{Matrix3, Matrix4, Matrix6, Vector3, Vector6};

use super::so3;
use crate::tol::TAYLOR_ANGLE_CUBIC;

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

/// The transform `[[R, p], [0, 1]]` (`RpToTrans`).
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

/// `T⁻¹ = [[Rᵀ, −Rᵀp], [0, 1]]` (book eq. 3.64, `TransInv`).
#[inline]
pub fn inverse(t: &Matrix4<f64>) -> Matrix4<f64> {
    let (r, p) = to_rp(t);
    let rt = r.transpose();
    from_rp(&rt, &(-(rt * p)))
}

/// `[Ad_T] = [[R, 0], [[p]R, R]]`, the 6×6 adjoint of T (book definition 3.20, `Adjoint`), so that
/// `V_a = [Ad_{T_ab}] V_b`.
#[inline]
pub fn adjoint(t: &Matrix4<f64>) -> Matrix6<f64> {
    let (r, p) = to_rp(t);
    let mut a = Matrix6::zeros();
    a.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    a.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
    a.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&(so3::hat(&p) * r));
    a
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

/// The Lie bracket `[V1, V2] = ad_{V1} V2` of two twists.
#[inline]
pub fn bracket(v1: &Vector6<f64>, v2: &Vector6<f64>) -> Vector6<f64> {
    let (w1, l1) = split(v1);
    let (w2, l2) = split(v2);
    join(&w1.cross(&w2), &(w1.cross(&l2) + l1.cross(&w2)))
}

/// `exp([V])` for a twist V = (ω, v) (book eq. 3.88, `MatrixExp6`):
/// `R = exp([ω])`, `p = (I + b[ω] + c[ω]²) v` with θ = ‖ω‖, b = (1 − cos θ)/θ²,
/// c = (θ − sin θ)/θ³. For ω = 0 this is the pure translation by v.
pub fn exp(v: &Vector6<f64>) -> Matrix4<f64> {
    let (w, lin) = split(v);
    let theta = w.norm();
    let (a, b) = so3::rodrigues_coefficients(theta);
    let c = if theta < TAYLOR_ANGLE_CUBIC {
        let t2 = theta * theta;
        1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0
    } else {
        (theta - theta.sin()) / (theta * theta * theta)
    };
    let k = so3::hat(&w);
    let k2 = k * k;
    let r = Matrix3::identity() + k * a + k2 * b;
    let p = lin + k * lin * b + k2 * lin * c;
    from_rp(&r, &p)
}

/// `log(T)`: the twist V = (ωθ, vθ) with θ ∈ [0, π] and exp([V]) = T (section 3.3.3.2,
/// `MatrixLog6`). `v = G⁻¹(ω) p` with `G⁻¹ = I − ½[ω] + d [ω]²`,
/// `d = (1 − (θ/2) cot(θ/2))/θ²` (series 1/12 + θ²/720 + θ⁴/30240 for small θ).
pub fn log(t: &Matrix4<f64>) -> Vector6<f64> {
    let (r, p) = to_rp(t);
    let w = so3::log(&r);
    let theta = w.norm();
    let d = if theta < TAYLOR_ANGLE_CUBIC {
        let t2 = theta * theta;
        1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0
    } else {
        let half = 0.5 * theta;
        (1.0 - half * half.cos() / half.sin()) / (theta * theta)
    };
    let k = so3::hat(&w);
    let lin = p - k * p * 0.5 + k * (k * p) * d;
    join(&w, &lin)
}

/// Distance to SE(3) in the reference's sense: `‖[[RᵀR, 0], [last row]] − I‖_F` when det R > 0,
/// +∞ otherwise (`DistanceToSE3`).
pub fn distance(t: &Matrix4<f64>) -> f64 {
    let r = t.fixed_view::<3, 3>(0, 0).into_owned();
    if r.determinant() <= 0.0 {
        return f64::INFINITY;
    }
    let mut m = Matrix4::zeros();
    m.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(r.transpose() * r));
    for j in 0..4 {
        m[(3, j)] = t[(3, j)];
    }
    (m - Matrix4::identity()).norm()
}

/// Whether T is within `tol` of SE(3) in the sense of [`distance`].
pub fn is_member(t: &Matrix4<f64>, tol: f64) -> bool {
    distance(t) < tol
}

/// The transform nearest to `m`: its rotation block projected onto SO(3) ([`so3::project`]),
/// its translation kept, its last row set to (0, 0, 0, 1) (`ProjectToSE3`).
pub fn project(m: &Matrix4<f64>) -> Matrix4<f64> {
    let (r, p) = to_rp(m);
    from_rp(&so3::project(&r), &p)
}

#[cfg(test)]
mod tests {
    use super::*;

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
    }
}
