//! Criterion benchmark of closed-form inverse kinematics (issue 20's target: all UR5 solutions
//! in at most 2 µs per target in the core) and of the derivatives of dynamics, on the book UR5
//! and the iiwa-like arm of `benches/robots`.
//!
//! `cargo bench --profile dev-opt -p mrkit --bench ik_closed_form` (the numbers in
//! docs/kinematics.md and docs/derivatives.md). No timing is asserted anywhere.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use mrkit::dynamics::{self, Integrator, Workspace};
use mrkit::kinematics::fk;
use mrkit::kinematics::ik_closed_form::{ClosedFormIk, IkSolutions, ik_all_into, ik_all_with};
use nalgebra::Matrix4;

mod robots;
use robots::{configs, iiwa, ur5};

fn targets(chain: &mrkit::model::OpenChain, count: usize) -> Vec<Matrix4<f64>> {
    let n = chain.dof();
    configs(n, count, 7)
        .chunks(n)
        .map(|q| fk::fk_space_unchecked(chain, q))
        .collect()
}

fn bench(c: &mut Criterion) {
    let mut grp = c.benchmark_group("closed_form");
    grp.warm_up_time(Duration::from_millis(300));
    grp.measurement_time(Duration::from_secs(2));
    for (name, chain, q) in [("ur5", ur5(), None), ("iiwa", iiwa(), Some(0.3))] {
        let solver = ClosedFormIk::detect(&chain).expect("closed form");
        let ts = targets(&chain, 1000);
        let mut k = 0;
        // Into a caller-provided buffer (no allocation), and as vectors (`ik_all_with`).
        let mut out = IkSolutions::new();
        grp.bench_function(format!("{name}_ik_all_per_target"), |b| {
            b.iter(|| {
                k = (k + 1) % ts.len();
                ik_all_into(&solver, &chain, black_box(&ts[k]), q, &mut out).expect("solutions");
                out.len()
            })
        });
        grp.bench_function(format!("{name}_ik_all_vecs_per_target"), |b| {
            b.iter(|| {
                k = (k + 1) % ts.len();
                ik_all_with(&solver, &chain, black_box(&ts[k]), q).expect("solutions")
            })
        });
    }
    grp.finish();

    let mut grp = c.benchmark_group("derivatives");
    grp.warm_up_time(Duration::from_millis(300));
    grp.measurement_time(Duration::from_secs(1));
    for (name, chain) in [("ur5", ur5()), ("iiwa", iiwa())] {
        let n = chain.dof();
        let li = chain.require_inertias().expect("inertias");
        let (q, v, a) = (configs(n, 1, 1), configs(n, 1, 2), configs(n, 1, 3));
        let g = dynamics::GRAVITY;
        let mut ws = Workspace::new(n);
        let (mut d1, mut d2, mut d3) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
        grp.bench_function(format!("{name}_rnea_derivatives"), |b| {
            b.iter(|| {
                dynamics::rnea_derivatives(li, &mut ws, &q, &v, &a, &g, None, &mut d1, &mut d2)
            })
        });
        grp.bench_function(format!("{name}_aba_derivatives"), |b| {
            b.iter(|| {
                dynamics::aba_derivatives(
                    li, &mut ws, &q, &v, &a, &g, None, &mut d1, &mut d2, &mut d3,
                )
            })
        });
        let (mut x, mut ax, mut au) =
            (vec![0.0; 2 * n], vec![0.0; 4 * n * n], vec![0.0; 2 * n * n]);
        grp.bench_function(format!("{name}_rk4_step_derivatives"), |b| {
            b.iter(|| {
                dynamics::step_derivatives::step_derivatives(
                    li,
                    &mut ws,
                    Integrator::Rk4,
                    &q,
                    &v,
                    &a,
                    &g,
                    None,
                    0.01,
                    1,
                    &mut x,
                    &mut ax,
                    &mut au,
                )
            })
        });
    }
    grp.finish();
}

criterion_group!(ik_closed_form, bench);
criterion_main!(ik_closed_form);
