//! Joint-space torque controllers (book section 11.4).
//!
//! With the joint error θ_e = θ_d − θ, its rate θ̇_e = θ̇_d − θ̇ and its time integral ∫θ_e:
//!
//! ```text
//! PID (eq. 11.32):                       τ = K_p θ_e + K_i ∫θ_e + K_d θ̇_e
//! PID + gravity compensation (11.38):    τ = K_p θ_e + K_i ∫θ_e + K_d θ̇_e + g̃(θ)
//! computed torque (eq. 11.35):           τ = M̃(θ) (θ̈_d + K_p θ_e + K_i ∫θ_e + K_d θ̇_e) + h̃(θ, θ̇)
//! ```
//!
//! where M̃, h̃ = c̃ + g̃ come from the controller's model of the robot. Computed torque is one
//! RNEA pass of the model at the commanded acceleration θ̈_d + K_p θ_e + K_i ∫θ_e + K_d θ̇_e,
//! which equals M̃ a + h̃ without forming M̃. Gains are diagonal (one value per joint).

use nalgebra::Vector3;

use crate::dynamics::Workspace;
use crate::dynamics::rnea::rnea_unchecked;
use crate::error::{MrError, Result};
use crate::model::LinkInertias;

/// Diagonal feedback gains K_p, K_i, K_d (one value per joint, each finite and ≥ 0).
#[derive(Debug, Clone, PartialEq)]
pub struct Gains {
    pub kp: Vec<f64>,
    pub ki: Vec<f64>,
    pub kd: Vec<f64>,
}

impl Gains {
    /// Gains for n joints; each of `kp`, `ki`, `kd` has one entry (shared by every joint) or n.
    /// Errors name the gain (`Kp`, `Ki`, `Kd`) when its length is wrong or an entry is negative
    /// or not finite.
    pub fn new(n: usize, kp: &[f64], ki: &[f64], kd: &[f64]) -> Result<Self> {
        Ok(Gains {
            kp: expand("Kp", n, kp)?,
            ki: expand("Ki", n, ki)?,
            kd: expand("Kd", n, kd)?,
        })
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.kp.len()
    }
}

fn expand(name: &str, n: usize, k: &[f64]) -> Result<Vec<f64>> {
    let v = match k.len() {
        1 => vec![k[0]; n],
        len if len == n => k.to_vec(),
        len => {
            return Err(MrError::shape(
                name,
                format!("a scalar or ({n},) gains, one per joint"),
                format!("({len},)"),
            ));
        }
    };
    if v.iter().any(|x| !x.is_finite()) {
        return Err(MrError::non_finite(name));
    }
    if let Some(x) = v.iter().find(|x| **x < 0.0) {
        return Err(MrError::invalid(
            name,
            format!("gains must be non-negative, got {x}"),
        ));
    }
    Ok(v)
}

/// The joint-space torque controllers run by the core.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointController {
    /// τ = M̃(θ)(θ̈_d + PID) + h̃(θ, θ̇) (eq. 11.35).
    ComputedTorque,
    /// τ = PID (eq. 11.32), no model.
    Pid,
    /// τ = PID + g̃(θ) (eq. 11.38; with K_i = 0 it is PD plus gravity compensation).
    PidGravity,
}

impl JointController {
    /// From a name: "computed_torque", "pid", "pid_gravity" (or "pd_gravity").
    pub fn parse(name: &str) -> Result<Self> {
        match name.to_ascii_lowercase().as_str() {
            "computed_torque" => Ok(JointController::ComputedTorque),
            "pid" => Ok(JointController::Pid),
            "pid_gravity" | "pd_gravity" => Ok(JointController::PidGravity),
            other => Err(MrError::invalid(
                "controller",
                format!(
                    "unknown controller {other:?}; choose 'computed_torque', 'pid' or 'pid_gravity'"
                ),
            )),
        }
    }
}

/// The computed-torque law (eq. 11.35) on the model `model` with gravity `g`, written into `tau`.
/// `eint` is ∫θ_e as the caller accumulates it.
#[allow(clippy::too_many_arguments)]
pub fn computed_torque(
    model: &LinkInertias,
    ws: &mut Workspace,
    theta: &[f64],
    dtheta: &[f64],
    eint: &[f64],
    g: &Vector3<f64>,
    theta_d: &[f64],
    dtheta_d: &[f64],
    ddtheta_d: &[f64],
    gains: &Gains,
    tau: &mut [f64],
) -> Result<()> {
    joint_control(
        JointController::ComputedTorque,
        model,
        ws,
        theta,
        dtheta,
        eint,
        g,
        theta_d,
        dtheta_d,
        ddtheta_d,
        gains,
        tau,
    )
}

/// Any [`JointController`] at one instant, written into `tau` (sizes checked).
#[allow(clippy::too_many_arguments)]
pub fn joint_control(
    kind: JointController,
    model: &LinkInertias,
    ws: &mut Workspace,
    theta: &[f64],
    dtheta: &[f64],
    eint: &[f64],
    g: &Vector3<f64>,
    theta_d: &[f64],
    dtheta_d: &[f64],
    ddtheta_d: &[f64],
    gains: &Gains,
    tau: &mut [f64],
) -> Result<()> {
    crate::dynamics::check_call(
        model,
        ws,
        &[
            ("thetalist", theta),
            ("dthetalist", dtheta),
            ("eint", eint),
            ("thetalistd", theta_d),
            ("dthetalistd", dtheta_d),
            ("ddthetalistd", ddtheta_d),
            ("tau", tau),
        ],
    )?;
    if gains.dof() != theta.len() {
        return Err(MrError::shape(
            "gains",
            format!("({},) gains", theta.len()),
            format!("({},)", gains.dof()),
        ));
    }
    let mut acc = vec![0.0; theta.len()];
    let zeros = vec![0.0; theta.len()];
    control_unchecked(
        kind, model, ws, theta, dtheta, eint, g, theta_d, dtheta_d, ddtheta_d, gains, &mut acc,
        &zeros, tau,
    );
    Ok(())
}

/// The control law once sizes are checked; `acc` is n entries of scratch, `zeros` n zeros.
#[allow(clippy::too_many_arguments)]
#[inline]
pub(crate) fn control_unchecked(
    kind: JointController,
    model: &LinkInertias,
    ws: &mut Workspace,
    theta: &[f64],
    dtheta: &[f64],
    eint: &[f64],
    g: &Vector3<f64>,
    theta_d: &[f64],
    dtheta_d: &[f64],
    ddtheta_d: &[f64],
    gains: &Gains,
    acc: &mut [f64],
    zeros: &[f64],
    tau: &mut [f64],
) {
    let n = theta.len();
    for i in 0..n {
        let e = theta_d[i] - theta[i];
        let de = dtheta_d[i] - dtheta[i];
        acc[i] = gains.kp[i] * e + gains.ki[i] * eint[i] + gains.kd[i] * de;
    }
    match kind {
        JointController::Pid => tau.copy_from_slice(acc),
        JointController::PidGravity => {
            ws.link_transforms(model, theta);
            rnea_unchecked(model, ws, zeros, zeros, g, None, tau);
            for i in 0..n {
                tau[i] += acc[i];
            }
        }
        JointController::ComputedTorque => {
            for i in 0..n {
                acc[i] += ddtheta_d[i];
            }
            ws.link_transforms(model, theta);
            rnea_unchecked(model, ws, dtheta, acc, g, None, tau);
        }
    }
}
