//! Singularity search: from a configuration, a nearby one within the joint limits where the
//! generic-rank-th singular value of the unit-free Jacobian vanishes. What does not live here:
//! the report (`mod.rs`), the scans (`scan.rs`).

use crate::data::Data;
use crate::error::Result;
use crate::linalg;
use crate::model::Model;
use nalgebra::{DVector, Matrix6xX};

use super::unit_free::Scaling;
use super::{
    characteristic_length, singularity, singularity_unchecked, Axes, SingularityReport,
    DEFAULT_RELATIVE_TOL,
};
use crate::algorithm::jacobian::{
    check_frame, frame_jacobian_dot_unchecked, frame_jacobian_unchecked, Reference,
};
use crate::algorithm::kinematics::forward_kinematics_unchecked;

/// Options of [`find_singularity`].
#[derive(Debug, Clone, PartialEq)]
pub struct SearchOptions {
    /// Maximum number of iterations (default 200).
    pub max_iterations: usize,
    /// Longest step, rad or m (default 0.3).
    pub max_step: f64,
    /// Rank tolerance of the final report (default relative, see the module docs).
    pub tol: Option<f64>,
}

impl Default for SearchOptions {
    fn default() -> Self {
        Self {
            max_iterations: 200,
            max_step: 0.3,
            tol: None,
        }
    }
}

/// The result of [`find_singularity`].
#[derive(Debug, Clone, PartialEq)]
pub struct SearchResult {
    /// The configuration found (within the joint limits).
    pub q: Vec<f64>,
    /// The smallest singular value there.
    pub sigma_min: f64,
    /// Iterations used.
    pub iterations: usize,
    /// Whether `q` is singular by the report's tolerance.
    pub converged: bool,
    /// The singularity report at `q`.
    pub report: SingularityReport,
}

/// The `g`-th singular value of the selected rows of the unit-free Jacobian at the current FK
/// (the smallest one that is nonzero at generic configurations), its singular vectors, and
/// `sigma_max`.
fn smallest(
    model: &Model,
    data: &mut Data,
    frame: usize,
    rows: &[usize],
    scaling: Scaling,
    g: usize,
    jac: &mut Matrix6xX<f64>,
) -> Result<(f64, f64, DVector<f64>, DVector<f64>)> {
    frame_jacobian_unchecked(model, data, frame, Reference::World, jac);
    let sel = scaling.unit_free(model, jac, rows);
    let svd = linalg::svd_full(&sel)?;
    let k = g.min(svd.singular_values.len());
    if k == 0 {
        return Ok((
            0.0,
            0.0,
            DVector::zeros(rows.len()),
            DVector::zeros(model.dof()),
        ));
    }
    let (sigma, u) = (svd.singular_values[k - 1], svd.u.column(k - 1).into_owned());
    // A consistent pair (nalgebra's U and V of a non-square matrix may differ in sign):
    // v = J~^T u / sigma.
    let v = if sigma > 0.0 {
        sel.transpose() * &u / sigma
    } else {
        svd.v.column(k - 1).into_owned()
    };
    Ok((sigma, svd.singular_values[0], u, v))
}

fn clamp_to_limits(model: &Model, q: &mut [f64]) {
    for (i, x) in q.iter_mut().enumerate() {
        *x = x.clamp(model.lower_limits[i], model.upper_limits[i]);
    }
}

/// Singularity search: from `q0`, a nearby configuration within the joint limits that
/// minimises the smallest singular value `sigma_min` of the selected rows of the world Jacobian.
///
/// Newton steps on `sigma_min(q) = 0` along its gradient `d sigma_min / d q_j = u^T (dJ/dq_j) v`
/// (`u`, `v` its singular vectors, `dJ/dq_j` = `Jdot` at `qdot = e_j`), projected onto the limits,
/// with backtracking so that `sigma_min` decreases. `converged` says whether the end point is
/// singular by the report's tolerance; a local minimum that is not singular is returned as is.
///
/// # Errors
/// As [`singularity`]; [`Error::InvalidParameter`](crate::Error::InvalidParameter)
/// for bad options.
///
/// # Example
/// From a bent elbow, the search finds the stretched (or folded) arm, `q2 = 0` or `pi`:
/// ```
/// use denavit::algorithm::singularity::{find_singularity, Axes, SearchOptions};
/// let model = denavit::models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
/// let mut data = denavit::Data::new(&model);
/// let tool = model.frame_or_ee(None).unwrap();
/// let r = find_singularity(&model, &mut data, &[0.3, 0.4], tool, &Axes::Rows(vec![0, 1]), &SearchOptions::default()).unwrap();
/// assert!(r.converged);
/// assert!(r.q[1].sin().abs() < 1e-6);
/// ```
pub fn find_singularity(
    model: &Model,
    data: &mut Data,
    q0: &[f64],
    frame: usize,
    axes: &Axes,
    options: &SearchOptions,
) -> Result<SearchResult> {
    check_frame(model, frame)?;
    axes.check_rows()?;
    model.check_q("q", q0)?;
    let n = model.dof();
    let rows = axes.rows();
    let mut q = q0.to_vec();
    clamp_to_limits(model, &mut q);
    let mut jac = Matrix6xX::zeros(n);
    let mut djac = Matrix6xX::zeros(n);
    let mut e = vec![0.0; n];
    let mut grad = DVector::zeros(n);
    forward_kinematics_unchecked(model, data, &q);
    // The generic rank of these rows: the singular value to drive to zero.
    let grank = singularity_unchecked(model, data, frame, axes, options.tol)?.generic_rank;
    let scaling = Scaling {
        length: if options.tol.is_some() {
            1.0
        } else {
            characteristic_length(model, frame)
        },
    };
    let (mut sigma, smax0, mut u, mut v) =
        smallest(model, data, frame, &rows, scaling, grank, &mut jac)?;
    let stop = options.tol.unwrap_or(DEFAULT_RELATIVE_TOL * smax0) * 1e-3;
    let mut it = 0;
    while it < options.max_iterations && sigma > stop {
        it += 1;
        for j in 0..n {
            e.fill(0.0);
            e[j] = 1.0;
            frame_jacobian_dot_unchecked(model, data, &e, frame, Reference::World, &mut djac);
            let dj = scaling.unit_free(model, &djac, &rows);
            let g = (u.transpose() * &dj * &v)[(0, 0)];
            // Joints at a limit and pushing outward are frozen (projected gradient).
            let at_lo = q[j] <= model.lower_limits[j] && g > 0.0;
            let at_hi = q[j] >= model.upper_limits[j] && g < 0.0;
            grad[j] = if at_lo || at_hi { 0.0 } else { g };
        }
        let g2 = grad.norm_squared();
        if g2 <= f64::MIN_POSITIVE || !g2.is_finite() {
            break;
        }
        let mut step = grad.clone() * (-sigma / g2);
        let len = step.norm();
        if len > options.max_step {
            step *= options.max_step / len;
        }
        let mut alpha = 1.0;
        let mut improved = false;
        for _ in 0..30 {
            let mut qt: Vec<f64> = q
                .iter()
                .zip(step.iter())
                .map(|(a, b)| a + alpha * b)
                .collect();
            clamp_to_limits(model, &mut qt);
            forward_kinematics_unchecked(model, data, &qt);
            let (st, _, ut, vt) = smallest(model, data, frame, &rows, scaling, grank, &mut jac)?;
            if st < sigma {
                q = qt;
                sigma = st;
                u = ut;
                v = vt;
                improved = true;
                break;
            }
            alpha *= 0.5;
        }
        if !improved {
            break;
        }
    }
    let report = singularity(model, data, &q, frame, axes, options.tol)?;
    Ok(SearchResult {
        sigma_min: sigma,
        iterations: it,
        converged: report.is_singular,
        q,
        report,
    })
}
