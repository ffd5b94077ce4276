//! Bindings for `crate::lagrangian`: the `PlanarElbow` systems, the `Coupling` result (and the
//! sample-based analysis Python systems and robots use), `JointTrajectory`, `simulate` with its
//! `SimulationResult`, and the drive comparison. Inputs accept one row `(n,)` or a batch
//! `(N, n)` where the Robot methods do.

use super::convert::{self, Rows};
use super::errors::{guard, DimensionError, IntoPyResult, InvalidParameterError};
use super::robot::PyRobot;
use crate::lagrangian::coupling::{
    analyze_model, analyze_samples, CouplingOptions, CouplingSample,
};
use crate::lagrangian::planar_elbow::{compare_drives as compare, default_motion};
use crate::lagrangian::simulate::{
    dopri5, rk4, AdaptiveOptions, JointTrajectory, ModelPlant, Plant, Trajectory,
};
use crate::lagrangian::{Christoffel, Coupling, Drive, LagrangianSystem, PlanarElbow};
use nalgebra::{DMatrix, DVector};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

/// Evaluate `f(rows, out)` per row of the inputs (unbatched inputs broadcast); returns `item`
/// shaped output, `(N, *item)` when any input is batched, and a float for a scalar item.
fn map<'py>(
    py: Python<'py>,
    inputs: &[&Rows],
    item: &[usize],
    f: impl Fn(&[&[f64]], &mut [f64]) -> crate::Result<()>,
) -> PyResult<Bound<'py, PyAny>> {
    let out_len: usize = item.iter().product();
    let batch = convert::batch_len(inputs)?;
    let (batched, n) = (batch.is_some(), batch.unwrap_or(1));
    let mut out = convert::alloc(n.checked_mul(out_len).unwrap_or(usize::MAX), "output")?;
    let stop = crate::parallel::Interrupt::new();
    guard(|| {
        for s in 0..n {
            if s % 1024 == 0 {
                stop.poll().py()?;
            }
            let rows: Vec<&[f64]> = inputs
                .iter()
                .map(|r| r.row(if r.batched { s } else { 0 }))
                .collect();
            f(&rows, &mut out[s * out_len..(s + 1) * out_len]).py()?;
        }
        Ok(())
    })?;
    if !batched && item.is_empty() {
        return Ok(out[0].into_pyobject(py)?.into_any());
    }
    convert::array(py, &convert::out_shape(batched, n, item), out)
}

fn params(obj: Option<&Bound<'_, PyAny>>, what: &str) -> PyResult<Option<Vec<f64>>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(None);
    };
    let (data, shape) = convert::to_f64_array(obj, what)?;
    if shape.len() != 1 {
        return Err(DimensionError::new_err(format!(
            "{what}: expected a 1-D sequence, got shape {}",
            convert::shape_str(&shape)
        )));
    }
    Ok(Some(data))
}

/// A planar elbow arm (vertical plane, gravity along -y) in one drive arrangement:
/// ``"direct"`` (relative angles), ``"remote"`` (absolute angles, link 2 driven from the base)
/// or ``"parallelogram"`` (five-bar linkage, absolute angles of the two driven links).
#[pyclass(name = "PlanarElbow", module = "denavit._core", frozen)]
pub struct PyPlanarElbow {
    pub arm: PlanarElbow,
}

#[pymethods]
impl PyPlanarElbow {
    #[new]
    #[pyo3(signature = (drive, m=None, l=None, lc=None, I=None, g=9.81))]
    #[allow(non_snake_case)]
    fn py_new(
        drive: &str,
        m: Option<&Bound<'_, PyAny>>,
        l: Option<&Bound<'_, PyAny>>,
        lc: Option<&Bound<'_, PyAny>>,
        I: Option<&Bound<'_, PyAny>>,
        g: f64,
    ) -> PyResult<Self> {
        guard(|| {
            let drive = Drive::parse(drive).py()?;
            let p = [
                params(m, "m")?,
                params(l, "l")?,
                params(lc, "lc")?,
                params(I, "I")?,
            ];
            let arm = match p {
                [None, None, None, None] => {
                    let d = PlanarElbow::default_arm(drive);
                    PlanarElbow::new(
                        drive,
                        d.masses(),
                        d.lengths(),
                        d.com_distances(),
                        d.inertias(),
                        g,
                    )
                    .py()?
                }
                [Some(m), Some(l), Some(lc), Some(i)] => {
                    PlanarElbow::new(drive, &m, &l, &lc, &i, g).py()?
                }
                _ => {
                    return Err(InvalidParameterError::new_err(
                        "give all of m, l, lc, I, or none of them (the documented default arm)",
                    ))
                }
            };
            Ok(Self { arm })
        })
    }

    /// The drive: ``"direct"``, ``"remote"`` or ``"parallelogram"``.
    #[getter]
    fn drive(&self) -> PyResult<&'static str> {
        guard(|| Ok(self.arm.drive().name()))
    }
    /// Number of coordinates (2).
    #[getter]
    fn dof(&self) -> PyResult<usize> {
        guard(|| Ok(2))
    }
    /// Link masses (kg).
    #[getter]
    fn m(&self) -> PyResult<Vec<f64>> {
        guard(|| Ok(self.arm.masses().to_vec()))
    }
    /// Link lengths (m).
    #[getter]
    fn l(&self) -> PyResult<Vec<f64>> {
        guard(|| Ok(self.arm.lengths().to_vec()))
    }
    /// Centre-of-mass distances from each link's proximal joint (m).
    #[getter]
    fn lc(&self) -> PyResult<Vec<f64>> {
        guard(|| Ok(self.arm.com_distances().to_vec()))
    }
    /// Moments of inertia about the centres of mass (kg m^2).
    #[getter]
    #[allow(non_snake_case)]
    fn I(&self) -> PyResult<Vec<f64>> {
        guard(|| Ok(self.arm.inertias().to_vec()))
    }
    /// Gravity magnitude (m/s^2, along -y).
    #[getter]
    fn g(&self) -> PyResult<f64> {
        guard(|| Ok(self.arm.gravity()))
    }
    /// ``m3 l2 lc3 - m4 l1 lc4`` for the parallelogram (zero: decoupled), else ``None``.
    #[getter]
    fn decoupling_condition(&self) -> PyResult<Option<f64>> {
        guard(|| Ok(self.arm.decoupling_condition()))
    }
    /// Single parameter changes that make the parallelogram decoupled, ``{name: value}``.
    fn balancing_parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let d = PyDict::new(py);
            for (k, v) in self.arm.balancing_parameters() {
                d.set_item(k, v)?;
            }
            Ok(d)
        })
    }

    /// D(q), shape (2, 2) or (N, 2, 2).
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let q = convert::rows(q, "q", 2)?;
            map(py, &[&q], &[2, 2], |r, o| {
                convert::write_row_major(&self.arm.try_mass_matrix(r[0])?, o);
                Ok(())
            })
        })
    }
    /// c[i, j, k] = c_ijk, shape (2, 2, 2) or (N, 2, 2, 2).
    fn christoffel<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let q = convert::rows(q, "q", 2)?;
            map(py, &[&q], &[2, 2, 2], |r, o| {
                o.copy_from_slice(self.arm.christoffel(r[0])?.as_slice());
                Ok(())
            })
        })
    }
    /// C(q, v) with C_kj = sum_i c_ijk v_i.
    fn coriolis_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let (q, v) = (convert::rows(q, "q", 2)?, convert::rows(v, "v", 2)?);
            map(py, &[&q, &v], &[2, 2], |r, o| {
                convert::write_row_major(&self.arm.coriolis_matrix(r[0], r[1])?, o);
                Ok(())
            })
        })
    }
    /// g(q) = dV/dq.
    fn gravity_torques<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let q = convert::rows(q, "q", 2)?;
            map(py, &[&q], &[2], |r, o| {
                o.copy_from_slice(self.arm.gravity_torques(r[0])?.as_slice());
                Ok(())
            })
        })
    }
    /// d^2 V / dq_j dq_k, shape (2, 2).
    fn potential_hessian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let q = convert::rows(q, "q", 2)?;
            map(py, &[&q], &[2, 2], |r, o| {
                convert::write_row_major(&self.arm.potential_hessian(r[0])?, o);
                Ok(())
            })
        })
    }
    /// tau = D(q) a + C(q, v) v + g(q).
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        a: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let (q, v, a) = (
                convert::rows(q, "q", 2)?,
                convert::rows(v, "v", 2)?,
                convert::rows(a, "a", 2)?,
            );
            map(py, &[&q, &v, &a], &[2], |r, o| {
                o.copy_from_slice(self.arm.inverse_dynamics(r[0], r[1], r[2])?.as_slice());
                Ok(())
            })
        })
    }
    /// a = D(q)^-1 (tau - C(q, v) v - g(q)).
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let (q, v, t) = (
                convert::rows(q, "q", 2)?,
                convert::rows(v, "v", 2)?,
                convert::rows(tau, "tau", 2)?,
            );
            map(py, &[&q, &v, &t], &[2], |r, o| {
                o.copy_from_slice(self.arm.forward_dynamics(r[0], r[1], r[2])?.as_slice());
                Ok(())
            })
        })
    }
    /// K = 1/2 v^T D(q) v (J).
    fn kinetic_energy<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let (q, v) = (convert::rows(q, "q", 2)?, convert::rows(v, "v", 2)?);
            map(py, &[&q, &v], &[], |r, o| {
                o[0] = self.arm.kinetic_energy(r[0], r[1])?;
                Ok(())
            })
        })
    }
    /// V(q) (J), zero at the base height.
    fn potential_energy<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let q = convert::rows(q, "q", 2)?;
            map(py, &[&q], &[], |r, o| {
                o[0] = self.arm.potential_energy(r[0])?;
                Ok(())
            })
        })
    }
    /// The coupling analysis (sampled, relative tolerance ``tol``).
    #[pyo3(signature = (samples=32, tol=1e-9, seed=0))]
    fn coupling(&self, samples: usize, tol: f64, seed: u64) -> PyResult<PyCoupling> {
        guard(|| {
            let opts = CouplingOptions {
                samples,
                tol,
                seed,
                ..Default::default()
            };
            Ok(PyCoupling {
                c: self.arm.coupling(&opts).py()?,
            })
        })
    }
    /// Joint coordinates (q, qd, qdd) of this drive for absolute link angles (upper arm,
    /// forearm tool-side direction) and their rates.
    fn joint_from_link_angles(
        &self,
        theta: &Bound<'_, PyAny>,
        theta_dot: &Bound<'_, PyAny>,
        theta_ddot: &Bound<'_, PyAny>,
    ) -> PyResult<(Vec<f64>, Vec<f64>, Vec<f64>)> {
        guard(|| {
            let (t, w, a) = (
                convert::vector(theta, "theta", 2)?,
                convert::vector(theta_dot, "theta_dot", 2)?,
                convert::vector(theta_ddot, "theta_ddot", 2)?,
            );
            let j = self
                .arm
                .joint_from_link_angles([t[0], t[1], w[0], w[1], a[0], a[1]]);
            Ok((j[0..2].to_vec(), j[2..4].to_vec(), j[4..6].to_vec()))
        })
    }
    /// The elbow and tool positions ``((x, y), (x, y))`` for joint coordinates q.
    fn elbow_and_tool(&self, q: &Bound<'_, PyAny>) -> PyResult<((f64, f64), (f64, f64))> {
        guard(|| {
            let q = convert::vector(q, "q", 2)?;
            let (e, t) = self.arm.elbow_and_tool(&[q[0], q[1]]);
            Ok(((e[0], e[1]), (t[0], t[1])))
        })
    }
    fn __repr__(&self) -> PyResult<String> {
        guard(|| {
            let a = &self.arm;
            Ok(format!(
                "PlanarElbow('{}', m={:?}, l={:?}, lc={:?}, I={:?}, g={})",
                a.drive().name(),
                a.masses(),
                a.lengths(),
                a.com_distances(),
                a.inertias(),
                a.gravity()
            ))
        })
    }
}

/// The result of a coupling analysis (indices 0-based; ``str()`` prints a summary with the
/// notes' 1-based names).
#[pyclass(name = "Coupling", module = "denavit._core", frozen)]
pub struct PyCoupling {
    pub c: Coupling,
}

#[pymethods]
impl PyCoupling {
    /// Some equation has a Coriolis term c_ijk qd_i qd_j with i != j.
    #[getter]
    fn has_coriolis(&self) -> PyResult<bool> {
        guard(|| Ok(self.c.has_coriolis))
    }
    /// Some equation has a centrifugal term c_iik qd_i^2.
    #[getter]
    fn has_centrifugal(&self) -> PyResult<bool> {
        guard(|| Ok(self.c.has_centrifugal))
    }
    /// D(q) is diagonal at every sample.
    #[getter]
    fn inertia_diagonal(&self) -> PyResult<bool> {
        guard(|| Ok(self.c.inertia_diagonal))
    }
    /// D does not depend on q.
    #[getter]
    fn inertia_constant(&self) -> PyResult<bool> {
        guard(|| Ok(self.c.inertia_constant))
    }
    /// Some phi_k depends on another joint's coordinate.
    #[getter]
    fn gravity_coupled(&self) -> PyResult<bool> {
        guard(|| Ok(self.c.gravity_coupled))
    }
    /// Each equation involves only its own joint.
    #[getter]
    fn decoupled(&self) -> PyResult<bool> {
        guard(|| Ok(self.c.decoupled))
    }
    /// (i, j, k) of every c_ijk that is not identically zero.
    #[getter]
    fn nonzero_christoffel(&self) -> PyResult<Vec<(usize, usize, usize)>> {
        guard(|| Ok(self.c.nonzero_christoffel.clone()))
    }
    /// The relative tolerance used.
    #[getter]
    fn tol(&self) -> PyResult<f64> {
        guard(|| Ok(self.c.tol))
    }
    /// Number of sampled configurations.
    #[getter]
    fn samples(&self) -> PyResult<usize> {
        guard(|| Ok(self.c.samples))
    }
    /// Parallelogram only: m3 l2 lc3 - m4 l1 lc4 (kg m^2); None otherwise.
    #[getter]
    fn decoupling_condition(&self) -> PyResult<Option<f64>> {
        guard(|| Ok(self.c.decoupling_condition))
    }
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
    /// Per equation k: a Coriolis term is present.
    #[getter]
    fn coriolis_in_equation(&self) -> PyResult<Vec<bool>> {
        guard(|| Ok(self.c.coriolis_in_equation.clone()))
    }
    /// Per equation k: a centrifugal term is present.
    #[getter]
    fn centrifugal_in_equation(&self) -> PyResult<Vec<bool>> {
        guard(|| Ok(self.c.centrifugal_in_equation.clone()))
    }
    /// (k, j), k < j, of off-diagonal inertia entries that are not identically zero.
    #[getter]
    fn inertia_coupling(&self) -> PyResult<Vec<(usize, usize)>> {
        guard(|| Ok(self.c.inertia_coupling.clone()))
    }
    /// (k, j), k != j, where phi_k depends on q_j.
    #[getter]
    fn gravity_coupling(&self) -> PyResult<Vec<(usize, usize)>> {
        guard(|| Ok(self.c.gravity_coupling.clone()))
    }
    /// max over samples |c_ijk|, shape (n, n, n).
    #[getter]
    fn max_abs_christoffel<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let n = self.c.dof;
            convert::array(py, &[n, n, n], self.c.max_abs_christoffel.clone())
        })
    }
    /// Number of coordinates.
    #[getter]
    fn dof(&self) -> PyResult<usize> {
        guard(|| Ok(self.c.dof))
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

fn py_bool(b: bool) -> &'static str {
    if b {
        "True"
    } else {
        "False"
    }
}

/// The sampled configurations of the coupling analysis, shape (samples, dof).
#[pyfunction]
#[pyo3(signature = (dof, samples=32, seed=0, low=-std::f64::consts::PI, high=std::f64::consts::PI))]
fn coupling_points<'py>(
    py: Python<'py>,
    dof: usize,
    samples: usize,
    seed: u64,
    low: f64,
    high: f64,
) -> PyResult<Bound<'py, PyAny>> {
    guard(|| {
        let opts = CouplingOptions {
            samples,
            seed,
            range: (low, high),
            ..Default::default()
        };
        let pts = opts.points(dof).py()?;
        convert::array(py, &[samples, dof], pts.concat())
    })
}

/// Coupling analysis from sampled terms: D (S, n, n), c (S, n, n, n), phi (S, n),
/// dphi/dq (S, n, n) with row k, column j = d phi_k / d q_j.
#[pyfunction]
#[pyo3(signature = (mass_matrix, christoffel, gravity, gravity_jacobian, tol=1e-9))]
fn coupling_from_samples(
    mass_matrix: &Bound<'_, PyAny>,
    christoffel: &Bound<'_, PyAny>,
    gravity: &Bound<'_, PyAny>,
    gravity_jacobian: &Bound<'_, PyAny>,
    tol: f64,
) -> PyResult<PyCoupling> {
    guard(|| {
        let (g, gs) = convert::to_f64_array(gravity, "gravity")?;
        let [s, n] = gs[..] else {
            return Err(DimensionError::new_err(format!(
                "gravity: expected (S, n), got {}",
                convert::shape_str(&gs)
            )));
        };
        let d = convert::fixed(mass_matrix, "mass_matrix", &[s, n, n])?;
        let c = convert::fixed(christoffel, "christoffel", &[s, n, n, n])?;
        let dg = convert::fixed(gravity_jacobian, "gravity_jacobian", &[s, n, n])?;
        convert::fixed(gravity, "gravity", &[s, n])?;
        let samples: Vec<CouplingSample> = (0..s)
            .map(|i| {
                let mut ch = Christoffel::zeros(n);
                for (e, v) in c[i * n * n * n..(i + 1) * n * n * n].iter().enumerate() {
                    ch.set(e / (n * n), (e / n) % n, e % n, *v);
                }
                CouplingSample {
                    mass_matrix: DMatrix::from_row_slice(n, n, &d[i * n * n..(i + 1) * n * n]),
                    christoffel: ch,
                    gravity: DVector::from_column_slice(&g[i * n..(i + 1) * n]),
                    gravity_jacobian: DMatrix::from_row_slice(
                        n,
                        n,
                        &dg[i * n * n..(i + 1) * n * n],
                    ),
                }
            })
            .collect();
        Ok(PyCoupling {
            c: analyze_samples(&samples, tol).py()?,
        })
    })
}

/// A joint-space polynomial trajectory (cubic or quintic) from t0 to tf; outside the interval it
/// holds the end values.
#[pyclass(name = "JointTrajectory", module = "denavit._core", frozen)]
pub struct PyJointTrajectory {
    pub tr: JointTrajectory,
}

fn opt_vec(obj: Option<&Bound<'_, PyAny>>, what: &str, n: usize) -> PyResult<Vec<f64>> {
    match obj.filter(|o| !o.is_none()) {
        Some(o) => convert::vector(o, what, n),
        None => Ok(vec![0.0; n]),
    }
}

fn endpoints(q0: &Bound<'_, PyAny>, q1: &Bound<'_, PyAny>) -> PyResult<(Vec<f64>, Vec<f64>)> {
    let (a, shape) = convert::to_f64_array(q0, "q0")?;
    if shape.len() != 1 {
        return Err(DimensionError::new_err("q0: expected a 1-D array"));
    }
    let b = convert::vector(q1, "q1", a.len())?;
    Ok((a, b))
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
            let tr = JointTrajectory::quintic_with_boundary(
                &a,
                &b,
                &opt_vec(v0, "v0", n)?,
                &opt_vec(v1, "v1", n)?,
                &opt_vec(a0, "a0", n)?,
                &opt_vec(a1, "a1", n)?,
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
            let len = n.checked_mul(ts.len()).unwrap_or(usize::MAX);
            let (mut q, mut v, mut a) = (
                convert::alloc(len, "q(t)")?,
                convert::alloc(len, "qd(t)")?,
                convert::alloc(len, "qdd(t)")?,
            );
            for (s, &time) in ts.iter().enumerate() {
                if !time.is_finite() {
                    return Err(super::errors::NonFiniteError::new_err(format!(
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
    /// Start time.
    #[getter]
    fn t0(&self) -> PyResult<f64> {
        guard(|| Ok(self.tr.interval().0))
    }
    /// End time.
    #[getter]
    fn tf(&self) -> PyResult<f64> {
        guard(|| Ok(self.tr.interval().1))
    }
    /// Number of joints.
    #[getter]
    fn dof(&self) -> PyResult<usize> {
        guard(|| Ok(self.tr.dof()))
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

/// A simulated motion: times t (S,), positions q and velocities v (S, n), applied torques tau
/// (S, n), total energy K + V (S,).
#[pyclass(name = "SimulationResult", module = "denavit._core", frozen)]
pub struct PySimulationResult {
    tr: Trajectory,
    method: &'static str,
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
    /// Forward-dynamics evaluations.
    #[getter]
    fn evaluations(&self) -> PyResult<usize> {
        guard(|| Ok(self.tr.evaluations))
    }
    /// Rejected steps (adaptive method).
    #[getter]
    fn rejected(&self) -> PyResult<usize> {
        guard(|| Ok(self.tr.rejected))
    }
    /// ``"rk4"`` or ``"dopri5"``.
    #[getter]
    fn method(&self) -> PyResult<&'static str> {
        guard(|| Ok(self.method))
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

/// A plant implemented in Python: any object with ``dof``, ``forward_dynamics(q, v, tau)``,
/// ``inverse_dynamics(q, v, a)``, ``kinetic_energy(q, v)`` and ``potential_energy(q)``.
/// A Python exception is kept and re-raised after the integrator stops.
struct PyPlant<'py> {
    obj: Bound<'py, PyAny>,
    n: usize,
    err: Option<PyErr>,
}

impl PyPlant<'_> {
    fn fail(&mut self, e: PyErr) -> crate::Error {
        let msg = e.to_string();
        self.err.get_or_insert(e);
        crate::Error::Numerical {
            what: "Python system".into(),
            message: msg,
        }
    }
    fn call_vec(&mut self, name: &str, args: &[&[f64]], out: &mut [f64]) -> crate::Result<()> {
        let py = self.obj.py();
        let r = (|| -> PyResult<Vec<f64>> {
            let a: Vec<Bound<'_, PyAny>> = args
                .iter()
                .map(|x| convert::array(py, &[x.len()], x.to_vec()))
                .collect::<PyResult<_>>()?;
            let res = self.obj.call_method1(name, PyTuple::new(py, a)?)?;
            convert::vector(&res, name, out.len())
        })();
        match r {
            Ok(v) => {
                out.copy_from_slice(&v);
                Ok(())
            }
            Err(e) => Err(self.fail(e)),
        }
    }
}

impl Plant for PyPlant<'_> {
    fn coordinates(&self) -> usize {
        self.n
    }
    fn accelerations(
        &mut self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        out: &mut [f64],
    ) -> crate::Result<()> {
        self.call_vec("forward_dynamics", &[q, qd, tau], out)
    }
    fn torques(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        out: &mut [f64],
    ) -> crate::Result<()> {
        self.call_vec("inverse_dynamics", &[q, qd, qdd], out)
    }
    fn total_energy(&mut self, q: &[f64], qd: &[f64]) -> crate::Result<f64> {
        let (mut k, mut v) = ([0.0], [0.0]);
        let py = self.obj.py();
        let r = (|| -> PyResult<(f64, f64)> {
            let qa = convert::array(py, &[q.len()], q.to_vec())?;
            let va = convert::array(py, &[qd.len()], qd.to_vec())?;
            Ok((
                self.obj
                    .call_method1("kinetic_energy", (&qa, va))?
                    .extract()?,
                self.obj
                    .call_method1("potential_energy", (qa,))?
                    .extract()?,
            ))
        })();
        match r {
            Ok((a, b)) => {
                k[0] = a;
                v[0] = b;
                Ok(k[0] + v[0])
            }
            Err(e) => Err(self.fail(e)),
        }
    }
}

/// Run the chosen integrator on `plant` with a Python torque callable (or none).
#[allow(clippy::too_many_arguments)]
fn integrate<P: Plant + ?Sized>(
    py: Python<'_>,
    plant: &mut P,
    torque: Option<&Bound<'_, PyAny>>,
    q0: &[f64],
    v0: &[f64],
    t0: f64,
    t1: f64,
    method: &str,
    dt: f64,
    opts: &AdaptiveOptions,
) -> (crate::Result<Trajectory>, Option<PyErr>) {
    let n = q0.len();
    let mut err: Option<PyErr> = None;
    let mut f = |t: f64, q: &[f64], qd: &[f64], tau: &mut [f64]| -> crate::Result<()> {
        let Some(cb) = torque else {
            tau.fill(0.0);
            return Ok(());
        };
        let r = (|| -> PyResult<Vec<f64>> {
            let qa = convert::array(py, &[n], q.to_vec())?;
            let va = convert::array(py, &[n], qd.to_vec())?;
            let res = cb.call1((t, qa, va))?;
            convert::vector(&res, "torque(t, q, v)", n)
        })();
        match r {
            Ok(v) => {
                tau.copy_from_slice(&v);
                Ok(())
            }
            Err(e) => {
                let msg = e.to_string();
                err.get_or_insert(e);
                Err(crate::Error::Numerical {
                    what: "torque callable".into(),
                    message: msg,
                })
            }
        }
    };
    let r = match method {
        "rk4" => rk4(plant, &mut f, q0, v0, t0, t1, dt),
        _ => dopri5(plant, &mut f, q0, v0, t0, t1, opts),
    };
    (r, err)
}

/// Integrate the forward dynamics of ``system`` (a ``PlanarElbow``, a ``Robot`` (ABA, RNEA), or any object with ``dof``,
/// ``forward_dynamics``, ``inverse_dynamics``, ``kinetic_energy``, ``potential_energy`` such as
/// ``denavit.LagrangianSystem``) from (q0, v0) at t0 to t1 under ``torque(t, q, v)`` (None:
/// zero). ``method="rk4"`` takes fixed steps of at most ``dt``; ``"dopri5"`` (Dormand-Prince
/// 5(4)) adapts its step to ``rtol``, ``atol`` (steps at most ``h_max``).
#[pyfunction]
#[pyo3(signature = (system, q0, v0, t1, torque=None, method="dopri5", dt=1e-3, t0=0.0, rtol=1e-9, atol=1e-12, h_max=None, max_steps=1_000_000))]
#[allow(clippy::too_many_arguments)]
fn simulate(
    py: Python<'_>,
    system: &Bound<'_, PyAny>,
    q0: &Bound<'_, PyAny>,
    v0: &Bound<'_, PyAny>,
    t1: f64,
    torque: Option<&Bound<'_, PyAny>>,
    method: &str,
    dt: f64,
    t0: f64,
    rtol: f64,
    atol: f64,
    h_max: Option<f64>,
    max_steps: usize,
) -> PyResult<PySimulationResult> {
    guard(|| {
        let method: &'static str = match method {
            "rk4" => "rk4",
            "dopri5" | "rk45" | "adaptive" => "dopri5",
            other => {
                return Err(InvalidParameterError::new_err(format!(
                    "method '{other}' is not 'rk4' or 'dopri5'"
                )))
            }
        };
        let torque = torque.filter(|t| !t.is_none());
        if let Some(t) = torque {
            if !t.is_callable() {
                return Err(InvalidParameterError::new_err(
                    "torque must be a callable torque(t, q, v) or None",
                ));
            }
        }
        let opts = AdaptiveOptions {
            rtol,
            atol,
            h0: None,
            h_max: h_max.unwrap_or(f64::INFINITY),
            max_steps,
        };
        let n: usize = match system.getattr("dof") {
            Ok(d) => d.extract()?,
            Err(_) => {
                return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                    "system: a PlanarElbow, a Robot or an object with dof and forward_dynamics(q, v, tau) \
                     (and inverse_dynamics, kinetic_energy, potential_energy), got {}",
                    system.get_type().name()?
                )))
            }
        };
        let q0 = convert::vector(q0, "q0", n)?;
        let v0 = convert::vector(v0, "v0", n)?;
        let (r, err) = if let Ok(arm) = system.cast::<PyPlanarElbow>() {
            let mut plant = arm.get().arm.clone();
            integrate(py, &mut plant, torque, &q0, &v0, t0, t1, method, dt, &opts)
        } else if let Ok(robot) = system.cast::<PyRobot>() {
            let model = robot.get().model();
            let mut plant = ModelPlant::new(&model);
            integrate(py, &mut plant, torque, &q0, &v0, t0, t1, method, dt, &opts)
        } else {
            let mut plant = PyPlant {
                obj: system.clone(),
                n,
                err: None,
            };
            let (r, e) = integrate(py, &mut plant, torque, &q0, &v0, t0, t1, method, dt, &opts);
            (r, e.or(plant.err))
        };
        if let Some(e) = err {
            return Err(e);
        }
        Ok(PySimulationResult {
            tr: r.py()?,
            method,
        })
    })
}

/// The drive comparison: for each arm (default: the three documented default arms) the torques
/// that move its links along ``motion`` (a 2-joint JointTrajectory of absolute link angles;
/// default: the documented quintic), sampled at ``samples`` times. Returns a list of dicts with
/// ``drive``, ``t`` (S,), ``q`` (S, 2), ``tau`` (S, 2), ``peak`` (2,), ``rms`` (2,), ``interaction_peak`` (2,) (the part of each motor's torque
/// caused by the other joint's motion).
#[pyfunction]
#[pyo3(signature = (arms=None, motion=None, samples=501))]
fn compare_drives<'py>(
    py: Python<'py>,
    arms: Option<Vec<Bound<'py, PyPlanarElbow>>>,
    motion: Option<Bound<'py, PyJointTrajectory>>,
    samples: usize,
) -> PyResult<Bound<'py, PyList>> {
    guard(|| {
        let arms: Vec<PlanarElbow> = match arms {
            Some(a) => a.iter().map(|x| x.get().arm.clone()).collect(),
            None => Drive::ALL
                .iter()
                .map(|&d| PlanarElbow::default_arm(d))
                .collect(),
        };
        let motion = match motion {
            Some(m) => m.get().tr.clone(),
            None => default_motion().py()?,
        };
        let out = compare(&arms, &motion, samples).py()?;
        let list = PyList::empty(py);
        for d in out {
            let dict = PyDict::new(py);
            let s = d.t.len();
            dict.set_item("drive", d.drive.name())?;
            dict.set_item("t", convert::array(py, &[s], d.t)?)?;
            dict.set_item("q", convert::array(py, &[s, 2], d.q.concat())?)?;
            dict.set_item("tau", convert::array(py, &[s, 2], d.tau.concat())?)?;
            dict.set_item("peak", convert::array(py, &[2], d.peak.to_vec())?)?;
            dict.set_item("rms", convert::array(py, &[2], d.rms.to_vec())?)?;
            dict.set_item(
                "interaction_peak",
                convert::array(py, &[2], d.interaction_peak.to_vec())?,
            )?;
            list.append(dict)?;
        }
        Ok(list)
    })
}

/// The default motion of the drive comparison (absolute link angles, quintic over 1 s).
#[pyfunction]
fn drives_default_motion() -> PyResult<PyJointTrajectory> {
    guard(|| {
        Ok(PyJointTrajectory {
            tr: default_motion().py()?,
        })
    })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPlanarElbow>()?;
    m.add_class::<PyCoupling>()?;
    m.add_class::<PyJointTrajectory>()?;
    m.add_class::<PySimulationResult>()?;
    m.add_function(wrap_pyfunction!(coupling_points, m)?)?;
    m.add_function(wrap_pyfunction!(coupling_from_samples, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(compare_drives, m)?)?;
    m.add_function(wrap_pyfunction!(drives_default_motion, m)?)?;
    Ok(())
}

#[pymethods]
impl PyRobot {
    /// Coupling analysis of the robot's equations of motion: ``D`` (CRBA), ``c_ijk`` (analytic
    /// dD/dq), ``phi`` (RNEA) and ``dphi/dq`` (4th-order differences, ~1e-12) sampled at
    /// ``samples`` seeded configurations within the joint limits (``[-pi, pi]`` where a joint is
    /// unlimited), relative tolerance ``tol``.
    #[pyo3(signature = (samples=32, tol=1e-9, seed=0))]
    fn coupling(
        &self,
        py: Python<'_>,
        samples: usize,
        tol: f64,
        seed: u64,
    ) -> PyResult<PyCoupling> {
        guard(|| {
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
