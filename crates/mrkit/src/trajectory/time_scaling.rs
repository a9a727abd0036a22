//! Time scalings s(t): [0, T] → [0, 1] (book section 9.2). Each is a one-component
//! [`PiecewisePoly`]; evaluation outside [0, T] clamps to the rest states s = 0 and s = 1.

use super::poly::{PiecewisePoly, hermite_coefficients};
use crate::error::{MrError, Result};

/// A duration must be finite and positive.
pub fn check_duration(arg: &str, t: f64) -> Result<()> {
    if !t.is_finite() {
        return Err(MrError::non_finite(arg));
    }
    if t <= 0.0 {
        return Err(MrError::invalid(
            arg,
            format!("a duration must be positive, got {t}"),
        ));
    }
    Ok(())
}

fn check_positive(arg: &str, v: f64) -> Result<()> {
    if !v.is_finite() {
        return Err(MrError::non_finite(arg));
    }
    if v <= 0.0 {
        return Err(MrError::invalid(arg, format!("must be positive, got {v}")));
    }
    Ok(())
}

/// The cubic rest-to-rest scaling in normalised time r = t/T ∈ [0, 1]: `s = r²(3 − 2r)`
/// (eq. 9.9 with ṡ(0) = ṡ(T) = 0, Horner form). r is clamped to [0, 1].
#[inline]
pub fn cubic_s(r: f64) -> f64 {
    let r = r.clamp(0.0, 1.0);
    r * r * (3.0 - 2.0 * r)
}

/// The quintic rest-to-rest scaling in r = t/T ∈ [0, 1]: `s = r³(10 − 15r + 6r²)` (eq. 9.14
/// with zero end velocities and accelerations). r is clamped to [0, 1].
#[inline]
pub fn quintic_s(r: f64) -> f64 {
    let r = r.clamp(0.0, 1.0);
    r * r * r * (10.0 + r * (-15.0 + 6.0 * r))
}

/// Cubic time scaling `s = 3(t/T)² − 2(t/T)³` (eq. 9.9 with ṡ(0) = ṡ(T) = 0).
pub fn cubic(t_total: f64) -> Result<PiecewisePoly> {
    check_duration("T", t_total)?;
    let t2 = t_total * t_total;
    PiecewisePoly::single(
        0.0,
        t_total,
        &[vec![0.0, 0.0, 3.0 / t2, -2.0 / (t2 * t_total)]],
    )
}

/// Quintic time scaling `s = 10(t/T)³ − 15(t/T)⁴ + 6(t/T)⁵` (eq. 9.14 with zero end velocities
/// and accelerations).
pub fn quintic(t_total: f64) -> Result<PiecewisePoly> {
    check_duration("T", t_total)?;
    let t3 = t_total * t_total * t_total;
    PiecewisePoly::single(
        0.0,
        t_total,
        &[vec![
            0.0,
            0.0,
            0.0,
            10.0 / t3,
            -15.0 / (t3 * t_total),
            6.0 / (t3 * t_total * t_total),
        ]],
    )
}

/// The polynomial on [t0, t1] matching `start = (s, ṡ, s̈, …)` at t0 and `end` at t1; its degree
/// is `start.len() + end.len() − 1`.
pub fn polynomial(t0: f64, t1: f64, start: &[f64], end: &[f64]) -> Result<PiecewisePoly> {
    let c = hermite_coefficients(t0, t1, start, end)?;
    PiecewisePoly::single(t0, t1, &[c])
}

/// Which two of (v, a, T) determined a trapezoid, and the resulting three.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrapezoidParams {
    pub v: f64,
    pub a: f64,
    pub t: f64,
}

/// Solve the trapezoidal profile (section 9.2.2.2) from any two of the cruise velocity `v`, the
/// acceleration `a` and the duration `T`, for a motion from s = 0 to s = 1:
/// - (v, a): `T = (a + v²)/(v a)`, feasible iff `v²/a ≤ 1` (eq. 9.16);
/// - (v, T): `a = v²/(vT − 1)`, feasible iff `1 < vT ≤ 2`;
/// - (a, T): `v = (aT − √(a²T² − 4a))/2`, feasible iff `aT² ≥ 4`.
pub fn trapezoid_params(v: Option<f64>, a: Option<f64>, t: Option<f64>) -> Result<TrapezoidParams> {
    match (v, a, t) {
        (Some(v), Some(a), None) => {
            check_positive("v_max", v)?;
            check_positive("a_max", a)?;
            if v * v / a > 1.0 * (1.0 + 1e-12) {
                return Err(MrError::infeasible(
                    "v_max",
                    format!(
                        "the cruise velocity cannot be reached: v²/a = {} > 1 (the book's \
                         condition v²/a ≤ 1); the fastest profile with this acceleration is a \
                         triangle peaking at √a = {}",
                        v * v / a,
                        a.sqrt()
                    ),
                ));
            }
            Ok(TrapezoidParams {
                v,
                a,
                t: (a + v * v) / (v * a),
            })
        }
        (Some(v), None, Some(t)) => {
            check_positive("v_max", v)?;
            check_duration("T", t)?;
            let vt = v * t;
            if vt <= 1.0 {
                return Err(MrError::infeasible(
                    "v_max",
                    format!(
                        "v T = {vt} ≤ 1: even cruising at v the whole time does not reach s = 1"
                    ),
                ));
            }
            if vt > 2.0 * (1.0 + 1e-12) {
                return Err(MrError::infeasible(
                    "v_max",
                    format!(
                        "v T = {vt} > 2: no trapezoid with cruise velocity v lasts T (the \
                         triangle, vT = 2, is the slowest)"
                    ),
                ));
            }
            Ok(TrapezoidParams {
                v,
                a: v * v / (vt - 1.0),
                t,
            })
        }
        (None, Some(a), Some(t)) => {
            check_positive("a_max", a)?;
            check_duration("T", t)?;
            let disc = a * a * t * t - 4.0 * a;
            if disc < -1e-12 * a * a * t * t {
                return Err(MrError::infeasible(
                    "a_max",
                    format!(
                        "a T² = {} < 4: the motion cannot be completed in T",
                        a * t * t
                    ),
                ));
            }
            Ok(TrapezoidParams {
                v: 0.5 * (a * t - disc.max(0.0).sqrt()),
                a,
                t,
            })
        }
        _ => Err(MrError::invalid(
            "trapezoidal",
            "give exactly two of v_max, a_max and T",
        )),
    }
}

/// Trapezoidal time scaling (section 9.2.2.2): accelerate at a, cruise at v, decelerate at a.
pub fn trapezoidal(v: Option<f64>, a: Option<f64>, t: Option<f64>) -> Result<PiecewisePoly> {
    let p = trapezoid_params(v, a, t)?;
    let ta = (p.v / p.a).min(0.5 * p.t);
    let s1 = 0.5 * p.a * ta * ta;
    let tc = p.t - 2.0 * ta;
    let mut breaks = vec![0.0, ta];
    let mut coefs = vec![0.0, 0.0, 0.5 * p.a];
    let vpeak = p.a * ta;
    if tc > 1e-12 * p.t {
        breaks.push(ta + tc);
        coefs.extend_from_slice(&[s1, vpeak, 0.0]);
    }
    breaks.push(p.t);
    coefs.extend_from_slice(&[1.0 - s1, vpeak, -0.5 * p.a]);
    PiecewisePoly::new(breaks, 1, 3, coefs)
}

/// The seven-segment jerk-limited ("S-curve") profile from s = 0 to 1 with |ṡ| ≤ v,
/// |s̈| ≤ a, |s⃛| ≤ j (section 9.2.2.3's S-curve): jerk +j, 0, −j while accelerating, cruise,
/// then the mirror image. Limits that cannot be reached are lowered: the peak acceleration to
/// √(v j) when v < a²/j, the cruise velocity to the largest that fits the distance.
pub fn s_curve(v: f64, a: f64, j: f64) -> Result<PiecewisePoly> {
    check_positive("v_max", v)?;
    check_positive("a_max", a)?;
    check_positive("j_max", j)?;
    // Accelerating from 0 to v takes T1 = v/a + a/j (a reached, v ≥ a²/j) or 2√(v/j); by symmetry
    // it covers v T1 / 2, so the whole motion without cruise covers v T1.
    let t1 = |v: f64| {
        if v >= a * a / j {
            v / a + a / j
        } else {
            2.0 * (v / j).sqrt()
        }
    };
    let mut v = v;
    if v * t1(v) > 1.0 {
        // v²/a + v a/j = 1 (a reached) or 2 v^{3/2}/√j = 1 (a not reached).
        let r = a / j;
        let cand = 0.5 * a * (-r + (r * r + 4.0 / a).sqrt());
        v = if cand >= a * a / j {
            cand
        } else {
            (0.25 * j).cbrt()
        };
    }
    let ap = a.min((v * j).sqrt());
    let tj = ap / j; // jerk phase
    let ta = v / ap - tj; // constant-acceleration phase (≥ 0)
    let ta = ta.max(0.0);
    let tacc = 2.0 * tj + ta;
    let dacc = 0.5 * v * tacc;
    let tcruise = ((1.0 - 2.0 * dacc) / v).max(0.0);
    // Build segments by integrating the piecewise-constant jerk.
    let jerks = [j, 0.0, -j, 0.0, -j, 0.0, j];
    let durs = [tj, ta, tj, tcruise, tj, ta, tj];
    let mut breaks = vec![0.0];
    let mut coefs = Vec::new();
    let (mut s, mut sd, mut sdd, mut t) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (&jk, &d) in jerks.iter().zip(&durs) {
        if d <= 1e-12 * tacc {
            continue;
        }
        coefs.extend_from_slice(&[s, sd, 0.5 * sdd, jk / 6.0]);
        s += sd * d + 0.5 * sdd * d * d + jk * d * d * d / 6.0;
        sd += sdd * d + 0.5 * jk * d * d;
        sdd += jk * d;
        t += d;
        breaks.push(t);
    }
    // Remove the rounding drift of the last segment so that s(T) = 1 exactly.
    let nseg = breaks.len() - 1;
    if nseg > 0 {
        let k = nseg - 1;
        let d = breaks[k + 1] - breaks[k];
        let c = &coefs[4 * k..4 * k + 4];
        let end = c[0] + c[1] * d + c[2] * d * d + c[3] * d * d * d;
        coefs[4 * k] += 1.0 - end;
    }
    PiecewisePoly::new(breaks, 1, 4, coefs)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval(p: &PiecewisePoly, t: f64) -> [f64; 4] {
        let mut o = [0.0; 4];
        p.eval_into(t, 3, &mut o);
        o
    }

    #[test]
    fn closed_forms_match_the_polynomials() {
        let (c, q) = (cubic(2.5).unwrap(), quintic(2.5).unwrap());
        for k in -2..=22 {
            let t = 2.5 * k as f64 / 20.0;
            assert!((cubic_s(t / 2.5) - eval(&c, t)[0]).abs() < 1e-15);
            assert!((quintic_s(t / 2.5) - eval(&q, t)[0]).abs() < 1e-15);
        }
        assert_eq!(
            (cubic_s(1.0), quintic_s(1.0), cubic_s(0.0)),
            (1.0, 1.0, 0.0)
        );
    }

    #[test]
    fn trapezoid_three_ways_agree() {
        let a = trapezoidal(Some(0.8), Some(1.0), None).unwrap();
        let t = a.end();
        let b = trapezoidal(Some(0.8), None, Some(t)).unwrap();
        let c = trapezoidal(None, Some(1.0), Some(t)).unwrap();
        for k in 0..=20 {
            let tt = t * k as f64 / 20.0;
            let (x, y, z) = (eval(&a, tt), eval(&b, tt), eval(&c, tt));
            for d in 0..2 {
                assert!((x[d] - y[d]).abs() < 1e-12 && (x[d] - z[d]).abs() < 1e-9);
            }
        }
        assert!((eval(&a, t)[0] - 1.0).abs() < 1e-15);
    }

    #[test]
    fn infeasible_trapezoids_are_rejected() {
        assert!(trapezoidal(Some(2.0), Some(1.0), None).is_err());
        assert!(trapezoidal(Some(0.4), None, Some(2.0)).is_err());
        assert!(trapezoidal(None, Some(1.0), Some(1.0)).is_err());
        assert!(cubic(-1.0).is_err());
    }

    #[test]
    fn s_curve_respects_limits() {
        for &(v, a, j) in &[
            (1.0, 2.0, 10.0),
            (0.3, 10.0, 5.0),
            (10.0, 10.0, 10.0),
            (0.5, 0.4, 100.0),
        ] {
            let p = s_curve(v, a, j).unwrap();
            let t = p.end();
            assert!((eval(&p, t)[0] - 1.0).abs() < 1e-12);
            for k in 0..=400 {
                let e = eval(&p, t * k as f64 / 400.0);
                assert!(e[1] <= v * (1.0 + 1e-9) && e[1] >= -1e-12);
                assert!(e[2].abs() <= a * (1.0 + 1e-9));
                assert!(e[3].abs() <= j * (1.0 + 1e-9));
            }
            assert!(eval(&p, t)[1].abs() < 1e-9 && eval(&p, t)[2].abs() < 1e-9);
        }
    }
}
