//! `mrkit.IKResult`, the outcome of `OpenChain.ik` (book chapter 6), built here from the core's
//! [`ik::IkResult`]: one target gives Python scalars, a batch gives arrays with the targets'
//! batch shape. The batched solvers (`_ik`, `_ik_closed_form`) fill one row per target
//! ([`write_row`], [`row_width`]) in parallel; [`PyIkResult::from_rows`] turns the rows into
//! the result's arrays, so no packed row reaches Python.

use mrkit::kinematics::ik;
use numpy::{Element, PyArrayDyn, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyBool, PyFloat, PyTuple, PyType};
use pyo3::{IntoPyObjectExt, intern};

use crate::convert::new_array;
use crate::errors::internal;

/// Register `IKResult` in `mrkit._core` (exported as `mrkit.IKResult` and
/// `mrkit.chain.IKResult`).
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyIkResult>()
}

/// Outcome of :meth:`OpenChain.ik` (arrays with the targets' batch shape when batched).
///
/// An immutable record, built by the compiled bindings. Its fields are read-only; two results
/// are equal when every field is (arrays by shape and values); results pickle and copy.
/// ``IKResult(theta, converged, iterations, restarts, orientation_error, position_error,
/// method="numerical")`` builds one from positional or keyword arguments, storing the values
/// as given.
///
/// Attributes
/// ----------
/// theta : ndarray
///     The solution, or the closest configuration found when not converged; inside the joint
///     limits (revolute angles wrapped into the limits, or into (-pi, pi] when unlimited).
/// converged : bool or ndarray of bool
///     Orientation and position errors are within their tolerances.
/// iterations : int or ndarray
///     Iterations used (each one evaluation of forward kinematics and the Jacobian).
/// restarts : int or ndarray
///     Random restarts used after the first start.
/// orientation_error : float or ndarray
///     Rotation angle between the reached and the target orientation (rad).
/// position_error : float or ndarray
///     Distance between the reached and the target end-effector origin (m).
/// method : str or ndarray of str
///     ``"closed_form"`` when the closed form gave the result (``iterations`` 0, or the
///     numerical steps that refined it to tolerances below 1e-10), else ``"numerical"``.
///
/// Examples
/// --------
/// >>> import pickle
/// >>> import numpy as np
/// >>> from mrkit import IKResult, robots
/// >>> ur5 = robots.ur5()
/// >>> r = ur5.ik(ur5.fk([0.1, -0.5, 0.9, 0.3, 1.2, -0.4]), theta0=np.zeros(6))
/// >>> r.converged, r.iterations, r.method
/// (True, 0, 'closed_form')
/// >>> pickle.loads(pickle.dumps(r)) == r
/// True
/// >>> IKResult(np.zeros(2), False, 3, 0, 0.5, 1.0)
/// IKResult(theta=array([0., 0.]), converged=False, iterations=3, restarts=0, orientation_error=0.5, position_error=1.0, method='numerical')
#[pyclass(name = "IKResult", module = "mrkit._core", frozen)]
pub struct PyIkResult {
    #[pyo3(get)]
    theta: Py<PyAny>,
    #[pyo3(get)]
    converged: Py<PyAny>,
    #[pyo3(get)]
    iterations: Py<PyAny>,
    #[pyo3(get)]
    restarts: Py<PyAny>,
    #[pyo3(get)]
    orientation_error: Py<PyAny>,
    #[pyo3(get)]
    position_error: Py<PyAny>,
    #[pyo3(get)]
    method: Py<PyAny>,
}

/// The field names, in the constructor's order (`__repr__`, `__match_args__`).
const FIELDS: [&str; 7] = [
    "theta",
    "converged",
    "iterations",
    "restarts",
    "orientation_error",
    "position_error",
    "method",
];

/// Numbers in one row of a batch: θ (n), converged, iterations, restarts, orientation error,
/// position error, closed form (1) or numerical (0).
pub(crate) fn row_width(n: usize) -> usize {
    n + 6
}

/// Write one target's result into its row (`row_width(n)` numbers).
pub(crate) fn write_row(o: &mut [f64], r: &ik::IkResult, closed_form: bool) {
    let n = r.theta.len();
    o[..n].copy_from_slice(&r.theta);
    o[n] = f64::from(u8::from(r.converged));
    o[n + 1] = r.iterations as f64;
    o[n + 2] = r.restarts as f64;
    o[n + 3] = r.orientation_error;
    o[n + 4] = r.position_error;
    o[n + 5] = f64::from(u8::from(closed_form));
}

fn method_name(py: Python<'_>, closed_form: bool) -> Py<PyAny> {
    let s = if closed_form {
        intern!(py, "closed_form")
    } else {
        intern!(py, "numerical")
    };
    s.clone().into_any().unbind()
}

/// A new C-contiguous array of `shape` holding `data` (bool or int64 columns of a batch).
fn typed_array<'py, T: Element + Copy>(
    py: Python<'py>,
    data: &[T],
    shape: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    // SAFETY: the fresh array is filled completely before it is shared.
    let a = unsafe { PyArrayDyn::<T>::new(py, shape, false) };
    unsafe { a.as_slice_mut() }
        .map_err(|_| internal("new array not contiguous"))?
        .copy_from_slice(data);
    Ok(a.into_any())
}

static NUMPY_WHERE: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static NUMPY_ARRAY_EQUAL: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

impl PyIkResult {
    /// The result of one target (Python scalars), `closed_form` naming the solver that gave it.
    pub(crate) fn one(
        py: Python<'_>,
        r: ik::IkResult,
        closed_form: bool,
    ) -> PyResult<Bound<'_, PyIkResult>> {
        let n = r.theta.len();
        let theta = new_array(py, r.theta, &[n])?.into_any().unbind();
        Bound::new(
            py,
            PyIkResult {
                theta,
                converged: PyBool::new(py, r.converged).to_owned().into_any().unbind(),
                iterations: r.iterations.into_py_any(py)?,
                restarts: r.restarts.into_py_any(py)?,
                orientation_error: PyFloat::new(py, r.orientation_error).into_any().unbind(),
                position_error: PyFloat::new(py, r.position_error).into_any().unbind(),
                method: method_name(py, closed_form),
            },
        )
    }

    /// The result of a batch from its rows ([`write_row`]) of `n` joints: arrays with the batch
    /// shape `batch` (θ with `(*batch, n)`), or Python scalars when `batch` is `()`.
    pub(crate) fn from_rows<'py>(
        py: Python<'py>,
        rows: &[f64],
        n: usize,
        batch: &[usize],
    ) -> PyResult<Bound<'py, PyIkResult>> {
        let width = row_width(n);
        let count: usize = batch.iter().product();
        if rows.len() != count * width {
            return Err(internal(format!(
                "{} IK row values for {count} targets of {n} joints",
                rows.len()
            )));
        }
        let row = |k: usize| &rows[k * width..(k + 1) * width];
        if batch.is_empty() {
            let o = row(0);
            let r = ik::IkResult {
                theta: o[..n].to_vec(),
                converged: o[n] > 0.5,
                iterations: o[n + 1] as usize,
                restarts: o[n + 2] as usize,
                orientation_error: o[n + 3],
                position_error: o[n + 4],
            };
            return Self::one(py, r, o[n + 5] > 0.5);
        }
        let column = |j: usize| (0..count).map(|k| row(k)[j]).collect::<Vec<f64>>();
        let flag = |j: usize| (0..count).map(|k| row(k)[j] > 0.5).collect::<Vec<bool>>();
        let int = |j: usize| (0..count).map(|k| row(k)[j] as i64).collect::<Vec<i64>>();
        let theta: Vec<f64> = (0..count).flat_map(|k| row(k)[..n].to_vec()).collect();
        let mut theta_shape = batch.to_vec();
        theta_shape.push(n);
        let closed = typed_array(py, &flag(n + 5), batch)?;
        let method = NUMPY_WHERE.import(py, "numpy", "where")?.call1((
            closed,
            intern!(py, "closed_form"),
            intern!(py, "numerical"),
        ))?;
        Bound::new(
            py,
            PyIkResult {
                theta: new_array(py, theta, &theta_shape)?.into_any().unbind(),
                converged: typed_array(py, &flag(n), batch)?.unbind(),
                iterations: typed_array(py, &int(n + 1), batch)?.unbind(),
                restarts: typed_array(py, &int(n + 2), batch)?.unbind(),
                orientation_error: new_array(py, column(n + 3), batch)?.into_any().unbind(),
                position_error: new_array(py, column(n + 4), batch)?.into_any().unbind(),
                method: method.unbind(),
            },
        )
    }

    fn fields(&self) -> [&Py<PyAny>; 7] {
        [
            &self.theta,
            &self.converged,
            &self.iterations,
            &self.restarts,
            &self.orientation_error,
            &self.position_error,
            &self.method,
        ]
    }
}

#[pymethods]
impl PyIkResult {
    /// The fields as given (no conversion), `method` "numerical" unless given.
    #[new]
    #[pyo3(signature = (theta, converged, iterations, restarts, orientation_error,
        position_error, method=None),
        text_signature = "(theta, converged, iterations, restarts, orientation_error, \
        position_error, method='numerical')")]
    #[allow(clippy::too_many_arguments)] // the seven fields, as the dataclass it replaces
    fn new(
        py: Python<'_>,
        theta: Py<PyAny>,
        converged: Py<PyAny>,
        iterations: Py<PyAny>,
        restarts: Py<PyAny>,
        orientation_error: Py<PyAny>,
        position_error: Py<PyAny>,
        method: Option<Py<PyAny>>,
    ) -> Self {
        PyIkResult {
            theta,
            converged,
            iterations,
            restarts,
            orientation_error,
            position_error,
            method: method.unwrap_or_else(|| method_name(py, false)),
        }
    }

    /// The field names, for ``match`` statements (as a dataclass's).
    #[classattr]
    fn __match_args__(py: Python<'_>) -> PyResult<Bound<'_, PyTuple>> {
        PyTuple::new(py, FIELDS)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let mut s = String::from("IKResult(");
        for (k, (name, value)) in FIELDS.iter().zip(self.fields()).enumerate() {
            if k > 0 {
                s.push_str(", ");
            }
            s.push_str(name);
            s.push('=');
            s.push_str(&value.bind(py).repr()?.to_cow()?);
        }
        s.push(')');
        Ok(s)
    }

    /// Equal when every field is: arrays by shape and values (`numpy.array_equal`), as a
    /// dataclass compares its fields, without the ambiguous truth value of an array.
    fn __eq__(&self, py: Python<'_>, other: &Bound<'_, PyIkResult>) -> PyResult<bool> {
        let equal = NUMPY_ARRAY_EQUAL.import(py, "numpy", "array_equal")?;
        for (a, b) in self.fields().into_iter().zip(other.get().fields()) {
            if !a.is(b) && !equal.call1((a, b))?.is_truthy()? {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// Pickling and copying rebuild the result from the class and the fields, in the
    /// constructor's order.
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyType>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let args = PyTuple::new(py, slf.get().fields())?;
        Ok((slf.get_type(), args))
    }
}
