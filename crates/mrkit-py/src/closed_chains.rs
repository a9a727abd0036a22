//! Bindings of `mrkit::closed_chains` (book chapter 7): the Stewart-Gough platform, the
//! four-bar linkage, the 3×RPR and 3×RRR platforms, the Delta robot and general loops as frozen
//! classes of `mrkit._core`, wrapped by `mrkit.closed_chains`. Every configuration-taking
//! method is batched over leading axes through [`each`] (the shared [`batch_call`]: arguments
//! with equal batch shapes, or none, which is then shared). Results that are several arrays come
//! packed in one trailing axis and are split in Python; forward kinematics with a variable
//! number k of assembly modes comes padded: `(..., 1 + K·d)` = k, then K slots of d numbers,
//! the first k filled, the rest zero.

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
use pyo3::prelude::*;

use crate::batch::{Arg, Arr, batch_call};
use crate::convert::{array, fmt_shape, mat, new_array, put};
use crate::errors::{arg_error, py_result, shape_error};

const TRANS4: &str = "(..., 4, 4) platform poses T_sb";
const POSE3: &str = "(..., 3) poses (phi, x, y)";
const ANGLES3: &str = "(..., 3) actuated angles";
const MOTORS3: &str = "(..., 3) motor angles";
const POS3: &str = "(..., 3) platform positions";

/// Most assembly modes of the 3×RPR (and so of the 3×RRR): the real roots of a sextic.
const RPR_MODES: usize = 6;
/// Most assembly modes of the Delta: two sphere intersections.
const DELTA_MODES: usize = 2;

/// Map `f` over the common batch of `args`: one element of each argument in, one output
/// element of shape `out` filled (zero-initialised).
fn each<'py, const K: usize>(
    py: Python<'py>,
    args: [Arg<'_, 'py>; K],
    out: &[usize],
    f: impl Fn([&[f64]; K], &mut [f64]) -> mrkit::Result<()> + Sync,
) -> PyResult<Arr<'py>> {
    batch_call(py, args, None, out, |_, a, _, o| {
        o.fill(0.0);
        f(a, o)
    })
}

/// Write up to `cap` solutions of `D` numbers into `o` as `[k, s_0, s_1, ...]`.
fn padded<const D: usize>(sols: &[nalgebra::SVector<f64, D>], cap: usize, o: &mut [f64]) {
    let k = sols.len().min(cap);
    o[0] = k as f64;
    for (s, slot) in sols.iter().take(k).zip(o[1..].chunks_mut(D)) {
        slot.copy_from_slice(s.as_slice());
    }
}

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
        return Err(arg_error(
            "tol",
            format!("expected a relative tolerance in (0, 1), got {tol}"),
        ));
    }
    Ok(())
}

fn pose(ti: &[f64]) -> mrkit::Result<Matrix4<f64>> {
    let t = mat::<4, 4>(ti);
    se3::check(&t, "T")?;
    Ok(t)
}

fn v3(x: &[f64]) -> Vector3<f64> {
    mat::<3, 1>(x)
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
        let sg = &self.inner;
        each(py, [Arg::new(T, "T", &[4, 4], TRANS4)], &[6], |[t], o| {
            put(&sg.ik(&pose(t)?), o);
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
        let sg = &self.inner;
        let opts = NewtonOptions {
            tol,
            max_iterations,
        };
        each(
            py,
            [
                Arg::new(lengths, "lengths", &[6], "(..., 6) leg lengths"),
                Arg::new(guess, "guess", &[4, 4], "(..., 4, 4) initial poses"),
            ],
            &[19],
            |[l, g], o| {
                let r = sg.fk(&mat::<6, 1>(l), &mat::<4, 4>(g), &opts)?;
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
        let set = py_result(py.detach(|| sg.fk_solutions(&l, starts, seed)))?;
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
        let sg = &self.inner;
        each(
            py,
            [Arg::new(T, "T", &[4, 4], TRANS4)],
            &[6, 6],
            |[t], o| {
                let t = pose(t)?;
                let j = if body {
                    sg.inverse_jacobian_body(&t)
                } else {
                    sg.inverse_jacobian_space(&t)
                };
                put(&j, o);
                Ok(())
            },
        )
    }

    /// The forward Jacobian `J` (..., 6, 6): V = J l̇.
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        T: &Bound<'py, PyAny>,
        body: bool,
    ) -> PyResult<Arr<'py>> {
        let sg = &self.inner;
        each(
            py,
            [Arg::new(T, "T", &[4, 4], TRANS4)],
            &[6, 6],
            |[t], o| {
                put(&sg.jacobian(&pose(t)?, body)?, o);
                Ok(())
            },
        )
    }

    /// The platform wrench (..., 6) produced by leg forces (..., 6).
    fn wrench<'py>(
        &self,
        py: Python<'py>,
        T: &Bound<'py, PyAny>,
        forces: &Bound<'py, PyAny>,
        body: bool,
    ) -> PyResult<Arr<'py>> {
        let sg = &self.inner;
        each(
            py,
            [
                Arg::new(T, "T", &[4, 4], TRANS4),
                Arg::new(forces, "forces", &[6], "(..., 6) leg forces"),
            ],
            &[6],
            |[t, f], o| {
                put(&sg.wrench(&pose(t)?, &mat::<6, 1>(f), body), o);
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
        let sg = &self.inner;
        each(
            py,
            [
                Arg::new(T, "T", &[4, 4], TRANS4),
                Arg::new(wrench, "wrench", &[6], "(..., 6) wrenches (m, f)"),
            ],
            &[6],
            |[t, f], o| {
                put(&sg.leg_forces(&pose(t)?, &mat::<6, 1>(f), body)?, o);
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
        let sg = &self.inner;
        each(py, [Arg::new(T, "T", &[4, 4], TRANS4)], &[6], |[t], o| {
            singularity_row(&sg.singularity(&pose(t)?, tol)?, o);
            Ok(())
        })
    }
}

// ---------------------------------------------------------------- four-bar

#[pyclass(name = "FourBar", module = "mrkit._core", frozen, subclass)]
pub struct PyFourBar {
    inner: FourBar,
}

const JOINTS3: &str = "(..., 3) joint angles (theta2, theta3, theta4)";

fn four(t: &[f64]) -> [f64; 3] {
    [t[0], t[1], t[2]]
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
        let fb = &self.inner;
        each(
            py,
            [Arg::new(theta, "theta", &[], "input angles")],
            &[5],
            |[t], o| {
                if let Some(s) = fb.fk(t[0])? {
                    o[..5].copy_from_slice(&[
                        s[0].theta_coupler,
                        s[0].theta_output,
                        s[1].theta_coupler,
                        s[1].theta_output,
                        1.0,
                    ]);
                }
                Ok(())
            },
        )
    }

    /// (..., 5): branch 0 (θ₂, θ₃), branch 1 (θ₂, θ₃), reachable, for output angles θ₄.
    fn ik<'py>(&self, py: Python<'py>, theta_output: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let fb = &self.inner;
        let arg = Arg::new(theta_output, "theta_output", &[], "output angles");
        each(py, [arg], &[5], |[t], o| {
            if let Some(s) = fb.ik(t[0])? {
                o[..5].copy_from_slice(&[s[0].0, s[0].1, s[1].0, s[1].1, 1.0]);
            }
            Ok(())
        })
    }

    /// (..., 3) joint angles (θ₂, θ₃, θ₄) → (..., 2) loop-closure residuals.
    fn closure<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let fb = &self.inner;
        each(
            py,
            [Arg::new(theta, "theta", &[3], JOINTS3)],
            &[2],
            |[t], o| {
                put(&fb.closure(&four(t)), o);
                Ok(())
            },
        )
    }

    /// (..., 3) joint angles → (..., 2, 3) constraint Jacobian ∂h/∂(θ₂, θ₃, θ₄).
    fn constraint_jacobian<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Arr<'py>> {
        let fb = &self.inner;
        each(
            py,
            [Arg::new(theta, "theta", &[3], JOINTS3)],
            &[2, 3],
            |[t], o| {
                put(&fb.constraint_jacobian(&four(t)), o);
                Ok(())
            },
        )
    }

    /// (..., 3) joint angles → (..., 2) (dθ₃/dθ₂, dθ₄/dθ₂).
    fn jacobian<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let fb = &self.inner;
        each(
            py,
            [Arg::new(theta, "theta", &[3], JOINTS3)],
            &[2],
            |[t], o| {
                let asm = Assembly {
                    theta_coupler: t[1],
                    theta_output: t[2],
                };
                let (d3, d4) = fb.jacobian(t[0], &asm)?;
                o[0] = d3;
                o[1] = d4;
                Ok(())
            },
        )
    }

    fn singularity<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        tol: f64,
    ) -> PyResult<Arr<'py>> {
        check_tol(tol)?;
        let fb = &self.inner;
        each(
            py,
            [Arg::new(theta, "theta", &[3], JOINTS3)],
            &[6],
            |[t], o| {
                singularity_row(&fb.singularity(&four(t), tol)?, o);
                Ok(())
            },
        )
    }
}

// ---------------------------------------------------------------- 3×RPR

#[pyclass(name = "ThreeRPR", module = "mrkit._core", frozen, subclass)]
pub struct PyThreeRpr {
    inner: ThreeRpr,
}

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
        let m = &self.inner;
        each(py, [Arg::new(pose, "pose", &[3], POSE3)], &[3], |[x], o| {
            put(&m.ik(&v3(x)), o);
            Ok(())
        })
    }

    /// Every real assembly mode, padded: (..., 19) = k, then 6 poses (φ, x, y).
    fn fk_modes<'py>(&self, py: Python<'py>, lengths: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let m = &self.inner;
        let arg = Arg::new(lengths, "lengths", &[3], "(..., 3) leg lengths");
        each(py, [arg], &[1 + 3 * RPR_MODES], |[l], o| {
            padded(&m.fk_all(&v3(l))?, RPR_MODES, o);
            Ok(())
        })
    }

    /// The eliminant f(φ) (...,) for fixed leg lengths (3,).
    fn eliminant<'py>(
        &self,
        py: Python<'py>,
        phi: &Bound<'py, PyAny>,
        lengths: &Bound<'py, PyAny>,
    ) -> PyResult<Arr<'py>> {
        let l = array(lengths, "lengths")?;
        let l = v3(&l.exact(&[3], "(3,) leg lengths")?);
        let m = &self.inner;
        each(py, [Arg::new(phi, "phi", &[], "angles")], &[], |[x], o| {
            o[0] = m.eliminant(x[0], &l);
            Ok(())
        })
    }

    fn inverse_jacobian<'py>(
        &self,
        py: Python<'py>,
        pose: &Bound<'py, PyAny>,
    ) -> PyResult<Arr<'py>> {
        let m = &self.inner;
        each(
            py,
            [Arg::new(pose, "pose", &[3], POSE3)],
            &[3, 3],
            |[x], o| {
                put(&m.inverse_jacobian(&v3(x)), o);
                Ok(())
            },
        )
    }

    fn jacobian<'py>(&self, py: Python<'py>, pose: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let m = &self.inner;
        each(
            py,
            [Arg::new(pose, "pose", &[3], POSE3)],
            &[3, 3],
            |[x], o| {
                put(&m.jacobian(&v3(x))?, o);
                Ok(())
            },
        )
    }

    fn singularity<'py>(
        &self,
        py: Python<'py>,
        pose: &Bound<'py, PyAny>,
        tol: f64,
    ) -> PyResult<Arr<'py>> {
        check_tol(tol)?;
        let m = &self.inner;
        each(py, [Arg::new(pose, "pose", &[3], POSE3)], &[6], |[x], o| {
            singularity_row(&m.singularity(&v3(x), tol)?, o);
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
            return Err(arg_error(
                "branches",
                format!("expected three 0/1 values, got {branches:?}"),
            ));
        }
        let m = &self.inner;
        each(py, [Arg::new(pose, "pose", &[3], POSE3)], &[4], |[x], o| {
            if let Some(th) = m.ik(&v3(x), branches)? {
                put(&th, &mut o[..3]);
                o[3] = 1.0;
            }
            Ok(())
        })
    }

    /// Every real assembly mode, padded: (..., 19) = k, then 6 poses (φ, x, y).
    fn fk_modes<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let m = &self.inner;
        let arg = Arg::new(theta, "theta", &[3], ANGLES3);
        each(py, [arg], &[1 + 3 * RPR_MODES], |[t], o| {
            padded(&m.fk_all(&v3(t))?, RPR_MODES, o);
            Ok(())
        })
    }

    fn elbows<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let m = &self.inner;
        each(
            py,
            [Arg::new(theta, "theta", &[3], ANGLES3)],
            &[3, 2],
            |[t], o| {
                for (e, slot) in m.elbows(&v3(t)).iter().zip(o.chunks_mut(2)) {
                    slot.copy_from_slice(e.as_slice());
                }
                Ok(())
            },
        )
    }

    /// (..., 2, 3, 3): A and B of the differentiated closures `A ẋ = B θ̇`.
    fn closure_jacobians<'py>(
        &self,
        py: Python<'py>,
        pose: &Bound<'py, PyAny>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Arr<'py>> {
        let m = &self.inner;
        each(
            py,
            [
                Arg::new(pose, "pose", &[3], POSE3),
                Arg::new(theta, "theta", &[3], ANGLES3),
            ],
            &[2, 3, 3],
            |[x, t], o| {
                let (a, b) = m.closure_jacobians(&v3(x), &v3(t));
                put(&a, &mut o[..9]);
                put(&b, &mut o[9..]);
                Ok(())
            },
        )
    }

    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        pose: &Bound<'py, PyAny>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Arr<'py>> {
        let m = &self.inner;
        each(
            py,
            [
                Arg::new(pose, "pose", &[3], POSE3),
                Arg::new(theta, "theta", &[3], ANGLES3),
            ],
            &[3, 3],
            |[x, t], o| {
                put(&m.jacobian(&v3(x), &v3(t))?, o);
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
        let m = &self.inner;
        each(
            py,
            [
                Arg::new(pose, "pose", &[3], POSE3),
                Arg::new(theta, "theta", &[3], ANGLES3),
            ],
            &[6],
            |[x, t], o| {
                singularity_row(&m.singularity(&v3(x), &v3(t), tol)?, o);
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
        _ => Err(arg_error(
            "elbow",
            format!("expected 'out' or 'in', got {s:?}"),
        )),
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
        let d = &self.inner;
        each(py, [Arg::new(p, "p", &[3], POS3)], &[4], |[x], o| {
            if let Some(th) = d.ik(&v3(x), e)? {
                put(&th, &mut o[..3]);
                o[3] = 1.0;
            }
            Ok(())
        })
    }

    /// Both assemblies, padded: (..., 7) = k, then 2 platform positions, the lower first.
    fn fk_modes<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let d = &self.inner;
        let arg = Arg::new(theta, "theta", &[3], MOTORS3);
        each(py, [arg], &[1 + 3 * DELTA_MODES], |[t], o| {
            padded(&d.fk(&v3(t))?, DELTA_MODES, o);
            Ok(())
        })
    }

    /// (..., 3, 3): ṗ = J θ̇ at configurations (θ, p).
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        p: &Bound<'py, PyAny>,
    ) -> PyResult<Arr<'py>> {
        let d = &self.inner;
        each(
            py,
            [
                Arg::new(theta, "theta", &[3], MOTORS3),
                Arg::new(p, "p", &[3], POS3),
            ],
            &[3, 3],
            |[t, x], o| {
                put(&d.jacobian(&v3(t), &v3(x))?, o);
                Ok(())
            },
        )
    }

    fn elbows<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let d = &self.inner;
        each(
            py,
            [Arg::new(theta, "theta", &[3], MOTORS3)],
            &[3, 3],
            |[t], o| {
                for (k, slot) in o.chunks_mut(3).enumerate() {
                    slot.copy_from_slice(d.elbow(k, t[k]).as_slice());
                }
                Ok(())
            },
        )
    }

    fn singularity<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        p: &Bound<'py, PyAny>,
        tol: f64,
    ) -> PyResult<Arr<'py>> {
        check_tol(tol)?;
        let d = &self.inner;
        each(
            py,
            [
                Arg::new(theta, "theta", &[3], MOTORS3),
                Arg::new(p, "p", &[3], POS3),
            ],
            &[6],
            |[t, x], o| {
                singularity_row(&d.singularity(&v3(t), &v3(x), tol)?, o);
                Ok(())
            },
        )
    }
}

// ---------------------------------------------------------------- general loops

#[pyclass(name = "LoopChain", module = "mrkit._core", frozen, subclass)]
pub struct PyLoopChain {
    inner: LoopChain,
    /// "(..., n) joint values", the shape label of every joint argument.
    what: String,
}

/// Copy a column-major `DMatrix` row by row into `o`.
fn put_dmatrix(m: &DMatrix<f64>, o: &mut [f64]) {
    let c = m.ncols();
    for (r, row) in o.chunks_mut(c.max(1)).take(m.nrows()).enumerate() {
        for (k, v) in row.iter_mut().enumerate() {
            *v = m[(r, k)];
        }
    }
}

impl PyLoopChain {
    /// Map `f` over a `(..., n)` joint array to outputs `(..., *out)`.
    fn map<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        out: &[usize],
        f: impl Fn(&DVector<f64>, &mut [f64]) -> mrkit::Result<()> + Sync,
    ) -> PyResult<Arr<'py>> {
        let n = self.inner.dof();
        let arg = Arg::new(theta, "theta", std::slice::from_ref(&n), &self.what);
        each(py, [arg], out, |[t], o| {
            f(&DVector::from_column_slice(t), o)
        })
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
            return Err(shape_error(
                "screw_axes",
                "(n, 6) with one screw axis (omega, v) per row",
                fmt_shape(&dims),
            ));
        }
        let d = s.data()?;
        let screws = d.chunks(6).map(Vector6::from_column_slice).collect();
        let m = array(ee_home, "end_effector")?;
        let m = mat::<4, 4>(&m.exact(&[4, 4], "(4, 4) home pose")?);
        let inner = py_result(LoopChain::new(screws, loops, actuated, ee_path, m, planar))?;
        let what = format!("(..., {}) joint values", inner.dof());
        Ok(PyLoopChain { inner, what })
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

    /// (..., m) stacked closure residuals.
    fn closure<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let lc = &self.inner;
        self.map(py, theta, &[lc.constraint_rows()], |t, o| {
            o.copy_from_slice(lc.closure(t)?.as_slice());
            Ok(())
        })
    }

    /// (..., m, n): H.
    fn constraint_jacobian<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Arr<'py>> {
        let lc = &self.inner;
        self.map(py, theta, &[lc.constraint_rows(), lc.dof()], |t, o| {
            put_dmatrix(&lc.constraint_jacobian(t)?, o);
            Ok(())
        })
    }

    /// (..., n_p, n_a): dθ_p/dθ_a.
    fn passive_jacobian<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Arr<'py>> {
        let lc = &self.inner;
        let shape = [lc.passive.len(), lc.actuated.len()];
        self.map(py, theta, &shape, |t, o| {
            put_dmatrix(&lc.passive_jacobian(t)?, o);
            Ok(())
        })
    }

    /// (..., 6, n_a): J_a.
    fn forward_jacobian<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Arr<'py>> {
        let lc = &self.inner;
        self.map(py, theta, &[6, lc.actuated.len()], |t, o| {
            put_dmatrix(&lc.forward_jacobian(t)?, o);
            Ok(())
        })
    }

    /// (..., 4, 4) end-effector poses.
    fn end_effector<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let lc = &self.inner;
        self.map(py, theta, &[4, 4], |t, o| {
            put(&lc.end_effector(t)?, o);
            Ok(())
        })
    }

    /// (..., n + 3): theta, converged, iterations, residual.
    fn solve_passive<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        tol: f64,
        max_iterations: usize,
    ) -> PyResult<Arr<'py>> {
        check_tol(tol)?;
        let lc = &self.inner;
        let n = lc.dof();
        self.map(py, theta, &[n + 3], |t, o| {
            let r = lc.solve_passive(t, tol, max_iterations)?;
            o[..n].copy_from_slice(r.theta.as_slice());
            o[n] = r.converged as u8 as f64;
            o[n + 1] = r.iterations as f64;
            o[n + 2] = r.residual;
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
        let lc = &self.inner;
        self.map(py, theta, &[6], |t, o| {
            singularity_row(&lc.singularity(t, tol)?, o);
            Ok(())
        })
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
