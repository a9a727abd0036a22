//! Bindings of the analytical derivatives of dynamics (`mrkit::dynamics::derivatives`, issue 20):
//! `OpenChain.rnea_derivatives` and `OpenChain.aba_derivatives`, batched over leading axes like
//! the other dynamics methods (the plumbing is in `batch.rs`). Each of the k results is its own
//! NumPy array, allocated once and filled in place (`batch::batch_call_multi`; a call without
//! batch axes goes straight to the core).

use mrkit::dynamics;
use mrkit::dynamics::Integrator;
use mrkit::kinematics::jacobian_derivatives;
use nalgebra::Vector6;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::batch::{Arr, batch_call, batch_call_multi, theta_map};
use crate::chain::PyOpenChain;
use crate::convert::{count_usize, real, text_or};
use crate::dynamics::{Args, gravity};
use crate::errors::{arg_error, py_result};

#[pymethods]
impl PyOpenChain {
    /// Partial derivatives of inverse dynamics τ = RNEA(θ, θ̇, θ̈, g, F_tip): returns
    /// `(dtau_dtheta, dtau_ddtheta)`, each (..., n, n) with entry (i, j) = ∂τ_i/∂x_j;
    /// ∂τ/∂θ̈ is `mass_matrix(theta)`. Recursive O(n²) differentiation of the RNEA of book
    /// section 8.3.2 (Carpentier & Mansard, RSS 2018); formulas and an example in
    /// docs/derivatives.md.
    #[pyo3(signature = (theta, dtheta, ddtheta, g=None, f_tip=None))]
    fn rnea_derivatives<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        dtheta: &Bound<'py, PyAny>,
        ddtheta: &Bound<'py, PyAny>,
        g: Option<&Bound<'py, PyAny>>,
        f_tip: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let (li, a) = self.li()?;
        let n = a.n[0];
        let gv = gravity(g, "g")?;
        let args = [
            a.joints(theta, "theta"),
            a.joints(dtheta, "dtheta"),
            a.joints(ddtheta, "ddtheta"),
        ];
        let ft = f_tip.map(|x| a.wrench(x, "f_tip"));
        let nn: &[usize] = &[n, n];
        let out = batch_call_multi(py, args, ft, [nn; 2], |ws, [t, d, dd], f, [a, b]| {
            let f = f.map(Vector6::from_column_slice);
            dynamics::rnea_derivatives(li, ws, t, d, dd, &gv, f.as_ref(), a, b)
        })?;
        PyTuple::new(py, out)
    }

    /// Partial derivatives of forward dynamics θ̈ = FD(θ, θ̇, τ, g, F_tip): returns
    /// `(dddtheta_dtheta, dddtheta_ddtheta, Minv)`, each (..., n, n), by
    /// ∂FD/∂x = −M⁻¹ ∂ID/∂x at θ̈ = FD (x = θ, θ̇) and ∂FD/∂τ = M⁻¹ (Cholesky of M);
    /// Carpentier & Mansard, RSS 2018. See docs/derivatives.md.
    #[pyo3(signature = (theta, dtheta, tau, g=None, f_tip=None))]
    fn aba_derivatives<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        dtheta: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        g: Option<&Bound<'py, PyAny>>,
        f_tip: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let (li, a) = self.li()?;
        let n = a.n[0];
        let gv = gravity(g, "g")?;
        let args = [
            a.joints(theta, "theta"),
            a.joints(dtheta, "dtheta"),
            a.joints(tau, "tau"),
        ];
        let ft = f_tip.map(|x| a.wrench(x, "f_tip"));
        let nn: &[usize] = &[n, n];
        let out = batch_call_multi(py, args, ft, [nn; 3], |ws, [t, d, tq], f, [a, b, c]| {
            let f = f.map(Vector6::from_column_slice);
            dynamics::aba_derivatives(li, ws, t, d, tq, &gv, f.as_ref(), a, b, c)
                .map_err(|e| self.inner.name_joint(e))
        })?;
        PyTuple::new(py, out)
    }
}

#[pymethods]
impl PyOpenChain {
    /// One integration step of the forward dynamics and its derivatives (issue 20): with the
    /// state ``x = (θ, θ̇)`` (2n) and τ held over ``dt`` (split into ``substeps`` steps, as
    /// ``simulate``), returns ``(x_next, dx_dx, dx_dtau)``: (..., 2n), (..., 2n, 2n) and
    /// (..., 2n, n), entry (i, j) = ∂x_next_i/∂x_j. ``method``: "rk4" (default),
    /// "semi_implicit_euler" or "euler". Chain rule through the stages on
    /// ``aba_derivatives``; see docs/derivatives.md.
    ///
    /// Examples
    /// --------
    /// >>> import numpy as np
    /// >>> from mrkit import robots
    /// >>> ur5 = robots.ur5()
    /// >>> q, dq, tau = np.full(6, 0.3), np.zeros(6), np.ones(6)
    /// >>> x1, A, B = ur5.step_derivatives(q, dq, tau, 0.01)
    /// >>> th, dth = ur5.simulate(q, dq, tau[None], 0.01)
    /// >>> bool(np.allclose(x1, np.r_[th[1], dth[1]], rtol=0, atol=1e-15)), A.shape, B.shape
    /// (True, (12, 12), (12, 6))
    #[pyo3(signature = (theta, dtheta, tau, dt, method=None, substeps=None, g=None, f_tip=None),
        text_signature = "($self, theta, dtheta, tau, dt, method=\"rk4\", substeps=1, g=None, \
        f_tip=None)")]
    #[allow(clippy::too_many_arguments)]
    fn step_derivatives<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        dtheta: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        dt: &Bound<'py, PyAny>,
        method: Option<&Bound<'py, PyAny>>,
        substeps: Option<&Bound<'py, PyAny>>,
        g: Option<&Bound<'py, PyAny>>,
        f_tip: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let dt = real(dt, "dt")?;
        let substeps = substeps.map_or(Ok(1), |o| count_usize(o, "substeps", 1))?;
        let m = py_result(Integrator::parse(&text_or(method, "method", "rk4")?))?;
        let (li, a) = self.li()?;
        let n = a.n[0];
        let gv = gravity(g, "g")?;
        let args = [
            a.joints(theta, "theta"),
            a.joints(dtheta, "dtheta"),
            a.joints(tau, "tau"),
        ];
        let ft = f_tip.map(|x| a.wrench(x, "f_tip"));
        let tails: [&[usize]; 3] = [&[2 * n], &[2 * n, 2 * n], &[2 * n, n]];
        let out = batch_call_multi(py, args, ft, tails, |ws, [t, d, tq], f, [x, ax, au]| {
            let f = f.map(Vector6::from_column_slice);
            dynamics::step_derivatives::step_derivatives(
                li,
                ws,
                m,
                t,
                d,
                tq,
                &gv,
                f.as_ref(),
                dt,
                substeps,
                x,
                ax,
                au,
            )
            .map_err(|e| self.inner.name_joint(e))
        })?;
        PyTuple::new(py, out)
    }
}

fn frame_is_body(frame: Option<&Bound<'_, PyAny>>) -> PyResult<bool> {
    match text_or(frame, "frame", "space")?.as_str() {
        "space" | "s" => Ok(false),
        "body" | "b" => Ok(true),
        other => Err(arg_error(
            "frame",
            format!("expected 'space' or 'body', got '{other}'"),
        )),
    }
}

#[pymethods]
impl PyOpenChain {
    /// Time derivative of the space (`frame="space"`, default) or body Jacobian at (θ, θ̇):
    /// (..., n), (..., n) -> (..., 6, n). Columns dJ_si/dt = [ad_{Σ_{j<i} J_sj θ̇_j}] J_si,
    /// dJ_bi/dt = [ad_{J_bi}] Σ_{j>i} J_bj θ̇_j (book section 5.1). See docs/derivatives.md.
    #[pyo3(signature = (theta, dtheta, frame=None))]
    fn jacobian_dot<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        dtheta: &Bound<'py, PyAny>,
        frame: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Arr<'py>> {
        let body = frame_is_body(frame)?;
        let n = self.inner.dof();
        let a = Args::new(n);
        let c = &self.inner;
        let args = [a.joints(theta, "theta"), a.joints(dtheta, "dtheta")];
        batch_call(py, args, None, &[6, n], |_, [t, d], _, o| {
            jacobian_derivatives::jacobian_dot(c, body, t, d, o)
        })
    }

    /// Kinematic Hessian of the space (default) or body Jacobian: (..., n) -> (..., n, 6, n),
    /// slice j = ∂J/∂θ_j; ∂J_si/∂θ_j = [ad_{J_sj}] J_si (j < i), ∂J_bi/∂θ_j = [ad_{J_bi}] J_bj
    /// (j > i), zero otherwise. See docs/derivatives.md.
    #[pyo3(signature = (theta, frame=None))]
    fn kinematic_hessian<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        frame: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Arr<'py>> {
        let body = frame_is_body(frame)?;
        let n = self.inner.dof();
        let c = &self.inner;
        theta_map(py, theta, n, &Args::new(n).what, &[n, 6, n], |t, o| {
            jacobian_derivatives::kinematic_hessian(c, body, t, o)
        })
    }
}

pub fn register(_m: &Bound<'_, PyModule>) -> PyResult<()> {
    Ok(())
}
