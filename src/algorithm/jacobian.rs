//! Geometric frame Jacobians `J(q)` (6 x n, rows `[linear; angular]`), their time derivative
//! `Jdot(q, qdot)`, and analytic Jacobians for roll-pitch-yaw and ZYZ Euler angles.
//!
//! Column `j` of a geometric Jacobian is the twist the frame gets from a unit velocity of joint
//! `j`; columns of joints that do not carry the frame (not in its support) are zero. The three
//! references differ only in where the linear part is measured and in which axes:
//!
//! ```text
//!            world axes, frame-origin velocity          frame axes          world axes, velocity of the
//!                 (Reference::World, default)        (Reference::Local)    point at the world origin
//!                                                                          (Reference::Spatial)
//!   v = d/dt p_frame            (world axes)       R^T d/dt p_frame      d/dt p_frame - w x p_frame
//!   w = angular velocity        (world axes)       R^T w                 w
//! ```
//!
//! Example: a planar 2R arm (links 1 m) at `q = [0, 0]` has its tip at `p = [2, 0, 0]`; a unit
//! velocity of joint 1 moves the tip with `v = [0, 2, 0]`, `w = [0, 0, 1]`. That is the `World`
//! column (the notes' `J`, Pinocchio `LOCAL_WORLD_ALIGNED`, the Toolbox's `jacob0`). The `Spatial`
//! column (Pinocchio `WORLD`) is `[0, 0, 0; 0, 0, 1]`: the point of the rotating body that
//! coincides with the world origin does not move. The `Local` column (Pinocchio `LOCAL`, the
//! Toolbox's `jacobe`) is the `World` one in the tip frame's axes: at `q = [0, pi/2]` the tip is at
//! `[1, 1, 0]`, joint 1 moves it with `v = [-1, 1, 0]` in world axes, and in the tip frame (turned
//! by 90 degrees about z) the same velocity reads `v = [1, 1, 0]`.
//!
//! Algorithm: after forward kinematics, joint `j`'s motion subspace in world spatial coordinates
//! is `S_j = X_{world_from_joint_j} s_j`; then `Spatial` = `S_j`, `World` = `[v_j + w_j x p; w_j]`
//! with `p` the frame origin, `Local` = `X_{world_from_frame}^{-1} S_j`.

use crate::data::Data;
use crate::error::{Error, Result};
use crate::model::{JointType, Model};
use crate::spatial::{Motion, SE3};
use nalgebra::{Matrix3, Matrix6xX, Vector3};

use super::kinematics::{forward_kinematics, forward_kinematics_support_inline, frame_placement};

/// The reference in which a frame Jacobian (or twist) is expressed. See the module docs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Reference {
    /// Velocity of the frame origin and angular velocity, both in world axes (the notes' `J`,
    /// Pinocchio `LOCAL_WORLD_ALIGNED`). The default.
    #[default]
    World,
    /// The same twist in the frame's own axes (Pinocchio `LOCAL`).
    Local,
    /// The spatial twist in world axes: the linear part is the velocity of the body point that
    /// coincides with the world origin (Pinocchio `WORLD`).
    Spatial,
}

impl Reference {
    /// Parse `"world"`, `"local"` or `"spatial"` (also the Pinocchio names
    /// `"local_world_aligned"`, `"LOCAL"`, `"WORLD"`; case-insensitive).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for any other name.
    pub fn parse(s: &str) -> Result<Self> {
        // the names as written first: no lower-cased copy (an allocation) on every call
        match s {
            "world" => return Ok(Reference::World),
            "local" => return Ok(Reference::Local),
            "spatial" => return Ok(Reference::Spatial),
            _ => {}
        }
        match s.to_ascii_lowercase().as_str() {
            "world" | "local_world_aligned" | "lwa" => Ok(Reference::World),
            "local" | "body" => Ok(Reference::Local),
            "spatial" => Ok(Reference::Spatial),
            _ => Err(Error::InvalidParameter {
                what: "reference".into(),
                message: format!("'{s}' is not one of 'world', 'local', 'spatial'"),
            }),
        }
    }

    /// The canonical lower-case name.
    pub fn as_str(&self) -> &'static str {
        match self {
            Reference::World => "world",
            Reference::Local => "local",
            Reference::Spatial => "spatial",
        }
    }
}

pub(crate) fn check_frame(model: &Model, frame: usize) -> Result<()> {
    if frame >= model.nframes() {
        return Err(Error::InvalidParameter {
            what: "frame".into(),
            message: format!(
                "index {frame} out of range (the model has {} frames)",
                model.nframes()
            ),
        });
    }
    Ok(())
}

fn check_out(model: &Model, out: &Matrix6xX<f64>, what: &str) -> Result<()> {
    if out.ncols() != model.dof() {
        return Err(Error::SizeMismatch {
            what: format!("{what} (columns)"),
            expected: model.dof(),
            got: out.ncols(),
        });
    }
    Ok(())
}

/// Joint `j`'s motion subspace in world spatial coordinates (after forward kinematics).
#[inline]
fn world_axis(model: &Model, data: &Data, j: usize) -> Motion {
    model.joints[j].subspace_in(&data.world_from_joint[j])
}

/// Re-express a spatial (world, about the origin) twist in `reference` for a frame at `o_m_f`.
#[inline]
fn from_spatial(s: &Motion, o_m_f: &SE3, reference: Reference) -> Motion {
    match reference {
        Reference::Spatial => *s,
        Reference::World => Motion {
            linear: s.linear + s.angular.cross(&o_m_f.trans),
            angular: s.angular,
        },
        Reference::Local => o_m_f.act_inv_motion(s),
    }
}

#[inline]
fn set_col(out: &mut Matrix6xX<f64>, j: usize, m: &Motion) {
    let mut c = out.column_mut(j);
    c[0] = m.linear.x;
    c[1] = m.linear.y;
    c[2] = m.linear.z;
    c[3] = m.angular.x;
    c[4] = m.angular.y;
    c[5] = m.angular.z;
}

/// Geometric Jacobian of frame `frame` (6 x dof, rows `[linear; angular]`) in `reference`:
/// runs forward kinematics at `q` along the frame's support only (as Pinocchio's
/// `computeFrameJacobian`: `data.world_from_joint` is updated for the frame's joint and its
/// ancestors, the other joints keep their old values), then [`frame_jacobian_unchecked`].
/// Checks `q`, `frame`, the size of `out`, and that no pose on the chain overflowed.
///
/// # Errors
/// [`Error::InvalidParameter`] for a frame index out of range, [`Error::SizeMismatch`] for an
/// `out` that is not 6 x dof or a `q` of the wrong length, [`Error::NonFinite`] for a NaN or
/// infinite `q`, [`Error::Numerical`] when a pose on the chain overflows.
///
/// # Example
/// ```
/// use denavit::algorithm::{frame_jacobian, Reference};
/// let model = denavit::models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
/// let mut data = denavit::Data::new(&model);
/// let mut j = nalgebra::Matrix6xX::zeros(model.dof());
/// frame_jacobian(&model, &mut data, &[0.0, 0.0], model.end_effector(), Reference::World, &mut j).unwrap();
/// assert!((j[(1, 0)] - 2.0).abs() < 1e-12 && (j[(5, 0)] - 1.0).abs() < 1e-12);
/// ```
pub fn frame_jacobian(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: usize,
    reference: Reference,
    out: &mut Matrix6xX<f64>,
) -> Result<()> {
    check_frame(model, frame)?;
    check_out(model, out, "jacobian")?;
    model.check_q("q", q)?;
    frame_jacobian_at_unchecked(model, data, q, frame, reference, out);
    let overflowed = data.chain.iter().any(|&k| {
        let t = &data.world_from_joint[k];
        t.trans.iter().chain(t.rot.iter()).any(|x| !x.is_finite())
    });
    if overflowed {
        return Err(Error::Numerical {
            what: "frame_jacobian".into(),
            message: "a joint pose overflowed (q is too large for this chain)".into(),
        });
    }
    Ok(())
}

/// [`frame_jacobian`] without the checks: forward kinematics along the frame's support
/// ([`forward_kinematics_support_unchecked`]), then [`frame_jacobian_unchecked`].
#[inline]
pub fn frame_jacobian_at_unchecked(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: usize,
    reference: Reference,
    out: &mut Matrix6xX<f64>,
) {
    super::kinematics::avx2_dispatch!(
        frame_jacobian_at_inline,
        frame_jacobian_at_avx2,
        (
            model: &Model,
            data: &mut Data,
            q: &[f64],
            frame: usize,
            reference: Reference,
            out: &mut Matrix6xX<f64>
        )
    );
}

#[inline(always)]
fn frame_jacobian_at_inline(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: usize,
    reference: Reference,
    out: &mut Matrix6xX<f64>,
) {
    match model.frames[frame].parent {
        Some(j) => forward_kinematics_support_inline(model, data, q, j),
        None => data.chain.clear(),
    }
    frame_jacobian_unchecked_inline(model, data, frame, reference, out);
}

/// [`frame_jacobian`] from `data.world_from_joint` (forward kinematics already done, at least
/// along the frame's support), without checks: `frame < nframes`, `out` is 6 x dof. Zero
/// columns for joints outside the support.
pub fn frame_jacobian_unchecked(
    model: &Model,
    data: &Data,
    frame: usize,
    reference: Reference,
    out: &mut Matrix6xX<f64>,
) {
    super::kinematics::avx2_dispatch!(
        frame_jacobian_unchecked_inline,
        frame_jacobian_avx2,
        (
            model: &Model,
            data: &Data,
            frame: usize,
            reference: Reference,
            out: &mut Matrix6xX<f64>
        )
    );
}

#[inline(always)]
fn frame_jacobian_unchecked_inline(
    model: &Model,
    data: &Data,
    frame: usize,
    reference: Reference,
    out: &mut Matrix6xX<f64>,
) {
    out.as_mut_slice().fill(0.0);
    let Some(pj) = model.frames[frame].parent else {
        return;
    };
    // the frame's pose; `World` and `Spatial` columns read only its origin (9 products, not the
    // 36 of the full pose)
    let o_m_f = match reference {
        Reference::Local => frame_placement(model, data, frame),
        Reference::World | Reference::Spatial => SE3::new(
            Matrix3::identity(),
            data.world_from_joint[pj].act_point(&model.frames[frame].placement.trans),
        ),
    };
    let mut j = Some(pj);
    while let Some(k) = j {
        let x = &data.world_from_joint[k];
        let joint = &model.joints[k];
        let col = match (reference, joint.joint_type()) {
            // [w x (p_frame - p_joint); w]: one cross product
            (Reference::World, JointType::Revolute) => {
                let w = joint.direction_in(&x.rot);
                Motion::new(w.cross(&(o_m_f.trans - x.trans)), w)
            }
            _ => from_spatial(&joint.subspace_in(x), &o_m_f, reference),
        };
        set_col(out, k, &col);
        j = model.parents[k];
    }
}

/// Time derivative `Jdot(q, qdot)` of the frame Jacobian in `reference` (6 x dof): runs forward
/// kinematics at `q`, then [`frame_jacobian_dot_unchecked`]. Checks `q`, `qdot`, `frame`, `out`.
///
/// Uses `d/dt S_j = V_j x S_j` for the world spatial columns, with `V_j` the spatial velocity of
/// body `j` (world axes, about the origin); see [`frame_jacobian_dot_unchecked`].
///
/// # Errors
/// As [`frame_jacobian`], and for `qdot` as for `q`.
///
/// # Example
/// The planar 2R arm stretched along x, turning its first joint at 1 rad/s: the tip's velocity
/// `[0, 2, 0]` turns, so `d/dt J[0, 0] = -2`.
/// ```
/// use denavit::algorithm::{frame_jacobian_dot, Reference};
/// let model = denavit::models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
/// let mut data = denavit::Data::new(&model);
/// let mut jd = nalgebra::Matrix6xX::zeros(model.dof());
/// let tool = model.frame_or_ee(None).unwrap();
/// frame_jacobian_dot(&model, &mut data, &[0.0, 0.0], &[1.0, 0.0], tool, Reference::World, &mut jd).unwrap();
/// assert!((jd[(0, 0)] + 2.0).abs() < 1e-12);
/// ```
pub fn frame_jacobian_dot(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qdot: &[f64],
    frame: usize,
    reference: Reference,
    out: &mut Matrix6xX<f64>,
) -> Result<()> {
    check_frame(model, frame)?;
    check_out(model, out, "jacobian_dot")?;
    model.check_q("qdot", qdot)?;
    forward_kinematics(model, data, q)?;
    frame_jacobian_dot_unchecked(model, data, qdot, frame, reference, out);
    Ok(())
}

/// [`frame_jacobian_dot`] after forward kinematics, without checks. Writes the body spatial
/// velocities (world axes) into `data.world_velocity`.
///
/// Columns (`S_j` world spatial, `V_j` body `j`'s spatial velocity, `V_f` that of the frame's
/// body, `p` the frame origin, `pdot = V_f.v + V_f.w x p`):
/// - `Spatial`: `V_j x S_j`;
/// - `World`: `[d(v_j) + d(w_j) x p + w_j x pdot; d(w_j)]` with `[d(v_j); d(w_j)] = V_j x S_j`;
/// - `Local`: `X_f^{-1} ((V_j - V_f) x S_j)`.
pub fn frame_jacobian_dot_unchecked(
    model: &Model,
    data: &mut Data,
    qdot: &[f64],
    frame: usize,
    reference: Reference,
    out: &mut Matrix6xX<f64>,
) {
    for (i, &qd) in qdot.iter().enumerate().take(model.dof()) {
        let s = world_axis(model, data, i) * qd;
        data.world_velocity[i] = match model.parents[i] {
            Some(p) => data.world_velocity[p] + s,
            None => s,
        };
    }
    out.fill(0.0);
    let Some(pj) = model.frames[frame].parent else {
        return;
    };
    let o_m_f = frame_placement(model, data, frame);
    let vf = data.world_velocity[pj];
    let p = o_m_f.trans;
    let pdot = vf.linear + vf.angular.cross(&p);
    let mut j = Some(pj);
    while let Some(k) = j {
        let s = world_axis(model, data, k);
        let ds = data.world_velocity[k].cross(&s);
        let col = match reference {
            Reference::Spatial => ds,
            Reference::World => Motion {
                linear: ds.linear + ds.angular.cross(&p) + s.angular.cross(&pdot),
                angular: ds.angular,
            },
            Reference::Local => o_m_f.act_inv_motion(&(data.world_velocity[k] - vf).cross(&s)),
        };
        set_col(out, k, &col);
        j = model.parents[k];
    }
}

/// An orientation parametrisation by three angles, for analytic Jacobians.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EulerConvention {
    /// Roll-pitch-yaw `[r, p, y]` with `R = Rz(y) Ry(p) Rx(r)` (URDF's `rpy`). Singular at
    /// `p = +-pi/2` (gimbal lock).
    Rpy,
    /// ZYZ Euler angles `[a, b, c]` with `R = Rz(a) Ry(b) Rz(c)`. Singular at `b = 0` and `b = pi`.
    Zyz,
}

impl EulerConvention {
    /// Parse `"rpy"` or `"zyz"` (case-insensitive).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for any other name.
    pub fn parse(s: &str) -> Result<Self> {
        match s.to_ascii_lowercase().as_str() {
            "rpy" | "xyz" | "roll-pitch-yaw" => Ok(EulerConvention::Rpy),
            "zyz" => Ok(EulerConvention::Zyz),
            _ => Err(Error::InvalidParameter {
                what: "representation".into(),
                message: format!("'{s}' is not one of 'rpy', 'zyz'"),
            }),
        }
    }

    /// The canonical lower-case name.
    pub fn as_str(&self) -> &'static str {
        match self {
            EulerConvention::Rpy => "rpy",
            EulerConvention::Zyz => "zyz",
        }
    }

    /// The three angles of rotation `r` (rpy: pitch in [-pi/2, pi/2]; zyz: b in [0, pi]).
    pub fn angles(&self, r: &Matrix3<f64>) -> [f64; 3] {
        match self {
            EulerConvention::Rpy => {
                let pitch = (-r[(2, 0)]).clamp(-1.0, 1.0).asin();
                let (roll, yaw) = if r[(2, 0)].abs() < 1.0 - 1e-12 {
                    (r[(2, 1)].atan2(r[(2, 2)]), r[(1, 0)].atan2(r[(0, 0)]))
                } else {
                    // Gimbal lock: only roll -/+ yaw is defined; put it all in roll.
                    ((-r[(1, 2)]).atan2(r[(1, 1)]), 0.0)
                };
                [roll, pitch, yaw]
            }
            EulerConvention::Zyz => {
                let b = r[(2, 2)].clamp(-1.0, 1.0).acos();
                if b.sin() > 1e-12 {
                    [r[(1, 2)].atan2(r[(0, 2)]), b, r[(2, 1)].atan2(-r[(2, 0)])]
                } else {
                    // b = 0 or pi: only a +- c is defined; put it all in a.
                    [
                        r[(1, 0)].atan2(r[(0, 0)]) * if r[(2, 2)] > 0.0 { 1.0 } else { -1.0 },
                        b,
                        0.0,
                    ]
                }
            }
        }
    }

    /// The rotation matrix of the angles `a`.
    pub fn rotation(&self, a: &[f64; 3]) -> Matrix3<f64> {
        match self {
            EulerConvention::Rpy => (SE3::rot_z(a[2]) * SE3::rot_y(a[1]) * SE3::rot_x(a[0])).rot,
            EulerConvention::Zyz => (SE3::rot_z(a[0]) * SE3::rot_y(a[1]) * SE3::rot_z(a[2])).rot,
        }
    }

    /// `E(angles)` with `w = E(angles) * d/dt angles` (`w` the angular velocity in world axes).
    /// Its determinant is `cos(pitch)` (rpy) or `-sin(b)` (zyz).
    pub fn rate_matrix(&self, a: &[f64; 3]) -> Matrix3<f64> {
        match self {
            EulerConvention::Rpy => {
                // w = yawdot z + pitchdot Rz(y) y + rolldot Rz(y) Ry(p) x.
                let (sp, cp) = a[1].sin_cos();
                let (sy, cy) = a[2].sin_cos();
                Matrix3::from_columns(&[
                    Vector3::new(cy * cp, sy * cp, -sp),
                    Vector3::new(-sy, cy, 0.0),
                    Vector3::z(),
                ])
            }
            EulerConvention::Zyz => {
                // w = adot z + bdot Rz(a) y + cdot Rz(a) Ry(b) z.
                let (sa, ca) = a[0].sin_cos();
                let (sb, cb) = a[1].sin_cos();
                Matrix3::from_columns(&[
                    Vector3::z(),
                    Vector3::new(-sa, ca, 0.0),
                    Vector3::new(ca * sb, sa * sb, cb),
                ])
            }
        }
    }
}

/// The smallest `|det E|` [`analytic_jacobian`] accepts: closer to the representation
/// singularity than this (about 1e-9 rad from gimbal lock), the angle rates are meaningless.
pub const REPRESENTATION_SINGULARITY_TOL: f64 = 1e-9;

/// Analytic Jacobian `J_A = [I 0; 0 E(phi)^-1] J_world` of frame `frame` (6 x dof): rows are
/// `d/dt` of the frame origin (world axes) and of the angles `phi` of `convention`. Returns the
/// angles `phi` of the frame at `q`.
///
/// Errors with [`Error::Numerical`] at a representation singularity (`|det E| <`
/// [`REPRESENTATION_SINGULARITY_TOL`]: pitch = +-pi/2 for rpy, b = 0 or pi for zyz), where the
/// angle rates are undefined even though the robot itself may be far from singular.
///
/// # Errors
/// As [`frame_jacobian`]; [`Error::Numerical`] at a representation singularity.
///
/// # Example
/// ```
/// use denavit::algorithm::{analytic_jacobian, EulerConvention};
/// let model = denavit::models::puma560().unwrap();
/// let mut data = denavit::Data::new(&model);
/// let mut ja = nalgebra::Matrix6xX::zeros(model.dof());
/// let tool = model.frame_or_ee(None).unwrap();
/// let q = [0.1, -0.4, 0.3, 0.2, 0.5, -0.1];
/// let phi = analytic_jacobian(&model, &mut data, &q, tool, EulerConvention::Rpy, &mut ja).unwrap();
/// assert!(phi.iter().all(|x| x.is_finite()) && ja.iter().all(|x| x.is_finite()));
/// ```
pub fn analytic_jacobian(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: usize,
    convention: EulerConvention,
    out: &mut Matrix6xX<f64>,
) -> Result<[f64; 3]> {
    frame_jacobian(model, data, q, frame, Reference::World, out)?;
    let o_m_f = frame_placement(model, data, frame);
    let phi = convention.angles(&o_m_f.rot);
    let e = convention.rate_matrix(&phi);
    let det = e.determinant();
    if det.abs() < REPRESENTATION_SINGULARITY_TOL {
        return Err(Error::Numerical {
            what: format!("analytic_jacobian ({})", convention.as_str()),
            message: format!(
                "representation singularity at angles [{:.6}, {:.6}, {:.6}] (det E = {det:.2e}); {}",
                phi[0],
                phi[1],
                phi[2],
                match convention {
                    EulerConvention::Rpy => "pitch = +-pi/2 (gimbal lock); use 'zyz' or the geometric Jacobian",
                    EulerConvention::Zyz => "b = 0 or pi; use 'rpy' or the geometric Jacobian",
                }
            ),
        });
    }
    let Some(einv) = e.try_inverse() else {
        return Err(Error::Numerical {
            what: "analytic_jacobian".into(),
            message: "E is not invertible".into(),
        });
    };
    for j in 0..model.dof() {
        let w = Vector3::new(out[(3, j)], out[(4, j)], out[(5, j)]);
        let r = einv * w;
        out[(3, j)] = r.x;
        out[(4, j)] = r.y;
        out[(5, j)] = r.z;
    }
    Ok(phi)
}
