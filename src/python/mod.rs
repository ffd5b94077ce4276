//! Python bindings (`denavit._core`), compiled only with the `python` feature.
//!
//! One file per area: `errors` maps [`crate::Error`] to the exception tree (the only place that
//! does), `convert` turns array-likes into checked `f64` buffers and back, `robot` is the
//! `Robot` class with its model-level methods; each algorithm family adds its own `Robot`
//! methods in its own file (pyo3's `multiple-pymethods`), declared once with
//! `declare::robot_methods!` (which also gives each its `_core.pyi` entry and its `guard`).
//! `args` holds argument types with their own range checks (`args::Int`).
//! Every entry point returns `PyResult`; nothing here may panic (see `guard`).

mod actuators;
mod args;
mod convert;
mod declare;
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
mod simd;
mod singularity;

use errors::guard;
use pyo3::prelude::*;

/// The generated entries of `_core.pyi`, one `(class, section, decorators, name, signature,
/// doc)` per declared method (see `declare`); `tests/python/test_stubs.py` checks the stub
/// against them and rewrites its generated sections with `--write`.
#[pyfunction]
#[allow(clippy::type_complexity)]
fn __stub_entries__() -> PyResult<
    Vec<(
        &'static str,
        &'static str,
        &'static str,
        &'static str,
        &'static str,
        &'static str,
    )>,
> {
    guard(|| {
        let all = [
            dynamics::STUBS,
            derivatives::STUBS,
            jacobian::STUBS,
            singularity::STUBS,
            ik::STUBS,
            export::STUBS,
            pickle::STUBS,
            interop::STUBS,
            robot::STUBS,
            robot::STUBS_ROBOT,
            actuators::STUBS_ROBOT,
            export::STUBS_ROBOT,
            robot::STUBS_DHLINK,
            derivatives::STUBS_IDENTIFICATION,
            jacobian::STUBS_SINGULARITY_REPORT,
            singularity::STUBS_SINGULARITY_CAUSE,
            lagrangian::STUBS_COUPLING,
            lagrangian::STUBS_PLANAR_ELBOW,
            lagrangian::STUBS_SIMULATION_RESULT,
            lagrangian::STUBS_JOINT_TRAJECTORY,
        ];
        Ok(all
            .iter()
            .flat_map(|s| s.iter())
            .map(|e| (e.class, e.section, e.decorators, e.name, e.signature, e.doc))
            .collect())
    })
}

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
        m.add_function(wrap_pyfunction!(__stub_entries__, m)?)?;
        Ok(())
    })
}
