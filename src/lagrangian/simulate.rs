//! Simulation of `D(q) qdd + C(q, qd) qd + g(q) = tau(t, q, qd)`: fixed-step classical
//! Runge-Kutta ([`rk4`]) and adaptive Dormand-Prince 5(4) ([`dopri5`]) on the state
//! `x = [q; qd]` (`2n`), joint-space polynomial trajectories ([`JointTrajectory`], cubic and
//! quintic) and a computed-torque controller ([`ComputedTorque`]).
//!
//! Anything with forward and inverse dynamics is a [`Plant`]: every [`LagrangianSystem`] is one
//! (blanket impl); a rigid-body `Model` becomes one through its own wrapper. Torques are a
//! closure `FnMut(t, q, qd, tau_out) -> Result<()>` called at every stage of the integrator.
//!
//! What does not live here: the dynamics themselves (the systems, `crate::algorithm`).
//!
//! # Example
//! A computed-torque controller tracking a quintic rest-to-rest motion of the remote-drive arm:
//! ```
//! use denavit::lagrangian::simulate::{rk4, ComputedTorque, JointTrajectory};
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

use super::LagrangianSystem;
use crate::error::{check_finite, check_vector, Error, Result};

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
pub fn no_torque(_t: f64, _q: &[f64], _qd: &[f64], tau: &mut [f64]) -> Result<()> {
    tau.fill(0.0);
    Ok(())
}

/// A simulated motion: samples `t[s]` with the state and the applied torque there, stored
/// row-major (`q[s * n + i]`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trajectory {
    /// Number of coordinates `n`.
    pub dof: usize,
    /// Sample times (s), increasing; the first is `t0`, the last `t1`.
    pub t: Vec<f64>,
    /// Joint positions (`len * n`).
    pub q: Vec<f64>,
    /// Joint velocities (`len * n`).
    pub qd: Vec<f64>,
    /// Torques applied at the samples (`len * n`).
    pub tau: Vec<f64>,
    /// Total mechanical energy `K + V` at the samples (J).
    pub energy: Vec<f64>,
    /// Evaluations of the forward dynamics.
    pub evaluations: usize,
    /// Rejected steps (adaptive method only).
    pub rejected: usize,
}

impl Trajectory {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }
    /// No samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
    /// Positions at sample `s`.
    pub fn q_at(&self, s: usize) -> &[f64] {
        &self.q[s * self.dof..(s + 1) * self.dof]
    }
    /// Velocities at sample `s`.
    pub fn qd_at(&self, s: usize) -> &[f64] {
        &self.qd[s * self.dof..(s + 1) * self.dof]
    }
}

/// The right-hand side `xd = [qd; qdd(t, q, qd, tau(t, q, qd))]` with its buffers.
struct Rhs<'a, P: Plant + ?Sized, T> {
    plant: &'a mut P,
    torque: &'a mut T,
    n: usize,
    tau: Vec<f64>,
    evaluations: usize,
    /// Ctrl-C while integrating (polled once per evaluation).
    stop: crate::parallel::Interrupt,
}

impl<P: Plant + ?Sized, T: FnMut(f64, &[f64], &[f64], &mut [f64]) -> Result<()>> Rhs<'_, P, T> {
    fn eval(&mut self, t: f64, x: &[f64], xd: &mut [f64]) -> Result<()> {
        self.stop.poll()?;
        let n = self.n;
        let (q, qd) = x.split_at(n);
        (self.torque)(t, q, qd, &mut self.tau)?;
        check_finite("tau(t, q, qd)", &self.tau).map_err(|_| Error::Numerical {
            what: "torque function".into(),
            message: format!("returned {:?} at t = {t}", self.tau),
        })?;
        xd[..n].copy_from_slice(qd);
        self.plant.accelerations(q, qd, &self.tau, &mut xd[n..])?;
        self.evaluations += 1;
        if let Some(v) = xd.iter().find(|v| !v.is_finite()) {
            return Err(Error::Numerical {
                what: "simulation".into(),
                message: format!("state derivative {v} at t = {t}"),
            });
        }
        Ok(())
    }

    fn record(&mut self, out: &mut Trajectory, t: f64, x: &[f64]) -> Result<()> {
        let n = self.n;
        let (q, qd) = x.split_at(n);
        (self.torque)(t, q, qd, &mut self.tau)?;
        // the record grows with the number of steps: fallibly (amortised growth, as push)
        let full = |what: &str, len: usize| Error::OutOfMemory {
            what: format!("simulation record ({what}, {len} samples so far)"),
            bytes: (len + 1).saturating_mul(8 * n.max(1)),
        };
        let len = out.t.len();
        out.t.try_reserve(1).map_err(|_| full("t", len))?;
        out.energy.try_reserve(1).map_err(|_| full("energy", len))?;
        for (v, what) in [
            (&mut out.q, "q"),
            (&mut out.qd, "qd"),
            (&mut out.tau, "tau"),
        ] {
            v.try_reserve(n).map_err(|_| full(what, len))?;
        }
        out.t.push(t);
        out.q.extend_from_slice(q);
        out.qd.extend_from_slice(qd);
        out.tau.extend_from_slice(&self.tau);
        out.energy.push(self.plant.total_energy(q, qd)?);
        Ok(())
    }
}

fn start<'a, P: Plant + ?Sized, T>(
    plant: &'a mut P,
    torque: &'a mut T,
    q0: &[f64],
    qd0: &[f64],
    t0: f64,
    t1: f64,
) -> Result<(Rhs<'a, P, T>, Vec<f64>)> {
    let n = plant.coordinates();
    check_vector("q0", q0, n)?;
    check_vector("qd0", qd0, n)?;
    check_finite("t0, t1", &[t0, t1])?;
    if t1 < t0 {
        return Err(Error::InvalidParameter {
            what: "t1".into(),
            message: format!("end time {t1} is before start time {t0}"),
        });
    }
    let mut x = q0.to_vec();
    x.extend_from_slice(qd0);
    Ok((
        Rhs {
            plant,
            torque,
            n,
            tau: vec![0.0; n],
            evaluations: 0,
            stop: crate::parallel::Interrupt::new(),
        },
        x,
    ))
}

/// Integrate from `t0` to `t1` with the classical fourth-order Runge-Kutta method in
/// `N = ceil((t1 - t0) / dt)` (after rounding away a ratio within 1e-9 of an integer) equal steps of `(t1 - t0) / N <= dt` (global error `O(dt^4)`),
/// recording every step.
#[allow(clippy::too_many_arguments)]
pub fn rk4<P, T>(
    plant: &mut P,
    torque: &mut T,
    q0: &[f64],
    qd0: &[f64],
    t0: f64,
    t1: f64,
    dt: f64,
) -> Result<Trajectory>
where
    P: Plant + ?Sized,
    T: FnMut(f64, &[f64], &[f64], &mut [f64]) -> Result<()>,
{
    if !(dt.is_finite() && dt > 0.0) {
        return Err(Error::InvalidParameter {
            what: "dt".into(),
            message: format!("{dt} is not a positive step"),
        });
    }
    let (mut rhs, mut x) = start(plant, torque, q0, qd0, t0, t1)?;
    // (t1 - t0) / dt is rounded first so that 2.0 / 0.02 gives 100 steps, not 101.
    let ratio = (t1 - t0) / dt;
    let steps = if (ratio - ratio.round()).abs() < 1e-9 * ratio.max(1.0) {
        ratio.round()
    } else {
        ratio.ceil()
    } as usize;
    if steps > 100_000_000 {
        return Err(Error::InvalidParameter {
            what: "dt".into(),
            message: format!("{steps} steps is too many"),
        });
    }
    let h = if steps > 0 {
        (t1 - t0) / steps as f64
    } else {
        0.0
    };
    let m = x.len();
    let mut out = Trajectory {
        dof: rhs.n,
        ..Default::default()
    };
    let (mut k1, mut k2, mut k3, mut k4, mut tmp) = (
        vec![0.0; m],
        vec![0.0; m],
        vec![0.0; m],
        vec![0.0; m],
        vec![0.0; m],
    );
    rhs.record(&mut out, t0, &x)?;
    for s in 0..steps {
        let t = t0 + s as f64 * h;
        rhs.eval(t, &x, &mut k1)?;
        for i in 0..m {
            tmp[i] = x[i] + 0.5 * h * k1[i];
        }
        rhs.eval(t + 0.5 * h, &tmp, &mut k2)?;
        for i in 0..m {
            tmp[i] = x[i] + 0.5 * h * k2[i];
        }
        rhs.eval(t + 0.5 * h, &tmp, &mut k3)?;
        for i in 0..m {
            tmp[i] = x[i] + h * k3[i];
        }
        rhs.eval(t + h, &tmp, &mut k4)?;
        for i in 0..m {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        let t_next = if s + 1 == steps {
            t1
        } else {
            t0 + (s + 1) as f64 * h
        };
        rhs.record(&mut out, t_next, &x)?;
    }
    out.evaluations = rhs.evaluations;
    Ok(out)
}

/// Options of the adaptive integrator [`dopri5`].
#[derive(Debug, Clone, PartialEq)]
pub struct AdaptiveOptions {
    /// Relative tolerance per state component (default 1e-9).
    pub rtol: f64,
    /// Absolute tolerance per state component (default 1e-12).
    pub atol: f64,
    /// First step (s); `None` picks one from the initial derivative (default).
    pub h0: Option<f64>,
    /// Largest step (s): bounds the spacing of the output samples (default infinity).
    pub h_max: f64,
    /// Most steps, accepted or rejected, before giving up with [`Error::NotConverged`]
    /// (default 1,000,000).
    pub max_steps: usize,
}

impl Default for AdaptiveOptions {
    fn default() -> Self {
        Self {
            rtol: 1e-9,
            atol: 1e-12,
            h0: None,
            h_max: f64::INFINITY,
            max_steps: 1_000_000,
        }
    }
}

// Dormand and Prince (1980), RK5(4)7M: nodes, stage weights, 5th-order weights (= the last
// stage row, so the last stage is the next step's first: FSAL) and the error weights b5 - b4.
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Integrate from `t0` to `t1` with the adaptive Dormand-Prince 5(4) method (local
/// extrapolation, FSAL), accepting a step when the RMS over the state of
/// `err_i / (atol + rtol max(|x_i|, |x_new_i|))` is at most 1; the step grows or shrinks by
/// `0.9 err^(-1/5)`, clamped to `[0.2, 5]`. Records every accepted step.
#[allow(clippy::too_many_arguments)]
pub fn dopri5<P, T>(
    plant: &mut P,
    torque: &mut T,
    q0: &[f64],
    qd0: &[f64],
    t0: f64,
    t1: f64,
    opts: &AdaptiveOptions,
) -> Result<Trajectory>
where
    P: Plant + ?Sized,
    T: FnMut(f64, &[f64], &[f64], &mut [f64]) -> Result<()>,
{
    let positive = |v: f64| v.is_finite() && v > 0.0;
    if !(opts.rtol >= 0.0
        && opts.atol >= 0.0
        && opts.rtol.is_finite()
        && opts.atol.is_finite()
        && opts.rtol + opts.atol > 0.0)
    {
        return Err(Error::InvalidParameter {
            what: "rtol, atol".into(),
            message: "must be finite, >= 0 and not both 0".into(),
        });
    }
    if opts.h_max.is_nan() || opts.h_max <= 0.0 || opts.h0.is_some_and(|h| !positive(h)) {
        return Err(Error::InvalidParameter {
            what: "h0, h_max".into(),
            message: "steps must be positive".into(),
        });
    }
    let (mut rhs, mut x) = start(plant, torque, q0, qd0, t0, t1)?;
    let m = x.len();
    let mut out = Trajectory {
        dof: rhs.n,
        ..Default::default()
    };
    rhs.record(&mut out, t0, &x)?;
    if t1 == t0 {
        out.evaluations = rhs.evaluations;
        return Ok(out);
    }
    let mut k: Vec<Vec<f64>> = vec![vec![0.0; m]; 7];
    let mut tmp = vec![0.0; m];
    let mut xn = vec![0.0; m];
    rhs.eval(t0, &x, &mut k[0])?;
    let scale = |x: &[f64], i: usize, y: f64| opts.atol + opts.rtol * x[i].abs().max(y.abs());
    let rms = |v: &[f64], x: &[f64]| {
        (v.iter()
            .enumerate()
            .map(|(i, e)| (e / scale(x, i, x[i])).powi(2))
            .sum::<f64>()
            / m as f64)
            .sqrt()
    };
    let mut h = match opts.h0 {
        Some(h) => h,
        None => {
            let (d0, d1) = (rms(&x, &x), rms(&k[0], &x));
            if d0 < 1e-5 || d1 < 1e-5 {
                1e-6
            } else {
                0.01 * d0 / d1
            }
        }
    }
    .min(opts.h_max)
    .min(t1 - t0);
    let mut t = t0;
    let mut steps = 0usize;
    let mut last_err = f64::NAN;
    while t < t1 {
        if steps >= opts.max_steps {
            return Err(Error::NotConverged {
                iterations: steps,
                residual: last_err,
            });
        }
        steps += 1;
        let last = t + h >= t1 || (t1 - (t + h)) < 1e-12 * (t1 - t0);
        if last {
            h = t1 - t;
        }
        for s in 1..7 {
            for i in 0..m {
                let mut acc = x[i];
                for (r, a) in A[s].iter().enumerate().take(s) {
                    acc += h * a * k[r][i];
                }
                tmp[i] = acc;
            }
            rhs.eval(t + C[s] * h, &tmp, &mut k[s])?;
            if s == 6 {
                xn.copy_from_slice(&tmp);
            }
        }
        let mut err_sq = 0.0;
        for i in 0..m {
            let e: f64 = (0..7).map(|r| E[r] * k[r][i]).sum::<f64>() * h;
            err_sq += (e / scale(&x, i, xn[i])).powi(2);
        }
        let err = (err_sq / m as f64).sqrt();
        last_err = err;
        let factor = if err == 0.0 {
            5.0
        } else {
            (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
        };
        if err <= 1.0 {
            t = if last { t1 } else { t + h };
            x.copy_from_slice(&xn);
            let k6 = k[6].clone();
            k[0].copy_from_slice(&k6);
            rhs.record(&mut out, t, &x)?;
            h = (h * factor).min(opts.h_max);
        } else {
            out.rejected += 1;
            h *= factor.min(1.0);
            if h < 1e-14 * (t1 - t0).max(t.abs()) {
                return Err(Error::NotConverged {
                    iterations: steps,
                    residual: err,
                });
            }
        }
    }
    out.evaluations = rhs.evaluations;
    Ok(out)
}

/// A joint-space polynomial trajectory from `t0` to `tf`, one polynomial per joint in
/// `s = t - t0` (coefficients lowest degree first). Outside `[t0, tf]` it is evaluated at the
/// nearest end (so a rest-to-rest motion holds still before and after).
#[derive(Debug, Clone, PartialEq)]
pub struct JointTrajectory {
    t0: f64,
    tf: f64,
    coeffs: Vec<[f64; 6]>,
}

impl JointTrajectory {
    fn check(q0: &[f64], q1: &[f64], t0: f64, tf: f64) -> Result<()> {
        check_vector("q_end", q1, q0.len())?;
        check_finite("q_start", q0)?;
        check_finite("t0, tf", &[t0, tf])?;
        if tf <= t0 {
            return Err(Error::InvalidParameter {
                what: "tf".into(),
                message: format!("end time {tf} must be after start time {t0}"),
            });
        }
        Ok(())
    }

    /// The rest-to-rest cubic: `q(t0) = q0`, `q(tf) = q1`, zero velocity at both ends.
    pub fn cubic(q0: &[f64], q1: &[f64], t0: f64, tf: f64) -> Result<Self> {
        let z = vec![0.0; q0.len()];
        Self::cubic_with_velocities(q0, q1, &z, &z, t0, tf)
    }

    /// The cubic with end velocities `v0`, `v1`: with `T = tf - t0`, `h = q1 - q0`,
    /// `q = q0 + v0 s + (3h - (2 v0 + v1) T) s^2 / T^2 + (-2h + (v0 + v1) T) s^3 / T^3`.
    pub fn cubic_with_velocities(
        q0: &[f64],
        q1: &[f64],
        v0: &[f64],
        v1: &[f64],
        t0: f64,
        tf: f64,
    ) -> Result<Self> {
        Self::check(q0, q1, t0, tf)?;
        check_vector("v_start", v0, q0.len())?;
        check_vector("v_end", v1, q0.len())?;
        let t = tf - t0;
        let coeffs = (0..q0.len())
            .map(|i| {
                let h = q1[i] - q0[i];
                [
                    q0[i],
                    v0[i],
                    (3.0 * h - (2.0 * v0[i] + v1[i]) * t) / (t * t),
                    (-2.0 * h + (v0[i] + v1[i]) * t) / (t * t * t),
                    0.0,
                    0.0,
                ]
            })
            .collect();
        Ok(Self { t0, tf, coeffs })
    }

    /// The rest-to-rest quintic: zero velocity and acceleration at both ends
    /// (`q = q0 + h (10 u^3 - 15 u^4 + 6 u^5)`, `u = s / T`).
    pub fn quintic(q0: &[f64], q1: &[f64], t0: f64, tf: f64) -> Result<Self> {
        let z = vec![0.0; q0.len()];
        Self::quintic_with_boundary(q0, q1, &z, &z, &z, &z, t0, tf)
    }

    /// The quintic with end velocities `v0`, `v1` and accelerations `a0`, `a1` (the unique
    /// degree-5 polynomial meeting the six conditions).
    #[allow(clippy::too_many_arguments)]
    pub fn quintic_with_boundary(
        q0: &[f64],
        q1: &[f64],
        v0: &[f64],
        v1: &[f64],
        a0: &[f64],
        a1: &[f64],
        t0: f64,
        tf: f64,
    ) -> Result<Self> {
        Self::check(q0, q1, t0, tf)?;
        for (w, v) in [
            ("v_start", v0),
            ("v_end", v1),
            ("a_start", a0),
            ("a_end", a1),
        ] {
            check_vector(w, v, q0.len())?;
        }
        let t = tf - t0;
        let coeffs = (0..q0.len())
            .map(|i| {
                let h = q1[i] - q0[i];
                let (v0, v1, a0, a1) = (v0[i], v1[i], a0[i], a1[i]);
                [
                    q0[i],
                    v0,
                    0.5 * a0,
                    (20.0 * h - (8.0 * v1 + 12.0 * v0) * t - (3.0 * a0 - a1) * t * t)
                        / (2.0 * t.powi(3)),
                    (-30.0 * h + (14.0 * v1 + 16.0 * v0) * t + (3.0 * a0 - 2.0 * a1) * t * t)
                        / (2.0 * t.powi(4)),
                    (12.0 * h - 6.0 * (v1 + v0) * t + (a1 - a0) * t * t) / (2.0 * t.powi(5)),
                ]
            })
            .collect();
        Ok(Self { t0, tf, coeffs })
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.coeffs.len()
    }
    /// Start and end times.
    pub fn interval(&self) -> (f64, f64) {
        (self.t0, self.tf)
    }
    /// The polynomial coefficients of joint `i` in `s = t - t0`, lowest degree first.
    pub fn coefficients(&self, i: usize) -> [f64; 6] {
        self.coeffs[i]
    }

    /// Position, velocity and acceleration at time `t` (each of length `n`).
    pub fn evaluate(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let s = t.clamp(self.t0, self.tf) - self.t0;
        for (i, c) in self.coeffs.iter().enumerate() {
            q[i] = c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))));
            qd[i] = c[1] + s * (2.0 * c[2] + s * (3.0 * c[3] + s * (4.0 * c[4] + s * 5.0 * c[5])));
            qdd[i] = 2.0 * c[2] + s * (6.0 * c[3] + s * (12.0 * c[4] + s * 20.0 * c[5]));
        }
    }
}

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
    pub fn torque(&mut self, t: f64, q: &[f64], qd: &[f64], tau: &mut [f64]) -> Result<()> {
        let [qr, vr, ar, a] = &mut self.buf;
        self.trajectory.evaluate(t, qr, vr, ar);
        for i in 0..a.len() {
            a[i] = ar[i] + self.kd[i] * (vr[i] - qd[i]) + self.kp[i] * (qr[i] - q[i]);
        }
        self.model.torques(q, qd, a, tau)
    }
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
