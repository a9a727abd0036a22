//! Bindings of the core's `control` domain (chapter 11): the joint controllers and their
//! closed-loop simulation behind `mrkit.control` (the task-space laws and the callback loop are
//! `control_task.rs`, the drop-in's chapter 11 `mr_control.rs`). A whole simulation is one call;
//! the loop runs in Rust with the GIL released (re-acquired only for Python callbacks).

use std::cell::RefCell;
use std::sync::Mutex;

use mrkit::control::{self, ClosedLoop, Gains, IntegralRule, JointController};
use mrkit::dynamics::{Integrator, Workspace};
use mrkit::model::LinkInertias;
use nalgebra::{Vector3, Vector6};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::chain::PyOpenChain;
use crate::convert::{array, count_usize, flag, fmt_shape, new_array, text, text_or};
use crate::errors::{arg_error, py_result, to_py};

thread_local! {
    pub(crate) static WS: RefCell<(Workspace, Workspace)> = RefCell::new(Default::default());
}

pub(crate) fn vec3(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Vector3<f64>> {
    let a = array(obj, name)?;
    let d = a.exact(&[3], "a (3,) gravity vector")?;
    Ok(Vector3::new(d[0], d[1], d[2]))
}

/// A joint vector of exactly n entries.
pub(crate) fn jvec(obj: &Bound<'_, PyAny>, name: &'static str, n: usize) -> PyResult<Vec<f64>> {
    let a = array(obj, name)?;
    Ok(a.exact(&[n], &format!("({n},) joint values"))?.into_owned())
}

/// A scalar or (n,) gain / limit vector (checked by the core).
fn gain(obj: &Bound<'_, PyAny>, name: &'static str, n: usize) -> PyResult<Vec<f64>> {
    let a = array(obj, name)?;
    let s = a.shape();
    if s.len() > 1 {
        return Err(arg_error(
            name,
            format!(
                "expected a scalar or ({n},) gains, one per joint (diagonal gains), got {}",
                fmt_shape(&s)
            ),
        ));
    }
    Ok(a.data()?.into_owned())
}

pub(crate) fn gains(
    kp: &Bound<'_, PyAny>,
    ki: &Bound<'_, PyAny>,
    kd: &Bound<'_, PyAny>,
    n: usize,
) -> PyResult<Gains> {
    py_result(Gains::new(
        n,
        &gain(kp, "Kp", n)?,
        &gain(ki, "Ki", n)?,
        &gain(kd, "Kd", n)?,
    ))
}

/// N × width rows, returned with N.
pub(crate) fn rows(
    obj: &Bound<'_, PyAny>,
    name: &'static str,
    width: usize,
) -> PyResult<(usize, Vec<f64>)> {
    let a = array(obj, name)?;
    let s = a.shape();
    if s.len() != 2 || s[1] != width {
        return Err(arg_error(
            name,
            format!(
                "expected (N, {width}) rows, one per time step, got {}",
                fmt_shape(&s)
            ),
        ));
    }
    Ok((s[0], a.data()?.into_owned()))
}

pub(crate) fn same_rows(name: &str, got: usize, want: usize, first: &str) -> PyResult<()> {
    if got != want {
        return Err(arg_error(
            name,
            format!(
                "has {got} rows but {first} has {want} (the trajectories must have the same \
             length)"
            ),
        ));
    }
    Ok(())
}

/// K row tables of the same length N (each N × `width`), returned with N; a table whose length
/// differs from the first's is named.
pub(crate) fn same_length_rows<const K: usize>(
    tables: [(&Bound<'_, PyAny>, &'static str); K],
    width: usize,
) -> PyResult<(usize, [Vec<f64>; K])> {
    let mut steps = 0;
    let mut out: [Vec<f64>; K] = std::array::from_fn(|_| Vec::new());
    for (i, (obj, name)) in tables.iter().enumerate() {
        let (r, d) = rows(obj, name, width)?;
        if i == 0 {
            steps = r;
        } else {
            same_rows(name, r, steps, tables[0].1)?;
        }
        out[i] = d;
    }
    Ok((steps, out))
}

/// Optional torque limits: a scalar (shared by the n joints) or (n,) (checked by the core).
pub(crate) fn limits(obj: Option<&Bound<'_, PyAny>>, n: usize) -> PyResult<Option<Vec<f64>>> {
    obj.map(|l| {
        let v = gain(l, "tau_limit", n)?;
        Ok(if v.len() == 1 { vec![v[0]; n] } else { v })
    })
    .transpose()
}

/// The logs every simulation returns: θ, θ̇ ((N + 1) × n) and the applied command (N × n).
pub(crate) fn log_dict<'py>(
    py: Python<'py>,
    steps: usize,
    n: usize,
    theta: Vec<f64>,
    dtheta: Vec<f64>,
    tau: Vec<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("theta", new_array(py, theta, &[steps + 1, n])?)?;
    d.set_item("dtheta", new_array(py, dtheta, &[steps + 1, n])?)?;
    d.set_item("tau", new_array(py, tau, &[steps, n])?)?;
    Ok(d)
}

/// A core log of a joint-space run as a dict (`wrench` only when measured).
fn joint_log_dict(py: Python<'_>, log: control::SimulationLog) -> PyResult<Bound<'_, PyDict>> {
    let (steps, n) = (log.steps, log.n);
    let d = log_dict(py, steps, n, log.theta, log.dtheta, log.tau)?;
    d.set_item("error", new_array(py, log.error, &[steps, n])?)?;
    d.set_item("derror", new_array(py, log.derror, &[steps, n])?)?;
    d.set_item("eint", new_array(py, log.eint, &[steps, n])?)?;
    if let Some(w) = log.wrench {
        d.set_item("wrench", new_array(py, w, &[steps, 6])?)?;
    }
    Ok(d)
}

/// The Python callables a simulation calls from its Rust loop: a progress callback and the
/// environment `(t, theta, dtheta) -> (6,)`.
pub(crate) struct Callbacks {
    progress: Option<Py<PyAny>>,
    environment: Option<Py<PyAny>>,
    /// An exception raised by a Python callback (the environment, a controller), re-raised as
    /// it is after the loop stops.
    pub(crate) env_err: Mutex<Option<PyErr>>,
}

impl Callbacks {
    pub(crate) fn new(
        progress: Option<Bound<'_, PyAny>>,
        environment: Option<Bound<'_, PyAny>>,
    ) -> Self {
        Callbacks {
            progress: progress.map(Bound::unbind),
            environment: environment.map(Bound::unbind),
            env_err: Mutex::new(None),
        }
    }

    fn report(&self, done: usize) {
        if let Some(p) = &self.progress {
            Python::attach(|py| {
                // a failing progress callback must not stop the simulation
                let _ = p.bind(py).call1((done,));
            });
        }
    }

    fn environment(&self, t: f64, th: &[f64], dth: &[f64]) -> mrkit::Result<Vector6<f64>> {
        let Some(e) = &self.environment else {
            return Ok(Vector6::zeros());
        };
        Python::attach(|py| {
            let r = (|| -> PyResult<Vector6<f64>> {
                let out = e.bind(py).call1((
                    t,
                    PyArray1::from_slice(py, th),
                    PyArray1::from_slice(py, dth),
                ))?;
                let a = array(&out, "environment")?;
                let d = a.exact(&[6], "a (6,) wrench")?;
                Ok(Vector6::from_column_slice(&d))
            })();
            r.map_err(|err| {
                let msg = err.to_string();
                if let Ok(mut slot) = self.env_err.lock() {
                    *slot = Some(err);
                }
                mrkit::MrError::invalid("environment", msg)
            })
        })
    }

    /// `sim(progress, environment)` with the GIL released (re-acquired for each callback); an
    /// exception of the environment propagates unchanged, a core error is mapped by `to_py`.
    pub(crate) fn run<T: Send>(
        &self,
        py: Python<'_>,
        sim: impl FnOnce(
            Option<&mut dyn FnMut(usize)>,
            Option<&mut control::Environment<'_>>,
        ) -> mrkit::Result<T>
        + Send,
    ) -> PyResult<T> {
        let out = py.detach(|| {
            let mut report = |done: usize| self.report(done);
            let mut env = |t: f64, th: &[f64], dth: &[f64]| self.environment(t, th, dth);
            let prog: Option<&mut dyn FnMut(usize)> = if self.progress.is_some() {
                Some(&mut report)
            } else {
                None
            };
            let envf: Option<&mut control::Environment<'_>> = if self.environment.is_some() {
                Some(&mut env)
            } else {
                None
            };
            sim(prog, envf)
        });
        if let Some(err) = self.env_err.lock().ok().and_then(|mut slot| slot.take()) {
            return Err(err);
        }
        out.map_err(to_py)
    }
}

fn py_chain_li(c: &PyOpenChain) -> PyResult<&LinkInertias> {
    py_result(c.inner.require_inertias())
}

/// One evaluation of a core joint controller on `model` (the `mrkit.control` objects' `__call__`).
#[pyfunction]
#[pyo3(signature = (model, controller, theta, dtheta, eint, theta_d, dtheta_d, ddtheta_d, kp, ki, kd, g))]
#[allow(clippy::too_many_arguments)]
fn control_joint<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyOpenChain>,
    controller: &Bound<'py, PyAny>,
    theta: &Bound<'py, PyAny>,
    dtheta: &Bound<'py, PyAny>,
    eint: &Bound<'py, PyAny>,
    theta_d: &Bound<'py, PyAny>,
    dtheta_d: &Bound<'py, PyAny>,
    ddtheta_d: &Bound<'py, PyAny>,
    kp: &Bound<'py, PyAny>,
    ki: &Bound<'py, PyAny>,
    kd: &Bound<'py, PyAny>,
    g: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let kind = py_result(JointController::parse(&text(controller, "controller")?))?;
    let li = py_chain_li(&model)?;
    let n = li.g_list.len();
    let k = gains(kp, ki, kd, n)?;
    let (th, dth) = (jvec(theta, "theta", n)?, jvec(dtheta, "dtheta", n)?);
    let ei = jvec(eint, "eint", n)?;
    let td = jvec(theta_d, "theta_d", n)?;
    let dtd = jvec(dtheta_d, "dtheta_d", n)?;
    let ddtd = jvec(ddtheta_d, "ddtheta_d", n)?;
    let gv = vec3(g, "g")?;
    let mut tau = vec![0.0; n];
    WS.with(|w| {
        let ws = &mut w.borrow_mut().0;
        control::joint_control(
            kind, li, ws, &th, &dth, &ei, &gv, &td, &dtd, &ddtd, &k, &mut tau,
        )
    })
    .map_err(to_py)?;
    Ok(PyArray1::from_vec(py, tau))
}

/// Closed-loop simulation under a core joint controller; returns a dict of logs.
/// `environment(t, theta, dtheta) -> (6,)`, if given, is called from the loop (with the GIL)
/// at each control step (the measured wrench, logged as "wrench") and before each integration
/// sub-step, as in `simulate_task_control`.
#[pyfunction]
// `controller`, `method`, `substeps` and `integral` are taken as Python objects for their named
// converters (PyO3's own extraction errors do not name the argument); the defaults are filled in
// the body and shown by the text signature.
#[pyo3(signature = (plant, model, controller, kp, ki, kd, theta0, dtheta0, theta_d, dtheta_d, ddtheta_d, dt, g, g_model, f_tip=None, tau_limit=None, method=None, substeps=None, integral=None, progress=None, environment=None),
    text_signature = "(plant, model, controller, kp, ki, kd, theta0, dtheta0, theta_d, dtheta_d, ddtheta_d, dt, g, g_model, f_tip=None, tau_limit=None, method=\"rk4\", substeps=1, integral=\"standard\", progress=None, environment=None)")]
#[allow(clippy::too_many_arguments)]
fn simulate_joint_control<'py>(
    py: Python<'py>,
    plant: PyRef<'py, PyOpenChain>,
    model: PyRef<'py, PyOpenChain>,
    controller: &Bound<'py, PyAny>,
    kp: &Bound<'py, PyAny>,
    ki: &Bound<'py, PyAny>,
    kd: &Bound<'py, PyAny>,
    theta0: &Bound<'py, PyAny>,
    dtheta0: &Bound<'py, PyAny>,
    theta_d: &Bound<'py, PyAny>,
    dtheta_d: &Bound<'py, PyAny>,
    ddtheta_d: &Bound<'py, PyAny>,
    dt: f64,
    g: &Bound<'py, PyAny>,
    g_model: &Bound<'py, PyAny>,
    f_tip: Option<&Bound<'py, PyAny>>,
    tau_limit: Option<&Bound<'py, PyAny>>,
    method: Option<&Bound<'py, PyAny>>,
    substeps: Option<&Bound<'py, PyAny>>,
    integral: Option<&Bound<'py, PyAny>>,
    progress: Option<Bound<'py, PyAny>>,
    environment: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let substeps = substeps.map_or(Ok(1), |o| count_usize(o, "substeps", 1))?;
    let kind = py_result(JointController::parse(&text(controller, "controller")?))?;
    let m = py_result(Integrator::parse(&text_or(method, "method", "rk4")?))?;
    let integral = text_or(integral, "integral", "standard")?;
    let rule = match integral.as_str() {
        "standard" => IntegralRule::Standard,
        "reference" => IntegralRule::Reference,
        other => {
            return Err(arg_error(
                "integral",
                format!("expected 'standard' or 'reference', got {other:?}"),
            ));
        }
    };
    let pl = py_chain_li(&plant)?;
    let mo = py_chain_li(&model)?;
    let n = pl.g_list.len();
    if mo.g_list.len() != n {
        return Err(arg_error(
            "model",
            format!("has {} joints but the plant has {n}", mo.g_list.len()),
        ));
    }
    let th0 = jvec(theta0, "theta0", n)?;
    let dth0 = jvec(dtheta0, "dtheta0", n)?;
    let (steps, [td, dtd, ddtd]) = same_length_rows(
        [
            (theta_d, "theta_d"),
            (dtheta_d, "dtheta_d"),
            (ddtheta_d, "ddtheta_d"),
        ],
        n,
    )?;
    let ft = opt_rows(f_tip, "f_tip", 6, &mut Some(steps))?;
    let lim = limits(tau_limit, n)?;
    let k = gains(kp, ki, kd, n)?;
    let cl = ClosedLoop {
        plant: pl,
        g: vec3(g, "g")?,
        model: mo,
        g_model: vec3(g_model, "g_model")?,
        controller: kind,
        gains: &k,
        tau_limit: lim.as_deref(),
        dt,
        substeps,
        method: m,
        integral: rule,
    };
    let log = run_joint_loop(
        py,
        Callbacks::new(progress, environment),
        &cl,
        [&th0, &dth0],
        [&td, &dtd, &ddtd],
        ft.as_deref(),
    )?;
    joint_log_dict(py, log)
}

/// [`control::simulate_control`] with the GIL released and the thread's workspaces, from the
/// initial state (θ_0, θ̇_0) along the reference (θ_d, θ̇_d, θ̈_d); the drop-in's
/// `SimulateControl` and `simulate_joint_control` both run through here.
pub(crate) fn run_joint_loop(
    py: Python<'_>,
    callbacks: Callbacks,
    cl: &ClosedLoop<'_>,
    [th0, dth0]: [&[f64]; 2],
    [td, dtd, ddtd]: [&[f64]; 3],
    f_tip: Option<&[f64]>,
) -> PyResult<control::SimulationLog> {
    callbacks.run(py, |prog, env| {
        WS.with(|w| {
            let (a, b) = &mut *w.borrow_mut();
            control::simulate_control(cl, a, b, th0, dth0, td, dtd, ddtd, f_tip, env, prog)
        })
    })
}

/// Joint velocity control (`JointVelocityPI`) on the kinematic plant, theta_{k+1} = theta_k +
/// dt u_k; returns a dict of logs as `simulate_joint_control` (`tau` holds the commanded
/// rates). `environment` is called once per control step (the measured wrench).
#[pyfunction]
// `feedforward` through the named flag converter (default True).
#[pyo3(signature = (kp, ki, theta0, dtheta0, theta_d, dtheta_d, dt, feedforward=None, f_tip=None, progress=None, environment=None),
    text_signature = "(kp, ki, theta0, dtheta0, theta_d, dtheta_d, dt, feedforward=True, f_tip=None, progress=None, environment=None)")]
#[allow(clippy::too_many_arguments)]
fn simulate_joint_velocity<'py>(
    py: Python<'py>,
    kp: &Bound<'py, PyAny>,
    ki: &Bound<'py, PyAny>,
    theta0: &Bound<'py, PyAny>,
    dtheta0: &Bound<'py, PyAny>,
    theta_d: &Bound<'py, PyAny>,
    dtheta_d: &Bound<'py, PyAny>,
    dt: f64,
    feedforward: Option<&Bound<'py, PyAny>>,
    f_tip: Option<&Bound<'py, PyAny>>,
    progress: Option<Bound<'py, PyAny>>,
    environment: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let feedforward = feedforward.map_or(Ok(true), |o| flag(o, "feedforward"))?;
    let a = array(theta0, "theta0")?;
    let s = a.shape();
    if s.len() != 1 {
        return Err(arg_error(
            "theta0",
            format!("expected (n,) joint values, got {}", fmt_shape(&s)),
        ));
    }
    let n = s[0];
    let th0 = a.data()?.into_owned();
    let dth0 = jvec(dtheta0, "dtheta0", n)?;
    let (steps, [td, dtd]) = same_length_rows([(theta_d, "theta_d"), (dtheta_d, "dtheta_d")], n)?;
    let ft = opt_rows(f_tip, "f_tip", 6, &mut Some(steps))?;
    let k = py_result(Gains::new(
        n,
        &gain(kp, "Kp", n)?,
        &gain(ki, "Ki", n)?,
        &[0.0],
    ))?;
    let log = Callbacks::new(progress, environment).run(py, |prog, env| {
        control::simulate_joint_velocity(
            &k,
            feedforward,
            dt,
            &th0,
            &dth0,
            &td,
            &dtd,
            ft.as_deref(),
            env,
            prog,
        )
    })?;
    joint_log_dict(py, log)
}

/// Optional N × width rows (checked against N).
pub(crate) fn opt_rows(
    obj: Option<&Bound<'_, PyAny>>,
    name: &'static str,
    width: usize,
    steps: &mut Option<usize>,
) -> PyResult<Option<Vec<f64>>> {
    let Some(o) = obj else { return Ok(None) };
    let (r, d) = rows(o, name, width)?;
    match steps {
        Some(s) if *s != r => same_rows(name, r, *s, "the reference")?,
        _ => *steps = Some(r),
    }
    Ok(Some(d))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(control_joint, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_joint_control, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_joint_velocity, m)?)?;
    Ok(())
}
