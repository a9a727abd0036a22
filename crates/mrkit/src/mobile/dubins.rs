//! Shortest paths of the Dubins car (forward only, minimum turning radius ρ; book section
//! 13.3.3): the best of the six words LSL, RSR, LSR, RSL, RLR, LRL (Dubins 1957), with the closed
//! forms of Shkel & Lumelsky (2001) in the frame where the start is at the origin and the goal on
//! the x-axis at distance d (in units of ρ), α and β the start and goal headings there.

use super::path::{CarPath, Turn, mod2pi, normalized};
use crate::error::Result;

/// Squared lengths a hair below zero are rounding of a tangent case: clamp them.
const NEG_ROUND: f64 = 1e-10;

fn sqrt_clamped(x: f64) -> Option<f64> {
    if x >= 0.0 {
        Some(x.sqrt())
    } else if x > -NEG_ROUND {
        Some(0.0)
    } else {
        None
    }
}

/// The candidate (turns, normalized lengths) of one word, if it exists.
fn word(w: usize, d: f64, a: f64, b: f64) -> Option<([Turn; 3], [f64; 3])> {
    use Turn::*;
    let (sa, ca, sb, cb) = (a.sin(), a.cos(), b.sin(), b.cos());
    let cab = ca * cb + sa * sb;
    match w {
        0 => {
            let p = sqrt_clamped(2.0 + d * d - 2.0 * (cab - d * (sa - sb)))?;
            let th = (cb - ca).atan2(d + sa - sb);
            Some(([L, S, L], [mod2pi(th - a), p, mod2pi(b - th)]))
        }
        1 => {
            let p = sqrt_clamped(2.0 + d * d - 2.0 * (cab - d * (sb - sa)))?;
            let th = (ca - cb).atan2(d - sa + sb);
            Some(([R, S, R], [mod2pi(a - th), p, mod2pi(th - b)]))
        }
        2 => {
            let p = sqrt_clamped(-2.0 + d * d + 2.0 * (cab + d * (sa + sb)))?;
            let th = (-ca - cb).atan2(d + sa + sb) - (-2.0f64).atan2(p);
            Some(([L, S, R], [mod2pi(th - a), p, mod2pi(th - b)]))
        }
        3 => {
            let p = sqrt_clamped(d * d - 2.0 + 2.0 * (cab - d * (sa + sb)))?;
            let th = (ca + cb).atan2(d - sa - sb) - 2.0f64.atan2(p);
            Some(([R, S, L], [mod2pi(a - th), p, mod2pi(b - th)]))
        }
        4 => {
            let c = 0.125 * (6.0 - d * d + 2.0 * (cab + d * (sa - sb)));
            if c.abs() > 1.0 {
                return None;
            }
            let p = 2.0 * std::f64::consts::PI - c.acos();
            let th = (ca - cb).atan2(d - sa + sb);
            let t = mod2pi(a - th + 0.5 * p);
            Some(([R, L, R], [t, p, mod2pi(a - b - t + p)]))
        }
        _ => {
            let c = 0.125 * (6.0 - d * d + 2.0 * (cab - d * (sa - sb)));
            if c.abs() > 1.0 {
                return None;
            }
            let p = 2.0 * std::f64::consts::PI - c.acos();
            let th = (cb - ca).atan2(d + sa - sb);
            let t = mod2pi(th - a + 0.5 * p);
            Some(([L, R, L], [t, p, mod2pi(b - a - t + p)]))
        }
    }
}

/// The shortest Dubins path from `q0 = (φ, x, y)` to `q1` with turning radius `radius`.
pub fn dubins(q0: &[f64], q1: &[f64], radius: f64) -> Result<CarPath> {
    let (x, y, phi) = normalized(q0, q1, radius)?;
    let d = x.hypot(y);
    let th = if d > 0.0 { y.atan2(x) } else { 0.0 };
    let (a, b) = (mod2pi(-th), mod2pi(phi - th));
    let mut best: Option<([Turn; 3], [f64; 3])> = None;
    let mut best_len = f64::INFINITY;
    for w in 0..6 {
        if let Some((turns, t)) = word(w, d, a, b) {
            let len = t[0] + t[1] + t[2];
            if len < best_len {
                best_len = len;
                best = Some((turns, t));
            }
        }
    }
    // LSL always exists (p² = (d + sa − sb)² + (cb − ca)² ≥ 0), so `best` is set.
    let (turns, t) = best.expect("LSL exists for every pair");
    Ok(CarPath {
        q0: [q0[0], q0[1], q0[2]],
        q1: [q1[0], q1[1], q1[2]],
        radius,
        segments: turns.iter().copied().zip(t).collect(),
    })
}
