//! Python bindings (`denavit._core`), compiled only with the `python` feature.
//!
//! One file per area: `errors` maps [`crate::Error`] to the exception tree (the only place that
//! does), `convert` turns array-likes into checked `f64` buffers and back, `robot` is the
//! `Robot` class with its model-level methods; each algorithm family adds its own
//! `#[pymethods] impl PyRobot` block in its own file (pyo3's `multiple-pymethods`).
//! Every entry point returns `PyResult`; nothing here may panic (see `guard`).

mod actuators;
mod convert;
mod derivatives;
mod dynamics;
mod errors;
mod export;
mod ik;
mod ik_geo;
mod interop;
mod jacobian;
mod lagrangian;
mod pickle;
mod robot;
mod singularity;

use errors::guard;
use pyo3::prelude::*;

/// The compiled core of the `denavit` package.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    guard(|| {
        m.add("__version__", env!("CARGO_PKG_VERSION"))?;
        errors::register(m)?;
        robot::register(m)?;
        jacobian::register(m)?;
        lagrangian::register(m)?;
        ik::register(m)?;
        ik_geo::register(m)?;
        pickle::register(m)?;
        derivatives::register(m)?;
        Ok(())
    })
}
