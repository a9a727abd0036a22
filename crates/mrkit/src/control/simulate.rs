//! Closed-loop simulation of an open chain under a joint-space controller (book section 11.4,
//! the reference's `SimulateControl`).
//!
//! At each control instant t_k = k dt (k = 0..N−1) the controller, running on the *model*
//! (`model`, `g_model`), maps the measured state (θ_k, θ̇_k) and the reference sample
//! (θ_d, θ̇_d, θ̈_d)_k to a torque τ_k, which is clipped to ±`tau_limit` (actuator saturation)
//! and held over [t_k, t_{k+1}] while the *plant* (`plant`, `g`, the tip wrench row k) is
//! integrated in `substeps` steps of dt / substeps by explicit Euler (the reference's
//! `EulerStep`), semi-implicit Euler or RK4; θ̈ comes from ABA.
//!
//! The integral of the joint error follows an [`IntegralRule`]: the ordinary left Riemann sum,
//! or the reference's accumulation reproduced exactly for the drop-in.

use nalgebra::{Vector3, Vector6};

use super::computed_torque::{Gains, JointController, control_unchecked};
use crate::dynamics::integrate::{StepScratch, step};
use crate::dynamics::{Integrator, Workspace, check_call};
use crate::error::{MrError, Result};
use crate::model::LinkInertias;

/// How ∫θ_e is accumulated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IntegralRule {
    /// The controller at t_k receives Σ_{j<k} θ_e(t_j) dt (left Riemann sum of the sampled
    /// errors; zero at t_0).
    Standard,
    /// The reference's `SimulateControl`: the controller receives `eint + θ_e(t_k)` (its
    /// `ComputedTorque` adds the current error, not multiplied by dt) and after the step
    /// `eint += dt (θ_d(t_k) − θ(t_{k+1}))`, with the state *after* the step.
    Reference,
}

/// The closed loop: plant, controller model, gains, limits and integration settings.
#[derive(Debug, Clone)]
pub struct ClosedLoop<'a> {
    /// The true robot, integrated.
    pub plant: &'a LinkInertias,
    /// The true gravity.
    pub g: Vector3<f64>,
    /// The controller's model of the robot (may differ from `plant`).
    pub model: &'a LinkInertias,
    /// The controller's gravity.
    pub g_model: Vector3<f64>,
    pub controller: JointController,
    pub gains: &'a Gains,
    /// |τ_i| ≤ tau_limit[i] (n entries, > 0, may be +∞).
    pub tau_limit: Option<&'a [f64]>,
    pub dt: f64,
    pub substeps: usize,
    pub method: Integrator,
    pub integral: IntegralRule,
}

/// The logs of a closed-loop run with N control steps and n joints, row-major.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SimulationLog {
    pub steps: usize,
    pub n: usize,
    /// θ at t_0..t_N: (N + 1) × n.
    pub theta: Vec<f64>,
    /// θ̇ at t_0..t_N: (N + 1) × n.
    pub dtheta: Vec<f64>,
    /// The applied (saturated) torques τ_k: N × n.
    pub tau: Vec<f64>,
    /// θ_e = θ_d − θ at t_k: N × n.
    pub error: Vec<f64>,
    /// θ̇_e = θ̇_d − θ̇ at t_k: N × n.
    pub derror: Vec<f64>,
    /// The integral term handed to the controller at t_k: N × n.
    pub eint: Vec<f64>,
}

struct Scratch {
    acc: Vec<f64>,
    zeros: Vec<f64>,
    eint: Vec<f64>,
    eint_in: Vec<f64>,
    tau: Vec<f64>,
    step: StepScratch,
}

fn check_rows(name: &str, data: &[f64], width: usize, rows: usize, what: &str) -> Result<()> {
    if data.len() != rows * width {
        return Err(MrError::shape(
            name,
            format!("({rows}, {width}) {what}, one row per reference sample"),
            format!("{} values", data.len()),
        ));
    }
    if data.iter().any(|x| !x.is_finite()) {
        return Err(MrError::non_finite(name));
    }
    Ok(())
}

/// Simulate the closed loop over the N samples of the reference (θ_d, θ̇_d, θ̈_d, each N × n
/// row-major) from (θ_0, θ̇_0). `f_tip` (N × 6, the wrench the end-effector applies to the
/// environment in {n+1}, held over each interval) is optional. `progress`, if given, is called
/// with the number of completed steps about every 1% of the run.
///
/// Errors: mismatched sizes (naming the argument), dt ≤ 0, zero substeps, non-positive torque
/// limits, and a numerical error naming the step if the state diverges.
#[allow(clippy::too_many_arguments)]
pub fn simulate_control(
    cl: &ClosedLoop<'_>,
    ws_plant: &mut Workspace,
    ws_model: &mut Workspace,
    theta0: &[f64],
    dtheta0: &[f64],
    theta_d: &[f64],
    dtheta_d: &[f64],
    ddtheta_d: &[f64],
    f_tip: Option<&[f64]>,
    mut progress: Option<&mut dyn FnMut(usize)>,
) -> Result<SimulationLog> {
    check_call(
        cl.plant,
        ws_plant,
        &[("theta0", theta0), ("dtheta0", dtheta0)],
    )?;
    let n = ws_plant.dof();
    check_call(cl.model, ws_model, &[("theta0", theta0)])?;
    if cl.gains.dof() != n {
        return Err(MrError::shape(
            "Kp",
            format!("({n},) gains, one per joint"),
            format!("({},)", cl.gains.dof()),
        ));
    }
    check_loop_settings(
        n,
        cl.dt,
        cl.substeps,
        "intRes",
        &[cl.g, cl.g_model],
        cl.tau_limit,
    )?;
    let steps = if n == 0 { 0 } else { theta_d.len() / n };
    check_rows("thetamatd", theta_d, n, steps, "desired joint values")?;
    check_rows("dthetamatd", dtheta_d, n, steps, "desired joint velocities")?;
    check_rows(
        "ddthetamatd",
        ddtheta_d,
        n,
        steps,
        "desired joint accelerations",
    )?;
    if let Some(f) = f_tip {
        check_rows("Ftipmat", f, 6, steps, "tip wrenches")?;
    }
    let mut log = SimulationLog {
        steps,
        n,
        theta: vec![0.0; (steps + 1) * n],
        dtheta: vec![0.0; (steps + 1) * n],
        tau: vec![0.0; steps * n],
        error: vec![0.0; steps * n],
        derror: vec![0.0; steps * n],
        eint: vec![0.0; steps * n],
    };
    let mut sc = Scratch {
        acc: vec![0.0; n],
        zeros: vec![0.0; n],
        eint: vec![0.0; n],
        eint_in: vec![0.0; n],
        tau: vec![0.0; n],
        step: StepScratch::new(n),
    };
    let mut th = theta0.to_vec();
    let mut dth = dtheta0.to_vec();
    log.theta[..n].copy_from_slice(&th);
    log.dtheta[..n].copy_from_slice(&dth);
    let h = cl.dt / cl.substeps as f64;
    let every = (steps / 100).max(1);
    for k in 0..steps {
        let r = k * n..(k + 1) * n;
        let (td, dtd, ddtd) = (
            &theta_d[r.clone()],
            &dtheta_d[r.clone()],
            &ddtheta_d[r.clone()],
        );
        for i in 0..n {
            let e = td[i] - th[i];
            log.error[k * n + i] = e;
            log.derror[k * n + i] = dtd[i] - dth[i];
            sc.eint_in[i] = match cl.integral {
                IntegralRule::Standard => sc.eint[i],
                IntegralRule::Reference => sc.eint[i] + e,
            };
        }
        log.eint[r.clone()].copy_from_slice(&sc.eint_in);
        control_unchecked(
            cl.controller,
            cl.model,
            ws_model,
            &th,
            &dth,
            &sc.eint_in,
            &cl.g_model,
            td,
            dtd,
            ddtd,
            cl.gains,
            &mut sc.acc,
            &sc.zeros,
            &mut sc.tau,
        );
        if let Some(lim) = cl.tau_limit {
            for i in 0..n {
                sc.tau[i] = sc.tau[i].clamp(-lim[i], lim[i]);
            }
        }
        if sc.tau.iter().any(|x| !x.is_finite()) {
            return Err(MrError::numerical(format!(
                "closed-loop simulation: the controller returned a non-finite torque at step {} \
                 (t = {:.6} s)",
                k + 1,
                k as f64 * cl.dt
            )));
        }
        log.tau[r.clone()].copy_from_slice(&sc.tau);
        let fk = f_tip.map(|f| Vector6::from_column_slice(&f[k * 6..(k + 1) * 6]));
        if cl.integral == IntegralRule::Standard {
            for i in 0..n {
                sc.eint[i] += cl.dt * log.error[k * n + i];
            }
        }
        for s in 0..cl.substeps {
            let res = step(
                cl.plant,
                ws_plant,
                &mut sc.step,
                cl.method,
                &mut th,
                &mut dth,
                &sc.tau,
                &cl.g,
                fk.as_ref(),
                h,
            );
            if res.is_err() || th.iter().chain(dth.iter()).any(|x| !x.is_finite()) {
                let why = match res {
                    Err(e) => format!(": {e}"),
                    Ok(()) => ": the state became non-finite".to_string(),
                };
                return Err(MrError::numerical(format!(
                    "closed-loop simulation diverged at step {} of {} (sub-step {} of {}, \
                     t = {:.6} s){why}",
                    k + 1,
                    steps,
                    s + 1,
                    cl.substeps,
                    k as f64 * cl.dt + (s + 1) as f64 * h
                )));
            }
        }
        if cl.integral == IntegralRule::Reference {
            for i in 0..n {
                sc.eint[i] += cl.dt * (td[i] - th[i]);
            }
        }
        log.theta[(k + 1) * n..(k + 2) * n].copy_from_slice(&th);
        log.dtheta[(k + 1) * n..(k + 2) * n].copy_from_slice(&dth);
        if let Some(p) = progress.as_mut() {
            if (k + 1) % every == 0 || k + 1 == steps {
                p(k + 1);
            }
        }
    }
    Ok(log)
}

/// The settings every closed loop checks before its first step: a positive finite `dt`, at
/// least one integration step per control step (`substeps_arg` names it as the caller's API
/// does), finite gravities, and `n` positive torque limits (+∞ for none) when given.
pub(crate) fn check_loop_settings(
    n: usize,
    dt: f64,
    substeps: usize,
    substeps_arg: &str,
    gravities: &[Vector3<f64>],
    tau_limit: Option<&[f64]>,
) -> Result<()> {
    if !dt.is_finite() || dt <= 0.0 {
        return Err(MrError::invalid(
            "dt",
            format!("expected a positive time step, got {dt}"),
        ));
    }
    if substeps == 0 {
        return Err(MrError::invalid(
            substeps_arg,
            "expected at least one integration step per control step",
        ));
    }
    if gravities
        .iter()
        .flat_map(|g| g.iter())
        .any(|x| !x.is_finite())
    {
        return Err(MrError::non_finite("g"));
    }
    if let Some(lim) = tau_limit {
        if lim.len() != n {
            return Err(MrError::shape(
                "tau_limit",
                format!("a scalar or ({n},) torque limits"),
                format!("({},)", lim.len()),
            ));
        }
        if let Some(x) = lim.iter().find(|x| !(**x > 0.0)) {
            return Err(MrError::invalid(
                "tau_limit",
                format!("torque limits must be positive (use inf for none), got {x}"),
            ));
        }
    }
    Ok(())
}
