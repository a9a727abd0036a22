//! The one interface between the planners and collision checking.

/// A configuration space with obstacles, as the planners see it.
///
/// `Sync` so that batched queries and planners may check states from several threads.
pub trait StateValidity: Sync {
    /// The number of coordinates of a configuration.
    fn dim(&self) -> usize;

    /// Whether configuration `q` (length [`dim`](Self::dim)) is free of collisions.
    fn is_valid(&self, q: &[f64]) -> bool;

    /// The number of equal steps the straight segment `a → b` (joint coordinates, `b` already
    /// the representative nearest `a` for wrapped joints) must be cut into so that no point of
    /// the robot moves more than the checker's resolution between two checked states (the
    /// bound of section 10.3 from the joint displacement and the links' radii). At least 1.
    fn segment_steps(&self, a: &[f64], b: &[f64]) -> usize;

    /// Whether every checked state of the segment `a → b` is free, `a` excluded and `b`
    /// included (see [`check_motion`](Self::check_motion)).
    fn motion_valid(&self, a: &[f64], b: &[f64]) -> bool {
        self.check_motion(a, b, &mut 0)
    }

    /// [`motion_valid`](Self::motion_valid), adding the number of states it evaluated to
    /// `states`.
    ///
    /// The default checks the `segment_steps(a, b)` equally spaced states of the segment in
    /// bisection order (the end state first, then the midpoint, then the quarter points, ...),
    /// which finds a collision in the middle of a long segment early. A checker may certify
    /// some of those states free without evaluating them (the robot checker's clearance
    /// bubbles), but never checks a coarser set.
    fn check_motion(&self, a: &[f64], b: &[f64], states: &mut usize) -> bool {
        let n = self.segment_steps(a, b).max(1);
        let mut q = vec![0.0; a.len()];
        let mut valid = |k: usize| {
            lerp(a, b, k as f64 / n as f64, &mut q);
            *states += 1;
            self.is_valid(&q)
        };
        if !valid(n) {
            return false;
        }
        // breadth-first bisection of the open index range (0, n)
        let mut spans = std::collections::VecDeque::from([(0usize, n)]);
        while let Some((lo, hi)) = spans.pop_front() {
            if hi - lo < 2 {
                continue;
            }
            let mid = (lo + hi) / 2;
            if !valid(mid) {
                return false;
            }
            spans.push_back((lo, mid));
            spans.push_back((mid, hi));
        }
        true
    }

    /// Whether the planners should stop now (a user callback raised an error, an interrupt
    /// arrived). Checked once per planner iteration; never by default.
    fn aborted(&self) -> bool {
        false
    }
}

/// `a + t (b − a)` into `q`.
#[inline]
pub(crate) fn lerp(a: &[f64], b: &[f64], t: f64, q: &mut [f64]) {
    for ((qi, ai), bi) in q.iter_mut().zip(a).zip(b) {
        *qi = ai + t * (bi - ai);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The plane with the open disc of radius 1 at the origin blocked; steps of at most 0.01.
    struct Disc;
    impl StateValidity for Disc {
        fn dim(&self) -> usize {
            2
        }
        fn is_valid(&self, q: &[f64]) -> bool {
            q[0] * q[0] + q[1] * q[1] >= 1.0
        }
        fn segment_steps(&self, a: &[f64], b: &[f64]) -> usize {
            let d = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
            (d / 0.01).ceil() as usize
        }
    }

    #[test]
    fn motion_valid_finds_a_crossing_and_passes_a_miss() {
        assert!(!Disc.motion_valid(&[-2.0, 0.0], &[2.0, 0.0]));
        assert!(Disc.motion_valid(&[-2.0, 1.5], &[2.0, 1.5]));
        // the end state is checked
        assert!(!Disc.motion_valid(&[-2.0, 0.0], &[0.0, 0.0]));
        // a free segment evaluates every one of its 400 states, the end state first
        let mut states = 0;
        assert!(Disc.check_motion(&[-2.0, 1.5], &[2.0, 1.5], &mut states));
        assert_eq!(states, 400);
        let mut states = 0;
        assert!(!Disc.check_motion(&[-2.0, 0.0], &[0.0, 0.0], &mut states));
        assert_eq!(states, 1);
    }
}
