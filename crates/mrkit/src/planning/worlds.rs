//! Simple worlds with exact collision tests, for examples, tests and benchmarks of the
//! planners: a point robot among balls and boxes, a point robot on an occupancy grid, and a
//! planar n-link arm among polygons (the book's C-space obstacle figures of section 10.2.1).

use crate::error::{MrError, Result};

use super::validity::StateValidity;

fn steps(len: f64, resolution: f64) -> usize {
    (len / resolution).ceil().max(1.0) as usize
}

fn norm(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

fn check_resolution(r: f64) -> Result<()> {
    if !(r > 0.0) || !r.is_finite() {
        return Err(MrError::invalid(
            "resolution",
            format!("expected a positive length, got {r}"),
        ));
    }
    Ok(())
}

/// A point in ℝⁿ among closed balls and axis-aligned boxes; segments checked every
/// `resolution` of length. A configuration is free when its distance to every obstacle
/// exceeds `margin`: with `margin ≥ resolution / 2` a free segment is free at every point,
/// not only at the checked ones (a point between two checks is within `resolution / 2` of one).
#[derive(Clone, Debug)]
pub struct PointWorld {
    pub dim: usize,
    /// (centre, radius)
    pub balls: Vec<(Vec<f64>, f64)>,
    /// (lower corner, upper corner)
    pub boxes: Vec<(Vec<f64>, Vec<f64>)>,
    pub resolution: f64,
    pub margin: f64,
}

fn check_margin(m: f64) -> Result<()> {
    if !(m >= 0.0) || !m.is_finite() {
        return Err(MrError::invalid(
            "margin",
            format!("expected a length ≥ 0, got {m}"),
        ));
    }
    Ok(())
}

impl PointWorld {
    pub fn new(
        dim: usize,
        balls: Vec<(Vec<f64>, f64)>,
        boxes: Vec<(Vec<f64>, Vec<f64>)>,
        resolution: f64,
        margin: f64,
    ) -> Result<Self> {
        check_resolution(resolution)?;
        check_margin(margin)?;
        if balls.iter().any(|b| b.0.len() != dim || !(b.1 >= 0.0)) {
            return Err(MrError::invalid(
                "balls",
                format!("expected centres of length {dim} and radii ≥ 0"),
            ));
        }
        if boxes.iter().any(|b| b.0.len() != dim || b.1.len() != dim) {
            return Err(MrError::invalid(
                "boxes",
                format!("expected corners of length {dim}"),
            ));
        }
        Ok(PointWorld {
            dim,
            balls,
            boxes,
            resolution,
            margin,
        })
    }

    /// Signed distance to the nearest obstacle (negative inside one; `inf` without obstacles).
    pub fn distance(&self, q: &[f64]) -> f64 {
        let mut d = f64::INFINITY;
        for (c, r) in &self.balls {
            d = d.min(norm(q, c) - r);
        }
        for (lo, hi) in &self.boxes {
            // signed distance of a box: outside part + inside part
            let mut out = 0.0;
            let mut inside = f64::NEG_INFINITY;
            for i in 0..self.dim {
                let e = (lo[i] - q[i]).max(q[i] - hi[i]);
                out += e.max(0.0).powi(2);
                inside = inside.max(e);
            }
            d = d.min(if out > 0.0 {
                out.sqrt()
            } else {
                inside.min(0.0)
            });
        }
        d
    }
}

impl StateValidity for PointWorld {
    fn dim(&self) -> usize {
        self.dim
    }
    fn is_valid(&self, q: &[f64]) -> bool {
        if self.margin > 0.0 {
            return self.distance(q) > self.margin;
        }
        !self.balls.iter().any(|(c, r)| norm(q, c) <= *r)
            && !self
                .boxes
                .iter()
                .any(|(lo, hi)| (0..self.dim).all(|i| lo[i] <= q[i] && q[i] <= hi[i]))
    }
    fn segment_steps(&self, a: &[f64], b: &[f64]) -> usize {
        steps(norm(a, b), self.resolution)
    }
}

/// A point on an n-D occupancy grid: cell `c` covers `[c h, (c + 1) h)` per axis; blocked cells
/// and everything outside the grid are obstacles.
#[derive(Clone, Debug)]
pub struct GridWorld {
    pub shape: Vec<usize>,
    pub blocked: Vec<bool>,
    pub cell: f64,
    pub resolution: f64,
}

impl GridWorld {
    pub fn new(shape: Vec<usize>, blocked: Vec<bool>, cell: f64, resolution: f64) -> Result<Self> {
        check_resolution(resolution)?;
        if !(cell > 0.0) || !cell.is_finite() {
            return Err(MrError::invalid(
                "cell",
                format!("expected a positive size, got {cell}"),
            ));
        }
        if shape.is_empty() || shape.iter().product::<usize>() != blocked.len() {
            return Err(MrError::invalid(
                "occupancy",
                "the cells do not match the shape",
            ));
        }
        Ok(GridWorld {
            shape,
            blocked,
            cell,
            resolution,
        })
    }
}

impl StateValidity for GridWorld {
    fn dim(&self) -> usize {
        self.shape.len()
    }
    fn is_valid(&self, q: &[f64]) -> bool {
        let mut idx = 0usize;
        for (i, &n) in self.shape.iter().enumerate() {
            let c = (q[i] / self.cell).floor();
            if !(c >= 0.0 && c < n as f64) {
                return false;
            }
            idx = idx * n + c as usize;
        }
        !self.blocked[idx]
    }
    fn segment_steps(&self, a: &[f64], b: &[f64]) -> usize {
        steps(norm(a, b), self.resolution)
    }
}

/// A planar arm of revolute joints at the origin (joint angles relative, link `i` of length
/// `L_i`, thin links) among polygons; configurations are joint angles.
#[derive(Clone, Debug)]
pub struct PlanarArm {
    pub lengths: Vec<f64>,
    /// Each polygon's vertices in order (at least 3).
    pub polygons: Vec<Vec<[f64; 2]>>,
    /// Largest displacement of any point of the arm between two checks of a segment.
    pub resolution: f64,
    /// Free means farther than this from every polygon (≥ resolution / 2: free segments are
    /// free everywhere, as for [`PointWorld`]).
    pub margin: f64,
}

type Seg = ([f64; 2], [f64; 2]);

fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

fn segments_cross(p: Seg, q: Seg) -> bool {
    let (d1, d2) = (cross(q.0, q.1, p.0), cross(q.0, q.1, p.1));
    let (d3, d4) = (cross(p.0, p.1, q.0), cross(p.0, p.1, q.1));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    // touching or collinear overlap counts as contact
    point_segment(p.0, q) == 0.0
        || point_segment(p.1, q) == 0.0
        || point_segment(q.0, p) == 0.0
        || point_segment(q.1, p) == 0.0
}

fn point_segment(x: [f64; 2], s: Seg) -> f64 {
    let d = [s.1[0] - s.0[0], s.1[1] - s.0[1]];
    let l2 = d[0] * d[0] + d[1] * d[1];
    let t = if l2 > 0.0 {
        (((x[0] - s.0[0]) * d[0] + (x[1] - s.0[1]) * d[1]) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (x[0] - s.0[0] - t * d[0]).hypot(x[1] - s.0[1] - t * d[1])
}

fn segment_segment(p: Seg, q: Seg) -> f64 {
    if segments_cross(p, q) {
        return 0.0;
    }
    point_segment(p.0, q)
        .min(point_segment(p.1, q))
        .min(point_segment(q.0, p))
        .min(point_segment(q.1, p))
}

fn inside(x: [f64; 2], poly: &[[f64; 2]]) -> bool {
    let mut c = false;
    let n = poly.len();
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if (a[1] > x[1]) != (b[1] > x[1])
            && x[0] < a[0] + (x[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0])
        {
            c = !c;
        }
    }
    c
}

impl PlanarArm {
    pub fn new(
        lengths: Vec<f64>,
        polygons: Vec<Vec<[f64; 2]>>,
        resolution: f64,
        margin: f64,
    ) -> Result<Self> {
        check_resolution(resolution)?;
        check_margin(margin)?;
        if lengths.is_empty() || lengths.iter().any(|l| !(*l > 0.0) || !l.is_finite()) {
            return Err(MrError::invalid(
                "lengths",
                "expected one positive length per link",
            ));
        }
        if polygons
            .iter()
            .any(|p| p.len() < 3 || p.iter().flatten().any(|x| !x.is_finite()))
        {
            return Err(MrError::invalid(
                "polygons",
                "each polygon needs at least 3 finite vertices",
            ));
        }
        Ok(PlanarArm {
            lengths,
            polygons,
            resolution,
            margin,
        })
    }

    /// The joint positions and the tip: `n + 1` points (forward kinematics, section 4.1).
    pub fn points(&self, q: &[f64]) -> Vec<[f64; 2]> {
        let mut p = vec![[0.0, 0.0]];
        let mut phi = 0.0;
        for (l, t) in self.lengths.iter().zip(q) {
            phi += t;
            let last = *p.last().unwrap();
            p.push([last[0] + l * phi.cos(), last[1] + l * phi.sin()]);
        }
        p
    }

    /// Whether the arm is farther than `margin` from every polygon; polygons whose bounding
    /// circle is farther than that from a link are skipped.
    fn clear_of(&self, q: &[f64], margin: f64) -> bool {
        let pts = self.points(q);
        for poly in &self.polygons {
            let n = poly.len() as f64;
            let c = [
                poly.iter().map(|v| v[0]).sum::<f64>() / n,
                poly.iter().map(|v| v[1]).sum::<f64>() / n,
            ];
            let r = poly
                .iter()
                .map(|v| (v[0] - c[0]).hypot(v[1] - c[1]))
                .fold(0.0, f64::max);
            for w in pts.windows(2) {
                if point_segment(c, (w[0], w[1])) - r > margin {
                    continue;
                }
                if inside(w[0], poly) || inside(w[1], poly) {
                    return false;
                }
                for i in 0..poly.len() {
                    if segment_segment((w[0], w[1]), (poly[i], poly[(i + 1) % poly.len()]))
                        <= margin
                    {
                        return false;
                    }
                }
            }
        }
        true
    }

    /// The smallest distance between the arm and the obstacles (0 in contact or inside).
    pub fn distance(&self, q: &[f64]) -> f64 {
        let pts = self.points(q);
        let mut d = f64::INFINITY;
        for poly in &self.polygons {
            if pts.iter().any(|&x| inside(x, poly)) {
                return 0.0;
            }
            for w in pts.windows(2) {
                for i in 0..poly.len() {
                    d = d.min(segment_segment(
                        (w[0], w[1]),
                        (poly[i], poly[(i + 1) % poly.len()]),
                    ));
                }
            }
        }
        d
    }
}

impl StateValidity for PlanarArm {
    fn dim(&self) -> usize {
        self.lengths.len()
    }
    fn is_valid(&self, q: &[f64]) -> bool {
        if self.margin > 0.0 {
            return self.clear_of(q, self.margin);
        }
        let pts = self.points(q);
        !self.polygons.iter().any(|poly| {
            pts.iter().any(|&x| inside(x, poly))
                || pts.windows(2).any(|w| {
                    (0..poly.len()).any(|i| {
                        segments_cross((w[0], w[1]), (poly[i], poly[(i + 1) % poly.len()]))
                    })
                })
        })
    }
    /// Section 10.3's bound: a point beyond joint `i` is at most `R_i = Σ_{j≥i} L_j` from it, so
    /// it moves at most `Σ_i |Δθ_i| R_i` along the segment.
    fn segment_steps(&self, a: &[f64], b: &[f64]) -> usize {
        let mut reach: f64 = self.lengths.iter().sum();
        let mut bound = 0.0;
        for i in 0..self.lengths.len() {
            bound += (b[i] - a[i]).abs() * reach;
            reach -= self.lengths[i];
        }
        steps(bound, self.resolution)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn planar_arm_contacts_and_distance() {
        let square = vec![[1.5, -0.25], [2.0, -0.25], [2.0, 0.25], [1.5, 0.25]];
        let arm = PlanarArm::new(vec![1.0, 1.0], vec![square], 0.01, 0.0).unwrap();
        assert!(!arm.is_valid(&[0.0, 0.0])); // straight arm pierces the square
        assert!(arm.is_valid(&[std::f64::consts::FRAC_PI_2, 0.0]));
        // arm straight up: nearest obstacle point (1.5, 0.25) to the segment x = 0 is 1.5
        assert!((arm.distance(&[std::f64::consts::FRAC_PI_2, 0.0]) - 1.5).abs() < 1e-12);
        assert_eq!(arm.distance(&[0.0, 0.0]), 0.0);
        // steps: Δθ1 = 1 (reach 2), Δθ2 = 0.5 (reach 1): bound 2.5 → 250 steps
        assert_eq!(arm.segment_steps(&[0.0, 0.0], &[1.0, 0.5]), 250);
    }

    #[test]
    fn point_world_signed_distance() {
        let w = PointWorld::new(
            2,
            vec![(vec![0.0, 0.0], 1.0)],
            vec![(vec![2.0, 2.0], vec![3.0, 3.0])],
            0.01,
            0.0,
        )
        .unwrap();
        assert!((w.distance(&[2.0, 0.0]) - 1.0).abs() < 1e-12);
        assert!((w.distance(&[2.5, 2.6]) + 0.4).abs() < 1e-12);
        assert!((w.distance(&[4.0, 4.0]) - 2f64.sqrt()).abs() < 1e-12);
        assert!(!w.is_valid(&[2.5, 2.5]) && !w.is_valid(&[0.5, 0.0]) && w.is_valid(&[1.5, 0.0]));
    }
}
