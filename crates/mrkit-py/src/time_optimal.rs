//! Bindings of time-optimal time scaling (book section 9.4): the problem, its solution and
//! the motion cone.

use std::sync::Mutex;

use mrkit::MrError;
use mrkit::trajectory::chain_path::ChainPath;
use mrkit::trajectory::time_optimal::{
    self as topt, DynamicsConstraints, Limits, Mode, PathConstraints, PathDynamics, Row,
};
use numpy::PyArrayDyn;
use pyo3::prelude::*;

use crate::convert::{array, new_array};
use crate::errors::{py_result, to_py, value_error};

use crate::trajectory::*;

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
    m.add_class::<PyTimeOptimalProblem>()?;
    m.add_class::<PyTimeOptimal>()?;
    m.add_function(wrap_pyfunction!(motion_cone_rows, m)?)?;
    Ok(())
}
