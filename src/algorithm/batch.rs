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

/// Write a column-major nalgebra matrix into a row-major slice (`out[r * ncols + c]`; callers
/// size `out`, a shorter one is filled as far as it goes). Contiguous storage: output rows in
/// order with strided reads; views: column by column. No index checks either way (the indexed
/// double loop took ~4 instructions per value).
///
/// ```
/// let m = nalgebra::DMatrix::from_fn(3, 5, |r, c| (10 * r + c) as f64);
/// let mut out = vec![0.0; 15];
/// denavit::algorithm::batch::write_row_major(&m, &mut out);
/// assert_eq!(&out[..6], &[0.0, 1.0, 2.0, 3.0, 4.0, 10.0]);
/// assert_eq!(out[14], 24.0);
/// // a view (not contiguous) gives the same rows
/// let mut part = vec![0.0; 6];
/// denavit::algorithm::batch::write_row_major(&m.view((1, 1), (2, 3)), &mut part);
/// assert_eq!(part, [11.0, 12.0, 13.0, 21.0, 22.0, 23.0]);
/// // wider than four columns: the blocks of four and the remainder
/// let w = nalgebra::DMatrix::from_fn(3, 10, |r, c| (100 * r + c) as f64);
/// let mut wo = vec![0.0; 30];
/// denavit::algorithm::batch::write_row_major(&w, &mut wo);
/// assert!((0..3).all(|r| (0..10).all(|c| wo[r * 10 + c] == w[(r, c)])));
/// ```
pub fn write_row_major<R: nalgebra::Dim, C: nalgebra::Dim, S: nalgebra::RawStorage<f64, R, C>>(
    m: &nalgebra::Matrix<f64, R, C, S>,
    out: &mut [f64],
) {
    let (nr, nc) = m.shape();
    if nc == 0 || nr == 0 {
        return;
    }
    if m.data.is_contiguous() {
        // SAFETY: the storage says it is one contiguous column-major run of nr * nc values.
        let s = unsafe { m.data.as_slice_unchecked() };
        if out.len() >= nr * nc && s.len() == nr * nc {
            transpose_into(s, nr, nc, &mut out[..nr * nc]);
            return;
        }
    }
    for (c, col) in m.column_iter().enumerate() {
        let Some(tail) = out.get_mut(c..) else {
            return;
        };
        for (o, x) in tail.iter_mut().step_by(nc).zip(col.iter()) {
            *o = *x;
        }
    }
}

/// `out` (row-major `nr x nc`) from the column-major `s`: four columns at a time, so each output
/// row gets four neighbouring values per step (about 2.5 instructions per value; nalgebra's view
/// iterators took ~25 on a 32 x 320 regressor).
fn transpose_into(s: &[f64], nr: usize, nc: usize, out: &mut [f64]) {
    let mut c = 0;
    while c + 4 <= nc {
        let a = &s[c * nr..(c + 1) * nr];
        let b = &s[(c + 1) * nr..(c + 2) * nr];
        let e = &s[(c + 2) * nr..(c + 3) * nr];
        let f = &s[(c + 3) * nr..(c + 4) * nr];
        for r in 0..nr {
            let o = &mut out[r * nc + c..r * nc + c + 4];
            o[0] = a[r];
            o[1] = b[r];
            o[2] = e[r];
            o[3] = f[r];
        }
        c += 4;
    }
    for c in c..nc {
        let col = &s[c * nr..(c + 1) * nr];
        for (r, x) in col.iter().enumerate() {
            out[r * nc + c] = *x;
        }
    }
}

/// The shape of one row's result (at most four axes; empty for one number per row).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shape {
    dims: [usize; 4],
    rank: usize,
}

impl Shape {
    /// A shape of `R <= 4` axes (checked at compile time).
    pub const fn new<const R: usize>(dims: [usize; R]) -> Self {
        const { assert!(R <= 4, "a row's result has at most four axes") };
        let mut all = [0; 4];
        let mut k = 0;
        while k < R {
            all[k] = dims[k];
            k += 1;
        }
        Self { dims: all, rank: R }
    }

    /// The axes (`[dof, dof]` for a matrix, `[]` for a number).
    pub fn dims(&self) -> &[usize] {
        &self.dims[..self.rank]
    }

    /// The number of values in one row's result (1 for a number).
    pub fn len(&self) -> usize {
        self.dims().iter().product()
    }

    /// True when a row's result holds no value (a robot without joints).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A joint-space operation declared once with [`row_ops!`]: its inputs (each `dof` values), the
/// shape of one row's result, and the kernel that computes one row. [`run`] maps it over `N`
/// rows (the public `*_batch` functions); the Python bindings (`array fn name = batch::Op;` in
/// `src/python/declare.rs`) map the same kernel over numpy arrays.
pub trait RowOp {
    /// The inputs' names, in order (`["q", "v", "a"]`); each holds `dof` values.
    const INPUTS: &'static [&'static str];
    /// The shape of one row's result for a model with `dof` joints.
    fn shape(dof: usize) -> Shape;
    /// One row: `ins` are the row's inputs, already checked (sizes and finiteness); `out` is
    /// the row's result, `shape(dof).len()` values, row-major.
    ///
    /// # Errors
    /// The operation's own errors (a singular mass matrix, a robot without mass, ...).
    fn kernel(model: &Model, data: &mut Data, ins: &[&[f64]], out: &mut [f64]) -> Result<()>;
    /// All rows at once on a lane kernel (several rows per vector, [`super::simd`]), which
    /// [`run`] tries first: `inputs` (one buffer per [`RowOp::INPUTS`], already checked) and
    /// `out` as [`run`] takes them, their sizes and values not yet checked. `None` when
    /// the operation has no lane kernel (the default) or [`super::simd::Path::auto`] is the
    /// scalar path; [`run`] then maps [`RowOp::kernel`] over the rows. Same results (to
    /// rounding) and errors as that row loop.
    #[inline]
    fn lanes(model: &Model, inputs: &[&[f64]], out: &mut [f64]) -> Option<Result<()>> {
        let _ = (model, inputs, out);
        None
    }
}

/// The most inputs a [`RowOp`] takes.
pub const MAX_OP_INPUTS: usize = 4;

/// `Op` for `N` rows (rayon, one [`Data`] per task): each of `inputs` is flat row-major
/// `N x dof` or one row of `dof` that every row shares; `out` is `N x Op::shape(dof).len()`.
/// Each row's inputs are checked ([`Model::check_q`]) before the kernel runs.
///
/// # Errors
/// [`Error::SizeMismatch`] when `inputs` does not hold one buffer per [`RowOp::INPUTS`], an
/// input is neither `N x dof` nor one row, or `out` is not `N x` the row's size; the first
/// failing row's error (its index attached).
pub fn run<Op: RowOp>(model: &Model, inputs: &[&[f64]], out: &mut [f64]) -> Result<()> {
    let n = model.dof();
    if inputs.len() != Op::INPUTS.len() || inputs.len() > MAX_OP_INPUTS {
        return Err(Error::SizeMismatch {
            what: format!("batch inputs ({})", Op::INPUTS.join(", ")),
            expected: Op::INPUTS.len(),
            got: inputs.len(),
        });
    }
    // several configurations per vector where the operation has a lane kernel (`simd`)
    if let Some(r) = Op::lanes(model, inputs, out) {
        return r;
    }
    let mut bufs: [(&[f64], usize); MAX_OP_INPUTS] = [(&[], 0); MAX_OP_INPUTS];
    for (slot, x) in bufs.iter_mut().zip(inputs) {
        *slot = (x, n);
    }
    let out_len = Op::shape(n).len();
    for_each_row(
        model,
        &bufs[..inputs.len()],
        out,
        out_len,
        |m, d, ins, o| {
            for (x, what) in ins.iter().zip(Op::INPUTS) {
                m.check_q(what, x)?;
            }
            Op::kernel(m, d, ins, o)
        },
    )
}

/// Declare joint-space operations once: each gives a [`RowOp`] type, the public Rust batch
/// function `name_batch(model, inputs..., out)` (through [`run`]) and, through `with_row_op!`,
/// the Python method that names it (`array fn mass_matrix = batch::Crba;` in
/// `src/python/dynamics.rs`), whose docstring and `.pyi` entry are this declaration's doc.
///
/// ```ignore
/// /// Doc: what one row computes, with its shape in Python terms ((dof, dof) or (N, dof, dof)).
/// Crba: fn crba_batch(q) -> out |n| [n, n];
/// // optional: a lane kernel for all rows at once (`RowOp::lanes`, an `Option<Result<()>>`)
/// lanes |m, ins, out| { ... }
/// kernel |m, d, ins, out| { ...; Ok(()) }
/// ```
macro_rules! row_ops {
    (@with_dollar ($dollar:tt) $(
        $(#[doc = $doc:literal])*
        $op:ident: fn $batch:ident($($arg:ident),+) -> $out:ident |$dof:ident| $shape:expr;
        $(lanes |$lm:ident, $lins:ident, $lo:ident| $lbody:block)?
        kernel |$m:ident, $d:ident, $ins:ident, $o:ident| $body:block
    )*) => {
        $(
            $(#[doc = $doc])*
            #[derive(Clone, Copy, Debug)]
            pub struct $op;

            impl RowOp for $op {
                const INPUTS: &'static [&'static str] = &[$(stringify!($arg)),+];
                #[inline]
                fn shape($dof: usize) -> Shape {
                    Shape::new($shape)
                }
                #[inline]
                fn kernel($m: &Model, $d: &mut Data, $ins: &[&[f64]], $o: &mut [f64]) -> Result<()> {
                    $body
                }
                $(
                    #[inline]
                    fn lanes($lm: &Model, $lins: &[&[f64]], $lo: &mut [f64]) -> Option<Result<()>> {
                        $lbody
                    }
                )?
            }

            $(#[doc = $doc])*
            #[doc = ""]
            #[doc = concat!(
                " For `N` rows at once ([`", stringify!($op), "`] through [`run`](crate::algorithm::batch::run): rayon, one `Data` per task): ",
                $("`", stringify!($arg), "` ",)+
                "each flat row-major `N x dof` (or one row every row shares), `", stringify!($out),
                "` is `N x` one row's result (", stringify!($shape), ", row-major)."
            )]
            #[doc = ""]
            #[doc = " # Errors"]
            #[doc = " [`Error::SizeMismatch`](crate::Error::SizeMismatch) when an input is neither `N x dof`"]
            #[doc = concat!(" nor one row, or `", stringify!($out), "` is not `N x` a row's result; the error of the first row that fails")]
            #[doc = " (inputs not finite, or the operation's own)."]
            pub fn $batch(model: &Model, $($arg: &[f64],)+ $out: &mut [f64]) -> Result<()> {
                run::<$op>(model, &[$($arg),+], $out)
            }
        )*

        /// Hands an operation's inputs and doc lines to a declaring macro:
        /// `with_row_op!(Op, path::to::macro, { tokens })` expands to
        /// `path::to::macro! { tokens [inputs...] [#[doc = ...]...] }`.
        #[allow(unused_macros)]
        macro_rules! with_row_op {
            $(
                ($op, $dollar cb:path, { $dollar($dollar pre:tt)* }) => {
                    $dollar cb! { $dollar($dollar pre)* [$($arg),+] [$(#[doc = $doc])*] }
                };
            )*
        }
        #[allow(unused_imports)]
        pub(crate) use with_row_op;
    };
    ($($t:tt)*) => { row_ops!(@with_dollar ($) $($t)*); };
}

use super::{aba, coriolis as lagrange, crba, regressor, rnea};

row_ops! {
    /// Inverse dynamics by the recursive Newton-Euler algorithm,
    /// `tau = D(q) a + C(q, v) v + g(q) + tau_act(v, a)` (the actuator terms zero unless the
    /// model has actuators), (dof,) or (N, dof).
    Rnea: fn rnea_batch(q, v, a) -> tau |n| [n];
    // several configurations per vector where the CPU has the width
    lanes |m, ins, out| { super::simd::rnea_batch(m, ins[0], ins[1], ins[2], out) }
    kernel |m, d, ins, out| {
        rnea::rnea_unchecked(m, d, ins[0], Some(ins[1]), Some(ins[2]), None);
        out.copy_from_slice(d.tau.as_slice());
        Ok(())
    }

    /// Forward dynamics by the articulated-body algorithm,
    /// `qddot = (D + diag(armature))^-1 (tau - C v - g - F(v))`, (dof,) or (N, dof); the
    /// exact inverse of [`Rnea`]. Fails with [`Error::NotPositiveDefinite`] where D(q) is
    /// singular (a massless chain).
    Aba: fn aba_batch(q, v, tau) -> ddq |n| [n];
    kernel |m, d, ins, out| {
        aba::aba_unchecked(m, d, ins[0], ins[1], ins[2], None)?;
        out.copy_from_slice(d.ddq.as_slice());
        Ok(())
    }

    /// Joint-space mass matrix `D(q) + diag(armature)` by the composite rigid-body algorithm,
    /// (dof, dof) or (N, dof, dof); symmetric, both triangles filled.
    Crba: fn crba_batch(q) -> out |n| [n, n];
    kernel |m, d, ins, out| {
        d.ensure_square()?;
        crba::crba_unchecked(m, d, ins[0]);
        // both triangles are filled: the column-major storage is already row-major
        out.copy_from_slice(d.mass_matrix.as_slice());
        Ok(())
    }

    /// Nonlinear effects `C(q, v) v + g(q) + F(v)` (friction included: RNEA with zero
    /// acceleration), (dof,) or (N, dof).
    NonlinearEffects: fn nonlinear_effects_batch(q, v) -> out |n| [n];
    kernel |m, d, ins, out| {
        rnea::rnea_unchecked(m, d, ins[0], Some(ins[1]), None, None);
        out.copy_from_slice(d.tau.as_slice());
        Ok(())
    }

    /// Generalised gravity `g(q) = dV/dq` (the torques that hold the robot still), (dof,) or
    /// (N, dof).
    GravityTorques: fn gravity_torques_batch(q) -> out |n| [n];
    kernel |m, d, ins, out| {
        rnea::rnea_unchecked(m, d, ins[0], None, None, None);
        out.copy_from_slice(d.tau.as_slice());
        Ok(())
    }

    /// The Christoffel-consistent Coriolis matrix `C(q, v)`, `C[k, j] = sum_i c[i, j, k] v[i]`,
    /// so that `Ddot - 2 C` is skew-symmetric; (dof, dof) or (N, dof, dof).
    CoriolisMatrix: fn coriolis_matrix_batch(q, v) -> out |n| [n, n];
    kernel |m, d, ins, out| {
        d.ensure_square()?;
        lagrange::coriolis_matrix_unchecked(m, d, ins[0], ins[1]);
        write_row_major(&d.coriolis, out);
        Ok(())
    }

    /// Christoffel symbols of the first kind, `c[i, j, k] = c_ijk =
    /// 1/2 (dD[k, j]/dq_i + dD[k, i]/dq_j - dD[i, j]/dq_k)` (0-based, the notes' index order),
    /// from the analytic derivative of the CRBA (no differencing); (dof, dof, dof) or
    /// (N, dof, dof, dof).
    Christoffel: fn christoffel_batch(q) -> out |n| [n, n, n];
    kernel |m, d, ins, out| {
        lagrange::christoffel(m, d, ins[0])?;
        out.copy_from_slice(&d.christoffel);
        Ok(())
    }

    /// Kinetic energy `1/2 v^T (D(q) + diag(armature)) v` (the rotors included, as
    /// `mass_matrix`), J: a float, or (N,) for batches.
    KineticEnergy: fn kinetic_energy_batch(q, v) -> out |_n| [];
    kernel |m, d, ins, out| {
        out[0] = lagrange::kinetic_energy_unchecked(m, d, ins[0], ins[1]);
        Ok(())
    }

    /// Potential energy `V(q) = -sum_i m_i g . c_i` (world centres of mass; zero at z = 0 for
    /// the default gravity), J: a float, or (N,) for batches.
    PotentialEnergy: fn potential_energy_batch(q) -> out |_n| [];
    kernel |m, d, ins, out| {
        out[0] = lagrange::potential_energy(m, d, ins[0])?;
        Ok(())
    }

    /// Centre of mass of the moving links in the world frame, m: (3,) or (N, 3). Links welded
    /// to the world are not included. Raises NumericalError for a robot without mass.
    CenterOfMass: fn center_of_mass_batch(q) -> out |_n| [3];
    kernel |m, d, ins, out| {
        let c = lagrange::center_of_mass(m, d, ins[0])?;
        out.copy_from_slice(c.as_slice());
        Ok(())
    }

    /// Joint-torque regressor Y with Y @ inertial_parameters() = inverse_dynamics(q, v, a)
    /// minus the actuator terms (armature * a + friction; the rigid-body part);
    /// (dof, 10 dof) or (N, dof, 10 dof).
    Regressor: fn regressor_batch(q, v, a) -> out |n| [n, 10 * n];
    kernel |m, d, ins, out| {
        d.ensure_regressor(m.dof())?;
        regressor::regressor_unchecked(m, d, ins[0], ins[1], ins[2]);
        write_row_major(&d.derivatives.regressor, out);
        Ok(())
    }
}
