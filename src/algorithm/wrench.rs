//! External wrenches at named frames: `w = [force; moment about the frame's origin]` that the
//! environment applies *on* the robot at frame `f`, turned into the per-joint wrenches `f_ext`
//! (joint frames, Pinocchio's `fext`) that [`super::rnea`] and [`super::aba`] take, so that
//! `tau = ID(q, qdot, qddot) - J_f^T w` with `J_f` the frame Jacobian in the same
//! [`Reference`]:
//!
//! * [`Reference::World`]: force and moment in world axes, the moment about the frame origin
//!   (pairs with the `World` Jacobian, Pinocchio `LOCAL_WORLD_ALIGNED`);
//! * [`Reference::Local`]: both in the frame's own axes (the `Local` Jacobian);
//! * [`Reference::Spatial`]: world axes, moment about the world origin (Pinocchio `WORLD`).
//!
//! The Robotics Toolbox's `rne(..., fext=W)` and Modern Robotics' `InverseDynamics(..., Ftip)`
//! take the wrench the robot applies *on the environment*: their `W` is our `-w`
//! (docs/conventions.md). A wrench on a frame fixed to the world does nothing (its Jacobian is
//! zero). What does not live here: the recursions themselves.

use super::aba::aba_passes;
use super::jacobian::Reference;
use super::kinematics::forward_kinematics_unchecked;
use super::rnea::{check_external, check_qva, rnea_passes};
use crate::data::Data;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::spatial::Force;
use nalgebra::DVector;

/// A wrench on the robot at frame index `frame` (`[force; moment about the frame origin]`, axes
/// given by the [`Reference`] it is used with).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameWrench {
    /// Index into [`Model::frames`].
    pub frame: usize,
    /// The wrench the environment applies on the robot.
    pub wrench: Force,
}

/// The wrench `w` at `frame` in the frame of the joint that carries it (`[force; moment about
/// the joint origin]`, joint axes), or `None` for a frame fixed to the world. `World` and
/// `Spatial` need the kinematics at `q` in `data` (`data.world_from_joint`); `Local` only the
/// model.
#[inline]
pub fn frame_wrench_in_joint(
    model: &Model,
    data: &Data,
    frame: usize,
    w: &Force,
    reference: Reference,
) -> Option<(usize, Force)> {
    let f = &model.frames[frame];
    let j = f.parent?;
    let joint_force = match reference {
        Reference::Local => f.placement.act_force(w),
        Reference::World => {
            // about the frame origin in world axes -> about the world origin -> joint frame
            let world_from_joint = &data.world_from_joint[j];
            let origin = world_from_joint.act_point(&f.placement.trans);
            let about_world_origin = Force::new(w.linear, w.angular + origin.cross(&w.linear));
            world_from_joint.act_inv_force(&about_world_origin)
        }
        Reference::Spatial => data.world_from_joint[j].act_inv_force(w),
    };
    Some((j, joint_force))
}

/// Add the frame wrenches, each moved into its joint's frame, to `f_ext` (n, joint frames).
/// Needs the kinematics at `q` in `data` for `World` and `Spatial`.
pub fn add_frame_wrenches(
    model: &Model,
    data: &Data,
    wrenches: &[FrameWrench],
    reference: Reference,
    f_ext: &mut [Force],
) {
    for w in wrenches {
        if let Some((j, f)) = frame_wrench_in_joint(model, data, w.frame, &w.wrench, reference) {
            f_ext[j] += f;
        }
    }
}

/// Check frame indices and finiteness of frame wrenches.
///
/// # Errors
/// [`Error::InvalidParameter`] for a frame index out of range, [`Error::NonFinite`] for a
/// non-finite wrench (both naming the wrench).
pub fn check_frame_wrenches(model: &Model, wrenches: &[FrameWrench]) -> Result<()> {
    for (k, w) in wrenches.iter().enumerate() {
        if w.frame >= model.nframes() {
            return Err(Error::InvalidParameter {
                what: format!("wrenches[{k}]"),
                message: format!(
                    "frame index {} does not exist (the model has {} frames)",
                    w.frame,
                    model.nframes()
                ),
            });
        }
        let v = w.wrench.to_vector();
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(Error::NonFinite {
                what: format!("wrench at frame '{}'", model.frames[w.frame].name),
                index: i,
                value: v[i],
            });
        }
    }
    Ok(())
}

/// Which of the two recursions to run after the wrenches are in joint frames: RNEA with
/// `(v, a)` or ABA with `(v, tau)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Recursion {
    /// Inverse dynamics (RNEA): the third input is `qddot`.
    Inverse,
    /// Forward dynamics (ABA): the third input is `tau`.
    Forward,
}

/// The state a wrench-loaded dynamics call starts from, `(q, v, a)` for RNEA or `(q, v, tau)`
/// for ABA (each of length dof), and which recursion runs.
#[derive(Debug, Clone, Copy)]
pub struct DynamicsInputs<'a> {
    /// Joint positions.
    pub q: &'a [f64],
    /// Joint velocities.
    pub v: &'a [f64],
    /// Joint accelerations (RNEA) or torques (ABA).
    pub a_or_tau: &'a [f64],
    /// RNEA or ABA.
    pub recursion: Recursion,
}

/// The loads besides gravity: wrenches at frames (axes of `reference`) and optional per-joint
/// wrenches `f_ext` (n, joint frames).
#[derive(Debug, Clone, Copy)]
pub struct FrameLoads<'a> {
    /// Wrenches at frames.
    pub wrenches: &'a [FrameWrench],
    /// The axes (and moment point) the frame wrenches are given in.
    pub reference: Reference,
    /// Per-joint wrenches (joint frames), or `None`.
    pub f_ext: Option<&'a [Force]>,
}

/// Kinematics at `q`, then `f_ext` (or zero) plus the frame wrenches (`(frame index, wrench)`,
/// unchecked) in joint frames, then the recursion (`data.tau` or `data.ddq`). No input checks;
/// no allocation (`data.tmp_force` is moved out for the call and put back).
///
/// # Errors
/// For `Recursion::Forward`, [`Error::NotPositiveDefinite`] when the ABA meets a joint with no
/// inertia to move; none for the RNEA.
#[allow(clippy::too_many_arguments)] // public signature kept; a wrapper of frame_wrench_dynamics_with
pub fn frame_wrench_dynamics_unchecked(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    a_or_tau: &[f64],
    wrenches: impl IntoIterator<Item = (usize, Force)>,
    reference: Reference,
    f_ext: Option<&[Force]>,
    recursion: Recursion,
) -> Result<()> {
    let init = |buf: &mut [Force]| match f_ext {
        Some(fe) => buf.copy_from_slice(fe),
        None => buf.fill(Force::zero()),
    };
    let inputs = DynamicsInputs {
        q,
        v,
        a_or_tau,
        recursion,
    };
    frame_wrench_dynamics_with(model, data, inputs, wrenches, reference, init)
}

/// [`frame_wrench_dynamics_unchecked`] with the per-joint wrenches written by `init` into the
/// (n) buffer the frame wrenches are then added to.
pub(crate) fn frame_wrench_dynamics_with(
    model: &Model,
    data: &mut Data,
    inputs: DynamicsInputs,
    wrenches: impl IntoIterator<Item = (usize, Force)>,
    reference: Reference,
    init: impl FnOnce(&mut [Force]),
) -> Result<()> {
    let DynamicsInputs {
        q,
        v,
        a_or_tau,
        recursion,
    } = inputs;
    forward_kinematics_unchecked(model, data, q);
    let mut buf = std::mem::take(&mut data.tmp_force);
    init(&mut buf);
    for (frame, w) in wrenches {
        if let Some((j, f)) = frame_wrench_in_joint(model, data, frame, &w, reference) {
            buf[j] += f;
        }
    }
    let r = match recursion {
        Recursion::Inverse => {
            rnea_passes(model, data, Some(v), Some(a_or_tau), Some(&buf));
            Ok(())
        }
        Recursion::Forward => aba_passes(model, data, v, a_or_tau, Some(&buf)),
    };
    data.tmp_force = buf;
    r
}

/// Inverse dynamics with wrenches at frames (and optionally per-joint `f_ext`, joint frames):
/// `tau = D qddot + C qdot + g + tau_act - sum_k J_k^T w_k - sum_i J_i^T f_ext_i` (n), in
/// `data.tau`. `J_k` is frame `k`'s Jacobian in `reference`.
///
/// # Example
/// ```
/// use denavit::algorithm::{wrench::{rnea_with_frame_wrenches, FrameWrench}, Reference};
/// use denavit::Force;
/// use nalgebra::Vector3;
/// // Two unit rods in the x-y plane, gravity along -y, stretched along x.
/// let model = denavit::models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
/// let mut data = denavit::Data::new(&model);
/// let tool = model.frame_index("tool").unwrap();
/// // Pushing up at the tool (2 m out) with 10 N takes 20 N m off the shoulder's load.
/// let push = FrameWrench { frame: tool, wrench: Force::new(Vector3::new(0.0, 10.0, 0.0), Vector3::zeros()) };
/// let free = denavit::algorithm::rnea(&model, &mut data, &[0.0; 2], &[0.0; 2], &[0.0; 2]).unwrap()[0];
/// let tau = rnea_with_frame_wrenches(&model, &mut data, &[0.0; 2], &[0.0; 2], &[0.0; 2], &[push], Reference::World, None).unwrap();
/// assert!((tau[0] - (free - 20.0)).abs() < 1e-12);
/// ```
///
/// # Errors
/// As [`rnea_with_loads`].
#[allow(clippy::too_many_arguments)] // public signature kept; a wrapper of rnea_with_loads
pub fn rnea_with_frame_wrenches<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    wrenches: &[FrameWrench],
    reference: Reference,
    f_ext: Option<&[Force]>,
) -> Result<&'a DVector<f64>> {
    let loads = FrameLoads {
        wrenches,
        reference,
        f_ext,
    };
    rnea_with_loads(model, data, q, v, a, &loads)
}

/// [`rnea_with_frame_wrenches`] with the loads in one struct: `tau` (n) in `data.tau`.
///
/// # Errors
/// [`Error::SizeMismatch`] / [`Error::NonFinite`] for a bad `q`, `v`, `a` or `f_ext`;
/// [`Error::InvalidParameter`] for a frame index out of range; [`Error::NonFinite`] for a
/// non-finite wrench.
pub fn rnea_with_loads<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    loads: &FrameLoads,
) -> Result<&'a DVector<f64>> {
    let inputs = DynamicsInputs {
        q,
        v,
        a_or_tau: a,
        recursion: Recursion::Inverse,
    };
    checked_loaded_dynamics(model, data, inputs, loads)?;
    Ok(&data.tau)
}

/// Check `inputs` and `loads`, then [`frame_wrench_dynamics_with`].
fn checked_loaded_dynamics(
    model: &Model,
    data: &mut Data,
    inputs: DynamicsInputs,
    loads: &FrameLoads,
) -> Result<()> {
    check_qva(model, inputs.q, inputs.v, inputs.a_or_tau)?;
    check_frame_wrenches(model, loads.wrenches)?;
    if let Some(fe) = loads.f_ext {
        check_external(model, fe)?;
    }
    let ws = loads.wrenches.iter().map(|w| (w.frame, w.wrench));
    let init = |buf: &mut [Force]| match loads.f_ext {
        Some(fe) => buf.copy_from_slice(fe),
        None => buf.fill(Force::zero()),
    };
    frame_wrench_dynamics_with(model, data, inputs, ws, loads.reference, init)
}

/// Forward dynamics with wrenches at frames (and optionally per-joint `f_ext`): the inverse of
/// [`rnea_with_frame_wrenches`], `qddot` (n) in `data.ddq`.
///
/// # Errors
/// As [`aba_with_loads`].
#[allow(clippy::too_many_arguments)] // public signature kept; a wrapper of aba_with_loads
pub fn aba_with_frame_wrenches<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    wrenches: &[FrameWrench],
    reference: Reference,
    f_ext: Option<&[Force]>,
) -> Result<&'a DVector<f64>> {
    let loads = FrameLoads {
        wrenches,
        reference,
        f_ext,
    };
    aba_with_loads(model, data, q, v, tau, &loads)
}

/// [`aba_with_frame_wrenches`] with the loads in one struct: `qddot` (n) in `data.ddq`.
///
/// # Errors
/// As [`rnea_with_loads`] (with `tau` for `a`); the errors of [`super::aba`].
pub fn aba_with_loads<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    loads: &FrameLoads,
) -> Result<&'a DVector<f64>> {
    let inputs = DynamicsInputs {
        q,
        v,
        a_or_tau: tau,
        recursion: Recursion::Forward,
    };
    checked_loaded_dynamics(model, data, inputs, loads)?;
    Ok(&data.ddq)
}
