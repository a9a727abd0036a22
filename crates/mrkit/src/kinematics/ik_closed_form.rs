//! Closed-form inverse kinematics on the product-of-exponentials model (book section 6.1):
//! every solution of `T = e^{[S1]θ1} ⋯ e^{[Sn]θn} M`, found from the geometry of the space screw
//! axes with the Paden-Kahan subproblems of [`super::subproblems`].
//!
//! The structures detected (tolerance [`GEOMETRY_TOL`]), one solver per file:
//!
//! - 6R **spherical wrist** (Pieper's condition), [`super::ik_closed_form_wrist`];
//! - 6R **three parallel axes** (the UR family), [`super::ik_closed_form_parallel`];
//! - 7R arms whose one redundant joint, fixed at a given value, leaves one of those
//!   ([`super::ik_closed_form_redundant`]): the iiwa of practice exercise 4.1, the WAM.
//!
//! Every candidate is checked by forward kinematics (composed from the angles' cosines and
//! sines as rotation–position pairs, `Solver6::reach_errors`; the three-parallel-axes solver
//! bounds the error itself through the middle factor `e2 e3 e4`, and the full product is
//! composed only for a candidate whose bound exceeds the tolerance), polished by Newton steps (the
//! fixed joint of a 7R arm held) when it misses T by more than [`REACH_TOL`], dropped if it
//! still misses, wrapped into the joint limits (dropped when no 2π shift fits) and
//! de-duplicated.
//!
//! [`ik_select`] is `OpenChain.ik`'s use of the closed form: the solution nearest to the
//! initial guess, with the numerical solver [`super::ik::ik`] as the fallback.
use std::f64::consts::{PI, TAU};

use nalgebra::{Matrix4, Matrix6, Vector6};

use super::fk::fk_space_unchecked;
use super::ik::{IkOptions, IkResult, IkWorkspace, project_joint};
pub use super::ik_closed_form_6r::GEOMETRY_TOL;
use super::ik_closed_form_6r::{Candidates, Solver6};
use super::ik_closed_form_redundant::Redundant;
use super::jacobian::jacobian_body;
use crate::error::{MrError, Result};
use crate::lie::{se3, so3};
use crate::model::{JointType, OpenChain};

/// A solution reaches T when every entry of `FK(θ) − T` is at most this (times `max(1, |p|)`).
pub const REACH_TOL: f64 = 1e-10;
/// Two solutions are the same when their joint values agree to this modulo 2π.
const SAME_TOL: f64 = 1e-7;

#[derive(Clone, Debug)]
enum Solver {
    Six(Box<Solver6>),
    Seven(Box<Redundant>),
}

/// A closed-form solver detected on a chain: see the module documentation.
#[derive(Clone, Debug)]
pub struct ClosedFormIk {
    solver: Solver,
}

impl ClosedFormIk {
    /// Detect the closed-form structure of `chain` (for a 7R chain with the redundant joint
    /// detected); `Err(reason)` when it admits none.
    pub fn detect(chain: &OpenChain) -> std::result::Result<Self, String> {
        Self::detect_with(chain, None)
    }

    /// [`ClosedFormIk::detect`], with the redundant joint of a 7R chain given (0-based index).
    pub fn detect_with(
        chain: &OpenChain,
        redundant_joint: Option<usize>,
    ) -> std::result::Result<Self, String> {
        let (s, m) = (chain.screws_space(), chain.home());
        let solver = match (s.len(), redundant_joint) {
            (7, j) => Solver::Seven(Box::new(Redundant::detect(s, m, j)?)),
            (6, Some(_)) => {
                return Err("a 6-joint chain has no redundant joint".into());
            }
            _ => Solver::Six(Box::new(Solver6::detect(s, m)?)),
        };
        Ok(ClosedFormIk { solver })
    }

    /// A short description of the solver: "spherical wrist" or "three parallel axes" (for a 7R
    /// chain, the structure left when the redundant joint is fixed).
    pub fn describe(&self) -> &'static str {
        match &self.solver {
            Solver::Six(s) => s.describe(),
            Solver::Seven(r) => r.describe(),
        }
    }

    /// The redundant joint of a 7R chain (0-based), `None` for a 6R chain.
    pub fn redundant_joint(&self) -> Option<usize> {
        match &self.solver {
            Solver::Six(_) => None,
            Solver::Seven(r) => Some(r.joint),
        }
    }

    /// The 6R solver of `t`: the chain's own, or for a 7R chain the one of the 6R chain left
    /// when the redundant joint is fixed at `q`.
    fn solver6(&self, q: f64) -> Result<std::borrow::Cow<'_, Solver6>> {
        match &self.solver {
            Solver::Six(s) => Ok(std::borrow::Cow::Borrowed(s)),
            Solver::Seven(r) => r
                .reduce(q)
                .map(std::borrow::Cow::Owned)
                .map_err(|m| MrError::invalid("redundancy", m)),
        }
    }
}

/// Up to 8 closed-form solutions of a chain of at most 7 joints, stored without allocation:
/// the caller-provided buffer of [`ik_all_into`].
#[derive(Clone, Debug)]
pub struct IkSolutions {
    n: usize,
    len: usize,
    theta: [[f64; 7]; 8],
}

impl Default for IkSolutions {
    fn default() -> Self {
        Self::new()
    }
}

impl IkSolutions {
    /// An empty buffer.
    pub fn new() -> Self {
        IkSolutions {
            n: 0,
            len: 0,
            theta: [[0.0; 7]; 8],
        }
    }

    /// The number of solutions.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there is no solution.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The number of joints of each solution.
    pub fn dof(&self) -> usize {
        self.n
    }

    /// Solution `i` (n joint values).
    pub fn get(&self, i: usize) -> &[f64] {
        &self.theta[i][..self.n]
    }

    /// The solutions in order.
    pub fn iter(&self) -> impl Iterator<Item = &[f64]> {
        self.theta[..self.len].iter().map(|t| &t[..self.n])
    }

    /// The solutions as vectors.
    pub fn to_vecs(&self) -> Vec<Vec<f64>> {
        self.iter().map(<[f64]>::to_vec).collect()
    }
}

/// Largest entry of `|FK(θ) − T|` over the top three rows.
fn reach_error(chain: &OpenChain, theta: &[f64], t: &Matrix4<f64>) -> f64 {
    let d = fk_space_unchecked(chain, theta) - t;
    d.fixed_view::<3, 4>(0, 0).amax()
}

/// Newton steps `Δθ = J_b⁺ log(FK(θ)⁻¹ T)` (section 6.2.2) on every joint but `fixed`, until
/// `θ` reaches `t` or 5 steps.
fn polish(
    chain: &OpenChain,
    theta: &mut [f64],
    t: &Matrix4<f64>,
    tol: f64,
    fixed: Option<usize>,
) -> bool {
    let mut cols = [Vector6::zeros(); 7];
    let n = theta.len();
    for _ in 0..5 {
        if reach_error(chain, theta, t) <= tol {
            return true;
        }
        let vb = se3::log(&(se3::inverse(&fk_space_unchecked(chain, theta)) * t));
        if jacobian_body(chain, theta, &mut cols[..n]).is_err() {
            return false;
        }
        let free: Vec<usize> = (0..n).filter(|&i| Some(i) != fixed).collect();
        let j = Matrix6::from_fn(|r, c| cols[free[c]][r]);
        let Ok(d) = j.svd(true, true).solve(&vb, 1e-12) else {
            return false;
        };
        for (&i, dt) in free.iter().zip(d.iter()) {
            theta[i] += dt;
        }
    }
    reach_error(chain, theta, t) <= tol
}

/// Wrap `θ` into `[lower, upper]`: the 2π shift of `θ` in `(−π, π]` if it fits, else the
/// smallest shift that fits; `None` when none does. The flag says whether the shifted value had
/// to be clamped onto a bound (by at most 1e-12), which changes the pose.
fn wrap_into(theta: f64, lower: f64, upper: f64) -> Option<(f64, bool)> {
    if theta > -PI && theta <= PI && theta >= lower && theta <= upper {
        return Some((theta, false));
    }
    let base = theta - TAU * ((theta + PI) / TAU).floor();
    let base = if base <= -PI { base + TAU } else { base };
    let eps = 1e-12;
    (0..8)
        .flat_map(|k| [k, -k])
        .map(|k| base + TAU * k as f64)
        .find(|&x| x >= lower - eps && x <= upper + eps)
        .map(|x| {
            let c = x.clamp(lower, upper);
            (c, c != x)
        })
}

/// Difference of two angles modulo 2π, in [0, π] (`|d − 2π|` without a remainder for the
/// differences `d` up to 3π that angles within (−π, π] or limits of ±2π give).
fn angle_diff(x: f64, y: f64) -> f64 {
    let d = (x - y).abs();
    if d <= PI {
        return d;
    }
    if d <= 3.0 * PI {
        return (d - TAU).abs();
    }
    let d = d.rem_euclid(TAU);
    d.min(TAU - d).min(PI)
}

/// Whether two joint vectors agree to [`SAME_TOL`] modulo 2π in every joint (stops at the
/// first joint that differs; the plain difference is tried before the modulo).
fn same_solution(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(x, y)| {
        let d = (x - y).abs();
        d <= SAME_TOL || (d > PI && angle_diff(*x, *y) <= SAME_TOL)
    })
}

/// The joint limits of joint `i`, or none when `respect_limits` is false.
fn bounds(chain: &OpenChain, i: usize, respect_limits: bool) -> (f64, f64) {
    let j = &chain.joints()[i];
    if respect_limits {
        (j.lower, j.upper)
    } else {
        (f64::NEG_INFINITY, f64::INFINITY)
    }
}

/// Check the target: finite and a rigid transform (argument `name`).
fn check_target(t: &Matrix4<f64>, name: &str) -> Result<()> {
    if t.iter().any(|x| !x.is_finite()) {
        return Err(MrError::non_finite(name));
    }
    se3::check(t, name)
}

/// The checked, wrapped, de-duplicated solutions (module documentation) into `out`; `t`
/// already checked.
fn solutions(
    solver: &ClosedFormIk,
    chain: &OpenChain,
    t: &Matrix4<f64>,
    redundancy: Option<f64>,
    respect_limits: bool,
    out: &mut IkSolutions,
) -> Result<()> {
    out.len = 0;
    out.n = chain.dof();
    let fixed = solver.redundant_joint();
    let q = match (fixed, redundancy) {
        (None, None) => 0.0,
        (None, Some(_)) => {
            return Err(MrError::invalid(
                "redundancy",
                "the chain has 6 joints and no redundant joint; leave redundancy out",
            ));
        }
        (Some(j), None) => {
            return Err(MrError::invalid(
                "redundancy",
                format!(
                    "a 7-joint chain needs the value of its redundant joint (joint {}, index {j})",
                    j + 1
                ),
            ));
        }
        (Some(j), Some(q)) => {
            if !q.is_finite() {
                return Err(MrError::non_finite("redundancy"));
            }
            let (lo, hi) = bounds(chain, j, respect_limits);
            match wrap_into(q, lo, hi) {
                Some((q, _)) => q,
                None => return Ok(()),
            }
        }
    };
    let tol = REACH_TOL * t.fixed_view::<3, 1>(0, 3).amax().max(1.0);
    let s6 = solver.solver6(q)?;
    let mut cands = Candidates::new();
    s6.candidates(t, &mut cands);
    let errors = s6.reach_errors(&cands, t, tol);
    let n = chain.dof();
    out.n = n;
    let mut limits = [(0.0, 0.0); 7];
    for (i, l) in limits[..n].iter_mut().enumerate() {
        *l = bounds(chain, i, respect_limits);
    }
    'cand: for (c, &error) in cands.as_slice().iter().zip(&errors) {
        // The six angles, with the fixed joint's value inserted for a 7R chain.
        let mut th = [0.0; 7];
        let j = fixed.unwrap_or(6);
        for (i, a) in c.iter().enumerate() {
            th[i + usize::from(i >= j)] = a.theta;
        }
        th[j] = q;
        let th = &mut th[..n];
        if th.iter().any(|x| !x.is_finite()) {
            continue;
        }
        // The check by FK from the angles' cosines and sines (the 6R chain of a 7R arm with
        // its redundant joint fixed has the same FK, eq. 3.85); Newton steps when it misses.
        let reached = error <= tol;
        if !reached && !polish(chain, th, t, tol, fixed) {
            continue;
        }
        // 2π shifts leave the pose unchanged (revolute joints of pitch 0): FK again only when
        // a joint was clamped onto a limit.
        let mut clamped = false;
        for (x, &(lo, hi)) in th.iter_mut().zip(&limits) {
            if *x > -PI && *x <= PI && *x >= lo && *x <= hi {
                continue;
            }
            match wrap_into(*x, lo, hi) {
                Some((v, c)) => {
                    *x = v;
                    clamped |= c;
                }
                None => continue 'cand,
            }
        }
        if clamped && reach_error(chain, th, t) > tol {
            continue;
        }
        if !out.iter().any(|o| same_solution(o, th)) {
            out.theta[out.len][..n].copy_from_slice(th);
            out.len += 1;
        }
    }
    Ok(())
}

/// Every distinct solution of `FK(θ) = t` (book section 6.1), each reaching `t` to
/// [`REACH_TOL`] and wrapped into the joint limits; empty when `t` is unreachable.
///
/// Errors: `t` not finite or not a rigid transform; a chain with no closed form (the reason
/// is in the message, argument `chain`); a 7R chain (use [`ik_all_with`] and a redundancy).
pub fn ik_all(chain: &OpenChain, t: &Matrix4<f64>) -> Result<Vec<Vec<f64>>> {
    let solver = ClosedFormIk::detect(chain).map_err(|m| MrError::invalid("chain", m))?;
    ik_all_with(&solver, chain, t, None)
}

/// [`ik_all`] with a solver already detected on `chain`. `redundancy` is the value of the
/// redundant joint of a 7R chain (wrapped into its limits; no solution when no 2π shift fits),
/// and must be `None` for a 6R chain.
pub fn ik_all_with(
    solver: &ClosedFormIk,
    chain: &OpenChain,
    t: &Matrix4<f64>,
    redundancy: Option<f64>,
) -> Result<Vec<Vec<f64>>> {
    let mut out = IkSolutions::new();
    ik_all_into(solver, chain, t, redundancy, &mut out)?;
    Ok(out.to_vecs())
}

/// [`ik_all_with`] into a caller-provided buffer (no allocation for a 6R chain; a 7R chain
/// builds the 6R solver of its reduced chain per call).
pub fn ik_all_into(
    solver: &ClosedFormIk,
    chain: &OpenChain,
    t: &Matrix4<f64>,
    redundancy: Option<f64>,
    out: &mut IkSolutions,
) -> Result<()> {
    check_target(t, "T")?;
    solutions(solver, chain, t, redundancy, true, out)
}

/// Which solver `OpenChain.ik` uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IkMethod {
    /// The closed form when the chain admits one and a solution lies within the limits, else
    /// the numerical solver.
    Auto,
    /// The closed form only (an error for a chain without one).
    ClosedForm,
    /// The numerical solver only.
    Numerical,
}

impl IkMethod {
    /// From "auto", "closed_form" or "numerical".
    pub fn parse(name: &str) -> Result<Self> {
        match name {
            "auto" => Ok(IkMethod::Auto),
            "closed_form" => Ok(IkMethod::ClosedForm),
            "numerical" => Ok(IkMethod::Numerical),
            other => Err(MrError::invalid(
                "method",
                format!("expected 'auto', 'closed_form' or 'numerical', got {other:?}"),
            )),
        }
    }
}

/// Shift the revolute angles of `sol` (each in its limits) by the multiple of 2π within the
/// limits nearest to `guess`; unlimited joints stay in (−π, π]. Returns the distance
/// `‖sol − guess‖` (modulo 2π on unlimited joints).
fn shift_nearest(chain: &OpenChain, sol: &mut [f64], guess: &[f64], respect_limits: bool) -> f64 {
    let mut d2 = 0.0;
    for (i, (x, g)) in sol.iter_mut().zip(guess).enumerate() {
        let (lo, hi) = bounds(chain, i, respect_limits);
        let d = if lo == f64::NEG_INFINITY && hi == f64::INFINITY {
            angle_diff(*x, *g)
        } else {
            let k0 = ((g - *x) / TAU).round();
            let best = [k0 - 1.0, k0, k0 + 1.0]
                .into_iter()
                .map(|k| *x + TAU * k)
                .filter(|y| *y >= lo - 1e-12 && *y <= hi + 1e-12)
                .min_by(|a, b| (a - g).abs().total_cmp(&(b - g).abs()));
            if let Some(y) = best {
                *x = y.clamp(lo, hi);
            }
            (*x - g).abs()
        };
        d2 += d * d;
    }
    d2.sqrt()
}

/// The orientation (rad) and position errors of `θ` for the target `(R_d, p_d)` as
/// [`super::ik::ik`] measures them.
fn pose_errors(chain: &OpenChain, theta: &[f64], t: &Matrix4<f64>) -> (f64, f64) {
    let (rd, pd) = se3::to_rp(t);
    let (r, p) = se3::to_rp(&fk_space_unchecked(chain, theta));
    (
        so3::log(&(so3::project(&rd) * r.transpose())).norm(),
        (pd - p).norm(),
    )
}

/// Inverse kinematics by the closed form where it applies (`OpenChain.ik`).
///
/// With `solver` (the chain's closed form) and `method` Auto or ClosedForm, and a full-pose
/// target: every closed-form solution within the limits (for a 7R chain with the redundant joint
/// at its value in the guess), shifted by 2π per revolute joint toward the guess
/// (`theta0`, or θ = 0 projected into the limits), and the one nearest to the guess is the
/// result (iterations 0) when it meets the tolerances; one that does not (tolerances below
/// 1e-10) is the start of the numerical solver. With no solution within the limits, Auto runs
/// the numerical solver from `theta0` and ClosedForm returns the guess, not converged.
/// Numerical, position-only targets (Auto) and chains without a closed form (Auto) go to
/// [`super::ik::ik`] unchanged. Returns the result and whether the closed form gave it.
///
/// Errors: as [`super::ik::ik`]; ClosedForm without a closed form (`chain`) or with a
/// position-only target (`position_only`).
pub fn ik_select(
    chain: &OpenChain,
    solver: Option<&ClosedFormIk>,
    t: &Matrix4<f64>,
    theta0: Option<&[f64]>,
    opts: &IkOptions,
    method: IkMethod,
    ws: &mut IkWorkspace,
) -> Result<(IkResult, bool)> {
    let numerical = |ws: &mut IkWorkspace| super::ik::ik(chain, t, theta0, opts, ws);
    let solver = match (method, solver, opts.position_only) {
        (IkMethod::Numerical, _, _) | (IkMethod::Auto, None, _) | (IkMethod::Auto, _, true) => {
            return Ok((numerical(ws)?, false));
        }
        (IkMethod::ClosedForm, None, _) => {
            return Err(MrError::invalid(
                "chain",
                "method='closed_form': the chain admits no closed-form inverse kinematics",
            ));
        }
        (IkMethod::ClosedForm, _, true) => {
            return Err(MrError::invalid(
                "position_only",
                "method='closed_form' solves full poses; use method='auto' or 'numerical'",
            ));
        }
        (_, Some(s), false) => s,
    };
    opts.validate()?;
    check_target(t, "T_target")?;
    let n = chain.dof();
    let mut guess = match theta0 {
        Some(g) => {
            chain.check_joint_vector("theta0", g)?;
            g.to_vec()
        }
        None => vec![0.0; n],
    };
    for (i, g) in guess.iter_mut().enumerate() {
        let (lo, hi) = bounds(chain, i, opts.respect_limits);
        *g = project_joint(JointType::Revolute, lo, hi, *g);
    }
    let q = solver.redundant_joint().map(|j| guess[j]);
    let mut sols = IkSolutions::new();
    solutions(solver, chain, t, q, opts.respect_limits, &mut sols)?;
    let mut best: Option<(f64, [f64; 7])> = None;
    for s in sols.iter() {
        let mut x = [0.0; 7];
        x[..n].copy_from_slice(s);
        let d = shift_nearest(chain, &mut x[..n], &guess, opts.respect_limits);
        if best.as_ref().is_none_or(|(bd, _)| d < *bd) {
            best = Some((d, x));
        }
    }
    let Some((_, theta)) = best else {
        if method == IkMethod::Auto {
            return Ok((numerical(ws)?, false));
        }
        let (we, pe) = pose_errors(chain, &guess, t);
        let r = IkResult {
            theta: guess,
            converged: false,
            iterations: 0,
            restarts: 0,
            orientation_error: we,
            position_error: pe,
        };
        return Ok((r, true));
    };
    let theta = theta[..n].to_vec();
    let (we, pe) = pose_errors(chain, &theta, t);
    if we <= opts.tol_orientation && pe <= opts.tol_position {
        let r = IkResult {
            theta,
            converged: true,
            iterations: 0,
            restarts: 0,
            orientation_error: we,
            position_error: pe,
        };
        return Ok((r, true));
    }
    Ok((super::ik::ik(chain, t, Some(&theta), opts, ws)?, true))
}

#[cfg(test)]
mod tests {
    use std::f64::consts::{PI, TAU};

    use super::angle_diff;

    /// Against the remainder formula on differences from 0 to 10π, both signs.
    #[test]
    fn angle_diff_is_the_difference_modulo_2pi() {
        for k in 0..=20_000 {
            let (x, y) = (k as f64 * 1e-3 * PI - 3.0, -3.0 + (k % 7) as f64 * 1e-9);
            let r = (x - y).rem_euclid(TAU);
            let want = r.min(TAU - r).min(PI);
            for (a, b) in [(x, y), (y, x)] {
                assert!((angle_diff(a, b) - want).abs() < 1e-12, "{a} {b}");
            }
        }
    }
}
