//! The drop-in's chapter 8 (`mrkit.modern_robotics`: InverseDynamics, MassMatrix,
//! ForwardDynamics, ForwardDynamicsTrajectory, EulerStep and the functions built on them): the
//! reference's raw lists, converted on every call without heavyweight validation (no SE(3)
//! projection, a cheap spatial-inertia check).

use std::cell::RefCell;
use std::sync::Arc;

use mrkit::MrError;
use mrkit::dynamics::{self, Integrator};
use mrkit::model::LinkInertias;
use nalgebra::Vector3;
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};

use crate::batch::{Arr, Input, input, run_batch};
use crate::convert::{ArrayArg, array, count_usize, fmt_shape, mat, new_filled};
use crate::errors::{arg_error, py_result};

use crate::dynamics::*;

// ---------------------------------------------------------------------------------------------
// Drop-in backing: the reference's raw lists, converted on every call without heavyweight
// validation (no SE(3) projection, a cheap spatial-inertia check).

/// Read a list of k `R × C` matrices given as a (k, R, C) array or a sequence of (R, C) arrays.
pub(crate) fn mat_list<const R: usize, const C: usize>(
    obj: &Bound<'_, PyAny>,
    name: &'static str,
) -> PyResult<Vec<nalgebra::SMatrix<f64, R, C>>> {
    let what = format!("(k, {R}, {C}) matrices");
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let len = obj.len()?;
        let mut out = Vec::with_capacity(len);
        for (i, item) in obj.try_iter()?.enumerate() {
            let item = item?;
            let a = array(&item, name)?;
            if a.dims() != [R, C] {
                let e = a
                    .exact(&[R, C], &format!("a list of ({R}, {C}) matrices"))
                    .err()
                    .map(|e| e.value(obj.py()).to_string())
                    .unwrap_or_default();
                return Err(arg_error(&format!("{name}[{i}]"), e));
            }
            out.push(mat::<R, C>(&a.data()?));
        }
        return Ok(out);
    }
    let a = array(obj, name)?;
    a.batch_shape(&[R, C], &what)?;
    if a.shape().len() != 3 {
        return Err(arg_error(
            name,
            format!("expected {what}, got {}", fmt_shape(&a.shape())),
        ));
    }
    let d = a.data()?;
    Ok(d.chunks(R * C).map(mat::<R, C>).collect())
}

thread_local! {
    /// The last raw (Slist, Mlist, Glist) seen by the drop-in on this thread, bit for bit, and
    /// the mass properties built from it: drop-in callers pass the same robot on every call,
    /// and validating and preparing it (spatial-inertia checks, home frames, joint axes in the
    /// link frames) costs more than the dynamics itself. The key is the content, never the
    /// identity, of the arguments, so mutated lists are always seen.
    static RAW_CACHE: RefCell<Option<(Vec<u64>, Arc<LinkInertias>)>> = const { RefCell::new(None) };
}

fn raw_inertias(
    mlist: &Bound<'_, PyAny>,
    glist: &Bound<'_, PyAny>,
    slist: &Bound<'_, PyAny>,
) -> PyResult<Arc<LinkInertias>> {
    let s = crate::chain::screw_columns(slist, "Slist")?;
    let m = mat_list::<4, 4>(mlist, "Mlist")?;
    let g = mat_list::<6, 6>(glist, "Glist")?;
    let mut key = Vec::with_capacity(3 + 6 * s.len() + 16 * m.len() + 36 * g.len());
    key.extend([s.len() as u64, m.len() as u64, g.len() as u64]);
    for v in &s {
        key.extend(v.iter().map(|x| x.to_bits()));
    }
    for x in &m {
        key.extend(x.iter().map(|x| x.to_bits()));
    }
    for x in &g {
        key.extend(x.iter().map(|x| x.to_bits()));
    }
    let hit = RAW_CACHE.with(|c| {
        c.borrow()
            .as_ref()
            .filter(|(k, _)| *k == key)
            .map(|(_, li)| li.clone())
    });
    if let Some(li) = hit {
        return Ok(li);
    }
    let li = Arc::new(py_result(dynamics::link_inertias_from_raw(m, g, &s))?);
    RAW_CACHE.with(|c| *c.borrow_mut() = Some((key, li.clone())));
    Ok(li)
}

fn vec_arg<'a>(a: &'a ArrayArg<'_>, n: usize) -> PyResult<Input<'a>> {
    let batch = a.batch_shape_with(&[n], || format!("({n},) joint values (or (N, {n}) rows)"))?;
    Ok(Input {
        data: a.data()?,
        batch,
        width: n,
    })
}

/// InverseDynamics / InverseDynamicsTrajectory / GravityForces / ... on raw lists. `which`
/// selects the quantity: 0 full RNEA, 1 gravity, 2 velocity, 3 end-effector forces.
#[pyfunction]
#[pyo3(signature = (thetalist, dthetalist, ddthetalist, g, Ftip, Mlist, Glist, Slist))]
#[allow(non_snake_case, clippy::too_many_arguments)]
fn mr_inverse_dynamics<'py>(
    py: Python<'py>,
    thetalist: &Bound<'py, PyAny>,
    dthetalist: Option<&Bound<'py, PyAny>>,
    ddthetalist: Option<&Bound<'py, PyAny>>,
    g: Option<&Bound<'py, PyAny>>,
    Ftip: Option<&Bound<'py, PyAny>>,
    Mlist: &Bound<'py, PyAny>,
    Glist: &Bound<'py, PyAny>,
    Slist: &Bound<'py, PyAny>,
) -> PyResult<Arr<'py>> {
    let li_arc = raw_inertias(Mlist, Glist, Slist)?;
    let li: &LinkInertias = &li_arc;
    let n = li.g_list.len();
    let gv = match g {
        Some(_) => gravity(g, "g")?,
        None => Vector3::zeros(),
    };
    let t = array(thetalist, "thetalist")?;
    let dt = dthetalist.map(|x| array(x, "dthetalist")).transpose()?;
    let ddt = ddthetalist.map(|x| array(x, "ddthetalist")).transpose()?;
    let ft = Ftip.map(|x| array(x, "Ftip")).transpose()?;
    let mut ins = vec![vec_arg(&t, n)?];
    let zeros = vec![0.0; n];
    let (has_d, has_dd, has_f) = (dt.is_some(), ddt.is_some(), ft.is_some());
    if let Some(a) = &dt {
        ins.push(vec_arg(a, n)?);
    }
    if let Some(a) = &ddt {
        ins.push(vec_arg(a, n)?);
    }
    if let Some(a) = &ft {
        ins.push(input(a, &[6], "(6,) wrench (or (N, 6) rows)")?);
    }
    run_batch(py, &ins, &[n], |ws, v, o| {
        let mut k = 1;
        let d = if has_d {
            k += 1;
            v[k - 1]
        } else {
            &zeros[..]
        };
        let dd = if has_dd {
            k += 1;
            v[k - 1]
        } else {
            &zeros[..]
        };
        let f = if has_f { Some(wrench(v[k])) } else { None };
        dynamics::rnea(li, ws, v[0], d, dd, &gv, f.as_ref(), o)?;
        finite_dynamics(o)
    })
}

/// MassMatrix on raw lists.
#[pyfunction]
#[allow(non_snake_case)]
fn mr_mass_matrix<'py>(
    py: Python<'py>,
    thetalist: &Bound<'py, PyAny>,
    Mlist: &Bound<'py, PyAny>,
    Glist: &Bound<'py, PyAny>,
    Slist: &Bound<'py, PyAny>,
) -> PyResult<Arr<'py>> {
    let li_arc = raw_inertias(Mlist, Glist, Slist)?;
    let li: &LinkInertias = &li_arc;
    let n = li.g_list.len();
    let t = array(thetalist, "thetalist")?;
    let ins = [vec_arg(&t, n)?];
    run_batch(py, &ins, &[n, n], |ws, v, o| {
        dynamics::crba(li, ws, v[0], o)?;
        finite_dynamics(o)
    })
}

/// The drop-in's raw lists are not tested for SE(3) membership (as in the reference), so link
/// frames or screw axes of huge but finite magnitude (1e140), like joint values near 1e308,
/// overflow float64 in the products of the recursions: a non-finite result from the (finite,
/// checked) inputs is the error of a computation that cannot proceed (`RuntimeError`), never
/// returned silently.
pub(crate) fn finite_dynamics(o: &[f64]) -> mrkit::Result<()> {
    if o.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(MrError::numerical(
            "dynamics: the result overflows float64 (NaN or infinite values from finite inputs: \
             joint values, link frames (Mlist), inertias (Glist) or screw axes (Slist) far too \
             large)",
        ))
    }
}

/// ForwardDynamics on raw lists.
#[pyfunction]
#[allow(non_snake_case, clippy::too_many_arguments)]
fn mr_forward_dynamics<'py>(
    py: Python<'py>,
    thetalist: &Bound<'py, PyAny>,
    dthetalist: &Bound<'py, PyAny>,
    taulist: &Bound<'py, PyAny>,
    g: &Bound<'py, PyAny>,
    Ftip: &Bound<'py, PyAny>,
    Mlist: &Bound<'py, PyAny>,
    Glist: &Bound<'py, PyAny>,
    Slist: &Bound<'py, PyAny>,
) -> PyResult<Arr<'py>> {
    let li_arc = raw_inertias(Mlist, Glist, Slist)?;
    let li: &LinkInertias = &li_arc;
    let n = li.g_list.len();
    let gv = gravity(Some(g), "g")?;
    let (t, d, ta, f) = (
        array(thetalist, "thetalist")?,
        array(dthetalist, "dthetalist")?,
        array(taulist, "taulist")?,
        array(Ftip, "Ftip")?,
    );
    let ins = [
        vec_arg(&t, n)?,
        vec_arg(&d, n)?,
        vec_arg(&ta, n)?,
        input(&f, &[6], "(6,) wrench")?,
    ];
    run_batch(py, &ins, &[n], |ws, v, o| {
        dynamics::aba(li, ws, v[0], v[1], v[2], &gv, Some(&wrench(v[3])), o)
    })
}

/// ForwardDynamicsTrajectory on raw lists: explicit Euler with `intRes` sub-steps, the last
/// torque row unused (as in the reference); returns (thetamat, dthetamat), each (N, n).
#[pyfunction]
#[allow(non_snake_case, clippy::too_many_arguments)]
fn mr_forward_dynamics_trajectory<'py>(
    py: Python<'py>,
    thetalist: &Bound<'py, PyAny>,
    dthetalist: &Bound<'py, PyAny>,
    taumat: &Bound<'py, PyAny>,
    g: &Bound<'py, PyAny>,
    Ftipmat: &Bound<'py, PyAny>,
    Mlist: &Bound<'py, PyAny>,
    Glist: &Bound<'py, PyAny>,
    Slist: &Bound<'py, PyAny>,
    dt: f64,
    intRes: &Bound<'py, PyAny>,
) -> PyResult<(Arr<'py>, Arr<'py>)> {
    let int_res = count_usize(intRes, "intRes", 1)?;
    let li_arc = raw_inertias(Mlist, Glist, Slist)?;
    let li: &LinkInertias = &li_arc;
    let gv = gravity(Some(g), "g")?;
    simulate_impl(
        py,
        li,
        thetalist,
        dthetalist,
        taumat,
        Some(Ftipmat),
        &gv,
        dt,
        int_res,
        Integrator::Euler,
        true,
    )
}

/// EulerStep on raw vectors: (θ + dt θ̇, θ̇ + dt θ̈), each (n,).
#[pyfunction]
#[allow(non_snake_case)]
fn mr_euler_step<'py>(
    py: Python<'py>,
    thetalist: &Bound<'py, PyAny>,
    dthetalist: &Bound<'py, PyAny>,
    ddthetalist: &Bound<'py, PyAny>,
    dt: f64,
) -> PyResult<(Arr<'py>, Arr<'py>)> {
    let t = array(thetalist, "thetalist")?;
    let s = t.dims();
    if s.len() != 1 {
        return Err(arg_error(
            "thetalist",
            format!("expected (n,) joint values, got {}", fmt_shape(s)),
        ));
    }
    let n = s[0];
    let d = array(dthetalist, "dthetalist")?;
    let dd = array(ddthetalist, "ddthetalist")?;
    let what = format!("({n},) joint values");
    let (td, dv, ddv) = (t.data()?, d.exact(&[n], &what)?, dd.exact(&[n], &what)?);
    let a = new_filled(py, &[n], false, |o| {
        for i in 0..n {
            o[i] = td[i] + dt * dv[i];
        }
        Ok(())
    })?;
    let b = new_filled(py, &[n], false, |o| {
        for i in 0..n {
            o[i] = dv[i] + dt * ddv[i];
        }
        Ok(())
    })?;
    Ok((a, b))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(mr_inverse_dynamics, m)?)?;
    m.add_function(wrap_pyfunction!(mr_mass_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(mr_forward_dynamics, m)?)?;
    m.add_function(wrap_pyfunction!(mr_forward_dynamics_trajectory, m)?)?;
    m.add_function(wrap_pyfunction!(mr_euler_step, m)?)?;
    Ok(())
}
