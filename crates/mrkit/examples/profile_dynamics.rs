//! A tight loop over one core operation on the book UR5, for `perf record` / `perf stat`:
//!
//! ```text
//! cargo build --release -p mrkit --example profile_dynamics
//! perf stat -e cycles:u,instructions:u target/release/examples/profile_dynamics aba 1000000
//! perf record -g target/release/examples/profile_dynamics aba 1000000 && perf report
//! ```
//! Operations: `fk`, `rnea`, `crba`, `aba` (default), `simulate` (1000 Euler steps per
//! iteration). Prints the mean time per call (a wall-clock figure, for orientation only; use
//! `cargo bench -p mrkit --bench core` for measurements).

use std::hint::black_box;
use std::time::Instant;

use mrkit::dynamics::{self, Integrator, Workspace};
use mrkit::kinematics::fk;

#[path = "../benches/robots/mod.rs"]
mod robots;

fn main() {
    let mut args = std::env::args().skip(1);
    let op = args.next().unwrap_or_else(|| "aba".to_string());
    let iters: usize = args
        .next()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let chain = robots::ur5();
    let n = chain.dof();
    let li = chain.require_inertias().expect("inertias");
    let qs = robots::configs(n, 64, 1);
    let v = robots::configs(n, 1, 2);
    let a = robots::configs(n, 1, 3);
    let g = dynamics::GRAVITY;
    let mut ws = Workspace::new(n);
    let mut out = vec![0.0; n];
    let mut mm = vec![0.0; n * n];
    let mut acc = 0.0;
    let start = Instant::now();
    match op.as_str() {
        "fk" => {
            for k in 0..iters {
                let q = &qs[(k % 64) * n..(k % 64 + 1) * n];
                acc += fk::fk_space_unchecked(&chain, black_box(q))[(0, 3)];
            }
        }
        "rnea" | "crba" | "aba" => {
            for k in 0..iters {
                let q = black_box(&qs[(k % 64) * n..(k % 64 + 1) * n]);
                let r = match op.as_str() {
                    "rnea" => dynamics::rnea(li, &mut ws, q, &v, &a, &g, None, &mut out),
                    "crba" => dynamics::crba(li, &mut ws, q, &mut mm),
                    _ => dynamics::aba(li, &mut ws, q, &v, &a, &g, None, &mut out),
                };
                r.expect("dynamics");
                acc += out[0] + mm[0];
            }
        }
        "simulate" => {
            let steps = 1000;
            let tau = vec![0.0; steps * n];
            let mut th = vec![0.0; (steps + 1) * n];
            let mut dth = vec![0.0; (steps + 1) * n];
            for _ in 0..iters {
                dynamics::simulate(
                    li,
                    &mut ws,
                    &qs[..n],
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
                .expect("simulate");
                acc += th[steps * n];
            }
        }
        other => {
            eprintln!("unknown operation {other}: use fk, rnea, crba, aba or simulate");
            std::process::exit(2);
        }
    }
    let dt = start.elapsed();
    println!(
        "{op}: {:.1} ns per call over {iters} calls (checksum {acc:.6e})",
        dt.as_secs_f64() * 1e9 / iters as f64
    );
}
