//! Collision checking (`mrkit.planning.collision`): shapes, scenes and a robot checker. Glue
//! only: the geometry and the queries are in `mrkit::planning::collision`.
//!
//! The planners' bindings take a checker as a `PyRobotChecker` and hand
//! [`PyRobotChecker::validity`] to the core planners.

use std::sync::{Arc, RwLock};

use mrkit::planning::StateValidity;
use mrkit::planning::collision::{
    Closest, PairKind, RobotChecker, RobotCollisionModel, Scene, Shape, ShapeKind,
};
use nalgebra::{Matrix4, Vector3};
use numpy::{PyArray1, PyArrayDyn};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::chain::PyOpenChain;
use crate::convert::{array, fixed, fmt_shape, new_array, put, real};
use crate::errors::{py_result, shape_error};

/// Configurations per rayon task in a batched check, and the batch size from which it splits.
const PER_TASK: usize = 256;
const PARALLEL_MIN: usize = 1024;

/// The most states `motion_valid` checks on one segment: a finer resolution is refused rather
/// than left to run for hours.
const MAX_STEPS: usize = 100_000_000;

fn point3(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<[f64; 3]> {
    let v = fixed::<3, 1>(obj, name, "(3,)")?;
    Ok([v[0], v[1], v[2]])
}

fn read_pose(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Matrix4<f64>> {
    fixed::<4, 4>(obj, name, "(4, 4) transform")
}

fn read_points(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Vec<[f64; 3]>> {
    let a = array(obj, name)?;
    let s = a.shape();
    if s.len() != 2 || s[1] != 3 {
        return Err(shape_error(name, "(m, 3) points", fmt_shape(&s)));
    }
    Ok(a.data()?
        .chunks_exact(3)
        .map(|p| [p[0], p[1], p[2]])
        .collect())
}

fn read_faces(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Vec<[u32; 3]>> {
    let a = array(obj, name)?;
    let s = a.shape();
    if s.len() != 2 || s[1] != 3 {
        return Err(shape_error(name, "(f, 3) vertex indices", fmt_shape(&s)));
    }
    let d = a.data()?;
    let mut out = Vec::with_capacity(d.len() / 3);
    for f in d.chunks_exact(3) {
        let mut tri = [0u32; 3];
        for (t, &x) in tri.iter_mut().zip(f) {
            if x < 0.0 || x.fract() != 0.0 || x > u32::MAX as f64 {
                return Err(crate::errors::arg_error(
                    name,
                    format!("expected non-negative integer vertex indices, got {x}"),
                ));
            }
            // integral and within u32 (checked above): exact
            *t = x as u32;
        }
        out.push(tri);
    }
    Ok(out)
}

fn kind_name(k: ShapeKind) -> &'static str {
    match k {
        ShapeKind::Sphere => "sphere",
        ShapeKind::Box => "box",
        ShapeKind::Capsule => "capsule",
        ShapeKind::Cylinder => "cylinder",
        ShapeKind::ConvexHull => "convex",
        ShapeKind::TriMesh => "mesh",
    }
}

/// A collision shape in its own frame (see `mrkit::planning::collision::Shape`).
#[pyclass(name = "CollisionShape", module = "mrkit._core", frozen)]
#[derive(Clone)]
pub struct PyCollisionShape {
    pub inner: Shape,
}

#[pymethods]
impl PyCollisionShape {
    #[staticmethod]
    fn sphere(radius: &Bound<'_, PyAny>) -> PyResult<Self> {
        let r = real(radius, "radius")?;
        Ok(Self {
            inner: py_result(Shape::sphere(r))?,
        })
    }

    #[staticmethod]
    #[pyo3(name = "box")]
    fn cuboid(size: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(Self {
            inner: py_result(Shape::cuboid(point3(size, "size")?))?,
        })
    }

    #[staticmethod]
    fn capsule(
        a: &Bound<'_, PyAny>,
        b: &Bound<'_, PyAny>,
        radius: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let r = real(radius, "radius")?;
        Ok(Self {
            inner: py_result(Shape::capsule(point3(a, "a")?, point3(b, "b")?, r))?,
        })
    }

    #[staticmethod]
    fn cylinder(radius: &Bound<'_, PyAny>, length: &Bound<'_, PyAny>) -> PyResult<Self> {
        let r = real(radius, "radius")?;
        let l = real(length, "length")?;
        Ok(Self {
            inner: py_result(Shape::cylinder(r, l))?,
        })
    }

    #[staticmethod]
    fn convex_hull(points: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(Self {
            inner: py_result(Shape::convex_hull(&read_points(points, "points")?))?,
        })
    }

    #[staticmethod]
    fn trimesh(vertices: &Bound<'_, PyAny>, faces: &Bound<'_, PyAny>) -> PyResult<Self> {
        let v = read_points(vertices, "vertices")?;
        let f = read_faces(faces, "faces")?;
        Ok(Self {
            inner: py_result(Shape::trimesh(&v, &f))?,
        })
    }

    /// "sphere", "box", "capsule", "cylinder", "convex" or "mesh".
    #[getter]
    fn kind(&self) -> &'static str {
        kind_name(self.inner.kind())
    }

    /// `(center, radius)` of a sphere holding the shape, in its frame.
    #[getter]
    fn bounding_sphere<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyArrayDyn<f64>>, f64)> {
        let c = self.inner.bounding_center();
        Ok((
            new_array(py, c.as_slice().to_vec(), &[3])?,
            self.inner.bounding_radius(),
        ))
    }

    fn __repr__(&self) -> String {
        format!("CollisionShape.{}(...)", kind_name(self.inner.kind()))
    }
}

/// Obstacles in the world frame, shared with the checkers built on it.
#[pyclass(name = "CollisionScene", module = "mrkit._core", frozen)]
pub struct PyCollisionScene {
    pub inner: Arc<RwLock<Scene>>,
}

#[pymethods]
impl PyCollisionScene {
    #[new]
    fn py_new() -> Self {
        Self {
            inner: Arc::new(RwLock::new(Scene::new())),
        }
    }

    /// Add `shape` at `pose` ((4, 4)); returns the obstacle's index.
    fn add(&self, shape: &PyCollisionShape, pose: &Bound<'_, PyAny>) -> PyResult<usize> {
        let t = read_pose(pose, "pose")?;
        let mut s = self.inner.write().unwrap_or_else(|e| e.into_inner());
        py_result(s.add(shape.inner.clone(), t))
    }

    fn clear(&self) {
        self.inner
            .write()
            .unwrap_or_else(|e| e.into_inner())
            .clear();
    }

    fn __len__(&self) -> usize {
        self.inner.read().unwrap_or_else(|e| e.into_inner()).len()
    }
}

/// A robot's collision model in a scene (`mrkit::planning::collision::RobotChecker`).
#[pyclass(name = "RobotCollisionChecker", module = "mrkit._core", frozen)]
pub struct PyRobotChecker {
    pub inner: RobotChecker,
}

impl PyRobotChecker {
    /// The checker as the planners see it (for the planners' bindings).
    #[allow(dead_code)]
    pub fn validity(&self) -> &dyn StateValidity {
        &self.inner
    }
}

fn joint_vector(obj: &Bound<'_, PyAny>, name: &'static str, n: usize) -> PyResult<Vec<f64>> {
    let a = array(obj, name)?;
    Ok(a.exact(&[n], &format!("({n},)"))?.into_owned())
}

#[pymethods]
impl PyRobotChecker {
    /// `links`: `(name, body)` for each link (body 0..=n); `shapes`: `(link index, shape, home
    /// pose in {s} at θ = 0)`; `allowed`: link-name pairs left out of self-collision.
    #[new]
    #[pyo3(signature = (chain, links, shapes, allowed, scene, resolution, self_collision=true))]
    fn py_new(
        chain: &PyOpenChain,
        links: Vec<(String, usize)>,
        shapes: Vec<(usize, PyRef<'_, PyCollisionShape>, Bound<'_, PyAny>)>,
        allowed: Vec<(String, String)>,
        scene: &PyCollisionScene,
        resolution: &Bound<'_, PyAny>,
        self_collision: bool,
    ) -> PyResult<Self> {
        let res = real(resolution, "resolution")?;
        let mut sh = Vec::with_capacity(shapes.len());
        for (link, s, home) in shapes {
            sh.push((link, s.inner.clone(), read_pose(&home, "shapes")?));
        }
        let model = py_result(RobotCollisionModel::new(&chain.inner, links, sh, &allowed))?;
        Ok(Self {
            inner: py_result(RobotChecker::new(
                Arc::new(model),
                scene.inner.clone(),
                res,
                self_collision,
            ))?,
        })
    }

    #[getter]
    fn dof(&self) -> usize {
        self.inner.model().dof()
    }

    #[getter]
    fn resolution(&self) -> f64 {
        self.inner.resolution()
    }

    #[getter]
    fn link_names(&self) -> Vec<String> {
        self.inner.model().link_names().to_vec()
    }

    /// The link index of every shape.
    #[getter]
    fn shape_links(&self) -> Vec<usize> {
        self.inner.model().shapes().iter().map(|s| s.link).collect()
    }

    /// The shape pairs checked for self-collision.
    #[getter]
    fn self_pairs(&self) -> Vec<(u32, u32)> {
        self.inner.model().self_pairs().to_vec()
    }

    /// The per-joint coefficients r_i of the segment bound `Σ r_i |Δθ_i|`.
    #[getter]
    fn radii<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let r = self.inner.model().radii().to_vec();
        let n = r.len();
        new_array(py, r, &[n])
    }

    /// The poses in {s} of every shape at `theta`, (k, 4, 4).
    fn shape_poses<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let m = self.inner.model();
        let th = joint_vector(theta, "theta", m.dof())?;
        let frames = m.body_poses(&th);
        let k = m.shapes().len();
        let mut d = vec![0.0; 16 * k];
        for (s, o) in m.shapes().iter().zip(d.chunks_mut(16)) {
            put(&(frames[s.body] * s.home), o);
        }
        new_array(py, d, &[k, 4, 4])
    }

    /// `bool` for `theta` of shape (n,), a bool array (N,) for (N, n); large batches run on
    /// several threads with the GIL released.
    fn in_collision<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.inner.model().dof();
        let a = array(theta, "theta")?;
        let s = a.shape();
        match s.as_slice() {
            [k] if *k == n => {
                let d = a.data()?;
                let c = py_result(self.inner.in_collision(&d))?;
                Ok(pyo3::types::PyBool::new(py, c).to_owned().into_any())
            }
            [count, k] if *k == n => {
                let d = a.data()?;
                let count = *count;
                let mut out = vec![false; count];
                let checker = &self.inner;
                let data: &[f64] = &d;
                py.detach(|| {
                    let scene = checker.read_scene();
                    let scene: &Scene = &scene;
                    if count >= PARALLEL_MIN && n > 0 {
                        use rayon::prelude::*;
                        out.par_chunks_mut(PER_TASK)
                            .zip(data.par_chunks(PER_TASK * n))
                            .for_each(|(o, q)| checker.collides_batch(scene, q, o));
                    } else {
                        checker.collides_batch(scene, data, &mut out);
                    }
                });
                Ok(PyArray1::from_vec(py, out).into_any())
            }
            _ => Err(shape_error(
                "theta",
                format!("({n},) or (N, {n})"),
                fmt_shape(&s),
            )),
        }
    }

    /// `None`, or `(distance, kind, a, b, point_a, point_b)`: kind "obstacle" (a = shape index,
    /// b = obstacle index) or "self" (two shape indices).
    fn distance<'py>(
        &self,
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Option<Bound<'py, PyTuple>>> {
        let th = joint_vector(theta, "theta", self.inner.model().dof())?;
        let Some(Closest {
            distance,
            pair,
            point_a,
            point_b,
        }) = py_result(self.inner.distance(&th))?
        else {
            return Ok(None);
        };
        let (kind, a, b) = match pair {
            PairKind::Obstacle { shape, obstacle } => ("obstacle", shape, obstacle),
            PairKind::SelfPair { a, b } => ("self", a, b),
        };
        let p = |v: Vector3<f64>| new_array(py, v.as_slice().to_vec(), &[3]);
        Ok(Some(PyTuple::new(
            py,
            [
                distance.into_pyobject(py)?.into_any(),
                kind.into_pyobject(py)?.into_any(),
                a.into_pyobject(py)?.into_any(),
                b.into_pyobject(py)?.into_any(),
                p(point_a)?.into_any(),
                p(point_b)?.into_any(),
            ],
        )?))
    }

    /// The number of equal steps of the segment `a → b` (section 10.3).
    fn segment_steps(&self, a: &Bound<'_, PyAny>, b: &Bound<'_, PyAny>) -> PyResult<usize> {
        let n = self.inner.model().dof();
        let (a, b) = (joint_vector(a, "a", n)?, joint_vector(b, "b", n)?);
        Ok(self.inner.segment_steps(&a, &b))
    }

    /// Whether every checked state of the segment `a → b` is free (`a` excluded).
    fn motion_valid(
        &self,
        py: Python<'_>,
        a: &Bound<'_, PyAny>,
        b: &Bound<'_, PyAny>,
    ) -> PyResult<bool> {
        let n = self.inner.model().dof();
        let (a, b) = (joint_vector(a, "a", n)?, joint_vector(b, "b", n)?);
        let c = &self.inner;
        let steps = c.segment_steps(&a, &b);
        if steps > MAX_STEPS {
            return Err(crate::errors::arg_error(
                "resolution",
                format!(
                    "the segment needs {steps} checks at resolution {} m, more than {MAX_STEPS}: \
                     use a coarser resolution or a shorter segment",
                    c.resolution()
                ),
            ));
        }
        Ok(py.detach(|| c.motion_valid(&a, &b)))
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyCollisionShape>()?;
    m.add_class::<PyCollisionScene>()?;
    m.add_class::<PyRobotChecker>()?;
    Ok(())
}
