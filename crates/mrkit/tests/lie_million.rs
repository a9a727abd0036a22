//! The accuracy target of issue 2 over >= 10^6 random and edge-case samples per group (release
//! and dev-opt builds), written once for every [`LieGroup`]: ‖exp(log X) − X‖ ≤ 1e-12·max(1, ‖p‖)
//! and, below π, ‖log(exp ξ) − ξ‖ ≤ 1e-12·max(1, ‖ξ‖) (for SO(3): ‖exp(log R) − R‖ ≤ 1e-12,
//! ‖log(exp ω) − ω‖ ≤ 1e-12·max(1, ‖ω‖)). Debug builds run a smaller sample so `cargo test`
//! stays quick.

mod lie_common;

use lie_common::{GroupSample, Rng, curated_angles, curated_axes, half_turns};
use mrkit::lie::{Se3, So3, so3};
use nalgebra::{Normed, Vector3};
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

/// N random samples (linear parts over six magnitudes) and the curated list through exp and
/// log of group G; returns the worst errors (relative ‖exp(log X) − X‖, relative
/// ‖log(exp ξ) − ξ‖) and the number of samples.
fn million<G: GroupSample>(seed: u64) -> (f64, f64, usize) {
    let mut rng = Rng(seed);
    let (mut worst_x, mut worst_xi, mut count) = (0.0f64, 0.0f64, 0usize);
    let mut check = |xi: &G::Tangent| {
        let x = G::exp(xi);
        let back = x.log();
        let ex = (G::exp(&back).to_matrix() - x.to_matrix()).norm() / G::scale(&x);
        worst_x = worst_x.max(ex);
        assert!(
            ex <= 1e-12,
            "{}: exp(log X) error {ex:e} at {xi:?}",
            G::NAME
        );
        // Below π by more than the rounding of R, log must return ξ itself.
        if G::angle(xi) < PI * (1.0 - 1e-13) {
            let e = (back - *xi).norm() / xi.norm().max(1.0);
            worst_xi = worst_xi.max(e);
            assert!(
                e <= 1e-12,
                "{}: log(exp ξ) error {e:e} at {xi:?} -> {back:?}",
                G::NAME
            );
        }
        count += 1;
    };
    for i in 0..N {
        let w = sample(&mut rng, i);
        let scale = 10f64.powf(rng.range(-3.0, 3.0));
        let lin = Vector3::new(rng.normal(), rng.normal(), rng.normal()) * scale;
        check(&G::tangent(&w, &lin));
    }
    for th in curated_angles() {
        for a in curated_axes() {
            for lin in [Vector3::zeros(), Vector3::new(1.0, -2.0, 3.0)] {
                check(&G::tangent(&(a * th), &lin));
            }
        }
    }
    (worst_x, worst_xi, count)
}

#[test]
fn so3_million_samples() {
    let (worst_r, worst_w, mut count) = million::<So3>(0x5eed);
    let mut rng = Rng(11);
    for r in half_turns(&mut rng, 1000) {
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
    let (worst_t, worst_v, count) = million::<Se3>(0xfeed);
    assert!(count >= N);
    eprintln!(
        "SE(3): {count} samples, worst relative ‖exp(log T) − T‖ = {worst_t:e}, worst relative ‖log(exp V) − V‖ = {worst_v:e}"
    );
}
