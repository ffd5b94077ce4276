//! Coupling analysis: which terms of the equations of motion
//! `sum_j d_kj qdd_j + sum_ij c_ijk qd_i qd_j + phi_k = tau_k` tie the joints together.
//!
//! A property "holds identically" when it holds at every one of a set of sampled configurations
//! (seeded pseudo-random points, uniform in `range` for every coordinate) to a stated relative
//! tolerance `tol`:
//!
//! * a Christoffel symbol `c_ijk`, an off-diagonal `d_kj`, a derivative `d d_kj / d q_i`
//!   (`= c_ijk + c_ikj`) counts as zero when `max over samples |x| <= tol * max over samples
//!   max_ij |d_ij|` (so the tolerance is relative to the size of the inertia matrix);
//! * gravity couples equation `k` to joint `j != k` when `max |d phi_k / d q_j|` exceeds
//!   `tol * max over samples max(|phi|, |d phi / d q|)`.
//!
//! Sampling can only prove a term present; "absent" means "below tolerance at every sample",
//! which for the analytic D and V of these systems (trigonometric polynomials) at 32 random
//! points is, with probability one, "identically zero". Terms: a **Coriolis** term of equation
//! `k` is one with `i != j` (`qd_i qd_j`), a **centrifugal** term one with `i = j` (`qd_i^2`).
//!
//! What lives here: the analysis given sampled `D`, `c_ijk`, `phi` and `d phi / d q`
//! ([`analyze_samples`]), its driver for any [`LagrangianSystem`] ([`analyze`]) and for a
//! rigid-body [`Model`] ([`analyze_model`]). A Python system samples its own terms and calls
//! [`analyze_samples`].

use super::{Christoffel, LagrangianSystem, PlanarElbow};
use crate::error::{Error, Result};
use crate::{algorithm, Data, Model};
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;
use std::fmt;

/// Options of the coupling analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct CouplingOptions {
    /// Number of sampled configurations (default 32).
    pub samples: usize,
    /// Relative tolerance below which a term counts as zero (default 1e-9).
    pub tol: f64,
    /// Seed of the sampler (default 0): the same seed gives the same points.
    pub seed: u64,
    /// Interval each coordinate is drawn from (default `[-pi, pi]`).
    pub range: (f64, f64),
}

impl Default for CouplingOptions {
    fn default() -> Self {
        Self {
            samples: 32,
            tol: 1e-9,
            seed: 0,
            range: (-PI, PI),
        }
    }
}

/// Most sampled configurations one analysis takes (32 is the default; every sample is kept in
/// memory, so an absurd count must be refused rather than abort the process on allocation).
pub const MAX_SAMPLES: usize = 1_000_000;

impl CouplingOptions {
    fn check(&self) -> Result<()> {
        if self.samples == 0 || self.samples > MAX_SAMPLES {
            return Err(Error::InvalidParameter {
                what: "samples".into(),
                message: format!("{} is not in 1..={MAX_SAMPLES}", self.samples),
            });
        }
        if !(self.tol.is_finite() && self.tol >= 0.0) {
            return Err(Error::InvalidParameter {
                what: "tol".into(),
                message: format!("{} is not a finite value >= 0", self.tol),
            });
        }
        if !(self.range.0.is_finite() && self.range.1.is_finite() && self.range.0 <= self.range.1) {
            return Err(Error::InvalidParameter {
                what: "range".into(),
                message: format!("{:?} is not a finite interval", self.range),
            });
        }
        Ok(())
    }

    /// The sampled configurations (`samples` points of `dof` coordinates): a SplitMix64 stream
    /// from `seed`, mapped uniformly onto `range`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for bad options (a number of samples out of range, a negative or
    /// non-finite `tol`, a range that is not a finite interval) or more than 2^28 numbers in all.
    pub fn points(&self, dof: usize) -> Result<Vec<Vec<f64>>> {
        self.check()?;
        if dof.saturating_mul(self.samples) > 1 << 28 {
            return Err(Error::InvalidParameter {
                what: "samples".into(),
                message: format!(
                    "{} points of {dof} coordinates is more than one analysis handles",
                    self.samples
                ),
            });
        }
        let mut rng = crate::rng::SplitMix64::new(self.seed ^ 0x9E37_79B9_7F4A_7C15);
        let mut next = || rng.next_f64();
        let (a, b) = self.range;
        Ok((0..self.samples)
            .map(|_| (0..dof).map(|_| a + (b - a) * next()).collect())
            .collect())
    }
}

/// The terms of the equations of motion at one configuration.
#[derive(Debug, Clone)]
pub struct CouplingSample {
    /// `D(q)` (`n x n`).
    pub mass_matrix: DMatrix<f64>,
    /// `c_ijk(q)`.
    pub christoffel: Christoffel,
    /// `phi(q) = g(q)` (`n`).
    pub gravity: DVector<f64>,
    /// `d phi_k / d q_j` at row `k`, column `j` (`n x n`).
    pub gravity_jacobian: DMatrix<f64>,
}

/// The result of a coupling analysis (all indices 0-based; [`fmt::Display`] prints a summary
/// with the notes' 1-based names such as `c_221`).
#[derive(Debug, Clone, PartialEq)]
pub struct Coupling {
    /// Number of coordinates.
    pub dof: usize,
    /// The relative tolerance used.
    pub tol: f64,
    /// Number of sampled configurations.
    pub samples: usize,
    /// `(i, j, k)` of every Christoffel symbol that is not identically zero.
    pub nonzero_christoffel: Vec<(usize, usize, usize)>,
    /// `max over samples |c_ijk|`, flat `[i][j][k]` (`n^3`).
    pub max_abs_christoffel: Vec<f64>,
    /// Per equation `k`: does it have a Coriolis term `c_ijk qd_i qd_j`, `i != j`?
    pub coriolis_in_equation: Vec<bool>,
    /// Per equation `k`: does it have a centrifugal term `c_iik qd_i^2`?
    pub centrifugal_in_equation: Vec<bool>,
    /// Any Coriolis term in any equation.
    pub has_coriolis: bool,
    /// Any centrifugal term in any equation.
    pub has_centrifugal: bool,
    /// `(k, j)`, `k < j`, of the off-diagonal inertia entries `d_kj` that are not identically 0.
    pub inertia_coupling: Vec<(usize, usize)>,
    /// `D` is diagonal at every sample.
    pub inertia_diagonal: bool,
    /// `D` does not depend on `q` (every `d d_kj / d q_i = c_ijk + c_ikj` vanishes).
    pub inertia_constant: bool,
    /// `(k, j)`, `k != j`, where `phi_k` depends on `q_j`.
    pub gravity_coupling: Vec<(usize, usize)>,
    /// Some `phi_k` depends on another joint's coordinate.
    pub gravity_coupled: bool,
    /// Every equation involves only its own joint: `D` diagonal, the only non-zero symbols are
    /// `c_kkk`, and `phi_k` depends on `q_k` only.
    pub decoupled: bool,
    /// For the parallelogram drive, `m3 l2 lc3 - m4 l1 lc4` (kg m^2); `None` otherwise.
    pub decoupling_condition: Option<f64>,
    /// For the parallelogram drive, single parameter changes that make the condition hold
    /// (see [`PlanarElbow::balancing_parameters`]).
    pub balancing: Vec<(String, f64)>,
}

/// Analyse sampled terms (all samples of the same size `n`) with relative tolerance `tol`.
///
/// # Errors
/// [`Error::InvalidParameter`] for no samples, [`Error::SizeMismatch`] for samples of different
/// sizes, [`Error::Numerical`] for non-finite terms.
pub fn analyze_samples(samples: &[CouplingSample], tol: f64) -> Result<Coupling> {
    let Some(first) = samples.first() else {
        return Err(Error::InvalidParameter {
            what: "samples".into(),
            message: "need at least one sample".into(),
        });
    };
    let n = first.mass_matrix.nrows();
    for s in samples {
        let ok = s.mass_matrix.shape() == (n, n)
            && s.christoffel.dof() == n
            && s.gravity.len() == n
            && s.gravity_jacobian.shape() == (n, n);
        if !ok {
            return Err(Error::SizeMismatch {
                what: "coupling sample terms (dof)".into(),
                expected: n,
                got: s.gravity.len(),
            });
        }
        let finite = s
            .mass_matrix
            .iter()
            .chain(s.christoffel.as_slice())
            .chain(s.gravity.iter())
            .chain(s.gravity_jacobian.iter());
        if let Some(v) = finite.copied().find(|v| !v.is_finite()) {
            return Err(Error::Numerical {
                what: "coupling analysis".into(),
                message: format!("a sampled term is {v}"),
            });
        }
    }
    let max_over =
        |f: &dyn Fn(&CouplingSample) -> f64| samples.iter().map(f).fold(0.0f64, f64::max);
    let scale_d = max_over(&|s| s.mass_matrix.amax());
    let scale_g = max_over(&|s| s.gravity.amax().max(s.gravity_jacobian.amax()));
    let zero_d = tol * scale_d;
    let zero_g = tol * scale_g;

    let idx = |i: usize, j: usize, k: usize| (i * n + j) * n + k;
    let mut max_c = vec![0.0f64; n * n * n];
    for s in samples {
        for (m, c) in max_c.iter_mut().zip(s.christoffel.as_slice()) {
            *m = m.max(c.abs());
        }
    }
    let nz = |i, j, k| max_c[idx(i, j, k)] > zero_d;
    let mut nonzero = Vec::new();
    let mut coriolis = vec![false; n];
    let mut centrifugal = vec![false; n];
    let mut only_own = true;
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                if nz(i, j, k) {
                    nonzero.push((i, j, k));
                    if i == j {
                        centrifugal[k] = true;
                    } else {
                        coriolis[k] = true;
                    }
                    if !(i == k && j == k) {
                        only_own = false;
                    }
                }
            }
        }
    }
    // d d_kj / d q_i = c_ijk + c_ikj, sample by sample.
    let inertia_constant = samples.iter().all(|s| {
        let c = &s.christoffel;
        (0..n).all(|i| {
            (0..n).all(|j| (0..n).all(|k| (c.get(i, j, k) + c.get(i, k, j)).abs() <= zero_d))
        })
    });
    let mut inertia_coupling = Vec::new();
    for k in 0..n {
        for j in k + 1..n {
            if max_over(&|s| s.mass_matrix[(k, j)].abs().max(s.mass_matrix[(j, k)].abs())) > zero_d
            {
                inertia_coupling.push((k, j));
            }
        }
    }
    let mut gravity_coupling = Vec::new();
    for k in 0..n {
        for j in 0..n {
            if j != k && max_over(&|s| s.gravity_jacobian[(k, j)].abs()) > zero_g {
                gravity_coupling.push((k, j));
            }
        }
    }
    let inertia_diagonal = inertia_coupling.is_empty();
    let gravity_coupled = !gravity_coupling.is_empty();
    Ok(Coupling {
        dof: n,
        tol,
        samples: samples.len(),
        nonzero_christoffel: nonzero,
        max_abs_christoffel: max_c,
        has_coriolis: coriolis.iter().any(|&b| b),
        has_centrifugal: centrifugal.iter().any(|&b| b),
        coriolis_in_equation: coriolis,
        centrifugal_in_equation: centrifugal,
        inertia_coupling,
        inertia_diagonal,
        inertia_constant,
        gravity_coupling,
        gravity_coupled,
        decoupled: inertia_diagonal && only_own && !gravity_coupled,
        decoupling_condition: None,
        balancing: Vec::new(),
    })
}

/// Sample a system's `D`, `c_ijk`, `phi` and `d phi / d q` (all exact, from dual numbers) at the
/// points of `opts` and analyse them.
///
/// # Errors
/// As [`CouplingOptions::points`] and [`analyze_samples`], and the system's errors for `D(q)`, the
/// Christoffel symbols or `phi`.
pub fn analyze<S: LagrangianSystem + ?Sized>(
    system: &S,
    opts: &CouplingOptions,
) -> Result<Coupling> {
    let samples = opts
        .points(system.dof())?
        .iter()
        .map(|q| {
            Ok(CouplingSample {
                mass_matrix: system.try_mass_matrix(q)?,
                christoffel: system.christoffel(q)?,
                gravity: system.gravity_torques(q)?,
                gravity_jacobian: system.potential_hessian(q)?,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    analyze_samples(&samples, opts.tol)
}

impl PlanarElbow {
    /// The coupling analysis of this arm, with the decoupling condition and the balancing
    /// parameters filled in for the parallelogram.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for bad options; the system's
    /// evaluation errors.
    ///
    /// # Example
    /// The parallelogram drive decouples the equations when its condition holds; the direct drive
    /// has Coriolis terms:
    /// ```
    /// use denavit::lagrangian::{CouplingOptions, Drive, PlanarElbow};
    /// let c = PlanarElbow::default_arm(Drive::Direct).coupling(&CouplingOptions::default()).unwrap();
    /// assert!(c.has_coriolis && !c.decoupled);
    /// ```
    pub fn coupling(&self, opts: &CouplingOptions) -> Result<Coupling> {
        let mut c = analyze(self, opts)?;
        c.decoupling_condition = self.decoupling_condition();
        c.balancing = self.balancing_parameters();
        Ok(c)
    }
}

impl fmt::Display for Coupling {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let yn = |b: bool| if b { "yes" } else { "no" };
        writeln!(
            f,
            "coupling analysis ({} coordinates, {} samples, tol {:e} relative)",
            self.dof, self.samples, self.tol
        )?;
        writeln!(
            f,
            "  Coriolis terms (qd_i qd_j, i != j): {}",
            yn(self.has_coriolis)
        )?;
        writeln!(
            f,
            "  centrifugal terms (qd_i^2):         {}",
            yn(self.has_centrifugal)
        )?;
        writeln!(
            f,
            "  D diagonal: {}, D constant: {}",
            yn(self.inertia_diagonal),
            yn(self.inertia_constant)
        )?;
        writeln!(f, "  gravity couples joints: {}", yn(self.gravity_coupled))?;
        writeln!(
            f,
            "  decoupled (each equation involves only its own joint): {}",
            yn(self.decoupled)
        )?;
        let n = self.dof;
        for k in 0..n {
            let terms: Vec<String> = self
                .nonzero_christoffel
                .iter()
                .filter(|t| t.2 == k && t.0 <= t.1)
                .map(|&(i, j, k)| {
                    if i == j {
                        format!("c_{}{}{} qd{}^2", i + 1, j + 1, k + 1, i + 1)
                    } else {
                        format!("2 c_{}{}{} qd{} qd{}", i + 1, j + 1, k + 1, i + 1, j + 1)
                    }
                })
                .collect();
            let inertia: Vec<String> = (0..n)
                .filter(|&j| j != k && self.inertia_coupling.contains(&(k.min(j), k.max(j))))
                .map(|j| format!("d_{}{} qdd{}", k + 1, j + 1, j + 1))
                .collect();
            let grav: Vec<String> = self
                .gravity_coupling
                .iter()
                .filter(|t| t.0 == k)
                .map(|t| format!("q{}", t.1 + 1))
                .collect();
            writeln!(
                f,
                "  equation {}: Coriolis {}, centrifugal {}; velocity terms: {}; inertia coupling: {}; phi_{} depends on other joints: {}",
                k + 1,
                yn(self.coriolis_in_equation[k]),
                yn(self.centrifugal_in_equation[k]),
                if terms.is_empty() { "none".to_string() } else { terms.join(" + ") },
                if inertia.is_empty() { "none".to_string() } else { inertia.join(" + ") },
                k + 1,
                if grav.is_empty() { "none".to_string() } else { grav.join(", ") },
            )?;
        }
        if let Some(v) = self.decoupling_condition {
            writeln!(
                f,
                "  decoupling condition m3 l2 lc3 - m4 l1 lc4 = {v:.6e} kg m^2 (zero: decoupled)"
            )?;
            for (name, value) in &self.balancing {
                writeln!(f, "    holds with {name} = {value:.6}")?;
            }
        }
        Ok(())
    }
}

/// The coupling analysis of a rigid-body [`Model`]: `D` by the CRBA, `c_ijk` from the analytic
/// `dD/dq` (`crate::algorithm::christoffel`), `phi` by the RNEA, and `d phi / d q` by
/// fourth-order central differences of `phi` (step `1e-3` rad or m; error about `1e-12`
/// relative, far below the default `tol`). Each coordinate is sampled within its joint limits
/// where both are finite, else within `opts.range`.
///
/// # Errors
/// [`Error::InvalidParameter`] for bad options; the errors of
/// the CRBA, Christoffel and RNEA at a sample.
pub fn analyze_model(model: &Model, opts: &CouplingOptions) -> Result<Coupling> {
    let n = model.dof();
    let unit = CouplingOptions {
        range: (0.0, 1.0),
        ..opts.clone()
    };
    let raw = unit.points(n)?;
    let mut data = Data::new(model);
    let mut samples = Vec::with_capacity(raw.len());
    for u in raw {
        let q: Vec<f64> = (0..n)
            .map(|i| {
                let (lo, hi) = (model.lower_limits[i], model.upper_limits[i]);
                let (a, b) = if lo.is_finite() && hi.is_finite() && lo < hi {
                    (lo, hi)
                } else {
                    opts.range
                };
                a + (b - a) * u[i]
            })
            .collect();
        let mass_matrix = algorithm::crba(model, &mut data, &q)?.clone();
        let c = algorithm::christoffel(model, &mut data, &q)?.to_vec();
        let mut christoffel = Christoffel::zeros(n);
        for (e, v) in c.iter().enumerate() {
            christoffel.set(e / (n * n), (e / n) % n, e % n, *v);
        }
        let gravity = algorithm::gravity_torques(model, &mut data, &q)?.clone();
        let h = 1e-3;
        let mut gravity_jacobian = DMatrix::zeros(n, n);
        let mut x = q.clone();
        for j in 0..n {
            let mut at = |s: f64| -> Result<DVector<f64>> {
                x[j] = q[j] + s * h;
                Ok(algorithm::gravity_torques(model, &mut data, &x)?.clone())
            };
            let (m2, m1, p1, p2) = (at(-2.0)?, at(-1.0)?, at(1.0)?, at(2.0)?);
            x[j] = q[j];
            let col = (m2 - m1 * 8.0 + p1 * 8.0 - p2) / (12.0 * h);
            gravity_jacobian.set_column(j, &col);
        }
        samples.push(CouplingSample {
            mass_matrix,
            christoffel,
            gravity,
            gravity_jacobian,
        });
    }
    analyze_samples(&samples, opts.tol)
}
