//! URDF import and export (`mrkit._core.urdf_to_mr`, `mr_to_urdf`, and the `OpenChain`
//! constructors behind `OpenChain.from_urdf` / `chain.to_urdf()`). Glue only: the parser and the
//! writer are in `mrkit::model::urdf`.

use mrkit::model::urdf::{UrdfChain, UrdfNames, parse_urdf, write_urdf};
use mrkit::model::{Joint, JointType, OpenChain};
use nalgebra::{Matrix4, Matrix6, Vector6};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use crate::chain::{PyOpenChain, check_inertias, matrices6, screw_columns, transform, transforms};
use crate::convert::{new_array, put, text, text_or, type_name};
use crate::errors::{arg_type_error, py_result, value_error};

fn mat4_array<'py>(py: Python<'py>, ms: &[Matrix4<f64>]) -> PyResult<Bound<'py, PyAny>> {
    let mut d = vec![0.0; 16 * ms.len()];
    for (m, o) in ms.iter().zip(d.chunks_mut(16)) {
        put(m, o);
    }
    Ok(new_array(py, d, &[ms.len(), 4, 4])?.into_any())
}

fn mat6_array<'py>(py: Python<'py>, ms: &[Matrix6<f64>]) -> PyResult<Bound<'py, PyAny>> {
    let mut d = vec![0.0; 36 * ms.len()];
    for (m, o) in ms.iter().zip(d.chunks_mut(36)) {
        put(m, o);
    }
    Ok(new_array(py, d, &[ms.len(), 6, 6])?.into_any())
}

fn screws_array<'py>(py: Python<'py>, s: &[Vector6<f64>]) -> PyResult<Bound<'py, PyAny>> {
    let n = s.len();
    let mut d = vec![0.0; 6 * n];
    for (j, sj) in s.iter().enumerate() {
        for i in 0..6 {
            d[i * n + j] = sj[i];
        }
    }
    Ok(new_array(py, d, &[6, n])?.into_any())
}

fn vec_array<'py>(py: Python<'py>, v: Vec<f64>) -> PyResult<Bound<'py, PyAny>> {
    let n = v.len();
    Ok(new_array(py, v, &[n])?.into_any())
}

fn chain_dict<'py>(py: Python<'py>, c: &UrdfChain) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let mut m = vec![0.0; 16];
    put(&c.m, &mut m);
    d.set_item("M", new_array(py, m, &[4, 4])?)?;
    d.set_item("Slist", screws_array(py, &c.slist)?)?;
    d.set_item("Mlist", mat4_array(py, &c.mlist)?)?;
    d.set_item("Glist", mat6_array(py, &c.glist)?)?;
    d.set_item(
        "joint_names",
        c.joints.iter().map(|j| j.name.clone()).collect::<Vec<_>>(),
    )?;
    d.set_item(
        "joint_types",
        c.kinds.iter().map(|k| k.as_str()).collect::<Vec<_>>(),
    )?;
    d.set_item(
        "lower",
        vec_array(py, c.joints.iter().map(|j| j.lower).collect())?,
    )?;
    d.set_item(
        "upper",
        vec_array(py, c.joints.iter().map(|j| j.upper).collect())?,
    )?;
    d.set_item(
        "velocity",
        vec_array(py, c.joints.iter().map(|j| j.velocity_limit).collect())?,
    )?;
    d.set_item(
        "effort",
        vec_array(py, c.joints.iter().map(|j| j.effort_limit).collect())?,
    )?;
    d.set_item("link_names", c.link_names.clone())?;
    d.set_item("body_links", c.body_links.clone())?;
    d.set_item("base_link", c.base_link.clone())?;
    d.set_item("tip_link", c.tip_link.clone())?;
    d.set_item("robot_name", c.robot_name.clone())?;
    // Mimic joints: chain joint i moves as multiplier[i] * q[coordinate[i]] + offset[i].
    d.set_item("coupled", c.is_coupled())?;
    let co = &c.coordinates;
    d.set_item(
        "coordinate_names",
        co.iter().map(|j| j.name.clone()).collect::<Vec<_>>(),
    )?;
    d.set_item(
        "coordinate_types",
        c.coordinate_kinds
            .iter()
            .map(|k| k.as_str())
            .collect::<Vec<_>>(),
    )?;
    for (key, vals) in [
        ("coordinate_lower", co.iter().map(|j| j.lower).collect()),
        ("coordinate_upper", co.iter().map(|j| j.upper).collect()),
        (
            "coordinate_velocity",
            co.iter().map(|j| j.velocity_limit).collect(),
        ),
        (
            "coordinate_effort",
            co.iter().map(|j| j.effort_limit).collect(),
        ),
        (
            "mimic_multiplier",
            c.coupling.iter().map(|m| m.multiplier).collect(),
        ),
        (
            "mimic_offset",
            c.coupling.iter().map(|m| m.offset).collect(),
        ),
    ] {
        d.set_item(key, vec_array(py, vals)?)?;
    }
    d.set_item(
        "mimic_coordinate",
        c.coupling.iter().map(|m| m.coordinate).collect::<Vec<_>>(),
    )?;
    Ok(d)
}

/// Parse a URDF document and extract the chain from `base_link` to `tip_link`.
#[pyfunction]
#[pyo3(signature = (xml, base_link=None, tip_link=None))]
fn urdf_to_mr<'py>(
    py: Python<'py>,
    xml: &str,
    base_link: Option<&str>,
    tip_link: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    let c = py_result(parse_urdf(xml, base_link, tip_link))?;
    chain_dict(py, &c)
}

/// A per-joint vector argument that may hold ±inf (limits): length n, no NaN.
fn limit_vec(v: Option<Vec<f64>>, n: usize, name: &str, default: f64) -> PyResult<Vec<f64>> {
    match v {
        None => Ok(vec![default; n]),
        Some(v) => {
            if v.len() != n {
                return Err(value_error(format!(
                    "{name}: expected ({n},) values, one per joint, got ({},)",
                    v.len()
                )));
            }
            if v.iter().any(|x| x.is_nan()) {
                return Err(value_error(format!("{name}: contains NaN")));
            }
            Ok(v)
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn joints_from(
    chain: &OpenChain,
    joint_names: Option<Vec<String>>,
    lower: Option<Vec<f64>>,
    upper: Option<Vec<f64>>,
    velocity: Option<Vec<f64>>,
    effort: Option<Vec<f64>>,
) -> PyResult<Vec<Joint>> {
    let n = chain.dof();
    let names = match joint_names {
        Some(v) if v.len() != n => {
            return Err(value_error(format!(
                "joint_names: expected {n} names, got {}",
                v.len()
            )));
        }
        Some(v) => v,
        None => chain.joints().iter().map(|j| j.name.clone()).collect(),
    };
    let lower = limit_vec(lower, n, "lower", f64::NEG_INFINITY)?;
    let upper = limit_vec(upper, n, "upper", f64::INFINITY)?;
    let velocity = limit_vec(velocity, n, "velocity", f64::INFINITY)?;
    let effort = limit_vec(effort, n, "effort", f64::INFINITY)?;
    Ok((0..n)
        .map(|i| {
            let kind: JointType = chain.joints()[i].kind;
            let mut j = Joint::new(names[i].clone(), kind);
            j.lower = lower[i];
            j.upper = upper[i];
            j.velocity_limit = velocity[i];
            j.effort_limit = effort[i];
            j
        })
        .collect())
}

#[allow(non_snake_case)]
fn chain_from_mr(
    M: &Bound<'_, PyAny>,
    Slist: &Bound<'_, PyAny>,
    Mlist: &Bound<'_, PyAny>,
    Glist: &Bound<'_, PyAny>,
) -> PyResult<OpenChain> {
    let chain = py_result(OpenChain::from_space(
        transform(M, "M")?,
        screw_columns(Slist, "Slist")?,
        false,
    ))?;
    py_result(chain.with_inertias(transforms(Mlist, "Mlist")?, matrices6(Glist, "Glist")?))
}

/// The names of a written URDF, through the named string converters (`None`: the default).
fn names<'py>(
    robot_name: Option<&Bound<'py, PyAny>>,
    link_names: Option<&Bound<'py, PyAny>>,
    base_link: Option<&Bound<'py, PyAny>>,
    tip_link: Option<&Bound<'py, PyAny>>,
) -> PyResult<UrdfNames> {
    let given = |o: Option<&Bound<'py, PyAny>>| -> Option<Bound<'py, PyAny>> {
        o.filter(|o| !o.is_none()).cloned()
    };
    let links = match given(link_names) {
        None => Vec::new(),
        Some(l) if l.is_instance_of::<PyString>() => {
            return Err(arg_type_error(
                "link_names",
                "expected a sequence of link names, got one string",
            ));
        }
        Some(l) => l
            .try_iter()
            .map_err(|_| {
                arg_type_error(
                    "link_names",
                    format!("expected a sequence of link names, got {}", type_name(&l)),
                )
            })?
            .map(|item| text(&item?, "link_names"))
            .collect::<PyResult<Vec<_>>>()?,
    };
    Ok(UrdfNames {
        robot_name: text_or(given(robot_name).as_ref(), "robot_name", "mrkit_robot")?,
        link_names: links,
        base_link: text_or(given(base_link).as_ref(), "base_link", "base_link")?,
        tip_link: text_or(given(tip_link).as_ref(), "tip_link", "tip")?,
    })
}

/// Write a URDF from the reference's lists and optional names and limits.
#[pyfunction]
#[pyo3(signature = (M, Slist, Mlist, Glist, joint_names=None, lower=None, upper=None,
    velocity=None, effort=None, link_names=None, robot_name=None, base_link=None, tip_link=None),
    text_signature = "(M, Slist, Mlist, Glist, joint_names=None, lower=None, upper=None, \
    velocity=None, effort=None, link_names=None, robot_name=\"mrkit_robot\", \
    base_link=\"base_link\", tip_link=\"tip\")")]
#[allow(non_snake_case, clippy::too_many_arguments)]
fn mr_to_urdf(
    M: &Bound<'_, PyAny>,
    Slist: &Bound<'_, PyAny>,
    Mlist: &Bound<'_, PyAny>,
    Glist: &Bound<'_, PyAny>,
    joint_names: Option<Vec<String>>,
    lower: Option<Vec<f64>>,
    upper: Option<Vec<f64>>,
    velocity: Option<Vec<f64>>,
    effort: Option<Vec<f64>>,
    link_names: Option<&Bound<'_, PyAny>>,
    robot_name: Option<&Bound<'_, PyAny>>,
    base_link: Option<&Bound<'_, PyAny>>,
    tip_link: Option<&Bound<'_, PyAny>>,
) -> PyResult<String> {
    let names = names(robot_name, link_names, base_link, tip_link)?;
    let chain = chain_from_mr(M, Slist, Mlist, Glist)?;
    let joints = joints_from(&chain, joint_names, lower, upper, velocity, effort)?;
    let chain = py_result(chain.with_joints(joints))?;
    py_result(write_urdf(&chain, &names))
}

#[pymethods]
impl PyOpenChain {
    /// The chain between `base_link` and `tip_link` of a URDF document, with inertias, joint
    /// names and limits.
    #[staticmethod]
    #[pyo3(signature = (xml, base_link=None, tip_link=None))]
    fn _from_urdf(xml: &str, base_link: Option<&str>, tip_link: Option<&str>) -> PyResult<Self> {
        let c = py_result(parse_urdf(xml, base_link, tip_link))?;
        Ok(PyOpenChain::new(py_result(c.to_chain())?))
    }

    /// From the reference's lists with joint names and limits (the robots' factories use it).
    #[staticmethod]
    #[pyo3(signature = (M, Slist, Mlist=None, Glist=None, joint_names=None, lower=None,
        upper=None, velocity=None, effort=None))]
    #[allow(non_snake_case, clippy::too_many_arguments)]
    fn _from_description(
        py: Python<'_>,
        M: &Bound<'_, PyAny>,
        Slist: &Bound<'_, PyAny>,
        Mlist: Option<&Bound<'_, PyAny>>,
        Glist: Option<&Bound<'_, PyAny>>,
        joint_names: Option<Vec<String>>,
        lower: Option<Vec<f64>>,
        upper: Option<Vec<f64>>,
        velocity: Option<Vec<f64>>,
        effort: Option<Vec<f64>>,
    ) -> PyResult<Self> {
        let chain = match (Mlist, Glist) {
            (Some(ml), Some(gl)) => chain_from_mr(M, Slist, ml, gl)?,
            (None, None) => py_result(OpenChain::from_space(
                transform(M, "M")?,
                screw_columns(Slist, "Slist")?,
                false,
            ))?,
            _ => {
                return Err(value_error(
                    "Mlist and Glist: give both (link frames and spatial inertias) or neither",
                ));
            }
        };
        let joints = joints_from(&chain, joint_names, lower, upper, velocity, effort)?;
        let inner = py_result(chain.with_joints(joints))?;
        check_inertias(py, &inner, false)?;
        Ok(PyOpenChain::new(inner))
    }

    /// This chain as a URDF document (needs inertias; see `mrkit.urdf.to_urdf`). Link names
    /// default to link1..linkn, the end-effector frame is the massless `tip_link`.
    // The names through their converters (`None`: the defaults shown by the text signature).
    #[pyo3(signature = (robot_name=None, link_names=None, base_link=None, tip_link=None),
        text_signature = "($self, robot_name=\"mrkit_robot\", link_names=None, \
        base_link=\"base_link\", tip_link=\"tip\")")]
    fn to_urdf(
        &self,
        robot_name: Option<&Bound<'_, PyAny>>,
        link_names: Option<&Bound<'_, PyAny>>,
        base_link: Option<&Bound<'_, PyAny>>,
        tip_link: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<String> {
        let names = names(robot_name, link_names, base_link, tip_link)?;
        py_result(write_urdf(&self.inner, &names))
    }

    /// Joint names, kinds ("revolute"/"prismatic") and limits as a dict of lists.
    fn _joint_table<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let j = self.inner.joints();
        let d = PyDict::new(py);
        d.set_item(
            "names",
            j.iter().map(|x| x.name.clone()).collect::<Vec<_>>(),
        )?;
        d.set_item(
            "types",
            j.iter()
                .map(|x| match x.kind {
                    JointType::Revolute => "revolute",
                    JointType::Prismatic => "prismatic",
                })
                .collect::<Vec<_>>(),
        )?;
        d.set_item("lower", j.iter().map(|x| x.lower).collect::<Vec<_>>())?;
        d.set_item("upper", j.iter().map(|x| x.upper).collect::<Vec<_>>())?;
        d.set_item(
            "velocity",
            j.iter().map(|x| x.velocity_limit).collect::<Vec<_>>(),
        )?;
        d.set_item(
            "effort",
            j.iter().map(|x| x.effort_limit).collect::<Vec<_>>(),
        )?;
        Ok(d)
    }

    /// (M, Slist, Mlist, Glist) as arrays (Mlist and Glist are None without inertias).
    fn _mr_lists<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let c = &self.inner;
        let mut m = vec![0.0; 16];
        put(c.home(), &mut m);
        let m = new_array(py, m, &[4, 4])?.into_any();
        let s = screws_array(py, c.screws_space())?;
        let (ml, gl) = match c.inertias() {
            Some(i) => (mat4_array(py, &i.m_list)?, mat6_array(py, &i.g_list)?),
            None => (py.None().into_bound(py), py.None().into_bound(py)),
        };
        Ok(pyo3::types::PyTuple::new(py, [m, s, ml, gl])?.into_any())
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(urdf_to_mr, m)?)?;
    m.add_function(wrap_pyfunction!(mr_to_urdf, m)?)?;
    Ok(())
}
