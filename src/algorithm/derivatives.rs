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
//! Forward dynamics: `d qddot = -D^-1 d tau` at `qddot = ABA(q, qdot, tau)`, and
//! `d qddot / d tau = D^-1`, by Featherstone's sparse `D = L^T L` factorisation (no fill-in on a
//! tree).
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
use crate::spatial::{skew, Force, Motion, SpatialInertia};
use nalgebra::{DMatrix, Matrix6};

/// Analytic derivatives of the RNEA inverse dynamics at `(q, qdot, qddot)`: fills
/// `data.derivatives.dtau_dq`, `dtau_dv` and `dtau_da = D(q) + diag(armature)` (each n x n, row
/// `i` is joint `i`'s torque, column `k` the variable; gravity included in `dtau_dq`, as
/// Pinocchio's; viscous friction in `dtau_dv`) and `data.tau` (the torques themselves, actuator
/// terms included). Checks the inputs; sizes the buffers on first use and
/// allocates nothing afterwards.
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

/// The world-frame `B = V x* I - I V x + (. x* h)` of a body with inertia `I` (about the world
/// origin), velocity `V` and momentum `h = I V`, as a 6x6 on `[linear; angular]`:
/// with `K = I [V x]`, `B = H - K - K^T` (`I` is symmetric, `[V x*] = -[V x]^T`) and `H` the
/// matrix of `w -> w x* h`, `[[0, -[h_lin]], [-[h_lin], -[h_ang]]]`.
#[inline]
fn velocity_factor(i: &SpatialInertia, v: &Motion, h: &Force) -> Matrix6<f64> {
    let (wx, vx) = (skew(&v.angular), skew(&v.linear));
    let hx = skew(&i.h);
    // I = [[m 1, -[h]], [[h], I_o]], [V x] = [[ [w], [v] ], [0, [w]]]
    let k11 = wx * i.mass;
    let k12 = vx * i.mass - hx * wx;
    let k21 = hx * wx;
    let k22 = hx * vx + i.rot * wx;
    let (hl, ha) = (-skew(&h.linear), -skew(&h.angular));
    let mut b = Matrix6::zeros();
    b.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(-(k11 + k11.transpose())));
    b.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&(hl - k12 - k21.transpose()));
    b.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&(hl - k21 - k12.transpose()));
    b.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(ha - k22 - k22.transpose()));
    b
}

#[inline(always)]
fn mat_motion(b: &Matrix6<f64>, m: &Motion) -> Force {
    Force::from_vector(&(b * m.to_vector()))
}

#[inline(always)]
fn mat_t_motion(b: &Matrix6<f64>, m: &Motion) -> Force {
    Force::from_vector(&(b.tr_mul(&m.to_vector())))
}

#[inline(always)]
fn pair(f: &Force, m: &Motion) -> f64 {
    m.dot(f)
}

/// [`rnea_derivatives`] without the input checks; the buffers must have been sized by
/// [`Data::ensure_derivatives`] for this model.
pub fn rnea_derivatives_unchecked(model: &Model, data: &mut Data, q: &[f64], v: &[f64], a: &[f64]) {
    forward_kinematics_unchecked(model, data, q);
    derivative_passes(model, data, v, a);
}

/// The two passes of [`rnea_derivatives_unchecked`] on the kinematics already in `data`.
fn derivative_passes(model: &Model, data: &mut Data, v: &[f64], a: &[f64]) {
    let n = model.dof();
    let d = &mut data.derivatives;
    let a_base = Motion::new(-model.gravity, nalgebra::Vector3::zeros());
    // Forward pass: world velocities, accelerations, body forces, the per-joint columns.
    for i in 0..n {
        let x = &data.world_from_joint[i];
        let s = model.joint_types[i].subspace_in(x, &model.joint_axes[i]);
        let (v_p, a_p) = match model.parents[i] {
            Some(p) => (d.world_v[p], d.world_a[p]),
            None => (Motion::zero(), a_base),
        };
        let vi = v_p + s * v[i];
        let dv = v_p.cross(&s);
        let ai = a_p + s * a[i] + dv * v[i];
        let inertia = x.act_spatial_inertia(&model.inertias[i].about_origin());
        let h = inertia.mul_motion(&vi);
        d.world_f[i] = inertia.mul_motion(&ai) + vi.cross_force(&h);
        d.world_b[i] = velocity_factor(&inertia, &vi, &h);
        d.world_ycrb[i] = inertia;
        d.world_axis[i] = s;
        d.world_v[i] = vi;
        d.world_a[i] = ai;
        d.dv_dq[i] = dv;
        d.da_dq[i] = a_p.cross(&s) + v_p.cross(&dv);
        d.da_dv[i] = (vi + v_p).cross(&s);
    }
    let (dq, dv, da) = (
        d.dtau_dq.as_mut_slice(),
        d.dtau_dv.as_mut_slice(),
        d.dtau_da.as_mut_slice(),
    );
    dq.fill(0.0);
    dv.fill(0.0);
    da.fill(0.0);
    // Backward pass: composites of each subtree, then its rows and columns. Column-major:
    // entry (r, c) is at c * n + r.
    for j in (0..n).rev() {
        let s_j = d.world_axis[j];
        let (ycrb, bcrb, fc) = (d.world_ycrb[j], d.world_b[j], d.world_f[j]);
        data.tau[j] = pair(&fc, &s_j);
        let y = ycrb.mul_motion(&s_j);
        let b = mat_t_motion(&bcrb, &s_j);
        // row j, columns k = j and its ancestors
        let mut k = Some(j);
        while let Some(kk) = k {
            dq[kk * n + j] = pair(&y, &d.da_dq[kk]) + pair(&b, &d.dv_dq[kk]);
            dv[kk * n + j] = pair(&y, &d.da_dv[kk]) + pair(&b, &d.world_axis[kk]);
            let m = pair(&y, &d.world_axis[kk]);
            da[kk * n + j] = m;
            da[j * n + kk] = m;
            k = model.parents[kk];
        }
        // column j, rows i = the strict ancestors of j
        let p_q =
            s_j.cross_force(&fc) + ycrb.mul_motion(&d.da_dq[j]) + mat_motion(&bcrb, &d.dv_dq[j]);
        let p_v = ycrb.mul_motion(&d.da_dv[j]) + mat_motion(&bcrb, &s_j);
        let mut i = model.parents[j];
        while let Some(ii) = i {
            let s_i = &d.world_axis[ii];
            dq[j * n + ii] = pair(&p_q, s_i);
            dv[j * n + ii] = pair(&p_v, s_i);
            i = model.parents[ii];
        }
        if let Some(p) = model.parents[j] {
            d.world_ycrb[p] += ycrb;
            d.world_b[p] += bcrb;
            d.world_f[p] += fc;
        }
    }
    // Actuator terms: dtau_da += diag(armature), dtau_dv += diag(viscous); Coulomb friction has
    // no derivative away from qdot = 0. The torques get the actuator torques too.
    super::actuator::add_actuator_derivatives(model, &mut d.dtau_dv, &mut d.dtau_da);
    super::actuator::add_actuator_torques(model, Some(v), Some(a), data.tau.as_mut_slice());
}

/// Analytic derivatives of the ABA forward dynamics at `(q, qdot, tau)`: fills
/// `data.derivatives.ddq_dq = -D^-1 dtau/dq`, `ddq_dv = -D^-1 dtau/dqdot` (both taken at
/// `qddot = ABA(q, qdot, tau)`, which is left in `data.ddq`) and `ddq_dtau = D^-1` (n x n each;
/// the inverse-dynamics derivatives stay in `dtau_dq`, `dtau_dv`, `dtau_da`). Checks the inputs;
/// [`Error::NotPositiveDefinite`] when `D(q)` is singular. No allocation after the first call.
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
pub fn aba_derivatives_unchecked(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> Result<()> {
    super::aba::aba_unchecked(model, data, q, v, tau, None)?;
    let mut ddq = std::mem::take(&mut data.derivatives.ddq);
    ddq.copy_from_slice(data.ddq.as_slice());
    // the ABA has just run the kinematics at q
    derivative_passes(model, data, v, &ddq);
    data.derivatives.ddq = ddq;
    let crate::data::DerivativeData {
        dtau_dq,
        dtau_dv,
        dtau_da,
        ddq_dq,
        ddq_dv,
        ddq_dtau,
        cholesky,
        ..
    } = &mut data.derivatives;
    let parents = &model.parents;
    ltl_in_place(parents, dtau_da, cholesky)?;
    let n = model.dof();
    // D^-1 and -D^-1 dtau/dq, -D^-1 dtau/dqdot, column by column through D = L^T L
    // The right-hand sides are stored row-major (the transposes, in nalgebra's column-major
    // buffers) so that the solves' row operations run over contiguous memory, and transposed
    // back after. The identity is its own transpose.
    ddq_dtau.fill(0.0);
    ddq_dtau.fill_diagonal(1.0);
    for (src, dst) in [(&*dtau_dq, &mut *ddq_dq), (&*dtau_dv, &mut *ddq_dv)] {
        let (s, d) = (src.as_slice(), dst.as_mut_slice());
        for r in 0..n {
            for c in 0..n {
                d[r * n + c] = -s[c * n + r];
            }
        }
    }
    let l = cholesky.as_slice();
    for x in [&mut *ddq_dtau, &mut *ddq_dq, &mut *ddq_dv] {
        ltl_solve_rows(parents, l, x.as_mut_slice(), n);
    }
    ddq_dq.transpose_mut();
    ddq_dv.transpose_mut();
    // D^-1 is symmetric; make it exactly so
    for c in 0..n {
        for r in c + 1..n {
            let m = 0.5 * (ddq_dtau[(r, c)] + ddq_dtau[(c, r)]);
            ddq_dtau[(r, c)] = m;
            ddq_dtau[(c, r)] = m;
        }
    }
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

/// Inverse-dynamics derivatives for `N` rows (rayon): `q`, `v`, `a` are `N x dof` (or one
/// shared row), `out` is `N x 3 x dof x dof`: per row `dtau_dq`, `dtau_dv`, `dtau_da`, each
/// row-major.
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
            rnea_derivatives(m, d, ins[0], ins[1], ins[2])?;
            let dd = &d.derivatives;
            write_row_major3(n, [&dd.dtau_dq, &dd.dtau_dv, &dd.dtau_da], o);
            Ok(())
        },
    )
}

/// Forward-dynamics derivatives for `N` rows (rayon): `out` is `N x 3 x dof x dof`: per row
/// `ddq_dq`, `ddq_dv`, `ddq_dtau`, each row-major.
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
            aba_derivatives(m, d, ins[0], ins[1], ins[2])?;
            let dd = &d.derivatives;
            write_row_major3(n, [&dd.ddq_dq, &dd.ddq_dv, &dd.ddq_dtau], o);
            Ok(())
        },
    )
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
