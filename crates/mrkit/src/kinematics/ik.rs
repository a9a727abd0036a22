//! Inverse kinematics (book chapter 6).
//!
//! Two solvers:
//!
//! * [`ik_mr_body`] / [`ik_mr_space`]: the book's Newton-Raphson iteration (section 6.2.2,
//!   eq. 6.7), `θ ← θ + J_b⁺(θ) V_b` with `[V_b] = log(T_sb⁻¹(θ) T_sd)`, exactly as the reference
//!   `IKinBody` / `IKinSpace` (20 iterations at most, stop when ‖ω_b‖ ≤ ε_ω and ‖v_b‖ ≤ ε_v,
//!   NumPy's pseudo-inverse cut-off 1e-15 σ_max). They back the drop-in layer.
//! * [`ik`]: a robust solver for real use: Levenberg-Marquardt (damped least squares) with
//!   Nielsen's adaptive damping, joint limits, angle wrapping, seeded random restarts,
//!   orientation and position tolerances in rad and m, position-only targets and an iteration and
//!   time budget. It never fails with an error for an unreachable target: the result says it did
//!   not converge and holds the closest configuration found.
//!
//! # The robust solver
//!
//! The residual at θ is `e = (ω_e, (p_d − p)/L)`: `ω_e = log(R_d Rᵀ)` is the orientation error
//! in {s} (its norm is the rotation angle between R and R_d, in rad), `p_d − p` the position
//! error of the end-effector origin (in m) and L a length scale of the chain (so rotation and
//! translation are weighed alike whatever the units). The matching Jacobian is
//! `[J_sω ; (J_sv − [p] J_sω)/L]`, the space angular rows over the geometric position Jacobian
//! (section 5.1.1). Each iteration solves the damped normal equations in their 6 × 6
//! "push-through" form `Δθ = Jᵀ (J Jᵀ + μ I)⁻¹ e` (= `(JᵀJ + μI)⁻¹ Jᵀ e`) by a fixed-size Cholesky
//! factorisation, so an iteration costs one pass of forward kinematics and Jacobian and a 6 × 6
//! solve, whatever n, and allocates nothing. The step is projected onto the joint limits
//! (revolute joints are first shifted by multiples of 2π into their limits, or into (−π, π]
//! when unlimited; anything still outside is clamped), and accepted when the cost ½‖e‖²
//! decreases. The damping is `μ = λ ‖e‖²` (Yamashita-Fukushima 2001, Fan-Yuan 2005): it vanishes
//! with the residual, so the iteration becomes Gauss-Newton near a solution and converges
//! quadratically even where the solution is a singular configuration; λ shrinks by
//! max(1/3, 1 − (2ρ − 1)³) after an accepted step (ρ the gain ratio) and otherwise grows by
//! ν = 2, 4, 8, ... (Nielsen's rule, Madsen-Nielsen-Tingleff section 3.2). When a start
//! stalls (tiny steps, huge μ, or its iteration cap) a new start is drawn uniformly inside the
//! joint limits from a generator seeded by `seed`, so results are reproducible.

use std::f64::consts::PI;
use std::time::{Duration, Instant};

use nalgebra::{DMatrix, DVector, Matrix3, Matrix4, Matrix6, Vector3, Vector6};

use super::fk::{fk_body_raw, fk_space_raw};
use super::jacobian::{jacobian_body_raw, jacobian_space_fk, jacobian_space_raw};
use crate::error::{MrError, Result};
use crate::lie::{se3, so3};
use crate::model::{JointType, OpenChain};

// ---------------------------------------------------------------------------------------------
// The reference's Newton-Raphson (drop-in)
// ---------------------------------------------------------------------------------------------

// The reference's `MatrixLog6` as a twist, so that the drop-in iterates are the reference's
// (exact near a half turn, where the reference's formula loses its digits).
use crate::compat::log::log6 as mr_log6;

/// NumPy's `pinv(J) x` with its default cut-off: singular values ≤ 1e-15 σ_max are dropped.
/// A non-finite Jacobian or twist error (the iteration overflowed, e.g. for screw axes near
/// 1e200) stops the solve with an error naming `what`, as NumPy's `LinAlgError`.
fn pinv_apply(cols: &[Vector6<f64>], x: &Vector6<f64>, what: &str) -> Result<DVector<f64>> {
    let n = cols.len();
    crate::linalg::ensure_finite(what, x.iter())?;
    let j = DMatrix::from_fn(6, n, |r, c| cols[c][r]);
    let pinv = crate::linalg::pinv(&j, 1e-15, what)?;
    Ok(pinv * DVector::from_column_slice(x.as_slice()))
}

fn mr_err(v: &Vector6<f64>, eomg: f64, ev: f64) -> bool {
    let (w, lin) = se3::split(v);
    // Negated so that a NaN error never counts as converged.
    !(w.norm() <= eomg && lin.norm() <= ev)
}

/// The twist error `log(T_ab⁻¹ T)`, finite: a pose or an error that has overflowed (screw axes
/// or joint values near 1e150 and beyond) stops the solve.
fn mr_twist_error(tab: &Matrix4<f64>, t: &Matrix4<f64>, what: &str) -> Result<Vector6<f64>> {
    crate::linalg::ensure_finite(what, tab.iter())?;
    let v = mr_log6(&(se3::inverse(tab) * t));
    crate::linalg::ensure_finite(what, v.iter())?;
    Ok(v)
}

/// The reference `IKinBody` (book section 6.2.2): Newton-Raphson on the body twist error,
/// at most 20 iterations. Returns (θ, success). `blist` and `theta0` must have equal lengths.
pub fn ik_mr_body(
    blist: &[Vector6<f64>],
    m: &Matrix4<f64>,
    t: &Matrix4<f64>,
    theta0: &[f64],
    eomg: f64,
    ev: f64,
) -> Result<(Vec<f64>, bool)> {
    let n = blist.len();
    let mut theta = theta0.to_vec();
    let mut cols = vec![Vector6::zeros(); n];
    let mut vb = mr_twist_error(&fk_body_raw(m, blist, &theta), t, "IKinBody")?;
    let mut err = mr_err(&vb, eomg, ev);
    let mut i = 0;
    while err && i < 20 {
        jacobian_body_raw(blist, &theta, &mut cols);
        let d = pinv_apply(&cols, &vb, "IKinBody")?;
        for (th, dd) in theta.iter_mut().zip(d.iter()) {
            *th += dd;
        }
        i += 1;
        vb = mr_twist_error(&fk_body_raw(m, blist, &theta), t, "IKinBody")?;
        err = mr_err(&vb, eomg, ev);
    }
    Ok((theta, !err))
}

/// The reference `IKinSpace`: Newton-Raphson on the space twist error
/// `V_s = [Ad_{T_sb}] log(T_sb⁻¹ T_sd)`, at most 20 iterations. Returns (θ, success).
pub fn ik_mr_space(
    slist: &[Vector6<f64>],
    m: &Matrix4<f64>,
    t: &Matrix4<f64>,
    theta0: &[f64],
    eomg: f64,
    ev: f64,
) -> Result<(Vec<f64>, bool)> {
    let n = slist.len();
    let mut theta = theta0.to_vec();
    let mut cols = vec![Vector6::zeros(); n];
    let vs_of = |theta: &[f64]| -> Result<Vector6<f64>> {
        let tsb = fk_space_raw(m, slist, theta);
        Ok(se3::adjoint(&tsb) * mr_twist_error(&tsb, t, "IKinSpace")?)
    };
    let mut vs = vs_of(&theta)?;
    let mut err = mr_err(&vs, eomg, ev);
    let mut i = 0;
    while err && i < 20 {
        jacobian_space_raw(slist, &theta, &mut cols);
        let d = pinv_apply(&cols, &vs, "IKinSpace")?;
        for (th, dd) in theta.iter_mut().zip(d.iter()) {
            *th += dd;
        }
        i += 1;
        vs = vs_of(&theta)?;
        err = mr_err(&vs, eomg, ev);
    }
    Ok((theta, !err))
}

// ---------------------------------------------------------------------------------------------
// The robust solver
// ---------------------------------------------------------------------------------------------

/// Initial λ of the damping μ = λ‖e‖² (e is dimensionless: rad and position / length scale).
const LAMBDA_START: f64 = 1e-2;
/// A floor on μ so that J Jᵀ + μI stays positive definite when the residual is exactly zero in
/// some rows (fewer than 6 joints, position-only targets).
const MU_FLOOR: f64 = 1e-24;

/// Cost ½‖e‖² below which a start counts as close to a solution (see the per-start cap).
const NEAR_COST: f64 = 5e-9;

/// Options of [`ik`]. `Default` gives the documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct IkOptions {
    /// Orientation tolerance: the rotation angle between the reached and the target orientation
    /// (rad). Default 1e-9.
    pub tol_orientation: f64,
    /// Position tolerance: the distance between the reached and the target end-effector origin
    /// (m, or the chain's length unit). Default 1e-9.
    pub tol_position: f64,
    /// Only the position of the end-effector origin is a target; orientation is free.
    pub position_only: bool,
    /// Respect the joint limits (default true). When false, revolute angles are still wrapped
    /// into (−π, π].
    pub respect_limits: bool,
    /// Iterations allowed per start before it counts as stalled. Default 60.
    pub max_iterations_per_start: usize,
    /// Iterations allowed in total, over all starts. Default 3000.
    pub max_iterations: usize,
    /// Random restarts allowed after the first start. Default 100.
    pub max_restarts: usize,
    /// Seed of the restart generator (results are reproducible for a given seed).
    pub seed: u64,
    /// Wall-time budget; `None` means no limit.
    pub timeout: Option<Duration>,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            tol_orientation: 1e-9,
            tol_position: 1e-9,
            position_only: false,
            respect_limits: true,
            max_iterations_per_start: 60,
            max_iterations: 3000,
            max_restarts: 100,
            seed: 0,
            timeout: None,
        }
    }
}

impl IkOptions {
    /// Check the options: tolerances must be > 0 (or the solver could never stop).
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("tol_orientation", self.tol_orientation),
            ("tol_position", self.tol_position),
        ] {
            if !(v > 0.0) || v.is_nan() {
                return Err(MrError::invalid(
                    name,
                    format!("expected a tolerance > 0, got {v}"),
                ));
            }
        }
        if self.max_iterations_per_start == 0 {
            return Err(MrError::invalid(
                "max_iterations_per_start",
                "expected at least 1",
            ));
        }
        Ok(())
    }
}

/// The outcome of [`ik`].
#[derive(Debug, Clone, PartialEq)]
pub struct IkResult {
    /// The solution, or the closest configuration found when not converged; inside the joint
    /// limits when they are respected.
    pub theta: Vec<f64>,
    /// Both errors are within their tolerances (orientation ignored when position-only).
    pub converged: bool,
    /// Iterations used in total (each is one evaluation of FK and the Jacobian).
    pub iterations: usize,
    /// Random restarts used.
    pub restarts: usize,
    /// Rotation angle between reached and target orientation (rad).
    pub orientation_error: f64,
    /// Distance between reached and target end-effector origin.
    pub position_error: f64,
}

/// Scratch space of [`ik`] for one chain: allocated once, reused across solves.
#[derive(Debug, Clone)]
pub struct IkWorkspace {
    jac: Vec<Vector6<f64>>,
    jac_cand: Vec<Vector6<f64>>,
    theta: Vec<f64>,
    cand: Vec<f64>,
    step: Vec<f64>,
    best: Vec<f64>,
    /// Whether each joint takes part in the current step (false: held at a limit).
    free: Vec<bool>,
    /// How each joint is projected: revolute joints wrap by 2π, prismatic and helical
    /// (revolute with pitch, where θ + 2π is a different pose) only clamp.
    kinds: Vec<JointType>,
}

impl IkWorkspace {
    pub fn new(n: usize) -> Self {
        IkWorkspace {
            jac: vec![Vector6::zeros(); n],
            jac_cand: vec![Vector6::zeros(); n],
            theta: vec![0.0; n],
            cand: vec![0.0; n],
            step: vec![0.0; n],
            best: vec![0.0; n],
            free: vec![true; n],
            kinds: vec![JointType::Prismatic; n],
        }
    }
}

/// splitmix64: a small, fast, well-mixed generator for reproducible restarts.
struct SplitMix(u64);
impl SplitMix {
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// Wrap an angle into (hi − 2π, hi].
#[inline]
fn wrap_below(x: f64, hi: f64) -> f64 {
    let two_pi = 2.0 * PI;
    let k = ((x - hi) / two_pi).ceil();
    let y = x - k * two_pi;
    // Rounding may leave y a hair above hi.
    if y > hi { y - two_pi } else { y }
}

/// Bring joint value x into the joint's admissible set: revolute angles are shifted by
/// multiples of 2π into [lo, hi] when possible (into (−π, π] when unlimited), then anything
/// outside is clamped (to the bound nearest on the circle for revolute joints).
#[inline]
pub fn project_joint(kind: JointType, lo: f64, hi: f64, x: f64) -> f64 {
    match kind {
        JointType::Prismatic => x.clamp(lo, hi),
        JointType::Revolute => {
            if lo == f64::NEG_INFINITY && hi == f64::INFINITY {
                return wrap_below(x, PI);
            }
            if x >= lo && x <= hi {
                return x;
            }
            if hi == f64::INFINITY {
                return wrap_below(x, lo + 2.0 * PI);
            }
            if lo == f64::NEG_INFINITY {
                return wrap_below(x, hi);
            }
            // Both finite: the window (c − π, c + π] around the middle of the limits contains
            // [lo, hi] when the span is below 2π; wrap there, then clamp.
            if hi - lo >= 2.0 * PI {
                return wrap_below(x, hi).max(lo);
            }
            let c = 0.5 * (lo + hi);
            wrap_below(x, c + PI).clamp(lo, hi)
        }
    }
}

/// A length scale of the chain for weighing position against orientation errors: the largest
/// distance from {s} of the home end-effector origin and of the revolute joint axes (at least
/// a tiny positive value).
fn length_scale(chain: &OpenChain) -> f64 {
    let m = chain.home();
    let mut l = Vector3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]).norm();
    for s in chain.screws_space() {
        let (w, v) = se3::split(s);
        if w.norm_squared() > 0.0 {
            l = l.max(w.cross(&v).norm());
        }
    }
    if l > 0.0 && l.is_finite() { l } else { 1.0 }
}

struct Problem<'a> {
    chain: &'a OpenChain,
    rd: Matrix3<f64>,
    pd: Vector3<f64>,
    inv_l: f64,
    position_only: bool,
}

impl Problem<'_> {
    /// FK and Jacobian at θ into `jac` (rows transformed in place to the residual's Jacobian);
    /// returns the residual, the orientation error (rad) and the position error. A pose,
    /// Jacobian or residual that has overflowed (a chain or joint values near 1e150 and beyond)
    /// stops the solve with an error.
    #[inline]
    fn eval(&self, theta: &[f64], jac: &mut [Vector6<f64>]) -> Result<(Vector6<f64>, f64, f64)> {
        let t = jacobian_space_fk(self.chain, theta, jac);
        crate::linalg::ensure_finite("ik", t.iter())?;
        let (r, p) = se3::to_rp(&t);
        let dp = self.pd - p;
        let we = so3::log(&(self.rd * r.transpose()));
        for c in jac.iter_mut() {
            let w = Vector3::new(c[0], c[1], c[2]);
            let v = Vector3::new(c[3], c[4], c[5]) + w.cross(&p);
            if self.position_only {
                *c = Vector6::new(
                    0.0,
                    0.0,
                    0.0,
                    v.x * self.inv_l,
                    v.y * self.inv_l,
                    v.z * self.inv_l,
                );
            } else {
                *c = Vector6::new(
                    w.x,
                    w.y,
                    w.z,
                    v.x * self.inv_l,
                    v.y * self.inv_l,
                    v.z * self.inv_l,
                );
            }
        }
        let e = if self.position_only {
            Vector6::new(
                0.0,
                0.0,
                0.0,
                dp.x * self.inv_l,
                dp.y * self.inv_l,
                dp.z * self.inv_l,
            )
        } else {
            Vector6::new(
                we.x,
                we.y,
                we.z,
                dp.x * self.inv_l,
                dp.y * self.inv_l,
                dp.z * self.inv_l,
            )
        };
        crate::linalg::ensure_finite("ik", e.iter().chain(jac.iter().flat_map(|c| c.iter())))?;
        Ok((e, we.norm(), dp.norm()))
    }
}

/// Robust inverse kinematics of `chain` for the target `t_target` (module documentation).
///
/// `theta0` is the first guess (projected into the limits); `None` starts from a seeded random
/// configuration. `ws` must have been made for this chain's dof.
pub fn ik(
    chain: &OpenChain,
    t_target: &Matrix4<f64>,
    theta0: Option<&[f64]>,
    opts: &IkOptions,
    ws: &mut IkWorkspace,
) -> Result<IkResult> {
    let n = chain.dof();
    opts.validate()?;
    if t_target.iter().any(|x| !x.is_finite()) {
        return Err(MrError::non_finite("T_target"));
    }
    if !opts.position_only && !se3::is_member(t_target, crate::tol::GROUP_MEMBERSHIP) {
        return Err(MrError::NotInGroup {
            arg: "T_target".into(),
            group: "SE(3)",
            distance: se3::distance(t_target),
        });
    }
    if let Some(t0) = theta0 {
        chain.check_joint_vector("theta0", t0)?;
    }
    if ws.theta.len() != n {
        *ws = IkWorkspace::new(n);
    }
    let (rd, pd) = se3::to_rp(t_target);
    let prob = Problem {
        chain,
        rd: if opts.position_only {
            Matrix3::identity()
        } else {
            so3::project(&rd)
        },
        pd,
        inv_l: 1.0 / length_scale(chain),
        position_only: opts.position_only,
    };
    let joints = chain.joints();
    for (k, (j, s)) in ws
        .kinds
        .iter_mut()
        .zip(joints.iter().zip(chain.screws_space()))
    {
        let (w, v) = se3::split(s);
        *k = if j.kind == JointType::Revolute && w.dot(&v).abs() <= 1e-12 * (1.0 + v.norm()) {
            JointType::Revolute
        } else {
            JointType::Prismatic
        };
    }
    let bounds = |i: usize| -> (f64, f64) {
        if opts.respect_limits {
            (joints[i].lower, joints[i].upper)
        } else {
            (f64::NEG_INFINITY, f64::INFINITY)
        }
    };
    let scale = 1.0 / prob.inv_l;
    let mut rng = SplitMix(opts.seed ^ 0x5DEE_CE66_D1CE_5EED);
    let started = Instant::now();
    let timed_out = |opts: &IkOptions| opts.timeout.is_some_and(|d| started.elapsed() > d);
    let draw = |rng: &mut SplitMix, out: &mut [f64]| {
        for (i, o) in out.iter_mut().enumerate() {
            let (lo, hi) = bounds(i);
            let width = match joints[i].kind {
                JointType::Revolute => 2.0 * PI,
                JointType::Prismatic => 2.0 * scale,
            };
            let (a, b) = match (lo.is_finite(), hi.is_finite()) {
                (true, true) => (lo, hi.min(lo + width)),
                (true, false) => (lo, lo + width),
                (false, true) => (hi - width, hi),
                (false, false) => (-0.5 * width, 0.5 * width),
            };
            *o = a + (b - a) * rng.next_f64();
        }
    };

    let mut best_cost = f64::INFINITY;
    let mut best_err = (f64::INFINITY, f64::INFINITY);
    let mut total = 0usize;
    let mut restarts = 0usize;
    let done = |we: f64, pe: f64| {
        pe <= opts.tol_position && (opts.position_only || we <= opts.tol_orientation)
    };

    loop {
        // A start: the given guess first, random configurations afterwards.
        match (restarts, theta0) {
            (0, Some(t0)) => ws.theta.copy_from_slice(t0),
            _ => draw(&mut rng, &mut ws.theta),
        }
        for i in 0..n {
            let (lo, hi) = bounds(i);
            ws.theta[i] = project_joint(ws.kinds[i], lo, hi, ws.theta[i]);
        }
        let (mut e, mut we, mut pe) = prob.eval(&ws.theta, &mut ws.jac)?;
        total += 1;
        let mut cost = 0.5 * e.norm_squared();
        // μ = λ ‖e‖²: the damping vanishes with the residual, which keeps the convergence
        // quadratic even where the solution is a singular configuration (Yamashita-Fukushima
        // 2001, Fan-Yuan 2005); λ adapts by Nielsen's rule.
        let mut lambda = LAMBDA_START;
        let mut nu = 2.0;
        let mut iters = 0usize;
        let mut converged = done(we, pe);
        while !converged && total < opts.max_iterations {
            // A start close to a solution (‖e‖ < 1e-4) may crawl along the valley of a
            // near-singular target: give it up to 5 times the per-start budget.
            let cap = if cost < NEAR_COST {
                // Saturating: the per-start cap is a user count (up to 2^64 − 1).
                opts.max_iterations_per_start.saturating_mul(5)
            } else {
                opts.max_iterations_per_start
            };
            if iters >= cap {
                break;
            }
            if timed_out(opts) {
                break;
            }
            iters += 1;
            let mu = lambda * 2.0 * cost + MU_FLOOR;
            // Joints held at a limit (an active set of one pass): a joint whose limits coincide
            // never moves, and a joint whose step the projection onto the limits undoes is held
            // for this step and the step solved again without it, so the other joints do the
            // work (otherwise a held joint's share of the step is lost at every iteration and
            // the solver stalls).
            for i in 0..n {
                let (lo, hi) = bounds(i);
                ws.free[i] = !(hi <= lo);
            }
            let mut solved = true;
            for pass in 0..2 {
                let mut a = Matrix6::zeros();
                for (c, _) in ws.jac.iter().zip(&ws.free).filter(|(_, f)| **f) {
                    a += c * c.transpose();
                }
                for k in 0..6 {
                    a[(k, k)] += mu;
                }
                let Some(ch) = a.cholesky() else {
                    solved = false;
                    break;
                };
                let y = ch.solve(&e);
                let mut held = false;
                for i in 0..n {
                    let d = if ws.free[i] { ws.jac[i].dot(&y) } else { 0.0 };
                    ws.step[i] = d;
                    let (lo, hi) = bounds(i);
                    ws.cand[i] = project_joint(ws.kinds[i], lo, hi, ws.theta[i] + d);
                    if pass == 0
                        && ws.free[i]
                        && d != 0.0
                        && (ws.cand[i] - ws.theta[i]).abs() <= 1e-3 * d.abs()
                    {
                        ws.free[i] = false;
                        held = true;
                    }
                }
                if !held {
                    break;
                }
            }
            if !solved {
                lambda *= nu;
                nu *= 2.0;
                continue;
            }
            // Δ = Jᵀ y over the free joints; predicted reduction ½ Δᵀ(μΔ + Jᵀe).
            let mut pred = 0.0;
            let mut step_norm2 = 0.0;
            for i in 0..n {
                let d = ws.step[i];
                pred += d * (mu * d + ws.jac[i].dot(&e));
                step_norm2 += d * d;
            }
            pred *= 0.5;
            let (e2, we2, pe2) = prob.eval(&ws.cand, &mut ws.jac_cand)?;
            total += 1;
            let cost2 = 0.5 * e2.norm_squared();
            if cost2 < cost {
                let rho = if pred > 0.0 {
                    (cost - cost2) / pred
                } else {
                    1.0
                };
                std::mem::swap(&mut ws.theta, &mut ws.cand);
                std::mem::swap(&mut ws.jac, &mut ws.jac_cand);
                e = e2;
                we = we2;
                pe = pe2;
                cost = cost2;
                lambda *= (1.0 - (2.0 * rho - 1.0).powi(3)).max(1.0 / 3.0);
                nu = 2.0;
                converged = done(we, pe);
            } else {
                lambda *= nu;
                nu *= 2.0;
            }
            // Stalled: the damping has exploded or the steps vanish without reaching the target
            // (a local minimum, or a target out of reach).
            if lambda > 1e16 || step_norm2 < 1e-28 {
                break;
            }
        }
        // The first start always sets the best (its cost may be infinite for a target near
        // 1e308), so a result never carries a configuration left in `ws` by an earlier solve.
        if converged || cost < best_cost || (restarts == 0 && best_cost == f64::INFINITY) {
            best_cost = cost;
            best_err = (we, pe);
            ws.best.copy_from_slice(&ws.theta);
        }
        if converged {
            return Ok(IkResult {
                theta: ws.best.clone(),
                converged: true,
                iterations: total,
                restarts,
                orientation_error: we,
                position_error: pe,
            });
        }
        if restarts >= opts.max_restarts || total >= opts.max_iterations || timed_out(opts) {
            break;
        }
        restarts += 1;
    }
    Ok(IkResult {
        theta: ws.best.clone(),
        converged: false,
        iterations: total,
        restarts,
        orientation_error: best_err.0,
        position_error: best_err.1,
    })
}
