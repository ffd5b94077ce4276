//! After a numeric IK solve: unlimited revolute angles wrapped into `(-pi, pi]`, and a sentence
//! saying why a target was not reached: outside the workspace (beyond the reach bound, or no
//! solution even without joint limits) or only outside the joint limits (a solve without them
//! converges).
//!
//! The solver itself lives in [`super::ik`]; this module only reads its results and, for a
//! failed target whose limits could be the cause, solves once more with
//! `respect_limits = false` (same options and random stream) to tell the two apart.

use super::ik::{ik_batch_from, reach_bound, IkOptions, IkResult, IkStatus};
use crate::error::Result;
use crate::model::{JointType, Model};
use crate::spatial::SE3;
use rayon::prelude::*;
use std::f64::consts::PI;

/// `x` wrapped into `(-pi, pi]`.
pub fn wrap_angle(x: f64) -> f64 {
    let y = x - 2.0 * PI * ((x + PI) / (2.0 * PI)).floor();
    // `y` is in [-pi, pi); -pi is the same angle as pi.
    if y <= -PI {
        y + 2.0 * PI
    } else {
        y
    }
}

/// Wrap `q[i]` into `(-pi, pi]` for every revolute joint without limits (both `-inf`/`+inf`).
pub fn wrap_unlimited_angles(model: &Model, q: &mut [f64]) {
    for (i, x) in q.iter_mut().enumerate() {
        if model.joint_types[i] == JointType::Revolute
            && model.lower_limits[i] == f64::NEG_INFINITY
            && model.upper_limits[i] == f64::INFINITY
        {
            *x = wrap_angle(*x);
        }
    }
}

/// `(distance, anchor, bound)` when the selected rows include the whole position and the
/// target is beyond the chain's reach bound (the solver's own test).
fn beyond_reach(
    model: &Model,
    target: &SE3,
    frame: usize,
    options: &IkOptions,
) -> Result<Option<(f64, [f64; 3], f64)>> {
    let mask = options.axes.mask()?;
    let (anchor, bound) = reach_bound(model, frame);
    let d = (target.trans - anchor).norm();
    Ok(
        (mask[0] && mask[1] && mask[2] && d > bound * (1.0 + 1e-9) + 1e-12).then_some((
            d,
            [anchor.x, anchor.y, anchor.z],
            bound,
        )),
    )
}

/// Whether joint limits take part in the solve of `frame` (some joint carrying it has one).
fn limits_matter(model: &Model, frame: usize, options: &IkOptions) -> bool {
    options.respect_limits
        && model.frames[frame].parent.is_some_and(|j| {
            model
                .support(j)
                .iter()
                .any(|&k| model.lower_limits[k].is_finite() || model.upper_limits[k].is_finite())
        })
}

fn fmt_q(q: &[f64]) -> String {
    let parts: Vec<String> = q.iter().map(|x| format!("{x:.4}")).collect();
    format!("[{}]", parts.join(", "))
}

/// The joints of `q` outside their limits, after moving revolute angles by whole turns into
/// them where that is possible.
fn outside_limits(model: &Model, q: &mut [f64]) -> Vec<String> {
    let mut out = Vec::new();
    for (i, x) in q.iter_mut().enumerate() {
        let (lo, hi) = (model.lower_limits[i], model.upper_limits[i]);
        if model.joint_types[i] == JointType::Revolute && lo.is_finite() {
            let shifted = *x - 2.0 * PI * ((*x - lo) / (2.0 * PI)).floor();
            if shifted <= hi {
                *x = shifted;
            }
        }
        if *x < lo || *x > hi {
            out.push(format!(
                "joint '{}' at {:.4} outside [{lo:.4}, {hi:.4}]",
                model.joint_names[i], *x
            ));
        }
    }
    out
}

/// Wrap the unlimited revolute angles of every result and say, for each target, why it was not
/// reached ("" when it converged). `results[i]` must be the solve of `targets[i]` with
/// `options`; failed targets whose joint limits could be the cause are solved again without
/// limits (in parallel, same random streams).
///
/// # Errors
/// [`crate::Error::InvalidParameter`] for bad `options.axes`, and the errors of solving the failed
/// targets again (as [`super::ik::ik_batch`], [`crate::Error::Interrupted`] on Ctrl-C).
pub fn explain_batch(
    model: &Model,
    targets: &[SE3],
    frame: usize,
    options: &IkOptions,
    results: &mut [IkResult],
) -> Result<Vec<String>> {
    for r in results.iter_mut() {
        wrap_unlimited_angles(model, &mut r.q);
    }
    let mut details = vec![String::new(); results.len()];
    let mut recheck = Vec::new();
    for (i, r) in results.iter().enumerate() {
        let rep = &r.report;
        if rep.status == IkStatus::Converged {
            continue;
        }
        if let Some((d, a, bound)) = beyond_reach(model, &targets[i], frame, options)? {
            details[i] = format!(
                "outside the workspace: the target is {d:.6} m from the first joint at {}, beyond \
                 the reach bound {bound:.6} m (link lengths plus prismatic travel)",
                fmt_q(&a)
            );
        } else if limits_matter(model, frame, options) {
            recheck.push(i);
        } else {
            details[i] = plain(rep.status, rep.position_error, rep.orientation_error);
        }
    }
    if recheck.is_empty() {
        return Ok(details);
    }
    let free = IkOptions {
        respect_limits: false,
        ..options.clone()
    };
    // One call per target keeps each target's own random stream (its index in the batch); run
    // in denavit's fork-aware pool (`crate::parallel`), as every batch.
    let again: Vec<IkResult> = crate::parallel::install(|| {
        recheck
            .par_iter()
            .map(|&i| {
                ik_batch_from(
                    model,
                    std::slice::from_ref(&targets[i]),
                    None,
                    frame,
                    &free,
                    i,
                )
                .map(|mut v| v.remove(0))
            })
            .collect::<Result<Vec<_>>>()
    })?;
    for (&i, mut other) in recheck.iter().zip(again) {
        let rep = &results[i].report;
        details[i] = match other.report.status {
            IkStatus::Converged => {
                let bad = outside_limits(model, &mut other.q);
                if bad.is_empty() {
                    format!(
                        "inside the workspace and the joint limits: q = {} reaches it, the \
                         solve within the limits did not find it (more restarts may)",
                        fmt_q(&other.q)
                    )
                } else {
                    format!(
                        "only outside the joint limits: without them q = {} reaches the target \
                         ({})",
                        fmt_q(&other.q),
                        bad.join("; ")
                    )
                }
            }
            IkStatus::Unreachable => format!(
                "outside the workspace: no solution even without joint limits (the best pose \
                 misses by {:.3e} m and {:.3e} rad)",
                other.report.position_error, other.report.orientation_error
            ),
            _ => plain(rep.status, rep.position_error, rep.orientation_error),
        };
    }
    Ok(details)
}

fn plain(status: IkStatus, p: f64, o: f64) -> String {
    match status {
        IkStatus::Converged => String::new(),
        IkStatus::Unreachable => format!(
            "outside the workspace: the best pose is a least-squares minimum that misses by \
             {p:.3e} m and {o:.3e} rad"
        ),
        IkStatus::Singular => format!(
            "on the workspace boundary: the best pose is singular and misses by {p:.3e} m and \
             {o:.3e} rad"
        ),
        IkStatus::NotConverged => format!(
            "not converged (the best pose misses by {p:.3e} m and {o:.3e} rad); more iterations \
             or restarts may help"
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::wrap_angle;
    use std::f64::consts::PI;

    #[test]
    fn wrap_is_into_minus_pi_exclusive_to_pi_inclusive() {
        assert_eq!(wrap_angle(PI), PI);
        assert_eq!(wrap_angle(-PI), PI);
        assert!((wrap_angle(7.07) - (7.07 - 2.0 * PI)).abs() < 1e-15);
        assert!((wrap_angle(-7.07) - (-7.07 + 2.0 * PI)).abs() < 1e-15);
        assert_eq!(wrap_angle(0.5), 0.5);
        for k in -5..=5 {
            let x = 0.3 + 2.0 * PI * k as f64;
            assert!((wrap_angle(x) - 0.3).abs() < 1e-13);
        }
    }
}
