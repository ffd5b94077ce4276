//! Loading URDF (through urdf-rs) into a [`Model`], fallibly, saying what was not understood.
//!
//! Supported: `revolute`, `continuous` (one angle, no limits), `prismatic` and `fixed` joints;
//! branching trees; `<inertial>` with its `<origin>` (position and rotation); `<limit>`; mimic
//! joints, loaded as independent joints and listed in [`Model::mimics`]. The root link is welded
//! to the world. Every URDF link becomes a frame named as in the URDF; links welded by fixed
//! joints merge their inertia into the moving body that carries them. Meshes are ignored.
//!
//! Refused with an error naming the element: floating, planar and spherical joints, malformed
//! XML, missing or duplicate links or joints, a link with two parents, cycles, several roots,
//! a joint whose parent is its child, a zero axis, non-finite numbers, negative masses, mimic
//! joints that name a missing joint (a mimic involving a fixed joint is void and ignored, with a
//! note in [`Model::warnings`]). Physically inconsistent inertias (not positive
//! semi-definite, triangle inequality broken, inertia without mass) are accepted with a note in
//! [`Model::warnings`], or refused with [`UrdfOptions::strict_inertia`]; but a moving body
//! whose merged inertia (its link plus the links welded to it) is not positive semi-definite is
//! always refused, since its kinetic energy could be negative.
//!
//! A document type declaration's internal subset is read: its general entities
//! (`<!ENTITY l "0.5">`) are expanded, bounded, and external entities, parameter entities and
//! attribute defaults are refused by name (never fetched).
//!
//! Also refused: elements nested deeper than [`MAX_DEPTH`] (checked before parsing, as the XML
//! parsers recurse and would overflow the stack), numbers beyond [`MAX_MAGNITUDE`] in origins,
//! masses and inertias (surely a typing or unit error; they overflow in the algorithms), NaN or
//! negative velocity and effort limits, a joint that mimics itself and mimic cycles.
//!
//! Joint order (= coordinate order): depth first from the root, a link's child joints in the
//! order the document lists them. A revolute or prismatic joint whose `<limit>` gives
//! `lower == upper == 0` (what an omitted `lower`/`upper` reads as) is treated as unlimited.

use super::{FrameKind, JointType, Mimic, Model, ModelBuilder, ModelWarning};
use crate::error::{Error, Result};
use crate::spatial::{Inertia, SE3};
use nalgebra::{Matrix3, Vector3};
use std::collections::HashMap;

/// Deepest element nesting accepted (real URDFs nest about 6 deep). The XML parsers recurse, so
/// a document nested thousands deep would overflow the stack and abort the process; it is
/// refused before parsing.
pub const MAX_DEPTH: usize = 128;

/// Largest magnitude accepted for origin coordinates (m, rad), masses (kg) and inertia entries
/// (kg m^2). Larger finite numbers are surely a unit or typing error and overflow in the
/// algorithms (1e300 squared is infinite), so they are refused.
pub const MAX_MAGNITUDE: f64 = 1e9;

fn urdf_err(element: impl Into<String>, message: impl Into<String>) -> Error {
    Error::Urdf {
        element: element.into(),
        message: message.into(),
    }
}

/// How strictly to read a URDF.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct UrdfOptions {
    /// Refuse physically inconsistent inertias (see [`Inertia::physical_issues`]) instead of
    /// accepting them with a note in [`Model::warnings`]. Default `false`: many published URDFs
    /// (Talos, Romeo, Tiago) break the triangle inequality or PSD by round-off, and Pinocchio
    /// loads them.
    pub strict_inertia: bool,
    /// Load each joint's `<dynamics damping friction>` as link-side viscous friction
    /// (`damping`) and symmetric Coulomb friction (`[friction, -friction]`), see
    /// [`crate::algorithm::actuator`]. Default `false`, as Pinocchio, whose algorithms ignore
    /// them: URDF damping is often a simulator setting (the Panda's 0.003, the iiwa's 0.5), and
    /// turning it on by default would change every existing result.
    pub friction: bool,
}

/// Parse URDF text into a model (default options).
///
/// # Errors
/// [`Error::Urdf`] for text that is not a URDF robot (the element and attribute named where
/// known), [`Error::UnsupportedJoint`] for joint types other than revolute, continuous,
/// prismatic and fixed, [`Error::InvalidParameter`] for bad limits or inertias.
///
/// # Example
/// ```
/// let xml = r#"<robot name="r">
///   <link name="base"/><link name="arm"><inertial><mass value="1"/><origin xyz="0.5 0 0"/>
///     <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
///   <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>
///     <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
/// </robot>"#;
/// let model = denavit::model::urdf::from_str(xml).unwrap();
/// assert_eq!(model.dof(), 1);
/// assert!(denavit::model::urdf::from_str("<robot").is_err());
/// ```
pub fn from_str(xml: &str) -> Result<Model> {
    from_str_with(xml, UrdfOptions::default())
}

/// Parse URDF text into a model.
///
/// # Errors
/// As [`from_str`]; with `options.strict_inertia`, [`Error::InvalidParameter`] also for inertias
/// that break the triangle inequality or positive semi-definiteness by round-off.
pub fn from_str_with(xml: &str, options: UrdfOptions) -> Result<Model> {
    // urdf-rs's parsers refuse an internal DTD subset: its entities are expanded (bounded) first.
    let xml = super::urdf_scan::expand_entities(xml)?;
    check_nesting(&xml)?;
    // urdf-rs names no element for a bad number; the scan finds it first.
    super::urdf_scan::check(&xml)?;
    let robot = urdf_rs::read_from_string(&xml).map_err(|e| urdf_err("document", e.to_string()))?;
    convert(&robot, options)
}

/// Read a URDF file into a model (default options).
///
/// # Errors
/// [`Error::Io`] when the path is not a readable regular file, then as [`from_str`].
pub fn from_file(path: &std::path::Path) -> Result<Model> {
    from_file_with(path, UrdfOptions::default())
}

/// Read a URDF file into a model.
///
/// # Errors
/// As [`from_file`] and [`from_str_with`].
pub fn from_file_with(path: &std::path::Path, options: UrdfOptions) -> Result<Model> {
    // A FIFO, socket or device would block the read (forever, past Ctrl-C): refused up front.
    if let Ok(meta) = std::fs::metadata(path) {
        if !meta.is_file() {
            return Err(Error::Io {
                path: path.display().to_string(),
                message: if meta.is_dir() {
                    "is a directory, not a URDF file".into()
                } else {
                    "is not a regular file (a FIFO, socket or device): refused, reading it could block".into()
                },
            });
        }
    }
    let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    from_str_with(&text, options)
}

/// Refuse documents nested deeper than [`MAX_DEPTH`] with a scan that never recurses. Comments,
/// CDATA, processing instructions, declarations and quoted attribute values are skipped; the
/// scan is only a guard, the parser still judges well-formedness.
fn check_nesting(xml: &str) -> Result<()> {
    let b = xml.as_bytes();
    let skip_to = |from: usize, pat: &[u8]| -> usize {
        b.get(from..)
            .and_then(|rest| rest.windows(pat.len()).position(|w| w == pat))
            .map_or(b.len(), |p| from + p + pat.len())
    };
    let (mut i, mut depth) = (0usize, 0usize);
    while i < b.len() {
        if b[i] != b'<' {
            i += 1;
            continue;
        }
        let rest = &b[i + 1..];
        if rest.starts_with(b"!--") {
            i = skip_to(i + 4, b"-->");
        } else if rest.starts_with(b"![CDATA[") {
            i = skip_to(i + 9, b"]]>");
        } else if rest.starts_with(b"?") {
            i = skip_to(i + 2, b"?>");
        } else if rest.starts_with(b"!") || rest.starts_with(b"/") {
            depth = depth.saturating_sub(usize::from(rest.starts_with(b"/")));
            i = skip_to(i + 1, b">");
        } else {
            // An opening tag: find its end outside quotes; `/>` closes it at once.
            let j = super::urdf_scan::tag_end(b, i + 1);
            if j >= b.len() || b[j - 1] != b'/' {
                depth += 1;
                if depth > MAX_DEPTH {
                    return Err(urdf_err(
                        "document",
                        format!("elements are nested more than {MAX_DEPTH} deep"),
                    ));
                }
            }
            i = j + 1;
        }
    }
    Ok(())
}

/// Every number finite and within [`MAX_MAGNITUDE`].
fn check_numbers(element: &str, what: &str, v: &[f64]) -> Result<()> {
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(urdf_err(
            element,
            format!("{what} has a non-finite number ({x}) in {v:?}"),
        ));
    }
    if let Some(x) = v.iter().find(|x| x.abs() > MAX_MAGNITUDE) {
        return Err(urdf_err(
            element,
            format!("{what} has a huge number ({x:e}; the limit is {MAX_MAGNITUDE:e}) in {v:?}"),
        ));
    }
    Ok(())
}

fn pose(p: &urdf_rs::Pose, element: &str) -> Result<SE3> {
    check_numbers(element, "origin xyz", &p.xyz.0)?;
    check_numbers(element, "origin rpy", &p.rpy.0)?;
    Ok(SE3::from_rpy_xyz(p.rpy.0, p.xyz.0))
}

fn link_inertia(l: &urdf_rs::Link, options: UrdfOptions, b: &mut ModelBuilder) -> Result<Inertia> {
    let el = format!("link '{}' <inertial>", l.name);
    let o = pose(&l.inertial.origin, &el)?;
    let i = &l.inertial.inertia;
    check_numbers(&el, "mass", &[l.inertial.mass.value])?;
    check_numbers(&el, "inertia", &[i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz])?;
    let m = Matrix3::new(
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    );
    let what = format!("link '{}'", l.name);
    let local = if options.strict_inertia {
        Inertia::try_new_strict(l.inertial.mass.value, Vector3::zeros(), m, &what)
    } else {
        Inertia::try_new(l.inertial.mass.value, Vector3::zeros(), m, &what)
    }
    .map_err(|e| urdf_err(&el, e.to_string()))?;
    for issue in local.physical_issues() {
        b.add_warning(ModelWarning::InconsistentInertia {
            body: el.to_string(),
            issue,
        });
    }
    Ok(o.act_inertia(&local))
}

impl TryFrom<&urdf_rs::Robot> for Model {
    type Error = Error;

    /// Convert with default [`UrdfOptions`].
    fn try_from(robot: &urdf_rs::Robot) -> Result<Model> {
        convert(robot, UrdfOptions::default())
    }
}

/// Convert a parsed URDF into a model.
///
/// # Errors
/// [`Error::Urdf`] for a robot that is not a tree of named links (a missing, repeated or
/// unreachable link, a cycle), [`Error::UnsupportedJoint`] for joint types other than revolute,
/// continuous, prismatic and fixed, [`Error::InvalidParameter`] for bad limits, axes, poses or
/// inertias.
pub fn convert(robot: &urdf_rs::Robot, options: UrdfOptions) -> Result<Model> {
    {
        let mut link_idx: HashMap<&str, usize> = HashMap::new();
        for (k, l) in robot.links.iter().enumerate() {
            if l.name.is_empty() {
                return Err(urdf_err(format!("link #{}", k + 1), "has no name"));
            }
            if link_idx.insert(l.name.as_str(), k).is_some() {
                return Err(urdf_err(format!("link '{}'", l.name), "is defined twice"));
            }
        }
        if robot.links.is_empty() {
            return Err(urdf_err("robot", "has no links"));
        }
        let mut joint_names: HashMap<&str, usize> = HashMap::new();
        let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
        let mut child_joints: Vec<Vec<usize>> = vec![vec![]; robot.links.len()];
        for (k, j) in robot.joints.iter().enumerate() {
            let el = format!("joint '{}'", j.name);
            if j.name.is_empty() {
                return Err(urdf_err(format!("joint #{}", k + 1), "has no name"));
            }
            if joint_names.insert(j.name.as_str(), k).is_some() {
                return Err(urdf_err(&el, "is defined twice"));
            }
            match j.joint_type {
                urdf_rs::JointType::Revolute
                | urdf_rs::JointType::Continuous
                | urdf_rs::JointType::Prismatic
                | urdf_rs::JointType::Fixed => {}
                ref t => {
                    let kind = format!("{t:?}").to_lowercase();
                    return Err(Error::UnsupportedJoint {
                        name: j.name.clone(),
                        kind,
                    });
                }
            }
            let p = *link_idx.get(j.parent.link.as_str()).ok_or_else(|| {
                urdf_err(
                    &el,
                    format!("parent link '{}' does not exist", j.parent.link),
                )
            })?;
            let c = *link_idx.get(j.child.link.as_str()).ok_or_else(|| {
                urdf_err(&el, format!("child link '{}' does not exist", j.child.link))
            })?;
            if p == c {
                return Err(urdf_err(
                    &el,
                    format!("link '{}' is both its parent and its child", j.parent.link),
                ));
            }
            if let Some(other) = parent_joint[c] {
                return Err(urdf_err(
                    &el,
                    format!("link '{}' is already the child of joint '{}' (a link has one parent; closed loops are not supported)", j.child.link, robot.joints[other].name),
                ));
            }
            parent_joint[c] = Some(k);
            child_joints[p].push(k);
        }
        let roots: Vec<usize> = (0..robot.links.len())
            .filter(|&l| parent_joint[l].is_none())
            .collect();
        let root = match roots.as_slice() {
            [r] => *r,
            [] => {
                return Err(urdf_err(
                    "robot",
                    "has no root link (the joints form a cycle)",
                ))
            }
            _ => {
                let names: Vec<&str> = roots
                    .iter()
                    .map(|&r| robot.links[r].name.as_str())
                    .collect();
                return Err(urdf_err(
                    "robot",
                    format!(
                        "has {} root links ({}); a URDF must be one tree",
                        names.len(),
                        first_few(&names)
                    ),
                ));
            }
        };

        let mut b = ModelBuilder::new(&robot.name);
        // Where each link's frame sits: (joint carrying it, joint_from_link).
        let mut link_at: Vec<Option<(Option<usize>, SE3)>> = vec![None; robot.links.len()];
        link_at[root] = Some((None, SE3::identity()));
        b.add_frame(
            &robot.links[root].name,
            None,
            SE3::identity(),
            FrameKind::Base,
        )?;
        let root_inertia = link_inertia(&robot.links[root], options, &mut b)?;
        b.add_inertia_to(None, root_inertia);
        let mut urdf_to_joint: HashMap<usize, usize> = HashMap::new();
        let mut stack: Vec<usize> = child_joints[root].iter().rev().copied().collect();
        let mut visited = 1usize;
        while let Some(k) = stack.pop() {
            let j = &robot.joints[k];
            let el = format!("joint '{}'", j.name);
            let p = link_idx[j.parent.link.as_str()];
            let c = link_idx[j.child.link.as_str()];
            let (pjoint, p_from_link) =
                link_at[p].ok_or_else(|| urdf_err(&el, "parent link not reached from the root"))?;
            let origin = pose(&j.origin, &el)?;
            let placement = p_from_link * origin;
            let child_link = &robot.links[c];
            let inertia = link_inertia(child_link, options, &mut b)?;
            match j.joint_type {
                urdf_rs::JointType::Fixed => {
                    link_at[c] = Some((pjoint, placement));
                    b.add_inertia_to(pjoint, placement.act_inertia(&inertia));
                    b.add_frame(&child_link.name, pjoint, placement, FrameKind::Link)?;
                }
                ref t => {
                    let axis = Vector3::from(j.axis.xyz.0);
                    if axis.iter().any(|x| !x.is_finite()) || axis.norm() < 1e-12 {
                        return Err(urdf_err(
                            &el,
                            format!("axis {:?} is not a direction", j.axis.xyz.0),
                        ));
                    }
                    let norm = axis.norm();
                    if (norm - 1.0).abs() > 1e-9 {
                        b.add_warning(ModelWarning::AxisNormalised {
                            element: el.to_string(),
                            axis: j.axis.xyz.0,
                            norm,
                        });
                    }
                    let jt = if *t == urdf_rs::JointType::Prismatic {
                        JointType::Prismatic
                    } else {
                        JointType::Revolute
                    };
                    let lim = &j.limit;
                    let limits = if *t == urdf_rs::JointType::Continuous
                        || (lim.lower == 0.0 && lim.upper == 0.0)
                    {
                        None
                    } else {
                        if lim.lower.is_nan() || lim.upper.is_nan() {
                            return Err(urdf_err(
                                &el,
                                format!("limit lower {} / upper {} is NaN", lim.lower, lim.upper),
                            ));
                        }
                        if lim.lower > lim.upper {
                            return Err(urdf_err(
                                &el,
                                format!("limit lower {} exceeds upper {}", lim.lower, lim.upper),
                            ));
                        }
                        Some((lim.lower, lim.upper))
                    };
                    let ji = b
                        .add_joint(&j.name, pjoint, placement, jt, axis, limits)
                        .map_err(|e| urdf_err(&el, e.to_string()))?;
                    for (what, v) in [("velocity", lim.velocity), ("effort", lim.effort)] {
                        if v.is_nan() || v < 0.0 {
                            return Err(urdf_err(
                                &el,
                                format!("limit {what} {v} must be a non-negative number"),
                            ));
                        }
                    }
                    // 0 (what an omitted attribute reads as) means unknown.
                    let vel = if lim.velocity > 0.0 {
                        lim.velocity
                    } else {
                        f64::INFINITY
                    };
                    let eff = if lim.effort > 0.0 {
                        lim.effort
                    } else {
                        f64::INFINITY
                    };
                    b.set_joint_dynamics_limits(ji, vel, eff);
                    if let (true, Some(dy)) = (options.friction, &j.dynamics) {
                        b.set_joint_actuator(ji, 0.0, dy.damping, [dy.friction, -dy.friction])
                            .map_err(|e| {
                                urdf_err(&el, format!("<dynamics damping friction>: {e}"))
                            })?;
                    }
                    urdf_to_joint.insert(k, ji);
                    link_at[c] = Some((Some(ji), SE3::identity()));
                    b.add_inertia(ji, inertia);
                    b.add_frame(&child_link.name, Some(ji), SE3::identity(), FrameKind::Link)?;
                }
            }
            visited += 1;
            stack.extend(child_joints[c].iter().rev().copied());
        }
        if visited != robot.links.len() {
            let lost: Vec<&str> = (0..robot.links.len())
                .filter(|&l| link_at[l].is_none())
                .map(|l| robot.links[l].name.as_str())
                .collect();
            return Err(urdf_err(
                "robot",
                format!(
                    "{} links not reachable from the root (a cycle?): {}",
                    lost.len(),
                    first_few(&lost)
                ),
            ));
        }
        let mut mimic_of: std::collections::BTreeMap<usize, usize> = Default::default();
        for (k, j) in robot.joints.iter().enumerate() {
            if let Some(m) = &j.mimic {
                let el = format!("joint '{}' <mimic>", j.name);
                let target = *joint_names.get(m.joint.as_str()).ok_or_else(|| {
                    urdf_err(
                        &el,
                        format!("names joint '{}', which does not exist", m.joint),
                    )
                })?;
                if target == k {
                    return Err(urdf_err(&el, "a joint cannot mimic itself"));
                }
                let (Some(&ji), Some(&ti)) = (urdf_to_joint.get(&k), urdf_to_joint.get(&target))
                else {
                    // A fixed joint cannot follow or be followed: nothing moves, so the relation
                    // is void (Talos' grippers do this). Accepted with a note.
                    b.add_warning(ModelWarning::MimicIgnored {
                        element: el.to_string(),
                        joint: j.name.clone(),
                        mimicked: m.joint.clone(),
                    });
                    continue;
                };
                let multiplier = m.multiplier.unwrap_or(1.0);
                let offset = m.offset.unwrap_or(0.0);
                if !multiplier.is_finite() || !offset.is_finite() {
                    return Err(urdf_err(
                        &el,
                        format!("multiplier {multiplier} and offset {offset} must be finite"),
                    ));
                }
                mimic_of.insert(k, target);
                b.add_mimic(Mimic {
                    joint: ji,
                    mimicked: ti,
                    multiplier,
                    offset,
                });
            }
        }
        // Mimic chains must end: a -> b -> a is contradictory.
        for &start in mimic_of.keys() {
            let mut cur = start;
            for _ in 0..mimic_of.len() {
                match mimic_of.get(&cur) {
                    Some(&next) if next == start => {
                        return Err(urdf_err(
                            format!("joint '{}' <mimic>", robot.joints[start].name),
                            "mimic relations form a cycle",
                        ))
                    }
                    Some(&next) => cur = next,
                    None => break,
                }
            }
        }
        b.build().map_err(|e| match e {
            Error::InvalidParameter { what, message }
                if what.starts_with("inertia of the body") =>
            {
                urdf_err(what, message)
            }
            e => e,
        })
    }
}

/// At most the first five names, then how many more: a message stays short whatever the input.
fn first_few(names: &[&str]) -> String {
    const SHOWN: usize = 5;
    let mut s = names
        .iter()
        .take(SHOWN)
        .copied()
        .collect::<Vec<_>>()
        .join(", ");
    if names.len() > SHOWN {
        s += &format!(", and {} more", names.len() - SHOWN);
    }
    s
}
