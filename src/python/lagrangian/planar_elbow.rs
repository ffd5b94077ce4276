//! The `PlanarElbow` class: the planar elbow arm in one drive arrangement.

use super::super::args::Int;
use super::super::convert;
use super::super::declare::getters;
use super::super::errors::{guard, IntoPyResult, InvalidParameterError};
use super::{map, params, PyCoupling};
use crate::lagrangian::coupling::CouplingOptions;
use crate::lagrangian::{Drive, LagrangianSystem, PlanarElbow};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A planar elbow arm (vertical plane, gravity along -y) in one drive arrangement:
/// ``"direct"`` (relative angles), ``"remote"`` (absolute angles, link 2 driven from the base)
/// or ``"parallelogram"`` (five-bar linkage, absolute angles of the two driven links).
#[pyclass(name = "PlanarElbow", module = "denavit._core", frozen)]
pub struct PyPlanarElbow {
    pub arm: PlanarElbow,
}

/// [`map`] over the arm's named joint-space inputs, each (2,) or (N, 2) (converted in order,
/// the first bad one named in the error).
fn map_named<'py>(
    py: Python<'py>,
    named: &[(&Bound<'py, PyAny>, &str)],
    item: &[usize],
    f: impl Fn(&[&[f64]], &mut [f64]) -> crate::Result<()>,
) -> PyResult<Bound<'py, PyAny>> {
    let rows = named
        .iter()
        .map(|(obj, what)| convert::rows(obj, what, 2))
        .collect::<PyResult<Vec<_>>>()?;
    let refs: Vec<&convert::Rows> = rows.iter().collect();
    map(py, &refs, item, f)
}

getters! {
    const STUBS_PLANAR_ELBOW;
    class PyPlanarElbow as "PlanarElbow";
    section "lagrangian/planar_elbow:PlanarElbow";

    /// The drive: ``"direct"``, ``"remote"`` or ``"parallelogram"``.
    drive: &'static str as "str" = |s| s.arm.drive().name();

    /// Number of coordinates (2).
    dof: usize as "int" = |_s| 2;

    /// Link masses (kg).
    m: Vec<f64> as "list[float]" = |s| s.arm.masses().to_vec();

    /// Link lengths (m).
    l: Vec<f64> as "list[float]" = |s| s.arm.lengths().to_vec();

    /// Centre-of-mass distances from each link's proximal joint (m).
    lc: Vec<f64> as "list[float]" = |s| s.arm.com_distances().to_vec();

    /// Gravity magnitude (m/s^2, along -y).
    g: f64 as "float" = |s| s.arm.gravity();

    /// Parallelogram: m3 l2 lc3 - m4 l1 lc4 (kg m^2, zero = decoupled); else None.
    decoupling_condition: Option<f64> as "Optional[float]" = |s| s.arm.decoupling_condition();
}

/// `PlanarElbow` methods over joint-space rows: `fn name(q, v) -> [item] = |arm, r, o| body`
/// gives the pyo3 method (inputs (2,) or (N, 2) each, through [`map_named`], inside `guard`).
macro_rules! arm_row_methods {
    ($($(#[doc = $doc:literal])* fn $name:ident($($arg:ident),+) -> [$($item:expr),*] = |$arm:ident, $r:ident, $o:ident| $body:block)*) => {
        #[pymethods]
        impl PyPlanarElbow {
            $(
                $(#[doc = $doc])*
                fn $name<'py>(&self, py: Python<'py>, $($arg: &Bound<'py, PyAny>),+) -> PyResult<Bound<'py, PyAny>> {
                    guard(|| {
                        let $arm = &self.arm;
                        map_named(py, &[$(($arg, stringify!($arg))),+], &[$($item),*], |$r, $o| $body)
                    })
                }
            )*
        }
    };
}

arm_row_methods! {
    /// D(q), shape (2, 2) or (N, 2, 2).
    fn mass_matrix(q) -> [2, 2] = |arm, r, o| {
        convert::write_row_major(&arm.try_mass_matrix(r[0])?, o);
        Ok(())
    }

    /// c[i, j, k] = c_ijk, shape (2, 2, 2) or (N, 2, 2, 2).
    fn christoffel(q) -> [2, 2, 2] = |arm, r, o| {
        o.copy_from_slice(arm.christoffel(r[0])?.as_slice());
        Ok(())
    }

    /// C(q, v) with C_kj = sum_i c_ijk v_i.
    fn coriolis_matrix(q, v) -> [2, 2] = |arm, r, o| {
        convert::write_row_major(&arm.coriolis_matrix(r[0], r[1])?, o);
        Ok(())
    }

    /// g(q) = dV/dq.
    fn gravity_torques(q) -> [2] = |arm, r, o| {
        o.copy_from_slice(arm.gravity_torques(r[0])?.as_slice());
        Ok(())
    }

    /// d^2 V / dq_j dq_k, shape (2, 2).
    fn potential_hessian(q) -> [2, 2] = |arm, r, o| {
        convert::write_row_major(&arm.potential_hessian(r[0])?, o);
        Ok(())
    }

    /// tau = D(q) a + C(q, v) v + g(q).
    fn inverse_dynamics(q, v, a) -> [2] = |arm, r, o| {
        o.copy_from_slice(arm.inverse_dynamics(r[0], r[1], r[2])?.as_slice());
        Ok(())
    }

    /// a = D(q)^-1 (tau - C(q, v) v - g(q)).
    fn forward_dynamics(q, v, tau) -> [2] = |arm, r, o| {
        o.copy_from_slice(arm.forward_dynamics(r[0], r[1], r[2])?.as_slice());
        Ok(())
    }

    /// K = 1/2 v^T D(q) v (J).
    fn kinetic_energy(q, v) -> [] = |arm, r, o| {
        o[0] = arm.kinetic_energy(r[0], r[1])?;
        Ok(())
    }

    /// V(q) (J), zero at the base height.
    fn potential_energy(q) -> [] = |arm, r, o| {
        o[0] = arm.potential_energy(r[0])?;
        Ok(())
    }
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

    /// Moments of inertia about the centres of mass (kg m^2).
    #[getter]
    #[allow(non_snake_case)]
    fn I(&self) -> PyResult<Vec<f64>> {
        guard(|| Ok(self.arm.inertias().to_vec()))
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

    /// The coupling analysis (sampled, relative tolerance ``tol``).
    #[pyo3(
        signature = (samples=Int::Small(32), tol=1e-9, seed=Int::Small(0)),
        text_signature = "($self, samples=32, tol=1e-9, seed=0)"
    )]
    fn coupling(&self, samples: Int, tol: f64, seed: Int) -> PyResult<PyCoupling> {
        guard(|| {
            let samples = samples.to_usize("samples")?;
            let seed = seed.to_u64("seed")?;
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
