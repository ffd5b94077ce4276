//! The computed-torque controller (feedback linearization) about a joint trajectory.

use super::{JointTrajectory, Plant};
use crate::error::{check_vector, Error, Result};

/// Computed-torque control (feedback linearization) about a [`JointTrajectory`]:
/// `tau = ID(q, qd, qdd_d + Kd (qd_d - qd) + Kp (q_d - q))` with the controller's own model
/// `M` (which may differ from the simulated plant). With an exact model the closed loop is
/// `e'' + Kd e' + Kp e = 0` for `e = q_d - q`, joint by joint.
#[derive(Debug, Clone)]
pub struct ComputedTorque<M: Plant> {
    /// The model the controller inverts.
    pub model: M,
    /// The desired motion.
    pub trajectory: JointTrajectory,
    /// Position gains (1/s^2), one per joint.
    pub kp: Vec<f64>,
    /// Velocity gains (1/s), one per joint.
    pub kd: Vec<f64>,
    buf: [Vec<f64>; 4],
}

impl<M: Plant> ComputedTorque<M> {
    /// A controller; `kp` and `kd` have one gain per joint (finite, >= 0).
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] for gains or a trajectory of another size than the plant's
    /// coordinates, [`Error::NonFinite`] for a non-finite gain, [`Error::InvalidParameter`] for a
    /// negative one.
    pub fn new(model: M, trajectory: JointTrajectory, kp: &[f64], kd: &[f64]) -> Result<Self> {
        let n = model.coordinates();
        check_vector("kp", kp, n)?;
        check_vector("kd", kd, n)?;
        if trajectory.dof() != n {
            return Err(Error::SizeMismatch {
                what: "trajectory joints".into(),
                expected: n,
                got: trajectory.dof(),
            });
        }
        if kp.iter().chain(kd).any(|&k| k < 0.0) {
            return Err(Error::InvalidParameter {
                what: "kp, kd".into(),
                message: "gains must be >= 0".into(),
            });
        }
        let z = vec![0.0; n];
        Ok(Self {
            model,
            trajectory,
            kp: kp.to_vec(),
            kd: kd.to_vec(),
            buf: [z.clone(), z.clone(), z.clone(), z],
        })
    }

    /// The torque at time `t` and state `(q, qd)`, written into `tau`.
    ///
    /// # Errors
    /// The plant's errors for its inverse dynamics (`torques`).
    pub fn torque(&mut self, t: f64, q: &[f64], qd: &[f64], tau: &mut [f64]) -> Result<()> {
        let [qr, vr, ar, a] = &mut self.buf;
        self.trajectory.evaluate(t, qr, vr, ar);
        for i in 0..a.len() {
            a[i] = ar[i] + self.kd[i] * (vr[i] - qd[i]) + self.kp[i] * (qr[i] - q[i]);
        }
        self.model.torques(q, qd, a, tau)
    }
}
