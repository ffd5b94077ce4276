//! `Robot.to_parts` / `Robot.from_parts`: the whole model as plain arrays and back, bit for bit.
//!
//! This is what the converters in `python/denavit/interop.py` (Pinocchio, the Robotics
//! Toolbox) build on: they read and write these arrays, so every number crosses unchanged and
//! no conversion goes through text or re-derived transforms. What does not live here: anything
//! that knows Pinocchio or the Toolbox (pure Python, optional imports).

use super::args::Int;
use super::convert;
use super::declare::robot_methods;
use super::errors::{guard, DimensionError, IntoPyResult, InvalidParameterError};
use super::robot::PyRobot;
use crate::model::{FrameKind, JointType, Mimic, ModelBuilder};
use crate::spatial::{Inertia, SE3};
use nalgebra::{Matrix3, Matrix4, Vector3};
use pyo3::prelude::*;
use pyo3::types::PyDict;

fn kind_str(k: FrameKind) -> &'static str {
    match k {
        FrameKind::Base => "base",
        FrameKind::Link => "link",
        FrameKind::Tool => "tool",
    }
}

fn parse_kind(s: &str, frame: &str) -> PyResult<FrameKind> {
    match s {
        "base" => Ok(FrameKind::Base),
        "link" => Ok(FrameKind::Link),
        "tool" => Ok(FrameKind::Tool),
        _ => Err(InvalidParameterError::new_err(format!(
            "frame '{frame}': kind '{s}' is not 'base', 'link' or 'tool'"
        ))),
    }
}

fn pose_rows(t: &SE3) -> [f64; 16] {
    let m = t.to_homogeneous();
    let mut v = [0.0; 16];
    for r in 0..4 {
        for c in 0..4 {
            v[4 * r + c] = m[(r, c)];
        }
    }
    v
}

/// A rigid transform from 16 row-major numbers, refused (naming `what`) when the rotation is
/// not orthonormal to 1e-9 or the last row is not [0, 0, 0, 1]. The numbers are kept as given.
fn rigid(v: &[f64], what: &str) -> PyResult<SE3> {
    let m = Matrix4::from_row_slice(v);
    let t = SE3::from_homogeneous(&m);
    let err = (t.rot.transpose() * t.rot - Matrix3::identity()).amax();
    if err > 1e-9
        || (t.rot.determinant() - 1.0).abs() > 1e-9
        || (m.row(3) - Matrix4::identity().row(3)).amax() > 0.0
    {
        return Err(InvalidParameterError::new_err(format!(
            "{what} is not a rigid transform (rotation error {err:.2e})"
        )));
    }
    Ok(t)
}

fn index(p: i64, n: usize, what: &str) -> PyResult<Option<usize>> {
    match p {
        -1 => Ok(None),
        p if p >= 0 && (p as usize) < n => Ok(Some(p as usize)),
        _ => Err(InvalidParameterError::new_err(format!(
            "{what}: index {p} is not -1 or a joint index below {n}"
        ))),
    }
}

/// Integers as `i64` (each checked: `InvalidParameterError` naming `what[k]`).
fn ints_i64(v: &[Int], what: &str) -> PyResult<Vec<i64>> {
    v.iter()
        .enumerate()
        .map(|(k, x)| x.to_i64(&format!("{what}[{k}]")))
        .collect()
}

fn len_check(what: &str, got: usize, n: usize) -> PyResult<()> {
    if got != n {
        return Err(DimensionError::new_err(format!(
            "{what}: expected {n} entries (one per joint or frame), got {got}"
        )));
    }
    Ok(())
}

robot_methods! {
    section "interop";

    /// The model as plain values: a dict whose keys are `from_parts`' arguments.
    ///
    /// Joints (n, in `q` order): `joint_names`, `joint_types`, `joint_axes` (n, 3) in the joint
    /// frame, `parents` (-1: world), `joint_placements` (n, 4, 4) `parent_from_joint` at q = 0,
    /// `masses` (n,), `coms` (n, 3) and `inertias` (n, 3, 3) about the centre of mass, both in the
    /// joint frame (welded links merged), limits (n,) each (+-inf when none). Frames:
    /// `frame_names`, `frame_parents` (-1: world), `frame_placements` (nframes, 4, 4)
    /// `joint_from_frame`, `frame_kinds` ("base", "link", "tool"). Also `name`, `end_effector`,
    /// `gravity` (3,), `mimics` [(joint, mimicked, multiplier, offset)], `warnings`, and the
    /// actuator terms `armature` (n,), `viscous_friction` (n,), `coulomb_friction` (n, 2).
    stub "(self) -> dict[str, Any]";
    fn to_parts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let m = self.model();
        let n = m.dof();
        let nf = m.nframes();
        let d = PyDict::new(py);
        d.set_item("name", &m.name)?;
        d.set_item("joint_names", &m.joint_names)?;
        let types: Vec<&str> = m.joint_types.iter().map(|t| t.as_str()).collect();
        d.set_item("joint_types", types)?;
        let axes = m.joint_axes.iter().flat_map(|a| [a.x, a.y, a.z]).collect();
        d.set_item("joint_axes", convert::array(py, &[n, 3], axes)?)?;
        let parents: Vec<i64> = m
            .parents
            .iter()
            .map(|p| p.map_or(-1, |j| j as i64))
            .collect();
        d.set_item("parents", parents)?;
        let jp = m.joint_placements.iter().flat_map(pose_rows).collect();
        d.set_item("joint_placements", convert::array(py, &[n, 4, 4], jp)?)?;
        let masses = m.inertias.iter().map(|i| i.mass).collect();
        d.set_item("masses", convert::array(py, &[n], masses)?)?;
        let coms = m
            .inertias
            .iter()
            .flat_map(|i| [i.com.x, i.com.y, i.com.z])
            .collect();
        d.set_item("coms", convert::array(py, &[n, 3], coms)?)?;
        let ic = m
            .inertias
            .iter()
            .flat_map(|i| {
                let c = &i.inertia_com;
                (0..9).map(move |k| c[(k / 3, k % 3)])
            })
            .collect();
        d.set_item("inertias", convert::array(py, &[n, 3, 3], ic)?)?;
        for (key, v) in [
            ("lower_limits", &m.lower_limits),
            ("upper_limits", &m.upper_limits),
            ("velocity_limits", &m.velocity_limits),
            ("effort_limits", &m.effort_limits),
        ] {
            d.set_item(key, convert::array(py, &[n], v.clone())?)?;
        }
        d.set_item("frame_names", m.frame_names())?;
        let fparents: Vec<i64> = m
            .frames
            .iter()
            .map(|f| f.parent.map_or(-1, |j| j as i64))
            .collect();
        d.set_item("frame_parents", fparents)?;
        let fp = m
            .frames
            .iter()
            .flat_map(|f| pose_rows(&f.placement))
            .collect();
        d.set_item("frame_placements", convert::array(py, &[nf, 4, 4], fp)?)?;
        let kinds: Vec<&str> = m.frames.iter().map(|f| kind_str(f.kind)).collect();
        d.set_item("frame_kinds", kinds)?;
        d.set_item("end_effector", &m.frames[m.end_effector].name)?;
        d.set_item(
            "gravity",
            convert::array(py, &[3], m.gravity.as_slice().to_vec())?,
        )?;
        let mimics: Vec<(String, String, f64, f64)> = m
            .mimics
            .iter()
            .map(|x| {
                (
                    m.joint_names[x.joint].clone(),
                    m.joint_names[x.mimicked].clone(),
                    x.multiplier,
                    x.offset,
                )
            })
            .collect();
        d.set_item("mimics", mimics)?;
        d.set_item(
            "warnings",
            m.warnings.iter().map(|w| w.to_string()).collect::<Vec<_>>(),
        )?;
        d.set_item("armature", convert::array(py, &[n], m.armature.clone())?)?;
        d.set_item(
            "viscous_friction",
            convert::array(py, &[n], m.viscous_friction.clone())?,
        )?;
        let coulomb = m.coulomb_friction.iter().flatten().copied().collect();
        d.set_item("coulomb_friction", convert::array(py, &[n, 2], coulomb)?)?;
        Ok(d)
    }

    /// A robot from plain values (the keys of `to_parts`); every number is kept exactly.
    ///
    /// Joints must come parents first (`parents[i] < i`); axes are normalised; placements must
    /// be rigid transforms (to 1e-9); inertias are checked as for a URDF (finite, symmetric,
    /// non-negative mass; physically inconsistent ones are accepted with a note in `warnings`).
    /// `armature`, `viscous_friction`, `coulomb_friction`: as the properties of that name
    /// (default zero).
    @staticmethod stub "(*, name: str, joint_names: Sequence[str], joint_types: Sequence[str], joint_axes: ArrayLike, parents: Sequence[int], joint_placements: ArrayLike, masses: ArrayLike, coms: ArrayLike, inertias: ArrayLike, lower_limits: ArrayLike, upper_limits: ArrayLike, velocity_limits: ArrayLike, effort_limits: ArrayLike, frame_names: Sequence[str], frame_parents: Sequence[int], frame_placements: ArrayLike, frame_kinds: Sequence[str], end_effector: Optional[str] = None, gravity: Optional[ArrayLike] = None, mimics: Sequence[tuple[str, str, float, float]] = ..., warnings: Sequence[str] = ..., armature: Optional[ArrayLike] = None, viscous_friction: Optional[ArrayLike] = None, coulomb_friction: Optional[ArrayLike] = None) -> Robot";
    #[staticmethod]
    #[pyo3(signature = (*, name, joint_names, joint_types, joint_axes, parents, joint_placements,
        masses, coms, inertias, lower_limits, upper_limits, velocity_limits, effort_limits,
        frame_names, frame_parents, frame_placements, frame_kinds, end_effector=None,
        gravity=None, mimics=Vec::new(), warnings=Vec::new(), armature=None,
        viscous_friction=None, coulomb_friction=None))]
    #[allow(clippy::too_many_arguments)]
    fn from_parts(
        name: String,
        joint_names: Vec<String>,
        joint_types: Vec<String>,
        joint_axes: &Bound<'_, PyAny>,
        parents: Vec<Int>,
        joint_placements: &Bound<'_, PyAny>,
        masses: &Bound<'_, PyAny>,
        coms: &Bound<'_, PyAny>,
        inertias: &Bound<'_, PyAny>,
        lower_limits: &Bound<'_, PyAny>,
        upper_limits: &Bound<'_, PyAny>,
        velocity_limits: &Bound<'_, PyAny>,
        effort_limits: &Bound<'_, PyAny>,
        frame_names: Vec<String>,
        frame_parents: Vec<Int>,
        frame_placements: &Bound<'_, PyAny>,
        frame_kinds: Vec<String>,
        end_effector: Option<String>,
        gravity: Option<&Bound<'_, PyAny>>,
        mimics: Vec<(String, String, f64, f64)>,
        warnings: Vec<String>,
        armature: Option<&Bound<'_, PyAny>>,
        viscous_friction: Option<&Bound<'_, PyAny>>,
        coulomb_friction: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let n = joint_names.len();
        let nf = frame_names.len();
        len_check("joint_types", joint_types.len(), n)?;
        let parents = ints_i64(&parents, "parents")?;
        let frame_parents = ints_i64(&frame_parents, "frame_parents")?;
        len_check("parents", parents.len(), n)?;
        len_check("frame_parents", frame_parents.len(), nf)?;
        len_check("frame_kinds", frame_kinds.len(), nf)?;
        let axes = convert::fixed(joint_axes, "joint_axes", &[n, 3])?;
        let jp = convert::fixed(joint_placements, "joint_placements", &[n, 4, 4])?;
        let ms = convert::fixed(masses, "masses", &[n])?;
        let cs = convert::fixed(coms, "coms", &[n, 3])?;
        let is = convert::fixed(inertias, "inertias", &[n, 3, 3])?;
        let limit = |o: &Bound<'_, PyAny>, what: &str| -> PyResult<Vec<f64>> {
            // +-inf is allowed (no limit); NaN is not.
            let (v, shape) = convert::to_f64_array(o, what)?;
            if shape.as_slice() != [n] {
                return Err(DimensionError::new_err(format!(
                    "{what}: expected shape ({n},), got {}",
                    convert::shape_str(&shape)
                )));
            }
            if let Some(k) = v.iter().position(|x| x.is_nan()) {
                return Err(super::errors::NonFiniteError::new_err(format!(
                    "{what}[{k}] is NaN"
                )));
            }
            Ok(v)
        };
        let lo = limit(lower_limits, "lower_limits")?;
        let hi = limit(upper_limits, "upper_limits")?;
        let vel = limit(velocity_limits, "velocity_limits")?;
        let eff = limit(effort_limits, "effort_limits")?;
        let fp = convert::fixed(frame_placements, "frame_placements", &[nf, 4, 4])?;

        let mut b = ModelBuilder::new(&name);
        let mut exact = Vec::with_capacity(n);
        for i in 0..n {
            let jn = &joint_names[i];
            let jt = match joint_types[i].as_str() {
                "revolute" => JointType::Revolute,
                "prismatic" => JointType::Prismatic,
                t => {
                    return Err(InvalidParameterError::new_err(format!(
                        "joint '{jn}': type '{t}' is not 'revolute' or 'prismatic'"
                    )))
                }
            };
            let placement = rigid(
                &jp[16 * i..16 * i + 16],
                &format!("placement of joint '{jn}'"),
            )?;
            let axis = Vector3::new(axes[3 * i], axes[3 * i + 1], axes[3 * i + 2]);
            let parent = index(parents[i], i, &format!("parent of joint '{jn}'"))?;
            let ji = b
                .add_joint(jn, parent, placement, jt, axis, Some((lo[i], hi[i])))
                .py()?;
            if vel[i] < 0.0 || eff[i] < 0.0 {
                return Err(InvalidParameterError::new_err(format!(
                    "joint '{jn}': velocity limit {} and effort limit {} must be >= 0",
                    vel[i], eff[i]
                )));
            }
            b.set_joint_dynamics_limits(ji, vel[i], eff[i]);
            let inertia = Inertia::try_new(
                ms[i],
                Vector3::new(cs[3 * i], cs[3 * i + 1], cs[3 * i + 2]),
                Matrix3::from_row_slice(&is[9 * i..9 * i + 9]),
                &format!("the body of joint '{jn}'"),
            )
            .py()?;
            for issue in inertia.physical_issues() {
                b.warn(format!("body of joint '{jn}': {issue}"));
            }
            b.add_inertia(ji, inertia);
            exact.push(inertia);
        }
        for k in 0..nf {
            let fname = &frame_names[k];
            let placement = rigid(
                &fp[16 * k..16 * k + 16],
                &format!("placement of frame '{fname}'"),
            )?;
            let parent = index(frame_parents[k], n, &format!("parent of frame '{fname}'"))?;
            b.add_frame(
                fname,
                parent,
                placement,
                parse_kind(&frame_kinds[k], fname)?,
            )
            .py()?;
        }
        if let Some(ee) = &end_effector {
            b.set_end_effector(ee);
        }
        for w in warnings {
            b.warn(w);
        }
        let joint_of = |j: &str| -> PyResult<usize> {
            joint_names.iter().position(|x| x == j).ok_or_else(|| {
                InvalidParameterError::new_err(format!(
                    "mimic names joint '{j}', which does not exist"
                ))
            })
        };
        for (j, t, multiplier, offset) in &mimics {
            let mimic = Mimic {
                joint: joint_of(j)?,
                mimicked: joint_of(t)?,
                multiplier: *multiplier,
                offset: *offset,
            };
            b.add_mimic(mimic);
        }
        let mut model = b.build().py()?;
        // The builder sums inertias onto a zero body, which can move the centre of mass by an
        // ulp; the validated values are restored exactly.
        model.inertias = exact;
        if let Some(g) = gravity {
            let g = convert::vector(g, "gravity", 3)?;
            model.set_gravity(Vector3::new(g[0], g[1], g[2])).py()?;
        }
        let robot = PyRobot::new(model);
        if let Some(x) = armature {
            robot.set_armature(x)?;
        }
        if let Some(x) = viscous_friction {
            robot.set_viscous_friction(x)?;
        }
        if let Some(x) = coulomb_friction {
            robot.set_coulomb_friction(x)?;
        }
        Ok(robot)
    }
}
