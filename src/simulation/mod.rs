//! Simulation of `D(q) qdd + C(q, qd) qd + g(q) = tau(t, q, qd)`: fixed-step classical
//! Runge-Kutta ([`rk4`]) and adaptive Dormand-Prince 5(4) ([`dopri5`]) on the state
//! `x = [q; qd]` (`2n`), joint-space polynomial trajectories ([`JointTrajectory`], cubic and
//! quintic) and a computed-torque controller ([`ComputedTorque`]).
//!
//! Anything with forward and inverse dynamics is a [`Plant`]: every [`LagrangianSystem`] is one
//! (blanket impl); a rigid-body `Model` becomes one through its own wrapper. Torques are a
//! closure `FnMut(t, q, qd, tau_out) -> Result<()>` called at every stage of the integrator.
//!
//! One concern per file: [`integrate`] (the integrators and the simulated [`Trajectory`]),
//! [`trajectory`] (joint-space polynomials), [`control`] (the computed-torque controller); this
//! file holds the [`Plant`] trait and its two implementations. Items are re-exported here. This
//! module was `lagrangian::simulate` (simulation drives rigid-body `Model`s too); that path
//! still works.
//!
//! What does not live here: the dynamics themselves (the systems in `crate::lagrangian`, the
//! rigid-body algorithms in `crate::algorithm`).
//!
//! # Example
//! A computed-torque controller tracking a quintic rest-to-rest motion of the remote-drive arm:
//! ```
//! use denavit::simulation::{rk4, ComputedTorque, JointTrajectory};
//! use denavit::lagrangian::{Drive, PlanarElbow};
//!
//! let arm = PlanarElbow::default_arm(Drive::Remote);
//! let motion = JointTrajectory::quintic(&[0.0, 0.0], &[1.0, -0.5], 0.0, 1.0).unwrap();
//! let mut ctrl = ComputedTorque::new(arm.clone(), motion.clone(), &[100.0, 100.0], &[20.0, 20.0]).unwrap();
//! let mut plant = arm;
//! let out = rk4(&mut plant, &mut |t, q, qd, tau| ctrl.torque(t, q, qd, tau), &[0.0, 0.0], &[0.0, 0.0], 0.0, 1.0, 1e-3).unwrap();
//! let q_end = out.q_at(out.len() - 1);
//! assert!((q_end[0] - 1.0).abs() < 1e-6 && (q_end[1] + 0.5).abs() < 1e-6);
//! ```

pub mod control;
pub mod integrate;
pub mod trajectory;

pub use control::ComputedTorque;
pub use integrate::{
    dopri5, integrate_dopri5, integrate_rk4, rk4, AdaptiveOptions, InitialValue, Trajectory,
};
pub use trajectory::{BoundaryState, JointTrajectory};

use crate::error::Result;
use crate::lagrangian::LagrangianSystem;

/// A system that can be simulated and controlled: forward dynamics, inverse dynamics and the
/// total mechanical energy. The names differ from [`LagrangianSystem`]'s so that both traits can
/// be in scope without ambiguity.
pub trait Plant {
    /// Number of coordinates `n`.
    fn coordinates(&self) -> usize;
    /// Forward dynamics: `qdd` (written into `out`, length `n`) for torques `tau`.
    fn accelerations(&mut self, q: &[f64], qd: &[f64], tau: &[f64], out: &mut [f64]) -> Result<()>;
    /// Inverse dynamics: `tau` (written into `out`) for accelerations `qdd`.
    fn torques(&mut self, q: &[f64], qd: &[f64], qdd: &[f64], out: &mut [f64]) -> Result<()>;
    /// Total mechanical energy `K + V` (J).
    fn total_energy(&mut self, q: &[f64], qd: &[f64]) -> Result<f64>;
}

impl<S: LagrangianSystem> Plant for S {
    fn coordinates(&self) -> usize {
        self.dof()
    }
    fn accelerations(&mut self, q: &[f64], qd: &[f64], tau: &[f64], out: &mut [f64]) -> Result<()> {
        out.copy_from_slice(self.forward_dynamics(q, qd, tau)?.as_slice());
        Ok(())
    }
    fn torques(&mut self, q: &[f64], qd: &[f64], qdd: &[f64], out: &mut [f64]) -> Result<()> {
        out.copy_from_slice(self.inverse_dynamics(q, qd, qdd)?.as_slice());
        Ok(())
    }
    fn total_energy(&mut self, q: &[f64], qd: &[f64]) -> Result<f64> {
        Ok(self.kinetic_energy(q, qd)? + self.potential_energy(q)?)
    }
}

/// Zero torque at every joint (free motion).
///
/// # Errors
/// None: always `Ok` (a torque function of the signature the integrators take).
pub fn no_torque(_t: f64, _q: &[f64], _qd: &[f64], tau: &mut [f64]) -> Result<()> {
    tau.fill(0.0);
    Ok(())
}

/// A rigid-body [`Model`](crate::Model) as a [`Plant`]: forward dynamics by the articulated-body
/// algorithm, inverse dynamics by the RNEA, energy `K + V` from `crate::algorithm`, with its own
/// [`Data`](crate::Data) workspace.
pub struct ModelPlant<'a> {
    model: &'a crate::Model,
    data: crate::Data,
}

impl<'a> ModelPlant<'a> {
    /// A plant for `model` (allocates one workspace).
    pub fn new(model: &'a crate::Model) -> Self {
        Self {
            model,
            data: crate::Data::new(model),
        }
    }
}

impl Plant for ModelPlant<'_> {
    fn coordinates(&self) -> usize {
        self.model.dof()
    }
    fn accelerations(&mut self, q: &[f64], qd: &[f64], tau: &[f64], out: &mut [f64]) -> Result<()> {
        out.copy_from_slice(
            crate::algorithm::aba(self.model, &mut self.data, q, qd, tau)?.as_slice(),
        );
        Ok(())
    }
    fn torques(&mut self, q: &[f64], qd: &[f64], qdd: &[f64], out: &mut [f64]) -> Result<()> {
        out.copy_from_slice(
            crate::algorithm::rnea(self.model, &mut self.data, q, qd, qdd)?.as_slice(),
        );
        Ok(())
    }
    fn total_energy(&mut self, q: &[f64], qd: &[f64]) -> Result<f64> {
        Ok(
            crate::algorithm::kinetic_energy(self.model, &mut self.data, q, qd)?
                + crate::algorithm::potential_energy(self.model, &mut self.data, q)?,
        )
    }
}
