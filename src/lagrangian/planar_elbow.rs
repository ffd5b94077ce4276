//! The planar elbow arm in three drive arrangements (the notes, sections 7 and 8; Spong, Hutchinson
//! and Vidyasagar, *Robot Modeling and Control*, the planar elbow and five-bar linkage examples):
//! [`Drive::Direct`], [`Drive::Remote`] and [`Drive::Parallelogram`].
//!
//! The arm moves in a **vertical plane**: x horizontal, y up, gravity `g` along -y; every angle
//! is measured counter-clockwise from +x. The potential energy is zero at y = 0 (the base).
//! Link `i` has mass `m[i]`, length `l[i]`, its centre of mass on the link's line at `lc[i]`
//! from the joint it turns about (the proximal joint), and moment of inertia `I[i]` about an axis
//! through its centre of mass normal to the plane (a uniform rod: `lc = l/2`, `I = m l^2/12`).
//!
//! # Angle conventions
//!
//! ```text
//!  direct: q1 absolute, q2 relative            remote, parallelogram: q1, q2 absolute
//!
//!    tool o          . link 1's line,            tool o
//!         |        .   extended                       |
//! link 2  |  q2  .                            link 2  |  q2 (from +x, through 90 deg here)
//!         | <-- .                                     | <--.
//!         |   .                                       |     .
//!   elbow o . . . . . (q2 = angle from the      elbow o - - - - -  (parallel to +x)
//!        /             extended line to link 2)      /
//! link 1/  q1 (from +x)                      link 1 /  q1 (from +x)
//!      /                                           /
//! ====o- - - - - - -> x  (motor 1 at the     ====o- - - - - - -> x  (both motors at the base;
//!     base: motor 1; motor 2 at the elbow)       base   link 2 by chain/belt or parallelogram)
//! ```
//!
//! # Derivation
//!
//! For each link the centre-of-mass position `r_ci(q)` is written from the geometry; its
//! Jacobian `Jv_i = d r_ci / d q` and the link's angular-velocity row `Jw_i` (which `qd_j`
//! turn it) give `D = sum_i (m_i Jv_i^T Jv_i + I_i Jw_i^T Jw_i)` and
//! `V = g sum_i m_i y_ci`. Below `u(a) = (cos a, sin a)`, `s_i = sin q_i`, `c_i = cos q_i`,
//! `c_12 = cos(q1 + q2)`, `c_2-1 = cos(q2 - q1)`.
//!
//! **Direct drive** (q1 absolute, q2 relative to link 1; motor 2 sits at the elbow):
//! `r_c1 = lc1 u(q1)`, `r_c2 = l1 u(q1) + lc2 u(q1 + q2)`, link 1 turns with `qd1`, link 2 with
//! `qd1 + qd2`:
//!
//! ```text
//! d11 = m1 lc1^2 + m2 (l1^2 + lc2^2 + 2 l1 lc2 c2) + I1 + I2
//! d12 = d21 = m2 (lc2^2 + l1 lc2 c2) + I2
//! d22 = m2 lc2^2 + I2
//! V   = g (m1 lc1 s1 + m2 (l1 s1 + lc2 sin(q1 + q2)))
//! ```
//!
//! **Remote drive** (q1, q2 both absolute; the elbow turns relative to link 1 by q2 - q1 but the
//! motor that sets q2 sits at the base): `r_c1 = lc1 u(q1)`, `r_c2 = l1 u(q1) + lc2 u(q2)`,
//! link 1 turns with `qd1`, link 2 with `qd2`:
//!
//! ```text
//! d11 = m1 lc1^2 + m2 l1^2 + I1,   d12 = d21 = m2 l1 lc2 c_2-1,   d22 = m2 lc2^2 + I2
//! V   = g (m1 lc1 s1 + m2 (l1 s1 + lc2 s2))
//! ```
//!
//! Only `d12` depends on `q`, and only through `q2 - q1`, so `c_121 = c_211 = 1/2 d d11/d q2 = 0`
//! and `c_122 = c_212 = 1/2 d d22/d q1 = 0`: no Coriolis (`qd1 qd2`) term remains, only the
//! centrifugal `c_221 qd2^2` and `c_112 qd1^2`.
//!
//! **Five-bar parallelogram** (q1, q2 both absolute, both motors at the base):
//!
//! ```text
//!                  C o---------------o  A (elbow)
//!                   /    link 3     / \
//!           link 4 /               /   \  link 4 (forearm: from C through A to the tool)
//!     (rear part) /         link 1/     \
//!                /               /       o tool
//!             B o               /
//!        link 2  \  _ q2       /  _ q1
//!        (crank)  \ (from +x) /  (from +x)
//!                  ===== O ======            O: base, both motors
//! ```
//!
//! Link 1 (`O -> A`, length `l1`) turns about O by q1. Link 2, the crank (`O -> B`, length `l2`),
//! turns about O by q2. Link 3, the coupler, joins B to C and stays parallel to link 1; link 4,
//! the forearm, turns about the elbow A, stays parallel to link 2, and reaches from C (its rear
//! end, `l2` behind A) through A to the tool. Closing the loop needs `l3 = l1` (checked). The
//! forearm points away from the crank: its tool-side direction is `u(q2 + pi)`, and `lc4` is
//! measured from A toward the tool; `lc3` from B toward C. `l4` is the reach from A to the tool
//! (it enters neither D nor V). With `B = l2 u(q2)`, `A = l1 u(q1)`:
//!
//! ```text
//! r_c1 = lc1 u(q1),  r_c2 = lc2 u(q2),  r_c3 = l2 u(q2) + lc3 u(q1),  r_c4 = l1 u(q1) - lc4 u(q2)
//! links 1 and 3 turn with qd1, links 2 and 4 with qd2
//! d11 = m1 lc1^2 + m3 lc3^2 + m4 l1^2 + I1 + I3
//! d12 = d21 = (m3 l2 lc3 - m4 l1 lc4) c_2-1
//! d22 = m2 lc2^2 + m3 l2^2 + m4 lc4^2 + I2 + I4
//! V   = g (s1 (m1 lc1 + m3 lc3 + m4 l1) + s2 (m2 lc2 + m3 l2 - m4 lc4))
//! ```
//!
//! `d11`, `d22` are constant, and each `phi_k` depends on `q_k` only, so when the **decoupling
//! condition** `m3 l2 lc3 - m4 l1 lc4 = 0` holds, D is constant and diagonal, every `c_ijk`
//! vanishes and the two equations are independent: `d11 qdd1 + phi1(q1) = tau1`,
//! `d22 qdd2 + phi2(q2) = tau2`.

use super::{DualScalar, LagrangianSystem};
use crate::error::{check_finite, Error, Result};
use nalgebra::DMatrix;
use std::f64::consts::PI;

/// How the second link of the planar elbow arm is driven (see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Drive {
    /// Motor 2 at the elbow; `q2` is the angle of link 2 relative to link 1. Two links.
    Direct,
    /// Motor 2 at the base drives link 2 remotely (chain, belt); `q1`, `q2` are absolute. Two
    /// links.
    Remote,
    /// Five-bar parallelogram linkage; `q1`, `q2` are the absolute angles of the two driven
    /// links (upper arm and crank). Four links.
    Parallelogram,
}

impl Drive {
    /// All three, in the order of the notes.
    pub const ALL: [Drive; 3] = [Drive::Direct, Drive::Remote, Drive::Parallelogram];

    /// The name used in the CLI and in Python: `"direct"`, `"remote"`, `"parallelogram"`.
    pub fn name(self) -> &'static str {
        match self {
            Drive::Direct => "direct",
            Drive::Remote => "remote",
            Drive::Parallelogram => "parallelogram",
        }
    }

    /// Parse a name (case-insensitive; `"five_bar"`/`"five-bar"` also mean parallelogram).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for any other name.
    pub fn parse(s: &str) -> Result<Drive> {
        match s.to_ascii_lowercase().replace('-', "_").as_str() {
            "direct" => Ok(Drive::Direct),
            "remote" => Ok(Drive::Remote),
            "parallelogram" | "five_bar" | "fivebar" => Ok(Drive::Parallelogram),
            _ => Err(Error::InvalidParameter {
                what: "drive".into(),
                message: format!("'{s}' is not one of 'direct', 'remote', 'parallelogram'"),
            }),
        }
    }

    /// The number of links: 2, or 4 for the parallelogram.
    pub fn links(self) -> usize {
        match self {
            Drive::Parallelogram => 4,
            _ => 2,
        }
    }
}

/// A planar elbow arm in one of the three drive arrangements: a [`LagrangianSystem`] with two
/// coordinates. Parameters per link (length 2, or 4 for the parallelogram), SI units: masses
/// `m` (kg), lengths `l` (m), centre-of-mass distances `lc` (m, from the link's proximal joint),
/// inertias `inertia` (kg m^2, about the centre of mass, normal to the plane), and the gravity
/// magnitude `g` (m/s^2, along -y).
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarElbow {
    drive: Drive,
    m: Vec<f64>,
    l: Vec<f64>,
    lc: Vec<f64>,
    inertia: Vec<f64>,
    g: f64,
}

impl PlanarElbow {
    /// Build and check an arm: lengths of the parameter vectors match the drive, all finite,
    /// `m, inertia >= 0`, `l > 0`, and for the parallelogram `l[2] == l[0]` (to 1e-9 relative),
    /// which closing the loop requires.
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] when a parameter vector does not have
    /// one entry per link of the drive, [`Error::InvalidParameter`]
    /// for non-finite, negative (masses, inertias) or non-positive (lengths) values, or a
    /// parallelogram whose `l[2]` differs from `l[0]`;
    /// [`Error::NotPositiveDefinite`] when `D(q)` is singular
    /// (links without mass or inertia).
    ///
    /// # Example
    /// ```
    /// use denavit::lagrangian::{Drive, LagrangianSystem, PlanarElbow};
    /// let arm = PlanarElbow::new(Drive::Direct, &[1.0, 1.0], &[1.0, 1.0], &[0.5, 0.5], &[0.1, 0.1], 9.81).unwrap();
    /// let d = arm.try_mass_matrix(&[0.0, 0.0]).unwrap();
    /// assert!((d[(0, 1)] - d[(1, 0)]).abs() < 1e-15);
    /// assert!(PlanarElbow::new(Drive::Direct, &[1.0], &[1.0, 1.0], &[0.5, 0.5], &[0.1, 0.1], 9.81).is_err());
    /// ```
    pub fn new(
        drive: Drive,
        m: &[f64],
        l: &[f64],
        lc: &[f64],
        inertia: &[f64],
        g: f64,
    ) -> Result<Self> {
        let n = drive.links();
        for (what, v) in [("m", m), ("l", l), ("lc", lc), ("I", inertia)] {
            if v.len() != n {
                return Err(Error::SizeMismatch {
                    what: format!("{what} ({} drive)", drive.name()),
                    expected: n,
                    got: v.len(),
                });
            }
            check_finite(what, v)?;
        }
        check_finite("g", &[g])?;
        let bad = |what: &str, i: usize, msg: &str| Error::InvalidParameter {
            what: format!("{what}[{i}]"),
            message: msg.into(),
        };
        for i in 0..n {
            if m[i] < 0.0 {
                return Err(bad("m", i, "mass must be >= 0"));
            }
            if inertia[i] < 0.0 {
                return Err(bad("I", i, "moment of inertia must be >= 0"));
            }
            if l[i] <= 0.0 {
                return Err(bad("l", i, "length must be > 0"));
            }
        }
        if drive == Drive::Parallelogram && (l[2] - l[0]).abs() > 1e-9 * l[0].abs().max(l[2].abs())
        {
            return Err(Error::InvalidParameter {
                what: "l[2]".into(),
                message: format!("the coupler (link 3, {}) must be as long as link 1 ({}) to close the parallelogram", l[2], l[0]),
            });
        }
        let arm = Self {
            drive,
            m: m.to_vec(),
            l: l.to_vec(),
            lc: lc.to_vec(),
            inertia: inertia.to_vec(),
            g,
        };
        // A D(q) that is singular somewhere (all masses zero) is a modelling error worth an
        // early, clear message.
        for q in [[0.0, 0.0], [0.0, PI / 2.0], [0.3, -1.1]] {
            if arm.mass_matrix::<f64>(&q).cholesky().is_none() {
                return Err(Error::NotPositiveDefinite {
                    what: "D(q) of the planar elbow".into(),
                    detail: format!("at q = {q:?}; give each driven link mass or inertia"),
                });
            }
        }
        Ok(arm)
    }

    /// The documented default arm for a drive (the one `denavit drives` compares):
    ///
    /// * direct and remote: upper arm `m = 2 kg, l = 1 m`, forearm `m = 1 kg, l = 1 m`, uniform
    ///   rods (`lc = l/2`, `I = m l^2/12`).
    /// * parallelogram: the same upper arm (link 1); a crank (link 2) `0.5 kg, 0.5 m` uniform;
    ///   a coupler (link 3) `1 kg, 1 m` uniform; a forearm (link 4) of `1 kg`, a uniform rod
    ///   1.5 m long from the coupler joint C through the elbow to the tool, so `l4 = 1 m` of reach,
    ///   `lc4 = 0.25 m` (its middle, measured from the elbow toward the tool) and
    ///   `I4 = 1 * 1.5^2/12 = 0.1875 kg m^2`. These satisfy the decoupling condition:
    ///   `m3 l2 lc3 = 1 * 0.5 * 0.5 = 0.25 = m4 l1 lc4 = 1 * 1 * 0.25`.
    ///
    /// Gravity 9.81 m/s^2.
    pub fn default_arm(drive: Drive) -> Self {
        let rod = |m: f64, l: f64| m * l * l / 12.0;
        let (m, l, lc, i): (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) = match drive {
            Drive::Direct | Drive::Remote => (
                vec![2.0, 1.0],
                vec![1.0, 1.0],
                vec![0.5, 0.5],
                vec![rod(2.0, 1.0), rod(1.0, 1.0)],
            ),
            Drive::Parallelogram => (
                vec![2.0, 0.5, 1.0, 1.0],
                vec![1.0, 0.5, 1.0, 1.0],
                vec![0.5, 0.25, 0.5, 0.25],
                vec![rod(2.0, 1.0), rod(0.5, 0.5), rod(1.0, 1.0), rod(1.0, 1.5)],
            ),
        };
        Self {
            drive,
            m,
            l,
            lc,
            inertia: i,
            g: 9.81,
        }
    }

    /// The drive arrangement.
    pub fn drive(&self) -> Drive {
        self.drive
    }
    /// Link masses (kg).
    pub fn masses(&self) -> &[f64] {
        &self.m
    }
    /// Link lengths (m).
    pub fn lengths(&self) -> &[f64] {
        &self.l
    }
    /// Centre-of-mass distances from each link's proximal joint (m).
    pub fn com_distances(&self) -> &[f64] {
        &self.lc
    }
    /// Moments of inertia about each centre of mass, normal to the plane (kg m^2).
    pub fn inertias(&self) -> &[f64] {
        &self.inertia
    }
    /// Gravity magnitude (m/s^2, acting along -y).
    pub fn gravity(&self) -> f64 {
        self.g
    }

    /// For the parallelogram, the decoupling condition's value `m3 l2 lc3 - m4 l1 lc4` (kg m^2;
    /// zero means fully decoupled): `d12 = value * cos(q2 - q1)`. `None` for the other drives.
    pub fn decoupling_condition(&self) -> Option<f64> {
        match self.drive {
            Drive::Parallelogram => {
                Some(self.m[2] * self.l[1] * self.lc[2] - self.m[3] * self.l[0] * self.lc[3])
            }
            _ => None,
        }
    }

    /// For the parallelogram, single parameter changes that would each make the decoupling
    /// condition hold, as `(name, value)`: `lc4 = m3 l2 lc3 / (m4 l1)`,
    /// `m4 = m3 l2 lc3 / (l1 lc4)`, `lc3 = m4 l1 lc4 / (m3 l2)`, `m3 = m4 l1 lc4 / (l2 lc3)`
    /// (those whose divisor is non-zero and whose value is physical: masses >= 0). Empty for the
    /// other drives.
    pub fn balancing_parameters(&self) -> Vec<(String, f64)> {
        if self.drive != Drive::Parallelogram {
            return Vec::new();
        }
        let (m, l, lc) = (&self.m, &self.l, &self.lc);
        let a = m[2] * l[1] * lc[2];
        let b = m[3] * l[0] * lc[3];
        let mut out = Vec::new();
        let mut push = |name: &str, num: f64, den: f64, mass: bool| {
            if den != 0.0 {
                let v = num / den;
                if v.is_finite() && (!mass || v >= 0.0) {
                    out.push((name.to_string(), v));
                }
            }
        };
        push("lc4", a, m[3] * l[0], false);
        push("m4", a, l[0] * lc[3], true);
        push("lc3", b, m[2] * l[1], false);
        push("m3", b, l[1] * lc[2], true);
        out
    }

    /// The joint coordinates of this drive for given absolute link angles: `theta[0]` of the
    /// upper arm (link 1) and `theta[1]` of the forearm's tool-side direction (link 2 for the
    /// two-link drives, link 4 for the parallelogram), with their first and second time
    /// derivatives. Direct: `q = (theta1, theta2 - theta1)`; remote: `q = theta`;
    /// parallelogram: `q = (theta1, theta2 - pi)` (the crank points away from the tool).
    pub fn joint_from_link_angles(&self, theta: [f64; 6]) -> [f64; 6] {
        let [t1, t2, w1, w2, a1, a2] = theta;
        match self.drive {
            Drive::Direct => [t1, t2 - t1, w1, w2 - w1, a1, a2 - a1],
            Drive::Remote => [t1, t2, w1, w2, a1, a2],
            Drive::Parallelogram => [t1, t2 - PI, w1, w2, a1, a2],
        }
    }

    /// The positions of the elbow and the tool for joint coordinates `q` (m, in the plane).
    pub fn elbow_and_tool(&self, q: &[f64; 2]) -> ([f64; 2], [f64; 2]) {
        let (t1, t2) = match self.drive {
            Drive::Direct => (q[0], q[0] + q[1]),
            Drive::Remote => (q[0], q[1]),
            Drive::Parallelogram => (q[0], q[1] + PI),
        };
        let reach = if self.drive == Drive::Parallelogram {
            self.l[3]
        } else {
            self.l[1]
        };
        let elbow = [self.l[0] * t1.cos(), self.l[0] * t1.sin()];
        (
            elbow,
            [elbow[0] + reach * t2.cos(), elbow[1] + reach * t2.sin()],
        )
    }
}

impl LagrangianSystem for PlanarElbow {
    fn dof(&self) -> usize {
        2
    }

    fn mass_matrix<D: DualScalar>(&self, q: &[D]) -> DMatrix<D> {
        let (m, l, lc, i) = (&self.m, &self.l, &self.lc, &self.inertia);
        let (d11, d12, d22) = match self.drive {
            Drive::Direct => {
                let c2 = q[1].cos();
                let d11 = c2 * (2.0 * m[1] * l[0] * lc[1])
                    + (m[0] * lc[0] * lc[0] + m[1] * (l[0] * l[0] + lc[1] * lc[1]) + i[0] + i[1]);
                let d12 = c2 * (m[1] * l[0] * lc[1]) + (m[1] * lc[1] * lc[1] + i[1]);
                (d11, d12, D::from(m[1] * lc[1] * lc[1] + i[1]))
            }
            Drive::Remote => {
                let c21 = (q[1] - q[0]).cos();
                (
                    D::from(m[0] * lc[0] * lc[0] + m[1] * l[0] * l[0] + i[0]),
                    c21 * (m[1] * l[0] * lc[1]),
                    D::from(m[1] * lc[1] * lc[1] + i[1]),
                )
            }
            Drive::Parallelogram => {
                let c21 = (q[1] - q[0]).cos();
                (
                    D::from(
                        m[0] * lc[0] * lc[0]
                            + m[2] * lc[2] * lc[2]
                            + m[3] * l[0] * l[0]
                            + i[0]
                            + i[2],
                    ),
                    c21 * (m[2] * l[1] * lc[2] - m[3] * l[0] * lc[3]),
                    D::from(
                        m[1] * lc[1] * lc[1]
                            + m[2] * l[1] * l[1]
                            + m[3] * lc[3] * lc[3]
                            + i[1]
                            + i[3],
                    ),
                )
            }
        };
        DMatrix::from_row_slice(2, 2, &[d11, d12, d12, d22])
    }

    fn potential<D: DualScalar>(&self, q: &[D]) -> D {
        let (m, l, lc, g) = (&self.m, &self.l, &self.lc, self.g);
        let (s1, s2) = (q[0].sin(), q[1].sin());
        match self.drive {
            Drive::Direct => {
                (s1 * (m[0] * lc[0] + m[1] * l[0]) + (q[0] + q[1]).sin() * (m[1] * lc[1])) * g
            }
            Drive::Remote => (s1 * (m[0] * lc[0] + m[1] * l[0]) + s2 * (m[1] * lc[1])) * g,
            Drive::Parallelogram => {
                (s1 * (m[0] * lc[0] + m[2] * lc[2] + m[3] * l[0])
                    + s2 * (m[1] * lc[1] + m[2] * l[1] - m[3] * lc[3]))
                    * g
            }
        }
    }
}

/// The torques one drive arrangement needs for a motion of the two links (see
/// [`compare_drives`]).
#[derive(Debug, Clone, PartialEq)]
pub struct DriveTorques {
    /// The arrangement.
    pub drive: Drive,
    /// Sample times (s), uniform.
    pub t: Vec<f64>,
    /// The arrangement's joint coordinates at the samples (rad).
    pub q: Vec<[f64; 2]>,
    /// Motor torques at the samples (N m): motor 1 drives `q1`, motor 2 drives `q2`.
    pub tau: Vec<[f64; 2]>,
    /// Peak `max |tau_k|` per motor (N m).
    pub peak: [f64; 2],
    /// Root mean square `sqrt(1/T int tau_k^2 dt)` per motor (N m; trapezoidal rule).
    pub rms: [f64; 2],
    /// Peak interaction torque per motor (N m): the part of `tau_k` caused by the other joint,
    /// `tau_k - d_kk qdd_k - c_kkk qd_k^2 - phi_k` (inertial coupling `d_kj qdd_j`, Coriolis and
    /// centrifugal terms of the other joint, and `phi_k`'s dependence on it is kept in
    /// `phi_k`). Zero for a decoupled arm.
    pub interaction_peak: [f64; 2],
}

/// The default motion of [`compare_drives`] (and of `denavit drives`): a rest-to-rest quintic
/// in 1 s of the absolute link angles, upper arm from -45 deg to +90 deg and forearm from
/// -90 deg (hanging) to 0 deg (horizontal).
///
/// # Errors
/// None in practice (the quintic's fixed ends are valid); the `Result` is
/// [`crate::simulation::JointTrajectory::quintic`]'s.
pub fn default_motion() -> Result<crate::simulation::JointTrajectory> {
    crate::simulation::JointTrajectory::quintic(&[-PI / 4.0, -PI / 2.0], &[PI / 2.0, 0.0], 0.0, 1.0)
}

/// The torques each arm needs to move its two links along the same `motion` of their absolute
/// link angles (upper arm, forearm tool-side direction; see
/// [`PlanarElbow::joint_from_link_angles`]), sampled at `samples` uniform times over the
/// motion's interval, with the peak and RMS torque of each motor.
///
/// # Errors
/// [`Error::SizeMismatch`] for a motion that is not of two angles, [`Error::InvalidParameter`] for
/// a number of samples outside `2..=` its bound, and an arm's errors for its dynamics.
pub fn compare_drives(
    arms: &[PlanarElbow],
    motion: &crate::simulation::JointTrajectory,
    samples: usize,
) -> Result<Vec<DriveTorques>> {
    if motion.dof() != 2 {
        return Err(Error::SizeMismatch {
            what: "motion joints (two link angles)".into(),
            expected: 2,
            got: motion.dof(),
        });
    }
    if !(2..=super::coupling::MAX_SAMPLES).contains(&samples) {
        return Err(Error::InvalidParameter {
            what: "samples".into(),
            message: format!(
                "{samples} is not in 2..={} (time samples of the motion)",
                super::coupling::MAX_SAMPLES
            ),
        });
    }
    let (t0, t1) = motion.interval();
    let times: Vec<f64> = (0..samples)
        .map(|s| t0 + (t1 - t0) * s as f64 / (samples - 1) as f64)
        .collect();
    arms.iter()
        .map(|arm| {
            let mut q_out = Vec::with_capacity(samples);
            let mut tau_out = Vec::with_capacity(samples);
            let mut interaction = [0.0f64; 2];
            let (mut th, mut thd, mut thdd) = ([0.0; 2], [0.0; 2], [0.0; 2]);
            for &t in &times {
                motion.evaluate(t, &mut th, &mut thd, &mut thdd);
                let j =
                    arm.joint_from_link_angles([th[0], th[1], thd[0], thd[1], thdd[0], thdd[1]]);
                let tau = arm.inverse_dynamics(&j[0..2], &j[2..4], &j[4..6])?;
                let d = arm.try_mass_matrix(&j[0..2])?;
                let c = arm.christoffel(&j[0..2])?;
                let g = arm.gravity_torques(&j[0..2])?;
                for k in 0..2 {
                    let own = d[(k, k)] * j[4 + k] + c.get(k, k, k) * j[2 + k] * j[2 + k] + g[k];
                    interaction[k] = interaction[k].max((tau[k] - own).abs());
                }
                q_out.push([j[0], j[1]]);
                tau_out.push([tau[0], tau[1]]);
            }
            let mut peak = [0.0f64; 2];
            let mut rms = [0.0f64; 2];
            for k in 0..2 {
                peak[k] = tau_out.iter().map(|x| x[k].abs()).fold(0.0, f64::max);
                let h = (t1 - t0) / (samples - 1) as f64;
                let integral: f64 = tau_out
                    .windows(2)
                    .map(|w| 0.5 * h * (w[0][k].powi(2) + w[1][k].powi(2)))
                    .sum();
                rms[k] = (integral / (t1 - t0)).sqrt();
            }
            Ok(DriveTorques {
                drive: arm.drive(),
                t: times.clone(),
                q: q_out,
                tau: tau_out,
                peak,
                rms,
                interaction_peak: interaction,
            })
        })
        .collect()
}
