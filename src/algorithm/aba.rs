//! Articulated-body algorithm (ABA): forward dynamics
//! `qddot = D(q)^-1 (tau - C(q, qdot) qdot - g(q) + sum_i J_i^T f_ext_i)` in O(n).
//!
//! Featherstone's three passes in local joint frames (as Pinocchio): forward `0..n` for body
//! velocities `v_i`, velocity-product accelerations `c_i = v_i x S_i qdot_i` and bias forces
//! `pA_i = v_i x* I_i v_i - f_ext_i`; backward `n..0` for the articulated inertias
//! `IA_i` (6x6) and biases, with `U_i = IA_i S_i`, `D_i = S_i^T U_i`, `u_i = tau_i - S_i^T pA_i`;
//! forward `0..n` for `qddot_i = (u_i - U_i^T a'_i) / D_i`. Gravity enters as the base
//! accelerating at `-g`. A joint whose `D_i` is not positive (a massless subtree, so `D(q)` is
//! singular) is reported as [`Error::NotPositiveDefinite`] rather than dividing by zero.

use super::kinematics::forward_kinematics_unchecked;
use crate::data::Data;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::spatial::{Force, Motion};
use nalgebra::{DVector, Vector3, Vector6};

/// ABA forward dynamics: `qddot` (n) in `data.ddq` such that `rnea(q, v, qddot) == tau`.
/// Also fills `data.v`, `data.a` (gravity included), the articulated inertias and the
/// kinematics. Checks `q`, `v`, `tau`; returns [`Error::NotPositiveDefinite`] when `D(q)` is
/// singular.
///
/// # Example
/// ```
/// let model = denavit::models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
/// let mut data = denavit::Data::new(&model);
/// let a = [0.4, -1.0];
/// let tau = denavit::algorithm::rnea(&model, &mut data, &[0.1, 0.2], &[1.0, 2.0], &a).unwrap().clone();
/// let ddq = denavit::algorithm::aba(&model, &mut data, &[0.1, 0.2], &[1.0, 2.0], tau.as_slice()).unwrap();
/// assert!((ddq[0] - a[0]).abs() < 1e-12 && (ddq[1] - a[1]).abs() < 1e-12);
/// ```
pub fn aba<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> Result<&'a DVector<f64>> {
    model.check_q("q", q)?;
    model.check_q("v", v)?;
    model.check_q("tau", tau)?;
    aba_unchecked(model, data, q, v, tau, None)?;
    Ok(&data.ddq)
}

/// [`aba`] with external wrenches `f_ext[i]` on joint `i`'s body, in joint `i`'s frame (as
/// Pinocchio's `fext`); the inverse of [`super::rnea::rnea_with_external`].
pub fn aba_with_external<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    f_ext: &[Force],
) -> Result<&'a DVector<f64>> {
    model.check_q("q", q)?;
    model.check_q("v", v)?;
    model.check_q("tau", tau)?;
    super::rnea::check_external(model, f_ext)?;
    aba_unchecked(model, data, q, v, tau, Some(f_ext))?;
    Ok(&data.ddq)
}

#[inline]
fn force_of(v: &Vector6<f64>) -> Force {
    Force::new(
        Vector3::new(v[0], v[1], v[2]),
        Vector3::new(v[3], v[4], v[5]),
    )
}

/// [`aba`] without the input checks (the positive-definiteness check stays).
pub fn aba_unchecked(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    f_ext: Option<&[Force]>,
) -> Result<()> {
    forward_kinematics_unchecked(model, data, q);
    let n = model.dof();
    let a_base = Motion::new(-model.gravity, Vector3::zeros());
    // Pass 1 (forward): velocities, velocity-product terms c_i, rigid inertias and bias forces.
    for i in 0..n {
        let s = model.joint_types[i].motion_subspace(&model.joint_axes[i]);
        let vj = s * v[i];
        let v_parent = match model.parents[i] {
            Some(p) => data.v[p],
            None => Motion::zero(),
        };
        let vi = data.parent_from_joint[i].act_inv_motion(&v_parent) + vj;
        let inertia = &model.inertias[i];
        data.v[i] = vi;
        data.tmp_motion[i] = vi.cross(&vj);
        data.articulated_inertia[i] = inertia.to_matrix();
        let mut p = vi.cross_force(&inertia.mul_motion(&vi));
        if let Some(fe) = f_ext {
            p -= fe[i];
        }
        data.articulated_bias[i] = p;
    }
    // Pass 2 (backward): articulated inertias and bias forces, handed to the parents.
    for i in (0..n).rev() {
        let s = model.joint_types[i]
            .motion_subspace(&model.joint_axes[i])
            .to_vector();
        let ia = data.articulated_inertia[i];
        let u_vec = ia * s;
        let d = s.dot(&u_vec);
        let scale = ia.amax();
        if !d.is_finite() || d <= 1e-12 * scale {
            return Err(Error::NotPositiveDefinite {
                what: "joint-space inertia D(q)".into(),
                detail: format!(
                    "joint '{}' has articulated inertia {d:e} along its axis (a massless subtree?)",
                    model.joint_names[i]
                ),
            });
        }
        let u = tau[i] - s.dot(&data.articulated_bias[i].to_vector());
        data.aba_u[i] = u_vec;
        data.aba_d[i] = d;
        data.aba_bias[i] = u;
        if let Some(p) = model.parents[i] {
            let ia_a = ia - u_vec * (u_vec.transpose() / d);
            let c = data.tmp_motion[i].to_vector();
            let pa = data.articulated_bias[i].to_vector() + ia_a * c + u_vec * (u / d);
            let x = &data.parent_from_joint[i];
            data.articulated_inertia[p] += x.act_inertia_matrix(&ia_a);
            let pa_parent = x.act_force(&force_of(&pa));
            data.articulated_bias[p] += pa_parent;
        }
    }
    // Pass 3 (forward): accelerations.
    for i in 0..n {
        let s = model.joint_types[i].motion_subspace(&model.joint_axes[i]);
        let a_parent = match model.parents[i] {
            Some(p) => data.a[p],
            None => a_base,
        };
        let a_prime = data.parent_from_joint[i].act_inv_motion(&a_parent) + data.tmp_motion[i];
        let qdd = (data.aba_bias[i] - data.aba_u[i].dot(&a_prime.to_vector())) / data.aba_d[i];
        data.ddq[i] = qdd;
        data.a[i] = a_prime + s * qdd;
    }
    Ok(())
}

/// Forward dynamics for `N` rows (rayon): `q`, `v`, `tau` are `N x dof`, `ddq` is `N x dof`.
pub fn aba_batch(model: &Model, q: &[f64], v: &[f64], tau: &[f64], ddq: &mut [f64]) -> Result<()> {
    let n = model.dof();
    super::batch::for_each_row(
        model,
        &[(q, n), (v, n), (tau, n)],
        ddq,
        n,
        |m, d, ins, out| {
            aba(m, d, ins[0], ins[1], ins[2])?;
            out.copy_from_slice(d.ddq.as_slice());
            Ok(())
        },
    )
}
