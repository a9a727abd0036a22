//! Bindings of the core's `kinematics` domain (book chapters 4 to 6): the kinematics methods of
//! `OpenChain`. The drop-in's chapters 4 to 6 are `mr_kinematics.rs`.

use std::time::Duration;

use mrkit::kinematics::{fk, ik, jacobian, manipulability};
use mrkit::model::OpenChain;
use nalgebra::{Matrix4, Vector3, Vector6};
use pyo3::prelude::*;

use crate::batch::{Arr, theta_map};
use crate::chain::{PyOpenChain, transform};
use crate::convert::{
    array, count, count_usize, flag, fmt_shape, mat, put, real, real_opt, text_or,
};
use crate::errors::{arg_error, py_result, shape_error, to_py};
use crate::ik_result::{PyIkResult, row_width, write_row};
use crate::label_table;
use crate::parallel::{Cost, fill_chunks};

thread_local! {
    static IK_WS: std::cell::RefCell<ik::IkWorkspace> = std::cell::RefCell::new(ik::IkWorkspace::new(0));
}

/// The options of `OpenChain.ik` from its Python arguments (`None`: the default of
/// [`ik::IkOptions`]): the counts through [`count_usize`], the flags through [`flag`], the
/// timeout through [`timeout_arg`].
#[allow(clippy::too_many_arguments)]
pub(crate) fn ik_options(
    tol_orientation: Option<&Bound<'_, PyAny>>,
    tol_position: Option<&Bound<'_, PyAny>>,
    position_only: Option<&Bound<'_, PyAny>>,
    respect_limits: Option<&Bound<'_, PyAny>>,
    max_iterations_per_start: Option<&Bound<'_, PyAny>>,
    max_iterations: Option<&Bound<'_, PyAny>>,
    max_restarts: Option<&Bound<'_, PyAny>>,
    seed: Option<&Bound<'_, PyAny>>,
    timeout: Option<&Bound<'_, PyAny>>,
) -> PyResult<ik::IkOptions> {
    let d = ik::IkOptions::default();
    let flag_or = |o: Option<&Bound<'_, PyAny>>, name, v| o.map_or(Ok(v), |o| flag(o, name));
    let count_or =
        |o: Option<&Bound<'_, PyAny>>, name, min, v| o.map_or(Ok(v), |o| count_usize(o, name, min));
    let tol_or = |o: Option<&Bound<'_, PyAny>>, name, v| o.map_or(Ok(v), |o| real(o, name));
    let opts = ik::IkOptions {
        tol_orientation: tol_or(tol_orientation, "tol_orientation", d.tol_orientation)?,
        tol_position: tol_or(tol_position, "tol_position", d.tol_position)?,
        position_only: flag_or(position_only, "position_only", d.position_only)?,
        respect_limits: flag_or(respect_limits, "respect_limits", d.respect_limits)?,
        max_iterations_per_start: count_or(
            max_iterations_per_start,
            "max_iterations_per_start",
            1,
            d.max_iterations_per_start,
        )?,
        max_iterations: count_or(max_iterations, "max_iterations", 0, d.max_iterations)?,
        max_restarts: count_or(max_restarts, "max_restarts", 0, d.max_restarts)?,
        seed: seed.map_or(Ok(d.seed), |o| count(o, "seed", 0))?,
        timeout: timeout_arg(real_opt(timeout, "timeout")?)?,
    };
    py_result(opts.validate())?;
    Ok(opts)
}

/// A wall-time budget in seconds: `None` or one too large for a `Duration` (1e308) is no limit;
/// zero, negative and NaN budgets are refused.
fn timeout_arg(timeout: Option<f64>) -> PyResult<Option<Duration>> {
    match timeout {
        None => Ok(None),
        Some(t) if t > 0.0 => Ok(Duration::try_from_secs_f64(t).ok()),
        Some(t) => Err(arg_error(
            "timeout",
            format!("expected a positive number of seconds or None, got {t}"),
        )),
    }
}

label_table!(
    /// Joint-value labels "(..., n) joint values (n = n joints)".
    fn theta_what(n) => "(..., {n}) joint values (n = {n} joints)"
);

pub(crate) fn write_columns<const R: usize>(cols: &[nalgebra::SVector<f64, R>], out: &mut [f64]) {
    let n = cols.len();
    for (j, c) in cols.iter().enumerate() {
        for i in 0..R {
            out[i * n + j] = c[i];
        }
    }
}

/// Run `f` on n scratch Jacobian columns: on the stack for up to 16 joints (no allocation per
/// batch element), on the heap beyond.
#[inline]
fn with_cols<R>(n: usize, f: impl FnOnce(&mut [Vector6<f64>]) -> R) -> R {
    if n <= 16 {
        let mut buf = [Vector6::zeros(); 16];
        f(&mut buf[..n])
    } else {
        f(&mut vec![Vector6::zeros(); n])
    }
}

#[derive(Clone, Copy)]
enum Frame {
    Space,
    Body,
}

fn parse_frame(frame: &str) -> PyResult<Frame> {
    match frame {
        "space" | "s" => Ok(Frame::Space),
        "body" | "b" => Ok(Frame::Body),
        _ => Err(arg_error(
            "frame",
            format!("expected 'space' or 'body', got '{frame}'"),
        )),
    }
}

fn jac_into(c: &OpenChain, f: Frame, th: &[f64], cols: &mut [Vector6<f64>]) -> mrkit::Result<()> {
    match f {
        Frame::Space => jacobian::jacobian_space(c, th, cols),
        Frame::Body => jacobian::jacobian_body(c, th, cols),
    }
}

#[pymethods]
impl PyOpenChain {
    /// End-effector pose `T_sb(θ)` by the space product of exponentials (eq. 4.14):
    /// (..., n) -> (..., 4, 4).
    fn fk<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let n = self.n();
        let c = &self.inner;
        theta_map(py, theta, n, &theta_what(n), &[4, 4], |i, o| {
            put(&fk::fk_space_unchecked(c, i), o);
            Ok(())
        })
    }

    /// `T_sb(θ)` by the body product of exponentials (eq. 4.16): (..., n) -> (..., 4, 4).
    fn fk_body<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let n = self.n();
        let c = &self.inner;
        theta_map(py, theta, n, &theta_what(n), &[4, 4], |i, o| {
            put(&fk::fk_body(c, i)?, o);
            Ok(())
        })
    }

    /// Poses of the n link frames and of the end-effector: (..., n) -> (..., n + 1, 4, 4).
    fn link_frames<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        let n = self.n();
        let c = &self.inner;
        theta_map(py, theta, n, &theta_what(n), &[n + 1, 4, 4], |i, o| {
            let mut frames = vec![Matrix4::zeros(); n + 1];
            fk::link_frames(c, i, &mut frames)?;
            for (k, f) in frames.iter().enumerate() {
                put(f, &mut o[16 * k..16 * (k + 1)]);
            }
            Ok(())
        })
    }

    /// Space Jacobian `J_s(θ)` (eq. 5.11): (..., n) -> (..., 6, n).
    fn jacobian_space<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Arr<'py>> {
        self.jac(py, theta, Frame::Space)
    }

    /// Body Jacobian `J_b(θ)` (eq. 5.18): (..., n) -> (..., 6, n).
    fn jacobian_body<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>) -> PyResult<Arr<'py>> {
        self.jac(py, theta, Frame::Body)
    }

    /// Geometric Jacobian of the end-effector origin, `ṗ_sb = J_p θ̇`: (..., n) -> (..., 3, n).
    fn jacobian_position<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Arr<'py>> {
        let n = self.n();
        let c = &self.inner;
        theta_map(py, theta, n, &theta_what(n), &[3, n], |i, o| {
            let mut scratch = vec![Vector6::zeros(); n];
            let mut cols = vec![Vector3::zeros(); n];
            jacobian::jacobian_position(c, i, &mut scratch, &mut cols)?;
            write_columns(&cols, o);
            Ok(())
        })
    }

    /// Singular values of `J_s` or `J_b`, largest first: (..., n) -> (..., min(6, n)).
    // `frame` through the named string converter (default "space").
    #[pyo3(signature = (theta, frame=None), text_signature = "($self, theta, frame=\"space\")")]
    fn singular_values<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        frame: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Arr<'py>> {
        let f = parse_frame(&text_or(frame, "frame", "space")?)?;
        let n = self.n();
        let c = &self.inner;
        theta_map(py, theta, n, &theta_what(n), &[n.min(6)], |i, o| {
            let mut cols = vec![Vector6::zeros(); n];
            jac_into(c, f, i, &mut cols)?;
            o.copy_from_slice(&manipulability::singular_values(&cols));
            Ok(())
        })
    }

    /// Rank of the Jacobian at θ (the same in both frames): singular values above `tol`
    /// (default σ_max · max(6, n) · ε).
    #[pyo3(signature = (theta, tol=None))]
    fn rank(&self, theta: &Bound<'_, PyAny>, tol: Option<&Bound<'_, PyAny>>) -> PyResult<usize> {
        let tol = real_opt(tol, "tol")?;
        let th = self.theta1(theta)?;
        let mut cols = vec![Vector6::zeros(); self.n()];
        py_result(jacobian::jacobian_space(&self.inner, &th, &mut cols))?;
        py_result(manipulability::rank(&cols, tol))
    }

    /// Whether θ is a singularity: rank J(θ) < min(6, n) (section 5.3).
    #[pyo3(signature = (theta, tol=None))]
    fn is_singular(
        &self,
        theta: &Bound<'_, PyAny>,
        tol: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<bool> {
        Ok(self.rank(theta, tol)? < self.n().min(6))
    }

    /// Ellipsoid data, packed (..., 18): semi-axes (3), directions (3×3 row-major, columns are
    /// axes), eigenvalues of J Jᵀ (3), μ1, μ2, μ3. `part` is "angular", "linear" or
    /// "position" (the position Jacobian; `frame` ignored).
    // `frame`, `part`, `force` through the named converters (defaults shown by the signature).
    #[pyo3(signature = (theta, frame=None, part=None, force=None),
        text_signature = "($self, theta, frame=\"space\", part=\"angular\", force=False)")]
    fn _ellipsoid<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
        frame: Option<&Bound<'py, PyAny>>,
        part: Option<&Bound<'py, PyAny>>,
        force: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Arr<'py>> {
        let f = parse_frame(&text_or(frame, "frame", "space")?)?;
        let part = text_or(part, "part", "angular")?;
        let force = force.map_or(Ok(false), |o| flag(o, "force"))?;
        let rows = match part.as_str() {
            "angular" => 0,
            "linear" => 3,
            "position" => 6,
            _ => {
                return Err(arg_error(
                    "part",
                    format!("expected 'angular', 'linear' or 'position', got '{part}'"),
                ));
            }
        };
        let n = self.n();
        let c = &self.inner;
        theta_map(py, theta, n, &theta_what(n), &[18], |i, o| {
            let mut cols = vec![Vector6::zeros(); n];
            let mut block = vec![Vector3::zeros(); n];
            if rows == 6 {
                jacobian::jacobian_position(c, i, &mut cols, &mut block)?;
            } else {
                jac_into(c, f, i, &mut cols)?;
                for (b, col) in block.iter_mut().zip(&cols) {
                    *b = Vector3::new(col[rows], col[rows + 1], col[rows + 2]);
                }
            }
            let e = manipulability::ellipsoid(&block, force);
            o[..3].copy_from_slice(e.semi_axes.as_slice());
            put(&e.directions, &mut o[3..12]);
            o[12..15].copy_from_slice(e.eigenvalues.as_slice());
            o[15] = e.mu1;
            o[16] = e.mu2;
            o[17] = e.mu3;
            Ok(())
        })
    }

    /// Robust IK for one (4, 4) target, the fast path of `OpenChain.ik`: the same options as
    /// `_ik`, positional; returns the `IKResult` (Python scalars).
    #[allow(non_snake_case, clippy::too_many_arguments)]
    fn _ik1<'py>(
        &self,
        py: Python<'py>,
        T_target: &Bound<'py, PyAny>,
        theta0: Option<&Bound<'py, PyAny>>,
        tol_orientation: &Bound<'py, PyAny>,
        tol_position: &Bound<'py, PyAny>,
        position_only: &Bound<'py, PyAny>,
        respect_limits: &Bound<'py, PyAny>,
        max_iterations_per_start: &Bound<'py, PyAny>,
        max_iterations: &Bound<'py, PyAny>,
        max_restarts: &Bound<'py, PyAny>,
        seed: &Bound<'py, PyAny>,
        timeout: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyIkResult>> {
        let n = self.n();
        let opts = ik_options(
            Some(tol_orientation),
            Some(tol_position),
            Some(position_only),
            Some(respect_limits),
            Some(max_iterations_per_start),
            Some(max_iterations),
            Some(max_restarts),
            Some(seed),
            timeout,
        )?;
        let target = transform(T_target, "T_target")?;
        let guess = match theta0 {
            None => None,
            Some(o) => {
                let a = array(o, "theta0")?;
                let s = a.dims();
                if s != [n] {
                    return Err(shape_error(
                        "theta0",
                        format!("({n},) or one guess per target ({n},)"),
                        fmt_shape(s),
                    ));
                }
                Some(a.data()?.into_owned())
            }
        };
        let c = &self.inner;
        let r = IK_WS
            .with(|ws| ik::ik(c, &target, guess.as_deref(), &opts, &mut ws.borrow_mut()))
            .map_err(to_py)?;
        PyIkResult::one(py, r, false)
    }

    /// Robust IK, batched over targets (..., 4, 4). Returns the `IKResult`: arrays with the
    /// batch shape (θ (..., n)), Python scalars for one (4, 4) target.
    // The count and flag arguments are taken as Python objects (their converters name the
    // argument in every error), with their defaults filled in here and shown by the text
    // signature.
    #[pyo3(signature = (T_target, theta0=None, tol_orientation=None, tol_position=None,
        position_only=None, respect_limits=None, max_iterations_per_start=None,
        max_iterations=None, max_restarts=None, seed=None, timeout=None),
        text_signature = "($self, T_target, theta0=None, tol_orientation=1e-9, \
        tol_position=1e-9, position_only=False, respect_limits=True, \
        max_iterations_per_start=60, max_iterations=3000, max_restarts=100, seed=0, \
        timeout=None)")]
    #[allow(non_snake_case, clippy::too_many_arguments)]
    fn _ik<'py>(
        &self,
        py: Python<'py>,
        T_target: &Bound<'py, PyAny>,
        theta0: Option<&Bound<'py, PyAny>>,
        tol_orientation: Option<&Bound<'py, PyAny>>,
        tol_position: Option<&Bound<'py, PyAny>>,
        position_only: Option<&Bound<'py, PyAny>>,
        respect_limits: Option<&Bound<'py, PyAny>>,
        max_iterations_per_start: Option<&Bound<'py, PyAny>>,
        max_iterations: Option<&Bound<'py, PyAny>>,
        max_restarts: Option<&Bound<'py, PyAny>>,
        seed: Option<&Bound<'py, PyAny>>,
        timeout: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyIkResult>> {
        let n = self.n();
        let opts = ik_options(
            tol_orientation,
            tol_position,
            position_only,
            respect_limits,
            max_iterations_per_start,
            max_iterations,
            max_restarts,
            seed,
            timeout,
        )?;
        let t = array(T_target, "T_target")?;
        let batch = t.batch_shape(&[4, 4], "(..., 4, 4) target transforms")?;
        let count: usize = batch.iter().product();
        let tdata = t.data()?;
        let th0: Option<(Vec<f64>, bool)> = match theta0 {
            None => None,
            Some(o) => {
                let a = array(o, "theta0")?;
                let s = a.shape();
                if s == [n] {
                    Some((a.data()?.to_vec(), false))
                } else if s.len() == batch.len() + 1
                    && s[..batch.len()] == batch[..]
                    && s[batch.len()] == n
                {
                    Some((a.data()?.to_vec(), true))
                } else {
                    return Err(shape_error(
                        "theta0",
                        format!(
                            "({n},) or one guess per target {}",
                            fmt_shape(&[batch.clone(), vec![n]].concat())
                        ),
                        fmt_shape(&s),
                    ));
                }
            }
        };
        let c = &self.inner;
        let width = row_width(n);
        let mut out = vec![0.0; count * width];
        let solve = |k: usize, o: &mut [f64], ws: &mut ik::IkWorkspace| -> mrkit::Result<()> {
            let target: Matrix4<f64> = mat::<4, 4>(&tdata[16 * k..16 * (k + 1)]);
            let guess = th0
                .as_ref()
                .map(|(v, per)| if *per { &v[n * k..n * (k + 1)] } else { &v[..] });
            let mut o_k = opts.clone();
            o_k.seed = opts.seed.wrapping_add(k as u64);
            write_row(o, &ik::ik(c, &target, guess, &o_k, ws)?, false);
            Ok(())
        };
        let run = |out: &mut [f64]| -> mrkit::Result<()> {
            fill_chunks(count, width, Cost::Iterative, out, |k0, o| {
                let mut ws = ik::IkWorkspace::new(n);
                o.chunks_mut(width)
                    .enumerate()
                    .try_for_each(|(j, o)| solve(k0 + j, o, &mut ws))
            })
        };
        let res = if count > 1 {
            py.detach(|| run(&mut out))
        } else {
            run(&mut out)
        };
        res.map_err(to_py)?;
        PyIkResult::from_rows(py, &out, n, &batch)
    }
}

impl PyOpenChain {
    fn jac<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>, f: Frame) -> PyResult<Arr<'py>> {
        let n = self.n();
        let c = &self.inner;
        theta_map(py, theta, n, &theta_what(n), &[6, n], |i, o| {
            with_cols(n, |cols| {
                jac_into(c, f, i, cols)?;
                write_columns(cols, o);
                Ok(())
            })
        })
    }

    /// One joint vector of length n.
    fn theta1(&self, theta: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
        let n = self.n();
        let a = array(theta, "theta")?;
        Ok(a.exact(&[n], &format!("({n},) joint values"))?.to_vec())
    }
}

pub fn register(_m: &Bound<'_, PyModule>) -> PyResult<()> {
    Ok(())
}
