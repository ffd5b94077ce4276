//! Analytic derivatives of the rigid-body dynamics (Carpentier and Mansard, 2018, as
//! Pinocchio's `computeRNEADerivatives` / `computeABADerivatives`): `d tau / d(q, qdot, qddot)`
//! of inverse dynamics `tau = RNEA(q, qdot, qddot)` (gravity included) and
//! `d qddot / d(q, qdot, tau)` of forward dynamics `qddot = ABA(q, qdot, tau)`.
//!
//! Everything is in world coordinates, spatial vectors about the world origin, so a change of
//! `q_k` moves the whole subtree of joint `k` rigidly: a quantity `X` attached to that subtree
//! changes by `S_k x X` (motions) or `S_k x* X` (forces, inertias), plus what the change does
//! inside the subtree. With `V_i`, `A_i` (base at `-g`), the body inertias `I_i`, the body forces
//! `F_i = I_i A_i + V_i x* I_i V_i`, and for every joint `k` (parent `p`)
//!
//! - `dV/dq_k = V_p x S_k`, `dA/dq_k = A_p x S_k + V_p x (V_p x S_k)`,
//!   `dA/dqdot_k = (V_k + V_p) x S_k` (the part of the subtree's velocity/acceleration change
//!   that is the same for every body of it, minus the rigid transport),
//! - `B_i = V_i x* I_i - I_i V_i x + (. x* I_i V_i)` (`d F_i = I_i dA_i + B_i dV_i`),
//!
//! one backward pass accumulates the composites `Ycrb_j = sum I`, `Bcrb_j = sum B`,
//! `Fc_j = sum F` over the subtree of `j`, and with `y = Ycrb_j S_j`, `b = Bcrb_j^T S_j`
//!
//! - for `k` an ancestor of `j` or `j` itself: `dtau_j/dq_k = y . dA/dq_k + b . dV/dq_k`,
//!   `dtau_j/dqdot_k = y . dA/dqdot_k + b . S_k`, `D_jk = y . S_k`;
//! - for `i` a strict ancestor of `j`: `dtau_i/dq_j = S_i . (S_j x* Fc_j + Ycrb_j dA/dq_j +
//!   Bcrb_j dV/dq_j)`, `dtau_i/dqdot_j = S_i . (Ycrb_j dA/dqdot_j + Bcrb_j S_j)`;
//! - zero between joints on different branches.
//!
//! Forward dynamics: `d qddot = -D^-1 d tau` at `qddot = FD(q, qdot, tau)`, and
//! `d qddot / d tau = D^-1`, by Featherstone's sparse `D = L^T L` factorisation (no fill-in on a
//! tree). `qddot` itself comes from the same passes, not from a separate ABA: a first backward
//! pass at zero joint accelerations gives `D` and the bias torques, `qddot = D^-1 (tau - bias)`,
//! and since world-frame accelerations are linear in `qddot` (`A_i += sum S_k qddot_k` over the
//! ancestors), the second backward pass only adds that part's forces (see `fd_passes`).
//!
//! Actuator terms (armature, viscous and Coulomb friction, [`super::actuator`]) add
//! `diag(armature)` to `dtau_da`, `diag(viscous)` to `dtau_dv` and nothing (away from
//! `qdot = 0`) for Coulomb friction, at the end of `derivative_passes` (shared by the inverse
//! and forward derivatives, which then follow from `dtau_da = D(q) + diag(armature)`).
//! What does not live here: the dynamics themselves (`rnea`, `crba`, `aba`), the regressor
//! (`regressor`).

use super::kinematics::forward_kinematics_unchecked;
use crate::data::Data;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::spatial::{CoriolisFactor, Force, Motion};
use nalgebra::{DMatrix, Vector3};

/// Analytic derivatives of the RNEA inverse dynamics at `(q, qdot, qddot)`: fills
/// `data.derivatives.dtau_dq`, `dtau_dv` and `dtau_da = D(q) + diag(armature)` (each n x n, row
/// `i` is joint `i`'s torque, column `k` the variable; gravity included in `dtau_dq`, as
/// Pinocchio's; viscous friction in `dtau_dv`) and `data.tau` (the torques themselves, actuator
/// terms included). Checks the inputs; sizes the buffers on first use and
/// allocates nothing afterwards.
///
/// # Errors
/// [`Error::SizeMismatch`] when `q`, `v` or `a` does not have `dof` entries, [`Error::NonFinite`]
/// for a non-finite entry, [`Error::InvalidParameter`] when the n x n buffers cannot be allocated.
///
/// # Example
/// ```
/// let model = denavit::models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
/// let mut data = denavit::Data::new(&model);
/// let (q, v, a) = ([0.3, -0.2], [0.5, 1.0], [0.0, 0.0]);
/// denavit::algorithm::derivatives::rnea_derivatives(&model, &mut data, &q, &v, &a).unwrap();
/// // d tau / d qddot is the mass matrix
/// let d = denavit::algorithm::crba(&model, &mut denavit::Data::new(&model), &q).unwrap().clone();
/// assert!((&data.derivatives.dtau_da - d).amax() < 1e-12);
/// ```
pub fn rnea_derivatives(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<()> {
    super::rnea::check_qva(model, q, v, a)?;
    data.ensure_derivatives(model.dof())?;
    rnea_derivatives_unchecked(model, data, q, v, a);
    Ok(())
}

/// The velocity factor `B_i = V x* I - I [V x] + (. x* h)` of the derivatives is twice the
/// Coriolis factor: one type, built by [`CoriolisFactor::doubled`] (this name was a type of its
/// own, with the same `mul_motion`, `tr_mul_motion_angular` and `to_matrix`).
pub type VelocityFactor = CoriolisFactor;

/// [`rnea_derivatives`] without the input checks; the buffers must have been sized by
/// [`Data::ensure_derivatives`] for this model.
pub fn rnea_derivatives_unchecked(model: &Model, data: &mut Data, q: &[f64], v: &[f64], a: &[f64]) {
    forward_kinematics_unchecked(model, data, q);
    derivative_passes(model, data, v, a);
}

/// Whether every joint's parent is the joint before it (a serial chain): then every entry of
/// the derivative matrices is written and none needs zeroing first.
#[inline]
fn is_chain(parents: &[Option<usize>]) -> bool {
    parents
        .iter()
        .enumerate()
        .all(|(i, p)| *p == i.checked_sub(1))
}

/// The two passes of [`rnea_derivatives_unchecked`] on the kinematics already in `data`, into
/// `data.derivatives.dtau_dq`, `dtau_dv`, `dtau_da`.
fn derivative_passes(model: &Model, data: &mut Data, v: &[f64], a: &[f64]) {
    let d = &mut data.derivatives;
    let mut dq = std::mem::replace(&mut d.dtau_dq, DMatrix::zeros(0, 0));
    let mut dv = std::mem::replace(&mut d.dtau_dv, DMatrix::zeros(0, 0));
    let mut da = std::mem::replace(&mut d.dtau_da, DMatrix::zeros(0, 0));
    passes::<false>(
        model,
        data,
        v,
        a,
        [dq.as_mut_slice(), dv.as_mut_slice(), da.as_mut_slice()],
        1.0,
    );
    let d = &mut data.derivatives;
    (d.dtau_dq, d.dtau_dv, d.dtau_da) = (dq, dv, da);
}

/// The index of entry `(r, c)` of an n x n matrix, row-major or column-major.
#[inline(always)]
fn at<const ROW_MAJOR: bool>(n: usize, r: usize, c: usize) -> usize {
    if ROW_MAJOR {
        r * n + c
    } else {
        c * n + r
    }
}

/// The forward and backward passes on the kinematics already in `data`: `out = [dtau_dq,
/// dtau_dv, dtau_da]` (n x n each, in the layout `ROW_MAJOR` says), the first two times `sign`
/// (-1 gives the right-hand sides of the forward-dynamics derivatives), actuator terms
/// included; the torques into `data.tau`. The temporaries are `data.derivatives`'.
fn passes<const ROW_MAJOR: bool>(
    model: &Model,
    data: &mut Data,
    v: &[f64],
    a: &[f64],
    out: [&mut [f64]; 3],
    sign: f64,
) {
    let n = model.dof();
    forward_pass(model, data, v, Some(a));
    let [dq, dv, da] = out;
    if !is_chain(&model.parents) {
        // entries between joints on different branches stay zero
        dq.fill(0.0);
        dv.fill(0.0);
        da.fill(0.0);
    }
    let d = &mut data.derivatives;
    // Backward pass: composites of each subtree, then its row and column.
    for j in (0..n).rev() {
        let (ycrb, bcrb, fc) = (d.world_ycrb[j], d.world_b[j], d.world_f[j]);
        data.tau[j] = d.world_axis[j].dot(&fc);
        let y = entries::<ROW_MAJOR>(model, d, j, &fc, [&mut *dq, &mut *dv], sign);
        // dtau_da: D_jk = S_k . Ycrb_j S_j, both triangles
        let s_j = d.world_axis[j];
        da[j * n + j] = s_j.dot(&y) * sign;
        let mut k = model.parents[j];
        while let Some(kk) = k {
            let m = d.world_axis[kk].dot(&y) * sign;
            da[at::<ROW_MAJOR>(n, j, kk)] = m;
            da[at::<ROW_MAJOR>(n, kk, j)] = m;
            k = model.parents[kk];
        }
        if let Some(p) = model.parents[j] {
            d.world_ycrb[p] += ycrb;
            d.world_b[p] += bcrb;
            d.world_f[p] += fc;
        }
    }
    // Actuator terms: dtau_da += diag(armature), dtau_dv += diag(viscous); Coulomb friction has
    // no derivative away from qdot = 0. The torques get the actuator torques too.
    for i in 0..n {
        dv[i * n + i] += sign * model.viscous_friction[i];
        da[i * n + i] += model.armature[i];
    }
    super::actuator::add_actuator_torques(model, Some(v), Some(a), data.tau.as_mut_slice());
}

/// The forward pass on the kinematics in `data`: world axes, velocities, accelerations (at
/// `a`, or zero joint accelerations), body forces, velocity factors and the per-joint columns
/// into `data.derivatives`; each body's own inertia also into `data.world_ycrb` (the
/// derivatives' copy becomes the subtree composite in the backward pass).
#[inline(always)]
fn forward_pass(model: &Model, data: &mut Data, v: &[f64], a: Option<&[f64]>) {
    let n = model.dof();
    let d = &mut data.derivatives;
    let a_base = Motion::new(-model.gravity, Vector3::zeros());
    for i in 0..n {
        let x = &data.world_from_joint[i];
        let s = model.joint_types[i].subspace_in(x, &model.joint_axes[i]);
        let (v_p, a_p) = match model.parents[i] {
            Some(p) => (d.world_v[p], d.world_a[p]),
            None => (Motion::zero(), a_base),
        };
        let vi = v_p + s * v[i];
        let dv = v_p.cross(&s);
        let mut ai = a_p + dv * v[i];
        if let Some(a) = a {
            ai += s * a[i];
        }
        let inertia = x.act_spatial_inertia(&model.inertias[i].about_origin());
        let h = inertia.mul_motion(&vi);
        d.world_f[i] = inertia.mul_motion(&ai) + vi.cross_force(&h);
        d.world_b[i] = CoriolisFactor::doubled(&inertia, &vi, &h);
        d.world_ycrb[i] = inertia;
        data.world_ycrb[i] = inertia;
        d.world_axis[i] = s;
        d.world_v[i] = vi;
        d.world_a[i] = ai;
        d.dv_dq[i] = dv;
        d.da_dq[i] = a_p.cross(&s) + v_p.cross(&dv);
        d.da_dv[i] = (vi + v_p).cross(&s);
    }
}

/// Row `j` of `dtau_dq`, `dtau_dv` at `j` and its ancestors, and column `j` at its strict
/// ancestors (times `sign`), from the composites of `j`'s subtree in `d` (`fc` its net force);
/// returns `sign Ycrb_j S_j` (the mass-matrix column's force).
#[inline(always)]
fn entries<const ROW_MAJOR: bool>(
    model: &Model,
    d: &crate::data::DerivativeData,
    j: usize,
    fc: &Force,
    out: [&mut [f64]; 2],
    sign: f64,
) -> Force {
    let n = model.dof();
    let [dq, dv] = out;
    let s_j = d.world_axis[j];
    let (ycrb, bcrb) = (&d.world_ycrb[j], &d.world_b[j]);
    // y = Ycrb S_j; B^T S_j has no linear part
    let y = ycrb.mul_motion(&s_j) * sign;
    let b = bcrb.tr_mul_motion_angular(&s_j) * sign;
    let p_q =
        (s_j.cross_force(fc) + ycrb.mul_motion(&d.da_dq[j]) + bcrb.mul_motion(&d.dv_dq[j])) * sign;
    let p_v = (ycrb.mul_motion(&d.da_dv[j]) + bcrb.mul_motion(&s_j)) * sign;
    // the diagonal
    let jj = j * n + j;
    dq[jj] = d.da_dq[j].dot(&y) + b.dot(&d.dv_dq[j].angular);
    dv[jj] = d.da_dv[j].dot(&y) + b.dot(&s_j.angular);
    // row j at the strict ancestors k (columns), and column j at them (rows)
    let mut k = model.parents[j];
    while let Some(kk) = k {
        let s_k = &d.world_axis[kk];
        let (rj, ck) = (at::<ROW_MAJOR>(n, j, kk), at::<ROW_MAJOR>(n, kk, j));
        dq[rj] = d.da_dq[kk].dot(&y) + b.dot(&d.dv_dq[kk].angular);
        dv[rj] = d.da_dv[kk].dot(&y) + b.dot(&s_k.angular);
        dq[ck] = s_k.dot(&p_q);
        dv[ck] = s_k.dot(&p_v);
        k = model.parents[kk];
    }
    y
}

/// The forward-dynamics derivatives' passes on the kinematics in `data`, without the ABA:
/// a forward pass at zero joint accelerations and a first backward pass give the composites,
/// `D(q) + diag(armature)` (into `da`, both triangles) and the bias torques `b = RNEA(q, v, 0)`,
/// so that `qddot = (D + diag(armature))^-1 (tau - b - friction(v))` by the `L^T L` factor
/// (into `data.derivatives.cholesky`, `qddot` into `data.ddq`). Then the accelerations' part
/// that is linear in `qddot` is added (world frame: `A_i += sum_k S_k qddot_k` over `i`'s
/// ancestors, so `F_i += I_i that`, `dA/dq_i += (that of the parent) x S_i`), and a second
/// backward pass writes `-dtau_dq`, `-dtau_dv` at `qddot` row-major into `out` (the
/// right-hand sides of the solves). [`Error::NotPositiveDefinite`] when `D` is singular.
fn fd_passes(
    model: &Model,
    data: &mut Data,
    v: &[f64],
    tau: &[f64],
    out: [&mut [f64]; 2],
    da: &mut DMatrix<f64>,
) -> Result<()> {
    let n = model.dof();
    forward_pass(model, data, v, None);
    let chain = is_chain(&model.parents);
    let [dq, dv] = out;
    if !chain {
        dq.fill(0.0);
        dv.fill(0.0);
        da.fill(0.0);
    }
    let dm = da.as_mut_slice();
    let d = &mut data.derivatives;
    // first backward pass: composites, D and the bias torques (into data.ddq for the solve)
    for j in (0..n).rev() {
        let (ycrb, bcrb, fc) = (d.world_ycrb[j], d.world_b[j], d.world_f[j]);
        let s_j = d.world_axis[j];
        data.ddq[j] = tau[j] - s_j.dot(&fc) - super::actuator::friction_torque(model, j, v[j]);
        let y = ycrb.mul_motion(&s_j);
        dm[j * n + j] = s_j.dot(&y) + model.armature[j];
        let mut k = model.parents[j];
        while let Some(kk) = k {
            let m = d.world_axis[kk].dot(&y);
            dm[j * n + kk] = m;
            dm[kk * n + j] = m;
            k = model.parents[kk];
        }
        if let Some(p) = model.parents[j] {
            d.world_ycrb[p] += ycrb;
            d.world_b[p] += bcrb;
            d.world_f[p] += fc;
        }
    }
    let parents = &model.parents;
    ltl_in_place(parents, da, &mut d.cholesky)?;
    ltl_solve_rows(parents, d.cholesky.as_slice(), data.ddq.as_mut_slice(), n);
    let ddq = data.ddq.as_slice();
    // the part of the accelerations linear in qddot (tmp_motion), its body forces (tmp_force)
    for i in 0..n {
        let s = d.world_axis[i];
        let sa_p = match parents[i] {
            Some(p) => data.tmp_motion[p],
            None => Motion::zero(),
        };
        d.da_dq[i] += sa_p.cross(&s);
        let sa = sa_p + s * ddq[i];
        data.tmp_motion[i] = sa;
        data.tmp_force[i] = data.world_ycrb[i].mul_motion(&sa);
    }
    // second backward pass: the subtree's net force at qddot is the first pass's plus the
    // composite of those forces; the composites of inertia and B are already complete
    for j in (0..n).rev() {
        let g = data.tmp_force[j];
        let fc = d.world_f[j] + g;
        entries::<true>(model, d, j, &fc, [&mut *dq, &mut *dv], -1.0);
        if let Some(p) = parents[j] {
            data.tmp_force[p] += g;
        }
    }
    for i in 0..n {
        dv[i * n + i] -= model.viscous_friction[i];
    }
    Ok(())
}

/// Analytic derivatives of the ABA forward dynamics at `(q, qdot, tau)`: fills
/// `data.derivatives.ddq_dq = -D^-1 dtau/dq`, `ddq_dv = -D^-1 dtau/dqdot` (both taken at
/// `qddot = FD(q, qdot, tau)`, which is left in `data.ddq`) and `ddq_dtau = D^-1` (n x n each;
/// `dtau_da = D(q) + diag(armature)` stays in `data.derivatives`; `dtau_dq` and `dtau_dv` are
/// not filled: they go, negated, straight into the solves, see [`aba_derivatives_into`]; ask
/// [`rnea_derivatives`] for them). Checks the inputs;
/// [`Error::NotPositiveDefinite`] when `D(q)` is singular. No allocation after the first call.
///
/// # Errors
/// [`Error::SizeMismatch`] / [`Error::NonFinite`] for a bad `q`, `v` or `tau`,
/// [`Error::InvalidParameter`] when the buffers cannot be allocated, [`Error::NotPositiveDefinite`]
/// when the joint-space inertia `D(q)` is singular.
///
/// # Example
/// ```
/// let model = denavit::models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
/// let mut data = denavit::Data::new(&model);
/// let (q, v, tau) = ([0.3, -0.2], [0.5, 1.0], [0.1, 0.0]);
/// denavit::algorithm::derivatives::aba_derivatives(&model, &mut data, &q, &v, &tau).unwrap();
/// // d qddot / d tau is the inverse of the mass matrix
/// let d = denavit::algorithm::crba(&model, &mut denavit::Data::new(&model), &q).unwrap().clone();
/// let eye = &data.derivatives.ddq_dtau * d;
/// assert!((eye - nalgebra::DMatrix::identity(2, 2)).amax() < 1e-12);
/// ```
pub fn aba_derivatives(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> Result<()> {
    model.check_q("q", q)?;
    model.check_q("v", v)?;
    model.check_q("tau", tau)?;
    data.ensure_derivatives(model.dof())?;
    aba_derivatives_unchecked(model, data, q, v, tau)
}

/// [`aba_derivatives`] without the input checks (the positive-definiteness checks stay); the
/// buffers must have been sized by [`Data::ensure_derivatives`].
///
/// # Errors
/// [`Error::NotPositiveDefinite`] when `D(q)` is singular.
pub fn aba_derivatives_unchecked(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> Result<()> {
    let dd = &mut data.derivatives;
    let mut ddq_dq = std::mem::replace(&mut dd.ddq_dq, DMatrix::zeros(0, 0));
    let mut ddq_dv = std::mem::replace(&mut dd.ddq_dv, DMatrix::zeros(0, 0));
    let mut ddq_dtau = std::mem::replace(&mut dd.ddq_dtau, DMatrix::zeros(0, 0));
    let r = aba_derivatives_into(
        model,
        data,
        q,
        v,
        tau,
        [
            ddq_dq.as_mut_slice(),
            ddq_dv.as_mut_slice(),
            ddq_dtau.as_mut_slice(),
        ],
    );
    // the solves leave them row-major: to nalgebra's column-major (D^-1 is symmetric)
    ddq_dq.transpose_mut();
    ddq_dv.transpose_mut();
    let dd = &mut data.derivatives;
    (dd.ddq_dq, dd.ddq_dv, dd.ddq_dtau) = (ddq_dq, ddq_dv, ddq_dtau);
    r
}

/// [`aba_derivatives_unchecked`] into `out = [ddq_dq, ddq_dv, ddq_dtau]`, three row-major n x n
/// buffers (the layout of numpy's arrays), with no transposition: the inverse-dynamics
/// derivatives are written, negated and row-major, straight into the first two as the
/// right-hand sides of `D X = -dtau`, which are then solved in place. Leaves `qddot` in
/// `data.ddq` and `dtau_da = D(q) + diag(armature)` in `data.derivatives`, but not `dtau_dq`,
/// `dtau_dv` (those are [`rnea_derivatives`]'). The buffers of `data` must have been sized by
/// [`Data::ensure_derivatives`]; each of `out` holds n^2 numbers.
///
/// # Errors
/// [`Error::NotPositiveDefinite`] when `D(q)` is singular.
pub fn aba_derivatives_into(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    out: [&mut [f64]; 3],
) -> Result<()> {
    forward_kinematics_unchecked(model, data, q);
    let mut da = std::mem::replace(&mut data.derivatives.dtau_da, DMatrix::zeros(0, 0));
    let [x_q, x_v, x_tau] = out;
    let r = fd_passes(model, data, v, tau, [&mut *x_q, &mut *x_v], &mut da);
    data.derivatives.dtau_da = da;
    r?;
    let dd = &mut data.derivatives;
    dd.ddq.copy_from_slice(data.ddq.as_slice());
    let parents = &model.parents;
    let n = model.dof();
    let l = dd.cholesky.as_slice();
    ltl_solve_rows(parents, l, x_q, n);
    ltl_solve_rows(parents, l, x_v, n);
    ltl_inverse(parents, l, x_tau, n);
    Ok(())
}

/// Featherstone's `L^T L` factorisation of the joint-space inertia (RBDA section 6.5): `D =
/// L^T L` with `L` lower triangular and `L_ki` non-zero only for `i` an ancestor of `k` (or `k`
/// itself), so the tree's sparsity is kept (no fill-in) and the work is O(n depth^2). Written
/// into `l` (its other entries are copies of `a` and not used); no allocation;
/// [`Error::NotPositiveDefinite`] for a pivot `<= 1e-14 max|a_ii|`.
fn ltl_in_place(parents: &[Option<usize>], a: &DMatrix<f64>, l: &mut DMatrix<f64>) -> Result<()> {
    let n = a.nrows();
    let scale = (0..n).map(|i| a[(i, i)].abs()).fold(0.0, f64::max);
    l.copy_from(a);
    let h = l.as_mut_slice();
    // entry (r, c) is at c * n + r
    for k in (0..n).rev() {
        let dkk = h[k * n + k];
        if !(dkk > 1e-14 * scale) {
            return Err(Error::NotPositiveDefinite {
                what: "joint-space inertia D(q)".into(),
                detail: format!("L^T L pivot {k} is {dkk:e} (a massless subtree?)"),
            });
        }
        let lkk = dkk.sqrt();
        h[k * n + k] = lkk;
        let mut i = parents[k];
        while let Some(ii) = i {
            h[ii * n + k] /= lkk;
            i = parents[ii];
        }
        let mut i = parents[k];
        while let Some(ii) = i {
            let lki = h[ii * n + k];
            let mut j = Some(ii);
            while let Some(jj) = j {
                h[jj * n + ii] -= lki * h[jj * n + k];
                j = parents[jj];
            }
            i = parents[ii];
        }
    }
    Ok(())
}

/// Solve `L^T L X = B` in place for an n x m row-major `x` (holding `B`, then `X`) with `L`
/// from [`ltl_in_place`] (column-major): `L^T Y = B` leaf to root, then `L X = Y` root to leaf,
/// each O(n depth) row operations, each an axpy over a contiguous row of m numbers.
fn ltl_solve_rows(parents: &[Option<usize>], l: &[f64], x: &mut [f64], n: usize) {
    let m = x.len() / n.max(1);
    // row jj (an ancestor, jj < k) and row k
    fn rows(x: &mut [f64], m: usize, jj: usize, k: usize) -> (&mut [f64], &mut [f64]) {
        let (head, tail) = x.split_at_mut(k * m);
        (&mut head[jj * m..(jj + 1) * m], &mut tail[..m])
    }
    for k in (0..n).rev() {
        let inv = 1.0 / l[k * n + k];
        x[k * m..(k + 1) * m].iter_mut().for_each(|v| *v *= inv);
        let mut j = parents[k];
        while let Some(jj) = j {
            let lkj = l[jj * n + k];
            let (rj, rk) = rows(x, m, jj, k);
            for (a, b) in rj.iter_mut().zip(rk.iter()) {
                *a -= lkj * b;
            }
            j = parents[jj];
        }
    }
    for k in 0..n {
        let mut j = parents[k];
        while let Some(jj) = j {
            let lkj = l[jj * n + k];
            let (rj, rk) = rows(x, m, jj, k);
            for (b, a) in rk.iter_mut().zip(rj.iter()) {
                *b -= lkj * a;
            }
            j = parents[jj];
        }
        let inv = 1.0 / l[k * n + k];
        x[k * m..(k + 1) * m].iter_mut().for_each(|v| *v *= inv);
    }
}

/// `D^-1` into the row-major n x n `x` with `L` from [`ltl_in_place`]: the solve of
/// [`ltl_solve_rows`] with the identity on the right, using its sparsity: row `k` of
/// `Y = L^-T` is zero left of column `k` (the nonzeros of column `c` are `c`'s ancestors, all
/// `<= c`), so the first sweep touches columns `k..n` of row `k` only; the second computes the
/// upper triangle the same way (row `k`'s columns `k..n` need only its ancestors' columns
/// `k..n`), and the lower triangle is its mirror (`D^-1` is symmetric): about a third of the
/// work of the general solve on a chain.
fn ltl_inverse(parents: &[Option<usize>], l: &[f64], x: &mut [f64], n: usize) {
    x.fill(0.0);
    for k in 0..n {
        x[k * n + k] = 1.0;
    }
    // row jj (an ancestor, jj < k) and row k, columns from..n
    fn rows(x: &mut [f64], n: usize, jj: usize, k: usize, from: usize) -> (&mut [f64], &mut [f64]) {
        let (head, tail) = x.split_at_mut(k * n);
        (&mut head[jj * n + from..(jj + 1) * n], &mut tail[from..n])
    }
    for k in (0..n).rev() {
        let inv = 1.0 / l[k * n + k];
        x[k * n + k..(k + 1) * n].iter_mut().for_each(|v| *v *= inv);
        let mut j = parents[k];
        while let Some(jj) = j {
            let lkj = l[jj * n + k];
            let (rj, rk) = rows(x, n, jj, k, k);
            for (a, b) in rj.iter_mut().zip(rk.iter()) {
                *a -= lkj * b;
            }
            j = parents[jj];
        }
    }
    for k in 0..n {
        let mut j = parents[k];
        while let Some(jj) = j {
            let lkj = l[jj * n + k];
            let (rj, rk) = rows(x, n, jj, k, k);
            for (b, a) in rk.iter_mut().zip(rj.iter()) {
                *b -= lkj * a;
            }
            j = parents[jj];
        }
        let inv = 1.0 / l[k * n + k];
        x[k * n + k..(k + 1) * n].iter_mut().for_each(|v| *v *= inv);
    }
    for r in 1..n {
        for c in 0..r {
            x[r * n + c] = x[c * n + r];
        }
    }
}

/// Inverse-dynamics derivatives for `N` rows (rayon): `q`, `v`, `a` are `N x dof` (or one
/// shared row), `out` is `N x 3 x dof x dof`: per row `dtau_dq`, `dtau_dv`, `dtau_da`, each
/// row-major.
///
/// # Errors
/// [`Error::SizeMismatch`] for inputs that are neither `N x dof` nor one row or an `out` of the
/// wrong size, a row's errors as [`rnea_derivatives`] (naming the row), [`Error::Interrupted`] on
/// Ctrl-C.
pub fn rnea_derivatives_batch(
    model: &Model,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    out: &mut [f64],
) -> Result<()> {
    let n = model.dof();
    super::batch::for_each_row(
        model,
        &[(q, n), (v, n), (a, n)],
        out,
        3 * n * n,
        |m, d, ins, o| {
            super::rnea::check_qva(m, ins[0], ins[1], ins[2])?;
            d.ensure_derivatives(n)?;
            rnea_derivatives_into(m, d, ins[0], ins[1], ins[2], split3(o, n * n));
            Ok(())
        },
    )
}

/// Forward-dynamics derivatives for `N` rows (rayon): `out` is `N x 3 x dof x dof`: per row
/// `ddq_dq`, `ddq_dv`, `ddq_dtau`, each row-major.
///
/// # Errors
/// As [`rnea_derivatives_batch`], a row's errors as [`aba_derivatives`].
pub fn aba_derivatives_batch(
    model: &Model,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    out: &mut [f64],
) -> Result<()> {
    let n = model.dof();
    super::batch::for_each_row(
        model,
        &[(q, n), (v, n), (tau, n)],
        out,
        3 * n * n,
        |m, d, ins, o| {
            for (x, what) in ins.iter().zip(["q", "v", "tau"]) {
                m.check_q(what, x)?;
            }
            d.ensure_derivatives(n)?;
            aba_derivatives_into(m, d, ins[0], ins[1], ins[2], split3(o, n * n))
        },
    )
}

/// Rows per rayon task of [`for_each_row3`].
const CHUNK3: usize = 64;

/// A batch with three outputs per row: `f(model, data, row_inputs, [o0, o1, o2])` for every
/// row, `outs[k]` being `N x item` (each row's `o_k` its `item` numbers), so that each output
/// is a contiguous `(N, ...)` array of its own (no `(N, 3, ...)` block to split). Inputs as
/// [`super::batch::for_each_row`]'s: `N x len_k` or one row every row shares; rayon's pool,
/// one [`Data`] per work split, Ctrl-C checked every row, the first error in row order
/// (tagged with its row).
///
/// # Errors
/// [`Error::SizeMismatch`] for inputs or outputs of inconsistent sizes, [`Error::InvalidParameter`]
/// for more inputs than it takes, the first failing row's error (naming the row),
/// [`Error::Interrupted`] on Ctrl-C.
pub fn for_each_row3<F>(
    model: &Model,
    inputs: &[(&[f64], usize)],
    outs: [&mut [f64]; 3],
    item: usize,
    f: F,
) -> Result<()>
where
    F: Fn(&Model, &mut Data, &[&[f64]], [&mut [f64]; 3]) -> Result<()> + Sync,
{
    use rayon::prelude::*;
    let [o0, o1, o2] = outs;
    if item == 0 {
        return Ok(());
    }
    let n_rows = o0.len() / item;
    for (k, o) in [&*o1, &*o2].iter().enumerate() {
        if o.len() != o0.len() {
            return Err(Error::SizeMismatch {
                what: format!("batch output {}", k + 1),
                expected: o0.len(),
                got: o.len(),
            });
        }
    }
    let mut broadcast = [false; 8];
    if inputs.len() > broadcast.len() {
        return Err(Error::InvalidParameter {
            what: "batch inputs".into(),
            message: format!("at most {} inputs, got {}", broadcast.len(), inputs.len()),
        });
    }
    for (k, (buf, len)) in inputs.iter().enumerate() {
        let shared = buf.len() == *len && n_rows != 1;
        if buf.len() != n_rows * len && !shared {
            return Err(Error::SizeMismatch {
                what: format!("batch input {k}"),
                expected: n_rows * len,
                got: buf.len(),
            });
        }
        broadcast[k] = shared;
    }
    if n_rows == 0 {
        return Ok(());
    }
    let stop = crate::parallel::Interrupt::new();
    let chunk = CHUNK3 * item;
    let results: Vec<Result<()>> = stop.watch(|| {
        crate::parallel::install(|| {
            o0.par_chunks_mut(chunk)
                .zip(o1.par_chunks_mut(chunk))
                .zip(o2.par_chunks_mut(chunk))
                .enumerate()
                .map_init(
                    || Data::new(model),
                    |data, (c, ((a, b), e))| -> Result<()> {
                        let mut row_in: [&[f64]; 8] = [&[]; 8];
                        for r in 0..a.len() / item {
                            stop.check()?;
                            let row = c * CHUNK3 + r;
                            for (k, (buf, len)) in inputs.iter().enumerate() {
                                let at = if broadcast[k] { 0 } else { row * len };
                                row_in[k] = &buf[at..at + len];
                            }
                            let span = r * item..(r + 1) * item;
                            f(
                                model,
                                data,
                                &row_in[..inputs.len()],
                                [&mut a[span.clone()], &mut b[span.clone()], &mut e[span]],
                            )
                            .map_err(|e| e.in_row(row))?;
                        }
                        Ok(())
                    },
                )
                .collect()
        })
    });
    stop.check()?;
    results.into_iter().collect::<Result<Vec<()>>>()?;
    Ok(())
}

/// [`rnea_derivatives_unchecked`] into `out = [dtau_dq, dtau_dv, dtau_da]`, three row-major
/// n x n buffers (numpy's layout), written in place by the backward pass with no intermediate
/// matrix or transposition; the torques into `data.tau`. The temporaries of `data` must have
/// been sized by [`Data::ensure_derivatives`]; each of `out` holds n^2 numbers.
pub fn rnea_derivatives_into(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    out: [&mut [f64]; 3],
) {
    forward_kinematics_unchecked(model, data, q);
    passes::<true>(model, data, v, a, out, 1.0);
}

/// `out` (3 `len` numbers) as its three consecutive parts.
fn split3(out: &mut [f64], len: usize) -> [&mut [f64]; 3] {
    let (a, rest) = out.split_at_mut(len);
    let (b, c) = rest.split_at_mut(len);
    [a, b, c]
}

/// Three n x n matrices, one after the other, each row-major, into `out` (3 n^2).
pub fn write_row_major3(n: usize, ms: [&DMatrix<f64>; 3], out: &mut [f64]) {
    for (m, o) in ms.iter().zip(out.chunks_exact_mut(n * n)) {
        for r in 0..n {
            for c in 0..n {
                o[r * n + c] = m[(r, c)];
            }
        }
    }
}
