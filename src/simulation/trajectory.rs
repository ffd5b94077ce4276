//! Joint-space polynomial trajectories (cubic and quintic, rest-to-rest or with given end
//! velocities and accelerations).

use crate::error::{check_finite, check_vector, Error, Result};

/// Positions, velocities and accelerations at one end of a [`JointTrajectory`] (each of
/// length n).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundaryState<'a> {
    /// (n) positions.
    pub q: &'a [f64],
    /// (n) velocities.
    pub v: &'a [f64],
    /// (n) accelerations.
    pub a: &'a [f64],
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
    ///
    /// # Errors
    /// As [`JointTrajectory::cubic_with_velocities`].
    ///
    /// # Example
    /// ```
    /// use denavit::simulation::JointTrajectory;
    /// let tr = JointTrajectory::cubic(&[0.0], &[1.0], 0.0, 2.0).unwrap();
    /// let (mut q, mut qd, mut qdd) = ([0.0], [0.0], [0.0]);
    /// tr.evaluate(1.0, &mut q, &mut qd, &mut qdd);
    /// assert!((q[0] - 0.5).abs() < 1e-12); // half way at half time
    /// assert!(JointTrajectory::cubic(&[0.0], &[1.0], 1.0, 1.0).is_err()); // no time to move
    /// ```
    pub fn cubic(q0: &[f64], q1: &[f64], t0: f64, tf: f64) -> Result<Self> {
        let z = vec![0.0; q0.len()];
        Self::cubic_with_velocities(q0, q1, &z, &z, t0, tf)
    }

    /// The cubic with end velocities `v0`, `v1`: with `T = tf - t0`, `h = q1 - q0`,
    /// `q = q0 + v0 s + (3h - (2 v0 + v1) T) s^2 / T^2 + (-2h + (v0 + v1) T) s^3 / T^3`.
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] when `q1`, `v0` or `v1` does not have as many entries as `q0`,
    /// [`Error::NonFinite`] for a non-finite value, [`Error::InvalidParameter`] unless `tf > t0`.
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
    ///
    /// # Errors
    /// As [`JointTrajectory::quintic_between`].
    pub fn quintic(q0: &[f64], q1: &[f64], t0: f64, tf: f64) -> Result<Self> {
        let z = vec![0.0; q0.len()];
        let rest = |q| BoundaryState { q, v: &z, a: &z };
        Self::quintic_between(&rest(q0), &rest(q1), t0, tf)
    }

    /// The quintic with end velocities `v0`, `v1` and accelerations `a0`, `a1` (the unique
    /// degree-5 polynomial meeting the six conditions); [`JointTrajectory::quintic_between`]
    /// with the ends spelled out.
    ///
    /// # Errors
    /// As [`JointTrajectory::quintic_between`].
    #[allow(clippy::too_many_arguments)] // public signature kept; a wrapper of quintic_between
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
        Self::quintic_between(
            &BoundaryState {
                q: q0,
                v: v0,
                a: a0,
            },
            &BoundaryState {
                q: q1,
                v: v1,
                a: a1,
            },
            t0,
            tf,
        )
    }

    /// The quintic from `start` at `t0` to `end` at `tf` (positions, velocities and
    /// accelerations at both ends: the unique degree-5 polynomial meeting the six conditions).
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] when the six vectors differ in length, [`Error::NonFinite`] for
    /// non-finite entries, [`Error::InvalidParameter`] unless `t0 < tf`.
    ///
    /// # Example
    /// ```
    /// use denavit::simulation::{BoundaryState, JointTrajectory};
    /// let start = BoundaryState { q: &[0.0], v: &[1.0], a: &[0.0] };
    /// let end = BoundaryState { q: &[2.0], v: &[0.0], a: &[0.0] };
    /// let tr = JointTrajectory::quintic_between(&start, &end, 0.0, 2.0).unwrap();
    /// let (mut q, mut qd, mut qdd) = ([0.0], [0.0], [0.0]);
    /// tr.evaluate(0.0, &mut q, &mut qd, &mut qdd);
    /// assert!((qd[0] - 1.0).abs() < 1e-12);
    /// tr.evaluate(2.0, &mut q, &mut qd, &mut qdd);
    /// assert!((q[0] - 2.0).abs() < 1e-12 && qd[0].abs() < 1e-12);
    /// ```
    pub fn quintic_between(
        start: &BoundaryState<'_>,
        end: &BoundaryState<'_>,
        t0: f64,
        tf: f64,
    ) -> Result<Self> {
        let (q0, v0, a0) = (start.q, start.v, start.a);
        let (q1, v1, a1) = (end.q, end.v, end.a);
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
