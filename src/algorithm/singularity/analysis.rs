//! The analysis itself: the world Jacobian's SVD and the unit-free one's, rank and generic
//! rank, lost and structural directions, self-motions, causes and kinds, gathered into a
//! [`SingularityReport`] (the reasoning is in the [module docs](super)).
//!
//! What does not live here: the report's types and prose ([`super::report`]), the spherical
//! wrist ([`super::wrist`]), the causes ([`super::causes`](mod@super::causes)).

use super::causes::{self, Cause, Relation};
use super::report::{
    describe_direction, SingularityKind, SingularityNote, SingularityReport, PART_TOL,
};
use super::unit_free::{self, characteristic_length, Scaling};
use super::wrist::{decoupled_kinds, spherical_wrist};
use super::{support_of, Axes, DEFAULT_RELATIVE_TOL};
use crate::algorithm::jacobian::{check_frame, frame_jacobian_unchecked, Reference};
use crate::algorithm::kinematics::forward_kinematics;
use crate::data::Data;
use crate::error::{Error, Result};
use crate::linalg;
use crate::model::{JointType, Model};
use nalgebra::{DMatrix, Matrix6xX};

/// Singularity report of frame `frame` at `q` on the rows `axes`, with the absolute tolerance
/// `tol` (default `DEFAULT_RELATIVE_TOL * sigma_max`). Runs forward kinematics. See the module
/// docs for the tolerance and the kinds.
///
/// # Errors
/// [`Error::InvalidParameter`] for a frame index out of range, bad `axes` rows or a negative or
/// non-finite `tol`; [`Error::SizeMismatch`] / [`Error::NonFinite`] for a bad `q`;
/// [`Error::Numerical`] when a pose overflows or the SVD fails.
///
/// # Example
/// ```
/// use denavit::algorithm::singularity::{singularity, Axes, SingularityKind};
/// let model = denavit::models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
/// let mut data = denavit::Data::new(&model);
/// let r = singularity(&model, &mut data, &[0.3, 0.0], model.end_effector(), &Axes::Rows(vec![0, 1]), None).unwrap();
/// assert!(r.is_singular && r.rank == 1 && r.kind == SingularityKind::Translational);
/// ```
pub fn singularity(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: usize,
    axes: &Axes,
    tol: Option<f64>,
) -> Result<SingularityReport> {
    check_frame(model, frame)?;
    axes.check_rows()?;
    if let Some(t) = tol {
        if !(t.is_finite() && t >= 0.0) {
            return Err(Error::InvalidParameter {
                what: "tol".into(),
                message: format!("{t} must be finite and >= 0"),
            });
        }
    }
    forward_kinematics(model, data, q)?;
    singularity_unchecked(model, data, frame, axes, tol)
}

/// [`singularity`] after forward kinematics (no checks on `frame`, `tol`). Overwrites
/// `data.jacobian`.
///
/// # Errors
/// [`Error::NonFinite`] for a non-finite Jacobian, [`Error::Numerical`] if an SVD does not
/// converge.
pub fn singularity_unchecked(
    model: &Model,
    data: &mut Data,
    frame: usize,
    axes: &Axes,
    tol: Option<f64>,
) -> Result<SingularityReport> {
    let n = model.dof();
    let rows = axes.rows();
    let length = characteristic_length(model, frame);
    let scaling = Scaling {
        length: if tol.is_some() { 1.0 } else { length },
    };
    let mut full = std::mem::replace(&mut data.jacobian, Matrix6xX::zeros(0));
    frame_jacobian_unchecked(model, data, frame, Reference::World, &mut full);
    let jac = DMatrix::from_fn(rows.len(), n, |i, j| full[(rows[i], j)]);
    let jt = scaling.unit_free(model, &full, &rows);
    data.jacobian = full;
    let s = linalg::singular_values(&jac)?;
    let svd = linalg::svd_full(&jt)?;
    let st = &svd.singular_values;
    let k = st.len();
    let tmax = st.first().copied().unwrap_or(0.0);
    let given = tol;
    let tol = tol.unwrap_or(DEFAULT_RELATIVE_TOL * tmax);
    let rank = st.iter().filter(|&&x| x > tol).count();
    let generic = if rank == k {
        unit_free::Generic {
            rank,
            samples: Vec::new(),
            derivatives: Vec::new(),
        }
    } else {
        let mut g = unit_free::generic(model, data, frame, &rows, scaling, &jt, given)?;
        g.rank = g.rank.max(rank);
        g
    };
    let generic_rank = generic.rank;
    let is_singular = rank < generic_rank;
    let smax = s.first().copied().unwrap_or(0.0);
    let manipulability = s.iter().product::<f64>();
    let smin = s.last().copied().unwrap_or(0.0);
    let condition_number = if smin > 0.0 {
        smax / smin
    } else {
        f64::INFINITY
    };

    let null = svd.u.columns(rank, rows.len() - rank).into_owned();
    let (lost_t, structural_t) = if is_singular {
        let kernel = svd.v.columns(rank, n - rank).into_owned();
        unit_free::split_null_space(&null, &kernel, &generic.derivatives, generic_rank - rank)?
    } else {
        (DMatrix::zeros(rows.len(), 0), null)
    };
    let lost = scaling.task_directions(&rows, &lost_t);
    let structural = scaling.task_directions(&rows, &structural_t);
    let lost_descriptions = lost
        .column_iter()
        .map(|c| describe_direction(&rows, c.as_slice()))
        .collect();
    let self_motions = scaling.joint_directions(model, &svd.v.columns(rank, n - rank).into_owned());

    let causes = if is_singular {
        causes::causes(
            model,
            data,
            frame,
            &causes::Analysed {
                jt: &jt,
                tol,
                samples: &generic.samples,
                length,
                rows_linear: rows.iter().any(|&r| r < 3),
                rank,
                generic_rank,
            },
        )?
    } else {
        Vec::new()
    };
    let wrist = if axes.is_all() {
        spherical_wrist(model, data, frame)
    } else {
        None
    };
    let mut kinds = Vec::new();
    let mut notes = Vec::new();
    if is_singular {
        kinds = named_kinds(model, frame, &rows, &causes);
        if let Some(w) = &wrist {
            notes = decoupled_kinds(model, data, frame, w, tol / tmax.max(f64::MIN_POSITIVE)).1;
        } else if !kinds.is_empty() {
            notes = causes.iter().cloned().map(SingularityNote::Cause).collect();
        }
        if kinds.is_empty() {
            let part = |lin: bool| {
                rows.iter()
                    .enumerate()
                    .filter(|(_, &r)| (r < 3) == lin)
                    .map(|(i, _)| lost.row(i).norm_squared())
                    .sum::<f64>()
                    .sqrt()
            };
            let (lin, ang) = (part(true), part(false));
            kinds.push(if ang <= PART_TOL {
                SingularityKind::Translational
            } else if lin <= PART_TOL {
                SingularityKind::Rotational
            } else {
                SingularityKind::Mixed
            });
        }
    }
    let kind = kinds.first().copied().unwrap_or(SingularityKind::None);
    Ok(SingularityReport {
        frame,
        rows,
        jacobian: jac,
        singular_values: s,
        rank,
        tol,
        generic_rank,
        is_singular,
        characteristic_length: scaling.length,
        unit_free_singular_values: st.clone(),
        manipulability,
        condition_number,
        lost_directions: lost,
        lost_descriptions,
        structural_directions: structural,
        self_motions,
        causes,
        kind,
        kinds,
        notes,
        spherical_wrist: wrist,
    })
}

/// The wrist / elbow / shoulder kinds that follow from the causes, for a 6-joint support on all
/// six rows (see the module docs), in that order; empty when none applies.
fn named_kinds(
    model: &Model,
    frame: usize,
    rows: &[usize],
    causes: &[Cause],
) -> Vec<SingularityKind> {
    let support = support_of(model, frame);
    if support.len() != 6 || rows.len() != 6 {
        return Vec::new();
    }
    let pos = |j: usize| support.iter().position(|&s| s == j);
    let (mut wrist, mut elbow, mut shoulder) = (false, false, false);
    let axis = |j: usize| model.joint_types[j];
    // Only causes with a geometric pattern name a kind; a bare linear dependence does not.
    for c in causes.iter().filter(|c| c.relation != Relation::Dependent) {
        let p: Vec<usize> = c.joints.iter().filter_map(|&j| pos(j)).collect();
        let wj: Vec<usize> = c
            .joints
            .iter()
            .copied()
            .filter(|&j| pos(j).is_some_and(|k| k >= 3))
            .collect();
        let aligned = matches!(c.relation, Relation::Parallel | Relation::Collinear)
            && wj.len() >= 2
            && wj.iter().all(|&j| axis(j) == JointType::Revolute);
        if aligned {
            wrist = true;
        } else if p.contains(&0) {
            shoulder = true;
        } else if p.contains(&1) || p.contains(&2) {
            elbow = true;
        }
    }
    [
        (wrist, SingularityKind::Wrist),
        (elbow, SingularityKind::Elbow),
        (shoulder, SingularityKind::Shoulder),
    ]
    .into_iter()
    .filter(|(b, _)| *b)
    .map(|(_, k)| k)
    .collect()
}
