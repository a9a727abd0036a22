//! Bindings of the core's `dynamics` domain (chapter 8): the dynamics methods of `OpenChain` and
//! the spatial-inertia functions behind `mrkit.inertia` (`inertia_*`). The drop-in's chapter 8
//! is `mr_dynamics.rs`.
//!
//! Every call runs on a thread-local `Workspace`, so single calls do not allocate scratch
//! space; batches over leading axes release the GIL and large ones run on rayon's threads
//! (the shared plumbing is in `batch.rs`).

use std::borrow::Cow;

use mrkit::MrError;
use mrkit::dynamics::{self, Integrator, terms};
use mrkit::model::LinkInertias;
use mrkit::spatial::inertia;
use nalgebra::{Matrix3, Matrix4, Matrix6, Vector3, Vector6};
use numpy::{PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::batch::{Arg, Arr, batch_call, with_ws};
use crate::chain::PyOpenChain;
use crate::convert::{array, count_usize, fmt_shape, mat, new_array, put, real, text, text_or};
use crate::errors::{arg_error, py_result, shape_error, to_py};
use crate::label_table;
use crate::mr_dynamics::mat_list;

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
pub(crate) fn wrench(s: &[f64]) -> Vector6<f64> {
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
pub(crate) fn simulate_impl<'py>(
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
