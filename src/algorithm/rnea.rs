//! Recursive Newton-Euler algorithm (RNEA): inverse dynamics
//! `tau = D(q) qddot + C(q, qdot) qdot + g(q) + tau_act(qdot, qddot) - sum_i J_i^T f_ext_i`, and
//! its special cases [`nonlinear_effects`] (`C qdot + g + F(qdot)`, friction included) and
//! [`gravity_torques`] (`g`). `tau_act = armature qddot + F(qdot)` are the actuator terms of
//! [`super::actuator`] (zero unless the model has them); `D(q)` here is the rigid-body one.
//!
//! Featherstone's two passes in local joint frames (as Pinocchio): a forward pass over joints
//! `0..n` propagates body velocities `v_i` and accelerations `a_i` (gravity enters as the base
//! accelerating at `-g`) and forms each body's net force `f_i = I_i a_i + v_i x* I_i v_i - f_ext_i`;
//! a backward pass `n..0` projects `tau_i = S_i^T f_i` and adds `f_i` to its parent.
//! What does not live here: the mass matrix (`crba`), forward dynamics (`aba`), the Coriolis
//! matrix and energies (`lagrange`).

use super::actuator::actuator_torque;
use super::kinematics::local_kinematics_unchecked;
use crate::data::Data;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::spatial::{Force, Motion};
use nalgebra::{DVector, Vector3};

/// RNEA inverse dynamics `tau = D(q) qddot + C(q, qdot) qdot + g(q) + tau_act` (n each;
/// `tau_act` the actuator terms, see [`super::actuator`]); the result is
/// `data.tau`. Also fills `data.v`, `data.a` (gravity included) and `data.f` (joint frames).
/// Checks that `q`, `v`, `a` have `dof` finite entries.
///
/// # Errors
/// [`Error::SizeMismatch`] when `q`, `v` or `a` is not of length `dof`, [`Error::NonFinite`] for a
/// NaN or infinite entry.
///
/// # Example
/// ```
/// // Link 1 is a uniform 1 kg, 1 m rod and link 2 is massless; gravity acts along -y.
/// let model = denavit::models::planar_2r(1.0, 1.0, 1.0, 0.0).unwrap();
/// let mut data = denavit::Data::new(&model);
/// let tau = denavit::algorithm::rnea(&model, &mut data, &[0.0, 0.0], &[0.0; 2], &[0.0; 2]).unwrap();
/// // Holding a horizontal uniform rod (m = 1, l = 1) costs m g l / 2 at the shoulder.
/// assert!((tau[0] - 9.81 * 0.5).abs() < 1e-12);
/// ```
pub fn rnea<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<&'a DVector<f64>> {
    check_qva(model, q, v, a)?;
    rnea_unchecked(model, data, q, Some(v), Some(a), None);
    Ok(&data.tau)
}

/// RNEA with external wrenches: `f_ext[i]` acts on joint `i`'s body, given in joint `i`'s frame
/// (`[force; moment about the joint origin]`, as Pinocchio's `fext`). Returns `data.tau` (n):
/// `D qddot + C qdot + g - sum_i J_i^T f_ext_i`.
///
/// # Errors
/// [`Error::SizeMismatch`] when `q`, `v` or `a` is not of length `dof`, [`Error::NonFinite`] for a
/// NaN or infinite entry; [`Error::SizeMismatch`] when `f_ext` does not have one wrench per joint.
pub fn rnea_with_external<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    f_ext: &[Force],
) -> Result<&'a DVector<f64>> {
    check_qva(model, q, v, a)?;
    check_external(model, f_ext)?;
    rnea_unchecked(model, data, q, Some(v), Some(a), Some(f_ext));
    Ok(&data.tau)
}

/// Nonlinear effects `h(q, qdot) = C(q, qdot) qdot + g(q) + F(qdot)` (n; `F` the joint
/// friction, zero unless the model has it) by the RNEA with `qddot = 0`;
/// the result is `data.tau`.
///
/// # Errors
/// [`Error::SizeMismatch`] / [`Error::NonFinite`] for a bad `q` or `v`.
pub fn nonlinear_effects<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<&'a DVector<f64>> {
    model.check_q("q", q)?;
    model.check_q("v", v)?;
    rnea_unchecked(model, data, q, Some(v), None, None);
    Ok(&data.tau)
}

/// Generalised gravity `g(q) = dV/dq` (n) by the RNEA with `qdot = qddot = 0`; the result is
/// `data.tau`.
///
/// # Errors
/// [`Error::SizeMismatch`] / [`Error::NonFinite`] for a bad `q`.
///
/// # Example
/// ```
/// let model = denavit::models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
/// let mut data = denavit::Data::new(&model);
/// let g = denavit::algorithm::gravity_torques(&model, &mut data, &[0.0, 0.0]).unwrap().clone();
/// let b = denavit::algorithm::rnea(&model, &mut data, &[0.0, 0.0], &[0.0, 0.0], &[0.0, 0.0]).unwrap();
/// assert_eq!(g.as_slice(), b.as_slice()); // g(q) = rnea(q, 0, 0)
/// ```
pub fn gravity_torques<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a DVector<f64>> {
    model.check_q("q", q)?;
    rnea_unchecked(model, data, q, None, None, None);
    Ok(&data.tau)
}

/// The RNEA without input checks; `None` for `v` or `a` means zero, `f_ext` (n wrenches, joint
/// frames) is optional. Writes `data.tau`, `data.v`, `data.a`, `data.f` and the joint transforms
/// `data.parent_from_joint`; the world poses `data.world_from_joint` are not computed (the passes
/// run in local joint frames; call [`super::forward_kinematics`] for the poses).
pub fn rnea_unchecked(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: Option<&[f64]>,
    a: Option<&[f64]>,
    f_ext: Option<&[Force]>,
) {
    super::kinematics::avx2_dispatch!(
        rnea_body,
        rnea_avx2,
        (
            model: &Model,
            data: &mut Data,
            q: &[f64],
            v: Option<&[f64]>,
            a: Option<&[f64]>,
            f_ext: Option<&[Force]>
        )
    );
}

#[inline(always)]
fn rnea_body(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: Option<&[f64]>,
    a: Option<&[f64]>,
    f_ext: Option<&[Force]>,
) {
    local_kinematics_unchecked(model, data, q);
    rnea_passes(model, data, v, a, f_ext);
}

/// The RNEA's two passes with the kinematics already at `q` (`data.parent_from_joint`).
#[inline(always)]
pub(crate) fn rnea_passes(
    model: &Model,
    data: &mut Data,
    v: Option<&[f64]>,
    a: Option<&[f64]>,
    f_ext: Option<&[Force]>,
) {
    let n = model.dof();
    // The base accelerates upwards at -g: every body then feels gravity through its inertia.
    let a_base = Motion::new(-model.gravity, Vector3::zeros());
    // Forward pass: velocities, accelerations, net body forces.
    for i in 0..n {
        let joint = &model.joints[i];
        let parent_from_joint = &data.parent_from_joint[i];
        let qd = v.map_or(0.0, |v| v[i]);
        let qdd = a.map_or(0.0, |a| a[i]);
        // X v_parent and X a_parent; a root moves with the base (v = 0, a = -g): no products
        // by the zeros
        let (v_parent, a_parent) = match model.parents[i] {
            Some(p) => (
                parent_from_joint.act_inv_motion(&data.v[p]),
                parent_from_joint.act_inv_motion(&data.a[p]),
            ),
            None => (
                Motion::zero(),
                Motion::new(
                    parent_from_joint.rot.tr_mul(&a_base.linear),
                    Vector3::zeros(),
                ),
            ),
        };
        // v_i = X v_parent + S qd,  a_i = X a_parent + S qdd + v_i x (S qd)
        let vi = joint.add_motion(&v_parent, qd);
        let ai = joint.add_motion(&a_parent, qdd) + joint.cross_motion(&vi, qd);
        let inertia = &model.inertias[i];
        let mut fi = inertia.mul_motion(&ai) + vi.cross_force(&inertia.mul_motion(&vi));
        if let Some(fe) = f_ext {
            fi -= fe[i];
        }
        data.v[i] = vi;
        data.a[i] = ai;
        data.f[i] = fi;
    }
    // Backward pass: project on the joint axes (plus the joint's actuator torque), pass the
    // force to the parent.
    for i in (0..n).rev() {
        let (qd, qdd) = (v.map_or(0.0, |v| v[i]), a.map_or(0.0, |a| a[i]));
        data.tau[i] = model.joints[i].project(&data.f[i]) + actuator_torque(model, i, qd, qdd);
        if let Some(p) = model.parents[i] {
            let f_parent = data.parent_from_joint[i].act_force(&data.f[i]);
            data.f[p] += f_parent;
        }
    }
}

/// Moved to [`batch`](super::batch), declared once with the Python binding (see
/// [`super::batch::rnea_batch`]).
pub use super::batch::rnea_batch;

pub(crate) fn check_qva(model: &Model, q: &[f64], v: &[f64], a: &[f64]) -> Result<()> {
    model.check_q("q", q)?;
    model.check_q("v", v)?;
    model.check_q("a", a)
}

pub(crate) fn check_external(model: &Model, f_ext: &[Force]) -> Result<()> {
    if f_ext.len() != model.dof() {
        return Err(Error::SizeMismatch {
            what: "f_ext (one wrench per joint)".into(),
            expected: model.dof(),
            got: f_ext.len(),
        });
    }
    for (i, f) in f_ext.iter().enumerate() {
        let f = f.to_vector();
        if let Some(k) = f.iter().position(|x| !x.is_finite()) {
            return Err(Error::NonFinite {
                what: format!("f_ext[{i}]"),
                index: k,
                value: f[k],
            });
        }
    }
    Ok(())
}
