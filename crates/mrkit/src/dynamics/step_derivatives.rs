//! Derivatives of one integration step of the forward dynamics (issue 20): for the state
//! `x = (θ, θ̇)` and the torque τ held over the step, `x⁺ = Φ(x, τ)` and its Jacobians
//! `∂x⁺/∂x` (2n × 2n) and `∂x⁺/∂τ` (2n × n), for the integrators of [`super::integrate`],
//! by the chain rule through the stages with the forward-dynamics derivatives of
//! [`super::derivatives`] (the linearisation that trajectory optimisation and MPC need).
//!
//! With `f(x, τ) = (θ̇, FD(θ, θ̇, τ))`, `F = ∂f/∂x = [[0, I], [∂FD/∂θ, ∂FD/∂θ̇]]` and
//! `B = ∂f/∂τ = [[0], [M⁻¹]]`:
//!
//! - explicit Euler, `x⁺ = x + h f(x)`: `∂x⁺/∂x = I + hF`, `∂x⁺/∂τ = hB`;
//! - semi-implicit Euler, `θ̇⁺ = θ̇ + h θ̈`, `θ⁺ = θ + h θ̇⁺`: `∂θ̇⁺/∂(θ, θ̇, τ) = (h ∂FD/∂θ,
//!   I + h ∂FD/∂θ̇, h M⁻¹)` and `∂θ⁺/∂· = (I, 0, 0) + h ∂θ̇⁺/∂·`;
//! - RK4, stages `x₁ = x`, `x₂ = x + h/2 k₁`, `x₃ = x + h/2 k₂`, `x₄ = x + h k₃`,
//!   `kᵢ = f(xᵢ)`, `x⁺ = x + h/6 (k₁ + 2k₂ + 2k₃ + k₄)`: `∂kᵢ = Fᵢ ∂xᵢ (+ Bᵢ for τ)`,
//!   `∂x₂ = (I or 0) + h/2 ∂k₁`, and so on.
//!
//! `substeps` steps of `h = dt / substeps` (as [`super::integrate::simulate`]) compose:
//! `A ← Aₛ A`, `B ← Aₛ B + Bₛ`.
use nalgebra::{DMatrix, DVector, Vector3, Vector6};

use super::derivatives::aba_derivatives_acc;
use super::integrate::Integrator;
use super::{Workspace, check_call};
use crate::error::{MrError, Result};
use crate::model::LinkInertias;

/// `f(x, τ)`, `F = ∂f/∂x` and `B = ∂f/∂τ` at the state `x = (θ, θ̇)`.
struct Flow<'a> {
    li: &'a LinkInertias,
    tau: &'a [f64],
    g: &'a Vector3<f64>,
    f_tip: Option<&'a Vector6<f64>>,
    n: usize,
    dq: Vec<f64>,
    dv: Vec<f64>,
    minv: Vec<f64>,
    acc: Vec<f64>,
}

impl Flow<'_> {
    fn eval(
        &mut self,
        ws: &mut Workspace,
        x: &DVector<f64>,
    ) -> Result<(DVector<f64>, DMatrix<f64>, DMatrix<f64>)> {
        let n = self.n;
        let (th, dth) = x.as_slice().split_at(n);
        aba_derivatives_acc(
            self.li,
            ws,
            th,
            dth,
            self.tau,
            self.g,
            self.f_tip,
            &mut self.acc,
            &mut self.dq,
            &mut self.dv,
            &mut self.minv,
        )?;
        let mut f = DVector::zeros(2 * n);
        let mut fx = DMatrix::zeros(2 * n, 2 * n);
        let mut fu = DMatrix::zeros(2 * n, n);
        for i in 0..n {
            f[i] = dth[i];
            f[n + i] = self.acc[i];
            fx[(i, n + i)] = 1.0;
            for j in 0..n {
                fx[(n + i, j)] = self.dq[i * n + j];
                fx[(n + i, n + j)] = self.dv[i * n + j];
                fu[(n + i, j)] = self.minv[i * n + j];
            }
        }
        Ok((f, fx, fu))
    }
}

/// One step of size `h`: `(x⁺, ∂x⁺/∂x, ∂x⁺/∂τ)`.
fn one_step(
    flow: &mut Flow<'_>,
    ws: &mut Workspace,
    method: Integrator,
    x: &DVector<f64>,
    h: f64,
) -> Result<(DVector<f64>, DMatrix<f64>, DMatrix<f64>)> {
    let n = flow.n;
    let eye = DMatrix::<f64>::identity(2 * n, 2 * n);
    let (f1, fx1, fu1) = flow.eval(ws, x)?;
    match method {
        Integrator::Euler => Ok((x + &f1 * h, &eye + &fx1 * h, fu1 * h)),
        Integrator::SemiImplicitEuler => {
            let mut xn = x.clone();
            let mut ax = eye.clone();
            let mut au = DMatrix::zeros(2 * n, n);
            // Velocity rows first, then the position rows use them.
            for i in 0..n {
                xn[n + i] = x[n + i] + h * f1[n + i];
                for c in 0..2 * n {
                    ax[(n + i, c)] += h * fx1[(n + i, c)];
                }
                for c in 0..n {
                    au[(n + i, c)] = h * fu1[(n + i, c)];
                }
            }
            for i in 0..n {
                xn[i] = x[i] + h * xn[n + i];
                for c in 0..2 * n {
                    ax[(i, c)] += h * ax[(n + i, c)];
                }
                for c in 0..n {
                    au[(i, c)] = h * au[(n + i, c)];
                }
            }
            Ok((xn, ax, au))
        }
        Integrator::Rk4 => {
            // ∂k_i/∂x and ∂k_i/∂τ of each stage, with the stage states' derivatives.
            let (dk1x, dk1u) = (fx1.clone(), fu1.clone());
            let x2 = x + &f1 * (0.5 * h);
            let (f2, fx2, fu2) = flow.eval(ws, &x2)?;
            let dk2x = &fx2 * (&eye + &dk1x * (0.5 * h));
            let dk2u = &fx2 * (&dk1u * (0.5 * h)) + &fu2;
            let x3 = x + &f2 * (0.5 * h);
            let (f3, fx3, fu3) = flow.eval(ws, &x3)?;
            let dk3x = &fx3 * (&eye + &dk2x * (0.5 * h));
            let dk3u = &fx3 * (&dk2u * (0.5 * h)) + &fu3;
            let x4 = x + &f3 * h;
            let (f4, fx4, fu4) = flow.eval(ws, &x4)?;
            let dk4x = &fx4 * (&eye + &dk3x * h);
            let dk4u = &fx4 * (&dk3u * h) + &fu4;
            let s = h / 6.0;
            // The same sums, in the same order, as `integrate::step`.
            let mut xn = x.clone();
            for i in 0..2 * n {
                xn[i] += s * (f1[i] + 2.0 * f2[i] + 2.0 * f3[i] + f4[i]);
            }
            let ax = &eye + (dk1x + &dk2x * 2.0 + &dk3x * 2.0 + dk4x) * s;
            let au = (dk1u + &dk2u * 2.0 + &dk3u * 2.0 + dk4u) * s;
            Ok((xn, ax, au))
        }
    }
}

/// The state after one control interval `dt` (split into `substeps` steps, τ held) and its
/// Jacobians, row-major: `x_next` (2n), `dx_dx` (2n × 2n, entry (i, j) = ∂x⁺_i/∂x_j),
/// `dx_dtau` (2n × n), with `x = (θ, θ̇)` (module documentation).
///
/// Errors: sizes or non-finite inputs, `dt` not positive and finite, `substeps` 0, a mass
/// matrix that cannot be factored, a state that becomes non-finite.
#[allow(clippy::too_many_arguments)]
pub fn step_derivatives(
    li: &LinkInertias,
    ws: &mut Workspace,
    method: Integrator,
    theta: &[f64],
    dtheta: &[f64],
    tau: &[f64],
    g: &Vector3<f64>,
    f_tip: Option<&Vector6<f64>>,
    dt: f64,
    substeps: usize,
    x_next: &mut [f64],
    dx_dx: &mut [f64],
    dx_dtau: &mut [f64],
) -> Result<()> {
    check_call(
        li,
        ws,
        &[("theta", theta), ("dtheta", dtheta), ("tau", tau)],
    )?;
    let n = ws.dof();
    if !dt.is_finite() || dt <= 0.0 {
        return Err(MrError::invalid(
            "dt",
            format!("expected a positive time step, got {dt}"),
        ));
    }
    if substeps == 0 {
        return Err(MrError::invalid("substeps", "expected at least one step"));
    }
    super::integrate::check_work(1, substeps, "substeps")?;
    for (name, out, len) in [
        ("x_next", &*x_next, 2 * n),
        ("dx_dx", &*dx_dx, 4 * n * n),
        ("dx_dtau", &*dx_dtau, 2 * n * n),
    ] {
        if out.len() != len {
            return Err(MrError::shape(
                name,
                format!("{len} entries"),
                format!("{}", out.len()),
            ));
        }
    }
    let mut flow = Flow {
        li,
        tau,
        g,
        f_tip,
        n,
        dq: vec![0.0; n * n],
        dv: vec![0.0; n * n],
        minv: vec![0.0; n * n],
        acc: vec![0.0; n],
    };
    let mut x = DVector::from_iterator(2 * n, theta.iter().chain(dtheta).copied());
    let mut ax = DMatrix::<f64>::identity(2 * n, 2 * n);
    let mut au = DMatrix::<f64>::zeros(2 * n, n);
    let h = dt / substeps as f64;
    for _ in 0..substeps {
        let (xn, sx, su) = one_step(&mut flow, ws, method, &x, h)?;
        au = &sx * au + su;
        ax = sx * ax;
        x = xn;
        if x.iter().any(|v| !v.is_finite()) {
            return Err(MrError::numerical(
                "the step diverged: the state became non-finite",
            ));
        }
    }
    x_next.copy_from_slice(x.as_slice());
    for i in 0..2 * n {
        for j in 0..2 * n {
            dx_dx[i * 2 * n + j] = ax[(i, j)];
        }
        for j in 0..n {
            dx_dtau[i * n + j] = au[(i, j)];
        }
    }
    Ok(())
}
