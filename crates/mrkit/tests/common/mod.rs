//! Test fixtures shared by the core's integration tests.

use mrkit::lie::{se3, so3};
use mrkit::model::OpenChain;
use mrkit::spatial::inertia;
use nalgebra::{Matrix3, Vector3};

/// A deterministic random chain of `n` joints (every third prismatic) with link frames and
/// spatial inertias, its numbers drawn from `seed` (proptest supplies the seed).
pub fn random_chain(seed: &[f64], n: usize) -> OpenChain {
    let mut k = 0;
    let mut next = || {
        k += 1;
        seed[k % seed.len()] * ((k * 7919 % 13) as f64 / 13.0 + 0.3)
    };
    let mut screws = Vec::new();
    let mut m_list = Vec::new();
    let mut g_list = Vec::new();
    for i in 0..=n {
        let r = so3::exp(&Vector3::new(next(), next(), next()));
        m_list.push(se3::from_rp(
            &r,
            &(Vector3::new(next(), next(), next()) * 0.3),
        ));
        if i == n {
            break;
        }
        let w = Vector3::new(next(), next(), next() + 0.1).normalize();
        let q = Vector3::new(next(), next(), next());
        screws.push(if i % 3 == 2 {
            se3::join(&Vector3::zeros(), &w)
        } else {
            se3::join(&w, &(-w.cross(&q)))
        });
        let m = 1.0 + next().abs();
        let rot = so3::exp(&Vector3::new(next(), next(), next()));
        let ic: Matrix3<f64> =
            rot * inertia::cuboid(m, 0.1 + next().abs(), 0.2, 0.3).unwrap() * rot.transpose();
        g_list.push(
            inertia::spatial_inertia(m, &(Vector3::new(next(), next(), next()) * 0.1), &ic)
                .unwrap(),
        );
    }
    let home = m_list
        .iter()
        .fold(nalgebra::Matrix4::identity(), |a, b| a * b);
    OpenChain::from_space(home, screws, false)
        .unwrap()
        .with_inertias(m_list, g_list)
        .unwrap()
}
