//! Closed-form inverse kinematics from the model's geometry (IK-Geo style): every solution of
//! `world_from_frame(q) = target` for a six-joint chain, found from the joint axes as lines in
//! space, never from a DH table (the same arm as standard DH, modified DH or URDF gives the same
//! solutions).
//!
//! - [`geometry`]: the chain from the root to `frame` as six lines at the reference pose
//!   (locked joints and joints off the chain folded into fixed placements), axis intersections
//!   and parallels with tolerances relative to the arm's size.
//! - [`subproblems`]: Paden-Kahan subproblems 1-4 with least-squares, continuum and
//!   double-root flags, and a real quartic solver.
//! - [`families`]: the solvers (spherical wrist at either end with any of the closed-form
//!   shoulder geometries, prismatic third joint included; three parallel axes, the UR family).
//! - [`general`]: every other six-revolute chain (the general 6R, and pairs of meeting or
//!   parallel axes in no family) by the Raghavan-Roth / Manocha-Canny elimination to a 24 x 24
//!   eigenproblem, at most 16 solutions; `solver` then names the structure found,
//!   `"two_intersecting"`, `"two_parallel"` or `"general_6r"` ([`Family::name_on`]).
//!
//! [`ik_all`] then polishes every candidate by Newton steps on the chain to `1e-12` (relative),
//! removes duplicates, shifts revolute angles by `2 pi` into the limits where that helps and
//! decides the status: `Singular` when two branches meet or a family of solutions exists
//! ([`FreeFamily`]: which joints move, the family's tangent, the combination that stays fixed),
//! `Unreachable` when no candidate reaches the target.
//!
//! Not here: the DH-table closed forms for PPP and planar 2R arms ([`super::ik_closed`]), and
//! numeric IK ([`super::ik`]).

pub mod families;
pub mod general;
pub mod geometry;
pub mod subproblems;

use self::families::{classify, solve, Family, FreeKind};
use self::geometry::Chain;
use super::ik_closed::ClosedFormStatus;
use crate::data::Data;
use crate::error::{check_finite, Error, Result};
use crate::model::{JointType, Model};
use crate::spatial::SE3;
use nalgebra::{Matrix3, Rotation3, Vector6};
use std::f64::consts::PI;

/// Options of [`ik_all`]: joints held fixed and the values of the joints off the chain.
#[derive(Debug, Clone, Default)]
pub struct IkAllOptions {
    /// `(joint index, value)`: chain joints fixed at a value (for chains of more than six).
    pub locked: Vec<(usize, f64)>,
    /// (dof) values of the joints off the chain (fingers) in every solution; zeros when `None`.
    pub q_rest: Option<Vec<f64>>,
}

/// A one-parameter family of solutions at a singular target.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeFamily {
    /// `"wrist"` or `"shoulder"`.
    pub kind: &'static str,
    /// Model joint indices that move along the family.
    pub joints: Vec<usize>,
    /// (dof) unit tangent of the family at the first solution: `q + t direction` keeps the pose
    /// to first order (exactly for a spherical wrist).
    pub direction: Vec<f64>,
    /// For two joints, the combination that stays fixed, e.g. `"q4 + q6"` (1-based joint
    /// numbers of the full `q`); otherwise the free joint, e.g. `"q6"`.
    pub combination: String,
    /// For two joints, the value of `combination` on the first solution (rad, mod 2 pi).
    pub value: Option<f64>,
    /// A sentence saying the same.
    pub text: String,
}

/// Every solution of [`ik_all`].
#[derive(Debug, Clone, PartialEq)]
pub struct IkAllResult {
    /// (k) solutions, each a full `q` (dof); joints off the chain at `q_rest`, locked joints at
    /// their values.
    pub solutions: Vec<Vec<f64>>,
    /// (k) whether each solution is inside every joint limit.
    pub within_limits: Vec<bool>,
    /// Ok, singular or unreachable.
    pub status: ClosedFormStatus,
    /// The family solved: `"spherical_wrist"`, `"three_parallel"`, or for the general-6R
    /// elimination the structure found: `"two_intersecting"` (two successive axes meet),
    /// `"two_parallel"` (two successive axes parallel) or `"general_6r"` ([`Family::name_on`]).
    pub solver: &'static str,
    /// The free family at a singular target that has one.
    pub free: Option<FreeFamily>,
    /// A sentence on the singularity or on why the target is unreachable; empty when ok.
    pub detail: String,
}

/// [`IkAllResult`] with the solutions flat: row `i` of the (k, dof) row-major `solutions` is
/// solution `i`.
#[derive(Debug, Clone, PartialEq)]
pub struct IkAllFlat {
    /// Joints per solution (the model's dof).
    pub dof: usize,
    /// (k * dof) the solutions, row-major.
    pub solutions: Vec<f64>,
    /// (k) whether each solution is inside every joint limit.
    pub within_limits: Vec<bool>,
    /// Ok, singular or unreachable.
    pub status: ClosedFormStatus,
    /// As [`IkAllResult::solver`].
    pub solver: &'static str,
    /// As [`IkAllResult::free`].
    pub free: Option<FreeFamily>,
    /// As [`IkAllResult::detail`].
    pub detail: String,
}

impl IkAllFlat {
    /// The number of solutions `k`.
    pub fn len(&self) -> usize {
        self.within_limits.len()
    }

    /// Whether there is no solution.
    pub fn is_empty(&self) -> bool {
        self.within_limits.is_empty()
    }

    /// The same with one `Vec` per solution.
    pub fn into_result(self) -> IkAllResult {
        let n = self.dof.max(1);
        IkAllResult {
            solutions: self
                .solutions
                .chunks_exact(n)
                .map(|r| r[..self.dof].to_vec())
                .collect(),
            within_limits: self.within_limits,
            status: self.status,
            solver: self.solver,
            free: self.free,
            detail: self.detail,
        }
    }
}

/// Which family the chain to `frame` belongs to (with `opts`' locked joints), or an error
/// naming the geometry when no closed form here applies.
pub fn ik_all_family(
    model: &Model,
    data: &mut Data,
    frame: usize,
    opts: &IkAllOptions,
) -> Result<(Chain, Family)> {
    let chain = Chain::extract(model, data, frame, &opts.locked, opts.q_rest.as_deref())?;
    let fam = classify(&chain).ok_or_else(|| Error::InvalidParameter {
        what: format!("robot '{}' for closed-form IK", model.name),
        message: format!(
            "no closed form for this geometry: {}; the closed forms cover a spherical wrist at either end (with axes 2 || 3, 1 meeting 2, 2 meeting 3 or 1 || 2 before it, or joint 3 prismatic after 1 meeting 2), three parallel axes (2, 3, 4 or 3, 4, 5) and six revolute joints whose general-6R elimination does not degenerate; use the numeric ik",
            describe(&chain)
        ),
    })?;
    Ok((chain, fam))
}

/// Which pairs of successive axes meet or are parallel, in words.
fn describe(c: &Chain) -> String {
    let mut s = Vec::new();
    for i in 0..5 {
        if c.parallel(i, i + 1) {
            s.push(format!("{} || {}", i + 1, i + 2));
        } else if c.intersection(i, i + 1).is_some() {
            s.push(format!("{} meets {}", i + 1, i + 2));
        }
    }
    let kinds: String = c
        .kinds
        .iter()
        .map(|k| if *k == JointType::Revolute { 'R' } else { 'P' })
        .collect();
    if s.is_empty() {
        format!("{kinds}, no successive axes meet or are parallel (a general 6R)")
    } else {
        format!("{kinds}, axes {}", s.join(", "))
    }
}

/// Closed-form IK by subproblem decomposition: every `q` with `world_from_frame(q) = target`
/// for the six free joints on the chain from the root to `frame` (see the module docs).
///
/// # Example
/// ```
/// use denavit::algorithm::ik_geo::{ik_all, IkAllOptions};
/// let model = denavit::models::ur5().unwrap();
/// let mut data = denavit::Data::new(&model);
/// let q = [0.3, -1.0, 1.2, -0.4, 0.8, 0.5];
/// denavit::algorithm::forward_kinematics(&model, &mut data, &q).unwrap();
/// let target = denavit::algorithm::frame_placement(&model, &data, model.end_effector());
/// let r = ik_all(&model, &mut data, &target, model.end_effector(), &IkAllOptions::default()).unwrap();
/// assert_eq!((r.solver, r.solutions.len()), ("three_parallel", 8));
/// ```
pub fn ik_all(
    model: &Model,
    data: &mut Data,
    target: &SE3,
    frame: usize,
    opts: &IkAllOptions,
) -> Result<IkAllResult> {
    check_finite("target", target.rot.as_slice())?;
    check_finite("target", target.trans.as_slice())?;
    let (chain, fam) = ik_all_family(model, data, frame, opts)?;
    ik_all_on(model, &chain, fam, target)
}

/// [`ik_all`] on a chain and family already found by [`ik_all_family`] (for callers that solve
/// many targets on one chain).
pub fn ik_all_on(model: &Model, chain: &Chain, fam: Family, target: &SE3) -> Result<IkAllResult> {
    ik_all_on_flat(model, chain, fam, target).map(IkAllFlat::into_result)
}

/// [`ik_all_on`] with the solutions in one row-major buffer (one allocation per target; what
/// the Python binding copies into its array).
pub fn ik_all_on_flat(
    model: &Model,
    chain: &Chain,
    fam: Family,
    target: &SE3,
) -> Result<IkAllFlat> {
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
    let raw = solve(chain, fam, target);
    finish(model, chain, fam, target, raw)
}

/// Pose error `[p* - p; log(R* R^T)]`, world frame.
fn pose_error(t: &SE3, x: &SE3) -> Vector6<f64> {
    let ep = t.trans - x.trans;
    let r = t.rot * x.rot.transpose();
    // small angles from the skew part (acos of the trace loses half the digits)
    let v = 0.5
        * nalgebra::Vector3::new(
            r[(2, 1)] - r[(1, 2)],
            r[(0, 2)] - r[(2, 0)],
            r[(1, 0)] - r[(0, 1)],
        );
    let s = v.norm();
    let er = if r.trace() > 1.0 {
        if s < 1e-4 {
            // asin(s) / s = 1 + s^2 / 6 + 3 s^4 / 40 + ...: the cut series is exact in f64 here
            // (every verified candidate lands in this branch; no libm call)
            v * (1.0 + s * s / 6.0)
        } else {
            v * (s.min(1.0).asin() / s)
        }
    } else {
        Rotation3::from_matrix_unchecked(r).scaled_axis()
    };
    Vector6::new(ep.x, ep.y, ep.z, er.x, er.y, er.z)
}

/// Newton steps on the chain until the pose error is below `1e-12` (relative to the arm's
/// size for the position); returns whether it got there within `1e-9`.
fn polish(c: &Chain, t: &SE3, q: &mut [f64; 6]) -> bool {
    let tol = |e: &Vector6<f64>| {
        let p = e.fixed_rows::<3>(0).norm() / c.scale;
        let r = e.fixed_rows::<3>(3).norm();
        p.max(r)
    };
    let mut err = f64::INFINITY;
    let mut last = f64::INFINITY;
    for it in 0..10 {
        // the cheap FK first: exact closed forms stop here, near-ideal geometries after one step
        let e = pose_error(t, &c.fk(q));
        err = tol(&e);
        if err <= 1e-12 {
            return true;
        }
        // Newton converges quadratically from a closed-form candidate; stalling means the
        // candidate was a least-squares point of an unreachable branch
        if it >= 3 && err > 0.5 * last {
            return false;
        }
        last = err;
        let (_, j) = c.fk_jacobian(q);
        let dq = match j.lu().solve(&e) {
            Some(d) if d.iter().all(|v| v.is_finite()) && d.amax() < 1.0 => d,
            _ => {
                let svd = j.svd(true, true);
                let smax = svd.singular_values.max();
                match svd.solve(&e, 1e-10 * smax) {
                    Ok(d) => d,
                    Err(_) => return false,
                }
            }
        };
        let scale = if dq.amax() > 0.5 {
            0.5 / dq.amax()
        } else {
            1.0
        };
        for i in 0..6 {
            q[i] += scale * dq[i];
        }
    }
    err <= 1e-9
}

fn wrap(x: f64) -> f64 {
    // the closed forms' angles (atan2, acos sums) are almost always within (-3 pi, 3 pi]: one
    // shift there instead of `rem_euclid` (an fmod call); the result is in (-pi, pi] as below
    if x > -PI && x <= PI {
        return x;
    }
    if x > PI && x <= 3.0 * PI {
        return x - 2.0 * PI;
    }
    if x <= -PI && x > -3.0 * PI {
        let y = x + 2.0 * PI;
        return if y > -PI { y } else { y + 2.0 * PI };
    }
    let mut y = x.rem_euclid(2.0 * PI);
    if y > PI {
        y -= 2.0 * PI;
    }
    y
}

#[allow(clippy::needless_range_loop)] // joints indexed in parallel arrays
fn finish(
    model: &Model,
    c: &Chain,
    fam: Family,
    target: &SE3,
    raw: families::Raw,
) -> Result<IkAllFlat> {
    let families::Raw {
        q: mut found,
        tangent,
        continuum,
        least_squares,
    } = raw;
    // polish, wrap and deduplicate in place: the kept candidates move to the front
    let mut merged = false;
    let mut kept = 0;
    for i in 0..found.len() {
        let mut q = found[i];
        if q.iter().any(|x| !x.is_finite()) || !polish(c, target, &mut q) {
            continue;
        }
        for i in 0..6 {
            if c.kinds[i] == JointType::Revolute {
                q[i] = wrap(q[i]);
            }
        }
        let same = |s: &[f64; 6]| {
            (0..6).all(|i| {
                let d = s[i] - q[i];
                let d = if c.kinds[i] == JointType::Revolute {
                    wrap(d)
                } else {
                    d / c.scale
                };
                d.abs() < 1e-6
            })
        };
        if found[..kept].iter().any(same) {
            merged = true;
            continue;
        }
        found[kept] = q;
        kept += 1;
    }
    found.truncate(kept);
    let n = model.dof();
    let k = found.len();
    let mut solutions = crate::error::try_zeroed::<f64>(k.saturating_mul(n), || {
        format!("ik_all solutions ({k} x {n})")
    })?;
    let mut within_limits = Vec::with_capacity(k);
    for (q, full) in found.iter().zip(solutions.chunks_exact_mut(n.max(1))) {
        full.copy_from_slice(&c.q_ref);
        for (i, j) in c.joints.iter().enumerate() {
            let (lo, hi) = (model.lower_limits[*j], model.upper_limits[*j]);
            let mut x = q[i];
            if c.kinds[i] == JointType::Revolute && (x < lo || x > hi) {
                for s in [-2.0, -1.0, 1.0, 2.0] {
                    let y = x + s * 2.0 * PI;
                    if y >= lo && y <= hi {
                        x = y;
                        break;
                    }
                }
            }
            full[*j] = x;
        }
        within_limits.push(
            full.iter()
                .enumerate()
                .all(|(i, x)| *x >= model.lower_limits[i] && *x <= model.upper_limits[i]),
        );
    }
    let solver = fam.name_on(c);
    if k == 0 {
        let why = least_squares
            .first()
            .copied()
            .unwrap_or("no candidate reproduces the target");
        return Ok(IkAllFlat {
            dof: n,
            solutions,
            within_limits,
            status: ClosedFormStatus::Unreachable,
            solver,
            free: None,
            detail: format!("the target is outside the workspace: {why}"),
        });
    }
    let free = continuum.and_then(|kind| {
        found
            .iter()
            .zip(solutions.chunks_exact(n.max(1)))
            .find_map(|(q, full)| family(model, c, q, full, kind))
    });
    let singular = tangent || merged || free.is_some();
    let (status, detail) = if !singular {
        (ClosedFormStatus::Ok, String::new())
    } else if let Some(f) = &free {
        (ClosedFormStatus::Singular, f.text.clone())
    } else {
        (
            ClosedFormStatus::Singular,
            "two solution branches coincide (a stretched or folded elbow, or a shoulder at its boundary)".into(),
        )
    };
    Ok(IkAllFlat {
        dof: n,
        solutions,
        within_limits,
        status,
        solver,
        free,
        detail,
    })
}

/// The family through chain configuration `q` (full `full`): the null direction of the
/// chain's Jacobian, read as data.
fn family(
    model: &Model,
    c: &Chain,
    q: &[f64; 6],
    full: &[f64],
    kind: FreeKind,
) -> Option<FreeFamily> {
    let (_, j) = c.fk_jacobian(q);
    let svd = j.svd(false, true);
    let vt = svd.v_t?;
    let (imin, smin) =
        svd.singular_values
            .iter()
            .enumerate()
            .fold(
                (0, f64::INFINITY),
                |a, (i, s)| if *s < a.1 { (i, *s) } else { a },
            );
    let smax = svd.singular_values.max();
    if smin > 1e-6 * smax {
        return None;
    }
    let d = vt.row(imin).transpose();
    let big = d.amax();
    let moving: Vec<usize> = (0..6).filter(|i| d[*i].abs() > 1e-6 * big).collect();
    let mut direction = vec![0.0; model.dof()];
    let sign = if d[moving[0]] < 0.0 { -1.0 } else { 1.0 };
    for i in 0..6 {
        direction[c.joints[i]] = sign * d[i];
    }
    let joints: Vec<usize> = moving.iter().map(|i| c.joints[*i]).collect();
    let name = |j: usize| format!("q{}", j + 1);
    let (combination, value, text) = if joints.len() == 2 {
        let (a, b) = (joints[0], joints[1]);
        let plus = direction[a] * direction[b] < 0.0;
        let comb = format!("{} {} {}", name(a), if plus { "+" } else { "-" }, name(b));
        let v = wrap(if plus {
            full[a] + full[b]
        } else {
            full[a] - full[b]
        });
        let text = format!(
            "{} singularity: only {comb} is determined (= {v:.9} mod 2 pi on the first solution's branch); {} is free",
            kind.as_str(),
            name(a)
        );
        (comb, Some(v), text)
    } else {
        let last = *joints.last().unwrap_or(&0);
        let others: Vec<String> = joints[..joints.len().saturating_sub(1)]
            .iter()
            .map(|j| name(*j))
            .collect();
        let text = format!(
            "{} singularity: a one-parameter family of solutions; {} is free and {} follow it (tangent in free.direction)",
            kind.as_str(),
            name(last),
            others.join(", ")
        );
        (name(last), None, text)
    };
    Some(FreeFamily {
        kind: kind.as_str(),
        joints,
        direction,
        combination,
        value,
        text,
    })
}

#[cfg(test)]
mod tests {
    use super::wrap;
    use std::f64::consts::PI;

    /// The reference: `rem_euclid` into (-pi, pi].
    fn wrap_ref(x: f64) -> f64 {
        let mut y = x.rem_euclid(2.0 * PI);
        if y > PI {
            y -= 2.0 * PI;
        }
        y
    }

    #[test]
    fn wrap_fast_paths_match_rem_euclid() {
        let mut xs = vec![
            0.0,
            PI,
            -PI,
            3.0 * PI,
            -3.0 * PI,
            2.0 * PI,
            -2.0 * PI,
            1e3,
            -1e3,
        ];
        for k in -40..=40 {
            let x = k as f64 * 0.25 * PI;
            xs.extend([x, x.next_up(), x.next_down()]);
        }
        for i in 0..2000 {
            xs.push(-12.0 + 24.0 * i as f64 / 1999.0);
        }
        for x in xs {
            let (a, b) = (wrap(x), wrap_ref(x));
            assert!(a > -PI && a <= PI, "{x}: {a}");
            // the fast paths shift by one 2 pi without fmod's exact remainder: an ulp apart, or
            // on opposite ends of (-pi, pi] just above -pi, where the reference rounds to pi
            let (d, tol) = ((a - b).abs(), 4.0 * f64::EPSILON * x.abs().max(1.0));
            assert!(d <= tol || (d - 2.0 * PI).abs() <= tol, "{x}: {a} {b}");
        }
    }
}
