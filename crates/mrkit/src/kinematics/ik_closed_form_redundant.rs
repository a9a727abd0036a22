//! 7R arms with a spherical wrist and one redundant joint (the iiwa of practice exercise 4.1,
//! the WAM of Example 4.6): fixing one joint `j` at a value `q` leaves a 6R chain that
//! [`super::ik_closed_form_6r::Solver6`] solves.
//!
//! With `e_j = exp([S_j] q)`, `e_j exp([S_k] θ) = exp([Ad_{e_j} S_k] θ) e_j` (book eq. 3.85), so
//! `e1 ⋯ e7 M = e1 ⋯ e_{j−1} exp([S'_{j+1}]θ_{j+1}) ⋯ exp([S'_7]θ_7) M'` with
//! `S'_k = [Ad_{e_j}] S_k` (k > j) and `M' = e_j M`: the 6R chain of the other joints.
use nalgebra::{Matrix4, Vector6};

use super::ik_closed_form_6r::Solver6;
use crate::lie::se3;
use crate::lie::se3::screw_exp;

/// Which joint is tried first when the redundant joint is detected: joint 3 (index 2), the
/// usual redundancy parameter of iiwa- and WAM-type arms (its axis passes through the
/// shoulder), then joints 1, 2, 4, 5, 6, 7.
const PREFERENCE: [usize; 7] = [2, 0, 1, 3, 4, 5, 6];

/// A 7R chain with joint `joint` as the redundancy parameter.
#[derive(Clone, Debug)]
pub(super) struct Redundant {
    pub(super) joint: usize,
    screws: Vec<Vector6<f64>>,
    home: Matrix4<f64>,
    kind: &'static str,
}

impl Redundant {
    /// The redundant joint `joint` (0-based), or the first of [`PREFERENCE`] whose fixing leaves
    /// a 6R chain with a closed form (checked at two values of the fixed joint).
    pub(super) fn detect(
        screws: &[Vector6<f64>],
        home: &Matrix4<f64>,
        joint: Option<usize>,
    ) -> std::result::Result<Self, String> {
        if screws.len() != 7 {
            return Err(format!(
                "a redundant closed form needs 7 joints, the chain has {}",
                screws.len()
            ));
        }
        let mut r = Redundant {
            joint: 0,
            screws: screws.to_vec(),
            home: *home,
            kind: "",
        };
        let try_joint = |r: &mut Redundant, j: usize| -> std::result::Result<(), String> {
            r.joint = j;
            let a = r.reduce(0.0)?;
            let b = r.reduce(1.0)?;
            if a.describe() != b.describe() {
                return Err("the structure changes with the fixed joint".into());
            }
            r.kind = a.describe();
            Ok(())
        };
        match joint {
            Some(j) if j >= 7 => Err(format!("joint index {j} out of range for 7 joints")),
            Some(j) => try_joint(&mut r, j)
                .map(|()| r)
                .map_err(|m| format!("with joint {} fixed: {m}", j + 1)),
            None => {
                for j in PREFERENCE {
                    if try_joint(&mut r, j).is_ok() {
                        return Ok(r);
                    }
                }
                Err(
                    "no joint of the 7R chain leaves, when fixed, a 6R chain with a spherical \
                     wrist or three parallel axes"
                        .into(),
                )
            }
        }
    }

    /// "spherical wrist" or "three parallel axes": the structure of the reduced chain.
    pub(super) fn describe(&self) -> &'static str {
        self.kind
    }

    /// The 6R solver of the chain with the redundant joint fixed at `q`.
    pub(super) fn reduce(&self, q: f64) -> std::result::Result<Solver6, String> {
        let j = self.joint;
        let ej = screw_exp(&self.screws[j], q);
        let ad = se3::adjoint(&ej);
        let mut s6 = Vec::with_capacity(6);
        for (k, s) in self.screws.iter().enumerate() {
            match k.cmp(&j) {
                std::cmp::Ordering::Less => s6.push(*s),
                std::cmp::Ordering::Greater => s6.push(ad * s),
                std::cmp::Ordering::Equal => {}
            }
        }
        Solver6::detect(&s6, &(ej * self.home))
    }
}
