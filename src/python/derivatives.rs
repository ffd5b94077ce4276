//! `Robot` methods for the derivatives of the dynamics, the joint-torque regressor and
//! identification: `inverse_dynamics_derivatives`, `forward_dynamics_derivatives`,
//! `inertial_parameters`, `regressor`, `identify` and the `Identification` class. Inputs are
//! `(dof,)` or `(N, dof)` like the other dynamics (through `map_joint_rows`, GIL released).

use super::convert;
use super::declare::{getters, robot_methods};
use super::errors::{guard, DimensionError, IntoPyResult};
use super::robot::PyRobot;
use crate::algorithm::{derivatives, regressor};
use crate::{Data, Model};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// A derivative kernel: one row's `(q, v, a|tau)` into three row-major n x n outputs.
type Kernel3 = fn(&Model, &mut Data, &[f64], &[f64], &[f64], [&mut [f64]; 3]) -> crate::Result<()>;

fn rnea_kernel(
    m: &Model,
    d: &mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    out: [&mut [f64]; 3],
) -> crate::Result<()> {
    d.ensure_derivatives(m.dof())?;
    derivatives::rnea_derivatives_into(m, d, q, v, a, out);
    Ok(())
}

fn aba_kernel(
    m: &Model,
    d: &mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    out: [&mut [f64]; 3],
) -> crate::Result<()> {
    d.ensure_derivatives(m.dof())?;
    derivatives::aba_derivatives_into(m, d, q, v, tau, out)
}

/// `NumericalError` when a result is not finite (as `map_rows` checks every output).
fn check_finite(outs: [&[f64]; 3], item: usize, batched: bool) -> PyResult<()> {
    if outs.iter().all(|o| crate::linalg::all_finite(o)) {
        return Ok(());
    }
    let names = ["first", "second", "third"];
    for (o, name) in outs.iter().zip(names) {
        if let Some(k) = o.iter().position(|x| !x.is_finite()) {
            let at = if batched {
                format!("row {}, element {}", k / item.max(1), k % item.max(1))
            } else {
                format!("element {k}")
            };
            let what = if o[k].is_nan() {
                "is NaN"
            } else {
                "overflowed"
            };
            return Err(super::errors::to_py(crate::Error::Numerical {
                what: format!("{name} derivative matrix"),
                message: format!(
                    "{at} {what} (the input is outside what this computation can handle)"
                ),
            }));
        }
    }
    Ok(())
}

impl PyRobot {
    /// The shared body of the two derivative methods: inputs checked once (`(dof,)` or
    /// `(N, dof)` each), three output arrays allocated directly (`(dof, dof)` or
    /// `(N, dof, dof)`, C-contiguous, each its own) and written in place by `kernel`, a single
    /// call on the robot's pooled workspace, a batch on rayon's pool with the GIL released.
    fn derivatives3<'py>(
        &self,
        py: Python<'py>,
        named: [(&Bound<'py, PyAny>, &str); 3],
        kernel: Kernel3,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let model = self.model();
        let n = model.dof();
        let rows = [
            convert::rows(named[0].0, named[0].1, n)?,
            convert::rows(named[1].0, named[1].1, n)?,
            convert::rows(named[2].0, named[2].1, n)?,
        ];
        let batch = convert::batch_len(&rows)?;
        let item = n * n;
        let shape: &[usize] = match batch {
            None => &[n, n],
            Some(b) => &[b, n, n],
        };
        let m: &Model = &model;
        let (mut a1, mut a2) = (None, None);
        let a0 = convert::fill_array(py, shape, |o0| {
            a1 = Some(convert::fill_array(py, shape, |o1| {
                a2 = Some(convert::fill_array(py, shape, |o2| {
                    match batch {
                        None => {
                            let (q, v, x) = (rows[0].row(0), rows[1].row(0), rows[2].row(0));
                            guard(|| {
                                self.with_data(m, |d| kernel(m, d, q, v, x, [o0, o1, o2]))
                                    .py()
                            })?;
                        }
                        Some(_) => {
                            let ins: [(&[f64], usize); 3] = std::array::from_fn(|k| {
                                let r = &rows[k];
                                (if r.batched { &*r.data } else { r.row(0) }, n)
                            });
                            let outs = [&mut *o0, &mut *o1, &mut *o2];
                            py.detach(|| {
                                guard(|| {
                                    derivatives::for_each_row3(m, &ins, outs, item, |m, d, i, o| {
                                        kernel(m, d, i[0], i[1], i[2], o)
                                    })
                                    .py()
                                })
                            })?;
                        }
                    }
                    check_finite([o0, o1, o2], item, batch.is_some())
                })?);
                Ok(())
            })?);
            Ok(())
        })?;
        match (a1, a2) {
            (Some(a1), Some(a2)) => PyTuple::new(py, [a0, a1, a2]),
            _ => Err(DimensionError::new_err(
                "internal: derivative outputs missing",
            )),
        }
    }
}

robot_methods! {
    section "derivatives";

    /// Analytic (dtau_dq, dtau_dv, dtau_da) of inverse dynamics (gravity included, as
    /// Pinocchio's computeRNEADerivatives); each (dof, dof) or (N, dof, dof); dtau_da = D(q).
    stub "(self, q: ArrayLike, v: ArrayLike, a: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]";
    #[pyo3(signature = (q, v, a))]
    fn inverse_dynamics_derivatives<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        a: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        self.derivatives3(py, [(q, "q"), (v, "v"), (a, "a")], rnea_kernel)
    }

    /// Analytic (dqdd_dq, dqdd_dv, dqdd_dtau) of forward dynamics (as Pinocchio's
    /// computeABADerivatives); each (dof, dof) or (N, dof, dof); dqdd_dtau = D(q)^-1.
    stub "(self, q: ArrayLike, v: ArrayLike, tau: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]";
    #[pyo3(signature = (q, v, tau))]
    fn forward_dynamics_derivatives<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        self.derivatives3(py, [(q, "q"), (v, "v"), (tau, "tau")], aba_kernel)
    }

    /// (10 dof,) pi: per moving body (joint order) m, m c (3), and the rotational inertia
    /// about the joint frame's origin in its axes as xx, xy, yy, xz, yz, zz.
    stub "(self) -> FloatArray";
    fn inertial_parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(regressor::inertial_parameters(&self.model())
            .into_pyarray(py)
            .into_any())
    }

    array fn regressor = batch::Regressor;

    /// Base inertial parameters from samples (rows of (N, dof) q, v, a, tau), the robot's own
    /// actuator terms (armature, friction: known, not identified) subtracted from tau first, by least
    /// squares on the stacked regressor (QR with column pivoting; columns with |R_kk| <=
    /// rank_tolerance |R_00| are dependent).
    stub "(self, q: ArrayLike, v: ArrayLike, a: ArrayLike, tau: ArrayLike, *, rank_tolerance: float = 1e-8) -> Identification";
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

getters! {
    const STUBS_IDENTIFICATION;
    class PyIdentification as "Identification";
    section "derivatives:Identification";

    /// Root mean square of Y_b beta - tau over all samples and joints (N m).
    residual: f64 as "float" = |s| s.id.residual;

    /// Condition number of the stacked Y_b.
    condition_number: f64 as "float" = |s| s.id.condition_number;

    /// Number of samples used.
    samples: usize as "int" = |s| s.id.samples;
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
