//! The `Coupling` class (the result of a coupling analysis) and `Robot.coupling`.

use super::super::args::Int;
use super::super::convert;
use super::super::declare::getters;
use super::super::errors::{guard, IntoPyResult};
use super::super::robot::PyRobot;
use crate::lagrangian::coupling::{analyze_model, CouplingOptions};
use crate::lagrangian::Coupling;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The result of a coupling analysis (indices 0-based; ``str()`` prints a summary with the
/// notes' 1-based names).
#[pyclass(name = "Coupling", module = "denavit._core", frozen)]
pub struct PyCoupling {
    pub c: Coupling,
}

getters! {
    const STUBS_COUPLING;
    class PyCoupling as "Coupling";
    section "lagrangian/coupling:Coupling";

    /// Some equation has a Coriolis term c_ijk qd_i qd_j with i != j.
    has_coriolis: bool as "bool" = |s| s.c.has_coriolis;

    /// Some equation has a centrifugal term c_iik qd_i^2.
    has_centrifugal: bool as "bool" = |s| s.c.has_centrifugal;

    /// D(q) is diagonal at every sample.
    inertia_diagonal: bool as "bool" = |s| s.c.inertia_diagonal;

    /// D does not depend on q.
    inertia_constant: bool as "bool" = |s| s.c.inertia_constant;

    /// Some phi_k depends on another joint's coordinate.
    gravity_coupled: bool as "bool" = |s| s.c.gravity_coupled;

    /// Each equation involves only its own joint.
    decoupled: bool as "bool" = |s| s.c.decoupled;

    /// (i, j, k) of every c_ijk that is not identically zero.
    nonzero_christoffel: Vec<(usize, usize, usize)> as "list[tuple[int, int, int]]" = |s| s.c.nonzero_christoffel.clone();

    /// The relative tolerance used.
    tol: f64 as "float" = |s| s.c.tol;

    /// Number of sampled configurations.
    samples: usize as "int" = |s| s.c.samples;

    /// Parallelogram only: m3 l2 lc3 - m4 l1 lc4 (kg m^2); None otherwise.
    decoupling_condition: Option<f64> as "Optional[float]" = |s| s.c.decoupling_condition;

    /// Per equation k: a Coriolis term is present.
    coriolis_in_equation: Vec<bool> as "list[bool]" = |s| s.c.coriolis_in_equation.clone();

    /// Per equation k: a centrifugal term is present.
    centrifugal_in_equation: Vec<bool> as "list[bool]" = |s| s.c.centrifugal_in_equation.clone();

    /// (k, j), k < j, of off-diagonal inertia entries that are not identically zero.
    inertia_coupling: Vec<(usize, usize)> as "list[tuple[int, int]]" = |s| s.c.inertia_coupling.clone();

    /// (k, j), k != j, where phi_k depends on q_j.
    gravity_coupling: Vec<(usize, usize)> as "list[tuple[int, int]]" = |s| s.c.gravity_coupling.clone();

    /// Number of coordinates.
    dof: usize as "int" = |s| s.c.dof;
}

#[pymethods]
impl PyCoupling {
    /// Parallelogram only: ``{parameter: value}`` changes that satisfy the condition.
    #[getter]
    fn balancing<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let d = PyDict::new(py);
            for (k, v) in &self.c.balancing {
                d.set_item(k, v)?;
            }
            Ok(d)
        })
    }
    /// max over samples |c_ijk|, shape (n, n, n).
    #[getter]
    fn max_abs_christoffel<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let n = self.c.dof;
            convert::array(py, &[n, n, n], self.c.max_abs_christoffel.clone())
        })
    }
    /// All fields as a plain dict (JSON-ready).
    fn to_dict<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let py = slf.py();
            let d = PyDict::new(py);
            for name in [
                "has_coriolis",
                "has_centrifugal",
                "inertia_diagonal",
                "inertia_constant",
                "gravity_coupled",
                "decoupled",
                "nonzero_christoffel",
                "tol",
                "samples",
                "decoupling_condition",
                "balancing",
                "coriolis_in_equation",
                "centrifugal_in_equation",
                "inertia_coupling",
                "gravity_coupling",
            ] {
                d.set_item(name, slf.getattr(name)?)?;
            }
            Ok(d)
        })
    }
    fn __str__(&self) -> PyResult<String> {
        guard(|| Ok(self.c.to_string()))
    }
    fn __repr__(&self) -> PyResult<String> {
        guard(|| {
            Ok(format!(
            "Coupling(has_coriolis={}, has_centrifugal={}, inertia_diagonal={}, inertia_constant={}, gravity_coupled={}, decoupled={}, nonzero_christoffel={:?}, tol={:e}{})",
            py_bool(self.c.has_coriolis),
            py_bool(self.c.has_centrifugal),
            py_bool(self.c.inertia_diagonal),
            py_bool(self.c.inertia_constant),
            py_bool(self.c.gravity_coupled),
            py_bool(self.c.decoupled),
            self.c.nonzero_christoffel,
            self.c.tol,
            match self.c.decoupling_condition {
                Some(v) => format!(", decoupling_condition={v:e}"),
                None => String::new(),
            }
        ))
        })
    }
}

pub(super) fn py_bool(b: bool) -> &'static str {
    if b {
        "True"
    } else {
        "False"
    }
}

#[pymethods]
impl PyRobot {
    /// Coupling analysis of the robot's equations of motion: ``D`` (CRBA), ``c_ijk`` (analytic
    /// dD/dq), ``phi`` (RNEA) and ``dphi/dq`` (4th-order differences, ~1e-12) sampled at
    /// ``samples`` seeded configurations within the joint limits (``[-pi, pi]`` where a joint is
    /// unlimited), relative tolerance ``tol``.
    #[pyo3(
        signature = (samples=Int::Small(32), tol=1e-9, seed=Int::Small(0)),
        text_signature = "($self, samples=32, tol=1e-9, seed=0)"
    )]
    fn coupling(&self, py: Python<'_>, samples: Int, tol: f64, seed: Int) -> PyResult<PyCoupling> {
        guard(|| {
            let samples = samples.to_usize("samples")?;
            let seed = seed.to_u64("seed")?;
            let model = self.model();
            let opts = CouplingOptions {
                samples,
                tol,
                seed,
                ..Default::default()
            };
            let c = py.detach(|| analyze_model(&model, &opts).py())?;
            Ok(PyCoupling { c })
        })
    }
}
