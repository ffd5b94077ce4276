//! Singularity analysis of a frame Jacobian `J` (world reference, rows `[v; w]`, 6 x n, rows
//! selected by [`Axes`]): singular values, rank, Yoshikawa manipulability `sqrt(det(J J^T))`,
//! the lost and structural task directions, the self-motions (a null-space basis), the
//! geometric causes and the kind of singularity. One concern per file: [`report`] (the report,
//! its kinds and its prose), [`analysis`] (computing a report), [`wrist`] (spherical wrists and
//! the decoupled description), [`unit_free`] (characteristic length, unit-free Jacobian,
//! generic rank), [`causes`](mod@causes) (which axes make it singular), [`measures`] (the
//! Toolbox's manipulability methods, the operational-space inertia), [`search`] (a nearby
//! singular configuration), [`scan`] (manipulability over one or two joints); their items are
//! re-exported here. This file keeps the tolerance, Yoshikawa's [`manipulability`] and the
//! small shared helpers.
//!
//! **Unit-free verdict.** Rank, `is_singular`, kind, causes, lost directions and self-motions
//! are decided on the unit-free Jacobian `J~ = diag(I/L, I) J diag(c)` ([`unit_free`]: `L` the
//! [`characteristic_length`] of the frame's support, `c_j = L` for prismatic joints, 1 for
//! revolute ones), so that scaling every length of a robot changes none of them. The singular
//! values, manipulability and condition number of a report are those of `J` itself.
//!
//! **Rank tolerance.** By default a singular value of `J~` counts as zero when it is at most
//! [`DEFAULT_RELATIVE_TOL`]` * sigma_max(J~)`. Reasons: (1) near a simple singularity `sigma_min`
//! grows linearly with the distance (rad, or lengths over `L`), so 1e-8 relative flags
//! configurations within about 1e-8 rad of the singular set, far below what any controller or
//! encoder resolves; (2) it is seven orders of magnitude above the round-off of a Jacobian
//! computed in double precision (about 1e-15 relative; `sin(pi)` is 1.2e-16), so configurations
//! that are singular exactly on paper (`q5 = 0`, `q3 = pi`) are always recognised although their
//! computed `sigma_min` is not exactly zero. A caller may pass an absolute tolerance instead; it
//! applies to the singular values of `J` itself (its own units, m/rad or rad/rad) and turns the
//! scaling off.
//!
//! **Generic rank.** `generic_rank` is the rank of the selected rows at generic configurations:
//! the largest rank of `J~` at `q` itself, at two first-order perturbations of `q` (steps of 1e-3
//! rad in seeded random directions; singular values below 10 step^2 sigma_max there are
//! second-order effects, not rank) and at three seeded random configurations within the joint
//! limits. `is_singular` is `rank < generic_rank`, so a planar arm analysed with all three
//! position rows is not singular merely because it cannot leave its plane. The left null space
//! of `J~` at `q` (basis `N`) splits into the `lost_directions` (`generic_rank - rank` of them:
//! the directions the arm produces at generic nearby configurations) and the
//! `structural_directions` (the rest: never produced with these rows). To first order in a step
//! `delta d` the singular values that come back are `delta` times those of `N^T (dJ~/dq . d) V`
//! (`V` the null space of `J~`), so the lost directions are the leading left singular vectors of
//! `[N^T dJ~_1 V, N^T dJ~_2 V]` over the two seeded directions, mapped back by `N`.
//!
//! **Causes and kinds.** At a singular `q` the [`causes`](mod@causes) are the minimal sets of
//! joints whose columns become dependent, each described geometrically from the joint axes as
//! lines (collinear, parallel, coplanar, concurrent, a point on an axis or in a plane of two
//! axes). The kind follows from them for a 6-joint support analysed on all six rows (the
//! industrial arms: spherical wrists, the UR family), with support positions 1-3 the arm and
//! 4-6 the wrist: a cause containing two wrist joints with parallel axes is a *wrist*
//! singularity, else one containing the first joint a *shoulder* singularity, else one
//! containing the second or third joint an *elbow* singularity (causes with the relation
//! `dependent` name no kind). Otherwise (other arms, other rows, or no named cause) the kind
//! is *translational* (the lost directions are translations only),
//! *rotational* (rotations only) or *mixed*. For spherical-wrist arms the `notes` keep the
//! decoupled description (the wrist block `J22` and the arm block `J11` of `J` at the wrist
//! centre, `det J = det J11 det J22`).
use crate::algorithm::jacobian::{check_frame, frame_jacobian_unchecked, Reference};
use crate::algorithm::kinematics::{forward_kinematics, frame_placement};
use crate::data::Data;
use crate::error::Result;
use crate::model::Model;
use nalgebra::{Matrix6, Matrix6xX, Vector3};

pub mod analysis;
pub mod causes;
pub mod measures;
pub mod report;
pub mod scan;
pub mod search;
pub mod unit_free;
pub mod wrist;

pub use super::axes::TaskAxes as Axes;
pub use analysis::{singularity, singularity_unchecked};
pub use causes::{Cause, Relation};
pub use measures::{
    manipulability_measure, manipulability_measure_unchecked, operational_space_inertia,
    operational_space_inertia_unchecked, ManipulabilityMethod,
};
pub use report::{
    describe_direction, SingularityKind, SingularityNote, SingularityReport, SphericalWrist,
};
pub use scan::{
    default_range, manipulability_scan, manipulability_scan_with, ScanGrid, ScanResult, LOCUS_TOL,
};
pub use search::{find_singularity, SearchOptions, SearchResult};
pub use unit_free::characteristic_length;
pub use wrist::spherical_wrist;

/// Default relative rank tolerance: `sigma <= 1e-8 * sigma_max` counts as zero (see the module
/// docs for the reasoning).
pub const DEFAULT_RELATIVE_TOL: f64 = 1e-8;
/// The joints of `frame`'s support, root first (no allocation beyond the returned vector).
fn support_of(model: &Model, frame: usize) -> Vec<usize> {
    match model.frames[frame].parent {
        Some(j) => model.support(j),
        None => Vec::new(),
    }
}
/// Yoshikawa manipulability `sqrt(det(J J^T))` of frame `frame` on `axes` (the product of the
/// `min(r, n)` singular values; `sqrt(det(J^T J))` when there are fewer joints than rows).
/// Runs forward kinematics; no allocation (the Gram matrix is at most 6 x 6).
///
/// # Errors
/// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for a frame index out of range or
/// bad `axes` rows; [`Error::SizeMismatch`](crate::Error::SizeMismatch) /
/// [`Error::NonFinite`](crate::Error::NonFinite) for a bad `q`.
///
/// # Example
/// The planar 2R arm's manipulability on the plane is `l1 l2 |sin q2|`:
/// ```
/// use denavit::algorithm::singularity::{manipulability, Axes};
/// let model = denavit::models::planar_2r(1.0, 0.5, 1.0, 1.0).unwrap();
/// let mut data = denavit::Data::new(&model);
/// let tool = model.frame_or_ee(None).unwrap();
/// let w = manipulability(&model, &mut data, &[0.2, 0.7], tool, &Axes::Rows(vec![0, 1])).unwrap();
/// assert!((w - 0.5 * 0.7f64.sin()).abs() < 1e-12);
/// ```
pub fn manipulability(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: usize,
    axes: &Axes,
) -> Result<f64> {
    check_frame(model, frame)?;
    axes.check_rows()?;
    forward_kinematics(model, data, q)?;
    Ok(manipulability_unchecked(model, data, frame, &axes.rows()))
}

/// [`manipulability`] after forward kinematics, for the selected `rows` (each < 6).
pub fn manipulability_unchecked(
    model: &Model,
    data: &mut Data,
    frame: usize,
    rows: &[usize],
) -> f64 {
    let n = model.dof();
    let mut full = std::mem::replace(&mut data.jacobian, Matrix6xX::zeros(0));
    frame_jacobian_unchecked(model, data, frame, Reference::World, &mut full);
    let r = rows.len();
    let mut g = Matrix6::identity();
    if r <= n {
        for a in 0..r {
            for b in 0..r {
                g[(a, b)] = full.row(rows[a]).dot(&full.row(rows[b]));
            }
        }
    } else {
        for a in 0..n {
            for b in 0..n {
                g[(a, b)] = rows.iter().map(|&k| full[(k, a)] * full[(k, b)]).sum();
            }
        }
    }
    data.jacobian = full;
    g.determinant().max(0.0).sqrt()
}

/// The frame origin of `frame` at the current forward kinematics (a convenience for reports).
pub fn frame_origin(model: &Model, data: &Data, frame: usize) -> Vector3<f64> {
    frame_placement(model, data, frame).trans
}
