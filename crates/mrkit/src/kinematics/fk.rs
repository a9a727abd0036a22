//! Forward kinematics by the product of exponentials (book section 4.1).
//!
//! Space form (eq. 4.14): `T(θ) = e^{[S_1]θ_1} ⋯ e^{[S_n]θ_n} M`.
//! Body form (eq. 4.16): `T(θ) = M e^{[B_1]θ_1} ⋯ e^{[B_n]θ_n}`, with `B_i = [Ad_{M⁻¹}] S_i`.

use nalgebra::{Matrix3, Matrix4, Vector3, Vector6};

use crate::error::Result;
use crate::lie::se3;
use crate::model::OpenChain;

/// `e^{[S]θ}` as a rotation/translation pair, for a screw axis with ‖ω‖ = 1 (revolute or
/// helical) or ω = 0 (prismatic). Book eqs. 3.51 and 3.88, expanded for a unit ω so that no
/// 3×3 product is formed:
/// `R = cos θ I + sin θ [ω] + (1 − cos θ) ω ωᵀ` (since `[ω]² = ω ωᵀ − I`), and
/// `p = (Iθ + (1 − cos θ)[ω] + (θ − sin θ)[ω]²) v = θ v + (1 − cos θ)(ω × v)
///      + (θ − sin θ)(ω (ω·v) − v)`; for ω = 0, `R = I`, `p = vθ`.
/// One sine and one cosine, no division: the hot path of every chain algorithm.
#[inline(always)]
pub fn screw_exp_rp(s: &Vector6<f64>, theta: f64) -> (Matrix3<f64>, Vector3<f64>) {
    let (wx, wy, wz) = (s[0], s[1], s[2]);
    let v = Vector3::new(s[3], s[4], s[5]);
    if wx == 0.0 && wy == 0.0 && wz == 0.0 {
        return (Matrix3::identity(), v * theta);
    }
    let (st, ct) = theta.sin_cos();
    let c1 = 1.0 - ct;
    let (xy, xz, yz) = (c1 * wx * wy, c1 * wx * wz, c1 * wy * wz);
    #[rustfmt::skip]
    let r = Matrix3::new(
        ct + c1 * wx * wx, xy - st * wz,      xz + st * wy,
        xy + st * wz,      ct + c1 * wy * wy, yz - st * wx,
        xz - st * wy,      yz + st * wx,      ct + c1 * wz * wz,
    );
    let w = Vector3::new(wx, wy, wz);
    let wv = w.cross(&v);
    let h = w.dot(&v);
    let p = v * theta + wv * c1 + (w * h - v) * (theta - st);
    (r, p)
}

/// `e^{[S]θ}` as a 4×4 matrix (see [`screw_exp_rp`]).
#[inline]
pub fn screw_exp(s: &Vector6<f64>, theta: f64) -> Matrix4<f64> {
    let (r, p) = screw_exp_rp(s, theta);
    se3::from_rp(&r, &p)
}

/// `(R₁, p₁)(R₂, p₂) = (R₁R₂, R₁p₂ + p₁)`, in place on the left factor.
#[inline(always)]
pub(crate) fn compose_rp(
    r: &mut Matrix3<f64>,
    p: &mut Vector3<f64>,
    r2: &Matrix3<f64>,
    p2: &Vector3<f64>,
) {
    *p += *r * p2;
    *r *= r2;
}

/// `(R, p) M` as a 4×4 matrix.
#[inline(always)]
pub(crate) fn rp_times(r: &Matrix3<f64>, p: &Vector3<f64>, m: &Matrix4<f64>) -> Matrix4<f64> {
    let rm = m.fixed_view::<3, 3>(0, 0);
    let pm = Vector3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]);
    se3::from_rp(&(r * rm), &(r * pm + p))
}

/// `[Ad_(R,p)] V = (Rω, Rv + p × Rω)`.
#[inline(always)]
pub(crate) fn adjoint_apply_rp(
    r: &Matrix3<f64>,
    p: &Vector3<f64>,
    s: &Vector6<f64>,
) -> Vector6<f64> {
    let rw = r * Vector3::new(s[0], s[1], s[2]);
    let rv = r * Vector3::new(s[3], s[4], s[5]);
    se3::join(&rw, &(rv + p.cross(&rw)))
}

/// `[Ad_T] V` without forming the 6×6 adjoint: `(Rω, Rv + p × Rω)` (book definition 3.20).
#[inline]
pub fn adjoint_apply(t: &Matrix4<f64>, s: &Vector6<f64>) -> Vector6<f64> {
    let r = t.fixed_view::<3, 3>(0, 0);
    let p = Vector3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)]);
    let rw = r * Vector3::new(s[0], s[1], s[2]);
    let rv = r * Vector3::new(s[3], s[4], s[5]);
    se3::join(&rw, &(rv + p.cross(&rw)))
}

/// Space-form FK on raw screw axes of any length and pitch (general `se3::exp`), eq. 4.14.
/// `screws` and `theta` must have equal lengths (the caller checks).
pub fn fk_space_raw(m: &Matrix4<f64>, screws: &[Vector6<f64>], theta: &[f64]) -> Matrix4<f64> {
    let mut t = Matrix4::identity();
    for (s, &th) in screws.iter().zip(theta) {
        t *= se3::exp(&(s * th));
    }
    t * m
}

/// Body-form FK on raw screw axes (general `se3::exp`), eq. 4.16.
pub fn fk_body_raw(m: &Matrix4<f64>, screws: &[Vector6<f64>], theta: &[f64]) -> Matrix4<f64> {
    let mut t = *m;
    for (b, &th) in screws.iter().zip(theta) {
        t *= se3::exp(&(b * th));
    }
    t
}

/// `T_sb(θ)` of a chain by the space form (eq. 4.14). Errors if θ has the wrong length or
/// non-finite entries.
pub fn fk_space(chain: &OpenChain, theta: &[f64]) -> Result<Matrix4<f64>> {
    chain.check_joint_vector("theta", theta)?;
    Ok(fk_space_unchecked(chain, theta))
}

/// [`fk_space`] without the argument check (θ must have length n).
#[inline]
pub fn fk_space_unchecked(chain: &OpenChain, theta: &[f64]) -> Matrix4<f64> {
    let mut r = Matrix3::identity();
    let mut p = Vector3::zeros();
    for (s, &th) in chain.screws_space().iter().zip(theta) {
        let (re, pe) = screw_exp_rp(s, th);
        compose_rp(&mut r, &mut p, &re, &pe);
    }
    rp_times(&r, &p, chain.home())
}

/// `T_sb(θ)` of a chain by the body form (eq. 4.16); equal to [`fk_space`] up to rounding.
pub fn fk_body(chain: &OpenChain, theta: &[f64]) -> Result<Matrix4<f64>> {
    chain.check_joint_vector("theta", theta)?;
    let (mut r, mut p) = se3::to_rp(chain.home());
    for (b, &th) in chain.screws_body().iter().zip(theta) {
        let (re, pe) = screw_exp_rp(b, th);
        compose_rp(&mut r, &mut p, &re, &pe);
    }
    Ok(se3::from_rp(&r, &p))
}

/// The poses in {s} of the n link frames and of the end-effector frame: `out[i]` for
/// i = 0..n−1 is frame {i+1} of link i+1, `out[n]` is `T_sb`.
///
/// Link frame {i} moves with link i: `T_{s,i}(θ) = e^{[S_1]θ_1} ⋯ e^{[S_i]θ_i} M_{0,i}` (eq. 4.14
/// applied to an intermediate frame). Its home pose `M_{0,i}` is the centre-of-mass frame of the
/// reference's `Mlist` when the chain has mass properties, and otherwise the joint frame of
/// [`OpenChain::joint_home_frames`] (aligned with {s}, origin on joint axis i).
pub fn link_frames(chain: &OpenChain, theta: &[f64], out: &mut [Matrix4<f64>]) -> Result<()> {
    chain.check_joint_vector("theta", theta)?;
    let n = chain.dof();
    if out.len() != n + 1 {
        return Err(crate::MrError::shape(
            "out",
            format!("{} frames", n + 1),
            format!("{}", out.len()),
        ));
    }
    let homes = chain.link_home_frames();
    let mut r = Matrix3::identity();
    let mut p = Vector3::zeros();
    for i in 0..n {
        let (re, pe) = screw_exp_rp(&chain.screws_space()[i], theta[i]);
        compose_rp(&mut r, &mut p, &re, &pe);
        out[i] = rp_times(&r, &p, &homes[i]);
    }
    out[n] = rp_times(&r, &p, chain.home());
    Ok(())
}
