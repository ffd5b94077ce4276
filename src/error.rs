//! The one error type of the crate.
//!
//! Every fallible function returns [`Result<T>`]. Variants carry the context a user needs to fix
//! the input: the expected and the actual size, the offending name, the URDF element. The Python
//! bindings map each variant to one exception class in `src/python/errors.rs`.

use thiserror::Error as ThisError;

/// Everything that can go wrong in denavit.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, ThisError)]
pub enum Error {
    /// An input has the wrong number of elements.
    #[error("{what}: expected {expected} elements, got {got}")]
    SizeMismatch {
        /// Which input (for example `"q"`).
        what: String,
        /// The size that was expected.
        expected: usize,
        /// The size that was given.
        got: usize,
    },
    /// An input contains NaN or infinity.
    #[error("{what}: element {index} is not finite ({value})")]
    NonFinite {
        /// Which input.
        what: String,
        /// Flat index of the first offending element.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// A frame name that the model does not have.
    #[error("unknown frame '{}'{}", short(.name), suggest(.suggestions))]
    UnknownFrame {
        /// The name that was asked for.
        name: String,
        /// Close matches among the model's frames.
        suggestions: Vec<String>,
    },
    /// A joint name that the model does not have.
    #[error("unknown joint '{}'{}", short(.name), suggest(.suggestions))]
    UnknownJoint {
        /// The name that was asked for.
        name: String,
        /// Close matches among the model's joints.
        suggestions: Vec<String>,
    },
    /// A URDF document that cannot be turned into a model.
    #[error("URDF {element}: {message}")]
    Urdf {
        /// The element at fault (for example `joint 'elbow'`, or `document` for XML errors).
        element: String,
        /// What is wrong with it.
        message: String,
    },
    /// A joint type that denavit does not model.
    #[error("joint '{name}' has unsupported type '{kind}' (supported: revolute, continuous, prismatic, fixed)")]
    UnsupportedJoint {
        /// The joint's name.
        name: String,
        /// Its type as written.
        kind: String,
    },
    /// A DH table (in code or in a file) that is not valid.
    #[error("DH table: {message}")]
    DhTable {
        /// What is wrong.
        message: String,
    },
    /// A parameter outside its valid range (negative mass, bad tolerance, ...).
    #[error("invalid {what}: {message}")]
    InvalidParameter {
        /// Which parameter.
        what: String,
        /// Why it is invalid.
        message: String,
    },
    /// A matrix that must be positive definite is not (for example a mass matrix).
    #[error("{what} is not positive definite{}", detail_suffix(.detail))]
    NotPositiveDefinite {
        /// Which matrix.
        what: String,
        /// Extra information, if any.
        detail: String,
    },
    /// An iterative method stopped before meeting its tolerance.
    #[error("not converged after {iterations} iterations (residual {residual:e})")]
    NotConverged {
        /// Iterations taken.
        iterations: usize,
        /// Residual at the end.
        residual: f64,
    },
    /// A file could not be read or written.
    #[error("I/O error on '{path}': {message}")]
    Io {
        /// The path involved.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// The computation produced a non-finite result (for example at an exact singularity).
    #[error("numerical failure in {what}: {message}")]
    Numerical {
        /// Which computation.
        what: String,
        /// What happened.
        message: String,
    },
    /// A buffer whose size depends on the input cannot be allocated (or its size overflows).
    #[error("{what}: cannot allocate {}", bytes_str(*.bytes))]
    OutOfMemory {
        /// What the buffer is for (for example `"mass matrix (12000 x 12000)"`).
        what: String,
        /// The size asked for, in bytes (`usize::MAX` when the size itself overflows).
        bytes: usize,
    },
    /// The computation was interrupted (Ctrl-C, or the host asked it to stop).
    #[error("interrupted")]
    Interrupted,
}

fn bytes_str(b: usize) -> String {
    if b == usize::MAX {
        "more bytes than the address space holds".into()
    } else if b >= 1 << 30 {
        format!("{:.1} GiB ({b} bytes)", b as f64 / (1u64 << 30) as f64)
    } else {
        format!("{b} bytes")
    }
}

/// A zeroed vector of `n` values, or [`Error::OutOfMemory`] (never an abort) when it cannot be
/// had; `what` names the buffer in the error.
///
/// # Errors
/// [`Error::OutOfMemory`] (with `what()` and the bytes asked for) when the allocation fails or its
/// size overflows.
pub fn try_zeroed<T: Clone + Default>(n: usize, what: impl FnOnce() -> String) -> Result<Vec<T>> {
    let mut v = Vec::new();
    match n.checked_mul(std::mem::size_of::<T>()) {
        Some(bytes) if bytes <= isize::MAX as usize => {
            if v.try_reserve_exact(n).is_err() {
                return Err(Error::OutOfMemory {
                    what: what(),
                    bytes,
                });
            }
        }
        _ => {
            return Err(Error::OutOfMemory {
                what: what(),
                bytes: usize::MAX,
            })
        }
    }
    v.resize(n, T::default());
    Ok(v)
}

/// A name as messages show it: at most 100 characters, then how long it was (a message stays
/// short whatever was asked for).
fn short(name: &str) -> String {
    const SHOWN: usize = 100;
    match name.char_indices().nth(SHOWN) {
        None => name.to_string(),
        Some((cut, _)) => format!("{}... ({} characters)", &name[..cut], name.chars().count()),
    }
}

fn suggest(s: &[String]) -> String {
    if s.is_empty() {
        String::new()
    } else {
        format!(" (did you mean: {}?)", s.join(", "))
    }
}

fn detail_suffix(s: &str) -> String {
    if s.is_empty() {
        String::new()
    } else {
        format!(": {s}")
    }
}

impl Error {
    /// The same error, saying which row of a batch it came from (prefixes `what` or the message
    /// with `row N: `).
    pub fn in_row(self, row: usize) -> Error {
        let tag = |s: String| format!("row {row}: {s}");
        match self {
            Error::SizeMismatch {
                what,
                expected,
                got,
            } => Error::SizeMismatch {
                what: tag(what),
                expected,
                got,
            },
            Error::NonFinite { what, index, value } => Error::NonFinite {
                what: tag(what),
                index,
                value,
            },
            Error::InvalidParameter { what, message } => Error::InvalidParameter {
                what: tag(what),
                message,
            },
            Error::NotPositiveDefinite { what, detail } => Error::NotPositiveDefinite {
                what: tag(what),
                detail,
            },
            Error::Numerical { what, message } => Error::Numerical {
                what: tag(what),
                message,
            },
            other => other,
        }
    }
}

/// The crate's result type.
pub type Result<T> = std::result::Result<T, Error>;

/// Check that `x` has `expected` elements and that all are finite.
pub(crate) fn check_vector(what: &str, x: &[f64], expected: usize) -> Result<()> {
    if x.len() != expected {
        return Err(Error::SizeMismatch {
            what: what.into(),
            expected,
            got: x.len(),
        });
    }
    check_finite(what, x)
}

/// Check that all elements of `x` are finite.
pub(crate) fn check_finite(what: &str, x: &[f64]) -> Result<()> {
    match x.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(Error::NonFinite {
            what: what.into(),
            index,
            value: x[index],
        }),
        None => Ok(()),
    }
}

/// Names among `candidates` close to `name` (edit distance, substring), best first, at most 5.
pub(crate) fn close_matches<'a>(
    name: &str,
    candidates: impl Iterator<Item = &'a str>,
) -> Vec<String> {
    // Bounded work: a name or candidate longer than this is matched by nothing (an edit
    // distance between long strings is quadratic, and no one mistypes a 1 MB name).
    const LONGEST: usize = 128;
    if name.len() > LONGEST {
        return Vec::new();
    }
    let lname = name.to_lowercase();
    let candidates = candidates.filter(|c| c.len() <= LONGEST);
    let mut scored: Vec<(usize, String)> = candidates
        .filter_map(|c| {
            let lc = c.to_lowercase();
            let limit = (lname.len().max(lc.len()) / 3).max(2);
            // the length difference bounds the distance from below: skip hopeless ones cheaply
            let d = if lname.len().abs_diff(lc.len()) > limit {
                usize::MAX
            } else {
                levenshtein(&lname, &lc)
            };
            if d <= limit || lc.contains(&lname) || (!lc.is_empty() && lname.contains(&lc)) {
                Some((d, c.to_string()))
            } else {
                None
            }
        })
        .collect();
    scored.sort();
    scored.into_iter().take(5).map(|(_, s)| s).collect()
}

fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != *cb))
                .min(prev[j + 1] + 1)
                .min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}
