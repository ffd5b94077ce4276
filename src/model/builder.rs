//! Assembling a [`Model`] joint by joint, with validation at the end.

use super::{Frame, FrameKind, JointType, Mimic, Model, ModelWarning, DEFAULT_GRAVITY};
use crate::error::{Error, Result};
use crate::spatial::{Inertia, SE3};
use nalgebra::Vector3;

/// Builds a [`Model`]. Joints must be added parents first (which any depth-first or
/// breadth-first walk of a tree does); `build` checks names, axes, limits and inertias.
///
/// # Example
/// ```
/// use denavit::model::{ModelBuilder, JointType};
/// use denavit::spatial::{SE3, Inertia};
/// use nalgebra::{Vector3, Matrix3};
/// let mut b = ModelBuilder::new("pendulum");
/// let j = b.add_joint("hinge", None, SE3::identity(), JointType::Revolute, Vector3::z(), None).unwrap();
/// b.add_inertia(j, Inertia::new(1.0, Vector3::new(1.0, 0.0, 0.0), Matrix3::zeros()));
/// b.add_frame("tip", Some(j), SE3::translation(1.0, 0.0, 0.0), denavit::model::FrameKind::Tool).unwrap();
/// let model = b.build().unwrap();
/// assert_eq!(model.dof(), 1);
/// ```
#[derive(Debug, Clone)]
pub struct ModelBuilder {
    model: Model,
    end_effector: Option<String>,
    /// Names of the frames added so far (duplicate checks in O(1): no quadratic path for a
    /// 100,000-link tree).
    frame_names: std::collections::HashSet<String>,
}

impl ModelBuilder {
    /// An empty model called `name`.
    pub fn new(name: &str) -> Self {
        Self {
            model: Model {
                name: name.to_string(),
                joint_names: vec![],
                joint_types: vec![],
                joint_axes: vec![],
                parents: vec![],
                joint_placements: vec![],
                inertias: vec![],
                lower_limits: vec![],
                upper_limits: vec![],
                velocity_limits: vec![],
                effort_limits: vec![],
                armature: vec![],
                viscous_friction: vec![],
                coulomb_friction: vec![],
                children: vec![],
                frames: vec![],
                end_effector: 0,
                gravity: Vector3::from(DEFAULT_GRAVITY),
                world_inertia: Inertia::zero(),
                mimics: vec![],
                dh: None,
                warnings: vec![],
                joints: vec![],
                shapes: Default::default(),
            },
            end_effector: None,
            frame_names: Default::default(),
        }
    }

    /// Add a joint; returns its index. `placement` is `parent_from_joint` at `q = 0`, `axis` is
    /// in the joint's frame (normalised here), `limits` are `(lower, upper)`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a parent index not yet added, an axis with no direction or
    /// reversed / NaN / empty limits.
    pub fn add_joint(
        &mut self,
        name: &str,
        parent: Option<usize>,
        placement: SE3,
        joint_type: JointType,
        axis: Vector3<f64>,
        limits: Option<(f64, f64)>,
    ) -> Result<usize> {
        let m = &mut self.model;
        let idx = m.joint_names.len();
        if let Some(p) = parent {
            if p >= idx {
                return Err(Error::InvalidParameter {
                    what: format!("parent of joint '{name}'"),
                    message: format!("parent index {p} is not an earlier joint (have {idx})"),
                });
            }
        }
        let norm = axis.norm();
        if !norm.is_finite() || norm < 1e-12 {
            return Err(Error::InvalidParameter {
                what: format!("axis of joint '{name}'"),
                message: format!("axis {:?} has no direction", axis.as_slice()),
            });
        }
        let (lo, hi) = limits.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
        if lo.is_nan() || hi.is_nan() || lo > hi {
            return Err(Error::InvalidParameter {
                what: format!("limits of joint '{name}'"),
                message: format!("need lower <= upper and no NaN, got lower {lo}, upper {hi}"),
            });
        }
        // (inf, inf) or (-inf, -inf): lower <= upper holds, yet no coordinate lies between
        if lo == f64::INFINITY || hi == f64::NEG_INFINITY {
            return Err(Error::InvalidParameter {
                what: format!("limits of joint '{name}'"),
                message: format!("the range [{lo}, {hi}] holds no value (use None for no limits)"),
            });
        }
        m.joint_names.push(name.to_string());
        m.joint_types.push(joint_type);
        m.joint_axes.push(axis / norm);
        m.parents.push(parent);
        m.joint_placements.push(placement);
        m.inertias.push(Inertia::zero());
        m.lower_limits.push(lo);
        m.upper_limits.push(hi);
        m.velocity_limits.push(f64::INFINITY);
        m.effort_limits.push(f64::INFINITY);
        m.armature.push(0.0);
        m.viscous_friction.push(0.0);
        m.coulomb_friction.push([0.0, 0.0]);
        m.children.push(vec![]);
        if let Some(p) = parent {
            m.children[p].push(idx);
        }
        Ok(idx)
    }

    /// Set a joint's velocity and effort limits.
    pub fn set_joint_dynamics_limits(&mut self, joint: usize, velocity: f64, effort: f64) {
        self.model.velocity_limits[joint] = velocity;
        self.model.effort_limits[joint] = effort;
    }

    /// Set a joint's actuator terms, link side: `armature` (reflected rotor inertia `Jm G^2`),
    /// `viscous` friction (`B G^2`) and Coulomb friction `[tau_plus, tau_minus]`
    /// (`|G| (Tc+, Tc-)`, `tau_plus >= 0 >= tau_minus`). See [`crate::algorithm::actuator`].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a joint index out of range, a negative or non-finite
    /// `armature` or `viscous`, or Coulomb friction that is not `tau_plus >= 0 >= tau_minus`
    /// (finite).
    pub fn set_joint_actuator(
        &mut self,
        joint: usize,
        armature: f64,
        viscous: f64,
        coulomb: [f64; 2],
    ) -> Result<()> {
        let Some(name) = self.model.joint_names.get(joint) else {
            return Err(Error::InvalidParameter {
                what: "joint index".into(),
                message: format!("no joint {joint} (have {})", self.model.joint_names.len()),
            });
        };
        super::check_actuator_value(&format!("armature of joint '{name}'"), armature)?;
        super::check_actuator_value(&format!("viscous friction of joint '{name}'"), viscous)?;
        super::check_coulomb(&format!("Coulomb friction of joint '{name}'"), coulomb)?;
        self.model.armature[joint] = armature;
        self.model.viscous_friction[joint] = viscous;
        self.model.coulomb_friction[joint] = coulomb;
        Ok(())
    }

    /// Add an inertia (expressed in the joint's frame, or world frame for `None`) to a body.
    pub fn add_inertia_to(&mut self, joint: Option<usize>, inertia: Inertia) {
        match joint {
            Some(j) => self.model.inertias[j] = self.model.inertias[j].add(&inertia),
            None => self.model.world_inertia = self.model.world_inertia.add(&inertia),
        }
    }

    /// Add an inertia (expressed in the joint's frame) to joint `joint`'s body.
    pub fn add_inertia(&mut self, joint: usize, inertia: Inertia) {
        self.add_inertia_to(Some(joint), inertia);
    }

    /// Add a named frame; `placement` is `joint_from_frame` (`world_from_frame` for `None`).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a repeated frame name (the parent and placement are checked
    /// by [`ModelBuilder::build`]).
    pub fn add_frame(
        &mut self,
        name: &str,
        parent: Option<usize>,
        placement: SE3,
        kind: FrameKind,
    ) -> Result<usize> {
        if !self.frame_names.insert(name.to_string()) {
            return Err(Error::InvalidParameter {
                what: "frame name".into(),
                message: format!("duplicate frame '{name}'"),
            });
        }
        self.model.frames.push(Frame {
            name: name.to_string(),
            parent,
            placement,
            kind,
        });
        Ok(self.model.frames.len() - 1)
    }

    /// Record a mimic relation.
    pub fn add_mimic(&mut self, mimic: Mimic) {
        self.model.mimics.push(mimic);
    }

    /// Choose the default end effector by frame name (default: the last frame added to the
    /// deepest joint, i.e. the one with the most ancestors).
    pub fn set_end_effector(&mut self, name: &str) {
        self.end_effector = Some(name.to_string());
    }

    /// Record a note about something accepted but suspicious (see [`Model::warnings`]), in
    /// words ([`ModelWarning::Note`]).
    pub fn warn(&mut self, message: String) {
        self.add_warning(ModelWarning::Note(message));
    }

    /// Record a typed warning (see [`Model::warnings`]).
    pub fn add_warning(&mut self, warning: ModelWarning) {
        self.model.warnings.push(warning);
    }

    /// Attach the DH table the model was made from.
    pub fn set_dh(&mut self, dh: super::dh::DhTable) {
        self.model.dh = Some(dh);
    }

    /// Validate and return the model.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for repeated joint names, a non-finite joint or frame placement,
    /// or an inertia that is not finite and symmetric with non-negative mass;
    /// [`Error::UnknownFrame`] for an end-effector name that is no frame.
    pub fn build(self) -> Result<Model> {
        let mut m = self.model;
        let mut seen = std::collections::HashSet::with_capacity(m.joint_names.len());
        for name in &m.joint_names {
            if !seen.insert(name.as_str()) {
                return Err(Error::InvalidParameter {
                    what: "joint name".into(),
                    message: format!("duplicate joint '{name}'"),
                });
            }
        }
        for (i, p) in m.joint_placements.iter().enumerate() {
            if p.rot.iter().chain(p.trans.iter()).any(|x| !x.is_finite()) {
                return Err(Error::InvalidParameter {
                    what: format!("placement of joint '{}'", m.joint_names[i]),
                    message: "not finite".into(),
                });
            }
        }
        // Single links may carry placeholder inertias, but what the dynamics sees must be
        // physical: a body whose merged rotational inertia is not PSD can have negative kinetic
        // energy (none of the 69 example-robot-data URDFs has one).
        for (i, inertia) in m.inertias.iter().enumerate() {
            let ic = inertia.inertia_com;
            let scale = ic.amax();
            if scale > 0.0 {
                let eig = ((ic + ic.transpose()) * 0.5).symmetric_eigenvalues();
                if eig.iter().any(|&e| e < -1e-9 * scale) {
                    return Err(Error::InvalidParameter {
                        what: format!("inertia of the body moved by joint '{}'", m.joint_names[i]),
                        message: format!(
                            "its rotational inertia (welded links merged) is not positive semi-definite (eigenvalues {:?}), so its kinetic energy could be negative",
                            eig.as_slice()
                        ),
                    });
                }
            }
        }
        for f in &m.frames {
            if f.placement
                .rot
                .iter()
                .chain(f.placement.trans.iter())
                .any(|x| !x.is_finite())
            {
                return Err(Error::InvalidParameter {
                    what: format!("placement of frame '{}'", f.name),
                    message: "not finite".into(),
                });
            }
        }
        if m.frames.is_empty() {
            m.frames.push(Frame {
                name: "base".into(),
                parent: None,
                placement: SE3::identity(),
                kind: FrameKind::Base,
            });
        }
        m.end_effector = match &self.end_effector {
            Some(n) => m.frame_index(n)?,
            None => {
                // The frame carried by the deepest joint (most ancestors), the last such frame
                // on ties: for a URDF arm that is its tool frame, never a world-fixed link.
                let mut depth = vec![0usize; m.dof()];
                for i in 0..m.dof() {
                    depth[i] = m.parents[i].map_or(1, |p| depth[p] + 1);
                }
                let d = |f: &Frame| f.parent.map_or(0, |j| depth[j]);
                (0..m.frames.len())
                    .max_by_key(|&k| (d(&m.frames[k]), k))
                    .unwrap_or(0)
            }
        };
        m.sealed()
    }
}
