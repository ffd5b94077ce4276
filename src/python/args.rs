//! Integer arguments that Python may give out of range: [`Int`] accepts any Python `int` (and
//! anything with `__index__`, as pyo3's integer conversions do) and is checked where it is used,
//! naming the parameter and the accepted range, so `restarts=-1` or `samples=10**30` raise
//! `InvalidParameterError` (a `DenavitError`, so a `ValueError`) instead of pyo3's
//! `OverflowError`. Non-integers still raise pyo3's `TypeError` naming the argument.

use super::errors::to_py;
use pyo3::prelude::*;
use pyo3::types::PyInt;

/// A Python integer of any size, as given (see the module documentation).
#[derive(Debug, Clone, Copy)]
pub enum Int {
    /// A value that fits in `i128`.
    Small(i128),
    /// A value beyond `i128`, with its sign.
    Huge { negative: bool },
}

impl<'a, 'py> FromPyObject<'a, 'py> for Int {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> Result<Self, Self::Error> {
        match obj.extract::<i128>() {
            Ok(v) => Ok(Int::Small(v)),
            Err(e) => {
                let py = obj.py();
                if !e.is_instance_of::<pyo3::exceptions::PyOverflowError>(py) {
                    return Err(e);
                }
                // beyond i128: only its sign matters for the message
                let index = obj.call_method0("__index__")?;
                let negative = index.lt(PyInt::new(py, 0))?;
                Ok(Int::Huge { negative })
            }
        }
    }
}

impl Int {
    /// The value when it lies in `lo..=hi`, else `InvalidParameterError` naming `what` and
    /// the range.
    pub fn in_range(self, what: &str, lo: i128, hi: i128) -> PyResult<i128> {
        match self {
            Int::Small(v) if (lo..=hi).contains(&v) => Ok(v),
            other => Err(to_py(crate::Error::InvalidParameter {
                what: what.into(),
                message: format!(
                    "{} is out of range: expected an integer in {lo}..={hi}",
                    other.describe()
                ),
            })),
        }
    }

    /// A count or index: `0..=usize::MAX`.
    pub fn to_usize(self, what: &str) -> PyResult<usize> {
        self.at_least(what, 0)
    }

    /// A count of at least `lo`, up to `usize::MAX`.
    pub fn at_least(self, what: &str, lo: usize) -> PyResult<usize> {
        let v = self.in_range(what, lo as i128, usize::MAX as i128)?;
        Ok(v as usize)
    }

    /// A seed or other unsigned 64-bit value.
    pub fn to_u64(self, what: &str) -> PyResult<u64> {
        let v = self.in_range(what, 0, u64::MAX as i128)?;
        Ok(v as u64)
    }

    /// A signed 64-bit value.
    pub fn to_i64(self, what: &str) -> PyResult<i64> {
        let v = self.in_range(what, i64::MIN as i128, i64::MAX as i128)?;
        Ok(v as i64)
    }

    fn describe(self) -> String {
        match self {
            Int::Small(v) => v.to_string(),
            Int::Huge { negative: true } => "a negative integer beyond -2**127".into(),
            Int::Huge { negative: false } => "an integer beyond 2**127".into(),
        }
    }
}
