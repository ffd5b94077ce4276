//! Singularity analysis of a frame Jacobian `J` (world reference, rows `[v; w]`, 6 x n, rows
//! selected by [`Axes`]): singular values, rank, Yoshikawa manipulability `sqrt(det(J J^T))`,
//! the lost and structural task directions, the self-motions (a null-space basis), the
//! geometric causes and the kind of singularity. One concern per file: the report here,
//! [`unit_free`] (characteristic length, unit-free Jacobian, generic rank), [`causes`](mod@causes)
//! (which axes make it singular), [`measures`] (the Toolbox's manipulability methods, the
//! operational-space inertia), [`search`] (a nearby singular configuration), [`scan`]
//! (manipulability over one or two joints); their items are re-exported here.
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

use crate::data::Data;
use crate::error::{Error, Result};
use crate::linalg;
use crate::model::{JointType, Model};
use nalgebra::{DMatrix, Matrix3, Matrix6, Matrix6xX, Vector3};

use super::jacobian::{check_frame, frame_jacobian_unchecked, Reference};
use super::kinematics::{forward_kinematics, frame_placement};

pub mod causes;
pub mod measures;
pub mod scan;
pub mod search;
pub mod unit_free;

pub use causes::{Cause, Relation};
pub use measures::{
    manipulability_measure, manipulability_measure_unchecked, operational_space_inertia,
    operational_space_inertia_unchecked, ManipulabilityMethod,
};
pub use scan::{default_range, manipulability_scan, ScanResult, LOCUS_TOL};
pub use search::{find_singularity, SearchOptions, SearchResult};
pub use unit_free::characteristic_length;
use unit_free::Scaling;

/// Default relative rank tolerance: `sigma <= 1e-8 * sigma_max` counts as zero (see the module
/// docs for the reasoning).
pub const DEFAULT_RELATIVE_TOL: f64 = 1e-8;

/// Which task-space rows of the 6 x n world Jacobian take part.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Axes {
    /// All six rows `[vx, vy, vz, wx, wy, wz]`.
    All,
    /// The linear rows 0, 1, 2.
    Position,
    /// The angular rows 3, 4, 5.
    Orientation,
    /// Chosen rows (0..6, increasing, no repeats).
    Rows(Vec<usize>),
}

impl Axes {
    /// Parse `"all"`, `"position"` or `"orientation"` (also `"translation"`, `"rotation"`).
    pub fn parse(s: &str) -> Result<Self> {
        match s.to_ascii_lowercase().as_str() {
            "all" | "full" => Ok(Axes::All),
            "position" | "translation" | "linear" => Ok(Axes::Position),
            "orientation" | "rotation" | "angular" => Ok(Axes::Orientation),
            _ => Err(Error::InvalidParameter {
                what: "axes".into(),
                message: format!(
                    "'{s}' is not 'all', 'position', 'orientation' or a list of rows 0..5"
                ),
            }),
        }
    }

    /// Rows given as indices; checked (each in 0..6, no repeats), then sorted.
    pub fn from_rows(rows: &[usize]) -> Result<Self> {
        let mut r = rows.to_vec();
        r.sort_unstable();
        if r.is_empty() || r.iter().any(|&i| i > 5) || r.windows(2).any(|w| w[0] == w[1]) {
            return Err(Error::InvalidParameter {
                what: "axes".into(),
                message: format!(
                    "rows {rows:?} must be distinct indices in 0..5 (0-2 linear, 3-5 angular)"
                ),
            });
        }
        Ok(Axes::Rows(r))
    }

    /// The selected row indices.
    pub fn rows(&self) -> Vec<usize> {
        match self {
            Axes::All => (0..6).collect(),
            Axes::Position => vec![0, 1, 2],
            Axes::Orientation => vec![3, 4, 5],
            Axes::Rows(r) => r.clone(),
        }
    }

    fn is_all(&self) -> bool {
        self.rows().len() == 6
    }
}

/// The kind of a singularity (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SingularityKind {
    /// Not singular.
    None,
    /// Two wrist axes aligned (spherical-wrist arms).
    Wrist,
    /// The arm stretched or folded (spherical-wrist arms).
    Elbow,
    /// The wrist centre on the shoulder's singular surface (spherical-wrist arms).
    Shoulder,
    /// Only translations are lost.
    Translational,
    /// Only rotations are lost.
    Rotational,
    /// The lost directions combine translation and rotation.
    Mixed,
}

impl SingularityKind {
    /// The lower-case name (`"none"`, `"wrist"`, `"elbow"`, ...), as in Python.
    pub fn as_str(&self) -> &'static str {
        match self {
            SingularityKind::None => "none",
            SingularityKind::Wrist => "wrist",
            SingularityKind::Elbow => "elbow",
            SingularityKind::Shoulder => "shoulder",
            SingularityKind::Translational => "translational",
            SingularityKind::Rotational => "rotational",
            SingularityKind::Mixed => "mixed",
        }
    }
}

/// The geometry of a spherical wrist: its three joints and the point their axes pass through.
#[derive(Debug, Clone, PartialEq)]
pub struct SphericalWrist {
    /// The three arm joints (root first) before the wrist.
    pub arm: [usize; 3],
    /// The three wrist joints (root first).
    pub wrist: [usize; 3],
    /// The wrist centre in world coordinates at the analysed configuration.
    pub centre: Vector3<f64>,
}

/// The result of [`singularity`]. Sizes: `r` selected rows, `n = dof`, `k = min(r, n)`.
#[derive(Debug, Clone, PartialEq)]
pub struct SingularityReport {
    /// The analysed frame.
    pub frame: usize,
    /// The selected rows of the world Jacobian (0-2 linear, 3-5 angular).
    pub rows: Vec<usize>,
    /// (r x n) the selected rows of the world Jacobian at `q`.
    pub jacobian: DMatrix<f64>,
    /// (k) singular values, descending.
    pub singular_values: Vec<f64>,
    /// Numerical rank: the number of singular values of the unit-free Jacobian above `tol`
    /// (of `J` itself when a tolerance was given).
    pub rank: usize,
    /// The absolute tolerance used: `DEFAULT_RELATIVE_TOL * sigma_max` of the unit-free
    /// Jacobian, or the given one (on the singular values of `J`).
    pub tol: f64,
    /// The rank of these rows at generic configurations (see the module docs).
    pub generic_rank: usize,
    /// Whether `rank < generic_rank`.
    pub is_singular: bool,
    /// The characteristic length `L` (m) the linear rows were divided by (1 when a tolerance
    /// was given).
    pub characteristic_length: f64,
    /// (k) singular values of the unit-free Jacobian, descending (those the rank counts).
    pub unit_free_singular_values: Vec<f64>,
    /// Yoshikawa manipulability, the product of the `k` singular values (`sqrt(det(J J^T))`
    /// when `r <= n`).
    pub manipulability: f64,
    /// `sigma_max / sigma_min` (`inf` when `sigma_min` is 0).
    pub condition_number: f64,
    /// (r x (generic_rank - rank)) orthonormal task-space directions (rows as selected) the
    /// singularity removes: the frame cannot move in them here but can at generic nearby
    /// configurations; sign chosen so that the largest entry is positive.
    pub lost_directions: DMatrix<f64>,
    /// (r x (r - generic_rank)) orthonormal task-space directions the frame never produces with
    /// these rows (a planar arm's plane normal), orthogonal to the range of `J` here.
    pub structural_directions: DMatrix<f64>,
    /// A plain description of each lost direction ("translation along [0.00, 0.71, 0.71]").
    pub lost_descriptions: Vec<String>,
    /// (n x (n - rank)) orthonormal joint velocities that do not move the frame (including
    /// joints that do not carry it).
    pub self_motions: DMatrix<f64>,
    /// The geometric causes at a singular configuration (empty otherwise), see [`causes`](mod@causes).
    pub causes: Vec<Cause>,
    /// The primary kind (the first of `kinds`, or `None`).
    pub kind: SingularityKind,
    /// Every kind that applies (for example wrist and elbow at once), primary first.
    pub kinds: Vec<SingularityKind>,
    /// Plain-words explanations: for spherical-wrist arms the decoupled wrist / elbow /
    /// shoulder description (which axes are aligned, which way the wrist centre cannot move),
    /// for other arms the causes' sentences; empty when not singular.
    pub notes: Vec<String>,
    /// The spherical wrist used for the decoupling, when there is one.
    pub spherical_wrist: Option<SphericalWrist>,
}

fn row_name(r: usize) -> &'static str {
    ["vx", "vy", "vz", "wx", "wy", "wz"][r]
}

fn fmt_vec(v: &Vector3<f64>) -> String {
    let c = |x: f64| if x.abs() < 5e-3 { 0.0 } else { x };
    format!("[{:.2}, {:.2}, {:.2}]", c(v.x), c(v.y), c(v.z))
}

/// Norm below which one part of a unit lost direction counts as absent.
const PART_TOL: f64 = 1e-6;

/// Plain words for a unit task direction given on `rows`.
pub fn describe_direction(rows: &[usize], u: &[f64]) -> String {
    let mut full = [0.0; 6];
    for (k, &r) in rows.iter().enumerate() {
        full[r] = u[k];
    }
    let lin = Vector3::new(full[0], full[1], full[2]);
    let ang = Vector3::new(full[3], full[4], full[5]);
    let (nl, na) = (lin.norm(), ang.norm());
    if na <= PART_TOL {
        format!(
            "translation along {}",
            fmt_vec(&(lin / nl.max(f64::MIN_POSITIVE)))
        )
    } else if nl <= PART_TOL {
        format!(
            "rotation about {}",
            fmt_vec(&(ang / na.max(f64::MIN_POSITIVE)))
        )
    } else {
        format!(
            "translation along {} ({:.0}%) combined with rotation about {} ({:.0}%)",
            fmt_vec(&(lin / nl)),
            100.0 * nl * nl,
            fmt_vec(&(ang / na)),
            100.0 * na * na
        )
    }
}

impl std::fmt::Display for SingularityReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let k = self.singular_values.len();
        if self.is_singular {
            writeln!(
                f,
                "SINGULAR ({}): rank {} of {} (tol {:.1e})",
                self.kinds_str(),
                self.rank,
                self.generic_rank,
                self.tol
            )?;
        } else {
            writeln!(
                f,
                "not singular: rank {} of {} (tol {:.1e})",
                self.rank, self.generic_rank, self.tol
            )?;
        }
        if self.generic_rank < k {
            writeln!(
                f,
                "  generic rank {} of these {} rows ({} structural direction{})",
                self.generic_rank,
                self.rows.len(),
                self.structural_directions.ncols(),
                if self.structural_directions.ncols() == 1 {
                    ""
                } else {
                    "s"
                }
            )?;
        }
        let rows: Vec<&str> = self.rows.iter().map(|&r| row_name(r)).collect();
        writeln!(f, "  task rows: {}", rows.join(", "))?;
        let sv: Vec<String> = self
            .singular_values
            .iter()
            .map(|s| format!("{s:.4e}"))
            .collect();
        writeln!(f, "  singular values: [{}]", sv.join(", "))?;
        writeln!(f, "  manipulability: {:.4e}", self.manipulability)?;
        writeln!(f, "  condition number: {:.4e}", self.condition_number)?;
        if let Some(w) = &self.spherical_wrist {
            writeln!(
                f,
                "  spherical wrist: joints {}, {}, {} about the centre {}",
                w.wrist[0] + 1,
                w.wrist[1] + 1,
                w.wrist[2] + 1,
                fmt_vec(&w.centre)
            )?;
        }
        for c in &self.causes {
            writeln!(f, "  cause: {c}")?;
        }
        for n in &self.notes {
            if !self.causes.iter().any(|c| c.to_string() == *n) {
                writeln!(f, "  why: {n}")?;
            }
        }
        for d in &self.lost_descriptions {
            writeln!(f, "  cannot move: {d}")?;
        }
        for c in 0..self.structural_directions.ncols() {
            let d = describe_direction(&self.rows, self.structural_directions.column(c).as_slice());
            writeln!(f, "  structural: {d}")?;
        }
        if self.self_motions.ncols() > 0 {
            writeln!(f, "  self-motion dimension: {}", self.self_motions.ncols())?;
        }
        for c in 0..self.self_motions.ncols() {
            let v: Vec<String> = self
                .self_motions
                .column(c)
                .iter()
                .map(|x| format!("{:.2}", if x.abs() < 5e-3 { 0.0 } else { *x }))
                .collect();
            writeln!(f, "  self-motion: qdot = [{}]", v.join(", "))?;
        }
        Ok(())
    }
}

impl SingularityReport {
    fn kinds_str(&self) -> String {
        self.kinds
            .iter()
            .map(|k| k.as_str())
            .collect::<Vec<_>>()
            .join(" + ")
    }
}

/// The joints of `frame`'s support, root first (no allocation beyond the returned vector).
fn support_of(model: &Model, frame: usize) -> Vec<usize> {
    match model.frames[frame].parent {
        Some(j) => model.support(j),
        None => Vec::new(),
    }
}

/// The spherical wrist of `frame`'s support at the current forward kinematics, if its support
/// has exactly six joints and the last three are revolute with axes meeting in one point
/// (within 1e-9 of the arm's size).
pub fn spherical_wrist(model: &Model, data: &Data, frame: usize) -> Option<SphericalWrist> {
    let s = support_of(model, frame);
    if s.len() != 6
        || s[3..]
            .iter()
            .any(|&j| model.joint_types[j] != JointType::Revolute)
    {
        return None;
    }
    let mut a = Matrix3::zeros();
    let mut b = Vector3::zeros();
    let mut lines = [(Vector3::zeros(), Vector3::zeros()); 3];
    let mut scale: f64 = 1e-3;
    for (k, &j) in s[3..].iter().enumerate() {
        let t = &data.world_from_joint[j];
        let z = (t.rot * model.joint_axes[j]).normalize();
        let o = t.trans;
        let p = Matrix3::identity() - z * z.transpose();
        a += p;
        b += p * o;
        lines[k] = (o, z);
        scale = scale.max(o.norm());
    }
    for &j in &s[..3] {
        scale = scale.max(data.world_from_joint[j].trans.norm());
    }
    // The three axes must not be parallel (then the normal matrix is rank 1).
    let c = a.try_inverse()? * b;
    let far = lines.iter().any(|(o, z)| {
        let d = c - o;
        (d - z * z.dot(&d)).norm() > 1e-9 * scale
    });
    if far {
        return None;
    }
    Some(SphericalWrist {
        arm: [s[0], s[1], s[2]],
        wrist: [s[3], s[4], s[5]],
        centre: c,
    })
}

fn smallest_singular_value3(m: &Matrix3<f64>) -> (f64, f64) {
    let sv = m.singular_values();
    (sv.max(), sv.min())
}

/// Singularity report of frame `frame` at `q` on the rows `axes`, with the absolute tolerance
/// `tol` (default `DEFAULT_RELATIVE_TOL * sigma_max`). Runs forward kinematics. See the module
/// docs for the tolerance and the kinds.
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
            &jt,
            tol,
            &generic.samples,
            length,
            rows.iter().any(|&r| r < 3),
            rank,
            generic_rank,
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
            notes = causes.iter().map(|c| c.to_string()).collect();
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

/// The kinds of a singular spherical-wrist arm, from the arm block `J11` and the wrist block
/// `J22` of `J` at the wrist centre. `rel` is the relative tolerance that made `J` singular.
fn decoupled_kinds(
    model: &Model,
    data: &Data,
    frame: usize,
    w: &SphericalWrist,
    rel: f64,
) -> (Vec<SingularityKind>, Vec<String>) {
    let _ = frame;
    let axis = |j: usize| {
        let t = &data.world_from_joint[j];
        (t.rot * model.joint_axes[j], t.trans, model.joint_types[j])
    };
    // Arm block: velocity of the wrist centre per unit arm-joint velocity.
    let mut j11 = Matrix3::zeros();
    for (c, &j) in w.arm.iter().enumerate() {
        let (z, o, ty) = axis(j);
        let col = match ty {
            JointType::Revolute => z.cross(&(w.centre - o)),
            JointType::Prismatic => z,
        };
        j11.set_column(c, &col);
    }
    let mut j22 = Matrix3::zeros();
    for (c, &j) in w.wrist.iter().enumerate() {
        j22.set_column(c, &axis(j).0);
    }
    let (amax, amin) = smallest_singular_value3(&j11);
    let (wmax, wmin) = smallest_singular_value3(&j22);
    // A block is singular when its own relative smallest singular value is within a generous
    // factor of the tolerance that made J singular (the blocks are scaled differently from J).
    let slack = (rel * 1e3).max(1e-9);
    let (arel, wrel) = (
        amin / amax.max(f64::MIN_POSITIVE),
        wmin / wmax.max(f64::MIN_POSITIVE),
    );
    let mut kinds = Vec::new();
    let mut notes = Vec::new();
    let left_null = |m: &Matrix3<f64>| -> Vector3<f64> {
        let svd = m.svd(true, false);
        let k = svd.singular_values.imin();
        let mut d: Vector3<f64> = svd
            .u
            .map(|u| u.column(k).into_owned())
            .unwrap_or_else(Vector3::zeros);
        if d[d.iamax()] < 0.0 {
            d = -d;
        }
        d
    };
    let wrist_sing = wrel <= slack;
    let mut arm_sing = arel <= slack;
    if !wrist_sing && !arm_sing {
        // J is singular but neither block clearly: take the closer one.
        arm_sing = arel <= wrel;
    }
    if wrist_sing || (!arm_sing) {
        kinds.push(SingularityKind::Wrist);
        let z: Vec<Vector3<f64>> = w.wrist.iter().map(|&j| axis(j).0.normalize()).collect();
        let (a, b) = [(0, 1), (1, 2), (0, 2)]
            .into_iter()
            .min_by(|p, q| {
                z[p.0]
                    .cross(&z[p.1])
                    .norm()
                    .total_cmp(&z[q.0].cross(&z[q.1]).norm())
            })
            .unwrap_or((0, 2));
        notes.push(format!(
            "wrist: the axes of joints {} and {} (q[{}], q[{}]) are aligned (along {}), so the wrist cannot turn the tool about {}",
            w.wrist[a] + 1,
            w.wrist[b] + 1,
            w.wrist[a],
            w.wrist[b],
            fmt_vec(&z[a]),
            fmt_vec(&left_null(&j22))
        ));
    }
    if arm_sing {
        let m32 = nalgebra::Matrix3x2::from_columns(&[
            j11.column(1).into_owned(),
            j11.column(2).into_owned(),
        ]);
        let sv = m32.singular_values();
        let elbow = sv.min() <= slack * amax.max(f64::MIN_POSITIVE);
        kinds.push(if elbow {
            SingularityKind::Elbow
        } else {
            SingularityKind::Shoulder
        });
        let d = fmt_vec(&left_null(&j11));
        notes.push(if elbow {
            format!("elbow: the arm is stretched or folded, so the wrist centre cannot move along {d}")
        } else {
            format!(
                "shoulder: the wrist centre is on the shoulder's singular surface (the plane through the axis of joint {} spanned by the axes of joints {} and {}), so it cannot move along {d}",
                w.arm[0] + 1,
                w.arm[0] + 1,
                w.arm[1] + 1
            )
        });
        if elbow {
            // Also on the shoulder surface? The first column in the span of the other two
            // is then not informative; check whether the wrist centre moves with joint 1 at all.
            if j11.column(0).norm() <= slack * amax.max(f64::MIN_POSITIVE) {
                kinds.push(SingularityKind::Shoulder);
            }
        }
    }
    (kinds, notes)
}

/// Yoshikawa manipulability `sqrt(det(J J^T))` of frame `frame` on `axes` (the product of the
/// `min(r, n)` singular values; `sqrt(det(J^T J))` when there are fewer joints than rows).
/// Runs forward kinematics; no allocation (the Gram matrix is at most 6 x 6).
pub fn manipulability(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: usize,
    axes: &Axes,
) -> Result<f64> {
    check_frame(model, frame)?;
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
