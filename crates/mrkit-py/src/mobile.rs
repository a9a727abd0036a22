//! Bindings of the core's `mobile` domain (book chapter 13): wheeled bases, odometry, mobile
//! manipulators, the task-space feedback controller, Dubins and Reeds-Shepp paths.

use mrkit::mobile::mobile_manipulator::{self as mm, MobileManipulator};
use mrkit::mobile::omni::{BaseKind, WheeledBase};
use mrkit::mobile::path::CarPath;
use mrkit::mobile::{dubins, nonholonomic, odometry, reeds_shepp};
use nalgebra::{DMatrix, Matrix6, Vector6};
use numpy::PyArrayDyn;
use pyo3::prelude::*;

use crate::chain::{PyOpenChain, transform};
use crate::convert::{array, fmt_shape, map_batch, mat, new_array, new_filled, put};
use crate::errors::{py_result, value_error};

fn vector(obj: &Bound<'_, PyAny>, name: &'static str, n: usize) -> PyResult<Vec<f64>> {
    let a = array(obj, name)?;
    Ok(a.exact(&[n], &format!("({n},)"))?.into_owned())
}

fn vector_any(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Vec<f64>> {
    let a = array(obj, name)?;
    let s = a.shape();
    if s.len() != 1 {
        return Err(value_error(format!(
            "{name}: expected a 1-d array, got {}",
            fmt_shape(&s)
        )));
    }
    Ok(a.data()?.into_owned())
}

fn dmatrix<'py>(py: Python<'py>, m: &DMatrix<f64>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (r, c) = m.shape();
    let data = (0..r)
        .flat_map(|i| (0..c).map(move |j| m[(i, j)]))
        .collect();
    new_array(py, data, &[r, c])
}

/// A wheeled base (book section 13.2): wheels, H(0), F = H(0)⁺.
#[pyclass(name = "WheeledBase", module = "mrkit._core", frozen, subclass)]
#[derive(Clone)]
pub struct PyWheeledBase {
    pub inner: WheeledBase,
}

#[pymethods]
impl PyWheeledBase {
    /// From per-wheel arrays x, y, beta, gamma, radius (all (m,)).
    #[new]
    fn py_new(
        x: &Bound<'_, PyAny>,
        y: &Bound<'_, PyAny>,
        beta: &Bound<'_, PyAny>,
        gamma: &Bound<'_, PyAny>,
        radius: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let x = vector_any(x, "x")?;
        let m = x.len();
        let y = vector(y, "y", m)?;
        let b = vector(beta, "beta", m)?;
        let g = vector(gamma, "gamma", m)?;
        let r = vector(radius, "radius", m)?;
        Ok(PyWheeledBase {
            inner: py_result(WheeledBase::omnidirectional(&x, &y, &b, &g, &r))?,
        })
    }

    #[staticmethod]
    fn _mecanum(radius: f64, l: f64, w: f64) -> PyResult<Self> {
        Ok(PyWheeledBase {
            inner: py_result(WheeledBase::mecanum(radius, l, w))?,
        })
    }

    #[staticmethod]
    fn _three_omni(radius: f64, d: f64) -> PyResult<Self> {
        Ok(PyWheeledBase {
            inner: py_result(WheeledBase::three_omni(radius, d))?,
        })
    }

    #[staticmethod]
    fn _diff_drive(radius: f64, d: f64) -> PyResult<Self> {
        Ok(PyWheeledBase {
            inner: py_result(WheeledBase::diff_drive(radius, d))?,
        })
    }

    /// "omnidirectional" or "diff_drive".
    #[getter]
    fn kind(&self) -> &'static str {
        match self.inner.kind {
            BaseKind::Omnidirectional => "omnidirectional",
            BaseKind::DiffDrive => "diff_drive",
        }
    }

    #[getter]
    fn n_wheels(&self) -> usize {
        self.inner.n_wheels()
    }

    /// (m, 5) rows (x, y, beta, gamma, radius).
    #[getter]
    fn wheels<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let w = self.inner.wheels();
        let data = w
            .iter()
            .flat_map(|w| [w.x, w.y, w.beta, w.gamma, w.radius])
            .collect();
        new_array(py, data, &[w.len(), 5])
    }

    #[getter]
    #[allow(non_snake_case)]
    fn H0<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        dmatrix(py, self.inner.h0())
    }

    #[getter]
    #[allow(non_snake_case)]
    fn F<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        dmatrix(py, self.inner.f())
    }

    /// H(φ) (..., m, 3) for φ of shape (...).
    #[allow(non_snake_case)]
    fn H<'py>(
        &self,
        py: Python<'py>,
        phi: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let a = array(phi, "phi")?;
        let base = &self.inner;
        map_batch(py, &a, &[], "angles", &[base.n_wheels(), 3], |i, o| {
            base.h_phi_into(i[0], o);
            Ok(())
        })
    }

    /// V_b = F u, (..., 3) for u of shape (..., m).
    fn body_twist<'py>(
        &self,
        py: Python<'py>,
        u: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let a = array(u, "u")?;
        let base = &self.inner;
        let m = base.n_wheels();
        map_batch(
            py,
            &a,
            &[m],
            &format!("(..., {m}) wheel speeds"),
            &[3],
            |i, o| {
                o.copy_from_slice(&base.body_twist(i));
                Ok(())
            },
        )
    }

    /// Odometry from q0 (3,) over wheel increments (m,) or (N, m): (3,) or (N, 3).
    fn odometry<'py>(
        &self,
        py: Python<'py>,
        q0: &Bound<'py, PyAny>,
        dtheta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let q0 = vector(q0, "q0", 3)?;
        let m = self.inner.n_wheels();
        let a = array(dtheta, "dtheta")?;
        let s = a.shape();
        let ok = (s.len() == 1 || s.len() == 2) && s.last() == Some(&m);
        if !ok {
            return Err(value_error(format!(
                "dtheta: expected ({m},) or (N, {m}) wheel increments, got {}",
                fmt_shape(&s)
            )));
        }
        let d = a.data()?;
        let n = d.len() / m;
        let mut out = vec![0.0; 3 * n];
        py_result(odometry::odometry(&self.inner, &q0, &d, &mut out))?;
        let shape: Vec<usize> = if s.len() == 1 { vec![3] } else { vec![n, 3] };
        new_array(py, out, &shape)
    }
}

/// A base plus an arm mounted at T_b0 (book section 13.5).
#[pyclass(name = "MobileManipulator", module = "mrkit._core", frozen, subclass)]
pub struct PyMobileManipulator {
    pub inner: MobileManipulator,
}

#[pymethods]
impl PyMobileManipulator {
    #[new]
    #[allow(non_snake_case)]
    fn py_new(
        base: PyRef<'_, PyWheeledBase>,
        T_b0: &Bound<'_, PyAny>,
        arm: PyRef<'_, PyOpenChain>,
        chassis_height: f64,
    ) -> PyResult<Self> {
        let t = transform(T_b0, "T_b0")?;
        Ok(PyMobileManipulator {
            inner: py_result(MobileManipulator::new(
                base.inner.clone(),
                t,
                arm.inner.clone(),
                chassis_height,
            ))?,
        })
    }

    #[staticmethod]
    fn _youbot() -> Self {
        PyMobileManipulator {
            inner: MobileManipulator::youbot(),
        }
    }

    #[getter]
    fn base(&self) -> PyWheeledBase {
        PyWheeledBase {
            inner: self.inner.base.clone(),
        }
    }

    #[getter]
    fn arm(&self) -> PyOpenChain {
        PyOpenChain::new(self.inner.arm.clone())
    }

    #[getter]
    #[allow(non_snake_case)]
    fn T_b0<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let mut o = vec![0.0; 16];
        put(&self.inner.t_b0, &mut o);
        new_array(py, o, &[4, 4])
    }

    #[getter]
    fn chassis_height(&self) -> f64 {
        self.inner.chassis_height
    }

    #[getter]
    fn n_wheels(&self) -> usize {
        self.inner.n_wheels()
    }

    #[getter]
    fn n_joints(&self) -> usize {
        self.inner.n_joints()
    }

    /// T_se (..., 4, 4) for configurations (..., 3 + n + m).
    #[allow(non_snake_case)]
    fn T_se<'py>(
        &self,
        py: Python<'py>,
        config: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let a = array(config, "config")?;
        let r = &self.inner;
        let k = r.config_len();
        map_batch(
            py,
            &a,
            &[k],
            &format!("(..., {k}) configurations"),
            &[4, 4],
            |i, o| {
                put(&r.t_se(i)?, o);
                Ok(())
            },
        )
    }

    /// J_e (6, m + n) in {e}.
    fn jacobian_e<'py>(
        &self,
        py: Python<'py>,
        config: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let c = vector(config, "config", self.inner.config_len())?;
        dmatrix(py, &py_result(self.inner.jacobian_e(&c))?)
    }

    /// One Euler/odometry step of length dt, controls clipped to ±max_speed.
    #[pyo3(signature = (config, controls, dt, max_speed=None))]
    fn next_state<'py>(
        &self,
        py: Python<'py>,
        config: &Bound<'py, PyAny>,
        controls: &Bound<'py, PyAny>,
        dt: f64,
        max_speed: Option<f64>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let r = &self.inner;
        let c = vector(config, "config", r.config_len())?;
        let u = vector(controls, "controls", r.controls_len())?;
        let next = py_result(r.next_state(&c, &u, dt, max_speed))?;
        let n = next.len();
        new_array(py, next, &[n])
    }

    /// Speeds J_e⁺ V (m + n,) and the per-joint dropped flags.
    #[pyo3(signature = (config, V, dt, pinv_tol=1e-3, avoid_limits=true))]
    #[allow(non_snake_case)]
    fn speeds<'py>(
        &self,
        py: Python<'py>,
        config: &Bound<'py, PyAny>,
        V: &Bound<'py, PyAny>,
        dt: f64,
        pinv_tol: f64,
        avoid_limits: bool,
    ) -> PyResult<(Bound<'py, PyArrayDyn<f64>>, Vec<bool>)> {
        let r = &self.inner;
        let c = vector(config, "config", r.config_len())?;
        let v = Vector6::from_column_slice(&vector(V, "V", 6)?);
        let (u, dropped) = py_result(r.speeds(&c, &v, dt, pinv_tol, avoid_limits))?;
        let n = u.len();
        Ok((new_array(py, u, &[n])?, dropped))
    }
}

fn gain(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Matrix6<f64>> {
    let a = array(obj, name)?;
    Ok(mat::<6, 6>(&a.exact(&[6, 6], "(6, 6)")?))
}

type Arr<'py> = Bound<'py, PyArrayDyn<f64>>;

/// Eq. 13.37: (V, X_err, integral, V_d).
#[pyfunction]
#[allow(non_snake_case, clippy::too_many_arguments)]
fn mobile_feedback_control<'py>(
    py: Python<'py>,
    X: &Bound<'py, PyAny>,
    Xd: &Bound<'py, PyAny>,
    Xd_next: &Bound<'py, PyAny>,
    Kp: &Bound<'py, PyAny>,
    Ki: &Bound<'py, PyAny>,
    dt: f64,
    integral: &Bound<'py, PyAny>,
) -> PyResult<(Arr<'py>, Arr<'py>, Arr<'py>, Arr<'py>)> {
    let fb = py_result(mm::feedback_control(
        &transform(X, "X")?,
        &transform(Xd, "Xd")?,
        &transform(Xd_next, "Xd_next")?,
        &gain(Kp, "Kp")?,
        &gain(Ki, "Ki")?,
        dt,
        &Vector6::from_column_slice(&vector(integral, "integral", 6)?),
    ))?;
    let v = |x: &Vector6<f64>| new_array(py, x.as_slice().to_vec(), &[6]);
    Ok((
        v(&fb.twist)?,
        v(&fb.x_err)?,
        v(&fb.integral)?,
        v(&fb.feedforward)?,
    ))
}

/// A Dubins or Reeds-Shepp path.
#[pyclass(name = "CarPath", module = "mrkit._core", frozen, subclass)]
pub struct PyCarPath {
    pub inner: CarPath,
}

#[pymethods]
impl PyCarPath {
    #[getter]
    fn length(&self) -> f64 {
        self.inner.length()
    }

    #[getter]
    fn word(&self) -> String {
        self.inner.word()
    }

    #[getter]
    fn radius(&self) -> f64 {
        self.inner.radius
    }

    /// [(turn, signed length in metres), ...]; negative lengths are driven in reverse.
    #[getter]
    fn segments(&self) -> Vec<(String, f64)> {
        let r = self.inner.radius;
        self.inner
            .segments
            .iter()
            .map(|(t, l)| (t.letter().to_string(), l * r))
            .collect()
    }

    #[getter]
    fn q0<'py>(&self, py: Python<'py>) -> PyResult<Arr<'py>> {
        new_array(py, self.inner.q0.to_vec(), &[3])
    }

    #[getter]
    fn q1<'py>(&self, py: Python<'py>) -> PyResult<Arr<'py>> {
        new_array(py, self.inner.q1.to_vec(), &[3])
    }

    /// (k, 3) configurations every `step` metres, endpoints exact.
    fn sample<'py>(&self, py: Python<'py>, step: f64) -> PyResult<Arr<'py>> {
        let s = py_result(self.inner.sample(step))?;
        let k = s.len();
        new_array(py, s.into_iter().flatten().collect(), &[k, 3])
    }
}

#[pyfunction]
fn dubins_path(q0: &Bound<'_, PyAny>, q1: &Bound<'_, PyAny>, radius: f64) -> PyResult<PyCarPath> {
    let (a, b) = (vector(q0, "q0", 3)?, vector(q1, "q1", 3)?);
    Ok(PyCarPath {
        inner: py_result(dubins::dubins(&a, &b, radius))?,
    })
}

#[pyfunction]
fn reeds_shepp_path(
    q0: &Bound<'_, PyAny>,
    q1: &Bound<'_, PyAny>,
    radius: f64,
) -> PyResult<PyCarPath> {
    let (a, b) = (vector(q0, "q0", 3)?, vector(q1, "q1", 3)?);
    Ok(PyCarPath {
        inner: py_result(reeds_shepp::reeds_shepp(&a, &b, radius))?,
    })
}

/// Shortest lengths (...,) for start and goal configurations of one shape (..., 3).
#[pyfunction]
#[pyo3(signature = (q0, q1, radius, reverse))]
fn car_path_length<'py>(
    py: Python<'py>,
    q0: &Bound<'py, PyAny>,
    q1: &Bound<'py, PyAny>,
    radius: f64,
    reverse: bool,
) -> PyResult<Arr<'py>> {
    let (a, b) = (array(q0, "q0")?, array(q1, "q1")?);
    let batch = a.batch_shape(&[3], "(..., 3) configurations")?;
    if b.shape() != a.shape() {
        return Err(value_error(format!(
            "q1: expected the shape of q0 {}, got {}",
            fmt_shape(&a.shape()),
            fmt_shape(&b.shape())
        )));
    }
    let (da, db) = (a.data()?, b.data()?);
    let (da, db): (&[f64], &[f64]) = (&da, &db);
    let count: usize = batch.iter().product();
    new_filled(py, &batch, count >= 16, move |out: &mut [f64]| {
        for (k, o) in out.iter_mut().enumerate() {
            let (x, y) = (&da[3 * k..3 * k + 3], &db[3 * k..3 * k + 3]);
            let p = if reverse {
                reeds_shepp::reeds_shepp(x, y, radius)?
            } else {
                dubins::dubins(x, y, radius)?
            };
            *o = p.length();
        }
        Ok(())
    })
}

/// `q` (..., 3) followed by the planar body twist `Vb` (..., 3) for unit time (exact integral).
#[pyfunction]
#[allow(non_snake_case)]
fn integrate_planar_twist<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    Vb: &Bound<'py, PyAny>,
) -> PyResult<Arr<'py>> {
    let (a, b) = (array(q, "q")?, array(Vb, "Vb")?);
    let mut shape = a.batch_shape(&[3], "(..., 3) configurations")?;
    if b.shape() != a.shape() {
        return Err(value_error(format!(
            "Vb: expected the shape of q {}, got {}",
            fmt_shape(&a.shape()),
            fmt_shape(&b.shape())
        )));
    }
    let (da, db) = (a.data()?, b.data()?);
    let (da, db): (&[f64], &[f64]) = (&da, &db);
    shape.push(3);
    new_filled(py, &shape, da.len() >= 48, move |out: &mut [f64]| {
        for ((o, x), v) in out.chunks_mut(3).zip(da.chunks(3)).zip(db.chunks(3)) {
            o.copy_from_slice(&odometry::integrate_twist(
                &[x[0], x[1], x[2]],
                &[v[0], v[1], v[2]],
            ));
        }
        Ok(())
    })
}

/// The Lie bracket [g1, g2] of the canonical model's fields at q, by central differences.
#[pyfunction]
fn canonical_lie_bracket<'py>(py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
    let q = vector(q, "q", 3)?;
    let q = [q[0], q[1], q[2]];
    let b = nonholonomic::lie_bracket(&nonholonomic::g1, &nonholonomic::g2, &q, 1e-5);
    new_array(py, b.to_vec(), &[3])
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyWheeledBase>()?;
    m.add_class::<PyMobileManipulator>()?;
    m.add_class::<PyCarPath>()?;
    m.add_function(wrap_pyfunction!(mobile_feedback_control, m)?)?;
    m.add_function(wrap_pyfunction!(dubins_path, m)?)?;
    m.add_function(wrap_pyfunction!(reeds_shepp_path, m)?)?;
    m.add_function(wrap_pyfunction!(canonical_lie_bracket, m)?)?;
    m.add_function(wrap_pyfunction!(car_path_length, m)?)?;
    m.add_function(wrap_pyfunction!(integrate_planar_twist, m)?)?;
    Ok(())
}
