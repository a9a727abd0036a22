//! Paths of the Dubins and Reeds-Shepp cars: a sequence of arcs of the minimum turning radius and
//! straight segments, and their exact sampling (book section 13.3.3).

use std::f64::consts::PI;

use super::{check_finite, check_len, check_positive};
use crate::error::Result;

/// Kind of a path segment: a left arc, a straight line or a right arc.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Turn {
    L,
    S,
    R,
}

impl Turn {
    pub fn letter(self) -> char {
        match self {
            Turn::L => 'L',
            Turn::S => 'S',
            Turn::R => 'R',
        }
    }
}

/// A car path from `q0`: segments `(turn, t)` with `t` the signed length in units of the radius
/// (the turning angle for arcs); negative `t` is driven in reverse.
#[derive(Debug, Clone, PartialEq)]
pub struct CarPath {
    pub q0: [f64; 3],
    pub q1: [f64; 3],
    pub radius: f64,
    pub segments: Vec<(Turn, f64)>,
}

/// `x mod 2π` in [0, 2π).
pub fn mod2pi(x: f64) -> f64 {
    let v = x.rem_euclid(2.0 * PI);
    if v >= 2.0 * PI { 0.0 } else { v }
}

/// Check `(q0, q1, radius)` and return the goal in the start frame scaled by 1/radius:
/// `(x, y, φ)` with φ = φ1 − φ0.
pub(crate) fn normalized(q0: &[f64], q1: &[f64], radius: f64) -> Result<(f64, f64, f64)> {
    check_len("q0", q0, 3)?;
    check_len("q1", q1, 3)?;
    check_positive("radius", radius)?;
    let (dx, dy) = ((q1[1] - q0[1]) / radius, (q1[2] - q0[2]) / radius);
    check_finite("q1 - q0", &[dx, dy])?;
    let (s, c) = q0[0].sin_cos();
    Ok((c * dx + s * dy, -s * dx + c * dy, q1[0] - q0[0]))
}

/// The configuration reached from `q` along `turn` for signed length `u` (units of radius ρ).
pub fn advance(q: &[f64; 3], turn: Turn, u: f64, rho: f64) -> [f64; 3] {
    let [phi, x, y] = *q;
    match turn {
        Turn::S => [phi, x + rho * u * phi.cos(), y + rho * u * phi.sin()],
        Turn::L => [
            phi + u,
            x + rho * ((phi + u).sin() - phi.sin()),
            y - rho * ((phi + u).cos() - phi.cos()),
        ],
        Turn::R => [
            phi - u,
            x - rho * ((phi - u).sin() - phi.sin()),
            y + rho * ((phi - u).cos() - phi.cos()),
        ],
    }
}

impl CarPath {
    /// Total length (m): ρ Σ |t_i|.
    pub fn length(&self) -> f64 {
        self.radius * self.segments.iter().map(|s| s.1.abs()).sum::<f64>()
    }

    /// The path type, e.g. "LSR".
    pub fn word(&self) -> String {
        self.segments.iter().map(|s| s.0.letter()).collect()
    }

    /// The configuration at the end of the segments, integrated from q0 (φ unwrapped).
    pub fn end(&self) -> [f64; 3] {
        let mut q = self.q0;
        for &(turn, t) in &self.segments {
            q = advance(&q, turn, t, self.radius);
        }
        q
    }

    /// Configurations every `step` metres of path length (those more than 1e-9 step before the
    /// end), plus the end: max(1, ⌈L/step − 1e-9⌉) + 1 rows `(φ, x, y)` with φ
    /// continuous (unwrapped) from q0's. The first row is q0 exactly; the last has q1's x, y
    /// exactly and q1's φ plus the multiple of 2π that keeps φ continuous.
    pub fn sample(&self, step: f64) -> Result<Vec<[f64; 3]>> {
        check_positive("step", step)?;
        let total = self.length();
        let n = (total / step).ceil().max(1.0);
        if n > 1e8 {
            return Err(crate::MrError::invalid(
                "step",
                format!("{step} gives more than 1e8 samples for a path of length {total}"),
            ));
        }
        let mut out = Vec::with_capacity(n as usize + 1);
        let mut q = self.q0;
        let mut s0 = 0.0; // path length at the start of the current segment
        let mut k = 0usize;
        // Samples strictly before the end (a sample within 1e-9 step of it would duplicate it).
        let last = total - 1e-9 * step;
        for &(turn, t) in &self.segments {
            let len = self.radius * t.abs();
            while (k as f64) * step < s0 + len && (k as f64) * step < last {
                let ds = (k as f64) * step - s0;
                out.push(advance(
                    &q,
                    turn,
                    t.signum() * ds / self.radius,
                    self.radius,
                ));
                k += 1;
            }
            q = advance(&q, turn, t, self.radius);
            s0 += len;
        }
        if out.is_empty() {
            out.push(self.q0);
        }
        out[0] = self.q0;
        let wraps = ((q[0] - self.q1[0]) / (2.0 * PI)).round();
        out.push([self.q1[0] + 2.0 * PI * wraps, self.q1[1], self.q1[2]]);
        Ok(out)
    }
}
