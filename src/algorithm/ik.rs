//! Numeric inverse kinematics: damped least squares (Levenberg-Marquardt) on the pose error,
//! with joint limits, random restarts and an honest verdict when no solution is found.
//!
//! Residual (6, world axes, rows `[linear; angular]`): `e(q) = [p* - p(q); log(R* R(q)^T)]`, whose
//! derivative is `-J(q)` (the `World` frame Jacobian, 6 x n) to first order in `|e|`. Only the rows
//! chosen by [`IkAxes`] enter. Each iteration solves the n x n system
//! `(J^T J + lambda I) dq = J^T e` (Cholesky, in place) with the joints that sit at a limit and
//! are pushed out of it held fixed (an active set), takes a revolute joint that would leave its
//! limits to the same angle `2 pi` away when that is inside them, clamps the rest, and accepts
//! the step when the cost `F = |e|^2 / 2` decreases; the damping `lambda`
//! follows Nielsen's gain-ratio rule (`rho = actual / predicted decrease`: accepted steps scale
//! `lambda` by `max(1/3, 1 - (2 rho - 1)^3)`, rejected ones by `nu = 2, 4, 8, ...`), which makes
//! the method Gauss-Newton near a regular solution and gradient descent near singularities.
//!
//! An attempt ends when it converges (position and orientation errors under their tolerances),
//! reaches a stationary point of `F` on the box of limits (projected gradient `J^T e` vanishes),
//! stagnates, or uses its iterations. Then the solver restarts from a uniformly random `q` inside
//! the limits (a seedable SplitMix64 stream: the same seed gives the same answer). See
//! [`IkStatus`] for how the final verdict is decided. No allocation happens inside a solve;
//! [`IkWorkspace`] holds every buffer. [`ik_batch`] solves N targets in parallel, one `Data` and
//! one workspace per rayon task, each target with its own seed so results do not depend on the
//! split.
//!
//! Closed forms (every solution, for the arms that have one) live in [`super::ik_closed`].

use super::jacobian::{frame_jacobian_unchecked, Reference};
use super::kinematics::{forward_kinematics_unchecked, frame_placement};
use crate::data::Data;
use crate::error::{check_finite, Error, Result};
use crate::model::{JointType, Model};
use crate::spatial::SE3;
use nalgebra::{DMatrix, DVector, Matrix3, Matrix6, Matrix6xX, SymmetricEigen, Vector3, Vector6};
use rayon::prelude::*;
use std::f64::consts::PI;

pub use super::axes::TaskAxes as IkAxes;
use crate::linalg::{cholesky_in_place, cholesky_solve};
pub use crate::rng::SplitMix64;
pub use crate::spatial::log3;

/// Options of the numeric solver. Every field has a documented default ([`IkOptions::default`]).
#[derive(Debug, Clone, PartialEq)]
pub struct IkOptions {
    /// Iterations per attempt. Default 100.
    pub max_iterations: usize,
    /// Random restarts after the first attempt (the total is `restarts + 1`). Default 50.
    pub restarts: usize,
    /// Seed of the restarts' random starts. Default 0.
    pub seed: u64,
    /// Position tolerance, m (Euclidean norm of the selected linear rows). Default 1e-10.
    pub position_tolerance: f64,
    /// Orientation tolerance, rad (norm of the selected rows of `log(R* R^T)`). Default 1e-10.
    pub orientation_tolerance: f64,
    /// Which rows of the error to solve for. Default [`IkAxes::All`].
    pub axes: IkAxes,
    /// Keep every iterate inside the joint limits (projection). Default `true`. Unlimited joints
    /// are never constrained; their random starts are drawn in `[-pi, pi]` (revolute) or
    /// `[-1, 1]` m (prismatic).
    pub respect_limits: bool,
    /// Initial damping relative to `max(diag(J^T J))` (Nielsen's `tau`). Default 1e-3.
    pub initial_damping: f64,
    /// A least-squares minimum with a residual `|e|` above this is reported as
    /// [`IkStatus::Unreachable`] when no attempt converged. Default 1e-6.
    pub unreachable_residual: f64,
}

impl Default for IkOptions {
    fn default() -> Self {
        Self {
            max_iterations: 100,
            restarts: 50,
            seed: 0,
            position_tolerance: 1e-10,
            orientation_tolerance: 1e-10,
            axes: IkAxes::All,
            respect_limits: true,
            initial_damping: 1e-3,
            unreachable_residual: 1e-6,
        }
    }
}

impl IkOptions {
    /// Check the options (positive tolerances, at least one iteration, valid axes).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the option.
    pub fn check(&self) -> Result<()> {
        let bad = |what: &str, message: String| {
            Err(Error::InvalidParameter {
                what: what.into(),
                message,
            })
        };
        for (w, v) in [
            ("position_tolerance", self.position_tolerance),
            ("orientation_tolerance", self.orientation_tolerance),
            ("initial_damping", self.initial_damping),
            ("unreachable_residual", self.unreachable_residual),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(w, format!("{v} must be positive and finite"));
            }
        }
        if self.max_iterations == 0 {
            return bad("max_iterations", "must be at least 1".into());
        }
        self.axes.mask().map(|_| ())
    }
}

/// The verdict of a numeric solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IkStatus {
    /// Within both tolerances (on the selected rows) and inside the limits.
    Converged,
    /// No attempt converged, the best pose is not a least-squares minimum or is close to the
    /// target; more iterations or restarts may help.
    NotConverged,
    /// No solution: the target is beyond the chain's reach bound (the sum of its link lengths and
    /// prismatic travel), or every attempt ended at a least-squares minimum whose residual is
    /// above [`IkOptions::unreachable_residual`]. `q` is the best least-squares pose found.
    Unreachable,
    /// No attempt converged and the best pose is at a singularity of the selected rows of `J`
    /// (smallest to largest singular value below 1e-3) with a residual below
    /// [`IkOptions::unreachable_residual`]: a target on the workspace boundary.
    Singular,
}

impl IkStatus {
    /// `"converged"`, `"not_converged"`, `"unreachable"` or `"singular"`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Converged => "converged",
            Self::NotConverged => "not_converged",
            Self::Unreachable => "unreachable",
            Self::Singular => "singular",
        }
    }
}

/// What a solve reports besides `q` (which it writes into the caller's buffer).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkReport {
    /// The verdict.
    pub status: IkStatus,
    /// Iterations over all attempts.
    pub iterations: usize,
    /// Attempts made (1 + restarts used).
    pub attempts: usize,
    /// `|p* - p(q)|`, m, whatever the axes.
    pub position_error: f64,
    /// Rotation angle of `R* R(q)^T`, rad, whatever the axes.
    pub orientation_error: f64,
}

impl IkReport {
    /// Whether the solve converged.
    pub fn success(&self) -> bool {
        self.status == IkStatus::Converged
    }
}

/// A solve's result with its own `q` (the allocating wrappers return this).
#[derive(Debug, Clone, PartialEq)]
pub struct IkResult {
    /// The solution, or the best pose found (dof).
    pub q: Vec<f64>,
    /// Status, iterations and errors.
    pub report: IkReport,
}

/// Every buffer of a solve, sized once for a model (n = dof).
#[derive(Debug, Clone)]
pub struct IkWorkspace {
    /// (6 x n) world frame Jacobian at the current iterate.
    pub jacobian: Matrix6xX<f64>,
    /// (n x n) `J^T J` on the selected rows.
    jtj: DMatrix<f64>,
    /// (n x n) `J^T J + lambda I`, then its Cholesky factor.
    chol: DMatrix<f64>,
    /// (n) `J^T e`.
    g: DVector<f64>,
    /// (n) the step.
    dq: DVector<f64>,
    /// (n) current iterate, trial iterate, best pose.
    x: Vec<f64>,
    trial: Vec<f64>,
    best: Vec<f64>,
    /// Per-joint bounds used for projection and random starts.
    lo: Vec<f64>,
    hi: Vec<f64>,
}

impl IkWorkspace {
    /// Buffers for `model`.
    pub fn new(model: &Model) -> Self {
        let n = model.dof();
        Self {
            jacobian: Matrix6xX::zeros(n),
            jtj: DMatrix::zeros(n, n),
            chol: DMatrix::zeros(n, n),
            g: DVector::zeros(n),
            dq: DVector::zeros(n),
            x: vec![0.0; n],
            trial: vec![0.0; n],
            best: vec![0.0; n],
            lo: vec![0.0; n],
            hi: vec![0.0; n],
        }
    }
}

/// `e = [p* - p; log(R* R^T)]` (world axes) for `current = world_from_frame`.
#[inline]
fn pose_residual(target: &SE3, current: &SE3) -> Vector6<f64> {
    let dp = target.trans - current.trans;
    let w = log3(&(target.rot * current.rot.transpose()));
    Vector6::new(dp.x, dp.y, dp.z, w.x, w.y, w.z)
}

/// Norms of the selected linear and angular rows of `e`.
#[inline]
fn split_norms(e: &Vector6<f64>, mask: &[bool; 6]) -> (f64, f64) {
    let mut p = 0.0;
    let mut o = 0.0;
    for i in 0..3 {
        if mask[i] {
            p += e[i] * e[i];
        }
        if mask[i + 3] {
            o += e[i + 3] * e[i + 3];
        }
    }
    (p.sqrt(), o.sqrt())
}

/// An upper bound on the distance from the chain's first joint origin to the frame origin:
/// link lengths between consecutive joint origins plus prismatic travel (`inf` when a
/// prismatic joint is unlimited). Returns `(anchor, bound)` in world coordinates.
pub fn reach_bound(model: &Model, frame: usize) -> (Vector3<f64>, f64) {
    let f = &model.frames[frame];
    let Some(last) = f.parent else {
        return (f.placement.trans, 0.0);
    };
    let mut bound = f.placement.trans.norm();
    let mut k = last;
    loop {
        if model.joint_types[k] == JointType::Prismatic {
            bound += model.lower_limits[k].abs().max(model.upper_limits[k].abs());
        }
        match model.parents[k] {
            Some(p) => {
                bound += model.joint_placements[k].trans.norm();
                k = p;
            }
            None => return (model.joint_placements[k].trans, bound),
        }
    }
}

/// Numeric IK of frame `frame` to `target` (`world_from_frame`), from `q0` (or a random start
/// when `None`); writes the solution (or the best pose) into `q_out` (dof). Checks every input.
///
/// # Errors
/// [`Error::InvalidParameter`] for a frame index out of range,
/// a target whose rotation block is not a rotation, or bad options;
/// [`Error::SizeMismatch`] / [`Error::NonFinite`]
/// for a bad `q0` or target; [`Error::Interrupted`] on Ctrl-C. Not
/// finding a solution is not an error: see [`IkStatus`].
///
/// # Example
/// ```
/// use denavit::algorithm::ik::{ik, IkOptions, IkStatus};
/// let model = denavit::models::puma560().unwrap();
/// let mut data = denavit::Data::new(&model);
/// let q = [0.3, 0.5, -0.8, 0.4, 0.6, -0.2];
/// denavit::algorithm::forward_kinematics(&model, &mut data, &q).unwrap();
/// let target = denavit::algorithm::frame_placement(&model, &data, model.end_effector());
/// let r = ik(&model, &mut data, &target, None, model.end_effector(), &IkOptions::default()).unwrap();
/// assert_eq!(r.report.status, IkStatus::Converged);
/// assert!(r.report.position_error < 1e-10 && r.report.orientation_error < 1e-10);
/// ```
pub fn ik(
    model: &Model,
    data: &mut Data,
    target: &SE3,
    q0: Option<&[f64]>,
    frame: usize,
    options: &IkOptions,
) -> Result<IkResult> {
    let mut ws = IkWorkspace::new(model);
    let mut q = vec![0.0; model.dof()];
    let problem = IkProblem::new(target, q0, frame, options);
    let report = ik_solve_into(model, data, &mut ws, &problem, &mut q)?;
    Ok(IkResult { q, report })
}

/// One numeric IK problem: frame `frame` to `target` (`world_from_frame`) from `q0` (a random
/// start when `None`), with `options`; `stream` selects an independent random stream for the
/// restarts (batches use the target's index; [`IkProblem::new`] takes 0).
#[derive(Debug, Clone, Copy)]
pub struct IkProblem<'a> {
    /// Where the frame should be (`world_from_frame`).
    pub target: &'a SE3,
    /// The first attempt's start (dof), or `None` for a random one.
    pub q0: Option<&'a [f64]>,
    /// The frame to place.
    pub frame: usize,
    /// Solver options.
    pub options: &'a IkOptions,
    /// Random stream of the restarts.
    pub stream: u64,
}

impl<'a> IkProblem<'a> {
    /// The problem on random stream 0.
    pub fn new(
        target: &'a SE3,
        q0: Option<&'a [f64]>,
        frame: usize,
        options: &'a IkOptions,
    ) -> Self {
        Self {
            target,
            q0,
            frame,
            options,
            stream: 0,
        }
    }
}

/// [`ik`] with a caller-held workspace and output buffer (no allocation). `stream` selects an
/// independent random stream for the restarts (batches use the target's index). The argument
/// list of [`ik_solve_into`], kept for existing callers.
///
/// # Errors
/// As [`ik_solve_into`].
#[allow(clippy::too_many_arguments)] // public signature kept; new code calls ik_solve_into
pub fn ik_into(
    model: &Model,
    data: &mut Data,
    ws: &mut IkWorkspace,
    target: &SE3,
    q0: Option<&[f64]>,
    frame: usize,
    options: &IkOptions,
    stream: u64,
    q_out: &mut [f64],
) -> Result<IkReport> {
    let problem = IkProblem {
        target,
        q0,
        frame,
        options,
        stream,
    };
    ik_solve_into(model, data, ws, &problem, q_out)
}

/// [`ik`] of `problem` with a caller-held workspace and output buffer (no allocation).
///
/// # Errors
/// As [`ik`]; [`Error::SizeMismatch`] when `q_out` is not of length dof.
pub fn ik_solve_into(
    model: &Model,
    data: &mut Data,
    ws: &mut IkWorkspace,
    problem: &IkProblem,
    q_out: &mut [f64],
) -> Result<IkReport> {
    let IkProblem {
        target,
        q0,
        frame,
        options,
        ..
    } = *problem;
    check_inputs(model, target, q0, frame, options)?;
    if q_out.len() != model.dof() {
        return Err(Error::SizeMismatch {
            what: "q_out".into(),
            expected: model.dof(),
            got: q_out.len(),
        });
    }
    let mask = options.axes.mask()?;
    // An interrupted solve (Ctrl-C between restarts) is an error, not a result: the caller
    // must not go on (e.g. to `ik_explain`'s second solve) as if the restarts had run.
    let stop = crate::parallel::Interrupt::new();
    let report = ik_solve_unchecked(model, data, ws, problem, &mask, q_out);
    stop.check()?;
    Ok(report)
}

fn check_inputs(
    model: &Model,
    target: &SE3,
    q0: Option<&[f64]>,
    frame: usize,
    options: &IkOptions,
) -> Result<()> {
    super::jacobian::check_frame(model, frame)?;
    check_finite("target", target.rot.as_slice())?;
    check_finite("target", target.trans.as_slice())?;
    if (target.rot.transpose() * target.rot - Matrix3::identity()).amax() > 1e-6
        || target.rot.determinant() < 0.0
    {
        return Err(Error::InvalidParameter {
            what: "target".into(),
            message: "the rotation block is not a rotation matrix".into(),
        });
    }
    if let Some(q) = q0 {
        model.check_q("q0", q)?;
    }
    options.check()
}

/// FK at `q` and the selected residual.
#[inline]
fn evaluate(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: usize,
    target: &SE3,
    mask: &[bool; 6],
) -> Vector6<f64> {
    forward_kinematics_unchecked(model, data, q);
    let cur = frame_placement(model, data, frame);
    let mut e = pose_residual(target, &cur);
    for i in 0..6 {
        if !mask[i] {
            e[i] = 0.0;
        }
    }
    e
}

/// `J^T J` and `J^T e` on the selected rows (unselected rows of `e` are already zero).
fn normal_equations(ws: &mut IkWorkspace, mask: &[bool; 6], e: &Vector6<f64>) {
    let n = ws.jacobian.ncols();
    for i in 0..6 {
        if !mask[i] {
            ws.jacobian.row_mut(i).fill(0.0);
        }
    }
    for a in 0..n {
        let ca = ws.jacobian.column(a);
        ws.g[a] = ca.dot(e);
        for b in a..n {
            let v = ca.dot(&ws.jacobian.column(b));
            ws.jtj[(a, b)] = v;
            ws.jtj[(b, a)] = v;
        }
    }
}

/// Projected gradient inf-norm: components that push into an active bound do not count.
fn projected_gradient(ws: &IkWorkspace, x: &[f64]) -> f64 {
    let mut m: f64 = 0.0;
    for i in 0..x.len() {
        let gi = ws.g[i];
        let blocked = (gi < 0.0 && x[i] <= ws.lo[i]) || (gi > 0.0 && x[i] >= ws.hi[i]);
        if !blocked {
            m = m.max(gi.abs());
        }
    }
    m
}

/// How an attempt ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum End {
    Converged,
    Stationary,
    Stalled,
    /// Ctrl-C (the caller reports [`Error::Interrupted`], not this attempt's pose).
    Interrupted,
}

/// How long an attempt may run: its iterations, and whether it gives up on stagnation.
#[derive(Debug, Clone, Copy)]
struct Budget {
    max_iter: usize,
    stall_check: bool,
}

/// One LM attempt from `ws.x`; leaves the final iterate in `ws.x`. Returns how it ended, the
/// iterations used and the final cost.
fn attempt(
    model: &Model,
    data: &mut Data,
    ws: &mut IkWorkspace,
    problem: &IkProblem,
    mask: &[bool; 6],
    budget: Budget,
    stop: &crate::parallel::Interrupt,
) -> (End, usize, f64) {
    let (target, frame, opt) = (problem.target, problem.frame, problem.options);
    let Budget {
        max_iter,
        stall_check,
    } = budget;
    let n = model.dof();
    let mut e = evaluate(model, data, &ws.x, frame, target, mask);
    let converged = |e: &Vector6<f64>| {
        let (p, o) = split_norms(e, mask);
        p <= opt.position_tolerance && o <= opt.orientation_tolerance
    };
    let mut f = 0.5 * e.norm_squared();
    if converged(&e) {
        return (End::Converged, 0, f);
    }
    frame_jacobian_unchecked(model, data, frame, Reference::World, &mut ws.jacobian);
    normal_equations(ws, mask, &e);
    let max_diag = (0..n)
        .map(|i| ws.jtj[(i, i)])
        .fold(0.0, f64::max)
        .max(1e-12);
    let mut lambda = opt.initial_damping * max_diag;
    let mut nu = 2.0;
    let mut f_check = f;
    for it in 1..=max_iter {
        // one attempt may run for seconds (a huge max_iterations, a long chain): Ctrl-C is
        // seen every iteration (an atomic load; the host's hook at most every 20 ms)
        if stop.poll().is_err() {
            return (End::Interrupted, it - 1, f);
        }
        if projected_gradient(ws, &ws.x) <= 1e-14 * (1.0 + e.norm()) {
            return (End::Stationary, it - 1, f);
        }
        // Active set: a joint at a bound whose descent direction (+g) points out of the box is
        // held fixed, so the step of the others accounts for it (projected Newton).
        ws.chol.copy_from(&ws.jtj);
        ws.dq.copy_from(&ws.g);
        for i in 0..n {
            let gi = ws.g[i];
            if (gi < 0.0 && ws.x[i] <= ws.lo[i]) || (gi > 0.0 && ws.x[i] >= ws.hi[i]) {
                ws.chol.row_mut(i).fill(0.0);
                ws.chol.column_mut(i).fill(0.0);
                ws.chol[(i, i)] = 1.0;
                ws.dq[i] = 0.0;
            } else {
                ws.chol[(i, i)] += lambda;
            }
        }
        if !cholesky_in_place(&mut ws.chol) {
            lambda = lambda * 10.0 + 1e-12;
            continue;
        }
        cholesky_solve(&ws.chol, &mut ws.dq);
        let mut step2 = 0.0;
        let mut x2 = 0.0;
        for i in 0..n {
            let t = ws.x[i] + ws.dq[i];
            if t < ws.lo[i] || t > ws.hi[i] {
                // A revolute joint may reach the same angle 2 pi away inside its limits: same
                // pose, same predicted decrease, no clamping.
                let wrapped = if model.joint_types[i] == JointType::Revolute {
                    [t - 2.0 * PI, t + 2.0 * PI]
                        .into_iter()
                        .find(|w| *w >= ws.lo[i] && *w <= ws.hi[i])
                } else {
                    None
                };
                match wrapped {
                    Some(w) => ws.trial[i] = w,
                    None => {
                        let c = t.clamp(ws.lo[i], ws.hi[i]);
                        ws.trial[i] = c;
                        ws.dq[i] = c - ws.x[i];
                    }
                }
            } else {
                ws.trial[i] = t;
            }
            step2 += ws.dq[i] * ws.dq[i];
            x2 += ws.x[i] * ws.x[i];
        }
        if step2.sqrt() <= 1e-15 * (1.0 + x2.sqrt()) {
            return (End::Stationary, it, f);
        }
        // Predicted decrease of the linear model for the projected step.
        let mut pred = 0.0;
        for a in 0..n {
            let mut adq = 0.0;
            for b in 0..n {
                adq += ws.jtj[(a, b)] * ws.dq[b];
            }
            pred += ws.dq[a] * (ws.g[a] - 0.5 * adq);
        }
        let e_new = evaluate(model, data, &ws.trial, frame, target, mask);
        let f_new = 0.5 * e_new.norm_squared();
        let rho = if pred > 0.0 { (f - f_new) / pred } else { -1.0 };
        if f_new < f {
            std::mem::swap(&mut ws.x, &mut ws.trial);
            e = e_new;
            f = f_new;
            if converged(&e) {
                return (End::Converged, it, f);
            }
            frame_jacobian_unchecked(model, data, frame, Reference::World, &mut ws.jacobian);
            normal_equations(ws, mask, &e);
            if rho > 0.0 {
                lambda *= (1.0 - (2.0 * rho - 1.0).powi(3)).max(1.0 / 3.0);
            }
            nu = 2.0;
            lambda = lambda.max(1e-15 * max_diag);
        } else {
            lambda *= nu;
            nu *= 2.0;
            if lambda > 1e16 * max_diag {
                return (End::Stationary, it, f);
            }
        }
        // Stagnation: less than a 25 % decrease of the cost in 20 iterations, far from converged.
        if stall_check && it % 20 == 0 {
            if f > 0.75 * f_check {
                return (End::Stalled, it, f);
            }
            f_check = f;
        }
    }
    (End::Stalled, max_iter, f)
}

/// [`ik_into`] without the checks: `mask` from `options.axes`, `q0` of length dof and finite,
/// `frame` valid, `q_out` of length dof. The argument list of [`ik_solve_unchecked`], kept for
/// existing callers.
#[allow(clippy::too_many_arguments)] // public signature kept; new code calls ik_solve_unchecked
pub fn ik_unchecked(
    model: &Model,
    data: &mut Data,
    ws: &mut IkWorkspace,
    target: &SE3,
    q0: Option<&[f64]>,
    frame: usize,
    options: &IkOptions,
    mask: &[bool; 6],
    stream: u64,
    q_out: &mut [f64],
) -> IkReport {
    let problem = IkProblem {
        target,
        q0,
        frame,
        options,
        stream,
    };
    ik_solve_unchecked(model, data, ws, &problem, mask, q_out)
}

/// [`ik_solve_into`] without the checks: `mask` from `problem.options.axes`, `problem.q0` of
/// length dof and finite, `problem.frame` valid, `q_out` of length dof.
pub fn ik_solve_unchecked(
    model: &Model,
    data: &mut Data,
    ws: &mut IkWorkspace,
    problem: &IkProblem,
    mask: &[bool; 6],
    q_out: &mut [f64],
) -> IkReport {
    let IkProblem {
        target,
        q0,
        frame,
        options,
        stream,
    } = *problem;
    let n = model.dof();
    for i in 0..n {
        if options.respect_limits {
            ws.lo[i] = model.lower_limits[i];
            ws.hi[i] = model.upper_limits[i];
        } else {
            ws.lo[i] = f64::NEG_INFINITY;
            ws.hi[i] = f64::INFINITY;
        }
    }
    let mut rng = SplitMix64::new(options.seed ^ stream.wrapping_mul(0xD1B5_4A32_D192_ED03));
    let mut random_start = |ws: &mut IkWorkspace| {
        for i in 0..n {
            let default = if model.joint_types[i] == JointType::Revolute {
                PI
            } else {
                1.0
            };
            let (lo, hi) = match (ws.lo[i].is_finite(), ws.hi[i].is_finite()) {
                (true, true) => (ws.lo[i], ws.hi[i]),
                (true, false) => (ws.lo[i], ws.lo[i] + 2.0 * default),
                (false, true) => (ws.hi[i] - 2.0 * default, ws.hi[i]),
                (false, false) => (-default, default),
            };
            ws.x[i] = lo + (hi - lo) * rng.next_f64();
        }
    };
    match q0 {
        Some(q) => {
            for i in 0..n {
                ws.x[i] = q[i].clamp(ws.lo[i], ws.hi[i]);
            }
        }
        None => random_start(ws),
    }
    // Beyond the reach bound no start can succeed: one attempt finds the least-squares pose.
    let (anchor, bound) = reach_bound(model, frame);
    let beyond_reach = mask[0]
        && mask[1]
        && mask[2]
        && (target.trans - anchor).norm() > bound * (1.0 + 1e-9) + 1e-12;
    let restarts = if beyond_reach { 0 } else { options.restarts };
    let mut iterations = 0;
    let mut attempts = 0;
    let mut best_f = f64::INFINITY;
    let mut best_end = End::Stalled;
    let mut converged = false;
    let mut interrupted = false;
    let stop = crate::parallel::Interrupt::new();
    for a in 0..=restarts {
        if a > 0 {
            // Ctrl-C between attempts: the caller sees the interruption (Interrupt::check)
            if stop.poll().is_err() {
                break;
            }
            random_start(ws);
        }
        attempts += 1;
        let budget = Budget {
            max_iter: options.max_iterations,
            stall_check: true,
        };
        let (end, its, f) = attempt(model, data, ws, problem, mask, budget, &stop);
        iterations += its;
        if end == End::Interrupted {
            interrupted = true;
            break;
        }
        if f < best_f || end == End::Converged {
            best_f = f;
            best_end = end;
            ws.best.copy_from_slice(&ws.x);
        }
        if end == End::Converged {
            converged = true;
            break;
        }
    }
    // Polish the best pose down to its least-squares minimum so that the reported pose and the
    // verdict are the minimum's, not wherever an attempt stalled.
    if !converged && !interrupted && best_end == End::Stalled {
        ws.x.copy_from_slice(&ws.best);
        let budget = Budget {
            max_iter: options.max_iterations.saturating_mul(10),
            stall_check: false,
        };
        let (end, its, f) = attempt(model, data, ws, problem, mask, budget, &stop);
        iterations += its;
        if f <= best_f {
            best_f = f;
            best_end = end;
            ws.best.copy_from_slice(&ws.x);
        }
        converged = end == End::Converged;
    }
    q_out.copy_from_slice(&ws.best);
    forward_kinematics_unchecked(model, data, q_out);
    let cur = frame_placement(model, data, frame);
    let position_error = (target.trans - cur.trans).norm();
    let orientation_error = super::ik_closed::rotation_angle(&cur.rot, &target.rot);
    let residual = (2.0 * best_f).sqrt();
    let status = if converged {
        IkStatus::Converged
    } else if beyond_reach
        || (residual > options.unreachable_residual
            && (best_end == End::Stationary
                || relative_gradient(model, data, ws, target, frame, mask) < 1e-6))
    {
        IkStatus::Unreachable
    } else if residual <= options.unreachable_residual
        && selected_condition(model, data, ws, frame, mask) < 1e-3
    {
        IkStatus::Singular
    } else {
        IkStatus::NotConverged
    };
    IkReport {
        status,
        iterations,
        attempts,
        position_error,
        orientation_error,
    }
}

/// First-order optimality at the pose in `ws.best` (FK already in `data`): the projected
/// gradient `|J^T e|_inf` over `max_j |J_j| |e|`, 0 at a least-squares minimum.
fn relative_gradient(
    model: &Model,
    data: &mut Data,
    ws: &mut IkWorkspace,
    target: &SE3,
    frame: usize,
    mask: &[bool; 6],
) -> f64 {
    let e = evaluate(model, data, &ws.best, frame, target, mask);
    frame_jacobian_unchecked(model, data, frame, Reference::World, &mut ws.jacobian);
    normal_equations(ws, mask, &e);
    let jmax = (0..model.dof())
        .map(|i| ws.jtj[(i, i)])
        .fold(0.0, f64::max)
        .sqrt();
    let denom = jmax * e.norm();
    if denom == 0.0 {
        return 0.0;
    }
    projected_gradient(ws, &ws.best) / denom
}

/// Smallest over largest singular value of the selected rows of `J` at the FK in `data`.
fn selected_condition(
    model: &Model,
    data: &Data,
    ws: &mut IkWorkspace,
    frame: usize,
    mask: &[bool; 6],
) -> f64 {
    frame_jacobian_unchecked(model, data, frame, Reference::World, &mut ws.jacobian);
    let mut m: Matrix6<f64> = &ws.jacobian * ws.jacobian.transpose();
    let k = mask.iter().filter(|x| **x).count().min(model.dof());
    for i in 0..6 {
        if !mask[i] {
            m.row_mut(i).fill(0.0);
            m.column_mut(i).fill(0.0);
        }
    }
    let mut ev: [f64; 6] = SymmetricEigen::new(m).eigenvalues.into();
    ev.sort_by(|a, b| b.total_cmp(a));
    let max = ev[0].max(0.0).sqrt();
    if max == 0.0 || k == 0 {
        return 0.0;
    }
    ev[k - 1].max(0.0).sqrt() / max
}

/// Check the inputs of an [`ik_batch`] without solving anything: the frame, the options,
/// every target (finite, a proper rotation; the error names the row) and `q0` (dof or
/// N x dof, finite). Returns whether `q0` holds one start per target.
///
/// # Errors
/// [`Error::SizeMismatch`] when `q0` is neither one start nor one per target, [`Error::NonFinite`]
/// for a non-finite `q0`, [`Error::InvalidParameter`] for a frame out of range or bad options, and
/// a target's errors as [`ik`] (naming the row).
pub fn check_batch(
    model: &Model,
    targets: &[SE3],
    q0: Option<&[f64]>,
    frame: usize,
    options: &IkOptions,
) -> Result<bool> {
    let n = model.dof();
    let per_target = match q0 {
        None => false,
        Some(q) if q.len() == n => false,
        Some(q) if q.len() == n * targets.len() => true,
        Some(q) => {
            return Err(Error::SizeMismatch {
                what: "q0".into(),
                expected: n * targets.len(),
                got: q.len(),
            })
        }
    };
    if let Some(q) = q0 {
        check_finite("q0", q)?;
    }
    super::jacobian::check_frame(model, frame)?;
    options.check()?;
    for (i, t) in targets.iter().enumerate() {
        check_inputs(model, t, None, frame, options).map_err(|e| e.in_row(i))?;
    }
    Ok(per_target)
}

/// [`ik`] on N targets in parallel (rayon; one `Data` and one [`IkWorkspace`] per task). `q0`
/// is one start for all (dof), one per target (N x dof, row-major), or `None` (random starts).
/// Target `i` uses random stream `i`, so results do not depend on the thread count.
///
/// # Errors
/// As [`ik`] for each target; [`Error::SizeMismatch`] when `q0` is
/// neither one start nor one per target.
pub fn ik_batch(
    model: &Model,
    targets: &[SE3],
    q0: Option<&[f64]>,
    frame: usize,
    options: &IkOptions,
) -> Result<Vec<IkResult>> {
    ik_batch_from(model, targets, q0, frame, options, 0)
}

/// [`ik_batch`] on a slice of a larger batch that starts at target `first`: target `i` of the
/// slice uses random stream `first + i`, so solving a batch in consecutive slices (to report
/// progress between them) gives exactly the results of one [`ik_batch`] call.
///
/// # Errors
/// As [`ik_batch`].
pub fn ik_batch_from(
    model: &Model,
    targets: &[SE3],
    q0: Option<&[f64]>,
    frame: usize,
    options: &IkOptions,
    first: usize,
) -> Result<Vec<IkResult>> {
    let per_target = check_batch(model, targets, q0, frame, options)?;
    let mask = options.axes.mask()?;
    let stop = crate::parallel::Interrupt::new();
    let rows = Rows {
        targets,
        q0,
        per_target,
        frame,
        options,
        first,
    };
    let results = stop.watch(|| crate::parallel::install(|| ik_rows(model, &rows, &mask)));
    stop.check()?;
    Ok(results)
}

/// A checked batch: the targets, their start(s) (`per_target`: one row of `q0` each), and the
/// index of the first target in the whole batch (its random stream).
struct Rows<'a> {
    targets: &'a [SE3],
    q0: Option<&'a [f64]>,
    per_target: bool,
    frame: usize,
    options: &'a IkOptions,
    first: usize,
}

fn ik_rows(model: &Model, rows: &Rows, mask: &[bool; 6]) -> Vec<IkResult> {
    let n = model.dof();
    let Rows {
        targets,
        q0,
        per_target,
        frame,
        options,
        first,
    } = *rows;
    targets
        .par_iter()
        .enumerate()
        .map_init(
            || (Data::new(model), IkWorkspace::new(model)),
            |(data, ws), (i, t)| {
                let start = q0.map(|q| {
                    if per_target {
                        &q[i * n..(i + 1) * n]
                    } else {
                        q
                    }
                });
                let mut q = vec![0.0; n];
                let problem = IkProblem {
                    target: t,
                    q0: start,
                    frame,
                    options,
                    stream: (first + i) as u64,
                };
                let report = ik_solve_unchecked(model, data, ws, &problem, mask, &mut q);
                IkResult { q, report }
            },
        )
        .collect()
}
