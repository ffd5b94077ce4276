//! `Robot.ik` (numeric, single or batched with the GIL released) and `Robot.ik_all` (closed
//! forms), with their result classes `IkResult` and `IkSolutions`.

use super::args::Int;
use super::convert;
use super::declare::robot_methods;
use super::errors::{guard, DimensionError, IntoPyResult, InvalidParameterError};
use super::ik_geo::PyIkFree;
use super::robot::PyRobot;
use crate::algorithm::ik::{check_batch, ik_batch_from, IkAxes, IkOptions, IkReport, IkResult};
use crate::algorithm::ik_closed::{
    closed_form_solver, ik_closed_form, ClosedFormSolver, ClosedFormTarget,
};
use crate::algorithm::ik_explain::explain_batch;
use crate::spatial::SE3;
use nalgebra::{Matrix3, Vector3};
use numpy::{IntoPyArray, PyArray1};
use pyo3::exceptions::PyMemoryError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyList, PyString};

/// The result of `Robot.ik`: scalars for one target, arrays (and a list of statuses) for N.
#[pyclass(name = "IkResult", module = "denavit._core", frozen)]
pub struct PyIkResult {
    /// The solution or the best pose found: (dof,) or (N, dof).
    #[pyo3(get)]
    q: Py<PyAny>,
    /// Whether the solve converged: bool or (N,) bool array.
    #[pyo3(get)]
    success: Py<PyAny>,
    /// "converged", "not_converged", "unreachable" or "singular" (a list of N for a batch).
    #[pyo3(get)]
    status: Py<PyAny>,
    /// Iterations over all attempts: int or (N,) int array.
    #[pyo3(get)]
    iterations: Py<PyAny>,
    /// Attempts made (1 + restarts used): int or (N,) int array.
    #[pyo3(get)]
    attempts: Py<PyAny>,
    /// |p* - p(q)| in m: float or (N,) array.
    #[pyo3(get)]
    position_error: Py<PyAny>,
    /// Rotation angle of R* R(q)^T in rad: float or (N,) array.
    #[pyo3(get)]
    orientation_error: Py<PyAny>,
    /// Why the target was not reached ("" when converged): outside the workspace or only
    /// outside the joint limits (a list of N for a batch). See `crate::algorithm::ik_explain`.
    #[pyo3(get)]
    detail: Py<PyAny>,
    batched: bool,
}

#[pymethods]
impl PyIkResult {
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        guard(|| {
            if self.batched {
                let n = self.status.bind(py).len()?;
                let ok: usize = self.success.bind(py).call_method0("sum")?.extract()?;
                return Ok(format!("IkResult(N={n}, converged={ok})"));
            }
            Ok(format!(
                "IkResult(status='{}', q={}, iterations={}, position_error={:.3e}, \
                 orientation_error={:.3e})",
                self.status.bind(py).str()?,
                self.q.bind(py).str()?,
                self.iterations.bind(py).str()?,
                self.position_error.bind(py).extract::<f64>()?,
                self.orientation_error.bind(py).extract::<f64>()?,
            ))
        })
    }
}

/// The result of `Robot.ik_all`: every closed-form solution.
#[pyclass(name = "IkSolutions", module = "denavit._core", frozen)]
pub struct PyIkSolutions {
    /// (k, dof) array of solutions (k = 0 when unreachable).
    #[pyo3(get)]
    pub(super) solutions: Py<PyAny>,
    /// (k,) bool array: each solution inside every joint limit.
    #[pyo3(get)]
    pub(super) within_limits: Py<PyAny>,
    /// "ok", "singular" or "unreachable".
    #[pyo3(get)]
    pub(super) status: String,
    /// For a family of solutions, the `IkFree` record (joints, direction, fixed combination);
    /// else None.
    #[pyo3(get)]
    pub(super) free: Option<Py<PyIkFree>>,
    /// A sentence on the singularity or the reason the target is unreachable ("" when ok).
    #[pyo3(get)]
    pub(super) detail: String,
    /// The solver used: "spherical_wrist", "three_parallel", "two_intersecting", "two_parallel",
    /// "general_6r", "cartesian" or "planar_2r".
    #[pyo3(get)]
    pub(super) solver: String,
}

#[pymethods]
impl PyIkSolutions {
    fn __len__(&self, py: Python<'_>) -> PyResult<usize> {
        guard(|| self.solutions.bind(py).len())
    }
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        guard(|| {
            let free = match &self.free {
                Some(f) => f.bind(py).repr()?.to_string(),
                None => "None".into(),
            };
            Ok(format!(
                "IkSolutions(status='{}', solver='{}', k={}, free={free})",
                self.status,
                self.solver,
                self.__len__(py)?,
            ))
        })
    }
}

const OPTION_NAMES: [&str; 9] = [
    "max_iterations",
    "restarts",
    "seed",
    "position_tolerance",
    "orientation_tolerance",
    "tol",
    "respect_limits",
    "initial_damping",
    "unreachable_residual",
];

fn parse_axes(axes: &Bound<'_, PyAny>) -> PyResult<IkAxes> {
    if let Ok(s) = axes.cast::<PyString>() {
        return IkAxes::parse(s.to_str()?).py();
    }
    match axes.extract::<Vec<usize>>() {
        Ok(rows) => Ok(IkAxes::Rows(rows)),
        Err(_) => Err(InvalidParameterError::new_err(
            "axes: expected 'all', 'position', 'orientation' or a list of rows 0..5",
        )),
    }
}

fn parse_options(
    axes: &Bound<'_, PyAny>,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<IkOptions> {
    let mut o = IkOptions {
        axes: parse_axes(axes)?,
        ..IkOptions::default()
    };
    if let Some(kw) = kwargs {
        for (k, v) in kw.iter() {
            let key: String = k.extract()?;
            match key.as_str() {
                "max_iterations" => {
                    o.max_iterations = v.extract::<Int>()?.to_usize("max_iterations")?
                }
                "restarts" => o.restarts = v.extract::<Int>()?.to_usize("restarts")?,
                "seed" => o.seed = v.extract::<Int>()?.to_u64("seed")?,
                "position_tolerance" => o.position_tolerance = v.extract()?,
                "orientation_tolerance" => o.orientation_tolerance = v.extract()?,
                "tol" => {
                    let t: f64 = v.extract()?;
                    o.position_tolerance = t;
                    o.orientation_tolerance = t;
                }
                "respect_limits" => o.respect_limits = v.extract()?,
                "initial_damping" => o.initial_damping = v.extract()?,
                "unreachable_residual" => o.unreachable_residual = v.extract()?,
                _ => {
                    let near = crate::error::close_matches(&key, OPTION_NAMES.iter().copied());
                    let hint = if near.is_empty() {
                        String::new()
                    } else {
                        format!(" (did you mean: {}?)", near.join(", "))
                    };
                    return Err(InvalidParameterError::new_err(format!(
                        "ik: unknown option '{key}'{hint}; options are {}",
                        OPTION_NAMES.join(", ")
                    )));
                }
            }
        }
    }
    o.check().py()?;
    Ok(o)
}

/// Targets as poses, and whether the input was a stack. A 3-vector (or (N, 3)) is a position
/// with identity rotation; `position_ok` says whether that is allowed.
fn parse_targets(target: &Bound<'_, PyAny>, position_ok: bool) -> PyResult<(Vec<SE3>, bool, bool)> {
    let src = convert::pose_source(target)?;
    let (d, shape) = convert::to_f64_array(&src, "target")?;
    if let Some(k) = d.iter().position(|x| !x.is_finite()) {
        return Err(super::errors::NonFiniteError::new_err(format!(
            "target: element {k} is not finite ({})",
            d[k]
        )));
    }
    let pose = |c: &[f64]| {
        SE3::new(
            Matrix3::new(c[0], c[1], c[2], c[4], c[5], c[6], c[8], c[9], c[10]),
            Vector3::new(c[3], c[7], c[11]),
        )
    };
    let position = |c: &[f64]| SE3::new(Matrix3::identity(), Vector3::new(c[0], c[1], c[2]));
    let need_position = || {
        if position_ok {
            Ok(())
        } else {
            Err(DimensionError::new_err("target: a position (3,) needs axes='position' (or rows within 0..2); give a (4, 4) pose otherwise"))
        }
    };
    // the list of targets has the batch's size: allocated fallibly
    let reserve = |n: usize| -> PyResult<Vec<SE3>> {
        let mut v = Vec::new();
        v.try_reserve_exact(n).map_err(|_| {
            pyo3::exceptions::PyMemoryError::new_err(format!(
                "target: cannot allocate {n} poses ({} bytes)",
                n.saturating_mul(std::mem::size_of::<SE3>())
            ))
        })?;
        Ok(v)
    };
    // a homogeneous transform's last row is [0, 0, 0, 1]; anything else is not a pose
    let last_row = |k: usize, c: &[f64], batched: bool| -> PyResult<()> {
        let ok = [0.0, 0.0, 0.0, 1.0]
            .iter()
            .zip(&c[12..16])
            .all(|(e, x)| (x - e).abs() <= 1e-9);
        if ok {
            return Ok(());
        }
        let at = if batched {
            format!("row {k}: ")
        } else {
            String::new()
        };
        Err(InvalidParameterError::new_err(format!(
            "{at}target: the last row of a 4x4 pose must be [0, 0, 0, 1], got {:?}",
            &c[12..16]
        )))
    };
    match shape.as_slice() {
        [4, 4] => {
            last_row(0, &d, false)?;
            Ok((vec![pose(&d)], false, false))
        }
        [n, 4, 4] => {
            let mut v = reserve(*n)?;
            for (k, c) in d.chunks(16).take(*n).enumerate() {
                last_row(k, c, true)?;
                v.push(pose(c));
            }
            Ok((v, true, false))
        }
        [3] => {
            need_position()?;
            Ok((vec![position(&d)], false, true))
        }
        [n, 3] => {
            need_position()?;
            let mut v = reserve(*n)?;
            v.extend(d.chunks(3).take(*n).map(position));
            Ok((v, true, true))
        }
        _ => Err(DimensionError::new_err(format!(
            "target: expected a (4, 4) pose, (N, 4, 4) poses, or with axes='position' (3,) / (N, 3) positions, got {}",
            convert::shape_str(&shape)
        ))),
    }
}

/// Solve a stack of targets in chunks, releasing the GIL for each and, between chunks, calling
/// `progress(done, total)` and checking for Ctrl-C. Target `i` keeps random stream `i`
/// (`ik_batch_from`), so the chunking changes nothing in the results. All inputs are checked
/// before the first chunk, so a bad target never costs the work before it.
fn solve_batch(
    py: Python<'_>,
    m: &crate::Model,
    targets: &[SE3],
    q0: Option<&[f64]>,
    frame: usize,
    opt: &IkOptions,
    progress: Option<&Bound<'_, PyAny>>,
) -> PyResult<Vec<IkResult>> {
    let total = targets.len();
    let per_target = check_batch(m, targets, q0, frame, opt).py()?;
    let n = m.dof();
    // At most 100 reports; chunks of at least one target per core, unless that would give
    // fewer than 10 reports (small batches are quick whatever the split).
    let chunk = total
        .div_ceil(100)
        .max(crate::parallel::num_threads())
        .min(total.div_ceil(10))
        .max(1);
    if total == 0 {
        if let Some(p) = progress {
            p.call1((0, 0))?;
        }
        return Ok(Vec::new());
    }
    let mut results = Vec::new();
    results
        .try_reserve_exact(total)
        .map_err(|_| PyMemoryError::new_err(format!("ik: cannot hold {total} results")))?;
    for a in (0..total).step_by(chunk) {
        let b = (a + chunk).min(total);
        let starts = q0.map(|q| if per_target { &q[a * n..b * n] } else { q });
        let part = py.detach(|| ik_batch_from(m, &targets[a..b], starts, frame, opt, a).py())?;
        results.extend(part);
        if let Some(p) = progress {
            p.call1((b, total))?;
        }
        py.check_signals()?;
    }
    Ok(results)
}

fn position_only(axes: &IkAxes) -> bool {
    match axes {
        IkAxes::Position => true,
        IkAxes::Rows(r) => r.iter().all(|i| *i < 3),
        _ => false,
    }
}

robot_methods! {
    section "ik";

    /// Numeric inverse kinematics (Levenberg-Marquardt with adaptive damping, joint limits and
    /// seeded random restarts). `target`: a (4, 4) pose, an object with a 4x4 `.A`
    /// (spatialmath SE3), a (3,) position with `axes="position"`, or a stack (N, 4, 4) / (N, 3)
    /// solved in parallel with the GIL released. `q0`: (dof,) or (N, dof) starts; None starts at
    /// random. `progress(done, total)`: for a stack, called on the calling thread (GIL held)
    /// after each chunk of targets (10 to 100 reports for N >= 10), counts increasing to N; an
    /// exception it raises stops the solve and propagates (as does Ctrl-C). Options (keywords):
    /// max_iterations=100,
    /// restarts=50, seed=0, position_tolerance=1e-10, orientation_tolerance=1e-10 (or tol=...),
    /// respect_limits=True, initial_damping=1e-3, unreachable_residual=1e-6.
    stub "(self, target: Any, q0: Optional[ArrayLike] = None, frame: Optional[str] = None, axes: Union[str, Sequence[int], None] = None, progress: Optional[Callable[[int, int], Any]] = None, *, max_iterations: int = 100, restarts: int = 50, seed: int = 0, position_tolerance: float = 1e-10, orientation_tolerance: float = 1e-10, tol: Optional[float] = None, respect_limits: bool = True, initial_damping: float = 1e-3, unreachable_residual: float = 1e-6) -> IkResult";
    #[pyo3(signature = (target, q0=None, frame=None, axes=None, progress=None, **options))]
    #[allow(clippy::too_many_arguments)]
    fn ik<'py>(
        &self,
        py: Python<'py>,
        target: &Bound<'py, PyAny>,
        q0: Option<&Bound<'py, PyAny>>,
        frame: Option<&str>,
        axes: Option<&Bound<'py, PyAny>>,
        progress: Option<&Bound<'py, PyAny>>,
        options: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<PyIkResult> {
        let model = self.model();
        let all = PyString::new(py, "all").into_any();
        let opt = parse_options(axes.unwrap_or(&all), options)?;
        let (targets, batched, _) = parse_targets(target, position_only(&opt.axes))?;
        let f = model.frame_or_ee(frame).py()?;
        let n = model.dof();
        let starts = match q0 {
            Some(q) if !q.is_none() => {
                let r = convert::rows(q, "q0", n)?;
                if r.batched && (!batched || r.rows != targets.len()) {
                    return Err(DimensionError::new_err(format!(
                        "q0: {} rows for {} targets",
                        r.rows,
                        targets.len()
                    )));
                }
                Some(r.data.into_owned())
            }
            _ => None,
        };
        let progress = progress.filter(|p| !p.is_none());
        if let Some(p) = progress {
            if !p.is_callable() {
                return Err(InvalidParameterError::new_err(
                    "progress must be a callable progress(done, total) or None",
                ));
            }
        }
        let m: &crate::Model = &model;
        if !batched {
            let mut r = [self
                .with_data(m, |d| {
                    crate::algorithm::ik::ik(m, d, &targets[0], starts.as_deref(), f, &opt)
                })
                .py()?];
            let detail = py
                .detach(|| explain_batch(m, &targets, f, &opt, &mut r))
                .py()?
                .remove(0);
            let [r] = r;
            let rep = &r.report;
            return Ok(PyIkResult {
                q: convert::array(py, &[n], r.q.clone())?.unbind(),
                success: PyBool::new(py, rep.success())
                    .to_owned()
                    .into_any()
                    .unbind(),
                status: PyString::new(py, rep.status.as_str()).into_any().unbind(),
                iterations: rep.iterations.into_pyobject(py)?.into_any().unbind(),
                attempts: rep.attempts.into_pyobject(py)?.into_any().unbind(),
                position_error: PyFloat::new(py, rep.position_error).into_any().unbind(),
                orientation_error: PyFloat::new(py, rep.orientation_error).into_any().unbind(),
                detail: PyString::new(py, &detail).into_any().unbind(),
                batched: false,
            });
        }
        let mut results = solve_batch(py, m, &targets, starts.as_deref(), f, &opt, progress)?;
        let details = py
            .detach(|| explain_batch(m, &targets, f, &opt, &mut results))
            .py()?;
        let k = results.len();
        let q: Vec<f64> = results.iter().flat_map(|r| r.q.iter().copied()).collect();
        let column = |x: &dyn Fn(&IkReport) -> f64| {
            let v: Vec<f64> = results.iter().map(|r| x(&r.report)).collect();
            v.into_pyarray(py).into_any().unbind()
        };
        let count = |x: &dyn Fn(&IkReport) -> usize| {
            let v: Vec<i64> = results.iter().map(|r| x(&r.report) as i64).collect();
            v.into_pyarray(py).into_any().unbind()
        };
        let success: Vec<bool> = results.iter().map(|r| r.report.success()).collect();
        let statuses = PyList::new(py, results.iter().map(|r| r.report.status.as_str()))?;
        Ok(PyIkResult {
            q: convert::array(py, &[k, n], q)?.unbind(),
            success: PyArray1::from_vec(py, success).into_any().unbind(),
            status: statuses.into_any().unbind(),
            iterations: count(&|r| r.iterations),
            attempts: count(&|r| r.attempts),
            position_error: column(&|r| r.position_error),
            orientation_error: column(&|r| r.orientation_error),
            detail: PyList::new(py, details)?.into_any().unbind(),
            batched: true,
        })
    }

    /// Every closed-form IK solution of `frame` (default: the end effector) for `target`: a (4, 4)
    /// pose (or an object with `.A`), or a (3,) position for PPP and planar 2R arms. Six-joint
    /// chains are solved from their geometry, the joint axes as lines in space, whatever the model
    /// was loaded from (standard or modified DH, URDF): a spherical wrist at either end
    /// (solver "spherical_wrist", revolute or prismatic third joint), three parallel axes
    /// ("three_parallel", the UR family), or any other six revolute joints by the general-6R
    /// eigenproblem (every real solution, at most 16; solver "two_intersecting" or "two_parallel"
    /// when two successive axes meet or are parallel, else "general_6r"). `locked={name or index:
    /// value}` fixes chain joints until six remain; joints off the chain take `q_rest` (default
    /// zeros). PPP and planar 2R models keep their DH closed forms ("cartesian", "planar_2r").
    /// Returns `IkSolutions` (`solutions` (k, dof), `within_limits`, `status` "ok" / "singular"
    /// / "unreachable", `solver`, `free`). InvalidParameterError when no closed form applies,
    /// naming the geometry, or naming the joints to lock.
    stub "(self, target: Any, frame: Optional[str] = None, locked: Optional[dict[Union[str, int], float]] = None, q_rest: Optional[ArrayLike] = None) -> IkSolutions";
    #[pyo3(signature = (target, frame=None, locked=None, q_rest=None))]
    fn ik_all<'py>(
        &self,
        py: Python<'py>,
        target: &Bound<'py, PyAny>,
        frame: Option<&str>,
        locked: Option<&Bound<'py, PyDict>>,
        q_rest: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<PyIkSolutions> {
        let model = self.model();
        // a (4, 4) float64 pose on a chain of more than 3 joints: the geometric path without the
        // general target parser (ik_geo.rs; anything else goes through parse_targets below)
        if model.dof() > 3 {
            if let Some(pose) = super::ik_geo::pose44(target) {
                let f = model.frame_or_ee(frame).py()?;
                let opts = super::ik_geo::options(&model, locked, q_rest)?;
                return self.with_data(&model, |d| {
                    super::ik_geo::solve(py, &model, d, &pose, f, &opts)
                });
            }
        }
        let (t, batched, is_position) = parse_targets(target, true)?;
        if batched {
            return Err(DimensionError::new_err(
                "ik_all takes one target; loop over a stack",
            ));
        }
        let f = model.frame_or_ee(frame).py()?;
        let dh_form = model.dof() <= 3
            && matches!(
                closed_form_solver(&model),
                Ok(ClosedFormSolver::Cartesian | ClosedFormSolver::Planar2R)
            );
        if !dh_form && !is_position {
            let opts = super::ik_geo::options(&model, locked, q_rest)?;
            return self.with_data(&model, |d| {
                super::ik_geo::solve(py, &model, d, &t[0], f, &opts)
            });
        }
        if locked.is_some() || q_rest.is_some() {
            return Err(InvalidParameterError::new_err(
                "locked= and q_rest= apply to six-joint chains solved from their geometry",
            ));
        }
        let goal = if is_position {
            ClosedFormTarget::Position(t[0].trans)
        } else {
            ClosedFormTarget::Pose(t[0])
        };
        let r = self
            .with_data(&model, |d| ik_closed_form(&model, d, &goal, f))
            .py()?;
        let n = model.dof();
        let k = r.solutions.len();
        let flat: Vec<f64> = r.solutions.iter().flat_map(|s| s.iter().copied()).collect();
        let free = match &r.free {
            Some(free) => Some(super::ik_geo::free_text(py, n, &free.to_string())?),
            None => None,
        };
        Ok(PyIkSolutions {
            solutions: convert::array(py, &[k, n], flat)?.unbind(),
            within_limits: PyArray1::from_vec(py, r.within_limits.clone())
                .into_any()
                .unbind(),
            status: r.status.as_str().to_string(),
            free,
            detail: r.detail.clone(),
            solver: r.solver.as_str().to_string(),
        })
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyIkResult>()?;
    m.add_class::<PyIkSolutions>()?;
    Ok(())
}
