//! The benchmark robots, shared by `benches/core.rs` and the profiling loop
//! `examples/profile_dynamics.rs`: the book UR5 and a 7-joint iiwa-like arm (the same robots as
//! `benchmarks/run.py`).
#![allow(dead_code)]

use mrkit::lie::se3;
use mrkit::model::OpenChain;
use nalgebra::{Matrix4, Matrix6, Vector3, Vector6};

fn translation(x: f64, y: f64, z: f64) -> Matrix4<f64> {
    let mut t = Matrix4::identity();
    t[(0, 3)] = x;
    t[(1, 3)] = y;
    t[(2, 3)] = z;
    t
}

fn rows4(r: [[f64; 4]; 4]) -> Matrix4<f64> {
    Matrix4::from_fn(|i, j| r[i][j])
}

fn diag6(d: [f64; 6]) -> Matrix6<f64> {
    Matrix6::from_diagonal(&Vector6::from_column_slice(&d))
}

/// The UR5 of the MR course (book example 4.5 kinematics with the course's link inertias).
pub fn ur5() -> OpenChain {
    let mlist = vec![
        translation(0.0, 0.0, 0.089159),
        rows4([
            [0., 0., 1., 0.28],
            [0., 1., 0., 0.13585],
            [-1., 0., 0., 0.],
            [0., 0., 0., 1.],
        ]),
        translation(0.0, -0.1197, 0.395),
        rows4([
            [0., 0., 1., 0.],
            [0., 1., 0., 0.],
            [-1., 0., 0., 0.14225],
            [0., 0., 0., 1.],
        ]),
        translation(0.0, 0.093, 0.0),
        translation(0.0, 0.0, 0.09465),
        rows4([
            [1., 0., 0., 0.],
            [0., 0., 1., 0.0823],
            [0., -1., 0., 0.],
            [0., 0., 0., 1.],
        ]),
    ];
    let glist = vec![
        diag6([0.010267495893, 0.010267495893, 0.00666, 3.7, 3.7, 3.7]),
        diag6([0.22689067591, 0.22689067591, 0.0151074, 8.393, 8.393, 8.393]),
        diag6([
            0.049443313556,
            0.049443313556,
            0.004095,
            2.275,
            2.275,
            2.275,
        ]),
        diag6([0.111172755531, 0.111172755531, 0.21942, 1.219, 1.219, 1.219]),
        diag6([0.111172755531, 0.111172755531, 0.21942, 1.219, 1.219, 1.219]),
        diag6([
            0.0171364731454,
            0.0171364731454,
            0.033822,
            0.1879,
            0.1879,
            0.1879,
        ]),
    ];
    let s = [
        [0., 0., 1., 0., 0., 0.],
        [0., 1., 0., -0.089159, 0., 0.],
        [0., 1., 0., -0.089159, 0., 0.425],
        [0., 1., 0., -0.089159, 0., 0.81725],
        [0., 0., -1., -0.10915, 0.81725, 0.],
        [0., 1., 0., 0.005491, 0., 0.81725],
    ];
    let m = mlist.iter().fold(Matrix4::identity(), |a, b| a * b);
    let screws = s.iter().map(|c| Vector6::from_column_slice(c)).collect();
    OpenChain::from_space(m, screws, false)
        .and_then(|c| c.with_inertias(mlist, glist))
        .expect("UR5 model")
}

/// A 7-joint iiwa-like arm (practice exercise 5.1 kinematics: L1..L4 = 0.34, 0.4, 0.4, 0.15 m)
/// with plausible link masses and inertias about centres of mass on the z axis.
/// Must match `benchmarks/robots.py::iiwa_lists`.
pub fn iiwa() -> OpenChain {
    let (l1, l2, l3, l4) = (0.34, 0.4, 0.4, 0.15);
    let com = [0.17, 0.44, 0.64, 0.84, 1.04, 1.19, 1.26];
    let mass = [4.0, 4.0, 3.0, 2.7, 1.7, 1.8, 0.3];
    let inert = [
        [0.03, 0.03, 0.012],
        [0.03, 0.03, 0.012],
        [0.025, 0.025, 0.01],
        [0.02, 0.02, 0.008],
        [0.012, 0.012, 0.005],
        [0.006, 0.006, 0.004],
        [0.0008, 0.0008, 0.0005],
    ];
    let tip = l1 + l2 + l3 + l4;
    let mut mlist = Vec::new();
    let mut prev = 0.0;
    for &h in com.iter().chain(std::iter::once(&tip)) {
        mlist.push(translation(0.0, 0.0, h - prev));
        prev = h;
    }
    let glist = (0..7)
        .map(|i| {
            let [a, b, c] = inert[i];
            let m = mass[i];
            diag6([a, b, c, m, m, m])
        })
        .collect();
    let heights = [0.0, l1, 0.0, l1 + l2, 0.0, l1 + l2 + l3, 0.0];
    let screws = (0..7)
        .map(|i| {
            let w = if i % 2 == 0 {
                Vector3::new(0.0, 0.0, 1.0)
            } else {
                Vector3::new(1.0, 0.0, 0.0)
            };
            let q = Vector3::new(0.0, 0.0, heights[i]);
            se3::join(&w, &(-w.cross(&q)))
        })
        .collect();
    OpenChain::from_space(translation(0.0, 0.0, tip), screws, false)
        .and_then(|c| c.with_inertias(mlist, glist))
        .expect("iiwa model")
}

/// Deterministic pseudo-random joint vectors in (-2, 2).
pub fn configs(n: usize, count: usize, seed: u64) -> Vec<f64> {
    let mut s = seed;
    (0..n * count)
        .map(|_| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) * 4.0 - 2.0
        })
        .collect()
}
