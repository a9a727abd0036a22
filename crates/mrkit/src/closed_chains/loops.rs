//! The general closed chain (book sections 7.2-7.3): loops of joints with screw axes, the
//! actuated joints chosen by the user.
//!
//! Joint j has the screw axis `S_j` in the fixed frame at the home configuration θ = 0, which is
//! assembled. A loop is a sequence of joints met walking from the ground around to the ground,
//! each with a direction σ = ±1 (−1 when the loop passes the joint from its child link to its
//! parent); its closure is the product of exponentials (section 7.2)
//!
//! ```text
//!   h_loop(θ) = log( Π_k exp([S_{j_k}] σ_k θ_{j_k}) ) = 0 ,
//! ```
//!
//! which holds at θ = 0 by construction. Differentiating, `Ṫ T⁻¹ = Σ_k σ_k Ad(Π_{i<k}) S_{j_k}
//! θ̇_{j_k} = 0`: the loop's constraint Jacobian is the space Jacobian of the loop walked as an
//! open chain. Stacking the loops gives H (6 rows per loop, or the 3 rows (ω_z, v_x, v_y) for
//! planar mechanisms), split into actuated and passive columns:
//!
//! ```text
//!   H_a θ̇_a + H_p θ̇_p = 0  ⇒  θ̇_p = −H_p⁺ H_a θ̇_a ,
//!   V_s = J_ee,a θ̇_a + J_ee,p θ̇_p = (J_ee,a − J_ee,p H_p⁺ H_a) θ̇_a = J_a θ̇_a ,
//! ```
//!
//! with `J_ee` the space Jacobian of a path of joints from the ground to the end-effector link.

use nalgebra::{DMatrix, DVector, Matrix4, Vector6};

use super::singularity::{Singularity, classify};
use super::{CLOSURE_TOL, check_finite};
use crate::error::{MrError, Result};
use crate::lie::se3;

/// A joint met along a loop or a path, with the direction of travel (±1).
pub type Step = (usize, f64);

#[derive(Debug, Clone, PartialEq)]
pub struct LoopChain {
    pub screws: Vec<Vector6<f64>>,
    pub loops: Vec<Vec<Step>>,
    pub actuated: Vec<usize>,
    pub passive: Vec<usize>,
    pub ee_path: Vec<Step>,
    pub ee_home: Matrix4<f64>,
    pub planar: bool,
}

/// The outcome of solving the loop closures for the passive joints.
#[derive(Debug, Clone, PartialEq)]
pub struct ClosureResult {
    /// All joint values (the actuated ones as given).
    pub theta: DVector<f64>,
    pub converged: bool,
    pub iterations: usize,
    /// Largest |component| of the stacked closure residual.
    pub residual: f64,
}

const PLANAR_ROWS: [usize; 3] = [2, 3, 4];

fn check_steps(steps: &[Step], n: usize, arg: &str) -> Result<()> {
    for &(j, s) in steps {
        if j >= n {
            return Err(MrError::invalid(
                arg,
                format!("joint index {j} out of range for {n} joints"),
            ));
        }
        if s != 1.0 && s != -1.0 {
            return Err(MrError::invalid(
                arg,
                format!("direction {s} of joint {j}: expected +1 or -1"),
            ));
        }
    }
    Ok(())
}

impl LoopChain {
    pub fn new(
        screws: Vec<Vector6<f64>>,
        loops: Vec<Vec<Step>>,
        actuated: Vec<usize>,
        ee_path: Vec<Step>,
        ee_home: Matrix4<f64>,
        planar: bool,
    ) -> Result<Self> {
        let n = screws.len();
        if n == 0 {
            return Err(MrError::invalid(
                "screw_axes",
                "expected at least one joint",
            ));
        }
        for s in &screws {
            check_finite(s.as_slice(), "screw_axes")?;
            let w = s.fixed_rows::<3>(0).norm();
            let v = s.fixed_rows::<3>(3).norm();
            if !((w - 1.0).abs() < 1e-6 || (w == 0.0 && (v - 1.0).abs() < 1e-6)) {
                return Err(MrError::invalid(
                    "screw_axes",
                    "each screw axis needs a unit rotation part, or zero rotation and a unit translation",
                ));
            }
        }
        if loops.is_empty() || loops.iter().any(|l| l.len() < 2) {
            return Err(MrError::invalid(
                "loops",
                "expected at least one loop of two or more joints",
            ));
        }
        for l in &loops {
            check_steps(l, n, "loops")?;
        }
        check_steps(&ee_path, n, "end_effector")?;
        check_finite(ee_home.as_slice(), "end_effector")?;
        se3::check(&ee_home, "end_effector")?;
        let mut seen = vec![false; n];
        for &a in &actuated {
            if a >= n || seen[a] {
                return Err(MrError::invalid(
                    "actuated",
                    format!("joint {a} out of range or repeated"),
                ));
            }
            seen[a] = true;
        }
        if actuated.is_empty() {
            return Err(MrError::invalid(
                "actuated",
                "expected at least one actuated joint",
            ));
        }
        let passive = (0..n).filter(|&j| !seen[j]).collect();
        Ok(LoopChain {
            screws,
            loops,
            actuated,
            passive,
            ee_path,
            ee_home,
            planar,
        })
    }

    pub fn dof(&self) -> usize {
        self.screws.len()
    }

    /// Rows of the stacked closure h and of H: 6 per loop, or 3 when planar.
    pub fn constraint_rows(&self) -> usize {
        self.rows() * self.loops.len()
    }

    fn rows(&self) -> usize {
        if self.planar { 3 } else { 6 }
    }

    /// Product of exponentials along `steps` and its space Jacobian (6 × n, zero columns for
    /// joints not on the path; a joint met twice adds up).
    fn walk(&self, steps: &[Step], theta: &DVector<f64>) -> (Matrix4<f64>, DMatrix<f64>) {
        let mut t = Matrix4::identity();
        let mut j = DMatrix::zeros(6, self.dof());
        for &(k, s) in steps {
            let col = se3::adjoint_apply(&t, &self.screws[k]) * s;
            for r in 0..6 {
                j[(r, k)] += col[r];
            }
            t *= se3::exp(&(self.screws[k] * (s * theta[k])));
        }
        (t, j)
    }

    fn pick(&self, v: &Vector6<f64>) -> Vec<f64> {
        if self.planar {
            PLANAR_ROWS.iter().map(|&r| v[r]).collect()
        } else {
            v.iter().cloned().collect()
        }
    }

    fn check_theta(&self, theta: &DVector<f64>) -> Result<()> {
        if theta.len() != self.dof() {
            return Err(MrError::shape(
                "theta",
                format!("({},)", self.dof()),
                format!("({},)", theta.len()),
            ));
        }
        check_finite(theta.as_slice(), "theta")
    }

    /// The stacked closure residuals `log(Π exp)` (6 or 3 per loop).
    pub fn closure(&self, theta: &DVector<f64>) -> Result<DVector<f64>> {
        self.check_theta(theta)?;
        let mut out = Vec::new();
        for l in &self.loops {
            out.extend(self.pick(&se3::log(&self.walk(l, theta).0)));
        }
        Ok(DVector::from_vec(out))
    }

    /// The constraint Jacobian H (rows × n).
    pub fn constraint_jacobian(&self, theta: &DVector<f64>) -> Result<DMatrix<f64>> {
        self.check_theta(theta)?;
        let m = self.rows();
        let mut h = DMatrix::zeros(m * self.loops.len(), self.dof());
        for (li, l) in self.loops.iter().enumerate() {
            let (_, j) = self.walk(l, theta);
            for (ri, r) in (0..6)
                .filter(|r| !self.planar || PLANAR_ROWS.contains(r))
                .enumerate()
            {
                for c in 0..self.dof() {
                    h[(li * m + ri, c)] = j[(r, c)];
                }
            }
        }
        Ok(h)
    }

    fn split(&self, h: &DMatrix<f64>) -> (DMatrix<f64>, DMatrix<f64>) {
        let ha = DMatrix::from_fn(h.nrows(), self.actuated.len(), |r, c| {
            h[(r, self.actuated[c])]
        });
        let hp = DMatrix::from_fn(h.nrows(), self.passive.len(), |r, c| {
            h[(r, self.passive[c])]
        });
        (ha, hp)
    }

    /// The end-effector pose `Π_path exp(...) M`.
    pub fn end_effector(&self, theta: &DVector<f64>) -> Result<Matrix4<f64>> {
        self.check_theta(theta)?;
        Ok(self.walk(&self.ee_path, theta).0 * self.ee_home)
    }

    /// `dθ_p/dθ_a = −H_p⁺ H_a` (n_p × n_a), an error at an actuator singularity (H_p without
    /// full column rank).
    pub fn passive_jacobian(&self, theta: &DVector<f64>) -> Result<DMatrix<f64>> {
        let h = self.constraint_jacobian(theta)?;
        super::check_finite_matrix(h.as_slice(), "theta")?;
        let (ha, hp) = self.split(&h);
        let svd = crate::linalg::svd(hp.clone(), true, true, "passive Jacobian")?;
        let smax = svd.singular_values.max();
        let smin = svd.singular_values.min();
        if hp.ncols() > hp.nrows() || !(smin > super::RANK_TOL * smax) {
            return Err(MrError::invalid(
                "theta",
                "actuator singularity: the passive joints are not determined by the actuated ones",
            ));
        }
        let x = svd
            .solve(&ha, 0.0)
            .map_err(|e| MrError::numerical(e.to_string()))?;
        Ok(-x)
    }

    /// The forward Jacobian `J_a` (6 × n_a): `V_s = J_a θ̇_a` for the end-effector twist in the
    /// fixed frame.
    pub fn forward_jacobian(&self, theta: &DVector<f64>) -> Result<DMatrix<f64>> {
        let dp = self.passive_jacobian(theta)?;
        let (_, jee) = self.walk(&self.ee_path, theta);
        let (ja, jp) = self.split(&jee);
        Ok(ja + jp * dp)
    }

    /// Solve the loop closures for the passive joints with the actuated joints held at their
    /// values in `theta` (the passive values are the starting guess): Gauss-Newton
    /// `θ_p ← θ_p − α H_p⁺ h(θ)` with α halved until ‖h‖ decreases (the derivative of log at
    /// the identity is the identity, so full steps converge quadratically near a regular
    /// solution).
    pub fn solve_passive(
        &self,
        theta: &DVector<f64>,
        tol: f64,
        max_iterations: usize,
    ) -> Result<ClosureResult> {
        self.check_theta(theta)?;
        let mut th = theta.clone();
        let mut h = self.closure(&th)?;
        let mut it = 0;
        let tol = if tol > 0.0 { tol } else { CLOSURE_TOL };
        while it < max_iterations && h.amax() > tol {
            it += 1;
            let hm = self.constraint_jacobian(&th)?;
            if !(hm.iter().all(|v| v.is_finite()) && h.iter().all(|v| v.is_finite())) {
                break;
            }
            let (_, hp) = self.split(&hm);
            let Ok(svd) = crate::linalg::svd(hp, true, true, "loop closure") else {
                break;
            };
            let Ok(step) = svd.solve(&h, 1e-12) else {
                break;
            };
            // Backtracking on ‖h‖₂ (the quantity Gauss-Newton decreases): full step first.
            let mut alpha = 1.0;
            let mut accepted = false;
            for _ in 0..12 {
                let mut trial = th.clone();
                for (c, &j) in self.passive.iter().enumerate() {
                    trial[j] -= alpha * step[c];
                }
                let hn = self.closure(&trial)?;
                if hn.norm() < h.norm() {
                    (th, h) = (trial, hn);
                    accepted = true;
                    break;
                }
                alpha *= 0.5;
            }
            if !accepted {
                break; // a local minimum of ‖h‖ that does not close the loops
            }
        }
        let residual = h.amax();
        Ok(ClosureResult {
            theta: th,
            converged: residual <= tol,
            iterations: it,
            residual,
        })
    }

    /// Singularity classification (section 7.4) with H split by the actuated joints and the
    /// end-effector Jacobian `J_ee` (planar: rows (ω_z, v_x, v_y)).
    pub fn singularity(&self, theta: &DVector<f64>, tol: f64) -> Result<Singularity> {
        let h = self.constraint_jacobian(theta)?;
        let (ha, hp) = self.split(&h);
        let (_, jee) = self.walk(&self.ee_path, theta);
        let rows: Vec<usize> = (0..6)
            .filter(|r| !self.planar || PLANAR_ROWS.contains(r))
            .collect();
        // Columns reordered (actuated, passive) as classify expects.
        let order: Vec<usize> = self
            .actuated
            .iter()
            .chain(self.passive.iter())
            .cloned()
            .collect();
        let e = DMatrix::from_fn(rows.len(), order.len(), |r, c| jee[(rows[r], order[c])]);
        classify(&ha, &hp, &e, tol, "theta")
    }
}
