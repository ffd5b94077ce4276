//! Composite rigid-body algorithm (CRBA): the joint-space mass matrix
//! `D(q) = sum_b J_b^T I_b J_b + diag(armature)` (n x n, symmetric positive definite for a fully
//! massive tree; the armature, the reflected rotor inertias of [`super::actuator`], is zero
//! unless the model has it).
//!
//! Featherstone's two passes, with the composite inertias in world coordinates: the forward
//! pass is forward kinematics (`0..n`) plus each body's inertia (a [`crate::spatial::SpatialInertia`] about the
//! world origin: 10 numbers) and axis in world coordinates; the backward pass (`n..0`)
//! accumulates the composite inertia of each subtree, `Ycrb_parent += Ycrb_i` (plain sums: both
//! are about the world origin), and with `F = Ycrb_i S_i` sets `D_ij = S_j^T F` for every
//! ancestor `j` of `i` (walking the parent chain: joints on other branches stay zero). Both triangles are filled; entries of joints
//! on different branches are zero. What does not live here: its derivatives (`lagrange`).

use super::kinematics::forward_kinematics_inline;
use crate::data::Data;
use crate::error::Result;
use crate::model::Model;
use nalgebra::DMatrix;

/// CRBA mass matrix `D(q)` (n x n, both triangles), in `data.mass_matrix`. Also fills
/// `data.world_axis`, `data.world_ycrb` (composite inertias, world frame) and the kinematics.
/// Checks `q`.
///
/// # Errors
/// [`SizeMismatch`](crate::Error::SizeMismatch) / [`NonFinite`](crate::Error::NonFinite) for a
/// bad `q`; [`OutOfMemory`](crate::Error::OutOfMemory) when the n x n buffer cannot be
/// allocated.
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
    data.ensure_square()?;
    crba_unchecked(model, data, q);
    Ok(&data.mass_matrix)
}

/// [`crba`] without the checks on `q` (`data.mass_matrix` must be sized: [`Data::new`] for
/// small models, [`Data::ensure_square`] otherwise).
///
/// World-frame variant of the backward pass (as Pinocchio's `Convention::WORLD`): each body's
/// inertia is moved to world coordinates once, composite inertias are then plain sums of 10
/// numbers, and `D_ij = S_j . (Ycrb_i S_i)` needs one 6-vector dot product per ancestor instead
/// of a force transform per ancestor.
pub fn crba_unchecked(model: &Model, data: &mut Data, q: &[f64]) {
    super::kinematics::avx2_dispatch!(
        crba_body,
        crba_avx2,
        (model: &Model, data: &mut Data, q: &[f64])
    );
}

#[inline(always)]
fn crba_body(model: &Model, data: &mut Data, q: &[f64]) {
    forward_kinematics_inline(model, data, q);
    let n = model.dof();
    for i in 0..n {
        let x = &data.world_from_joint[i];
        data.world_axis[i] = model.joints[i].subspace_in(x);
        data.world_ycrb[i] = x.act_inertia_about_origin(&model.inertias[i]);
    }
    data.mass_matrix.as_mut_slice().fill(0.0);
    let m = data.mass_matrix.as_mut_slice();
    // Composite inertias first, in a loop of their own: reading a composite right after the
    // child's `+=` wrote it, with another load pattern, stalls on store forwarding.
    for i in (0..n).rev() {
        if let Some(p) = model.parents[i] {
            let (head, tail) = data.world_ycrb.split_at_mut(i);
            head[p] += tail[0];
        }
    }
    for i in (0..n).rev() {
        let s_i = data.world_axis[i];
        let f = data.world_ycrb[i].mul_motion(&s_i);
        m[i * n + i] = s_i.dot(&f) + model.armature[i];
        let mut j = model.parents[i];
        while let Some(k) = j {
            let d_ik = data.world_axis[k].dot(&f);
            m[k * n + i] = d_ik;
            m[i * n + k] = d_ik;
            j = model.parents[k];
        }
    }
}

/// Moved to [`batch`](super::batch), declared once with the Python binding (see
/// [`super::batch::crba_batch`]).
pub use super::batch::crba_batch;
