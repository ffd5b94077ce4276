//! The immutable robot [`Model`]: a kinematic tree of 1-DOF joints with link frames and inertias.
//!
//! A model is built once (by [`ModelBuilder`], from a DH table in [`dh`], from a URDF in
//! [`urdf`], or from the [`library`] of built-in robots) and never changes during a computation;
//! every output and temporary lives in [`crate::Data`]. A serial DH chain is just a tree whose
//! every joint has the previous one as parent.
//!
//! Storage is flat and index-aligned, as in Pinocchio: joint `i` has `parents[i]`,
//! `joint_placements[i]`, `joint_types[i]`, `inertias[i]`, `joint_names[i]`, and so on. Joints are
//! stored in topological order (`parents[i] < i`), so a forward pass is `for i in 0..n` and a
//! backward pass `for i in (0..n).rev()`. Joint `i` moves configuration coordinate `q[i]`: the
//! joint order *is* the coordinate order, exposed as [`Model::joint_names`].
//!
//! Fixed joints do not become joints: the links they weld are [`Frame`]s on the moving body (or
//! on the world) and their inertias are merged into that body, as Pinocchio does.

pub mod dh;
pub mod library;
pub mod urdf;
pub mod urdf_export;
mod urdf_scan;

mod builder;
mod joint;
mod serial;

pub use builder::ModelBuilder;
pub(crate) use joint::rotate_axis;
pub use joint::JointType;

use crate::error::{close_matches, Error, Result};
use crate::spatial::{Inertia, SE3};
use nalgebra::Vector3;

/// What a frame marks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum FrameKind {
    /// The base of the robot (DH frame 0, or the URDF root link).
    Base,
    /// A link (DH frame i, or a URDF link).
    Link,
    /// A tool or end-effector frame.
    Tool,
}

/// A named frame rigidly attached to a joint's body (or to the world).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Frame {
    /// The frame's name, unique in the model.
    pub name: String,
    /// The joint whose body carries the frame; `None` for frames fixed to the world.
    pub parent: Option<usize>,
    /// `joint_from_frame` (or `world_from_frame` when `parent` is `None`).
    pub placement: SE3,
    /// What the frame marks.
    pub kind: FrameKind,
}

/// A mimic relation read from a URDF: `q[joint] = multiplier * q[mimicked] + offset`.
///
/// denavit loads mimic joints as independent joints (as Pinocchio does); this records the
/// relation so callers can impose it.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Mimic {
    /// Index of the mimicking joint.
    pub joint: usize,
    /// Index of the joint it follows.
    pub mimicked: usize,
    /// The multiplier.
    pub multiplier: f64,
    /// The offset.
    pub offset: f64,
}

/// An immutable kinematic tree with inertias. See the module docs for the layout.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Model {
    /// The robot's name.
    pub name: String,
    /// Joint names (n), in configuration order.
    pub joint_names: Vec<String>,
    /// Joint types (n).
    pub joint_types: Vec<JointType>,
    /// Joint axes (n), unit vectors in the joint's own frame.
    pub joint_axes: Vec<Vector3<f64>>,
    /// Parent joint of each joint (n); `None` for joints attached to the world. `parents[i] < i`.
    pub parents: Vec<Option<usize>>,
    /// `parent_from_joint` at `q = 0` (n): the joint frame in its parent joint's frame (or world).
    pub joint_placements: Vec<SE3>,
    /// Inertia of the body moved by each joint (n), in that joint's frame, welded links merged.
    pub inertias: Vec<Inertia>,
    /// Lower position limits (n), rad or m; `-inf` when unlimited.
    pub lower_limits: Vec<f64>,
    /// Upper position limits (n), rad or m; `+inf` when unlimited.
    pub upper_limits: Vec<f64>,
    /// Velocity limits (n), rad/s or m/s; `+inf` when unknown.
    pub velocity_limits: Vec<f64>,
    /// Effort limits (n), N m or N; `+inf` when unknown.
    pub effort_limits: Vec<f64>,
    /// Armature (n), kg m^2 or kg: the rotor inertia reflected through the gearbox,
    /// `Jm G^2`, added to `D_ii` (as Pinocchio's `model.armature`). Zero by default.
    /// See [`crate::algorithm::actuator`].
    pub armature: Vec<f64>,
    /// Viscous friction (n), N m s/rad or N s/m, link side (`B G^2` of a motor-side `B`):
    /// inverse dynamics adds `viscous_friction[i] * qdot[i]`. Zero by default.
    pub viscous_friction: Vec<f64>,
    /// Coulomb friction (n) as `[tau_plus, tau_minus]`, N m or N, link side (`|G| (Tc+, Tc-)`):
    /// inverse dynamics adds `tau_plus` when `qdot[i] > 0`, `tau_minus` (<= 0) when
    /// `qdot[i] < 0` and nothing at `qdot[i] = 0` (no stiction). Zero by default.
    pub coulomb_friction: Vec<[f64; 2]>,
    /// Children of each joint (n).
    pub children: Vec<Vec<usize>>,
    /// The named frames.
    pub frames: Vec<Frame>,
    /// Index into `frames` of the default end effector.
    pub end_effector: usize,
    /// Gravity acceleration in world axes, m/s^2. Default `[0, 0, -9.81]`.
    pub gravity: Vector3<f64>,
    /// Inertia of links welded to the world (world frame). Not part of the dynamics.
    pub world_inertia: Inertia,
    /// Mimic relations from a URDF (loaded as independent joints).
    pub mimics: Vec<Mimic>,
    /// The DH table the model came from, if any.
    pub dh: Option<dh::DhTable>,
    /// What the loader accepted but found suspicious (physically inconsistent inertias, ...).
    pub warnings: Vec<String>,
}

/// Largest armature or friction coefficient accepted (larger finite numbers are surely a unit
/// error and overflow the torques).
pub const MAX_ACTUATOR_VALUE: f64 = 1e9;

/// An armature or viscous coefficient must be finite, `>= 0` and at most
/// [`MAX_ACTUATOR_VALUE`].
pub(crate) fn check_actuator_value(what: &str, x: f64) -> Result<()> {
    if !(0.0..=MAX_ACTUATOR_VALUE).contains(&x) {
        return Err(Error::InvalidParameter {
            what: what.into(),
            message: format!("{x} must be a finite number in [0, {MAX_ACTUATOR_VALUE:e}]"),
        });
    }
    Ok(())
}

/// A Coulomb pair `[tau_plus, tau_minus]` must have `tau_plus >= 0 >= tau_minus` (friction opposes
/// the motion: the Robotics Toolbox's `Tc = [Tc+, Tc-]` with `Tc- < 0`).
pub(crate) fn check_coulomb(what: &str, c: [f64; 2]) -> Result<()> {
    let ok = |x: f64| x.is_finite() && x.abs() <= MAX_ACTUATOR_VALUE;
    if !ok(c[0]) || !ok(c[1]) || c[0] < 0.0 || c[1] > 0.0 {
        return Err(Error::InvalidParameter {
            what: what.into(),
            message: format!(
                "[{}, {}] must be [tau_plus >= 0, tau_minus <= 0] (the torque for positive and for negative joint velocity; a single number c means [c, -c])",
                c[0], c[1]
            ),
        });
    }
    Ok(())
}

/// The default gravity, `[0, 0, -9.81]` m/s^2.
pub const DEFAULT_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

impl Model {
    /// Number of degrees of freedom (= number of joints = length of `q`).
    #[inline]
    pub fn dof(&self) -> usize {
        self.joint_names.len()
    }

    /// Number of frames.
    #[inline]
    pub fn nframes(&self) -> usize {
        self.frames.len()
    }

    /// Index of the frame called `name`, or an error listing close matches.
    ///
    /// # Errors
    /// [`Error::UnknownFrame`] with the closest names as suggestions.
    ///
    /// # Example
    /// ```
    /// let model = denavit::models::puma560().unwrap();
    /// assert_eq!(model.frame_index("tool").unwrap(), model.frame_or_ee(None).unwrap());
    /// let e = model.frame_index("tol").unwrap_err();
    /// assert!(e.to_string().contains("tool")); // did you mean 'tool'?
    /// ```
    pub fn frame_index(&self, name: &str) -> Result<usize> {
        self.frames
            .iter()
            .position(|f| f.name == name)
            .ok_or_else(|| Error::UnknownFrame {
                name: name.to_string(),
                suggestions: close_matches(name, self.frames.iter().map(|f| f.name.as_str())),
            })
    }

    /// Index of the frame called `name`, or the end effector when `None`.
    ///
    /// # Errors
    /// As [`Model::frame_index`].
    pub fn frame_or_ee(&self, name: Option<&str>) -> Result<usize> {
        match name {
            Some(n) => self.frame_index(n),
            None => Ok(self.end_effector),
        }
    }

    /// Index of the joint called `name`, or an error listing close matches.
    ///
    /// # Errors
    /// [`Error::UnknownJoint`] with the closest names as suggestions.
    pub fn joint_index(&self, name: &str) -> Result<usize> {
        self.joint_names
            .iter()
            .position(|j| j == name)
            .ok_or_else(|| Error::UnknownJoint {
                name: name.to_string(),
                suggestions: close_matches(name, self.joint_names.iter().map(|s| s.as_str())),
            })
    }

    /// Frame names, in frame order.
    pub fn frame_names(&self) -> Vec<String> {
        self.frames.iter().map(|f| f.name.clone()).collect()
    }

    /// Set the gravity vector (world axes, m/s^2).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN or infinite component.
    ///
    /// # Example
    /// ```
    /// let mut model = denavit::models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
    /// model.set_gravity(nalgebra::Vector3::zeros()).unwrap(); // no gravity: g(q) = 0
    /// let mut data = denavit::Data::new(&model);
    /// let g = denavit::algorithm::gravity_torques(&model, &mut data, &[0.3, 0.2]).unwrap();
    /// assert!(g.iter().all(|x| *x == 0.0));
    /// ```
    pub fn set_gravity(&mut self, g: Vector3<f64>) -> Result<()> {
        crate::error::check_finite("gravity", g.as_slice())?;
        self.gravity = g;
        Ok(())
    }

    /// Set the armature of every joint (n values, kg m^2 or kg, each finite and >= 0).
    pub fn set_armature(&mut self, armature: &[f64]) -> Result<()> {
        crate::error::check_vector("armature", armature, self.dof())?;
        for (i, &x) in armature.iter().enumerate() {
            check_actuator_value(&format!("armature of joint '{}'", self.joint_names[i]), x)?;
        }
        self.armature = armature.to_vec();
        Ok(())
    }

    /// Set the link-side viscous friction of every joint (n values, each finite and >= 0).
    pub fn set_viscous_friction(&mut self, viscous: &[f64]) -> Result<()> {
        crate::error::check_vector("viscous_friction", viscous, self.dof())?;
        for (i, &x) in viscous.iter().enumerate() {
            let what = format!("viscous friction of joint '{}'", self.joint_names[i]);
            check_actuator_value(&what, x)?;
        }
        self.viscous_friction = viscous.to_vec();
        Ok(())
    }

    /// Set the link-side Coulomb friction of every joint, `[tau_plus, tau_minus]` (n pairs,
    /// `tau_plus >= 0`, `tau_minus <= 0`, the Robotics Toolbox's sign convention).
    pub fn set_coulomb_friction(&mut self, coulomb: &[[f64; 2]]) -> Result<()> {
        if coulomb.len() != self.dof() {
            return Err(Error::SizeMismatch {
                what: "coulomb_friction (one [tau_plus, tau_minus] per joint)".into(),
                expected: self.dof(),
                got: coulomb.len(),
            });
        }
        for (i, c) in coulomb.iter().enumerate() {
            check_coulomb(
                &format!("Coulomb friction of joint '{}'", self.joint_names[i]),
                *c,
            )?;
        }
        self.coulomb_friction = coulomb.to_vec();
        Ok(())
    }

    /// Whether any joint has armature or friction (otherwise the dynamics are the rigid-body
    /// ones).
    pub fn has_actuators(&self) -> bool {
        self.armature
            .iter()
            .chain(&self.viscous_friction)
            .any(|&x| x != 0.0)
            || self
                .coulomb_friction
                .iter()
                .any(|c| c[0] != 0.0 || c[1] != 0.0)
    }

    /// Set the default end-effector frame by name.
    pub fn set_end_effector(&mut self, name: &str) -> Result<()> {
        self.end_effector = self.frame_index(name)?;
        Ok(())
    }

    /// The joints from the root to joint `i`, root first (the support of `i`).
    pub fn support(&self, i: usize) -> Vec<usize> {
        let mut s = Vec::new();
        let mut j = Some(i);
        while let Some(k) = j {
            s.push(k);
            j = self.parents[k];
        }
        s.reverse();
        s
    }

    /// Whether joint `j` is `i` or an ancestor of `i`.
    pub fn is_ancestor(&self, j: usize, i: usize) -> bool {
        let mut k = Some(i);
        while let Some(x) = k {
            if x == j {
                return true;
            }
            if x < j {
                return false;
            }
            k = self.parents[x];
        }
        false
    }

    /// Total mass of the moving bodies, kg.
    pub fn total_mass(&self) -> f64 {
        self.inertias.iter().map(|i| i.mass).sum()
    }

    /// Check that `q` has `dof` finite elements.
    pub fn check_q(&self, what: &str, q: &[f64]) -> Result<()> {
        crate::error::check_vector(what, q, self.dof())
    }
}
