//! Integrators on the state `x = [q; qd]` (`2n`): fixed-step classical Runge-Kutta ([`rk4`])
//! and adaptive Dormand-Prince 5(4) ([`dopri5`]), and the simulated motion they record
//! ([`Trajectory`]).

use super::Plant;
use crate::error::{check_finite, check_vector, Error, Result};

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

/// An initial-value problem: start at `(q0, qd0)` at time `t0`, integrate to `t1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialValue<'a> {
    /// (n) initial coordinates.
    pub q0: &'a [f64],
    /// (n) initial velocities.
    pub qd0: &'a [f64],
    /// Start time (s).
    pub t0: f64,
    /// End time (s), `>= t0`.
    pub t1: f64,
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

    /// The trajectory, done: with the count of evaluations.
    fn finish(self, mut out: Trajectory) -> Trajectory {
        out.evaluations = self.evaluations;
        out
    }

    /// Appends the sample `(t, x)` to `out`, with the torque there and the energy.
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

/// Checks the initial values and sets up both integrators: the right-hand side, the state
/// `x = [q0; qd0]` and the trajectory with its first sample (at `t0`) recorded.
fn start<'a, P, T>(
    plant: &'a mut P,
    torque: &'a mut T,
    problem: &InitialValue<'_>,
) -> Result<(Rhs<'a, P, T>, Vec<f64>, Trajectory)>
where
    P: Plant + ?Sized,
    T: FnMut(f64, &[f64], &[f64], &mut [f64]) -> Result<()>,
{
    let InitialValue { q0, qd0, t0, t1 } = *problem;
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
    let mut rhs = Rhs {
        plant,
        torque,
        n,
        tau: vec![0.0; n],
        evaluations: 0,
        stop: crate::parallel::Interrupt::new(),
    };
    let mut out = Trajectory {
        dof: n,
        ..Default::default()
    };
    rhs.record(&mut out, t0, &x)?;
    Ok((rhs, x, out))
}

/// Integrate from `t0` to `t1` with the classical fourth-order Runge-Kutta method in
/// `N = ceil((t1 - t0) / dt)` (after rounding away a ratio within 1e-9 of an integer) equal steps of `(t1 - t0) / N <= dt` (global error `O(dt^4)`),
/// recording every step.
///
/// The same as [`integrate_rk4`] with the initial-value problem spelled out.
///
/// # Errors
/// As [`integrate_rk4`].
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
    integrate_rk4(plant, torque, &InitialValue { q0, qd0, t0, t1 }, dt)
}

/// [`rk4`] on an [`InitialValue`] problem: the classical fourth-order Runge-Kutta method in
/// equal steps of at most `dt`, recording every step.
///
/// # Errors
/// [`Error::InvalidParameter`] for a step that is not positive and finite or too many steps;
/// [`Error::SizeMismatch`] / [`Error::NonFinite`] for bad initial values; the plant's and the
/// torque closure's errors; [`Error::Numerical`] when the torque or the state stops being
/// finite; [`Error::Interrupted`] on Ctrl-C.
///
/// # Example
/// A unit pendulum (`D = 1`, `V = -9.81 cos q`) released at rest keeps its energy:
/// ```
/// use denavit::lagrangian::{DualScalar, LagrangianSystem};
/// use denavit::simulation::{integrate_rk4, no_torque, InitialValue};
/// use nalgebra::DMatrix;
///
/// struct Pendulum;
/// impl LagrangianSystem for Pendulum {
///     fn dof(&self) -> usize { 1 }
///     fn mass_matrix<D: DualScalar>(&self, _q: &[D]) -> DMatrix<D> { DMatrix::from_element(1, 1, D::from(1.0)) }
///     fn potential<D: DualScalar>(&self, q: &[D]) -> D { -q[0].cos() * 9.81 }
/// }
/// let problem = InitialValue { q0: &[0.5], qd0: &[0.0], t0: 0.0, t1: 2.0 };
/// let out = integrate_rk4(&mut Pendulum, &mut no_torque, &problem, 1e-3).unwrap();
/// let e = &out.energy;
/// assert!((e[e.len() - 1] - e[0]).abs() < 1e-9);
/// ```
pub fn integrate_rk4<P, T>(
    plant: &mut P,
    torque: &mut T,
    problem: &InitialValue<'_>,
    dt: f64,
) -> Result<Trajectory>
where
    P: Plant + ?Sized,
    T: FnMut(f64, &[f64], &[f64], &mut [f64]) -> Result<()>,
{
    let InitialValue { t0, t1, .. } = *problem;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(Error::InvalidParameter {
            what: "dt".into(),
            message: format!("{dt} is not a positive step"),
        });
    }
    let (mut rhs, mut x, mut out) = start(plant, torque, problem)?;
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
    let (mut k1, mut k2, mut k3, mut k4, mut tmp) = (
        vec![0.0; m],
        vec![0.0; m],
        vec![0.0; m],
        vec![0.0; m],
        vec![0.0; m],
    );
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
    Ok(rhs.finish(out))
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
///
/// The same as [`integrate_dopri5`] with the initial-value problem spelled out.
///
/// # Errors
/// As [`integrate_dopri5`].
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
    integrate_dopri5(plant, torque, &InitialValue { q0, qd0, t0, t1 }, opts)
}

/// [`dopri5`] on an [`InitialValue`] problem.
///
/// # Errors
/// [`Error::InvalidParameter`] for bad tolerances or step bounds; [`Error::NotConverged`] when
/// the step size collapses or the steps exceed `max_steps`; bad initial values, the plant's and
/// the torque closure's errors, non-finite states and Ctrl-C as [`integrate_rk4`].
pub fn integrate_dopri5<P, T>(
    plant: &mut P,
    torque: &mut T,
    problem: &InitialValue<'_>,
    opts: &AdaptiveOptions,
) -> Result<Trajectory>
where
    P: Plant + ?Sized,
    T: FnMut(f64, &[f64], &[f64], &mut [f64]) -> Result<()>,
{
    let InitialValue { t0, t1, .. } = *problem;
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
    let (mut rhs, mut x, mut out) = start(plant, torque, problem)?;
    let m = x.len();
    if t1 == t0 {
        return Ok(rhs.finish(out));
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
            // FSAL: the last stage is the next step's first (the swapped-out k[6] is rewritten)
            k.swap(0, 6);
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
    Ok(rhs.finish(out))
}
