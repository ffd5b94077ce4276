//! The module functions: `coupling_points`, `coupling_from_samples`, `simulate` (with the
//! Python-implemented plant it integrates) and the drive comparison.

use super::super::args::Int;
use super::super::convert;
use super::super::errors::{guard, DimensionError, IntoPyResult, InvalidParameterError};
use super::super::robot::PyRobot;
use super::{PyCoupling, PyJointTrajectory, PyPlanarElbow, PySimulationResult};
use crate::lagrangian::coupling::{analyze_samples, CouplingOptions, CouplingSample};
use crate::lagrangian::planar_elbow::{compare_drives as compare, default_motion};
use crate::lagrangian::{Christoffel, Drive, PlanarElbow};
use crate::simulation::{
    integrate_dopri5, integrate_rk4, AdaptiveOptions, InitialValue, ModelPlant, Plant, Trajectory,
};
use nalgebra::{DMatrix, DVector};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

/// The sampled configurations of the coupling analysis, shape (samples, dof).
#[pyfunction]
#[pyo3(
    signature = (dof, samples=Int::Small(32), seed=Int::Small(0), low=-std::f64::consts::PI, high=std::f64::consts::PI),
    text_signature = "(dof, samples=32, seed=0, low=-3.141592653589793, high=3.141592653589793)"
)]
fn coupling_points<'py>(
    py: Python<'py>,
    dof: Int,
    samples: Int,
    seed: Int,
    low: f64,
    high: f64,
) -> PyResult<Bound<'py, PyAny>> {
    guard(|| {
        let dof = dof.to_usize("dof")?;
        let samples = samples.to_usize("samples")?;
        let seed = seed.to_u64("seed")?;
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
fn integrate<P: Plant + ?Sized>(
    py: Python<'_>,
    plant: &mut P,
    torque: Option<&Bound<'_, PyAny>>,
    problem: &InitialValue<'_>,
    method: &str,
    dt: f64,
    opts: &AdaptiveOptions,
) -> (crate::Result<Trajectory>, Option<PyErr>) {
    let n = problem.q0.len();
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
        "rk4" => integrate_rk4(plant, &mut f, problem, dt),
        _ => integrate_dopri5(plant, &mut f, problem, opts),
    };
    (r, err)
}

/// Integrate the forward dynamics of ``system`` (a ``PlanarElbow``, a ``Robot`` (ABA, RNEA), or any object with ``dof``,
/// ``forward_dynamics``, ``inverse_dynamics``, ``kinetic_energy``, ``potential_energy`` such as
/// ``denavit.LagrangianSystem``) from (q0, v0) at t0 to t1 under ``torque(t, q, v)`` (None:
/// zero). ``method="rk4"`` takes fixed steps of at most ``dt``; ``"dopri5"`` (Dormand-Prince
/// 5(4)) adapts its step to ``rtol``, ``atol`` (steps at most ``h_max``).
#[pyfunction]
#[pyo3(signature = (system, q0, v0, t1, torque=None, method="dopri5", dt=1e-3, t0=0.0, rtol=1e-9, atol=1e-12, h_max=None, max_steps=Int::Small(1_000_000)), text_signature = "(system, q0, v0, t1, torque=None, method='dopri5', dt=1e-3, t0=0.0, rtol=1e-9, atol=1e-12, h_max=None, max_steps=1000000)")]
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
    max_steps: Int,
) -> PyResult<PySimulationResult> {
    guard(|| {
        let max_steps = max_steps.to_usize("max_steps")?;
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
        let problem = InitialValue {
            q0: &q0,
            qd0: &v0,
            t0,
            t1,
        };
        let (r, err) = if let Ok(arm) = system.cast::<PyPlanarElbow>() {
            let mut plant = arm.get().arm.clone();
            integrate(py, &mut plant, torque, &problem, method, dt, &opts)
        } else if let Ok(robot) = system.cast::<PyRobot>() {
            let model = robot.get().model();
            let mut plant = ModelPlant::new(&model);
            integrate(py, &mut plant, torque, &problem, method, dt, &opts)
        } else {
            let mut plant = PyPlant {
                obj: system.clone(),
                n,
                err: None,
            };
            let (r, e) = integrate(py, &mut plant, torque, &problem, method, dt, &opts);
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
#[pyo3(
    signature = (arms=None, motion=None, samples=Int::Small(501)),
    text_signature = "(arms=None, motion=None, samples=501)"
)]
fn compare_drives<'py>(
    py: Python<'py>,
    arms: Option<Vec<Bound<'py, PyPlanarElbow>>>,
    motion: Option<Bound<'py, PyJointTrajectory>>,
    samples: Int,
) -> PyResult<Bound<'py, PyList>> {
    guard(|| {
        let samples = samples.to_usize("samples")?;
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

pub(super) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(coupling_points, m)?)?;
    m.add_function(wrap_pyfunction!(coupling_from_samples, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(compare_drives, m)?)?;
    m.add_function(wrap_pyfunction!(drives_default_motion, m)?)?;
    Ok(())
}
