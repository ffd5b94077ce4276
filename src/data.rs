//! [`Data`]: every output and temporary of the algorithms, sized once for a [`Model`].
//!
//! Create one `Data` per thread with [`Data::new`] and reuse it: the algorithms write into it
//! and never allocate. Each field's doc gives its size and the frame its values are in.
//! A `Data` is only meaningful for the model it was made for.

use crate::model::Model;
use crate::spatial::{Force, InertiaMatrix, Motion, SpatialInertia, SE3};
use nalgebra::{DMatrix, DVector, Matrix6xX, Vector3, Vector6};

/// Workspace and results for one model. See the module docs.
#[derive(Debug, Clone)]
pub struct Data {
    /// (n) `parent_from_joint` at the current `q` (placement times joint motion).
    pub parent_from_joint: Vec<SE3>,
    /// (n) `world_from_joint` at the current `q`.
    pub world_from_joint: Vec<SE3>,
    /// (nframes) `world_from_frame` at the current `q` (after `update_frames`).
    pub world_from_frame: Vec<SE3>,
    /// (n) joint motion subspace `S_i` in world axes, spatial (about the world origin).
    pub world_axis: Vec<Motion>,
    /// (6 x n) a Jacobian buffer (its reference depends on the last call that filled it).
    pub jacobian: Matrix6xX<f64>,
    /// (6 x n) a second Jacobian buffer (time derivatives, stacked tasks).
    pub jacobian_dot: Matrix6xX<f64>,
    /// (n) spatial velocity of each body in world axes, about the world origin (Jacobian
    /// derivatives).
    pub world_velocity: Vec<Motion>,
    /// (n) spatial velocity of each body, joint frame.
    pub v: Vec<Motion>,
    /// (n) spatial acceleration of each body, joint frame (gravity included where noted).
    pub a: Vec<Motion>,
    /// (n) spatial force each body's joint transmits, joint frame.
    pub f: Vec<Force>,
    /// (n) a spare motion per joint (CRBA/ABA/Coriolis temporaries).
    pub tmp_motion: Vec<Motion>,
    /// (n) a spare force per joint.
    pub tmp_force: Vec<Force>,
    /// (n x n) joint-space mass matrix D(q). Sized by [`Data::new`] up to [`EAGER_SQUARE`]
    /// joints; larger models get it on first use ([`Data::ensure_square`]).
    pub mass_matrix: DMatrix<f64>,
    /// (n) joint torques (the output of inverse dynamics).
    pub tau: DVector<f64>,
    /// (n) joint accelerations (the output of forward dynamics).
    pub ddq: DVector<f64>,
    /// (n) articulated-body inertia `IA_i` of each joint's subtree (ABA), joint frame, a
    /// symmetric 6x6 on `[linear; angular]` in 3x3 blocks.
    pub articulated_inertia: Vec<InertiaMatrix>,
    /// (n) articulated-body bias force `pA_i` (ABA), joint frame.
    pub articulated_bias: Vec<Force>,
    /// (n) `U_i = IA_i S_i` (ABA), joint frame.
    pub aba_u: Vec<Vector6<f64>>,
    /// (n) `D_i = S_i^T IA_i S_i` (ABA): the inertia joint `i` feels along its axis.
    pub aba_d: Vec<f64>,
    /// (n) `u_i = tau_i - S_i^T pA_i` (ABA).
    pub aba_bias: Vec<f64>,
    /// (n) spatial velocity of each body, world frame (about the world origin; Coriolis).
    pub world_v: Vec<Motion>,
    /// (n) time derivative of `world_axis` (`v_i x S_i`), world frame (Coriolis).
    pub world_axis_dot: Vec<Motion>,
    /// (n) composite inertia of each subtree (CRBA, Coriolis, Christoffel; before the backward
    /// pass: each body's own inertia), world frame about the world origin.
    pub world_ycrb: Vec<SpatialInertia>,
    /// (n) subtree sum of the Coriolis factor `B_b = 1/2 (v x* I - I v x + (I v) x-bar)`, world
    /// frame, in 12 numbers (Coriolis).
    pub world_coriolis_b: Vec<crate::spatial::CoriolisFactor>,
    /// (n x n) Christoffel-consistent Coriolis matrix C(q, qdot): `C_kj = sum_i c_ijk qdot_i`;
    /// sized as `mass_matrix`.
    pub coriolis: DMatrix<f64>,
    /// (n^3, flat) `dD/dq`: entry `i*n*n + j*n + k` is `d D_jk / d q_i`. Empty until the first
    /// call that needs it (see [`Data::ensure_cubic`]): n^3 is 64 GB for a 2000-joint chain.
    pub mass_matrix_derivative: Vec<f64>,
    /// (n^3, flat) Christoffel symbols of the first kind: entry `i*n*n + j*n + k` is
    /// `c_ijk = 1/2 (d D_kj/dq_i + d D_ki/dq_j - d D_ij/dq_k)`. Empty until first needed.
    pub christoffel: Vec<f64>,
    /// (n capacity) scratch list of joints, e.g. a joint's support leaf first (kinematics along
    /// one chain); never grows past `n`, so it never reallocates.
    pub chain: Vec<usize>,
    /// (3) centre of mass of the moving bodies, world frame, m.
    pub com: Vector3<f64>,
    /// Kinetic energy `1/2 qdot^T D qdot`, J (after `kinetic_energy`).
    pub kinetic_energy: f64,
    /// Potential energy `-sum_i m_i g . c_i`, J (after `potential_energy`).
    pub potential_energy: f64,
    /// Analytic derivatives of inverse and forward dynamics and the joint-torque regressor;
    /// empty until first needed ([`Data::ensure_derivatives`], [`Data::ensure_regressor`]).
    pub derivatives: DerivativeData,
}

/// Outputs and temporaries of [`crate::algorithm::derivatives`] and
/// [`crate::algorithm::regressor`]. Every buffer is empty until the first call that needs it
/// sizes it (fallibly), so a [`Data`] for a model that never asks for derivatives stays small.
#[derive(Debug, Clone, Default)]
pub struct DerivativeData {
    /// (n x n) `d tau / d q` of inverse dynamics (gravity included, as Pinocchio's).
    pub dtau_dq: DMatrix<f64>,
    /// (n x n) `d tau / d qdot` of inverse dynamics.
    pub dtau_dv: DMatrix<f64>,
    /// (n x n) `d tau / d qddot = D(q)` (both triangles).
    pub dtau_da: DMatrix<f64>,
    /// (n x n) `d qddot / d q` of forward dynamics, `-D^-1 d tau/d q` at `qddot = ABA(q, qdot, tau)`.
    pub ddq_dq: DMatrix<f64>,
    /// (n x n) `d qddot / d qdot` of forward dynamics, `-D^-1 d tau/d qdot`.
    pub ddq_dv: DMatrix<f64>,
    /// (n x n) `d qddot / d tau = D(q)^-1` (both triangles).
    pub ddq_dtau: DMatrix<f64>,
    /// (n x n) the factor `L` of `D = L^T L` (Featherstone's; `L_ki` non-zero only for `i` an
    /// ancestor of `k`), forward-dynamics derivatives; the other entries are not used.
    pub cholesky: DMatrix<f64>,
    /// (n) spatial velocity `V_i` of each body, world frame about the world origin.
    pub world_v: Vec<Motion>,
    /// (n) spatial acceleration `A_i` of each body (the base accelerating at `-g`), world frame.
    pub world_a: Vec<Motion>,
    /// (n) world spatial axis `S_i` of each joint (about the world origin).
    pub world_axis: Vec<Motion>,
    /// (n) net force on each body, then (backward pass) on its subtree, world frame.
    pub world_f: Vec<Force>,
    /// (n) body inertia, then the subtree's composite inertia, world frame about the origin.
    pub world_ycrb: Vec<SpatialInertia>,
    /// (n) `B_i = V_i x* I_i - I_i V_i x + (. x* I_i V_i)` (the velocity part of the force's
    /// derivative, twice the Coriolis factor), then its subtree sum, world frame, in 12 numbers
    /// ([`crate::spatial::CoriolisFactor::doubled`]).
    pub world_b: Vec<crate::algorithm::derivatives::VelocityFactor>,
    /// (n) `dV/dq_i = V_parent x S_i` (the joint's velocity column), world frame.
    pub dv_dq: Vec<Motion>,
    /// (n) `dA/dq_i = A_parent x S_i + V_parent x (V_parent x S_i)`, world frame.
    pub da_dq: Vec<Motion>,
    /// (n) `dA/dqdot_i = (V_i + V_parent) x S_i`, world frame.
    pub da_dv: Vec<Motion>,
    /// (n) a copy of the accelerations the derivatives were taken at (forward dynamics).
    pub ddq: Vec<f64>,
    /// (n x 10 n) joint-torque regressor `Y(q, qdot, qddot)`: `tau = Y pi` with `pi` the
    /// inertial parameters ([`crate::algorithm::regressor::inertial_parameters`]).
    pub regressor: DMatrix<f64>,
}

/// Models with up to this many joints get their n x n buffers in [`Data::new`] (8 MB each at
/// the limit); larger ones on first use, fallibly: a 100,000-joint tree that is only used for
/// kinematics never asks for 80 GB.
pub const EAGER_SQUARE: usize = 1024;

impl Data {
    /// A workspace sized for `model` (n x n buffers only up to [`EAGER_SQUARE`] joints).
    ///
    /// # Example
    /// One `Data` per thread, reused across calls (no allocation in the algorithms):
    /// ```
    /// let model = denavit::models::ur5().unwrap();
    /// let mut data = denavit::Data::new(&model);
    /// for k in 0..3 {
    ///     let q = [0.1 * k as f64; 6];
    ///     let m = denavit::algorithm::crba(&model, &mut data, &q).unwrap();
    ///     assert_eq!(m.shape(), (6, 6));
    /// }
    /// ```
    pub fn new(model: &Model) -> Self {
        let n = model.dof();
        let sq = if n <= EAGER_SQUARE { n } else { 0 };
        Self {
            parent_from_joint: vec![SE3::identity(); n],
            world_from_joint: vec![SE3::identity(); n],
            world_from_frame: vec![SE3::identity(); model.nframes()],
            world_axis: vec![Motion::zero(); n],
            jacobian: Matrix6xX::zeros(n),
            jacobian_dot: Matrix6xX::zeros(n),
            world_velocity: vec![Motion::zero(); n],
            v: vec![Motion::zero(); n],
            a: vec![Motion::zero(); n],
            f: vec![Force::zero(); n],
            tmp_motion: vec![Motion::zero(); n],
            tmp_force: vec![Force::zero(); n],
            mass_matrix: DMatrix::zeros(sq, sq),
            tau: DVector::zeros(n),
            ddq: DVector::zeros(n),
            articulated_inertia: vec![InertiaMatrix::zero(); n],
            articulated_bias: vec![Force::zero(); n],
            aba_u: vec![Vector6::zeros(); n],
            aba_d: vec![0.0; n],
            aba_bias: vec![0.0; n],
            world_v: vec![Motion::zero(); n],
            world_axis_dot: vec![Motion::zero(); n],
            world_ycrb: vec![SpatialInertia::zero(); n],
            world_coriolis_b: vec![Default::default(); n],
            coriolis: DMatrix::zeros(sq, sq),
            mass_matrix_derivative: Vec::new(),
            christoffel: Vec::new(),
            chain: Vec::with_capacity(n),
            com: Vector3::zeros(),
            kinetic_energy: 0.0,
            potential_energy: 0.0,
            derivatives: DerivativeData::default(),
        }
    }

    /// Size the derivative buffers of [`Data::derivatives`] (seven n x n matrices and the
    /// per-joint vectors) for a model with `n` joints, once; an error instead of an abort when
    /// they cannot be allocated. A no-op when they already have that size.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] (naming the model size) when the buffers cannot be
    /// allocated.
    pub fn ensure_derivatives(&mut self, n: usize) -> crate::Result<()> {
        let d = &mut self.derivatives;
        if d.world_b.len() == n && d.dtau_dq.nrows() == n {
            return Ok(());
        }
        let fail = || {
            crate::Error::InvalidParameter {
            what: "model size".into(),
            message: format!(
                "{n} joints need n x n = {n}^2 numbers per derivative matrix, which cannot be allocated"
            ),
        }
        };
        for m in [
            &mut d.dtau_dq,
            &mut d.dtau_dv,
            &mut d.dtau_da,
            &mut d.ddq_dq,
            &mut d.ddq_dv,
            &mut d.ddq_dtau,
            &mut d.cholesky,
        ] {
            *m = try_zeros(n, n).ok_or_else(fail)?;
        }
        d.world_v = try_vec(n, Motion::zero()).ok_or_else(fail)?;
        d.world_a = try_vec(n, Motion::zero()).ok_or_else(fail)?;
        d.world_axis = try_vec(n, Motion::zero()).ok_or_else(fail)?;
        d.world_f = try_vec(n, Force::zero()).ok_or_else(fail)?;
        d.world_ycrb = try_vec(n, SpatialInertia::zero()).ok_or_else(fail)?;
        d.world_b = try_vec(n, Default::default()).ok_or_else(fail)?;
        d.dv_dq = try_vec(n, Motion::zero()).ok_or_else(fail)?;
        d.da_dq = try_vec(n, Motion::zero()).ok_or_else(fail)?;
        d.da_dv = try_vec(n, Motion::zero()).ok_or_else(fail)?;
        d.ddq = try_vec(n, 0.0).ok_or_else(fail)?;
        Ok(())
    }

    /// Size [`DerivativeData::regressor`] (n x 10 n) once; an error instead of an abort when it
    /// cannot be allocated.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] (naming the model size) when the regressor cannot be
    /// allocated.
    pub fn ensure_regressor(&mut self, n: usize) -> crate::Result<()> {
        let r = &mut self.derivatives.regressor;
        if r.nrows() == n && r.ncols() == 10 * n {
            return Ok(());
        }
        *r = n
            .checked_mul(10)
            .and_then(|c| try_zeros(n, c))
            .ok_or_else(|| crate::Error::InvalidParameter {
                what: "model size".into(),
                message: format!("the {n} x {} regressor cannot be allocated", 10 * n),
            })?;
        Ok(())
    }

    /// Size `mass_matrix` and `coriolis` (n x n each, n = the model's dof) if
    /// [`Data::new`] left them empty; [`crate::Error::OutOfMemory`] instead of an abort when
    /// they cannot be allocated. The checked algorithms that use them call this.
    ///
    /// # Errors
    /// [`crate::Error::OutOfMemory`], as above.
    pub fn ensure_square(&mut self) -> crate::Result<()> {
        let n = self.tau.len();
        if self.mass_matrix.nrows() == n && self.coriolis.nrows() == n {
            return Ok(());
        }
        let what = || format!("{n} x {n} joint-space matrix");
        let len = n.checked_mul(n).unwrap_or(usize::MAX);
        for m in [&mut self.mass_matrix, &mut self.coriolis] {
            if m.nrows() != n {
                // free the old one first, so at most one new buffer is in flight
                *m = DMatrix::zeros(0, 0);
                *m = DMatrix::from_vec(n, n, crate::error::try_zeroed(len, what)?);
            }
        }
        Ok(())
    }

    /// Size `mass_matrix_derivative` and `christoffel` (n^3 each) for a model with `n` joints,
    /// once; an error instead of an abort when they cannot be allocated.
    ///
    /// # Errors
    /// [`crate::Error::OutOfMemory`] when the n^3 buffers cannot be allocated.
    pub fn ensure_cubic(&mut self, n: usize) -> crate::Result<()> {
        let len = n
            .checked_mul(n)
            .and_then(|x| x.checked_mul(n))
            .unwrap_or(usize::MAX);
        let what = || format!("{n} joints: n^3 numbers for dD/dq and the Christoffel symbols");
        for buf in [&mut self.mass_matrix_derivative, &mut self.christoffel] {
            if buf.len() != len {
                *buf = Vec::new();
                *buf = crate::error::try_zeroed(len, what)?;
            }
        }
        Ok(())
    }
}

/// A vector of `len` copies of `x`, or `None` when it cannot be allocated.
fn try_vec<T: Clone>(len: usize, x: T) -> Option<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(len).ok()?;
    v.resize(len, x);
    Some(v)
}

/// An `r x c` zero matrix, or `None` when it cannot be allocated.
fn try_zeros(r: usize, c: usize) -> Option<DMatrix<f64>> {
    let len = r.checked_mul(c)?;
    Some(DMatrix::from_vec(r, c, try_vec(len, 0.0)?))
}
