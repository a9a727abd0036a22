//! Polynomial interpolation through via points (book section 9.3): on each segment
//! `[T_k, T_{k+1}]` a cubic matches positions and velocities at both ends (eqs. 9.18 to 9.21), or
//! a quintic matches positions, velocities and accelerations. Velocities (and accelerations) at
//! the via points are given or chosen automatically.

use super::poly::{PiecewisePoly, hermite_coefficients};
use crate::error::{MrError, Result};

/// How the velocities at the interior via points are chosen.
#[derive(Debug, Clone, PartialEq)]
pub enum ViaVelocities {
    /// Given explicitly at every via point, `[k][joint]` (start and end included).
    Given(Vec<Vec<f64>>),
    /// The mean of the neighbouring segments' average velocities, or zero where they differ in
    /// sign (the joint stops where it turns back), per joint. Start/end velocities are given.
    Heuristic { start: Vec<f64>, end: Vec<f64> },
    /// The velocities that make the cubic trajectory twice continuously differentiable (a clamped
    /// cubic spline; one tridiagonal solve per joint). Start/end velocities are given.
    Spline { start: Vec<f64>, end: Vec<f64> },
}

fn check_points(times: &[f64], points: &[Vec<f64>]) -> Result<usize> {
    if times.len() < 2 || times.len() != points.len() {
        return Err(MrError::shape(
            "points",
            format!(
                "one point per time, at least two (got {} times)",
                times.len()
            ),
            format!("{} points", points.len()),
        ));
    }
    if times.iter().any(|t| !t.is_finite()) {
        return Err(MrError::non_finite("times"));
    }
    if times.windows(2).any(|w| w[1] <= w[0]) {
        return Err(MrError::invalid(
            "times",
            "via-point times must be strictly increasing",
        ));
    }
    let n = points[0].len();
    if n == 0 || points.iter().any(|p| p.len() != n) {
        return Err(MrError::invalid(
            "points",
            "every point needs the same, nonzero, length",
        ));
    }
    if points.iter().flatten().any(|v| !v.is_finite()) {
        return Err(MrError::non_finite("points"));
    }
    Ok(n)
}

fn check_len(arg: &str, v: &[f64], n: usize) -> Result<()> {
    if v.len() != n {
        return Err(MrError::shape(
            arg,
            format!("({n},)"),
            format!("({},)", v.len()),
        ));
    }
    if v.iter().any(|x| !x.is_finite()) {
        return Err(MrError::non_finite(arg));
    }
    Ok(())
}

/// Velocities at every via point, `[k][joint]`.
pub fn via_velocities(
    times: &[f64],
    points: &[Vec<f64>],
    how: &ViaVelocities,
) -> Result<Vec<Vec<f64>>> {
    let n = check_points(times, points)?;
    let kk = times.len();
    match how {
        ViaVelocities::Given(v) => {
            if v.len() != kk {
                return Err(MrError::shape(
                    "velocities",
                    format!("{kk} velocity vectors (one per via point)"),
                    format!("{}", v.len()),
                ));
            }
            for vi in v {
                check_len("velocities", vi, n)?;
            }
            Ok(v.clone())
        }
        ViaVelocities::Heuristic { start, end } => {
            check_len("v_start", start, n)?;
            check_len("v_end", end, n)?;
            let mut out = vec![start.clone()];
            for k in 1..kk - 1 {
                let mut v = vec![0.0; n];
                for (j, vj) in v.iter_mut().enumerate() {
                    let d0 = (points[k][j] - points[k - 1][j]) / (times[k] - times[k - 1]);
                    let d1 = (points[k + 1][j] - points[k][j]) / (times[k + 1] - times[k]);
                    *vj = if d0 * d1 > 0.0 { 0.5 * (d0 + d1) } else { 0.0 };
                }
                out.push(v);
            }
            out.push(end.clone());
            Ok(out)
        }
        ViaVelocities::Spline { start, end } => {
            check_len("v_start", start, n)?;
            check_len("v_end", end, n)?;
            let mut out = vec![vec![0.0; n]; kk];
            out[0] = start.clone();
            out[kk - 1] = end.clone();
            let m = kk - 2; // unknowns
            if m == 0 {
                return Ok(out);
            }
            // C² continuity at knot i: h_i v_{i−1} + 2(h_{i−1} + h_i) v_i + h_{i−1} v_{i+1}
            //                          = 3 (h_i d_{i−1} + h_{i−1} d_i).
            for j in 0..n {
                let mut sub = vec![0.0; m];
                let mut diag = vec![0.0; m];
                let mut sup = vec![0.0; m];
                let mut rhs = vec![0.0; m];
                for r in 0..m {
                    let i = r + 1;
                    let h0 = times[i] - times[i - 1];
                    let h1 = times[i + 1] - times[i];
                    let d0 = (points[i][j] - points[i - 1][j]) / h0;
                    let d1 = (points[i + 1][j] - points[i][j]) / h1;
                    sub[r] = h1;
                    diag[r] = 2.0 * (h0 + h1);
                    sup[r] = h0;
                    rhs[r] = 3.0 * (h1 * d0 + h0 * d1);
                }
                rhs[0] -= sub[0] * start[j];
                rhs[m - 1] -= sup[m - 1] * end[j];
                // Thomas algorithm (diagonally dominant, no pivoting needed).
                for r in 1..m {
                    let f = sub[r] / diag[r - 1];
                    diag[r] -= f * sup[r - 1];
                    rhs[r] -= f * rhs[r - 1];
                }
                out[m][j] = rhs[m - 1] / diag[m - 1];
                for r in (0..m - 1).rev() {
                    out[r + 1][j] = (rhs[r] - sup[r] * out[r + 2][j]) / diag[r];
                }
            }
            Ok(out)
        }
    }
}

/// Cubic via-point trajectory: one cubic per segment and joint (eqs. 9.18 to 9.21).
pub fn cubic_via(times: &[f64], points: &[Vec<f64>], how: &ViaVelocities) -> Result<PiecewisePoly> {
    let v = via_velocities(times, points, how)?;
    hermite_pieces(times, points, &v, None)
}

/// Quintic via-point trajectory matching positions, velocities and accelerations at the via
/// points. `accelerations = None` uses the accelerations of the C² cubic spline through the same
/// points and velocities when `how` is `Spline`, zero otherwise.
pub fn quintic_via(
    times: &[f64],
    points: &[Vec<f64>],
    how: &ViaVelocities,
    accelerations: Option<&[Vec<f64>]>,
) -> Result<PiecewisePoly> {
    let n = check_points(times, points)?;
    let v = via_velocities(times, points, how)?;
    let acc = match accelerations {
        Some(a) => {
            if a.len() != times.len() {
                return Err(MrError::shape(
                    "accelerations",
                    format!("{} acceleration vectors", times.len()),
                    format!("{}", a.len()),
                ));
            }
            for ai in a {
                check_len("accelerations", ai, n)?;
            }
            a.to_vec()
        }
        None => {
            if matches!(how, ViaVelocities::Spline { .. }) {
                let cubic = hermite_pieces(times, points, &v, None)?;
                let mut out = Vec::with_capacity(times.len());
                let mut buf = vec![0.0; 3 * n];
                for &t in times.iter() {
                    // The spline's second derivative is continuous at the via points.
                    cubic.eval_into(t, 2, &mut buf);
                    out.push(buf[2 * n..3 * n].to_vec());
                }
                out
            } else {
                vec![vec![0.0; n]; times.len()]
            }
        }
    };
    hermite_pieces(times, points, &v, Some(&acc))
}

fn hermite_pieces(
    times: &[f64],
    points: &[Vec<f64>],
    v: &[Vec<f64>],
    acc: Option<&[Vec<f64>]>,
) -> Result<PiecewisePoly> {
    let n = points[0].len();
    let ncoef = if acc.is_some() { 6 } else { 4 };
    let mut coefs = Vec::with_capacity((times.len() - 1) * n * ncoef);
    for k in 0..times.len() - 1 {
        for j in 0..n {
            let c = match acc {
                Some(a) => hermite_coefficients(
                    times[k],
                    times[k + 1],
                    &[points[k][j], v[k][j], a[k][j]],
                    &[points[k + 1][j], v[k + 1][j], a[k + 1][j]],
                )?,
                None => hermite_coefficients(
                    times[k],
                    times[k + 1],
                    &[points[k][j], v[k][j]],
                    &[points[k + 1][j], v[k + 1][j]],
                )?,
            };
            coefs.extend_from_slice(&c);
        }
    }
    PiecewisePoly::new(times.to_vec(), n, ncoef, coefs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spline_is_c2_and_interpolates() {
        let times = [0.0, 1.0, 2.5, 3.0, 4.2];
        let pts: Vec<Vec<f64>> = vec![
            vec![0.0, 1.0],
            vec![1.0, -1.0],
            vec![0.5, 2.0],
            vec![2.0, 2.0],
            vec![1.0, 0.0],
        ];
        let how = ViaVelocities::Spline {
            start: vec![0.0, 0.0],
            end: vec![0.0, 0.0],
        };
        let pp = cubic_via(&times, &pts, &how).unwrap();
        let mut a = [0.0; 6];
        let mut b = [0.0; 6];
        for k in 1..times.len() - 1 {
            pp.eval_into(times[k] - 1e-9, 2, &mut a);
            pp.eval_into(times[k] + 1e-9, 2, &mut b);
            for i in 0..6 {
                assert!(
                    (a[i] - b[i]).abs() < 1e-6,
                    "knot {k} entry {i}: {a:?} {b:?}"
                );
            }
            pp.eval_into(times[k], 0, &mut a);
            assert!((a[0] - pts[k][0]).abs() < 1e-12);
        }
    }
}
