//! Bindings of the group operations that SO(3) and SE(3) share under one name (book chapter 3):
//! `compose`, `act` (the adjoint action on the Lie algebra: `R ω` for SO(3), `[Ad_T] V` for
//! SE(3)), `coact` (its transpose on the dual: `Rᵀ m`, `[Ad_T]ᵀ F`, eq. 3.95), and for SO(3) the
//! `adjoint`, `ad` and `bracket` that SE(3) already has in `lie.rs`. Batched over leading axes
//! that broadcast as in NumPy ([`map_broadcast`]); every rotation or transform is checked
//! against the reference's membership test (`so3::check` / `se3::check`, 1e-3).
#![allow(non_snake_case)]

use mrkit::lie::{Se3, se3, so3};
use numpy::PyArrayDyn;
use pyo3::prelude::*;

use crate::convert::{array, map_batch, mat, put};
use crate::lie::map_broadcast;

const VEC3: &str = "(..., 3) vectors";
const ROT3: &str = "(..., 3, 3) rotation matrices";
const VEC6: &str = "(..., 6) vectors (angular, linear)";
const TRANS4: &str = "(..., 4, 4) transforms";

type Out<'py> = PyResult<Bound<'py, PyArrayDyn<f64>>>;

#[pyfunction]
fn so3_compose<'py>(py: Python<'py>, R1: &Bound<'py, PyAny>, R2: &Bound<'py, PyAny>) -> Out<'py> {
    let (a, b) = (array(R1, "R1")?, array(R2, "R2")?);
    map_broadcast(
        py,
        [&a, &b],
        [&[3, 3], &[3, 3]],
        [ROT3, ROT3],
        &[3, 3],
        |[x, y], o| {
            let (r1, r2) = (mat::<3, 3>(x), mat::<3, 3>(y));
            so3::check(&r1, "R1")?;
            so3::check(&r2, "R2")?;
            put(&(r1 * r2), o);
            Ok(())
        },
    )
}

#[pyfunction]
fn so3_act<'py>(py: Python<'py>, R: &Bound<'py, PyAny>, omega: &Bound<'py, PyAny>) -> Out<'py> {
    let (a, b) = (array(R, "R")?, array(omega, "omega")?);
    map_broadcast(
        py,
        [&a, &b],
        [&[3, 3], &[3]],
        [ROT3, VEC3],
        &[3],
        |[x, y], o| {
            let r = mat::<3, 3>(x);
            so3::check(&r, "R")?;
            put(&(r * mat::<3, 1>(y)), o);
            Ok(())
        },
    )
}

#[pyfunction]
fn so3_coact<'py>(py: Python<'py>, R: &Bound<'py, PyAny>, m: &Bound<'py, PyAny>) -> Out<'py> {
    let (a, b) = (array(R, "R")?, array(m, "m")?);
    map_broadcast(
        py,
        [&a, &b],
        [&[3, 3], &[3]],
        [ROT3, VEC3],
        &[3],
        |[x, y], o| {
            let r = mat::<3, 3>(x);
            so3::check(&r, "R")?;
            put(&r.tr_mul(&mat::<3, 1>(y)), o);
            Ok(())
        },
    )
}

#[pyfunction]
fn so3_adjoint<'py>(py: Python<'py>, R: &Bound<'py, PyAny>) -> Out<'py> {
    let x = array(R, "R")?;
    map_batch(py, &x, &[3, 3], ROT3, &[3, 3], |i, o| {
        let r = mat::<3, 3>(i);
        so3::check(&r, "R")?;
        put(&r, o);
        Ok(())
    })
}

#[pyfunction]
fn so3_ad<'py>(py: Python<'py>, omega: &Bound<'py, PyAny>) -> Out<'py> {
    let x = array(omega, "omega")?;
    map_batch(py, &x, &[3], VEC3, &[3, 3], |i, o| {
        put(&so3::hat(&mat::<3, 1>(i)), o);
        Ok(())
    })
}

#[pyfunction]
fn so3_bracket<'py>(
    py: Python<'py>,
    omega1: &Bound<'py, PyAny>,
    omega2: &Bound<'py, PyAny>,
) -> Out<'py> {
    let (a, b) = (array(omega1, "omega1")?, array(omega2, "omega2")?);
    map_broadcast(
        py,
        [&a, &b],
        [&[3], &[3]],
        [VEC3, VEC3],
        &[3],
        |[x, y], o| {
            put(&mat::<3, 1>(x).cross(&mat::<3, 1>(y)), o);
            Ok(())
        },
    )
}

#[pyfunction]
fn se3_compose<'py>(py: Python<'py>, T1: &Bound<'py, PyAny>, T2: &Bound<'py, PyAny>) -> Out<'py> {
    let (a, b) = (array(T1, "T1")?, array(T2, "T2")?);
    map_broadcast(
        py,
        [&a, &b],
        [&[4, 4], &[4, 4]],
        [TRANS4, TRANS4],
        &[4, 4],
        |[x, y], o| {
            let (t1, t2) = (mat::<4, 4>(x), mat::<4, 4>(y));
            se3::check(&t1, "T1")?;
            se3::check(&t2, "T2")?;
            put(&(t1 * t2), o);
            Ok(())
        },
    )
}

#[pyfunction]
fn se3_act<'py>(py: Python<'py>, T: &Bound<'py, PyAny>, V: &Bound<'py, PyAny>) -> Out<'py> {
    let (a, b) = (array(T, "T")?, array(V, "V")?);
    map_broadcast(
        py,
        [&a, &b],
        [&[4, 4], &[6]],
        [TRANS4, VEC6],
        &[6],
        |[x, y], o| {
            let t = mat::<4, 4>(x);
            se3::check(&t, "T")?;
            put(&se3::adjoint_apply(&t, &mat::<6, 1>(y)), o);
            Ok(())
        },
    )
}

#[pyfunction]
fn se3_coact<'py>(py: Python<'py>, T: &Bound<'py, PyAny>, F: &Bound<'py, PyAny>) -> Out<'py> {
    let (a, b) = (array(T, "T")?, array(F, "F")?);
    map_broadcast(
        py,
        [&a, &b],
        [&[4, 4], &[6]],
        [TRANS4, VEC6],
        &[6],
        |[x, y], o| {
            let t = mat::<4, 4>(x);
            se3::check(&t, "T")?;
            put(&Se3::from_matrix(&t).coact(&mat::<6, 1>(y)), o);
            Ok(())
        },
    )
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    macro_rules! add {
        ($($f:ident),* $(,)?) => { $( m.add_function(wrap_pyfunction!($f, m)?)?; )* };
    }
    add!(
        so3_compose,
        so3_act,
        so3_coact,
        so3_adjoint,
        so3_ad,
        so3_bracket,
        se3_compose,
        se3_act,
        se3_coact,
    );
    Ok(())
}
