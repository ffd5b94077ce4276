//! Actuator terms of the joint equation: reflected rotor inertia (armature) and joint friction,
//! `tau_act_i = armature_i qddot_i + viscous_i qdot_i + coulomb_i(sign qdot_i)`, so that
//! `tau = (D(q) + diag(armature)) qddot + C(q, qdot) qdot + g(q) + F(qdot)`.
//!
//! All terms are link side (what the joint feels), as [`crate::Model::armature`],
//! [`crate::Model::viscous_friction`] and [`crate::Model::coulomb_friction`] store them; a motor-side
//! description (rotor inertia `Jm`, gear ratio `G`, viscous `B`, Coulomb `Tc+`, `Tc-`) maps onto
//! them as `Jm G^2`, `B G^2`, `|G| (Tc+, Tc-)` ([`crate::model::dh::DhLink::link_side_actuator`],
//! the Robotics Toolbox's `Link.friction` and `rne`). The Coulomb term is `coulomb[0]` for
//! `qdot > 0`, `coulomb[1]` (<= 0) for `qdot < 0` and zero at `qdot = 0` (no stiction).
//!
//! This is the one place the actuator model lives: [`super::rnea`] adds [`actuator_torque`],
//! [`super::crba`] adds the armature on the diagonal, [`super::aba`] adds it to each joint's
//! `D_i` and subtracts [`friction_torque`] from `tau`. Derivatives of the dynamics add
//! [`add_actuator_derivatives`]. What does not live here: the rigid-body dynamics, which stay
//! free of actuators in the Coriolis matrix, the Christoffel symbols and `g(q)`.

use crate::model::Model;
use nalgebra::DMatrix;

/// The friction torque of joint `i` at joint velocity `v` (link side):
/// `viscous_i v + (coulomb_i[0] if v > 0, coulomb_i[1] if v < 0, 0 at v = 0)`.
#[inline(always)]
pub fn friction_torque(model: &Model, i: usize, v: f64) -> f64 {
    let c = &model.coulomb_friction[i];
    let coulomb = if v > 0.0 {
        c[0]
    } else if v < 0.0 {
        c[1]
    } else {
        0.0
    };
    model.viscous_friction[i] * v + coulomb
}

/// The actuator torque of joint `i`: `armature_i a + friction_torque(i, v)`.
#[inline(always)]
pub fn actuator_torque(model: &Model, i: usize, v: f64, a: f64) -> f64 {
    model.armature[i] * a + friction_torque(model, i, v)
}

/// `tau[i] += actuator_torque(i, v[i], a[i])` for every joint (n each; `None` means zero).
pub fn add_actuator_torques(model: &Model, v: Option<&[f64]>, a: Option<&[f64]>, tau: &mut [f64]) {
    for (i, t) in tau.iter_mut().enumerate().take(model.dof()) {
        let vi = v.map_or(0.0, |v| v[i]);
        let ai = a.map_or(0.0, |a| a[i]);
        *t += actuator_torque(model, i, vi, ai);
    }
}

/// Add the actuator terms' derivatives to those of the inverse dynamics (n x n each):
/// `dtau_dv[(i, i)] += viscous_i` (the Coulomb term is piecewise constant: its derivative is
/// zero away from `v = 0` and taken as zero there) and `dtau_da[(i, i)] += armature_i`. The
/// actuator terms do not depend on `q`.
pub fn add_actuator_derivatives(
    model: &Model,
    dtau_dv: &mut DMatrix<f64>,
    dtau_da: &mut DMatrix<f64>,
) {
    for i in 0..model.dof() {
        dtau_dv[(i, i)] += model.viscous_friction[i];
        dtau_da[(i, i)] += model.armature[i];
    }
}
