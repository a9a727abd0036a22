//! Shortest paths of the Reeds-Shepp car (forward and reverse, minimum turning radius ρ; book
//! section 13.3.3). Reeds & Shepp (1990) show the shortest path is one of 48 words of at most five
//! segments (arcs C and straight lines S, with at most two cusps); their formulas 8.1-8.11 give
//! the base families CSC, CCC, CCCC, CCSC and CCSCC for a goal (x, y, φ) in the start frame
//! (units of ρ), and the others follow by the symmetries
//!
//! - time flip (drive the mirror path backwards): (x, y, φ) → (−x, y, −φ), lengths negated;
//! - reflect (swap left and right): (x, y, φ) → (x, −y, −φ), turns L ↔ R;
//! - backwards (reverse the word order): (x, y, φ) → (x cos φ + y sin φ, x sin φ − y cos φ, φ).
//!
//! The structure follows the OMPL implementation (ReedsSheppStateSpace), itself from the paper.

use std::f64::consts::PI;

use super::path::{CarPath, Turn, normalized};
use crate::error::Result;

/// Slack on the sign conditions of the formulas (segment lengths that are zero up to rounding).
const ZERO: f64 = 10.0 * f64::EPSILON;
const HALF_PI: f64 = 0.5 * PI;

use Turn::{L, R, S};

/// The 18 base types of OMPL's table, as turn sequences.
const TYPES: [&[Turn]; 18] = [
    &[L, R, L],
    &[R, L, R],
    &[L, R, L, R],
    &[R, L, R, L],
    &[L, R, S, L],
    &[R, L, S, R],
    &[L, S, R, L],
    &[R, S, L, R],
    &[L, R, S, R],
    &[R, L, S, L],
    &[R, S, R, L],
    &[L, S, L, R],
    &[L, S, R],
    &[R, S, L],
    &[L, S, L],
    &[R, S, R],
    &[L, R, S, L, R],
    &[R, L, S, R, L],
];

fn polar(x: f64, y: f64) -> (f64, f64) {
    (x.hypot(y), y.atan2(x))
}

fn tau_omega(u: f64, v: f64, xi: f64, eta: f64, phi: f64) -> (f64, f64) {
    let delta = mod2pi(u - v);
    let a = u.sin() - delta.sin();
    let b = u.cos() - delta.cos() - 1.0;
    let t1 = (eta * a - xi * b).atan2(xi * a + eta * b);
    let t2 = 2.0 * (delta.cos() - v.cos() - u.cos()) + 3.0;
    let tau = if t2 < 0.0 {
        mod2pi(t1 + PI)
    } else {
        mod2pi(t1)
    };
    (tau, mod2pi(tau - u + v - phi))
}

/// `x` wrapped to [−π, π] (the formulas' angles are signed, unlike Dubins' [0, 2π)).
fn mod2pi(x: f64) -> f64 {
    let v = x % (2.0 * PI);
    if v < -PI {
        v + 2.0 * PI
    } else if v > PI {
        v - 2.0 * PI
    } else {
        v
    }
}

type Tuv = Option<(f64, f64, f64)>;

/// Formula 8.1: L+ S+ L+.
fn lp_sp_lp(x: f64, y: f64, phi: f64) -> Tuv {
    let (u, t) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    if t >= -ZERO {
        let v = mod2pi(phi - t);
        if v >= -ZERO {
            return Some((t, u, v));
        }
    }
    None
}

/// Formula 8.2: L+ S+ R+.
fn lp_sp_rp(x: f64, y: f64, phi: f64) -> Tuv {
    let (u1, t1) = polar(x + phi.sin(), y - 1.0 - phi.cos());
    let u1 = u1 * u1;
    if u1 >= 4.0 {
        let u = (u1 - 4.0).sqrt();
        let t = mod2pi(t1 + 2.0f64.atan2(u));
        let v = mod2pi(t - phi);
        if t >= -ZERO && v >= -ZERO {
            return Some((t, u, v));
        }
    }
    None
}

/// Formula 8.3: L+ R− L.
fn lp_rm_l(x: f64, y: f64, phi: f64) -> Tuv {
    let (u1, theta) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    if u1 <= 4.0 {
        let u = -2.0 * (0.25 * u1).asin();
        let t = mod2pi(theta + 0.5 * u + PI);
        let v = mod2pi(phi - t + u);
        if t >= -ZERO && u <= ZERO {
            return Some((t, u, v));
        }
    }
    None
}

/// Formula 8.7: L+ R+u L−u R−.
fn lp_rup_lum_rm(x: f64, y: f64, phi: f64) -> Tuv {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let rho = 0.25 * (2.0 + (xi * xi + eta * eta).sqrt());
    if rho <= 1.0 {
        let u = rho.acos();
        let (t, v) = tau_omega(u, -u, xi, eta, phi);
        if t >= -ZERO && v <= ZERO {
            return Some((t, u, v));
        }
    }
    None
}

/// Formula 8.8: L+ R−u L−u R+.
fn lp_rum_lum_rp(x: f64, y: f64, phi: f64) -> Tuv {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let rho = (20.0 - xi * xi - eta * eta) / 16.0;
    if (0.0..=1.0).contains(&rho) {
        let u = -rho.acos();
        if u >= -HALF_PI {
            let (t, v) = tau_omega(u, u, xi, eta, phi);
            if t >= -ZERO && v >= -ZERO {
                return Some((t, u, v));
            }
        }
    }
    None
}

/// Formula 8.9: L+ R−π/2 S− L−.
fn lp_rm_sm_lm(x: f64, y: f64, phi: f64) -> Tuv {
    let (rho, theta) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    if rho >= 2.0 {
        let r = (rho * rho - 4.0).sqrt();
        let u = 2.0 - r;
        let t = mod2pi(theta + r.atan2(-2.0));
        let v = mod2pi(phi - HALF_PI - t);
        if t >= -ZERO && u <= ZERO && v <= ZERO {
            return Some((t, u, v));
        }
    }
    None
}

/// Formula 8.10: L+ R−π/2 S− R−.
fn lp_rm_sm_rm(x: f64, y: f64, phi: f64) -> Tuv {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let (rho, theta) = polar(-eta, xi);
    if rho >= 2.0 {
        let t = theta;
        let u = 2.0 - rho;
        let v = mod2pi(t + HALF_PI - phi);
        if t >= -ZERO && u <= ZERO && v <= ZERO {
            return Some((t, u, v));
        }
    }
    None
}

/// Formula 8.11: L+ R−π/2 S− L−π/2 R+.
fn lp_rm_s_lm_rp(x: f64, y: f64, phi: f64) -> Tuv {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let (rho, _) = polar(xi, eta);
    if rho >= 2.0 {
        let u = 4.0 - (rho * rho - 4.0).sqrt();
        if u <= ZERO {
            let t = mod2pi(((4.0 - u) * xi - 2.0 * eta).atan2(-2.0 * xi + (u - 4.0) * eta));
            let v = mod2pi(t - phi);
            if t >= -ZERO && v >= -ZERO {
                return Some((t, u, v));
            }
        }
    }
    None
}

/// Signed segment lengths of a candidate (up to five; the type says how many are used).
type Lengths = [f64; 5];

/// The best candidate so far: base type index and signed segment lengths.
struct Best {
    len: f64,
    kind: usize,
    t: Lengths,
}

impl Best {
    fn offer(&mut self, kind: usize, t: &Lengths, sign: f64) {
        let len: f64 = t.iter().map(|v| v.abs()).sum();
        if len < self.len {
            self.len = len;
            self.kind = kind;
            self.t = t.map(|v| sign * v);
        }
    }
}

/// The four symmetric queries of a base formula: (x, y, φ), time flip, reflect, both. `build`
/// maps (t, u, v) to the segment lengths; `kinds` is (type, reflected type).
fn four(
    best: &mut Best,
    f: fn(f64, f64, f64) -> Tuv,
    (x, y, phi): (f64, f64, f64),
    kinds: (usize, usize),
    build: fn(f64, f64, f64) -> Lengths,
) {
    if let Some((t, u, v)) = f(x, y, phi) {
        best.offer(kinds.0, &build(t, u, v), 1.0);
    }
    if let Some((t, u, v)) = f(-x, y, -phi) {
        best.offer(kinds.0, &build(t, u, v), -1.0);
    }
    if let Some((t, u, v)) = f(x, -y, -phi) {
        best.offer(kinds.1, &build(t, u, v), 1.0);
    }
    if let Some((t, u, v)) = f(-x, -y, phi) {
        best.offer(kinds.1, &build(t, u, v), -1.0);
    }
}

/// The shortest Reeds-Shepp path (normalized goal (x, y, φ) in the start frame).
fn search(x: f64, y: f64, phi: f64) -> Best {
    let mut b = Best {
        len: f64::INFINITY,
        kind: 14,
        t: [0.0; 5],
    };
    let g = (x, y, phi);
    let (sp, cp) = phi.sin_cos();
    let gb = (x * cp + y * sp, x * sp - y * cp, phi);
    // CSC
    four(&mut b, lp_sp_lp, g, (14, 15), |t, u, v| [t, u, v, 0.0, 0.0]);
    four(&mut b, lp_sp_rp, g, (12, 13), |t, u, v| [t, u, v, 0.0, 0.0]);
    // CCC, forwards and backwards
    four(&mut b, lp_rm_l, g, (0, 1), |t, u, v| [t, u, v, 0.0, 0.0]);
    four(&mut b, lp_rm_l, gb, (0, 1), |t, u, v| [v, u, t, 0.0, 0.0]);
    // CCCC
    four(&mut b, lp_rup_lum_rm, g, (2, 3), |t, u, v| {
        [t, u, -u, v, 0.0]
    });
    four(&mut b, lp_rum_lum_rp, g, (2, 3), |t, u, v| {
        [t, u, u, v, 0.0]
    });
    // CCSC, forwards and backwards
    four(&mut b, lp_rm_sm_lm, g, (4, 5), |t, u, v| {
        [t, -HALF_PI, u, v, 0.0]
    });
    four(&mut b, lp_rm_sm_rm, g, (8, 9), |t, u, v| {
        [t, -HALF_PI, u, v, 0.0]
    });
    four(&mut b, lp_rm_sm_lm, gb, (6, 7), |t, u, v| {
        [v, u, -HALF_PI, t, 0.0]
    });
    four(&mut b, lp_rm_sm_rm, gb, (10, 11), |t, u, v| {
        [v, u, -HALF_PI, t, 0.0]
    });
    // CCSCC
    four(&mut b, lp_rm_s_lm_rp, g, (16, 17), |t, u, v| {
        [t, -HALF_PI, u, -HALF_PI, v]
    });
    b
}

/// The shortest Reeds-Shepp path from `q0 = (φ, x, y)` to `q1` with turning radius `radius`.
pub fn reeds_shepp(q0: &[f64], q1: &[f64], radius: f64) -> Result<CarPath> {
    let (x, y, phi) = normalized(q0, q1, radius)?;
    let b = search(x, y, phi);
    Ok(CarPath {
        q0: [q0[0], q0[1], q0[2]],
        q1: [q1[0], q1[1], q1[2]],
        radius,
        segments: TYPES[b.kind].iter().copied().zip(b.t).collect(),
    })
}
