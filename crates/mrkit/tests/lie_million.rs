//! The accuracy target of issue 2 over >= 10^6 random and edge-case samples (release build):
//! ‖exp(log R) − R‖ ≤ 1e-12, ‖log(exp ω) − ω‖ ≤ 1e-12·max(1, ‖ω‖) for ‖ω‖ < π, and the SE(3)
//! analogues ‖exp(log T) − T‖ ≤ 1e-12·max(1, ‖p‖), ‖log(exp V) − V‖ ≤ 1e-12·max(1, ‖V‖).
//! Debug builds run a smaller sample so `cargo test` stays quick.

mod lie_common;

use lie_common::{Rng, curated_angles, curated_axes, half_turns};
use mrkit::lie::{se3, so3};
use nalgebra::Vector3;
use std::f64::consts::PI;

const N: usize = if cfg!(debug_assertions) {
    20_000
} else {
    1_000_000
};

/// One sample of exponential coordinates: a third uniform in the ball, a third tiny, a third
/// near π (including angles at and just below π).
fn sample(rng: &mut Rng, i: usize) -> Vector3<f64> {
    let axis = rng.unit3();
    let th = match i % 3 {
        0 => rng.range(0.0, PI),
        1 => 10f64.powf(rng.range(-16.0, -4.0)),
        _ => PI * (1.0 - 10f64.powf(rng.range(-15.5, -3.0))),
    };
    axis * th
}

#[test]
fn so3_million_samples() {
    let mut rng = Rng(0x5eed);
    let (mut worst_r, mut worst_w, mut count) = (0.0f64, 0.0f64, 0usize);
    let mut check = |w: &Vector3<f64>| {
        let r = so3::exp(w);
        let back = so3::log(&r);
        let er = (so3::exp(&back) - r).norm();
        worst_r = worst_r.max(er);
        assert!(er <= 1e-12, "exp(log R) error {er:e} at {w:?}");
        let th = w.norm();
        // Below π by more than the rounding of R, log must return ω itself.
        if th < PI * (1.0 - 1e-13) {
            let ew = (back - w).norm() / th.max(1.0);
            worst_w = worst_w.max(ew);
            assert!(ew <= 1e-12, "log(exp w) error {ew:e} at {w:?} -> {back:?}");
        }
        count += 1;
    };
    for i in 0..N {
        let w = sample(&mut rng, i);
        check(&w);
    }
    for th in curated_angles() {
        for a in curated_axes() {
            check(&(a * th));
        }
    }
    let mut rng2 = Rng(11);
    for r in half_turns(&mut rng2, 1000) {
        let back = so3::log(&r);
        assert!((so3::exp(&back) - r).norm() <= 1e-12);
        assert!((back.norm() - PI).abs() <= 1e-12);
        count += 1;
    }
    assert!(count >= N);
    eprintln!(
        "SO(3): {count} samples, worst ‖exp(log R) − R‖ = {worst_r:e}, worst relative ‖log(exp ω) − ω‖ = {worst_w:e}"
    );
}

#[test]
fn se3_million_samples() {
    let mut rng = Rng(0xfeed);
    let (mut worst_t, mut worst_v) = (0.0f64, 0.0f64);
    for i in 0..N {
        let w = sample(&mut rng, i);
        // Linear parts over several magnitudes.
        let scale = 10f64.powf(rng.range(-3.0, 3.0));
        let lin = Vector3::new(rng.normal(), rng.normal(), rng.normal()) * scale;
        let v = se3::join(&w, &lin);
        let t = se3::exp(&v);
        let back = se3::log(&t);
        let p = t.fixed_view::<3, 1>(0, 3).norm();
        let et = (se3::exp(&back) - t).norm() / p.max(1.0);
        worst_t = worst_t.max(et);
        assert!(et <= 1e-12, "exp(log T) error {et:e} at {v:?}");
        if w.norm() < PI * (1.0 - 1e-13) {
            let ev = (back - v).norm() / v.norm().max(1.0);
            worst_v = worst_v.max(ev);
            assert!(ev <= 1e-12, "log(exp V) error {ev:e} at {v:?} -> {back:?}");
        }
    }
    eprintln!(
        "SE(3): {N} samples, worst relative ‖exp(log T) − T‖ = {worst_t:e}, worst relative ‖log(exp V) − V‖ = {worst_v:e}"
    );
}
