//! A convex hull's support value `h(d) = max_i v_i · d` over its vertices `v_i`, exhaustive
//! (exact, unlike hill climbing, whose rounding may stop a hair short) but from the vertices
//! laid out coordinate by coordinate, in lanes of [`LANES`], for a loop without branches.

use parry3d_f64::glamx::DVec3;

/// The number of running maxima of [`HullVertices::support_value`] (the vertex count is
/// padded to a multiple of it with copies of the first vertex, which leave the maximum alone).
const LANES: usize = 4;

/// A hull's vertices, their x, y and z coordinates in three arrays.
#[derive(Debug)]
pub(crate) struct HullVertices {
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
}

impl HullVertices {
    /// The vertices `points` (at least one).
    pub(crate) fn new(points: &[DVec3]) -> Self {
        let n = points.len().div_ceil(LANES) * LANES;
        let at = |i: usize| points[if i < points.len() { i } else { 0 }];
        HullVertices {
            x: (0..n).map(|i| at(i).x).collect(),
            y: (0..n).map(|i| at(i).y).collect(),
            z: (0..n).map(|i| at(i).z).collect(),
        }
    }

    /// `max_i v_i · d`, each dot product `(x d_x + y d_y) + z d_z` rounded as `DVec3::dot`
    /// rounds it, so the value equals that of the exhaustive support point's dot product.
    #[inline]
    pub(crate) fn support_value(&self, d: DVec3) -> f64 {
        let mut m = [f64::NEG_INFINITY; LANES];
        for ((x, y), z) in self
            .x
            .chunks_exact(LANES)
            .zip(self.y.chunks_exact(LANES))
            .zip(self.z.chunks_exact(LANES))
        {
            for k in 0..LANES {
                let v = x[k] * d.x + y[k] * d.y + z[k] * d.z;
                m[k] = if v > m[k] { v } else { m[k] };
            }
        }
        m.into_iter().fold(f64::NEG_INFINITY, f64::max)
    }
}
