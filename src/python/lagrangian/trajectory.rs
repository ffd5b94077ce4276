//! The `JointTrajectory` class: cubic and quintic joint-space polynomials.

use super::super::convert;
use super::super::declare::getters;
use super::super::errors::{guard, DimensionError, IntoPyResult};
use crate::simulation::{BoundaryState, JointTrajectory};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// A joint-space polynomial trajectory (cubic or quintic) from t0 to tf; outside the interval it
/// holds the end values.
#[pyclass(name = "JointTrajectory", module = "denavit._core", frozen)]
pub struct PyJointTrajectory {
    pub tr: JointTrajectory,
}

pub(super) fn opt_vec(obj: Option<&Bound<'_, PyAny>>, what: &str, n: usize) -> PyResult<Vec<f64>> {
    match obj.filter(|o| !o.is_none()) {
        Some(o) => convert::vector(o, what, n),
        None => Ok(vec![0.0; n]),
    }
}

pub(super) fn endpoints(
    q0: &Bound<'_, PyAny>,
    q1: &Bound<'_, PyAny>,
) -> PyResult<(Vec<f64>, Vec<f64>)> {
    let (a, shape) = convert::to_f64_array(q0, "q0")?;
    if shape.len() != 1 {
        return Err(DimensionError::new_err("q0: expected a 1-D array"));
    }
    let b = convert::vector(q1, "q1", a.len())?;
    Ok((a, b))
}

getters! {
    const STUBS_JOINT_TRAJECTORY;
    class PyJointTrajectory as "JointTrajectory";
    section "lagrangian/trajectory:JointTrajectory";

    /// Start time.
    t0: f64 as "float" = |s| s.tr.interval().0;

    /// End time.
    tf: f64 as "float" = |s| s.tr.interval().1;

    /// Number of joints.
    dof: usize as "int" = |s| s.tr.dof();
}

#[pymethods]
impl PyJointTrajectory {
    /// The cubic from q0 to q1 over [t0, tf] with end velocities v0, v1 (default 0).
    #[staticmethod]
    #[pyo3(signature = (q0, q1, t0, tf, v0=None, v1=None))]
    fn cubic(
        q0: &Bound<'_, PyAny>,
        q1: &Bound<'_, PyAny>,
        t0: f64,
        tf: f64,
        v0: Option<&Bound<'_, PyAny>>,
        v1: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        guard(|| {
            let (a, b) = endpoints(q0, q1)?;
            let n = a.len();
            let tr = JointTrajectory::cubic_with_velocities(
                &a,
                &b,
                &opt_vec(v0, "v0", n)?,
                &opt_vec(v1, "v1", n)?,
                t0,
                tf,
            )
            .py()?;
            Ok(Self { tr })
        })
    }
    /// The quintic from q0 to q1 over [t0, tf] with end velocities and accelerations (default 0).
    #[staticmethod]
    #[pyo3(signature = (q0, q1, t0, tf, v0=None, v1=None, a0=None, a1=None))]
    #[allow(clippy::too_many_arguments)]
    fn quintic(
        q0: &Bound<'_, PyAny>,
        q1: &Bound<'_, PyAny>,
        t0: f64,
        tf: f64,
        v0: Option<&Bound<'_, PyAny>>,
        v1: Option<&Bound<'_, PyAny>>,
        a0: Option<&Bound<'_, PyAny>>,
        a1: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        guard(|| {
            let (a, b) = endpoints(q0, q1)?;
            let n = a.len();
            let (v0, v1) = (opt_vec(v0, "v0", n)?, opt_vec(v1, "v1", n)?);
            let (a0, a1) = (opt_vec(a0, "a0", n)?, opt_vec(a1, "a1", n)?);
            let tr = JointTrajectory::quintic_between(
                &BoundaryState {
                    q: &a,
                    v: &v0,
                    a: &a0,
                },
                &BoundaryState {
                    q: &b,
                    v: &v1,
                    a: &a1,
                },
                t0,
                tf,
            )
            .py()?;
            Ok(Self { tr })
        })
    }
    /// (q, qd, qdd) at time(s) t: each (n,) for a scalar t, (N, n) for an array of N times.
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        guard(|| {
            // a Python or numpy scalar is read first: numpy's ascontiguousarray makes 0-d arrays 1-d
            let (ts, shape) = match t.extract::<f64>() {
                Ok(x) => (vec![x], vec![]),
                Err(_) => convert::to_f64_array(t, "t")?,
            };
            if shape.len() > 1 {
                return Err(DimensionError::new_err(
                    "t: expected a scalar or a 1-D array",
                ));
            }
            let n = self.tr.dof();
            let len = n.saturating_mul(ts.len());
            let (mut q, mut v, mut a) = (
                convert::alloc(len, "q(t)")?,
                convert::alloc(len, "qd(t)")?,
                convert::alloc(len, "qdd(t)")?,
            );
            for (s, &time) in ts.iter().enumerate() {
                if !time.is_finite() {
                    return Err(super::super::errors::NonFiniteError::new_err(format!(
                        "t[{s}] is not finite"
                    )));
                }
                let r = s * n..(s + 1) * n;
                self.tr
                    .evaluate(time, &mut q[r.clone()], &mut v[r.clone()], &mut a[r]);
            }
            let shape_out = if shape.is_empty() {
                vec![n]
            } else {
                vec![ts.len(), n]
            };
            PyTuple::new(
                py,
                [
                    convert::array(py, &shape_out, q)?,
                    convert::array(py, &shape_out, v)?,
                    convert::array(py, &shape_out, a)?,
                ],
            )
        })
    }
    /// Polynomial coefficients in s = t - t0, lowest degree first, shape (n, 6).
    #[getter]
    fn coefficients<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let n = self.tr.dof();
            convert::array(
                py,
                &[n, 6],
                (0..n).flat_map(|i| self.tr.coefficients(i)).collect(),
            )
        })
    }
    fn __repr__(&self) -> PyResult<String> {
        guard(|| {
            let (a, b) = self.tr.interval();
            Ok(format!(
                "JointTrajectory(dof={}, t0={a}, tf={b})",
                self.tr.dof()
            ))
        })
    }
}
