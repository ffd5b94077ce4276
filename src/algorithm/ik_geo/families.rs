//! The closed-form solvers by subproblem decomposition, one per kinematic family, each on a
//! [`Chain`] (six lines in space, never a DH table):
//!
//! - **spherical wrist** (Pieper): the last three revolute axes meet at `w`, so `w`'s image
//!   `p_w = p_T + R (w - M_p)` depends on joints 1-3 only. [`position3`] places it (closed forms
//!   for axes 2 || 3, 1 meets 2, 2 meets 3, 1 || 2, and 1 meets 2 with joint 3 prismatic, as in
//!   the Stanford arm), then [`wrist`] solves `R_4 R_5 R_6 = (R_1 R_2 R_3)^T R` by subproblems 2
//!   and 1. The wrist at the base is the same on the reversed chain.
//! - **three parallel** (the UR family: axes 2, 3, 4 parallel): the components along `h_2` of
//!   the position and of `R h_6` do not depend on joints 2-4, which gives two equations linear in
//!   `(cos q_1, sin q_1)` and `(cos q_5, sin q_5)`; solved by elimination (two subproblems 4
//!   when one equation lacks `q_5`, a quartic otherwise), then `q_6` by subproblem 1, `q_3` by
//!   subproblem 3 and `q_2`, `q_4` by subproblem 1.
//!
//! Here `R = R_target M_R^T` is `R_1 ... R_6` with `R_i = rot(h_i, q_i)` about the zero-pose axes.
//! Candidates go back unpolished: [`super::ik_all`] polishes, deduplicates and decides the status.

use super::geometry::Chain;
use super::subproblems::{real_roots, rot, rot_vec, sp1, sp1_angle, sp2, sp3, sp4, Roots};
use crate::model::JointType;
use crate::spatial::SE3;
use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

/// Tolerance (relative) for the singular configurations the solvers look for.
const SING_TOL: f64 = 1e-7;

/// The family a chain belongs to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Family {
    /// The last three axes meet at the wrist centre (world point at the reference pose).
    SphericalWrist(Vector3<f64>),
    /// The first three axes meet (solved on the reversed chain).
    SphericalWristBase,
    /// Axes 2, 3, 4 are parallel (UR family).
    ThreeParallel,
    /// Axes 3, 4, 5 are parallel (solved on the reversed chain).
    ThreeParallelBase,
    /// Six revolute joints in no family: the general 6R elimination ([`super::general`]).
    General6R,
    /// The same on the reversed chain (where the elimination degenerates on the chain itself).
    General6RBase,
}

impl Family {
    /// The solver's name without looking at the chain: `"spherical_wrist"`, `"three_parallel"`
    /// or `"general_6r"` (the elimination, whatever structure the chain has; see
    /// [`Family::name_on`] for the name `ik_all` reports).
    pub fn as_str(&self) -> &'static str {
        match self {
            Family::SphericalWrist(_) | Family::SphericalWristBase => "spherical_wrist",
            Family::ThreeParallel | Family::ThreeParallelBase => "three_parallel",
            Family::General6R | Family::General6RBase => "general_6r",
        }
    }

    /// The name reported as `solver` for this family on chain `c`: the closed-form families
    /// by their name; the elimination by the structure the chain has: `"two_intersecting"` when
    /// two successive axes meet (for example axes 5 and 6, a wrist that is not spherical),
    /// else `"two_parallel"` when two successive axes are parallel, else `"general_6r"`. Those
    /// chains have no closed-form family here and are solved by the general-6R elimination
    /// (every real solution, at most 16), not by IK-Geo's 1-D search for those families.
    pub fn name_on(&self, c: &Chain) -> &'static str {
        match self {
            Family::General6R | Family::General6RBase => {
                if (0..5).any(|i| c.intersection(i, i + 1).is_some()) {
                    "two_intersecting"
                } else if (0..5).any(|i| c.parallel(i, i + 1)) {
                    "two_parallel"
                } else {
                    "general_6r"
                }
            }
            _ => self.as_str(),
        }
    }
}

/// A one-parameter family of solutions found by a solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FreeKind {
    /// The wrist's first and last axes are aligned (or, for the UR family, the last axis is
    /// parallel to the three parallel ones).
    Wrist,
    /// The point joints 2.. position lies on joint 1's axis.
    Shoulder,
}

impl FreeKind {
    /// `"wrist"` or `"shoulder"`.
    pub fn as_str(&self) -> &'static str {
        match self {
            FreeKind::Wrist => "wrist",
            FreeKind::Shoulder => "shoulder",
        }
    }
}

/// Candidates and what the solver met on the way.
#[derive(Debug, Default)]
pub struct Raw {
    /// Candidate chain configurations (6 values each).
    pub q: Vec<[f64; 6]>,
    /// Two branches coincided (a double root) somewhere.
    pub tangent: bool,
    /// A family of solutions (one representative per branch is returned).
    pub continuum: Option<FreeKind>,
    /// Some equation had no exact solution (its least-squares candidate was kept).
    pub least_squares: Vec<&'static str>,
}

impl Raw {
    fn note(&mut self, f: super::subproblems::SpFlags, why: &'static str, free: Option<FreeKind>) {
        self.tangent |= f.tangent;
        if f.least_squares && !self.least_squares.contains(&why) {
            self.least_squares.push(why);
        }
        if f.continuum && !f.least_squares && self.continuum.is_none() {
            self.continuum = free;
        }
    }
}

/// Which family `c` belongs to, or `None` when no closed form here applies.
pub fn classify(c: &Chain) -> Option<Family> {
    let rev = |r: std::ops::Range<usize>| r.into_iter().all(|i| c.kinds[i] == JointType::Revolute);
    if rev(3..6) {
        if let Some(w) = c.common_point(3, 4, 5) {
            if position3_case(c).is_some() {
                return Some(Family::SphericalWrist(w));
            }
        }
    }
    if rev(0..3) && c.common_point(0, 1, 2).is_some() {
        let r = c.reversed();
        if position3_case(&r).is_some() {
            return Some(Family::SphericalWristBase);
        }
    }
    if rev(0..6) {
        if c.parallel(1, 2) && c.parallel(2, 3) && !c.parallel(0, 1) && !c.parallel(4, 1) {
            return Some(Family::ThreeParallel);
        }
        if c.parallel(2, 3) && c.parallel(3, 4) && !c.parallel(5, 4) && !c.parallel(1, 4) {
            return Some(Family::ThreeParallelBase);
        }
        if super::general::applicable(c) {
            return Some(Family::General6R);
        }
        if super::general::applicable(&c.reversed()) {
            return Some(Family::General6RBase);
        }
    }
    None
}

/// Every candidate for `target` (`world_from_frame`) on a chain of family `fam`.
pub fn solve(c: &Chain, fam: Family, target: &SE3) -> Raw {
    let mut raw = Raw {
        q: Vec::with_capacity(16),
        ..Raw::default()
    };
    match fam {
        Family::SphericalWrist(w) => spherical_wrist(c, target, &w, &mut raw),
        Family::ThreeParallel => three_parallel(c, target, &mut raw),
        Family::General6R => {
            super::general::solve(c, target, &mut raw);
        }
        Family::SphericalWristBase | Family::ThreeParallelBase | Family::General6RBase => {
            let r = c.reversed();
            let t = target.inverse();
            let mut sub = Raw {
                q: Vec::with_capacity(16),
                ..Raw::default()
            };
            match fam {
                Family::SphericalWristBase => {
                    if let Some(w) = r.common_point(3, 4, 5) {
                        spherical_wrist(&r, &t, &w, &mut sub)
                    }
                }
                Family::General6RBase => {
                    super::general::solve(&r, &t, &mut sub);
                }
                _ => three_parallel(&r, &t, &mut sub),
            }
            for q in sub.q.iter_mut() {
                q.reverse();
            }
            raw = sub;
        }
    }
    raw
}

/// Which closed form places the wrist centre for joints 1-3 of `c`.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Pos3 {
    /// Axes 2 and 3 parallel.
    Parallel23,
    /// Axes 1 and 2 meet at the point.
    Meet12(Vector3<f64>),
    /// Axes 2 and 3 meet at the point.
    Meet23(Vector3<f64>),
    /// Axes 1 and 2 parallel.
    Parallel12,
    /// Axes 1 and 2 meet at the point, joint 3 prismatic.
    Meet12Prismatic(Vector3<f64>),
}

fn position3_case(c: &Chain) -> Option<Pos3> {
    use JointType::Revolute as R;
    match (c.kinds[0], c.kinds[1], c.kinds[2]) {
        (R, R, R) => {
            if c.parallel(1, 2) && !c.parallel(0, 1) {
                Some(Pos3::Parallel23)
            } else if let Some(x) = c.intersection(0, 1) {
                Some(Pos3::Meet12(x))
            } else if let Some(x) = c.intersection(1, 2) {
                Some(Pos3::Meet23(x))
            } else if c.parallel(0, 1) && !c.parallel(1, 2) {
                Some(Pos3::Parallel12)
            } else {
                None
            }
        }
        (R, R, JointType::Prismatic) => c.intersection(0, 1).map(Pos3::Meet12Prismatic),
        _ => None,
    }
}

/// `E_i(q) x` for chain joint `i`.
fn move_point(c: &Chain, i: usize, q: f64, x: &Vector3<f64>) -> Vector3<f64> {
    match c.kinds[i] {
        JointType::Revolute => c.p[i] + rot(&c.h[i], q) * (x - c.p[i]),
        JointType::Prismatic => x + c.h[i] * q,
    }
}

fn rot_of(c: &Chain, i: usize, q: f64) -> Matrix3<f64> {
    match c.kinds[i] {
        JointType::Revolute => rot(&c.h[i], q),
        JointType::Prismatic => Matrix3::identity(),
    }
}

/// Every `(q_1, q_2, q_3)` with `E_1 E_2 E_3 w = pw` (see [`Pos3`] for the cases).
fn position3(c: &Chain, w: &Vector3<f64>, pw: &Vector3<f64>, raw: &mut Raw) -> Vec<[f64; 3]> {
    let (h, p) = (&c.h, &c.p);
    let mut out = Vec::new();
    let Some(case) = position3_case(c) else {
        return out;
    };
    match case {
        Pos3::Parallel23 => {
            // h2 . E1^-1 pw = h2 . w (rotations about axes parallel to h2 keep that component)
            let (t1s, f) = sp4(&h[1], &(pw - p[0]), &h[0], h[1].dot(&(w - p[0])));
            raw.note(
                f,
                "the wrist centre is out of reach along joint 2's axis",
                Some(FreeKind::Shoulder),
            );
            for t1 in t1s {
                let q1 = -t1;
                let x = move_point(c, 0, -q1, pw);
                let (q3s, f) = sp3(&(w - p[2]), &(p[1] - p[2]), &h[2], (x - p[1]).norm());
                raw.note(
                    f,
                    "the wrist centre is out of the upper arm and forearm's reach",
                    None,
                );
                for q3 in q3s {
                    let y = move_point(c, 2, q3, w);
                    let (q2, _) = sp1(&(y - p[1]), &(x - p[1]), &h[1]);
                    out.push([q1, q2, q3]);
                }
            }
        }
        Pos3::Meet12(x0) => {
            let u = pw - x0;
            let (q3s, f) = sp3(&(w - p[2]), &(x0 - p[2]), &h[2], u.norm());
            raw.note(
                f,
                "the wrist centre is out of the upper arm and forearm's reach",
                None,
            );
            for q3 in q3s {
                let v = move_point(c, 2, q3, w) - x0;
                push_sp2(&u, &v, c, 0, 1, raw, &mut |a, b| out.push([a, b, q3]));
            }
        }
        Pos3::Meet23(x0) => {
            let (t1s, f) = sp3(&(pw - p[0]), &(x0 - p[0]), &h[0], (w - x0).norm());
            raw.note(
                f,
                "the wrist centre is out of reach",
                Some(FreeKind::Shoulder),
            );
            for t1 in t1s {
                let q1 = -t1;
                let x = move_point(c, 0, -q1, pw);
                push_sp2(&(x - x0), &(w - x0), c, 1, 2, raw, &mut |a, b| {
                    out.push([q1, a, b])
                });
            }
        }
        Pos3::Parallel12 => {
            let (q3s, f) = sp4(&h[0], &(w - p[2]), &h[2], h[0].dot(&(pw - p[2])));
            raw.note(
                f,
                "the wrist centre is out of reach along joint 1's axis",
                None,
            );
            for q3 in q3s {
                let y = move_point(c, 2, q3, w);
                let (q2s, f) = sp3(&(y - p[1]), &(p[0] - p[1]), &h[1], (pw - p[0]).norm());
                raw.note(f, "the wrist centre is out of the arm's reach", None);
                for q2 in q2s {
                    let z = move_point(c, 1, q2, &y);
                    let (q1, f) = sp1(&(z - p[0]), &(pw - p[0]), &h[0]);
                    raw.note(f, "", Some(FreeKind::Shoulder));
                    out.push([q1, q2, q3]);
                }
            }
        }
        Pos3::Meet12Prismatic(x0) => {
            // |a + t h3| = |pw - x0|: t^2 + 2 (a . h3) t + |a|^2 - r^2 = 0
            let a = w - x0;
            let u = pw - x0;
            let b = a.dot(&h[2]);
            let disc = b * b - (a.norm_squared() - u.norm_squared());
            let s2 = c.scale * c.scale;
            let ts: Vec<f64> = if disc < -SING_TOL * s2 {
                raw.least_squares.push(
                    "the wrist centre is closer to the shoulder than the prismatic joint reaches",
                );
                if disc < -super::subproblems::LS_KEEP * s2 {
                    Vec::new()
                } else {
                    vec![-b]
                }
            } else if disc <= SING_TOL * s2 * 1e-2 {
                raw.tangent = true;
                vec![-b]
            } else {
                let s = disc.sqrt();
                vec![-b + s, -b - s]
            };
            for t in ts {
                let v = a + h[2] * t;
                push_sp2(&u, &v, c, 0, 1, raw, &mut |q1, q2| out.push([q1, q2, t]));
            }
        }
    }
    out
}

/// `(q_i, q_j)` with `R_i R_j v = u` (axes `i`, `j` through a common point), by subproblem 2
/// on `rot(h_i, -q_i) u = rot(h_j, q_j) v`; `u` on axis `i` frees `q_i` (shoulder family).
fn push_sp2(
    u: &Vector3<f64>,
    v: &Vector3<f64>,
    c: &Chain,
    i: usize,
    j: usize,
    raw: &mut Raw,
    out: &mut dyn FnMut(f64, f64),
) {
    if u.cross(&c.h[i]).norm() <= SING_TOL * u.norm().max(c.scale * 1e-12) {
        // u on axis i: any q_i, then q_j by subproblem 4 on the angle to h_i.
        raw.continuum.get_or_insert(FreeKind::Shoulder);
        let (qj, f) = sp1(v, u, &c.h[j]);
        raw.note(f, "the wrist centre is out of reach", None);
        out(0.0, qj);
        return;
    }
    let (sols, f) = sp2(u, v, &c.h[i], &c.h[j]);
    raw.note(f, "the wrist centre is out of reach", None);
    for (a, b) in sols {
        out(-a, b);
    }
}

/// A unit vector perpendicular to `k`.
pub(super) fn perpendicular(k: &Vector3<f64>) -> Vector3<f64> {
    let e = if k.x.abs() < 0.6 {
        Vector3::x()
    } else if k.y.abs() < 0.6 {
        Vector3::y()
    } else {
        Vector3::z()
    };
    k.cross(&e).normalize()
}

/// Every `(q_4, q_5, q_6)` with `rot(h_4, q_4) rot(h_5, q_5) rot(h_6, q_6) = rw` (axes `i..i+3`).
fn wrist(c: &Chain, i: usize, rw: &Matrix3<f64>, raw: &mut Raw) -> Vec<[f64; 3]> {
    let (h4, h5, h6) = (&c.h[i], &c.h[i + 1], &c.h[i + 2]);
    let a = rw * h6;
    let mut out = Vec::new();
    if h4.cross(&a).norm() < SING_TOL && (h4.dot(h5).abs() - h5.dot(h6).abs()).abs() < SING_TOL {
        // axes 4 and 6 aligned: q_6 = 0 represents the family
        raw.continuum.get_or_insert(FreeKind::Wrist);
        let (q4, _) = sp1(h5, &(rw * h5), h4);
        let v = perpendicular(h5);
        let (q5, _) = sp1(&v, &(rot(h4, -q4) * rw * v), h5);
        out.push([q4, q5, 0.0]);
        return out;
    }
    let (sols, f) = sp2(&a, h6, h4, h5);
    raw.note(f, "the wrist cannot reach the orientation", None);
    let v = perpendicular(h6);
    for (t4, q5) in sols {
        let q4 = -t4;
        let m = rot(h5, -q5) * rot(h4, -q4) * rw;
        let (q6, _) = sp1(&v, &(m * v), h6);
        out.push([q4, q5, q6]);
    }
    out
}

fn spherical_wrist(c: &Chain, t: &SE3, w: &Vector3<f64>, raw: &mut Raw) {
    let r = t.rot * c.m.rot.transpose();
    let pw = t.trans + r * (w - c.m.trans);
    for q in position3(c, w, &pw, raw) {
        let r03 = rot_of(c, 0, q[0]) * rot_of(c, 1, q[1]) * rot_of(c, 2, q[2]);
        let rw = r03.transpose() * r;
        for qw in wrist(c, 3, &rw, raw) {
            raw.q.push([q[0], q[1], q[2], qw[0], qw[1], qw[2]]);
        }
    }
}

/// `h . rot(k, s q) u = [a, b] . (cos q, sin q) + e` as `(a, b, e)` (`s = +-1`).
fn lin(h: &Vector3<f64>, k: &Vector3<f64>, u: &Vector3<f64>, s: f64) -> (f64, f64, f64) {
    let ku = k.dot(u);
    (h.dot(&(u - k * ku)), s * h.dot(&k.cross(u)), h.dot(k) * ku)
}

fn three_parallel(c: &Chain, t: &SE3, raw: &mut Raw) {
    let (h, mut p) = (&c.h, c.p);
    // points on axes 5 and 6 at their intersection when they meet (the UR wrist), which takes
    // q_5 out of the position equation
    if let Some(x) = c.intersection(4, 5) {
        p[4] = x;
        p[5] = x;
    }
    let r = t.rot * c.m.rot.transpose();
    let p6t = c.m.trans - p[5];
    let ua = t.trans - p[0] - r * p6t;
    let ub = r * h[5];
    // (A): h2 . R1^T ua = h2 . (p5 - p1) + h2 . R5 (p6 - p5);  (B): h2 . R1^T ub = h2 . R5 h6
    let (a1, b1, e1) = lin(&h[1], &h[0], &ua, -1.0);
    let (a5, b5, e5) = lin(&h[1], &h[4], &(p[5] - p[4]), 1.0);
    let (c1, d1, f1) = lin(&h[1], &h[0], &ub, -1.0);
    let (c5, d5, f5) = lin(&h[1], &h[4], &h[5], 1.0);
    let k = h[1].dot(&(p[4] - p[0]));
    let s = c.scale;
    // rows scaled to be dimensionless
    let m1 = Matrix2::new(a1 / s, b1 / s, c1, d1);
    let m5 = Matrix2::new(a5 / s, b5 / s, c5, d5);
    let d = Vector2::new((e5 + k - e1) / s, f5 - f1);
    let mut pairs: Vec<(f64, f64)> = Vec::with_capacity(4);
    let det = m5.determinant();
    let n5 = m5.norm();
    if det.abs() <= 1e-9 * (n5 * n5).max(1e-300) {
        // rank 1: the combination u^T (row) free of q5 gives q1, the other row q5
        let col = if m5.column(0).norm() >= m5.column(1).norm() {
            0
        } else {
            1
        };
        let u = Vector2::new(-m5[(1, col)], m5[(0, col)]);
        let u = if u.norm() > 0.0 {
            u.normalize()
        } else {
            Vector2::new(1.0, 0.0)
        };
        let wv = Vector2::new(u.y, -u.x);
        let (ax, bx, ex) = (u.dot(&m1.column(0)), u.dot(&m1.column(1)), u.dot(&d));
        let q1s = solve_cos_sin(
            ax,
            bx,
            ex,
            raw,
            Some(FreeKind::Shoulder),
            "the wrist is inside the cylinder the shoulder offset sweeps",
        );
        for q1 in q1s {
            let (s1, c1) = q1.sin_cos();
            let x1 = Vector2::new(c1, s1);
            let rhs = wv.dot(&(m1 * x1 - d));
            let (a, b) = (wv.dot(&m5.column(0)), wv.dot(&m5.column(1)));
            for q5 in solve_cos_sin(
                a,
                b,
                rhs,
                raw,
                None,
                "the tool axis cannot take that angle to the parallel axes",
            ) {
                pairs.push((q1, q5));
            }
        }
    } else {
        // x5 = M5^-1 (M1 x1 - d) on the unit circle: a quartic in tan(q1 / 2)
        let inv = m5.try_inverse().unwrap_or_else(Matrix2::identity);
        let n = inv * m1;
        let g = inv * d;
        let qm = n.transpose() * n;
        let l = -2.0 * n.transpose() * g;
        let k0 = g.norm_squared() - 1.0;
        // x1 = ((1 - t^2), 2 t) / (1 + t^2); multiply by (1 + t^2)^2
        let (q11, q12, q22) = (qm[(0, 0)], qm[(0, 1)], qm[(1, 1)]);
        let coef = [
            q11 - l[0] + k0,
            -4.0 * q12 + 2.0 * l[1],
            -2.0 * q11 + 4.0 * q22 + 2.0 * k0,
            4.0 * q12 + 2.0 * l[1],
            q11 + l[0] + k0,
        ];
        let mut q1s: Vec<f64> = real_roots(&coef).iter().map(|t| 2.0 * t.atan()).collect();
        // q1 = pi is the root at infinity
        let f = |q: f64| {
            let x = Vector2::new(q.cos(), q.sin());
            (n * x - g).norm_squared() - 1.0
        };
        if f(std::f64::consts::PI).abs() < 1e-9 {
            q1s.push(std::f64::consts::PI);
        }
        for q1 in q1s {
            let x5 = n * Vector2::new(q1.cos(), q1.sin()) - g;
            pairs.push((q1, super::subproblems::atan2(x5.y, x5.x)));
        }
    }
    // per (q1, q5) pair the elbow's two candidates share everything but q3: the matrices are
    // formed once, vectors rotated by Rodrigues where only a product is needed
    let v = perpendicular(&h[1]);
    let s3 = h[2].dot(&h[1]).signum();
    let s4 = h[3].dot(&h[1]).signum();
    let (p23, p34) = (p[2] - p[1], p[3] - p[2]);
    let rt = r.transpose();
    let tp = t.trans - p[0];
    for (q1, q5) in pairs {
        let r1 = rot(&h[0], q1);
        let r5 = rot(&h[4], q5);
        let r5t = r5.transpose();
        // R6 (R^T R1 h2) = R5^T h2
        let pa = rt * (r1 * h[1]);
        let q6 = if pa.cross(&h[5]).norm() < SING_TOL {
            raw.continuum.get_or_insert(FreeKind::Wrist);
            0.0
        } else {
            sp1_angle(&pa, &(r5t * h[1]), &h[5])
        };
        let r6 = rot(&h[5], q6);
        // R234 = R1^T R R6^T R5^T, a rotation about h2 by th: read from its action on v
        let r1t = r1.transpose();
        let w = r1t * (r * (r6.transpose() * (r5t * v)));
        let th = sp1_angle(&v, &w, &h[1]);
        let y = r1t * tp
            - rot_vec(
                &h[1],
                th,
                &((p[4] - p[3]) + r5 * ((p[5] - p[4]) + r6 * p6t)),
            )
            - (p[1] - p[0]);
        let (q3s, f) = sp3(&p34, &(-p23), &h[2], y.norm());
        raw.note(
            f,
            "the wrist is out of the upper arm and forearm's reach",
            None,
        );
        // the parallel axes may point either way: th = q2 + s3 q3 + s4 q4
        for q3 in q3s {
            let (q2, _) = sp1(&(p23 + rot_vec(&h[2], q3, &p34)), &y, &h[1]);
            raw.q.push([q1, q2, q3, s4 * (th - q2 - s3 * q3), q5, q6]);
        }
    }
}

/// Every `q` with `a cos q + b sin q = e` (at most 2).
fn solve_cos_sin(
    a: f64,
    b: f64,
    e: f64,
    raw: &mut Raw,
    free: Option<FreeKind>,
    why: &'static str,
) -> Roots {
    let r = (a * a + b * b).sqrt();
    let scale = r.max(e.abs()).max(1e-300);
    let mut f = super::subproblems::SpFlags::default();
    let out = if r <= 1e-9 * scale.max(1.0) {
        f.continuum = true;
        if e.abs() > 1e-7 {
            f.least_squares = true;
        }
        Roots::one(0.0)
    } else {
        let phi = super::subproblems::atan2(b, a);
        let x = e / r;
        if x.abs() > 1.0 + 1e-9 {
            f.least_squares = true;
            if x.abs() > 1.0 + super::subproblems::LS_KEEP {
                Roots::NONE
            } else {
                Roots::one(if x > 0.0 {
                    phi
                } else {
                    phi + std::f64::consts::PI
                })
            }
        } else if x.abs() >= 1.0 - 1e-9 {
            f.tangent = true;
            Roots::one(if x > 0.0 {
                phi
            } else {
                phi + std::f64::consts::PI
            })
        } else {
            let t = x.acos();
            Roots::two(phi + t, phi - t)
        }
    };
    raw.note(f, why, free);
    out
}
