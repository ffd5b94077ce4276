//! The singularity report and its prose: [`SingularityReport`], the [`SingularityKind`]s, the
//! [`SphericalWrist`] geometry record, [`describe_direction`] and the report's `Display`.
//!
//! What does not live here: computing a report ([`super::analysis`]), the wrist decoupling
//! ([`super::wrist`]).

use super::causes::Cause;
use nalgebra::{DMatrix, Vector3};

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

/// The result of [`singularity`](super::singularity). Sizes: `r` selected rows, `n = dof`,
/// `k = min(r, n)`.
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
    /// The geometric causes at a singular configuration (empty otherwise), see
    /// [`causes`](mod@super::causes).
    pub causes: Vec<Cause>,
    /// The primary kind (the first of `kinds`, or `None`).
    pub kind: SingularityKind,
    /// Every kind that applies (for example wrist and elbow at once), primary first.
    pub kinds: Vec<SingularityKind>,
    /// Why it is singular, as data with a plain-words `Display`: for spherical-wrist arms the
    /// decoupled wrist / elbow / shoulder description (which axes are aligned, which way the
    /// wrist centre cannot move), for other arms the causes; empty when not singular.
    pub notes: Vec<SingularityNote>,
    /// The spherical wrist used for the decoupling, when there is one.
    pub spherical_wrist: Option<SphericalWrist>,
}

/// One explanation of a singularity (see [`SingularityReport::notes`]). Joint indices are
/// 0-based model joint indices; `Display` gives the sentence (1-based joint numbers, as the
/// notes of the course do, with the 0-based `q[i]` beside them).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum SingularityNote {
    /// Spherical wrist: the axes of `joints[0]` and `joints[1]` are aligned along `axis`, so the
    /// wrist cannot turn the tool about `lost` (unit vectors, world axes).
    Wrist {
        /// The two aligned wrist joints.
        joints: [usize; 2],
        /// Their common axis direction.
        axis: Vector3<f64>,
        /// The rotation the wrist cannot produce.
        lost: Vector3<f64>,
    },
    /// Spherical-wrist arm stretched or folded: the wrist centre cannot move along `lost`.
    Elbow {
        /// The direction the wrist centre cannot move in.
        lost: Vector3<f64>,
    },
    /// The wrist centre is on the shoulder's singular surface (the plane through the axis of
    /// `joints[0]` spanned by the axes of `joints[0]` and `joints[1]`), so it cannot move along
    /// `lost`.
    Shoulder {
        /// The first two arm joints.
        joints: [usize; 2],
        /// The direction the wrist centre cannot move in.
        lost: Vector3<f64>,
    },
    /// A geometric cause (arms without a spherical wrist).
    Cause(Cause),
}

impl SingularityNote {
    /// `"wrist"`, `"elbow"`, `"shoulder"` or `"cause"`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Wrist { .. } => "wrist",
            Self::Elbow { .. } => "elbow",
            Self::Shoulder { .. } => "shoulder",
            Self::Cause(_) => "cause",
        }
    }
}

impl std::fmt::Display for SingularityNote {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Wrist { joints: [a, b], axis, lost } => write!(
                f,
                "wrist: the axes of joints {} and {} (q[{a}], q[{b}]) are aligned (along {}), so the wrist cannot turn the tool about {}",
                a + 1,
                b + 1,
                fmt_vec(axis),
                fmt_vec(lost)
            ),
            Self::Elbow { lost } => write!(
                f,
                "elbow: the arm is stretched or folded, so the wrist centre cannot move along {}",
                fmt_vec(lost)
            ),
            Self::Shoulder { joints: [a, b], lost } => write!(
                f,
                "shoulder: the wrist centre is on the shoulder's singular surface (the plane through the axis of joint {} spanned by the axes of joints {} and {}), so it cannot move along {}",
                a + 1,
                a + 1,
                b + 1,
                fmt_vec(lost)
            ),
            Self::Cause(c) => write!(f, "{c}"),
        }
    }
}

fn row_name(r: usize) -> &'static str {
    ["vx", "vy", "vz", "wx", "wy", "wz"][r]
}

pub(super) fn fmt_vec(v: &Vector3<f64>) -> String {
    let c = |x: f64| if x.abs() < 5e-3 { 0.0 } else { x };
    format!("[{:.2}, {:.2}, {:.2}]", c(v.x), c(v.y), c(v.z))
}

/// Norm below which one part of a unit lost direction counts as absent.
pub(super) const PART_TOL: f64 = 1e-6;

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
            // a cause is printed once, as a cause
            if !matches!(n, SingularityNote::Cause(_)) {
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
    /// The notes' sentences (what Python's `SingularityReport.notes` holds).
    pub fn note_strings(&self) -> Vec<String> {
        self.notes.iter().map(|n| n.to_string()).collect()
    }

    pub(super) fn kinds_str(&self) -> String {
        self.kinds
            .iter()
            .map(|k| k.as_str())
            .collect::<Vec<_>>()
            .join(" + ")
    }
}
