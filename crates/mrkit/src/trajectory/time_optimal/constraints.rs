//! Constraint rows along the path and the motion cone (book eqs. 9.32 to 9.36): torque,
//! joint velocity and joint acceleration limits as rows `lo ≤ a s̈ + b ṡ² + c ≤ hi`, the cone
//! `L ≤ s̈ ≤ U` at a state and the admissible speeds (the velocity limit curve).

use super::*;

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
pub(super) fn accel_cone(rows: &[Row], x: f64) -> (f64, f64) {
    cone_impl(rows, x, false)
}

pub(super) fn cone_impl(rows: &[Row], x: f64, check_caps: bool) -> (f64, f64) {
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
