//! Batches: the same computation on N inputs, split over rayon's pool with one [`Data`] per
//! worker. Inputs and outputs are flat row-major buffers (`N x in_len`, `N x out_len`).
//!
//! The result is deterministic: each row is computed independently, whatever the split.

use crate::data::Data;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::parallel::{self, Interrupt};
use rayon::prelude::*;

/// Rows per rayon task; small enough to balance two cores, large enough to amortise the
/// task overhead.
const CHUNK: usize = 256;

/// Run `f(model, data, row_inputs, row_output)` for every row. `inputs` is a list of flat
/// buffers, each `N x len_k` (all with the same N) or a single row `len_k` that every row
/// shares (broadcast, no copy); `out` is `N x out_len`.
/// Returns the first error (in row order) if any row fails.
///
/// Memory: besides `inputs` and `out`, one [`Data`] per rayon work split (created by
/// `map_init`, so about one per thread, not one per chunk) and nothing per row.
pub fn for_each_row<'a, F>(
    model: &Model,
    inputs: &[(&'a [f64], usize)],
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
            .iter()
            .map(|(b, l)| if *l > 0 { b.len() / l } else { 0 })
            .max()
            .unwrap_or(0)
    };
    let mut broadcast = Vec::with_capacity(inputs.len());
    for (k, (buf, len)) in inputs.iter().enumerate() {
        let shared = buf.len() == *len && n_rows != 1;
        if buf.len() != n_rows * len && !shared {
            return Err(Error::SizeMismatch {
                what: format!("batch input {k}"),
                expected: n_rows * len,
                got: buf.len(),
            });
        }
        broadcast.push(shared);
    }
    if n_rows == 0 {
        return Ok(());
    }
    let stop = Interrupt::new();
    let init = || {
        (
            Data::new(model),
            Vec::<&'a [f64]>::with_capacity(inputs.len()),
        )
    };
    let run_chunk = |state: &mut (Data, Vec<&'a [f64]>),
                     chunk_idx: usize,
                     out_chunk: &mut [f64]|
     -> Result<()> {
        let rows = if out_len > 0 {
            out_chunk.len() / out_len
        } else {
            CHUNK.min(n_rows - chunk_idx * CHUNK)
        };
        let (data, row_inputs) = state;
        for r in 0..rows {
            stop.check()?;
            let row = chunk_idx * CHUNK + r;
            row_inputs.clear();
            for ((buf, len), &shared) in inputs.iter().zip(&broadcast) {
                let at = if shared { 0 } else { row * len };
                row_inputs.push(&buf[at..at + len]);
            }
            let o = if out_len > 0 {
                &mut out_chunk[r * out_len..(r + 1) * out_len]
            } else {
                &mut [][..]
            };
            f(model, data, row_inputs, o).map_err(|e| e.in_row(row))?;
        }
        Ok(())
    };
    // in this process's pool (fork-safe), with the calling thread watching for Ctrl-C
    let results: Vec<Result<()>> = stop.watch(|| {
        parallel::install(|| {
            if out_len > 0 {
                out.par_chunks_mut(CHUNK * out_len)
                    .enumerate()
                    .map_init(init, |st, (c, o)| run_chunk(st, c, o))
                    .collect()
            } else {
                (0..n_rows.div_ceil(CHUNK))
                    .into_par_iter()
                    .map_init(init, |st, c| run_chunk(st, c, &mut []))
                    .collect()
            }
        })
    });
    // an interruption anywhere wins over row errors it caused elsewhere
    stop.check()?;
    results.into_iter().collect::<Result<Vec<()>>>()?;
    Ok(())
}
