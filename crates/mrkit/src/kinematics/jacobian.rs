//! Jacobians of open chains (book section 5.1).
//!
//! Space Jacobian (eq. 5.11): `J_s1 = S_1`, `J_si = [Ad_{e^{[S_1]θ_1} ⋯ e^{[S_{i−1}]θ_{i−1}}}] S_i`.
//! Body Jacobian (eq. 5.18): `J_bn = B_n`, `J_bi = [Ad_{e^{−[B_n]θ_n} ⋯ e^{−[B_{i+1}]θ_{i+1}}}] B_i`.
//! They are related by `J_s = [Ad_{T_sb}] J_b` (eq. 5.22). Each is one pass over the joints with
//! no allocation: the caller provides the n output columns.

use nalgebra::{Matrix4, Vector3, Vector6};

use crate::error::{MrError, Result};
use crate::lie::{Se3, se3};
use crate::model::OpenChain;

fn check_out(n: usize, len: usize) -> Result<()> {
    if len != n {
        return Err(MrError::shape(
            "out",
            format!("{n} Jacobian columns"),
            format!("{len}"),
        ));
    }
    Ok(())
}

/// Space Jacobian on raw screw axes (general `se3::exp`, any pitch or norm), eq. 5.11.
/// `out[i]` receives column i; all three slices have length n (the caller checks).
pub fn jacobian_space_raw(screws: &[Vector6<f64>], theta: &[f64], out: &mut [Vector6<f64>]) {
    let mut t = Se3::identity();
    for i in 0..screws.len() {
        out[i] = t.act(&screws[i]);
        t = t.compose(&Se3::exp(&(screws[i] * theta[i])));
    }
}

/// Body Jacobian on raw screw axes, eq. 5.18.
pub fn jacobian_body_raw(screws: &[Vector6<f64>], theta: &[f64], out: &mut [Vector6<f64>]) {
    let mut t = Se3::identity();
    for i in (0..screws.len()).rev() {
        out[i] = t.act(&screws[i]);
        t = t.compose(&Se3::exp(&(screws[i] * (-theta[i]))));
    }
}

/// Space Jacobian `J_s(θ)` of a chain into `out` (n columns), and `T_sb(θ)` as a by-product of
/// the same pass (eq. 5.11 and 4.14).
pub fn jacobian_space_fk(
    chain: &OpenChain,
    theta: &[f64],
    out: &mut [Vector6<f64>],
) -> Matrix4<f64> {
    let mut t = Se3::identity();
    for (i, s) in chain.screws_space().iter().enumerate() {
        out[i] = if i == 0 { *s } else { t.act(s) };
        t = t.compose(&Se3::unit_screw_exp(s, theta[i]));
    }
    t.compose(&Se3::from_matrix(chain.home())).to_matrix()
}

/// Space Jacobian `J_s(θ)` (6 × n, columns in `out`), eq. 5.11.
pub fn jacobian_space(chain: &OpenChain, theta: &[f64], out: &mut [Vector6<f64>]) -> Result<()> {
    chain.check_joint_vector("theta", theta)?;
    check_out(chain.dof(), out.len())?;
    jacobian_space_fk(chain, theta, out);
    Ok(())
}

/// Body Jacobian `J_b(θ)` (6 × n, columns in `out`), eq. 5.18.
pub fn jacobian_body(chain: &OpenChain, theta: &[f64], out: &mut [Vector6<f64>]) -> Result<()> {
    chain.check_joint_vector("theta", theta)?;
    check_out(chain.dof(), out.len())?;
    let mut t = Se3::identity();
    let n = chain.dof();
    for i in (0..n).rev() {
        let b = &chain.screws_body()[i];
        out[i] = if i + 1 == n { *b } else { t.act(b) };
        t = t.compose(&Se3::unit_screw_exp(b, -theta[i]));
    }
    Ok(())
}

/// Column of the geometric position Jacobian from a space-Jacobian column and the end-effector
/// position p: the velocity of the origin of {b} in {s} is `ṗ = v_s + ω_s × p` (the linear
/// velocity of the body point currently at p, section 5.1.1), so the column is `v_i + ω_i × p`.
/// Equivalently `J_p = R_sb J_bv`, the body-Jacobian linear rows rotated into {s}.
#[inline]
pub fn position_column(js_col: &Vector6<f64>, p: &Vector3<f64>) -> Vector3<f64> {
    let (w, v) = se3::split(js_col);
    v + w.cross(p)
}

/// Geometric (analytic) Jacobian of the end-effector position: `ṗ_sb = J_p(θ) θ̇` (3 × n, columns
/// in `out`), with `p_sb` the origin of {b} in {s}. Uses `scratch` (n columns) for `J_s`.
pub fn jacobian_position(
    chain: &OpenChain,
    theta: &[f64],
    scratch: &mut [Vector6<f64>],
    out: &mut [Vector3<f64>],
) -> Result<Matrix4<f64>> {
    chain.check_joint_vector("theta", theta)?;
    check_out(chain.dof(), out.len())?;
    check_out(chain.dof(), scratch.len())?;
    let t = jacobian_space_fk(chain, theta, scratch);
    let p = Vector3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)]);
    for (o, c) in out.iter_mut().zip(scratch.iter()) {
        *o = position_column(c, &p);
    }
    Ok(t)
}
