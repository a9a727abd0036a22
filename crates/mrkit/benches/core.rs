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
use nalgebra::{Matrix4, Vector6};
use rayon::prelude::*;

mod robots;
use robots::{configs, iiwa, ur5};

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
