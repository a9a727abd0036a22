//! Integration of s̈ = U or L in s with x = ṡ² as the state: RK4 on the grid with the rows
//! cached at the half-grid points, chord and implicit steps where RK4 is stiff (next to points
//! where θ'(s) = 0), and the stops (target curve, velocity limit, zero speed, non-finite).

use super::*;

pub(super) struct Curve {
    pub(super) s: Vec<f64>,
    pub(super) x: Vec<f64>,
    /// `stiff[k]`: sample k came from sample k − 1 (in integration order) by an implicit step
    /// (see [`Solver::integrate`]); that interval is evaluated with constant s̈ (mode `Slide`).
    pub(super) stiff: Vec<bool>,
}

impl Curve {
    pub(super) fn new() -> Self {
        Curve {
            s: Vec::new(),
            x: Vec::new(),
            stiff: Vec::new(),
        }
    }
    pub(super) fn push(&mut self, s: f64, x: f64) {
        self.s.push(s);
        self.x.push(x);
        self.stiff.push(false);
    }
    pub(super) fn push_stiff(&mut self, s: f64, x: f64) {
        self.s.push(s);
        self.x.push(x);
        self.stiff.push(true);
    }
    /// Value at s by linear interpolation (s must lie in the curve's range, sorted either way).
    pub(super) fn at(&self, s: f64) -> Option<f64> {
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

pub(super) enum Stop {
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

pub(super) struct Solver<'a, C: PathConstraints> {
    pub(super) cons: &'a C,
    pub(super) h: f64,
    pub(super) rows: Vec<Row>,
    pub(super) opts: Options,
    /// Rows and speed bounds at the half-grid points s = k h / 2 (every RK4 stage of an aligned
    /// step lands on one), computed once.
    pub(super) cache: Vec<Vec<Row>>,
    pub(super) cache_bounds: Vec<(f64, f64, LimitKind)>,
    /// Backward integrations with s̈ = L take implicit steps where RK4 is stiff (after the
    /// final curve F: also the deceleration curves through tangent points, where L changes fast
    /// near a zero-inertia corner of the limit curve).
    pub(super) implicit_back: bool,
    /// Whether the step in which the last `Stop::Target` was found was a chord (stiff) step.
    pub(super) last_stiff: bool,
    /// Work so far (integration steps and evaluations of the rows off the cached grid), and the
    /// bound on it for the bang-bang construction (beyond it the construction gives way to the
    /// greedy pass, whose work is a fixed number of evaluations per grid interval).
    pub(super) work: usize,
    pub(super) budget: usize,
}

impl<'a, C: PathConstraints> Solver<'a, C> {
    pub(super) fn new(cons: &'a C, opts: Options) -> Self {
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
    pub(super) fn cached(&self, s: f64) -> Option<usize> {
        let f = s / (0.5 * self.h);
        let k = f.round();
        if (f - k).abs() < 1e-7 && k >= 0.0 && (k as usize) < self.cache.len() {
            Some(k as usize)
        } else {
            None
        }
    }
    pub(super) fn load(&mut self, s: f64) -> Option<usize> {
        let c = self.cached(s);
        if c.is_none() {
            self.work += 1;
            self.cons.rows(s.clamp(0.0, 1.0), &mut self.rows);
        }
        c
    }
    pub(super) fn cone(&mut self, s: f64, x: f64) -> (f64, f64) {
        match self.load(s) {
            Some(k) => motion_cone(&self.cache[k], x.max(0.0)),
            None => motion_cone(&self.rows, x.max(0.0)),
        }
    }
    pub(super) fn xhi(&mut self, s: f64) -> (f64, f64, LimitKind) {
        match self.load(s) {
            Some(k) => self.cache_bounds[k],
            None => speed_bounds(&self.rows),
        }
    }
    pub(super) fn accel_cone(&mut self, s: f64, x: f64) -> (f64, f64) {
        match self.load(s) {
            Some(k) => accel_cone(&self.cache[k], x.max(0.0)),
            None => accel_cone(&self.rows, x.max(0.0)),
        }
    }
    pub(super) fn accel(&mut self, s: f64, x: f64, mode: Mode) -> f64 {
        let (l, u) = self.accel_cone(s, x);
        match mode {
            Mode::Max => u,
            _ => l,
        }
    }
    /// One RK4 step of dx/ds = 2 s̈(s, x) from s to s + ds.
    pub(super) fn step(&mut self, s: f64, x: f64, ds: f64, mode: Mode) -> f64 {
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
    pub(super) fn stiff_back(&mut self, s_hi: f64, x: f64, s_lo: f64, y_max: f64) -> Option<f64> {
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
    pub(super) fn chord_forward(&mut self, s: f64, x: f64, next: f64, y_max: f64) -> Option<f64> {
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
    pub(super) fn integrate(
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

/// Restrict `[lo_y, hi_y]` to the `y = x_{k+1}` for which the chord state at fraction f of the
/// interval, `(x + f (y − x), u = (y − x)/(2h))`, satisfies every row:
/// `lo ≤ (a/(2h) + b f) y + c + b x (1 − f) − a x/(2h) ≤ hi`. False if a row excludes every y.
pub(super) fn chord_rows(
    rows: &[Row],
    f: f64,
    x: f64,
    h2: f64,
    lo_y: &mut f64,
    hi_y: &mut f64,
) -> bool {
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
pub(super) fn lowest_limit<C: PathConstraints>(
    sv: &mut Solver<'_, C>,
    s0: f64,
    h: f64,
) -> (f64, f64) {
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

/// Bound on the bang-bang construction's work, per grid interval (a solution with a few
/// switches takes ~10 per interval: the final curve, the forward curves and the bisections of
/// each tangent search).
pub(super) const WORK_PER_GRID_STEP: usize = 100;
