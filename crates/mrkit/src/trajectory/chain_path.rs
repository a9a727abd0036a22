//! The dynamics of an [`OpenChain`] restricted to a joint-space path θ(s) (book eq. 9.32), for
//! the time-optimal solver.
//!
//! With θ̇ = θ' ṡ and θ̈ = θ' s̈ + θ'' ṡ², the equations of motion become
//! `τ = m(s) s̈ + c(s) ṡ² + g(s)` where, by three calls of RNEA at θ(s),
//! ```text
//! m(s) = RNEA(θ, 0, θ', g = 0)      = M(θ) θ'
//! c(s) = RNEA(θ, θ', θ'', g = 0)    = M(θ) θ'' + θ'ᵀ Γ(θ) θ'     (c(θ, θ̇) is quadratic in θ̇)
//! g(s) = RNEA(θ, 0, 0, g)           = g(θ)
//! ```
//! The link transforms are computed once per s and shared by the three passes.

use std::sync::Mutex;

use nalgebra::Vector3;

use super::poly::PiecewisePoly;
use super::time_optimal::PathDynamics;
use crate::dynamics::Workspace;
use crate::dynamics::rnea::rnea_unchecked;
use crate::error::{MrError, Result};
use crate::model::OpenChain;

/// A robot and a joint path θ(s), s ∈ [0, 1].
pub struct ChainPath {
    chain: OpenChain,
    path: PiecewisePoly,
    gravity: Vector3<f64>,
    ws: Mutex<(Workspace, Vec<f64>)>,
}

impl ChainPath {
    /// `path` must have `chain.dof()` components on the domain [0, 1]; the chain needs inertias.
    pub fn new(chain: OpenChain, path: PiecewisePoly, gravity: Vector3<f64>) -> Result<Self> {
        chain.require_inertias()?;
        let n = chain.dof();
        if path.dim() != n {
            return Err(MrError::shape(
                "path",
                format!("{n} joint components"),
                format!("{}", path.dim()),
            ));
        }
        if path.start().abs() > 1e-12 || (path.end() - 1.0).abs() > 1e-12 {
            return Err(MrError::invalid(
                "path",
                format!(
                    "the path parameter runs over [0, 1], got [{}, {}]",
                    path.start(),
                    path.end()
                ),
            ));
        }
        if gravity.iter().any(|v| !v.is_finite()) {
            return Err(MrError::non_finite("g"));
        }
        let ws = Workspace::for_chain(&chain);
        Ok(ChainPath {
            chain,
            path,
            gravity,
            ws: Mutex::new((ws, vec![0.0; 3 * n + n])),
        })
    }

    pub fn chain(&self) -> &OpenChain {
        &self.chain
    }
    pub fn path(&self) -> &PiecewisePoly {
        &self.path
    }
}

impl PathDynamics for ChainPath {
    fn dof(&self) -> usize {
        self.chain.dof()
    }

    fn eval(
        &self,
        s: f64,
        m: &mut [f64],
        c: &mut [f64],
        g: &mut [f64],
        dq: &mut [f64],
        ddq: &mut [f64],
    ) {
        let n = self.chain.dof();
        let Some(li) = self.chain.inertias() else {
            return;
        };
        let mut guard = match self.ws.lock() {
            Ok(g) => g,
            Err(p) => p.into_inner(),
        };
        let (ws, buf) = &mut *guard;
        // buf = [θ, θ', θ'', zeros]
        self.path.eval_into(s, 2, &mut buf[..3 * n]);
        let (q, rest) = buf.split_at_mut(n);
        let (d1, rest) = rest.split_at_mut(n);
        let (d2, zero) = rest.split_at_mut(n);
        zero.iter_mut().for_each(|v| *v = 0.0);
        dq.copy_from_slice(d1);
        ddq.copy_from_slice(d2);
        ws.link_transforms(li, q);
        let g0 = Vector3::zeros();
        rnea_unchecked(li, ws, zero, d1, &g0, None, m);
        rnea_unchecked(li, ws, d1, d2, &g0, None, c);
        rnea_unchecked(li, ws, zero, zero, &self.gravity, None, g);
    }
}
