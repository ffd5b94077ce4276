//! Batches with several configurations in the lanes of one vector: RNEA and forward kinematics
//! of [`LANES`] rows at once, structure of arrays (`kernels`), the rows split over rayon's pool
//! in chunks as [`super::batch::for_each_row`] splits them, one workspace per worker.
//!
//! **Paths.** [`Path::Avx2`] runs the lane kernels compiled with `avx2,fma` (chosen at run time
//! with `is_x86_feature_detected!`; the wheel itself is built for baseline x86-64);
//! [`Path::Portable`] the same source without those features (two SSE2 instructions per lane
//! operation on x86-64, or what the target vectorises); [`Path::Scalar`] the one-configuration-
//! per-call batch of today. [`Path::auto`] picks AVX2 when the CPU has it, else the portable
//! lanes on x86-64 (measured faster than scalar there, `benches/simd.rs`) and the scalar path
//! on other targets (not measured), and the environment
//! variable `DENAVIT_SIMD` overrides it: `0` / `off` / `scalar`, `portable`, `avx2` (read at each
//! batch call, so a benchmark can switch in one process).
//!
//! **Same results, same errors.** Each lane does the arithmetic of the scalar kernel
//! (`rnea_passes`, `forward_kinematics_support_unchecked`) in the same order; `tests/simd.rs`
//! compares them to 1e-14. A lane group whose rows fail a check (a NaN in `q`, a pose that
//! overflows) is recomputed row by row by the scalar kernel, which reports the error exactly as
//! the scalar batch does; a ragged tail (fewer than [`LANES`] rows) is computed by it too.
//!
//! What does not live here: the scalar kernels (`rnea`, `kinematics`), the generic batch
//! (`batch`), the Python conversion (`python::simd`).

// lane loops index several arrays by the same lane / joint on purpose (they vectorise)
#![allow(clippy::needless_range_loop)]

mod kernels;
mod lanes;

use self::kernels::Work;
use crate::data::Data;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::parallel::{self, Interrupt};
use rayon::prelude::*;

/// Configurations per lane group (four `f64`, one AVX2 register).
pub const LANES: usize = lanes::L;

/// Rows per rayon task, as `batch::for_each_row`'s (a multiple of [`LANES`]).
const CHUNK: usize = 256;

/// Inputs a lane kernel takes at most (`q`, `v`, `a`).
const MAX_IN: usize = 3;

/// How a batch computes its rows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Path {
    /// One configuration per call (`batch::for_each_row`).
    Scalar,
    /// Lane kernels without CPU-specific features.
    Portable,
    /// Lane kernels compiled for AVX2 + FMA (x86-64 CPUs that have them).
    Avx2,
}

impl Path {
    /// Whether this CPU can run the path.
    pub fn available(self) -> bool {
        match self {
            Path::Scalar | Path::Portable => true,
            Path::Avx2 => has_avx2(),
        }
    }

    /// The path batches take: `DENAVIT_SIMD` if set (and available), else AVX2 when the CPU
    /// has it, else portable lanes on x86-64 and scalar elsewhere.
    pub fn auto() -> Path {
        let chosen = match std::env::var_os("DENAVIT_SIMD") {
            Some(v) if v == "0" || v == "off" || v == "scalar" => Some(Path::Scalar),
            Some(v) if v == "portable" => Some(Path::Portable),
            Some(v) if v == "avx2" => Some(Path::Avx2),
            _ => None,
        };
        match chosen {
            Some(p) if p.available() => p,
            _ if has_avx2() => Path::Avx2,
            // measured on x86-64 (SSE2, two lanes per instruction): 1.1-1.7x the scalar batch
            _ if cfg!(target_arch = "x86_64") => Path::Portable,
            // not measured elsewhere: keep the one-configuration-per-call batch
            _ => Path::Scalar,
        }
    }
}

fn has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// The batched RNEA of [`Path::auto`]; `None` when that is the scalar path (the caller then
/// runs its own). Same arguments and errors as `rnea::rnea_batch`.
pub fn rnea_batch(
    model: &Model,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    tau: &mut [f64],
) -> Option<Result<()>> {
    let n = model.dof();
    match Path::auto() {
        Path::Scalar => None,
        p => Some(rnea_rows(model, &[(q, n), (v, n), (a, n)], tau, p)),
    }
}

/// RNEA `tau = rnea(q, v, a)` (gravity from the model, no external forces, actuator torques
/// included) for every row: `inputs` are `q`, `v`, `a` as [`super::batch::for_each_row`] takes
/// them (`(buffer, dof)`, `N x dof` or one shared row), `tau` is `N x dof`.
///
/// # Errors
/// As `rnea::rnea_batch`: [`Error::SizeMismatch`] for a buffer of the wrong size, a row's
/// [`Error::NonFinite`] (tagged with its row), [`Error::Interrupted`].
pub fn rnea_rows(
    model: &Model,
    inputs: &[(&[f64], usize); 3],
    tau: &mut [f64],
    path: Path,
) -> Result<()> {
    let n = model.dof();
    let scalar = |m: &Model, d: &mut Data, ins: &[&[f64]], out: &mut [f64]| {
        super::rnea::rnea(m, d, ins[0], ins[1], ins[2])?;
        out.copy_from_slice(d.tau.as_slice());
        Ok(())
    };
    let group = |m: &Model, w: &mut Work, ins: &[[&[f64]; LANES]], out: &mut [f64]| {
        for l in 0..LANES {
            let ok = m.check_q("q", ins[0][l]).is_ok()
                && m.check_q("v", ins[1][l]).is_ok()
                && m.check_q("a", ins[2][l]).is_ok();
            if !ok {
                return false;
            }
        }
        for i in 0..n {
            for l in 0..LANES {
                w.q[i].0[l] = ins[0][l][i];
                w.qd[i].0[l] = ins[1][l][i];
                w.qdd[i].0[l] = ins[2][l][i];
            }
        }
        match path {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `Path::Avx2` is only run where `has_avx2()` said so (checked below).
            Path::Avx2 => unsafe { kernels::avx2::rnea_group(m, w, out) },
            _ => kernels::rnea_group(m, w, out),
        }
        true
    };
    drive(model, inputs, tau, n, path, group, scalar)
}

/// The world pose of `frame` (its 4x4 homogeneous matrix, 16 row-major values per row, as the
/// Python `fk` returns it) for every row of `q` (`N x dof`), `out` `N x 16`: forward kinematics
/// along the frame's support only (its joint and the ancestors).
///
/// # Errors
/// [`Error::InvalidParameter`] when `frame` is not below `model.frames.len()`; [`Error::SizeMismatch`] for buffers of the wrong size, a row's
/// [`Error::NonFinite`] for a NaN or infinite `q`, [`Error::Numerical`] for a pose that
/// overflows (finite but huge `q`), each tagged with its row; [`Error::Interrupted`].
pub fn frame_pose_rows(
    model: &Model,
    q: &[f64],
    frame: usize,
    out: &mut [f64],
    path: Path,
) -> Result<()> {
    let Some(fr) = model.frames.get(frame) else {
        return Err(Error::InvalidParameter {
            what: "frame".into(),
            message: format!(
                "index {frame} is out of range (the model has {} frames)",
                model.frames.len()
            ),
        });
    };
    let n = model.dof();
    // the frame's support, root first (no allocation per row: once per call)
    let mut chain = Vec::new();
    chain.try_reserve_exact(n).map_err(|_| Error::OutOfMemory {
        what: "frame support".into(),
        bytes: n.saturating_mul(std::mem::size_of::<usize>()),
    })?;
    let mut j = fr.parent;
    while let Some(k) = j {
        if chain.len() == n {
            break; // a parent cycle cannot be built, but never loop
        }
        chain.push(k);
        j = model.parents[k];
    }
    chain.reverse();
    let scalar = |m: &Model, d: &mut Data, ins: &[&[f64]], o: &mut [f64]| {
        m.check_q("q", ins[0])?;
        if let Some(j) = fr.parent {
            super::kinematics::forward_kinematics_support_unchecked(m, d, ins[0], j);
        }
        pose_rows(&super::kinematics::frame_placement(m, d, frame), o);
        check_pose_finite(o)
    };
    let group = |m: &Model, w: &mut Work, ins: &[[&[f64]; LANES]], o: &mut [f64]| {
        if ins[0].iter().any(|q| m.check_q("q", q).is_err()) {
            return false;
        }
        for i in 0..n {
            for l in 0..LANES {
                w.q[i].0[l] = ins[0][l][i];
            }
        }
        let Some(j) = fr.parent else {
            for l in 0..LANES {
                pose_rows(&fr.placement, &mut o[16 * l..16 * (l + 1)]);
            }
            return true;
        };
        match path {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `Path::Avx2` is only run where `has_avx2()` said so (checked below).
            Path::Avx2 => unsafe { kernels::avx2::fk_group(m, w, &chain) },
            _ => kernels::fk_group(m, w, &chain),
        }
        let t = w.world[j].mul_c(&fr.placement);
        for l in 0..LANES {
            pose_rows(&t.lane(l), &mut o[16 * l..16 * (l + 1)]);
        }
        // an overflowed lane: the scalar kernel redoes the group and reports it
        crate::linalg::all_finite(o)
    };
    drive(model, &[(q, n)], out, 16, path, group, scalar)
}

/// 16 row-major values of `t`'s homogeneous matrix (`o.len() == 16`).
#[inline]
fn pose_rows(t: &crate::spatial::SE3, o: &mut [f64]) {
    let (r, p) = (&t.rot, &t.trans);
    for k in 0..3 {
        o[4 * k] = r[(k, 0)];
        o[4 * k + 1] = r[(k, 1)];
        o[4 * k + 2] = r[(k, 2)];
        o[4 * k + 3] = p[k];
    }
    o[12..16].copy_from_slice(&[0.0, 0.0, 0.0, 1.0]);
}

/// The error the batched Python `fk` gives for a pose that overflowed.
fn check_pose_finite(out: &[f64]) -> Result<()> {
    if crate::linalg::all_finite(out) {
        Ok(())
    } else {
        Err(Error::Numerical {
            what: "forward kinematics".into(),
            message: "the pose overflowed (q is too large for this chain)".into(),
        })
    }
}

/// The batch driver: `for_each_row`'s checks, split and errors, with each full group of
/// [`LANES`] rows handed to `group` (which returns false to have its rows recomputed one by one
/// by `scalar`, the source of every row error) and the ragged tail to `scalar`.
fn drive<'a, G, S>(
    model: &Model,
    inputs: &[(&'a [f64], usize)],
    out: &mut [f64],
    out_len: usize,
    path: Path,
    group: G,
    scalar: S,
) -> Result<()>
where
    G: Fn(&Model, &mut Work, &[[&[f64]; LANES]], &mut [f64]) -> bool + Sync,
    S: Fn(&Model, &mut Data, &[&[f64]], &mut [f64]) -> Result<()> + Sync,
{
    let n_rows = out.len().checked_div(out_len).unwrap_or(0);
    let broadcast = |k: usize| inputs[k].0.len() == inputs[k].1 && n_rows != 1;
    let sizes_ok = inputs
        .iter()
        .enumerate()
        .all(|(k, (b, len))| b.len() == n_rows * len || broadcast(k));
    let use_lanes = path != Path::Scalar && path.available();
    if !use_lanes
        || out_len == 0
        || !sizes_ok
        || n_rows < LANES
        || inputs.len() > MAX_IN
        || out.len() != n_rows * out_len
    {
        // the generic batch: its size errors, tiny batches, the scalar path
        return super::batch::for_each_row(model, inputs, out, out_len, scalar);
    }
    let shared: [bool; MAX_IN] = std::array::from_fn(|k| k < inputs.len() && broadcast(k));
    let stop = Interrupt::new();
    let init = || {
        (
            Data::new(model),
            Work::new(model),
            Vec::<&'a [f64]>::with_capacity(MAX_IN),
        )
    };
    let run_chunk = |state: &mut (Data, Result<Work>, Vec<&'a [f64]>),
                     chunk_idx: usize,
                     out_chunk: &mut [f64]|
     -> Result<()> {
        let (data, work, row_inputs) = state;
        let work = work.as_mut().map_err(|e| e.clone())?;
        let rows = out_chunk.len() / out_len;
        let first = chunk_idx * CHUNK;
        let at = |k: usize, row: usize| -> &'a [f64] {
            let (buf, len) = inputs[k];
            let s = if shared[k] { 0 } else { row * len };
            &buf[s..s + len]
        };
        let mut one = |row: usize, o: &mut [f64]| -> Result<()> {
            row_inputs.clear();
            row_inputs.extend((0..inputs.len()).map(|k| at(k, row)));
            scalar(model, data, row_inputs, o).map_err(|e| e.in_row(row))
        };
        let mut r = 0;
        while r < rows {
            stop.check()?;
            if rows - r >= LANES {
                let mut ins: [[&[f64]; LANES]; MAX_IN] = [[&[]; LANES]; MAX_IN];
                for (k, lanes) in ins.iter_mut().enumerate().take(inputs.len()) {
                    for (l, s) in lanes.iter_mut().enumerate() {
                        *s = at(k, first + r + l);
                    }
                }
                let o = &mut out_chunk[r * out_len..(r + LANES) * out_len];
                if !group(model, work, &ins[..inputs.len()], o) {
                    for l in 0..LANES {
                        one(first + r + l, &mut o[l * out_len..(l + 1) * out_len])?;
                    }
                }
                r += LANES;
            } else {
                one(first + r, &mut out_chunk[r * out_len..(r + 1) * out_len])?;
                r += 1;
            }
        }
        Ok(())
    };
    // at least a quarter of each thread's share per rayon split: a workspace per split (`init`)
    // then costs a few per thread, not one per chunk (a Talos `Data` is not free to build)
    let min_len = n_rows
        .div_ceil(CHUNK)
        .div_ceil(4 * parallel::num_threads())
        .max(1);
    let results: Vec<Result<()>> = stop.watch(|| {
        parallel::install(|| {
            out.par_chunks_mut(CHUNK * out_len)
                .with_min_len(min_len)
                .enumerate()
                .map_init(init, |st, (c, o)| run_chunk(st, c, o))
                .collect()
        })
    });
    // an interruption anywhere wins over row errors it caused elsewhere
    stop.check()?;
    results.into_iter().collect::<Result<Vec<()>>>()?;
    Ok(())
}
