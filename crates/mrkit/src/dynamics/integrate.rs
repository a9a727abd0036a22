//! Numerical integration of the forward dynamics (book section 8.5).
//!
//! The state is (θ, θ̇) and θ̈ = FD(θ, θ̇, τ) is computed by ABA. The torque (and tip wrench) is
//! held constant over each interval of length `dt`, split into `substeps` steps of h = dt /
//! substeps:
//!
//! - explicit Euler (the reference's `EulerStep`, eq. 8.87): θ ← θ + h θ̇, θ̇ ← θ̇ + h θ̈(θ, θ̇);
//!   first order, gains energy steadily on a conservative system;
//! - semi-implicit (symplectic) Euler: θ̇ ← θ̇ + h θ̈(θ, θ̇), θ ← θ + h θ̇ (new θ̇); first order
//!   but symplectic, so the energy error stays bounded;
//! - classical fixed-step fourth-order Runge-Kutta.
//!
//! A state that becomes non-finite stops the simulation with an error naming the step.

use nalgebra::{Vector3, Vector6};

use super::aba::aba_unchecked;
use super::{Workspace, check_call};
use crate::error::{MrError, Result};
use crate::model::LinkInertias;

/// The integration scheme of [`simulate`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Integrator {
    /// Explicit (forward) Euler, as the reference's `EulerStep`.
    Euler,
    /// Semi-implicit (symplectic) Euler: velocity first, then position with the new velocity.
    SemiImplicitEuler,
    /// Classical fourth-order Runge-Kutta.
    Rk4,
}

impl Integrator {
    /// From a name: "euler", "semi_implicit_euler" (or "symplectic_euler"), "rk4".
    pub fn parse(name: &str) -> Result<Self> {
        match name.to_ascii_lowercase().as_str() {
            "euler" | "explicit_euler" => Ok(Integrator::Euler),
            "semi_implicit_euler" | "semi-implicit-euler" | "symplectic_euler" => {
                Ok(Integrator::SemiImplicitEuler)
            }
            "rk4" | "runge_kutta" => Ok(Integrator::Rk4),
            other => Err(MrError::invalid(
                "method",
                format!(
                    "unknown integrator {other:?}; choose 'euler', 'semi_implicit_euler' or 'rk4'"
                ),
            )),
        }
    }
}

/// One explicit Euler step (eq. 8.87; the reference's `EulerStep`), in place.
pub fn euler_step(theta: &mut [f64], dtheta: &mut [f64], ddtheta: &[f64], dt: f64) {
    for i in 0..theta.len() {
        theta[i] += dt * dtheta[i];
        dtheta[i] += dt * ddtheta[i];
    }
}

/// Most integration sub-steps (steps × substeps) one simulation may take: about a quarter of an
/// hour of forward dynamics on a 6-joint arm. A larger request (`substeps=10**18`, which would
/// never return) is refused before any work.
pub const MAX_INTEGRATION_STEPS: u64 = 1_000_000_000;

/// Refuse a simulation of `steps` control steps of `substeps` sub-steps each beyond
/// [`MAX_INTEGRATION_STEPS`] (`substeps_arg` names the sub-step count as the caller's API does).
pub fn check_work(steps: usize, substeps: usize, substeps_arg: &str) -> Result<()> {
    let total = (steps as u128) * (substeps as u128);
    if total > u128::from(MAX_INTEGRATION_STEPS) {
        return Err(MrError::invalid(
            substeps_arg,
            format!(
                "{steps} steps of {substeps} sub-steps each ({total} integration steps) exceed \
                 the limit of {MAX_INTEGRATION_STEPS}"
            ),
        ));
    }
    Ok(())
}

/// A zeroed buffer of `rows × width` numbers for a simulation log, allocated fallibly: a size
/// that overflows or does not fit in memory is an error naming `what`, not an abort.
pub fn log_buffer(rows: usize, width: usize, what: &str) -> Result<Vec<f64>> {
    let too_big = || {
        MrError::invalid(
            what,
            format!("{rows} × {width} values do not fit in memory"),
        )
    };
    let len = rows.checked_mul(width).ok_or_else(too_big)?;
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| too_big())?;
    v.resize(len, 0.0);
    Ok(v)
}

/// Scratch space of [`step`] for an n-joint chain (allocated once per simulation).
pub struct StepScratch {
    k: [Vec<f64>; 8],
    th: Vec<f64>,
    dth: Vec<f64>,
    acc: Vec<f64>,
}

impl StepScratch {
    pub fn new(n: usize) -> Self {
        StepScratch {
            k: std::array::from_fn(|_| vec![0.0; n]),
            th: vec![0.0; n],
            dth: vec![0.0; n],
            acc: vec![0.0; n],
        }
    }
}

// The arguments of forward dynamics (eq. 8.1) plus the workspace and output buffer.
#[allow(clippy::too_many_arguments)]
fn fd(
    li: &LinkInertias,
    ws: &mut Workspace,
    theta: &[f64],
    dtheta: &[f64],
    tau: &[f64],
    g: &Vector3<f64>,
    f_tip: Option<&Vector6<f64>>,
    out: &mut [f64],
) -> Result<()> {
    ws.link_transforms(li, theta);
    aba_unchecked(li, ws, dtheta, tau, g, f_tip, out)
}

/// Advance (θ, θ̇) by one step of size h with constant τ: explicit Euler (the reference's
/// `EulerStep`, both updates from the old state), semi-implicit Euler (θ̇ first, then θ with the
/// new θ̇) or classical RK4. The caller has checked the sizes.
#[allow(clippy::too_many_arguments)]
pub fn step(
    li: &LinkInertias,
    ws: &mut Workspace,
    sc: &mut StepScratch,
    method: Integrator,
    theta: &mut [f64],
    dtheta: &mut [f64],
    tau: &[f64],
    g: &Vector3<f64>,
    f_tip: Option<&Vector6<f64>>,
    h: f64,
) -> Result<()> {
    let n = theta.len();
    match method {
        Integrator::Euler => {
            fd(li, ws, theta, dtheta, tau, g, f_tip, &mut sc.acc)?;
            euler_step(theta, dtheta, &sc.acc, h);
        }
        Integrator::SemiImplicitEuler => {
            fd(li, ws, theta, dtheta, tau, g, f_tip, &mut sc.acc)?;
            for i in 0..n {
                dtheta[i] += h * sc.acc[i];
                theta[i] += h * dtheta[i];
            }
        }
        Integrator::Rk4 => {
            // k1..k4 for θ are velocities, for θ̇ accelerations.
            let [kv1, ka1, kv2, ka2, kv3, ka3, kv4, ka4] = &mut sc.k;
            kv1.copy_from_slice(dtheta);
            fd(li, ws, theta, dtheta, tau, g, f_tip, ka1)?;
            for i in 0..n {
                sc.th[i] = theta[i] + 0.5 * h * kv1[i];
                sc.dth[i] = dtheta[i] + 0.5 * h * ka1[i];
            }
            kv2.copy_from_slice(&sc.dth);
            fd(li, ws, &sc.th, &sc.dth, tau, g, f_tip, ka2)?;
            for i in 0..n {
                sc.th[i] = theta[i] + 0.5 * h * kv2[i];
                sc.dth[i] = dtheta[i] + 0.5 * h * ka2[i];
            }
            kv3.copy_from_slice(&sc.dth);
            fd(li, ws, &sc.th, &sc.dth, tau, g, f_tip, ka3)?;
            for i in 0..n {
                sc.th[i] = theta[i] + h * kv3[i];
                sc.dth[i] = dtheta[i] + h * ka3[i];
            }
            kv4.copy_from_slice(&sc.dth);
            fd(li, ws, &sc.th, &sc.dth, tau, g, f_tip, ka4)?;
            for i in 0..n {
                theta[i] += h / 6.0 * (kv1[i] + 2.0 * kv2[i] + 2.0 * kv3[i] + kv4[i]);
                dtheta[i] += h / 6.0 * (ka1[i] + 2.0 * ka2[i] + 2.0 * ka3[i] + ka4[i]);
            }
        }
    }
    Ok(())
}

/// Forward-dynamics simulation under a torque history.
///
/// `tau` holds N rows of n joint torques (row-major); row k is applied over [k dt, (k+1) dt] in
/// `substeps` steps of `dt / substeps`. `f_tip`, if given, holds N rows of 6 (one wrench per
/// interval, in {n+1}). The N + 1 states at t = 0, dt, ..., N dt are written into `theta_out`
/// and `dtheta_out` ((N + 1) × n, row-major; row 0 is the initial state).
///
/// Errors: a non-finite state stops the simulation with a numerical error naming the step and
/// time at which it diverged.
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    li: &LinkInertias,
    ws: &mut Workspace,
    theta0: &[f64],
    dtheta0: &[f64],
    tau: &[f64],
    f_tip: Option<&[f64]>,
    g: &Vector3<f64>,
    dt: f64,
    substeps: usize,
    method: Integrator,
    theta_out: &mut [f64],
    dtheta_out: &mut [f64],
) -> Result<()> {
    check_call(li, ws, &[("theta0", theta0), ("dtheta0", dtheta0)])?;
    let n = ws.dof();
    if !dt.is_finite() || dt <= 0.0 {
        return Err(MrError::invalid(
            "dt",
            format!("expected a positive time step, got {dt}"),
        ));
    }
    if substeps == 0 {
        return Err(MrError::invalid(
            "substeps",
            "expected at least one step per interval",
        ));
    }
    if g.iter().any(|x| !x.is_finite()) {
        return Err(MrError::non_finite("g"));
    }
    if n == 0 {
        return Ok(());
    }
    check_work(tau.len() / n, substeps, "substeps")?;
    if !tau.len().is_multiple_of(n) {
        return Err(MrError::shape(
            "tau",
            format!("(N, {n}) torques"),
            format!("{} values", tau.len()),
        ));
    }
    let steps = tau.len() / n;
    if tau.iter().any(|x| !x.is_finite()) {
        return Err(MrError::non_finite("tau"));
    }
    if let Some(ft) = f_tip {
        if ft.len() != 6 * steps {
            return Err(MrError::shape(
                "f_tip",
                format!("({steps}, 6) wrenches, one per torque row"),
                format!("{} values", ft.len()),
            ));
        }
        if ft.iter().any(|x| !x.is_finite()) {
            return Err(MrError::non_finite("f_tip"));
        }
    }
    if theta_out.len() != (steps + 1) * n || dtheta_out.len() != (steps + 1) * n {
        return Err(MrError::shape(
            "out",
            format!("({}, {n}) states", steps + 1),
            format!("{} values", theta_out.len()),
        ));
    }
    let mut sc = StepScratch::new(n);
    let mut th = theta0.to_vec();
    let mut dth = dtheta0.to_vec();
    theta_out[..n].copy_from_slice(&th);
    dtheta_out[..n].copy_from_slice(&dth);
    let h = dt / substeps as f64;
    for k in 0..steps {
        let tk = &tau[k * n..(k + 1) * n];
        let fk = f_tip.map(|f| Vector6::from_column_slice(&f[k * 6..(k + 1) * 6]));
        for s in 0..substeps {
            let r = step(
                li,
                ws,
                &mut sc,
                method,
                &mut th,
                &mut dth,
                tk,
                g,
                fk.as_ref(),
                h,
            );
            let bad = r.is_err() || th.iter().chain(dth.iter()).any(|x| !x.is_finite());
            if bad {
                let why = match r {
                    Err(e) => format!(": {e}"),
                    Ok(()) => ": the state became non-finite".to_string(),
                };
                return Err(MrError::numerical(format!(
                    "simulation diverged at step {} of {} (sub-step {} of {}, t = {:.6} s){why}",
                    k + 1,
                    steps,
                    s + 1,
                    substeps,
                    k as f64 * dt + (s + 1) as f64 * h
                )));
            }
        }
        theta_out[(k + 1) * n..(k + 2) * n].copy_from_slice(&th);
        dtheta_out[(k + 1) * n..(k + 2) * n].copy_from_slice(&dth);
    }
    Ok(())
}
