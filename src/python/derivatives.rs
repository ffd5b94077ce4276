//! `Robot` methods for the derivatives of the dynamics, the joint-torque regressor and
//! identification: `inverse_dynamics_derivatives`, `forward_dynamics_derivatives`,
//! `inertial_parameters`, `regressor`, `identify` and the `Identification` class. Inputs are
//! `(dof,)` or `(N, dof)` like the other dynamics (through `map_joint_rows`, GIL released).

use super::convert;
use super::errors::{guard, DimensionError, IntoPyResult};
use super::robot::PyRobot;
use crate::algorithm::{derivatives, regressor};
use crate::{Data, Model};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::{PySlice, PyTuple};

/// The three `(dof, dof)` (or `(N, dof, dof)`) matrices of a `(3, dof, dof)` (or
/// `(N, 3, dof, dof)`) result, as a tuple of views.
fn split3<'py>(py: Python<'py>, r: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyTuple>> {
    let batched = r.getattr("ndim")?.extract::<usize>()? == 4;
    let part = |k: usize| -> PyResult<Bound<'py, PyAny>> {
        if batched {
            r.get_item((PySlice::full(py), k))
        } else {
            r.get_item(k)
        }
    };
    PyTuple::new(py, [part(0)?, part(1)?, part(2)?])
}

#[pymethods]
impl PyRobot {
    /// Analytic derivatives of inverse dynamics `tau = RNEA(q, v, a)` (gravity included):
    /// `(dtau_dq, dtau_dv, dtau_da)`, each (dof, dof) or (N, dof, dof); `dtau_da = D(q)`.
    #[pyo3(signature = (q, v, a))]
    fn inverse_dynamics_derivatives<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        a: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        guard(|| {
            let n = self.model().dof();
            let r = self.map_joint_rows(
                py,
                &[(q, "q"), (v, "v"), (a, "a")],
                None,
                &[3, n, n],
                None,
                |m: &Model, d: &mut Data, ins, out| {
                    d.ensure_derivatives(m.dof())?;
                    derivatives::rnea_derivatives_unchecked(m, d, ins[0], ins[1], ins[2]);
                    let dd = &d.derivatives;
                    derivatives::write_row_major3(n, [&dd.dtau_dq, &dd.dtau_dv, &dd.dtau_da], out);
                    Ok(())
                },
            )?;
            split3(py, &r)
        })
    }

    /// Analytic derivatives of forward dynamics `qddot = ABA(q, v, tau)`:
    /// `(dqdd_dq, dqdd_dv, dqdd_dtau)`, each (dof, dof) or (N, dof, dof); `dqdd_dtau = D^-1`.
    #[pyo3(signature = (q, v, tau))]
    fn forward_dynamics_derivatives<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        guard(|| {
            let n = self.model().dof();
            let r = self.map_joint_rows(
                py,
                &[(q, "q"), (v, "v"), (tau, "tau")],
                None,
                &[3, n, n],
                None,
                |m: &Model, d: &mut Data, ins, out| {
                    d.ensure_derivatives(m.dof())?;
                    derivatives::aba_derivatives_unchecked(m, d, ins[0], ins[1], ins[2])?;
                    let dd = &d.derivatives;
                    derivatives::write_row_major3(n, [&dd.ddq_dq, &dd.ddq_dv, &dd.ddq_dtau], out);
                    Ok(())
                },
            )?;
            split3(py, &r)
        })
    }

    /// The inertial parameters pi (10 per moving body, joint order): m, m c (3), and the
    /// rotational inertia about the joint frame's origin as xx, xy, yy, xz, yz, zz.
    fn inertial_parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            Ok(regressor::inertial_parameters(&self.model())
                .into_pyarray(py)
                .into_any())
        })
    }

    /// Joint-torque regressor Y(q, v, a) with Y pi = the rigid-body inverse dynamics (gravity
    /// included; without armature and friction), (dof, 10 dof) or (N, dof, 10 dof).
    #[pyo3(signature = (q, v, a, *, out=None))]
    fn regressor<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        a: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let n = self.model().dof();
            self.map_joint_rows(
                py,
                &[(q, "q"), (v, "v"), (a, "a")],
                None,
                &[n, 10 * n],
                out,
                |m: &Model, d: &mut Data, ins, out| {
                    d.ensure_regressor(m.dof())?;
                    regressor::regressor_unchecked(m, d, ins[0], ins[1], ins[2]);
                    convert::write_row_major(&d.derivatives.regressor, out);
                    Ok(())
                },
            )
        })
    }

    /// Identify the base inertial parameters from samples (rows of q, v, a, tau, each
    /// (N, dof)) by least squares on the stacked regressor, QR with column pivoting, after
    /// subtracting the robot's known actuator terms (armature a + friction) from tau.
    #[pyo3(signature = (q, v, a, tau, *, rank_tolerance=1e-8))]
    fn identify(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        v: &Bound<'_, PyAny>,
        a: &Bound<'_, PyAny>,
        tau: &Bound<'_, PyAny>,
        rank_tolerance: f64,
    ) -> PyResult<PyIdentification> {
        guard(|| {
            let model = self.model();
            let n = model.dof();
            let rows = [
                convert::rows(q, "q", n)?,
                convert::rows(v, "v", n)?,
                convert::rows(a, "a", n)?,
                convert::rows(tau, "tau", n)?,
            ];
            if let Some(r) = rows.iter().find(|r| r.rows != rows[0].rows) {
                return Err(DimensionError::new_err(format!(
                    "q, v, a and tau need the same number of rows (samples): {} and {}",
                    rows[0].rows, r.rows
                )));
            }
            let m: &Model = &model;
            let id = py.detach(|| {
                guard(|| {
                    regressor::identify(
                        m,
                        &rows[0].data,
                        &rows[1].data,
                        &rows[2].data,
                        &rows[3].data,
                        rank_tolerance,
                    )
                    .py()
                })
            })?;
            Ok(PyIdentification {
                robot: PyRobot::new((*model).clone()),
                id,
            })
        })
    }
}

/// The result of `Robot.identify`: base parameters, their map to the inertial parameters,
/// the fit's residual and conditioning, and `predict`.
#[pyclass(name = "Identification", module = "denavit._core", frozen)]
pub struct PyIdentification {
    /// The identified robot (its own workspaces, for `predict`).
    robot: PyRobot,
    id: regressor::Identification,
}

#[pymethods]
impl PyIdentification {
    /// (r,) the estimated base parameters beta = E pi.
    #[getter]
    fn base_parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| Ok(PyArray1::from_slice(py, &self.id.base_parameters)))
    }

    /// (r,) the independent columns of the regressor (entries of pi), ascending.
    #[getter]
    fn base_indices<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<usize>>> {
        guard(|| Ok(PyArray1::from_slice(py, &self.id.base_indices)))
    }

    /// (r, 10 dof) E with Y = Y[:, base_indices] E for every motion, so beta = E pi.
    #[getter]
    fn base_map<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| convert::dmatrix(py, &self.id.base_map))
    }

    /// (10 dof,) inertial parameters reproducing the identified torques (beta at
    /// base_indices, zero elsewhere; not physical).
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| Ok(PyArray1::from_vec(py, self.id.parameters())))
    }

    /// Root mean square of Y_b beta - tau over all samples and joints (N m).
    #[getter]
    fn residual(&self) -> PyResult<f64> {
        guard(|| Ok(self.id.residual))
    }

    /// Condition number of the stacked Y_b.
    #[getter]
    fn condition_number(&self) -> PyResult<f64> {
        guard(|| Ok(self.id.condition_number))
    }

    /// Number of samples used.
    #[getter]
    fn samples(&self) -> PyResult<usize> {
        guard(|| Ok(self.id.samples))
    }

    /// Predicted torques Y_b(q, v, a) beta + the actuator terms, (dof,) or (N, dof).
    fn predict<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        a: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let n = self.robot.model().dof();
            let id = &self.id;
            self.robot.map_joint_rows(
                py,
                &[(q, "q"), (v, "v"), (a, "a")],
                None,
                &[n],
                None,
                |m: &Model, d: &mut Data, ins, out| id.predict(m, d, ins[0], ins[1], ins[2], out),
            )
        })
    }

    fn __repr__(&self) -> PyResult<String> {
        guard(|| {
            Ok(format!(
                "Identification(base_parameters={}, samples={}, residual={:.3e}, condition_number={:.3e})",
                self.id.base_parameters.len(),
                self.id.samples,
                self.id.residual,
                self.id.condition_number
            ))
        })
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyIdentification>()?;
    Ok(())
}
