//! The one mapping from [`crate::Error`] to Python exceptions.
//!
//! Tree: `DenavitError(ValueError)` is the base; `DimensionError`, `NonFiniteError`,
//! `UnknownNameError` (also a `KeyError`), `UrdfError`, `UnsupportedJointError(UrdfError)`,
//! `DHTableError`, `InvalidParameterError`, `NotPositiveDefiniteError`, `NotConvergedError`,
//! `NumericalError`, `DenavitIOError` (also an `OSError`) derive from it.

use crate::error::Error;
use pyo3::exceptions::{PyKeyError, PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

pyo3::create_exception!(
    denavit,
    DenavitError,
    PyValueError,
    "Base of every denavit error (a ValueError)."
);
pyo3::create_exception!(
    denavit,
    DimensionError,
    DenavitError,
    "An input has the wrong shape or size."
);
pyo3::create_exception!(
    denavit,
    NonFiniteError,
    DenavitError,
    "An input contains NaN or infinity."
);
pyo3::create_exception!(
    denavit,
    DTypeError,
    DenavitError,
    "An input's dtype cannot be converted to float64 (complex, object, str)."
);
pyo3::create_exception!(
    denavit,
    UrdfError,
    DenavitError,
    "A URDF document cannot be turned into a model."
);
pyo3::create_exception!(
    denavit,
    UnsupportedJointError,
    UrdfError,
    "A joint type denavit does not model (floating, planar, ...)."
);
pyo3::create_exception!(
    denavit,
    DHTableError,
    DenavitError,
    "A DH table (in code or in a file) is not valid."
);
pyo3::create_exception!(
    denavit,
    InvalidParameterError,
    DenavitError,
    "A parameter outside its valid range."
);
pyo3::create_exception!(
    denavit,
    NotPositiveDefiniteError,
    DenavitError,
    "A matrix that must be positive definite is not."
);
pyo3::create_exception!(
    denavit,
    NotConvergedError,
    DenavitError,
    "An iterative method stopped before meeting its tolerance."
);
pyo3::create_exception!(
    denavit,
    NumericalError,
    DenavitError,
    "A computation produced a non-finite result."
);

/// `UnknownNameError` derives from both `DenavitError` and `KeyError`, `DenavitIOError` from
/// `DenavitError` and `OSError`; `create_exception!` makes single-base classes, so these two are
/// made with `type()` at import time.
static UNKNOWN_NAME: pyo3::sync::PyOnceLock<Py<pyo3::types::PyType>> =
    pyo3::sync::PyOnceLock::new();
static IO_ERROR: pyo3::sync::PyOnceLock<Py<pyo3::types::PyType>> = pyo3::sync::PyOnceLock::new();

fn make_type(
    py: Python<'_>,
    name: &str,
    bases: Bound<'_, PyTuple>,
    doc: &str,
) -> PyResult<Py<pyo3::types::PyType>> {
    let builtins = py.import("builtins")?;
    let ns = pyo3::types::PyDict::new(py);
    ns.set_item("__doc__", doc)?;
    ns.set_item("__module__", "denavit")?;
    let t = builtins.getattr("type")?.call1((name, bases, ns))?;
    Ok(t.cast_into::<pyo3::types::PyType>()?.unbind())
}

fn unknown_name(py: Python<'_>) -> PyResult<&Bound<'_, pyo3::types::PyType>> {
    UNKNOWN_NAME
        .get_or_try_init(py, || {
            let bases = PyTuple::new(
                py,
                [
                    py.get_type::<DenavitError>().into_any(),
                    py.get_type::<PyKeyError>().into_any(),
                ],
            )?;
            make_type(
                py,
                "UnknownNameError",
                bases,
                "A frame or joint name the model does not have.",
            )
        })
        .map(|t| t.bind(py))
}

fn io_error(py: Python<'_>) -> PyResult<&Bound<'_, pyo3::types::PyType>> {
    IO_ERROR
        .get_or_try_init(py, || {
            let bases = PyTuple::new(
                py,
                [
                    py.get_type::<DenavitError>().into_any(),
                    py.get_type::<PyOSError>().into_any(),
                ],
            )?;
            let t = make_type(
                py,
                "DenavitIOError",
                bases,
                "A file could not be read or written.",
            )?;
            // `DenavitIOError.__new__` would resolve to `ValueError.__new__`, which Python
            // refuses for an `OSError` layout; unpicklers that call `cls.__new__(cls, *args)`
            // (tblib, installed by dask.distributed to ship worker errors) need `OSError`'s.
            t.bind(py)
                .setattr("__new__", py.get_type::<PyOSError>().getattr("__new__")?)?;
            Ok(t)
        })
        .map(|t| t.bind(py))
}

/// Convert a crate error into the matching Python exception.
pub fn to_py(e: Error) -> PyErr {
    let msg = e.to_string();
    match e {
        Error::SizeMismatch { .. } => DimensionError::new_err(msg),
        Error::NonFinite { .. } => NonFiniteError::new_err(msg),
        Error::UnknownFrame { .. } | Error::UnknownJoint { .. } => {
            Python::attach(|py| match unknown_name(py) {
                Ok(t) => PyErr::from_type(t.clone(), msg),
                Err(e) => e,
            })
        }
        Error::Urdf { .. } => UrdfError::new_err(msg),
        Error::UnsupportedJoint { .. } => UnsupportedJointError::new_err(msg),
        Error::DhTable { .. } => DHTableError::new_err(msg),
        Error::InvalidParameter { .. } => InvalidParameterError::new_err(msg),
        Error::NotPositiveDefinite { .. } => NotPositiveDefiniteError::new_err(msg),
        Error::NotConverged { .. } => NotConvergedError::new_err(msg),
        Error::Numerical { .. } => NumericalError::new_err(msg),
        Error::Io { .. } => Python::attach(|py| match io_error(py) {
            Ok(t) => PyErr::from_type(t.clone(), msg),
            Err(e) => e,
        }),
        Error::OutOfMemory { .. } => pyo3::exceptions::PyMemoryError::new_err(msg),
        // the exception the signal handler raised (KeyboardInterrupt for Ctrl-C)
        Error::Interrupted => match PENDING_SIGNAL.lock().ok().and_then(|mut p| p.take()) {
            Some(e) => e,
            None => pyo3::exceptions::PyKeyboardInterrupt::new_err("interrupted"),
        },
    }
}

/// The exception a signal handler raised while a computation ran with the GIL released; raised
/// by the call once its work has stopped (see [`signal_pending`]).
static PENDING_SIGNAL: std::sync::Mutex<Option<PyErr>> = std::sync::Mutex::new(None);

/// The interruption hook of [`crate::parallel`]: runs Python's pending signal handlers (they
/// only run on the main thread; elsewhere this is a no-op) and keeps the exception one raised.
fn signal_pending() -> bool {
    Python::attach(|py| match py.check_signals() {
        Ok(()) => false,
        Err(e) => {
            if let Ok(mut p) = PENDING_SIGNAL.lock() {
                *p = Some(e);
            }
            true
        }
    })
}

/// Extension for `Result<T, Error>` -> `PyResult<T>`.
pub trait IntoPyResult<T> {
    /// Map the error with [`to_py`].
    fn py(self) -> PyResult<T>;
}

impl<T> IntoPyResult<T> for crate::Result<T> {
    fn py(self) -> PyResult<T> {
        self.map_err(to_py)
    }
}

// `guard` relies on unwinding; with `panic = "abort"` a panic would take Python down.
#[cfg(not(panic = "unwind"))]
compile_error!(
    "the Python bindings need panic = \"unwind\" (guard catches panics at the boundary)"
);

thread_local! {
    /// Armed by `_core._panic_next_guard()`: the next `guard` on this thread panics inside its
    /// closure, so tests can prove an entry point runs inside `guard` (see `test_guard.py`).
    static PANIC_NEXT: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Run `f`, turning a Rust panic into a `DenavitError` instead of letting it reach Python.
/// A last line of defence: library code returns errors and should never panic. Every pyo3
/// entry point's body is one `guard(|| ...)` call (`tests/python_guard.rs` checks the source).
pub fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    let f = || {
        if PANIC_NEXT.with(|p| p.replace(false)) {
            // resume_unwind: a panic without the panic hook's message on stderr
            std::panic::resume_unwind(Box::new("injected by _panic_next_guard"));
        }
        f()
    };
    let stop = crate::parallel::Interrupt::new();
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        // a computation that stopped early for Ctrl-C returns what it had: not a result
        Ok(Ok(_)) if stop.check().is_err() => Err(to_py(Error::Interrupted)),
        Ok(r) => r,
        Err(p) => {
            let what = p
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| p.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown".into());
            Err(DenavitError::new_err(format!(
                "internal error (please report): {what}"
            )))
        }
    }
}

/// Test hook: arm (`True`) or disarm (`False`) one injected panic in the next `guard` on this
/// thread. This call's own guard runs first, so disarming an armed panic raises it here.
#[pyfunction]
#[pyo3(signature = (armed=true))]
fn _panic_next_guard(armed: bool) -> PyResult<()> {
    guard(|| {
        PANIC_NEXT.with(|p| p.set(armed));
        Ok(())
    })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    crate::parallel::set_hook(signal_pending);
    m.add_function(wrap_pyfunction!(_panic_next_guard, m)?)?;
    m.add("DenavitError", py.get_type::<DenavitError>())?;
    m.add("DimensionError", py.get_type::<DimensionError>())?;
    m.add("NonFiniteError", py.get_type::<NonFiniteError>())?;
    m.add("DTypeError", py.get_type::<DTypeError>())?;
    m.add("UrdfError", py.get_type::<UrdfError>())?;
    m.add(
        "UnsupportedJointError",
        py.get_type::<UnsupportedJointError>(),
    )?;
    m.add("DHTableError", py.get_type::<DHTableError>())?;
    m.add(
        "InvalidParameterError",
        py.get_type::<InvalidParameterError>(),
    )?;
    m.add(
        "NotPositiveDefiniteError",
        py.get_type::<NotPositiveDefiniteError>(),
    )?;
    m.add("NotConvergedError", py.get_type::<NotConvergedError>())?;
    m.add("NumericalError", py.get_type::<NumericalError>())?;
    m.add("UnknownNameError", unknown_name(py)?)?;
    m.add("DenavitIOError", io_error(py)?)?;
    Ok(())
}
