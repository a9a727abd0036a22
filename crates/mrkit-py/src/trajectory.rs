//! Bindings of the core's `trajectory` domain (book chapter 9).

use std::sync::Mutex;

use mrkit::MrError;
use mrkit::trajectory::chain_path::ChainPath;
use mrkit::trajectory::path::{CartesianPath, PathPoint, ScrewPath};
use mrkit::trajectory::poly::PiecewisePoly;
use mrkit::trajectory::time_optimal::{
    self as topt, DynamicsConstraints, Limits, Mode, PathConstraints, PathDynamics, Row,
};
use mrkit::trajectory::{time_scaling, via_points};
use nalgebra::Matrix4;
use numpy::npyffi::{self, NPY_TYPES, PY_ARRAY_API, npy_intp};
use numpy::{PyArrayDyn, PyArrayMethods};
use pyo3::ffi;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyCapsule, PyFloat, PyInt, PyList};
use std::os::raw::c_int;

use crate::chain::transform;
use crate::convert::{array, count_usize, fmt_shape, map_batch, new_array, put, real};
use crate::errors::{arg_error, memory_error, py_result, to_py, value_error};

/// A piecewise polynomial (time scalings, joint paths, via-point trajectories).
#[pyclass(name = "PiecewisePolynomial", module = "mrkit._core", frozen, subclass)]
pub struct PyPiecewise {
    pub inner: PiecewisePoly,
}

fn vec1(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Vec<f64>> {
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

fn rows2(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Vec<Vec<f64>>> {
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

// ---------------------------------------------------------------- time-optimal time scaling

/// Path dynamics from a Python callable `f(s) -> (m, c, g[, dtheta, ddtheta])`.
struct PyDynamics {
    f: Py<PyAny>,
    n: usize,
    err: Mutex<Option<PyErr>>,
}

impl PyDynamics {
    fn call(&self, s: f64, out: &mut [&mut [f64]]) -> PyResult<()> {
        Python::attach(|py| {
            let r = self.f.bind(py).call1((s,))?;
            let parts: Vec<Bound<'_, PyAny>> = r.extract()?;
            if parts.len() != 3 && parts.len() != 5 {
                return Err(value_error(
                    "dynamics callback: must return (m, c, g) or (m, c, g, dtheta, ddtheta)",
                ));
            }
            for (k, o) in out.iter_mut().enumerate() {
                if k >= parts.len() {
                    o.iter_mut().for_each(|v| *v = 0.0);
                    continue;
                }
                let v = vec1(&parts[k], "dynamics callback output")?;
                if v.len() != self.n {
                    return Err(value_error(format!(
                        "dynamics callback: output {k} has length {}, expected {}",
                        v.len(),
                        self.n
                    )));
                }
                o.copy_from_slice(&v);
            }
            Ok(())
        })
    }
}

impl PathDynamics for PyDynamics {
    fn dof(&self) -> usize {
        self.n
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
        if let Err(e) = self.call(s, &mut [m, c, g, dq, ddq]) {
            if let Ok(mut slot) = self.err.lock() {
                if slot.is_none() {
                    *slot = Some(e);
                }
            }
            // Poison the values so the solver stops quickly.
            for v in m.iter_mut().chain(c.iter_mut()).chain(g.iter_mut()) {
                *v = f64::NAN;
            }
        }
    }
}

/// The dynamics source of a time-optimal problem (the chain's path data boxed: it is large and
/// built once per problem).
enum Source {
    Py(PyDynamics),
    Chain(Box<ChainPath>),
}

impl PathDynamics for Source {
    fn dof(&self) -> usize {
        match self {
            Source::Py(p) => p.dof(),
            Source::Chain(c) => c.dof(),
        }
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
        match self {
            Source::Py(p) => p.eval(s, m, c, g, dq, ddq),
            Source::Chain(ch) => ch.eval(s, m, c, g, dq, ddq),
        }
    }
}

/// A time-optimal time-scaling problem: path dynamics plus joint limits.
#[pyclass(name = "TimeOptimalProblem", module = "mrkit._core", frozen)]
pub struct PyTimeOptimalProblem {
    source: Source,
    limits: Limits,
}

impl PyTimeOptimalProblem {
    fn take_err(&self) -> PyResult<()> {
        if let Source::Py(p) = &self.source {
            if let Ok(mut slot) = p.err.lock() {
                if let Some(e) = slot.take() {
                    return Err(e);
                }
            }
        }
        Ok(())
    }
    fn cons(&self) -> DynamicsConstraints<'_, Source> {
        DynamicsConstraints {
            dynamics: &self.source,
            limits: &self.limits,
        }
    }
}

fn limits_from(
    n: usize,
    tau_min: &Bound<'_, PyAny>,
    tau_max: &Bound<'_, PyAny>,
    vel_max: Option<&Bound<'_, PyAny>>,
    acc_max: Option<&Bound<'_, PyAny>>,
) -> PyResult<Limits> {
    let l = Limits {
        tau_min: vec1(tau_min, "tau_min")?,
        tau_max: vec1(tau_max, "tau_max")?,
        vel_max: vel_max.map(|v| vec1(v, "vel_max")).transpose()?,
        acc_max: acc_max.map(|v| vec1(v, "acc_max")).transpose()?,
    };
    py_result(l.validate(n))?;
    Ok(l)
}

#[pymethods]
impl PyTimeOptimalProblem {
    /// From a callable `dynamics(s) -> (m, c, g)` or `(m, c, g, dtheta, ddtheta)` (each (n,)),
    /// torque limits and optional velocity/acceleration limits (those need dtheta, ddtheta).
    #[staticmethod]
    #[pyo3(signature = (dynamics, n, tau_min, tau_max, vel_max=None, acc_max=None))]
    fn from_callable(
        dynamics: Py<PyAny>,
        n: usize,
        tau_min: &Bound<'_, PyAny>,
        tau_max: &Bound<'_, PyAny>,
        vel_max: Option<&Bound<'_, PyAny>>,
        acc_max: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        if n == 0 {
            return Err(value_error("n: need at least one joint"));
        }
        Ok(PyTimeOptimalProblem {
            limits: limits_from(n, tau_min, tau_max, vel_max, acc_max)?,
            source: Source::Py(PyDynamics {
                f: dynamics,
                n,
                err: Mutex::new(None),
            }),
        })
    }

    /// From a robot with mass properties and a joint path θ(s) (a piecewise polynomial on
    /// [0, 1] with one component per joint); m, c, g come from RNEA along the path.
    #[staticmethod]
    #[pyo3(signature = (chain, path, tau_min, tau_max, vel_max=None, acc_max=None, g=None))]
    fn from_chain(
        chain: PyRef<'_, crate::chain::PyOpenChain>,
        path: PyRef<'_, PyPiecewise>,
        tau_min: &Bound<'_, PyAny>,
        tau_max: &Bound<'_, PyAny>,
        vel_max: Option<&Bound<'_, PyAny>>,
        acc_max: Option<&Bound<'_, PyAny>>,
        g: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let gv = match g {
            Some(g) => {
                let a = array(g, "g")?;
                let d = a.exact(&[3], "(3,) gravity vector")?;
                nalgebra::Vector3::new(d[0], d[1], d[2])
            }
            None => nalgebra::Vector3::new(0.0, 0.0, -9.81),
        };
        let cp = py_result(ChainPath::new(chain.inner.clone(), path.inner.clone(), gv))?;
        let n = cp.dof();
        Ok(PyTimeOptimalProblem {
            limits: limits_from(n, tau_min, tau_max, vel_max, acc_max)?,
            source: Source::Chain(Box::new(cp)),
        })
    }

    #[getter]
    fn dof(&self) -> usize {
        self.source.dof()
    }

    /// m(s), c(s), g(s) at each s: shape (*s.shape, 3, n).
    fn coefficients<'py>(
        &self,
        py: Python<'py>,
        s: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let x = array(s, "s")?;
        let n = self.dof();
        let mut buf = vec![0.0; 2 * n];
        let shape = x.shape();
        let data = x.data()?;
        let mut out = vec![0.0; data.len() * 3 * n];
        for (k, &sv) in data.iter().enumerate() {
            let o = &mut out[k * 3 * n..(k + 1) * 3 * n];
            let (m, rest) = o.split_at_mut(n);
            let (c, g) = rest.split_at_mut(n);
            let (dq, ddq) = buf.split_at_mut(n);
            self.source.eval(sv.clamp(0.0, 1.0), m, c, g, dq, ddq);
        }
        self.take_err()?;
        let mut sh = shape;
        sh.extend_from_slice(&[3, n]);
        new_array(py, out, &sh)
    }

    /// Constraint rows (a, b, c, lo, hi) at s: lo ≤ a s̈ + b ṡ² + c ≤ hi.
    fn rows<'py>(&self, py: Python<'py>, s: f64) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let mut rows = Vec::new();
        self.cons().rows(s.clamp(0.0, 1.0), &mut rows);
        self.take_err()?;
        let k = rows.len();
        let data = rows
            .iter()
            .flat_map(|r| [r.a, r.b, r.c, r.lo, r.hi])
            .collect();
        new_array(py, data, &[k, 5])
    }

    /// Motion cone (L, U) at states (s, ṡ): input (..., 2), output (..., 2).
    fn motion_cone<'py>(
        &self,
        py: Python<'py>,
        states: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let x = array(states, "states")?;
        let cons = self.cons();
        let mut rows = Vec::new();
        let batch = x.batch_shape(&[2], "(..., 2) states (s, sdot)")?;
        let d = x.data()?;
        let mut out = Vec::with_capacity(d.len());
        for st in d.chunks(2) {
            cons.rows(st[0].clamp(0.0, 1.0), &mut rows);
            let (l, u) = topt::motion_cone(&rows, st[1] * st[1]);
            out.push(l);
            out.push(u);
        }
        self.take_err()?;
        let mut sh = batch;
        sh.push(2);
        new_array(py, out, &sh)
    }

    /// Admissible speeds at s: (..., 2) array of (ṡ_min, ṡ_lim) (ṡ_lim: the velocity limit
    /// curve; ṡ_min > 0 where the robot cannot hold the path at rest; NaN where nothing is
    /// admissible).
    fn velocity_limit<'py>(
        &self,
        py: Python<'py>,
        s: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let x = array(s, "s")?;
        let cons = self.cons();
        let mut rows = Vec::new();
        let shape = x.shape();
        let d = x.data()?;
        let mut out = Vec::with_capacity(2 * d.len());
        for &sv in d.iter() {
            cons.rows(sv.clamp(0.0, 1.0), &mut rows);
            let (lo, hi, _) = topt::speed_bounds(&rows);
            if lo > hi || hi < 0.0 {
                out.push(f64::NAN);
                out.push(f64::NAN);
            } else {
                out.push(lo.max(0.0).sqrt());
                out.push(hi.sqrt());
            }
        }
        self.take_err()?;
        let mut sh = shape;
        sh.push(2);
        new_array(py, out, &sh)
    }

    /// Solve with the bang-bang algorithm on `grid` integration steps.
    #[pyo3(signature = (grid=2000, bisections=60))]
    fn solve(
        slf: Py<Self>,
        py: Python<'_>,
        grid: usize,
        bisections: usize,
    ) -> PyResult<PyTimeOptimal> {
        let me = slf.get();
        let opts = topt::Options { grid, bisections };
        let r = match &me.source {
            Source::Chain(_) => py.detach(|| topt::time_optimal(&me.cons(), opts)),
            Source::Py(_) => topt::time_optimal(&me.cons(), opts),
        };
        me.take_err()?;
        let r = r.map_err(|e| match e {
            MrError::Invalid { .. } => to_py(e),
            other => to_py(other),
        })?;
        Ok(PyTimeOptimal {
            inner: r,
            problem: slf,
        })
    }
}

/// The solution of a time-optimal problem.
#[pyclass(name = "TimeOptimalSolution", module = "mrkit._core", frozen)]
pub struct PyTimeOptimal {
    inner: topt::TimeOptimal,
    problem: Py<PyTimeOptimalProblem>,
}

#[pymethods]
impl PyTimeOptimal {
    #[getter]
    fn total_time(&self) -> f64 {
        self.inner.total_time
    }

    /// Switch points as an (k, 4) array of (s, ṡ, t, to_min) with to_min = 1 for a switch from
    /// maximum to minimum acceleration and 0 for the reverse.
    #[getter]
    fn switch_points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let sw = &self.inner.switches;
        let data = sw
            .iter()
            .flat_map(|p| [p.s, p.sdot, p.t, if p.to_min { 1.0 } else { 0.0 }])
            .collect();
        new_array(py, data, &[sw.len(), 4])
    }

    /// The integration samples as an (N, 4) array of (t, s, ṡ, s̈).
    #[getter]
    fn samples<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let r = &self.inner;
        let n = r.t.len();
        let mut d = Vec::with_capacity(4 * n);
        for k in 0..n {
            d.extend_from_slice(&[r.t[k], r.s[k], r.sdot[k], r.sddot[k]]);
        }
        new_array(py, d, &[n, 4])
    }

    /// Modes on the sample intervals: 1 maximum acceleration, −1 minimum, 0 sliding on a
    /// velocity limit.
    #[getter]
    fn modes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let d: Vec<f64> = self
            .inner
            .modes
            .iter()
            .map(|m| match m {
                Mode::Max => 1.0,
                Mode::Min => -1.0,
                Mode::Slide => 0.0,
            })
            .collect();
        let n = d.len();
        new_array(py, d, &[n])
    }

    /// (s, ṡ, s̈) at times t: shape (*t.shape, 3).
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let x = array(t, "t")?;
        let prob = self.problem.get();
        let cons = prob.cons();
        let shape = x.shape();
        let d = x.data()?;
        let mut rows: Vec<Row> = Vec::new();
        let mut out = Vec::with_capacity(3 * d.len());
        for &tv in d.iter() {
            let (s, sd, sdd) = self.inner.eval(&cons, tv, &mut rows);
            out.extend_from_slice(&[s, sd, sdd]);
        }
        prob.take_err()?;
        let mut sh = shape;
        sh.push(3);
        new_array(py, out, &sh)
    }
}

/// Motion cone of exercise 9.6 style data: rows (k, 5) of (a, b, c, lo, hi) at ṡ. Returns
/// (k + 1, 2): the per-row (L_i, U_i) then the cone (L, U).
#[pyfunction]
fn motion_cone_rows<'py>(
    py: Python<'py>,
    rows: &Bound<'py, PyAny>,
    sdot: f64,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let r = rows2(rows, "rows")?;
    let mut rr = Vec::with_capacity(r.len());
    for row in &r {
        if row.len() != 5 {
            return Err(value_error("rows: expected (k, 5) rows (a, b, c, lo, hi)"));
        }
        rr.push(Row {
            a: row[0],
            b: row[1],
            c: row[2],
            lo: row[3],
            hi: row[4],
        });
    }
    let x = sdot * sdot;
    let per = topt::motion_cone_rows(&rr, x);
    let (l, u) = topt::motion_cone(&rr, x);
    let mut d: Vec<f64> = per.iter().flat_map(|&(a, b)| [a, b]).collect();
    d.extend_from_slice(&[l, u]);
    new_array(py, d, &[rr.len() + 1, 2])
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPiecewise>()?;
    m.add_class::<PyTimeOptimalProblem>()?;
    m.add_class::<PyTimeOptimal>()?;
    m.add_function(wrap_pyfunction!(scaling_cubic, m)?)?;
    m.add_function(wrap_pyfunction!(scaling_quintic, m)?)?;
    m.add_function(wrap_pyfunction!(scaling_trapezoidal, m)?)?;
    m.add_function(wrap_pyfunction!(scaling_s_curve, m)?)?;
    m.add_function(wrap_pyfunction!(hermite_polynomial, m)?)?;
    m.add_function(wrap_pyfunction!(via_trajectory, m)?)?;
    m.add_function(wrap_pyfunction!(screw_path, m)?)?;
    m.add_function(wrap_pyfunction!(cartesian_path, m)?)?;
    m.add_function(wrap_pyfunction!(motion_cone_rows, m)?)?;
    m.add_function(wrap_pyfunction!(mr_joint_trajectory, m)?)?;
    m.add_function(wrap_pyfunction!(mr_screw_trajectory, m)?)?;
    m.add_function(wrap_pyfunction!(mr_cartesian_trajectory, m)?)?;
    m.add_function(wrap_pyfunction!(mr_cubic_time_scaling, m)?)?;
    m.add_function(wrap_pyfunction!(mr_quintic_time_scaling, m)?)?;
    Ok(())
}

// ---------------------------------------------------------------- drop-in backends (chapter 9)
//
// One binding per `mrkit.modern_robotics` function: the inputs are validated as the Python
// drop-in always did (same exception types and messages), the samples are computed in closed
// form, and the return value is built directly (no intermediate arrays, views or reshapes).

/// A new, uninitialised, C-contiguous float64 array; NumPy reports a failed allocation as
/// `MemoryError` (no Rust allocation, so no abort on absurd sizes). Both callers write every
/// element before returning it (`mr_joint_trajectory`: every row of the (N, n) block from inputs
/// already read in full; `scaling_at`: one output per input element), and return nothing else
/// on an error.
fn new_uninit<'py>(
    py: Python<'py>,
    dims: &mut [npy_intp],
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    // SAFETY: plain NumPy C-API calls under the GIL. `PyArray_NewFromDescr` steals the new
    // descriptor reference; a NULL result carries a Python exception.
    unsafe {
        let descr = PY_ARRAY_API.PyArray_DescrFromType(py, NPY_TYPES::NPY_DOUBLE as c_int);
        if descr.is_null() {
            return Err(PyErr::fetch(py));
        }
        let ptr = PY_ARRAY_API.PyArray_NewFromDescr(
            py,
            npyffi::get_type_object(py, npyffi::NpyTypes::PyArray_Type),
            descr,
            dims.len() as c_int,
            dims.as_mut_ptr(),
            std::ptr::null_mut(),
            std::ptr::null_mut(),
            0,
            std::ptr::null_mut(),
        );
        Ok(Bound::from_owned_ptr_or_err(py, ptr)?.cast_into_unchecked())
    }
}

fn intp(n: usize) -> PyResult<npy_intp> {
    npy_intp::try_from(n).map_err(|_| memory_error(format!("{n} elements do not fit")))
}

/// Pose buffers of at most this many numbers (1024 poses) are recycled by [`POSE_POOL`].
const POOL_MAX_LEN: usize = 16 * 1024;
/// How many free pose buffers are kept (at most 4 × 128 KiB).
const POOL_SLOTS: usize = 4;
/// Free pose buffers, each of exactly 16 N numbers. A loop computing trajectories of the same N
/// takes back the buffer its previous result released instead of asking malloc for a large
/// block each time, a request that makes glibc consolidate its small free chunks (the ones
/// NumPy's array headers just returned) and slows down every array created after it.
static POSE_POOL: Mutex<Vec<Vec<f64>>> = Mutex::new(Vec::new());

/// A buffer of `len` numbers, from the pool when one of that size is free; its content is
/// arbitrary (finite numbers) and is overwritten by the caller.
fn take_buffer(len: usize) -> PyResult<Vec<f64>> {
    if len <= POOL_MAX_LEN {
        if let Ok(mut pool) = POSE_POOL.lock() {
            if let Some(k) = pool.iter().position(|v| v.len() == len) {
                return Ok(pool.swap_remove(k));
            }
        }
    }
    let mut v = Vec::new();
    v.try_reserve_exact(len)
        .map_err(|_| memory_error(format!("{len} pose entries do not fit in memory")))?;
    v.resize(len, 0.0);
    Ok(v)
}

/// Return a buffer whose last pose view has gone (capsule destructor).
fn give_buffer(v: Vec<f64>) {
    if v.len() <= POOL_MAX_LEN {
        if let Ok(mut pool) = POSE_POOL.lock() {
            if pool.len() >= POOL_SLOTS {
                pool.remove(0);
            }
            pool.push(v);
        }
    }
}

/// Fill the row-major (n, 4, 4) buffer `out` with the poses at s_0..s_{n−1} of a rest-to-rest
/// scaling, which is symmetric (s_{n−1−i} = 1 − s_i): pose i and pose n−1−i come as one pair.
fn fill_symmetric(
    out: &mut [f64],
    n: usize,
    s_at: impl Fn(usize) -> f64,
    pair: impl Fn(f64) -> (Matrix4<f64>, Matrix4<f64>),
    single: impl Fn(f64) -> Matrix4<f64>,
) {
    for i in 0..n / 2 {
        let (x, y) = pair(s_at(i));
        let j = n - 1 - i;
        put(&x, &mut out[16 * i..16 * i + 16]);
        put(&y, &mut out[16 * j..16 * j + 16]);
    }
    if n % 2 == 1 {
        let m = n / 2;
        put(&single(s_at(m)), &mut out[16 * m..16 * m + 16]);
    }
}

/// A Python list of `n` C-contiguous (4, 4) float64 arrays filled by `fill`, which receives
/// the row-major (n, 4, 4) buffer.
///
/// The poses are computed into one (n, 4, 4) buffer owned by a capsule, and each list entry is
/// a view of its own 16-number block with the capsule as base: no two entries share memory, so
/// writing into one never shows in another, and NumPy makes no per-pose data allocation (one
/// allocation per pose fewer than owning arrays: a quarter of the cost of building the list).
/// When the last view is gone the capsule hands the buffer back to [`POSE_POOL`].
fn pose_list<'py>(
    py: Python<'py>,
    n: usize,
    fill: impl FnOnce(&mut [f64]),
) -> PyResult<Bound<'py, PyList>> {
    let len = ffi::Py_ssize_t::try_from(n)
        .map_err(|_| memory_error(format!("N = {n} poses do not fit in memory")))?;
    let mut buf = take_buffer(
        n.checked_mul(16)
            .ok_or_else(|| memory_error(format!("N = {n} poses do not fit in memory")))?,
    )?;
    fill(&mut buf);
    // The heap block stays where it is when the Vec moves into the capsule.
    let base = buf.as_mut_ptr();
    let big = PyCapsule::new_with_value_and_destructor(py, buf, c"mrkit.pose_buffer", |v, _| {
        give_buffer(v)
    })?;
    // SAFETY: PyList_New returns a new reference or NULL with an exception set; its slots are
    // NULL until set, which list deallocation tolerates if an error stops the loop early.
    let list = unsafe { Bound::from_owned_ptr_or_err(py, ffi::PyList_New(len))? };
    // SAFETY: the NumPy array type object, looked up under the GIL.
    let array_type = unsafe { npyffi::get_type_object(py, npyffi::NpyTypes::PyArray_Type) };
    for i in 0..n {
        // SAFETY: NumPy C-API calls under the GIL. The view covers block i of the capsule's
        // buffer (16 n numbers), which it keeps alive through its base reference
        // (PyArray_SetBaseObject steals the new reference to the capsule; on failure it has been
        // released and the view is freed with it).
        // PyArray_NewFromDescr steals the descriptor reference; PyList_SetItem steals the view.
        unsafe {
            let descr = PY_ARRAY_API.PyArray_DescrFromType(py, NPY_TYPES::NPY_DOUBLE as c_int);
            if descr.is_null() {
                return Err(PyErr::fetch(py));
            }
            let mut dims: [npy_intp; 2] = [4, 4];
            let ptr = PY_ARRAY_API.PyArray_NewFromDescr(
                py,
                array_type,
                descr,
                2,
                dims.as_mut_ptr(),
                std::ptr::null_mut(),
                base.add(16 * i).cast(),
                npyffi::NPY_ARRAY_CARRAY,
                std::ptr::null_mut(),
            );
            let view = Bound::from_owned_ptr_or_err(py, ptr)?;
            let owner = big.clone().into_ptr();
            if PY_ARRAY_API.PyArray_SetBaseObject(py, ptr.cast(), owner) != 0 {
                return Err(PyErr::fetch(py));
            }
            if ffi::PyList_SetItem(list.as_ptr(), i as ffi::Py_ssize_t, view.into_ptr()) != 0 {
                return Err(PyErr::fetch(py));
            }
        }
    }
    // SAFETY: made by PyList_New above.
    Ok(unsafe { list.cast_into_unchecked() })
}

/// The number of points: an integer >= 2 (`int(N) == N`, booleans refused).
fn points(obj: &Bound<'_, PyAny>) -> PyResult<usize> {
    let bad = || -> PyResult<usize> {
        Err(arg_error(
            "N",
            format!(
                "expected an integer number of points >= 2, got {}",
                obj.repr()?
            ),
        ))
    };
    if obj.is_instance_of::<PyBool>() {
        return bad();
    }
    let int = if obj.is_exact_instance_of::<PyInt>() {
        obj.clone()
    } else {
        // `int(N)`: a wrong type stays a TypeError; inf (OverflowError) and NaN are refused
        // with the message of every other bad count.
        let i = match obj.py().get_type::<PyInt>().call1((obj,)) {
            Ok(i) => i,
            Err(e) if e.is_instance_of::<pyo3::exceptions::PyTypeError>(obj.py()) => return Err(e),
            Err(_) => return bad(),
        };
        if i.ne(obj)? {
            return bad();
        }
        i
    };
    match int.extract::<i64>() {
        Ok(n) if n >= 2 => usize::try_from(n).map_err(|_| too_many(&int)),
        Ok(_) => bad(),
        Err(_) if int.lt(2)? => bad(),
        Err(_) => Err(too_many(&int)),
    }
}

fn too_many(n: &Bound<'_, PyAny>) -> PyErr {
    arg_error(
        "N",
        format!(
            "{} points exceed the maximum array size",
            n.repr().map(|r| r.to_string()).unwrap_or_default()
        ),
    )
}

/// The time-scaling method: true for 3 (cubic), false for 5 (quintic), anything else refused.
fn cubic_method(obj: &Bound<'_, PyAny>) -> PyResult<bool> {
    if !obj.is_instance_of::<PyBool>() {
        if obj.is_exact_instance_of::<PyInt>() {
            match obj.extract::<i64>() {
                Ok(3) => return Ok(true),
                Ok(5) => return Ok(false),
                _ => {}
            }
        } else if obj.eq(3).unwrap_or(false) {
            // `unwrap_or`: a comparison that raises (an array's ambiguous truth value) is no
            // method number.
            return Ok(true);
        } else if obj.eq(5).unwrap_or(false) {
            return Ok(false);
        }
    }
    Err(arg_error(
        "method",
        format!(
            "expected 3 (cubic) or 5 (quintic) time scaling, got {} (the reference \
         modern_robotics treats any other value as quintic; mrkit refuses)",
            obj.repr()?
        ),
    ))
}

/// The samples s_i, i < n, of a cubic or quintic rest-to-rest scaling at t_i = i Tf/(N − 1),
/// i.e. at r_i = t_i/Tf = i/(N − 1), exactly 0 and 1 at the ends.
struct Scaling {
    n: usize,
    cubic: bool,
    h: f64,
}

impl Scaling {
    #[inline]
    fn s(&self, r: f64) -> f64 {
        if self.cubic {
            time_scaling::cubic_s(r)
        } else {
            time_scaling::quintic_s(r)
        }
    }

    /// s_i.
    #[inline]
    fn at(&self, i: usize) -> f64 {
        self.s(if i + 1 == self.n {
            1.0
        } else {
            i as f64 * self.h
        })
    }

    /// s_{i0}, s_{i0+1}, … into `out` (a loop the compiler vectorises).
    #[inline]
    fn fill(&self, i0: usize, out: &mut [f64]) {
        for (k, o) in out.iter_mut().enumerate() {
            *o = self.s((i0 + k) as f64 * self.h);
        }
        if i0 + out.len() == self.n {
            if let Some(o) = out.last_mut() {
                *o = 1.0;
            }
        }
    }
}

/// Validate (Tf, N, method) as the drop-in does (N, then method, then Tf).
fn samples(
    tf: &Bound<'_, PyAny>,
    n: &Bound<'_, PyAny>,
    method: &Bound<'_, PyAny>,
) -> PyResult<Scaling> {
    let n = points(n)?;
    let cubic = cubic_method(method)?;
    py_result(time_scaling::check_duration("Tf", real(tf, "Tf")?))?;
    Ok(Scaling {
        n,
        cubic,
        h: 1.0 / (n - 1) as f64,
    })
}

/// A shape as Python prints a tuple: `()`, `(6,)`, `(2, 3)`.
fn tuple_repr(s: &[usize]) -> String {
    match s {
        [] => "()".into(),
        [a] => format!("({a},)"),
        _ => format!(
            "({})",
            s.iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// `JointTrajectory`: the (N, n) array of `s_i θ_end + (1 − s_i) θ_start` (eq. 9.2).
#[pyfunction]
#[pyo3(signature = (thetastart, thetaend, Tf, N, method))]
#[allow(non_snake_case)]
fn mr_joint_trajectory<'py>(
    py: Python<'py>,
    thetastart: &Bound<'py, PyAny>,
    thetaend: &Bound<'py, PyAny>,
    Tf: &Bound<'py, PyAny>,
    N: &Bound<'py, PyAny>,
    method: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    // NaN passes through, as in the reference (the samples are NaN too).
    let a = array(thetastart, "thetastart")?;
    let b = array(thetaend, "thetaend")?;
    if a.dims().len() != 1 || a.dims() != b.dims() {
        return Err(arg_error(
            "thetaend",
            format!(
                "expected the shape of thetastart {}, got {}",
                tuple_repr(a.dims()),
                tuple_repr(b.dims())
            ),
        ));
    }
    let sc = samples(Tf, N, method)?;
    let n = sc.n;
    let (a, b) = (a.data_raw()?, b.data_raw()?);
    let (a, b): (&[f64], &[f64]) = (&a, &b);
    let dof = a.len();
    // A sample count whose (N, n) array would hold more than 1e9 values (8 GB, and minutes to
    // fill) is refused before NumPy is asked for it.
    const MAX_VALUES: usize = 1_000_000_000;
    if n.checked_mul(dof.max(1)).is_none_or(|k| k > MAX_VALUES) {
        return Err(memory_error(format!(
            "N: {n} samples of {dof} joint values exceed the limit of {MAX_VALUES} values"
        )));
    }
    let out = new_uninit(py, &mut [intp(n)?, intp(dof)?])?;
    if dof > 0 {
        // SAFETY: a fresh C-contiguous (n, dof) array no one else has seen yet.
        let o = unsafe { std::slice::from_raw_parts_mut(out.data(), n * dof) };
        // The scaling first, 64 rows at a time, then the rows: keeping the polynomial out of
        // the row loop lets both loops vectorise.
        const ROWS: usize = 64;
        let mut sv = [0.0; ROWS];
        for (blk, rows) in o.chunks_mut(ROWS * dof).enumerate() {
            let sv = &mut sv[..rows.len() / dof];
            sc.fill(blk * ROWS, sv);
            for (row, &s) in rows.chunks_exact_mut(dof).zip(sv.iter()) {
                let c = 1.0 - s;
                for ((r, &x), &y) in row.iter_mut().zip(a).zip(b) {
                    *r = s * y + c * x;
                }
            }
        }
    }
    Ok(out)
}

/// A drop-in pose, used as given (`mrkit::compat::pose`: poses typed with 3 decimals pass).
fn dropin_pose(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Matrix4<f64>> {
    let t = transform(obj, name)?;
    py_result(mrkit::compat::pose::check_transform(&t, name))?;
    Ok(t)
}

/// `ScrewTrajectory`: the list of N poses `X_start exp([log(X_start⁻¹ X_end)] s_i)` (eq. 9.4).
#[pyfunction]
#[pyo3(signature = (Xstart, Xend, Tf, N, method))]
#[allow(non_snake_case)]
fn mr_screw_trajectory<'py>(
    py: Python<'py>,
    Xstart: &Bound<'py, PyAny>,
    Xend: &Bound<'py, PyAny>,
    Tf: &Bound<'py, PyAny>,
    N: &Bound<'py, PyAny>,
    method: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyList>> {
    let sc = samples(Tf, N, method)?;
    let n = sc.n;
    let (x0, x1) = (dropin_pose(Xstart, "Xstart")?, dropin_pose(Xend, "Xend")?);
    let p = ScrewPath::reference_compatible(&x0, &x1);
    pose_list(py, n, |out| {
        fill_symmetric(out, n, |i| sc.at(i), |s| p.pose_pair(s), |s| p.pose(s))
    })
}

/// `CartesianTrajectory`: straight-line origin, constant-axis rotation (eqs. 9.5, 9.6).
#[pyfunction]
#[pyo3(signature = (Xstart, Xend, Tf, N, method))]
#[allow(non_snake_case)]
fn mr_cartesian_trajectory<'py>(
    py: Python<'py>,
    Xstart: &Bound<'py, PyAny>,
    Xend: &Bound<'py, PyAny>,
    Tf: &Bound<'py, PyAny>,
    N: &Bound<'py, PyAny>,
    method: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyList>> {
    let sc = samples(Tf, N, method)?;
    let n = sc.n;
    let (x0, x1) = (dropin_pose(Xstart, "Xstart")?, dropin_pose(Xend, "Xend")?);
    let p = CartesianPath::reference_compatible(&x0, &x1);
    pose_list(py, n, |out| {
        fill_symmetric(out, n, |i| sc.at(i), |s| p.pose_pair(s), |s| p.pose(s))
    })
}

/// s(t) of a rest-to-rest scaling `f` (in r = t/Tf, clamped to [0, 1]) at a number or an array.
fn scaling_at<'py>(
    py: Python<'py>,
    tf: &Bound<'py, PyAny>,
    t: &Bound<'py, PyAny>,
    f: fn(f64) -> f64,
) -> PyResult<Bound<'py, PyAny>> {
    let tf = real(tf, "Tf")?;
    py_result(time_scaling::check_duration("Tf", tf))?;
    let scalar = if let Ok(x) = t.cast::<PyFloat>() {
        Some(x.value())
    } else if t.is_instance_of::<PyInt>() {
        t.extract::<f64>().ok()
    } else {
        None
    };
    if let Some(x) = scalar {
        if !x.is_finite() {
            return Err(to_py(MrError::non_finite("t")));
        }
        return Ok(PyFloat::new(py, f(x / tf)).into_any());
    }
    let x = array(t, "t")?;
    let shape = x.shape();
    let d = x.data()?;
    if shape.is_empty() {
        return Ok(PyFloat::new(py, f(d[0] / tf)).into_any());
    }
    let mut dims = shape
        .iter()
        .map(|&k| intp(k))
        .collect::<PyResult<Vec<_>>>()?;
    let out = new_uninit(py, &mut dims)?;
    // SAFETY: a fresh C-contiguous array with as many elements as `d`.
    let o = unsafe { std::slice::from_raw_parts_mut(out.data(), d.len()) };
    for (o, &x) in o.iter_mut().zip(d.iter()) {
        *o = f(x / tf);
    }
    Ok(out.into_any())
}

// The two scalings are exported as `mrkit.modern_robotics.CubicTimeScaling` and
// `QuinticTimeScaling` themselves (a Python wrapper would add a third to a call this short), so
// their docstrings below are the drop-in's, doctests included (run through `__test__` in
// python/mrkit/modern_robotics/_trajectory.py).

/// Path parameter ``s(t) = 3 (t/Tf)^2 - 2 (t/Tf)^3`` of a cubic rest-to-rest time scaling.
///
/// ``t`` may be a number (the result is a float) or an array (an array of its shape); it is
/// clamped to ``[0, Tf]`` (the reference extrapolates the polynomial).
///
/// Example Input:
///     Tf = 2
///     t = 0.6
/// Output:
///     0.216
///
/// >>> import mrkit.modern_robotics as mr
/// >>> round(mr.CubicTimeScaling(2, 0.6), 12)
/// 0.216
#[pyfunction]
#[pyo3(name = "CubicTimeScaling", signature = (Tf, t))]
#[allow(non_snake_case)]
fn mr_cubic_time_scaling<'py>(
    py: Python<'py>,
    Tf: &Bound<'py, PyAny>,
    t: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    scaling_at(py, Tf, t, time_scaling::cubic_s)
}

/// Path parameter ``s(t) = 10 (t/Tf)^3 - 15 (t/Tf)^4 + 6 (t/Tf)^5`` of a quintic time scaling.
///
/// ``t`` may be a number (the result is a float) or an array (an array of its shape); it is
/// clamped to ``[0, Tf]`` (the reference extrapolates the polynomial).
///
/// Example Input:
///     Tf = 2
///     t = 0.6
/// Output:
///     0.16308
///
/// >>> import mrkit.modern_robotics as mr
/// >>> round(mr.QuinticTimeScaling(2, 0.6), 12)
/// 0.16308
#[pyfunction]
#[pyo3(name = "QuinticTimeScaling", signature = (Tf, t))]
#[allow(non_snake_case)]
fn mr_quintic_time_scaling<'py>(
    py: Python<'py>,
    Tf: &Bound<'py, PyAny>,
    t: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    scaling_at(py, Tf, t, time_scaling::quintic_s)
}
