//! The `SimulationResult` class: a simulated motion.

use super::super::convert;
use super::super::declare::getters;
use super::super::errors::guard;
use crate::simulation::Trajectory;
use pyo3::prelude::*;

/// A simulated motion: times t (S,), positions q and velocities v (S, n), applied torques tau
/// (S, n), total energy K + V (S,).
#[pyclass(name = "SimulationResult", module = "denavit._core", frozen)]
pub struct PySimulationResult {
    pub(super) tr: Trajectory,
    pub(super) method: &'static str,
}

getters! {
    const STUBS_SIMULATION_RESULT;
    class PySimulationResult as "SimulationResult";
    section "lagrangian/simulation_result:SimulationResult";

    /// Forward-dynamics evaluations.
    evaluations: usize as "int" = |s| s.tr.evaluations;

    /// Rejected steps (adaptive method).
    rejected: usize as "int" = |s| s.tr.rejected;

    /// ``"rk4"`` or ``"dopri5"``.
    method: &'static str as "str" = |s| s.method;
}

#[pymethods]
impl PySimulationResult {
    /// Sample times (s).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| convert::array(py, &[self.tr.len()], self.tr.t.clone()))
    }
    /// Joint positions, (S, n).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| convert::array(py, &[self.tr.len(), self.tr.dof], self.tr.q.clone()))
    }
    /// Joint velocities, (S, n).
    #[getter]
    fn v<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| convert::array(py, &[self.tr.len(), self.tr.dof], self.tr.qd.clone()))
    }
    /// Torques applied at the samples, (S, n).
    #[getter]
    fn tau<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| convert::array(py, &[self.tr.len(), self.tr.dof], self.tr.tau.clone()))
    }
    /// Total mechanical energy K + V at the samples (J).
    #[getter]
    fn energy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| convert::array(py, &[self.tr.len()], self.tr.energy.clone()))
    }
    fn __len__(&self) -> PyResult<usize> {
        guard(|| Ok(self.tr.len()))
    }
    fn __repr__(&self) -> PyResult<String> {
        guard(|| {
            Ok(format!(
                "SimulationResult(method='{}', samples={}, dof={}, evaluations={})",
                self.method,
                self.tr.len(),
                self.tr.dof,
                self.tr.evaluations
            ))
        })
    }
}
