//! Closed-loop simulation of an open chain under a joint-space controller (book section 11.4,
//! the reference's `SimulateControl`).
//!
//! At each control instant t_k = k dt (k = 0..N−1) the controller, running on the *model*
//! (`model`, `g_model`), maps the measured state (θ_k, θ̇_k) and the reference sample
//! (θ_d, θ̇_d, θ̈_d)_k to a torque τ_k, which is clipped to ±`tau_limit` (actuator saturation)
//! and held over [t_k, t_{k+1}] while the *plant* (`plant`, `g`, the tip wrench row k) is
//! integrated in `substeps` steps of dt / substeps by explicit Euler (the reference's
//! `EulerStep`), semi-implicit Euler or RK4; θ̈ comes from ABA. The tip wrench comes from a
//! table or from an environment callback `(t, θ, θ̇) -> F`.
//!
//! The plant side of the loop (measuring the wrench, saturating, integrating, logging) is
//! [`run_plant_loop`], shared by the joint-space loop ([`simulate_control`]), the task-space
//! laws of [`super::task_space`] and controllers called back from the loop
//! ([`simulate_task_control`] with a [`LoopController`]).
//!
//! The integral of the joint error follows an [`IntegralRule`]: the ordinary left Riemann sum,
//! or the reference's accumulation reproduced exactly for the drop-in.

use nalgebra::{Matrix4, Vector3, Vector6};

use super::computed_torque::{Gains, JointController, control_unchecked};
use super::task_space::{TaskController, TaskSample, TaskState, TaskWorkspace, x_err};
use crate::dynamics::integrate::{StepScratch, check_work, log_buffer, step};
use crate::dynamics::{Integrator, Workspace, check_call};
use crate::error::{MrError, Result};
use crate::kinematics::fk::fk_space_unchecked;
use crate::lie::se3;
use crate::model::{LinkInertias, OpenChain};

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
    /// The measured tip wrench at t_k (N × 6) when `f_tip` or an environment was given.
    pub wrench: Option<Vec<f64>>,
}

struct Scratch {
    acc: Vec<f64>,
    zeros: Vec<f64>,
    eint: Vec<f64>,
    eint_in: Vec<f64>,
}

/// `data` is `rows × width` finite numbers (row-major), one row per reference sample.
pub(crate) fn check_rows(
    name: &str,
    data: &[f64],
    width: usize,
    rows: usize,
    what: &str,
) -> Result<()> {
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
/// row-major) from (θ_0, θ̇_0). The tip wrench (the wrench the end-effector applies to the
/// environment, in {n+1}) is `f_tip` row k (N × 6, held over each interval), or, with an
/// `environment`, `environment(t, θ, θ̇)` evaluated at t_k (the measured wrench, logged in
/// [`SimulationLog::wrench`]) and before each integration sub-step, exactly as the task-space
/// loop and the Python callback path evaluate it (see [`run_plant_loop`]). `progress`, if
/// given, is called with the number of completed steps about every 1% of the run.
///
/// Errors: mismatched sizes (naming the argument), dt ≤ 0, zero substeps, non-positive torque
/// limits, an error of the environment (returned unchanged), and a numerical error naming the
/// step if the state diverges.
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
    environment: Option<&mut Environment<'_>>,
    progress: Option<&mut dyn FnMut(usize)>,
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
    let steps = theta_d.len().checked_div(n).unwrap_or(0);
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
    let mut error = vec![0.0; steps * n];
    let mut derror = vec![0.0; steps * n];
    let mut eint_log = vec![0.0; steps * n];
    let mut sc = Scratch {
        acc: vec![0.0; n],
        zeros: vec![0.0; n],
        eint: vec![0.0; n],
        eint_in: vec![0.0; n],
    };
    let pl = PlantLoop {
        plant: Some(cl.plant),
        g: cl.g,
        tau_limit: cl.tau_limit,
        dt: cl.dt,
        substeps: cl.substeps,
        method: cl.method,
    };
    let command = |k: usize,
                   tk: f64,
                   th: &[f64],
                   dth: &[f64],
                   _w: Option<&Vector6<f64>>,
                   tau: &mut [f64]|
     -> Result<()> {
        let r = k * n..(k + 1) * n;
        let (td, dtd, ddtd) = (&theta_d[r.clone()], &dtheta_d[r.clone()], &ddtheta_d[r]);
        if cl.integral == IntegralRule::Reference && k > 0 {
            // the reference's `eint += dt (θ_d(t_{k-1}) − θ(t_k))` after step k − 1
            for i in 0..n {
                sc.eint[i] += cl.dt * (theta_d[(k - 1) * n + i] - th[i]);
            }
        }
        for i in 0..n {
            let e = td[i] - th[i];
            error[k * n + i] = e;
            derror[k * n + i] = dtd[i] - dth[i];
            sc.eint_in[i] = match cl.integral {
                IntegralRule::Standard => sc.eint[i],
                IntegralRule::Reference => sc.eint[i] + e,
            };
        }
        eint_log[k * n..(k + 1) * n].copy_from_slice(&sc.eint_in);
        control_unchecked(
            cl.controller,
            cl.model,
            ws_model,
            th,
            dth,
            &sc.eint_in,
            &cl.g_model,
            td,
            dtd,
            ddtd,
            cl.gains,
            &mut sc.acc,
            &sc.zeros,
            tau,
        );
        if tau.iter().any(|x| !x.is_finite()) {
            return Err(MrError::numerical(format!(
                "closed-loop simulation: the controller returned a non-finite torque at step {} \
                 (t = {tk:.6} s)",
                k + 1,
            )));
        }
        if cl.integral == IntegralRule::Standard {
            for i in 0..n {
                sc.eint[i] += cl.dt * error[k * n + i];
            }
        }
        Ok(())
    };
    let run = run_plant_loop(
        &pl,
        ws_plant,
        theta0,
        dtheta0,
        steps,
        f_tip,
        environment,
        progress,
        command,
    )?;
    Ok(SimulationLog {
        steps,
        n,
        theta: run.theta,
        dtheta: run.dtheta,
        tau: run.tau,
        error,
        derror,
        eint: eint_log,
        wrench: run.wrench,
    })
}

/// Joint velocity control (exercise 11.4, the Python `JointVelocityPI`) on the kinematic plant
/// of section 11.3: at t_k the command is θ̇_cmd = K_p θ_e + K_i ∫θ_e (+ θ̇_d with
/// `feedforward`), with θ_e = θ_d − θ and ∫θ_e the left Riemann sum Σ_{j<k} θ_e(t_j) dt
/// (`gains.kd` is unused), and θ_{k+1} = θ_k + dt θ̇_cmd, θ̇_{k+1} = θ̇_cmd. The wrench is
/// measured and logged as in [`simulate_control`] (an environment is called once per step);
/// the plant needs no mass properties.
#[allow(clippy::too_many_arguments)]
pub fn simulate_joint_velocity(
    gains: &Gains,
    feedforward: bool,
    dt: f64,
    theta0: &[f64],
    dtheta0: &[f64],
    theta_d: &[f64],
    dtheta_d: &[f64],
    f_tip: Option<&[f64]>,
    environment: Option<&mut Environment<'_>>,
    progress: Option<&mut dyn FnMut(usize)>,
) -> Result<SimulationLog> {
    let n = gains.dof();
    for (name, v) in [("theta0", theta0), ("dtheta0", dtheta0)] {
        if v.len() != n {
            return Err(MrError::shape(
                name,
                format!("({n},) joint values"),
                format!("({},)", v.len()),
            ));
        }
        if v.iter().any(|x| !x.is_finite()) {
            return Err(MrError::non_finite(name));
        }
    }
    check_loop_settings(n, dt, 1, "substeps", &[], None)?;
    let steps = theta_d.len().checked_div(n).unwrap_or(0);
    check_rows("theta_d", theta_d, n, steps, "desired joint values")?;
    check_rows("dtheta_d", dtheta_d, n, steps, "desired joint velocities")?;
    if let Some(f) = f_tip {
        check_rows("f_tip", f, 6, steps, "tip wrenches")?;
    }
    let mut error = vec![0.0; steps * n];
    let mut derror = vec![0.0; steps * n];
    let mut eint_log = vec![0.0; steps * n];
    let mut eint = vec![0.0; n];
    let pl = PlantLoop {
        plant: None,
        g: Vector3::zeros(),
        tau_limit: None,
        dt,
        substeps: 1,
        method: Integrator::Euler,
    };
    let command = |k: usize,
                   tk: f64,
                   th: &[f64],
                   dth: &[f64],
                   _w: Option<&Vector6<f64>>,
                   u: &mut [f64]|
     -> Result<()> {
        for i in 0..n {
            let j = k * n + i;
            let e = theta_d[j] - th[i];
            error[j] = e;
            derror[j] = dtheta_d[j] - dth[i];
            eint_log[j] = eint[i];
            u[i] = gains.kp[i] * e + gains.ki[i] * eint[i];
            if feedforward {
                u[i] += dtheta_d[j];
            }
            eint[i] += dt * e;
        }
        if u.iter().any(|x| !x.is_finite()) {
            return Err(MrError::numerical(format!(
                "closed-loop simulation: the controller returned a non-finite rate at step {} \
                 (t = {tk:.6} s)",
                k + 1,
            )));
        }
        Ok(())
    };
    let run = run_plant_loop(
        &pl,
        &mut Workspace::new(0),
        theta0,
        dtheta0,
        steps,
        f_tip,
        environment,
        progress,
        command,
    )?;
    Ok(SimulationLog {
        steps,
        n,
        theta: run.theta,
        dtheta: run.dtheta,
        tau: run.tau,
        error,
        derror,
        eint: eint_log,
        wrench: run.wrench,
    })
}

/// The plant side of a closed loop, shared by the joint-space ([`simulate_control`]) and
/// task-space ([`super::simulate_task_control`]) simulations.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PlantLoop<'a> {
    /// The plant's mass properties; `None` for a rate-commanded plant (the kinematic model of
    /// section 11.3, θ_{k+1} = θ_k + dt u_k, θ̇_{k+1} = u_k).
    pub plant: Option<&'a LinkInertias>,
    pub g: Vector3<f64>,
    pub tau_limit: Option<&'a [f64]>,
    pub dt: f64,
    pub substeps: usize,
    pub method: Integrator,
}

/// What [`run_plant_loop`] logs: θ, θ̇ ((N + 1) × n), the applied command u (N × n) and the
/// measured wrench (N × 6, when `f_tip` or an environment was given).
pub(crate) struct PlantLog {
    pub theta: Vec<f64>,
    pub dtheta: Vec<f64>,
    pub tau: Vec<f64>,
    pub wrench: Option<Vec<f64>>,
}

/// The loop every closed-loop simulation runs, step for step as `mrkit.control.simulate`'s
/// Python callback path: at t_k = k dt the wrench is measured (`environment(t_k, θ, θ̇)`, else
/// `f_tip` row k, else none) and `command(k, t_k, θ, θ̇, wrench, u)` writes the command u (it
/// also logs its errors and advances its integrators); a rate-commanded plant then sets
/// θ ← θ + dt u, θ̇ ← u; a torque-driven one clips u to ±`tau_limit` and integrates the plant in
/// `substeps` steps of h = dt / substeps under the tip wrench `f_tip` row k, or, with an
/// environment, under `environment(t_k + s h, θ, θ̇)` evaluated before each sub-step s. The
/// sizes are checked by the caller (`theta0`, `dtheta0`: n; `f_tip`: N × 6).
#[allow(clippy::too_many_arguments)]
pub(crate) fn run_plant_loop(
    pl: &PlantLoop<'_>,
    ws: &mut Workspace,
    theta0: &[f64],
    dtheta0: &[f64],
    steps: usize,
    f_tip: Option<&[f64]>,
    mut environment: Option<&mut Environment<'_>>,
    mut progress: Option<&mut dyn FnMut(usize)>,
    mut command: impl FnMut(usize, f64, &[f64], &[f64], Option<&Vector6<f64>>, &mut [f64]) -> Result<()>,
) -> Result<PlantLog> {
    let n = theta0.len();
    let log_wrench = f_tip.is_some() || environment.is_some();
    // A kinematic loop takes one step per control step.
    let substeps = if pl.plant.is_some() { pl.substeps } else { 1 };
    check_work(steps, substeps, "substeps")?;
    let rows = steps
        .checked_add(1)
        .ok_or_else(|| MrError::invalid("steps", format!("{steps} steps are too many")))?;
    let mut log = PlantLog {
        theta: log_buffer(rows, n, "theta")?,
        dtheta: log_buffer(rows, n, "dtheta")?,
        tau: log_buffer(steps, n, "tau")?,
        wrench: if log_wrench {
            Some(log_buffer(steps, 6, "wrench")?)
        } else {
            None
        },
    };
    let mut sc = StepScratch::new(n);
    let mut u = vec![0.0; n];
    let mut th = theta0.to_vec();
    let mut dth = dtheta0.to_vec();
    log.theta[..n].copy_from_slice(&th);
    log.dtheta[..n].copy_from_slice(&dth);
    let h = pl.dt / pl.substeps as f64;
    let every = (steps / 100).max(1);
    let mut w = Vector6::zeros();
    for k in 0..steps {
        let tk = k as f64 * pl.dt;
        let fk = f_tip.map(|f| Vector6::from_column_slice(&f[k * 6..k * 6 + 6]));
        if let Some(env) = environment.as_mut() {
            w = env_wrench(env, tk, &th, &dth)?;
        } else if let Some(f) = fk {
            w = f;
        }
        command(
            k,
            tk,
            &th,
            &dth,
            if log_wrench { Some(&w) } else { None },
            &mut u,
        )?;
        if let Some(li) = pl.plant {
            if let Some(lim) = pl.tau_limit {
                for i in 0..n {
                    u[i] = u[i].clamp(-lim[i], lim[i]);
                }
            }
            for s in 0..pl.substeps {
                let ws_env;
                let fs = match environment.as_mut() {
                    Some(env) => {
                        ws_env = env_wrench(env, tk + s as f64 * h, &th, &dth)?;
                        Some(&ws_env)
                    }
                    None => fk.as_ref(),
                };
                let res = step(
                    li, ws, &mut sc, pl.method, &mut th, &mut dth, &u, &pl.g, fs, h,
                );
                if res.is_err() || th.iter().chain(dth.iter()).any(|x| !x.is_finite()) {
                    let why = match res {
                        Err(e) => format!(": {e}"),
                        Ok(()) => ": the state became non-finite".to_string(),
                    };
                    return Err(MrError::numerical(format!(
                        "closed-loop simulation diverged at step {} of {steps} (sub-step {} of \
                         {}, t = {:.6} s){why}",
                        k + 1,
                        s + 1,
                        pl.substeps,
                        tk + (s + 1) as f64 * h
                    )));
                }
            }
        } else {
            for i in 0..n {
                th[i] += pl.dt * u[i];
            }
            dth.copy_from_slice(&u);
            if th.iter().any(|x| !x.is_finite()) {
                return Err(MrError::numerical(format!(
                    "closed-loop simulation diverged at step {} of {steps} (t = {:.6} s): \
                     the joint values became non-finite",
                    k + 1,
                    tk + pl.dt
                )));
            }
        }
        log.tau[k * n..(k + 1) * n].copy_from_slice(&u);
        if let Some(wl) = log.wrench.as_mut() {
            wl[k * 6..k * 6 + 6].copy_from_slice(w.as_slice());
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

/// `environment(t, θ, θ̇)`, its error returned unchanged, a non-finite wrench refused.
fn env_wrench(env: &mut Environment<'_>, t: f64, th: &[f64], dth: &[f64]) -> Result<Vector6<f64>> {
    let w = env(t, th, dth)?;
    if w.iter().any(|x| !x.is_finite()) {
        return Err(MrError::non_finite("environment"));
    }
    Ok(w)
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

// ------------------------------------------------------------------------------------------
// Task-space laws and callback controllers (sections 11.3, 11.5-11.7)

/// The reference of a task-space run, N samples: X_d (N × 16, each 4 × 4 row-major), V_d,
/// V̇_d, F_d (N × 6), each optional, and an optional joint part θ_d, θ̇_d (N × n) used only for
/// the logged error.
#[derive(Debug, Clone, Copy, Default)]
pub struct TaskReference<'a> {
    pub steps: usize,
    pub x: Option<&'a [f64]>,
    pub v: Option<&'a [f64]>,
    pub dv: Option<&'a [f64]>,
    pub f: Option<&'a [f64]>,
    pub theta: Option<&'a [f64]>,
    pub dtheta: Option<&'a [f64]>,
}

impl TaskReference<'_> {
    /// Sample k.
    pub fn sample(&self, k: usize) -> TaskSample {
        let six = |a: Option<&[f64]>| a.map(|d| Vector6::from_column_slice(&d[k * 6..k * 6 + 6]));
        TaskSample {
            x: self
                .x
                .map(|d| Matrix4::from_row_slice(&d[k * 16..k * 16 + 16])),
            v: six(self.v),
            dv: six(self.dv),
            f: six(self.f),
        }
    }
}

/// The logs of a task-space run with N steps and n joints, row-major.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TaskSimulationLog {
    pub steps: usize,
    pub n: usize,
    /// θ, θ̇ at t_0..t_N: (N + 1) × n.
    pub theta: Vec<f64>,
    pub dtheta: Vec<f64>,
    /// The applied command (saturated torques or joint rates): N × n.
    pub tau: Vec<f64>,
    /// The logged error, N × `error_width`: θ_d − θ (width n) with a joint reference, else
    /// X_e of the plant's pose (width 6) with an X reference, else empty.
    pub error: Vec<f64>,
    pub error_width: usize,
    /// θ̇_d − θ̇ (N × n) with a joint reference.
    pub derror: Option<Vec<f64>>,
    /// The measured tip wrench per step (N × 6) when `f_tip` or an environment was given.
    pub wrench: Option<Vec<f64>>,
}

/// The settings of a task-space closed loop.
#[derive(Debug, Clone, Copy)]
pub struct TaskLoop<'a> {
    /// The true robot.
    pub plant: &'a OpenChain,
    /// The true gravity.
    pub g: Vector3<f64>,
    /// The controller's gravity (checked with the plant's).
    pub g_model: Vector3<f64>,
    pub tau_limit: Option<&'a [f64]>,
    pub dt: f64,
    pub substeps: usize,
    pub method: Integrator,
}

/// The environment: `(t, θ, θ̇) -> F`, the wrench the end-effector applies to it (in {b}).
pub type Environment<'e> = dyn FnMut(f64, &[f64], &[f64]) -> Result<Vector6<f64>> + 'e;

/// [`check_rows`] of an optional reference part.
fn check_part_rows(name: &str, data: Option<&[f64]>, width: usize, rows: usize) -> Result<()> {
    match data {
        Some(d) => check_rows(name, d, width, rows, "values"),
        None => Ok(()),
    }
}

/// The controller of a closed loop run by [`simulate_task_control`]: a core task-space law with
/// its memory ([`TaskRun`]), or a command computed elsewhere ([`CallbackController`]: a user's
/// Python controller called back from the loop, as the environment is).
pub trait LoopController {
    /// Whether the command is joint rates (the kinematic plant θ_{k+1} = θ_k + dt u_k) rather
    /// than torques.
    fn is_velocity(&self) -> bool;
    /// Check the controller against an n-joint plant before the run.
    fn check(&self, n: usize) -> Result<()>;
    /// The command at step k (time t) for the measured state and wrench, into `out`.
    #[allow(clippy::too_many_arguments)]
    fn command(
        &mut self,
        k: usize,
        t: f64,
        theta: &[f64],
        dtheta: &[f64],
        wrench: Option<&Vector6<f64>>,
        r: &TaskSample,
        out: &mut [f64],
    ) -> Result<()>;
}

/// A core task-space law in the loop: the controller, its integrators (carried on from call to
/// call, so a run continues a controller's memory as its Python holder does) and its buffers.
pub struct TaskRun<'a> {
    pub ctrl: &'a TaskController<'a>,
    pub state: &'a mut TaskState,
    ws: TaskWorkspace,
}

impl<'a> TaskRun<'a> {
    pub fn new(ctrl: &'a TaskController<'a>, state: &'a mut TaskState) -> Self {
        let ws = TaskWorkspace::new(ctrl.model.dof());
        TaskRun { ctrl, state, ws }
    }
}

impl LoopController for TaskRun<'_> {
    fn is_velocity(&self) -> bool {
        self.ctrl.law.is_velocity()
    }
    fn check(&self, n: usize) -> Result<()> {
        if self.ctrl.model.dof() != n {
            return Err(MrError::invalid(
                "model",
                format!("has {} joints but the plant has {n}", self.ctrl.model.dof()),
            ));
        }
        if !self.is_velocity() {
            self.ctrl.model.require_inertias()?;
        }
        Ok(())
    }
    fn command(
        &mut self,
        _k: usize,
        t: f64,
        theta: &[f64],
        dtheta: &[f64],
        wrench: Option<&Vector6<f64>>,
        r: &TaskSample,
        out: &mut [f64],
    ) -> Result<()> {
        self.ctrl
            .command(self.state, &mut self.ws, t, theta, dtheta, wrench, r, out)
    }
}

/// A command computed by a closure `(k, t, θ, θ̇, wrench, out)` (the sample's reference is the
/// caller's to read).
pub struct CallbackController<F> {
    pub velocity: bool,
    pub command: F,
}

impl<F> LoopController for CallbackController<F>
where
    F: FnMut(usize, f64, &[f64], &[f64], Option<&Vector6<f64>>, &mut [f64]) -> Result<()>,
{
    fn is_velocity(&self) -> bool {
        self.velocity
    }
    fn check(&self, _n: usize) -> Result<()> {
        Ok(())
    }
    fn command(
        &mut self,
        k: usize,
        t: f64,
        theta: &[f64],
        dtheta: &[f64],
        wrench: Option<&Vector6<f64>>,
        _r: &TaskSample,
        out: &mut [f64],
    ) -> Result<()> {
        (self.command)(k, t, theta, dtheta, wrench, out)
    }
}

/// Simulate the plant under a controller given by its command at each step (a task-space law,
/// or any command through [`CallbackController`]): at t_k = k dt the wrench is measured
/// (`environment(t_k, θ, θ̇)`, else `f_tip` row k, else none), the controller computes u_k, the
/// logged error is taken at (θ_k, θ̇_k); a velocity command then sets θ ← θ + dt u, θ̇ ← u; a
/// torque command is clipped to ±`tau_limit` and the plant integrated in `substeps` steps of
/// h = dt / substeps under the tip wrench `f_tip` row k, or, with an environment, under
/// `environment(t_k + s h, θ, θ̇)` evaluated before each sub-step s. The plant side is
/// [`run_plant_loop`], shared with the joint-space loop.
#[allow(clippy::too_many_arguments)]
pub fn simulate_task_control(
    cl: &TaskLoop<'_>,
    ctrl: &mut dyn LoopController,
    reference: &TaskReference<'_>,
    theta0: &[f64],
    dtheta0: &[f64],
    f_tip: Option<&[f64]>,
    environment: Option<&mut Environment<'_>>,
    progress: Option<&mut dyn FnMut(usize)>,
) -> Result<TaskSimulationLog> {
    let n = cl.plant.dof();
    cl.plant.check_joint_vector("theta0", theta0)?;
    cl.plant.check_joint_vector("dtheta0", dtheta0)?;
    ctrl.check(n)?;
    let velocity = ctrl.is_velocity();
    let mut ws_plant = Workspace::new(n);
    let plant_li = if velocity {
        None
    } else {
        let li = cl.plant.require_inertias()?;
        check_call(li, &mut ws_plant, &[("theta0", theta0)])?;
        Some(li)
    };
    check_loop_settings(
        n,
        cl.dt,
        cl.substeps,
        "substeps",
        &[cl.g, cl.g_model],
        cl.tau_limit,
    )?;
    let steps = reference.steps;
    check_part_rows("X", reference.x, 16, steps)?;
    check_part_rows("V", reference.v, 6, steps)?;
    check_part_rows("dV", reference.dv, 6, steps)?;
    check_part_rows("F", reference.f, 6, steps)?;
    check_part_rows("theta", reference.theta, n, steps)?;
    check_part_rows("dtheta", reference.dtheta, n, steps)?;
    check_part_rows("f_tip", f_tip, 6, steps)?;
    if reference.theta.is_some() != reference.dtheta.is_some() {
        return Err(MrError::invalid(
            "reference",
            "give both theta and dtheta for the joint part",
        ));
    }
    if let Some(x) = reference.x {
        for k in 0..steps {
            se3::check(&Matrix4::from_row_slice(&x[k * 16..k * 16 + 16]), "X")?;
        }
    }
    let joint = reference.theta.is_some();
    let task = !joint && reference.x.is_some();
    let width = if joint {
        n
    } else if task {
        6
    } else {
        0
    };
    let mut error = vec![0.0; steps * width];
    let mut derror = if joint {
        Some(vec![0.0; steps * n])
    } else {
        None
    };
    let pl = PlantLoop {
        plant: plant_li,
        g: cl.g,
        tau_limit: cl.tau_limit,
        dt: cl.dt,
        substeps: cl.substeps,
        method: cl.method,
    };
    let command = |k: usize,
                   tk: f64,
                   th: &[f64],
                   dth: &[f64],
                   w: Option<&Vector6<f64>>,
                   u: &mut [f64]|
     -> Result<()> {
        let r = reference.sample(k);
        ctrl.command(k, tk, th, dth, w, &r, u)?;
        if u.iter().any(|x| !x.is_finite()) {
            return Err(MrError::invalid(
                "controller",
                format!("returned a non-finite command at t = {tk}"),
            ));
        }
        if let (Some(td), Some(dtd), Some(de)) =
            (reference.theta, reference.dtheta, derror.as_mut())
        {
            for i in 0..n {
                error[k * n + i] = td[k * n + i] - th[i];
                de[k * n + i] = dtd[k * n + i] - dth[i];
            }
        } else if let (true, Some(xd)) = (task, r.x) {
            let (xe, _) = x_err(&fk_space_unchecked(cl.plant, th), &xd)?;
            error[k * 6..k * 6 + 6].copy_from_slice(xe.as_slice());
        }
        Ok(())
    };
    let run = run_plant_loop(
        &pl,
        &mut ws_plant,
        theta0,
        dtheta0,
        steps,
        f_tip,
        environment,
        progress,
        command,
    )?;
    Ok(TaskSimulationLog {
        steps,
        n,
        theta: run.theta,
        dtheta: run.dtheta,
        tau: run.tau,
        error,
        error_width: width,
        derror,
        wrench: run.wrench,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix4, Matrix6};

    /// A planar 2R arm about z with unit links.
    fn arm() -> LinkInertias {
        let t = |x: f64| {
            let mut m = Matrix4::identity();
            m[(0, 3)] = x;
            m
        };
        let g = Matrix6::from_diagonal(&Vector6::new(0.01, 0.01, 0.01, 1.0, 1.0, 1.0));
        let s = [
            Vector6::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0),
            Vector6::new(0.0, 0.0, 1.0, 0.0, -1.0, 0.0),
        ];
        crate::dynamics::link_inertias_from_raw(vec![t(1.0), t(1.0), t(0.5)], vec![g, g], &s)
            .unwrap()
    }

    fn closed_loop<'a>(li: &'a LinkInertias, gains: &'a Gains) -> ClosedLoop<'a> {
        ClosedLoop {
            plant: li,
            g: Vector3::new(0.0, -9.81, 0.0),
            model: li,
            g_model: Vector3::new(0.0, -9.81, 0.0),
            controller: JointController::ComputedTorque,
            gains,
            tau_limit: None,
            dt: 0.01,
            substeps: 3,
            method: Integrator::Rk4,
            integral: IntegralRule::Standard,
        }
    }

    #[test]
    fn environment_is_called_like_f_tip_rows_and_logged() {
        let li = arm();
        let gains = Gains::new(2, &[50.0], &[5.0], &[10.0]).unwrap();
        let cl = closed_loop(&li, &gains);
        let steps = 40;
        let td: Vec<f64> = (0..steps).flat_map(|_| [0.5, -0.3]).collect();
        let z = vec![0.0; 2 * steps];
        let ft: Vec<f64> = (0..6 * steps)
            .map(|i| ((i * 7) % 11) as f64 * 0.1 - 0.5)
            .collect();
        let (mut a, mut b) = (Workspace::new(2), Workspace::new(2));
        let th0 = [0.1, 0.2];
        let with_rows = simulate_control(
            &cl,
            &mut a,
            &mut b,
            &th0,
            &[0.0; 2],
            &td,
            &z,
            &z,
            Some(&ft),
            None,
            None,
        )
        .unwrap();
        let mut times = Vec::new();
        let mut env = |t: f64, _: &[f64], _: &[f64]| -> Result<Vector6<f64>> {
            times.push(t);
            let k = (t / cl.dt + 1e-9).floor() as usize;
            Ok(Vector6::from_column_slice(&ft[6 * k..6 * k + 6]))
        };
        let with_env = simulate_control(
            &cl,
            &mut a,
            &mut b,
            &th0,
            &[0.0; 2],
            &td,
            &z,
            &z,
            None,
            Some(&mut env),
            None,
        )
        .unwrap();
        assert_eq!(with_env, with_rows);
        assert_eq!(with_rows.wrench.as_deref(), Some(&ft[..]));
        // at t_k (measured), then at t_k + s h before each sub-step
        assert_eq!(times.len(), steps * 4);
        let h = cl.dt / 3.0;
        for k in 0..steps {
            let tk = k as f64 * cl.dt;
            assert_eq!(&times[4 * k..4 * k + 4], &[tk, tk, tk + h, tk + 2.0 * h]);
        }
    }

    #[test]
    fn environment_error_stops_the_run_unchanged() {
        let li = arm();
        let gains = Gains::new(2, &[50.0], &[0.0], &[10.0]).unwrap();
        let cl = closed_loop(&li, &gains);
        let z = vec![0.0; 20];
        let mut env = |t: f64, _: &[f64], _: &[f64]| -> Result<Vector6<f64>> {
            if t > 0.05 {
                Err(MrError::invalid("wall", "broke"))
            } else {
                Ok(Vector6::zeros())
            }
        };
        let (mut a, mut b) = (Workspace::new(2), Workspace::new(2));
        let e = simulate_control(
            &cl,
            &mut a,
            &mut b,
            &[0.0; 2],
            &[0.0; 2],
            &z,
            &z,
            &z,
            None,
            Some(&mut env),
            None,
        )
        .unwrap_err();
        assert_eq!(e.to_string(), MrError::invalid("wall", "broke").to_string());
    }

    #[test]
    fn joint_velocity_pi_is_the_kinematic_loop() {
        let gains = Gains::new(2, &[4.0, 2.0], &[1.0, 0.5], &[0.0]).unwrap();
        let (dt, steps) = (0.01, 30);
        let td: Vec<f64> = (0..steps).flat_map(|k| [0.5, -0.01 * k as f64]).collect();
        let dtd: Vec<f64> = (0..steps).flat_map(|_| [0.0, -1.0]).collect();
        let log = simulate_joint_velocity(
            &gains, true, dt, &[0.0; 2], &[0.0; 2], &td, &dtd, None, None, None,
        )
        .unwrap();
        // by hand: u = dθ_d + Kp e + Ki Σ e dt, θ ← θ + dt u
        let (mut th, mut ei) = ([0.0f64; 2], [0.0f64; 2]);
        for k in 0..steps {
            for i in 0..2 {
                let e = td[2 * k + i] - th[i];
                let u = gains.kp[i] * e + gains.ki[i] * ei[i] + dtd[2 * k + i];
                assert!((log.tau[2 * k + i] - u).abs() < 1e-15);
                assert!((log.error[2 * k + i] - e).abs() < 1e-15);
                ei[i] += dt * e;
                th[i] += dt * u;
                assert!((log.theta[2 * (k + 1) + i] - th[i]).abs() < 1e-15);
            }
        }
        assert!(log.wrench.is_none());
    }
}
