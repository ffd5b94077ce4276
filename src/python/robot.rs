//! The `Robot` and `DHLink` classes: construction, model properties, forward kinematics, and the
//! shared machinery (`map_rows`) every algorithm binding uses for single and batched calls.

use super::convert::{self, Rows};
use super::declare::{getters, robot_methods};
use super::errors::{guard, DimensionError, IntoPyResult, InvalidParameterError};
use crate::algorithm::{batch, kinematics};
use crate::model::dh::{DhConvention, DhLink, DhTable};
use crate::model::{library, JointType, Model};
use crate::{Data, SE3};
use nalgebra::{Matrix3, Matrix4, Vector3};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, RwLock};

/// A robot: an immutable model plus a pool of workspaces. Thread-safe; batched calls release
/// the GIL and run on all cores.
#[pyclass(name = "Robot", module = "denavit._core", frozen)]
pub struct PyRobot {
    model: RwLock<Arc<Model>>,
    /// Bumped by [`Self::update_model`] after each change of `model`, so that the copy of the
    /// model in `single` knows when it is stale (a plain load per call, no read-modify-write).
    generation: AtomicU64,
    /// The workspace of single calls (taken with `try_lock`: one uncontended lock per call),
    /// with the model it last saw.
    single: Mutex<Single>,
    /// Further workspaces for threads that find `single` busy.
    pool: Mutex<Vec<Data>>,
}

/// The single-call workspace and a snapshot of the model, both behind one lock: a call through
/// [`PyRobot::try_single`] pays two atomic operations (the lock and its release) instead of
/// six (the model's read lock, an `Arc` clone and drop, the workspace lock).
struct Single {
    model: Arc<Model>,
    /// The `PyRobot::generation` that `model` belongs to.
    generation: u64,
    data: Data,
}

impl PyRobot {
    pub fn new(model: Model) -> Self {
        let model = Arc::new(model);
        Self {
            single: Mutex::new(Single {
                data: Data::new(&model),
                model: model.clone(),
                generation: 0,
            }),
            generation: AtomicU64::new(0),
            model: RwLock::new(model),
            pool: Mutex::new(Vec::new()),
        }
    }

    /// `f(model, workspace)` under the single-call lock, with the current model; `None` (and
    /// `f` not run) when another thread holds the lock, whose caller then takes the general
    /// path ([`Self::model`] and [`Self::with_data`]). Never blocks, so a finaliser that calls
    /// back into this robot while `f` runs cannot deadlock.
    pub fn try_single<R>(&self, f: impl FnOnce(&Model, &mut Data) -> R) -> Option<R> {
        let mut s = self.single.try_lock().ok()?;
        let g = self.generation.load(Ordering::Acquire);
        if s.generation != g {
            // the model changed since this workspace last ran: take the new one (the lock
            // order single -> model read is the only one; `update_model` never takes `single`)
            s.model = self.model();
            s.generation = g;
        }
        let s = &mut *s;
        Some(f(&s.model, &mut s.data))
    }

    /// The current model (cheap: an `Arc` clone).
    pub fn model(&self) -> Arc<Model> {
        match self.model.read() {
            Ok(g) => g.clone(),
            Err(p) => p.into_inner().clone(),
        }
    }

    /// The common single call of a joint-space operation, under one lock ([`Self::try_single`]):
    /// every named input an aligned float64 `(dof,)` row, a result of shape `item(dof)` (not a
    /// number), `f` on the single-call workspace, the NaN check. `None` for anything else (a
    /// batch, a list, another dtype or layout, a busy workspace): the caller's general path then
    /// converts the inputs and names what is wrong.
    pub(super) fn try_single_call<'py, F>(
        &self,
        py: Python<'py>,
        named: &[(&Bound<'py, PyAny>, &str)],
        item: impl FnOnce(usize) -> crate::algorithm::batch::Shape,
        out: Option<&Bound<'py, PyAny>>,
        f: F,
    ) -> Option<PyResult<Bound<'py, PyAny>>>
    where
        F: Fn(&Model, &mut Data, &[&[f64]], &mut [f64]) -> crate::Result<()>,
    {
        self.try_single(|m, d| {
            let shape = item(m.dof());
            let item = shape.dims();
            if item.is_empty() {
                return None;
            }
            let (ins, k) = single_rows(named, m.dof())?;
            Some(fill_single(py, m, d, &ins[..k], item, out, &f))
        })
        .flatten()
    }

    /// Change the model (gravity, end effector): copy-on-write.
    pub fn update_model(&self, f: impl FnOnce(&mut Model) -> crate::Result<()>) -> PyResult<()> {
        let mut g = match self.model.write() {
            Ok(g) => g,
            Err(p) => p.into_inner(),
        };
        let mut m = (**g).clone();
        f(&mut m).py()?;
        *g = Arc::new(m);
        // after the write, under the write lock: a `try_single` that sees the new generation
        // reads the new model
        self.generation.fetch_add(1, Ordering::Release);
        Ok(())
    }

    /// Run `f` with a pooled workspace (no allocation in the steady state). Workspaces only
    /// depend on the model's structure, which a `Robot` never changes.
    pub fn with_data<R>(&self, model: &Model, f: impl FnOnce(&mut Data) -> R) -> R {
        if let Ok(mut s) = self.single.try_lock() {
            return f(&mut s.data);
        }
        let mut data = self
            .pool
            .lock()
            .ok()
            .and_then(|mut p| p.pop())
            .unwrap_or_else(|| Data::new(model));
        let r = f(&mut data);
        if let Ok(mut p) = self.pool.lock() {
            if p.len() < 8 {
                p.push(data);
            }
        }
        r
    }

    /// All frame poses, `(nframes, 4, 4)` or `(N, nframes, 4, 4)`.
    fn frames_array<'py>(
        &self,
        py: Python<'py>,
        model: Arc<Model>,
        q: &Rows,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let item = [model.nframes(), 4, 4];
        if !q.batched {
            // a single call: one result check (the pose's), not `map_rows_in`'s second one
            let q = q.row(0);
            return convert::fill_into(py, &item, out, &[q], |o| {
                self.with_data(&model, |d| frame_poses(&model, d, q, o))
                    .py()
            });
        }
        self.map_rows_in(py, model, &[q], &item, out, move |m, d, ins, out| {
            frame_poses(m, d, ins[0], out)
        })
    }

    /// Evaluate `f(model, data, row_inputs, row_out)` for each row of the inputs (broadcasting
    /// unbatched inputs), returning an array of shape `item` (single) or `(N, *item)` (batched).
    /// Batches release the GIL and run in parallel.
    pub fn map_rows<'py, F>(
        &self,
        py: Python<'py>,
        inputs: &[&Rows],
        item: &[usize],
        f: F,
    ) -> PyResult<Bound<'py, PyAny>>
    where
        F: Fn(&Model, &mut Data, &[&[f64]], &mut [f64]) -> crate::Result<()> + Sync + Send,
    {
        self.map_rows_in(py, self.model(), inputs, item, None, f)
    }

    /// One call of `f` on single input rows: the output array (or `out`), `f` on the robot's
    /// workspace, the NaN check. Every caller is an entry point already inside `guard`: no
    /// second one here.
    pub(super) fn single_call<'py, F>(
        &self,
        py: Python<'py>,
        model: &Model,
        ins: &[&[f64]],
        item: &[usize],
        out: Option<&Bound<'py, PyAny>>,
        f: F,
    ) -> PyResult<Bound<'py, PyAny>>
    where
        F: Fn(&Model, &mut Data, &[&[f64]], &mut [f64]) -> crate::Result<()>,
    {
        self.with_data(model, |d| fill_single(py, model, d, ins, item, out, &f))
    }

    /// [`Self::map_rows`] with the model already in hand (`inputs` owned or borrowed rows),
    /// writing into the caller's `out` array when given (see [`convert::fill_into`]).
    pub fn map_rows_in<'a, 'py, R, F>(
        &self,
        py: Python<'py>,
        model: Arc<Model>,
        inputs: &[R],
        item: &[usize],
        out_arg: Option<&Bound<'py, PyAny>>,
        f: F,
    ) -> PyResult<Bound<'py, PyAny>>
    where
        R: std::borrow::Borrow<Rows<'a>>,
        F: Fn(&Model, &mut Data, &[&[f64]], &mut [f64]) -> crate::Result<()> + Sync + Send,
    {
        let out_len: usize = item.iter().product();
        let Some(n) = convert::batch_len(inputs)? else {
            // no allocation here beyond the output array: at most MAX_INPUTS input rows
            let mut rows: [&[f64]; MAX_INPUTS] = [&[]; MAX_INPUTS];
            if inputs.len() > MAX_INPUTS {
                return Err(DimensionError::new_err("internal: too many inputs"));
            }
            for (slot, r) in rows.iter_mut().zip(inputs) {
                *slot = r.borrow().row(0);
            }
            let rows = &rows[..inputs.len()];
            return self.single_call(py, &model, rows, item, out_arg, f);
        };
        // unbatched inputs are shared by every row (broadcast by `for_each_row`, not copied);
        // batched ones are read in place from the caller's arrays where their layout allows
        let bufs: Vec<(&[f64], usize)> = inputs
            .iter()
            .map(|r| {
                let r = r.borrow();
                if r.batched {
                    (&*r.data, r.cols)
                } else {
                    (r.row(0), r.cols)
                }
            })
            .collect();
        let m: &Model = &model;
        let all: Vec<&[f64]> = bufs.iter().map(|(b, _)| *b).collect();
        convert::fill_into(
            py,
            &convert::out_shape(true, n, item),
            out_arg,
            &all,
            |out| {
                py.detach(|| {
                    guard(|| {
                        batch::for_each_row(m, &bufs, out, out_len, |m, d, ins, o| f(m, d, ins, o))
                            .py()
                    })
                })?;
                check_no_nan(out, out_len, true)
            },
        )
    }
}

/// A joint-space input, `(n,)` or `(N, n)`, as [`convert::rows`] gives it; the common single
/// call ([`single_row`]) is read in place without the general conversion (no shape vector, no
/// copy: the single-call fast path).
pub(super) fn joint_rows<'a>(
    obj: &'a Bound<'_, PyAny>,
    what: &str,
    n: usize,
) -> PyResult<Rows<'a>> {
    if let Some(s) = single_row(obj, n) {
        return Ok(Rows {
            data: std::borrow::Cow::Borrowed(s),
            rows: 1,
            cols: n,
            batched: false,
        });
    }
    // everything else, and the error messages, from the general conversion
    convert::rows(obj, what, n)
}

/// The values of a single call's input when it is an aligned, C-contiguous float64 array of
/// shape `(n,)` with finite values, read in place; `None` for anything else (lists, batches,
/// other dtypes or layouts, non-finite values), which the general conversion then handles and
/// names in its errors.
#[inline]
pub(super) fn single_row<'a>(obj: &'a Bound<'_, PyAny>, n: usize) -> Option<&'a [f64]> {
    use numpy::{PyArrayMethods, PyUntypedArrayMethods};
    let a = convert::as_f64_array(obj)?;
    if a.shape() != [n]
        || !a.is_c_contiguous()
        || (a.data() as usize) % std::mem::align_of::<f64>() != 0
    {
        return None;
    }
    let s: &'a [f64] = if n == 0 {
        &[]
    } else {
        // SAFETY: C-contiguous and aligned (checked), `n` elements of f64 (the dtype matched
        // exactly), alive as long as `obj`; concurrent writers as in `convert::in_place`.
        unsafe { std::slice::from_raw_parts(a.data() as *const f64, n) }
    };
    crate::linalg::all_finite(s).then_some(s)
}

/// The inputs of the common single call, read in place: every named input an aligned float64
/// `(n,)` row with finite values ([`single_row`]); `None` when one is not (or there are more
/// than [`MAX_INPUTS`]).
pub(super) fn single_rows<'a>(
    named: &[(&'a Bound<'_, PyAny>, &str)],
    n: usize,
) -> Option<([&'a [f64]; MAX_INPUTS], usize)> {
    if named.len() > MAX_INPUTS {
        return None;
    }
    let mut ins: [&[f64]; MAX_INPUTS] = [&[]; MAX_INPUTS];
    for ((obj, _), slot) in named.iter().zip(ins.iter_mut()) {
        *slot = single_row(obj, n)?;
    }
    Some((ins, named.len()))
}

/// The body of every single call: the output array (or `out`) of shape `item`, `f` on the
/// workspace `d`, the NaN check.
fn fill_single<'py, F>(
    py: Python<'py>,
    model: &Model,
    d: &mut Data,
    ins: &[&[f64]],
    item: &[usize],
    out: Option<&Bound<'py, PyAny>>,
    f: &F,
) -> PyResult<Bound<'py, PyAny>>
where
    F: Fn(&Model, &mut Data, &[&[f64]], &mut [f64]) -> crate::Result<()>,
{
    let out_len: usize = item.iter().product();
    convert::fill_into(py, item, out, ins, |o| {
        f(model, d, ins, o).py()?;
        check_no_nan(o, out_len, false)
    })
}

/// Most array inputs one `map_rows` call takes (q, v, a, wrenches, ...).
pub(super) const MAX_INPUTS: usize = 8;

/// The last check before results reach Python: no NaN and no infinity leaves silently (a
/// finite input whose result overflows or is undefined is a `NumericalError`, as the README
/// promises; outputs that may be infinite on purpose, such as a condition number at an exact
/// singularity, are not returned through `map_rows`).
pub(super) fn check_no_nan(out: &[f64], out_len: usize, batched: bool) -> PyResult<()> {
    // a branch-free reduction first (vectorised), the position only when there is one
    if crate::linalg::all_finite(out) {
        return Ok(());
    }
    if let Some(k) = out.iter().position(|x| !x.is_finite()) {
        let at = if batched {
            format!("row {}, element {}", k / out_len.max(1), k % out_len.max(1))
        } else {
            format!("element {k}")
        };
        let message = if out[k].is_nan() {
            format!("{at} is NaN (the input is outside what this computation can handle)")
        } else {
            format!(
                "{at} overflowed to {} (the input is too large for this computation)",
                out[k]
            )
        };
        return Err(super::errors::to_py(crate::Error::Numerical {
            what: "result".into(),
            message,
        }));
    }
    Ok(())
}

/// All frame poses at `q` as row-major 4x4 matrices into `out` (`fk_frames`' kernel): the
/// poses go straight into the array (no `world_from_frame` in between), and only translations
/// can overflow, so a finite result is known from them alone.
fn frame_poses(m: &Model, d: &mut Data, q: &[f64], out: &mut [f64]) -> crate::Result<()> {
    kinematics::forward_kinematics_unchecked(m, d, q);
    if kinematics::frame_poses_row_major_unchecked(m, d, out) {
        Ok(())
    } else {
        check_pose_finite(out)
    }
}

/// Fail with `NumericalError` if a pose overflowed (finite q can still overflow: a prismatic
/// coordinate of 1e308 twice is infinite).
fn check_pose_finite(out: &[f64]) -> crate::Result<()> {
    if crate::linalg::all_finite(out) {
        Ok(())
    } else {
        Err(crate::Error::Numerical {
            what: "forward kinematics".into(),
            message: "the pose overflowed (q is too large for this chain)".into(),
        })
    }
}

/// A pose as 16 row-major values of its 4x4 homogeneous matrix (`out.len() >= 16`).
#[inline]
#[rustfmt::skip]
fn se3_rows(t: &SE3, out: &mut [f64]) {
    let (r, p) = (&t.rot, &t.trans);
    let o: &mut [f64; 16] = match out.get_mut(..16).and_then(|s| s.try_into().ok()) {
        Some(o) => o,
        None => return,
    };
    *o = [
        r[(0, 0)], r[(0, 1)], r[(0, 2)], p.x,
        r[(1, 0)], r[(1, 1)], r[(1, 2)], p.y,
        r[(2, 0)], r[(2, 1)], r[(2, 2)], p.z,
        0.0, 0.0, 0.0, 1.0,
    ];
}

fn parse_joint(s: &str) -> PyResult<JointType> {
    match s {
        "revolute" | "R" | "r" => Ok(JointType::Revolute),
        "prismatic" | "P" | "p" => Ok(JointType::Prismatic),
        _ => Err(InvalidParameterError::new_err(format!(
            "joint '{s}' is not 'revolute' or 'prismatic'"
        ))),
    }
}

fn inertia_matrix(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Matrix3<f64>> {
    let Some(obj) = obj else {
        return Ok(Matrix3::zeros());
    };
    if obj.is_none() {
        return Ok(Matrix3::zeros());
    }
    let (d, shape) = convert::to_f64_array(obj, "inertia")?;
    let m = match shape.as_slice() {
        [3, 3] => Matrix3::from_row_slice(&d),
        [6] => Matrix3::new(d[0], d[3], d[4], d[3], d[1], d[5], d[4], d[5], d[2]),
        [3] => Matrix3::from_diagonal(&Vector3::new(d[0], d[1], d[2])),
        _ => {
            return Err(DimensionError::new_err(format!(
                "inertia: expected (3, 3), (6,) [ixx, iyy, izz, ixy, ixz, iyz] or (3,) diagonal, got {}",
                convert::shape_str(&shape)
            )))
        }
    };
    if m.iter().any(|x| !x.is_finite()) {
        return Err(super::errors::NonFiniteError::new_err(
            "inertia has non-finite entries",
        ));
    }
    Ok(m)
}

/// One row of a DH table with its joint, limits and inertia. Angles in radians, lengths in m.
#[pyclass(name = "DHLink", module = "denavit._core", from_py_object)]
#[derive(Clone)]
pub struct PyDHLink {
    pub link: DhLink,
}

getters! {
    const STUBS_DHLINK;
    class PyDHLink as "DHLink";
    section "robot:DHLink";

    a: f64 as "float" = |s| s.link.a;

    alpha: f64 as "float" = |s| s.link.alpha;

    d: f64 as "float" = |s| s.link.d;

    theta: f64 as "float" = |s| s.link.theta;

    joint: &'static str as "str" = |s| s.link.joint.as_str();

    limits: Option<(f64, f64)> as "Optional[tuple[float, float]]" = |s| s.link.limits;

    mass: f64 as "float" = |s| s.link.mass;

    name: Option<String> as "Optional[str]" = |s| s.link.name.clone();

    /// Rotor inertia Jm, motor side (the Robotics Toolbox's Jm), kg m^2.
    motor_inertia: f64 as "float" = |s| s.link.motor_inertia;

    /// Gear ratio G (the Toolbox's G; may be negative).
    gear_ratio: f64 as "float" = |s| s.link.gear_ratio;

    /// Viscous friction B, motor side, N m s/rad.
    viscous_friction: f64 as "float" = |s| s.link.viscous_friction;

    /// Coulomb friction (Tc+, Tc-), motor side, N m (a number c was stored as (c, -c)).
    coulomb_friction: (f64, f64) as "tuple[float, float]" = |s| (s.link.coulomb_friction[0], s.link.coulomb_friction[1]);
}

#[pymethods]
impl PyDHLink {
    #[new]
    #[pyo3(signature = (a=0.0, alpha=0.0, d=0.0, theta=0.0, joint="revolute", limits=None, mass=0.0, com=None, inertia=None, name=None, velocity_limit=None, effort_limit=None, motor_inertia=0.0, gear_ratio=1.0, viscous_friction=0.0, coulomb_friction=None))]
    #[allow(clippy::too_many_arguments)]
    fn py_new(
        a: f64,
        alpha: f64,
        d: f64,
        theta: f64,
        joint: &str,
        limits: Option<(f64, f64)>,
        mass: f64,
        com: Option<&Bound<'_, PyAny>>,
        inertia: Option<&Bound<'_, PyAny>>,
        name: Option<String>,
        velocity_limit: Option<f64>,
        effort_limit: Option<f64>,
        motor_inertia: f64,
        gear_ratio: f64,
        viscous_friction: f64,
        coulomb_friction: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        guard(|| {
            for (w, v) in [
                ("a", a),
                ("alpha", alpha),
                ("d", d),
                ("theta", theta),
                ("mass", mass),
                ("motor_inertia", motor_inertia),
                ("gear_ratio", gear_ratio),
                ("viscous_friction", viscous_friction),
            ] {
                if !v.is_finite() {
                    return Err(super::errors::NonFiniteError::new_err(format!(
                        "{w} = {v} is not finite"
                    )));
                }
            }
            let com = match com {
                Some(c) if !c.is_none() => convert::vector(c, "com", 3)?,
                _ => vec![0.0; 3],
            };
            Ok(Self {
                link: DhLink {
                    a,
                    alpha,
                    d,
                    theta,
                    joint: parse_joint(joint)?,
                    name,
                    limits,
                    velocity_limit,
                    effort_limit,
                    mass,
                    com: Vector3::new(com[0], com[1], com[2]),
                    inertia: inertia_matrix(inertia)?,
                    motor_inertia,
                    gear_ratio,
                    viscous_friction,
                    coulomb_friction: super::actuators::coulomb_pair(
                        coulomb_friction,
                        "coulomb_friction",
                    )?,
                },
            })
        })
    }

    #[getter]
    fn com<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| convert::array(py, &[3], self.link.com.as_slice().to_vec()))
    }
    #[getter]
    fn inertia<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            convert::dmatrix(
                py,
                &nalgebra::DMatrix::from_iterator(3, 3, self.link.inertia.iter().copied()),
            )
        })
    }

    fn __repr__(&self) -> PyResult<String> {
        guard(|| {
            Ok({
                let l = &self.link;
                format!(
                    "DHLink(a={}, alpha={}, d={}, theta={}, joint='{}', mass={})",
                    l.a,
                    l.alpha,
                    l.d,
                    l.theta,
                    l.joint.as_str(),
                    l.mass
                )
            })
        })
    }
}

fn pose_or_identity(obj: Option<&Bound<'_, PyAny>>, what: &str) -> PyResult<SE3> {
    match obj {
        Some(o) if !o.is_none() => {
            let m = convert::pose(o, what)?;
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
        _ => Ok(SE3::identity()),
    }
}

#[pymethods]
impl PyRobot {
    /// A robot from a list of DHLink rows.
    #[staticmethod]
    #[pyo3(signature = (links, convention="standard", base=None, tool=None, name=None))]
    fn from_dh(
        links: Vec<PyDHLink>,
        convention: &str,
        base: Option<&Bound<'_, PyAny>>,
        tool: Option<&Bound<'_, PyAny>>,
        name: Option<String>,
    ) -> PyResult<Self> {
        guard(|| {
            let mut table = DhTable::new(
                DhConvention::parse(convention).py()?,
                links.into_iter().map(|l| l.link).collect(),
            );
            table.base = pose_or_identity(base, "base")?;
            table.tool = pose_or_identity(tool, "tool")?;
            Ok(Self::new(
                table.to_model(name.as_deref().unwrap_or("dh_robot")).py()?,
            ))
        })
    }

    /// A robot from a DH table file (TOML or JSON; see the docs for the format).
    #[staticmethod]
    fn from_dh_file(path: std::path::PathBuf) -> PyResult<Self> {
        guard(|| {
            let (table, meta) = DhTable::from_file(&path).py()?;
            let stem = path
                .file_stem()
                .map(|s| s.to_string_lossy().to_string())
                .unwrap_or_else(|| "dh_robot".into());
            let mut model = table.to_model(meta.name.as_deref().unwrap_or(&stem)).py()?;
            if let Some(ee) = meta.end_effector {
                model.set_end_effector(&ee).py()?;
            }
            Ok(Self::new(model))
        })
    }

    /// A robot from a URDF file. `strict=True` refuses physically inconsistent inertias
    /// (otherwise they are accepted and listed in `warnings`); `friction=True` loads each
    /// joint's `<dynamics damping friction>` as viscous and symmetric Coulomb friction.
    #[staticmethod]
    #[pyo3(signature = (path, strict=false, friction=false))]
    fn from_urdf(path: std::path::PathBuf, strict: bool, friction: bool) -> PyResult<Self> {
        guard(|| {
            let opts = crate::model::urdf::UrdfOptions {
                strict_inertia: strict,
                friction,
            };
            Ok(Self::new(
                crate::model::urdf::from_file_with(&path, opts).py()?,
            ))
        })
    }

    /// A robot from URDF text (see `from_urdf`).
    #[staticmethod]
    #[pyo3(signature = (xml, strict=false, friction=false))]
    fn from_urdf_string(xml: &str, strict: bool, friction: bool) -> PyResult<Self> {
        guard(|| {
            let opts = crate::model::urdf::UrdfOptions {
                strict_inertia: strict,
                friction,
            };
            Ok(Self::new(
                crate::model::urdf::from_str_with(xml, opts).py()?,
            ))
        })
    }

    /// A built-in robot by name (see `denavit.models`).
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Self> {
        guard(|| match library::by_name(name) {
            Some(m) => Ok(Self::new(m.py()?)),
            None => Err(super::errors::to_py(crate::Error::InvalidParameter {
                what: "robot name".into(),
                message: format!(
                    "'{name}' is not built in (choose from {})",
                    library::NAMES.join(", ")
                ),
            })),
        })
    }

    /// The DH table as a list of dicts (a, alpha, d, theta, joint, name), or None for URDF robots.
    fn dh_table<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyList>>> {
        guard(|| {
            let m = self.model();
            let Some(t) = &m.dh else { return Ok(None) };
            let list = PyList::empty(py);
            for (i, l) in t.links.iter().enumerate() {
                let d = PyDict::new(py);
                d.set_item("a", l.a)?;
                d.set_item("alpha", l.alpha)?;
                d.set_item("d", l.d)?;
                d.set_item("theta", l.theta)?;
                d.set_item("joint", l.joint.as_str())?;
                d.set_item("name", &m.joint_names[i])?;
                d.set_item("mass", l.mass)?;
                list.append(d)?;
            }
            Ok(Some(list))
        })
    }

    /// The DH links as DHLink objects (None for URDF robots).
    fn dh_links(&self) -> PyResult<Option<Vec<PyDHLink>>> {
        guard(|| {
            Ok({
                self.model().dh.as_ref().map(|t| {
                    t.links
                        .iter()
                        .map(|l| PyDHLink { link: l.clone() })
                        .collect()
                })
            })
        })
    }

    /// Every A_i(q_i) of a DH robot, shape (dof, 4, 4) (base and tool not included).
    fn dh_a_matrices<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let m = self.model();
            let Some(t) = &m.dh else {
                return Err(InvalidParameterError::new_err(
                    "dh_a_matrices: this robot was not built from a DH table",
                ));
            };
            let q = convert::vector(q, "q", m.dof())?;
            let a = t.a_matrices(&q).py()?;
            let mut out = vec![0.0; 16 * a.len()];
            for (k, ai) in a.iter().enumerate() {
                se3_rows(ai, &mut out[16 * k..16 * (k + 1)]);
            }
            convert::array(py, &[a.len(), 4, 4], out)
        })
    }
}

getters! {
    const STUBS_ROBOT;
    class PyRobot as "Robot";
    section "robot:Robot";

    /// Number of degrees of freedom (length of q).
    dof: usize as "int" = |s| s.model().dof();

    /// The robot's name.
    name: String as "str" = |s| s.model().name.clone();

    /// Joint names in configuration order (`q[i]` moves `joint_names[i]`).
    joint_names: Vec<String> as "list[str]" = |s| s.model().joint_names.clone();

    /// Joint types ("revolute" / "prismatic"), in configuration order.
    joint_types: Vec<&'static str> as "list[str]" =
        |s| s.model().joint_types.iter().map(|t| t.as_str()).collect();

    /// Frame names (fk_all's keys).
    frame_names: Vec<String> as "list[str]" = |s| s.model().frame_names();

    /// Parent joint index of every joint (-1 for the world).
    parents: Vec<i64> as "list[int]" =
        |s| s.model().parents.iter().map(|p| p.map_or(-1, |x| x as i64)).collect();

    /// The default end-effector frame (settable).
    end_effector: String as "str" = |s| {
        let m = s.model();
        m.frames[m.end_effector].name.clone()
    };
    set fn set_end_effector(name: &str as "str") = |s| s.update_model(|m| m.set_end_effector(name));

    /// Gravity in world axes, m/s^2 (settable; default [0, 0, -9.81]).
    gravity<'py>(py): Bound<'py, PyAny> as "FloatArray" =
        |s| convert::array(py, &[3], s.model().gravity.as_slice().to_vec());
    set fn set_gravity(g: &Bound<'_, PyAny> as "ArrayLike") = |s| {
        let g = convert::vector(g, "gravity", 3)?;
        s.update_model(|m| m.set_gravity(Vector3::new(g[0], g[1], g[2])))
    };

    /// Lower position limits (dof,), -inf where unlimited.
    lower_limits<'py>(py): Bound<'py, PyAny> as "FloatArray" = |s| {
        let m = s.model();
        convert::array(py, &[m.dof()], m.lower_limits.clone())
    };

    /// Upper position limits (dof,), +inf where unlimited.
    upper_limits<'py>(py): Bound<'py, PyAny> as "FloatArray" = |s| {
        let m = s.model();
        convert::array(py, &[m.dof()], m.upper_limits.clone())
    };

    /// Velocity limits (dof,), +inf where unknown.
    velocity_limits<'py>(py): Bound<'py, PyAny> as "FloatArray" = |s| {
        let m = s.model();
        convert::array(py, &[m.dof()], m.velocity_limits.clone())
    };

    /// Effort limits (dof,), +inf where unknown.
    effort_limits<'py>(py): Bound<'py, PyAny> as "FloatArray" = |s| {
        let m = s.model();
        convert::array(py, &[m.dof()], m.effort_limits.clone())
    };

    /// Mimic relations read from a URDF, as (joint, mimicked, multiplier, offset); the joints are
    /// independent coordinates in q.
    mimic_joints: Vec<(String, String, f64, f64)> as "list[tuple[str, str, float, float]]" = |s| {
        let m = s.model();
        m.mimics
            .iter()
            .map(|x| {
                (
                    m.joint_names[x.joint].clone(),
                    m.joint_names[x.mimicked].clone(),
                    x.multiplier,
                    x.offset,
                )
            })
            .collect()
    };

    /// Total mass of the moving links, kg.
    total_mass: f64 as "float" = |s| s.model().total_mass();

    /// What the loader accepted but found suspicious (physically inconsistent inertias, ...).
    warnings: Vec<String> as "list[str]" = |s| s.model().warnings.iter().map(|w| w.to_string()).collect();

    /// The DH convention of a DH robot, "standard" or "modified"; None otherwise.
    dh_convention: Option<&'static str> as "Optional[str]" =
        |s| s.model().dh.as_ref().map(|t| t.convention.as_str());

    /// The base transform of a DH robot (4, 4); identity for URDF robots.
    base<'py>(py): Bound<'py, PyAny> as "FloatArray" = |s| {
        let m = s.model();
        let b = m.dh.as_ref().map_or(SE3::identity(), |t| t.base);
        convert::mat4(py, &b.to_homogeneous())
    };

    /// The tool transform of a DH robot (4, 4); identity for URDF robots.
    tool<'py>(py): Bound<'py, PyAny> as "FloatArray" = |s| {
        let m = s.model();
        let b = m.dh.as_ref().map_or(SE3::identity(), |t| t.tool);
        convert::mat4(py, &b.to_homogeneous())
    };
}

robot_methods! {
    section "robot";

    /// World pose (4, 4) of `frame` (default: the end effector); q of shape (N, dof) gives (N, 4, 4).
    stub "(self, q: ArrayLike, frame: Optional[str] = None, *, out: Optional[FloatArray] = None) -> FloatArray";
    #[pyo3(signature = (q, frame=None, *, out=None))]
    fn fk<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: Option<&str>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let model = self.model();
        let q = joint_rows(q, "q", model.dof())?;
        let f = model.frame_or_ee(frame).py()?;
        // batches: several configurations per vector (`simd`)
        if let Some(r) = self.fk_lanes(py, &model, &q, f, out)? {
            return Ok(r);
        }
        self.map_rows_in(py, model, &[&q], &[4, 4], out, move |m, d, ins, out| {
            // kinematics along the frame's support only (its joint and the ancestors)
            if let Some(j) = m.frames[f].parent {
                kinematics::forward_kinematics_support_unchecked(m, d, ins[0], j);
            }
            se3_rows(&kinematics::frame_placement(m, d, f), out);
            check_pose_finite(out)
        })
    }

    /// World pose of every frame: dict frame name -> (4, 4), or (N, 4, 4) for q of shape (N, dof).
    stub "(self, q: ArrayLike) -> dict[str, FloatArray]";
    fn fk_all<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
        let model = self.model();
        let q = joint_rows(q, "q", model.dof())?;
        let dict = PyDict::new(py);
        if !q.batched {
            // one small array per frame, written straight from the workspace
            return self.with_data(&model, |d| {
                kinematics::forward_kinematics_unchecked(&model, d, q.row(0));
                kinematics::update_frames(&model, d);
                for (f, t) in model.frames.iter().zip(&d.world_from_frame) {
                    let a = convert::fill_array(py, &[4, 4], |out| {
                        se3_rows(t, out);
                        check_pose_finite(out).py()
                    })?;
                    dict.set_item(&f.name, a)?;
                }
                Ok(dict)
            });
        }
        let all = self.frames_array(py, model.clone(), &q, None)?;
        for (k, f) in model.frames.iter().enumerate() {
            dict.set_item(&f.name, all.get_item((pyo3::types::PySlice::full(py), k))?)?;
        }
        Ok(dict)
    }

    /// World poses of all frames as one array (nframes, 4, 4) in `frame_names` order, or
    /// (N, nframes, 4, 4) for q of shape (N, dof): `fk_all` without the dict (the fast path,
    /// like reading Pinocchio's `data.oMf` after `framesForwardKinematics`).
    stub "(self, q: ArrayLike, *, out: Optional[FloatArray] = None) -> FloatArray";
    #[pyo3(signature = (q, *, out=None))]
    fn fk_frames<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        // the common call (one aligned float64 row): the model and the workspace under one
        // lock, nothing else (see `try_single`)
        let fast = self.try_single(|m, d| {
            let row = single_row(q, m.dof())?;
            Some(convert::fill_into(py, &[m.nframes(), 4, 4], out, &[row], |o| {
                frame_poses(m, d, row, o).py()
            }))
        });
        if let Some(Some(r)) = fast {
            return r;
        }
        let model = self.model();
        let q = joint_rows(q, "q", model.dof())?;
        self.frames_array(py, model, &q, out)
    }
}

#[pymethods]
impl PyRobot {
    fn __repr__(&self) -> PyResult<String> {
        guard(|| {
            Ok({
                let m = self.model();
                let mut s = format!(
                    "Robot('{}', dof={}, end_effector='{}'",
                    m.name,
                    m.dof(),
                    m.frames[m.end_effector].name
                );
                if let Some(t) = &m.dh {
                    s.push_str(&format!(", {} DH)\n", t.convention.as_str()));
                    // Shortest round-trip numbers (d = 0.15005 prints 0.15005); angles in
                    // radians, with degrees alongside for reading.
                    let angle = |x: f64| {
                        if x == 0.0 {
                            "0".to_string()
                        } else {
                            let deg = format!("{:.4}", x.to_degrees());
                            let deg = deg.trim_end_matches('0').trim_end_matches('.');
                            format!("{x} ({deg}deg)")
                        }
                    };
                    let mut rows = vec![[
                        "link".to_string(),
                        "a".into(),
                        "alpha".into(),
                        "d".into(),
                        "theta".into(),
                        "joint".into(),
                    ]];
                    for (i, l) in t.links.iter().enumerate() {
                        let how = if l.joint == JointType::Revolute {
                            "(q adds to theta)"
                        } else {
                            "(q adds to d)"
                        };
                        rows.push([
                            (i + 1).to_string(),
                            format!("{}", l.a),
                            angle(l.alpha),
                            format!("{}", l.d),
                            angle(l.theta),
                            format!("{} {how}", l.joint.as_str()),
                        ]);
                    }
                    let mut width = [0usize; 6];
                    for r in &rows {
                        for (w, c) in width.iter_mut().zip(r) {
                            *w = (*w).max(c.len());
                        }
                    }
                    for r in &rows {
                        s.push_str(&format!("  {:>w$}", r[0], w = width[0]));
                        for (c, w) in r[1..5].iter().zip(&width[1..5]) {
                            s.push_str(&format!("  {c:<w$}"));
                        }
                        s.push_str(&format!("  {}\n", r[5]));
                    }
                    s.pop();
                } else {
                    s.push_str(&format!(", joints={:?})", m.joint_names));
                }
                s
            })
        })
    }
}

#[pyfunction]
fn model_cartesian() -> PyResult<PyRobot> {
    guard(|| Ok(PyRobot::new(library::cartesian().py()?)))
}
#[pyfunction]
fn model_elbow_spherical_wrist(d1: f64, a2: f64, a3: f64, d6: f64) -> PyResult<PyRobot> {
    guard(|| {
        Ok(PyRobot::new(
            library::elbow_spherical_wrist(d1, a2, a3, d6).py()?,
        ))
    })
}
#[pyfunction]
fn model_stanford() -> PyResult<PyRobot> {
    guard(|| Ok(PyRobot::new(library::stanford().py()?)))
}
#[pyfunction]
fn model_ur5() -> PyResult<PyRobot> {
    guard(|| Ok(PyRobot::new(library::ur5().py()?)))
}
#[pyfunction]
fn model_planar_2r(l1: f64, l2: f64, m1: f64, m2: f64) -> PyResult<PyRobot> {
    guard(|| Ok(PyRobot::new(library::planar_2r(l1, l2, m1, m2).py()?)))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyRobot>()?;
    m.add_class::<PyDHLink>()?;
    m.add_function(wrap_pyfunction!(model_cartesian, m)?)?;
    m.add_function(wrap_pyfunction!(model_elbow_spherical_wrist, m)?)?;
    m.add_function(wrap_pyfunction!(super::actuators::model_puma560, m)?)?;
    m.add_function(wrap_pyfunction!(model_stanford, m)?)?;
    m.add_function(wrap_pyfunction!(model_ur5, m)?)?;
    m.add_function(wrap_pyfunction!(model_planar_2r, m)?)?;
    m.add("BUILTIN_NAMES", library::NAMES.to_vec())?;
    Ok(())
}
