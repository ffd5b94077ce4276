//! `Robot` actuator properties (link side, settable copy-on-write like `gravity`): `armature`,
//! `viscous_friction`, `coulomb_friction`. The model is in [`crate::algorithm::actuator`].

use super::convert;
use super::declare::getters;
use super::errors::{guard, DimensionError, IntoPyResult};
use super::robot::PyRobot;
use pyo3::prelude::*;

/// A Coulomb friction argument: `c` (symmetric, `[c, -c]`) or a pair `(Tc+, Tc-)`.
pub(super) fn coulomb_pair(obj: Option<&Bound<'_, PyAny>>, what: &str) -> PyResult<[f64; 2]> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok([0.0, 0.0]);
    };
    let (d, shape) = convert::to_f64_array(obj, what)?;
    let pair = match (shape.as_slice(), d.as_slice()) {
        ([], [c]) | ([1], [c]) => [*c, -*c],
        ([2], [p, m]) => [*p, *m],
        _ => {
            return Err(DimensionError::new_err(format!(
                "{what}: expected a number c (meaning [c, -c]) or a pair (Tc+, Tc-), got shape {}",
                convert::shape_str(&shape)
            )))
        }
    };
    Ok(pair)
}

getters! {
    const STUBS_ROBOT;
    class PyRobot as "Robot";
    section "actuators:Robot";

    /// Armature (dof,): the rotor inertia reflected through the gearbox, `Jm G^2`, link side,
    /// added to the diagonal of the mass matrix (settable).
    armature<'py>(py): Bound<'py, PyAny> as "FloatArray" = |s| {
        let m = s.model();
        convert::array(py, &[m.dof()], m.armature.clone())
    };
    set pub(crate) fn set_armature(value: &Bound<'_, PyAny> as "ArrayLike") = |s| {
        let x = convert::vector(value, "armature", s.model().dof())?;
        s.update_model(|m| m.set_armature(&x))
    };

    /// Viscous friction (dof,), link side `B G^2`: inverse dynamics adds `viscous * v`
    /// (settable).
    viscous_friction<'py>(py): Bound<'py, PyAny> as "FloatArray" = |s| {
        let m = s.model();
        convert::array(py, &[m.dof()], m.viscous_friction.clone())
    };
    set pub(crate) fn set_viscous_friction(value: &Bound<'_, PyAny> as "ArrayLike") = |s| {
        let x = convert::vector(value, "viscous_friction", s.model().dof())?;
        s.update_model(|m| m.set_viscous_friction(&x))
    };

    /// Coulomb friction (dof, 2), link side `|G| (Tc+, Tc-)`: inverse dynamics adds column 0
    /// when `v > 0`, column 1 (<= 0) when `v < 0`, nothing at `v = 0` (settable; a (dof,)
    /// array `c` means `[c, -c]`).
    coulomb_friction<'py>(py): Bound<'py, PyAny> as "FloatArray" = |s| {
        let m = s.model();
        let flat = m.coulomb_friction.iter().flatten().copied().collect();
        convert::array(py, &[m.dof(), 2], flat)
    };
    set pub(crate) fn set_coulomb_friction(value: &Bound<'_, PyAny> as "ArrayLike") = |s| {
        let n = s.model().dof();
        let (d, shape) = convert::to_f64_array(value, "coulomb_friction")?;
        let pairs: Vec<[f64; 2]> = match shape.as_slice() {
            [k, 2] if *k == n => d.chunks_exact(2).map(|c| [c[0], c[1]]).collect(),
            [k] if *k == n => d.iter().map(|&c| [c, -c]).collect(),
            _ => {
                return Err(DimensionError::new_err(format!(
                    "coulomb_friction: expected shape ({n}, 2) [Tc+, Tc-] per joint or ({n},) symmetric, got {}",
                    convert::shape_str(&shape)
                )))
            }
        };
        s.update_model(|m| m.set_coulomb_friction(&pairs))
    };

    /// Whether any joint has armature or friction.
    has_actuators: bool as "bool" = |s| s.model().has_actuators();
}

/// The Puma 560 (`motors=True`: with the Toolbox's Jm, G, B, Tc).
#[pyfunction]
#[pyo3(signature = (motors=false))]
pub(super) fn model_puma560(motors: bool) -> PyResult<PyRobot> {
    guard(|| {
        let m = if motors {
            crate::model::library::puma560_with_motors()
        } else {
            crate::model::library::puma560()
        };
        Ok(PyRobot::new(m.py()?))
    })
}
