//! The bang-bang construction of book section 9.4.2: the final curve F, forward curves of
//! maximum acceleration, the bisection for the deceleration curve tangent to the velocity limit
//! curve, sliding along velocity caps, and zero-inertia corners.

use super::*;

/// Append a curve integrated forward with s̈ = U: mode `Max`, except that runs of chord (stiff)
/// steps become `Slide` pieces (constant s̈ on each interval).
pub(super) fn push_forward(pieces: &mut Vec<(Mode, Curve)>, a: Curve) {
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
pub(super) fn push_reversed(pieces: &mut Vec<(Mode, Curve)>, back: &Curve, sc: f64, xc: f64) {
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
pub(super) fn bang_bang<C: PathConstraints>(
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

/// The book's bisection: the largest x' ∈ [0, x_lim] such that s̈ = L integrated forward from
/// (s_lim, x') does not penetrate the velocity limit curve; returns the tangent point (where the
/// curve comes closest to the limit) and that curve.
pub(super) fn tangent_search<C: PathConstraints>(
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
        MrError::infeasible(
            "limits",
            format!(
                "infeasible: at s = {s_lim:.4} no deceleration curve below the velocity limit \
                 exists (the path cannot be followed beyond this point)"
            ),
        )
    })
}

/// Relative gap to the velocity limit below which the bisection's closest approach counts as a
/// tangency (a genuine tangent curve touches to the bisection's resolution, ~1e-12).
pub(super) const TANGENCY_GAP: f64 = 1e-3;

/// The book's tangent search; where it finds no genuine tangency (at a zero-inertia point the
/// velocity limit curve has a corner that the optimal profile passes through, and the book's
/// bisection does not apply) the profile follows the controllable-set boundary K instead: from
/// where the profile meets K, along K (minimum acceleration, or the limit itself at the corner)
/// until maximum acceleration leaves K again.
#[allow(clippy::too_many_arguments)]
pub(super) fn tangent_or_singular<C: PathConstraints>(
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
pub(super) fn follow_controllable<C: PathConstraints>(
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
pub(super) fn finish_tangent<C: PathConstraints>(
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
