//! The terms of the equations of motion (book sections 8.1.3, 8.2-8.4, 8.6):
//! `τ = M(θ) θ̈ + c(θ, θ̇) + g(θ) + Jᵀ(θ) F_tip` with `c = C(θ, θ̇) θ̇ = θ̇ᵀ Γ(θ) θ̇`.
//!
//! g, c and Jᵀ F_tip are RNEA with the other inputs zeroed (as in the reference). Γ is computed
//! from the analytic derivatives of M (not from RNEA), so `c = θ̇ᵀ Γ θ̇` is a genuine check of
//! two algorithms against each other. Energies are sums over the links.

use nalgebra::{DMatrix, Matrix6, Vector3, Vector6};

use super::crba::crba_unchecked;
use super::rnea::rnea_unchecked;
use super::{Workspace, check_call};
use crate::error::{MrError, Result};
use crate::lie::Se3;
use crate::lie::se3::bracket;
use crate::model::LinkInertias;
use crate::spatial::inertia;

/// g(θ): the joint torques that hold the robot against gravity `g` (RNEA with θ̇ = θ̈ = 0).
pub fn gravity_forces(
    li: &LinkInertias,
    ws: &mut Workspace,
    theta: &[f64],
    g: &Vector3<f64>,
    out: &mut [f64],
) -> Result<()> {
    check_call(li, ws, &[("theta", theta), ("out", out)])?;
    ws.link_transforms(li, theta);
    zero_tmp(ws);
    let z = std::mem::take(&mut ws.tmp);
    rnea_unchecked(li, ws, &z, &z, g, None, out);
    ws.tmp = z;
    Ok(())
}

fn zero_tmp(ws: &mut Workspace) {
    ws.tmp.iter_mut().for_each(|x| *x = 0.0);
}

/// c(θ, θ̇): the Coriolis and centripetal torques (RNEA with θ̈ = 0, g = 0, F_tip = 0).
pub fn velocity_forces(
    li: &LinkInertias,
    ws: &mut Workspace,
    theta: &[f64],
    dtheta: &[f64],
    out: &mut [f64],
) -> Result<()> {
    check_call(
        li,
        ws,
        &[("theta", theta), ("dtheta", dtheta), ("out", out)],
    )?;
    ws.link_transforms(li, theta);
    zero_tmp(ws);
    let z = std::mem::take(&mut ws.tmp);
    rnea_unchecked(li, ws, dtheta, &z, &Vector3::zeros(), None, out);
    ws.tmp = z;
    Ok(())
}

/// Jᵀ(θ) F_tip: the joint torques that make the end-effector apply the wrench `f_tip`
/// (expressed in the end-effector frame {n+1}) to the environment.
pub fn end_effector_forces(
    li: &LinkInertias,
    ws: &mut Workspace,
    theta: &[f64],
    f_tip: &Vector6<f64>,
    out: &mut [f64],
) -> Result<()> {
    check_call(li, ws, &[("theta", theta), ("out", out)])?;
    if f_tip.iter().any(|x| !x.is_finite()) {
        return Err(MrError::non_finite("f_tip"));
    }
    ws.link_transforms(li, theta);
    zero_tmp(ws);
    let z = std::mem::take(&mut ws.tmp);
    rnea_unchecked(li, ws, &z, &z, &Vector3::zeros(), Some(f_tip), out);
    ws.tmp = z;
    Ok(())
}

/// The body Jacobian of the end-effector frame {n+1} of the mass-property frames
/// (`M_{0,n+1} = M_{01} ⋯ M_{n,n+1}`), 6 × n, column j = `[Ad_{T_{n+1,j}}] A_j`. This is the J
/// of `Jᵀ F_tip` in the dynamics (F_tip in {n+1}).
pub fn tip_jacobian(li: &LinkInertias, ws: &mut Workspace, theta: &[f64]) -> Result<DMatrix<f64>> {
    check_call(li, ws, &[("theta", theta)])?;
    ws.link_transforms(li, theta);
    let n = ws.dof();
    let mut j = DMatrix::zeros(6, n);
    let mut acc = ws.xf[n];
    for k in (0..n).rev() {
        j.set_column(k, &acc.act(&li.a_list[k]));
        acc = acc.compose(&ws.xf[k]);
    }
    Ok(j)
}

/// Link frames T_{0,i}(θ) (the mass-property frames {i} in the base frame), after
/// `link_transforms`.
fn link_poses(ws: &Workspace, out: &mut Vec<Se3>) {
    let n = ws.dof();
    out.clear();
    let mut acc = Se3::identity();
    for i in 0..n {
        acc = acc.compose(&ws.xf[i].inverse());
        out.push(acc);
    }
}

/// Kinetic energy `K = ½ Σ_i V_iᵀ G_i V_i` (eq. 8.43 summed over the links; equals ½ θ̇ᵀ M θ̇).
pub fn kinetic_energy(
    li: &LinkInertias,
    ws: &mut Workspace,
    theta: &[f64],
    dtheta: &[f64],
) -> Result<f64> {
    check_call(li, ws, &[("theta", theta), ("dtheta", dtheta)])?;
    ws.link_transforms(li, theta);
    let n = ws.dof();
    let mut v = Vector6::zeros();
    let mut k = 0.0;
    // Indexes several per-joint arrays in step; clearer than a zip of iterators.
    #[allow(clippy::needless_range_loop)]
    for i in 0..n {
        v = ws.xf[i].act(&v) + li.a_list[i] * dtheta[i];
        k += 0.5 * v.dot(&(li.g_list[i] * v));
    }
    Ok(k)
}

/// Potential energy `P = −Σ_i m_i gᵀ r_i(θ)` with r_i the centre of mass of link i in the base
/// frame (zero at the base origin); `∂P/∂θ = g(θ)`.
pub fn potential_energy(
    li: &LinkInertias,
    ws: &mut Workspace,
    theta: &[f64],
    g: &Vector3<f64>,
) -> Result<f64> {
    check_call(li, ws, &[("theta", theta)])?;
    ws.link_transforms(li, theta);
    let mut poses = Vec::with_capacity(ws.dof());
    link_poses(ws, &mut poses);
    let mut p = 0.0;
    for (t, gi) in poses.iter().zip(&li.g_list) {
        let (m, c, _) = inertia::decompose(gi);
        p -= m * g.dot(&(t.r * c + t.p));
    }
    Ok(p)
}

/// ∂M/∂θ_l for every l: `dm[(l * n + j) * n + k] = ∂M_jk/∂θ_l`.
///
/// With the joint screws in the base frame S_j(θ) = [Ad_{T_{0,j}}] A_j and the composite
/// inertias in the base frame G^c_m = Σ_{i ≥ m} [Ad_{T_{i,0}}]ᵀ G_i [Ad_{T_{i,0}}],
/// `M_jk = S_jᵀ G^c_{max(j,k)} S_k`, `∂S_j/∂θ_l = [ad_{S_l}] S_j` for l < j and
/// `∂G^c_m/∂θ_l = −[ad_{S_l}]ᵀ G^c_p − G^c_p [ad_{S_l}]`, p = max(m, l).
fn mass_matrix_derivatives(li: &LinkInertias, ws: &mut Workspace, theta: &[f64]) -> Vec<f64> {
    ws.link_transforms(li, theta);
    let n = ws.dof();
    let mut poses = Vec::with_capacity(n);
    link_poses(ws, &mut poses);
    let s: Vec<Vector6<f64>> = (0..n).map(|j| poses[j].act(&li.a_list[j])).collect();
    let mut gc = vec![Matrix6::zeros(); n + 1];
    for i in (0..n).rev() {
        gc[i] = gc[i + 1] + poses[i].inverse().congruence(&li.g_list[i]);
    }
    let mut dm = vec![0.0; n * n * n];
    for l in 0..n {
        // ad_{S_l} S_j for every j
        let ads: Vec<Vector6<f64>> = (0..n).map(|j| bracket(&s[l], &s[j])).collect();
        for j in 0..n {
            for k in j..n {
                let m = j.max(k);
                let p = m.max(l);
                let mut d = 0.0;
                if l < j {
                    d += ads[j].dot(&(gc[m] * s[k]));
                }
                if l < k {
                    d += s[j].dot(&(gc[m] * ads[k]));
                }
                d -= ads[j].dot(&(gc[p] * s[k])) + s[j].dot(&(gc[p] * ads[k]));
                dm[(l * n + j) * n + k] = d;
                dm[(l * n + k) * n + j] = d;
            }
        }
    }
    dm
}

/// The Christoffel symbols of the first kind Γ(θ) (book eq. 8.11): n × n × n row-major,
/// `Γ_ijk = ½ (∂M_ij/∂θ_k + ∂M_ik/∂θ_j − ∂M_jk/∂θ_i)`, so that `c_i = Σ_jk Γ_ijk θ̇_j θ̇_k`.
pub fn christoffel(
    li: &LinkInertias,
    ws: &mut Workspace,
    theta: &[f64],
    out: &mut [f64],
) -> Result<()> {
    check_call(li, ws, &[("theta", theta)])?;
    let n = ws.dof();
    if out.len() != n * n * n {
        return Err(MrError::shape(
            "out",
            format!("{} entries", n * n * n),
            format!("{}", out.len()),
        ));
    }
    let dm = mass_matrix_derivatives(li, ws, theta);
    let at = |l: usize, j: usize, k: usize| dm[(l * n + j) * n + k];
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                out[(i * n + j) * n + k] = 0.5 * (at(k, i, j) + at(j, i, k) - at(i, j, k));
            }
        }
    }
    Ok(())
}

/// The Coriolis matrix C(θ, θ̇) (book eq. 8.12): `C_ij = Σ_k Γ_ijk θ̇_k`, so that
/// `c = C θ̇` and `Ṁ − 2C` is skew-symmetric. n × n row-major.
pub fn coriolis_matrix(
    li: &LinkInertias,
    ws: &mut Workspace,
    theta: &[f64],
    dtheta: &[f64],
    out: &mut [f64],
) -> Result<()> {
    check_call(li, ws, &[("theta", theta), ("dtheta", dtheta)])?;
    let n = ws.dof();
    if out.len() != n * n {
        return Err(MrError::shape(
            "out",
            format!("{} entries", n * n),
            format!("{}", out.len()),
        ));
    }
    let mut gam = vec![0.0; n * n * n];
    christoffel(li, ws, theta, &mut gam)?;
    for i in 0..n {
        for j in 0..n {
            out[i * n + j] = (0..n).map(|k| gam[(i * n + j) * n + k] * dtheta[k]).sum();
        }
    }
    Ok(())
}

/// The end-effector (task-space) mass matrix Λ(θ) = J⁻ᵀ M J⁻¹ (book eq. 8.90), 6 × 6, with J
/// the body Jacobian of the end-effector frame {n+1} (so Λ maps end-effector accelerations
/// (ω̇, v̇) in {n+1} to wrenches (m, f) in {n+1}). Where J is not square or not invertible the
/// Moore-Penrose pseudo-inverse J⁺ (SVD, singular values below 1e-12 σ_max dropped) is used:
/// Λ = J⁺ᵀ M J⁺.
pub fn task_mass_matrix(li: &LinkInertias, ws: &mut Workspace, theta: &[f64]) -> Result<[f64; 36]> {
    let j = tip_jacobian(li, ws, theta)?;
    let n = ws.dof();
    if n == 0 {
        // J⁺ of a 6 × 0 Jacobian is 0 × 6, so Λ = 0 (nalgebra refuses the SVD of an empty
        // matrix with a panic).
        return Ok([0.0; 36]);
    }
    let mut m = vec![0.0; n * n];
    crba_unchecked(li, ws, &mut m);
    let m = DMatrix::from_row_slice(n, n, &m);
    let jp = crate::linalg::pinv(&j, 1e-12, "task_mass_matrix")?;
    // A mass matrix that overflowed (joint values near 1e150 and beyond) is refused rather
    // than turned into a NaN Λ.
    crate::linalg::ensure_finite("task_mass_matrix", m.iter())?;
    let lam = jp.transpose() * m * &jp;
    let mut out = [0.0; 36];
    for r in 0..6 {
        for c in 0..6 {
            out[r * 6 + c] = 0.5 * (lam[(r, c)] + lam[(c, r)]);
        }
    }
    Ok(out)
}
