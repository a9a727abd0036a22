//! Criterion benchmarks of the Rust core on the book UR5 (6 joints, course inertias) and a
//! 7-joint iiwa-like arm with plausible link inertias (the same robots as `benchmarks/run.py`).
//!
//! `cargo bench -p mrkit` (or `cargo bench -p mrkit -- ur5/` for a subset). Pinocchio's C++
//! timings on the same machine and UR5, for comparison (issue 9): FK 0.19 µs, space Jacobian
//! 0.28 µs, RNEA 0.73 µs, CRBA 0.34 µs, ABA 1.7 µs; the target is within 1.5× of each.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use mrkit::dynamics::{self, Integrator, Workspace};
use mrkit::kinematics::{IkOptions, IkWorkspace, fk, ik, jacobian};
use mrkit::lie::se3;
use mrkit::model::OpenChain;
use nalgebra::{Matrix4, Matrix6, Vector3, Vector6};
use rayon::prelude::*;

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
fn ur5() -> OpenChain {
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
fn iiwa() -> OpenChain {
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
fn configs(n: usize, count: usize, seed: u64) -> Vec<f64> {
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

fn bench_robot(c: &mut Criterion, name: &str, chain: &OpenChain) {
    let n = chain.dof();
    let li = chain.require_inertias().expect("inertias");
    let q = configs(n, 1, 1);
    let v = configs(n, 1, 2);
    let a = configs(n, 1, 3);
    let g = dynamics::GRAVITY;
    let mut ws = Workspace::new(n);
    let mut out = vec![0.0; n];
    let mut mm = vec![0.0; n * n];
    let mut cols = vec![Vector6::zeros(); n];

    let mut grp = c.benchmark_group(name);
    grp.warm_up_time(Duration::from_millis(300));
    grp.measurement_time(Duration::from_secs(1));

    let twist = Vector6::new(0.3, -0.5, 0.8, 0.1, 0.4, -0.2);
    let t_exp = se3::exp(&twist);
    grp.bench_function("exp6", |b| b.iter(|| se3::exp(black_box(&twist))));
    grp.bench_function("log6", |b| b.iter(|| se3::log(black_box(&t_exp))));
    grp.bench_function("fk", |b| {
        b.iter(|| fk::fk_space_unchecked(chain, black_box(&q)))
    });
    grp.bench_function("jacobian_space", |b| {
        b.iter(|| jacobian::jacobian_space(chain, black_box(&q), &mut cols))
    });
    // IK from a nearby guess: the target is FK at q, the guess q perturbed by 0.05 rad.
    let target = fk::fk_space_unchecked(chain, &q);
    let guess: Vec<f64> = q
        .iter()
        .zip(&configs(n, 1, 9))
        .map(|(x, d)| x + 0.025 * d)
        .collect();
    let opts = IkOptions::default();
    let mut iws = IkWorkspace::new(n);
    grp.bench_function("ik_nearby", |b| {
        b.iter(|| ik::ik(chain, black_box(&target), Some(&guess), &opts, &mut iws))
    });
    grp.bench_function("rnea", |b| {
        b.iter(|| dynamics::rnea(li, &mut ws, black_box(&q), &v, &a, &g, None, &mut out))
    });
    grp.bench_function("crba", |b| {
        b.iter(|| dynamics::crba(li, &mut ws, black_box(&q), &mut mm))
    });
    grp.bench_function("aba", |b| {
        b.iter(|| dynamics::aba(li, &mut ws, black_box(&q), &v, &a, &g, None, &mut out))
    });
    let steps = 1000;
    let tau = vec![0.0; steps * n];
    let mut th = vec![0.0; (steps + 1) * n];
    let mut dth = vec![0.0; (steps + 1) * n];
    grp.bench_function("simulate_1000_euler", |b| {
        b.iter(|| {
            dynamics::simulate(
                li,
                &mut ws,
                &q,
                &v,
                &tau,
                None,
                &g,
                1e-3,
                1,
                Integrator::Euler,
                &mut th,
                &mut dth,
            )
        })
    });
    grp.finish();

    let mut grp = c.benchmark_group(format!("{name}-batch"));
    grp.sample_size(10);
    grp.warm_up_time(Duration::from_millis(300));
    grp.measurement_time(Duration::from_secs(2));
    let count = 100_000;
    let qs = configs(n, count, 5);
    let mut fks = vec![Matrix4::zeros(); count];
    grp.bench_function("fk_100k_parallel", |b| {
        b.iter(|| {
            fks.par_iter_mut()
                .zip(qs.par_chunks(n))
                .for_each(|(o, q)| *o = fk::fk_space_unchecked(chain, q))
        })
    });
    grp.bench_function("fk_100k_serial", |b| {
        b.iter(|| {
            fks.iter_mut()
                .zip(qs.chunks(n))
                .for_each(|(o, q)| *o = fk::fk_space_unchecked(chain, q))
        })
    });
    grp.finish();
}

fn benches(c: &mut Criterion) {
    bench_robot(c, "ur5", &ur5());
    bench_robot(c, "iiwa", &iiwa());
}

criterion_group!(core, benches);
criterion_main!(core);
