//! The batched `inverse_dynamics` (no `f_ext`, no `wrenches`) and `fk` on the lane kernels of
//! [`crate::algorithm::simd`] (several configurations per vector): the same conversion, output
//! array, GIL release and result checks as `Robot::map_rows_in`, with the rows computed by
//! `simd::rnea_rows` / `simd::frame_pose_rows` instead of one configuration per call. Each
//! returns `None` when the lane path does not apply (single calls, no lane path on this CPU,
//! `DENAVIT_SIMD=0`), and the caller goes on with its own path.

use super::convert::{self, Rows};
use super::errors::{guard, IntoPyResult};
use super::robot::{check_no_nan, joint_rows, PyRobot};
use crate::algorithm::simd::{self, Path};
use crate::Model;
use pyo3::prelude::*;

/// Whether `obj` is a 2-D numpy array (a batch): the cheap test that keeps single calls off
/// this path without converting their inputs twice.
fn is_batch(obj: &Bound<'_, PyAny>) -> bool {
    use numpy::PyUntypedArrayMethods;
    obj.cast::<numpy::PyUntypedArray>()
        .is_ok_and(|a| a.ndim() == 2)
}

/// A converted input as `batch::for_each_row` takes it (all rows, or the one shared row).
fn buffer<'b>(r: &'b Rows<'_>) -> (&'b [f64], usize) {
    if r.batched {
        (&*r.data, r.cols)
    } else {
        (r.row(0), r.cols)
    }
}

impl PyRobot {
    /// Batched RNEA `tau = rnea(q, v, a)` on the lane kernels, `(N, dof)`; `None` where they do
    /// not apply. The caller has checked that there are no external forces.
    pub(super) fn rnea_lanes<'py>(
        &self,
        py: Python<'py>,
        model: &Model,
        inputs: &[(&Bound<'py, PyAny>, &str); 3],
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Option<Bound<'py, PyAny>>> {
        // the batch test first: single calls must not pay for `Path::auto`'s environment read
        if !inputs.iter().any(|(o, _)| is_batch(o)) {
            return Ok(None);
        }
        let path = Path::auto();
        if path == Path::Scalar {
            return Ok(None);
        }
        let n = model.dof();
        let [q, v, a] = [0, 1, 2].map(|k| joint_rows(inputs[k].0, inputs[k].1, n));
        let rows = [q?, v?, a?];
        let Some(nrows) = convert::batch_len(&rows)? else {
            return Ok(None);
        };
        let bufs = [buffer(&rows[0]), buffer(&rows[1]), buffer(&rows[2])];
        let all = bufs.map(|b| b.0);
        let shape = convert::out_shape(true, nrows, &[n]);
        convert::fill_into(py, &shape, out, &all, |o| {
            py.detach(|| guard(|| simd::rnea_rows(model, &bufs, o, path).py()))?;
            check_no_nan(o, n, true)
        })
        .map(Some)
    }

    /// Batched `fk` (the world pose of frame `frame`, `(N, 4, 4)`) on the lane kernels; `None`
    /// where they do not apply.
    pub(super) fn fk_lanes<'py>(
        &self,
        py: Python<'py>,
        model: &Model,
        q: &Rows<'_>,
        frame: usize,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Option<Bound<'py, PyAny>>> {
        if !q.batched {
            return Ok(None);
        }
        let path = Path::auto();
        if path == Path::Scalar {
            return Ok(None);
        }
        let shape = convert::out_shape(true, q.rows, &[4, 4]);
        convert::fill_into(py, &shape, out, &[&q.data], |o| {
            py.detach(|| guard(|| simd::frame_pose_rows(model, &q.data, frame, o, path).py()))?;
            check_no_nan(o, 16, true)
        })
        .map(Some)
    }
}
