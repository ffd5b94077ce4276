//! The unit-free Jacobian on which the singularity verdict is decided, the arm's characteristic
//! length that makes it unit-free, and the generic rank (the rank at generic configurations).
//!
//! **Unit-free Jacobian.** `J~ = diag(I3 / L, I3) J diag(c)` on the selected rows, with `L` the
//! [`characteristic_length`] of the frame's support and `c_j = 1` for a revolute joint, `L` for a
//! prismatic one: every entry is then a pure number (a revolute column's linear part is a length
//! divided by `L`, a prismatic column's is a unit vector), so scaling every length of a robot
//! by any factor leaves `J~` unchanged. Rank, kind, causes, lost directions and self-motions are
//! decided on `J~`; the singular values, manipulability and condition number a report gives are
//! those of `J` itself (their textbook meaning, in m and rad).
//!
//! What does not live here: the report itself (`mod.rs`), the geometric causes (`causes.rs`).

use crate::algorithm::jacobian::{
    frame_jacobian_dot_unchecked, frame_jacobian_unchecked, Reference,
};
use crate::algorithm::kinematics::forward_kinematics_unchecked;
use crate::data::Data;
use crate::error::Result;
use crate::linalg;
use crate::model::{JointType, Model};
use crate::rng::SplitMix64;
use nalgebra::{DMatrix, Matrix6xX};

use super::DEFAULT_RELATIVE_TOL;

/// Characteristic length `L` of `frame`'s support (the model's length unit, m):
/// `L = sum_k |p_k| + |p_frame| + sum_prismatic (upper - lower)`, where `p_k` is the translation
/// of joint `k`'s placement in its parent joint's frame for every support joint after the first
/// (the distance between consecutive joint reference points along the chain at `q = 0`; the
/// first joint's position in the world says nothing about the arm's size), `p_frame` the
/// frame's offset from its joint, and the finite travel of each prismatic joint. It scales
/// linearly with every length of the robot; `1` when the sum is zero (an arm of zero size).
///
/// # Example
/// ```
/// use denavit::algorithm::singularity::characteristic_length;
/// let model = denavit::models::planar_2r(1.0, 0.5, 1.0, 1.0).unwrap();
/// assert!((characteristic_length(&model, model.end_effector()) - 1.5).abs() < 1e-12);
/// ```
pub fn characteristic_length(model: &Model, frame: usize) -> f64 {
    let s = match model.frames.get(frame).and_then(|f| f.parent) {
        Some(j) => model.support(j),
        None => return 1.0,
    };
    let mut l = model.frames[frame].placement.trans.norm();
    for (k, &j) in s.iter().enumerate() {
        if k > 0 {
            l += model.joint_placements[j].trans.norm();
        }
        if model.joint_types[j] == JointType::Prismatic {
            let travel = model.upper_limits[j] - model.lower_limits[j];
            if travel.is_finite() {
                l += travel;
            }
        }
    }
    if l > 0.0 && l.is_finite() {
        l
    } else {
        1.0
    }
}

/// The scaling `J~ = D J C` of the module docs (`length = 1` for none).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Scaling {
    /// `L`, or 1 when the caller gave an absolute tolerance.
    pub length: f64,
}

impl Scaling {
    /// `J~` (r x n) from the full 6 x n world Jacobian.
    pub fn unit_free(&self, model: &Model, full: &Matrix6xX<f64>, rows: &[usize]) -> DMatrix<f64> {
        DMatrix::from_fn(rows.len(), model.dof(), |i, j| {
            let r = if rows[i] < 3 { 1.0 / self.length } else { 1.0 };
            let c = match model.joint_types[j] {
                JointType::Revolute => 1.0,
                JointType::Prismatic => self.length,
            };
            r * full[(rows[i], j)] * c
        })
    }

    /// Task directions `u` of `J~` (left null vectors: `u^T J~ = 0`) as directions of `J`
    /// (`D u`, then orthonormalised), columns of the result.
    pub fn task_directions(&self, rows: &[usize], u: &DMatrix<f64>) -> DMatrix<f64> {
        let mut m = u.clone();
        for (i, &r) in rows.iter().enumerate() {
            if r < 3 {
                m.row_mut(i).scale_mut(1.0 / self.length);
            }
        }
        orthonormal(m)
    }

    /// Joint velocities `v` of `J~` (null vectors) as those of `J` (`C v`, orthonormalised).
    pub fn joint_directions(&self, model: &Model, v: &DMatrix<f64>) -> DMatrix<f64> {
        let mut m = v.clone();
        for (j, t) in model.joint_types.iter().enumerate() {
            if *t == JointType::Prismatic {
                m.row_mut(j).scale_mut(self.length);
            }
        }
        orthonormal(m)
    }
}

/// Orthonormal columns spanning those of `m` (full column rank assumed: they come from
/// independent singular vectors through an invertible diagonal map), each signed so that its
/// largest entry is positive.
fn orthonormal(m: DMatrix<f64>) -> DMatrix<f64> {
    if m.ncols() == 0 {
        return m;
    }
    let mut q = m.qr().q();
    for mut c in q.column_iter_mut() {
        let i = c.iamax();
        if c[i] < 0.0 {
            c.neg_mut();
        }
    }
    q
}

/// Numerical rank of `m` and the absolute tolerance it was counted with (`tol`, or
/// [`DEFAULT_RELATIVE_TOL`] times the largest singular value).
pub(crate) fn rank(m: &DMatrix<f64>, tol: Option<f64>) -> Result<(usize, f64)> {
    let s = linalg::singular_values(m)?;
    let t = tol.unwrap_or(DEFAULT_RELATIVE_TOL * s.first().copied().unwrap_or(0.0));
    Ok((s.iter().filter(|&&x| x > t).count(), t))
}

/// Unit-free Jacobians at generic configurations and the generic rank they show.
#[derive(Debug, Clone)]
pub(crate) struct Generic {
    /// The rank at generic configurations (the largest rank seen).
    pub rank: usize,
    /// `(J~, tol)` at each sample: first the first-order perturbations of the analysed `q`
    /// (`J~ + delta dJ~/dq d` for seeded random unit directions `d`), then random
    /// configurations within the joint limits.
    pub samples: Vec<(DMatrix<f64>, f64)>,
    /// The directional derivatives `dJ~/dq . d` at the analysed `q` (one per near sample).
    pub derivatives: Vec<DMatrix<f64>>,
}

/// Step of the first-order perturbations, in rad (prismatic: times `L`). Large against the
/// default rank tolerance (1e-8), small against the arm's curvature.
const NEAR_STEP: f64 = 1e-3;

/// Singular values of a near sample below `SECOND_ORDER * NEAR_STEP^2 * sigma_max(J~)` are
/// second-order effects of the step (a turning null vector), not rank.
const SECOND_ORDER: f64 = 10.0;

/// Number of near and of random samples.
const NEAR_SAMPLES: usize = 2;
const RANDOM_SAMPLES: usize = 3;

/// The generic rank of the selected rows of `frame`, given the data's forward kinematics at the
/// analysed configuration (left as it was: the random samples use their own `Data`).
pub(crate) fn generic(
    model: &Model,
    data: &mut Data,
    frame: usize,
    rows: &[usize],
    scaling: Scaling,
    jt: &DMatrix<f64>,
    tol: Option<f64>,
) -> Result<Generic> {
    let n = model.dof();
    let mut rng = SplitMix64::new(0x5EED_0D1F);
    let mut samples = Vec::with_capacity(NEAR_SAMPLES + RANDOM_SAMPLES);
    let mut derivatives = Vec::with_capacity(NEAR_SAMPLES);
    let mut djac = Matrix6xX::zeros(n);
    let mut d = vec![0.0; n];
    let jt_max = linalg::singular_values(jt)?.first().copied().unwrap_or(0.0);
    for _ in 0..NEAR_SAMPLES {
        for x in d.iter_mut() {
            *x = 2.0 * rng.next_f64() - 1.0;
        }
        let norm = d
            .iter()
            .map(|x| x * x)
            .sum::<f64>()
            .sqrt()
            .max(f64::MIN_POSITIVE);
        d.iter_mut().for_each(|x| *x /= norm);
        // A unit-free step: prismatic entries are lengths (times L). J~ is linear in J, so
        // J~(q + delta C d) = J~ + delta D (dJ/dq . C d) C to first order.
        for (j, t) in model.joint_types.iter().enumerate() {
            if *t == JointType::Prismatic {
                d[j] *= scaling.length;
            }
        }
        frame_jacobian_dot_unchecked(model, data, &d, frame, Reference::World, &mut djac);
        let dj = scaling.unit_free(model, &djac, rows);
        let m = jt + &dj * NEAR_STEP;
        derivatives.push(dj);
        let (_, t) = rank(&m, tol)?;
        // Only growth of first order in the step is rank: where a null vector turns with q
        // (J~(q) c(q) = 0 at every q), (J~ + delta dJ~) c = O(delta^2) is not zero, and that
        // second-order singular value must not read as a rank the arm never has.
        let t = t.max(SECOND_ORDER * NEAR_STEP * NEAR_STEP * jt_max);
        samples.push((m, t));
    }
    let mut other = Data::new(model);
    let mut q = vec![0.0; n];
    let mut full = Matrix6xX::zeros(n);
    for _ in 0..RANDOM_SAMPLES {
        for (j, x) in q.iter_mut().enumerate() {
            let (lo, hi) = sample_range(model, j, scaling.length);
            *x = lo + (hi - lo) * rng.next_f64();
        }
        forward_kinematics_unchecked(model, &mut other, &q);
        frame_jacobian_unchecked(model, &other, frame, Reference::World, &mut full);
        let m = scaling.unit_free(model, &full, rows);
        let (_, t) = rank(&m, tol)?;
        samples.push((m, t));
    }
    let mut best = 0;
    for (m, t) in &samples {
        best = best.max(rank(m, Some(*t))?.0);
    }
    Ok(Generic {
        rank: best,
        samples,
        derivatives,
    })
}

/// Where random samples of joint `j` are drawn: its limits, or `[-pi, pi]` (revolute) /
/// `[-L, L]` (prismatic) where unlimited.
fn sample_range(model: &Model, j: usize, length: f64) -> (f64, f64) {
    let d = match model.joint_types[j] {
        JointType::Revolute => std::f64::consts::PI,
        JointType::Prismatic => length,
    };
    let (lo, hi) = (model.lower_limits[j], model.upper_limits[j]);
    (
        if lo.is_finite() { lo } else { -d },
        if hi.is_finite() { hi } else { d },
    )
}

/// Split the left null space `null` (r x m, orthonormal) of `J~` at a singular configuration
/// into the `lost` directions the singularity removes and the structural ones (see the report's
/// module docs): the leading left singular vectors of `[N^T D_i V]` (`kernel` = `V`, the null
/// space of `J~`; `derivatives` = `D_i`, directional derivatives of `J~`), mapped back by `N`,
/// and the remaining ones.
pub(crate) fn split_null_space(
    null: &DMatrix<f64>,
    kernel: &DMatrix<f64>,
    derivatives: &[DMatrix<f64>],
    lost: usize,
) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
    let m = null.ncols();
    let k = kernel.ncols();
    let mut b = DMatrix::zeros(m, k * derivatives.len());
    for (i, d) in derivatives.iter().enumerate() {
        b.columns_mut(i * k, k)
            .copy_from(&(null.transpose() * d * kernel));
    }
    let svd = linalg::svd_full(&b)?;
    let lost = lost.min(m);
    let w = &svd.u;
    Ok((null * w.columns(0, lost), null * w.columns(lost, m - lost)))
}
