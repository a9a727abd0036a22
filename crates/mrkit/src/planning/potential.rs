//! Virtual potential fields (book section 10.6) for a point robot in ℝⁿ among balls:
//! the attractive potential `P_goal(q) = ½ ζ ‖q − q_goal‖²` plus, for each ball at distance
//! `d(q)` within the range `d₀`, the repulsive `P_B(q) = ½ η (1/d − 1/d₀)²` (zero beyond `d₀`),
//! followed downhill by gradient descent `q ← q − α ∇P` (steps capped at `max_step`).
//! Such a field can have local minima besides the goal (a ball straight between the robot and
//! the goal); the grid wavefront ([`super::grid::wavefront`]) is a navigation function that has
//! none.

use crate::error::{MrError, Result};

/// The field: goal, balls (centre, radius), gains and range.
#[derive(Clone, Debug)]
pub struct PotentialField {
    pub goal: Vec<f64>,
    pub balls: Vec<(Vec<f64>, f64)>,
    pub zeta: f64,
    pub eta: f64,
    pub range: f64,
}

/// How a descent ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Within the tolerance of the goal.
    Goal,
    /// The gradient vanished away from the goal: a local minimum of the field.
    LocalMinimum,
    /// The step limit was reached first.
    Steps,
}

impl PotentialField {
    pub fn new(
        goal: Vec<f64>,
        balls: Vec<(Vec<f64>, f64)>,
        zeta: f64,
        eta: f64,
        range: f64,
    ) -> Result<Self> {
        for (name, v) in [("zeta", zeta), ("eta", eta), ("range", range)] {
            if !(v > 0.0) || !v.is_finite() {
                return Err(MrError::invalid(
                    name,
                    format!("expected a positive number, got {v}"),
                ));
            }
        }
        if balls
            .iter()
            .any(|b| b.0.len() != goal.len() || !(b.1 >= 0.0))
        {
            return Err(MrError::invalid(
                "balls",
                format!("expected centres of length {} and radii ≥ 0", goal.len()),
            ));
        }
        Ok(PotentialField {
            goal,
            balls,
            zeta,
            eta,
            range,
        })
    }

    /// `P(q)`; `inf` inside a ball.
    pub fn value(&self, q: &[f64]) -> f64 {
        let mut p = 0.5
            * self.zeta
            * q.iter()
                .zip(&self.goal)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>();
        for (c, r) in &self.balls {
            let d = q
                .iter()
                .zip(c)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt()
                - r;
            if d <= 0.0 {
                return f64::INFINITY;
            }
            if d < self.range {
                p += 0.5 * self.eta * (1.0 / d - 1.0 / self.range).powi(2);
            }
        }
        p
    }

    /// `∇P(q)`: `ζ (q − q_goal) − η (1/d − 1/d₀) / d² ∇d`, `∇d = (q − c)/‖q − c‖`.
    pub fn gradient(&self, q: &[f64]) -> Vec<f64> {
        let mut g: Vec<f64> = q
            .iter()
            .zip(&self.goal)
            .map(|(a, b)| self.zeta * (a - b))
            .collect();
        for (c, r) in &self.balls {
            let rho = q
                .iter()
                .zip(c)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt();
            let d = rho - r;
            if d > 0.0 && d < self.range && rho > 0.0 {
                let k = -self.eta * (1.0 / d - 1.0 / self.range) / (d * d);
                for i in 0..q.len() {
                    g[i] += k * (q[i] - c[i]) / rho;
                }
            }
        }
        g
    }

    /// Gradient descent from `start`: the visited points and how it ended (`tol`: both the goal
    /// tolerance and the gradient norm below which the descent stops).
    pub fn descend(
        &self,
        start: &[f64],
        step: f64,
        max_step: f64,
        tol: f64,
        max_iter: usize,
    ) -> Result<(Vec<Vec<f64>>, Outcome)> {
        if start.len() != self.goal.len() {
            return Err(MrError::shape(
                "start",
                format!("({},)", self.goal.len()),
                format!("({},)", start.len()),
            ));
        }
        for (name, v) in [("step", step), ("max_step", max_step), ("tol", tol)] {
            if !(v > 0.0) || !v.is_finite() {
                return Err(MrError::invalid(
                    name,
                    format!("expected a positive number, got {v}"),
                ));
            }
        }
        if !self.value(start).is_finite() {
            return Err(MrError::invalid("start", "inside an obstacle"));
        }
        let mut q = start.to_vec();
        let mut path = vec![q.clone()];
        for _ in 0..max_iter {
            let dg = q
                .iter()
                .zip(&self.goal)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt();
            if dg < tol {
                return Ok((path, Outcome::Goal));
            }
            let g = self.gradient(&q);
            let gn = g.iter().map(|x| x * x).sum::<f64>().sqrt();
            if gn < tol {
                return Ok((path, Outcome::LocalMinimum));
            }
            let s = (step * gn).min(max_step) / gn;
            let mut next: Vec<f64> = q.iter().zip(&g).map(|(a, b)| a - s * b).collect();
            // never step into a ball: halve the step until the field is finite and lower
            let mut k = 0;
            while !(self.value(&next) < self.value(&q)) && k < 40 {
                let h = 0.5f64.powi(k + 1) * s;
                next = q.iter().zip(&g).map(|(a, b)| a - h * b).collect();
                k += 1;
            }
            if k == 40 {
                return Ok((path, Outcome::LocalMinimum));
            }
            q = next;
            path.push(q.clone());
        }
        Ok((path, Outcome::Steps))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gradient_matches_finite_differences() {
        let f = PotentialField::new(vec![4.0, 0.5], vec![(vec![2.0, 0.0], 1.0)], 1.0, 2.0, 1.5)
            .unwrap();
        let q = [0.6, 0.7];
        let g = f.gradient(&q);
        for i in 0..2 {
            let mut a = q;
            let mut b = q;
            a[i] += 1e-6;
            b[i] -= 1e-6;
            let fd = (f.value(&a) - f.value(&b)) / 2e-6;
            assert!((fd - g[i]).abs() < 1e-6, "{fd} vs {}", g[i]);
        }
    }

    #[test]
    fn a_ball_on_the_line_to_the_goal_traps_the_descent() {
        let f = PotentialField::new(vec![4.0, 0.0], vec![(vec![2.0, 0.0], 1.0)], 1.0, 1.0, 1.0)
            .unwrap();
        let (p, out) = f.descend(&[0.0, 0.0], 0.1, 0.05, 1e-6, 100_000).unwrap();
        assert_eq!(out, Outcome::LocalMinimum);
        let end = p.last().unwrap();
        assert!(end[1].abs() < 1e-12 && end[0] < 1.0);
        // off the line it slides around the ball to the goal
        let (_, out) = f.descend(&[0.0, 1.0], 0.1, 0.05, 1e-6, 100_000).unwrap();
        assert_eq!(out, Outcome::Goal);
    }
}
