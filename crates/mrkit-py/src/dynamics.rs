//! Bindings of the core's `dynamics` domain (chapter 8): the dynamics methods of `OpenChain`,
//! the free functions behind the drop-in (`_mr_*`, operating on the reference's raw lists), and
//! the spatial-inertia functions behind `mrkit.inertia` (`inertia_*`).
//!
//! Every call runs on a thread-local `Workspace`, so single calls do not allocate scratch
//! space; batches over leading axes release the GIL and large ones run on rayon's threads
//! (the shared plumbing is in `batch.rs`).

use std::borrow::Cow;
use std::cell::RefCell;
use std::sync::Arc;

use mrkit::MrError;
use mrkit::dynamics::{self, Integrator, terms};
use mrkit::model::LinkInertias;
use mrkit::spatial::inertia;
use nalgebra::{Matrix3, Matrix4, Matrix6, Vector3, Vector6};
use numpy::{PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};

use crate::batch::{Arg, Arr, Input, batch_call, input, run_batch, with_ws};
use crate::chain::PyOpenChain;
use crate::convert::{
    ArrayArg, array, count_usize, fmt_shape, mat, new_array, new_filled, put, real, text, text_or,
};
use crate::errors::{arg_error, py_result, shape_error, to_py};
use crate::label_table;

pub(crate) fn gravity(g: Option<&Bound<'_, PyAny>>, name: &'static str) -> PyResult<Vector3<f64>> {
    match g {
        None => Ok(dynamics::GRAVITY),
        Some(obj) => {
            let a = array(obj, name)?;
            let d = a.exact(&[3], "a (3,) gravity vector")?;
            Ok(Vector3::new(d[0], d[1], d[2]))
        }
    }
}

#[inline]
fn wrench(s: &[f64]) -> Vector6<f64> {
    Vector6::from_column_slice(s)
}

label_table!(
    /// "(..., n) joint values".
    fn joint_what(n) => "(..., {n}) joint values"
);

const WRENCHES: &str = "(..., 6) wrenches";

/// A kinetic/potential energy output: one value per batch element.
fn energy_out<'py>(py: Python<'py>, arr: Arr<'py>) -> PyResult<Py<PyAny>> {
    if arr.ndim() == 1 && arr.len() == 1 {
        // one configuration: a float
        let v: f64 = arr.get_item(0)?.extract()?;
        return Ok(v.into_pyobject(py)?.into_any().unbind());
    }
    let shape = arr.shape();
    let s = &shape[..shape.len() - 1];
    Ok(arr.reshape(s.to_vec())?.into_any().unbind())
}

/// The arguments of a dynamics method: `(..., n)` joint arrays and `(..., 6)` wrenches.
pub(crate) struct Args {
    pub(crate) n: [usize; 1],
    pub(crate) what: Cow<'static, str>,
}

impl Args {
    pub(crate) fn new(n: usize) -> Self {
        Args {
            n: [n],
            what: joint_what(n),
        }
    }
    /// A `(..., n)` joint array.
    pub(crate) fn joints<'a, 'py>(
        &'a self,
        obj: &'a Bound<'py, PyAny>,
        name: &'static str,
    ) -> Arg<'a, 'py> {
        Arg::new(obj, name, &self.n, &self.what)
    }
    /// A `(..., 6)` wrench array.
    pub(crate) fn wrench<'a, 'py>(
        &'a self,
        obj: &'a Bound<'py, PyAny>,
        name: &'static str,
    ) -> Arg<'a, 'py> {
        Arg::new(obj, name, &[6], WRENCHES)
    }
}

impl PyOpenChain {
    /// The chain's mass properties and the argument helper for its joint count.
    pub(crate) fn li(&self) -> PyResult<(&LinkInertias, Args)> {
        let li = py_result(self.inner.require_inertias())?;
        Ok((li, Args::new(li.g_list.len())))
    }
}

#[pymethods]
impl PyOpenChain {
    /// Inverse dynamics by recursive Newton-Euler (book section 8.3.2).
    #[pyo3(signature = (theta, dtheta, ddtheta, g=None, f_tip=None))]
    fn rnea<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        dtheta: &Bound<'py, PyAny>,
        ddtheta: &Bound<'py, PyAny>,
        g: Option<&Bound<'py, PyAny>>,
        f_tip: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Arr<'py>> {
        let (li, a) = self.li()?;
        let gv = gravity(g, "g")?;
        let args = [
            a.joints(theta, "theta"),
            a.joints(dtheta, "dtheta"),
            a.joints(ddtheta, "ddtheta"),
        ];
        let ft = f_tip.map(|x| a.wrench(x, "f_tip"));
        batch_call(py, args, ft, &a.n, |ws, [t, d, dd], f, o| {
            dynamics::rnea(li, ws, t, d, dd, &gv, f.map(wrench).as_ref(), o)
        })
    }

    /// Alias of `rnea`.
    #[pyo3(signature = (theta, dtheta, ddtheta, g=None, f_tip=None))]
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        dtheta: &Bound<'py, PyAny>,
        ddtheta: &Bound<'py, PyAny>,
        g: Option<&Bound<'py, PyAny>>,
        f_tip: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Arr<'py>> {
        self.rnea(py, theta, dtheta, ddtheta, g, f_tip)
    }

    /// Mass matrix by the composite-rigid-body algorithm.
    fn mass_matrix<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let (li, a) = self.li()?;
        let n = a.n[0];
        batch_call(
            py,
            [a.joints(theta, "theta")],
            None,
            &[n, n],
            |ws, [t], _, o| dynamics::crba(li, ws, t, o),
        )
    }

    /// Forward dynamics by the articulated-body algorithm.
    #[pyo3(signature = (theta, dtheta, tau, g=None, f_tip=None))]
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        dtheta: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        g: Option<&Bound<'py, PyAny>>,
        f_tip: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Arr<'py>> {
        let (li, a) = self.li()?;
        let gv = gravity(g, "g")?;
        let args = [
            a.joints(theta, "theta"),
            a.joints(dtheta, "dtheta"),
            a.joints(tau, "tau"),
        ];
        let ft = f_tip.map(|x| a.wrench(x, "f_tip"));
        batch_call(py, args, ft, &a.n, |ws, [t, d, tau], f, o| {
            dynamics::aba(li, ws, t, d, tau, &gv, f.map(wrench).as_ref(), o)
                .map_err(|e| self.inner.name_joint(e))
        })
    }

    /// g(θ): gravity torques.
    #[pyo3(signature = (theta, g=None))]
    fn gravity_forces<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        g: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Arr<'py>> {
        let (li, a) = self.li()?;
        let gv = gravity(g, "g")?;
        batch_call(
            py,
            [a.joints(theta, "theta")],
            None,
            &a.n,
            |ws, [t], _, o| terms::gravity_forces(li, ws, t, &gv, o),
        )
    }

    /// c(θ, θ̇): Coriolis and centripetal torques.
    fn velocity_forces<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        dtheta: &Bound<'py, PyAny>,
    ) -> PyResult<Arr<'py>> {
        let (li, a) = self.li()?;
        let args = [a.joints(theta, "theta"), a.joints(dtheta, "dtheta")];
        batch_call(py, args, None, &a.n, |ws, [t, d], _, o| {
            terms::velocity_forces(li, ws, t, d, o)
        })
    }

    /// Jᵀ F_tip.
    fn end_effector_forces<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        f_tip: &Bound<'py, PyAny>,
    ) -> PyResult<Arr<'py>> {
        let (li, a) = self.li()?;
        let args = [a.joints(theta, "theta"), a.wrench(f_tip, "f_tip")];
        batch_call(py, args, None, &a.n, |ws, [t, f], _, o| {
            terms::end_effector_forces(li, ws, t, &wrench(f), o)
        })
    }

    /// C(θ, θ̇): the Coriolis matrix.
    fn coriolis_matrix<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        dtheta: &Bound<'py, PyAny>,
    ) -> PyResult<Arr<'py>> {
        let (li, a) = self.li()?;
        let n = a.n[0];
        let args = [a.joints(theta, "theta"), a.joints(dtheta, "dtheta")];
        batch_call(py, args, None, &[n, n], |ws, [t, d], _, o| {
            terms::coriolis_matrix(li, ws, t, d, o)
        })
    }

    /// Γ(θ): the Christoffel symbols, shape (..., n, n, n).
    fn christoffel<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let (li, a) = self.li()?;
        let n = a.n[0];
        batch_call(
            py,
            [a.joints(theta, "theta")],
            None,
            &[n, n, n],
            |ws, [t], _, o| terms::christoffel(li, ws, t, o),
        )
    }

    /// Kinetic energy ½ θ̇ᵀ M θ̇.
    fn kinetic_energy<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        dtheta: &Bound<'py, PyAny>,
    ) -> PyResult<Py<PyAny>> {
        let (li, a) = self.li()?;
        let args = [a.joints(theta, "theta"), a.joints(dtheta, "dtheta")];
        let arr = batch_call(py, args, None, &[1], |ws, [t, d], _, o| {
            o[0] = terms::kinetic_energy(li, ws, t, d)?;
            Ok(())
        })?;
        energy_out(py, arr)
    }

    /// Potential energy −Σ m_i gᵀ r_i.
    #[pyo3(signature = (theta, g=None))]
    fn potential_energy<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        g: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Py<PyAny>> {
        let (li, a) = self.li()?;
        let gv = gravity(g, "g")?;
        let arr = batch_call(
            py,
            [a.joints(theta, "theta")],
            None,
            &[1],
            |ws, [t], _, o| {
                o[0] = terms::potential_energy(li, ws, t, &gv)?;
                Ok(())
            },
        )?;
        energy_out(py, arr)
    }

    /// Λ(θ): the end-effector mass matrix (6, 6).
    fn task_mass_matrix<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Arr<'py>> {
        let (li, a) = self.li()?;
        batch_call(
            py,
            [a.joints(theta, "theta")],
            None,
            &[6, 6],
            |ws, [t], _, o| {
                o.copy_from_slice(&terms::task_mass_matrix(li, ws, t)?);
                Ok(())
            },
        )
    }

    /// Body Jacobian of the end-effector frame {n+1} of the mass-property frames (6, n).
    fn _tip_jacobian<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let (li, a) = self.li()?;
        let n = a.n[0];
        batch_call(
            py,
            [a.joints(theta, "theta")],
            None,
            &[6, n],
            |ws, [t], _, o| {
                let j = terms::tip_jacobian(li, ws, t)?;
                for r in 0..6 {
                    for c in 0..n {
                        o[r * n + c] = j[(r, c)];
                    }
                }
                Ok(())
            },
        )
    }

    /// Simulate under a torque history; returns (theta, dtheta), each (N + 1, n).
    // `method` and `substeps` are taken as Python objects for their named converters (defaults
    // "rk4" and 1, shown by the text signature).
    #[pyo3(signature = (theta0, dtheta0, tau, dt, method=None, substeps=None, g=None, f_tip=None),
        text_signature = "($self, theta0, dtheta0, tau, dt, method=\"rk4\", substeps=1, g=None, \
        f_tip=None)")]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        theta0: &Bound<'py, PyAny>,
        dtheta0: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        dt: &Bound<'py, PyAny>,
        method: Option<&Bound<'py, PyAny>>,
        substeps: Option<&Bound<'py, PyAny>>,
        g: Option<&Bound<'py, PyAny>>,
        f_tip: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<(Arr<'py>, Arr<'py>)> {
        let dt = real(dt, "dt")?;
        let substeps = substeps.map_or(Ok(1), |o| count_usize(o, "substeps", 1))?;
        let (li, _) = self.li()?;
        let m = py_result(Integrator::parse(&text_or(method, "method", "rk4")?))?;
        let gv = gravity(g, "g")?;
        simulate_impl(
            py, li, theta0, dtheta0, tau, f_tip, &gv, dt, substeps, m, false,
        )
    }
}

/// Shared by `OpenChain.simulate` and the drop-in's `ForwardDynamicsTrajectory`.
#[allow(clippy::too_many_arguments)]
fn simulate_impl<'py>(
    py: Python<'py>,
    li: &LinkInertias,
    theta0: &Bound<'py, PyAny>,
    dtheta0: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
    f_tip: Option<&Bound<'py, PyAny>>,
    g: &Vector3<f64>,
    dt: f64,
    substeps: usize,
    method: Integrator,
    drop_last: bool,
) -> PyResult<(Arr<'py>, Arr<'py>)> {
    let n = li.g_list.len();
    // The argument names of the caller: the drop-in's, or those of `OpenChain.simulate`.
    let [theta_arg, dtheta_arg, tau_arg, ftip_arg] = if drop_last {
        ["thetalist", "dthetalist", "taumat", "Ftipmat"]
    } else {
        ["theta0", "dtheta0", "tau", "f_tip"]
    };
    let t0 = array(theta0, theta_arg)?;
    let d0 = array(dtheta0, dtheta_arg)?;
    let t0d = t0.exact(&[n], &format!("({n},) joint values"))?;
    let d0d = d0.exact(&[n], &format!("({n},) joint values"))?;
    let ta = array(tau, tau_arg)?;
    let s = ta.shape();
    if s.len() != 2 || s[1] != n {
        return Err(arg_error(
            tau_arg,
            format!(
                "expected (N, {n}) joint torques, one row per time step, got {}",
                fmt_shape(&s)
            ),
        ));
    }
    let mut rows = s[0];
    let tad = ta.data()?;
    let ft = f_tip.map(|f| array(f, ftip_arg)).transpose()?;
    let ftd = match &ft {
        Some(a) => {
            let fs = a.shape();
            if fs != [rows, 6] {
                return Err(arg_error(
                    ftip_arg,
                    format!(
                        "expected ({rows}, 6) wrenches, one row per row of {tau_arg}, got {}",
                        fmt_shape(&fs)
                    ),
                ));
            }
            Some(a.data()?)
        }
        None => None,
    };
    if drop_last {
        rows = rows.saturating_sub(1);
    }
    let steps = rows;
    // Absurd work is refused before the logs are allocated (the drop-in calls the sub-step
    // count intRes).
    let substeps_arg = if drop_last { "intRes" } else { "substeps" };
    py_result(dynamics::integrate::check_work(
        steps,
        substeps,
        substeps_arg,
    ))?;
    let mut th = vec![0.0; (steps + 1) * n];
    let mut dth = vec![0.0; (steps + 1) * n];
    let taus = &tad[..steps * n];
    let fts = ftd.as_ref().map(|f| &f[..steps * 6]);
    let run = |th: &mut [f64], dth: &mut [f64]| {
        with_ws(|ws| {
            dynamics::simulate(
                li, ws, &t0d, &d0d, taus, fts, g, dt, substeps, method, th, dth,
            )
        })
    };
    py.detach(|| run(&mut th, &mut dth)).map_err(to_py)?;
    Ok((
        new_array(py, th, &[steps + 1, n])?,
        new_array(py, dth, &[steps + 1, n])?,
    ))
}

// ---------------------------------------------------------------------------------------------
// Drop-in backing: the reference's raw lists, converted on every call without heavyweight
// validation (no SE(3) projection, a cheap spatial-inertia check).

/// Read a list of k `R × C` matrices given as a (k, R, C) array or a sequence of (R, C) arrays.
fn mat_list<const R: usize, const C: usize>(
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
fn _mr_inverse_dynamics<'py>(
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
fn _mr_mass_matrix<'py>(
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
fn _mr_forward_dynamics<'py>(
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
fn _mr_forward_dynamics_trajectory<'py>(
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
fn _mr_euler_step<'py>(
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

// ---------------------------------------------------------------------------------------------
// Spatial inertia (mrkit.inertia).

fn vec3(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Vector3<f64>> {
    let a = array(obj, name)?;
    let d = a.exact(&[3], "a (3,) vector")?;
    Ok(Vector3::new(d[0], d[1], d[2]))
}

fn mat3(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Matrix3<f64>> {
    let a = array(obj, name)?;
    Ok(mat::<3, 3>(&a.exact(&[3, 3], "a (3, 3) matrix")?))
}

fn mat6(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Matrix6<f64>> {
    let a = array(obj, name)?;
    Ok(mat::<6, 6>(&a.exact(&[6, 6], "a (6, 6) spatial inertia")?))
}

fn out_mat<'py, const R: usize, const C: usize>(
    py: Python<'py>,
    m: &nalgebra::SMatrix<f64, R, C>,
) -> PyResult<Arr<'py>> {
    let mut v = vec![0.0; R * C];
    put(m, &mut v);
    new_array(py, v, &[R, C])
}

#[pyfunction]
fn inertia_spatial<'py>(
    py: Python<'py>,
    mass: f64,
    com: &Bound<'py, PyAny>,
    inertia: &Bound<'py, PyAny>,
) -> PyResult<Arr<'py>> {
    let g = py_result(inertia::spatial_inertia(
        mass,
        &vec3(com, "com")?,
        &mat3(inertia, "inertia")?,
    ))?;
    out_mat(py, &g)
}

#[pyfunction]
fn inertia_change_frame<'py>(
    py: Python<'py>,
    g: &Bound<'py, PyAny>,
    t_ba: &Bound<'py, PyAny>,
) -> PyResult<Arr<'py>> {
    let a = array(t_ba, "T_ba")?;
    let t: Matrix4<f64> = mat::<4, 4>(&a.exact(&[4, 4], "a (4, 4) transform")?);
    let d = mrkit::lie::se3::distance(&t);
    if d >= mrkit::tol::GROUP_MEMBERSHIP {
        return Err(to_py(MrError::NotInGroup {
            arg: "T_ba".into(),
            group: "SE(3)",
            distance: d,
        }));
    }
    out_mat(py, &inertia::change_frame(&mat6(g, "G")?, &t))
}

#[pyfunction]
fn inertia_combine<'py>(
    py: Python<'py>,
    gs: &Bound<'py, PyAny>,
    ts: &Bound<'py, PyAny>,
) -> PyResult<(Arr<'py>, Arr<'py>)> {
    let g = mat_list::<6, 6>(gs, "inertias")?;
    let t = mat_list::<4, 4>(ts, "frames")?;
    if g.len() != t.len() {
        return Err(arg_error(
            "frames",
            format!(
                "expected one frame per inertia ({}), got {}",
                g.len(),
                t.len()
            ),
        ));
    }
    let parts: Vec<_> = g.into_iter().zip(t).collect();
    let (gc, c) = py_result(inertia::combine(&parts))?;
    Ok((
        out_mat(py, &gc)?,
        new_array(py, c.as_slice().to_vec(), &[3])?,
    ))
}

#[pyfunction]
#[pyo3(signature = (g, name="G"))]
fn inertia_validate(g: &Bound<'_, PyAny>, name: &str) -> PyResult<()> {
    let a = array(g, "G")?;
    let s = a.shape();
    if s != [6, 6] {
        return Err(arg_error(
            name,
            format!("expected a (6, 6) spatial inertia, got {}", fmt_shape(&s)),
        ));
    }
    py_result(inertia::validate_named(&mat::<6, 6>(&a.data()?), name))
}

#[pyfunction]
fn inertia_check_rotational(i: &Bound<'_, PyAny>) -> PyResult<()> {
    py_result(inertia::check_rotational(&mat3(i, "inertia")?, "inertia"))
}

#[pyfunction]
fn inertia_decompose<'py>(
    py: Python<'py>,
    g: &Bound<'py, PyAny>,
) -> PyResult<(f64, Arr<'py>, Arr<'py>)> {
    let gm = mat6(g, "G")?;
    py_result(inertia::validate(&gm))?;
    let (m, c, i) = inertia::decompose(&gm);
    Ok((
        m,
        new_array(py, c.as_slice().to_vec(), &[3])?,
        out_mat(py, &i)?,
    ))
}

#[pyfunction]
fn inertia_principal_axes<'py>(
    py: Python<'py>,
    i: &Bound<'py, PyAny>,
) -> PyResult<(Arr<'py>, Arr<'py>)> {
    let (v, ax) = inertia::principal_axes(&mat3(i, "inertia")?);
    Ok((
        new_array(py, v.as_slice().to_vec(), &[3])?,
        out_mat(py, &ax)?,
    ))
}

/// A standard solid's rotational inertia about its centre of mass. `kind` names the solid;
/// `dims` holds its dimensions, `axis` its symmetry axis where it has one.
#[pyfunction]
fn inertia_solid<'py>(
    py: Python<'py>,
    kind: &Bound<'py, PyAny>,
    mass: f64,
    dims: &Bound<'py, PyAny>,
    axis: &Bound<'py, PyAny>,
) -> PyResult<Arr<'py>> {
    let kind = text(kind, "kind")?;
    let kind = kind.as_str();
    let dims_arg = array(dims, "dims")?;
    if dims_arg.dims().len() > 1 {
        return Err(shape_error(
            "dims",
            "a sequence of dimensions",
            fmt_shape(dims_arg.dims()),
        ));
    }
    let dims = dims_arg.data()?;
    let ax = vec3(axis, "axis")?;
    let need = |k: usize| -> PyResult<()> {
        if dims.len() != k {
            Err(arg_error(kind, format!("expected {k} dimensions")))
        } else {
            Ok(())
        }
    };
    let i = match kind {
        "point_mass" => py_result(inertia::point_mass(mass))?,
        "rod" => {
            need(1)?;
            py_result(inertia::rod(mass, dims[0], &ax))?
        }
        "ring" => {
            need(1)?;
            py_result(inertia::ring(mass, dims[0], &ax))?
        }
        "disc" => {
            need(1)?;
            py_result(inertia::disc(mass, dims[0], &ax))?
        }
        "cylinder" => {
            need(2)?;
            py_result(inertia::cylinder(mass, dims[0], dims[1], &ax))?
        }
        "box" => {
            need(3)?;
            py_result(inertia::cuboid(mass, dims[0], dims[1], dims[2]))?
        }
        "solid_sphere" => {
            need(1)?;
            py_result(inertia::solid_sphere(mass, dims[0]))?
        }
        "hollow_sphere" => {
            need(1)?;
            py_result(inertia::hollow_sphere(mass, dims[0]))?
        }
        other => {
            return Err(arg_error("kind", format!("unknown solid {other:?}")));
        }
    };
    out_mat(py, &i)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_mr_inverse_dynamics, m)?)?;
    m.add_function(wrap_pyfunction!(_mr_mass_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(_mr_forward_dynamics, m)?)?;
    m.add_function(wrap_pyfunction!(_mr_forward_dynamics_trajectory, m)?)?;
    m.add_function(wrap_pyfunction!(_mr_euler_step, m)?)?;
    m.add_function(wrap_pyfunction!(inertia_spatial, m)?)?;
    m.add_function(wrap_pyfunction!(inertia_change_frame, m)?)?;
    m.add_function(wrap_pyfunction!(inertia_combine, m)?)?;
    m.add_function(wrap_pyfunction!(inertia_validate, m)?)?;
    m.add_function(wrap_pyfunction!(inertia_check_rotational, m)?)?;
    m.add_function(wrap_pyfunction!(inertia_decompose, m)?)?;
    m.add_function(wrap_pyfunction!(inertia_principal_axes, m)?)?;
    m.add_function(wrap_pyfunction!(inertia_solid, m)?)?;
    Ok(())
}
