//! The configuration space of a robot (book section 10.2): a box of joint limits in which some
//! coordinates wrap around (continuous revolute joints, the circle S¹ of chapter 2), with the
//! distance and straight-line interpolation the short way round.

use crate::error::{MrError, Result};

use super::rng::Rng;

/// A C-space `[lo_1, hi_1) × … × [lo_n, hi_n)`; a wrapped coordinate is a circle of
/// circumference `hi − lo` (2π for a continuous joint given as `[−π, π]`).
#[derive(Clone, Debug, PartialEq)]
pub struct CSpace {
    lower: Vec<f64>,
    upper: Vec<f64>,
    wrapped: Vec<bool>,
}

impl CSpace {
    /// Limits `lower < upper` (finite), one `wrapped` flag per coordinate (empty: none wrap).
    pub fn new(lower: Vec<f64>, upper: Vec<f64>, wrapped: Vec<bool>) -> Result<Self> {
        let n = lower.len();
        if n == 0 {
            return Err(MrError::invalid(
                "bounds",
                "a C-space needs at least one coordinate",
            ));
        }
        if upper.len() != n {
            return Err(MrError::shape(
                "upper",
                format!("({n},)"),
                format!("({},)", upper.len()),
            ));
        }
        let wrapped = if wrapped.is_empty() {
            vec![false; n]
        } else {
            wrapped
        };
        if wrapped.len() != n {
            return Err(MrError::shape(
                "wrapped",
                format!("({n},)"),
                format!("({},)", wrapped.len()),
            ));
        }
        for i in 0..n {
            if !(lower[i].is_finite() && upper[i].is_finite()) {
                return Err(MrError::non_finite("bounds"));
            }
            if !(lower[i] < upper[i]) {
                return Err(MrError::invalid(
                    "bounds",
                    format!(
                        "coordinate {i}: lower {} is not below upper {}",
                        lower[i], upper[i]
                    ),
                ));
            }
        }
        Ok(CSpace {
            lower,
            upper,
            wrapped,
        })
    }

    /// `n` unwrapped coordinates in `[lo, hi]` each.
    pub fn cube(n: usize, lo: f64, hi: f64) -> Result<Self> {
        Self::new(vec![lo; n], vec![hi; n], vec![])
    }

    pub fn dim(&self) -> usize {
        self.lower.len()
    }
    pub fn lower(&self) -> &[f64] {
        &self.lower
    }
    pub fn upper(&self) -> &[f64] {
        &self.upper
    }
    pub fn wrapped(&self) -> &[bool] {
        &self.wrapped
    }

    /// The length of the box's diagonal (wrapped coordinates count half their circumference,
    /// the farthest two points can be): OMPL's "maximum extent".
    pub fn extent(&self) -> f64 {
        (0..self.dim())
            .map(|i| {
                let w = self.upper[i] - self.lower[i];
                if self.wrapped[i] { 0.5 * w } else { w }.powi(2)
            })
            .sum::<f64>()
            .sqrt()
    }

    /// Whether `q` lies within the limits (any value of a wrapped coordinate does).
    pub fn contains(&self, q: &[f64]) -> bool {
        q.len() == self.dim()
            && (0..self.dim()).all(|i| {
                q[i].is_finite()
                    && (self.wrapped[i] || (self.lower[i] <= q[i] && q[i] <= self.upper[i]))
            })
    }

    /// `q` with each wrapped coordinate brought into `[lo, hi)`.
    pub fn normalize(&self, q: &mut [f64]) {
        for (i, qi) in q.iter_mut().enumerate().take(self.dim()) {
            if self.wrapped[i] {
                let w = self.upper[i] - self.lower[i];
                let mut x = (*qi - self.lower[i]).rem_euclid(w);
                if x >= w {
                    x = 0.0;
                }
                *qi = self.lower[i] + x;
            }
        }
    }

    /// The coordinate difference `b − a`, the short way round on wrapped coordinates
    /// (in `[−w/2, w/2]`).
    #[inline]
    pub fn diff1(&self, i: usize, a: f64, b: f64) -> f64 {
        let d = b - a;
        if self.wrapped[i] {
            let w = self.upper[i] - self.lower[i];
            d - w * (d / w).round()
        } else {
            d
        }
    }

    /// Euclidean distance with wrapped coordinates measured the short way round.
    pub fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        (0..self.dim())
            .map(|i| self.diff1(i, a[i], b[i]).powi(2))
            .sum::<f64>()
            .sqrt()
    }

    /// The representative of `b` nearest `a`: `a + (b − a)` with the short-way differences.
    /// The straight segment from `a` to it is the geodesic the planners check and follow.
    pub fn unwrap_toward(&self, a: &[f64], b: &[f64]) -> Vec<f64> {
        (0..self.dim())
            .map(|i| {
                if self.wrapped[i] {
                    a[i] + self.diff1(i, a[i], b[i])
                } else {
                    b[i]
                }
            })
            .collect()
    }

    /// The point a fraction `t` of the way from `a` to `b` (short way round), normalized.
    pub fn interpolate(&self, a: &[f64], b: &[f64], t: f64) -> Vec<f64> {
        let mut q: Vec<f64> = (0..self.dim())
            .map(|i| a[i] + t * self.diff1(i, a[i], b[i]))
            .collect();
        self.normalize(&mut q);
        q
    }

    /// A uniform random configuration.
    pub fn sample(&self, rng: &mut Rng) -> Vec<f64> {
        (0..self.dim())
            .map(|i| rng.range(self.lower[i], self.upper[i]))
            .collect()
    }

    /// The volume of the box (wrapped coordinates: their circumference).
    pub fn volume(&self) -> f64 {
        (0..self.dim())
            .map(|i| self.upper[i] - self.lower[i])
            .product()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn wrapped_distance_goes_the_short_way() {
        let s = CSpace::new(vec![-PI, 0.0], vec![PI, 1.0], vec![true, false]).unwrap();
        let a = [3.0, 0.5];
        let b = [-3.0, 0.5];
        assert!((s.distance(&a, &b) - (2.0 * PI - 6.0)).abs() < 1e-12);
        let m = s.interpolate(&a, &b, 0.5);
        assert!((m[0].abs() - PI).abs() < 1e-12, "{m:?}");
        let u = s.unwrap_toward(&a, &b);
        assert!((u[0] - (2.0 * PI - 3.0)).abs() < 1e-12);
        let mut q = [7.0, 0.2];
        s.normalize(&mut q);
        assert!((q[0] - (7.0 - 2.0 * PI)).abs() < 1e-12);
        assert!(s.contains(&[100.0, 0.5]) && !s.contains(&[0.0, 1.5]));
        assert!(CSpace::new(vec![1.0], vec![0.0], vec![]).is_err());
        assert!(CSpace::new(vec![0.0], vec![f64::NAN], vec![]).is_err());
    }
}
