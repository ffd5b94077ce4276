//! Array-likes in, numpy arrays out. Every input is checked here once: dtype (bool, int and
//! float convert; complex, object and str are refused), shape, and finiteness (the error names
//! the index). Aligned, C-contiguous float64 arrays are read in place (no copy: a batch costs no
//! memory beyond its output); anything else (lists, other dtypes, non-contiguous and
//! Fortran-ordered arrays) is copied once into a row-major buffer.

use super::errors::{DTypeError, DimensionError, NonFiniteError};
use nalgebra::{DMatrix, Matrix4};
use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{IntoPyArray, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyMemoryError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use std::borrow::Cow;

/// A row-major buffer of `rows x cols` values; `batched` says whether the input had a leading
/// batch axis (so the output should too). `data` borrows the caller's numpy buffer when it is an
/// aligned C-contiguous float64 array, and owns a converted copy otherwise.
pub struct Rows<'a> {
    pub data: Cow<'a, [f64]>,
    pub rows: usize,
    pub cols: usize,
    pub batched: bool,
}

impl Default for Rows<'_> {
    /// No rows (a placeholder for fixed-size arrays of inputs).
    fn default() -> Self {
        Rows {
            data: Cow::Borrowed(&[]),
            rows: 0,
            cols: 0,
            batched: false,
        }
    }
}

impl Rows<'_> {
    pub fn row(&self, r: usize) -> &[f64] {
        &self.data[r * self.cols..(r + 1) * self.cols]
    }
}

/// `obj` as a float64 numpy array in native byte order, or `None`: the array type check and two
/// field reads of its descriptor. rust-numpy's `cast::<PyArrayDyn<f64>>` fetches the float64
/// descriptor and calls `PyArray_EquivTypes` for every argument (about 200 instructions, the
/// largest part of a single call's conversion); anything this refuses still goes through the
/// general conversion, so only the speed differs.
pub fn as_f64_array<'a, 'py>(
    obj: &'a Bound<'py, PyAny>,
) -> Option<&'a Bound<'py, PyArrayDyn<f64>>> {
    use numpy::npyffi::{PyArrayObject, NPY_TYPES};
    // SAFETY: `obj` is a live object (we hold the GIL); after `PyArray_Check` it is a numpy
    // array whose `descr` is a valid descriptor for as long as the array lives.
    unsafe {
        if numpy::npyffi::PyArray_Check(obj.py(), obj.as_ptr()) == 0 {
            return None;
        }
        let descr = (*(obj.as_ptr() as *mut PyArrayObject)).fields.descr;
        let f = &(*descr).fields;
        let native = match f.byteorder as u8 {
            b'=' | b'|' => true,
            b'<' => cfg!(target_endian = "little"),
            b'>' => cfg!(target_endian = "big"),
            _ => false,
        };
        if f.type_num != NPY_TYPES::NPY_DOUBLE as std::ffi::c_int || !native {
            return None;
        }
        Some(obj.cast_unchecked::<PyArrayDyn<f64>>())
    }
}

/// The buffer of an aligned, C-contiguous, native-endian float64 array, read in place, with its
/// shape; `None` for anything else.
///
/// Safety of the read: the slice is taken while the caller holds the GIL and lives no longer
/// than the borrowed `obj`. denavit never creates a writable view of a caller's array, so the
/// only writers could be Python code in other threads while a batch runs with the GIL released;
/// that is the same contract numpy's own GIL-releasing functions (and rust-numpy's read-only
/// borrows, which do not see Python-side writes either) offer: results are then unspecified,
/// never memory-unsafe for us, since the buffer stays alive and the right size.
fn in_place<'a>(obj: &'a Bound<'_, PyAny>) -> Option<(&'a [f64], Vec<usize>)> {
    let a = as_f64_array(obj)?;
    if !flat_layout(a) {
        return None;
    }
    // SAFETY: contiguous and aligned (checked above), len elements of f64 (the dtype matched
    // exactly); see the function's doc for concurrent writers.
    let shape = a.shape().to_vec();
    let len: usize = shape.iter().product();
    if len == 0 {
        return Some((&[], shape));
    }
    let s = unsafe { std::slice::from_raw_parts(a.data() as *const f64, len) };
    Some((s, shape))
}

/// C-contiguous and aligned: the buffer can be used as a flat `[f64]` (in-place reads, `out=`).
fn flat_layout(a: &Bound<'_, PyArrayDyn<f64>>) -> bool {
    a.is_c_contiguous() && (a.data() as usize) % std::mem::align_of::<f64>() == 0
}

/// The common row count `N` of the batched inputs (`None` when none is batched), or
/// `DimensionError` when two batched inputs disagree.
pub fn batch_len<'a, R: std::borrow::Borrow<Rows<'a>>>(inputs: &[R]) -> PyResult<Option<usize>> {
    let mut n = None;
    for r in inputs.iter().map(|r| r.borrow()).filter(|r| r.batched) {
        match n {
            None => n = Some(r.rows),
            Some(m) if m != r.rows => {
                return Err(DimensionError::new_err(format!(
                    "batched inputs disagree on N: {} and {}",
                    m, r.rows
                )))
            }
            Some(_) => {}
        }
    }
    Ok(n)
}

/// Any array-like as an `f64` array of any shape, with the shape: in place when possible.
pub fn f64_array<'a>(
    obj: &'a Bound<'_, PyAny>,
    what: &str,
) -> PyResult<(Cow<'a, [f64]>, Vec<usize>)> {
    if let Some((s, shape)) = in_place(obj) {
        return Ok((Cow::Borrowed(s), shape));
    }
    let (v, shape) = to_f64_array(obj, what)?;
    Ok((Cow::Owned(v), shape))
}

/// Any array-like as an `f64` array of any shape, with the shape (always a copy).
pub fn to_f64_array(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<(Vec<f64>, Vec<usize>)> {
    if let Some(a) = as_f64_array(obj) {
        let ro = a
            .try_readonly()
            .map_err(|e| DTypeError::new_err(format!("{what}: cannot be read ({e})")))?;
        let view = ro.as_array();
        let shape = view.shape().to_vec();
        return Ok((copy_view(view, what)?, shape));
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
    let shape: Vec<usize> = arr.getattr("shape")?.extract()?;
    // Not `ascontiguousarray`: it turns a 0-d array into shape (1,), hiding a scalar passed for q.
    let kwargs = pyo3::types::PyDict::new(py);
    kwargs.set_item("dtype", "float64")?;
    kwargs.set_item("order", "C")?;
    let mut data = empty(size, what)?;
    // numpy converts a block at a time, so Ctrl-C is seen between blocks of a huge input
    let rows = shape.first().copied().unwrap_or(1).max(1);
    let per_block = (COPY_BLOCK / (size / rows).max(1)).max(1);
    let stop = crate::parallel::Interrupt::new();
    for a in (0..rows).step_by(per_block) {
        let part = if shape.is_empty() || per_block >= rows {
            arr.clone()
        } else {
            let b = (a + per_block).min(rows);
            arr.get_item(pyo3::types::PySlice::new(py, a as isize, b as isize, 1))?
        };
        let part = np.call_method("asarray", (part,), Some(&kwargs))?;
        let part = part.cast::<PyArrayDyn<f64>>()?;
        let ro = part
            .try_readonly()
            .map_err(|e| DTypeError::new_err(format!("{what}: cannot be read ({e})")))?;
        let view = ro.as_array();
        match view.as_slice() {
            Some(s) => data.extend_from_slice(s),
            None => data.extend(view.iter()),
        }
        interrupted(&stop)?;
    }
    Ok((data, shape))
}

/// Elements copied between two looks for Ctrl-C (8 MiB: a few milliseconds of a strided copy).
const COPY_BLOCK: usize = 1 << 20;

/// Ctrl-C (or another signal whose handler raised) seen by [`crate::parallel::Interrupt::poll`]:
/// the handler's exception.
fn interrupted(stop: &crate::parallel::Interrupt) -> PyResult<()> {
    stop.poll().map_err(super::errors::to_py)
}

/// A row-major copy of a float64 array of any layout (a broadcast or strided view can be far
/// larger than its memory: the copy is sized fallibly before it is made), looking for Ctrl-C
/// every [`COPY_BLOCK`] elements.
fn copy_view(view: numpy::ndarray::ArrayViewD<'_, f64>, what: &str) -> PyResult<Vec<f64>> {
    let mut data = empty(view.len(), what)?;
    if let Some(s) = view.as_slice() {
        data.extend_from_slice(s);
        return Ok(data);
    }
    let stop = crate::parallel::Interrupt::new();
    let Some(last) = view.ndim().checked_sub(1) else {
        data.extend(view.iter());
        return Ok(data);
    };
    let mut since = 0usize;
    for lane in view.lanes(numpy::ndarray::Axis(last)) {
        data.extend(lane.iter());
        since += lane.len().max(1);
        if since >= COPY_BLOCK {
            since = 0;
            interrupted(&stop)?;
        }
    }
    Ok(data)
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
    let mut v = empty(n, what)?;
    v.resize(n, 0.0);
    Ok(v)
}

/// An empty buffer with room for exactly `n` doubles (filled by pushes that never reallocate),
/// or `MemoryError`.
fn empty(n: usize, what: &str) -> PyResult<Vec<f64>> {
    check_size(n, what)?;
    let mut v: Vec<f64> = Vec::new();
    v.try_reserve_exact(n).map_err(|_| {
        PyMemoryError::new_err(format!(
            "{what}: cannot allocate {n} elements ({} bytes)",
            n.saturating_mul(8)
        ))
    })?;
    Ok(v)
}

/// `MemoryError` when less than [`HEADROOM`] bytes of address space are left. Loops that build
/// one Python object per row call it between blocks: Rust's small allocations abort the process
/// when they fail (only Python's raise), so such a loop stops while both still succeed.
pub fn check_headroom(what: &str, done: usize, total: usize) -> PyResult<()> {
    let mut v: Vec<u8> = Vec::new();
    // reserved, never touched: costs an mmap and an munmap, no memory
    let r = v.try_reserve_exact(HEADROOM);
    // The pointer must escape: an allocation whose only use is its own free may be removed by
    // LLVM (allocation elision), and then the probe "succeeds" without asking the kernel. The
    // fat-LTO release wheel is where this can happen (quick and dev builds kept the probe).
    std::hint::black_box(v.as_mut_ptr());
    r.map_err(|_| {
        PyMemoryError::new_err(format!(
            "{what}: memory ran out after {done} of {total} rows (each row's result is a Python object); split the batch"
        ))
    })
}

/// Address space [`check_headroom`] wants left (256 MiB): a worker thread whose malloc arena is
/// full asks glibc for a new heap, which reserves twice its 64 MiB maximum to align it.
const HEADROOM: usize = 256 << 20;

fn check_finite(what: &str, data: &[f64], shape: &[usize]) -> PyResult<()> {
    // a branch-free reduction first (vectorised), the index only when something is wrong
    if crate::linalg::all_finite(data) {
        return Ok(());
    }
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
pub fn rows<'a>(obj: &'a Bound<'_, PyAny>, what: &str, cols: usize) -> PyResult<Rows<'a>> {
    let (data, shape) = f64_array(obj, what)?;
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

/// A numpy array of `shape` from row-major data (small arrays are copied into a fresh numpy
/// array, which is cheaper than handing over the `Vec`; large ones are handed over).
pub fn array<'py>(py: Python<'py>, shape: &[usize], data: Vec<f64>) -> PyResult<Bound<'py, PyAny>> {
    if data.len() <= SMALL {
        return fill_array(py, shape, |out| {
            if out.len() != data.len() {
                return Err(DimensionError::new_err(format!(
                    "internal: {} values for shape {}",
                    data.len(),
                    shape_str(shape)
                )));
            }
            out.copy_from_slice(&data);
            Ok(())
        });
    }
    let a = ArrayD::from_shape_vec(IxDyn(shape), data)
        .map_err(|e| DimensionError::new_err(e.to_string()))?;
    Ok(a.into_pyarray(py).into_any())
}

/// Outputs up to this many elements are copied into numpy-owned memory by [`array`].
const SMALL: usize = 4096;

/// `f` fills the output of `shape`: a fresh array (`out` None), or the caller's `out` array,
/// which must be float64, C-contiguous, aligned, writeable, exactly `shape`, and share no memory
/// with `inputs` (refused with `DimensionError` / `DTypeError` naming what is wrong). Returns the
/// array written (`out` itself when given, as numpy's `out=`). If `f` fails, `out`'s contents
/// are unspecified.
pub fn fill_into<'py>(
    py: Python<'py>,
    shape: &[usize],
    out: Option<&Bound<'py, PyAny>>,
    inputs: &[&[f64]],
    f: impl FnOnce(&mut [f64]) -> PyResult<()>,
) -> PyResult<Bound<'py, PyAny>> {
    let Some(obj) = out.filter(|o| !o.is_none()) else {
        return fill_array(py, shape, f);
    };
    let a = as_f64_array(obj).ok_or(()).map_err(|_| {
        let got = match obj.getattr("dtype") {
            Ok(dt) => format!("an array of dtype {dt}"),
            Err(_) => obj
                .get_type()
                .name()
                .map(|n| n.to_string())
                .unwrap_or_else(|_| "an unknown type".into()),
        };
        DTypeError::new_err(format!(
            "out: expected a float64 (native byte order) numpy array of shape {}, got {got}",
            shape_str(shape),
        ))
    })?;
    if a.shape() != shape {
        return Err(DimensionError::new_err(format!(
            "out: expected shape {}, got {}",
            shape_str(shape),
            shape_str(a.shape())
        )));
    }
    if !flat_layout(a) {
        return Err(DimensionError::new_err(
            "out: must be a C-contiguous, aligned array (np.empty(shape) is)",
        ));
    }
    // SAFETY: reading the flags of a live array object we hold a reference to.
    let writeable =
        unsafe { (*a.as_array_ptr()).fields.flags } & numpy::npyffi::NPY_ARRAY_WRITEABLE != 0;
    if !writeable {
        return Err(DimensionError::new_err("out: the array is read-only"));
    }
    let len: usize = shape.iter().product();
    if len == 0 {
        f(&mut [])?;
        return Ok(obj.clone());
    }
    let (lo, hi) = (a.data() as usize, a.data() as usize + len * 8);
    for s in inputs {
        let (a0, a1) = (s.as_ptr() as usize, s.as_ptr() as usize + s.len() * 8);
        if !s.is_empty() && a0 < hi && lo < a1 {
            return Err(DimensionError::new_err(
                "out: shares memory with an input (use a separate array)",
            ));
        }
    }
    // SAFETY: C-contiguous, aligned, writeable, `len` f64 elements (checked above), and no input
    // slice overlaps it. Python code cannot touch it while we hold the GIL; a batch that releases
    // the GIL has the same contract as numpy's own `out=` (concurrent writers from other Python
    // threads give unspecified values, never out-of-bounds access).
    let buf = unsafe { std::slice::from_raw_parts_mut(a.data(), len) };
    f(buf)?;
    Ok(obj.clone())
}

/// A fresh zeroed C-ordered float64 numpy array of `shape`, filled in place by `f` before it is
/// handed to Python (`MemoryError` when too large).
pub fn fill_array<'py>(
    py: Python<'py>,
    shape: &[usize],
    f: impl FnOnce(&mut [f64]) -> PyResult<()>,
) -> PyResult<Bound<'py, PyAny>> {
    let n = shape.iter().try_fold(1usize, |a, &b| a.checked_mul(b));
    check_size(n.unwrap_or(usize::MAX), "output")?;
    let a = zeros(py, shape)?;
    // SAFETY: just created by us (C-contiguous, aligned, `len` elements) and not yet visible to
    // Python or anything else; the slice does not outlive this call.
    let len: usize = a.shape().iter().product();
    if len == 0 {
        f(&mut [])?;
        return Ok(a.into_any());
    }
    let s = unsafe { std::slice::from_raw_parts_mut(a.data(), len) };
    f(s)?;
    Ok(a.into_any())
}

/// Outputs up to this many elements (1 MiB) are zeroed by [`zeros`] itself, larger ones by
/// calloc (glibc serves smaller ones from its heap, where calloc writes the zeros anyway).
const SMALL_ZEROED: usize = 1 << 17;

/// A zeroed C-ordered float64 numpy array of `shape`, or the `MemoryError` numpy raised (with
/// the size asked for) when it cannot be allocated. (rust-numpy's `zeros` does not check for
/// that and turns the failure into a null-pointer panic.)
fn zeros<'py>(py: Python<'py>, shape: &[usize]) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    use numpy::npyffi::{npy_intp, PY_ARRAY_API};
    use numpy::{Element, PyArrayDescrMethods};
    // at most 8 dimensions (denavit's outputs have up to 4): a stack array, no allocation
    let mut dims: [npy_intp; 8] = [0; 8];
    if shape.len() > dims.len() {
        return Err(DimensionError::new_err("internal: too many dimensions"));
    }
    for (d, &s) in dims.iter_mut().zip(shape) {
        *d = npy_intp::try_from(s).map_err(|_| {
            PyMemoryError::new_err(format!("output of shape {} is too large", shape_str(shape)))
        })?;
    }
    let nd = shape.len() as std::ffi::c_int;
    // SAFETY: `dims` holds `nd` dimensions and outlives the call; the descriptor reference is
    // stolen by PyArray_Zeros (into_dtype_ptr hands one over); a null result carries the
    // Python exception, which `from_owned_ptr_or_err` fetches.
    // Small outputs: PyArray_Empty, zeroed here. numpy's zeroed allocation (calloc) releases
    // and re-takes the GIL around calloc for any buffer over 1 KiB (a (11, 4, 4) pose array
    // already), which cost more than the whole conversion of a single call's inputs. Large
    // ones (batches) keep calloc: fresh pages come zeroed without being written.
    let len: usize = shape.iter().product();
    let small = len <= SMALL_ZEROED;
    let descr = f64::get_dtype(py).into_dtype_ptr();
    let a: Bound<'py, PyArrayDyn<f64>> = unsafe {
        let ptr = if small {
            PY_ARRAY_API.PyArray_Empty(py, nd, dims.as_mut_ptr(), descr, 0)
        } else {
            PY_ARRAY_API.PyArray_Zeros(py, nd, dims.as_mut_ptr(), descr, 0)
        };
        Bound::from_owned_ptr_or_err(py, ptr)?.cast_into_unchecked()
    };
    if small && len > 0 {
        // SAFETY: just created (C-contiguous, aligned, `len` f64 elements), not yet shared.
        unsafe { std::slice::from_raw_parts_mut(a.data(), len) }.fill(0.0);
    }
    Ok(a)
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
pub use crate::algorithm::batch::write_row_major;

/// The output shape: `(N, *item)` when batched, `item` otherwise.
pub fn out_shape(batched: bool, n: usize, item: &[usize]) -> Vec<usize> {
    let mut s = Vec::with_capacity(item.len() + 1);
    if batched {
        s.push(n);
    }
    s.extend_from_slice(item);
    s
}
