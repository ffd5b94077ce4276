//! Array-likes in, numpy arrays out. Every input is checked here once: dtype (bool, int and
//! float convert; complex, object and str are refused), shape, and finiteness (the error names
//! the index). Non-contiguous and Fortran-ordered arrays are copied into row-major buffers.

use super::errors::{DTypeError, DimensionError, NonFiniteError};
use nalgebra::{DMatrix, Matrix4};
use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{IntoPyArray, PyArrayDyn, PyArrayMethods};
use pyo3::exceptions::{PyMemoryError, PyTypeError, PyValueError};
use pyo3::prelude::*;

/// A row-major buffer of `rows x cols` values; `batched` says whether the input had a leading
/// batch axis (so the output should too).
pub struct Rows {
    pub data: Vec<f64>,
    pub rows: usize,
    pub cols: usize,
    pub batched: bool,
}

impl Rows {
    pub fn row(&self, r: usize) -> &[f64] {
        &self.data[r * self.cols..(r + 1) * self.cols]
    }
}

/// Any array-like as an `f64` array of any shape, with the shape.
pub fn to_f64_array(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<(Vec<f64>, Vec<usize>)> {
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
        let ro = a
            .try_readonly()
            .map_err(|e| DTypeError::new_err(format!("{what}: cannot be read ({e})")))?;
        let view = ro.as_array();
        let shape = view.shape().to_vec();
        // A broadcast view can be far larger than its memory: size the copy before making it.
        let mut data = alloc(view.len(), what)?;
        match view.as_slice() {
            Some(s) => data.copy_from_slice(s),
            None => data.iter_mut().zip(view.iter()).for_each(|(d, s)| *d = *s),
        }
        return Ok((data, shape));
    }
    let py = obj.py();
    let np = py.import("numpy")?;
    let arr = np.call_method1("asarray", (obj,)).map_err(|e| {
        // Only "not numbers" failures are dtype errors; MemoryError, KeyboardInterrupt and the
        // like pass through unchanged.
        if e.is_instance_of::<PyValueError>(py) || e.is_instance_of::<PyTypeError>(py) {
            DTypeError::new_err(format!(
                "{what}: cannot be read as an array of numbers ({})",
                e.value(py)
            ))
        } else {
            e
        }
    })?;
    let kind: String = arr.getattr("dtype")?.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "f" | "i" | "u" | "b") {
        let dt: String = arr.getattr("dtype")?.str()?.extract()?;
        return Err(DTypeError::new_err(format!(
            "{what}: dtype {dt} is not real numbers (use float64)"
        )));
    }
    let size: usize = arr.getattr("size")?.extract()?;
    check_size(size, what)?;
    // Not `ascontiguousarray`: it turns a 0-d array into shape (1,), hiding a scalar passed for q.
    let kwargs = pyo3::types::PyDict::new(py);
    kwargs.set_item("dtype", "float64")?;
    kwargs.set_item("order", "C")?;
    let arr = np.call_method("asarray", (arr,), Some(&kwargs))?;
    let a = arr.cast::<PyArrayDyn<f64>>()?;
    let ro = a
        .try_readonly()
        .map_err(|e| DTypeError::new_err(format!("{what}: cannot be read ({e})")))?;
    let view = ro.as_array();
    let mut data = alloc(view.len(), what)?;
    data.iter_mut().zip(view.iter()).for_each(|(d, s)| *d = *s);
    Ok((data, view.shape().to_vec()))
}

/// Most elements one input or output buffer may have (2^31 doubles, 16 GiB). Bigger requests
/// (typically a broadcast view of 10^12 rows) are refused with `MemoryError` instead of letting
/// the allocator abort the process.
pub const MAX_ELEMENTS: usize = 1 << 31;

fn check_size(n: usize, what: &str) -> PyResult<()> {
    if n > MAX_ELEMENTS {
        return Err(PyMemoryError::new_err(format!(
            "{what}: {n} elements is more than denavit handles in one call ({MAX_ELEMENTS}); split the batch"
        )));
    }
    Ok(())
}

/// A zeroed buffer of `n` doubles, or `MemoryError` (never an abort) when it cannot be had.
pub fn alloc(n: usize, what: &str) -> PyResult<Vec<f64>> {
    check_size(n, what)?;
    let mut v: Vec<f64> = Vec::new();
    v.try_reserve_exact(n)
        .map_err(|_| PyMemoryError::new_err(format!("{what}: cannot allocate {n} elements")))?;
    v.resize(n, 0.0);
    Ok(v)
}

fn check_finite(what: &str, data: &[f64], shape: &[usize]) -> PyResult<()> {
    if let Some(k) = data.iter().position(|x| !x.is_finite()) {
        let mut idx = vec![0usize; shape.len()];
        let mut rem = k;
        for d in (0..shape.len()).rev() {
            idx[d] = rem % shape[d].max(1);
            rem /= shape[d].max(1);
        }
        let idx: Vec<String> = idx.iter().map(|i| i.to_string()).collect();
        return Err(NonFiniteError::new_err(format!(
            "{what}[{}] is not finite ({})",
            idx.join(", "),
            data[k]
        )));
    }
    Ok(())
}

/// An input of shape `(cols,)` or `(N, cols)`, finite.
pub fn rows(obj: &Bound<'_, PyAny>, what: &str, cols: usize) -> PyResult<Rows> {
    let (data, shape) = to_f64_array(obj, what)?;
    let r = match shape.as_slice() {
        [c] if *c == cols => Rows {
            data,
            rows: 1,
            cols,
            batched: false,
        },
        [n, c] if *c == cols => Rows {
            data,
            rows: *n,
            cols,
            batched: true,
        },
        _ => {
            return Err(DimensionError::new_err(format!(
                "{what}: expected shape ({cols},) or (N, {cols}), got {}",
                shape_str(&shape)
            )))
        }
    };
    check_finite(what, &r.data, &shape)?;
    Ok(r)
}

/// An input of shape `(len,)`, finite.
pub fn vector(obj: &Bound<'_, PyAny>, what: &str, len: usize) -> PyResult<Vec<f64>> {
    let (data, shape) = to_f64_array(obj, what)?;
    if shape.as_slice() != [len] {
        return Err(DimensionError::new_err(format!(
            "{what}: expected shape ({len},), got {}",
            shape_str(&shape)
        )));
    }
    check_finite(what, &data, &shape)?;
    Ok(data)
}

/// An input of shape `shape` exactly, finite.
pub fn fixed(obj: &Bound<'_, PyAny>, what: &str, shape: &[usize]) -> PyResult<Vec<f64>> {
    let (data, got) = to_f64_array(obj, what)?;
    if got.as_slice() != shape {
        return Err(DimensionError::new_err(format!(
            "{what}: expected shape {}, got {}",
            shape_str(shape),
            shape_str(&got)
        )));
    }
    check_finite(what, &data, &got)?;
    Ok(data)
}

/// The array-like behind a pose argument: numpy arrays and nested lists as they are; an object
/// with a 4x4 `.A` (spatialmath / Robotics Toolbox `SE3`; `.A` is a list of arrays when the
/// `SE3` holds several poses) or `.homogeneous` (Pinocchio `SE3`) gives that matrix; a list or
/// tuple of such objects gives the list of their matrices (read as `(N, 4, 4)`). Every function
/// that takes poses reads them through this.
pub fn pose_source<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    if obj.cast::<numpy::PyUntypedArray>().is_ok() {
        return Ok(obj.clone());
    }
    for attr in ["A", "homogeneous"] {
        if obj.hasattr(attr)? {
            return obj.getattr(attr);
        }
    }
    let items: Option<Vec<Bound<'py, PyAny>>> = if let Ok(l) = obj.cast::<pyo3::types::PyList>() {
        Some(l.iter().collect())
    } else if let Ok(t) = obj.cast::<pyo3::types::PyTuple>() {
        Some(t.iter().collect())
    } else {
        None
    };
    if let Some(items) = items {
        if let Some(first) = items.first() {
            if first.hasattr("A")? || first.hasattr("homogeneous")? {
                let mats = items
                    .iter()
                    .map(pose_source)
                    .collect::<PyResult<Vec<_>>>()?;
                return Ok(pyo3::types::PyList::new(obj.py(), mats)?.into_any());
            }
        }
    }
    Ok(obj.clone())
}

/// A 4x4 pose: an array-like, a spatialmath `SE3` (`.A`) or a Pinocchio `SE3` (`.homogeneous`).
pub fn pose(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Matrix4<f64>> {
    let src = pose_source(obj)?;
    let d = fixed(&src, what, &[4, 4])?;
    Ok(Matrix4::from_row_slice(&d))
}

pub fn shape_str(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(|s| s.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// A numpy array of `shape` from row-major data.
pub fn array<'py>(py: Python<'py>, shape: &[usize], data: Vec<f64>) -> PyResult<Bound<'py, PyAny>> {
    let a = ArrayD::from_shape_vec(IxDyn(shape), data)
        .map_err(|e| DimensionError::new_err(e.to_string()))?;
    Ok(a.into_pyarray(py).into_any())
}

/// A 4x4 matrix as a numpy array.
pub fn mat4<'py>(py: Python<'py>, m: &Matrix4<f64>) -> PyResult<Bound<'py, PyAny>> {
    let mut v = Vec::with_capacity(16);
    for r in 0..4 {
        for c in 0..4 {
            v.push(m[(r, c)]);
        }
    }
    array(py, &[4, 4], v)
}

/// A dynamic matrix as a 2-D numpy array.
pub fn dmatrix<'py>(py: Python<'py>, m: &DMatrix<f64>) -> PyResult<Bound<'py, PyAny>> {
    let mut v = Vec::with_capacity(m.len());
    for r in 0..m.nrows() {
        for c in 0..m.ncols() {
            v.push(m[(r, c)]);
        }
    }
    array(py, &[m.nrows(), m.ncols()], v)
}

/// Write a column-major nalgebra matrix into a row-major slice.
pub fn write_row_major<R: nalgebra::Dim, C: nalgebra::Dim, S: nalgebra::RawStorage<f64, R, C>>(
    m: &nalgebra::Matrix<f64, R, C, S>,
    out: &mut [f64],
) {
    let nc = m.ncols();
    for r in 0..m.nrows() {
        for c in 0..nc {
            out[r * nc + c] = m[(r, c)];
        }
    }
}

/// The output shape: `(N, *item)` when batched, `item` otherwise.
pub fn out_shape(batched: bool, n: usize, item: &[usize]) -> Vec<usize> {
    let mut s = Vec::with_capacity(item.len() + 1);
    if batched {
        s.push(n);
    }
    s.extend_from_slice(item);
    s
}
