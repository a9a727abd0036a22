//! The `OpenChain` Python class (`mrkit._core.OpenChain`, subclassed by `mrkit.OpenChain`).
//!
//! The pyclass wraps the core [`mrkit::model::OpenChain`] in `inner`. Methods live in several
//! `#[pymethods]` blocks (PyO3's `multiple-pymethods`), one per domain file: construction and
//! kinematics here and in `kinematics.rs`, dynamics in `dynamics.rs`, and so on.

use std::sync::OnceLock;

use mrkit::kinematics::ik_closed_form::ClosedFormIk;
use mrkit::model::{JointType, OpenChain};
use nalgebra::{Matrix4, Matrix6, Vector6};
use numpy::PyArrayDyn;
use pyo3::prelude::*;

use crate::convert::{array, fmt_shape, mat, new_array, put};
use crate::errors::{py_result, value_error};

#[pyclass(name = "OpenChain", module = "mrkit._core", subclass, frozen)]
pub struct PyOpenChain {
    pub inner: OpenChain,
    /// The closed-form IK solver detected from the screw axes (`ik_closed_form.rs`), found on
    /// first use: the class is frozen, so the chain never changes under it.
    closed_form: OnceLock<Result<ClosedFormIk, String>>,
}

impl PyOpenChain {
    pub fn new(inner: OpenChain) -> Self {
        PyOpenChain {
            inner,
            closed_form: OnceLock::new(),
        }
    }

    /// The closed form the chain admits (its redundant joint chosen by the detection), or why
    /// it admits none.
    pub fn closed_form(&self) -> &Result<ClosedFormIk, String> {
        self.closed_form
            .get_or_init(|| ClosedFormIk::detect(&self.inner))
    }
}

/// Read a (6, n) screw list with the axes as columns.
pub fn screw_columns(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Vec<Vector6<f64>>> {
    let a = array(obj, name)?;
    let s = a.shape();
    if s.len() != 2 || s[0] != 6 {
        let hint = if s.len() == 2 && s[1] == 6 {
            format!(" (the axes look like rows: pass {name}.T)")
        } else {
            String::new()
        };
        return Err(value_error(format!(
            "{name}: expected (6, n) with screw axes as columns, got {}{hint}",
            crate::convert::fmt_shape(&s)
        )));
    }
    let d = a.data()?;
    let n = s[1];
    Ok((0..n)
        .map(|j| Vector6::from_fn(|i, _| d[i * n + j]))
        .collect())
}

/// Read a (4, 4) transform.
pub fn transform(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Matrix4<f64>> {
    let a = array(obj, name)?;
    Ok(mat::<4, 4>(&a.exact(&[4, 4], "a (4, 4) transform")?))
}

/// Read a list of (4, 4) transforms given as an (k, 4, 4) array.
pub fn transforms(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Vec<Matrix4<f64>>> {
    let a = array(obj, name)?;
    a.batch_shape(&[4, 4], "(k, 4, 4) transforms")?;
    let d = a.data()?;
    Ok(d.chunks(16).map(mat::<4, 4>).collect())
}

/// Read a list of (6, 6) matrices given as an (k, 6, 6) array.
pub fn matrices6(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Vec<Matrix6<f64>>> {
    let a = array(obj, name)?;
    a.batch_shape(&[6, 6], "(k, 6, 6) spatial inertias")?;
    let d = a.data()?;
    Ok(d.chunks(36).map(mat::<6, 6>).collect())
}

/// Read an array that may hold ±inf (limits): its shape and row-major data. NaN is rejected.
fn read_allow_inf(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<(Vec<usize>, Vec<f64>)> {
    let a = crate::convert::array(obj, name)?;
    let data = a.data_raw()?.into_owned();
    if data.iter().any(|x| x.is_nan()) {
        return Err(value_error(format!("{name}: contains NaN entries")));
    }
    Ok((a.shape(), data))
}

/// Read an optional (n,) vector of per-joint values.
fn per_joint(
    obj: Option<&Bound<'_, PyAny>>,
    name: &'static str,
    n: usize,
) -> PyResult<Option<Vec<f64>>> {
    let Some(o) = obj else { return Ok(None) };
    // Limits may be infinite: read without the finiteness check, reject NaN only.
    let (shape, v) = read_allow_inf(o, name)?;
    if shape != [n] {
        return Err(value_error(format!(
            "{name}: expected ({n},) values, one per joint, got {}",
            fmt_shape(&shape)
        )));
    }
    Ok(Some(v))
}

fn kind_name(k: JointType) -> &'static str {
    match k {
        JointType::Revolute => "revolute",
        JointType::Prismatic => "prismatic",
    }
}

impl PyOpenChain {
    /// The joint-vector length check shared by the kinematics bindings.
    pub fn n(&self) -> usize {
        self.inner.dof()
    }
}

#[allow(clippy::too_many_arguments)]
#[allow(non_snake_case)]
fn build(
    M: &Bound<'_, PyAny>,
    screws: &Bound<'_, PyAny>,
    Mlist: Option<&Bound<'_, PyAny>>,
    Glist: Option<&Bound<'_, PyAny>>,
    body: bool,
    joint_limits: Option<&Bound<'_, PyAny>>,
    joint_names: Option<Vec<String>>,
    link_names: Option<Vec<String>>,
    velocity_limits: Option<&Bound<'_, PyAny>>,
    effort_limits: Option<&Bound<'_, PyAny>>,
    allow_pitch: bool,
) -> PyResult<OpenChain> {
    let m = transform(M, "M")?;
    let mut chain = if body {
        py_result(OpenChain::from_body(
            m,
            screw_columns(screws, "Blist")?,
            allow_pitch,
        ))?
    } else {
        py_result(OpenChain::from_space(
            m,
            screw_columns(screws, "Slist")?,
            allow_pitch,
        ))?
    };
    let n = chain.dof();
    match (Mlist, Glist) {
        (Some(ml), Some(gl)) => {
            chain =
                py_result(chain.with_inertias(transforms(ml, "Mlist")?, matrices6(gl, "Glist")?))?;
        }
        (None, None) => {}
        _ => {
            return Err(value_error(
                "Mlist and Glist: give both (link frames and spatial inertias) or neither",
            ));
        }
    }
    if let Some(lim) = joint_limits {
        let (shape, d) = read_allow_inf(lim, "joint_limits")?;
        if shape != [n, 2] {
            return Err(value_error(format!(
                "joint_limits: expected ({n}, 2) rows [lower, upper], one per joint, got {}",
                fmt_shape(&shape)
            )));
        }
        let lower: Vec<f64> = (0..n).map(|i| d[2 * i]).collect();
        let upper: Vec<f64> = (0..n).map(|i| d[2 * i + 1]).collect();
        chain = chain
            .with_position_limits(&lower, &upper)
            .map_err(|e| value_error(e.to_string().replacen("limits", "joint_limits", 1)))?;
    }
    let vel = per_joint(velocity_limits, "velocity_limits", n)?;
    let eff = per_joint(effort_limits, "effort_limits", n)?;
    if joint_names.is_some() || vel.is_some() || eff.is_some() {
        let mut joints = chain.joints().to_vec();
        if let Some(names) = joint_names {
            if names.len() != n {
                return Err(value_error(format!(
                    "joint_names: expected {n} names, one per joint, got {}",
                    names.len()
                )));
            }
            for (j, nm) in joints.iter_mut().zip(names) {
                j.name = nm;
            }
        }
        for (name, vals, is_vel) in [
            ("velocity_limits", vel, true),
            ("effort_limits", eff, false),
        ] {
            if let Some(v) = vals {
                for (j, x) in joints.iter_mut().zip(v) {
                    if !(x > 0.0) {
                        return Err(value_error(format!(
                            "{name}: expected positive limits, got {x}"
                        )));
                    }
                    if is_vel {
                        j.velocity_limit = x
                    } else {
                        j.effort_limit = x
                    }
                }
            }
        }
        chain = py_result(chain.with_joints(joints))?;
    }
    if let Some(names) = link_names {
        chain = py_result(chain.with_link_names(names))?;
    }
    Ok(chain)
}

/// The physically impossible inertias of a chain (see `mrkit::spatial::inertia::
/// check_computable`): with `strict` a ValueError naming the first one, otherwise one
/// `mrkit.PhysicallyImpossibleInertiaWarning` per model naming every such link.
pub(crate) fn check_inertias(py: Python<'_>, chain: &OpenChain, strict: bool) -> PyResult<()> {
    let Some(li) = chain.inertias() else {
        return Ok(());
    };
    if li.impossible.is_empty() {
        return Ok(());
    }
    let names = chain.link_names();
    let describe = |(i, reason): &(usize, String)| {
        let link = names.get(i + 1).map(String::as_str).unwrap_or("?");
        format!("Glist[{i}] (link '{link}'): {reason}")
    };
    if strict {
        return Err(value_error(describe(&li.impossible[0])));
    }
    let all: Vec<String> = li.impossible.iter().map(describe).collect();
    let cls = py
        .import("mrkit.inertia")?
        .getattr("PhysicallyImpossibleInertiaWarning")?;
    let msg = std::ffi::CString::new(format!(
        "physically impossible spatial inertia (no rigid body has it; dynamics computes with it \
         as given, strict=True refuses it): {}",
        all.join("; ")
    ))
    .unwrap_or_default();
    PyErr::warn(py, &cls, &msg, 1)
}

fn mat_to_py<'py, const R: usize, const C: usize>(
    py: Python<'py>,
    m: &nalgebra::SMatrix<f64, R, C>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let mut v = vec![0.0; R * C];
    put(m, &mut v);
    new_array(py, v, &[R, C])
}

fn columns_to_py<'py>(
    py: Python<'py>,
    cols: &[Vector6<f64>],
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let n = cols.len();
    let mut v = vec![0.0; 6 * n];
    for (j, c) in cols.iter().enumerate() {
        for i in 0..6 {
            v[i * n + j] = c[i];
        }
    }
    new_array(py, v, &[6, n])
}

#[pymethods]
impl PyOpenChain {
    /// A chain from its home configuration and screw axes (space frame, or body frame when
    /// ``body=True``), optionally with the reference's Mlist/Glist, joint limits and names.
    #[new]
    #[pyo3(signature = (M, Slist, Mlist=None, Glist=None, *, body=false, joint_limits=None,
        joint_names=None, link_names=None, velocity_limits=None, effort_limits=None,
        allow_pitch=false, strict=false))]
    #[allow(non_snake_case, clippy::too_many_arguments)]
    fn py_new(
        py: Python<'_>,
        M: &Bound<'_, PyAny>,
        Slist: &Bound<'_, PyAny>,
        Mlist: Option<&Bound<'_, PyAny>>,
        Glist: Option<&Bound<'_, PyAny>>,
        body: bool,
        joint_limits: Option<&Bound<'_, PyAny>>,
        joint_names: Option<Vec<String>>,
        link_names: Option<Vec<String>>,
        velocity_limits: Option<&Bound<'_, PyAny>>,
        effort_limits: Option<&Bound<'_, PyAny>>,
        allow_pitch: bool,
        strict: bool,
    ) -> PyResult<Self> {
        let inner = build(
            M,
            Slist,
            Mlist,
            Glist,
            body,
            joint_limits,
            joint_names,
            link_names,
            velocity_limits,
            effort_limits,
            allow_pitch,
        )?;
        check_inertias(py, &inner, strict)?;
        Ok(PyOpenChain::new(inner))
    }

    /// Build from the reference's lists: M (4, 4), Slist (6, n) space screw axes as columns,
    /// optionally Mlist (n+1, 4, 4) and Glist (n, 6, 6).
    #[staticmethod]
    #[pyo3(signature = (M, Slist, Mlist=None, Glist=None))]
    #[allow(non_snake_case)]
    fn _from_mr(
        py: Python<'_>,
        M: &Bound<'_, PyAny>,
        Slist: &Bound<'_, PyAny>,
        Mlist: Option<&Bound<'_, PyAny>>,
        Glist: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let inner = build(
            M, Slist, Mlist, Glist, false, None, None, None, None, None, false,
        )?;
        check_inertias(py, &inner, false)?;
        Ok(PyOpenChain::new(inner))
    }

    /// Number of joints.
    #[getter]
    fn dof(&self) -> usize {
        self.inner.dof()
    }

    /// Home configuration M of the end-effector frame, (4, 4).
    #[getter(M)]
    fn home<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        mat_to_py(py, self.inner.home())
    }

    /// Space-frame screw axes as columns, (6, n).
    #[getter(Slist)]
    fn slist<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        columns_to_py(py, self.inner.screws_space())
    }

    /// Body-frame screw axes as columns, (6, n).
    #[getter(Blist)]
    fn blist<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        columns_to_py(py, self.inner.screws_body())
    }

    /// "revolute" or "prismatic" for each joint.
    #[getter]
    fn joint_types(&self) -> Vec<&'static str> {
        self.inner
            .joints()
            .iter()
            .map(|j| kind_name(j.kind))
            .collect()
    }

    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.inner.joints().iter().map(|j| j.name.clone()).collect()
    }

    #[getter]
    fn link_names(&self) -> Vec<String> {
        self.inner.link_names().to_vec()
    }

    /// Position limits, (n, 2) rows [lower, upper] (±inf where absent).
    #[getter]
    fn joint_limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let v = self
            .inner
            .joints()
            .iter()
            .flat_map(|j| [j.lower, j.upper])
            .collect();
        new_array(py, v, &[self.inner.dof(), 2])
    }

    #[getter]
    fn velocity_limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let v = self
            .inner
            .joints()
            .iter()
            .map(|j| j.velocity_limit)
            .collect();
        new_array(py, v, &[self.inner.dof()])
    }

    #[getter]
    fn effort_limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let v = self.inner.joints().iter().map(|j| j.effort_limit).collect();
        new_array(py, v, &[self.inner.dof()])
    }

    /// Whether the chain has mass properties (Mlist and Glist) for dynamics.
    #[getter]
    fn has_dynamics(&self) -> bool {
        self.inner.inertias().is_some()
    }

    /// The link frames M_{i-1,i}, (n+1, 4, 4), or None.
    #[getter(Mlist)]
    fn mlist<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArrayDyn<f64>>>> {
        let Some(li) = self.inner.inertias() else {
            return Ok(None);
        };
        let mut v = vec![0.0; 16 * li.m_list.len()];
        for (k, m) in li.m_list.iter().enumerate() {
            put(m, &mut v[16 * k..16 * (k + 1)]);
        }
        Ok(Some(new_array(py, v, &[li.m_list.len(), 4, 4])?))
    }

    /// The spatial inertias G_i, (n, 6, 6), or None.
    #[getter(Glist)]
    fn glist<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArrayDyn<f64>>>> {
        let Some(li) = self.inner.inertias() else {
            return Ok(None);
        };
        let mut v = vec![0.0; 36 * li.g_list.len()];
        for (k, g) in li.g_list.iter().enumerate() {
            put(g, &mut v[36 * k..36 * (k + 1)]);
        }
        Ok(Some(new_array(py, v, &[li.g_list.len(), 6, 6])?))
    }

    fn __repr__(&self) -> String {
        let types: String = self
            .inner
            .joints()
            .iter()
            .map(|j| {
                if j.kind == JointType::Revolute {
                    'R'
                } else {
                    'P'
                }
            })
            .collect();
        format!(
            "OpenChain(dof={}, joints='{}', has_dynamics={})",
            self.inner.dof(),
            types,
            if self.inner.inertias().is_some() {
                "True"
            } else {
                "False"
            }
        )
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyOpenChain>()?;
    Ok(())
}
