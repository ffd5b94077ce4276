//! Batches: the same computation on N inputs, split over rayon's pool with one [`Data`] per
//! worker. Inputs and outputs are flat row-major buffers (`N x in_len`, `N x out_len`).
//!
//! The result is deterministic: each row is computed independently, whatever the split.

use crate::data::Data;
use crate::error::{Error, Result};
use crate::model::Model;
use rayon::prelude::*;

/// Rows per rayon task; small enough to balance two cores, large enough to amortise the
/// per-task `Data`.
const CHUNK: usize = 256;

/// Run `f(model, data, row_inputs, row_output)` for every row. `inputs` is a list of flat
/// buffers, each `N x len_k` (all with the same N); `out` is `N x out_len`.
/// Returns the first error (in row order) if any row fails.
pub fn for_each_row<F>(
    model: &Model,
    inputs: &[(&[f64], usize)],
    out: &mut [f64],
    out_len: usize,
    f: F,
) -> Result<()>
where
    F: Fn(&Model, &mut Data, &[&[f64]], &mut [f64]) -> Result<()> + Sync,
{
    let n_rows = if out_len > 0 {
        out.len() / out_len
    } else {
        inputs
            .first()
            .map_or(0, |(b, l)| if *l > 0 { b.len() / l } else { 0 })
    };
    for (k, (buf, len)) in inputs.iter().enumerate() {
        if buf.len() != n_rows * len {
            return Err(Error::SizeMismatch {
                what: format!("batch input {k}"),
                expected: n_rows * len,
                got: buf.len(),
            });
        }
    }
    if n_rows == 0 {
        return Ok(());
    }
    let run_chunk = |chunk_idx: usize, out_chunk: &mut [f64]| -> Result<()> {
        let mut data = Data::new(model);
        let mut row_inputs: Vec<&[f64]> = Vec::with_capacity(inputs.len());
        let rows = if out_len > 0 {
            out_chunk.len() / out_len
        } else {
            CHUNK.min(n_rows - chunk_idx * CHUNK)
        };
        for r in 0..rows {
            let row = chunk_idx * CHUNK + r;
            row_inputs.clear();
            for (buf, len) in inputs {
                row_inputs.push(&buf[row * len..(row + 1) * len]);
            }
            let o = if out_len > 0 {
                &mut out_chunk[r * out_len..(r + 1) * out_len]
            } else {
                &mut [][..]
            };
            f(model, &mut data, &row_inputs, o).map_err(|e| e.in_row(row))?;
        }
        Ok(())
    };
    if out_len > 0 {
        out.par_chunks_mut(CHUNK * out_len)
            .enumerate()
            .map(|(c, o)| run_chunk(c, o))
            .collect::<Vec<_>>()
            .into_iter()
            .collect::<Result<Vec<()>>>()?;
    } else {
        (0..n_rows.div_ceil(CHUNK))
            .into_par_iter()
            .map(|c| run_chunk(c, &mut []))
            .collect::<Vec<_>>()
            .into_iter()
            .collect::<Result<Vec<()>>>()?;
    }
    Ok(())
}
