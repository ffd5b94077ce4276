//! The joint-torque regressor `tau = Y(q, qdot, qddot) pi`, linear in the inertial parameters
//! `pi` (10 per moving body, as Pinocchio's `computeJointTorqueRegressor`), and the
//! identification of the base parameters from measured torques by least squares.
//!
//! Body `j`'s net force in its joint frame is linear in its 10 parameters
//! `pi_j = [m, m c_x, m c_y, m c_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz]` (`c` the centre of mass,
//! `I` the rotational inertia about the joint frame's origin, both in joint `j`'s frame; the
//! order of Pinocchio's `Inertia::toDynamicParameters`): `f_j = Phi(v_j, a_j) pi_j` with the
//! RNEA's body velocity and acceleration (base at `-g`), a 6 x 10 matrix. Joint `i` carries the
//! forces of its subtree, so `Y[i, 10 j..10 j + 10] = S_i^T X*_{i <- j} Phi_j` for every `j` in the
//! subtree of `i`, zero elsewhere; computed as `S_i^world . (X*_{world <- j} Phi_j)` (each body's
//! columns moved to world axes once, one dot product per ancestor).
//!
//! Not every parameter shows in the torques: some columns of `Y` are zero or combinations of
//! others for every motion. [`identify`] stacks `Y` over samples, finds independent columns by
//! QR with column pivoting (the base parameters `beta = E pi`, with `Y = Y_b E` and `Y_b` the
//! independent columns) and solves `Y_b beta = tau` by least squares.
//! What does not live here: the dynamics (`rnea`), actuator and friction terms (`Y pi` is the
//! rigid-body part; [`identify`] subtracts the model's actuator terms before the fit).

use super::actuator::{actuator_torque, add_actuator_torques};
use super::kinematics::forward_kinematics_unchecked;
use crate::data::Data;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::spatial::{Inertia, Motion, SE3};
use nalgebra::{DMatrix, Vector3};

impl Inertia {
    /// The 10 inertial parameters `[m, m c_x, m c_y, m c_z, I_xx, I_xy, I_yy, I_xz, I_yz,
    /// I_zz]` (kg, kg m, kg m^2) with `I` the rotational inertia about the frame's origin, in its
    /// axes; Pinocchio's `Inertia::toDynamicParameters` order.
    pub fn to_dynamic_parameters(&self) -> [f64; 10] {
        let o = self.about_origin();
        let (h, r) = (o.h, o.rot);
        [
            o.mass,
            h.x,
            h.y,
            h.z,
            r[(0, 0)],
            r[(0, 1)],
            r[(1, 1)],
            r[(0, 2)],
            r[(1, 2)],
            r[(2, 2)],
        ]
    }
}

/// The inertial parameters of every moving body (`10 n`, joint order), each as
/// [`Inertia::to_dynamic_parameters`] in its joint frame: `tau = Y pi` for [`regressor`].
pub fn inertial_parameters(model: &Model) -> Vec<f64> {
    model
        .inertias
        .iter()
        .flat_map(|i| i.to_dynamic_parameters())
        .collect()
}

/// Body `j`'s 6 x 10 regressor `X*_{world <- j} Phi(v_j, a_j)` in world axes about the world
/// origin (`f = Phi(v, a) pi` is the net force `I a + v x* I v` of a body with parameters `pi`
/// moving with twist `v` and acceleration `a`, its frame), stored by rows so that a joint's
/// entries `S . column` are one small matrix-vector product: `lin[r][c]` is the force's
/// component `r` of column `c` (zero for the six rotational-inertia columns, so only 4 are
/// kept), `ang[r][c]` the moment's.
struct WorldBodyRegressor {
    lin: [[f64; 4]; 3],
    ang: [[f64; 10]; 3],
}

impl WorldBodyRegressor {
    /// Built from the body's local `v`, `a` and its pose `x = (R, p)`, without forming the local
    /// columns: with `r_k` the columns of `R`, `Om = R w`, `Om' = R w'`, `A = R (a_lin + w x v_lin)`
    /// and `u_k = Om x r_k`, the columns in world axes are
    /// `m: (A, p x A)`; `m c_k: (F_k, r_k x A + p x F_k)` with `F_k = Om' x r_k + Om x u_k`;
    /// `I_rs: (0, r_r w'_s + r_s w'_r + u_r w_s + u_s w_r)` (halved for `r = s`), the local
    /// `E_rs w' + w x E_rs w` rotated (`E_rs` the symmetric basis matrix).
    #[inline(always)]
    fn new(x: &SE3, v: &Motion, a: &Motion) -> Self {
        let (rot, p) = (&x.rot, &x.trans);
        let (w, aw) = (&v.angular, &a.angular);
        let acc = rot * (a.linear + w.cross(&v.linear));
        let om = rot * w;
        let om_dot = rot * aw;
        let r: [Vector3<f64>; 3] = [
            rot.column(0).into_owned(),
            rot.column(1).into_owned(),
            rot.column(2).into_owned(),
        ];
        let u = [om.cross(&r[0]), om.cross(&r[1]), om.cross(&r[2])];
        let mut lin = [[0.0; 4]; 3];
        let mut ang = [[0.0; 10]; 3];
        let mut put = |c: usize, f: Option<&Vector3<f64>>, n: &Vector3<f64>| {
            for k in 0..3 {
                if let Some(f) = f {
                    lin[k][c] = f[k];
                }
                ang[k][c] = n[k];
            }
        };
        put(0, Some(&acc), &p.cross(&acc));
        for k in 0..3 {
            let f = om_dot.cross(&r[k]) + om.cross(&u[k]);
            put(1 + k, Some(&f), &(r[k].cross(&acc) + p.cross(&f)));
        }
        // Pinocchio's order of the rotational inertia: xx, xy, yy, xz, yz, zz
        const BASIS: [(usize, usize); 6] = [(0, 0), (0, 1), (1, 1), (0, 2), (1, 2), (2, 2)];
        for (c, &(i, k)) in BASIS.iter().enumerate() {
            let n = if i == k {
                r[i] * aw[i] + u[i] * w[i]
            } else {
                r[i] * aw[k] + r[k] * aw[i] + u[i] * w[k] + u[k] * w[i]
            };
            put(4 + c, None, &n);
        }
        WorldBodyRegressor { lin, ang }
    }

    /// The ten entries `S . column` for a joint axis `s` (world axes about the origin).
    #[inline(always)]
    fn project(&self, s: &Motion) -> [f64; 10] {
        let mut y = [0.0; 10];
        for r in 0..3 {
            let sa = s.angular[r];
            for (yc, x) in y.iter_mut().zip(&self.ang[r]) {
                *yc += sa * x;
            }
        }
        for r in 0..3 {
            let sl = s.linear[r];
            for (yc, x) in y.iter_mut().zip(&self.lin[r]) {
                *yc += sl * x;
            }
        }
        y
    }
}

/// The joint-torque regressor `Y(q, qdot, qddot)` (n x 10 n, gravity included) in
/// `data.derivatives.regressor`, with `Y pi = RNEA(q, qdot, qddot)` for
/// `pi = `[`inertial_parameters`]; also leaves the body velocities and accelerations in
/// `data.v`, `data.a` (joint frames, gravity included). Checks the inputs;
/// sizes the buffer on first use and allocates nothing afterwards.
///
/// # Example
/// ```
/// use denavit::algorithm::{inertial_parameters, regressor};
/// let model = denavit::models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
/// let mut data = denavit::Data::new(&model);
/// let (q, v, a) = ([0.3, -0.2], [0.5, 1.0], [0.1, -0.4]);
/// let y = regressor(&model, &mut data, &q, &v, &a).unwrap().clone();
/// let pi = nalgebra::DVector::from_vec(inertial_parameters(&model));
/// let tau = denavit::algorithm::rnea(&model, &mut data, &q, &v, &a).unwrap();
/// assert!((y * pi - tau).amax() < 1e-12);
/// ```
pub fn regressor<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<&'a DMatrix<f64>> {
    super::rnea::check_qva(model, q, v, a)?;
    data.ensure_regressor(model.dof())?;
    regressor_unchecked(model, data, q, v, a);
    Ok(&data.derivatives.regressor)
}

/// [`regressor`] without the input checks; the buffer must have been sized by
/// [`Data::ensure_regressor`].
pub fn regressor_unchecked(model: &Model, data: &mut Data, q: &[f64], v: &[f64], a: &[f64]) {
    super::kinematics::avx2_dispatch!(
        regressor_body,
        regressor_avx2,
        (model: &Model, data: &mut Data, q: &[f64], v: &[f64], a: &[f64])
    );
}

#[inline(always)]
fn regressor_body(model: &Model, data: &mut Data, q: &[f64], v: &[f64], a: &[f64]) {
    forward_kinematics_unchecked(model, data, q);
    let n = model.dof();
    // The RNEA's forward pass for the body velocities and accelerations only (joint frames,
    // the base accelerating at -g): the forces are what the regressor replaces. The world axes
    // about the world origin too, so that every ancestor's entries are dot products with the
    // body's columns moved to world axes once (not a force transform per ancestor).
    let minus_g = -model.gravity;
    for i in 0..n {
        let joint = &model.joints[i];
        let x = &data.parent_from_joint[i];
        let (v_parent, a_parent) = match model.parents[i] {
            Some(p) => (x.act_inv_motion(&data.v[p]), x.act_inv_motion(&data.a[p])),
            None => (
                Motion::zero(),
                Motion::new(x.rot.tr_mul(&minus_g), Vector3::zeros()),
            ),
        };
        let vi = joint.add_motion(&v_parent, v[i]);
        data.a[i] = joint.add_motion(&a_parent, a[i]) + joint.cross_motion(&vi, v[i]);
        data.v[i] = vi;
        data.world_axis[i] = joint.subspace_in(&data.world_from_joint[i]);
    }
    // a plain slice fill (a memset; the matrix's own `fill` walks it element by element)
    let ys = data.derivatives.regressor.as_mut_slice();
    ys.fill(0.0);
    for j in 0..n {
        let phi = WorldBodyRegressor::new(&data.world_from_joint[j], &data.v[j], &data.a[j]);
        // body j's 10 columns, column-major: entry (i, 10 j + c) is at c n + i of the block
        let block = &mut ys[10 * j * n..10 * (j + 1) * n];
        let mut i = Some(j);
        while let Some(ii) = i {
            let y = phi.project(&data.world_axis[ii]);
            for (col, yc) in block.chunks_exact_mut(n).zip(y) {
                col[ii] = yc;
            }
            i = model.parents[ii];
        }
    }
}

/// Moved to [`batch`](super::batch), declared once with the Python binding (see
/// [`super::batch::regressor_batch`]).
pub use super::batch::regressor_batch;

/// The result of [`identify`]: base parameters estimated by least squares and how they map to
/// the inertial parameters `pi` ([`inertial_parameters`]' order).
#[derive(Debug, Clone, PartialEq)]
pub struct Identification {
    /// (r) the estimated base parameters `beta = E pi`.
    pub base_parameters: Vec<f64>,
    /// (r) the columns of `Y` (entries of `pi`) that stay independent, ascending: `Y_b` is `Y`
    /// restricted to them.
    pub base_indices: Vec<usize>,
    /// (r x 10 n) `E`, with `Y = Y_b E` for every motion (the regrouping of `pi` into `beta`;
    /// column `base_indices[k]` is the unit vector `e_k`).
    pub base_map: DMatrix<f64>,
    /// Root mean square of `Y_b beta - tau` over all samples and joints, N m.
    pub residual: f64,
    /// Condition number `sigma_max / sigma_min` of the stacked `Y_b` (its `R` factor).
    pub condition_number: f64,
    /// Number of samples (rows of `q`) used.
    pub samples: usize,
}

impl Identification {
    /// Inertial parameters (10 n) that reproduce the identified torques: `beta` at
    /// `base_indices`, zero elsewhere (one of many `pi` with `E pi = beta`; not physical).
    pub fn parameters(&self) -> Vec<f64> {
        let mut pi = vec![0.0; self.base_map.ncols()];
        for (k, &c) in self.base_indices.iter().enumerate() {
            pi[c] = self.base_parameters[k];
        }
        pi
    }

    /// Predicted torques `Y_b(q, qdot, qddot) beta + tau_act(qdot, qddot)` (n) into `tau`, with
    /// the model's actuator terms (armature and friction, zero unless set) added.
    pub fn predict(
        &self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        tau: &mut [f64],
    ) -> Result<()> {
        let n = model.dof();
        if self.base_map.ncols() != 10 * n || tau.len() != n {
            return Err(Error::SizeMismatch {
                what: "identification for this model (10 parameters per joint)".into(),
                expected: 10 * n,
                got: self.base_map.ncols(),
            });
        }
        let y = regressor(model, data, q, v, a)?;
        for (r, t) in tau.iter_mut().enumerate() {
            *t = self
                .base_indices
                .iter()
                .zip(&self.base_parameters)
                .map(|(&c, b)| y[(r, c)] * b)
                .sum();
        }
        add_actuator_torques(model, Some(v), Some(a), tau);
        Ok(())
    }
}

/// Identify the base inertial parameters from `N` samples: `q`, `v`, `a`, `tau` are flat
/// `N x dof` (row-major) measured positions, velocities, accelerations and joint torques. The
/// regressors are stacked (`N dof x 10 dof`), QR with column pivoting keeps the columns whose
/// `|R_kk|` exceeds `rank_tolerance * |R_00|` (relative, e.g. `1e-8`), and `Y_b beta = tau` is
/// solved by least squares. The model's actuator terms (armature, friction; known, not
/// identified) are subtracted from `tau` first, so a robot that carries them fits its own
/// `inverse_dynamics` exactly.
///
/// Errors: sizes or finiteness of the inputs (naming the row), [`Error::InvalidParameter`] for
/// no samples, a negative tolerance or a regressor without any independent column.
pub fn identify(
    model: &Model,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    tau: &[f64],
    rank_tolerance: f64,
) -> Result<Identification> {
    let n = model.dof();
    let np = 10 * n;
    if !(rank_tolerance >= 0.0 && rank_tolerance.is_finite()) {
        return Err(Error::InvalidParameter {
            what: "rank_tolerance".into(),
            message: format!("must be finite and non-negative, got {rank_tolerance}"),
        });
    }
    let samples = if n == 0 { 0 } else { q.len() / n };
    for (what, x) in [("q", q), ("v", v), ("a", a), ("tau", tau)] {
        if x.len() != samples * n || x.len() % n.max(1) != 0 {
            return Err(Error::SizeMismatch {
                what: format!("{what} (N x dof samples, N = {samples})"),
                expected: samples * n,
                got: x.len(),
            });
        }
        crate::error::check_finite(what, x)?;
    }
    if samples == 0 {
        return Err(Error::InvalidParameter {
            what: "samples".into(),
            message: "identification needs at least one sample".into(),
        });
    }
    let rows = samples * n;
    let mut flat = Vec::new();
    flat.try_reserve_exact(rows * np)
        .map_err(|_| Error::InvalidParameter {
            what: "samples".into(),
            message: format!("the stacked {rows} x {np} regressor cannot be allocated"),
        })?;
    flat.resize(rows * np, 0.0);
    regressor_batch(model, q, v, a, &mut flat)?;
    let y = DMatrix::from_row_slice(rows, np, &flat);
    drop(flat);
    // The model's actuator terms (armature a + friction F(v)) are known, not identified: fit the
    // rigid-body part of the measured torques, tau - tau_act; `predict` adds them back.
    let mut tau_rb = tau.to_vec();
    for (k, t) in tau_rb.iter_mut().enumerate() {
        *t -= actuator_torque(model, k % n, v[k], a[k]);
    }
    let tau = &tau_rb[..];
    let qr = crate::linalg::col_piv_qr(&y, tau)?;
    let k = qr.r.nrows();
    let r00 = if k > 0 { qr.r[(0, 0)].abs() } else { 0.0 };
    let rank = (0..k)
        .take_while(|&j| qr.r[(j, j)].abs() > rank_tolerance * r00 && qr.r[(j, j)] != 0.0)
        .count();
    if rank == 0 {
        return Err(Error::InvalidParameter {
            what: "samples".into(),
            message: "the stacked regressor is zero: the torques depend on no parameter".into(),
        });
    }
    // R11 beta = (Q^T tau)_1..r and R11 K = R12 by back substitution
    let r11 = qr.r.view((0, 0), (rank, rank)).into_owned();
    let back = |rhs: &mut [f64]| {
        for i in (0..rank).rev() {
            let mut s = rhs[i];
            for j in i + 1..rank {
                s -= r11[(i, j)] * rhs[j];
            }
            rhs[i] = s / r11[(i, i)];
        }
    };
    let mut beta_piv = qr.qtb[..rank].to_vec();
    back(&mut beta_piv);
    let mut e_piv = DMatrix::zeros(rank, np);
    for t in 0..rank {
        e_piv[(t, qr.perm[t])] = 1.0;
    }
    let mut col = vec![0.0; rank];
    for l in rank..np {
        for i in 0..rank {
            col[i] = qr.r[(i, l)];
        }
        back(&mut col);
        for i in 0..rank {
            e_piv[(i, qr.perm[l])] = col[i];
        }
    }
    // report the base columns in ascending order
    let mut order: Vec<usize> = (0..rank).collect();
    order.sort_by_key(|&t| qr.perm[t]);
    let base_indices: Vec<usize> = order.iter().map(|&t| qr.perm[t]).collect();
    let base_parameters: Vec<f64> = order.iter().map(|&t| beta_piv[t]).collect();
    let base_map = DMatrix::from_fn(rank, np, |t, c| e_piv[(order[t], c)]);
    let mut sq = 0.0;
    for r in 0..rows {
        let pred: f64 = base_indices
            .iter()
            .zip(&base_parameters)
            .map(|(&c, b)| y[(r, c)] * b)
            .sum();
        sq += (pred - tau[r]).powi(2);
    }
    let sv = r11.singular_values();
    let (smax, smin) = (sv.max(), sv.min());
    Ok(Identification {
        base_parameters,
        base_indices,
        base_map,
        residual: (sq / rows as f64).sqrt(),
        condition_number: if smin > 0.0 {
            smax / smin
        } else {
            f64::INFINITY
        },
        samples,
    })
}
