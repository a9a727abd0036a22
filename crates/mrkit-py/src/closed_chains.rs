//! Bindings of `mrkit::closed_chains` (book chapter 7): the Stewart-Gough platform, the
//! four-bar linkage, the 3×RPR platform and the Delta robot as frozen classes of `mrkit._core`,
//! wrapped by `mrkit.closed_chains`. Batched methods loop in Rust over leading axes; results
//! that are several arrays come packed in one trailing axis and are split in Python.

#![allow(non_snake_case)]

use mrkit::closed_chains::delta::{Delta, Elbow};
use mrkit::closed_chains::four_bar::{Assembly, FourBar};
use mrkit::closed_chains::loops::{LoopChain, Step};
use mrkit::closed_chains::singularity::Singularity;
use mrkit::closed_chains::stewart_gough::{NewtonOptions, StewartGough};
use mrkit::closed_chains::three_rpr::ThreeRpr;
use mrkit::closed_chains::three_rrr::ThreeRrr;
use mrkit::lie::se3;
use nalgebra::{DMatrix, DVector, Matrix4, Vector2, Vector3, Vector6};
use numpy::PyArrayDyn;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::convert::{array, map_batch, mat, new_array, put};
use crate::errors::py_result;
use crate::lie::map_broadcast;

type Arr<'py> = Bound<'py, PyArrayDyn<f64>>;

const TRANS4: &str = "(..., 4, 4) platform poses T_sb";

fn singularity_row(s: &Singularity, o: &mut [f64]) {
    o[0] = s.configuration_space as u8 as f64;
    o[1] = s.actuator as u8 as f64;
    o[2] = s.end_effector as u8 as f64;
    o[3] = s.sigma_constraint;
    o[4] = s.sigma_passive;
    o[5] = s.sigma_end_effector;
}

fn check_tol(tol: f64) -> PyResult<()> {
    if !(tol > 0.0 && tol < 1.0) {
        return Err(PyValueError::new_err(format!(
            "tol: expected a relative tolerance in (0, 1), got {tol}"
        )));
    }
    Ok(())
}

fn pose(ti: &[f64]) -> mrkit::Result<Matrix4<f64>> {
    let t = mat::<4, 4>(ti);
    se3::check(&t, "T")?;
    Ok(t)
}

// ---------------------------------------------------------------- Stewart-Gough

#[pyclass(name = "StewartGough", module = "mrkit._core", frozen, subclass)]
pub struct PyStewartGough {
    inner: StewartGough,
}

fn points<const N: usize, const D: usize>(
    obj: &Bound<'_, PyAny>,
    name: &'static str,
) -> PyResult<[nalgebra::SVector<f64, D>; N]> {
    let a = array(obj, name)?;
    let d = a.exact(&[N, D], &format!("({N}, {D}) points, one per row"))?;
    Ok(std::array::from_fn(|i| {
        nalgebra::SVector::<f64, D>::from_column_slice(&d[i * D..(i + 1) * D])
    }))
}

fn points_array<'py, const D: usize>(
    py: Python<'py>,
    p: &[nalgebra::SVector<f64, D>],
) -> PyResult<Arr<'py>> {
    let data: Vec<f64> = p.iter().flat_map(|v| v.iter().cloned()).collect();
    new_array(py, data, &[p.len(), D])
}

#[pymethods]
impl PyStewartGough {
    #[new]
    fn py_new(
        base_anchors: &Bound<'_, PyAny>,
        platform_anchors: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let b = points::<6, 3>(base_anchors, "base_anchors")?;
        let p = points::<6, 3>(platform_anchors, "platform_anchors")?;
        Ok(PyStewartGough {
            inner: py_result(StewartGough::new(b, p))?,
        })
    }

    /// The symmetric 6-6 design (`mrkit::closed_chains::stewart_gough::StewartGough::symmetric`).
    #[staticmethod]
    fn symmetric(
        base_radius: f64,
        platform_radius: f64,
        base_half_angle: f64,
        platform_half_angle: f64,
    ) -> PyResult<Self> {
        Ok(PyStewartGough {
            inner: py_result(StewartGough::symmetric(
                base_radius,
                platform_radius,
                base_half_angle,
                platform_half_angle,
            ))?,
        })
    }

    #[getter]
    fn base_anchors<'py>(&self, py: Python<'py>) -> PyResult<Arr<'py>> {
        points_array(py, &self.inner.base)
    }

    #[getter]
    fn platform_anchors<'py>(&self, py: Python<'py>) -> PyResult<Arr<'py>> {
        points_array(py, &self.inner.platform)
    }

    /// Leg lengths (..., 6) for platform poses (..., 4, 4).
    fn ik<'py>(&self, py: Python<'py>, T: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let x = array(T, "T")?;
        let sg = &self.inner;
        map_batch(py, &x, &[4, 4], TRANS4, &[6], |i, o| {
            put(&sg.ik(&pose(i)?), o);
            Ok(())
        })
    }

    /// Newton forward kinematics: (..., 19) = T (16), converged, iterations, residual.
    #[pyo3(signature = (lengths, guess, tol, max_iterations))]
    fn fk<'py>(
        &self,
        py: Python<'py>,
        lengths: &Bound<'py, PyAny>,
        guess: &Bound<'py, PyAny>,
        tol: f64,
        max_iterations: usize,
    ) -> PyResult<Arr<'py>> {
        check_tol(tol)?;
        let l = array(lengths, "lengths")?;
        let g = array(guess, "guess")?;
        let sg = &self.inner;
        let opts = NewtonOptions {
            tol,
            max_iterations,
        };
        map_broadcast(
            py,
            [&l, &g],
            [&[6], &[4, 4]],
            ["(..., 6) leg lengths", "(..., 4, 4) initial poses"],
            &[19],
            |[li, gi], o| {
                let r = sg.fk(&mat::<6, 1>(li), &mat::<4, 4>(gi), &opts)?;
                put(&r.t, &mut o[..16]);
                o[16] = r.converged as u8 as f64;
                o[17] = r.iterations as f64;
                o[18] = r.residual;
                Ok(())
            },
        )
    }

    /// Distinct real solutions (k, 4, 4) from `starts` random starts, and the number of starts
    /// that converged.
    fn fk_solutions<'py>(
        &self,
        py: Python<'py>,
        lengths: &Bound<'py, PyAny>,
        starts: usize,
        seed: u64,
    ) -> PyResult<(Arr<'py>, usize)> {
        let l = array(lengths, "lengths")?;
        let l = mat::<6, 1>(&l.exact(&[6], "(6,) leg lengths")?);
        let sg = &self.inner;
        let set = py.detach(|| sg.fk_solutions(&l, starts, seed));
        let set = py_result(set)?;
        let k = set.poses.len();
        let mut data = vec![0.0; 16 * k];
        for (t, o) in set.poses.iter().zip(data.chunks_mut(16)) {
            put(t, o);
        }
        Ok((new_array(py, data, &[k, 4, 4])?, set.converged_starts))
    }

    /// `J⁻¹` (..., 6, 6): l̇ = J⁻¹ V, space or body twists (ω, v).
    fn inverse_jacobian<'py>(
        &self,
        py: Python<'py>,
        T: &Bound<'py, PyAny>,
        body: bool,
    ) -> PyResult<Arr<'py>> {
        let x = array(T, "T")?;
        let sg = &self.inner;
        map_batch(py, &x, &[4, 4], TRANS4, &[6, 6], |i, o| {
            let t = pose(i)?;
            let j = if body {
                sg.inverse_jacobian_body(&t)
            } else {
                sg.inverse_jacobian_space(&t)
            };
            put(&j, o);
            Ok(())
        })
    }

    /// The forward Jacobian `J` (..., 6, 6): V = J l̇.
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        T: &Bound<'py, PyAny>,
        body: bool,
    ) -> PyResult<Arr<'py>> {
        let x = array(T, "T")?;
        let sg = &self.inner;
        map_batch(py, &x, &[4, 4], TRANS4, &[6, 6], |i, o| {
            put(&sg.jacobian(&pose(i)?, body)?, o);
            Ok(())
        })
    }

    /// The platform wrench (..., 6) produced by leg forces (..., 6).
    fn wrench<'py>(
        &self,
        py: Python<'py>,
        T: &Bound<'py, PyAny>,
        forces: &Bound<'py, PyAny>,
        body: bool,
    ) -> PyResult<Arr<'py>> {
        let t = array(T, "T")?;
        let f = array(forces, "forces")?;
        let sg = &self.inner;
        map_broadcast(
            py,
            [&t, &f],
            [&[4, 4], &[6]],
            [TRANS4, "(..., 6) leg forces"],
            &[6],
            |[ti, fi], o| {
                put(&sg.wrench(&pose(ti)?, &mat::<6, 1>(fi), body), o);
                Ok(())
            },
        )
    }

    /// The leg forces (..., 6) that produce the platform wrench (..., 6) (m, f).
    fn leg_forces<'py>(
        &self,
        py: Python<'py>,
        T: &Bound<'py, PyAny>,
        wrench: &Bound<'py, PyAny>,
        body: bool,
    ) -> PyResult<Arr<'py>> {
        let t = array(T, "T")?;
        let f = array(wrench, "wrench")?;
        let sg = &self.inner;
        map_broadcast(
            py,
            [&t, &f],
            [&[4, 4], &[6]],
            [TRANS4, "(..., 6) wrenches (m, f)"],
            &[6],
            |[ti, fi], o| {
                put(&sg.leg_forces(&pose(ti)?, &mat::<6, 1>(fi), body)?, o);
                Ok(())
            },
        )
    }

    /// (..., 6): configuration-space, actuator, end-effector flags and the three relative
    /// singular values behind them.
    fn singularity<'py>(
        &self,
        py: Python<'py>,
        T: &Bound<'py, PyAny>,
        tol: f64,
    ) -> PyResult<Arr<'py>> {
        check_tol(tol)?;
        let x = array(T, "T")?;
        let sg = &self.inner;
        map_batch(py, &x, &[4, 4], TRANS4, &[6], |i, o| {
            singularity_row(&sg.singularity(&pose(i)?, tol)?, o);
            Ok(())
        })
    }
}

// ---------------------------------------------------------------- four-bar

#[pyclass(name = "FourBar", module = "mrkit._core", frozen, subclass)]
pub struct PyFourBar {
    inner: FourBar,
}

fn assemblies(r: Option<[Assembly; 2]>, o: &mut [f64]) {
    if let Some(s) = r {
        o[0] = s[0].theta_coupler;
        o[1] = s[0].theta_output;
        o[2] = s[1].theta_coupler;
        o[3] = s[1].theta_output;
        o[4] = 1.0;
    }
}

#[pymethods]
impl PyFourBar {
    #[new]
    fn py_new(ground: f64, input: f64, coupler: f64, output: f64) -> PyResult<Self> {
        Ok(PyFourBar {
            inner: py_result(FourBar::new(ground, input, coupler, output))?,
        })
    }

    #[getter]
    fn lengths(&self) -> (f64, f64, f64, f64) {
        let f = &self.inner;
        (f.ground, f.input, f.coupler, f.output)
    }

    fn grashof(&self) -> &'static str {
        self.inner.grashof().name()
    }

    fn input_range(&self) -> (f64, f64) {
        self.inner.input_range()
    }

    /// (..., 5): branch 0 (θ₃, θ₄), branch 1 (θ₃, θ₄), reachable (zeros when not).
    fn fk<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let x = array(theta, "theta")?;
        let fb = &self.inner;
        map_batch(py, &x, &[], "input angles", &[5], |i, o| {
            assemblies(fb.fk(i[0])?, o);
            Ok(())
        })
    }

    /// (..., 5): branch 0 (θ₂, θ₃), branch 1 (θ₂, θ₃), reachable, for output angles θ₄.
    fn ik<'py>(&self, py: Python<'py>, theta_output: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let x = array(theta_output, "theta_output")?;
        let fb = &self.inner;
        map_batch(py, &x, &[], "output angles", &[5], |i, o| {
            if let Some(s) = fb.ik(i[0])? {
                o[..2].copy_from_slice(&[s[0].0, s[0].1]);
                o[2..4].copy_from_slice(&[s[1].0, s[1].1]);
                o[4] = 1.0;
            }
            Ok(())
        })
    }

    /// (..., 3) joint angles (θ₂, θ₃, θ₄) → (..., 2) loop-closure residuals.
    fn closure<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let x = array(theta, "theta")?;
        let fb = &self.inner;
        map_batch(py, &x, &[3], "(..., 3) joint angles", &[2], |i, o| {
            put(&fb.closure(&[i[0], i[1], i[2]]), o);
            Ok(())
        })
    }

    /// (..., 3) joint angles → (..., 2) (dθ₃/dθ₂, dθ₄/dθ₂).
    fn jacobian<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let x = array(theta, "theta")?;
        let fb = &self.inner;
        map_batch(py, &x, &[3], "(..., 3) joint angles", &[2], |i, o| {
            let asm = Assembly {
                theta_coupler: i[1],
                theta_output: i[2],
            };
            let (d3, d4) = fb.jacobian(i[0], &asm)?;
            o[0] = d3;
            o[1] = d4;
            Ok(())
        })
    }

    fn singularity<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        tol: f64,
    ) -> PyResult<Arr<'py>> {
        check_tol(tol)?;
        let x = array(theta, "theta")?;
        let fb = &self.inner;
        map_batch(py, &x, &[3], "(..., 3) joint angles", &[6], |i, o| {
            singularity_row(&fb.singularity(&[i[0], i[1], i[2]], tol)?, o);
            Ok(())
        })
    }
}

// ---------------------------------------------------------------- 3×RPR

#[pyclass(name = "ThreeRPR", module = "mrkit._core", frozen, subclass)]
pub struct PyThreeRpr {
    inner: ThreeRpr,
}

const POSE3: &str = "(..., 3) poses (phi, x, y)";

#[pymethods]
impl PyThreeRpr {
    #[new]
    fn py_new(
        base_points: &Bound<'_, PyAny>,
        platform_points: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let b: [Vector2<f64>; 3] = points::<3, 2>(base_points, "base_points")?;
        let p: [Vector2<f64>; 3] = points::<3, 2>(platform_points, "platform_points")?;
        Ok(PyThreeRpr {
            inner: py_result(ThreeRpr::new(b, p))?,
        })
    }

    #[getter]
    fn base_points<'py>(&self, py: Python<'py>) -> PyResult<Arr<'py>> {
        points_array(py, &self.inner.base)
    }

    #[getter]
    fn platform_points<'py>(&self, py: Python<'py>) -> PyResult<Arr<'py>> {
        points_array(py, &self.inner.platform)
    }

    fn ik<'py>(&self, py: Python<'py>, pose: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let x = array(pose, "pose")?;
        let m = &self.inner;
        map_batch(py, &x, &[3], POSE3, &[3], |i, o| {
            put(&m.ik(&mat::<3, 1>(i)), o);
            Ok(())
        })
    }

    /// Every real assembly mode (k, 3).
    fn fk_all<'py>(&self, py: Python<'py>, lengths: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let l = array(lengths, "lengths")?;
        let l = mat::<3, 1>(&l.exact(&[3], "(3,) leg lengths")?);
        let sols = py_result(self.inner.fk_all(&l))?;
        let k = sols.len();
        new_array(
            py,
            sols.iter().flat_map(|s| s.iter().cloned()).collect(),
            &[k, 3],
        )
    }

    /// The eliminant f(φ) (...,) for fixed leg lengths (3,).
    fn eliminant<'py>(
        &self,
        py: Python<'py>,
        phi: &Bound<'py, PyAny>,
        lengths: &Bound<'py, PyAny>,
    ) -> PyResult<Arr<'py>> {
        let l = array(lengths, "lengths")?;
        let l = mat::<3, 1>(&l.exact(&[3], "(3,) leg lengths")?);
        let x = array(phi, "phi")?;
        let m = &self.inner;
        map_batch(py, &x, &[], "angles", &[], |i, o| {
            o[0] = m.eliminant(i[0], &l);
            Ok(())
        })
    }

    fn inverse_jacobian<'py>(
        &self,
        py: Python<'py>,
        pose: &Bound<'py, PyAny>,
    ) -> PyResult<Arr<'py>> {
        let x = array(pose, "pose")?;
        let m = &self.inner;
        map_batch(py, &x, &[3], POSE3, &[3, 3], |i, o| {
            put(&m.inverse_jacobian(&mat::<3, 1>(i)), o);
            Ok(())
        })
    }

    fn jacobian<'py>(&self, py: Python<'py>, pose: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let x = array(pose, "pose")?;
        let m = &self.inner;
        map_batch(py, &x, &[3], POSE3, &[3, 3], |i, o| {
            put(&m.jacobian(&mat::<3, 1>(i))?, o);
            Ok(())
        })
    }

    fn singularity<'py>(
        &self,
        py: Python<'py>,
        pose: &Bound<'py, PyAny>,
        tol: f64,
    ) -> PyResult<Arr<'py>> {
        check_tol(tol)?;
        let x = array(pose, "pose")?;
        let m = &self.inner;
        map_batch(py, &x, &[3], POSE3, &[6], |i, o| {
            singularity_row(&m.singularity(&mat::<3, 1>(i), tol)?, o);
            Ok(())
        })
    }
}

// ---------------------------------------------------------------- 3×RRR

#[pyclass(name = "ThreeRRR", module = "mrkit._core", frozen, subclass)]
pub struct PyThreeRrr {
    inner: ThreeRrr,
}

fn three(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<[f64; 3]> {
    let a = array(obj, name)?;
    let d = a.exact(&[3], "(3,) link lengths")?;
    Ok([d[0], d[1], d[2]])
}

#[pymethods]
impl PyThreeRrr {
    #[new]
    fn py_new(
        base_points: &Bound<'_, PyAny>,
        platform_points: &Bound<'_, PyAny>,
        proximal: &Bound<'_, PyAny>,
        distal: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let b: [Vector2<f64>; 3] = points::<3, 2>(base_points, "base_points")?;
        let p: [Vector2<f64>; 3] = points::<3, 2>(platform_points, "platform_points")?;
        Ok(PyThreeRrr {
            inner: py_result(ThreeRrr::new(
                b,
                p,
                three(proximal, "proximal")?,
                three(distal, "distal")?,
            ))?,
        })
    }

    #[getter]
    fn base_points<'py>(&self, py: Python<'py>) -> PyResult<Arr<'py>> {
        points_array(py, &self.inner.base)
    }

    #[getter]
    fn platform_points<'py>(&self, py: Python<'py>) -> PyResult<Arr<'py>> {
        points_array(py, &self.inner.platform)
    }

    #[getter]
    fn link_lengths(&self) -> ([f64; 3], [f64; 3]) {
        (self.inner.proximal, self.inner.distal)
    }

    /// (..., 4): the three actuated angles and reachable (zeros when not).
    fn ik<'py>(
        &self,
        py: Python<'py>,
        pose: &Bound<'py, PyAny>,
        branches: [usize; 3],
    ) -> PyResult<Arr<'py>> {
        if branches.iter().any(|&b| b > 1) {
            return Err(PyValueError::new_err(format!(
                "branches: expected three 0/1 values, got {branches:?}"
            )));
        }
        let x = array(pose, "pose")?;
        let m = &self.inner;
        map_batch(py, &x, &[3], POSE3, &[4], |i, o| {
            if let Some(th) = m.ik(&mat::<3, 1>(i), branches)? {
                put(&th, &mut o[..3]);
                o[3] = 1.0;
            }
            Ok(())
        })
    }

    fn fk_all<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let t = array(theta, "theta")?;
        let t = mat::<3, 1>(&t.exact(&[3], "(3,) actuated angles")?);
        let sols = py_result(self.inner.fk_all(&t))?;
        let k = sols.len();
        new_array(
            py,
            sols.iter().flat_map(|s| s.iter().cloned()).collect(),
            &[k, 3],
        )
    }

    fn elbows<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let t = array(theta, "theta")?;
        let m = &self.inner;
        map_batch(py, &t, &[3], "(..., 3) actuated angles", &[3, 2], |i, o| {
            for (k, e) in m.elbows(&mat::<3, 1>(i)).iter().enumerate() {
                o[2 * k..2 * k + 2].copy_from_slice(e.as_slice());
            }
            Ok(())
        })
    }

    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        pose: &Bound<'py, PyAny>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Arr<'py>> {
        let x = array(pose, "pose")?;
        let t = array(theta, "theta")?;
        let m = &self.inner;
        map_broadcast(
            py,
            [&x, &t],
            [&[3], &[3]],
            [POSE3, "(..., 3) actuated angles"],
            &[3, 3],
            |[xi, ti], o| {
                put(&m.jacobian(&mat::<3, 1>(xi), &mat::<3, 1>(ti))?, o);
                Ok(())
            },
        )
    }

    fn singularity<'py>(
        &self,
        py: Python<'py>,
        pose: &Bound<'py, PyAny>,
        theta: &Bound<'py, PyAny>,
        tol: f64,
    ) -> PyResult<Arr<'py>> {
        check_tol(tol)?;
        let x = array(pose, "pose")?;
        let t = array(theta, "theta")?;
        let m = &self.inner;
        map_broadcast(
            py,
            [&x, &t],
            [&[3], &[3]],
            [POSE3, "(..., 3) actuated angles"],
            &[6],
            |[xi, ti], o| {
                singularity_row(&m.singularity(&mat::<3, 1>(xi), &mat::<3, 1>(ti), tol)?, o);
                Ok(())
            },
        )
    }
}

// ---------------------------------------------------------------- Delta

#[pyclass(name = "Delta", module = "mrkit._core", frozen, subclass)]
pub struct PyDelta {
    inner: Delta,
}

fn elbow(s: &str) -> PyResult<Elbow> {
    match s {
        "out" => Ok(Elbow::Out),
        "in" => Ok(Elbow::In),
        _ => Err(PyValueError::new_err(format!(
            "elbow: expected 'out' or 'in', got {s:?}"
        ))),
    }
}

#[pymethods]
impl PyDelta {
    #[new]
    fn py_new(
        base_radius: f64,
        platform_radius: f64,
        upper_arm: f64,
        forearm: f64,
    ) -> PyResult<Self> {
        Ok(PyDelta {
            inner: py_result(Delta::new(base_radius, platform_radius, upper_arm, forearm))?,
        })
    }

    #[getter]
    fn dimensions(&self) -> (f64, f64, f64, f64) {
        let d = &self.inner;
        (d.base_radius, d.platform_radius, d.upper_arm, d.forearm)
    }

    /// (..., 4): the three angles and reachable (zeros when not).
    fn ik<'py>(
        &self,
        py: Python<'py>,
        p: &Bound<'py, PyAny>,
        elbow_branch: &str,
    ) -> PyResult<Arr<'py>> {
        let e = elbow(elbow_branch)?;
        let x = array(p, "p")?;
        let d = &self.inner;
        map_batch(py, &x, &[3], "(..., 3) platform positions", &[4], |i, o| {
            if let Some(th) = d.ik(&mat::<3, 1>(i), e)? {
                put(&th, &mut o[..3]);
                o[3] = 1.0;
            }
            Ok(())
        })
    }

    /// (k, 3) platform positions for the motor angles (3,), the lower first.
    fn fk<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let t = array(theta, "theta")?;
        let t = mat::<3, 1>(&t.exact(&[3], "(3,) motor angles")?);
        let sols = py_result(self.inner.fk(&t))?;
        let k = sols.len();
        new_array(
            py,
            sols.iter().flat_map(|s| s.iter().cloned()).collect(),
            &[k, 3],
        )
    }

    /// (..., 3, 3): ṗ = J θ̇ at configurations (θ, p).
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        p: &Bound<'py, PyAny>,
    ) -> PyResult<Arr<'py>> {
        let t = array(theta, "theta")?;
        let x = array(p, "p")?;
        let d = &self.inner;
        map_broadcast(
            py,
            [&t, &x],
            [&[3], &[3]],
            ["(..., 3) motor angles", "(..., 3) platform positions"],
            &[3, 3],
            |[ti, pi], o| {
                put(&d.jacobian(&mat::<3, 1>(ti), &mat::<3, 1>(pi))?, o);
                Ok(())
            },
        )
    }

    fn elbows<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let t = array(theta, "theta")?;
        let d = &self.inner;
        map_batch(py, &t, &[3], "(..., 3) motor angles", &[3, 3], |i, o| {
            for k in 0..3 {
                let e: Vector3<f64> = d.elbow(k, i[k]);
                o[3 * k..3 * k + 3].copy_from_slice(e.as_slice());
            }
            Ok(())
        })
    }

    fn singularity<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        p: &Bound<'py, PyAny>,
        tol: f64,
    ) -> PyResult<Arr<'py>> {
        check_tol(tol)?;
        let t = array(theta, "theta")?;
        let x = array(p, "p")?;
        let d = &self.inner;
        map_broadcast(
            py,
            [&t, &x],
            [&[3], &[3]],
            ["(..., 3) motor angles", "(..., 3) platform positions"],
            &[6],
            |[ti, pi], o| {
                singularity_row(&d.singularity(&mat::<3, 1>(ti), &mat::<3, 1>(pi), tol)?, o);
                Ok(())
            },
        )
    }
}

// ---------------------------------------------------------------- general loops

#[pyclass(name = "LoopChain", module = "mrkit._core", frozen, subclass)]
pub struct PyLoopChain {
    inner: LoopChain,
}

fn dmatrix<'py>(py: Python<'py>, m: &DMatrix<f64>) -> PyResult<Arr<'py>> {
    let data: Vec<f64> = (0..m.nrows())
        .flat_map(|r| (0..m.ncols()).map(move |c| m[(r, c)]))
        .collect();
    new_array(py, data, &[m.nrows(), m.ncols()])
}

impl PyLoopChain {
    fn theta(&self, theta: &Bound<'_, PyAny>) -> PyResult<DVector<f64>> {
        let n = self.inner.dof();
        let t = array(theta, "theta")?;
        Ok(DVector::from_column_slice(
            &t.exact(&[n], &format!("({n},) joint values"))?,
        ))
    }
}

#[pymethods]
impl PyLoopChain {
    #[new]
    #[pyo3(signature = (screw_axes, loops, actuated, ee_path, ee_home, planar))]
    fn py_new(
        screw_axes: &Bound<'_, PyAny>,
        loops: Vec<Vec<Step>>,
        actuated: Vec<usize>,
        ee_path: Vec<Step>,
        ee_home: &Bound<'_, PyAny>,
        planar: bool,
    ) -> PyResult<Self> {
        let s = array(screw_axes, "screw_axes")?;
        let dims = s.shape();
        if dims.len() != 2 || dims[1] != 6 {
            return Err(PyValueError::new_err(format!(
                "screw_axes: expected (n, 6) with one screw axis (omega, v) per row, got {}",
                crate::convert::fmt_shape(&dims)
            )));
        }
        let d = s.data()?;
        let screws = d.chunks(6).map(Vector6::from_column_slice).collect();
        let m = array(ee_home, "end_effector")?;
        let m = mat::<4, 4>(&m.exact(&[4, 4], "(4, 4) home pose")?);
        Ok(PyLoopChain {
            inner: py_result(LoopChain::new(screws, loops, actuated, ee_path, m, planar))?,
        })
    }

    #[getter]
    fn dof(&self) -> usize {
        self.inner.dof()
    }
    #[getter]
    fn actuated(&self) -> Vec<usize> {
        self.inner.actuated.clone()
    }
    #[getter]
    fn passive(&self) -> Vec<usize> {
        self.inner.passive.clone()
    }

    fn closure<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let h = py_result(self.inner.closure(&self.theta(theta)?))?;
        let n = h.len();
        new_array(py, h.as_slice().to_vec(), &[n])
    }

    fn constraint_jacobian<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Arr<'py>> {
        dmatrix(
            py,
            &py_result(self.inner.constraint_jacobian(&self.theta(theta)?))?,
        )
    }

    fn passive_jacobian<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Arr<'py>> {
        dmatrix(
            py,
            &py_result(self.inner.passive_jacobian(&self.theta(theta)?))?,
        )
    }

    fn forward_jacobian<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Arr<'py>> {
        dmatrix(
            py,
            &py_result(self.inner.forward_jacobian(&self.theta(theta)?))?,
        )
    }

    fn end_effector<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let t = py_result(self.inner.end_effector(&self.theta(theta)?))?;
        let mut data = vec![0.0; 16];
        put(&t, &mut data);
        new_array(py, data, &[4, 4])
    }

    /// (theta, converged, iterations, residual).
    fn solve_passive<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        tol: f64,
        max_iterations: usize,
    ) -> PyResult<(Arr<'py>, bool, usize, f64)> {
        check_tol(tol)?;
        let r = py_result(
            self.inner
                .solve_passive(&self.theta(theta)?, tol, max_iterations),
        )?;
        let n = r.theta.len();
        Ok((
            new_array(py, r.theta.as_slice().to_vec(), &[n])?,
            r.converged,
            r.iterations,
            r.residual,
        ))
    }

    fn singularity<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        tol: f64,
    ) -> PyResult<Arr<'py>> {
        check_tol(tol)?;
        let s = py_result(self.inner.singularity(&self.theta(theta)?, tol))?;
        let mut o = vec![0.0; 6];
        singularity_row(&s, &mut o);
        new_array(py, o, &[6])
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyLoopChain>()?;
    m.add_class::<PyStewartGough>()?;
    m.add_class::<PyFourBar>()?;
    m.add_class::<PyThreeRpr>()?;
    m.add_class::<PyThreeRrr>()?;
    m.add_class::<PyDelta>()?;
    Ok(())
}
