//! `Robot` dynamics methods: RNEA, CRBA, ABA, Coriolis matrix, Christoffel symbols, energies,
//! centre of mass. Every method takes `(dof,)` inputs or `(N, dof)` batches (unbatched inputs
//! broadcast against batched ones) and runs the Rust algorithms through `map_rows`.

use super::convert::{self, Rows};
use super::errors::{guard, DimensionError, NonFiniteError};
use super::robot::{PyRobot, MAX_INPUTS};
use crate::algorithm::{aba, crba, lagrange, rnea};
use crate::{Data, Force, Model};
use nalgebra::Vector3;
use pyo3::prelude::*;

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

/// Copy a flat `dof x 6` row of wrenches into `data.tmp_force` and run `f` with it, without
/// allocating (the buffer is moved out of `data` for the call and put back).
fn with_wrenches<R>(data: &mut Data, row: &[f64], f: impl FnOnce(&mut Data, &[Force]) -> R) -> R {
    let mut buf = std::mem::take(&mut data.tmp_force);
    for (w, c) in buf.iter_mut().zip(row.chunks_exact(6)) {
        *w = Force::new(
            Vector3::new(c[0], c[1], c[2]),
            Vector3::new(c[3], c[4], c[5]),
        );
    }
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
        let model = self.model();
        let n = model.dof();
        // a fixed array, not a Vec: no allocation for the inputs of a single call
        let mut rows: [Rows<'a>; MAX_INPUTS] = Default::default();
        if named.len() + usize::from(extra.is_some()) > MAX_INPUTS {
            return Err(DimensionError::new_err("internal: too many inputs"));
        }
        let mut k = 0;
        for (obj, what) in named {
            rows[k] = convert::rows(obj, what, n)?;
            k += 1;
        }
        if let Some(e) = extra {
            rows[k] = e;
            k += 1;
        }
        let rows = &rows[..k];
        let batched = rows.iter().any(|r| r.batched);
        let r = self.map_rows_in(py, model, rows, item, out, f)?;
        if batched || !item.is_empty() {
            Ok(r)
        } else {
            r.call_method0("item")
        }
    }

    /// `f_ext` as wrench rows when given (not None).
    fn wrenches<'a>(&self, f_ext: Option<&'a Bound<'_, PyAny>>) -> PyResult<Option<Rows<'a>>> {
        f_ext
            .filter(|f| !f.is_none())
            .map(|f| wrench_rows(f, self.model().dof()))
            .transpose()
    }
}

#[pymethods]
impl PyRobot {
    /// Inverse dynamics by the recursive Newton-Euler algorithm:
    /// `tau = D(q) a + C(q, v) v + g(q) - sum_i J_i^T f_ext_i`, shape (dof,) or (N, dof).
    /// `f_ext` (optional) is one wrench `[force; moment]` per joint body, in that joint's frame
    /// (moment about the joint origin, as Pinocchio's `fext`), shape (dof, 6) or (N, dof, 6).
    #[pyo3(signature = (q, v, a, f_ext=None, *, out=None))]
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        a: &Bound<'py, PyAny>,
        f_ext: Option<&Bound<'py, PyAny>>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let (n, w) = (self.model().dof(), self.wrenches(f_ext)?);
            self.map_joint_rows(
                py,
                &[(q, "q"), (v, "v"), (a, "a")],
                w,
                &[n],
                out,
                |m: &Model, d, ins, out| {
                    match ins.get(3) {
                        None => {
                            rnea::rnea_unchecked(m, d, ins[0], Some(ins[1]), Some(ins[2]), None)
                        }
                        Some(w) => with_wrenches(d, w, |d, fe| {
                            rnea::rnea_unchecked(m, d, ins[0], Some(ins[1]), Some(ins[2]), Some(fe))
                        }),
                    }
                    out.copy_from_slice(d.tau.as_slice());
                    Ok(())
                },
            )
        })
    }

    /// Joint-space mass matrix D(q) by the composite rigid-body algorithm, (dof, dof) or
    /// (N, dof, dof); symmetric, both triangles filled.
    #[pyo3(signature = (q, *, out=None))]
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let n = self.model().dof();
            self.map_joint_rows(
                py,
                &[(q, "q")],
                None,
                &[n, n],
                out,
                |m: &Model, d, ins, out| {
                    d.ensure_square()?;
                    crba::crba_unchecked(m, d, ins[0]);
                    convert::write_row_major(&d.mass_matrix, out);
                    Ok(())
                },
            )
        })
    }

    /// Forward dynamics by the articulated-body algorithm:
    /// `qddot = D^-1 (tau - C v - g + sum_i J_i^T f_ext_i)`, (dof,) or (N, dof). Raises
    /// NotPositiveDefiniteError when D(q) is singular (a massless chain). `f_ext` as in
    /// `inverse_dynamics`.
    #[pyo3(signature = (q, v, tau, f_ext=None, *, out=None))]
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        f_ext: Option<&Bound<'py, PyAny>>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let (n, w) = (self.model().dof(), self.wrenches(f_ext)?);
            self.map_joint_rows(
                py,
                &[(q, "q"), (v, "v"), (tau, "tau")],
                w,
                &[n],
                out,
                |m: &Model, d, ins, out| {
                    match ins.get(3) {
                        None => aba::aba_unchecked(m, d, ins[0], ins[1], ins[2], None),
                        Some(w) => with_wrenches(d, w, |d, fe| {
                            aba::aba_unchecked(m, d, ins[0], ins[1], ins[2], Some(fe))
                        }),
                    }?;
                    out.copy_from_slice(d.ddq.as_slice());
                    Ok(())
                },
            )
        })
    }

    /// Nonlinear effects `C(q, v) v + g(q)` (RNEA with zero acceleration), (dof,) or (N, dof).
    #[pyo3(signature = (q, v, *, out=None))]
    fn nonlinear_effects<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let n = self.model().dof();
            self.map_joint_rows(
                py,
                &[(q, "q"), (v, "v")],
                None,
                &[n],
                out,
                |m: &Model, d, ins, out| {
                    rnea::rnea_unchecked(m, d, ins[0], Some(ins[1]), None, None);
                    out.copy_from_slice(d.tau.as_slice());
                    Ok(())
                },
            )
        })
    }

    /// Generalised gravity `g(q) = dV/dq` (the torques that hold the robot still), (dof,) or
    /// (N, dof).
    #[pyo3(signature = (q, *, out=None))]
    fn gravity_torques<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let n = self.model().dof();
            self.map_joint_rows(
                py,
                &[(q, "q")],
                None,
                &[n],
                out,
                |m: &Model, d, ins, out| {
                    rnea::rnea_unchecked(m, d, ins[0], None, None, None);
                    out.copy_from_slice(d.tau.as_slice());
                    Ok(())
                },
            )
        })
    }

    /// The Christoffel-consistent Coriolis matrix `C(q, v)`, `C[k, j] = sum_i c[i, j, k] v[i]`,
    /// so that `Ddot - 2 C` is skew-symmetric; (dof, dof) or (N, dof, dof).
    #[pyo3(signature = (q, v, *, out=None))]
    fn coriolis_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let n = self.model().dof();
            self.map_joint_rows(
                py,
                &[(q, "q"), (v, "v")],
                None,
                &[n, n],
                out,
                |m: &Model, d, ins, out| {
                    d.ensure_square()?;
                    lagrange::coriolis_matrix_unchecked(m, d, ins[0], ins[1]);
                    convert::write_row_major(&d.coriolis, out);
                    Ok(())
                },
            )
        })
    }

    /// Christoffel symbols of the first kind, `c[i, j, k] = c_ijk =
    /// 1/2 (dD[k, j]/dq_i + dD[k, i]/dq_j - dD[i, j]/dq_k)` (0-based, the notes' index order),
    /// from the analytic derivative of the CRBA (no differencing); (dof, dof, dof) or
    /// (N, dof, dof, dof).
    #[pyo3(signature = (q, *, out=None))]
    fn christoffel<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let n = self.model().dof();
            self.map_joint_rows(
                py,
                &[(q, "q")],
                None,
                &[n, n, n],
                out,
                |m: &Model, d, ins, out| {
                    lagrange::christoffel(m, d, ins[0])?;
                    out.copy_from_slice(&d.christoffel);
                    Ok(())
                },
            )
        })
    }

    /// Kinetic energy `1/2 v^T D(q) v`, J: a float, or (N,) for batches.
    fn kinetic_energy<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            self.map_joint_rows(
                py,
                &[(q, "q"), (v, "v")],
                None,
                &[],
                None,
                |m: &Model, d, ins, out| {
                    out[0] = lagrange::kinetic_energy_unchecked(m, d, ins[0], ins[1]);
                    Ok(())
                },
            )
        })
    }

    /// Potential energy `V(q) = -sum_i m_i g . c_i` (world centres of mass; zero at z = 0 for
    /// the default gravity), J: a float, or (N,) for batches.
    fn potential_energy<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            self.map_joint_rows(
                py,
                &[(q, "q")],
                None,
                &[],
                None,
                |m: &Model, d, ins, out| {
                    out[0] = lagrange::potential_energy(m, d, ins[0])?;
                    Ok(())
                },
            )
        })
    }

    /// Centre of mass of the moving links in the world frame, m: (3,) or (N, 3). Links welded
    /// to the world are not included. Raises NumericalError for a robot without mass.
    #[pyo3(signature = (q, *, out=None))]
    fn center_of_mass<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            self.map_joint_rows(
                py,
                &[(q, "q")],
                None,
                &[3],
                out,
                |m: &Model, d, ins, out| {
                    let c = lagrange::center_of_mass(m, d, ins[0])?;
                    out.copy_from_slice(c.as_slice());
                    Ok(())
                },
            )
        })
    }
}
