//! Composite rigid-body algorithm (CRBA): the joint-space mass matrix
//! `D(q) = sum_b J_b^T I_b J_b` (n x n, symmetric positive definite for a fully massive tree).
//!
//! Featherstone's two passes in local joint frames: the forward pass is forward kinematics
//! (`0..n`); the backward pass (`n..0`) accumulates the composite inertia of each subtree,
//! `Ycrb_parent += X Ycrb_i`, and walks the force `F = Ycrb_i S_i` up to the root, so that
//! `D_ij = S_j^T F` for every ancestor `j` of `i`. Both triangles are filled; entries of joints
//! on different branches are zero. What does not live here: its derivatives (`lagrange`).

use super::kinematics::forward_kinematics_unchecked;
use crate::data::Data;
use crate::error::Result;
use crate::model::Model;
use nalgebra::DMatrix;

/// CRBA mass matrix `D(q)` (n x n, both triangles), in `data.mass_matrix`. Also fills
/// `data.ycrb` (composite inertias, joint frames) and the kinematics. Checks `q`.
///
/// # Example
/// ```
/// let model = denavit::models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
/// let mut data = denavit::Data::new(&model);
/// let d = denavit::algorithm::crba(&model, &mut data, &[0.3, 0.0]).unwrap();
/// // Stretched out, two uniform unit rods: D_22 = 1/3, D_11 = 1/3 + 1/3 + 1 + 1 = 8/3.
/// assert!((d[(1, 1)] - 1.0 / 3.0).abs() < 1e-12);
/// assert!((d[(0, 0)] - 8.0 / 3.0).abs() < 1e-12);
/// ```
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> Result<&'a DMatrix<f64>> {
    model.check_q("q", q)?;
    crba_unchecked(model, data, q);
    Ok(&data.mass_matrix)
}

/// [`crba`] without the checks on `q`.
pub fn crba_unchecked(model: &Model, data: &mut Data, q: &[f64]) {
    // Forward pass: placements.
    forward_kinematics_unchecked(model, data, q);
    let n = model.dof();
    data.ycrb.copy_from_slice(&model.inertias);
    data.mass_matrix.fill(0.0);
    // Backward pass: composite inertias and the columns of D.
    for i in (0..n).rev() {
        let s_i = model.joint_types[i].motion_subspace(&model.joint_axes[i]);
        let mut f = data.ycrb[i].mul_motion(&s_i);
        data.mass_matrix[(i, i)] = s_i.dot(&f);
        let mut j = i;
        while let Some(p) = model.parents[j] {
            f = data.parent_from_joint[j].act_force(&f);
            j = p;
            let s_j = model.joint_types[j].motion_subspace(&model.joint_axes[j]);
            let d_ij = s_j.dot(&f);
            data.mass_matrix[(i, j)] = d_ij;
            data.mass_matrix[(j, i)] = d_ij;
        }
        if let Some(p) = model.parents[i] {
            let y = data.parent_from_joint[i].act_inertia(&data.ycrb[i]);
            data.ycrb[p] = data.ycrb[p].add(&y);
        }
    }
}

/// Mass matrices for `N` configurations (rayon): `q` is `N x dof`, `out` is `N x dof x dof`
/// (row-major per matrix).
pub fn crba_batch(model: &Model, q: &[f64], out: &mut [f64]) -> Result<()> {
    let n = model.dof();
    super::batch::for_each_row(model, &[(q, n)], out, n * n, |m, d, ins, o| {
        crba(m, d, ins[0])?;
        for r in 0..n {
            for c in 0..n {
                o[r * n + c] = d.mass_matrix[(r, c)];
            }
        }
        Ok(())
    })
}
