//! Closed-form inverse kinematics: every solution of `FK(q) = target` for the arm geometries
//! that have one, detected from the model's DH table (never from its name).
//!
//! | solver | applies to (standard DH, joints `1..n`) | solutions |
//! |---|---|---|
//! | [`ClosedFormSolver::Cartesian`] | three prismatic joints with independent axes (any model) | 1 |
//! | [`ClosedFormSolver::Planar2R`] | two revolute joints, `alpha_1 = alpha_2 = 0`, `a_1 != 0` | up to 2 (elbow up / down) |
//! | [`ClosedFormSolver::SphericalWrist`] | 6R, `alpha_1 = +-90 deg`, `alpha_2 = 0`, `a_4 = a_5 = d_5 = 0`, `alpha_4, alpha_5 = +-90 deg` (Puma 560, the notes' elbow arm) | up to 8 |
//! | [`ClosedFormSolver::UrFamily`] | 6R, `alpha_1 = +-90 deg`, `alpha_2 = alpha_3 = 0`, `alpha_4, alpha_5 = +-90 deg`, `a_4 = a_5 = 0` (UR3/5/10, e-Series) | up to 8 |
//!
//! **Spherical wrist (Pieper's decoupling).** Joints 4, 5, 6 turn about `z_3, z_4, z_5`, which
//! meet at the wrist centre `o_4` when `a_4 = a_5 = d_5 = 0`; its position `o_4 = T_0^6 w_6`
//! (`w_6 = A_6^{-1} 0`, constant) depends on `q_1..q_3` only. With `alpha_2 = 0` the wrist
//! centre in frame 1 is `Rz(theta_2) [(a_2, 0) + Rz(theta_3) v]` in x-y and the constant
//! `h = d_2 + d_3 + cos(alpha_3) d_4` along `z_1`, with `v = (a_3, -sin(alpha_3) d_4)`.
//! With `alpha_1 = +-90 deg`, `Rz(-theta_1) o_4 = (a_1 + x_1, -s_1 h, d_1 + s_1 y_1)`, so
//! `sin(theta_1 - psi) = s_1 h / r` (two shoulders), then a planar two-link problem (two
//! elbows), then `R_3^6 = Rz(theta_4) Rx(alpha_4) Rz(theta_5) Rx(alpha_5) Rz(theta_6) Rx(alpha_6)`
//! gives `cos(theta_5) = -s_4 s_5 m_z` with `m = R_3^6 Rx(-alpha_6) e_z` (two wrists).
//!
//! **UR family.** Joints 2, 3, 4 are parallel to `z_1`, so `z_1 . o_5 = h = d_2 + d_3 + d_4`
//! gives `theta_1` (two), `z_1 . z_5 = -s_4 s_5 cos(theta_5)` gives `theta_5` (two),
//! `z_1` seen from frame 6 gives `theta_6`, and `T_1^4 = A_1^{-1} T_0^6 A_6^{-1} A_5^{-1}` is a
//! planar two-link problem in `theta_2, theta_3` (two) with `theta_4` from its rotation.
//!
//! **Singular targets.** At a wrist singularity (`sin(theta_5) = 0`) only `theta_4 + theta_6`
//! (or `theta_4 - theta_6`, depending on the wrist's twists) is determined for a spherical wrist:
//! the result is [`ClosedFormStatus::Singular`], one representative per arm branch (with
//! `q_6 = 0`) and [`ClosedFormResult::free`] saying which combination is fixed. For the UR family
//! joints 2, 3, 4 and 6 become parallel and `q_6` is free with the others following it. A wrist
//! centre on joint 1's axis (with `h = 0`) frees `q_1`. Targets on the workspace boundary
//! (stretched or folded elbow, `r = |h|`) have coinciding branches, reported once, also as
//! `Singular`. A target outside the workspace gives [`ClosedFormStatus::Unreachable`] with no
//! solution. Every returned solution is checked by forward kinematics.
//!
//! Numeric IK (any robot, joint limits, restarts) lives in [`super::ik`].

use super::kinematics::{forward_kinematics_unchecked, frame_placement};
use crate::data::Data;
use crate::error::{check_finite, Error, Result};
use crate::model::dh::{DhConvention, DhLink, DhTable};
use crate::model::{JointType, Model};
use crate::spatial::SE3;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

/// Geometry tolerance for detecting the DH structure (`cos(alpha) = 0`, `a_4 = 0`, ...).
const GEOM_TOL: f64 = 1e-12;
/// `|sin(theta_5)|` below which the wrist is singular.
const WRIST_TOL: f64 = 1e-10;
/// Relative tolerance of the cosine and sine laws: beyond `1 + REACH_TOL` there is no solution,
/// within `1 +- REACH_TOL` the two branches coincide.
const REACH_TOL: f64 = 1e-10;
/// Pose error (m, rad) above which a candidate solution is discarded by the final FK check.
const VERIFY_TOL: f64 = 1e-7;

/// Which closed form applies (see the module docs for the geometric conditions).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ClosedFormSolver {
    /// Three prismatic joints with linearly independent axes.
    Cartesian,
    /// A planar two-link revolute arm.
    Planar2R,
    /// A 6R arm with a spherical wrist, by Pieper's decoupling.
    SphericalWrist,
    /// A 6R arm with the Universal Robots geometry (three parallel middle axes, offset wrist).
    UrFamily,
}

impl ClosedFormSolver {
    /// `"cartesian"`, `"planar_2r"`, `"spherical_wrist"` or `"ur"`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Cartesian => "cartesian",
            Self::Planar2R => "planar_2r",
            Self::SphericalWrist => "spherical_wrist",
            Self::UrFamily => "ur",
        }
    }
}

/// The target of a closed-form solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ClosedFormTarget {
    /// A full pose `world_from_frame`.
    Pose(SE3),
    /// A position of the frame's origin, world coordinates (PPP and planar 2R arms only).
    Position(Vector3<f64>),
}

/// Outcome of a closed-form solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ClosedFormStatus {
    /// Finitely many isolated solutions, all returned.
    Ok,
    /// The target is at a singularity: branches coincide, or a family of solutions exists (see
    /// [`ClosedFormResult::free`]).
    Singular,
    /// The target is outside the workspace: no solution.
    Unreachable,
}

impl ClosedFormStatus {
    /// `"ok"`, `"singular"` or `"unreachable"`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Ok => "ok",
            Self::Singular => "singular",
            Self::Unreachable => "unreachable",
        }
    }
}

/// A one-parameter family of closed-form solutions: which joint is free and what stays
/// determined (joint indices 0-based; the sentence of `Display` numbers joints from 1, as `q1`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum FreeCombination {
    /// A planar 2R arm with equal links and the target at its base: `q2 = pi` (folded) and
    /// every `q1` is a solution.
    FoldedAtBase,
    /// The wrist centre is on joint 1's axis: every `q1` has its own `q2..q6`.
    ShoulderOnAxis,
    /// Spherical wrist with `q5` at 0 or pi (joints 4 and 6 aligned): only `q4 + q6` (`sum`)
    /// or `q4 - q6` is determined, equal to `value` (rad, mod 2 pi, on the representative's
    /// branch); `q4` is free.
    Wrist {
        /// `q5` of the representative solution (0 or pi up to rounding).
        q5: f64,
        /// Whether `q4 + q6` (else `q4 - q6`) is the determined combination.
        sum: bool,
        /// The value of the determined combination (rad, wrapped to `(-pi, pi]`).
        value: f64,
    },
    /// UR-family wrist singularity (`q5` at 0 or pi): joints 2, 3, 4 and 6 are parallel; `q6`
    /// is free and `q2, q3, q4` follow it (the representative has `q6 = 0`).
    ParallelWrist,
}

impl FreeCombination {
    /// The free joint (0-based): `q1` (index 0) or, at a wrist singularity, `q4` or `q6`.
    pub fn free_joint(&self) -> usize {
        match self {
            Self::FoldedAtBase | Self::ShoulderOnAxis => 0,
            Self::Wrist { .. } => 3,
            Self::ParallelWrist => 5,
        }
    }
}

impl std::fmt::Display for FreeCombination {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::FoldedAtBase => f.write_str("q2 = pi (folded); q1 is free"),
            Self::ShoulderOnAxis => f.write_str("q1 is free (every q1 has its own q2..q6)"),
            Self::Wrist { q5, sum, value } => write!(
                f,
                "wrist singularity (q5 = {q5:.6}): only q4 {} q6 is determined (= {value:.9} mod 2 pi on the representative's branch); q4 is free",
                if *sum { "+" } else { "-" },
            ),
            Self::ParallelWrist => f.write_str(
                "wrist singularity (q5 = 0 or pi): joints 2, 3, 4 and 6 are parallel; q6 is free and q2, q3, q4 follow it (representative q6 = 0)",
            ),
        }
    }
}

/// Every solution of a closed-form solve.
#[derive(Debug, Clone, PartialEq)]
pub struct ClosedFormResult {
    /// The solutions (k, each of length dof), revolute angles in `(-pi, pi]` unless a shift by
    /// `2 pi` brings them inside the joint limits.
    pub solutions: Vec<Vec<f64>>,
    /// (k) whether each solution is inside every joint limit.
    pub within_limits: Vec<bool>,
    /// Ok, singular or unreachable.
    pub status: ClosedFormStatus,
    /// For a family of solutions: which joint is free and which combination is determined, as
    /// data (its `Display` is the sentence, e.g. "wrist singularity (q5 = 0.000000): only q4 +
    /// q6 is determined (= 0.5 mod 2 pi ...); q4 is free"); `None` otherwise.
    pub free: Option<FreeCombination>,
    /// A sentence on the singularity or on why the target is unreachable; empty when `Ok`.
    pub detail: String,
    /// The solver that was used.
    pub solver: ClosedFormSolver,
}

/// Which closed form applies to `model`, or an error saying why none does.
///
/// # Errors
/// [`Error::InvalidParameter`] saying why no closed form applies
/// (no DH table, or one the solvers do not cover).
///
/// # Example
/// ```
/// use denavit::algorithm::ik_closed::{closed_form_solver, ClosedFormSolver};
/// assert_eq!(closed_form_solver(&denavit::models::puma560().unwrap()).unwrap(), ClosedFormSolver::SphericalWrist);
/// ```
pub fn closed_form_solver(model: &Model) -> Result<ClosedFormSolver> {
    let none = |why: String| {
        Error::InvalidParameter {
        what: format!("robot '{}' for closed-form IK", model.name),
        message: format!(
            "{why}; closed forms exist for 3 prismatic joints, planar 2R arms, 6R arms with a spherical wrist (Pieper) and UR-type 6R arms (use the numeric ik instead)"
        ),
    }
    };
    let n = model.dof();
    let serial = model
        .parents
        .iter()
        .enumerate()
        .all(|(i, p)| *p == i.checked_sub(1));
    if !serial {
        return Err(none("the model is not a serial chain".into()));
    }
    if n == 3 && model.joint_types.iter().all(|t| *t == JointType::Prismatic) {
        return Ok(ClosedFormSolver::Cartesian);
    }
    let Some(dh) = model.dh.as_ref() else {
        return Err(none("the model has no DH table".into()));
    };
    if dh.convention != DhConvention::Standard {
        return Err(none("the DH table uses the modified convention".into()));
    }
    if dh.links.iter().any(|l| l.joint != JointType::Revolute) {
        return Err(none(format!(
            "a {n}-joint arm with prismatic joints has no closed form here"
        )));
    }
    let l = &dh.links;
    let zero = |x: f64| x.abs() < GEOM_TOL;
    let perpendicular = |alpha: f64| zero(alpha.cos());
    let parallel = |alpha: f64| zero(alpha.sin()) && alpha.cos() > 0.0;
    match n {
        2 if parallel(l[0].alpha) && parallel(l[1].alpha) && !zero(l[0].a) => {
            Ok(ClosedFormSolver::Planar2R)
        }
        2 => Err(none(
            "the 2R arm is not planar (alpha_1 = alpha_2 = 0, a_1 != 0)".into(),
        )),
        6 => {
            let arm = perpendicular(l[0].alpha)
                && parallel(l[1].alpha)
                && perpendicular(l[3].alpha)
                && perpendicular(l[4].alpha);
            if !arm {
                return Err(none("the 6R arm does not have alpha_1 = +-90, alpha_2 = 0, alpha_4 = +-90, alpha_5 = +-90 deg".into()));
            }
            let v = (l[2].a.powi(2) + (l[2].alpha.sin() * l[3].d).powi(2)).sqrt();
            if zero(l[3].a) && zero(l[4].a) && zero(l[4].d) && !zero(l[1].a) && !zero(v) {
                Ok(ClosedFormSolver::SphericalWrist)
            } else if parallel(l[2].alpha)
                && zero(l[3].a)
                && zero(l[4].a)
                && !zero(l[1].a)
                && !zero(l[2].a)
            {
                Ok(ClosedFormSolver::UrFamily)
            } else {
                Err(none("the wrist is neither spherical (a_4 = a_5 = d_5 = 0) nor of the UR type (alpha_3 = 0, a_4 = a_5 = 0)".into()))
            }
        }
        _ => Err(none(format!("no closed form for a {n}-joint arm"))),
    }
}

/// Closed-form inverse kinematics: every `q` with `FK(q)[frame] = target` (see the module docs
/// for the solvers, the equations and how singular and unreachable targets are reported).
///
/// `frame` must be carried by the last joint (the tool, the last link frame, or any frame
/// fixed to the last body). A position target is accepted by the PPP and planar 2R solvers.
/// Uses `data` for the forward kinematics that checks each solution.
///
/// # Errors
/// [`Error::InvalidParameter`] for a frame index out of range,
/// a frame not carried by the last joint, a target that is not a rigid transform or not finite,
/// or a position target for an arm that needs a pose; the error of [`closed_form_solver`] for an
/// arm without a closed form.
///
/// # Example
/// ```
/// use denavit::algorithm::ik_closed::{ik_closed_form, ClosedFormTarget, ClosedFormStatus};
/// let model = denavit::models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
/// let mut data = denavit::Data::new(&model);
/// let target = ClosedFormTarget::Position(nalgebra::Vector3::new(1.0, 1.0, 0.0));
/// let r = ik_closed_form(&model, &mut data, &target, model.end_effector()).unwrap();
/// assert_eq!(r.status, ClosedFormStatus::Ok);
/// assert_eq!(r.solutions.len(), 2); // elbow up and elbow down
/// ```
pub fn ik_closed_form(
    model: &Model,
    data: &mut Data,
    target: &ClosedFormTarget,
    frame: usize,
) -> Result<ClosedFormResult> {
    let solver = closed_form_solver(model)?;
    if frame >= model.nframes() {
        return Err(Error::InvalidParameter {
            what: "frame".into(),
            message: format!("index {frame} >= {} frames", model.nframes()),
        });
    }
    let n = model.dof();
    if model.frames[frame].parent != Some(n - 1) {
        return Err(Error::InvalidParameter {
            what: "frame".into(),
            message: format!(
                "closed-form IK needs a frame on the last joint's body; '{}' is not",
                model.frames[frame].name
            ),
        });
    }
    match target {
        ClosedFormTarget::Pose(t) => {
            check_finite("target", t.rot.as_slice())?;
            check_finite("target", t.trans.as_slice())?;
            if (t.rot.transpose() * t.rot - Matrix3::identity()).amax() > 1e-6
                || t.rot.determinant() < 0.0
            {
                return Err(Error::InvalidParameter {
                    what: "target".into(),
                    message: "the rotation block is not a rotation matrix".into(),
                });
            }
        }
        ClosedFormTarget::Position(p) => check_finite("target", p.as_slice())?,
    }
    let raw = match solver {
        ClosedFormSolver::Cartesian => cartesian(model, data, target, frame)?,
        ClosedFormSolver::Planar2R => planar(model, target, frame)?,
        ClosedFormSolver::SphericalWrist | ClosedFormSolver::UrFamily => {
            let ClosedFormTarget::Pose(t) = target else {
                return Err(Error::InvalidParameter {
                    what: "target".into(),
                    message: "a 6R arm's closed form needs a full 4x4 pose, not a position".into(),
                });
            };
            let dh = model.dh.as_ref().ok_or_else(|| Error::DhTable {
                message: "missing".into(),
            })?;
            let t06 = dh_target(model, dh, t, frame)?;
            if solver == ClosedFormSolver::SphericalWrist {
                spherical_wrist(dh, &t06)
            } else {
                ur_family(dh, &t06)
            }
        }
    };
    Ok(finish(model, data, target, frame, solver, raw))
}

/// Candidate solutions (DH joint angles `theta`, not yet `q`) and what the solver found.
struct Raw {
    /// Candidate `q` vectors.
    q: Vec<Vec<f64>>,
    singular: Vec<String>,
    free: Option<FreeCombination>,
    unreachable: Vec<String>,
}

impl Raw {
    fn new() -> Self {
        Self {
            q: Vec::new(),
            singular: Vec::new(),
            free: None,
            unreachable: Vec::new(),
        }
    }
}

/// `T_0^6` (DH frame 0 to DH frame 6) from `world_from_frame`, for a frame on the last body.
fn dh_target(model: &Model, dh: &DhTable, world_from_frame: &SE3, frame: usize) -> Result<SE3> {
    let n = model.dof();
    let link = model.frame_index(&format!("link{n}"))?;
    let joint_from_frame = model.frames[frame].placement;
    let joint_from_link = model.frames[link].placement;
    Ok(dh
        .base
        .inv_mul(&(world_from_frame * &joint_from_frame.inverse()))
        * joint_from_link)
}

/// `A_i` with total joint angle `theta` (offset included).
fn a_mat(l: &DhLink, theta: f64) -> SE3 {
    l.transform(DhConvention::Standard, theta - l.theta)
}

/// `theta` with the DH offset removed, wrapped into `(-pi, pi]`.
fn to_q(l: &DhLink, theta: f64) -> f64 {
    wrap(theta - l.theta)
}

fn wrap(x: f64) -> f64 {
    let mut y = x.rem_euclid(2.0 * PI);
    if y > PI {
        y -= 2.0 * PI;
    }
    y
}

/// Solutions of `(x, y) = l1 (cos t1, sin t1) + l2 (cos t12, sin t12)` as `(t1, t12)` pairs,
/// for signed lengths. `Err(())` when the target is at the origin with `|l1| = |l2|` (`t1` free).
/// The flag says the two branches coincide (stretched or folded).
fn two_link(x: f64, y: f64, l1: f64, l2: f64) -> std::result::Result<(Vec<(f64, f64)>, bool), ()> {
    let (m1, m2) = (l1.abs(), l2.abs());
    let r2 = x * x + y * y;
    let scale = (m1 + m2).powi(2);
    if r2 <= 1e-24 * scale && (m1 - m2).abs() <= 1e-12 * (m1 + m2) {
        return Err(());
    }
    let c = (r2 - m1 * m1 - m2 * m2) / (2.0 * m1 * m2);
    if c.abs() > 1.0 + REACH_TOL {
        return Ok((Vec::new(), false));
    }
    let boundary = c.abs() >= 1.0 - REACH_TOL;
    let c = c.clamp(-1.0, 1.0);
    let s_abs = (1.0 - c * c).max(0.0).sqrt();
    let signs: &[f64] = if boundary { &[1.0] } else { &[1.0, -1.0] };
    let shift1 = if l1 < 0.0 { PI } else { 0.0 };
    let shift2 = if l2 < 0.0 { PI } else { 0.0 };
    let sols = signs
        .iter()
        .map(|&sg| {
            let s = sg * s_abs;
            let beta = s.atan2(c);
            let t1 = y.atan2(x) - (m2 * s).atan2(m1 + m2 * c);
            (t1 - shift1, t1 + beta - shift2)
        })
        .collect();
    Ok((sols, boundary))
}

/// The PPP arm: `p(q) = p(0) + J q` with constant `J` and orientation (found by FK).
fn cartesian(
    model: &Model,
    data: &mut Data,
    target: &ClosedFormTarget,
    frame: usize,
) -> Result<Raw> {
    let mut raw = Raw::new();
    let mut q = [0.0; 3];
    forward_kinematics_unchecked(model, data, &q);
    let t0 = frame_placement(model, data, frame);
    let mut j = Matrix3::zeros();
    for i in 0..3 {
        q = [0.0; 3];
        q[i] = 1.0;
        forward_kinematics_unchecked(model, data, &q);
        let ti = frame_placement(model, data, frame);
        j.set_column(i, &(ti.trans - t0.trans));
    }
    let p = match target {
        ClosedFormTarget::Pose(t) => t.trans,
        ClosedFormTarget::Position(p) => *p,
    };
    let scale = j.column_iter().map(|c| c.norm()).product::<f64>();
    let Some(jinv) = j
        .try_inverse()
        .filter(|_| j.determinant().abs() > 1e-12 * scale)
    else {
        return Err(Error::InvalidParameter {
            what: format!("robot '{}' for closed-form IK", model.name),
            message: "the three prismatic axes are not independent".into(),
        });
    };
    let d = jinv * (p - t0.trans);
    raw.q.push(d.as_slice().to_vec());
    if let ClosedFormTarget::Pose(t) = target {
        if rotation_angle(&t0.rot, &t.rot) > VERIFY_TOL {
            raw.unreachable
                .push("a PPP arm's orientation is fixed and differs from the target's".into());
        }
    }
    Ok(raw)
}

/// The planar 2R arm, from the frame origin's position (the orientation is then fixed).
fn planar(model: &Model, target: &ClosedFormTarget, frame: usize) -> Result<Raw> {
    let mut raw = Raw::new();
    let dh = model.dh.as_ref().ok_or_else(|| Error::DhTable {
        message: "missing".into(),
    })?;
    let (l1, l2) = (&dh.links[0], &dh.links[1]);
    let link = model.frame_index("link2")?;
    // The frame's origin in link frame 2.
    let c = model.frames[link]
        .placement
        .inv_mul(&model.frames[frame].placement)
        .trans;
    let p_world = match target {
        ClosedFormTarget::Pose(t) => t.trans,
        ClosedFormTarget::Position(p) => *p,
    };
    let p = dh.base.inverse().act_point(&p_world);
    let (vx, vy) = (l2.a + c.x, c.y);
    let len2 = vx.hypot(vy);
    let phi = vy.atan2(vx);
    let z = l1.d + l2.d + c.z;
    if (p.z - z).abs() > VERIFY_TOL {
        raw.unreachable.push(format!(
            "the target is {:.3e} m off the arm's plane z = {z}",
            p.z - z
        ));
        return Ok(raw);
    }
    match two_link(p.x, p.y, l1.a, len2) {
        Err(()) => {
            raw.singular
                .push("the target is at the base with equal links: q1 is free".into());
            raw.free = Some(FreeCombination::FoldedAtBase);
            raw.q.push(vec![0.0, to_q(l2, PI - phi)]);
        }
        Ok((sols, boundary)) => {
            if sols.is_empty() {
                raw.unreachable
                    .push("the target is outside the annulus the two links reach".into());
            }
            if boundary {
                raw.singular
                    .push("elbow stretched or folded: the two branches coincide".into());
            }
            for (t1, t12) in sols {
                raw.q.push(vec![to_q(l1, t1), to_q(l2, t12 - t1 - phi)]);
            }
        }
    }
    Ok(raw)
}

/// The shoulder equation `s_1 h / r = sin(theta_1 - psi)`, its two roots (or one at the boundary),
/// or `None` when `theta_1` is free (`r = h = 0`).
fn shoulder(px: f64, py: f64, rhs: f64, scale: f64, raw: &mut Raw) -> Option<Vec<f64>> {
    let r = px.hypot(py);
    if r <= 1e-12 * scale && rhs.abs() <= 1e-12 * scale {
        return None;
    }
    let s = rhs / r;
    if !s.is_finite() || s.abs() > 1.0 + REACH_TOL {
        raw.unreachable.push(
            "the wrist is inside the cylinder its shoulder offset sweeps about joint 1".into(),
        );
        return Some(Vec::new());
    }
    let psi = py.atan2(px);
    let a = s.clamp(-1.0, 1.0).asin();
    if s.abs() >= 1.0 - REACH_TOL {
        raw.singular
            .push("shoulder singularity: the two shoulder branches coincide".into());
        Some(vec![psi + a])
    } else {
        Some(vec![psi + a, psi + PI - a])
    }
}

/// Pieper's decoupling for a spherical wrist (see the module docs).
fn spherical_wrist(dh: &DhTable, t06: &SE3) -> Raw {
    let mut raw = Raw::new();
    let l = &dh.links;
    let (s1, s4, s5) = (
        l[0].alpha.sin().signum(),
        l[3].alpha.sin().signum(),
        l[4].alpha.sin().signum(),
    );
    // The wrist centre o_4 = o_5: its position in frame 6 is A_6^{-1} applied to the origin.
    let w6 = Vector3::new(
        -l[5].a,
        -l[5].alpha.sin() * l[5].d,
        -l[5].alpha.cos() * l[5].d,
    );
    let p = t06.act_point(&w6);
    let h = l[1].d + l[2].d + l[2].alpha.cos() * l[3].d;
    let (vx, vy) = (l[2].a, -l[2].alpha.sin() * l[3].d);
    let (len3, phi) = (vx.hypot(vy), vy.atan2(vx));
    let scale = l.iter().map(|x| x.a.abs() + x.d.abs()).sum::<f64>();
    let theta1s = match shoulder(p.x, p.y, s1 * h, scale, &mut raw) {
        Some(t) => t,
        None => {
            raw.singular
                .push("shoulder singularity: the wrist centre is on joint 1's axis".into());
            raw.free = Some(FreeCombination::ShoulderOnAxis);
            vec![l[0].theta]
        }
    };
    let rx6t = SE3::rot_x(-l[5].alpha).rot;
    for t1 in theta1s {
        let (st, ct) = t1.sin_cos();
        let x1 = ct * p.x + st * p.y - l[0].a;
        let y1 = s1 * (p.z - l[0].d);
        let arm = match two_link(x1, y1, l[1].a, len3) {
            Ok(a) => a,
            Err(()) => {
                raw.unreachable.push("degenerate elbow".into());
                continue;
            }
        };
        if arm.0.is_empty() {
            raw.unreachable
                .push("the wrist centre is out of the upper arm and forearm's reach".into());
        }
        if arm.1 {
            raw.singular
                .push("elbow singularity: the two elbow branches coincide".into());
        }
        for (t2, t23) in arm.0 {
            let t3 = t23 - t2 - phi;
            let t03 = a_mat(&l[0], t1) * a_mat(&l[1], t2) * a_mat(&l[2], t3);
            let m = t03.rot.transpose() * t06.rot * rx6t;
            let (mx, my, mz) = (m[(0, 2)], m[(1, 2)], m[(2, 2)]);
            let sin5 = mx.hypot(my);
            let c5 = -s4 * s5 * mz;
            if sin5 < WRIST_TOL {
                let t5 = if c5 >= 0.0 { 0.0 } else { PI };
                let t6 = l[5].theta;
                let k =
                    SE3::rot_x(l[3].alpha).rot * SE3::rot_z(t5).rot * SE3::rot_x(l[4].alpha).rot;
                let nmat = m * SE3::rot_z(-t6).rot * k.transpose();
                let t4 = nmat[(1, 0)].atan2(nmat[(0, 0)]);
                let q = vec![
                    to_q(&l[0], t1),
                    to_q(&l[1], t2),
                    to_q(&l[2], t3),
                    to_q(&l[3], t4),
                    to_q(&l[4], t5),
                    to_q(&l[5], t6),
                ];
                let plus = k[(2, 2)] > 0.0;
                let combo = if plus {
                    wrap(q[3] + q[5])
                } else {
                    wrap(q[3] - q[5])
                };
                if raw.free.is_none() {
                    raw.free = Some(FreeCombination::Wrist {
                        q5: q[4],
                        sum: plus,
                        value: combo,
                    });
                }
                raw.singular
                    .push("wrist singularity: joints 4 and 6 are aligned".into());
                raw.q.push(q);
                continue;
            }
            for sg in [1.0, -1.0] {
                let st5 = sg * sin5;
                let t5 = st5.atan2(c5);
                let t4 = (s5 * st5 * my).atan2(s5 * st5 * mx);
                let t6 = (-m[(2, 1)] * s4 * st5).atan2(m[(2, 0)] * s4 * st5);
                raw.q.push(vec![
                    to_q(&l[0], t1),
                    to_q(&l[1], t2),
                    to_q(&l[2], t3),
                    to_q(&l[3], t4),
                    to_q(&l[4], t5),
                    to_q(&l[5], t6),
                ]);
            }
        }
    }
    raw
}

/// The UR-family solution (see the module docs).
fn ur_family(dh: &DhTable, t06: &SE3) -> Raw {
    let mut raw = Raw::new();
    let l = &dh.links;
    let (s1, s4, s5) = (
        l[0].alpha.sin().signum(),
        l[3].alpha.sin().signum(),
        l[4].alpha.sin().signum(),
    );
    let w6 = Vector3::new(
        -l[5].a,
        -l[5].alpha.sin() * l[5].d,
        -l[5].alpha.cos() * l[5].d,
    );
    let p5 = t06.act_point(&w6);
    let z5 = t06.rot * Vector3::new(0.0, l[5].alpha.sin(), l[5].alpha.cos());
    let h = l[1].d + l[2].d + l[3].d;
    let scale = l.iter().map(|x| x.a.abs() + x.d.abs()).sum::<f64>();
    // z_1 = (s1 sin t1, -s1 cos t1, 0): s1 (sin t1 px - cos t1 py) = h, i.e. sin(t1 - psi) = s1 h / r.
    let theta1s = match shoulder(p5.x, p5.y, s1 * h, scale, &mut raw) {
        Some(t) => t,
        None => {
            raw.singular
                .push("shoulder singularity: the wrist is on joint 1's axis".into());
            raw.free = Some(FreeCombination::ShoulderOnAxis);
            vec![l[0].theta]
        }
    };
    let rx6 = SE3::rot_x(l[5].alpha).rot;
    for t1 in theta1s {
        let (st, ct) = t1.sin_cos();
        let z1 = Vector3::new(s1 * st, -s1 * ct, 0.0);
        let c5 = -s4 * s5 * z1.dot(&z5);
        let sin5 = z1.cross(&z5).norm();
        let u = rx6 * (t06.rot.transpose() * z1);
        let wrists: Vec<(f64, f64, bool)> = if sin5 < WRIST_TOL {
            let t5 = if c5 >= 0.0 { 0.0 } else { PI };
            if raw.free.is_none() {
                raw.free = Some(FreeCombination::ParallelWrist);
            }
            raw.singular
                .push("wrist singularity: joint 6 is parallel to joints 2, 3, 4".into());
            vec![(t5, l[5].theta, true)]
        } else {
            [1.0, -1.0]
                .iter()
                .map(|&sg| {
                    let st5 = sg * sin5;
                    (
                        st5.atan2(c5),
                        (-u.y * s4 * st5).atan2(u.x * s4 * st5),
                        false,
                    )
                })
                .collect()
        };
        let a1inv = a_mat(&l[0], t1).inverse();
        for (t5, t6, _) in wrists {
            let t14 = a1inv * *t06 * a_mat(&l[5], t6).inverse() * a_mat(&l[4], t5).inverse();
            let arm = match two_link(t14.trans.x, t14.trans.y, l[1].a, l[2].a) {
                Ok(a) => a,
                Err(()) => {
                    raw.unreachable.push("degenerate elbow".into());
                    continue;
                }
            };
            if arm.0.is_empty() {
                raw.unreachable
                    .push("the wrist is out of the upper arm and forearm's reach".into());
            }
            if arm.1 {
                raw.singular
                    .push("elbow singularity: the two elbow branches coincide".into());
            }
            let nmat = t14.rot * SE3::rot_x(-l[3].alpha).rot;
            let t234 = nmat[(1, 0)].atan2(nmat[(0, 0)]);
            for (t2, t23) in arm.0 {
                let t3 = t23 - t2;
                let t4 = t234 - t23;
                raw.q.push(vec![
                    to_q(&l[0], t1),
                    to_q(&l[1], t2),
                    to_q(&l[2], t3),
                    to_q(&l[3], t4),
                    to_q(&l[4], t5),
                    to_q(&l[5], t6),
                ]);
            }
        }
    }
    raw
}

/// Rotation angle of `a^T b`, rad (accurate near zero).
pub(crate) fn rotation_angle(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    let r = a.transpose() * b;
    let axis = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    );
    let s = 0.5 * axis.norm();
    let c = 0.5 * (r.trace() - 1.0);
    s.atan2(c)
}

/// Shift revolute angles by `2 pi` into the limits where that helps, check each candidate by
/// FK, drop duplicates, and decide the status.
fn finish(
    model: &Model,
    data: &mut Data,
    target: &ClosedFormTarget,
    frame: usize,
    solver: ClosedFormSolver,
    raw: Raw,
) -> ClosedFormResult {
    let mut solutions: Vec<Vec<f64>> = Vec::new();
    let mut within_limits = Vec::new();
    for mut q in raw.q {
        if q.iter().any(|x| !x.is_finite()) {
            continue;
        }
        for (i, x) in q.iter_mut().enumerate() {
            if model.joint_types[i] != JointType::Revolute {
                continue;
            }
            let (lo, hi) = (model.lower_limits[i], model.upper_limits[i]);
            if *x < lo || *x > hi {
                for k in [-2.0, -1.0, 1.0, 2.0] {
                    let y = *x + k * 2.0 * PI;
                    if y >= lo && y <= hi {
                        *x = y;
                        break;
                    }
                }
            }
        }
        forward_kinematics_unchecked(model, data, &q);
        let t = frame_placement(model, data, frame);
        let ok = match target {
            ClosedFormTarget::Pose(g) => {
                (t.trans - g.trans).norm() <= VERIFY_TOL
                    && rotation_angle(&t.rot, &g.rot) <= VERIFY_TOL
            }
            ClosedFormTarget::Position(p) => (t.trans - p).norm() <= VERIFY_TOL,
        };
        if !ok {
            continue;
        }
        let dup = solutions
            .iter()
            .any(|s| s.iter().zip(&q).all(|(a, b)| (wrap(a - b)).abs() < 1e-9));
        if dup {
            continue;
        }
        let inside = q
            .iter()
            .enumerate()
            .all(|(i, x)| *x >= model.lower_limits[i] && *x <= model.upper_limits[i]);
        within_limits.push(inside);
        solutions.push(q);
    }
    let (status, detail, free) = if solutions.is_empty() {
        let why = if raw.unreachable.is_empty() {
            "no candidate reproduces the target".to_string()
        } else {
            raw.unreachable[0].clone()
        };
        (
            ClosedFormStatus::Unreachable,
            format!("the target is outside the workspace: {why}"),
            None,
        )
    } else if !raw.singular.is_empty() {
        let mut s: Vec<String> = Vec::new();
        for x in raw.singular {
            if !s.contains(&x) {
                s.push(x);
            }
        }
        (ClosedFormStatus::Singular, s.join("; "), raw.free)
    } else {
        (ClosedFormStatus::Ok, String::new(), None)
    };
    ClosedFormResult {
        solutions,
        within_limits,
        status,
        free,
        detail,
        solver,
    }
}
