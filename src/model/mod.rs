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
mod warning;

pub use builder::ModelBuilder;
pub(crate) use joint::sin_cos4;
pub use joint::{Joint, JointType};
pub use warning::ModelWarning;

use crate::error::{close_matches, Error, Result};
use crate::spatial::{Inertia, RotShape, Se3Shape, SE3};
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
///
/// Its fields are read through methods of the same name (`model.parents()`, ...); a model is
/// only made by [`ModelBuilder::build`] (which DH tables and URDFs go through),
/// [`Model::from_parts`] and [`Model::from_bytes`], each of which checks every invariant the
/// algorithms rely on ([`Model::validate`]) and resolves the typed [`Joint`]s. The setters
/// (`set_gravity`, `set_armature`, ...) keep them.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "ModelParts")]
pub struct Model {
    /// The robot's name.
    pub(crate) name: String,
    /// Joint names (n), in configuration order.
    pub(crate) joint_names: Vec<String>,
    /// Joint types (n).
    pub(crate) joint_types: Vec<JointType>,
    /// Joint axes (n), unit vectors in the joint's own frame.
    pub(crate) joint_axes: Vec<Vector3<f64>>,
    /// Parent joint of each joint (n); `None` for joints attached to the world. `parents[i] < i`.
    pub(crate) parents: Vec<Option<usize>>,
    /// `parent_from_joint` at `q = 0` (n): the joint frame in its parent joint's frame (or world).
    pub(crate) joint_placements: Vec<SE3>,
    /// Inertia of the body moved by each joint (n), in that joint's frame, welded links merged.
    pub(crate) inertias: Vec<Inertia>,
    /// Lower position limits (n), rad or m; `-inf` when unlimited.
    pub(crate) lower_limits: Vec<f64>,
    /// Upper position limits (n), rad or m; `+inf` when unlimited.
    pub(crate) upper_limits: Vec<f64>,
    /// Velocity limits (n), rad/s or m/s; `+inf` when unknown.
    pub(crate) velocity_limits: Vec<f64>,
    /// Effort limits (n), N m or N; `+inf` when unknown.
    pub(crate) effort_limits: Vec<f64>,
    /// Armature (n), kg m^2 or kg: the rotor inertia reflected through the gearbox,
    /// `Jm G^2`, added to `D_ii` (as Pinocchio's `model.armature`). Zero by default.
    /// See [`crate::algorithm::actuator`].
    pub(crate) armature: Vec<f64>,
    /// Viscous friction (n), N m s/rad or N s/m, link side (`B G^2` of a motor-side `B`):
    /// inverse dynamics adds `viscous_friction[i] * qdot[i]`. Zero by default.
    pub(crate) viscous_friction: Vec<f64>,
    /// Coulomb friction (n) as `[tau_plus, tau_minus]`, N m or N, link side (`|G| (Tc+, Tc-)`):
    /// inverse dynamics adds `tau_plus` when `qdot[i] > 0`, `tau_minus` (<= 0) when
    /// `qdot[i] < 0` and nothing at `qdot[i] = 0` (no stiction). Zero by default.
    pub(crate) coulomb_friction: Vec<[f64; 2]>,
    /// Children of each joint (n).
    #[serde(skip)]
    pub(crate) children: Vec<Vec<usize>>,
    /// The named frames.
    pub(crate) frames: Vec<Frame>,
    /// Index into `frames` of the default end effector.
    pub(crate) end_effector: usize,
    /// Gravity acceleration in world axes, m/s^2. Default `[0, 0, -9.81]`.
    pub(crate) gravity: Vector3<f64>,
    /// Inertia of links welded to the world (world frame). Not part of the dynamics.
    pub(crate) world_inertia: Inertia,
    /// Mimic relations from a URDF (loaded as independent joints).
    pub(crate) mimics: Vec<Mimic>,
    /// The DH table the model came from, if any.
    pub(crate) dh: Option<dh::DhTable>,
    /// What the loader accepted but found suspicious (physically inconsistent inertias, ...).
    pub(crate) warnings: Vec<ModelWarning>,
    /// The joints as the algorithms see them (n): `joint_types` and `joint_axes` resolved into
    /// typed kinds once, when the model is made ([`Joint::new`]).
    #[serde(skip)]
    pub(crate) joints: Vec<Joint>,
    /// The shapes of `joint_placements` (n) and of the frames' placements (nframes), found
    /// when the model is made: which products the kinematics can skip.
    #[serde(skip)]
    pub(crate) shapes: PlacementShapes,
}

/// `Model::shapes`: the [`Se3Shape`] of each joint placement and frame placement.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct PlacementShapes {
    /// One per joint placement (n).
    pub joints: Vec<Se3Shape>,
    /// The shape of each `parent_from_joint` rotation at every `q` (n):
    /// [`Joint::local_rot_shape`] of the placement's.
    pub local_rot: Vec<RotShape>,
    /// One per frame placement (nframes).
    pub frames: Vec<Se3Shape>,
}

impl PlacementShapes {
    /// The shapes of `m`'s placements, for its typed joints.
    fn of(m: &Model) -> PlacementShapes {
        let joints: Vec<Se3Shape> = m.joint_placements.iter().map(Se3Shape::of).collect();
        PlacementShapes {
            local_rot: (m.joints.iter().zip(&joints))
                .map(|(j, p)| j.local_rot_shape(p.rot))
                .collect(),
            joints,
            frames: m
                .frames
                .iter()
                .map(|f| Se3Shape::of(&f.placement))
                .collect(),
        }
    }
}

/// Everything a [`Model`] is made of, as plain public fields, unchecked: what
/// [`Model::from_parts`] validates into a model and [`Model::into_parts`] gives back (to edit a
/// model in ways its setters do not offer). Same meaning and sizes as the [`Model`] accessors of
/// the same names; the children of each joint and the typed joints are derived from `parents`,
/// `joint_types` and `joint_axes`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ModelParts {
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
    pub warnings: Vec<ModelWarning>,
}

impl TryFrom<ModelParts> for Model {
    type Error = Error;
    fn try_from(p: ModelParts) -> Result<Model> {
        Model::from_parts(p)
    }
}

impl Model {
    /// A model from its parts, checked with [`Model::validate`] (the validated constructor: the
    /// same door as [`ModelBuilder::build`] and [`Model::from_bytes`]). Refused with
    /// [`Error::SizeMismatch`] or [`Error::InvalidParameter`] naming what is inconsistent.
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] or [`Error::InvalidParameter`], as above.
    ///
    /// # Example
    /// ```
    /// let m = denavit::models::puma560().unwrap();
    /// let mut parts = m.clone().into_parts();
    /// parts.lower_limits[0] = f64::NEG_INFINITY;
    /// let unlimited = denavit::Model::from_parts(parts).unwrap();
    /// assert_eq!(unlimited.lower_limits()[0], f64::NEG_INFINITY);
    /// let mut parts = m.into_parts();
    /// parts.parents[0] = Some(3); // not an earlier joint
    /// assert!(denavit::Model::from_parts(parts).is_err());
    /// ```
    pub fn from_parts(p: ModelParts) -> Result<Model> {
        let n = p.joint_names.len();
        let mut children = Vec::new();
        children
            .try_reserve_exact(n)
            .map_err(|_| Error::InvalidParameter {
                what: "model size".into(),
                message: format!("{n} joints cannot be allocated"),
            })?;
        children.resize(n, Vec::new());
        for (i, parent) in p.parents.iter().enumerate() {
            if let Some(j) = *parent {
                if j < i && i < n {
                    children[j].push(i);
                }
            }
        }
        let m = Model {
            name: p.name,
            joint_names: p.joint_names,
            joint_types: p.joint_types,
            joint_axes: p.joint_axes,
            parents: p.parents,
            joint_placements: p.joint_placements,
            inertias: p.inertias,
            lower_limits: p.lower_limits,
            upper_limits: p.upper_limits,
            velocity_limits: p.velocity_limits,
            effort_limits: p.effort_limits,
            armature: p.armature,
            viscous_friction: p.viscous_friction,
            coulomb_friction: p.coulomb_friction,
            children,
            frames: p.frames,
            end_effector: p.end_effector,
            gravity: p.gravity,
            world_inertia: p.world_inertia,
            mimics: p.mimics,
            dh: p.dh,
            warnings: p.warnings,
            joints: Vec::new(),
            shapes: PlacementShapes::default(),
        };
        m.sealed()
    }

    /// The model's parts (see [`ModelParts`]); [`Model::from_parts`] makes it again.
    pub fn into_parts(self) -> ModelParts {
        ModelParts {
            name: self.name,
            joint_names: self.joint_names,
            joint_types: self.joint_types,
            joint_axes: self.joint_axes,
            parents: self.parents,
            joint_placements: self.joint_placements,
            inertias: self.inertias,
            lower_limits: self.lower_limits,
            upper_limits: self.upper_limits,
            velocity_limits: self.velocity_limits,
            effort_limits: self.effort_limits,
            armature: self.armature,
            viscous_friction: self.viscous_friction,
            coulomb_friction: self.coulomb_friction,
            frames: self.frames,
            end_effector: self.end_effector,
            gravity: self.gravity,
            world_inertia: self.world_inertia,
            mimics: self.mimics,
            dh: self.dh,
            warnings: self.warnings,
        }
    }

    /// The one door every model goes through: check the invariants ([`Model::validate`]), then
    /// resolve the typed joints.
    pub(crate) fn sealed(mut self) -> Result<Model> {
        self.joints.clear();
        self.validate()?;
        self.joints = self
            .joint_types
            .iter()
            .zip(&self.joint_axes)
            .map(|(t, a)| Joint::new(*t, a))
            .collect();
        self.shapes = PlacementShapes::of(&self);
        Ok(self)
    }

    /// The same model with every joint on the general (unaligned) kernels, whatever its axes:
    /// the reference the typed kernels are tested and measured against.
    #[doc(hidden)]
    pub fn with_unaligned_joints(&self) -> Model {
        let mut m = self.clone();
        for (j, (t, a)) in m
            .joints
            .iter_mut()
            .zip(self.joint_types.iter().zip(&self.joint_axes))
        {
            *j = Joint::unaligned(*t, a);
        }
        m.shapes = PlacementShapes::of(&m);
        m
    }

    /// The robot's name.
    #[inline]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Joint names (n), in configuration order.
    #[inline]
    pub fn joint_names(&self) -> &[String] {
        &self.joint_names
    }

    /// Joint types (n).
    #[inline]
    pub fn joint_types(&self) -> &[JointType] {
        &self.joint_types
    }

    /// Joint axes (n), unit vectors in the joint's own frame.
    #[inline]
    pub fn joint_axes(&self) -> &[Vector3<f64>] {
        &self.joint_axes
    }

    /// Parent joint of each joint (n); `None` for joints attached to the world. `parents[i] < i`.
    #[inline]
    pub fn parents(&self) -> &[Option<usize>] {
        &self.parents
    }

    /// `parent_from_joint` at `q = 0` (n): the joint frame in its parent joint's frame (or world).
    #[inline]
    pub fn joint_placements(&self) -> &[SE3] {
        &self.joint_placements
    }

    /// Inertia of the body moved by each joint (n), in that joint's frame, welded links merged.
    #[inline]
    pub fn inertias(&self) -> &[Inertia] {
        &self.inertias
    }

    /// Lower position limits (n), rad or m; `-inf` when unlimited.
    #[inline]
    pub fn lower_limits(&self) -> &[f64] {
        &self.lower_limits
    }

    /// Upper position limits (n), rad or m; `+inf` when unlimited.
    #[inline]
    pub fn upper_limits(&self) -> &[f64] {
        &self.upper_limits
    }

    /// Velocity limits (n), rad/s or m/s; `+inf` when unknown.
    #[inline]
    pub fn velocity_limits(&self) -> &[f64] {
        &self.velocity_limits
    }

    /// Effort limits (n), N m or N; `+inf` when unknown.
    #[inline]
    pub fn effort_limits(&self) -> &[f64] {
        &self.effort_limits
    }

    /// Armature (n), kg m^2 or kg: the rotor inertia reflected through the gearbox,
    /// `Jm G^2`, added to `D_ii` (as Pinocchio's `model.armature`). Zero by default.
    /// See [`crate::algorithm::actuator`].
    #[inline]
    pub fn armature(&self) -> &[f64] {
        &self.armature
    }

    /// Viscous friction (n), N m s/rad or N s/m, link side (`B G^2` of a motor-side `B`):
    /// inverse dynamics adds `viscous_friction[i] * qdot[i]`. Zero by default.
    #[inline]
    pub fn viscous_friction(&self) -> &[f64] {
        &self.viscous_friction
    }

    /// Coulomb friction (n) as `[tau_plus, tau_minus]`, N m or N, link side (`|G| (Tc+, Tc-)`):
    /// inverse dynamics adds `tau_plus` when `qdot[i] > 0`, `tau_minus` (<= 0) when
    /// `qdot[i] < 0` and nothing at `qdot[i] = 0` (no stiction). Zero by default.
    #[inline]
    pub fn coulomb_friction(&self) -> &[[f64; 2]] {
        &self.coulomb_friction
    }

    /// Children of each joint (n).
    #[inline]
    pub fn children(&self) -> &[Vec<usize>] {
        &self.children
    }

    /// Whether joint `i` exists and its parent is joint `i - 1` (a chain link). The backward
    /// passes hand such a joint's contribution to its parent in registers instead of through
    /// the parent's slot in `Data`; the numbers are the same.
    #[inline]
    pub(crate) fn parent_is_previous(&self, i: usize) -> bool {
        matches!(self.parents.get(i), Some(&Some(p)) if p + 1 == i)
    }

    /// The named frames.
    #[inline]
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// Index into `frames` of the default end effector.
    #[inline]
    pub fn end_effector(&self) -> usize {
        self.end_effector
    }

    /// Gravity acceleration in world axes, m/s^2. Default `[0, 0, -9.81]`.
    #[inline]
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// Inertia of links welded to the world (world frame). Not part of the dynamics.
    #[inline]
    pub fn world_inertia(&self) -> &Inertia {
        &self.world_inertia
    }

    /// Mimic relations from a URDF (loaded as independent joints).
    #[inline]
    pub fn mimics(&self) -> &[Mimic] {
        &self.mimics
    }

    /// The DH table the model came from, if any.
    #[inline]
    pub fn dh(&self) -> Option<&dh::DhTable> {
        self.dh.as_ref()
    }

    /// What the loader accepted but found suspicious (physically inconsistent inertias, ...).
    #[inline]
    pub fn warnings(&self) -> &[ModelWarning] {
        &self.warnings
    }

    /// The typed joints (n), in configuration order: each joint's type and axis resolved once,
    /// when the model was made (see [`Joint`]).
    #[inline]
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }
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
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] unless there are `dof` values, [`Error::NonFinite`] for a non-finite
    /// one, [`Error::InvalidParameter`] for a negative one.
    ///
    /// # Example
    /// ```
    /// let mut m = denavit::models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
    /// m.set_armature(&[0.1, 0.05]).unwrap();
    /// assert!(m.set_armature(&[-1.0, 0.0]).is_err());
    /// ```
    pub fn set_armature(&mut self, armature: &[f64]) -> Result<()> {
        crate::error::check_vector("armature", armature, self.dof())?;
        for (i, &x) in armature.iter().enumerate() {
            check_actuator_value(&format!("armature of joint '{}'", self.joint_names[i]), x)?;
        }
        self.armature = armature.to_vec();
        Ok(())
    }

    /// Set the link-side viscous friction of every joint (n values, each finite and >= 0).
    ///
    /// # Errors
    /// As [`Model::set_armature`].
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
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] unless there are `dof` pairs, [`Error::InvalidParameter`] for a pair
    /// that is not finite with `tau_plus >= 0 >= tau_minus`.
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
    ///
    /// # Errors
    /// [`Error::UnknownFrame`] for a name no frame has (with the closest names).
    ///
    /// # Example
    /// ```
    /// let mut m = denavit::models::ur5().unwrap();
    /// m.set_end_effector("tool").unwrap();
    /// assert!(m.set_end_effector("no such frame").is_err());
    /// ```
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
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] (named `what`) unless `q` has `dof` entries, [`Error::NonFinite`]
    /// for a non-finite entry.
    pub fn check_q(&self, what: &str, q: &[f64]) -> Result<()> {
        crate::error::check_vector(what, q, self.dof())
    }
}
