//! The controllable set K(s) (the largest ṡ² from which the robot can still stop) and the
//! greedy forward pass under it (TOPP-RA's continuous analogue), the fallback of the bang-bang
//! construction.

use super::*;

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
pub(super) fn greedy<C: PathConstraints>(
    sv: &mut Solver<'_, C>,
    kc: &Controllable,
) -> Result<Profile> {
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
            return Err(MrError::infeasible(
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

/// The implicit (backward Euler) step of the greedy pass from x at s_{k−1} to the grid point k:
/// the largest `y ∈ [0, min(K_k, x_hi(s_k))]` such that the constant acceleration
/// `u = (y − x)/(2h)` satisfies every row at `(s_k, y)`, i.e.
/// `lo ≤ (a/(2h) + b) y + c − a x/(2h) ≤ hi` (an interval in y per row); None if empty.
pub(super) fn implicit_step<C: PathConstraints>(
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

/// The upper boundary of the controllable set, K(s) on the grid (ascending s): the largest ṡ²
/// from which the robot can still stop at s = 1, by the backward recursion
/// `K(s) = min(x_hi(s), x reached by integrating s̈ = L backward from K(s + h))`.
/// On stretches where it follows the velocity limit it is flagged `clipped`.
pub(super) struct Controllable {
    pub(super) x: Vec<f64>,
    pub(super) clipped: Vec<bool>,
}

pub(super) fn controllable_curve<C: PathConstraints>(sv: &mut Solver<'_, C>) -> Controllable {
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
pub(super) fn k_step(rows: &[Row], h: f64, knext: f64) -> f64 {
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
