//! Bindings of the core's `planning` domain (book chapter 10): the simple worlds, the grid,
//! sampling and potential-field planners and shortcutting. A planner's checker is either a
//! native world (planning runs in Rust with the GIL released) or any Python object with
//! `in_collision(q) -> bool` (called back for every state, with the GIL held).

use std::sync::Mutex;

use mrkit::planning::grid::{self, Connectivity, Grid, Heuristic};
use mrkit::planning::potential::{Outcome, PotentialField};
use mrkit::planning::sampling::{self, Budget, Connect, Options, Plan, Problem};
use mrkit::planning::space::CSpace;
use mrkit::planning::worlds::{GridWorld, PlanarArm, PointWorld};
use mrkit::planning::{StateValidity, smoothing};
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

use crate::convert::{array, fmt_shape, new_array};
use crate::errors::{arg_error, arg_type_error, py_result, shape_error};

fn rows(obj: &Bound<'_, PyAny>, name: &'static str, n: Option<usize>) -> PyResult<Vec<Vec<f64>>> {
    let a = array(obj, name)?;
    let s = a.shape();
    if s.len() != 2 || n.is_some_and(|n| s[1] != n) {
        let want = n.map_or("(m, n)".to_string(), |n| format!("(m, {n})"));
        return Err(shape_error(name, want, fmt_shape(&s)));
    }
    let d = a.data()?;
    Ok(if s[1] == 0 {
        vec![vec![]; s[0]]
    } else {
        d.chunks(s[1]).map(<[f64]>::to_vec).collect()
    })
}

fn matrix<'py>(py: Python<'py>, v: &[Vec<f64>], n: usize) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    new_array(py, v.iter().flatten().copied().collect(), &[v.len(), n])
}

/// `(N,)` bools for `(N, n)` configurations, a bool for `(n,)`; large batches on the pool.
fn batch_valid<'py>(
    py: Python<'py>,
    c: &dyn StateValidity,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let n = c.dim();
    let a = array(q, "theta")?;
    let s = a.shape();
    if s.last() != Some(&n) {
        return Err(shape_error(
            "theta",
            format!("(n,) or (..., n) with n = {n}"),
            fmt_shape(&s),
        ));
    }
    let d = a.data()?;
    if s.len() == 1 {
        return Ok(pyo3::types::PyBool::new(py, !c.is_valid(&d))
            .to_owned()
            .into_any());
    }
    let hits: Vec<bool> = if d.len() / n.max(1) >= 1024 {
        py.detach(|| d.par_chunks(n).map(|q| !c.is_valid(q)).collect())
    } else {
        d.chunks(n).map(|q| !c.is_valid(q)).collect()
    };
    Ok(PyArray1::from_vec(py, hits)
        .reshape(&s[..s.len() - 1])?
        .into_any())
}

macro_rules! world_methods {
    ($t:ty) => {
        #[pymethods]
        impl $t {
            /// Whether `theta` (n,) is in collision, or `(N,)` bools for `(N, n)`.
            fn in_collision<'py>(
                &self,
                py: Python<'py>,
                theta: &Bound<'py, PyAny>,
            ) -> PyResult<Bound<'py, PyAny>> {
                batch_valid(py, &self.inner, theta)
            }
            /// Whether the straight segment `a → b` is free at every checked state.
            fn motion_valid(&self, a: Vec<f64>, b: Vec<f64>) -> PyResult<bool> {
                let n = self.inner.dim();
                if a.len() != n || b.len() != n {
                    return Err(arg_error(
                        "a, b",
                        format!("expected two configurations of length {n}"),
                    ));
                }
                Ok(self.inner.motion_valid(&a, &b))
            }
            /// The number of steps the segment `a → b` is checked in.
            fn segment_steps(&self, a: Vec<f64>, b: Vec<f64>) -> PyResult<usize> {
                let n = self.inner.dim();
                if a.len() != n || b.len() != n {
                    return Err(arg_error(
                        "a, b",
                        format!("expected two configurations of length {n}"),
                    ));
                }
                Ok(self.inner.segment_steps(&a, &b))
            }
            #[getter]
            fn dim(&self) -> usize {
                self.inner.dim()
            }
            #[getter]
            fn resolution(&self) -> f64 {
                self.inner.resolution
            }
        }
    };
}

/// A point robot in ℝⁿ among balls and axis-aligned boxes.
#[pyclass(name = "PointWorld", module = "mrkit._core", frozen)]
pub struct PyPointWorld {
    inner: PointWorld,
}

#[pymethods]
impl PyPointWorld {
    #[new]
    fn py_new(
        dim: usize,
        centers: &Bound<'_, PyAny>,
        radii: Vec<f64>,
        box_lower: &Bound<'_, PyAny>,
        box_upper: &Bound<'_, PyAny>,
        resolution: f64,
        margin: f64,
    ) -> PyResult<Self> {
        let c = rows(centers, "centers", Some(dim))?;
        if c.len() != radii.len() {
            return Err(arg_error(
                "radii",
                format!(
                    "expected one radius per centre ({}), got {}",
                    c.len(),
                    radii.len()
                ),
            ));
        }
        let lo = rows(box_lower, "box_lower", Some(dim))?;
        let hi = rows(box_upper, "box_upper", Some(dim))?;
        if lo.len() != hi.len() {
            return Err(arg_error(
                "box_upper",
                "expected one upper corner per lower corner",
            ));
        }
        let inner = py_result(PointWorld::new(
            dim,
            c.into_iter().zip(radii).collect(),
            lo.into_iter().zip(hi).collect(),
            resolution,
            margin,
        ))?;
        Ok(PyPointWorld { inner })
    }
    /// Signed distance from each point to the nearest obstacle.
    fn distance<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let q = rows(theta, "theta", Some(self.inner.dim))?;
        new_array(
            py,
            q.iter().map(|q| self.inner.distance(q)).collect(),
            &[q.len()],
        )
    }
}
world_methods!(PyPointWorld);

/// A point robot on an n-D occupancy grid (cell edge `cell`).
#[pyclass(name = "GridWorld", module = "mrkit._core", frozen)]
pub struct PyGridWorld {
    inner: GridWorld,
}

#[pymethods]
impl PyGridWorld {
    #[new]
    fn py_new(
        occupancy: PyReadonlyArrayDyn<'_, bool>,
        cell: f64,
        resolution: f64,
    ) -> PyResult<Self> {
        let (shape, blocked) = occupancy_cells(&occupancy);
        Ok(PyGridWorld {
            inner: py_result(GridWorld::new(shape, blocked, cell, resolution))?,
        })
    }
}
world_methods!(PyGridWorld);

/// A planar arm of revolute joints at the origin among polygons.
#[pyclass(name = "PlanarArm", module = "mrkit._core", frozen)]
pub struct PyPlanarArm {
    inner: PlanarArm,
}

#[pymethods]
impl PyPlanarArm {
    #[new]
    fn py_new(
        lengths: Vec<f64>,
        polygons: Vec<Bound<'_, PyAny>>,
        resolution: f64,
        margin: f64,
    ) -> PyResult<Self> {
        let mut polys = vec![];
        for p in &polygons {
            polys.push(
                rows(p, "polygons", Some(2))?
                    .into_iter()
                    .map(|v| [v[0], v[1]])
                    .collect(),
            );
        }
        Ok(PyPlanarArm {
            inner: py_result(PlanarArm::new(lengths, polys, resolution, margin))?,
        })
    }
    /// The joint positions and the tip, `(n + 1, 2)`.
    fn points<'py>(
        &self,
        py: Python<'py>,
        theta: Vec<f64>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        if theta.len() != self.inner.lengths.len() {
            return Err(shape_error(
                "theta",
                format!("({},)", self.inner.lengths.len()),
                format!("({},)", theta.len()),
            ));
        }
        let p = self.inner.points(&theta);
        new_array(py, p.iter().flatten().copied().collect(), &[p.len(), 2])
    }
    /// Distance from the arm to the obstacles at each configuration `(N, n)`.
    fn distance<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let q = rows(theta, "theta", Some(self.inner.lengths.len()))?;
        let d: Vec<f64> = py.detach(|| q.par_iter().map(|q| self.inner.distance(q)).collect());
        new_array(py, d, &[q.len()])
    }
}
world_methods!(PyPlanarArm);

/// A Python checker: `in_collision(q) -> bool` called for every state; segments cut into
/// steps of at most `resolution` (Euclidean, in the given coordinates). The first exception
/// raised by the callback stops the planner and is re-raised.
struct PyChecker {
    call: Py<PyAny>,
    dim: usize,
    resolution: f64,
    error: Mutex<Option<PyErr>>,
}

impl StateValidity for PyChecker {
    fn dim(&self) -> usize {
        self.dim
    }
    fn is_valid(&self, q: &[f64]) -> bool {
        if self.aborted() {
            return false;
        }
        Python::attach(|py| {
            let r = self
                .call
                .bind(py)
                .call1((PyArray1::from_slice(py, q),))
                .and_then(|v| v.is_truthy());
            match r {
                Ok(hit) => !hit,
                Err(e) => {
                    *self.error.lock().unwrap() = Some(e);
                    false
                }
            }
        })
    }
    fn segment_steps(&self, a: &[f64], b: &[f64]) -> usize {
        let d = a
            .iter()
            .zip(b)
            .map(|(x, y)| (x - y).powi(2))
            .sum::<f64>()
            .sqrt();
        (d / self.resolution).ceil().max(1.0) as usize
    }
    fn aborted(&self) -> bool {
        self.error.lock().map(|e| e.is_some()).unwrap_or(true)
    }
}

/// The native checker behind `obj`, if it is one (add new native checker classes here).
fn native<'a>(obj: &'a Bound<'_, PyAny>) -> Option<&'a dyn StateValidity> {
    if let Ok(w) = obj.cast::<PyPointWorld>() {
        return Some(&w.get().inner);
    }
    if let Ok(w) = obj.cast::<PyGridWorld>() {
        return Some(&w.get().inner);
    }
    if let Ok(w) = obj.cast::<PyPlanarArm>() {
        return Some(&w.get().inner);
    }
    if let Ok(c) = obj.cast::<crate::planning_collision::PyRobotChecker>() {
        return Some(c.get().validity());
    }
    None
}

/// Run `f` on the checker: natively without the GIL, or through the Python callback.
fn with_checker<R: Send>(
    py: Python<'_>,
    checker: &Bound<'_, PyAny>,
    dim: usize,
    resolution: Option<f64>,
    f: impl FnOnce(&dyn StateValidity) -> R + Send,
) -> PyResult<R> {
    if let Some(c) = native(checker) {
        if c.dim() != dim {
            return Err(arg_error(
                "checker",
                format!("has {} coordinates, the problem {dim}", c.dim()),
            ));
        }
        return Ok(py.detach(|| f(c)));
    }
    let call = if let Ok(m) = checker.getattr("in_collision") {
        m
    } else if checker.is_callable() {
        checker.clone()
    } else {
        return Err(arg_type_error(
            "checker",
            "expected an object with in_collision(q) -> bool, or a callable",
        ));
    };
    let resolution = resolution.ok_or_else(|| {
        arg_error(
            "resolution",
            "a Python checker needs the step length of its segment checks",
        )
    })?;
    if !(resolution > 0.0) || !resolution.is_finite() {
        return Err(arg_error(
            "resolution",
            format!("expected a positive length, got {resolution}"),
        ));
    }
    let c = PyChecker {
        call: call.unbind(),
        dim,
        resolution,
        error: Mutex::new(None),
    };
    let r = f(&c);
    if let Some(e) = c.error.into_inner().ok().flatten() {
        return Err(e);
    }
    Ok(r)
}

fn plan_dict<'py>(py: Python<'py>, p: Plan, n: usize) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    match &p.path {
        Some(path) => d.set_item("path", matrix(py, path, n)?)?,
        None => d.set_item("path", py.None())?,
    }
    d.set_item("cost", p.cost)?;
    d.set_item("iterations", p.iterations)?;
    d.set_item("time", p.time)?;
    d.set_item("first_solution_time", p.first_solution_time)?;
    d.set_item("state_checks", p.state_checks)?;
    d.set_item("motion_checks", p.motion_checks)?;
    let h: Vec<Vec<f64>> = p
        .cost_history
        .iter()
        .map(|&(i, t, c)| vec![i as f64, t, c])
        .collect();
    d.set_item("cost_history", matrix(py, &h, 3)?)?;
    d.set_item("vertices", matrix(py, &p.vertices, n)?)?;
    let e: Vec<i64> = p
        .edges
        .iter()
        .flat_map(|&(a, b)| [a as i64, b as i64])
        .collect();
    d.set_item(
        "edges",
        PyArray1::from_vec(py, e).reshape([p.edges.len(), 2])?,
    )?;
    Ok(d)
}

/// One sampling-planner query; see `mrkit.planning.sampling`.
#[pyfunction]
#[pyo3(signature = (planner, checker, start, goals, lower, upper, wrapped, resolution, time, iterations, seed, range, goal_bias, connect, k, radius))]
#[allow(clippy::too_many_arguments)]
fn plan<'py>(
    py: Python<'py>,
    planner: &str,
    checker: &Bound<'py, PyAny>,
    start: Vec<f64>,
    goals: &Bound<'py, PyAny>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    wrapped: Vec<bool>,
    resolution: Option<f64>,
    time: Option<f64>,
    iterations: Option<usize>,
    seed: u64,
    range: f64,
    goal_bias: f64,
    connect: &str,
    k: usize,
    radius: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let space = py_result(CSpace::new(lower, upper, wrapped))?;
    let n = space.dim();
    let goals = rows(goals, "goal", Some(n))?;
    let conn = match (connect, k, radius) {
        ("k", k, _) => Connect::K(k),
        ("radius", _, r) => Connect::Radius(r),
        ("k*", ..) => Connect::KStar,
        ("radius*", ..) => Connect::RadiusStar,
        _ => {
            return Err(arg_error(
                "connect",
                format!("expected 'k', 'radius', 'k*' or 'radius*', got {connect:?}"),
            ));
        }
    };
    let o = Options {
        budget: Budget { time, iterations },
        seed,
        range,
        goal_bias,
    };
    let planner = planner.to_string();
    let r = with_checker(py, checker, n, resolution, |c| -> mrkit::Result<Plan> {
        let p = Problem::new(c, &space, &start, &goals)?;
        match planner.as_str() {
            "rrt" => sampling::rrt(&p, &o),
            "rrt_connect" => sampling::rrt_connect(&p, &o),
            "rrt_star" => sampling::rrt_star(&p, &o, conn),
            "prm" => sampling::prm(&p, &o, conn, true),
            "prm_star" => sampling::prm(&p, &o, conn, false),
            _ => Err(mrkit::MrError::invalid(
                "planner",
                format!("unknown planner {planner:?}"),
            )),
        }
    })?;
    plan_dict(py, py_result(r)?, n)
}

/// Random shortcutting of a path `(k, n)`.
#[pyfunction]
#[pyo3(signature = (checker, path, attempts, seed, resolution))]
fn shortcut<'py>(
    py: Python<'py>,
    checker: &Bound<'py, PyAny>,
    path: &Bound<'py, PyAny>,
    attempts: usize,
    seed: u64,
    resolution: Option<f64>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let p = rows(path, "path", None)?;
    let n = p.first().map_or(0, Vec::len);
    let out = with_checker(py, checker, n, resolution, |c| {
        smoothing::shortcut(&p, c, attempts, seed)
    })?;
    matrix(py, &out, n)
}

fn connectivity(c: &str) -> PyResult<Connectivity> {
    match c {
        "faces" => Ok(Connectivity::Faces),
        "full" => Ok(Connectivity::Full),
        _ => Err(arg_error(
            "connectivity",
            format!("expected 'faces' or 'full', got {c:?}"),
        )),
    }
}

/// The shape and the row-major blocked flags of a boolean grid.
fn occupancy_cells(occupancy: &PyReadonlyArrayDyn<'_, bool>) -> (Vec<usize>, Vec<bool>) {
    (
        occupancy.shape().to_vec(),
        occupancy.as_array().iter().copied().collect(),
    )
}

fn cells<'py>(py: Python<'py>, v: &[Vec<usize>], d: usize) -> PyResult<Bound<'py, PyAny>> {
    let flat: Vec<i64> = v.iter().flatten().map(|&x| x as i64).collect();
    Ok(PyArray1::from_vec(py, flat)
        .reshape([v.len(), d])?
        .into_any())
}

/// A* / Dijkstra on a boolean grid: (cells or None, cost, expanded).
#[pyfunction]
fn grid_astar<'py>(
    py: Python<'py>,
    occupancy: PyReadonlyArrayDyn<'py, bool>,
    start: Vec<usize>,
    goal: Vec<usize>,
    connectivity_: &str,
    heuristic: &str,
    wrap: Vec<bool>,
) -> PyResult<(Bound<'py, PyAny>, f64, usize)> {
    let (shape, blocked) = occupancy_cells(&occupancy);
    let c = connectivity(connectivity_)?;
    let h = match heuristic {
        "zero" => Heuristic::Zero,
        "euclidean" => Heuristic::Euclidean,
        "octile" => Heuristic::Octile,
        _ => {
            return Err(arg_error(
                "heuristic",
                format!("expected 'zero', 'euclidean' or 'octile', got {heuristic:?}"),
            ));
        }
    };
    let g = py_result(Grid::new(&shape, &blocked).and_then(|g| g.wrapping(&wrap)))?;
    let r = py_result(py.detach(|| grid::astar(&g, &start, &goal, c, h)))?;
    Ok(match r {
        Some(p) => (cells(py, &p.cells, shape.len())?, p.cost, p.expanded),
        None => (py.None().into_bound(py), f64::INFINITY, 0),
    })
}

/// The wavefront cost-to-goal field of a grid.
#[pyfunction]
fn grid_wavefront<'py>(
    py: Python<'py>,
    occupancy: PyReadonlyArrayDyn<'py, bool>,
    goal: Vec<usize>,
    connectivity_: &str,
    wrap: Vec<bool>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (shape, blocked) = occupancy_cells(&occupancy);
    let c = connectivity(connectivity_)?;
    let g = py_result(Grid::new(&shape, &blocked).and_then(|g| g.wrapping(&wrap)))?;
    let f = py_result(py.detach(|| grid::wavefront(&g, &goal, c)))?;
    new_array(py, f, &shape)
}

/// Steepest descent on a navigation function from `start`: cells or None.
#[pyfunction]
fn grid_descend<'py>(
    py: Python<'py>,
    occupancy: PyReadonlyArrayDyn<'py, bool>,
    field: PyReadonlyArrayDyn<'py, f64>,
    start: Vec<usize>,
    connectivity_: &str,
    wrap: Vec<bool>,
) -> PyResult<Bound<'py, PyAny>> {
    let (shape, blocked) = occupancy_cells(&occupancy);
    if field.shape() != shape.as_slice() {
        return Err(shape_error(
            "field",
            fmt_shape(&shape),
            fmt_shape(field.shape()),
        ));
    }
    let f: Vec<f64> = field.as_array().iter().copied().collect();
    let g = py_result(Grid::new(&shape, &blocked).and_then(|g| g.wrapping(&wrap)))?;
    match py_result(grid::descend(&g, &f, &start, connectivity(connectivity_)?))? {
        Some(p) => cells(py, &p, shape.len()),
        None => Ok(py.None().into_bound(py)),
    }
}

/// A* on the 2ⁿ-tree decomposition: (points or None, cost, leaf corners, leaf sizes, leaf free).
#[pyfunction]
#[allow(clippy::type_complexity)]
fn grid_multires<'py>(
    py: Python<'py>,
    occupancy: PyReadonlyArrayDyn<'py, bool>,
    start: Vec<usize>,
    goal: Vec<usize>,
    connectivity_: &str,
) -> PyResult<(
    Bound<'py, PyAny>,
    f64,
    Bound<'py, PyAny>,
    Vec<usize>,
    Vec<bool>,
)> {
    let (shape, blocked) = occupancy_cells(&occupancy);
    let d = shape.len();
    let c = connectivity(connectivity_)?;
    let g = py_result(Grid::new(&shape, &blocked))?;
    let m = py_result(py.detach(|| grid::multires_astar(&g, &start, &goal, c)))?;
    let pts = match &m.points {
        Some(p) => matrix(py, p, d)?.into_any(),
        None => py.None().into_bound(py),
    };
    let lo: Vec<Vec<usize>> = m.leaves.iter().map(|l| l.lo.clone()).collect();
    Ok((
        pts,
        m.cost,
        cells(py, &lo, d)?,
        m.leaves.iter().map(|l| l.size).collect(),
        m.leaves.iter().map(|l| l.free).collect(),
    ))
}

/// A potential field among balls (book section 10.6).
#[pyclass(name = "PotentialField", module = "mrkit._core", frozen)]
pub struct PyPotentialField {
    inner: PotentialField,
}

#[pymethods]
impl PyPotentialField {
    #[new]
    fn py_new(
        goal: Vec<f64>,
        centers: &Bound<'_, PyAny>,
        radii: Vec<f64>,
        zeta: f64,
        eta: f64,
        range: f64,
    ) -> PyResult<Self> {
        let c = rows(centers, "centers", Some(goal.len()))?;
        if c.len() != radii.len() {
            return Err(arg_error("radii", "expected one radius per centre"));
        }
        Ok(PyPotentialField {
            inner: py_result(PotentialField::new(
                goal,
                c.into_iter().zip(radii).collect(),
                zeta,
                eta,
                range,
            ))?,
        })
    }
    /// P at each row of `q` (N, n).
    fn value<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let q = rows(q, "q", Some(self.inner.goal.len()))?;
        new_array(
            py,
            q.iter().map(|q| self.inner.value(q)).collect(),
            &[q.len()],
        )
    }
    /// ∇P at each row of `q` (N, n).
    fn gradient<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.inner.goal.len();
        let q = rows(q, "q", Some(n))?;
        let g: Vec<Vec<f64>> = q.iter().map(|q| self.inner.gradient(q)).collect();
        matrix(py, &g, n)
    }
    /// Gradient descent: (points, outcome) with outcome 'goal', 'local_minimum' or 'steps'.
    fn descend<'py>(
        &self,
        py: Python<'py>,
        start: Vec<f64>,
        step: f64,
        max_step: f64,
        tol: f64,
        max_iter: usize,
    ) -> PyResult<(Bound<'py, PyArrayDyn<f64>>, &'static str)> {
        let (p, o) = py_result(self.inner.descend(&start, step, max_step, tol, max_iter))?;
        let o = match o {
            Outcome::Goal => "goal",
            Outcome::LocalMinimum => "local_minimum",
            Outcome::Steps => "steps",
        };
        Ok((matrix(py, &p, self.inner.goal.len())?, o))
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPointWorld>()?;
    m.add_class::<PyGridWorld>()?;
    m.add_class::<PyPlanarArm>()?;
    m.add_class::<PyPotentialField>()?;
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    m.add_function(wrap_pyfunction!(shortcut, m)?)?;
    m.add_function(wrap_pyfunction!(grid_astar, m)?)?;
    m.add_function(wrap_pyfunction!(grid_wavefront, m)?)?;
    m.add_function(wrap_pyfunction!(grid_descend, m)?)?;
    m.add_function(wrap_pyfunction!(grid_multires, m)?)?;
    Ok(())
}
