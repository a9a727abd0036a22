//! Piecewise polynomials: the one representation behind every time scaling, joint path and
//! via-point trajectory of chapter 9.
//!
//! A piecewise polynomial of `dim` components has breakpoints `t_0 < t_1 < … < t_K` and on each
//! interval `[t_k, t_{k+1}]` the polynomial `p_k(τ) = Σ_j a_{k,j} τ^j` in the *local* time
//! `τ = t − t_k` (local coefficients keep the evaluation well conditioned far from t = 0).
//! Evaluation outside `[t_0, t_K]` clamps to the end states: position held, derivatives zero.

use crate::error::{MrError, Result};

/// A vector-valued piecewise polynomial with shared breakpoints.
#[derive(Debug, Clone, PartialEq)]
pub struct PiecewisePoly {
    breaks: Vec<f64>,
    dim: usize,
    /// Number of coefficients per polynomial (degree + 1).
    ncoef: usize,
    /// `coefs[(k * dim + i) * ncoef + j]` = a_{k,j} of component i on interval k.
    coefs: Vec<f64>,
}

impl PiecewisePoly {
    /// Build from breakpoints and local coefficients laid out as
    /// `coefs[(k * dim + i) * ncoef + j]`.
    pub fn new(breaks: Vec<f64>, dim: usize, ncoef: usize, coefs: Vec<f64>) -> Result<Self> {
        if breaks.len() < 2 {
            return Err(MrError::invalid(
                "breaks",
                "a piecewise polynomial needs at least two breakpoints",
            ));
        }
        if breaks.iter().any(|b| !b.is_finite()) {
            return Err(MrError::non_finite("breaks"));
        }
        if breaks.windows(2).any(|w| w[1] <= w[0]) {
            return Err(MrError::invalid(
                "breaks",
                "breakpoints must be strictly increasing (every duration positive)",
            ));
        }
        if dim == 0 || ncoef == 0 {
            return Err(MrError::invalid(
                "coefs",
                "need at least one component and one coefficient",
            ));
        }
        let want = (breaks.len() - 1) * dim * ncoef;
        if coefs.len() != want {
            return Err(MrError::shape(
                "coefs",
                format!("{want} coefficients"),
                format!("{}", coefs.len()),
            ));
        }
        if coefs.iter().any(|c| !c.is_finite()) {
            return Err(MrError::non_finite("coefs"));
        }
        Ok(PiecewisePoly {
            breaks,
            dim,
            ncoef,
            coefs,
        })
    }

    /// A single polynomial on `[t0, t1]` with local coefficients per component (`coefs[i][j]`).
    pub fn single(t0: f64, t1: f64, coefs: &[Vec<f64>]) -> Result<Self> {
        let ncoef = coefs.iter().map(|c| c.len()).max().unwrap_or(0);
        let mut flat = vec![0.0; coefs.len() * ncoef];
        for (i, c) in coefs.iter().enumerate() {
            flat[i * ncoef..i * ncoef + c.len()].copy_from_slice(c);
        }
        Self::new(vec![t0, t1], coefs.len(), ncoef, flat)
    }

    /// Concatenate pieces end to end (each piece's first breakpoint must equal the previous
    /// piece's last one). Coefficient counts are padded to the largest.
    pub fn concat(pieces: &[PiecewisePoly]) -> Result<Self> {
        let first = pieces
            .first()
            .ok_or_else(|| MrError::invalid("pieces", "need at least one piece"))?;
        let dim = first.dim;
        let ncoef = pieces.iter().map(|p| p.ncoef).max().unwrap_or(1);
        let mut breaks = vec![first.breaks[0]];
        let mut coefs = Vec::new();
        for (n, p) in pieces.iter().enumerate() {
            if p.dim != dim {
                return Err(MrError::invalid(
                    "pieces",
                    "all pieces need the same dimension",
                ));
            }
            let last = *breaks.last().unwrap_or(&0.0);
            if (p.breaks[0] - last).abs() > 1e-12 * (1.0 + last.abs()) {
                return Err(MrError::invalid(
                    "pieces",
                    format!(
                        "piece {n} starts at t = {} but the previous one ends at t = {last}",
                        p.breaks[0]
                    ),
                ));
            }
            breaks.extend_from_slice(&p.breaks[1..]);
            for k in 0..p.intervals() {
                for i in 0..dim {
                    let c = p.poly(k, i);
                    coefs.extend_from_slice(c);
                    coefs.extend(std::iter::repeat_n(0.0, ncoef - c.len()));
                }
            }
        }
        Self::new(breaks, dim, ncoef, coefs)
    }

    pub fn breaks(&self) -> &[f64] {
        &self.breaks
    }
    pub fn dim(&self) -> usize {
        self.dim
    }
    pub fn ncoef(&self) -> usize {
        self.ncoef
    }
    pub fn coefs(&self) -> &[f64] {
        &self.coefs
    }
    pub fn intervals(&self) -> usize {
        self.breaks.len() - 1
    }
    pub fn start(&self) -> f64 {
        self.breaks[0]
    }
    pub fn end(&self) -> f64 {
        self.breaks[self.breaks.len() - 1]
    }
    /// Local coefficients of component `i` on interval `k`.
    pub fn poly(&self, k: usize, i: usize) -> &[f64] {
        let o = (k * self.dim + i) * self.ncoef;
        &self.coefs[o..o + self.ncoef]
    }

    /// Interval index holding t (binary search), for t already clamped into the domain.
    fn locate(&self, t: f64) -> usize {
        let k = self.breaks.partition_point(|&b| b <= t);
        k.saturating_sub(1).min(self.intervals() - 1)
    }

    /// Derivatives 0..=`order` of every component at t, written to `out[d * dim + i]`
    /// (`out.len() ≥ (order + 1) * dim`). Outside the domain the end position is held and all
    /// derivatives are zero.
    pub fn eval_into(&self, t: f64, order: usize, out: &mut [f64]) {
        let dim = self.dim;
        let (tc, outside) = if t < self.start() {
            (self.start(), true)
        } else if t > self.end() {
            (self.end(), true)
        } else {
            (t, false)
        };
        let k = self.locate(tc);
        let tau = tc - self.breaks[k];
        for i in 0..dim {
            let c = self.poly(k, i);
            for d in 0..=order {
                out[d * dim + i] = if outside && d > 0 {
                    0.0
                } else {
                    horner_derivative(c, d, tau)
                };
            }
        }
    }

    /// The derivative as a new piecewise polynomial.
    pub fn derivative(&self) -> PiecewisePoly {
        let nc = self.ncoef.saturating_sub(1).max(1);
        let mut coefs = Vec::with_capacity(self.intervals() * self.dim * nc);
        for k in 0..self.intervals() {
            for i in 0..self.dim {
                let c = self.poly(k, i);
                for j in 0..nc {
                    coefs.push(if j + 1 < c.len() {
                        c[j + 1] * (j + 1) as f64
                    } else {
                        0.0
                    });
                }
            }
        }
        PiecewisePoly {
            breaks: self.breaks.clone(),
            dim: self.dim,
            ncoef: nc,
            coefs,
        }
    }
}

/// d-th derivative of Σ c_j τ^j at τ (Horner on the differentiated coefficients).
#[inline]
pub fn horner_derivative(c: &[f64], d: usize, tau: f64) -> f64 {
    if d >= c.len() {
        return 0.0;
    }
    let mut acc = 0.0;
    for j in (d..c.len()).rev() {
        // falling factorial j (j-1) ... (j-d+1)
        let mut f = 1.0;
        for m in 0..d {
            f *= (j - m) as f64;
        }
        acc = acc * tau + f * c[j];
    }
    acc
}

/// Solve the dense linear system A x = b (n × n, row-major) by LU with partial pivoting.
/// Returns an error if A is numerically singular.
pub fn solve_dense(n: usize, a: &mut [f64], b: &mut [f64]) -> Result<()> {
    let scale = a
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    for col in 0..n {
        let piv = (col..n)
            .max_by(|&i, &j| a[i * n + col].abs().total_cmp(&a[j * n + col].abs()))
            .unwrap_or(col);
        if a[piv * n + col].abs() <= 1e-14 * scale {
            return Err(MrError::invalid(
                "boundary conditions",
                "the conditions do not determine a unique polynomial (singular system)",
            ));
        }
        if piv != col {
            for j in 0..n {
                a.swap(col * n + j, piv * n + j);
            }
            b.swap(col, piv);
        }
        for r in col + 1..n {
            let f = a[r * n + col] / a[col * n + col];
            if f != 0.0 {
                for j in col..n {
                    a[r * n + j] -= f * a[col * n + j];
                }
                b[r] -= f * b[col];
            }
        }
    }
    for r in (0..n).rev() {
        let mut s = b[r];
        for j in r + 1..n {
            s -= a[r * n + j] * b[j];
        }
        b[r] = s / a[r * n + r];
    }
    Ok(())
}

/// The polynomial of degree `p.len() + q.len() − 1` on `[t0, t1]` (local time τ = t − t0)
/// matching the derivatives `p = (x, ẋ, ẍ, …)` at t0 and `q` at t1 (a Hermite problem; the book's
/// cubic (eq. 9.9) and quintic (eq. 9.14) time scalings and exercise 9.2 are instances).
/// Returns the local coefficients.
pub fn hermite_coefficients(t0: f64, t1: f64, p: &[f64], q: &[f64]) -> Result<Vec<f64>> {
    if !(t1 > t0) || !t0.is_finite() || !t1.is_finite() {
        return Err(MrError::invalid(
            "t1",
            format!("the end time must be finite and after the start time, got [{t0}, {t1}]"),
        ));
    }
    if p.iter().chain(q).any(|v| !v.is_finite()) {
        return Err(MrError::non_finite("boundary conditions"));
    }
    let n = p.len() + q.len();
    if n == 0 {
        return Err(MrError::invalid(
            "boundary conditions",
            "give at least one condition",
        ));
    }
    let h = t1 - t0;
    // In the normalized variable u = τ / h the start conditions fix the first coefficients
    // exactly (c_d = h^d x⁽ᵈ⁾(t0) / d!); the end conditions give a small system for the rest.
    let fact = |d: usize| (1..=d).fold(1.0, |f, m| f * m as f64);
    let mut coef = vec![0.0; n];
    for (d, &v) in p.iter().enumerate() {
        coef[d] = v * h.powi(d as i32) / fact(d);
    }
    let k0 = p.len();
    let m = q.len();
    if m > 0 {
        let mut a = vec![0.0; m * m];
        let mut b = vec![0.0; m];
        for (d, &v) in q.iter().enumerate() {
            // d-th derivative at u = 1 of Σ c_j u^j: Σ_j j!/(j−d)! c_j
            let ff = |j: usize| (0..d).fold(1.0, |f, r| f * (j - r) as f64);
            let mut rhs = v * h.powi(d as i32);
            for (j, cj) in coef.iter().enumerate().take(k0) {
                if j >= d {
                    rhs -= ff(j) * cj;
                }
            }
            for j in k0..n {
                if j >= d {
                    a[d * m + (j - k0)] = ff(j);
                }
            }
            b[d] = rhs;
        }
        solve_dense(m, &mut a, &mut b)?;
        coef[k0..].copy_from_slice(&b);
    }
    Ok(coef
        .iter()
        .enumerate()
        .map(|(j, c)| c / h.powi(j as i32))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubic_hermite_is_the_book_cubic() {
        // s(t) = 3 t²/T² − 2 t³/T³ (eq. 9.9 with zero end velocities)
        let c = hermite_coefficients(0.0, 2.0, &[0.0, 0.0], &[1.0, 0.0]).unwrap();
        let want = [0.0, 0.0, 0.75, -0.25];
        for (a, b) in c.iter().zip(want) {
            assert!((a - b).abs() < 1e-14, "{c:?}");
        }
    }

    #[test]
    fn clamped_outside() {
        let pp = PiecewisePoly::single(0.0, 1.0, &[vec![0.0, 1.0]]).unwrap();
        let mut o = [0.0; 2];
        pp.eval_into(2.0, 1, &mut o);
        assert_eq!(o, [1.0, 0.0]);
        pp.eval_into(-1.0, 1, &mut o);
        assert_eq!(o, [0.0, 0.0]);
    }
}
