//! `Robot.jacobian`, `jacobian_dot`, `analytic_jacobian`, `manipulability` (batched over
//! (N, dof)), `singularity` (a `SingularityReport`), `find_singularity` and
//! `manipulability_scan`.

use super::args::Int;
use super::convert;
use super::declare::{getters, robot_methods};
use super::errors::{guard, IntoPyResult, InvalidParameterError};
use super::robot::PyRobot;
use crate::algorithm::jacobian::{
    frame_jacobian_at_unchecked, frame_jacobian_dot_unchecked, EulerConvention, Reference,
};
use crate::algorithm::kinematics::forward_kinematics_unchecked;
use crate::algorithm::singularity::{self as sing, Axes, SearchOptions, SingularityReport};
use crate::algorithm::{analytic_jacobian, jacobian};
use crate::{Data, Model};
use nalgebra::Matrix6xX;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rayon::prelude::*;

/// `axes`: "all", "position", "orientation", or a list of row indices (0-2 linear, 3-5 angular).
pub(super) fn parse_axes(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Axes> {
    let Some(o) = obj else { return Ok(Axes::All) };
    if o.is_none() {
        return Ok(Axes::All);
    }
    if let Ok(s) = o.extract::<String>() {
        return Axes::parse(&s).py();
    }
    match o.extract::<Vec<i64>>() {
        Ok(v) => {
            if let Some(x) = v.iter().find(|&&x| !(0..6).contains(&x)) {
                return Err(InvalidParameterError::new_err(format!(
                    "invalid axes: row {x} is not an index in 0..5 (0-2 linear, 3-5 angular)"
                )));
            }
            Axes::from_rows(&v.iter().map(|&x| x as usize).collect::<Vec<_>>()).py()
        }
        Err(_) => Axes::parse(&format!("{o}")).py(),
    }
}

/// Run `f` with the world-axes... Jacobian buffer of `d` taken out (so `d` stays borrowable).
fn with_jac<R>(d: &mut Data, f: impl FnOnce(&mut Data, &mut Matrix6xX<f64>) -> R) -> R {
    let mut j = std::mem::replace(&mut d.jacobian, Matrix6xX::zeros(0));
    let r = f(d, &mut j);
    d.jacobian = j;
    r
}

impl PyRobot {
    /// A (6, dof) Jacobian per row of `q` ((dof,) or (N, dof)) through the row mapper:
    /// `kernel(model, data, q_row, j)` fills the workspace's Jacobian buffer `j`, which is then
    /// written row-major into the output.
    fn map_jacobian_rows<'py>(
        &self,
        py: Python<'py>,
        model: &std::sync::Arc<Model>,
        q: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
        kernel: impl Fn(&Model, &mut Data, &[f64], &mut Matrix6xX<f64>) -> crate::Result<()>
            + Sync
            + Send,
    ) -> PyResult<Bound<'py, PyAny>> {
        let item = [6, model.dof()];
        self.map_joint_rows_in(
            py,
            model,
            &[(q, "q")],
            None,
            &item,
            out,
            move |m, d, ins, out| {
                with_jac(d, |d, j| {
                    kernel(m, d, ins[0], j)?;
                    convert::write_row_major(j, out);
                    Ok(())
                })
            },
        )
    }
}

/// The singularity report of a configuration (see `Robot.singularity`).
#[pyclass(name = "SingularityReport", module = "denavit._core", frozen)]
pub struct PySingularityReport {
    pub(super) report: SingularityReport,
    pub(super) joint_names: Vec<String>,
    /// Numerical rank (singular values above `tol`).
    #[pyo3(get)]
    rank: usize,
    /// The absolute rank tolerance used.
    #[pyo3(get)]
    tol: f64,
    /// Whether the rank is below min(rows, dof).
    #[pyo3(get)]
    is_singular: bool,
    /// Yoshikawa manipulability (product of the singular values).
    #[pyo3(get)]
    manipulability: f64,
    /// sigma_max / sigma_min (inf at an exact singularity).
    #[pyo3(get)]
    condition_number: f64,
    /// The analysed frame's name.
    #[pyo3(get)]
    frame: String,
    /// The rank of the selected rows at generic configurations.
    #[pyo3(get)]
    generic_rank: usize,
    /// The length L (m) the linear rows were divided by for the verdict (1 with a given tol).
    #[pyo3(get)]
    characteristic_length: f64,
}

getters! {
    const STUBS_SINGULARITY_REPORT;
    class PySingularityReport as "SingularityReport";
    section "jacobian:SingularityReport";

    /// Plain words per lost direction, e.g. "translation along [0.00, 0.71, 0.71]".
    lost_descriptions: Vec<String> as "list[str]" = |s| s.report.lost_descriptions.clone();

    /// "wrist", "elbow", "shoulder" (6-joint arms on all rows, from the causes),
    /// "translational", "rotational", "mixed" (otherwise), or "none" when not singular.
    kind: &'static str as "str" = |s| s.report.kind.as_str();

    /// Every kind that applies, primary first (empty when not singular).
    kinds: Vec<&'static str> as "list[str]" = |s| s.report.kinds.iter().map(|k| k.as_str()).collect();

    /// Plain-words explanations of a wrist / elbow / shoulder kind (aligned axes, the
    /// direction the wrist centre cannot move).
    notes: Vec<String> as "list[str]" = |s| s.report.note_strings();

    /// The selected task rows (0-2 linear, 3-5 angular).
    rows: Vec<usize> as "list[int]" = |s| s.report.rows.clone();
}

#[pymethods]
impl PySingularityReport {
    /// Singular values of the selected Jacobian rows, descending, shape (min(rows, dof),).
    #[getter]
    fn singular_values<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let s = &self.report.singular_values;
            convert::array(py, &[s.len()], s.clone())
        })
    }
    /// Unit task directions the frame cannot move in, shape (rows, k).
    #[getter]
    fn lost_directions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| convert::dmatrix(py, &self.report.lost_directions))
    }
    /// Orthonormal joint velocities that do not move the frame, shape (dof, m).
    #[getter]
    fn self_motions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| convert::dmatrix(py, &self.report.self_motions))
    }
    /// The selected rows of the world Jacobian, shape (rows, dof).
    #[getter]
    fn jacobian<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| convert::dmatrix(py, &self.report.jacobian))
    }
    /// The spherical wrist used for the wrist/elbow/shoulder decoupling: dict with `arm`,
    /// `wrist` (joint names) and `centre` (3,), or None.
    #[getter]
    fn spherical_wrist<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        guard(|| {
            let Some(w) = &self.report.spherical_wrist else {
                return Ok(None);
            };
            let d = PyDict::new(py);
            let names = |j: &[usize; 3]| -> Vec<String> {
                j.iter()
                    .map(|&i| self.joint_names.get(i).cloned().unwrap_or_default())
                    .collect()
            };
            d.set_item("arm", names(&w.arm))?;
            d.set_item("wrist", names(&w.wrist))?;
            d.set_item(
                "centre",
                convert::array(py, &[3], w.centre.as_slice().to_vec())?,
            )?;
            Ok(Some(d))
        })
    }
    /// The report as a dict of plain Python values (for JSON).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let r = &self.report;
            let d = PyDict::new(py);
            d.set_item("frame", &self.frame)?;
            d.set_item("rows", r.rows.clone())?;
            d.set_item("singular_values", r.singular_values.clone())?;
            d.set_item("rank", r.rank)?;
            d.set_item("tol", r.tol)?;
            d.set_item("is_singular", r.is_singular)?;
            d.set_item("manipulability", r.manipulability)?;
            d.set_item(
                "condition_number",
                if r.condition_number.is_finite() {
                    Some(r.condition_number)
                } else {
                    None
                },
            )?;
            d.set_item("kind", r.kind.as_str())?;
            d.set_item("kinds", self.kinds()?)?;
            let cols = |m: &nalgebra::DMatrix<f64>| -> Vec<Vec<f64>> {
                m.column_iter()
                    .map(|c| c.iter().copied().collect())
                    .collect()
            };
            d.set_item("lost_directions", cols(&r.lost_directions))?;
            d.set_item("lost_descriptions", r.lost_descriptions.clone())?;
            d.set_item("notes", r.note_strings())?;
            d.set_item("self_motions", cols(&r.self_motions))?;
            d.set_item("generic_rank", r.generic_rank)?;
            d.set_item("characteristic_length", r.characteristic_length)?;
            d.set_item("structural_directions", cols(&r.structural_directions))?;
            d.set_item(
                "causes",
                r.causes
                    .iter()
                    .map(|c| {
                        let e = PyDict::new(py);
                        e.set_item("joints", c.joints.clone())?;
                        e.set_item("relation", c.relation.as_str())?;
                        e.set_item("text", c.to_string())?;
                        Ok(e)
                    })
                    .collect::<PyResult<Vec<_>>>()?,
            )?;
            Ok(d)
        })
    }
    fn __str__(&self) -> PyResult<String> {
        guard(|| {
            Ok(format!(
                "singularity report of frame '{}'\n{}",
                self.frame, self.report
            )
            .trim_end()
            .to_string())
        })
    }
    fn __repr__(&self) -> PyResult<String> {
        guard(|| {
            Ok(format!(
                "SingularityReport(frame='{}', rank={}, is_singular={}, kind='{}')",
                self.frame,
                self.report.rank,
                if self.report.is_singular {
                    "True"
                } else {
                    "False"
                },
                self.report.kind.as_str()
            ))
        })
    }
}

impl PySingularityReport {
    fn new(model: &Model, report: SingularityReport) -> Self {
        Self {
            frame: model.frames[report.frame].name.clone(),
            joint_names: model.joint_names.clone(),
            rank: report.rank,
            tol: report.tol,
            is_singular: report.is_singular,
            manipulability: report.manipulability,
            condition_number: report.condition_number,
            generic_rank: report.generic_rank,
            characteristic_length: report.characteristic_length,
            report,
        }
    }
}

robot_methods! {
    section "jacobian";

    /// Geometric Jacobian (6, dof) of `frame` (default: the end effector), rows [linear; angular],
    /// in `reference`: "world" (frame-origin velocity and angular velocity in world axes; the
    /// notes' J, Pinocchio LOCAL_WORLD_ALIGNED), "local" (the same in the frame's axes,
    /// Pinocchio LOCAL) or "spatial" (velocity of the point at the world origin, Pinocchio
    /// WORLD). q of shape (N, dof) gives (N, 6, dof).
    stub "(self, q: ArrayLike, frame: Optional[str] = None, reference: str = \"world\", *, out: Optional[FloatArray] = None) -> FloatArray";
    #[pyo3(signature = (q, frame=None, reference="world", *, out=None))]
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: Option<&str>,
        reference: &str,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let model = self.model();
        let f = model.frame_or_ee(frame).py()?;
        let r = Reference::parse(reference).py()?;
        self.map_jacobian_rows(py, &model, q, out, move |m, d, q, j| {
            // kinematics along the frame's support only
            frame_jacobian_at_unchecked(m, d, q, f, r, j);
            Ok(())
        })
    }

    /// Time derivative of the Jacobian, dJ/dt (6, dof), at (q, qdot), same references as
    /// `jacobian`; batched over (N, dof).
    stub "(self, q: ArrayLike, qdot: ArrayLike, frame: Optional[str] = None, reference: str = \"world\", *, out: Optional[FloatArray] = None) -> FloatArray";
    #[pyo3(signature = (q, qdot, frame=None, reference="world", *, out=None))]
    fn jacobian_dot<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qdot: &Bound<'py, PyAny>,
        frame: Option<&str>,
        reference: &str,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let model = self.model();
        let n = model.dof();
        let f = model.frame_or_ee(frame).py()?;
        let r = Reference::parse(reference).py()?;
        let ins = [(q, "q"), (qdot, "qdot")];
        self.map_joint_rows_in(py, &model, &ins, None, &[6, n], out, move |m, d, ins, out| {
            forward_kinematics_unchecked(m, d, ins[0]);
            let mut j = std::mem::replace(&mut d.jacobian_dot, Matrix6xX::zeros(0));
            frame_jacobian_dot_unchecked(m, d, ins[1], f, r, &mut j);
            convert::write_row_major(&j, out);
            d.jacobian_dot = j;
            Ok(())
        })
    }

    /// Analytic Jacobian (6, dof): rows d/dt of the frame origin (world) and of the orientation
    /// angles of `representation` ("rpy": R = Rz(y) Ry(p) Rx(r), angles [r, p, y]; "zyz":
    /// R = Rz(a) Ry(b) Rz(c)). Raises NumericalError at a representation singularity (pitch =
    /// +-pi/2 for rpy, b = 0 or pi for zyz). Batched over (N, dof).
    stub "(self, q: ArrayLike, frame: Optional[str] = None, representation: str = \"rpy\", *, out: Optional[FloatArray] = None) -> FloatArray";
    #[pyo3(signature = (q, frame=None, representation="rpy", *, out=None))]
    fn analytic_jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: Option<&str>,
        representation: &str,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let model = self.model();
        let f = model.frame_or_ee(frame).py()?;
        let c = EulerConvention::parse(representation).py()?;
        self.map_jacobian_rows(py, &model, q, out, move |m, d, q, j| {
            analytic_jacobian(m, d, q, f, c, j)?;
            Ok(())
        })
    }

    /// Manipulability of the `axes` rows ("all", "position", "orientation" or a list of rows)
    /// of the world Jacobian by `method` (the Robotics Toolbox's definitions): "yoshikawa"
    /// sqrt(det(J J^T)) (the product of the singular values; sqrt(det(J^T J)) when there are
    /// fewer joints than rows, where the Toolbox gives 0), "invcondition" sigma_min / sigma_max, "minsingular" sigma_min,
    /// "asada" lambda_min / lambda_max of (J^+T M J^+) on the rows; a float, or (N,) for q
    /// (N, dof).
    stub "(self, q: ArrayLike, frame: Optional[str] = None, axes: Union[str, Sequence[int], None] = None, method: str = \"yoshikawa\") -> Any";
    #[pyo3(signature = (q, frame=None, axes=None, method="yoshikawa"))]
    fn manipulability<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: Option<&str>,
        axes: Option<&Bound<'py, PyAny>>,
        method: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let f = self.model().frame_or_ee(frame).py()?;
        let rows = parse_axes(axes)?.rows();
        let method = sing::ManipulabilityMethod::parse(method).py()?;
        self.map_joint_rows(py, &[(q, "q")], None, &[], None, move |m, d, ins, out| {
            out[0] = sing::manipulability_measure_unchecked(m, d, ins[0], f, &rows, method)?;
            Ok(())
        })
    }

    /// Singularity report at a configuration q (dof,): singular values (descending), rank
    /// with the tolerance used (default 1e-8 * sigma_max), is_singular, manipulability,
    /// condition number, lost directions, self-motions and the kind. `axes` selects task rows:
    /// "all", "position", "orientation" or a list of row indices (0-2 linear, 3-5 angular).
    /// For q (N, dof): a list of N reports, computed in parallel with the GIL released.
    stub "(self, q: ArrayLike, frame: Optional[str] = None, axes: Union[str, Sequence[int], None] = None, tol: Optional[float] = None) -> Any";
    #[pyo3(signature = (q, frame=None, axes=None, tol=None))]
    fn singularity<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: Option<&str>,
        axes: Option<&Bound<'py, PyAny>>,
        tol: Option<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let model = self.model();
        let q = convert::rows(q, "q", model.dof())?;
        let f = model.frame_or_ee(frame).py()?;
        let axes = parse_axes(axes)?;
        if !q.batched {
            let r = self
                .with_data(&model, |d| {
                    sing::singularity(&model, d, q.row(0), f, &axes, tol)
                })
                .py()?;
            return Ok(Bound::new(py, PySingularityReport::new(&model, r))?.into_any());
        }
        let m: &Model = &model;
        // In blocks: the Rust reports of one block at a time (bounded memory; the Python
        // list raises MemoryError itself), and Ctrl-C is seen between blocks.
        const BLOCK: usize = 1024;
        let list = PyList::empty(py);
        for a in (0..q.rows).step_by(BLOCK) {
            let b = (a + BLOCK).min(q.rows);
            convert::check_headroom("singularity", a, q.rows)?;
            let reports: Vec<crate::Result<SingularityReport>> = py.detach(|| {
                crate::parallel::install(|| {
                    (a..b)
                        .into_par_iter()
                        .map_init(
                            || Data::new(m),
                            |d, i| sing::singularity(m, d, q.row(i), f, &axes, tol),
                        )
                        .collect()
                })
            });
            for (i, r) in (a..b).zip(reports) {
                let r = r.map_err(|e| e.in_row(i)).py()?;
                list.append(PySingularityReport::new(m, r))?;
            }
            py.check_signals()?;
        }
        Ok(list.into_any())
    }

    /// Singularity search from q: a nearby configuration within the joint limits minimising
    /// the smallest singular value of the `axes` rows. Returns a dict with `q`, `sigma_min`,
    /// `iterations`, `converged` (singular by the report's tolerance) and `report`.
    stub "(self, q: ArrayLike, frame: Optional[str] = None, axes: Union[str, Sequence[int], None] = None, tol: Optional[float] = None, max_iterations: int = 200, max_step: float = 0.3) -> dict[str, Any]";
    #[pyo3(
        signature = (q, frame=None, axes=None, tol=None, max_iterations=Int::Small(200), max_step=0.3),
        text_signature = "($self, q, frame=None, axes=None, tol=None, max_iterations=200, max_step=0.3)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn find_singularity<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: Option<&str>,
        axes: Option<&Bound<'py, PyAny>>,
        tol: Option<f64>,
        max_iterations: Int,
        max_step: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let max_iterations = max_iterations.to_usize("max_iterations")?;
        let model = self.model();
        let q = convert::vector(q, "q", model.dof())?;
        let f = model.frame_or_ee(frame).py()?;
        let axes = parse_axes(axes)?;
        if !(max_step.is_finite() && max_step > 0.0) {
            return Err(crate::Error::InvalidParameter {
                what: "max_step".into(),
                message: format!("{max_step} must be finite and > 0"),
            })
            .py();
        }
        let opts = SearchOptions {
            max_iterations,
            max_step,
            tol,
        };
        let res = self
            .with_data(&model, |d| {
                sing::find_singularity(&model, d, &q, f, &axes, &opts)
            })
            .py()?;
        let d = PyDict::new(py);
        d.set_item("q", convert::array(py, &[res.q.len()], res.q.clone())?)?;
        d.set_item("sigma_min", res.sigma_min)?;
        d.set_item("iterations", res.iterations)?;
        d.set_item("converged", res.converged)?;
        d.set_item("report", PySingularityReport::new(&model, res.report))?;
        Ok(d)
    }

    /// Manipulability scan over a grid of one or two joints (names or indices), the others
    /// fixed at q. `ranges` [(lo, hi), ...] defaults to the joint limits ([-pi, pi] or [-1, 1] m
    /// where unlimited). `progress(done, total)` is called after each grid row (GIL held; the
    /// scan itself runs without it); an exception it raises stops the scan and propagates, as
    /// does Ctrl-C. Returns a dict:
    /// `joints` (names), `values` (list of (grid,) arrays), `manipulability` and
    /// `inverse_condition` ((grid,) or (grid, grid), first joint along axis 0), `loci`
    /// ((L, njoints) singular configurations found on the grid lines).
    stub "(self, q: ArrayLike, joints: Sequence[Union[int, str]], grid: int = 50, ranges: Optional[Sequence[tuple[float, float]]] = None, frame: Optional[str] = None, axes: Union[str, Sequence[int], None] = None, progress: Optional[Any] = None) -> dict[str, Any]";
    #[pyo3(
        signature = (q, joints, grid=Int::Small(50), ranges=None, frame=None, axes=None, progress=None),
        text_signature = "($self, q, joints, grid=50, ranges=None, frame=None, axes=None, progress=None)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn manipulability_scan<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        joints: &Bound<'py, PyAny>,
        grid: Int,
        ranges: Option<Vec<(f64, f64)>>,
        frame: Option<&str>,
        axes: Option<&Bound<'py, PyAny>>,
        progress: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let grid = grid.to_usize("grid")?;
        let model = self.model();
        let q = convert::vector(q, "q", model.dof())?;
        let f = model.frame_or_ee(frame).py()?;
        let axes = parse_axes(axes)?;
        let mut js = Vec::new();
        for item in joints.try_iter()? {
            let item = item?;
            if let Ok(i) = item.extract::<Int>() {
                js.push(i.to_usize("joints")?);
            } else {
                let name: String = item.extract()?;
                js.push(model.joint_index(&name).py()?);
            }
        }
        // The scan runs with the GIL released; the callback (and the Ctrl-C check) take it
        // back once per grid row, and an exception stops the scan.
        let progress = progress.filter(|p| !p.is_none()).map(Bound::unbind);
        let mut cb_err: Option<PyErr> = None;
        let res = py.detach(|| {
            let mut cb = |a: usize, n: usize| {
                Python::attach(|py| {
                    let called = match &progress {
                        Some(p) => p.bind(py).call1((a, n)).map(drop),
                        None => Ok(()),
                    };
                    called.and_then(|_| py.check_signals()).map_err(|e| {
                        cb_err = Some(e);
                        crate::Error::InvalidParameter {
                            what: "progress".into(),
                            message: "the callback raised".into(),
                        }
                    })
                })
            };
            self.with_data(&model, |d| {
                sing::manipulability_scan(
                    &model,
                    d,
                    &q,
                    f,
                    &axes,
                    &js,
                    ranges.as_deref(),
                    grid,
                    &mut cb,
                )
            })
        });
        if let Some(e) = cb_err {
            return Err(e);
        }
        let res = res.py()?;
        let shape: Vec<usize> = if js.len() == 2 {
            vec![grid, grid]
        } else {
            vec![grid]
        };
        let d = PyDict::new(py);
        let names: Vec<String> = js.iter().map(|&j| model.joint_names[j].clone()).collect();
        d.set_item("joints", names)?;
        let vals = PyList::empty(py);
        for v in &res.values {
            vals.append(convert::array(py, &[v.len()], v.clone())?)?;
        }
        d.set_item("values", vals)?;
        d.set_item(
            "manipulability",
            convert::array(py, &shape, res.manipulability)?,
        )?;
        d.set_item(
            "inverse_condition",
            convert::array(py, &shape, res.inverse_condition)?,
        )?;
        let nl = res.loci.len();
        d.set_item(
            "loci",
            convert::array(
                py,
                &[nl, js.len()],
                res.loci.into_iter().flatten().collect(),
            )?,
        )?;
        Ok(d)
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PySingularityReport>()?;
    super::singularity::register(m)?;
    m.add("DEFAULT_RELATIVE_TOL", sing::DEFAULT_RELATIVE_TOL)?;
    let _ = jacobian::REPRESENTATION_SINGULARITY_TOL;
    Ok(())
}
