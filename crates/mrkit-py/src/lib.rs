//! `mrkit._core`: the compiled module behind the `mrkit` Python package. Glue only: argument
//! conversion, shape checks and error mapping; all mathematics lives in the `mrkit` crate.
//!
//! Each domain file registers its functions in [`_core`]; add a line there for a new domain.
//! Naming: idiomatic bindings are `<domain>_<operation>` functions and classes named as in
//! `mrkit`; the drop-in's bindings live in `mr_<chapter>.rs` files (`mr_rigid_body`,
//! `mr_kinematics`, `mr_dynamics`, `mr_trajectory`, `mr_control`) and are either bound directly
//! under the reference's name (`MatrixExp3`, `CubicTimeScaling`) or, when
//! `mrkit.modern_robotics` wraps them, named `mr_<snake_case>` (`mr_fkin_space`,
//! `mr_inverse_dynamics`).

// `!(x > 0.0)` and friends are deliberate: they reject NaN together with the out-of-range values.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Nested `if let`s stay nested: let-chains would raise the minimum Rust version to 1.88.
#![allow(clippy::collapsible_if)]
use pyo3::prelude::*;

mod batch;
mod chain;
mod closed_chains;
mod control;
mod control_task;
mod convert;
mod derivatives;
mod dynamics;
mod errors;
mod ik_closed_form;
mod ik_result;
mod kinematics;
mod lie;
mod lie_actions;
mod mobile;
mod mr_control;
mod mr_dynamics;
mod mr_kinematics;
mod mr_rigid_body;
mod mr_trajectory;
mod numpy_alloc;
mod parallel;
mod planning;
mod planning_collision;
mod spatial;
mod time_optimal;
mod trajectory;
mod urdf;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    lie::register(m)?;
    lie_actions::register(m)?;
    mr_rigid_body::register(m)?;
    spatial::register(m)?;
    chain::register(m)?;
    kinematics::register(m)?;
    ik_result::register(m)?;
    mr_kinematics::register(m)?;
    dynamics::register(m)?;
    mr_dynamics::register(m)?;
    derivatives::register(m)?;
    trajectory::register(m)?;
    time_optimal::register(m)?;
    mr_trajectory::register(m)?;
    control::register(m)?;
    mr_control::register(m)?;
    control_task::register(m)?;
    urdf::register(m)?;
    closed_chains::register(m)?;
    mobile::register(m)?;
    ik_closed_form::register(m)?;
    planning::register(m)?;
    planning_collision::register(m)?;
    Ok(())
}
