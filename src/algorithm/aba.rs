//! Articulated-body algorithm (ABA): forward dynamics
//! `qddot = D(q)^-1 (tau - C(q, qdot) qdot - g(q) - F(qdot) + sum_i J_i^T f_ext_i)` in O(n), with
//! `D` including the armature and `F` the joint friction of [`super::actuator`] (the exact
//! inverse of [`super::rnea`]).
//!
//! Featherstone's three passes in local joint frames (as Pinocchio): forward `0..n` for body
//! velocities `v_i`, velocity-product accelerations `c_i = v_i x S_i qdot_i` and bias forces
//! `pA_i = v_i x* I_i v_i - f_ext_i`; backward `n..0` for the articulated inertias
//! `IA_i` (6x6) and biases, with `U_i = IA_i S_i`, `D_i = S_i^T U_i + armature_i` (the rotor
//! turns with the joint only, so it adds to the joint's own inertia and nothing else),
//! `u_i = tau_i - F_i(qdot_i) - S_i^T pA_i`;
//! forward `0..n` for `qddot_i = (u_i - U_i^T a'_i) / D_i`. Gravity enters as the base
//! accelerating at `-g`. A joint whose `D_i` is not positive (a massless subtree, so `D(q)` is
//! singular) is reported as [`Error::NotPositiveDefinite`] rather than dividing by zero.

use super::actuator::friction_torque;
use super::kinematics::local_kinematics_unchecked;
use crate::data::Data;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::spatial::{Force, InertiaMatrix, Motion};
use nalgebra::{DVector, Vector3};

/// ABA forward dynamics: `qddot` (n) in `data.ddq` such that `rnea(q, v, qddot) == tau`.
/// Also fills `data.v`, `data.a` (gravity included), the articulated inertias and the joint
/// transforms `data.parent_from_joint` (not the world poses: the passes run in local frames). Checks `q`, `v`, `tau`; returns [`Error::NotPositiveDefinite`] when `D(q)` is
/// singular.
///
/// # Errors
/// [`Error::SizeMismatch`] / [`Error::NonFinite`] for a bad `q`, `v` or `tau`;
/// [`Error::NotPositiveDefinite`] when `D(q)` is singular (an articulated inertia vanishes).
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
///
/// # Errors
/// As [`aba`]; [`Error::SizeMismatch`] when `f_ext` does not have one wrench per joint.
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

/// [`aba`] without the input checks (the positive-definiteness check stays).
///
/// The joint terms `S qdot`, `v x S qdot`, `U = IA S`, `S^T U` and `S^T pA` are the typed
/// joint's methods ([`crate::model::Joint`]: a signed column of `IA` and one entry for a joint
/// along a coordinate axis). The articulated inertia handed to the parent is the symmetric
/// rank-1 update `IA - U U^T / D` in 3x3 blocks ([`InertiaMatrix`]), moved by
/// [`crate::spatial::SE3::act_inertia_blocks`]; a chain link's inertia and bias reach the parent
/// in registers.
///
/// # Errors
/// [`Error::NotPositiveDefinite`] when `D(q)` is singular.
pub fn aba_unchecked(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    f_ext: Option<&[Force]>,
) -> Result<()> {
    super::kinematics::avx2_dispatch!(
        aba_body,
        aba_avx2,
        (
            model: &Model,
            data: &mut Data,
            q: &[f64],
            v: &[f64],
            tau: &[f64],
            f_ext: Option<&[Force]>
        ) -> Result<()>
    );
}

#[inline(always)]
fn aba_body(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    f_ext: Option<&[Force]>,
) -> Result<()> {
    local_kinematics_unchecked(model, data, q);
    aba_passes(model, data, v, tau, f_ext)
}

/// The ABA's three passes with the kinematics already at `q` (`data.parent_from_joint`).
#[inline(always)]
pub(crate) fn aba_passes(
    model: &Model,
    data: &mut Data,
    v: &[f64],
    tau: &[f64],
    f_ext: Option<&[Force]>,
) -> Result<()> {
    let n = model.dof();
    let a_base = Motion::new(-model.gravity, Vector3::zeros());
    // Pass 1 (forward): velocities, velocity-product terms c_i, rigid inertias and bias forces.
    for i in 0..n {
        let joint = &model.joints[i];
        let v_parent = match model.parents[i] {
            Some(p) => data.parent_from_joint[i].act_inv_motion(&data.v[p]),
            None => Motion::zero(),
        };
        let vi = joint.add_motion(&v_parent, v[i]);
        let inertia = model.inertias[i].about_origin();
        data.v[i] = vi;
        data.tmp_motion[i] = joint.cross_motion(&vi, v[i]);
        data.articulated_inertia[i] = InertiaMatrix::from_inertia(&inertia);
        let mut p = vi.cross_force(&inertia.mul_motion(&vi));
        if let Some(fe) = f_ext {
            p -= fe[i];
        }
        data.articulated_bias[i] = p;
    }
    // Pass 2 (backward): articulated inertias and bias forces, handed to the parents
    // (`IA_p += X IA^a_i`, `pA_p += X pA^a_i`; a chain link's sum waits in `from_child`).
    let mut from_child = (InertiaMatrix::zero(), Force::zero());
    let mut pending = false;
    for i in (0..n).rev() {
        let mut ia = data.articulated_inertia[i];
        let mut pa = data.articulated_bias[i];
        if pending {
            ia += from_child.0;
            pa += from_child.1;
            pending = false;
        }
        let joint = &model.joints[i];
        // U = IA S, D = S^T U + armature, u = tau - F(qdot) - S^T pA
        let u_vec = joint.inertia_times(&ia);
        let d = joint.project(&u_vec) + model.armature[i];
        let scale = ia.max_diagonal().max(model.armature[i]);
        if !d.is_finite() || d <= 1e-12 * scale {
            return Err(Error::NotPositiveDefinite {
                what: "joint-space inertia D(q)".into(),
                detail: format!(
                    "joint '{}' has articulated inertia {d:e} along its axis (a massless subtree?)",
                    model.joint_names[i]
                ),
            });
        }
        let u = tau[i] - friction_torque(model, i, v[i]) - joint.project(&pa);
        data.aba_u[i] = u_vec.to_vector();
        data.aba_d[i] = d;
        data.aba_bias[i] = u;
        if let Some(p) = model.parents[i] {
            let dinv = 1.0 / d;
            let ia_a = ia.rank1_sub(&u_vec, dinv);
            let c = &data.tmp_motion[i];
            // pA + IA^a c + U u / D = pA + IA c + U (u - U . c) / D
            let pa_a = pa + ia.mul_motion(c) + u_vec * ((u - c.dot(&u_vec)) * dinv);
            let x = &data.parent_from_joint[i];
            let ia_p = x.act_inertia_blocks(&ia_a);
            let pa_p = x.act_force(&pa_a);
            if model.parent_is_previous(i) {
                from_child = (ia_p, pa_p);
                pending = true;
            } else {
                data.articulated_inertia[p] += ia_p;
                data.articulated_bias[p] += pa_p;
            }
        }
        data.articulated_inertia[i] = ia;
        data.articulated_bias[i] = pa;
    }
    // Pass 3 (forward): accelerations.
    for i in 0..n {
        let x = &data.parent_from_joint[i];
        // a root's parent is the base accelerating at -g (no angular part: no products by it)
        let a_parent = match model.parents[i] {
            Some(p) => x.act_inv_motion(&data.a[p]),
            None => Motion::new(x.rot.tr_mul(&a_base.linear), Vector3::zeros()),
        };
        let a_prime = a_parent + data.tmp_motion[i];
        let qdd = (data.aba_bias[i] - data.aba_u[i].dot(&a_prime.to_vector())) / data.aba_d[i];
        data.ddq[i] = qdd;
        data.a[i] = model.joints[i].add_motion(&a_prime, qdd);
    }
    Ok(())
}

/// Moved to [`batch`](super::batch), declared once with the Python binding (see
/// [`super::batch::aba_batch`]).
pub use super::batch::aba_batch;
