//! `Robot` dynamics methods: RNEA, CRBA, ABA, Coriolis matrix, Christoffel symbols, energies,
//! centre of mass. Every method takes `(dof,)` inputs or `(N, dof)` batches (unbatched inputs
//! broadcast against batched ones) and runs the Rust algorithms through `map_rows`.

use super::convert::{self, Rows};
use super::declare::robot_methods;
use super::errors::{guard, DimensionError, IntoPyResult, NonFiniteError};
use super::robot::{PyRobot, MAX_INPUTS};
use crate::algorithm::batch::{self, RowOp};
use crate::algorithm::{aba, rnea, wrench, Reference};
use crate::{Data, Force, Model};
use nalgebra::Vector3;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Arc;

/// A single call's scalar result, checked as `map_rows` checks arrays.
fn check_scalar(x: f64) -> PyResult<()> {
    super::robot::check_no_nan(&[x], 1, false)
}

/// `f_ext` as rows of `dof * 6`: shape `(dof, 6)` (one wrench per joint body, joint frame,
/// `[force; moment]`) or `(N, dof, 6)`.
fn wrench_rows<'a>(obj: &'a Bound<'_, PyAny>, dof: usize) -> PyResult<Rows<'a>> {
    let (data, shape) = convert::to_f64_array(obj, "f_ext")?;
    let (rows, batched) = match shape.as_slice() {
        [d, 6] if *d == dof => (1, false),
        [n, d, 6] if *d == dof => (*n, true),
        _ => {
            return Err(DimensionError::new_err(format!(
                "f_ext: expected shape ({dof}, 6) or (N, {dof}, 6) (one [force; moment] per joint body, joint frame), got {}",
                convert::shape_str(&shape)
            )))
        }
    };
    if let Some(k) = data.iter().position(|x| !x.is_finite()) {
        return Err(NonFiniteError::new_err(format!(
            "f_ext: element {k} (joint {}, component {}) is not finite ({})",
            (k / 6) % dof.max(1),
            k % 6,
            data[k]
        )));
    }
    Ok(Rows {
        data: data.into(),
        rows,
        cols: dof * 6,
        batched,
    })
}

/// `wrenches={frame: w}` as the frame indices and one row of `6 k` values per batch row (`k`
/// frames, `w` of shape (6,) or (N, 6), unbatched ones broadcast), or `None` for no wrenches.
fn frame_wrench_rows(
    model: &Model,
    obj: Option<&Bound<'_, PyAny>>,
) -> PyResult<Option<(Vec<usize>, Rows<'static>)>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(None);
    };
    let dict = obj.cast::<PyDict>().map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err(format!(
            "wrenches: expected a dict {{frame name: [fx, fy, fz, mx, my, mz]}}, got {}",
            obj.get_type()
                .name()
                .map_or_else(|_| "?".to_string(), |n| n.to_string())
        ))
    })?;
    if dict.is_empty() {
        return Ok(None);
    }
    let mut frames = Vec::with_capacity(dict.len());
    let mut values: Vec<(Vec<f64>, Option<usize>)> = Vec::with_capacity(dict.len());
    let mut n_rows: Option<usize> = None;
    for (key, value) in dict.iter() {
        let name: String = key.extract().map_err(|_| {
            pyo3::exceptions::PyTypeError::new_err(format!(
                "wrenches: keys must be frame names (str), got {}",
                key.repr()
                    .map_or_else(|_| "?".to_string(), |r| r.to_string())
            ))
        })?;
        frames.push(model.frame_index(&name).map_err(super::errors::to_py)?);
        let what = format!("wrenches['{name}']");
        let (data, shape) = convert::to_f64_array(&value, &what)?;
        let rows = match shape.as_slice() {
            [6] => None,
            [n, 6] => Some(*n),
            _ => {
                return Err(DimensionError::new_err(format!(
                    "{what}: expected shape (6,) [fx, fy, fz, mx, my, mz] or (N, 6), got {}",
                    convert::shape_str(&shape)
                )))
            }
        };
        if let Some(k) = data.iter().position(|x| !x.is_finite()) {
            return Err(NonFiniteError::new_err(format!(
                "{what}: element {k} is not finite ({})",
                data[k]
            )));
        }
        match (n_rows, rows) {
            (Some(a), Some(b)) if a != b => {
                return Err(DimensionError::new_err(format!(
                    "wrenches: batched wrenches disagree on N: {a} and {b}"
                )))
            }
            (None, Some(b)) => n_rows = Some(b),
            _ => {}
        }
        values.push((data, rows));
    }
    let k = frames.len();
    let rows = n_rows.unwrap_or(1);
    let mut flat = convert::alloc(rows * 6 * k, "wrenches")?;
    for r in 0..rows {
        for (f, (data, batched)) in values.iter().enumerate() {
            let src = if batched.is_some() {
                &data[6 * r..6 * r + 6]
            } else {
                &data[..6]
            };
            flat[(r * k + f) * 6..(r * k + f) * 6 + 6].copy_from_slice(src);
        }
    }
    Ok(Some((
        frames,
        Rows {
            data: flat.into(),
            rows,
            cols: 6 * k,
            batched: n_rows.is_some(),
        },
    )))
}

/// Frame wrenches (frame indices and a row of `6 k` values) as `(index, Force)` pairs.
fn frame_wrench_iter<'a>(
    frames: &'a [usize],
    row: &'a [f64],
) -> impl Iterator<Item = (usize, Force)> + 'a {
    frames.iter().zip(row.chunks_exact(6)).map(|(&f, c)| {
        (
            f,
            Force::new(
                Vector3::new(c[0], c[1], c[2]),
                Vector3::new(c[3], c[4], c[5]),
            ),
        )
    })
}

/// The inverse or forward dynamics of one row with optional per-joint `f_ext` (`ins[3]` when
/// `has_f_ext`) and optional frame wrenches (the input after it).
fn dynamics_row(
    m: &Model,
    d: &mut Data,
    ins: &[&[f64]],
    has_f_ext: bool,
    frames: &[usize],
    reference: Reference,
    recursion: wrench::Recursion,
) -> crate::Result<()> {
    let f_ext_row = if has_f_ext { ins.get(3) } else { None };
    let wrench_row = ins.get(3 + usize::from(has_f_ext));
    match (f_ext_row, wrench_row) {
        (_, Some(w)) => {
            let init = |buf: &mut [Force]| match f_ext_row {
                Some(row) => fill_wrenches(buf, row),
                None => buf.fill(Force::zero()),
            };
            let inputs = wrench::DynamicsInputs {
                q: ins[0],
                v: ins[1],
                a_or_tau: ins[2],
                recursion,
            };
            wrench::frame_wrench_dynamics_with(
                m,
                d,
                inputs,
                frame_wrench_iter(frames, w),
                reference,
                init,
            )
        }
        (Some(fe_row), None) => with_wrenches(d, fe_row, |d, fe| match recursion {
            wrench::Recursion::Inverse => {
                rnea::rnea_unchecked(m, d, ins[0], Some(ins[1]), Some(ins[2]), Some(fe));
                Ok(())
            }
            wrench::Recursion::Forward => {
                aba::aba_unchecked(m, d, ins[0], ins[1], ins[2], Some(fe))
            }
        }),
        (None, None) => match recursion {
            wrench::Recursion::Inverse => {
                rnea::rnea_unchecked(m, d, ins[0], Some(ins[1]), Some(ins[2]), None);
                Ok(())
            }
            wrench::Recursion::Forward => aba::aba_unchecked(m, d, ins[0], ins[1], ins[2], None),
        },
    }
}

/// A flat `dof x 6` row of wrenches into `buf`.
fn fill_wrenches(buf: &mut [Force], row: &[f64]) {
    for (w, c) in buf.iter_mut().zip(row.chunks_exact(6)) {
        *w = Force::new(
            Vector3::new(c[0], c[1], c[2]),
            Vector3::new(c[3], c[4], c[5]),
        );
    }
}

/// Copy a flat `dof x 6` row of wrenches into `data.tmp_force` and run `f` with it, without
/// allocating (the buffer is moved out of `data` for the call and put back).
fn with_wrenches<R>(data: &mut Data, row: &[f64], f: impl FnOnce(&mut Data, &[Force]) -> R) -> R {
    let mut buf = std::mem::take(&mut data.tmp_force);
    fill_wrenches(&mut buf, row);
    let r = f(data, &buf);
    data.tmp_force = buf;
    r
}

impl PyRobot {
    /// `map_rows` over joint-space inputs given by (object, name), each (dof,) or (N, dof) and
    /// checked by `convert::rows`, then `extra` (already converted rows, e.g. wrenches); an
    /// empty `item` (a scalar per row) gives a Python float for an unbatched call.
    pub(super) fn map_joint_rows<'a, 'py, F>(
        &self,
        py: Python<'py>,
        named: &[(&'a Bound<'py, PyAny>, &str)],
        extra: Option<Rows<'a>>,
        item: &[usize],
        out: Option<&Bound<'py, PyAny>>,
        f: F,
    ) -> PyResult<Bound<'py, PyAny>>
    where
        F: Fn(&Model, &mut Data, &[&[f64]], &mut [f64]) -> crate::Result<()> + Sync + Send,
    {
        self.map_joint_rows_extra(py, named, extra, item, out, f)
    }

    /// [`Self::map_joint_rows`] with any number of extra converted inputs (after the named).
    pub(super) fn map_joint_rows_extra<'a, 'py, F>(
        &self,
        py: Python<'py>,
        named: &[(&'a Bound<'py, PyAny>, &str)],
        extra: impl IntoIterator<Item = Rows<'a>>,
        item: &[usize],
        out: Option<&Bound<'py, PyAny>>,
        f: F,
    ) -> PyResult<Bound<'py, PyAny>>
    where
        F: Fn(&Model, &mut Data, &[&[f64]], &mut [f64]) -> crate::Result<()> + Sync + Send,
    {
        self.map_joint_rows_in(py, &self.model(), named, extra, item, out, f)
    }

    /// The one row mapper of joint-space operations, with the model in hand: converts and
    /// checks the named inputs (each `(dof,)` or `(N, dof)`), appends `extra`, and runs
    /// [`Self::map_rows_in`] (single call on a pooled workspace, or a parallel batch with
    /// broadcasting, rows named in errors, the GIL released, Ctrl-C, fallible output, the
    /// NaN check); an empty `item` gives a Python float for a single call.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn map_joint_rows_in<'a, 'py, F>(
        &self,
        py: Python<'py>,
        model: &Arc<Model>,
        named: &[(&'a Bound<'py, PyAny>, &str)],
        extra: impl IntoIterator<Item = Rows<'a>>,
        item: &[usize],
        out: Option<&Bound<'py, PyAny>>,
        f: F,
    ) -> PyResult<Bound<'py, PyAny>>
    where
        F: Fn(&Model, &mut Data, &[&[f64]], &mut [f64]) -> crate::Result<()> + Sync + Send,
    {
        let n = model.dof();
        let mut extra = extra.into_iter().peekable();
        // the common single call (every input one aligned float64 row, no extra inputs, an
        // array result): straight to the kernel, without the general `Rows` plumbing
        if !item.is_empty() && extra.peek().is_none() {
            if let Some((ins, k)) = super::robot::single_rows(named, n) {
                return self.single_call(py, model, &ins[..k], item, out, f);
            }
        }
        // a fixed array, not a Vec: no allocation for the inputs of a single call
        let mut rows: [Rows<'a>; MAX_INPUTS] = Default::default();
        let mut k = 0;
        for (obj, what) in named {
            if k == MAX_INPUTS {
                return Err(DimensionError::new_err("internal: too many inputs"));
            }
            rows[k] = super::robot::joint_rows(obj, what, n)?;
            k += 1;
        }
        for e in extra {
            if k == MAX_INPUTS {
                return Err(DimensionError::new_err("internal: too many inputs"));
            }
            rows[k] = e;
            k += 1;
        }
        let rows = &rows[..k];
        let batched = rows.iter().any(|r| r.batched);
        if !batched && item.is_empty() {
            // one number: a Python float straight away, no 0-d array
            let mut x = [0.0];
            let mut ins: [&[f64]; MAX_INPUTS] = [&[]; MAX_INPUTS];
            for (slot, r) in ins.iter_mut().zip(rows) {
                *slot = r.row(0);
            }
            let ins = &ins[..k];
            self.with_data(model, |d| f(model, d, ins, &mut x)).py()?;
            check_scalar(x[0])?;
            return Ok(pyo3::types::PyFloat::new(py, x[0]).into_any());
        }
        self.map_rows_in(py, model.clone(), rows, item, out, f)
    }

    /// A joint-space operation declared in `algorithm::batch` (`row_ops!`) over the named
    /// inputs, through [`Self::map_joint_rows_in`] with the operation's kernel and row shape.
    pub(super) fn map_row_op<'py, Op: batch::RowOp>(
        &self,
        py: Python<'py>,
        named: &[(&Bound<'py, PyAny>, &str)],
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        if let Some(r) = self.try_single_call(py, named, Op::shape, out, Op::kernel) {
            return r;
        }
        let model = self.model();
        let shape = Op::shape(model.dof());
        self.map_joint_rows_in(py, &model, named, None, shape.dims(), out, Op::kernel)
    }

    /// Inverse or forward dynamics with optional `f_ext` and frame `wrenches` (see
    /// `inverse_dynamics`).
    #[allow(clippy::too_many_arguments)]
    fn dynamics<'py>(
        &self,
        py: Python<'py>,
        inputs: &[(&Bound<'py, PyAny>, &str); 3],
        f_ext: Option<&Bound<'py, PyAny>>,
        wrenches: Option<&Bound<'py, PyAny>>,
        wrench_reference: &str,
        out: Option<&Bound<'py, PyAny>>,
        recursion: wrench::Recursion,
    ) -> PyResult<Bound<'py, PyAny>> {
        let model = self.model();
        let n = model.dof();
        // the default without `parse`'s lower-casing (an allocation on every call)
        let reference = match wrench_reference {
            "world" => Reference::World,
            other => Reference::parse(other).map_err(|e| {
                super::errors::to_py(crate::Error::InvalidParameter {
                    what: "wrench_reference".into(),
                    message: e.to_string(),
                })
            })?,
        };
        let fe = f_ext
            .filter(|f| !f.is_none())
            .map(|f| wrench_rows(f, n))
            .transpose()?;
        let has_f_ext = fe.is_some();
        let (frames, frame_rows) = match frame_wrench_rows(&model, wrenches)? {
            Some((f, r)) => (f, Some(r)),
            None => (Vec::new(), None),
        };
        if !has_f_ext && frame_rows.is_none() {
            // batches of inverse dynamics: several configurations per vector (`simd`)
            if recursion == wrench::Recursion::Inverse {
                if let Some(r) = self.rnea_lanes(py, &model, inputs, out)? {
                    return Ok(r);
                }
            }
            // the plain rows: the kernels of `algorithm::batch` (`rnea_batch`, `aba_batch`)
            let (named, item) = (inputs.as_slice(), &[n][..]);
            return match recursion {
                wrench::Recursion::Inverse => {
                    self.map_joint_rows_in(py, &model, named, None, item, out, batch::Rnea::kernel)
                }
                wrench::Recursion::Forward => {
                    self.map_joint_rows_in(py, &model, named, None, item, out, batch::Aba::kernel)
                }
            };
        }
        let extra = fe.into_iter().chain(frame_rows);
        let f = move |m: &Model, d: &mut Data, ins: &[&[f64]], out: &mut [f64]| {
            dynamics_row(m, d, ins, has_f_ext, &frames, reference, recursion)?;
            match recursion {
                wrench::Recursion::Inverse => out.copy_from_slice(d.tau.as_slice()),
                wrench::Recursion::Forward => out.copy_from_slice(d.ddq.as_slice()),
            }
            Ok(())
        };
        self.map_joint_rows_in(py, &model, inputs, extra, &[n], out, f)
    }
}

robot_methods! {
    section "dynamics";

    /// Inverse dynamics by the recursive Newton-Euler algorithm:
    /// `tau = D(q) a + C(q, v) v + g(q) + tau_act(v, a) - sum_i J_i^T f_ext_i - sum_k J_k^T w_k`,
    /// shape (dof,) or (N, dof). `tau_act = armature a + viscous v + Coulomb(sign v)` (zero
    /// unless the robot has actuators). `f_ext` (optional) is one wrench `[force; moment]` per
    /// joint body, in that joint's frame (moment about the joint origin, as Pinocchio's
    /// `fext`), shape (dof, 6) or (N, dof, 6). `wrenches` (optional) is `{frame name: w}`, `w`
    /// = `[force; moment about the frame's origin]` (6,) or (N, 6) that the environment applies
    /// on the robot, in world axes (`wrench_reference="world"`), the frame's own axes
    /// (`"local"`) or world axes about the world origin (`"spatial"`), `J_k` the frame Jacobian
    /// in the same reference. Both may be given; they add.
    stub "(self, q: ArrayLike, v: ArrayLike, a: ArrayLike, f_ext: Optional[ArrayLike] = None, *, wrenches: Optional[dict[str, ArrayLike]] = None, wrench_reference: str = \"world\", out: Optional[FloatArray] = None) -> FloatArray";
    #[pyo3(signature = (q, v, a, f_ext=None, *, wrenches=None, wrench_reference="world", out=None))]
    #[allow(clippy::too_many_arguments)]
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        a: &Bound<'py, PyAny>,
        f_ext: Option<&Bound<'py, PyAny>>,
        wrenches: Option<&Bound<'py, PyAny>>,
        wrench_reference: &str,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let inputs = [(q, "q"), (v, "v"), (a, "a")];
        self.dynamics(py, &inputs, f_ext, wrenches, wrench_reference, out, wrench::Recursion::Inverse)
    }

    array fn mass_matrix = batch::Crba;

    /// Forward dynamics by the articulated-body algorithm:
    /// `qddot = (D + diag(armature))^-1 (tau - C v - g - F(v) + sum_i J_i^T f_ext_i +
    /// sum_k J_k^T w_k)`, (dof,) or (N, dof): the exact inverse of `inverse_dynamics`. Raises
    /// NotPositiveDefiniteError when D(q) is singular (a massless chain). `f_ext`, `wrenches`,
    /// `wrench_reference` as in `inverse_dynamics`.
    stub "(self, q: ArrayLike, v: ArrayLike, tau: ArrayLike, f_ext: Optional[ArrayLike] = None, *, wrenches: Optional[dict[str, ArrayLike]] = None, wrench_reference: str = \"world\", out: Optional[FloatArray] = None) -> FloatArray";
    #[pyo3(signature = (q, v, tau, f_ext=None, *, wrenches=None, wrench_reference="world", out=None))]
    #[allow(clippy::too_many_arguments)]
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        f_ext: Option<&Bound<'py, PyAny>>,
        wrenches: Option<&Bound<'py, PyAny>>,
        wrench_reference: &str,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let inputs = [(q, "q"), (v, "v"), (tau, "tau")];
        self.dynamics(py, &inputs, f_ext, wrenches, wrench_reference, out, wrench::Recursion::Forward)
    }

    array fn nonlinear_effects = batch::NonlinearEffects;
    array fn gravity_torques = batch::GravityTorques;
    array fn coriolis_matrix = batch::CoriolisMatrix;
    array fn christoffel = batch::Christoffel;
    scalar fn kinetic_energy = batch::KineticEnergy;
    scalar fn potential_energy = batch::PotentialEnergy;
    array fn center_of_mass = batch::CenterOfMass;
}
