//! The geometric causes of a singularity: which joint axes, as lines in space at the analysed
//! configuration, are parallel, collinear, coplanar or meet in a point, or which point of the arm
//! lies on an axis or in a plane of two axes.
//!
//! **How.** A revolute joint's column of the unit-free Jacobian is the twist of its axis line
//! (`[z x (p - o); z]`), a prismatic joint's the free vector `[z; 0]`. The rank is lost when
//! some set of columns becomes dependent although it is independent at generic
//! configurations. Every subset `S` of the support's columns is tested (support of at most
//! [`MAX_SUPPORT`] joints): `S` is *deficient* when its rank at `q` (tolerance
//! [`SUBSET_SLACK`] times the report's) is below its rank at the generic samples; the minimal
//! deficient subsets (no deficient proper subset) are the causes. Each is then described from
//! the lines' geometry by the first pattern that holds, in this order:
//!
//! | relation | meaning |
//! |---|---|
//! | `collinear` | the axes are one line (two equal columns) |
//! | `parallel` | the axes are parallel (four parallel lines span only three twists) |
//! | `coplanar` | the axes lie in one plane (three parallel axes in a plane: a stretched or folded UR elbow) |
//! | `concurrent` | the axes meet in one point |
//! | `point_on_axis` | the point where some of the axes meet (or the frame origin) lies on another axis |
//! | `point_in_plane` | that point lies in the plane of two other axes (parallel or meeting) |
//! | `dependent` | none of the above explains the dependence |
//!
//! Collinear causes that share a joint are merged (`1, 3, 5, 7` rather than six pairs).
//!
//! What does not live here: the kinds (wrist / elbow / shoulder) that follow from the causes
//! (`mod.rs`), the unit-free scaling (`unit_free.rs`).

use crate::algorithm::kinematics::frame_placement;
use crate::data::Data;
use crate::error::Result;
use crate::linalg;
use crate::model::{JointType, Model};
use nalgebra::{DMatrix, Vector3};

/// The largest support (number of joints carrying the frame) whose subsets are searched (2^n
/// subsets); longer chains get no causes.
pub const MAX_SUPPORT: usize = 10;

/// A subset counts as dependent at `q` when its singular value is below this many times the
/// report's rank tolerance (a subset's smallest singular value is at least the full
/// Jacobian's, so near-singular configurations need the slack).
pub const SUBSET_SLACK: f64 = 1e3;

/// Angle (rad) and relative distance (times the characteristic length) within which two
/// geometric objects count as parallel, incident or coplanar when a dependent subset is
/// described.
pub const GEOMETRY_TOL: f64 = 1e-6;

/// The relation of a [`Cause`] (see the module docs for the vocabulary).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Relation {
    /// The axes are one line.
    Collinear,
    /// The axes are parallel.
    Parallel,
    /// The axes lie in one plane.
    Coplanar,
    /// The axes meet in one point.
    Concurrent,
    /// A point (where `point_axes` meet, or the frame origin) lies on the axis of `axes[0]`.
    PointOnAxis,
    /// A point (where `point_axes` meet, or the frame origin) lies in the plane of `axes`.
    PointInPlane,
    /// The columns are dependent without one of the patterns above.
    Dependent,
}

impl Relation {
    /// The lower-case name used in Python (`"collinear"`, `"point_on_axis"`, ...).
    pub fn as_str(&self) -> &'static str {
        match self {
            Relation::Collinear => "collinear",
            Relation::Parallel => "parallel",
            Relation::Coplanar => "coplanar",
            Relation::Concurrent => "concurrent",
            Relation::PointOnAxis => "point_on_axis",
            Relation::PointInPlane => "point_in_plane",
            Relation::Dependent => "dependent",
        }
    }
}

/// One geometric cause of a singularity: a minimal set of joints whose Jacobian columns are
/// dependent at the analysed configuration, and the relation of their axes that makes them so.
/// Joints are 0-based model indices; [`Display`](std::fmt::Display) counts from 1.
#[derive(Debug, Clone, PartialEq)]
pub struct Cause {
    /// Every joint of the dependent set, increasing.
    pub joints: Vec<usize>,
    /// How their axes are related.
    pub relation: Relation,
    /// For `point_on_axis` / `point_in_plane`: the joints whose axes meet in the point (empty:
    /// the point is the frame origin); empty otherwise.
    pub point_axes: Vec<usize>,
    /// For `point_on_axis`: the axis the point lies on; for `point_in_plane`: the two axes
    /// spanning the plane; empty otherwise.
    pub axes: Vec<usize>,
    /// The point of `point_on_axis` / `point_in_plane`, or where `concurrent` axes meet (world
    /// coordinates).
    pub point: Option<Vector3<f64>>,
}

fn list(j: &[usize]) -> String {
    let n: Vec<String> = j.iter().map(|x| (x + 1).to_string()).collect();
    match n.len() {
        0 => String::new(),
        1 => n[0].clone(),
        k => format!("{} and {}", n[..k - 1].join(", "), n[k - 1]),
    }
}

fn joints_phrase(j: &[usize]) -> String {
    if j.len() == 1 {
        format!("the axis of joint {}", list(j))
    } else {
        format!("the axes of joints {}", list(j))
    }
}

impl std::fmt::Display for Cause {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let point = || {
            if self.point_axes.is_empty() {
                "the frame origin".to_string()
            } else {
                format!("the point where {} meet", joints_phrase(&self.point_axes))
            }
        };
        match self.relation {
            Relation::Collinear => write!(f, "{} are collinear", joints_phrase(&self.joints)),
            Relation::Parallel => write!(f, "{} are parallel", joints_phrase(&self.joints)),
            Relation::Coplanar => write!(f, "{} lie in one plane", joints_phrase(&self.joints)),
            Relation::Concurrent => write!(f, "{} meet in one point", joints_phrase(&self.joints)),
            Relation::PointOnAxis => {
                write!(f, "{} lies on {}", point(), joints_phrase(&self.axes))
            }
            Relation::PointInPlane => {
                write!(
                    f,
                    "{} lies in the plane of {}",
                    point(),
                    joints_phrase(&self.axes)
                )
            }
            Relation::Dependent => write!(
                f,
                "the motions of joints {} are linearly dependent",
                list(&self.joints)
            ),
        }
    }
}

/// A joint as a line (revolute) or a free direction (prismatic) at the analysed configuration.
#[derive(Debug, Clone, Copy)]
struct Line {
    o: Vector3<f64>,
    z: Vector3<f64>,
    revolute: bool,
}

/// Geometric predicates with the tolerances of one report.
struct Geometry {
    lines: Vec<Line>,
    angle: f64,
    dist: f64,
}

impl Geometry {
    fn parallel(&self, a: usize, b: usize) -> bool {
        self.lines[a].z.cross(&self.lines[b].z).norm() <= self.angle
    }
    fn on_line(&self, p: &Vector3<f64>, a: usize) -> bool {
        let l = &self.lines[a];
        let d = p - l.o;
        (d - l.z * l.z.dot(&d)).norm() <= self.dist
    }
    fn collinear(&self, a: usize, b: usize) -> bool {
        self.parallel(a, b) && self.on_line(&self.lines[b].o, a)
    }
    /// The point where two non-parallel axes meet.
    fn meet(&self, a: usize, b: usize) -> Option<Vector3<f64>> {
        if self.parallel(a, b) {
            return None;
        }
        let (la, lb) = (&self.lines[a], &self.lines[b]);
        let w = la.o - lb.o;
        let (aa, bb, ab) = (1.0, 1.0, la.z.dot(&lb.z));
        let (d, e) = (la.z.dot(&w), lb.z.dot(&w));
        let den = aa * bb - ab * ab;
        let s = (ab * e - bb * d) / den;
        let t = (aa * e - ab * d) / den;
        let (pa, pb) = (la.o + la.z * s, lb.o + lb.z * t);
        ((pa - pb).norm() <= self.dist).then(|| 0.5 * (pa + pb))
    }
    /// The plane `(point, unit normal)` of two distinct axes that are parallel or meet.
    fn plane(&self, a: usize, b: usize) -> Option<(Vector3<f64>, Vector3<f64>)> {
        let (la, lb) = (&self.lines[a], &self.lines[b]);
        if self.parallel(a, b) {
            let d = lb.o - la.o;
            let n = la.z.cross(&d);
            return (n.norm() > self.dist).then(|| (la.o, n.normalize()));
        }
        self.meet(a, b).map(|p| (p, la.z.cross(&lb.z).normalize()))
    }
    fn in_plane(&self, p: &Vector3<f64>, plane: &(Vector3<f64>, Vector3<f64>)) -> bool {
        plane.1.dot(&(p - plane.0)).abs() <= self.dist
    }
    fn line_in_plane(&self, a: usize, plane: &(Vector3<f64>, Vector3<f64>)) -> bool {
        let l = &self.lines[a];
        plane.1.dot(&l.z).abs() <= self.angle && self.in_plane(&l.o, plane)
    }
}

fn cause(joints: &[usize], relation: Relation) -> Cause {
    Cause {
        joints: joints.to_vec(),
        relation,
        point_axes: Vec::new(),
        axes: Vec::new(),
        point: None,
    }
}

/// Which task rows take part, as far as the patterns care.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Rows {
    /// All six: columns are twists of the axes, independent of any point.
    Twist,
    /// Some linear rows but not all six: the frame origin matters (a revolute axis through it
    /// moves it not at all, two axes whose plane holds it move it along one line).
    Partial,
    /// Angular rows only: columns are the axis directions.
    Directions,
}

/// Describe the dependent subset `s` (model joint indices) by the first pattern that holds.
fn describe(g: &Geometry, s: &[usize], origin: &Vector3<f64>, rows: Rows) -> Cause {
    if rows == Rows::Directions || s.iter().any(|&j| !g.lines[j].revolute) {
        let all_parallel = s.iter().all(|&j| g.parallel(s[0], j));
        return cause(
            s,
            if all_parallel {
                Relation::Parallel
            } else {
                Relation::Dependent
            },
        );
    }
    if s.len() == 1 {
        if g.on_line(origin, s[0]) {
            return Cause {
                axes: s.to_vec(),
                point: Some(*origin),
                ..cause(s, Relation::PointOnAxis)
            };
        }
        return cause(s, Relation::Dependent);
    }
    if s.iter().all(|&j| g.collinear(s[0], j)) {
        return cause(s, Relation::Collinear);
    }
    if rows == Rows::Partial {
        if let Some(c) = point_patterns(g, s, &[(*origin, Vec::new())]) {
            return c;
        }
    }
    let pairs: Vec<(usize, usize)> = s
        .iter()
        .enumerate()
        .flat_map(|(i, &a)| s[i + 1..].iter().map(move |&b| (a, b)))
        .collect();
    let plane = pairs.iter().find_map(|&(a, b)| g.plane(a, b));
    let coplanar = plane.is_some_and(|p| s.iter().all(|&j| g.line_in_plane(j, &p)));
    if s.iter().all(|&j| g.parallel(s[0], j)) {
        return cause(
            s,
            if s.len() == 3 && coplanar {
                Relation::Coplanar
            } else {
                Relation::Parallel
            },
        );
    }
    // Points where two or more of the axes meet, each with every axis through it.
    let mut points: Vec<(Vector3<f64>, Vec<usize>)> = Vec::new();
    for &(a, b) in &pairs {
        if let Some(p) = g.meet(a, b) {
            let group: Vec<usize> = s.iter().copied().filter(|&j| g.on_line(&p, j)).collect();
            if !points.iter().any(|(_, q)| *q == group) {
                points.push((p, group));
            }
        }
    }
    if let Some((p, _)) = points.iter().find(|(_, q)| q.len() == s.len()) {
        return Cause {
            point: Some(*p),
            ..cause(s, Relation::Concurrent)
        };
    }
    if coplanar {
        return cause(s, Relation::Coplanar);
    }
    points.sort_by_key(|(_, q)| std::cmp::Reverse(q.len()));
    point_patterns(g, s, &points).unwrap_or_else(|| cause(s, Relation::Dependent))
}

/// The point pattern (a point on another axis, or in the plane of two others) leaving the
/// fewest joints of `s` unexplained; a point on an axis first. `points`: each point with the
/// axes of `s` through it (empty: the frame origin).
fn point_patterns(
    g: &Geometry,
    s: &[usize],
    points: &[(Vector3<f64>, Vec<usize>)],
) -> Option<Cause> {
    let mut best: Option<(usize, Cause)> = None;
    for (p, group) in points {
        let rest: Vec<usize> = s.iter().copied().filter(|j| !group.contains(j)).collect();
        let mut consider = |axes: Vec<usize>, relation: Relation| {
            let left = s.len() - group.len() - axes.len();
            if best.as_ref().map_or(true, |(l, _)| left < *l) {
                best = Some((
                    left,
                    Cause {
                        point_axes: group.clone(),
                        axes,
                        point: Some(*p),
                        ..cause(s, relation)
                    },
                ));
            }
        };
        for &a in &rest {
            if g.on_line(p, a) {
                consider(vec![a], Relation::PointOnAxis);
            }
        }
        for (i, &a) in rest.iter().enumerate() {
            for &b in &rest[i + 1..] {
                if let Some(pl) = g.plane(a, b) {
                    if g.in_plane(p, &pl) {
                        consider(vec![a, b], Relation::PointInPlane);
                    }
                }
            }
        }
    }
    best.map(|(_, c)| c)
}

/// Rank of the columns `cols` of `m` with the absolute tolerance `tol`.
fn subset_rank(m: &DMatrix<f64>, cols: &[usize], tol: f64) -> Result<usize> {
    let sub = DMatrix::from_fn(m.nrows(), cols.len(), |i, j| m[(i, cols[j])]);
    Ok(linalg::singular_values(&sub)?
        .iter()
        .filter(|&&x| x > tol)
        .count())
}

/// What [`causes`] needs from the analysis at the singular configuration.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Analysed<'a> {
    /// The unit-free Jacobian at the analysed configuration (forward kinematics in `data`).
    pub jt: &'a DMatrix<f64>,
    /// Its rank tolerance.
    pub tol: f64,
    /// The unit-free Jacobians (with their tolerances) at generic configurations.
    pub samples: &'a [(DMatrix<f64>, f64)],
    /// The characteristic length.
    pub length: f64,
    /// Whether any linear row is selected.
    pub rows_linear: bool,
    /// The rank of `jt`.
    pub rank: usize,
    /// The generic rank of the selected rows.
    pub generic_rank: usize,
}

/// The causes of a singularity of `frame` (see the module docs), from the analysis `a`.
pub(crate) fn causes(
    model: &Model,
    data: &Data,
    frame: usize,
    a: &Analysed<'_>,
) -> Result<Vec<Cause>> {
    let Analysed {
        jt,
        tol,
        samples,
        length,
        rows_linear,
        rank,
        generic_rank,
    } = *a;
    let support = match model.frames[frame].parent {
        Some(j) => model.support(j),
        None => return Ok(Vec::new()),
    };
    if support.is_empty() || support.len() > MAX_SUPPORT {
        return Ok(Vec::new());
    }
    let n = support.len();
    // Minimal deficient subsets (bit masks over the support) with their rank at `q`.
    let mut deficient: Vec<(u32, usize)> = Vec::new();
    let mut masks: Vec<u32> = (1..(1u32 << n)).collect();
    masks.sort_by_key(|m| m.count_ones());
    for mask in masks {
        if deficient.iter().any(|(d, _)| mask & d == *d) {
            continue;
        }
        let cols: Vec<usize> = (0..n)
            .filter(|k| mask & (1 << k) != 0)
            .map(|k| support[k])
            .collect();
        let at_q = subset_rank(jt, &cols, SUBSET_SLACK * tol)?;
        if at_q == cols.len() {
            continue;
        }
        let mut generic = 0;
        for (m, t) in samples {
            generic = generic.max(subset_rank(m, &cols, *t)?);
        }
        if at_q < generic {
            deficient.push((mask, at_q));
        }
    }
    // A redundant support (more joints than the generic rank) loses rank without any small
    // circuit too, and then every set of rank + 1 columns spanning the whole range becomes
    // dependent as a consequence: those are dropped when another cause explains the loss, and
    // stand as one `dependent` cause of the whole support when none does.
    if n > generic_rank {
        let (small, spanning): (Vec<_>, Vec<_>) =
            deficient.into_iter().partition(|(_, r)| *r < rank);
        deficient = if small.is_empty() && !spanning.is_empty() {
            vec![((1u32 << n) - 1, rank)]
        } else {
            small
        };
    }
    let lines = (0..model.dof())
        .map(|j| {
            let t = &data.world_from_joint[j];
            Line {
                o: t.trans,
                z: (t.rot * model.joint_axes[j]).normalize(),
                revolute: model.joint_types[j] == JointType::Revolute,
            }
        })
        .collect();
    let g = Geometry {
        lines,
        angle: GEOMETRY_TOL,
        dist: GEOMETRY_TOL * length,
    };
    let origin = frame_placement(model, data, frame).trans;
    let nrows = jt.nrows();
    let kind = if nrows == 6 {
        Rows::Twist
    } else if rows_linear {
        Rows::Partial
    } else {
        Rows::Directions
    };
    let mut out: Vec<Cause> = Vec::new();
    for (mask, _) in deficient {
        let s: Vec<usize> = (0..n)
            .filter(|k| mask & (1 << k) != 0)
            .map(|k| support[k])
            .collect();
        let c = describe(&g, &s, &origin, kind);
        if c.relation == Relation::Collinear {
            if let Some(prev) = out.iter_mut().find(|p| {
                p.relation == Relation::Collinear && p.joints.iter().any(|j| c.joints.contains(j))
            }) {
                for j in c.joints {
                    if !prev.joints.contains(&j) {
                        prev.joints.push(j);
                    }
                }
                prev.joints.sort_unstable();
                continue;
            }
        }
        out.push(c);
    }
    Ok(out)
}
