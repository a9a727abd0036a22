//! Time-optimal time scaling along a path θ(s), s ∈ [0, 1] (book section 9.4).
//!
//! Restricted to the path, the dynamics `τ = M(θ)θ̈ + c(θ, θ̇) + g(θ)` become (eq. 9.32)
//! `τ = m(s) s̈ + c(s) ṡ² + g(s)` with `m(s) = M(θ) θ'`, `c(s) = M(θ) θ'' + θ'ᵀΓ(θ)θ'` and
//! `g(s) = g(θ)`. Torque limits `τ_min ≤ τ ≤ τ_max` bound s̈ at each state by the motion cone
//! `L(s, ṡ) ≤ s̈ ≤ U(s, ṡ)` (eqs. 9.34 to 9.36), and the velocity limit curve `ṡ_lim(s)` is where
//! L = U. The solver is the book's bang-bang algorithm (section 9.4.2): integrate s̈ = L backward
//! from (1, 0); integrate s̈ = U forward from (0, 0) until it meets that curve (done) or the
//! velocity limit curve; in the latter case bisect on ṡ to find the curve s̈ = L that touches the
//! velocity limit curve tangentially, integrate it backward to the forward curve (a switch from U
//! to L) and restart forward from the tangent point (a switch from L to U).
//!
//! Implementation notes. Curves are integrated in s with x = ṡ² as the state
//! (dx/ds = 2 s̈, classical RK4 on a uniform grid), which removes the singularity of
//! dt = ds/ṡ at the rest states. All constraints (torques, optional joint accelerations
//! |θ' s̈ + θ'' ṡ²| ≤ a_max, optional joint velocities |θ' ṡ| ≤ v_max) are rows of one form,
//! `lo ≤ a s̈ + b ṡ² + c ≤ hi`; a row with a = 0 bounds the speed only (a velocity cap). Beyond the
//! book, the profile may slide along a velocity cap wherever the cap's slope lies inside the motion
//! cone (for a straight joint-space line with velocity limits that is the trapezoid's cruise).
//! The returned trajectory is evaluated at any time by Hermite interpolation of (s, ṡ) between
//! grid samples with s̈ taken from the active bound at the interpolated state, so the torque limits
//! hold at every instant, not only at grid points.

use crate::error::{MrError, Result};

/// One constraint row along the path: `lo ≤ a s̈ + b ṡ² + c ≤ hi`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    pub a: f64,
    pub b: f64,
    pub c: f64,
    pub lo: f64,
    pub hi: f64,
}

/// Constraints along a path as rows at each s.
pub trait PathConstraints: Sync {
    /// Replace the contents of `out` by the rows at s ∈ [0, 1].
    fn rows(&self, s: f64, out: &mut Vec<Row>);
}

/// The dynamics of a robot restricted to a path, and the path's derivatives.
pub trait PathDynamics: Sync {
    fn dof(&self) -> usize;
    /// Write m(s), c(s), g(s), θ'(s), θ''(s) (each of length dof).
    fn eval(
        &self,
        s: f64,
        m: &mut [f64],
        c: &mut [f64],
        g: &mut [f64],
        dq: &mut [f64],
        ddq: &mut [f64],
    );
}

/// Joint limits for the time-optimal problem. Velocity and acceleration limits are optional
/// (+∞ entries mean unlimited).
#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    pub tau_min: Vec<f64>,
    pub tau_max: Vec<f64>,
    pub vel_max: Option<Vec<f64>>,
    pub acc_max: Option<Vec<f64>>,
}

impl Limits {
    pub fn validate(&self, n: usize) -> Result<()> {
        let chk = |arg: &str, v: &[f64]| -> Result<()> {
            if v.len() != n {
                return Err(MrError::shape(
                    arg,
                    format!("({n},)"),
                    format!("({},)", v.len()),
                ));
            }
            if v.iter().any(|x| x.is_nan()) {
                return Err(MrError::non_finite(arg));
            }
            Ok(())
        };
        chk("tau_min", &self.tau_min)?;
        chk("tau_max", &self.tau_max)?;
        for i in 0..n {
            if !(self.tau_min[i] < self.tau_max[i]) {
                return Err(MrError::invalid(
                    "tau_max",
                    format!(
                        "joint {i}: need tau_min < tau_max, got [{}, {}]",
                        self.tau_min[i], self.tau_max[i]
                    ),
                ));
            }
        }
        for (arg, v) in [("vel_max", &self.vel_max), ("acc_max", &self.acc_max)] {
            if let Some(v) = v {
                chk(arg, v)?;
                if v.iter().any(|x| !(*x > 0.0)) {
                    return Err(MrError::invalid(arg, "limits must be positive"));
                }
            }
        }
        Ok(())
    }
}

/// Torque (and optional velocity/acceleration) limits of a robot along a path as constraint rows.
pub struct DynamicsConstraints<'a, D: PathDynamics> {
    pub dynamics: &'a D,
    pub limits: &'a Limits,
}

impl<D: PathDynamics> PathConstraints for DynamicsConstraints<'_, D> {
    fn rows(&self, s: f64, out: &mut Vec<Row>) {
        let n = self.dynamics.dof();
        // Stack buffers for up to 16 joints, heap beyond (rare).
        let mut stack = [0.0f64; 80];
        let mut heap;
        let buf: &mut [f64] = if 5 * n <= 80 {
            &mut stack[..5 * n]
        } else {
            heap = vec![0.0; 5 * n];
            &mut heap
        };
        let (m, rest) = buf.split_at_mut(n);
        let (c, rest) = rest.split_at_mut(n);
        let (g, rest) = rest.split_at_mut(n);
        let (dq, ddq) = rest.split_at_mut(n);
        self.dynamics.eval(s, m, c, g, dq, ddq);
        out.clear();
        let l = self.limits;
        for i in 0..n {
            out.push(Row {
                a: m[i],
                b: c[i],
                c: g[i],
                lo: l.tau_min[i],
                hi: l.tau_max[i],
            });
        }
        if let Some(v) = &l.vel_max {
            for i in 0..n {
                if v[i].is_finite() {
                    out.push(Row {
                        a: 0.0,
                        b: dq[i] * dq[i],
                        c: 0.0,
                        lo: f64::NEG_INFINITY,
                        hi: v[i] * v[i],
                    });
                }
            }
        }
        if let Some(a) = &l.acc_max {
            for i in 0..n {
                if a[i].is_finite() {
                    out.push(Row {
                        a: dq[i],
                        b: ddq[i],
                        c: 0.0,
                        lo: -a[i],
                        hi: a[i],
                    });
                }
            }
        }
    }
}

/// The motion cone at x = ṡ²: `(L, U)` with L = max_i L_i and U = min_i U_i (eq. 9.36), where
/// row i gives `L_i = (lo_i − c_i − b_i x)/a_i`, `U_i = (hi_i − c_i − b_i x)/a_i` for a_i > 0 and
/// the bounds swapped for a_i < 0. Rows with a_i = 0 do not bound s̈; if they are violated at x the
/// cone is empty and `(+∞, −∞)` is returned.
pub fn motion_cone(rows: &[Row], x: f64) -> (f64, f64) {
    cone_impl(rows, x, true)
}

/// The cone from the rows that bound s̈ (a ≠ 0) only; speed caps are enforced separately by the
/// velocity limit curve (used inside integration steps, whose stages may overshoot a cap).
fn accel_cone(rows: &[Row], x: f64) -> (f64, f64) {
    cone_impl(rows, x, false)
}

fn cone_impl(rows: &[Row], x: f64, check_caps: bool) -> (f64, f64) {
    let mut l = f64::NEG_INFINITY;
    let mut u = f64::INFINITY;
    for r in rows {
        let rest = r.b * x + r.c;
        if r.a > 0.0 {
            l = l.max((r.lo - rest) / r.a);
            u = u.min((r.hi - rest) / r.a);
        } else if r.a < 0.0 {
            l = l.max((r.hi - rest) / r.a);
            u = u.min((r.lo - rest) / r.a);
        } else if check_caps && (rest < r.lo || rest > r.hi) {
            return (f64::INFINITY, f64::NEG_INFINITY);
        }
    }
    (l, u)
}

/// The per-row bounds (L_i, U_i) at x (a row with a = 0 gives (−∞, ∞) if satisfied, (∞, −∞) if
/// not). Exercise 9.6 asks for exactly these.
pub fn motion_cone_rows(rows: &[Row], x: f64) -> Vec<(f64, f64)> {
    rows.iter()
        .map(|r| motion_cone(std::slice::from_ref(r), x))
        .collect()
}

/// Which constraint bounds the admissible speeds from above at s.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LimitKind {
    /// L(s, ṡ) = U(s, ṡ) (two torque/acceleration rows meet).
    Dynamic,
    /// A pure speed bound (a row with a = 0, e.g. a joint velocity limit).
    Velocity,
    /// Unbounded.
    None,
}

/// The admissible squared speeds at s: `x_lo ≤ ṡ² ≤ x_hi` with L ≤ U (the velocity limit curve is
/// `ṡ_lim = √x_hi`). Each pair of rows (i, j) requires L_i(x) ≤ U_j(x), a linear inequality in x.
/// Returns `(x_lo, x_hi, kind of the upper bound)`; x_lo > x_hi means no speed is admissible.
pub fn speed_bounds(rows: &[Row]) -> (f64, f64, LimitKind) {
    let mut xlo = 0.0f64;
    let mut xhi = f64::INFINITY;
    let mut kind = LimitKind::None;
    // L_i(x) = α_i − β_i x, U_i(x) = γ_i − β_i x with β_i = b_i / a_i.
    let lin = |r: &Row| -> (f64, f64, f64) {
        let beta = r.b / r.a;
        if r.a > 0.0 {
            ((r.lo - r.c) / r.a, (r.hi - r.c) / r.a, beta)
        } else {
            ((r.hi - r.c) / r.a, (r.lo - r.c) / r.a, beta)
        }
    };
    for (i, ri) in rows.iter().enumerate() {
        if ri.a == 0.0 {
            // lo ≤ b x + c ≤ hi
            if ri.b > 0.0 {
                let up = (ri.hi - ri.c) / ri.b;
                if up < xhi {
                    xhi = up;
                    kind = LimitKind::Velocity;
                }
                xlo = xlo.max((ri.lo - ri.c) / ri.b);
            } else if ri.b < 0.0 {
                let up = (ri.lo - ri.c) / ri.b;
                if up < xhi {
                    xhi = up;
                    kind = LimitKind::Velocity;
                }
                xlo = xlo.max((ri.hi - ri.c) / ri.b);
            } else if ri.c < ri.lo || ri.c > ri.hi {
                return (1.0, 0.0, LimitKind::Dynamic);
            }
            continue;
        }
        let (ai, _, bi) = lin(ri);
        for (j, rj) in rows.iter().enumerate() {
            if i == j || rj.a == 0.0 {
                continue;
            }
            let (_, gj, bj) = lin(rj);
            // α_i − β_i x ≤ γ_j − β_j x  ⇔  (β_j − β_i) x ≤ γ_j − α_i
            let d = bj - bi;
            let r = gj - ai;
            if d > 0.0 {
                let up = r / d;
                if up < xhi {
                    xhi = up;
                    kind = LimitKind::Dynamic;
                }
            } else if d < 0.0 {
                xlo = xlo.max(r / d);
            } else if r < 0.0 {
                return (1.0, 0.0, LimitKind::Dynamic);
            }
        }
    }
    (xlo, xhi, kind)
}

/// A switch of the bang-bang control.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwitchPoint {
    pub s: f64,
    pub sdot: f64,
    pub t: f64,
    /// true: from maximum acceleration U to minimum L; false: from L to U (at a tangent point
    /// of the velocity limit curve) or onto/off a sliding arc.
    pub to_min: bool,
}

/// Which bound is applied on a stretch of the profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    Max,
    Min,
    /// Following a velocity cap x = x_hi(s).
    Slide,
}

/// Options of the solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Number of integration steps over s ∈ [0, 1].
    pub grid: usize,
    /// Bisection iterations for the tangent search.
    pub bisections: usize,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            grid: 2000,
            bisections: 60,
        }
    }
}

/// The time-optimal scaling: samples (t, s, ṡ, s̈) with the mode on each following interval,
/// the switch points and the total time. [`TimeOptimal::eval`] gives the state at any time.
#[derive(Debug, Clone)]
pub struct TimeOptimal {
    pub t: Vec<f64>,
    pub s: Vec<f64>,
    pub sdot: Vec<f64>,
    pub sddot: Vec<f64>,
    /// Mode on [t_k, t_{k+1}].
    pub modes: Vec<Mode>,
    pub switches: Vec<SwitchPoint>,
    pub total_time: f64,
}

struct Curve {
    s: Vec<f64>,
    x: Vec<f64>,
    /// `stiff[k]`: sample k came from sample k − 1 (in integration order) by an implicit step
    /// (see [`Solver::integrate`]); that interval is evaluated with constant s̈ (mode `Slide`).
    stiff: Vec<bool>,
}

impl Curve {
    fn new() -> Self {
        Curve {
            s: Vec::new(),
            x: Vec::new(),
            stiff: Vec::new(),
        }
    }
    fn push(&mut self, s: f64, x: f64) {
        self.s.push(s);
        self.x.push(x);
        self.stiff.push(false);
    }
    fn push_stiff(&mut self, s: f64, x: f64) {
        self.s.push(s);
        self.x.push(x);
        self.stiff.push(true);
    }
    /// Value at s by linear interpolation (s must lie in the curve's range, sorted either way).
    fn at(&self, s: f64) -> Option<f64> {
        let n = self.s.len();
        if n == 0 {
            return None;
        }
        let asc = n < 2 || self.s[n - 1] >= self.s[0];
        let (lo, hi) = if asc {
            (self.s[0], self.s[n - 1])
        } else {
            (self.s[n - 1], self.s[0])
        };
        if s < lo - 1e-15 || s > hi + 1e-15 {
            return None;
        }
        if n == 1 {
            return Some(self.x[0]);
        }
        let k = if asc {
            self.s.partition_point(|&v| v <= s)
        } else {
            self.s.partition_point(|&v| v >= s)
        };
        let k = k.clamp(1, n - 1);
        let (s0, s1, x0, x1) = (self.s[k - 1], self.s[k], self.x[k - 1], self.x[k]);
        if s1 == s0 {
            return Some(x0);
        }
        Some(x0 + (x1 - x0) * (s - s0) / (s1 - s0))
    }
}

enum Stop {
    /// Reached the end of the domain.
    End,
    /// Crossed the target curve at (s, x).
    Target(f64, f64),
    /// Penetrated the velocity limit curve between the last sample and (s, x).
    Limit,
    /// Speed fell to zero at s.
    Zero,
    /// The motion cone is empty (an infeasible region).
    Empty,
    /// The integration produced a non-finite speed (it is stopped, never continued with NaN).
    NonFinite,
}

struct Solver<'a, C: PathConstraints> {
    cons: &'a C,
    h: f64,
    rows: Vec<Row>,
    opts: Options,
    /// Rows and speed bounds at the half-grid points s = k h / 2 (every RK4 stage of an aligned
    /// step lands on one), computed once.
    cache: Vec<Vec<Row>>,
    cache_bounds: Vec<(f64, f64, LimitKind)>,
    /// Backward integrations with s̈ = L take implicit steps where RK4 is stiff (after the
    /// final curve F: also the deceleration curves through tangent points, where L changes fast
    /// near a zero-inertia corner of the limit curve).
    implicit_back: bool,
    /// Whether the step in which the last `Stop::Target` was found was a chord (stiff) step.
    last_stiff: bool,
    /// Work so far (integration steps and evaluations of the rows off the cached grid), and the
    /// bound on it for the bang-bang construction (beyond it the construction gives way to the
    /// greedy pass, whose work is a fixed number of evaluations per grid interval).
    work: usize,
    budget: usize,
}

impl<'a, C: PathConstraints> Solver<'a, C> {
    fn new(cons: &'a C, opts: Options) -> Self {
        let h = 1.0 / opts.grid as f64;
        let m = 2 * opts.grid + 1;
        let mut cache = Vec::with_capacity(m);
        let mut cache_bounds = Vec::with_capacity(m);
        for k in 0..m {
            let mut r = Vec::new();
            cons.rows((k as f64 * 0.5 * h).min(1.0), &mut r);
            cache_bounds.push(speed_bounds(&r));
            cache.push(r);
        }
        Solver {
            cons,
            h,
            rows: Vec::new(),
            opts,
            cache,
            cache_bounds,
            implicit_back: false,
            last_stiff: false,
            work: 0,
            budget: WORK_PER_GRID_STEP * opts.grid,
        }
    }
    /// Index of the half-grid point at s, if s is one (to rounding).
    #[inline]
    fn cached(&self, s: f64) -> Option<usize> {
        let f = s / (0.5 * self.h);
        let k = f.round();
        if (f - k).abs() < 1e-7 && k >= 0.0 && (k as usize) < self.cache.len() {
            Some(k as usize)
        } else {
            None
        }
    }
    fn load(&mut self, s: f64) -> Option<usize> {
        let c = self.cached(s);
        if c.is_none() {
            self.work += 1;
            self.cons.rows(s.clamp(0.0, 1.0), &mut self.rows);
        }
        c
    }
    fn cone(&mut self, s: f64, x: f64) -> (f64, f64) {
        match self.load(s) {
            Some(k) => motion_cone(&self.cache[k], x.max(0.0)),
            None => motion_cone(&self.rows, x.max(0.0)),
        }
    }
    fn xhi(&mut self, s: f64) -> (f64, f64, LimitKind) {
        match self.load(s) {
            Some(k) => self.cache_bounds[k],
            None => speed_bounds(&self.rows),
        }
    }
    fn accel_cone(&mut self, s: f64, x: f64) -> (f64, f64) {
        match self.load(s) {
            Some(k) => accel_cone(&self.cache[k], x.max(0.0)),
            None => accel_cone(&self.rows, x.max(0.0)),
        }
    }
    fn accel(&mut self, s: f64, x: f64, mode: Mode) -> f64 {
        let (l, u) = self.accel_cone(s, x);
        match mode {
            Mode::Max => u,
            _ => l,
        }
    }
    /// One RK4 step of dx/ds = 2 s̈(s, x) from s to s + ds.
    fn step(&mut self, s: f64, x: f64, ds: f64, mode: Mode) -> f64 {
        let f = |me: &mut Self, s: f64, x: f64| 2.0 * me.accel(s, x, mode);
        let k1 = f(self, s, x);
        let k2 = f(self, s + 0.5 * ds, x + 0.5 * ds * k1);
        let k3 = f(self, s + 0.5 * ds, x + 0.5 * ds * k2);
        let k4 = f(self, s + ds, x + ds * k3);
        x + ds / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    }

    /// A stiff backward step of s̈ = L from (s_hi, x) to s_lo < s_hi: one constant acceleration
    /// `u = (x − y)/(2 Δs)`, which [`TimeOptimal::eval`] applies on the interval (mode `Slide`).
    /// Preferably the chord step (the largest y ≤ x_hi(s_lo) for which every row holds along the
    /// chord at both ends, the midpoint and the interval's lowest point of the velocity limit
    /// curve, where a zero of some a_i(s) puts a corner); otherwise the implicit step of the
    /// controllable-set recursion ([`k_step`], rows at s_lo), with the chord kept under the
    /// velocity limit curve at that lowest point. None if neither gives a positive speed.
    fn stiff_back(&mut self, s_hi: f64, x: f64, s_lo: f64, y_max: f64) -> Option<f64> {
        let dsp = s_hi - s_lo;
        if !(dsp > 0.0) {
            return None;
        }
        let h2 = -2.0 * dsp;
        let (mut lo_y, mut hi_y) = (0.0f64, y_max.max(0.0));
        let mut ok = true;
        // chord state at s_lo + g Δs is x + f (y − x) with f = 1 − g, u = (y − x)/(−2Δs)
        for (sp, f) in [(s_lo, 1.0), (0.5 * (s_lo + s_hi), 0.5), (s_hi, 0.0)] {
            let k = self.load(sp);
            let rows = match k {
                Some(k) => &self.cache[k],
                None => &self.rows,
            };
            ok &= chord_rows(rows, f, x, h2, &mut lo_y, &mut hi_y);
        }
        let (sm, xm) = lowest_limit(self, s_lo, dsp);
        let g = (sm - s_lo) / dsp;
        if ok && g > 1e-6 && g < 1.0 - 1e-6 {
            let cons = self.cons;
            cons.rows(sm, &mut self.rows);
            ok &= chord_rows(&self.rows, 1.0 - g, x, h2, &mut lo_y, &mut hi_y);
        }
        if ok && lo_y <= hi_y && hi_y > 0.0 {
            return Some(hi_y);
        }
        let k = self.load(s_lo);
        let rows = match k {
            Some(k) => &self.cache[k],
            None => &self.rows,
        };
        let mut y = k_step(rows, dsp, x).min(y_max);
        if g > 1e-6 && g < 1.0 - 1e-6 && y + g * (x - y) > xm {
            let cap = (xm - g * x) / (1.0 - g);
            if cap > 0.0 {
                y = y.min(cap);
            }
        }
        (y.is_finite() && y > 0.0).then_some(y)
    }

    /// The forward chord step from (s, x) to the grid point `next`: the largest
    /// `y ≤ y_max` such that the constant acceleration `u = (y − x)/(2(next − s))` satisfies
    /// every row along the chord at both ends, the midpoint and the interval's lowest point of
    /// the velocity limit curve. None if no such y ≥ 0 exists.
    fn chord_forward(&mut self, s: f64, x: f64, next: f64, y_max: f64) -> Option<f64> {
        let ds = next - s;
        if !(ds > 0.0) || !(y_max >= 0.0) {
            return None;
        }
        let h2 = 2.0 * ds;
        let (mut lo_y, mut hi_y) = (0.0f64, y_max.max(0.0));
        let mut ok = true;
        for (sp, f) in [(s, 0.0), (0.5 * (s + next), 0.5), (next, 1.0)] {
            let k = self.load(sp);
            let rows = match k {
                Some(k) => &self.cache[k],
                None => &self.rows,
            };
            ok &= chord_rows(rows, f, x, h2, &mut lo_y, &mut hi_y);
        }
        let (sm, _) = lowest_limit(self, s, ds);
        let g = (sm - s) / ds;
        if ok && g > 1e-6 && g < 1.0 - 1e-6 {
            let cons = self.cons;
            cons.rows(sm, &mut self.rows);
            ok &= chord_rows(&self.rows, g, x, h2, &mut lo_y, &mut hi_y);
        }
        (ok && lo_y <= hi_y && hi_y.is_finite() && hi_y > 0.0).then_some(hi_y)
    }

    /// Integrate from (s0, x0) in direction `dir` (+1 forward, −1 backward) with the given mode,
    /// aligned to the grid, until the end, the target curve, the velocity limit or zero speed.
    fn integrate(
        &mut self,
        s0: f64,
        x0: f64,
        dir: f64,
        mode: Mode,
        target: Option<&Curve>,
        curve: &mut Curve,
    ) -> Stop {
        let h = self.h;
        let (mut s, mut x) = (s0, x0);
        curve.push(s, x);
        loop {
            self.work += 1;
            if self.work > self.budget {
                return Stop::NonFinite;
            }
            let done = if dir > 0.0 {
                s >= 1.0 - 1e-14
            } else {
                s <= 1e-14
            };
            if done {
                return Stop::End;
            }
            // next grid node in direction dir
            let k = s / h;
            let next = if dir > 0.0 {
                ((k + 1e-9).floor() + 1.0) * h
            } else {
                ((k - 1e-9).ceil() - 1.0) * h
            };
            let next = next.clamp(0.0, 1.0);
            let ds = next - s;
            let (xl, xh, _) = self.xhi(s);
            if xl > xh {
                return Stop::Empty;
            }
            let mut xn = self.step(s, x, ds, mode);
            let (_, xhn, _) = self.xhi(next);
            // Backward with s̈ = L where the RK4 step is stiff (next to a point where θ'(s) nearly
            // vanishes, so every a_i(s) is tiny and L is huge): the implicit step of the
            // controllable-set recursion instead (rows at the new point only).
            let mut stiff = false;
            if self.implicit_back && dir < 0.0 && mode == Mode::Min {
                let euler = x + 2.0 * ds * self.accel(s, x, mode);
                let bad = !xn.is_finite()
                    || xn <= 0.0
                    || (xn - euler).abs() > 0.1 * (euler - x).abs() + 1e-12 * (1.0 + x);
                if bad {
                    if let Some(y) = self.stiff_back(s, x, next, xhn) {
                        xn = y;
                        stiff = true;
                    }
                }
            }
            if let Some(tc) = target {
                if let (Some(ta), Some(tb)) = (tc.at(s), tc.at(next)) {
                    let (da, db) = (x - ta, xn - tb);
                    if da < 0.0 && db >= 0.0 || (da <= 0.0 && db > 0.0) {
                        let f = if db - da != 0.0 { -da / (db - da) } else { 0.0 };
                        let sc = s + f * ds;
                        let xc = ta + f * (tb - ta);
                        self.last_stiff = stiff;
                        return Stop::Target(sc, xc);
                    }
                }
            }
            // Forward with s̈ = U where the RK4 step is stiff or undefined: next to a point where
            // θ'(s) = 0 (a rest-to-rest path's ends, a via point where the path stops) every
            // a_i(s) vanishes, U is +∞ at the point and ~1/|s − s*| next to it. One constant
            // acceleration on the interval instead: the largest end speed whose chord satisfies
            // every row (the chord step of the greedy pass), mode `Slide` on that interval.
            if dir > 0.0 && mode == Mode::Max {
                let euler = x + 2.0 * ds * self.accel(s, x, mode);
                let bad = !xn.is_finite()
                    || !euler.is_finite()
                    || (xn - euler).abs() > 0.1 * (euler - x).abs() + 1e-9 * (1.0 + x);
                if bad {
                    if let Some(y) = self.chord_forward(s, x, next, xhn) {
                        xn = y;
                        stiff = true;
                    }
                }
            }
            if !xn.is_finite() {
                return Stop::NonFinite;
            }
            if stiff && xn >= xhn {
                curve.push_stiff(next, xn);
                return Stop::Limit;
            }
            if xn > xhn {
                // Refine the crossing of the limit inside the step by bisection on the step size.
                let (mut lo, mut hi) = (0.0f64, 1.0f64);
                for _ in 0..50 {
                    let mid = 0.5 * (lo + hi);
                    let sm = s + mid * ds;
                    let xm = self.step(s, x, mid * ds, mode);
                    let (_, xhm, _) = self.xhi(sm);
                    if xm > xhm {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                if lo > 0.0 {
                    let sm = s + lo * ds;
                    let xm = self.step(s, x, lo * ds, mode);
                    curve.push(sm, xm);
                }
                return Stop::Limit;
            }
            if xn <= 0.0 {
                // Locate the zero by linear interpolation.
                let f = if x - xn != 0.0 { x / (x - xn) } else { 0.0 };
                curve.push(s + f * ds, 0.0);
                return Stop::Zero;
            }
            s = next;
            x = xn;
            if stiff {
                curve.push_stiff(s, x);
            } else {
                curve.push(s, x);
            }
        }
    }
}

/// The time-optimal time scaling for the constraints `cons` along s ∈ [0, 1], starting and
/// ending at rest (section 9.4.2). Errors name the place where the path is infeasible.
pub fn time_optimal<C: PathConstraints>(cons: &C, opts: Options) -> Result<TimeOptimal> {
    if opts.grid < 10 || opts.grid > MAX_GRID {
        return Err(MrError::invalid(
            "grid",
            format!(
                "use 10 to {MAX_GRID} integration steps (memory and time grow linearly), got {}",
                opts.grid
            ),
        ));
    }
    if opts.bisections > MAX_BISECTIONS {
        return Err(MrError::invalid(
            "bisections",
            format!("use at most {MAX_BISECTIONS} (60 reach double precision)"),
        ));
    }
    let mut sv = Solver::new(cons, opts);
    check_rows(&sv)?;
    // Feasibility at rest at both ends and of the speed bounds along the grid.
    for k in 0..=opts.grid {
        let s = k as f64 / opts.grid as f64;
        let (xl, xh, _) = sv.xhi(s);
        if xl > xh || xh < 0.0 {
            return Err(MrError::invalid(
                "limits",
                format!(
                    "infeasible: at s = {s:.4} no acceleration along the path satisfies the limits at any speed"
                ),
            ));
        }
        if (k == 0 || k == opts.grid) && xl > 0.0 {
            return Err(MrError::invalid(
                "limits",
                format!(
                    "infeasible: at s = {s} the limits cannot hold the robot at rest (for \
                     example gravity beyond the torque limits); the path must start and end at rest"
                ),
            ));
        }
    }

    let (l0, u0) = sv.cone(0.0, 0.0);
    if u0 <= 0.0 || l0 > u0 {
        return Err(MrError::invalid(
            "limits",
            format!(
                "infeasible: the limits cannot hold the robot at rest at s = 0 and start it along \
                 the path (maximum acceleration U(0, 0) = {u0:.4} ≤ 0; for example gravity \
                 beyond the torque limits)"
            ),
        ));
    }
    // At rest at either end the torques must balance gravity (s̈ = 0 inside the cone): before
    // t = 0 and after t = T the robot stays there.
    for (se, (l, u)) in [(0.0, (l0, u0)), (1.0, sv.cone(1.0, 0.0))] {
        if l > 0.0 || u < 0.0 {
            return Err(MrError::invalid(
                "limits",
                format!(
                    "infeasible: at s = {se} the limits cannot hold the robot at rest (the \
                     torques cannot balance gravity there: L = {l:.4}, U = {u:.4} at rest \
                     exclude s̈ = 0); the path must start and end at rest"
                ),
            ));
        }
    }
    let (l1, u1) = sv.cone(1.0, 0.0);
    if l1 >= 0.0 || l1 > u1 {
        return Err(MrError::invalid(
            "limits",
            format!(
                "infeasible: the limits cannot hold the robot at rest at s = 1 (minimum \
                 acceleration L(1, 0) = {l1:.4} ≥ 0; for example gravity beyond the torque limits)"
            ),
        ));
    }
    // Step 2: the final curve F, integrated backward from (1, 0) with L.
    // Stiff steps (θ'(s) nearly vanishing near the end) are implicit. Should F still stall
    // (reach zero speed or an empty cone), feasibility is decided on the controllable set K below
    // (its recursion is the same implicit step, so it does not stall on a feasible path) and the
    // greedy pass along K builds the profile.
    let mut fcurve = Curve::new();
    sv.implicit_back = true;
    let f_stop = sv.integrate(1.0, 0.0, -1.0, Mode::Min, None, &mut fcurve);
    let f_ok = !matches!(f_stop, Stop::Empty | Stop::Zero | Stop::NonFinite);
    let kcurve = controllable_curve(&mut sv);
    // Feasibility: the controllable set must contain an admissible speed everywhere.
    for k in 0..=opts.grid {
        let s = k as f64 * sv.h;
        let (xl, _, _) = sv.xhi(s);
        if kcurve.x[k] < xl * (1.0 - 1e-9) {
            return Err(MrError::invalid(
                "limits",
                format!(
                    "infeasible: from s = {s:.4} on, the robot cannot both respect the limits \
                     and stop at s = 1 (the controllable speeds fall below the minimum speed)"
                ),
            ));
        }
    }
    if !f_ok {
        let (pieces, switches) = greedy(&mut sv, &kcurve)?;
        return assemble(&mut sv, pieces, switches);
    }
    let bb = bang_bang(&mut sv, &fcurve, &kcurve)
        .and_then(|(pieces, switches)| assemble(&mut sv, pieces, switches))
        .and_then(|r| consistent(&mut sv, r));
    match bb {
        Ok(r) => Ok(r),
        // The book's construction can fail numerically where the path nearly stops in joint
        // space (θ'(s) ≈ 0) at speed; the greedy pass along the controllable set always works.
        Err(MrError::Numerical { .. }) => {
            let (pieces, switches) = greedy(&mut sv, &kcurve)?;
            assemble(&mut sv, pieces, switches)
        }
        Err(e) => Err(e),
    }
}

/// Largest accepted `grid` (the rows are cached at 2 grid + 1 points).
pub const MAX_GRID: usize = 100_000;
/// Largest accepted number of bisections.
pub const MAX_BISECTIONS: usize = 200;

/// Every cached row finite, and s̈ bounded somewhere on every grid interval. Where θ'(s) = 0
/// every row's a_i vanishes and s̈ is free (a zero-inertia point of all rows at once: the ends
/// of a rest-to-rest path, a via point where the path stops); that is fine at isolated points,
/// but at two neighbouring grid points it means the path stands still on a stretch (or the
/// dynamics are zero), where nothing bounds the speed and the time scaling is undefined.
fn check_rows<C: PathConstraints>(sv: &Solver<'_, C>) -> Result<()> {
    let h = sv.h;
    for (k, rows) in sv.cache.iter().enumerate() {
        if let Some(r) = rows
            .iter()
            .find(|r| !(r.a.is_finite() && r.b.is_finite() && r.c.is_finite()))
        {
            return Err(MrError::invalid(
                "dynamics",
                format!(
                    "non-finite path dynamics at s = {:.6} (row a = {}, b = {}, c = {})",
                    k as f64 * 0.5 * h,
                    r.a,
                    r.b,
                    r.c
                ),
            ));
        }
    }
    let free = |k: usize| sv.cache[2 * k].iter().all(|r| r.a == 0.0);
    for k in 0..sv.opts.grid {
        if free(k) && free(k + 1) {
            let (a, b) = (k as f64 * h, (k + 1) as f64 * h);
            let what = if (0..=sv.opts.grid).all(free) {
                "everywhere: the path does not move (zero length) or the dynamics are zero"
                    .to_string()
            } else {
                format!("on [{a:.6}, {b:.6}]: the path stands still there")
            };
            return Err(MrError::invalid(
                "path",
                format!(
                    "no constraint involves the path acceleration (θ'(s) = 0 {what}), so                      nothing bounds the time scaling"
                ),
            ));
        }
    }
    Ok(())
}

type Profile = (Vec<(Mode, Curve)>, Vec<(f64, f64, bool)>);

/// Append a curve integrated forward with s̈ = U: mode `Max`, except that runs of chord (stiff)
/// steps become `Slide` pieces (constant s̈ on each interval).
fn push_forward(pieces: &mut Vec<(Mode, Curve)>, a: Curve) {
    if !a.stiff.iter().any(|&v| v) {
        pieces.push((Mode::Max, a));
        return;
    }
    let mut cur = Curve::new();
    let mut mode: Option<Mode> = None;
    for k in 0..a.s.len() {
        if k > 0 {
            let m = if a.stiff[k] { Mode::Slide } else { Mode::Max };
            if mode.is_some_and(|pm| pm != m) {
                let (ls, lx) = (a.s[k - 1], a.x[k - 1]);
                pieces.push((mode.unwrap_or(Mode::Max), cur));
                cur = Curve::new();
                cur.push(ls, lx);
            }
            mode = Some(m);
        }
        cur.push(a.s[k], a.x[k]);
    }
    pieces.push((mode.unwrap_or(Mode::Max), cur));
}

/// Append a curve integrated backward with s̈ = L (`back`, decreasing s) from the point (sc, xc)
/// on it onward, in increasing s: mode `Min`, except that runs of implicit (stiff) steps become
/// `Slide` pieces (constant s̈ on each interval).
fn push_reversed(pieces: &mut Vec<(Mode, Curve)>, back: &Curve, sc: f64, xc: f64) {
    let mut cur = Curve::new();
    cur.push(sc, xc);
    let mut mode: Option<Mode> = None;
    for k in (0..back.s.len()).rev() {
        if back.s[k] <= sc {
            continue;
        }
        // The interval ending at back[k] (ascending) is [back[k + 1], back[k]], the backward step
        // that produced sample k + 1 (for the first one, the step containing sc).
        let m = if back.stiff.get(k + 1).copied().unwrap_or(false) {
            Mode::Slide
        } else {
            Mode::Min
        };
        if mode.is_some_and(|pm| pm != m) {
            let (ls, lx) = (*cur.s.last().unwrap_or(&sc), *cur.x.last().unwrap_or(&xc));
            pieces.push((mode.unwrap_or(Mode::Min), cur));
            cur = Curve::new();
            cur.push(ls, lx);
        }
        mode = Some(m);
        cur.push(back.s[k], back.x[k]);
    }
    pieces.push((mode.unwrap_or(Mode::Min), cur));
}

/// The bang-bang construction of section 9.4.2 (steps 3 to 6 of the book's algorithm).
fn bang_bang<C: PathConstraints>(
    sv: &mut Solver<'_, C>,
    fcurve: &Curve,
    kcurve: &Controllable,
) -> Result<Profile> {
    // Profile pieces: (mode, curve in increasing s).
    let mut pieces: Vec<(Mode, Curve)> = Vec::new();
    let mut switches: Vec<(f64, f64, bool)> = Vec::new();
    let (mut s_cur, mut x_cur) = (0.0f64, 0.0f64);
    let mut guard = 0usize;
    // Restarts from the same point: the construction repeats itself (e.g. at a via point where
    // the path stops, θ'(s*) = 0, the limit curve dips to a single point that no tangent
    // reaches); give way to the greedy pass after two.
    let (mut s_prev, mut stalls) = (f64::NEG_INFINITY, 0usize);
    loop {
        if s_cur >= 1.0 - 1e-14 {
            break;
        }
        if s_cur <= s_prev + 1e-12 {
            stalls += 1;
        } else {
            stalls = 0;
        }
        s_prev = s_cur;
        guard += 1;
        if guard > 4 * sv.opts.grid || sv.work > sv.budget || stalls >= 2 {
            return Err(MrError::numerical(
                "time-optimal scaling: the switching search made no progress",
            ));
        }
        let mut a = Curve::new();
        match sv.integrate(s_cur, x_cur, 1.0, Mode::Max, Some(fcurve), &mut a) {
            Stop::Target(sc, xc) => {
                if sv.last_stiff {
                    a.push_stiff(sc, xc);
                } else {
                    a.push(sc, xc);
                }
                push_forward(&mut pieces, a);
                switches.push((sc, xc, true));
                push_reversed(&mut pieces, fcurve, sc, xc);
                break;
            }
            Stop::End => {
                // Reached s = 1 above F's end: cannot happen for a consistent F; treat as the end.
                push_forward(&mut pieces, a);
                break;
            }
            Stop::Zero | Stop::Empty | Stop::NonFinite => {
                return Err(MrError::numerical(format!(
                    "time-optimal scaling: accelerating as hard as possible from s = \
                     {s_cur:.4} the robot stalls"
                )));
            }
            Stop::Limit => {}
        }
        // Hit the velocity limit curve just after the last sample of `a`.
        let s_lim = *a.s.last().unwrap_or(&s_cur);
        let x_a = *a.x.last().unwrap_or(&x_cur);
        let (_, xh, kind) = sv.xhi(s_lim);
        let x_lim = xh.min(x_a.max(0.0)).max(0.0);
        push_forward(&mut pieces, a);
        // Sliding along a velocity cap, when its slope lies in the motion cone.
        if kind == LimitKind::Velocity {
            let mut slide = Curve::new();
            let mut s = s_lim;
            let mut x = xh;
            slide.push(s, x);
            let h = sv.h;
            let mut stopped_by_target = None;
            loop {
                if s >= 1.0 - 1e-14 {
                    break;
                }
                let next = (((s / h) + 1e-9).floor() + 1.0) * h;
                let next = next.min(1.0);
                let (_, xn, kn) = sv.xhi(next);
                if kn != LimitKind::Velocity {
                    break;
                }
                let sdd = 0.5 * (xn - x) / (next - s);
                let (l, u) = sv.cone(s, x);
                if sdd > u + 1e-12 * (1.0 + u.abs()) || sdd < l - 1e-12 * (1.0 + l.abs()) {
                    break;
                }
                if let Some(fb) = fcurve.at(next) {
                    if xn >= fb {
                        stopped_by_target = Some(match fcurve.at(s) {
                            Some(fa) if x < fa => {
                                let da = x - fa;
                                let db = xn - fb;
                                let f = -da / (db - da);
                                (s + f * (next - s), fa + f * (fb - fa))
                            }
                            // F begins inside this step (at the cap): join it where it begins.
                            _ => {
                                let k = fcurve.s.len() - 1;
                                (fcurve.s[k].max(s), fcurve.x[k])
                            }
                        });
                        break;
                    }
                }
                s = next;
                x = xn;
                slide.push(s, x);
            }
            if let Some((sc, xc)) = stopped_by_target {
                slide.push(sc, xc);
                switches.push((s_lim, xh, false));
                pieces.push((Mode::Slide, slide));
                switches.push((sc, xc, true));
                push_reversed(&mut pieces, fcurve, sc, xc);
                break;
            }
            if slide.s.len() > 1 {
                switches.push((s_lim, xh, false));
                let (se, xe) = (*slide.s.last().unwrap_or(&s), *slide.x.last().unwrap_or(&x));
                pieces.push((Mode::Slide, slide));
                // Leave the cap: accelerate if the cap rises too fast, otherwise the cap falls
                // faster than the robot can decelerate and the tangent search below applies.
                let (l, u) = sv.cone(se, xe);
                let next = (se + sv.h).min(1.0);
                let (_, xn, _) = sv.xhi(next);
                let slope = 0.5 * (xn - xe) / (next - se).max(1e-300);
                if slope > u || l > u {
                    s_cur = se;
                    x_cur = xe * (1.0 - 1e-12);
                    switches.push((se, xe, false));
                    continue;
                }
                // fall through to the tangent search from the end of the slide
                tangent_or_singular(
                    sv,
                    se,
                    xe,
                    fcurve,
                    kcurve,
                    &mut pieces,
                    &mut switches,
                    &mut s_cur,
                    &mut x_cur,
                )?;
                continue;
            }
        }
        tangent_or_singular(
            sv,
            s_lim,
            x_lim,
            fcurve,
            kcurve,
            &mut pieces,
            &mut switches,
            &mut s_cur,
            &mut x_cur,
        )?;
    }
    Ok((pieces, switches))
}

/// Greedy forward pass along the controllable set (the continuous analogue of TOPP-RA's forward
/// pass), used only where the bang-bang construction fails numerically (paths that nearly stop
/// in joint space at speed, where the rows' `a_i(s) = m_i(s)` all pass near zero and s̈ = U is
/// stiff). On each grid interval:
///
/// - an RK4 step of s̈ = U when it is well behaved (finite, positive, below K(s_{k+1}) and within
///   10 % of the explicit step's change); the interval keeps mode `Max`;
/// - otherwise one constant acceleration `u_k = (x_{k+1} − x_k)/(2h)` with `x_{k+1} ≤ K_{k+1}`;
///   the interval gets mode `Slide` (constant s̈ = u_k, which [`TimeOptimal::eval`] returns,
///   clamped into the cone at each instant). Preferably the chord step (every row holds along the
///   chord at four points of the interval); where no constant acceleration fits, the explicit
///   step `u_k = min(U(s_k, x_k), (K_{k+1} − x_k)/(2h))` or the implicit one, with the chord
///   kept under the velocity limit curve.
///
/// The explicit step has `u_k ≥ L(s_k, x_k)` because `x_k ≤ K_k` (the recursion for K) and
/// `x_{k+1} ≥ 0` because K also keeps `x + 2h U(s_k, x) ≥ 0`: the pass cannot stall on a path the
/// robot can traverse (at worst a single grid point at rest, which costs finite time).
fn greedy<C: PathConstraints>(sv: &mut Solver<'_, C>, kc: &Controllable) -> Result<Profile> {
    let n = sv.opts.grid;
    let h = sv.h;
    let mut pieces: Vec<(Mode, Curve)> = Vec::new();
    let mut switches = Vec::new();
    let mut cur = Curve::new();
    let mut mode = Mode::Max;
    let mut x = 0.0f64;
    cur.push(0.0, 0.0);
    for k in 0..n {
        let s = k as f64 * h;
        let kn = kc.x[k + 1];
        let u = sv.accel(s, x, Mode::Max);
        let euler = x + 2.0 * h * u;
        let rk = sv.step(s, x, h, Mode::Max);
        let (xn, m) = if rk.is_finite()
            && rk > 0.0
            && rk <= kn
            && (rk - euler).abs() <= 0.1 * (euler - x).abs() + 1e-12 * (1.0 + x)
        {
            (rk, Mode::Max)
        } else {
            // The chord step: the largest x_{k+1} ≤ K_{k+1} whose constant acceleration
            // u = (x_{k+1} − x_k)/(2h) satisfies every row along the chord
            // x(s) = x_k + 2u(s − s_k) at s_k, at the midpoint, at s_{k+1} and at the
            // interval's lowest point of the velocity limit curve (a corner at a zero-inertia
            // point between grid points, by golden-section search). Each such condition is an
            // interval in x_{k+1}, so the evaluated state is the exact parabola inside the cone.
            let h2 = 2.0 * h;
            let (mut lo_y, mut hi_y) = (0.0f64, kn);
            let mut ok = true;
            for (idx, f) in [(2 * k, 0.0), (2 * k + 1, 0.5), (2 * k + 2, 1.0)] {
                ok &= chord_rows(&sv.cache[idx], f, x, h2, &mut lo_y, &mut hi_y);
            }
            let (sm, _) = lowest_limit(sv, s, h);
            let fm = (sm - s) / h;
            if ok && fm > 1e-6 && fm < 1.0 - 1e-6 {
                let cons = sv.cons;
                cons.rows(sm, &mut sv.rows);
                ok &= chord_rows(&sv.rows, fm, x, h2, &mut lo_y, &mut hi_y);
            }
            let y = if ok && lo_y <= hi_y {
                hi_y
            } else {
                // No constant acceleration fits the whole interval (the state rides the velocity
                // limit curve, or a stiff deceleration next to a point where the path nearly
                // stops in joint space): the explicit step, or the implicit one (constraints at
                // the end of the interval), which does not overshoot; the evaluation clamps s̈
                // into the cone inside the interval.
                // The chord is still kept under the velocity limit curve at the midpoint and at
                // the lowest point, so that the evaluated speed needs no clipping.
                let mut y = euler.min(kn);
                if y < 0.5 * x {
                    if let Some(yi) = implicit_step(sv, k + 1, x, kn) {
                        y = y.max(yi);
                    }
                }
                let xm = sv.xhi(sm).1;
                for (f, xl) in [(0.5, sv.cache_bounds[2 * k + 1].1), (fm, xm)] {
                    if f > 1e-6 && xl < x + f * (y - x) {
                        let cap = x + (xl - x) / f;
                        if cap > 0.0 {
                            y = y.min(cap);
                        }
                    }
                }
                y
            };
            (y, Mode::Slide)
        };
        if m != mode && cur.s.len() > 1 {
            switches.push((s, x, m != Mode::Max));
            pieces.push((mode, cur));
            cur = Curve::new();
            cur.push(s, x);
        }
        mode = m;
        if !xn.is_finite() {
            return Err(MrError::numerical(format!(
                "time-optimal scaling: non-finite speed after s = {s:.6}"
            )));
        }
        let prev = x;
        x = if k + 1 == n { 0.0 } else { xn.max(0.0) };
        // One grid point at rest costs finite time; two in a row mean the robot cannot go on.
        if !(x > 0.0 || prev > 0.0) && k + 1 < n {
            return Err(MrError::invalid(
                "limits",
                format!(
                    "infeasible: the robot cannot get past s = {:.4} (even accelerating as hard \
                     as the limits allow, its speed along the path falls to zero there; for \
                     example the torques cannot lift the load)",
                    s + h
                ),
            ));
        }
        cur.push(s + h, x);
    }
    pieces.push((mode, cur));
    Ok((pieces, switches))
}

/// Restrict `[lo_y, hi_y]` to the `y = x_{k+1}` for which the chord state at fraction f of the
/// interval, `(x + f (y − x), u = (y − x)/(2h))`, satisfies every row:
/// `lo ≤ (a/(2h) + b f) y + c + b x (1 − f) − a x/(2h) ≤ hi`. False if a row excludes every y.
fn chord_rows(rows: &[Row], f: f64, x: f64, h2: f64, lo_y: &mut f64, hi_y: &mut f64) -> bool {
    for r in rows {
        let p = r.a / h2 + r.b * f;
        let q = r.c + r.b * x * (1.0 - f) - r.a * x / h2;
        if p > 0.0 {
            *lo_y = lo_y.max((r.lo - q) / p);
            *hi_y = hi_y.min((r.hi - q) / p);
        } else if p < 0.0 {
            *lo_y = lo_y.max((r.hi - q) / p);
            *hi_y = hi_y.min((r.lo - q) / p);
        } else if q < r.lo || q > r.hi {
            return false;
        }
    }
    true
}

/// The lowest point `(s, x_hi(s))` of the velocity limit curve on `[s0, s0 + h]` (golden-section
/// search; the curve is unimodal on one grid interval except at rare double corners).
fn lowest_limit<C: PathConstraints>(sv: &mut Solver<'_, C>, s0: f64, h: f64) -> (f64, f64) {
    let gr = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (s0, s0 + h);
    let mut c = b - gr * (b - a);
    let mut d = a + gr * (b - a);
    let (mut fc, mut fd) = (sv.xhi(c).1, sv.xhi(d).1);
    for _ in 0..40 {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - gr * (b - a);
            fc = sv.xhi(c).1;
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + gr * (b - a);
            fd = sv.xhi(d).1;
        }
    }
    if fc < fd { (c, fc) } else { (d, fd) }
}

/// The implicit (backward Euler) step of the greedy pass from x at s_{k−1} to the grid point k:
/// the largest `y ∈ [0, min(K_k, x_hi(s_k))]` such that the constant acceleration
/// `u = (y − x)/(2h)` satisfies every row at `(s_k, y)`, i.e.
/// `lo ≤ (a/(2h) + b) y + c − a x/(2h) ≤ hi` (an interval in y per row); None if empty.
fn implicit_step<C: PathConstraints>(
    sv: &mut Solver<'_, C>,
    k: usize,
    x: f64,
    kn: f64,
) -> Option<f64> {
    let h2 = 2.0 * sv.h;
    let (_, xh, _) = sv.cache_bounds[2 * k];
    let (mut lo_y, mut hi_y) = (0.0f64, kn.min(xh));
    for r in &sv.cache[2 * k] {
        let p = r.a / h2 + r.b;
        let q = r.c - r.a * x / h2;
        if p > 0.0 {
            lo_y = lo_y.max((r.lo - q) / p);
            hi_y = hi_y.min((r.hi - q) / p);
        } else if p < 0.0 {
            lo_y = lo_y.max((r.hi - q) / p);
            hi_y = hi_y.min((r.lo - q) / p);
        } else if q < r.lo || q > r.hi {
            return None;
        }
    }
    (lo_y <= hi_y).then_some(hi_y)
}

/// The book's bisection: the largest x' ∈ [0, x_lim] such that s̈ = L integrated forward from
/// (s_lim, x') does not penetrate the velocity limit curve; returns the tangent point (where the
/// curve comes closest to the limit) and that curve.
fn tangent_search<C: PathConstraints>(
    sv: &mut Solver<'_, C>,
    s_lim: f64,
    x_lim: f64,
    fcurve: &Curve,
) -> Result<(f64, f64, f64)> {
    let (mut lo, mut hi) = (0.0f64, x_lim);
    let mut best: Option<(f64, f64, f64)> = None;
    for _ in 0..sv.opts.bisections {
        if sv.work > sv.budget {
            return Err(MrError::numerical(
                "time-optimal scaling: the tangent search exceeded its work bound",
            ));
        }
        let mid = 0.5 * (lo + hi);
        let mut c = Curve::new();
        let stop = sv.integrate(s_lim, mid, 1.0, Mode::Min, Some(fcurve), &mut c);
        let ended_moving = matches!(stop, Stop::End) && c.x.last().is_some_and(|&v| v > 0.0);
        match stop {
            Stop::Limit | Stop::Empty | Stop::NonFinite => hi = mid,
            Stop::End if ended_moving => hi = mid,
            _ => {
                lo = mid;
                // Closest approach to the limit along the curve.
                let mut bestgap = f64::INFINITY;
                let mut pt = (s_lim, mid, f64::INFINITY);
                for k in 0..c.s.len() {
                    let (_, xh, _) = sv.xhi(c.s[k]);
                    let gap = xh - c.x[k];
                    if gap < bestgap {
                        bestgap = gap;
                        pt = (c.s[k], c.x[k], gap / xh.max(1e-300));
                    }
                }
                best = Some(pt);
            }
        }
        if hi - lo <= 1e-13 * (1.0 + x_lim) {
            break;
        }
    }
    best.ok_or_else(|| {
        MrError::invalid(
            "limits",
            format!(
                "infeasible: at s = {s_lim:.4} no deceleration curve below the velocity limit \
                 exists (the path cannot be followed beyond this point)"
            ),
        )
    })
}

/// Bound on the bang-bang construction's work, per grid interval (a solution with a few
/// switches takes ~10 per interval: the final curve, the forward curves and the bisections of
/// each tangent search).
const WORK_PER_GRID_STEP: usize = 100;

/// Relative gap to the velocity limit below which the bisection's closest approach counts as a
/// tangency (a genuine tangent curve touches to the bisection's resolution, ~1e-12).
const TANGENCY_GAP: f64 = 1e-3;

/// The upper boundary of the controllable set, K(s) on the grid (ascending s): the largest ṡ²
/// from which the robot can still stop at s = 1, by the backward recursion
/// `K(s) = min(x_hi(s), x reached by integrating s̈ = L backward from K(s + h))`.
/// On stretches where it follows the velocity limit it is flagged `clipped`.
struct Controllable {
    x: Vec<f64>,
    clipped: Vec<bool>,
}

fn controllable_curve<C: PathConstraints>(sv: &mut Solver<'_, C>) -> Controllable {
    let n = sv.opts.grid;
    let h = sv.h;
    let mut x = vec![0.0; n + 1];
    let mut clipped = vec![false; n + 1];
    for k in (0..n).rev() {
        let s0 = k as f64 * h;
        let (_, xh, _) = sv.xhi(s0);
        let cand = k_step(&sv.cache[2 * k], h, x[k + 1]);
        if cand >= xh {
            x[k] = xh.max(0.0);
            clipped[k] = true;
        } else {
            x[k] = cand;
        }
    }
    Controllable { x, clipped }
}

/// One implicit backward step of s̈ = L over a distance h to the point whose rows are given,
/// from the squared speed `knext` at the far end: the largest x ≥ 0 with
/// `x + 2h L_i(x) ≤ knext` for every row (L_i(x) = α_i − β_i x the lower bound of row i),
/// evaluated at the new point only, so it stays robust where some a_i(s) crosses zero or all
/// are tiny and the RK4 stages would be stiff.
fn k_step(rows: &[Row], h: f64, knext: f64) -> f64 {
    let mut cand = f64::INFINITY;
    for r in rows.iter() {
        if r.a == 0.0 {
            continue;
        }
        let beta = r.b / r.a;
        let alpha = if r.a > 0.0 {
            (r.lo - r.c) / r.a
        } else {
            (r.hi - r.c) / r.a
        };
        let den = 1.0 - 2.0 * h * beta;
        if den > 0.0 {
            cand = cand.min((knext - 2.0 * h * alpha) / den);
        } else if den < 0.0 {
            // x + 2h U_i(s0, x) ≥ 0 (the next speed stays real) bounds x from above too.
            let gamma = if r.a > 0.0 {
                (r.hi - r.c) / r.a
            } else {
                (r.lo - r.c) / r.a
            };
            cand = cand.min(2.0 * h * gamma / -den);
        }
    }
    cand.max(0.0)
}

/// The book's tangent search; where it finds no genuine tangency (at a zero-inertia point the
/// velocity limit curve has a corner that the optimal profile passes through, and the book's
/// bisection does not apply) the profile follows the controllable-set boundary K instead: from
/// where the profile meets K, along K (minimum acceleration, or the limit itself at the corner)
/// until maximum acceleration leaves K again.
#[allow(clippy::too_many_arguments)]
fn tangent_or_singular<C: PathConstraints>(
    sv: &mut Solver<'_, C>,
    s_lim: f64,
    x_lim: f64,
    fcurve: &Curve,
    kc: &Controllable,
    pieces: &mut Vec<(Mode, Curve)>,
    switches: &mut Vec<(f64, f64, bool)>,
    s_cur: &mut f64,
    x_cur: &mut f64,
) -> Result<()> {
    let found = tangent_search(sv, s_lim, x_lim, fcurve);
    let mut candidates = Vec::new();
    if let Ok((st, xt, gap)) = found {
        if gap <= TANGENCY_GAP {
            candidates.push((st, xt));
        }
        // A corner of the velocity limit curve (a zero-inertia point) near the closest approach:
        // the local minimum of x_hi(s) by golden-section search.
        let h = sv.h;
        let (mut a, mut b) = ((st - 2.0 * h).max(s_lim), (st + 2.0 * h).min(1.0));
        let gr = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..80 {
            let c = b - gr * (b - a);
            let d = a + gr * (b - a);
            if sv.xhi(c).1 < sv.xhi(d).1 {
                b = d;
            } else {
                a = c;
            }
        }
        let sm = 0.5 * (a + b);
        let xm = sv.xhi(sm).1;
        candidates.push((sm, xm * (1.0 - 1e-9)));
    }
    for (st, xt) in candidates {
        {
            let mut trial_pieces: Vec<(Mode, Curve)> = pieces
                .iter()
                .map(|(m, c)| {
                    (
                        *m,
                        Curve {
                            s: c.s.clone(),
                            x: c.x.clone(),
                            stiff: c.stiff.clone(),
                        },
                    )
                })
                .collect();
            let mut trial_sw = switches.clone();
            let (mut sc, mut xc) = (*s_cur, *x_cur);
            if finish_tangent(
                sv,
                (st, xt),
                &mut trial_pieces,
                &mut trial_sw,
                &mut sc,
                &mut xc,
            )
            .is_ok()
            {
                *pieces = trial_pieces;
                *switches = trial_sw;
                *s_cur = sc;
                *x_cur = xc;
                return Ok(());
            }
        }
    }
    follow_controllable(sv, kc, pieces, switches, s_cur, x_cur)
}

/// Intersect the profile with K, then follow K forward while maximum acceleration would exceed it.
fn follow_controllable<C: PathConstraints>(
    sv: &mut Solver<'_, C>,
    kc: &Controllable,
    pieces: &mut Vec<(Mode, Curve)>,
    switches: &mut Vec<(f64, f64, bool)>,
    s_cur: &mut f64,
    x_cur: &mut f64,
) -> Result<()> {
    let h = sv.h;
    let n = sv.opts.grid;
    let kat = |s: f64| -> f64 {
        let f = (s / h).clamp(0.0, n as f64);
        let k = (f.floor() as usize).min(n - 1);
        let u = f - k as f64;
        kc.x[k] + u * (kc.x[k + 1] - kc.x[k])
    };
    // First point of the profile (scanning forward over its pieces) at or above K.
    let mut hit: Option<(usize, usize)> = None;
    let start = *s_cur;
    'outer: for (pi, (_, c)) in pieces.iter().enumerate() {
        for k in 0..c.s.len() {
            if c.s[k] > start && c.x[k] >= kat(c.s[k]) - 1e-12 * (1.0 + c.x[k]) {
                hit = Some((pi, k));
                break 'outer;
            }
        }
    }
    let (pi, k) = hit.ok_or_else(|| {
        MrError::numerical("time-optimal scaling: the profile does not meet the controllable set")
    })?;
    // Exact crossing between sample k-1 and k by linear interpolation.
    let (sc, xc) = {
        let c = &pieces[pi].1;
        if k == 0 {
            (c.s[0], c.x[0].min(kat(c.s[0])))
        } else {
            let (s0, s1, x0, x1) = (c.s[k - 1], c.s[k], c.x[k - 1], c.x[k]);
            let (d0, d1) = (x0 - kat(s0), x1 - kat(s1));
            let f = if d1 - d0 != 0.0 {
                (-d0 / (d1 - d0)).clamp(0.0, 1.0)
            } else {
                1.0
            };
            let ss = s0 + f * (s1 - s0);
            (ss, kat(ss))
        }
    };
    pieces.truncate(pi + 1);
    if let Some((_, c)) = pieces.last_mut() {
        while c.s.last().is_some_and(|&l| l >= sc) {
            c.s.pop();
            c.x.pop();
        }
        c.push(sc, xc);
    }
    switches.retain(|sw| sw.0 < sc);
    switches.push((sc, xc, true));
    // Follow K over the grid until U leaves it.
    let mut follow = Curve::new();
    follow.push(sc, xc);
    let mut kk = ((sc / h).floor() as usize + 1).min(n);
    let (mut s, mut x) = (sc, xc);
    let mut seg_mode = Mode::Min;
    loop {
        if kk > n || s >= 1.0 - 1e-14 {
            // followed K to the end
            pieces.push((seg_mode, follow));
            *s_cur = 1.0;
            *x_cur = 0.0;
            return Ok(());
        }
        let sn = kk as f64 * h;
        let up = sv.step(s, x, sn - s, Mode::Max);
        let kn = kc.x[kk];
        if up < kn * (1.0 - 1e-9) && s > sc {
            // maximum acceleration stays below K: leave it here
            break;
        }
        let mode = if kc.clipped[kk] {
            Mode::Slide
        } else {
            Mode::Min
        };
        if mode != seg_mode && follow.s.len() > 1 {
            let (ls, lx) = (s, x);
            pieces.push((seg_mode, follow));
            follow = Curve::new();
            follow.push(ls, lx);
        }
        seg_mode = mode;
        s = sn;
        x = kn;
        follow.push(s, x);
        kk += 1;
    }
    pieces.push((seg_mode, follow));
    switches.push((s, x, false));
    if s <= *s_cur + 1e-12 {
        return Err(MrError::numerical(format!(
            "time-optimal scaling: no progress past s = {s:.6}"
        )));
    }
    *s_cur = s;
    *x_cur = x;
    Ok(())
}

/// After a tangent point (s_t, x_t): integrate L backward from it until it meets the profile so
/// far (a switch U → L), truncate the profile there, append the L curve, and restart from the
/// tangent point.
fn finish_tangent<C: PathConstraints>(
    sv: &mut Solver<'_, C>,
    (st, xt): (f64, f64),
    pieces: &mut Vec<(Mode, Curve)>,
    switches: &mut Vec<(f64, f64, bool)>,
    s_cur: &mut f64,
    x_cur: &mut f64,
) -> Result<()> {
    // Profile so far as one curve for intersection.
    let mut prof = Curve::new();
    for (_, c) in pieces.iter() {
        for k in 0..c.s.len() {
            if prof.s.last().is_none_or(|&l| c.s[k] > l) {
                prof.push(c.s[k], c.x[k]);
            }
        }
    }
    let mut back = Curve::new();
    let stop = sv.integrate(st, xt, -1.0, Mode::Min, Some(&prof), &mut back);
    let (sc, xc) = match stop {
        Stop::Target(sc, xc) => (sc, xc),
        other => {
            let why = match other {
                Stop::Limit => "crosses the velocity limit curve",
                Stop::Zero => "reaches zero speed",
                Stop::End => "reaches s = 0",
                Stop::NonFinite => "becomes non-finite",
                _ => "enters an infeasible region",
            };
            let last = back.s.last().copied().unwrap_or(st);
            return Err(MrError::numerical(format!(
                "time-optimal scaling: the deceleration curve through the tangent point at \
                 s = {st:.4} {why} at s = {last:.4} before meeting the profile"
            )));
        }
    };
    // Truncate the profile at sc.
    while let Some((_, c)) = pieces.last() {
        if c.s.first().is_some_and(|&f| f >= sc) {
            pieces.pop();
        } else {
            break;
        }
    }
    switches.retain(|sw| sw.0 < sc);
    if let Some((_, c)) = pieces.last_mut() {
        while c.s.last().is_some_and(|&l| l >= sc) {
            c.s.pop();
            c.x.pop();
        }
        c.push(sc, xc);
    }
    switches.push((sc, xc, true));
    push_reversed(pieces, &back, sc, xc);
    switches.push((st, xt, false));
    if st <= *s_cur + 1e-12 {
        return Err(MrError::numerical(format!(
            "time-optimal scaling: no progress past s = {st:.6} (the velocity limit curve may be \
             followed there; try a finer grid)"
        )));
    }
    *s_cur = st;
    *x_cur = xt;
    Ok(())
}

/// The bang-bang profile's own check: on every interval of mode `Max` (`Min`) the secant slope
/// `(ṡ²_{k+1} − ṡ²_k)/(2Δs)`, the mean s̈ of the interval, lies between the values of U (L) at its
/// two ends (to 5 %). An integration step that jumped (a stiff step that RK4 got wrong) breaks
/// this: the profile's ṡ would then not be the integral of the s̈ that [`TimeOptimal::eval`]
/// reports; the greedy pass is used instead.
fn consistent<C: PathConstraints>(sv: &mut Solver<'_, C>, r: TimeOptimal) -> Result<TimeOptimal> {
    for k in 0..r.modes.len() {
        let m = r.modes[k];
        if m == Mode::Slide {
            continue;
        }
        let (s0, s1) = (r.s[k], r.s[k + 1]);
        let (x0, x1) = (r.sdot[k] * r.sdot[k], r.sdot[k + 1] * r.sdot[k + 1]);
        let slope = 0.5 * (x1 - x0) / (s1 - s0);
        let (a0, a1) = (sv.accel(s0, x0, m), sv.accel(s1, x1, m));
        let tol = 0.05 * (a0.abs() + a1.abs()) + 1e-9 * (1.0 + x0.max(x1)) / (s1 - s0);
        if !(slope >= a0.min(a1) - tol && slope <= a0.max(a1) + tol) {
            return Err(MrError::numerical(format!(
                "time-optimal scaling: inconsistent step at s = {s0:.6} (mean s̈ {slope:.4}, \
                 bound {a0:.4} … {a1:.4})"
            )));
        }
    }
    Ok(r)
}

fn assemble<C: PathConstraints>(
    sv: &mut Solver<'_, C>,
    pieces: Vec<(Mode, Curve)>,
    switches: Vec<(f64, f64, bool)>,
) -> Result<TimeOptimal> {
    // modes_iv[k] is the mode on [s_k, s_{k+1}]: that of the piece holding both samples (a
    // piece's first sample repeats the previous piece's last one and opens no interval).
    let mut s: Vec<f64> = Vec::new();
    let mut x = Vec::new();
    let mut modes_iv = Vec::new();
    for (mode, c) in &pieces {
        for k in 0..c.s.len() {
            if let Some(&last) = s.last() {
                if c.s[k] <= last + 1e-15 {
                    continue;
                }
                modes_iv.push(*mode);
            }
            if !(c.x[k].is_finite() && c.s[k].is_finite()) {
                return Err(MrError::numerical(format!(
                    "time-optimal scaling: non-finite speed at s = {:.6}",
                    c.s[k]
                )));
            }
            s.push(c.s[k]);
            x.push(c.x[k].max(0.0));
        }
    }
    let n = s.len();
    if n < 2 {
        return Err(MrError::numerical("time-optimal scaling: empty profile"));
    }
    let mut t = vec![0.0; n];
    let sdot: Vec<f64> = x.iter().map(|v| v.sqrt()).collect();
    for k in 0..n - 1 {
        let ds = s[k + 1] - s[k];
        let den = sdot[k] + sdot[k + 1];
        if den <= 0.0 {
            return Err(MrError::numerical(
                "time-optimal scaling: zero speed inside the path",
            ));
        }
        // Exact for constant s̈ on the interval: Δt = 2 Δs / (ṡ_k + ṡ_{k+1}).
        t[k + 1] = t[k] + 2.0 * ds / den;
    }
    let mut sddot = vec![0.0; n];
    for k in 0..n {
        let mode = if k < n - 1 {
            modes_iv[k]
        } else {
            modes_iv[n - 2]
        };
        sddot[k] = match mode {
            // Constant acceleration on the interval (the secant slope), kept inside the cone.
            Mode::Slide => {
                let (a, b) = if k < n - 1 { (k, k + 1) } else { (k - 1, k) };
                let slope = 0.5 * (x[b] - x[a]) / (s[b] - s[a]);
                let (l, u) = sv.accel_cone(s[k], x[k]);
                if l <= u { slope.clamp(l, u) } else { slope }
            }
            m => sv.accel(s[k], x[k], m),
        };
    }
    let total_time = t[n - 1];
    let time_at = |ss: f64| -> f64 {
        let k = s.partition_point(|&v| v <= ss).clamp(1, n - 1);
        let f = (ss - s[k - 1]) / (s[k] - s[k - 1]).max(1e-300);
        t[k - 1] + f * (t[k] - t[k - 1])
    };
    let switches = switches
        .iter()
        .map(|&(ss, xx, to_min)| SwitchPoint {
            s: ss,
            sdot: xx.max(0.0).sqrt(),
            t: time_at(ss),
            to_min,
        })
        .collect();
    Ok(TimeOptimal {
        t,
        s,
        sdot,
        sddot,
        modes: modes_iv,
        switches,
        total_time,
    })
}

impl TimeOptimal {
    /// (s, ṡ, s̈) at time t, clamped to [0, T]. (s, ṡ) are interpolated by the cubic Hermite
    /// polynomial through the neighbouring samples (matching s, ṡ at both ends); s̈ is the bound
    /// of the interval's mode at that state, so the constraints hold at every instant.
    pub fn eval<C: PathConstraints>(
        &self,
        cons: &C,
        t: f64,
        rows: &mut Vec<Row>,
    ) -> (f64, f64, f64) {
        let n = self.t.len();
        let tc = t.clamp(0.0, self.total_time);
        let k = self.t.partition_point(|&v| v <= tc).clamp(1, n - 1) - 1;
        let h = self.t[k + 1] - self.t[k];
        let u = if h > 0.0 { (tc - self.t[k]) / h } else { 0.0 };
        let (p0, p1, v0, v1) = (
            self.s[k],
            self.s[k + 1],
            self.sdot[k] * h,
            self.sdot[k + 1] * h,
        );
        let u2 = u * u;
        let u3 = u2 * u;
        let s = (2.0 * u3 - 3.0 * u2 + 1.0) * p0
            + (u3 - 2.0 * u2 + u) * v0
            + (-2.0 * u3 + 3.0 * u2) * p1
            + (u3 - u2) * v1;
        let sd = ((6.0 * u2 - 6.0 * u) * p0
            + (3.0 * u2 - 4.0 * u + 1.0) * v0
            + (-6.0 * u2 + 6.0 * u) * p1
            + (3.0 * u2 - 2.0 * u) * v1)
            / h.max(1e-300);
        let (s, sd) = if t < 0.0 || t > self.total_time {
            // At rest before the start and after the end.
            return (if t < 0.0 { 0.0 } else { 1.0 }, 0.0, 0.0);
        } else if t == 0.0 {
            (0.0, 0.0)
        } else if t == self.total_time {
            (1.0, 0.0)
        } else {
            (s.clamp(0.0, 1.0), sd.max(0.0))
        };
        cons.rows(s, rows);
        // Keep the interpolated speed on the admissible side of the velocity limit curve.
        let (_, xh, _) = speed_bounds(rows);
        let sd = if sd * sd > xh { xh.max(0.0).sqrt() } else { sd };
        let (l, up) = accel_cone(rows, sd * sd);
        let sdd = if l > up {
            // Above the velocity limit by interpolation error: the least violating value.
            0.5 * (l + up)
        } else {
            match self.modes[k] {
                // On a limit the cone is (nearly) a single value: keep the sliding acceleration
                // inside it, so that the constraints hold at every instant.
                // Constant acceleration on the interval (the secant slope of ṡ² against s, for
                // which the Hermite interpolant of (s, ṡ) is the exact parabola), kept inside the
                // cone: on a limit the cone is (nearly) a single value.
                Mode::Slide => {
                    let ds = self.s[k + 1] - self.s[k];
                    let slope = if ds > 0.0 {
                        0.5 * (self.sdot[k + 1] * self.sdot[k + 1] - self.sdot[k] * self.sdot[k])
                            / ds
                    } else {
                        self.sddot[k]
                    };
                    slope.clamp(l, up)
                }
                Mode::Max => up,
                Mode::Min => l,
            }
        };
        (s, sd, sdd)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// θ = D s, unit mass: τ = D s̈, |τ| ≤ F.
    struct DoubleIntegrator {
        d: f64,
    }
    impl PathDynamics for DoubleIntegrator {
        fn dof(&self) -> usize {
            1
        }
        fn eval(
            &self,
            _s: f64,
            m: &mut [f64],
            c: &mut [f64],
            g: &mut [f64],
            dq: &mut [f64],
            ddq: &mut [f64],
        ) {
            m[0] = self.d;
            c[0] = 0.0;
            g[0] = 0.0;
            dq[0] = self.d;
            ddq[0] = 0.0;
        }
    }

    #[test]
    fn double_integrator_is_bang_bang() {
        let di = DoubleIntegrator { d: 2.0 };
        let lim = Limits {
            tau_min: vec![-3.0],
            tau_max: vec![3.0],
            vel_max: None,
            acc_max: None,
        };
        let cons = DynamicsConstraints {
            dynamics: &di,
            limits: &lim,
        };
        let r = time_optimal(&cons, Options::default()).unwrap();
        // distance 2 at acceleration 3: T = 2 √(D/a) = 2 √(2/3)
        let want = 2.0 * (2.0f64 / 3.0).sqrt();
        assert!(
            (r.total_time - want).abs() < 1e-9 * want,
            "{} vs {want}",
            r.total_time
        );
        assert_eq!(r.switches.len(), 1);
        assert!((r.switches[0].s - 0.5).abs() < 1e-9);
    }

    #[test]
    fn double_integrator_with_velocity_limit_is_a_trapezoid() {
        let di = DoubleIntegrator { d: 2.0 };
        let lim = Limits {
            tau_min: vec![-3.0],
            tau_max: vec![3.0],
            vel_max: Some(vec![1.0]),
            acc_max: None,
        };
        let cons = DynamicsConstraints {
            dynamics: &di,
            limits: &lim,
        };
        let r = time_optimal(&cons, Options::default()).unwrap();
        // θ: 0 → 2, v = 1, a = 3: T = D/v + v/a
        let want = 2.0 / 1.0 + 1.0 / 3.0;
        assert!(
            (r.total_time - want).abs() < 1e-9 * want,
            "{} vs {want}",
            r.total_time
        );
    }

    #[test]
    fn greedy_fallback_is_near_optimal_and_inside_the_cone() {
        // The fallback alone on the double integrator: first-order close to the bang-bang time,
        // and every evaluated state (grid points, between them and both ends) inside the cone.
        let di = DoubleIntegrator { d: 2.0 };
        let lim = Limits {
            tau_min: vec![-3.0],
            tau_max: vec![3.0],
            vel_max: None,
            acc_max: None,
        };
        let cons = DynamicsConstraints {
            dynamics: &di,
            limits: &lim,
        };
        let mut sv = Solver::new(&cons, Options::default());
        let kc = controllable_curve(&mut sv);
        let (pieces, switches) = greedy(&mut sv, &kc).unwrap();
        let r = assemble(&mut sv, pieces, switches).unwrap();
        let want = 2.0 * (2.0f64 / 3.0).sqrt();
        assert!(
            (r.total_time - want).abs() < 2e-3 * want,
            "{}",
            r.total_time
        );
        let mut rows = Vec::new();
        for i in 0..=5000 {
            let t = r.total_time * i as f64 / 5000.0;
            let (s, sd, sdd) = r.eval(&cons, t, &mut rows);
            cons.rows(s, &mut rows);
            let tau = rows[0].a * sdd + rows[0].b * sd * sd + rows[0].c;
            assert!(tau.abs() <= 3.0 * (1.0 + 1e-12), "t = {t}: tau = {tau}");
        }
    }

    #[test]
    fn exercise_9_6_cone() {
        let rows = [
            Row {
                a: 1.0,
                b: 3.0,
                c: 0.0,
                lo: -10.0,
                hi: 10.0,
            },
            Row {
                a: -1.0,
                b: -3.0,
                c: 5.0,
                lo: -10.0,
                hi: 10.0,
            },
        ];
        let per = motion_cone_rows(&rows, 4.0);
        assert_eq!(per[0], (-22.0, -2.0));
        assert_eq!(per[1], (-17.0, 3.0));
        assert_eq!(motion_cone(&rows, 4.0), (-17.0, -2.0));
    }
}
