//! Bindings of the core's `trajectory` domain (book chapter 9): piecewise polynomials, time
//! scalings, via points and paths. Time-optimal scaling is in `time_optimal.rs`, the drop-in's
//! chapter 9 in `mr_trajectory.rs`.

use mrkit::trajectory::path::{CartesianPath, PathPoint, ScrewPath};
use mrkit::trajectory::poly::PiecewisePoly;
use mrkit::trajectory::{time_scaling, via_points};
use numpy::PyArrayDyn;
use pyo3::prelude::*;

use crate::chain::transform;
use crate::convert::{array, count_usize, fmt_shape, map_batch, new_array, put};
use crate::errors::{arg_error, py_result};

/// A piecewise polynomial (time scalings, joint paths, via-point trajectories).
#[pyclass(name = "PiecewisePolynomial", module = "mrkit._core", frozen, subclass)]
pub struct PyPiecewise {
    pub inner: PiecewisePoly,
}

pub(crate) fn vec1(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Vec<f64>> {
    let a = array(obj, name)?;
    let s = a.shape();
    if s.len() > 1 {
        return Err(arg_error(
            name,
            format!("expected a 1-d array, got {}", fmt_shape(&s)),
        ));
    }
    Ok(a.data()?.into_owned())
}

pub(crate) fn rows2(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Vec<Vec<f64>>> {
    let a = array(obj, name)?;
    let s = a.shape();
    if s.len() != 2 {
        return Err(arg_error(
            name,
            format!(
                "expected a 2-d array (points, joints), got {}",
                fmt_shape(&s)
            ),
        ));
    }
    let d = a.data()?;
    Ok(d.chunks(s[1].max(1)).map(|c| c.to_vec()).collect())
}

#[pymethods]
impl PyPiecewise {
    /// From breakpoints (K+1,) and local coefficients (K, dim, ncoef): on [t_k, t_{k+1}] component
    /// i is Σ_j c[k, i, j] (t − t_k)^j.
    #[new]
    fn py_new(breaks: &Bound<'_, PyAny>, coefficients: &Bound<'_, PyAny>) -> PyResult<Self> {
        let b = vec1(breaks, "breaks")?;
        let c = array(coefficients, "coefficients")?;
        let s = c.shape();
        if s.len() != 3 || s[0] + 1 != b.len() {
            return Err(arg_error(
                "coefficients",
                format!(
                    "expected (K, dim, ncoef) with K = len(breaks) - 1 = {}, got {}",
                    b.len().saturating_sub(1),
                    fmt_shape(&s)
                ),
            ));
        }
        Ok(PyPiecewise {
            inner: py_result(PiecewisePoly::new(b, s[1], s[2], c.data()?.into_owned()))?,
        })
    }

    /// Derivatives 0..=order at times t: shape (*t.shape, order + 1, dim). Outside
    /// [start, end] the end values are held and the derivatives are zero.
    // `order` is taken as a Python object for its named count converter (default 2).
    #[pyo3(signature = (t, order=None), text_signature = "($self, t, order=2)")]
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
        order: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let order = order.map_or(Ok(2), |o| count_usize(o, "order", 0))?;
        if order > 8 {
            return Err(arg_error("order", format!("at most 8, got {order}")));
        }
        let x = array(t, "t")?;
        let dim = self.inner.dim();
        let pp = &self.inner;
        map_batch(py, &x, &[], "times", &[order + 1, dim], |i, o| {
            pp.eval_into(i[0], order, o);
            Ok(())
        })
    }

    /// The derivative as a piecewise polynomial.
    fn derivative(&self) -> PyPiecewise {
        PyPiecewise {
            inner: self.inner.derivative(),
        }
    }

    #[getter]
    fn breaks<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let b = self.inner.breaks().to_vec();
        let n = b.len();
        new_array(py, b, &[n])
    }

    #[getter]
    fn coefficients<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let p = &self.inner;
        new_array(py, p.coefs().to_vec(), &[p.intervals(), p.dim(), p.ncoef()])
    }

    #[getter]
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    #[getter]
    fn start(&self) -> f64 {
        self.inner.start()
    }
    #[getter]
    fn end(&self) -> f64 {
        self.inner.end()
    }

    /// Join piecewise polynomials end to end.
    #[staticmethod]
    fn concatenate(pieces: Vec<PyRef<'_, PyPiecewise>>) -> PyResult<PyPiecewise> {
        let v: Vec<PiecewisePoly> = pieces.iter().map(|p| p.inner.clone()).collect();
        Ok(PyPiecewise {
            inner: py_result(PiecewisePoly::concat(&v))?,
        })
    }
}

fn wrap(p: mrkit::Result<PiecewisePoly>) -> PyResult<PyPiecewise> {
    Ok(PyPiecewise {
        inner: py_result(p)?,
    })
}

#[pyfunction]
#[allow(non_snake_case)]
fn scaling_cubic(T: f64) -> PyResult<PyPiecewise> {
    wrap(time_scaling::cubic(T))
}

#[pyfunction]
#[allow(non_snake_case)]
fn scaling_quintic(T: f64) -> PyResult<PyPiecewise> {
    wrap(time_scaling::quintic(T))
}

#[pyfunction]
#[pyo3(signature = (v_max=None, a_max=None, T=None))]
#[allow(non_snake_case)]
fn scaling_trapezoidal(
    v_max: Option<f64>,
    a_max: Option<f64>,
    T: Option<f64>,
) -> PyResult<PyPiecewise> {
    wrap(time_scaling::trapezoidal(v_max, a_max, T))
}

#[pyfunction]
fn scaling_s_curve(v_max: f64, a_max: f64, j_max: f64) -> PyResult<PyPiecewise> {
    wrap(time_scaling::s_curve(v_max, a_max, j_max))
}

#[pyfunction]
fn hermite_polynomial(
    t0: f64,
    t1: f64,
    start: &Bound<'_, PyAny>,
    end: &Bound<'_, PyAny>,
) -> PyResult<PyPiecewise> {
    let a = rows2(start, "start")?;
    let b = rows2(end, "end")?;
    // start: (k0, dim) derivatives at t0; end: (k1, dim)
    let dim = a.first().map(|r| r.len()).unwrap_or(0);
    if a.is_empty() && b.is_empty() || b.first().is_some_and(|r| r.len() != dim) && !a.is_empty() {
        return Err(arg_error(
            "start, end",
            "expected (k, dim) arrays of derivatives with the same dim",
        ));
    }
    let dim = if dim == 0 {
        b.first().map(|r| r.len()).unwrap_or(0)
    } else {
        dim
    };
    let mut comps = Vec::with_capacity(dim);
    for i in 0..dim {
        let p: Vec<f64> = a.iter().map(|r| r[i]).collect();
        let q: Vec<f64> = b.iter().map(|r| r[i]).collect();
        comps.push(py_result(mrkit::trajectory::poly::hermite_coefficients(
            t0, t1, &p, &q,
        ))?);
    }
    wrap(PiecewisePoly::single(t0, t1, &comps))
}

fn via_mode(
    method: &str,
    velocities: Option<&Bound<'_, PyAny>>,
    v_start: &[f64],
    v_end: &[f64],
) -> PyResult<via_points::ViaVelocities> {
    Ok(match method {
        "given" => {
            let v = velocities
                .ok_or_else(|| arg_error("velocities", "required when velocities are given"))?;
            via_points::ViaVelocities::Given(rows2(v, "velocities")?)
        }
        "heuristic" => via_points::ViaVelocities::Heuristic {
            start: v_start.to_vec(),
            end: v_end.to_vec(),
        },
        "spline" => via_points::ViaVelocities::Spline {
            start: v_start.to_vec(),
            end: v_end.to_vec(),
        },
        other => {
            return Err(arg_error(
                "velocities",
                format!("expected an array, 'heuristic' or 'spline', got {other:?}"),
            ));
        }
    })
}

#[pyfunction]
#[pyo3(signature = (times, points, method, velocities, v_start, v_end, quintic, accelerations=None))]
#[allow(clippy::too_many_arguments)]
fn via_trajectory(
    times: &Bound<'_, PyAny>,
    points: &Bound<'_, PyAny>,
    method: &str,
    velocities: Option<&Bound<'_, PyAny>>,
    v_start: &Bound<'_, PyAny>,
    v_end: &Bound<'_, PyAny>,
    quintic: bool,
    accelerations: Option<&Bound<'_, PyAny>>,
) -> PyResult<PyPiecewise> {
    let t = vec1(times, "times")?;
    let p = rows2(points, "points")?;
    let vs = vec1(v_start, "v_start")?;
    let ve = vec1(v_end, "v_end")?;
    let how = via_mode(method, velocities, &vs, &ve)?;
    if quintic {
        let acc = match accelerations {
            Some(a) => Some(rows2(a, "accelerations")?),
            None => None,
        };
        wrap(via_points::quintic_via(&t, &p, &how, acc.as_deref()))
    } else {
        wrap(via_points::cubic_via(&t, &p, &how))
    }
}

fn path_eval<'py, F>(
    py: Python<'py>,
    sarr: &Bound<'py, PyAny>,
    f: F,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>>
where
    F: Fn(f64, f64, f64) -> PathPoint + Sync,
{
    let x = array(sarr, "s")?;
    // Output per sample: pose (16), V_b, V_s, dV_b, dV_s (24) = 40 numbers.
    map_batch(
        py,
        &x,
        &[3],
        "(..., 3) samples (s, sdot, sddot)",
        &[40],
        |i, o| {
            let p = f(i[0], i[1], i[2]);
            put(&p.pose, &mut o[0..16]);
            o[16..22].copy_from_slice(p.twist_body.as_slice());
            o[22..28].copy_from_slice(p.twist_space.as_slice());
            o[28..34].copy_from_slice(p.accel_body.as_slice());
            o[34..40].copy_from_slice(p.accel_space.as_slice());
            Ok(())
        },
    )
}

/// Constant-screw path samples: for each (s, ṡ, s̈) a row of 40 numbers (pose row-major, V_b,
/// V_s, dV_b/dt, dV_s/dt).
#[pyfunction]
#[allow(non_snake_case)]
fn screw_path<'py>(
    py: Python<'py>,
    Xstart: &Bound<'py, PyAny>,
    Xend: &Bound<'py, PyAny>,
    samples: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let p = py_result(ScrewPath::new(
        &transform(Xstart, "Xstart")?,
        &transform(Xend, "Xend")?,
    ))?;
    path_eval(py, samples, |s, sd, sdd| p.eval(s, sd, sdd))
}

/// Decoupled (Cartesian) path samples, same layout as `screw_path`.
#[pyfunction]
#[allow(non_snake_case)]
fn cartesian_path<'py>(
    py: Python<'py>,
    Xstart: &Bound<'py, PyAny>,
    Xend: &Bound<'py, PyAny>,
    samples: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let p = py_result(CartesianPath::new(
        &transform(Xstart, "Xstart")?,
        &transform(Xend, "Xend")?,
    ))?;
    path_eval(py, samples, |s, sd, sdd| p.eval(s, sd, sdd))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPiecewise>()?;
    m.add_function(wrap_pyfunction!(scaling_cubic, m)?)?;
    m.add_function(wrap_pyfunction!(scaling_quintic, m)?)?;
    m.add_function(wrap_pyfunction!(scaling_trapezoidal, m)?)?;
    m.add_function(wrap_pyfunction!(scaling_s_curve, m)?)?;
    m.add_function(wrap_pyfunction!(hermite_polynomial, m)?)?;
    m.add_function(wrap_pyfunction!(via_trajectory, m)?)?;
    m.add_function(wrap_pyfunction!(screw_path, m)?)?;
    m.add_function(wrap_pyfunction!(cartesian_path, m)?)?;
    Ok(())
}
