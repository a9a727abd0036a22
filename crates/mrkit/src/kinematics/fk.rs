//! Forward kinematics by the product of exponentials (book section 4.1).
//!
//! Space form (eq. 4.14): `T(θ) = e^{[S_1]θ_1} ⋯ e^{[S_n]θ_n} M`.
//! Body form (eq. 4.16): `T(θ) = M e^{[B_1]θ_1} ⋯ e^{[B_n]θ_n}`, with `B_i = [Ad_{M⁻¹}] S_i`.
//!
//! The chain's factors are [`Se3::unit_screw_exp`] (its axes are unit by construction) composed
//! as [`Se3`] rotation–translation pairs; the raw forms on arbitrary screws use [`se3::exp`].

use nalgebra::{Matrix4, Vector6};

use crate::error::Result;
use crate::lie::{Se3, se3};
use crate::model::OpenChain;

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
    let mut t = Se3::identity();
    for (s, &th) in chain.screws_space().iter().zip(theta) {
        t = t.compose(&Se3::unit_screw_exp(s, th));
    }
    t.compose(&Se3::from_matrix(chain.home())).to_matrix()
}

/// `T_sb(θ)` of a chain by the body form (eq. 4.16); equal to [`fk_space`] up to rounding.
pub fn fk_body(chain: &OpenChain, theta: &[f64]) -> Result<Matrix4<f64>> {
    chain.check_joint_vector("theta", theta)?;
    let mut t = Se3::from_matrix(chain.home());
    for (b, &th) in chain.screws_body().iter().zip(theta) {
        t = t.compose(&Se3::unit_screw_exp(b, th));
    }
    Ok(t.to_matrix())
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
    let mut t = Se3::identity();
    for i in 0..n {
        t = t.compose(&Se3::unit_screw_exp(&chain.screws_space()[i], theta[i]));
        out[i] = t.compose(&Se3::from_matrix(&homes[i])).to_matrix();
    }
    out[n] = t.compose(&Se3::from_matrix(chain.home())).to_matrix();
    Ok(())
}
