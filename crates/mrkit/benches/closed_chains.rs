//! Criterion benchmarks of the closed-chain kinematics in the core (book chapter 7, issue 18):
//! Stewart-Gough IK and Newton FK per call (the Python-side numbers are in
//! `benchmarks/closed_chains.py`), the 3×RPR's every-mode FK and the Delta's FK.
//!
//! `cargo bench -p mrkit --bench closed_chains`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use mrkit::closed_chains::delta::{Delta, Elbow};
use mrkit::closed_chains::stewart_gough::{NewtonOptions, StewartGough};
use mrkit::closed_chains::three_rpr::ThreeRpr;
use mrkit::lie::se3;
use nalgebra::{Matrix4, Vector2, Vector3, Vector6};

fn benches(c: &mut Criterion) {
    let mut grp = c.benchmark_group("closed_chains");
    grp.warm_up_time(Duration::from_millis(300));
    grp.measurement_time(Duration::from_secs(1));

    let sg = StewartGough::symmetric(1.0, 0.6, 0.2, 0.25).expect("geometry");
    let t = se3::exp(&Vector6::new(0.05, -0.1, 0.2, 0.02, 0.03, 1.0));
    let l = sg.ik(&t);
    let near = t * se3::exp(&Vector6::new(0.01, -0.02, 0.01, 0.02, 0.0, -0.01));
    let mut home = Matrix4::identity();
    home[(2, 3)] = 1.0;
    let opts = NewtonOptions::default();
    grp.bench_function("stewart_gough_ik", |b| b.iter(|| sg.ik(black_box(&t))));
    grp.bench_function("stewart_gough_fk_nearby", |b| {
        b.iter(|| sg.fk(black_box(&l), &near, &opts))
    });
    grp.bench_function("stewart_gough_fk_home", |b| {
        b.iter(|| sg.fk(black_box(&l), &home, &opts))
    });

    let rpr = ThreeRpr::new(
        [
            Vector2::new(0.0, 0.0),
            Vector2::new(4.0, 0.0),
            Vector2::new(1.0, 3.5),
        ],
        [
            Vector2::new(-0.5, -0.3),
            Vector2::new(0.7, -0.2),
            Vector2::new(0.1, 0.6),
        ],
    )
    .expect("geometry");
    let lr = rpr.ik(&Vector3::new(0.3, 1.5, 1.2));
    grp.bench_function("three_rpr_fk_all", |b| {
        b.iter(|| rpr.fk_all(black_box(&lr)))
    });

    let d = Delta::new(0.2, 0.05, 0.3, 0.8).expect("geometry");
    let th = d
        .ik(&Vector3::new(0.05, -0.02, -0.6), Elbow::Out)
        .expect("finite")
        .expect("reachable");
    grp.bench_function("delta_fk", |b| b.iter(|| d.fk(black_box(&th))));
    grp.finish();
}

criterion_group!(closed_chains, benches);
criterion_main!(closed_chains);
