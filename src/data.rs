//! [`Data`]: every output and temporary of the algorithms, sized once for a [`Model`].
//!
//! Create one `Data` per thread with [`Data::new`] and reuse it: the algorithms write into it
//! and never allocate. Each field's doc gives its size and the frame its values are in.
//! A `Data` is only meaningful for the model it was made for.

use crate::model::Model;
use crate::spatial::{Force, Inertia, Motion, SE3};
use nalgebra::{DMatrix, DVector, Matrix6xX};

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
    /// (n) composite rigid-body inertia of each subtree, joint frame.
    pub ycrb: Vec<Inertia>,
    /// (n) a spare motion per joint (CRBA/ABA/Coriolis temporaries).
    pub tmp_motion: Vec<Motion>,
    /// (n) a spare force per joint.
    pub tmp_force: Vec<Force>,
    /// (n x n) joint-space mass matrix D(q).
    pub mass_matrix: DMatrix<f64>,
    /// (n x n) Coriolis matrix C(q, qdot), or the Cholesky factor of D (see the algorithm).
    pub matrix_nn: DMatrix<f64>,
    /// (n) joint torques (the output of inverse dynamics).
    pub tau: DVector<f64>,
    /// (n) joint accelerations (the output of forward dynamics).
    pub ddq: DVector<f64>,
    /// (n) a spare joint-space vector.
    pub vec_n: DVector<f64>,
}

impl Data {
    /// A workspace sized for `model`.
    pub fn new(model: &Model) -> Self {
        let n = model.dof();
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
            ycrb: vec![Inertia::zero(); n],
            tmp_motion: vec![Motion::zero(); n],
            tmp_force: vec![Force::zero(); n],
            mass_matrix: DMatrix::zeros(n, n),
            matrix_nn: DMatrix::zeros(n, n),
            tau: DVector::zeros(n),
            ddq: DVector::zeros(n),
            vec_n: DVector::zeros(n),
        }
    }
}
