//! Collision shapes: spheres, boxes, capsules, cylinders, convex hulls and triangle meshes, each
//! a parry shape with a bounding sphere in its own frame for the broad phase.

use std::sync::Arc;

use nalgebra::{Matrix3, Vector3};
use parry3d_f64::glamx::{DQuat, DVec3};
use parry3d_f64::math::Pose;
use parry3d_f64::shape::{Ball, Capsule, ConvexPolyhedron, Cuboid, Cylinder, SharedShape, TriMesh};

use super::hull_support::HullVertices;
use super::pose::{point, vec};
use crate::error::{MrError, Result};

/// What kind of shape a [`Shape`] is (for introspection and messages).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShapeKind {
    Sphere,
    Box,
    Capsule,
    Cylinder,
    ConvexHull,
    TriMesh,
}

/// A collision shape in its own frame, with a bounding sphere (`center`, `radius`) that holds
/// every point of it. Cheap to clone (the geometry is shared).
#[derive(Clone)]
pub struct Shape {
    kind: ShapeKind,
    geom: SharedShape,
    /// The pose of parry's geometry in the shape's frame (a quarter turn for cylinders, which
    /// parry lays along y; identity otherwise).
    offset: Option<Pose>,
    center: Vector3<f64>,
    radius: f64,
    /// The centre and half extents of the geometry's axis-aligned box in its own frame (the
    /// second test of the broad phase: an oriented box).
    box_center: DVec3,
    box_half: DVec3,
    /// A convex hull's vertex graph (the neighbours of vertex v: `adj[start[v]..start[v + 1]]`),
    /// for supports by hill climbing ([`HullClimb`]).
    graph: Option<Arc<(Vec<u32>, Vec<u32>)>>,
    /// A convex hull's vertices in a flat layout, for exact support values.
    vertices: Option<Arc<HullVertices>>,
}

impl std::fmt::Debug for Shape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Shape")
            .field("kind", &self.kind)
            .field("center", &self.center)
            .field("radius", &self.radius)
            .finish()
    }
}

fn positive(arg: &str, x: f64) -> Result<f64> {
    if !x.is_finite() {
        return Err(MrError::non_finite(arg));
    }
    if !(x > 0.0) {
        return Err(MrError::invalid(
            arg,
            format!("expected a positive length, got {x}"),
        ));
    }
    Ok(x)
}

fn finite_points(arg: &str, points: &[[f64; 3]]) -> Result<()> {
    if points.iter().flatten().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(MrError::non_finite(arg))
    }
}

/// The centre of the axis-aligned box of `points` and the largest distance from it: a bounding
/// sphere within a factor √3 of the smallest (enough for a broad phase).
fn bounding_sphere(points: &[[f64; 3]]) -> (Vector3<f64>, f64) {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for p in points {
        let p = Vector3::from(*p);
        lo = lo.inf(&p);
        hi = hi.sup(&p);
    }
    let c = (lo + hi) / 2.0;
    let r = points
        .iter()
        .map(|p| (Vector3::from(*p) - c).norm())
        .fold(0.0, f64::max);
    (c, r)
}

/// The spread of `points` in their least-spread direction (the smallest singular value of the
/// centred points, over √m): zero for coplanar points, which have no volume to hull.
fn thickness(points: &[[f64; 3]]) -> f64 {
    let m = points.len() as f64;
    let mean = points
        .iter()
        .map(|p| Vector3::from(*p))
        .sum::<Vector3<f64>>()
        / m;
    let mut cov = Matrix3::zeros();
    for p in points {
        let d = Vector3::from(*p) - mean;
        cov += d * d.transpose();
    }
    (cov / m).symmetric_eigenvalues().min().max(0.0).sqrt()
}

impl Shape {
    fn new(kind: ShapeKind, geom: SharedShape, center: Vector3<f64>, radius: f64) -> Self {
        let aabb = geom.compute_local_aabb();
        Shape {
            kind,
            geom,
            offset: None,
            center,
            radius,
            box_center: (aabb.mins + aabb.maxs) / 2.0,
            box_half: (aabb.maxs - aabb.mins) / 2.0,
            graph: None,
            vertices: None,
        }
    }

    /// Whether the ball of radius `r` about `c` (in {s}) misses the shape's oriented box when
    /// its geometry is at `iso` (a broad-phase test: `false` may still be a miss).
    #[inline]
    pub(crate) fn box_misses_ball(&self, iso: &Pose, c: DVec3, r: f64) -> bool {
        let p = iso.inverse_transform_point(c) - self.box_center;
        let d = (p.abs() - self.box_half).max(DVec3::ZERO);
        d.length_squared() > r * r
    }

    /// The distance from the ball of radius `r` about `c` (in {s}) to the shape's oriented
    /// box when its geometry is at `iso`, negative when they overlap: a lower bound on the
    /// distance from the ball to the shape.
    #[inline]
    pub(crate) fn box_ball_gap(&self, iso: &Pose, c: DVec3, r: f64) -> f64 {
        let p = iso.inverse_transform_point(c) - self.box_center;
        (p.abs() - self.box_half).max(DVec3::ZERO).length() - r
    }

    /// A lower bound on the distance between the shape's oriented box (its geometry at `iso`)
    /// and `other`'s (at `other_iso`), negative when the boxes overlap: the largest gap along
    /// the 15 separating axes of two boxes (each box's 3 face normals and the 9 cross products
    /// of their edges), a gap along a unit axis being a lower bound on the distance.
    pub(crate) fn box_box_gap(&self, iso: &Pose, other: &Shape, other_iso: &Pose) -> f64 {
        let rel = iso.inv_mul(other_iso);
        let r = parry3d_f64::glamx::DMat3::from_quat(rel.rotation);
        let rm = [
            r.x_axis.to_array(),
            r.y_axis.to_array(),
            r.z_axis.to_array(),
        ]; // columns
        let t = (rel * other.box_center - self.box_center).to_array();
        let (ha, hb) = (self.box_half.to_array(), other.box_half.to_array());
        // R[i][j]: component i of the other box's axis j
        let rr = |i: usize, j: usize| rm[j][i];
        let mut ar = [[0.0; 3]; 3];
        for (i, row) in ar.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x = rr(i, j).abs() + 1e-12;
            }
        }
        let mut gap = f64::NEG_INFINITY;
        for i in 0..3 {
            let rb = hb[0] * ar[i][0] + hb[1] * ar[i][1] + hb[2] * ar[i][2];
            gap = gap.max(t[i].abs() - ha[i] - rb);
        }
        for j in 0..3 {
            let tj = t[0] * rr(0, j) + t[1] * rr(1, j) + t[2] * rr(2, j);
            let ra = ha[0] * ar[0][j] + ha[1] * ar[1][j] + ha[2] * ar[2][j];
            gap = gap.max(tj.abs() - ra - hb[j]);
        }
        for i in 0..3 {
            let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
            for j in 0..3 {
                let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
                let len2 = 1.0 - rr(i, j) * rr(i, j);
                if len2 < 1e-6 {
                    continue;
                }
                let ra = ha[i1] * ar[i2][j] + ha[i2] * ar[i1][j];
                let rb = hb[j1] * ar[i][j2] + hb[j2] * ar[i][j1];
                let tl = (t[i2] * rr(i1, j) - t[i1] * rr(i2, j)).abs();
                gap = gap.max((tl - ra - rb) / len2.sqrt());
            }
        }
        gap
    }

    /// A sphere of `radius` centred at the origin.
    pub fn sphere(radius: f64) -> Result<Self> {
        let r = positive("radius", radius)?;
        Ok(Self::new(
            ShapeKind::Sphere,
            SharedShape::new(Ball::new(r)),
            Vector3::zeros(),
            r,
        ))
    }

    /// A box with edge lengths `size`, centred at the origin and aligned with the axes.
    pub fn cuboid(size: [f64; 3]) -> Result<Self> {
        let h = Vector3::new(
            positive("size", size[0])?,
            positive("size", size[1])?,
            positive("size", size[2])?,
        ) / 2.0;
        Ok(Self::new(
            ShapeKind::Box,
            SharedShape::new(Cuboid::new(vec(&h))),
            Vector3::zeros(),
            h.norm(),
        ))
    }

    /// A capsule: the points within `radius` of the segment `a`–`b`.
    pub fn capsule(a: [f64; 3], b: [f64; 3], radius: f64) -> Result<Self> {
        let r = positive("radius", radius)?;
        finite_points("a", &[a])?;
        finite_points("b", &[b])?;
        let (a, b) = (Vector3::from(a), Vector3::from(b));
        let c = (a + b) / 2.0;
        Ok(Self::new(
            ShapeKind::Capsule,
            SharedShape::new(Capsule::new(vec(&a), vec(&b), r)),
            c,
            (b - a).norm() / 2.0 + r,
        ))
    }

    /// A solid cylinder of `radius` and `length` along its z axis, centred at the origin (the
    /// URDF convention; parry's cylinders lie along y, so the geometry is turned once here).
    pub fn cylinder(radius: f64, length: f64) -> Result<Self> {
        let r = positive("radius", radius)?;
        let h = positive("length", length)? / 2.0;
        let mut s = Self::new(
            ShapeKind::Cylinder,
            SharedShape::new(Cylinder::new(h, r)),
            Vector3::zeros(),
            (h * h + r * r).sqrt(),
        );
        // parry's y axis to the shape's z axis: a quarter turn about x
        s.offset = Some(Pose::from_parts(
            DVec3::ZERO,
            DQuat::from_rotation_x(std::f64::consts::FRAC_PI_2),
        ));
        Ok(s)
    }

    /// The convex hull of `points` (at least 4, not all in one plane).
    pub fn convex_hull(points: &[[f64; 3]]) -> Result<Self> {
        finite_points("points", points)?;
        let (c, r) = bounding_sphere(points);
        if points.len() < 4 || thickness(points) <= 1e-9 * r.max(f64::MIN_POSITIVE) {
            return Err(MrError::invalid(
                "points",
                format!(
                    "a convex hull needs at least 4 points not all in one plane, got {} points{}",
                    points.len(),
                    if points.len() >= 4 { " in a plane" } else { "" }
                ),
            ));
        }
        let pts: Vec<DVec3> = points.iter().map(|p| vec(&Vector3::from(*p))).collect();
        // parry's quickhull returns None on degenerate input; guard against a panic too
        let hull = std::panic::catch_unwind(|| ConvexPolyhedron::from_convex_hull(&pts))
            .ok()
            .flatten()
            .ok_or_else(|| MrError::invalid("points", "the convex hull could not be computed"))?;
        let mut nbrs = vec![Vec::new(); hull.points().len()];
        for e in hull.edges() {
            let [a, b] = e.vertices;
            nbrs[a as usize].push(b);
            nbrs[b as usize].push(a);
        }
        let mut start = vec![0u32];
        let mut adj = Vec::new();
        for n in nbrs {
            adj.extend(n);
            start.push(adj.len() as u32);
        }
        let vertices = HullVertices::new(hull.points());
        let mut s = Self::new(ShapeKind::ConvexHull, SharedShape(Arc::new(hull)), c, r);
        s.graph = Some(Arc::new((start, adj)));
        s.vertices = Some(Arc::new(vertices));
        Ok(s)
    }

    /// A triangle mesh: `faces` index `vertices` (0-based). A mesh is a surface: an obstacle
    /// wholly inside a closed mesh does not touch it (use [`Shape::convex_hull`] for a solid).
    pub fn trimesh(vertices: &[[f64; 3]], faces: &[[u32; 3]]) -> Result<Self> {
        finite_points("vertices", vertices)?;
        if vertices.is_empty() || faces.is_empty() {
            return Err(MrError::invalid(
                "faces",
                format!(
                    "a triangle mesh needs vertices and faces, got {} vertices and {} faces",
                    vertices.len(),
                    faces.len()
                ),
            ));
        }
        if let Some(f) = faces
            .iter()
            .find(|f| f.iter().any(|&i| i as usize >= vertices.len()))
        {
            return Err(MrError::invalid(
                "faces",
                format!(
                    "face {f:?} indexes a vertex beyond the {} given (0-based)",
                    vertices.len()
                ),
            ));
        }
        let (c, r) = bounding_sphere(vertices);
        let pts: Vec<DVec3> = vertices.iter().map(|p| vec(&Vector3::from(*p))).collect();
        let mesh = TriMesh::new(pts, faces.to_vec())
            .map_err(|e| MrError::invalid("faces", format!("not a valid triangle mesh: {e}")))?;
        Ok(Self::new(
            ShapeKind::TriMesh,
            SharedShape(Arc::new(mesh)),
            c,
            r,
        ))
    }

    /// The support map for GJK's iterations: hill climbing on the vertex graph of a convex
    /// hull (from the vertex of the last support, vertex `from` first, 0 if out of range), the
    /// geometry's own otherwise.
    pub(crate) fn climber(&self, from: u32) -> Option<HullClimb<'_>> {
        let g = self.graph.as_deref()?;
        let hull = self.geometry().as_convex_polyhedron()?;
        let points = hull.points();
        let from = if (from as usize) < points.len() {
            from
        } else {
            0
        };
        Some(HullClimb {
            points,
            start: &g.0,
            adj: &g.1,
            at: std::cell::Cell::new(from),
        })
    }

    /// The support value `h(d) = max_{p ∈ S} p · d` of the geometry (in its own frame) along
    /// `d`: over a hull's vertices in their flat layout ([`HullVertices`]), from the geometry's
    /// support point otherwise; `None` for geometry without a support map (meshes).
    #[inline]
    pub(crate) fn support_value(&self, d: DVec3) -> Option<f64> {
        match &self.vertices {
            Some(v) => Some(v.support_value(d)),
            None => Some(
                self.geometry()
                    .as_support_map()?
                    .local_support_point(d)
                    .dot(d),
            ),
        }
    }

    pub fn kind(&self) -> ShapeKind {
        self.kind
    }

    /// The parry geometry.
    pub fn geometry(&self) -> &dyn parry3d_f64::shape::Shape {
        &*self.geom.0
    }

    /// The pose of parry's geometry when the shape's frame is at `pose`.
    #[inline]
    pub fn geometry_pose(&self, pose: &Pose) -> Pose {
        match &self.offset {
            Some(o) => *pose * *o,
            None => *pose,
        }
    }

    /// The centre of the bounding sphere, in the shape's frame.
    pub fn bounding_center(&self) -> Vector3<f64> {
        self.center
    }

    /// The radius of the bounding sphere.
    pub fn bounding_radius(&self) -> f64 {
        self.radius
    }

    /// The largest distance from the line through `q` along the unit vector `w` (both in the
    /// shape's frame; `w = 0` for the distance from the point `q`) of any point of the shape: exact for spheres, from the bounding sphere for
    /// capsules, and over the vertices for boxes, hulls and meshes.
    pub fn max_distance_from_line(&self, q: &Vector3<f64>, w: &Vector3<f64>) -> f64 {
        let from_line = |p: Vector3<f64>| {
            let d = p - q;
            (d - w * w.dot(&d)).norm()
        };
        let g = self.geometry();
        if let Some(b) = g.as_cuboid() {
            let h = point(b.half_extents);
            let mut m: f64 = 0.0;
            for sx in [-1.0, 1.0] {
                for sy in [-1.0, 1.0] {
                    for sz in [-1.0, 1.0] {
                        m = m.max(from_line(Vector3::new(sx * h.x, sy * h.y, sz * h.z)));
                    }
                }
            }
            return m;
        }
        if let Some(c) = g.as_convex_polyhedron() {
            return c
                .points()
                .iter()
                .map(|p| from_line(point(*p)))
                .fold(0.0, f64::max);
        }
        if let Some(t) = g.as_trimesh() {
            return t
                .vertices()
                .iter()
                .map(|p| from_line(point(*p)))
                .fold(0.0, f64::max);
        }
        if let Some(c) = g.as_capsule() {
            let r = c.radius;
            return from_line(point(c.segment.a)).max(from_line(point(c.segment.b))) + r;
        }
        if let Some(c) = g.as_cylinder() {
            // the two rims' extreme points bound the distance (in the shape's frame, axis z)
            let (h, r) = (c.half_height, c.radius);
            let mut m: f64 = 0.0;
            for z in [-h, h] {
                let centre = Vector3::new(0.0, 0.0, z);
                m = m.max(from_line(centre) + r);
            }
            return m;
        }
        from_line(self.center) + self.radius
    }
}

/// A convex hull's support by hill climbing on its vertex graph: from the last support's
/// vertex to a neighbour farther along the direction while there is one. On the graph of a
/// convex polytope a vertex with no neighbour farther along is a support; rounding on nearly
/// tied vertices may stop a hair short, so proofs take the exhaustive support
/// ([`Shape::geometry`]'s) along the final direction.
pub(crate) struct HullClimb<'a> {
    points: &'a [DVec3],
    start: &'a [u32],
    adj: &'a [u32],
    at: std::cell::Cell<u32>,
}

impl HullClimb<'_> {
    /// The vertex of the last support (where the next climb starts).
    pub(crate) fn at(&self) -> u32 {
        self.at.get()
    }
}

impl parry3d_f64::shape::SupportMap for HullClimb<'_> {
    fn local_support_point(&self, dir: DVec3) -> DVec3 {
        let mut v = self.at.get() as usize;
        let mut best = self.points[v].dot(dir);
        loop {
            let mut next = v;
            for &u in &self.adj[self.start[v] as usize..self.start[v + 1] as usize] {
                let d = self.points[u as usize].dot(dir);
                if d > best {
                    best = d;
                    next = u as usize;
                }
            }
            if next == v {
                break;
            }
            v = next;
        }
        self.at.set(v as u32);
        self.points[v]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_sizes_are_refused_with_the_argument_named() {
        assert!(
            matches!(Shape::sphere(-1.0), Err(MrError::Invalid { arg, .. }) if arg == "radius")
        );
        assert!(matches!(
            Shape::sphere(f64::NAN),
            Err(MrError::NonFinite { .. })
        ));
        assert!(Shape::cuboid([1.0, 0.0, 1.0]).is_err());
        assert!(Shape::cylinder(0.1, -2.0).is_err());
        assert!(
            Shape::convex_hull(&[[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]])
                .is_err()
        );
        assert!(Shape::trimesh(&[[0.0; 3]], &[[0, 1, 2]]).is_err());
    }

    /// The flat support values equal the dot products of parry's exhaustive support points,
    /// bit for bit for hulls (of vertex counts that do and do not fill the lanes).
    #[test]
    fn support_values_equal_the_exhaustive_supports() {
        for m in [4, 5, 7, 40, 41] {
            let pts: Vec<[f64; 3]> = (0..m)
                .map(|k| {
                    let t = k as f64 + 0.5;
                    [
                        t.sin() * 0.3 + 1.0,
                        (1.7 * t).cos() * 0.2,
                        (0.3 * t).cos() - 2.0,
                    ]
                })
                .collect();
            let shapes = [
                Shape::convex_hull(&pts).unwrap(),
                Shape::cuboid([0.2, 0.3, 0.4]).unwrap(),
                Shape::sphere(0.3).unwrap(),
            ];
            for s in &shapes {
                let g = s.geometry().as_support_map().unwrap();
                for k in 0..100 {
                    let t = k as f64;
                    let d = DVec3::new((2.3 * t).sin(), (0.7 * t).cos(), (1.1 * t + 0.4).sin());
                    let exact = g.local_support_point(d).dot(d);
                    assert_eq!(s.support_value(d).unwrap(), exact);
                }
            }
        }
    }

    #[test]
    fn the_bounding_sphere_holds_the_hull() {
        let pts: Vec<[f64; 3]> = (0..40)
            .map(|k| {
                let t = k as f64;
                [
                    t.sin() * 0.3 + 1.0,
                    (1.7 * t).cos() * 0.2,
                    (0.3 * t).sin() * 0.5 - 2.0,
                ]
            })
            .collect();
        let s = Shape::convex_hull(&pts).unwrap();
        for p in &pts {
            assert!(
                (Vector3::from(*p) - s.bounding_center()).norm() <= s.bounding_radius() + 1e-12
            );
        }
    }
}
