//! Task-space, force, hybrid motion-force and impedance control laws (book sections 11.3,
//! 11.5-11.7); their closed-loop simulation is [`super::simulate::simulate_task_control`].
//!
//! Everything is in the end-effector frame {b} of the controller's *kinematic* model (`fk`,
//! body Jacobian J_b of [`crate::kinematics`]); twists (ω, v), wrenches (m, f); F is the wrench
//! the end-effector applies to the environment, as `f_tip` everywhere in mrkit. With X = T_sb(θ)
//! and the reference X_d, V_d (body twist of X_d), V̇_d:
//!
//! ```text
//! configuration error (eq. 11.16):   [X_e] = log(X⁻¹ X_d),   V_e = [Ad_{X⁻¹X_d}] V_d − V_b
//! task velocity PI (11.3.2):         V = [Ad_{X⁻¹X_d}] V_d + K_p X_e + K_i ∫X_e,  θ̇ = J_b⁺ V
//! commanded acceleration (11.4.4):   a = d/dt([Ad] V_d) + K_p X_e + K_i ∫X_e + K_d V_e,
//!                                    d/dt([Ad_Y] V_d) = [Ad_Y] V̇_d − [ad_{V_b}] [Ad_Y] V_d
//! task computed torque (eq. 11.37):  τ = J_bᵀ Λ̃ (a − J̇_b θ̇) + h̃(θ, θ̇)
//! force control (eq. 11.50):         τ = g̃(θ) + J_bᵀ (F_d + K_fp F_e + K_fi ∫F_e − K_v V_b),
//!                                    F_e = F_d − F
//! hybrid motion-force (11.61-11.63): P = I − Aᵀ (A Λ⁻¹ Aᵀ)⁻¹ A Λ⁻¹,
//!                                    τ = J_bᵀ (P Λ̃ (a − J̇_b θ̇) + (I − P) F_cmd) + h̃
//! impedance (section 11.7):          τ = J_bᵀ (Λ̃ (a_ff − J̇_b θ̇) + K X_e + B V_e) + h̃
//! ```
//!
//! with Λ̃ = (J_b M̃⁻¹ J_bᵀ)⁺, h̃ = c̃ + g̃ from the controller's model (which may differ from
//! the plant), a_ff the feedforward part of a (no gains) and J̇_b θ̇ in closed form,
//! Σ_i [ad_{J_bi θ̇_i}] Σ_{j>i} J_bj θ̇_j (differentiating eq. 5.18; see `dj_dtheta`). These laws
//! exist once: `mrkit.control`'s Python classes hold them ([`TaskLaw`], with their integrators
//! in a [`TaskState`]) and call them, one step at a time or inside the Rust plant loop.
//! Integral terms are the left Riemann sum over the call times
//! (`∫e` at t_k = Σ_{j<k} e_j (t_{j+1} − t_j)).
//!
//! A [`TaskWorkspace`] holds every buffer, so a control step does not allocate (except the
//! pseudo-inverse of J_b for the velocity law on chains with more than six joints). The
//! pseudo-inverses Λ̃ = (J M̃⁻¹ Jᵀ)⁺ and J_b⁺ are plain LU inverses when the matrix is well
//! conditioned and NumPy-style SVD pseudo-inverses otherwise (see `pinv6`).

use nalgebra::{DMatrix, Matrix4, Matrix6, Vector3, Vector6};

use crate::dynamics::Workspace;
use crate::dynamics::crba::crba_unchecked;
use crate::dynamics::rnea::rnea_unchecked;
use crate::error::{MrError, Result};
use crate::kinematics::fk::fk_space_unchecked;
use crate::kinematics::jacobian::jacobian_body;
use crate::lie::se3;
use crate::lie::se3::bracket;
use crate::model::{LinkInertias, OpenChain};

/// A task-space control law with its gains (6 × 6 matrices; a diagonal gain is a diagonal
/// matrix). Gains are checked (symmetric, positive semidefinite) by the caller.
// A law is built once per simulation and never stored in bulk: boxing `Hybrid` would only add
// an indirection to every control step.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum TaskLaw {
    /// Task velocity control, θ̇ = J_b⁺ ([Ad] V_d + K_p X_e + K_i ∫X_e) (section 11.3.2).
    VelocityPi { kp: Matrix6<f64>, ki: Matrix6<f64> },
    /// Task-space computed torque (eq. 11.37).
    ComputedTorque {
        kp: Matrix6<f64>,
        ki: Matrix6<f64>,
        kd: Matrix6<f64>,
    },
    /// Force control with gravity compensation and optional velocity damping (eq. 11.50).
    Force {
        kfp: Matrix6<f64>,
        kfi: Matrix6<f64>,
        kv: Matrix6<f64>,
    },
    /// Hybrid motion-force control (eqs. 11.61-11.63) with `k` constraint rows `A V_b = 0`
    /// (the first k rows of `a`; the rest are zero).
    Hybrid {
        a: Matrix6<f64>,
        k: usize,
        kp: Matrix6<f64>,
        ki: Matrix6<f64>,
        kd: Matrix6<f64>,
        kfp: Matrix6<f64>,
        kfi: Matrix6<f64>,
    },
    /// Impedance (stiffness) control about X_d (section 11.7).
    Impedance {
        stiffness: Matrix6<f64>,
        damping: Matrix6<f64>,
    },
}

impl TaskLaw {
    /// Whether the law commands joint rates (the kinematic model θ_{k+1} = θ_k + dt θ̇_k)
    /// instead of torques.
    pub fn is_velocity(&self) -> bool {
        matches!(self, TaskLaw::VelocityPi { .. })
    }

    /// The law's name in the book, for messages (a caller with its own name for the law, such
    /// as a Python class, renames it in the message).
    pub fn name(&self) -> &'static str {
        match self {
            TaskLaw::VelocityPi { .. } => "task velocity PI control",
            TaskLaw::ComputedTorque { .. } => "task-space computed torque",
            TaskLaw::Force { .. } => "force control",
            TaskLaw::Hybrid { .. } => "hybrid motion-force control",
            TaskLaw::Impedance { .. } => "impedance control",
        }
    }

    /// The constraint rows of hybrid control from a k × 6 row-major slice (1 ≤ k ≤ 6).
    pub fn constraint_rows(rows: &[f64]) -> Result<(Matrix6<f64>, usize)> {
        let k = rows.len() / 6;
        if !rows.len().is_multiple_of(6) || !(1..=6).contains(&k) {
            return Err(MrError::shape(
                "constraints",
                "(k, 6) rows with 1 <= k <= 6",
                format!("{} values", rows.len()),
            ));
        }
        if rows.iter().any(|x| !x.is_finite()) {
            return Err(MrError::non_finite("constraints"));
        }
        let mut a = Matrix6::zeros();
        for r in 0..k {
            for c in 0..6 {
                a[(r, c)] = rows[r * 6 + c];
            }
        }
        Ok((a, k))
    }
}

/// A task-space controller: the law, the controller's model of the robot and its gravity.
#[derive(Debug, Clone)]
pub struct TaskController<'a> {
    pub law: TaskLaw,
    /// The controller's model (kinematics; mass properties for the torque laws).
    pub model: &'a OpenChain,
    /// The controller's gravity.
    pub g: Vector3<f64>,
}

/// One reference sample: X_d, its body twist V_d and derivative V̇_d, and the desired wrench
/// F_d (each optional; a law that needs a missing part reports it).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TaskSample {
    pub x: Option<Matrix4<f64>>,
    pub v: Option<Vector6<f64>>,
    pub dv: Option<Vector6<f64>>,
    pub f: Option<Vector6<f64>>,
}

/// Left Riemann sum over the call times (the Python `Controller._integral`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Riemann {
    sum: Vector6<f64>,
    last: Option<(f64, Vector6<f64>)>,
}

impl Riemann {
    /// The integral up to t (before adding e), then remember (t, e).
    fn next(&mut self, t: f64, e: &Vector6<f64>) -> Vector6<f64> {
        match self.last {
            None => self.sum = Vector6::zeros(),
            Some((t0, e0)) => self.sum += e0 * (t - t0),
        }
        self.last = Some((t, *e));
        self.sum
    }
}

/// The controller's memory: its integrators (reset at the start of a run).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TaskState {
    eint: Riemann,
    fint: Riemann,
    /// The last configuration error X_e.
    pub last_error: Vector6<f64>,
}

impl TaskState {
    /// Cleared integrators.
    pub fn new() -> Self {
        Self::default()
    }
}

/// Buffers of the task-space laws for an n-joint model (sized once, reused every step).
#[derive(Debug, Clone, Default)]
pub struct TaskWorkspace {
    n: usize,
    /// The model's dynamics workspace.
    pub dynamics: Workspace,
    jac: Vec<Vector6<f64>>,
    mass: Vec<f64>,
    /// M̃⁻¹ J_bᵀ, n × 6 row-major.
    mj: Vec<f64>,
    zeros: Vec<f64>,
    bias: Vec<f64>,
}

impl TaskWorkspace {
    /// Buffers for n joints.
    pub fn new(n: usize) -> Self {
        let mut w = TaskWorkspace::default();
        w.resize(n);
        w
    }

    fn resize(&mut self, n: usize) {
        // First, and always (a no-op once sized): a default workspace already has n = 0 and no
        // Jacobian columns, but its dynamics workspace still lacks the tip transform.
        self.dynamics.resize(n);
        if self.n == n && self.jac.len() == n {
            return;
        }
        self.n = n;
        self.jac = vec![Vector6::zeros(); n];
        self.mass = vec![0.0; n * n];
        self.mj = vec![0.0; n * 6];
        self.zeros = vec![0.0; n];
        self.bias = vec![0.0; n];
    }
}

/// `J x` for J given by its columns.
fn jmul(cols: &[Vector6<f64>], x: &[f64]) -> Vector6<f64> {
    let mut v = Vector6::zeros();
    for (c, xi) in cols.iter().zip(x) {
        v += c * *xi;
    }
    v
}

/// Moore-Penrose pseudo-inverse of a 6 × 6 matrix, as NumPy's `pinv` (SVD, singular values at
/// or below 1e-15 σ_max dropped). A well-conditioned matrix (1-norm condition number below 1e6,
/// measured on the computed inverse) is simply inverted by LU, a few times cheaper than the SVD
/// and equal to the pseudo-inverse up to rounding (relative 1e-16 times the condition number).
fn pinv6(m: &Matrix6<f64>) -> Result<Matrix6<f64>> {
    if let Some(inv) = m.try_inverse() {
        let cond = norm1(m) * norm1(&inv);
        if cond.is_finite() && cond < 1e6 {
            return Ok(inv);
        }
    }
    // Checked: a non-finite matrix (a diverged or overflowed run) is an error, not an endless
    // SVD (see `crate::linalg`).
    crate::linalg::pinv(m, 1e-15, "task-space control")
}

/// The 1-norm (largest column sum of absolute values).
fn norm1(m: &Matrix6<f64>) -> f64 {
    m.column_iter()
        .map(|c| c.iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// `M x = b` for the n columns of `b` (6 of them, Jᵀ) by an in-place Cholesky factorisation
/// of the row-major n × n `m` (destroyed); the solution (n × 6 row-major) goes to `out`.
fn cholesky_solve_jt(m: &mut [f64], n: usize, jac: &[Vector6<f64>], out: &mut [f64]) -> Result<()> {
    for j in 0..n {
        let mut s = m[j * n + j];
        for k in 0..j {
            s -= m[j * n + k] * m[j * n + k];
        }
        if !(s > 0.0) {
            return Err(MrError::numerical(
                "task-space control: the model's mass matrix is not positive definite",
            ));
        }
        let d = s.sqrt();
        m[j * n + j] = d;
        for i in j + 1..n {
            let mut s = m[i * n + j];
            for k in 0..j {
                s -= m[i * n + k] * m[j * n + k];
            }
            m[i * n + j] = s / d;
        }
    }
    for c in 0..6 {
        // forward: L y = (Jᵀ)_c, whose entry i is J[c, i]
        for i in 0..n {
            let mut s = jac[i][c];
            for k in 0..i {
                s -= m[i * n + k] * out[k * 6 + c];
            }
            out[i * 6 + c] = s / m[i * n + i];
        }
        // backward: Lᵀ x = y
        for i in (0..n).rev() {
            let mut s = out[i * 6 + c];
            for k in i + 1..n {
                s -= m[k * n + i] * out[k * 6 + c];
            }
            out[i * 6 + c] = s / m[i * n + i];
        }
    }
    Ok(())
}

/// (X_e, X⁻¹ X_d) with [X_e] = log(X⁻¹ X_d) (eq. 11.16).
pub(crate) fn x_err(x: &Matrix4<f64>, xd: &Matrix4<f64>) -> Result<(Vector6<f64>, Matrix4<f64>)> {
    let xbd = se3::inverse(x) * xd;
    se3::check(&xbd, "T")?;
    Ok((se3::log(&xbd), xbd))
}

fn need<T: Copy>(v: Option<T>, part: &str, law: &TaskLaw) -> Result<T> {
    v.ok_or_else(|| {
        MrError::invalid(
            "reference",
            format!("{} needs the reference's '{part}'", law.name()),
        )
    })
}

impl TaskController<'_> {
    fn inertias(&self) -> Result<&LinkInertias> {
        self.model.require_inertias()
    }

    /// J_b(θ) into `ws.jac`.
    fn jacobian(&self, ws: &mut TaskWorkspace, theta: &[f64]) -> Result<()> {
        jacobian_body(self.model, theta, &mut ws.jac)
    }

    /// Λ̃ = (J_b M̃⁻¹ J_bᵀ)⁺, h̃ = RNEA(θ, θ̇, 0, g̃) into `ws.bias`, and J̇_b θ̇, once `ws.jac`
    /// holds J_b(θ).
    fn terms(
        &self,
        ws: &mut TaskWorkspace,
        theta: &[f64],
        dtheta: &[f64],
    ) -> Result<(Matrix6<f64>, Vector6<f64>)> {
        let li = self.inertias()?;
        let n = ws.n;
        ws.dynamics.link_transforms(li, theta);
        crba_unchecked(li, &mut ws.dynamics, &mut ws.mass);
        cholesky_solve_jt(&mut ws.mass, n, &ws.jac, &mut ws.mj)?;
        let mut a6 = Matrix6::zeros();
        for r in 0..6 {
            for c in 0..6 {
                let mut s = 0.0;
                for i in 0..n {
                    s += ws.jac[i][r] * ws.mj[i * 6 + c];
                }
                a6[(r, c)] = s;
            }
        }
        let lam = pinv6(&a6)?;
        rnea_unchecked(
            li,
            &mut ws.dynamics,
            dtheta,
            &ws.zeros,
            &self.g,
            None,
            &mut ws.bias,
        );
        let djdq = Self::dj_dtheta(ws, dtheta);
        Ok((lam, djdq))
    }

    /// J̇_b θ̇ exactly, once `ws.jac` holds J_b: with ∂J_bi/∂θ_j = [ad_{J_bi}] J_bj for j > i
    /// (and 0 for j ≤ i; differentiate eq. 5.18), J̇_b θ̇ = Σ_i [ad_{J_bi θ̇_i}] Σ_{j>i} J_bj θ̇_j.
    fn dj_dtheta(ws: &TaskWorkspace, dtheta: &[f64]) -> Vector6<f64> {
        let mut acc = Vector6::zeros();
        let mut d = Vector6::zeros();
        for i in (0..ws.n).rev() {
            let ci = ws.jac[i] * dtheta[i];
            d += bracket(&ci, &acc);
            acc += ci;
        }
        d
    }

    /// The commanded acceleration a of eq. 11.37 with (X_e, V_e, V_b), once `ws.jac` holds J_b.
    #[allow(clippy::too_many_arguments)]
    fn motion(
        &self,
        st: &mut TaskState,
        ws: &TaskWorkspace,
        t: f64,
        theta: &[f64],
        dtheta: &[f64],
        r: &TaskSample,
        gains: (&Matrix6<f64>, &Matrix6<f64>, &Matrix6<f64>),
    ) -> Result<(Vector6<f64>, Vector6<f64>, Vector6<f64>)> {
        let xd = need(r.x, "X", &self.law)?;
        let x = fk_space_unchecked(self.model, theta);
        let (xe, xbd) = x_err(&x, &xd)?;
        let ad = se3::adjoint(&xbd);
        let vd = match &r.v {
            Some(v) => ad * v,
            None => Vector6::zeros(),
        };
        let v = jmul(&ws.jac, dtheta);
        let ve = vd - v;
        let (kp, ki, kd) = gains;
        let mut a = kp * xe + ki * st.eint.next(t, &xe) + kd * ve;
        if let Some(dv) = &r.dv {
            a = a + ad * dv - se3::ad(&v) * vd;
        } else if r.v.is_some() {
            a -= se3::ad(&v) * vd;
        }
        st.last_error = xe;
        Ok((a, xe, ve))
    }

    /// `Jᵀ f + bias` into `out`.
    fn jt_plus(ws: &TaskWorkspace, f: &Vector6<f64>, bias: &[f64], out: &mut [f64]) {
        for i in 0..ws.n {
            out[i] = ws.jac[i].dot(f) + bias[i];
        }
    }

    /// The command (torques, or joint rates for [`TaskLaw::VelocityPi`]) at time t for the
    /// measured state and wrench, written into `out` (n entries). `st` carries the integrators
    /// from call to call.
    #[allow(clippy::too_many_arguments)]
    pub fn command(
        &self,
        st: &mut TaskState,
        ws: &mut TaskWorkspace,
        t: f64,
        theta: &[f64],
        dtheta: &[f64],
        wrench: Option<&Vector6<f64>>,
        r: &TaskSample,
        out: &mut [f64],
    ) -> Result<()> {
        let n = self.model.dof();
        ws.resize(n);
        for (name, v) in [("theta", theta), ("dtheta", dtheta), ("out", &*out)] {
            if v.len() != n {
                return Err(MrError::shape(
                    name,
                    format!("({n},) joint values"),
                    format!("({},)", v.len()),
                ));
            }
        }
        self.jacobian(ws, theta)?;
        let w = wrench.copied().unwrap_or_else(Vector6::zeros);
        match &self.law {
            TaskLaw::VelocityPi { kp, ki } => {
                let xd = need(r.x, "X", &self.law)?;
                let x = fk_space_unchecked(self.model, theta);
                let (xe, xbd) = x_err(&x, &xd)?;
                st.last_error = xe;
                let mut v = kp * xe + ki * st.eint.next(t, &xe);
                if let Some(vd) = &r.v {
                    v += se3::adjoint(&xbd) * vd;
                }
                pinv_apply(&ws.jac, &v, out)?;
            }
            TaskLaw::ComputedTorque { kp, ki, kd } => {
                let (lam, djdq) = self.terms(ws, theta, dtheta)?;
                let (a, _, _) = self.motion(st, ws, t, theta, dtheta, r, (kp, ki, kd))?;
                let f = lam * (a - djdq);
                Self::jt_plus(ws, &f, &ws.bias, out);
            }
            TaskLaw::Force { kfp, kfi, kv } => {
                let fd = need(r.f, "F", &self.law)?;
                let fe = fd - w;
                let mut cmd = fd + kfp * fe + kfi * st.eint.next(t, &fe);
                cmd -= kv * jmul(&ws.jac, dtheta);
                let li = self.inertias()?;
                ws.dynamics.link_transforms(li, theta);
                rnea_unchecked(
                    li,
                    &mut ws.dynamics,
                    &ws.zeros,
                    &ws.zeros,
                    &self.g,
                    None,
                    &mut ws.bias,
                );
                // Indexes several per-joint arrays in step; clearer than a zip of iterators.
                #[allow(clippy::needless_range_loop)]
                for i in 0..n {
                    out[i] = ws.bias[i] + ws.jac[i].dot(&cmd);
                }
            }
            TaskLaw::Hybrid {
                a: am,
                k,
                kp,
                ki,
                kd,
                kfp,
                kfi,
            } => {
                let (lam, djdq) = self.terms(ws, theta, dtheta)?;
                let p = projection(&lam, am, *k)?;
                let a = if r.x.is_some() {
                    self.motion(st, ws, t, theta, dtheta, r, (kp, ki, kd))?.0
                } else {
                    -(kd * jmul(&ws.jac, dtheta))
                };
                let fd = r.f.unwrap_or_else(Vector6::zeros);
                let fe = fd - w;
                let fcmd = fd + kfp * fe + kfi * st.fint.next(t, &fe);
                let f = p * (lam * (a - djdq)) + (Matrix6::identity() - p) * fcmd;
                Self::jt_plus(ws, &f, &ws.bias, out);
            }
            TaskLaw::Impedance { stiffness, damping } => {
                let (lam, djdq) = self.terms(ws, theta, dtheta)?;
                let z = Matrix6::zeros();
                let (a, xe, ve) = self.motion(st, ws, t, theta, dtheta, r, (&z, &z, &z))?;
                let f = lam * (a - djdq) + stiffness * xe + damping * ve;
                Self::jt_plus(ws, &f, &ws.bias, out);
            }
        }
        Ok(())
    }
}

/// P(θ) = I − Aᵀ (A Λ⁻¹ Aᵀ)⁻¹ A Λ⁻¹ (eq. 11.63) for the first k rows of `am`: the k × k system
/// is solved inside a 6 × 6 one padded with the identity (block diagonal, so LU never mixes the
/// blocks), without allocation.
pub fn projection(lam: &Matrix6<f64>, am: &Matrix6<f64>, k: usize) -> Result<Matrix6<f64>> {
    let li = lam.try_inverse().ok_or_else(|| {
        MrError::numerical("hybrid control: the task-space mass matrix is singular")
    })?;
    let ali = am * li;
    let mut s = ali * am.transpose();
    for i in k..6 {
        s[(i, i)] = 1.0;
    }
    let x = s.lu().solve(&ali).ok_or_else(|| {
        MrError::numerical("hybrid control: A Λ⁻¹ Aᵀ is singular (dependent constraint rows)")
    })?;
    Ok(Matrix6::identity() - am.transpose() * x)
}

/// θ̇ = J⁺ v (NumPy `pinv` semantics, see [`pinv6`]). For n < 6 J is padded with zero columns
/// to a 6 × 6 matrix (whose pseudo-inverse is J⁺ over zero rows; always the SVD branch).
fn pinv_apply(cols: &[Vector6<f64>], v: &Vector6<f64>, out: &mut [f64]) -> Result<()> {
    let n = cols.len();
    if n <= 6 {
        let mut j = Matrix6::zeros();
        for (i, c) in cols.iter().enumerate() {
            j.set_column(i, c);
        }
        let x = pinv6(&j)? * v;
        out.copy_from_slice(&x.as_slice()[..n]);
    } else {
        let j = DMatrix::from_fn(6, n, |r, c| cols[c][r]);
        let jp = crate::linalg::pinv(&j, 1e-15, "task-space control")?;
        for i in 0..n {
            out[i] = (0..6).map(|r| jp[(i, r)] * v[r]).sum();
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn arm() -> OpenChain {
        // a planar 2R arm with unit links and point-like masses, about z
        let mut m = Matrix4::identity();
        m[(0, 3)] = 2.0;
        let s = vec![
            Vector6::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0),
            Vector6::new(0.0, 0.0, 1.0, 0.0, -1.0, 0.0),
        ];
        let mut m1 = Matrix4::identity();
        m1[(0, 3)] = 1.0;
        let g = Matrix6::from_diagonal(&Vector6::new(0.01, 0.01, 0.01, 1.0, 1.0, 1.0));
        OpenChain::from_space(m, s, false)
            .unwrap()
            .with_inertias(vec![m1, m1, Matrix4::identity()], vec![g, g])
            .unwrap()
    }

    #[test]
    fn projection_is_a_projection_removing_constraint_wrenches() {
        let mut lam = Matrix6::<f64>::identity();
        lam[(0, 1)] = 0.3;
        lam[(1, 0)] = 0.3;
        lam[(4, 4)] = 2.5;
        let (a, k) =
            TaskLaw::constraint_rows(&[0., 0., 0., 0., 0., 1., 1., 0., 0., 0., 0., 0.]).unwrap();
        let p = projection(&lam, &a, k).unwrap();
        assert!((p * p - p).norm() < 1e-12);
        assert!((p * a.transpose()).norm() < 1e-12);
        assert!((p.trace() - 4.0).abs() < 1e-12);
    }

    #[test]
    fn pinv6_is_the_inverse_when_well_conditioned_and_svd_otherwise() {
        let mut m = Matrix6::<f64>::identity() * 2.0;
        m[(0, 5)] = 0.7;
        m[(5, 0)] = 0.7;
        assert!((pinv6(&m).unwrap() * m - Matrix6::identity()).norm() < 1e-14);
        // rank 5: the pseudo-inverse (Penrose conditions), not an inverse
        m[(3, 3)] = 0.0;
        let p = pinv6(&m).unwrap();
        assert!((m * p * m - m).norm() < 1e-12);
        assert!((p * m * p - p).norm() < 1e-12);
        assert!(p[(3, 3)].abs() < 1e-12);
    }

    #[test]
    fn riemann_sum_is_left_sum_over_call_times() {
        let mut r = Riemann::default();
        let e = |x: f64| Vector6::repeat(x);
        assert_eq!(r.next(0.0, &e(1.0)), Vector6::zeros());
        assert_eq!(r.next(0.5, &e(2.0)), e(0.5));
        assert_eq!(r.next(1.5, &e(0.0)), e(2.5));
    }

    #[test]
    fn cholesky_solve_matches_lu() {
        let m0 = [4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 2.0];
        let jac: Vec<Vector6<f64>> = (0..3)
            .map(|i| Vector6::from_fn(|r, _| (r + 2 * i) as f64 * 0.3 - 1.0))
            .collect();
        let mut m = m0;
        let mut out = [0.0; 18];
        cholesky_solve_jt(&mut m, 3, &jac, &mut out).unwrap();
        let mm = nalgebra::Matrix3::from_row_slice(&m0);
        for c in 0..6 {
            let b = nalgebra::Vector3::new(jac[0][c], jac[1][c], jac[2][c]);
            let x = mm.lu().solve(&b).unwrap();
            for i in 0..3 {
                assert!((x[i] - out[i * 6 + c]).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn dj_dtheta_matches_central_difference() {
        let chain = arm();
        let mut ws = TaskWorkspace::new(2);
        let (th, dth) = ([0.4, -0.7], [1.3, 0.6]);
        let h = 1e-5;
        let mut jp = vec![Vector6::zeros(); 2];
        let mut jm = vec![Vector6::zeros(); 2];
        let thp: Vec<f64> = (0..2).map(|i| th[i] + h * dth[i]).collect();
        let thm: Vec<f64> = (0..2).map(|i| th[i] - h * dth[i]).collect();
        jacobian_body(&chain, &thp, &mut jp).unwrap();
        jacobian_body(&chain, &thm, &mut jm).unwrap();
        let fd = ((jp[0] - jm[0]) * dth[0] + (jp[1] - jm[1]) * dth[1]) / (2.0 * h);
        jacobian_body(&chain, &th, &mut ws.jac).unwrap();
        let d = TaskController::dj_dtheta(&ws, &dth);
        assert!(d.norm() > 0.1);
        assert!((d - fd).norm() < 1e-8, "{d} vs {fd}");
    }

    #[test]
    fn zero_joint_model_commands_nothing() {
        // A 0-joint chain (the tip fixed to the base): every law gives an empty command, no
        // out-of-bounds index on the workspace of a default-sized TaskWorkspace.
        let chain = OpenChain::from_space(Matrix4::identity(), vec![], false)
            .unwrap()
            .with_inertias(vec![Matrix4::identity()], vec![])
            .unwrap();
        let i6 = Matrix6::identity();
        for law in [
            TaskLaw::ComputedTorque {
                kp: i6,
                ki: i6,
                kd: i6,
            },
            TaskLaw::Force {
                kfp: i6,
                kfi: i6,
                kv: i6,
            },
            TaskLaw::Impedance {
                stiffness: i6,
                damping: i6,
            },
        ] {
            let ctrl = TaskController {
                law,
                model: &chain,
                g: Vector3::new(0.0, 0.0, -9.81),
            };
            let r = TaskSample {
                x: Some(Matrix4::identity()),
                f: Some(Vector6::zeros()),
                ..TaskSample::default()
            };
            let mut out: [f64; 0] = [];
            ctrl.command(
                &mut TaskState::new(),
                &mut TaskWorkspace::default(),
                0.0,
                &[],
                &[],
                None,
                &r,
                &mut out,
            )
            .unwrap();
        }
    }

    #[test]
    fn missing_reference_part_is_named() {
        let chain = arm();
        let ctrl = TaskController {
            law: TaskLaw::Force {
                kfp: Matrix6::identity(),
                kfi: Matrix6::zeros(),
                kv: Matrix6::zeros(),
            },
            model: &chain,
            g: Vector3::zeros(),
        };
        let mut out = [0.0; 2];
        let e = ctrl
            .command(
                &mut TaskState::new(),
                &mut TaskWorkspace::new(2),
                0.0,
                &[0.1, 0.2],
                &[0.0, 0.0],
                None,
                &TaskSample::default(),
                &mut out,
            )
            .unwrap_err();
        assert!(
            e.to_string()
                .contains("force control needs the reference's 'F'")
        );
    }
}
