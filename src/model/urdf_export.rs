//! Writing any [`Model`] (from a DH table, a URDF or the builder) as URDF text.
//!
//! The URDF tree mirrors the model's:
//!
//! * a **root link** at the world origin (the model's world-fixed `Base` frame at identity, or a
//!   link named `world`), carrying the inertia of the links welded to the world;
//! * one **body link per joint**, whose frame is the joint frame: the URDF joint's `<origin>` is
//!   `joint_placements[i]` (parent joint frame to joint frame at `q = 0`) and its `<axis>` is
//!   `joint_axes[i]`, so the body's inertia is written exactly as the model stores it (centre
//!   of mass and rotational inertia about it, in the joint frame's axes);
//! * one **massless link per other frame** (DH `link_i`, `tool`, URDF links that were welded),
//!   attached by a `fixed` joint to the body link that carries it.
//!
//! A body link takes the name of a frame already sitting at its joint frame (every moving URDF
//! link does, and DH frames with zero `a`, `alpha`, `d`, `theta`), so URDF -> denavit -> URDF
//! keeps link names. Otherwise it is called `<joint>_body`. Fixed joints are called
//! `<frame>_fixed`. Any generated name that collides gets a numeric suffix.
//!
//! Revolute joints without limits become `continuous`; infinite velocity and effort limits are
//! written as `0` (URDF requires the attributes; denavit reads `0` back as "unknown"). A one-sided
//! position limit writes the infinite side as `±1.7976931348623157e308`. Numbers are written with
//! the shortest text that reads back to the same `f64`, and rotations as roll-pitch-yaw computed so
//! that `Rz(yaw) Ry(pitch) Rx(roll)` reproduces the matrix to rounding even at pitch = ±90 deg, so
//! reading the URDF back gives the same kinematics and dynamics to ~1e-15.
//!
//! A joint's viscous and symmetric Coulomb friction become `<dynamics damping friction>` (read
//! back with `UrdfOptions::friction`); armature and asymmetric Coulomb friction have no URDF
//! element and are recorded in a comment on the joint.
//!
//! Joints are written depth first with each body's children in joint order, so reading the file
//! back gives the same joint (coordinate) order; the end-effector frame is written last, so
//! denavit's URDF reader picks it as the default end effector again. Gravity and DH parameters
//! have no place in URDF; they are recorded in comments.
//!
//! Not checked here: whether a body's inertia is physically consistent. DH models may carry
//! rotor inertia without mass or break the triangle inequality (the published Puma 560 does);
//! such links are written as they are with a comment. denavit's URDF reader (by default) and
//! Pinocchio read them; strict readers (`UrdfOptions::strict_inertia`, MuJoCo) refuse them.
//! MuJoCo also wants strictly positive principal moments, so it refuses ideal thin rods
//! (`planar_2r`'s links have no axial moment). Tested: Pinocchio and MuJoCo read the exported
//! built-in robots with the same frames, mass matrix and gravity torques to 1e-12.

use super::{JointType, Model};
use crate::error::{Error, Result};
use crate::spatial::{Inertia, SE3};
use nalgebra::Matrix3;
use std::collections::HashSet;
use std::fmt::Write;

/// Roll, pitch, yaw (URDF convention, `R = Rz(yaw) Ry(pitch) Rx(roll)`) of a rotation matrix.
///
/// Robust near gimbal lock: yaw is taken from the first column, then roll and pitch from
/// `Rz(-yaw) R = Ry(pitch) Rx(roll)`, whose middle row `[0, cos roll, -sin roll]` is well
/// conditioned for every pitch. At pitch = ±90 deg exactly, yaw is set to 0 and roll carries the
/// whole rotation about the (then shared) axis.
///
/// # Example
/// ```
/// use denavit::model::urdf_export::rpy_from_matrix;
/// use denavit::SE3;
/// let r = SE3::from_rpy_xyz([0.3, std::f64::consts::FRAC_PI_2, -1.1], [0.0; 3]).rot;
/// let [roll, pitch, yaw] = rpy_from_matrix(&r);
/// let back = SE3::from_rpy_xyz([roll, pitch, yaw], [0.0; 3]).rot;
/// assert!((back - r).amax() < 1e-15);
/// ```
pub fn rpy_from_matrix(r: &Matrix3<f64>) -> [f64; 3] {
    let h = r[(0, 0)].hypot(r[(1, 0)]);
    let yaw = if h > 1e-300 {
        r[(1, 0)].atan2(r[(0, 0)])
    } else {
        0.0
    };
    let m = SE3::rot_z(-yaw).rot * r;
    let roll = (-m[(1, 2)]).atan2(m[(1, 1)]);
    let pitch = (-m[(2, 0)]).atan2(m[(0, 0)]);
    [clean(roll), clean(pitch), clean(yaw)]
}

/// `-0.0` and denormal noise to `0.0`, so files do not show `-0`.
fn clean(x: f64) -> f64 {
    if x == 0.0 {
        0.0
    } else {
        x
    }
}

/// The shortest decimal text that reads back to the same `f64`.
fn num(x: f64) -> String {
    let x = clean(x);
    if x == 0.0 {
        "0".into()
    } else if x.is_infinite() {
        // URDF has no infinity; the largest finite double stands for it.
        if x > 0.0 {
            format!("{:?}", f64::MAX)
        } else {
            format!("{:?}", -f64::MAX)
        }
    } else {
        let s = format!("{x:?}");
        match s.strip_suffix(".0") {
            Some(int) => int.to_string(),
            None => s,
        }
    }
}

/// Entries below `1e-15` of the largest are rounding noise (`cos(pi/2)` products) and written
/// as 0, far below the 1e-12 the round trip promises.
fn denoise<const N: usize>(v: [f64; N]) -> [f64; N] {
    let big = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    v.map(|x| if x.abs() <= 1e-15 * big { 0.0 } else { x })
}

/// `s` as the text of a double-quoted XML attribute value: markup characters as entities, and
/// tab, newline and carriage return as character references (a parser would turn the raw
/// characters into spaces: attribute-value normalisation), so the value reads back exactly.
fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            '\t' => o.push_str("&#9;"),
            '\n' => o.push_str("&#10;"),
            '\r' => o.push_str("&#13;"),
            c => o.push(c),
        }
    }
    o
}

/// A name in the header comment, where nothing is interpreted: every `-` is written as `&#45;`
/// (so no `--` and no `-->` can come from a name), and characters XML cannot hold are written
/// as `\u{..}`. The comment is for people; the names that count are the attribute values.
fn comment(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '-' => o.push_str("&#45;"),
            c if c.is_control() => o.push_str(&format!("\\u{{{:x}}}", c as u32)),
            c => o.push(c),
        }
    }
    o
}

/// denavit's own words in a comment (no user text: numbers and fixed phrases), kept readable;
/// any `--` is still broken up, repeatedly, so the comment cannot end early.
fn own_comment(s: &str) -> String {
    let mut o = s.to_string();
    while o.contains("--") {
        o = o.replace("--", "- -");
    }
    o
}

/// Refuse a name XML 1.0 cannot represent at all (control characters other than tab, newline,
/// carriage return, and the non-characters U+FFFE, U+FFFF; not even as character references), or that a URDF reader cannot accept
/// (empty link or joint names).
fn check_name(what: &str, s: &str, may_be_empty: bool) -> Result<()> {
    if s.is_empty() && !may_be_empty {
        return Err(Error::InvalidParameter {
            what: what.into(),
            message:
                "an empty name cannot be written to URDF (links and joints are referred to by name)"
                    .into(),
        });
    }
    if let Some(c) = s.chars().find(|&c| {
        (c.is_control() && !matches!(c, '\t' | '\n' | '\r')) || matches!(c, '\u{FFFE}' | '\u{FFFF}')
    }) {
        return Err(Error::InvalidParameter {
            what: what.into(),
            message: format!(
                "'{}' contains the {} U+{:04X}, which XML cannot represent",
                s.escape_debug(),
                if c.is_control() {
                    "control character"
                } else {
                    "non-character"
                },
                c as u32
            ),
        });
    }
    Ok(())
}

fn origin(t: &SE3) -> String {
    let [r, p, y] = rpy_from_matrix(&t.rot);
    let x = denoise([t.trans.x, t.trans.y, t.trans.z]);
    format!(
        "<origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/>",
        num(x[0]),
        num(x[1]),
        num(x[2]),
        num(r),
        num(p),
        num(y)
    )
}

/// A `<link>` element with its `<inertial>` (none for a massless link).
fn write_link(out: &mut String, name: &str, i: &Inertia) {
    if i.mass == 0.0 && i.inertia_com.amax() == 0.0 {
        let _ = writeln!(out, "  <link name=\"{}\"/>", esc(name));
        return;
    }
    let _ = writeln!(out, "  <link name=\"{}\">", esc(name));
    for why in i.physical_issues() {
        let _ = writeln!(
            out,
            "    <!-- not physically consistent: {}; strict readers refuse it -->",
            own_comment(&why)
        );
    }
    let m = &i.inertia_com;
    let c = denoise([i.com.x, i.com.y, i.com.z]);
    let t = denoise([
        m[(0, 0)],
        m[(0, 1)],
        m[(0, 2)],
        m[(1, 1)],
        m[(1, 2)],
        m[(2, 2)],
    ]);
    let _ = writeln!(out, "    <inertial>");
    let _ = writeln!(
        out,
        "      <origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/>",
        num(c[0]),
        num(c[1]),
        num(c[2])
    );
    let _ = writeln!(out, "      <mass value=\"{}\"/>", num(i.mass));
    let _ = writeln!(
        out,
        "      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>",
        num(t[0]),
        num(t[1]),
        num(t[2]),
        num(t[3]),
        num(t[4]),
        num(t[5])
    );
    let _ = writeln!(out, "    </inertial>");
    let _ = writeln!(out, "  </link>");
}

/// Picks names that are not taken yet.
struct Names(HashSet<String>);

impl Names {
    fn fresh(&mut self, want: &str) -> String {
        let mut name = want.to_string();
        let mut k = 2;
        while self.0.contains(&name) {
            name = format!("{want}_{k}");
            k += 1;
        }
        self.0.insert(name.clone());
        name
    }
}

/// A child of a URDF link in the tree being written.
#[derive(Clone, Copy)]
enum Child {
    /// Frame index, attached by a fixed joint.
    Frame(usize),
    /// Joint index.
    Joint(usize),
}

impl Model {
    /// The model as URDF text. See [`crate::model::urdf_export`] for the layout.
    ///
    /// # Errors
    /// As [`to_string`].
    ///
    /// # Example
    /// ```
    /// let ur5 = denavit::models::ur5().unwrap();
    /// let xml = ur5.to_urdf().unwrap();
    /// let back = denavit::model::urdf::from_str(&xml).unwrap();
    /// assert_eq!(back.joint_names(), ur5.joint_names());
    /// assert_eq!(back.frames()[back.end_effector()].name, "tool");
    /// ```
    pub fn to_urdf(&self) -> Result<String> {
        to_string(self)
    }
}

/// Write `model` as URDF text (the same as [`Model::to_urdf`]).
///
/// # Errors
/// [`Error::InvalidParameter`] for what URDF cannot hold: an empty link or joint name, a name with
/// a character XML cannot represent, a locked joint (lower = upper = 0, which URDF readers take as
/// no limits).
pub fn to_string(model: &Model) -> Result<String> {
    let n = model.dof();
    check_name("robot name", &model.name, true)?;
    for (j, name) in model.joint_names.iter().enumerate() {
        check_name("joint name", name, false)?;
        // URDF has no locked joint: lower = upper = 0 is what an omitted <limit> reads as, so
        // it would come back unlimited. Refused rather than written as something else.
        if model.lower_limits[j] == 0.0 && model.upper_limits[j] == 0.0 {
            return Err(Error::InvalidParameter {
                what: format!("limits of joint '{name}'"),
                message: "a locked joint (lower = upper = 0) cannot be written to URDF: a URDF reader takes lower = upper = 0 as no limits; lock it at another value, or make it a fixed frame".into(),
            });
        }
    }
    for f in &model.frames {
        check_name("frame name", &f.name, false)?;
    }
    // Link names: the root, one per joint body, one per remaining frame.
    let mut link_names = Names(model.frames.iter().map(|f| f.name.clone()).collect());
    let is_identity = |t: &SE3| *t == SE3::identity();
    let root_frame = model
        .frames
        .iter()
        .position(|f| f.parent.is_none() && is_identity(&f.placement));
    let root = match root_frame {
        Some(k) => model.frames[k].name.clone(),
        None => link_names.fresh("world"),
    };
    let mut body_frame: Vec<Option<usize>> = vec![None; n];
    for (k, f) in model.frames.iter().enumerate() {
        if let Some(j) = f.parent {
            if body_frame[j].is_none() && is_identity(&f.placement) {
                body_frame[j] = Some(k);
            }
        }
    }
    let body: Vec<String> = (0..n)
        .map(|j| match body_frame[j] {
            Some(k) => model.frames[k].name.clone(),
            None => link_names.fresh(&format!("{}_body", model.joint_names[j])),
        })
        .collect();
    let is_link_itself = |k: usize| {
        Some(k) == root_frame
            || model.frames[k]
                .parent
                .is_some_and(|j| body_frame[j] == Some(k))
    };

    // Children of the root (index 0) and of each body (index j + 1).
    let ee = model.end_effector;
    let mut children: Vec<Vec<Child>> = vec![vec![]; n + 1];
    for (k, f) in model.frames.iter().enumerate() {
        if !is_link_itself(k) && k != ee {
            children[f.parent.map_or(0, |j| j + 1)].push(Child::Frame(k));
        }
    }
    for j in 0..n {
        children[model.parents[j].map_or(0, |p| p + 1)].push(Child::Joint(j));
    }
    if !is_link_itself(ee) {
        children[model.frames[ee].parent.map_or(0, |j| j + 1)].push(Child::Frame(ee));
    }
    let mut joint_names = Names(model.joint_names.iter().cloned().collect());

    let mut out = String::new();
    let _ = writeln!(out, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        out,
        "<!-- Written by denavit {} from the model '{}'.",
        env!("CARGO_PKG_VERSION"),
        comment(&model.name)
    );
    let _ = writeln!(
        out,
        "     Link frames of moving links are joint frames; inertias are given in them."
    );
    let g = model.gravity;
    let _ = writeln!(
        out,
        "     Gravity (not part of URDF): [{}, {}, {}] m/s^2.",
        num(g.x),
        num(g.y),
        num(g.z)
    );
    let _ = writeln!(
        out,
        "     End effector: '{}'.",
        comment(&model.frames[ee].name)
    );
    if let Some(t) = &model.dh {
        let _ = writeln!(
            out,
            "     DH table ({} convention; a m, alpha rad, d m, theta rad):",
            t.convention.as_str()
        );
        for (i, l) in t.links.iter().enumerate() {
            let _ = writeln!(
                out,
                "       {} {:<10} a={} alpha={} d={} theta={} {}",
                i + 1,
                comment(&model.joint_names[i]),
                num(l.a),
                num(l.alpha),
                num(l.d),
                num(l.theta),
                l.joint.as_str()
            );
        }
    }
    let _ = writeln!(out, "-->");
    let _ = writeln!(out, "<robot name=\"{}\">", esc(&model.name));

    // Links.
    write_link(&mut out, &root, &model.world_inertia);
    for j in 0..n {
        write_link(&mut out, &body[j], &model.inertias[j]);
    }
    for (k, f) in model.frames.iter().enumerate() {
        if !is_link_itself(k) {
            let _ = writeln!(out, "  <link name=\"{}\"/>", esc(&f.name));
        }
    }

    // Joints, depth first, so that document order reproduces the joint order.
    let link_of = |p: Option<usize>| p.map_or(root.as_str(), |j| body[j].as_str());
    let mut stack: Vec<Child> = children[0].iter().rev().copied().collect();
    while let Some(c) = stack.pop() {
        match c {
            Child::Frame(k) => {
                let f = &model.frames[k];
                let name = joint_names.fresh(&format!("{}_fixed", f.name));
                let _ = writeln!(out, "  <joint name=\"{}\" type=\"fixed\">", esc(&name));
                let _ = writeln!(out, "    <parent link=\"{}\"/>", esc(link_of(f.parent)));
                let _ = writeln!(out, "    <child link=\"{}\"/>", esc(&f.name));
                let _ = writeln!(out, "    {}", origin(&f.placement));
                let _ = writeln!(out, "  </joint>");
            }
            Child::Joint(j) => {
                write_joint(&mut out, model, j, link_of(model.parents[j]), &body[j]);
                stack.extend(children[j + 1].iter().rev().copied());
            }
        }
    }
    let _ = writeln!(out, "</robot>");
    Ok(out)
}

fn write_joint(out: &mut String, model: &Model, j: usize, parent: &str, child: &str) {
    let (lo, hi) = (model.lower_limits[j], model.upper_limits[j]);
    let unlimited = lo == f64::NEG_INFINITY && hi == f64::INFINITY;
    let kind = match model.joint_types[j] {
        JointType::Revolute if unlimited => "continuous",
        JointType::Revolute => "revolute",
        JointType::Prismatic => "prismatic",
    };
    let a = denoise([
        model.joint_axes[j].x,
        model.joint_axes[j].y,
        model.joint_axes[j].z,
    ]);
    let _ = writeln!(
        out,
        "  <joint name=\"{}\" type=\"{}\">",
        esc(&model.joint_names[j]),
        kind
    );
    let _ = writeln!(out, "    <parent link=\"{}\"/>", esc(parent));
    let _ = writeln!(out, "    <child link=\"{}\"/>", esc(child));
    let _ = writeln!(out, "    {}", origin(&model.joint_placements[j]));
    let _ = writeln!(
        out,
        "    <axis xyz=\"{} {} {}\"/>",
        num(a[0]),
        num(a[1]),
        num(a[2])
    );
    let finite_or_zero = |x: f64| if x.is_finite() { num(x) } else { "0".into() };
    let (vel, eff) = (model.velocity_limits[j], model.effort_limits[j]);
    if !unlimited {
        let _ = writeln!(
            out,
            "    <limit lower=\"{}\" upper=\"{}\" effort=\"{}\" velocity=\"{}\"/>",
            num(lo),
            num(hi),
            finite_or_zero(eff),
            finite_or_zero(vel)
        );
    } else if kind == "continuous" && (vel.is_finite() || eff.is_finite()) {
        let _ = writeln!(
            out,
            "    <limit effort=\"{}\" velocity=\"{}\"/>",
            finite_or_zero(eff),
            finite_or_zero(vel)
        );
    } else if kind == "prismatic" {
        // URDF requires <limit> on prismatic joints; lower = upper = 0 reads back as unlimited.
        let _ = writeln!(
            out,
            "    <limit lower=\"0\" upper=\"0\" effort=\"{}\" velocity=\"{}\"/>",
            finite_or_zero(eff),
            finite_or_zero(vel)
        );
    }
    let (viscous, [cp, cm]) = (model.viscous_friction[j], model.coulomb_friction[j]);
    let symmetric = cp == -cm;
    if viscous != 0.0 || (symmetric && cp != 0.0) {
        let _ = writeln!(
            out,
            "    <dynamics damping=\"{}\" friction=\"{}\"/>",
            num(viscous),
            num(if symmetric { cp } else { 0.0 })
        );
    }
    if model.armature[j] != 0.0 || !symmetric {
        let _ = writeln!(
            out,
            "    <!-- denavit: armature {}, Coulomb friction [{}, {}] (URDF has no element for armature or asymmetric friction; not read back) -->",
            num(model.armature[j]),
            num(cp),
            num(cm)
        );
    }
    for m in model.mimics.iter().filter(|m| m.joint == j) {
        let _ = writeln!(
            out,
            "    <mimic joint=\"{}\" multiplier=\"{}\" offset=\"{}\"/>",
            esc(&model.joint_names[m.mimicked]),
            num(m.multiplier),
            num(m.offset)
        );
    }
    let _ = writeln!(out, "  </joint>");
}
