//! The mass matrix by the composite-rigid-body algorithm (Featherstone, *Rigid Body Dynamics
//! Algorithms*, section 6.2), O(n²) where the reference builds M column by column from n RNEA
//! passes (book section 8.4). M = Σ_i J_iᵀ G_i J_i (eq. 8.57) follows.
//!
//! Everything is expressed in the base frame {0}, so that the O(n²) part is only dot products.
//! With `T_{0,i}` the pose of link frame {i}, `S_i = [Ad_{T_{0,i}}] A_i` joint i's axis in {0}
//! (column i of the space Jacobian) and `I^c_i = Σ_{k ≥ i} [Ad_{T_{k,0}}]ᵀ G_k [Ad_{T_{k,0}}]`
//! the composite inertia of links i..n in {0} (eq. 8.42, summed from the tip down), joint i's
//! unit acceleration with all the outboard links locked needs the wrench `F_i = I^c_i S_i`, and
//! `M_ij = M_ji = S_jᵀ F_i` for j ≤ i.
//!
//! The composite inertias are kept as ten numbers ([`RigidInertia`]: m, h = m c, I about the
//! origin) rather than 6×6 matrices, each `G_k` moved to {0} with one rotation and one
//! parallel-axis shift. Only the lower triangle is computed; the upper one is mirrored. Inertias
//! that are not exactly of rigid-body structure (moved between frames in floating point, or off
//! by up to the 1e-9 relative that the validation tolerates) take the general path: the same recursion in the link frames on 6×6 matrices,
//! `I^c_i = G_i + [Ad_{T_{i+1,i}}]ᵀ I^c_{i+1} [Ad_{T_{i+1,i}}]`, `F = I^c_i A_i` carried down
//! the chain by `F ← [Ad_{T_{j+1,j}}]ᵀ F`, so that M is exactly that of the matrices given (and
//! agrees with RNEA's columns to rounding either way).

use super::{Workspace, check_call};
use crate::error::{MrError, Result};
use crate::lie::Se3;
use crate::model::LinkInertias;
use crate::spatial::inertia::RigidInertia;

/// M(θ) into `out`, an n × n row-major buffer.
pub fn crba(li: &LinkInertias, ws: &mut Workspace, theta: &[f64], out: &mut [f64]) -> Result<()> {
    check_call(li, ws, &[("theta", theta)])?;
    let n = ws.dof();
    if out.len() != n * n {
        return Err(MrError::shape(
            "out",
            format!("{} entries", n * n),
            format!("{}", out.len()),
        ));
    }
    if !crba_base_frame(li, ws, Some(theta), out) {
        ws.link_transforms(li, theta);
        crba_link_frames(li, ws, out);
    }
    Ok(())
}

/// CRBA once `ws.xf` holds the link transforms (`out.len() == n²`).
pub(crate) fn crba_unchecked(li: &LinkInertias, ws: &mut Workspace, out: &mut [f64]) {
    if !crba_base_frame(li, ws, None, out) {
        crba_link_frames(li, ws, out);
    }
}

/// The base-frame algorithm on ten-number inertias; `false` (and `out` untouched) when some
/// `G_i` is not exactly a rigid-body inertia. The link poses come from θ when given
/// (`T_{0,i} = T_{0,i-1} M_{i-1,i} e^{[A_i]θ_i}`), else from the transforms in `ws.xf`.
fn crba_base_frame(
    li: &LinkInertias,
    ws: &mut Workspace,
    theta: Option<&[f64]>,
    out: &mut [f64],
) -> bool {
    let n = ws.dof();
    let mut pose = Se3::identity();
    for i in 0..n {
        let Some(g) = RigidInertia::from_matrix(&li.g_list[i]) else {
            return false;
        };
        pose = match theta {
            Some(th) => pose
                .compose(&Se3::from_matrix(&li.m_list[i]))
                .compose(&Se3::screw_exp(&li.a_list[i], th[i])),
            // T_{0,i} = T_{0,i-1} T_{i,i-1}⁻¹ with T_{i,i-1} = ws.xf[i].
            None => pose.compose_inverse(&ws.xf[i]),
        };
        ws.axes[i] = pose.act(&li.a_list[i]);
        ws.composite[i] = g.transform(&pose.r, &pose.p);
    }
    for i in (0..n).rev() {
        if i + 1 < n {
            let outer = ws.composite[i + 1];
            ws.composite[i] += outer;
        }
        let f = ws.composite[i].mul(&ws.axes[i]);
        let row = &mut out[i * n..i * n + i + 1];
        for (mij, s) in row.iter_mut().zip(&ws.axes) {
            *mij = s.dot(&f);
        }
    }
    for i in 0..n {
        for j in 0..i {
            out[j * n + i] = out[i * n + j];
        }
    }
    true
}

/// The link-frame algorithm on 6×6 inertias, for any symmetric `G_i`.
fn crba_link_frames(li: &LinkInertias, ws: &mut Workspace, out: &mut [f64]) {
    let n = ws.dof();
    for i in 0..n {
        ws.inertia[i] = li.g_list[i];
    }
    for i in (0..n).rev() {
        let mut f = ws.inertia[i] * li.a_list[i];
        out[i * n + i] = f.dot(&li.a_list[i]);
        let mut j = i;
        while j > 0 {
            f = ws.xf[j].coact(&f);
            j -= 1;
            let mij = f.dot(&li.a_list[j]);
            out[i * n + j] = mij;
            out[j * n + i] = mij;
        }
        if i > 0 {
            let add = ws.xf[i].congruence(&ws.inertia[i]);
            ws.inertia[i - 1] += add;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lie::{se3, so3};
    use crate::model::OpenChain;
    use crate::spatial::inertia;
    use nalgebra::{Matrix4, Matrix6, Vector3, Vector6};

    /// A 4-joint chain with tilted axes, offset centres of mass and rotated inertias.
    fn chain(moved: bool, perturb: f64) -> OpenChain {
        let mut screws = Vec::new();
        let mut m_list = Vec::new();
        let mut g_list = Vec::new();
        for i in 0..4 {
            let k = i as f64;
            let r = so3::exp(&Vector3::new(0.3 * k, -0.2, 0.1 + 0.05 * k));
            m_list.push(se3::from_rp(&r, &Vector3::new(0.1, 0.2 * k, 0.3)));
            let w = Vector3::new(0.2, 1.0 - 0.1 * k, 0.3 * k).normalize();
            let q = Vector3::new(0.1 * k, 0.0, 0.4 * k);
            screws.push(if i == 2 {
                se3::join(&Vector3::zeros(), &w)
            } else {
                se3::join(&w, &(-w.cross(&q)))
            });
            let rot = so3::exp(&Vector3::new(0.4, 0.1 * k, -0.3));
            let ic = rot * inertia::cuboid(1.0 + k, 0.3, 0.2, 0.1).unwrap() * rot.transpose();
            let mut g = inertia::spatial_inertia(1.0 + k, &Vector3::new(0.05, -0.1 * k, 0.02), &ic)
                .unwrap();
            if i == 1 && moved {
                // Moved to a rotated frame: rigid-body structure only to rounding.
                g = inertia::change_frame(
                    &g,
                    &se3::from_rp(&so3::exp(&Vector3::new(0.7, -0.5, 0.2)), &Vector3::zeros()),
                );
            }
            if i == 2 {
                // Off-structure by more than rounding (the validation still accepts it).
                g[(3, 4)] += perturb;
                g[(4, 3)] += perturb;
            }
            g_list.push(g);
        }
        m_list.push(Matrix4::identity());
        let home = m_list.iter().fold(Matrix4::identity(), |a, b| a * b);
        OpenChain::from_space(home, screws, false)
            .unwrap()
            .with_inertias(m_list, g_list)
            .unwrap()
    }

    /// M from both paths and from n RNEA columns.
    fn three_ways(c: &OpenChain) -> (Vec<f64>, Vec<f64>, Vec<f64>, bool) {
        let li = c.require_inertias().unwrap();
        let n = c.dof();
        let th = [0.4, -1.1, 0.7, 2.0];
        let mut ws = Workspace::new(n);
        let mut fast = vec![0.0; n * n];
        ws.link_transforms(li, &th);
        let rigid = crba_base_frame(li, &mut ws, None, &mut fast);
        let mut direct = vec![0.0; n * n];
        assert_eq!(crba_base_frame(li, &mut ws, Some(&th), &mut direct), rigid);
        if rigid {
            for k in 0..n * n {
                assert!((direct[k] - fast[k]).abs() < 1e-13);
            }
        }
        let mut general = vec![0.0; n * n];
        crba_link_frames(li, &mut ws, &mut general);
        let mut cols = vec![0.0; n * n];
        let mut col = vec![0.0; n];
        let zero = vec![0.0; n];
        for j in 0..n {
            let mut e = vec![0.0; n];
            e[j] = 1.0;
            super::super::rnea(
                li,
                &mut ws,
                &th,
                &zero,
                &e,
                &Vector3::zeros(),
                None,
                &mut col,
            )
            .unwrap();
            for i in 0..n {
                cols[i * n + j] = col[i];
            }
        }
        (fast, general, cols, rigid)
    }

    #[test]
    fn base_frame_path_agrees_with_link_frames_and_rnea() {
        let (fast, general, cols, rigid) = three_ways(&chain(false, 0.0));
        assert!(rigid, "rigid-body inertias must take the ten-number path");
        for k in 0..16 {
            assert!(
                (fast[k] - general[k]).abs() < 1e-13,
                "{k}: {fast:?} vs {general:?}"
            );
            assert!(
                (fast[k] - cols[k]).abs() < 1e-12,
                "{k}: {fast:?} vs {cols:?}"
            );
            assert_eq!(fast[(k % 4) * 4 + k / 4], fast[k]);
        }
    }

    #[test]
    fn off_structure_inertias_take_the_general_path() {
        for (moved, perturb) in [(true, 0.0), (false, 1e-10), (true, 1e-10)] {
            let c = chain(moved, perturb);
            let (_, general, cols, rigid) = three_ways(&c);
            assert!(!rigid);
            for k in 0..16 {
                assert!((general[k] - cols[k]).abs() < 1e-13);
            }
            let li = c.require_inertias().unwrap();
            let mut ws = Workspace::new(4);
            let mut m = vec![0.0; 16];
            crba(li, &mut ws, &[0.4, -1.1, 0.7, 2.0], &mut m).unwrap();
            assert_eq!(m, general);
        }
    }

    #[test]
    fn rigid_inertia_matches_the_matrix_formulas() {
        let rot = so3::exp(&Vector3::new(0.3, -0.8, 0.5));
        let ic = rot * inertia::cuboid(2.5, 0.3, 0.5, 0.2).unwrap() * rot.transpose();
        let g = inertia::spatial_inertia(2.5, &Vector3::new(0.1, -0.3, 0.2), &ic).unwrap();
        let b = RigidInertia::from_matrix(&g).unwrap();
        assert_eq!(b.to_matrix(), g);
        let v = Vector6::new(0.3, -1.2, 0.5, 2.0, 0.1, -0.7);
        assert!((b.mul(&v) - g * v).norm() < 1e-14);
        let t_ab = se3::from_rp(
            &so3::exp(&Vector3::new(-0.6, 0.2, 1.1)),
            &Vector3::new(0.4, -0.9, 0.3),
        );
        let moved = b.transform(
            &t_ab.fixed_view::<3, 3>(0, 0).into_owned(),
            &Vector3::new(0.4, -0.9, 0.3),
        );
        let want = inertia::change_frame(&g, &se3::inverse(&t_ab));
        assert!((moved.to_matrix() - want).abs().max() < 1e-13);
        let mut sum = b;
        sum += moved;
        assert!((sum.to_matrix() - (g + want)).abs().max() < 1e-13);
        // Anything off the structure is refused, NaN included.
        for (r, c) in [(3, 4), (4, 4), (0, 3), (1, 5), (5, 1), (4, 2)] {
            let mut bad: Matrix6<f64> = g;
            bad[(r, c)] += 1e-15;
            assert!(RigidInertia::from_matrix(&bad).is_none(), "({r}, {c})");
        }
        // The rotational block may be asymmetric by rounding, not more.
        let mut skew = g;
        skew[(0, 1)] += 1e-15;
        let b2 = RigidInertia::from_matrix(&skew).unwrap();
        assert!((b2.i[(0, 1)] - b2.i[(1, 0)]).abs() == 0.0);
        skew[(0, 1)] += 1e-9;
        assert!(RigidInertia::from_matrix(&skew).is_none());
        let mut nan = g;
        nan[(2, 2)] = f64::NAN;
        assert!(RigidInertia::from_matrix(&nan).is_none());
    }
}
