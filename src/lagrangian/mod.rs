//! Mechanical systems given by their inertia matrix `D(q)` and potential energy `V(q)`, and the
//! equations of motion that follow from them (the notes, section 10):
//!
//! ```text
//! sum_j d_kj(q) qdd_j + sum_ij c_ijk(q) qd_i qd_j + phi_k(q) = tau_k,      k = 1..n
//! c_ijk = 1/2 (d d_kj/d q_i + d d_ki/d q_j - d d_ij/d q_k)   (Christoffel symbols, first kind)
//! phi_k = d V/d q_k,      C_kj = sum_i c_ijk qd_i,      D(q) qdd + C(q, qd) qd + g(q) = tau
//! ```
//!
//! A system is written **once**, generic over the scalar type ([`DualScalar`]): evaluated with
//! `f64` it gives `D(q)` and `V(q)`; evaluated with forward-mode dual numbers
//! ([`num_dual::Dual64`], [`num_dual::HyperDual64`]) it gives their partial derivatives exactly
//! (to rounding), so `c_ijk` and `phi_k` need no finite differences.
//!
//! What lives here: the [`LagrangianSystem`] trait and its derived quantities; the planar elbow
//! drive arrangements ([`planar_elbow`]); the coupling analysis ([`coupling`]).
//! What does not: rigid-body trees (`Model`) and their recursive algorithms (`crate::algorithm`;
//! the Coriolis and Christoffel terms of a `Model` are in `crate::algorithm::coriolis`);
//! simulation, joint trajectories and the computed-torque controller ([`crate::simulation`],
//! also reachable as `lagrangian::simulate`).
//!
//! Index order everywhere: `christoffel.get(i, j, k) = c_ijk` (0-based), the notes' order, the
//! same as `Robot.christoffel` (`c[i, j, k]`). `C(q, qd)` built from these is the
//! Christoffel-consistent one: `Ddot - 2 C` is skew-symmetric.
//!
//! # Example
//! A pendulum of mass `m` on a massless rod of length `l` (angle from the downward vertical):
//! `D = m l^2`, `V = -m g l cos q`.
//! ```
//! use denavit::lagrangian::{DualScalar, LagrangianSystem};
//! use nalgebra::DMatrix;
//!
//! struct Pendulum { m: f64, l: f64, g: f64 }
//! impl LagrangianSystem for Pendulum {
//!     fn dof(&self) -> usize { 1 }
//!     fn mass_matrix<D: DualScalar>(&self, _q: &[D]) -> DMatrix<D> {
//!         DMatrix::from_element(1, 1, D::from(self.m * self.l * self.l))
//!     }
//!     fn potential<D: DualScalar>(&self, q: &[D]) -> D {
//!         -q[0].cos() * (self.m * self.g * self.l)
//!     }
//! }
//! let p = Pendulum { m: 2.0, l: 0.5, g: 9.81 };
//! let g = p.gravity_torques(&[0.3]).unwrap();
//! assert!((g[0] - 2.0 * 9.81 * 0.5 * 0.3f64.sin()).abs() < 1e-12);
//! let qdd = p.forward_dynamics(&[0.3], &[0.0], &[0.0]).unwrap();
//! assert!((qdd[0] + 9.81 / 0.5 * 0.3f64.sin()).abs() < 1e-12);
//! ```

pub mod coupling;
pub mod planar_elbow;

/// Simulation moved to the top-level [`crate::simulation`] (it drives rigid-body `Model`s too);
/// `denavit::lagrangian::simulate::...` paths keep working.
pub use crate::simulation as simulate;

use crate::error::{check_vector, Error, Result};
use nalgebra::{DMatrix, DVector};
use num_dual::{Dual64, DualNum, HyperDual64};

pub use coupling::{Coupling, CouplingOptions};
pub use planar_elbow::{Drive, PlanarElbow};

/// The scalar a [`LagrangianSystem`] is written for: `f64` or a forward-mode dual number of
/// `f64` (anything implementing [`num_dual::DualNum`] with `f64` parts). Use its arithmetic
/// (`+ - * /` with `Self` and with `f64`), `sin`, `cos`, `sqrt`, ... and `D::from(x)` for
/// constants.
pub trait DualScalar: DualNum<Primitive = f64> + Copy + Send + Sync {}
impl<T: DualNum<Primitive = f64> + Copy + Send + Sync> DualScalar for T {}

/// Christoffel symbols of the first kind, `c_ijk` for `i, j, k` in `0..n`, stored flat with
/// `k` fastest: `data[(i * n + j) * n + k]` (so a row-major `(n, n, n)` array `c[i, j, k]`).
#[derive(Debug, Clone, PartialEq)]
pub struct Christoffel {
    n: usize,
    data: Vec<f64>,
}

impl Christoffel {
    /// All-zero symbols for `n` coordinates.
    pub fn zeros(n: usize) -> Self {
        Self {
            n,
            data: vec![0.0; n * n * n],
        }
    }
    /// The number of coordinates `n`.
    pub fn dof(&self) -> usize {
        self.n
    }
    /// `c_ijk` (0-based).
    pub fn get(&self, i: usize, j: usize, k: usize) -> f64 {
        self.data[(i * self.n + j) * self.n + k]
    }
    /// Set `c_ijk`.
    pub fn set(&mut self, i: usize, j: usize, k: usize, v: f64) {
        let n = self.n;
        self.data[(i * n + j) * n + k] = v;
    }
    /// The flat row-major data (`(n, n, n)`, index `[i][j][k]`).
    pub fn as_slice(&self) -> &[f64] {
        &self.data
    }
    /// Build from the partial derivatives of `D`: `dd[i] = d D / d q_i` (each `n x n`).
    pub fn from_mass_matrix_derivatives(dd: &[DMatrix<f64>]) -> Self {
        let n = dd.len();
        let mut c = Self::zeros(n);
        for i in 0..n {
            for j in 0..n {
                for k in 0..n {
                    c.set(
                        i,
                        j,
                        k,
                        0.5 * (dd[i][(k, j)] + dd[j][(k, i)] - dd[k][(i, j)]),
                    );
                }
            }
        }
        c
    }
    /// `C(q, qd)` with `C_kj = sum_i c_ijk qd_i` (`n x n`).
    pub fn coriolis_matrix(&self, qd: &[f64]) -> DMatrix<f64> {
        let n = self.n;
        DMatrix::from_fn(n, n, |k, j| (0..n).map(|i| self.get(i, j, k) * qd[i]).sum())
    }
}

/// A system given by its inertia matrix `D(q)` (symmetric positive definite, `n x n`) and its
/// potential energy `V(q)`, both written once for any [`DualScalar`].
///
/// Implement [`dof`](Self::dof), [`mass_matrix`](Self::mass_matrix) and
/// [`potential`](Self::potential); every other method is derived, with exact derivatives from
/// dual numbers. The derived methods check their inputs (sizes, finiteness) and return
/// [`Error::SizeMismatch`], [`Error::NonFinite`] or, for a `D` that cannot be factored,
/// [`Error::NotPositiveDefinite`]. Each call allocates its `n x n` results; for the small `n`
/// these systems have that costs less than the `n + 1` evaluations of `D` that derivatives need.
pub trait LagrangianSystem {
    /// The number of generalized coordinates `n`.
    fn dof(&self) -> usize;

    /// The inertia matrix `D(q)` (`n x n`, symmetric), evaluated at `q` (length `n`) in any
    /// scalar. The kinetic energy is `K = 1/2 qd^T D(q) qd`.
    fn mass_matrix<D: DualScalar>(&self, q: &[D]) -> DMatrix<D>;

    /// The potential energy `V(q)` (J) in any scalar.
    fn potential<D: DualScalar>(&self, q: &[D]) -> D;

    /// `D(q)` in `f64`, with `q` checked.
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] / [`Error::NonFinite`] for inputs of the wrong length or with NaN or
    /// infinite entries; [`Error::Numerical`] when the system evaluates to a non-finite value there.
    fn try_mass_matrix(&self, q: &[f64]) -> Result<DMatrix<f64>> {
        check_vector("q", q, self.dof())?;
        let d = self.mass_matrix(q);
        check_matrix(self, "D(q)", &d)?;
        Ok(d)
    }

    /// The partial derivatives `d D / d q_i` for `i = 0..n`, exact (one dual-number evaluation
    /// of `D` per coordinate).
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] / [`Error::NonFinite`] for inputs of the wrong length or with NaN or
    /// infinite entries; [`Error::Numerical`] when the system evaluates to a non-finite value there.
    fn mass_matrix_derivatives(&self, q: &[f64]) -> Result<Vec<DMatrix<f64>>> {
        let n = self.dof();
        check_vector("q", q, n)?;
        let mut qd: Vec<Dual64> = q.iter().map(|&x| Dual64::from_re(x)).collect();
        let mut out = Vec::with_capacity(n);
        for i in 0..n {
            qd[i].eps = 1.0;
            let d = self.mass_matrix(&qd);
            qd[i].eps = 0.0;
            check_matrix(self, "D(q)", &d.map(|x| x.re))?;
            out.push(d.map(|x| x.eps));
        }
        Ok(out)
    }

    /// The Christoffel symbols `c_ijk(q)` (first kind, the notes' index order).
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] / [`Error::NonFinite`] for inputs of the wrong length or with NaN or
    /// infinite entries; [`Error::Numerical`] when the system evaluates to a non-finite value there.
    fn christoffel(&self, q: &[f64]) -> Result<Christoffel> {
        Ok(Christoffel::from_mass_matrix_derivatives(
            &self.mass_matrix_derivatives(q)?,
        ))
    }

    /// `C(q, qd)`: `C_kj = sum_i c_ijk(q) qd_i`, so that `C qd` holds the Coriolis and
    /// centrifugal torques and `Ddot - 2 C` is skew-symmetric.
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] / [`Error::NonFinite`] for inputs of the wrong length or with NaN or
    /// infinite entries; [`Error::Numerical`] when the system evaluates to a non-finite value there.
    fn coriolis_matrix(&self, q: &[f64], qd: &[f64]) -> Result<DMatrix<f64>> {
        check_vector("qd", qd, self.dof())?;
        Ok(self.christoffel(q)?.coriolis_matrix(qd))
    }

    /// `g(q)`: `g_k = phi_k = d V / d q_k` (exact, one dual evaluation of `V` per coordinate).
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] / [`Error::NonFinite`] for inputs of the wrong length or with NaN or
    /// infinite entries; [`Error::Numerical`] when the system evaluates to a non-finite value there.
    fn gravity_torques(&self, q: &[f64]) -> Result<DVector<f64>> {
        let n = self.dof();
        check_vector("q", q, n)?;
        let mut qd: Vec<Dual64> = q.iter().map(|&x| Dual64::from_re(x)).collect();
        let mut g = DVector::zeros(n);
        for k in 0..n {
            qd[k].eps = 1.0;
            g[k] = self.potential(&qd).eps;
            qd[k].eps = 0.0;
        }
        check_finite_out("g(q)", g.as_slice())?;
        Ok(g)
    }

    /// The Hessian of the potential, `d phi_k / d q_j = d^2 V / d q_j d q_k` (`n x n`, exact with
    /// hyper-dual numbers): its off-diagonal entries say whether gravity couples the joints.
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] / [`Error::NonFinite`] for inputs of the wrong length or with NaN or
    /// infinite entries; [`Error::Numerical`] when the system evaluates to a non-finite value there.
    fn potential_hessian(&self, q: &[f64]) -> Result<DMatrix<f64>> {
        let n = self.dof();
        check_vector("q", q, n)?;
        let mut h = DMatrix::zeros(n, n);
        for j in 0..n {
            for k in j..n {
                let x: Vec<HyperDual64> = q
                    .iter()
                    .enumerate()
                    .map(|(i, &v)| {
                        HyperDual64::new(
                            v,
                            f64::from(u8::from(i == j)),
                            f64::from(u8::from(i == k)),
                            0.0,
                        )
                    })
                    .collect();
                let v = self.potential(&x).eps1eps2;
                h[(j, k)] = v;
                h[(k, j)] = v;
            }
        }
        check_finite_out("d^2 V / dq^2", h.as_slice())?;
        Ok(h)
    }

    /// Inverse dynamics `tau = D(q) qdd + C(q, qd) qd + g(q)`.
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] / [`Error::NonFinite`] for inputs of the wrong length or with NaN or
    /// infinite entries; [`Error::Numerical`] when the system evaluates to a non-finite value there.
    ///
    /// # Example
    /// The remote-drive elbow arm: inverse then forward dynamics give the acceleration back.
    /// ```
    /// use denavit::lagrangian::{Drive, LagrangianSystem, PlanarElbow};
    /// let arm = PlanarElbow::default_arm(Drive::Remote);
    /// let (q, qd, qdd) = ([0.3, -0.2], [0.5, 1.0], [0.1, -0.4]);
    /// let tau = arm.inverse_dynamics(&q, &qd, &qdd).unwrap();
    /// let back = arm.forward_dynamics(&q, &qd, tau.as_slice()).unwrap();
    /// assert!((back[0] - qdd[0]).abs() < 1e-12 && (back[1] - qdd[1]).abs() < 1e-12);
    /// ```
    fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Result<DVector<f64>> {
        let n = self.dof();
        check_vector("qd", qd, n)?;
        check_vector("qdd", qdd, n)?;
        let d = self.try_mass_matrix(q)?;
        let c = self.coriolis_matrix(q, qd)?;
        let g = self.gravity_torques(q)?;
        let qd = DVector::from_column_slice(qd);
        let qdd = DVector::from_column_slice(qdd);
        Ok(d * qdd + c * qd + g)
    }

    /// Forward dynamics `qdd = D(q)^-1 (tau - C(q, qd) qd - g(q))` (Cholesky solve).
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] / [`Error::NonFinite`] for inputs of the wrong length or with NaN or
    /// infinite entries; [`Error::Numerical`] when the system evaluates to a non-finite value there;
    /// [`Error::NotPositiveDefinite`] when `D(q)` is not positive definite.
    fn forward_dynamics(&self, q: &[f64], qd: &[f64], tau: &[f64]) -> Result<DVector<f64>> {
        let n = self.dof();
        check_vector("qd", qd, n)?;
        check_vector("tau", tau, n)?;
        let d = self.try_mass_matrix(q)?;
        let c = self.coriolis_matrix(q, qd)?;
        let g = self.gravity_torques(q)?;
        let rhs = DVector::from_column_slice(tau) - c * DVector::from_column_slice(qd) - g;
        let chol = d.cholesky().ok_or_else(|| Error::NotPositiveDefinite {
            what: "D(q)".into(),
            detail: format!("at q = {q:?}"),
        })?;
        Ok(chol.solve(&rhs))
    }

    /// Kinetic energy `K = 1/2 qd^T D(q) qd` (J).
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] / [`Error::NonFinite`] for inputs of the wrong length or with NaN or
    /// infinite entries; [`Error::Numerical`] when the system evaluates to a non-finite value there.
    fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> Result<f64> {
        check_vector("qd", qd, self.dof())?;
        let d = self.try_mass_matrix(q)?;
        let v = DVector::from_column_slice(qd);
        Ok(0.5 * v.dot(&(d * &v)))
    }

    /// Potential energy `V(q)` (J), with `q` checked.
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] / [`Error::NonFinite`] for inputs of the wrong length or with NaN or
    /// infinite entries; [`Error::Numerical`] when the system evaluates to a non-finite value there.
    fn potential_energy(&self, q: &[f64]) -> Result<f64> {
        check_vector("q", q, self.dof())?;
        let v = self.potential(q);
        check_finite_out("V(q)", &[v])?;
        Ok(v)
    }
}

fn check_matrix<S: LagrangianSystem + ?Sized>(sys: &S, what: &str, d: &DMatrix<f64>) -> Result<()> {
    let n = sys.dof();
    if d.nrows() != n || d.ncols() != n {
        return Err(Error::SizeMismatch {
            what: format!("{what} rows*cols"),
            expected: n * n,
            got: d.nrows() * d.ncols(),
        });
    }
    check_finite_out(what, d.as_slice())
}

fn check_finite_out(what: &str, x: &[f64]) -> Result<()> {
    match x.iter().find(|v| !v.is_finite()) {
        Some(v) => Err(Error::Numerical {
            what: what.into(),
            message: format!("non-finite value {v}"),
        }),
        None => Ok(()),
    }
}
