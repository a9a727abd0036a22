//! Bindings of the task-space laws (chapter 11, sections 11.3, 11.5-11.7) and of the one
//! closed-loop entry that runs any controller in the Rust plant loop: a core law held by a
//! [`PyTaskLaw`] (`mrkit.control`'s TaskVelocityPI, TaskComputedTorque, ForceControl,
//! HybridMotionForce, Impedance hold one each), or any Python callable called back from the loop
//! once per control step, as the environment is.

use mrkit::MrError;
use mrkit::control::{
    self, CallbackController, TaskController, TaskLaw, TaskLoop, TaskReference, TaskRun,
    TaskSample, TaskState, TaskWorkspace,
};
use mrkit::dynamics::Integrator;
use nalgebra::{Matrix4, Matrix6, Vector3, Vector6};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::chain::PyOpenChain;
use crate::control::{Callbacks, jvec, limits, log_dict, opt_rows, vec3};
use crate::convert::{array, count_usize, flag, fmt_shape, new_array, text, text_or};
use crate::errors::{arg_error, py_result, to_py};

/// A task-space gain: a scalar, (6,) (diagonal) or (6, 6), as a 6 × 6 matrix.
fn gain6(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Matrix6<f64>> {
    let a = array(obj, name)?;
    let s = a.shape();
    let d = a.data()?;
    match s.as_slice() {
        [] => Ok(Matrix6::from_diagonal_element(d[0])),
        [6] => Ok(Matrix6::from_diagonal(&Vector6::from_column_slice(&d))),
        [6, 6] => Ok(Matrix6::from_row_slice(&d)),
        _ => Err(arg_error(
            name,
            format!(
                "expected a scalar, (6,) or (6, 6) gains, got {}",
                fmt_shape(&s)
            ),
        )),
    }
}

fn gain_item(gains: &Bound<'_, PyDict>, key: &'static str) -> PyResult<Matrix6<f64>> {
    match gains.get_item(key)? {
        Some(v) => gain6(&v, key),
        None => Err(arg_error("gains", format!("missing the gain {key:?}"))),
    }
}

/// The law named by `law` with its gains from `gains` (and `constraints` for hybrid control).
fn parse_law(
    law: &str,
    gains: &Bound<'_, PyDict>,
    constraints: Option<&Bound<'_, PyAny>>,
) -> PyResult<TaskLaw> {
    Ok(match law {
        "velocity_pi" => TaskLaw::VelocityPi {
            kp: gain_item(gains, "kp")?,
            ki: gain_item(gains, "ki")?,
        },
        "computed_torque" => TaskLaw::ComputedTorque {
            kp: gain_item(gains, "kp")?,
            ki: gain_item(gains, "ki")?,
            kd: gain_item(gains, "kd")?,
        },
        "force" => TaskLaw::Force {
            kfp: gain_item(gains, "kfp")?,
            kfi: gain_item(gains, "kfi")?,
            kv: gain_item(gains, "kv")?,
        },
        "hybrid" => {
            let c = constraints.ok_or_else(|| {
                arg_error("constraints", "hybrid control needs the constraint rows")
            })?;
            let a = array(c, "constraints")?;
            let s = a.shape();
            if s.len() != 2 || s[1] != 6 {
                return Err(arg_error(
                    "constraints",
                    format!("expected (k, 6) rows, got {}", fmt_shape(&s)),
                ));
            }
            let (am, k) = py_result(TaskLaw::constraint_rows(&a.data()?))?;
            TaskLaw::Hybrid {
                a: am,
                k,
                kp: gain_item(gains, "kp")?,
                ki: gain_item(gains, "ki")?,
                kd: gain_item(gains, "kd")?,
                kfp: gain_item(gains, "kfp")?,
                kfi: gain_item(gains, "kfi")?,
            }
        }
        "impedance" => TaskLaw::Impedance {
            stiffness: gain_item(gains, "stiffness")?,
            damping: gain_item(gains, "damping")?,
        },
        other => {
            return Err(arg_error(
                "law",
                format!(
                    "unknown task-space law {other:?}; choose 'velocity_pi', 'computed_torque', \
                     'force', 'hybrid' or 'impedance'"
                ),
            ));
        }
    })
}

/// A core error with the law's book name replaced by the holder's name (its Python class).
fn renamed(e: MrError, law: &TaskLaw, label: &str) -> MrError {
    match e {
        MrError::Invalid { arg, msg } if msg.contains(law.name()) => {
            MrError::invalid(&arg, msg.replacen(law.name(), label, 1))
        }
        other => other,
    }
}

/// A task-space control law with its gains, the controller's model and gravity, and its memory
/// (the integrators): what `mrkit.control`'s task-space classes hold and call.
#[pyclass(name = "TaskControlLaw", module = "mrkit._core")]
pub struct PyTaskLaw {
    model: Py<PyOpenChain>,
    law: TaskLaw,
    g: Vector3<f64>,
    label: String,
    state: TaskState,
    ws: TaskWorkspace,
}

/// An optional (6,) reference part.
fn six(obj: Option<&Bound<'_, PyAny>>, name: &'static str) -> PyResult<Option<Vector6<f64>>> {
    obj.filter(|o| !o.is_none())
        .map(|o| {
            let a = array(o, name)?;
            Ok(Vector6::from_column_slice(&a.exact(&[6], "a (6,) vector")?))
        })
        .transpose()
}

#[pymethods]
impl PyTaskLaw {
    /// `law` one of "velocity_pi", "computed_torque", "force", "hybrid", "impedance"; `gains` a
    /// dict of its 6 × 6 (or scalar, or (6,) diagonal) gains; `label` the name used in messages.
    #[new]
    #[pyo3(signature = (model, law, gains, g, constraints=None, label=None))]
    fn new(
        model: Py<PyOpenChain>,
        law: &Bound<'_, PyAny>,
        gains: &Bound<'_, PyDict>,
        g: &Bound<'_, PyAny>,
        constraints: Option<&Bound<'_, PyAny>>,
        label: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let law = parse_law(&text(law, "law")?, gains, constraints)?;
        let label = match label {
            Some(l) => text(l, "label")?,
            None => law.name().to_string(),
        };
        let n = model.get().inner.dof();
        Ok(PyTaskLaw {
            model,
            law,
            g: vec3(g, "g")?,
            label,
            state: TaskState::new(),
            ws: TaskWorkspace::new(n),
        })
    }

    /// The command (torques, or joint rates for "velocity_pi") at time `t` for the measured
    /// state and wrench and the reference sample; the integrators advance (left Riemann sum
    /// over the call times).
    #[pyo3(signature = (t, theta, dtheta, wrench=None, X=None, V=None, dV=None, F=None))]
    #[allow(non_snake_case, clippy::too_many_arguments)]
    fn command<'py>(
        &mut self,
        py: Python<'py>,
        t: f64,
        theta: &Bound<'py, PyAny>,
        dtheta: &Bound<'py, PyAny>,
        wrench: Option<&Bound<'py, PyAny>>,
        X: Option<&Bound<'py, PyAny>>,
        V: Option<&Bound<'py, PyAny>>,
        dV: Option<&Bound<'py, PyAny>>,
        F: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let model = self.model.get();
        let n = model.inner.dof();
        let th = jvec(theta, "theta", n)?;
        let dth = jvec(dtheta, "dtheta", n)?;
        let x = match X.filter(|o| !o.is_none()) {
            Some(o) => {
                let a = array(o, "X")?;
                Some(Matrix4::from_row_slice(
                    &a.exact(&[4, 4], "a (4, 4) transform")?,
                ))
            }
            None => None,
        };
        let sample = TaskSample {
            x,
            v: six(V, "V")?,
            dv: six(dV, "dV")?,
            f: six(F, "F")?,
        };
        let w = six(wrench, "wrench")?;
        let ctrl = TaskController {
            law: self.law.clone(),
            model: &model.inner,
            g: self.g,
        };
        let mut out = vec![0.0; n];
        ctrl.command(
            &mut self.state,
            &mut self.ws,
            t,
            &th,
            &dth,
            w.as_ref(),
            &sample,
            &mut out,
        )
        .map_err(|e| to_py(renamed(e, &self.law, &self.label)))?;
        Ok(PyArray1::from_vec(py, out))
    }

    /// Clear the integrators and the last error.
    fn reset(&mut self) {
        self.state = TaskState::new();
    }

    /// The last configuration error X_e, (6,).
    #[getter]
    fn last_error<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.state.last_error.as_slice())
    }

    /// Whether the law commands joint rates rather than torques.
    #[getter]
    fn is_velocity(&self) -> bool {
        self.law.is_velocity()
    }
}

/// `command(k, t, theta, dtheta, wrench) -> (n,)` of a Python controller, from the loop (with
/// the GIL); its exception is kept to be re-raised unchanged.
fn call_controller(
    cb: &Callbacks,
    command: &Py<PyAny>,
    n: usize,
    (k, t): (usize, f64),
    (th, dth): (&[f64], &[f64]),
    wrench: Option<&Vector6<f64>>,
    out: &mut [f64],
) -> mrkit::Result<()> {
    Python::attach(|py| {
        let r = (|| -> PyResult<()> {
            let w = wrench.map(|w| PyArray1::from_slice(py, w.as_slice()));
            let u = command.bind(py).call1((
                k,
                t,
                PyArray1::from_slice(py, th),
                PyArray1::from_slice(py, dth),
                w,
            ))?;
            let a = array(&u, "controller").map_err(|_| {
                arg_error(
                    "controller",
                    format!("returned {u} at t = {t}; expected ({n},) finite values"),
                )
            })?;
            let d = a.data_raw()?;
            if a.shape() != [n] || d.iter().any(|x| !x.is_finite()) {
                return Err(arg_error(
                    "controller",
                    format!(
                        "returned {} with shape {} at t = {t}; expected ({n},) finite values",
                        u.repr()?,
                        fmt_shape(&a.shape())
                    ),
                ));
            }
            out.copy_from_slice(&d);
            Ok(())
        })();
        r.map_err(|err| {
            let msg = err.to_string();
            if let Ok(mut slot) = cb.env_err.lock() {
                *slot = Some(err);
            }
            MrError::invalid("controller", msg)
        })
    })
}

/// Closed-loop simulation of `plant` under `controller`: a [`PyTaskLaw`] (its integrators
/// continue from their state), or a Python callable `controller(k, t, theta, dtheta, wrench)`
/// returning the command (joint rates if `velocity`, else torques) called once per control step.
/// The reference parts (`X`, `V`, `dV`, `F`; `theta_d`, `dtheta_d` for the logged joint error)
/// have N rows. `environment(t, theta, dtheta) -> (6,)` is called at each control step and before
/// each integration sub-step. Returns a dict of logs.
#[pyfunction]
// `method`, `substeps`, `velocity`: through the named converters; defaults in the body.
#[pyo3(signature = (plant, controller, theta0, dtheta0, dt, g, X=None, V=None, dV=None, F=None, theta_d=None, dtheta_d=None, f_tip=None, environment=None, tau_limit=None, method=None, substeps=None, progress=None, velocity=None),
    text_signature = "(plant, controller, theta0, dtheta0, dt, g, X=None, V=None, dV=None, F=None, theta_d=None, dtheta_d=None, f_tip=None, environment=None, tau_limit=None, method=\"rk4\", substeps=1, progress=None, velocity=False)")]
#[allow(non_snake_case, clippy::too_many_arguments)]
fn simulate_control_loop<'py>(
    py: Python<'py>,
    plant: PyRef<'py, PyOpenChain>,
    controller: &Bound<'py, PyAny>,
    theta0: &Bound<'py, PyAny>,
    dtheta0: &Bound<'py, PyAny>,
    dt: f64,
    g: &Bound<'py, PyAny>,
    X: Option<&Bound<'py, PyAny>>,
    V: Option<&Bound<'py, PyAny>>,
    dV: Option<&Bound<'py, PyAny>>,
    F: Option<&Bound<'py, PyAny>>,
    theta_d: Option<&Bound<'py, PyAny>>,
    dtheta_d: Option<&Bound<'py, PyAny>>,
    f_tip: Option<&Bound<'py, PyAny>>,
    environment: Option<Bound<'py, PyAny>>,
    tau_limit: Option<&Bound<'py, PyAny>>,
    method: Option<&Bound<'py, PyAny>>,
    substeps: Option<&Bound<'py, PyAny>>,
    progress: Option<Bound<'py, PyAny>>,
    velocity: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let substeps = substeps.map_or(Ok(1), |o| count_usize(o, "substeps", 1))?;
    let velocity = velocity.map_or(Ok(false), |o| flag(o, "velocity"))?;
    let m = py_result(Integrator::parse(&text_or(method, "method", "rk4")?))?;
    let n = plant.inner.dof();
    let th0 = jvec(theta0, "theta0", n)?;
    let dth0 = jvec(dtheta0, "dtheta0", n)?;
    let mut steps: Option<usize> = None;
    let x = match X {
        Some(o) => {
            let a = array(o, "X")?;
            let s = a.shape();
            if s.len() != 3 || s[1] != 4 || s[2] != 4 {
                return Err(arg_error(
                    "X",
                    format!("expected (N, 4, 4) transforms, got {}", fmt_shape(&s)),
                ));
            }
            steps = Some(s[0]);
            Some(a.data()?.into_owned())
        }
        None => None,
    };
    let v = opt_rows(V, "V", 6, &mut steps)?;
    let dv = opt_rows(dV, "dV", 6, &mut steps)?;
    let f = opt_rows(F, "F", 6, &mut steps)?;
    let td = opt_rows(theta_d, "theta_d", n, &mut steps)?;
    let dtd = opt_rows(dtheta_d, "dtheta_d", n, &mut steps)?;
    let ft = opt_rows(f_tip, "f_tip", 6, &mut steps)?;
    let Some(steps) = steps else {
        return Err(arg_error(
            "reference",
            "give at least one of X, F or theta_d",
        ));
    };
    let lim = limits(tau_limit, n)?;
    let reference = TaskReference {
        steps,
        x: x.as_deref(),
        v: v.as_deref(),
        dv: dv.as_deref(),
        f: f.as_deref(),
        theta: td.as_deref(),
        dtheta: dtd.as_deref(),
    };
    let gv = vec3(g, "g")?;
    let mut cl = TaskLoop {
        plant: &plant.inner,
        g: gv,
        g_model: gv,
        tau_limit: lim.as_deref(),
        dt,
        substeps,
        method: m,
    };
    let cb = Callbacks::new(progress, environment);
    let log = if let Ok(law) = controller.cast::<PyTaskLaw>() {
        let mut law = law.borrow_mut();
        let PyTaskLaw {
            model,
            law: tl,
            g: g_model,
            label,
            state,
            ..
        } = &mut *law;
        cl.g_model = *g_model;
        let ctrl = TaskController {
            law: tl.clone(),
            model: &model.get().inner,
            g: *g_model,
        };
        let label = label.clone();
        cb.run(py, |prog, env| {
            let mut run = TaskRun::new(&ctrl, state);
            control::simulate_task_control(
                &cl,
                &mut run,
                &reference,
                &th0,
                &dth0,
                ft.as_deref(),
                env,
                prog,
            )
            .map_err(|e| renamed(e, tl, &label))
        })?
    } else {
        let command = controller.clone().unbind();
        let cbr = &cb;
        let mut run = CallbackController {
            velocity,
            command: |k: usize,
                      t: f64,
                      th: &[f64],
                      dth: &[f64],
                      w: Option<&Vector6<f64>>,
                      u: &mut [f64]| {
                call_controller(cbr, &command, n, (k, t), (th, dth), w, u)
            },
        };
        cb.run(py, |prog, env| {
            control::simulate_task_control(
                &cl,
                &mut run,
                &reference,
                &th0,
                &dth0,
                ft.as_deref(),
                env,
                prog,
            )
        })?
    };
    let d = log_dict(py, steps, n, log.theta, log.dtheta, log.tau)?;
    d.set_item(
        "error",
        new_array(py, log.error, &[steps, log.error_width])?,
    )?;
    if let Some(de) = log.derror {
        d.set_item("derror", new_array(py, de, &[steps, n])?)?;
    }
    if let Some(w) = log.wrench {
        d.set_item("wrench", new_array(py, w, &[steps, 6])?)?;
    }
    Ok(d)
}

/// P = I − Aᵀ (A Λ⁻¹ Aᵀ)⁻¹ A Λ⁻¹ (eq. 11.63) for the task-space mass matrix `Lam` (6, 6) and
/// the constraint rows `A` (k, 6) of hybrid motion-force control.
#[pyfunction]
#[allow(non_snake_case)]
fn hybrid_projection<'py>(
    py: Python<'py>,
    Lam: &Bound<'py, PyAny>,
    A: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let l = array(Lam, "Lam")?;
    let lam = Matrix6::from_row_slice(&l.exact(&[6, 6], "a (6, 6) matrix")?);
    let a = array(A, "A")?;
    let s = a.shape();
    if s.len() != 2 || s[1] != 6 {
        return Err(arg_error(
            "A",
            format!("expected (k, 6) rows, got {}", fmt_shape(&s)),
        ));
    }
    let (am, k) = py_result(TaskLaw::constraint_rows(&a.data()?))?;
    let p = py_result(control::task_space::projection(&lam, &am, k))?;
    let rows: Vec<f64> = (0..36).map(|i| p[(i / 6, i % 6)]).collect();
    Ok(new_array(py, rows, &[6, 6])?.into_any())
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTaskLaw>()?;
    m.add_function(wrap_pyfunction!(hybrid_projection, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_control_loop, m)?)?;
    Ok(())
}
