//! Kinematic and dynamic manipulability measures with the Robotics Toolbox's definitions
//! (`roboticstoolbox` `Robot.manipulability(method=...)`), and the operational-space inertia.
//!
//! On the selected rows `J_a` of the world Jacobian `J` (6 x n, rows `[v; w]`):
//! `yoshikawa` = `sqrt(det(J_a J_a^T))` (the product of the singular values; `sqrt(det(J_a^T
//! J_a))` when there are fewer joints than rows, as [`manipulability`](super::manipulability)),
//! `invcondition` = `sigma_min / sigma_max` of `J_a`, `minsingular` = `sigma_min` of `J_a`,
//! `asada` = `lambda_min / lambda_max` of `(J^+T M J^+)_a` (the rows and columns `a` of the
//! Cartesian inertia from the pseudo-inverse of the full `J`; 0 when `J` has rank below 6, as
//! in the Toolbox). What does not live here: the singularity report (`mod.rs`).

use crate::algorithm::crba::crba_unchecked;
use crate::algorithm::jacobian::{check_frame, frame_jacobian_unchecked, Reference};
use crate::algorithm::kinematics::forward_kinematics_unchecked;
use crate::data::Data;
use crate::error::{Error, Result};
use crate::linalg;
use crate::model::Model;
use nalgebra::{DMatrix, Matrix6, Matrix6xX};

use super::Axes;

/// The measure [`manipulability_measure`] computes (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ManipulabilityMethod {
    /// `sqrt(det(J J^T))`.
    Yoshikawa,
    /// `sigma_min / sigma_max`.
    InvCondition,
    /// `sigma_min`.
    MinSingular,
    /// `lambda_min / lambda_max` of `J^+T M J^+`.
    Asada,
}

impl ManipulabilityMethod {
    /// Parse `"yoshikawa"`, `"invcondition"`, `"minsingular"` or `"asada"`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for any other name.
    pub fn parse(s: &str) -> Result<Self> {
        match s.to_ascii_lowercase().as_str() {
            "yoshikawa" => Ok(Self::Yoshikawa),
            "invcondition" => Ok(Self::InvCondition),
            "minsingular" => Ok(Self::MinSingular),
            "asada" => Ok(Self::Asada),
            _ => Err(Error::InvalidParameter {
                what: "method".into(),
                message: format!(
                    "'{s}' is not 'yoshikawa', 'invcondition', 'minsingular' or 'asada'"
                ),
            }),
        }
    }
}

/// The manipulability measure `method` of `frame` on `axes` at `q` (see the module docs; no
/// allocation beyond small matrices). Runs forward kinematics (and CRBA for `asada`).
///
/// # Errors
/// [`Error::SizeMismatch`] / [`Error::NonFinite`] for a bad `q`, [`Error::InvalidParameter`] for a
/// frame out of range or bad `axes`, and as [`manipulability_measure_unchecked`].
///
/// # Example
/// ```
/// use denavit::algorithm::singularity::{manipulability_measure, Axes, ManipulabilityMethod};
/// let model = denavit::models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
/// let mut data = denavit::Data::new(&model);
/// let rows = Axes::Rows(vec![0, 1]);
/// let w = manipulability_measure(&model, &mut data, &[0.3, 0.5], model.end_effector(), &rows,
///     ManipulabilityMethod::Yoshikawa).unwrap();
/// assert!((w - 0.5f64.sin()).abs() < 1e-12); // |det J| = l1 l2 |sin q2|
/// ```
pub fn manipulability_measure(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: usize,
    axes: &Axes,
    method: ManipulabilityMethod,
) -> Result<f64> {
    check_frame(model, frame)?;
    axes.check_rows()?;
    model.check_q("q", q)?;
    manipulability_measure_unchecked(model, data, q, frame, &axes.rows(), method)
}

/// [`manipulability_measure`] without the checks on `q` and `frame`; `rows` each < 6.
///
/// # Errors
/// [`Error::Numerical`] if an SVD or the `asada` method's solve fails, [`Error::OutOfMemory`] when
/// the mass matrix cannot be allocated.
pub fn manipulability_measure_unchecked(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: usize,
    rows: &[usize],
    method: ManipulabilityMethod,
) -> Result<f64> {
    if method == ManipulabilityMethod::Asada {
        data.ensure_square()?;
        crba_unchecked(model, data, q);
    } else {
        forward_kinematics_unchecked(model, data, q);
    }
    if method == ManipulabilityMethod::Yoshikawa {
        return Ok(super::manipulability_unchecked(model, data, frame, rows));
    }
    let n = model.dof();
    let mut full = std::mem::replace(&mut data.jacobian, Matrix6xX::zeros(0));
    frame_jacobian_unchecked(model, data, frame, Reference::World, &mut full);
    let j6 = DMatrix::from_fn(6, n, |i, k| full[(i, k)]);
    data.jacobian = full;
    let ja = DMatrix::from_fn(rows.len(), n, |i, k| j6[(rows[i], k)]);
    match method {
        ManipulabilityMethod::InvCondition | ManipulabilityMethod::MinSingular => {
            let s = linalg::singular_values(&ja)?;
            let (smax, smin) = (
                s.first().copied().unwrap_or(0.0),
                s.last().copied().unwrap_or(0.0),
            );
            Ok(if method == ManipulabilityMethod::MinSingular {
                smin
            } else if smax > 0.0 {
                smin / smax
            } else {
                0.0
            })
        }
        _ => {
            // numpy's matrix_rank tolerance, as the Toolbox's rank test.
            let s = linalg::singular_values(&j6)?;
            let tol = s.first().copied().unwrap_or(0.0) * 6f64.max(n as f64) * f64::EPSILON;
            if s.iter().filter(|&&x| x > tol).count() < 6 {
                return Ok(0.0);
            }
            // Full row rank: J^+ = J^T (J J^T)^-1.
            let jjt = &j6 * j6.transpose();
            let inv = jjt.cholesky().ok_or_else(|| Error::Numerical {
                what: "asada manipulability".into(),
                message: "J J^T is not positive definite at rank 6".into(),
            })?;
            let ji = j6.transpose() * inv.inverse();
            let mx = ji.transpose() * &data.mass_matrix * &ji;
            let sub = DMatrix::from_fn(rows.len(), rows.len(), |a, b| mx[(rows[a], rows[b])]);
            let sym = (&sub + sub.transpose()) * 0.5;
            let e = sym.symmetric_eigenvalues();
            Ok(e.min() / e.max())
        }
    }
}

/// Relative eigenvalue threshold of the pseudo-inverse in [`operational_space_inertia`].
pub const OSI_RCOND: f64 = 1e-10;

/// Operational-space (task-space) inertia `Lambda = (J M^-1 J^T)^-1` (6 x 6, world axes at the
/// frame origin, rows `[v; w]`: the force-torque `[f; tau]` = `Lambda a` needed for a task
/// acceleration `a`), with `M` from CRBA and `J` the world Jacobian of `frame`. At (or near) a
/// singularity `J M^-1 J^T` is singular and `Lambda` is its Moore-Penrose pseudo-inverse
/// (eigenvalues at most [`OSI_RCOND`] times the largest dropped), infinite inertia along the
/// lost directions taken as none. Runs CRBA. Errors: `NotPositiveDefinite` when `M` is not.
///
/// # Errors
/// [`Error::SizeMismatch`] / [`Error::NonFinite`] for a bad `q`, [`Error::InvalidParameter`] for a
/// frame out of range, and as [`operational_space_inertia_unchecked`].
///
/// # Example
/// ```
/// use denavit::algorithm::singularity::operational_space_inertia;
/// let model = denavit::models::ur5().unwrap();
/// let mut data = denavit::Data::new(&model);
/// let tool = model.frame_or_ee(None).unwrap();
/// let l = operational_space_inertia(&model, &mut data, &[0.1, -1.0, 1.2, -0.5, 1.5, 0.3], tool).unwrap();
/// assert!((l - l.transpose()).amax() < 1e-9 * l.amax()); // symmetric
/// ```
pub fn operational_space_inertia(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: usize,
) -> Result<Matrix6<f64>> {
    check_frame(model, frame)?;
    model.check_q("q", q)?;
    operational_space_inertia_unchecked(model, data, q, frame)
}

/// [`operational_space_inertia`] without the checks on `q` and `frame`.
///
/// # Errors
/// [`Error::NotPositiveDefinite`] when the mass matrix is not positive definite,
/// [`Error::OutOfMemory`] when it cannot be allocated.
pub fn operational_space_inertia_unchecked(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: usize,
) -> Result<Matrix6<f64>> {
    data.ensure_square()?;
    crba_unchecked(model, data, q);
    let n = model.dof();
    let mut full = std::mem::replace(&mut data.jacobian, Matrix6xX::zeros(0));
    frame_jacobian_unchecked(model, data, frame, Reference::World, &mut full);
    let j = DMatrix::from_fn(6, n, |i, k| full[(i, k)]);
    data.jacobian = full;
    let chol = data
        .mass_matrix
        .clone()
        .cholesky()
        .ok_or_else(|| Error::NotPositiveDefinite {
            what: "mass matrix".into(),
            detail: "in operational_space_inertia".into(),
        })?;
    let minv_jt = chol.solve(&j.transpose());
    let a = &j * minv_jt;
    let sym = Matrix6::from_fn(|r, c| 0.5 * (a[(r, c)] + a[(c, r)]));
    let eig = sym.symmetric_eigen();
    let tol = OSI_RCOND * eig.eigenvalues.amax();
    let mut out = Matrix6::zeros();
    for i in 0..6 {
        let l = eig.eigenvalues[i];
        if l > tol {
            let v = eig.eigenvectors.column(i);
            out += v * v.transpose() / l;
        }
    }
    Ok(out)
}
