//! The solution: options, switch points, modes, the profile assembled from the pieces, its
//! self-check, and evaluation at any time.

use super::*;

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

pub(super) type Profile = (Vec<(Mode, Curve)>, Vec<(f64, f64, bool)>);

/// The bang-bang profile's own check: on every interval of mode `Max` (`Min`) the secant slope
/// `(ṡ²_{k+1} − ṡ²_k)/(2Δs)`, the mean s̈ of the interval, lies between the values of U (L) at its
/// two ends (to 5 %, and to 1e-4 of ṡ² over the interval). An integration step that jumped (a stiff step that RK4 got wrong) breaks
/// this: the profile's ṡ would then not be the integral of the s̈ that [`TimeOptimal::eval`]
/// reports; the greedy pass is used instead.
pub(super) fn consistent<C: PathConstraints>(
    sv: &mut Solver<'_, C>,
    r: TimeOptimal,
) -> Result<TimeOptimal> {
    for k in 0..r.modes.len() {
        let m = r.modes[k];
        if m == Mode::Slide {
            continue;
        }
        let (s0, s1) = (r.s[k], r.s[k + 1]);
        let (x0, x1) = (r.sdot[k] * r.sdot[k], r.sdot[k + 1] * r.sdot[k + 1]);
        let slope = 0.5 * (x1 - x0) / (s1 - s0);
        let (a0, a1) = (sv.accel(s0, x0, m), sv.accel(s1, x1, m));
        // The excess of the mean s̈ over the bounds (5 % slack), as an error in ṡ² over the
        // interval: a step that jumped gives an error of the order of ṡ² itself; the short
        // intervals next to switch points, whose end is an interpolated intersection, give
        // ~1e-9 of it (rounding and linear interpolation, harmless).
        let slack = 0.05 * (a0.abs() + a1.abs());
        let excess = (a0.min(a1) - slack - slope).max(slope - a0.max(a1) - slack);
        if !(2.0 * (s1 - s0) * excess <= 1e-4 * x0.max(x1) + 1e-12) {
            return Err(MrError::numerical(format!(
                "time-optimal scaling: inconsistent step at s = {s0:.6} (mean s̈ {slope:.4}, \
                 bound {a0:.4} … {a1:.4})"
            )));
        }
    }
    Ok(r)
}

pub(super) fn assemble<C: PathConstraints>(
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
