//! Bindings of closed-form inverse kinematics (book section 6.1): `OpenChain.ik_all`,
//! `OpenChain.ik_closed_form`, `OpenChain.ik_redundant_joint` and `_ik_closed_form`, the
//! closed-form path of `OpenChain.ik`. The solvers live in `mrkit::kinematics::ik_closed_form`.

use std::borrow::Cow;

use mrkit::kinematics::ik;
use mrkit::kinematics::ik_closed_form::{
    ClosedFormIk, IkMethod, IkSolutions, ik_all_into, ik_select,
};
use nalgebra::Matrix4;
use pyo3::prelude::*;
use pyo3::types::PyList;

use crate::chain::PyOpenChain;
use crate::convert::{array, count_usize, fmt_shape, mat, new_array, real_opt, text_or};
use crate::errors::{arg_error, py_result, shape_error, to_py};
use crate::ik_result::{PyIkResult, row_width, write_row};
use crate::kinematics::ik_options;

/// The closed form of `chain`: the one found at its first use when the redundant joint is the
/// detected one (or not given), else detected for the given joint (a 7R chain's choice).
fn solver_for(
    chain: &PyOpenChain,
    joint: Option<usize>,
) -> std::result::Result<Cow<'_, ClosedFormIk>, String> {
    match (joint, chain.closed_form()) {
        (None, Ok(s)) => Ok(Cow::Borrowed(s)),
        (None, Err(m)) => Err(m.clone()),
        (Some(j), Ok(s)) if s.redundant_joint() == Some(j) => Ok(Cow::Borrowed(s)),
        (Some(j), _) => ClosedFormIk::detect_with(&chain.inner, Some(j)).map(Cow::Owned),
    }
}

/// Nothing to register: the methods are on `OpenChain` (multiple `#[pymethods]`).
pub fn register(_m: &Bound<'_, PyModule>) -> PyResult<()> {
    Ok(())
}

#[pymethods]
impl PyOpenChain {
    /// The closed-form inverse kinematics the chain admits, detected from its space screw axes
    /// (tolerance 1e-9): ``"spherical wrist"`` (6R, axes 4, 5, 6 meeting in a point, Pieper's
    /// condition, book section 6.1.1), ``"three parallel axes"`` (6R, axes 2, 3, 4 parallel and
    /// axes 5, 6 meeting: the UR family), or None. For a 7R chain: the structure left when its
    /// redundant joint (``ik_redundant_joint``) is fixed, or None.
    ///
    /// Examples
    /// --------
    /// >>> from mrkit import robots
    /// >>> robots.ur5().ik_closed_form
    /// 'three parallel axes'
    /// >>> robots.iiwa().ik_closed_form, robots.iiwa().ik_redundant_joint
    /// ('spherical wrist', 2)
    /// >>> robots.sawyer().ik_closed_form is None
    /// True
    #[getter]
    fn ik_closed_form(&self) -> Option<&'static str> {
        self.closed_form().as_ref().ok().map(|s| s.describe())
    }

    /// The redundant joint (0-based index) of a 7R chain with a closed form: the joint that,
    /// fixed, leaves a 6R closed form (joint index 2 first, the usual redundancy parameter of
    /// iiwa- and WAM-type arms, then 0, 1, 3, 4, 5, 6); None for 6R chains and chains without a
    /// closed form.
    #[getter]
    fn ik_redundant_joint(&self) -> Option<usize> {
        self.closed_form()
            .as_ref()
            .ok()
            .and_then(|s| s.redundant_joint())
    }

    /// Every distinct solution θ of ``fk(θ) = T`` in closed form (book section 6.1).
    ///
    /// The Paden-Kahan subproblems on the space screw axes: for a spherical wrist the wrist
    /// centre ``p_w = T M⁻¹ w`` gives θ1..θ3, then ``e4 e5 e6 = (e1 e2 e3)⁻¹ T M⁻¹`` gives
    /// θ4..θ6; for three parallel axes θ1, θ5, θ6, θ2, θ3, θ4 in turn. A 7R arm is solved with
    /// its redundant joint fixed at ``redundancy`` (the 6R chain of the other joints). Each
    /// solution reaches T to 1e-10 in every entry (after Newton steps when needed; failures are
    /// dropped), is wrapped into the joint limits (into (-pi, pi] when that fits, else the
    /// nearest 2π shift that fits; solutions with no fitting shift are dropped), and solutions
    /// equal modulo 2π are merged.
    ///
    /// Parameters
    /// ----------
    /// T : (4, 4) or (..., 4, 4) array
    ///     Target poses of {b} in {s}.
    /// redundancy : float, optional
    ///     7R chains only (required there): the value of the redundant joint, wrapped into its
    ///     limits (no solutions when no 2π shift fits).
    /// redundant_joint : int, optional
    ///     7R chains only: which joint (0-based) is fixed; default ``ik_redundant_joint``.
    ///
    /// Returns
    /// -------
    /// (k, n) array for one target (k = 0 when T is unreachable, never an error), for a batch
    /// nested lists with the batch shape holding one (k, n) array per target.
    ///
    /// Raises ValueError for a chain with no closed form (the reason named), non-finite T, a
    /// T that is not a rigid transform, a missing or superfluous ``redundancy``.
    ///
    /// Examples
    /// --------
    /// >>> import numpy as np
    /// >>> from mrkit import robots
    /// >>> ur5 = robots.ur5()
    /// >>> theta = np.array([0.1, -0.5, 0.9, 0.3, 1.2, -0.4])
    /// >>> sols = ur5.ik_all(ur5.fk(theta))
    /// >>> sols.shape
    /// (8, 6)
    /// >>> bool(np.abs(sols - theta).max(axis=1).min() < 1e-9)
    /// True
    /// >>> iiwa = robots.iiwa()
    /// >>> q = np.array([0.2, 0.7, -0.4, -1.1, 0.5, 0.9, 0.3])
    /// >>> sols = iiwa.ik_all(iiwa.fk(q), redundancy=q[2])
    /// >>> len(sols), bool(np.abs(sols - q).max(axis=1).min() < 1e-9)
    /// (8, True)
    #[pyo3(name = "ik_all", signature = (T, redundancy=None, redundant_joint=None))]
    fn ik_all_py<'py>(
        &self,
        py: Python<'py>,
        #[allow(non_snake_case)] T: &Bound<'py, PyAny>,
        redundancy: Option<&Bound<'py, PyAny>>,
        redundant_joint: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Py<PyAny>> {
        let a = array(T, "T")?;
        let batch = a.batch_shape(&[4, 4], "(..., 4, 4) transforms")?;
        let data = a.data()?;
        let q = real_opt(redundancy, "redundancy")?;
        let joint = redundant_joint
            .map(|o| count_usize(o, "redundant_joint", 0))
            .transpose()?;
        let solver = solver_for(self, joint).map_err(|m| {
            let arg = if joint.is_some() {
                "redundant_joint"
            } else {
                "chain"
            };
            arg_error(arg, format!("no closed-form inverse kinematics: {m}"))
        })?;
        let n = self.inner.dof();
        let mut arrays = Vec::with_capacity(data.len() / 16);
        let mut sols = IkSolutions::new();
        for chunk in data.chunks(16) {
            let t = mat::<4, 4>(chunk);
            py_result(ik_all_into(&solver, &self.inner, &t, q, &mut sols))?;
            let flat: Vec<f64> = sols.iter().flatten().copied().collect();
            arrays.push(new_array(py, flat, &[sols.len(), n])?.into_any().unbind());
        }
        if batch.is_empty() {
            return Ok(arrays.pop().expect("one target"));
        }
        nest(py, arrays, &batch)
    }

    /// `OpenChain.ik` with `method` "auto" or "closed_form": targets (..., 4, 4) → the
    /// `IKResult` (`method` "closed_form" where the closed form gave the result). The options
    /// are positional and required, as `_ik1`'s (None is refused where `ik` refuses it).
    #[allow(non_snake_case, clippy::too_many_arguments)]
    fn _ik_closed_form<'py>(
        &self,
        py: Python<'py>,
        T_target: &Bound<'py, PyAny>,
        theta0: Option<&Bound<'py, PyAny>>,
        method: &Bound<'py, PyAny>,
        tol_orientation: &Bound<'py, PyAny>,
        tol_position: &Bound<'py, PyAny>,
        position_only: &Bound<'py, PyAny>,
        respect_limits: &Bound<'py, PyAny>,
        max_iterations_per_start: &Bound<'py, PyAny>,
        max_iterations: &Bound<'py, PyAny>,
        max_restarts: &Bound<'py, PyAny>,
        seed: &Bound<'py, PyAny>,
        timeout: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyIkResult>> {
        let n = self.inner.dof();
        let method = py_result(IkMethod::parse(&text_or(Some(method), "method", "auto")?))?;
        let opts = ik_options(
            Some(tol_orientation),
            Some(tol_position),
            Some(position_only),
            Some(respect_limits),
            Some(max_iterations_per_start),
            Some(max_iterations),
            Some(max_restarts),
            Some(seed),
            timeout,
        )?;
        let t = array(T_target, "T_target")?;
        let batch = t.batch_shape(&[4, 4], "(..., 4, 4) target transforms")?;
        let count: usize = batch.iter().product();
        let tdata = t.data()?;
        // One guess for every target, or one per target.
        let guesses: Option<(Vec<f64>, bool)> = match theta0 {
            None => None,
            Some(o) => {
                let a = array(o, "theta0")?;
                let s = a.shape();
                let per = [batch.clone(), vec![n]].concat();
                if s == [n] || s == per {
                    Some((a.data()?.to_vec(), s != [n]))
                } else {
                    return Err(shape_error(
                        "theta0",
                        format!("({n},) or one guess per target {}", fmt_shape(&per)),
                        fmt_shape(&s),
                    ));
                }
            }
        };
        let solver = self.closed_form().as_ref().ok();
        let c = &self.inner;
        let width = row_width(n);
        let mut out = vec![0.0; count * width];
        let solve = |k: usize, o: &mut [f64], ws: &mut ik::IkWorkspace| -> mrkit::Result<()> {
            let target: Matrix4<f64> = mat::<4, 4>(&tdata[16 * k..16 * (k + 1)]);
            let guess = guesses
                .as_ref()
                .map(|(v, per)| if *per { &v[n * k..n * (k + 1)] } else { &v[..] });
            let mut o_k = opts.clone();
            o_k.seed = opts.seed.wrapping_add(k as u64);
            let (r, closed) = ik_select(c, solver, &target, guess, &o_k, method, ws)?;
            write_row(o, &r, closed);
            Ok(())
        };
        // In parallel from 64 targets, as the numerical `_ik`.
        let run = |out: &mut [f64]| -> mrkit::Result<()> {
            use rayon::prelude::*;
            if count >= 64 {
                out.par_chunks_mut(width)
                    .enumerate()
                    .try_for_each_init(|| ik::IkWorkspace::new(n), |ws, (k, o)| solve(k, o, ws))
            } else {
                let mut ws = ik::IkWorkspace::new(n);
                out.chunks_mut(width)
                    .enumerate()
                    .try_for_each(|(k, o)| solve(k, o, &mut ws))
            }
        };
        if count > 1 {
            py.detach(|| run(&mut out))
        } else {
            run(&mut out)
        }
        .map_err(to_py)?;
        PyIkResult::from_rows(py, &out, n, &batch)
    }
}

/// Group a flat row-major list of objects into nested lists of shape `shape`.
fn nest(py: Python<'_>, items: Vec<Py<PyAny>>, shape: &[usize]) -> PyResult<Py<PyAny>> {
    if shape.len() == 1 {
        return Ok(PyList::new(py, items)?.into_any().unbind());
    }
    let step = items.len() / shape[0].max(1);
    let mut it = items.into_iter();
    let mut outer = Vec::with_capacity(shape[0]);
    for _ in 0..shape[0] {
        let chunk: Vec<Py<PyAny>> = it.by_ref().take(step).collect();
        outer.push(nest(py, chunk, &shape[1..])?);
    }
    Ok(PyList::new(py, outer)?.into_any().unbind())
}
