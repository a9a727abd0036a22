//! The drop-in's chapter 11 (`mrkit.modern_robotics`: ComputedTorque, SimulateControl) on the
//! reference's raw lists.

use mrkit::control::{self, ClosedLoop, IntegralRule, JointController};
use mrkit::dynamics::{self, Integrator};
use mrkit::model::LinkInertias;
use nalgebra::{Matrix4, Matrix6, SMatrix};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};

use crate::chain::screw_columns;
use crate::convert::{array, count_usize, fmt_shape, mat, new_array, real};
use crate::errors::{arg_error, shape_error, to_py, value_error};

use crate::control::*;

fn mat_list<const R: usize, const C: usize>(
    obj: &Bound<'_, PyAny>,
    name: &'static str,
) -> PyResult<Vec<SMatrix<f64, R, C>>> {
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let mut out = Vec::with_capacity(obj.len()?);
        for (i, item) in obj.try_iter()?.enumerate() {
            let a = array(&item?, name)?;
            let s = a.shape();
            if s != [R, C] {
                return Err(shape_error(
                    &format!("{name}[{i}]"),
                    format!("a ({R}, {C}) matrix"),
                    fmt_shape(&s),
                ));
            }
            out.push(mat::<R, C>(&a.data()?));
        }
        return Ok(out);
    }
    let a = array(obj, name)?;
    let s = a.shape();
    if s.len() != 3 || s[1] != R || s[2] != C {
        return Err(arg_error(
            name,
            format!("expected (k, {R}, {C}) matrices, got {}", fmt_shape(&s)),
        ));
    }
    Ok(a.data()?.chunks(R * C).map(mat::<R, C>).collect())
}

fn raw_inertias(
    mlist: &Bound<'_, PyAny>,
    glist: &Bound<'_, PyAny>,
    slist: &[nalgebra::Vector6<f64>],
    mname: &'static str,
    gname: &'static str,
) -> PyResult<LinkInertias> {
    let m: Vec<Matrix4<f64>> = mat_list::<4, 4>(mlist, mname)?;
    let g: Vec<Matrix6<f64>> = mat_list::<6, 6>(glist, gname)?;
    dynamics::link_inertias_from_raw(m, g, slist).map_err(|e| {
        // the core names the lists "Mlist" / "Glist"; name the model's lists when they are wrong
        let msg = e.to_string();
        let msg = if mname != "Mlist" {
            msg.replacen("Mlist", mname, 1).replacen("Glist", gname, 1)
        } else {
            msg
        };
        value_error(msg)
    })
}

/// The drop-in's ComputedTorque: τ = M̃(θ)(Kp e + Ki (eint + e) + Kd ė) + RNEA(θ, θ̇, θ̈_d, g).
#[pyfunction]
#[pyo3(signature = (thetalist, dthetalist, eint, g, Mlist, Glist, Slist, thetalistd, dthetalistd, ddthetalistd, Kp, Ki, Kd))]
#[allow(non_snake_case, clippy::too_many_arguments)]
fn mr_computed_torque<'py>(
    py: Python<'py>,
    thetalist: &Bound<'py, PyAny>,
    dthetalist: &Bound<'py, PyAny>,
    eint: &Bound<'py, PyAny>,
    g: &Bound<'py, PyAny>,
    Mlist: &Bound<'py, PyAny>,
    Glist: &Bound<'py, PyAny>,
    Slist: &Bound<'py, PyAny>,
    thetalistd: &Bound<'py, PyAny>,
    dthetalistd: &Bound<'py, PyAny>,
    ddthetalistd: &Bound<'py, PyAny>,
    Kp: &Bound<'py, PyAny>,
    Ki: &Bound<'py, PyAny>,
    Kd: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let s = screw_columns(Slist, "Slist")?;
    let li = raw_inertias(Mlist, Glist, &s, "Mlist", "Glist")?;
    let n = s.len();
    let th = jvec(thetalist, "thetalist", n)?;
    let dth = jvec(dthetalist, "dthetalist", n)?;
    let mut ei = jvec(eint, "eint", n)?;
    let td = jvec(thetalistd, "thetalistd", n)?;
    let dtd = jvec(dthetalistd, "dthetalistd", n)?;
    let ddtd = jvec(ddthetalistd, "ddthetalistd", n)?;
    let gv = vec3(g, "g")?;
    let k = gains(Kp, Ki, Kd, n)?;
    // the reference's integral term is Ki (eint + e)
    for i in 0..n {
        ei[i] += td[i] - th[i];
    }
    let mut tau = vec![0.0; n];
    WS.with(|w| {
        let ws = &mut w.borrow_mut().0;
        control::computed_torque(&li, ws, &th, &dth, &ei, &gv, &td, &dtd, &ddtd, &k, &mut tau)?;
        crate::mr_dynamics::finite_dynamics(&tau)
    })
    .map_err(to_py)?;
    Ok(PyArray1::from_vec(py, tau))
}

/// A Ftipmat argument: N × 6 rows, or the scalar 0 the reference's docstring allows for "no
/// tip forces".
fn ftip_rows(obj: &Bound<'_, PyAny>, steps: usize) -> PyResult<Option<Vec<f64>>> {
    let a = array(obj, "Ftipmat")?;
    let s = a.shape();
    if s.is_empty() {
        let d = a.data()?;
        if d[0] == 0.0 {
            return Ok(None);
        }
        return Err(arg_error(
            "Ftipmat",
            "expected (N, 6) tip wrenches (or 0 for none), got a non-zero scalar",
        ));
    }
    let (r, d) = rows(obj, "Ftipmat", 6)?;
    same_rows("Ftipmat", r, steps, "thetamatd")?;
    Ok(Some(d))
}

/// The drop-in's SimulateControl: returns (taumat, thetamat), each (N, n), without plotting.
#[pyfunction]
#[pyo3(signature = (thetalist, dthetalist, g, Ftipmat, Mlist, Glist, Slist, thetamatd, dthetamatd, ddthetamatd, gtilde, Mtildelist, Gtildelist, Kp, Ki, Kd, dt, intRes))]
#[allow(non_snake_case, clippy::too_many_arguments)]
fn mr_simulate_control<'py>(
    py: Python<'py>,
    thetalist: &Bound<'py, PyAny>,
    dthetalist: &Bound<'py, PyAny>,
    g: &Bound<'py, PyAny>,
    Ftipmat: &Bound<'py, PyAny>,
    Mlist: &Bound<'py, PyAny>,
    Glist: &Bound<'py, PyAny>,
    Slist: &Bound<'py, PyAny>,
    thetamatd: &Bound<'py, PyAny>,
    dthetamatd: &Bound<'py, PyAny>,
    ddthetamatd: &Bound<'py, PyAny>,
    gtilde: &Bound<'py, PyAny>,
    Mtildelist: &Bound<'py, PyAny>,
    Gtildelist: &Bound<'py, PyAny>,
    Kp: &Bound<'py, PyAny>,
    Ki: &Bound<'py, PyAny>,
    Kd: &Bound<'py, PyAny>,
    dt: &Bound<'py, PyAny>,
    intRes: &Bound<'py, PyAny>,
) -> PyResult<(crate::batch::Arr<'py>, crate::batch::Arr<'py>)> {
    let dt = real(dt, "dt")?;
    let int_res = count_usize(intRes, "intRes", 1)?;
    let s = screw_columns(Slist, "Slist")?;
    let n = s.len();
    let plant = raw_inertias(Mlist, Glist, &s, "Mlist", "Glist")?;
    let model = raw_inertias(Mtildelist, Gtildelist, &s, "Mtildelist", "Gtildelist")?;
    let th0 = jvec(thetalist, "thetalist", n)?;
    let dth0 = jvec(dthetalist, "dthetalist", n)?;
    let (steps, [td, dtd, ddtd]) = same_length_rows(
        [
            (thetamatd, "thetamatd"),
            (dthetamatd, "dthetamatd"),
            (ddthetamatd, "ddthetamatd"),
        ],
        n,
    )?;
    let ft = ftip_rows(Ftipmat, steps)?;
    let k = gains(Kp, Ki, Kd, n)?;
    let cl = ClosedLoop {
        plant: &plant,
        g: vec3(g, "g")?,
        model: &model,
        g_model: vec3(gtilde, "gtilde")?,
        controller: JointController::ComputedTorque,
        gains: &k,
        tau_limit: None,
        dt,
        substeps: int_res,
        method: Integrator::Euler,
        integral: IntegralRule::Reference,
    };
    let log = run_joint_loop(
        py,
        Callbacks::new(None, None),
        &cl,
        [&th0, &dth0],
        [&td, &dtd, &ddtd],
        ft.as_deref(),
    )?;
    let theta = log.theta[n..].to_vec();
    Ok((
        new_array(py, log.tau, &[steps, n])?,
        new_array(py, theta, &[steps, n])?,
    ))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(mr_computed_torque, m)?)?;
    m.add_function(wrap_pyfunction!(mr_simulate_control, m)?)?;
    Ok(())
}
