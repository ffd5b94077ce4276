//! Denavit-Hartenberg tables, standard and modified (Craig), in code or read from TOML / JSON.
//!
//! * **Standard** (the course notes, Spong): `A_i = Rot_z(theta_i) Trans_z(d_i) Trans_x(a_i) Rot_x(alpha_i)`;
//!   joint `i` moves about / along `z_{i-1}`.
//! * **Modified** (Craig): `A_i = Rot_x(alpha_{i-1}) Trans_x(a_{i-1}) Rot_z(theta_i) Trans_z(d_i)`,
//!   with `alpha_{i-1}` and `a_{i-1}` stored on link `i`; joint `i` moves about / along `z_i`.
//!
//! The joint value is added to `theta` (revolute) or to `d` (prismatic); the other entry is a
//! constant. `T_0^n = base * A_1 * ... * A_n`, and the tool frame is `T_0^n * tool`.
//! Frames are named `base`, `link1` ... `linkN`, `tool`; the default end effector is `tool`.
//! Link inertias are given in link frame `i` (DH frame `i`). They must be finite and symmetric with
//! non-negative mass; physically impossible ones (for example the published Puma 560 link 1,
//! a rotor inertia without mass) are accepted and listed in [`Model::warnings`].
//!
//! In the tree, DH joint `i` sits at frame `i-1` (standard) or at `frame_{i-1} * Rx(alpha) Tx(a)`
//! (modified), and link frame `i` is a fixed frame on joint `i`'s body, so the DH chain uses the
//! same algorithms as any URDF tree.
//!
//! # File format
//! A table file is TOML or JSON with these keys (TOML shown; JSON uses the same names):
//! ```toml
//! name = "my_arm"            # optional
//! convention = "standard"    # or "modified"; default "standard"
//! angle_unit = "deg"         # REQUIRED: "deg" or "rad"; applies to alpha, theta, angle limits, base/tool rpy
//! end_effector = "tool"      # optional
//! [base]                     # optional, also [tool]: xyz in m, rpy (URDF order) in angle_unit
//! xyz = [0.0, 0.0, 0.0]
//! rpy = [0.0, 0.0, 0.0]
//! [[link]]
//! a = 0.0                    # m
//! alpha = 90.0               # angle_unit
//! d = 0.5                    # m
//! theta = 0.0                # angle_unit
//! joint = "revolute"         # or "prismatic"
//! name = "shoulder"          # optional, default "joint<i>"
//! limits = [-170.0, 170.0]   # optional; angle_unit for revolute, m for prismatic
//! velocity_limit = 3.0       # optional, rad/s or m/s
//! effort_limit = 100.0       # optional, N m or N
//! mass = 1.0                 # optional, kg
//! com = [0.0, 0.0, 0.1]      # optional, in link frame i, m
//! inertia = [0.1, 0.1, 0.1, 0.0, 0.0, 0.0]  # optional [ixx, iyy, izz, ixy, ixz, iyz] about the com, link-frame axes
//! motor_inertia = 200e-6     # optional, motor side (the Robotics Toolbox's Jm), kg m^2
//! gear_ratio = -62.6111      # optional, default 1 (the Toolbox's G)
//! viscous_friction = 1.48e-3 # optional, motor side (the Toolbox's B), N m s/rad
//! coulomb_friction = [0.395, -0.435]  # optional, motor side [Tc+, Tc-] N m, or one number c = [c, -c]
//! ```
//! Unknown keys are an error, so that a misspelt key is never silently ignored.

use super::{FrameKind, JointType, Model, ModelBuilder};
use crate::error::{Error, Result};
use crate::spatial::{Inertia, SE3};
use nalgebra::{Matrix3, Vector3};
use serde::Deserialize;

/// Largest magnitude accepted for DH lengths (m), angles (rad), masses (kg) and inertias
/// (kg m^2): larger finite numbers are surely an error and overflow in the algorithms.
pub const MAX_MAGNITUDE: f64 = 1e9;

/// Which DH convention a table uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum DhConvention {
    /// `A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha)` (the notes, Spong).
    #[default]
    Standard,
    /// `A_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta) Tz(d)` (Craig).
    Modified,
}

impl DhConvention {
    /// `"standard"` or `"modified"`.
    pub fn as_str(&self) -> &'static str {
        match self {
            DhConvention::Standard => "standard",
            DhConvention::Modified => "modified",
        }
    }

    /// Parse `"standard"` / `"modified"` (also `"craig"`, `"mdh"`, `"sdh"`).
    ///
    /// # Errors
    /// [`Error::DhTable`] for any other name.
    ///
    /// # Example
    /// ```
    /// use denavit::DhConvention;
    /// assert_eq!(DhConvention::parse("Craig").unwrap(), DhConvention::Modified);
    /// assert!(DhConvention::parse("euler").is_err());
    /// ```
    pub fn parse(s: &str) -> Result<Self> {
        match s.to_ascii_lowercase().as_str() {
            "standard" | "sdh" | "classic" | "dh" => Ok(Self::Standard),
            "modified" | "mdh" | "craig" => Ok(Self::Modified),
            _ => Err(Error::DhTable {
                message: format!("unknown convention '{s}' (use 'standard' or 'modified')"),
            }),
        }
    }
}

/// One row of a DH table, with the link's joint type, limits and inertia.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DhLink {
    /// Link length `a` (m). In the modified convention: `a_{i-1}`.
    pub a: f64,
    /// Link twist `alpha` (rad). In the modified convention: `alpha_{i-1}`.
    pub alpha: f64,
    /// Link offset `d` (m); the constant offset of a prismatic joint.
    pub d: f64,
    /// Joint angle `theta` (rad); the constant offset of a revolute joint.
    pub theta: f64,
    /// Revolute (q adds to theta) or prismatic (q adds to d).
    pub joint: JointType,
    /// Joint name; `None` gives `joint<i>` (1-based).
    pub name: Option<String>,
    /// Position limits `(lower, upper)`, rad or m.
    pub limits: Option<(f64, f64)>,
    /// Velocity limit, rad/s or m/s.
    pub velocity_limit: Option<f64>,
    /// Effort limit, N m or N.
    pub effort_limit: Option<f64>,
    /// Link mass, kg.
    pub mass: f64,
    /// Centre of mass in link frame `i`, m.
    pub com: Vector3<f64>,
    /// Inertia about the centre of mass, link-frame axes, kg m^2.
    pub inertia: Matrix3<f64>,
    /// Motor (rotor) inertia `Jm`, motor side, kg m^2 (the Robotics Toolbox's `Jm`). The joint
    /// gets armature `Jm G^2`.
    pub motor_inertia: f64,
    /// Gear ratio `G` (motor turns per joint turn, may be negative; the Toolbox's `G`).
    /// Default 1.
    pub gear_ratio: f64,
    /// Viscous friction `B`, motor side, N m s/rad (the Toolbox's `B`). The joint gets `B G^2`.
    pub viscous_friction: f64,
    /// Coulomb friction `[Tc+, Tc-]`, motor side, N m: the friction torque for positive and for
    /// negative joint velocity, `Tc+ >= 0 >= Tc-` (the Toolbox's `Tc`). The joint gets
    /// `|G| [Tc+, Tc-]`.
    pub coulomb_friction: [f64; 2],
}

impl DhLink {
    /// A massless revolute link.
    pub fn revolute(a: f64, alpha: f64, d: f64, theta: f64) -> Self {
        Self {
            a,
            alpha,
            d,
            theta,
            joint: JointType::Revolute,
            name: None,
            limits: None,
            velocity_limit: None,
            effort_limit: None,
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
            motor_inertia: 0.0,
            gear_ratio: 1.0,
            viscous_friction: 0.0,
            coulomb_friction: [0.0, 0.0],
        }
    }

    /// A massless prismatic link.
    pub fn prismatic(a: f64, alpha: f64, d: f64, theta: f64) -> Self {
        Self {
            joint: JointType::Prismatic,
            ..Self::revolute(a, alpha, d, theta)
        }
    }

    /// With position limits.
    pub fn with_limits(mut self, lower: f64, upper: f64) -> Self {
        self.limits = Some((lower, upper));
        self
    }

    /// With mass, centre of mass (link frame) and inertia about the centre of mass.
    pub fn with_inertia(mut self, mass: f64, com: [f64; 3], inertia: Matrix3<f64>) -> Self {
        self.mass = mass;
        self.com = Vector3::from(com);
        self.inertia = inertia;
        self
    }

    /// With a motor, motor side as in the Robotics Toolbox: rotor inertia `jm`, gear ratio `g`,
    /// viscous friction `b` and Coulomb friction `tc = [Tc+, Tc-]`.
    pub fn with_motor(mut self, jm: f64, g: f64, b: f64, tc: [f64; 2]) -> Self {
        self.motor_inertia = jm;
        self.gear_ratio = g;
        self.viscous_friction = b;
        self.coulomb_friction = tc;
        self
    }

    /// The link-side actuator terms `(armature, viscous, [coulomb+, coulomb-])` =
    /// `(Jm G^2, B G^2, |G| [Tc+, Tc-])` (the Toolbox's `Link.friction` and its `rne`).
    pub fn link_side_actuator(&self) -> (f64, f64, [f64; 2]) {
        let g = self.gear_ratio;
        let [tp, tm] = self.coulomb_friction;
        (
            self.motor_inertia * g * g,
            self.viscous_friction * g * g,
            [g.abs() * tp, g.abs() * tm],
        )
    }

    /// With a joint name.
    pub fn with_name(mut self, name: &str) -> Self {
        self.name = Some(name.to_string());
        self
    }

    /// `A_i(q)` in the given convention.
    pub fn transform(&self, convention: DhConvention, q: f64) -> SE3 {
        let (theta, d) = match self.joint {
            JointType::Revolute => (self.theta + q, self.d),
            JointType::Prismatic => (self.theta, self.d + q),
        };
        match convention {
            DhConvention::Standard => {
                SE3::rot_z(theta)
                    * SE3::translation(0.0, 0.0, d)
                    * SE3::translation(self.a, 0.0, 0.0)
                    * SE3::rot_x(self.alpha)
            }
            DhConvention::Modified => {
                SE3::rot_x(self.alpha)
                    * SE3::translation(self.a, 0.0, 0.0)
                    * SE3::rot_z(theta)
                    * SE3::translation(0.0, 0.0, d)
            }
        }
    }
}

/// A DH table: convention, rows, base and tool transforms.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DhTable {
    /// Standard or modified.
    pub convention: DhConvention,
    /// The rows, link 1 first.
    pub links: Vec<DhLink>,
    /// `world_from_frame0`.
    pub base: SE3,
    /// `linkN_from_tool`.
    pub tool: SE3,
}

impl DhTable {
    /// A table with identity base and tool.
    pub fn new(convention: DhConvention, links: Vec<DhLink>) -> Self {
        Self {
            convention,
            links,
            base: SE3::identity(),
            tool: SE3::identity(),
        }
    }

    /// `A_i(q_i)` for every row.
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] when `q` does not have one entry per row, [`Error::NonFinite`] for a
    /// non-finite entry.
    ///
    /// # Example
    /// ```
    /// use denavit::{DhConvention, DhLink, DhTable};
    /// let t = DhTable::new(DhConvention::Standard, vec![DhLink::revolute(1.0, 0.0, 0.0, 0.0)]);
    /// let a = t.a_matrices(&[std::f64::consts::FRAC_PI_2]).unwrap();
    /// // a unit link turned by 90 degrees ends on the y axis
    /// assert!((a[0].trans - nalgebra::Vector3::new(0.0, 1.0, 0.0)).norm() < 1e-12);
    /// ```
    pub fn a_matrices(&self, q: &[f64]) -> Result<Vec<SE3>> {
        crate::error::check_vector("q", q, self.links.len())?;
        Ok(self
            .links
            .iter()
            .zip(q)
            .map(|(l, &qi)| l.transform(self.convention, qi))
            .collect())
    }

    /// Build the model (frames `base`, `link1`..`linkN`, `tool`). Refused with
    /// [`Error::DhTable`]: no links, non-finite or huge (beyond [`MAX_MAGNITUDE`]) parameters,
    /// NaN or non-positive velocity/effort limits, a non-finite base or tool; refused with
    /// [`Error::InvalidParameter`]: NaN or reversed position limits, negative mass, a non-PSD
    /// inertia.
    ///
    /// # Errors
    /// As above: [`Error::DhTable`] or [`Error::InvalidParameter`], naming the link and the value.
    ///
    /// # Example
    /// The planar 2R arm as a standard DH table:
    /// ```
    /// use denavit::{DhConvention, DhLink, DhTable};
    /// let table = DhTable::new(DhConvention::Standard, vec![DhLink::revolute(1.0, 0.0, 0.0, 0.0), DhLink::revolute(1.0, 0.0, 0.0, 0.0)]);
    /// let model = table.to_model("two_link").unwrap();
    /// assert_eq!(model.dof(), 2);
    /// let mut data = denavit::Data::new(&model);
    /// denavit::algorithm::forward_kinematics(&model, &mut data, &[0.0, 0.0]).unwrap();
    /// let tool = denavit::algorithm::frame_placement(&model, &data, model.frame_index("tool").unwrap());
    /// assert!((tool.trans.x - 2.0).abs() < 1e-12);
    /// ```
    pub fn to_model(&self, name: &str) -> Result<Model> {
        if self.links.is_empty() {
            return Err(Error::DhTable {
                message: "the table has no links".into(),
            });
        }
        for (what, t) in [("base", &self.base), ("tool", &self.tool)] {
            if let Some(x) = t
                .rot
                .iter()
                .chain(t.trans.iter())
                .find(|x| !x.is_finite() || x.abs() > MAX_MAGNITUDE)
            {
                return Err(Error::DhTable {
                    message: format!("the {what} transform has a non-finite or huge entry ({x})"),
                });
            }
        }
        let mut b = ModelBuilder::new(name);
        b.add_frame("base", None, self.base, FrameKind::Base)?;
        // `prev` is the link frame i-1 relative to the previous joint's frame (or world).
        let mut prev = self.base;
        let mut parent = None;
        for (k, l) in self.links.iter().enumerate() {
            let i = k + 1;
            for (what, v) in [
                ("a", l.a),
                ("alpha", l.alpha),
                ("d", l.d),
                ("theta", l.theta),
            ] {
                if !v.is_finite() {
                    return Err(Error::DhTable {
                        message: format!("link {i}: {what} = {v} is not finite"),
                    });
                }
                if v.abs() > MAX_MAGNITUDE {
                    return Err(Error::DhTable {
                        message: format!(
                            "link {i}: {what} = {v:e} is huge (the limit is {MAX_MAGNITUDE:e})"
                        ),
                    });
                }
            }
            let physical = std::iter::once(l.mass)
                .chain(l.com.iter().copied())
                .chain(l.inertia.iter().copied());
            if let Some(x) = physical
                .clone()
                .find(|x| x.is_finite() && x.abs() > MAX_MAGNITUDE)
            {
                return Err(Error::DhTable {
                    message: format!("link {i}: mass/com/inertia entry {x:e} is huge (the limit is {MAX_MAGNITUDE:e})"),
                });
            }
            for (what, v) in [
                ("velocity_limit", l.velocity_limit),
                ("effort_limit", l.effort_limit),
            ] {
                match v {
                    Some(v) if v.is_nan() || v <= 0.0 => {
                        return Err(Error::DhTable {
                            message: format!("link {i}: {what} = {v} must be positive"),
                        })
                    }
                    _ => {}
                }
            }
            let (pre, post) = match self.convention {
                DhConvention::Standard => (
                    SE3::identity(),
                    SE3::rot_z(l.theta)
                        * SE3::translation(0.0, 0.0, l.d)
                        * SE3::translation(l.a, 0.0, 0.0)
                        * SE3::rot_x(l.alpha),
                ),
                DhConvention::Modified => (
                    SE3::rot_x(l.alpha) * SE3::translation(l.a, 0.0, 0.0),
                    SE3::rot_z(l.theta) * SE3::translation(0.0, 0.0, l.d),
                ),
            };
            let jname = l.name.clone().unwrap_or_else(|| format!("joint{i}"));
            let j = b.add_joint(&jname, parent, prev * pre, l.joint, Vector3::z(), l.limits)?;
            b.set_joint_dynamics_limits(
                j,
                l.velocity_limit.unwrap_or(f64::INFINITY),
                l.effort_limit.unwrap_or(f64::INFINITY),
            );
            let motor = [
                l.motor_inertia,
                l.gear_ratio,
                l.viscous_friction,
                l.coulomb_friction[0],
                l.coulomb_friction[1],
            ];
            if let Some(x) = motor
                .iter()
                .find(|x| !x.is_finite() || x.abs() > MAX_MAGNITUDE)
            {
                return Err(Error::DhTable {
                    message: format!(
                        "link {i}: motor parameter {x:e} (Jm, G, B or Tc) is not finite or huge"
                    ),
                });
            }
            let (armature, viscous, coulomb) = l.link_side_actuator();
            b.set_joint_actuator(j, armature, viscous, coulomb)
                .map_err(|e| Error::DhTable {
                    message: format!(
                        "link {i}: {e} (motor side: Jm >= 0, B >= 0, Tc = [Tc+ >= 0, Tc- <= 0])"
                    ),
                })?;
            let inertia = Inertia::try_new(l.mass, l.com, l.inertia, &format!("link {i}"))?;
            for issue in inertia.physical_issues() {
                b.add_warning(super::ModelWarning::InconsistentInertia {
                    body: format!("link {i} inertia"),
                    issue,
                });
            }
            b.add_inertia(j, post.act_inertia(&inertia));
            b.add_frame(&format!("link{i}"), Some(j), post, FrameKind::Link)?;
            prev = post;
            parent = Some(j);
        }
        b.add_frame("tool", parent, prev * self.tool, FrameKind::Tool)?;
        b.set_end_effector("tool");
        b.set_dh(self.clone());
        b.build()
    }

    /// Parse a table from TOML text (see the module docs for the format).
    ///
    /// # Errors
    /// [`Error::DhTable`] for TOML that does not parse, an unknown or missing key (`angle_unit` is
    /// required), or a bad value.
    ///
    /// # Example
    /// ```
    /// use denavit::DhTable;
    /// let text = r#"
    /// angle_unit = "deg"
    /// [[link]]
    /// a = 0.5
    /// alpha = 0.0
    /// d = 0.0
    /// theta = 0.0
    /// joint = "revolute"
    /// "#;
    /// let (table, _meta) = DhTable::from_toml_str(text).unwrap();
    /// let model = table.to_model("one_link").unwrap();
    /// assert_eq!(model.dof(), 1);
    /// assert!(DhTable::from_toml_str("[[link]]\na = 0.5").is_err()); // angle_unit missing
    /// ```
    pub fn from_toml_str(s: &str) -> Result<(Self, FileMeta)> {
        let f: DhFile = toml::from_str(s).map_err(|e| Error::DhTable {
            message: format!("TOML: {e}"),
        })?;
        f.into_table()
    }

    /// Parse a table from JSON text (see the module docs for the format).
    ///
    /// # Errors
    /// As [`DhTable::from_toml_str`], for JSON.
    pub fn from_json_str(s: &str) -> Result<(Self, FileMeta)> {
        let f: DhFile = serde_json::from_str(s).map_err(|e| Error::DhTable {
            message: format!("JSON: {e}"),
        })?;
        f.into_table()
    }

    /// Read a table file; `.json` is parsed as JSON, anything else as TOML.
    ///
    /// # Errors
    /// [`Error::Io`] when the file cannot be read, then as [`DhTable::from_toml_str`].
    pub fn from_file(path: &std::path::Path) -> Result<(Self, FileMeta)> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        if path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"))
        {
            Self::from_json_str(&text)
        } else {
            Self::from_toml_str(&text)
        }
    }
}

/// The parts of a table file that are not the table itself.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FileMeta {
    /// The robot's name, if given.
    pub name: Option<String>,
    /// The end-effector frame, if given.
    pub end_effector: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DhFile {
    name: Option<String>,
    convention: Option<String>,
    angle_unit: Option<String>,
    end_effector: Option<String>,
    base: Option<PoseFile>,
    tool: Option<PoseFile>,
    link: Option<Vec<LinkFile>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PoseFile {
    xyz: Option<[f64; 3]>,
    rpy: Option<[f64; 3]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LinkFile {
    a: f64,
    alpha: f64,
    d: f64,
    theta: f64,
    joint: Option<String>,
    name: Option<String>,
    limits: Option<[f64; 2]>,
    velocity_limit: Option<f64>,
    effort_limit: Option<f64>,
    mass: Option<f64>,
    com: Option<[f64; 3]>,
    inertia: Option<Vec<f64>>,
    motor_inertia: Option<f64>,
    gear_ratio: Option<f64>,
    viscous_friction: Option<f64>,
    coulomb_friction: Option<OneOrTwo>,
}

/// A Coulomb friction entry: `c` (symmetric, `[c, -c]`) or `[Tc+, Tc-]`.
#[derive(Deserialize)]
#[serde(untagged)]
enum OneOrTwo {
    One(f64),
    Two([f64; 2]),
}

impl DhFile {
    fn into_table(self) -> Result<(DhTable, FileMeta)> {
        let err = |m: String| Err(Error::DhTable { message: m });
        let unit = match self.angle_unit.as_deref() {
            Some("deg") | Some("degree") | Some("degrees") => std::f64::consts::PI / 180.0,
            Some("rad") | Some("radian") | Some("radians") => 1.0,
            Some(u) => return err(format!("angle_unit '{u}' is not 'deg' or 'rad'")),
            None => {
                return err(
                    "angle_unit is required ('deg' or 'rad') so that angles are never misread"
                        .into(),
                )
            }
        };
        let convention = DhConvention::parse(self.convention.as_deref().unwrap_or("standard"))?;
        let pose = |p: Option<PoseFile>| -> SE3 {
            match p {
                None => SE3::identity(),
                Some(p) => {
                    let r = p.rpy.unwrap_or([0.0; 3]);
                    SE3::from_rpy_xyz(
                        [r[0] * unit, r[1] * unit, r[2] * unit],
                        p.xyz.unwrap_or([0.0; 3]),
                    )
                }
            }
        };
        let links = match self.link {
            Some(l) if !l.is_empty() => l,
            _ => return err("no [[link]] rows".into()),
        };
        let mut rows = Vec::with_capacity(links.len());
        for (k, l) in links.into_iter().enumerate() {
            let i = k + 1;
            let joint = match l.joint.as_deref().unwrap_or("revolute") {
                "revolute" | "r" | "R" => JointType::Revolute,
                "prismatic" | "p" | "P" => JointType::Prismatic,
                j => {
                    return err(format!(
                        "link {i}: joint '{j}' is not 'revolute' or 'prismatic'"
                    ))
                }
            };
            let lscale = if joint == JointType::Revolute {
                unit
            } else {
                1.0
            };
            let inertia = match l.inertia.as_deref() {
                None => Matrix3::zeros(),
                Some([ixx, iyy, izz, ixy, ixz, iyz]) => Matrix3::new(*ixx, *ixy, *ixz, *ixy, *iyy, *iyz, *ixz, *iyz, *izz),
                Some(v) if v.len() == 9 => Matrix3::from_row_slice(v),
                Some(v) => return err(format!("link {i}: inertia needs 6 ([ixx, iyy, izz, ixy, ixz, iyz]) or 9 numbers, got {}", v.len())),
            };
            rows.push(DhLink {
                a: l.a,
                alpha: l.alpha * unit,
                d: l.d,
                theta: l.theta * unit,
                joint,
                name: l.name,
                limits: l.limits.map(|[lo, hi]| (lo * lscale, hi * lscale)),
                velocity_limit: l.velocity_limit,
                effort_limit: l.effort_limit,
                mass: l.mass.unwrap_or(0.0),
                com: Vector3::from(l.com.unwrap_or([0.0; 3])),
                inertia,
                motor_inertia: l.motor_inertia.unwrap_or(0.0),
                gear_ratio: l.gear_ratio.unwrap_or(1.0),
                viscous_friction: l.viscous_friction.unwrap_or(0.0),
                coulomb_friction: match l.coulomb_friction {
                    None => [0.0, 0.0],
                    Some(OneOrTwo::One(c)) => [c, -c],
                    Some(OneOrTwo::Two(c)) => c,
                },
            });
        }
        let table = DhTable {
            convention,
            links: rows,
            base: pose(self.base),
            tool: pose(self.tool),
        };
        Ok((
            table,
            FileMeta {
                name: self.name,
                end_effector: self.end_effector,
            },
        ))
    }
}
