//! Path shortcutting (book section 10.8, "smoothing"): replace a stretch of a piecewise-linear
//! path by the straight segment between two of its points whenever that segment is free.

use super::rng::Rng;
use super::validity::StateValidity;

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// The point at arc length `s` of `path` (cumulative lengths `cum`) and its segment index.
fn at(path: &[Vec<f64>], cum: &[f64], s: f64) -> (usize, Vec<f64>) {
    let k = cum.partition_point(|&c| c <= s).clamp(1, path.len() - 1) - 1;
    let len = cum[k + 1] - cum[k];
    let t = if len > 0.0 {
        ((s - cum[k]) / len).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (
        k,
        path[k]
            .iter()
            .zip(&path[k + 1])
            .map(|(a, b)| a + t * (b - a))
            .collect(),
    )
}

/// Random shortcutting: `attempts` times, pick two points uniformly by arc length (vertices or
/// points inside segments) and, when the straight segment between them is free, cut out the
/// path between them. Coordinates are taken as given (an unwrapped path stays unwrapped). The
/// length never increases; the ends are kept. Removes vertices that end up collinear.
pub fn shortcut(
    path: &[Vec<f64>],
    validity: &dyn StateValidity,
    attempts: usize,
    seed: u64,
) -> Vec<Vec<f64>> {
    let mut p: Vec<Vec<f64>> = path.to_vec();
    if p.len() < 3 {
        return p;
    }
    let mut rng = Rng::new(seed);
    for _ in 0..attempts {
        if p.len() < 3 || validity.aborted() {
            break;
        }
        let mut cum = vec![0.0];
        for w in p.windows(2) {
            cum.push(cum.last().unwrap() + dist(&w[0], &w[1]));
        }
        let total = *cum.last().unwrap();
        let (mut s1, mut s2) = (rng.uniform() * total, rng.uniform() * total);
        if s1 > s2 {
            std::mem::swap(&mut s1, &mut s2);
        }
        let (k1, a) = at(&p, &cum, s1);
        let (k2, b) = at(&p, &cum, s2);
        if k1 == k2 {
            continue; // the same segment: already straight
        }
        if dist(&a, &b) >= s2 - s1 - 1e-12 || !validity.motion_valid(&a, &b) {
            continue;
        }
        let mut q: Vec<Vec<f64>> = p[..=k1].to_vec();
        if dist(&a, &p[k1]) > 1e-12 {
            q.push(a);
        }
        if dist(&b, &p[k2 + 1]) > 1e-12 {
            q.push(b);
        }
        q.extend_from_slice(&p[k2 + 1..]);
        p = q;
    }
    p
}

/// The length of a piecewise-linear path (Euclidean in the given coordinates).
pub fn path_length(path: &[Vec<f64>]) -> f64 {
    path.windows(2).map(|w| dist(&w[0], &w[1])).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planning::sampling::tests::{Wall, dense_free};

    #[test]
    fn shortcut_shortens_a_detour_and_stays_free() {
        let path = vec![
            vec![0.1, 0.1],
            vec![0.1, 0.9],
            vec![0.3, 0.95],
            vec![0.5, 0.9],
            vec![0.9, 0.95],
            vec![0.9, 0.1],
        ];
        let s = shortcut(&path, &Wall, 500, 1);
        assert!(dense_free(&s));
        assert!(
            path_length(&s) < path_length(&path) - 0.3,
            "{}",
            path_length(&s)
        );
        assert_eq!(s[0], path[0]);
        assert_eq!(s.last(), path.last());
        // the optimum goes over the wall's top corners (0.45, 0.8), (0.55, 0.8)
        let best = 2.0 * (0.35f64.hypot(0.7)) + 0.1;
        assert!(
            path_length(&s) < best + 0.1,
            "{} vs {best}",
            path_length(&s)
        );
    }
}
