//! Manipulability scans over one or two joints, with the singular loci refined along the grid
//! lines. What does not live here: the report (`mod.rs`), the search (`search.rs`).

use crate::data::Data;
use crate::error::{Error, Result};
use crate::linalg;
use crate::model::{JointType, Model};
use nalgebra::{DMatrix, Matrix6xX};

use super::Axes;
use crate::algorithm::jacobian::{check_frame, frame_jacobian_unchecked, Reference};
use crate::algorithm::kinematics::forward_kinematics_unchecked;

/// The result of [`manipulability_scan`].
#[derive(Debug, Clone, PartialEq)]
pub struct ScanResult {
    /// The scanned joints (1 or 2).
    pub joints: Vec<usize>,
    /// The grid values of each scanned joint (`grid` each).
    pub values: Vec<Vec<f64>>,
    /// Manipulability on the grid, row-major: index `a * grid + b` for `values[0][a]`,
    /// `values[1][b]` (or just `a` for one joint).
    pub manipulability: Vec<f64>,
    /// `sigma_min / sigma_max` (the inverse condition number) on the same grid.
    pub inverse_condition: Vec<f64>,
    /// Singular configurations found on the grid lines, refined to machine precision along
    /// them: each is the values of the scanned joints (1 or 2 numbers).
    pub loci: Vec<Vec<f64>>,
}

/// The grid range of joint `j`: its limits, or `[-pi, pi]` (revolute) / `[-1, 1]` m (prismatic)
/// where unlimited.
pub fn default_range(model: &Model, j: usize) -> (f64, f64) {
    let (lo, hi) = (model.lower_limits[j], model.upper_limits[j]);
    let d = match model.joint_types[j] {
        JointType::Revolute => std::f64::consts::PI,
        JointType::Prismatic => 1.0,
    };
    (
        if lo.is_finite() { lo } else { -d },
        if hi.is_finite() { hi } else { d },
    )
}

/// Relative `sigma_min / sigma_max` below which a refined point is accepted as a locus point.
pub const LOCUS_TOL: f64 = 1e-7;

struct Evaluator<'a> {
    model: &'a Model,
    frame: usize,
    rows: Vec<usize>,
    q: Vec<f64>,
    joints: Vec<usize>,
    jac: Matrix6xX<f64>,
}

impl Evaluator<'_> {
    /// (manipulability, sigma_min / sigma_max) with the scanned joints at `x`.
    fn eval(&mut self, data: &mut Data, x: &[f64]) -> Result<(f64, f64)> {
        for (k, &j) in self.joints.iter().enumerate() {
            self.q[j] = x[k];
        }
        forward_kinematics_unchecked(self.model, data, &self.q);
        frame_jacobian_unchecked(
            self.model,
            data,
            self.frame,
            Reference::World,
            &mut self.jac,
        );
        let sel = DMatrix::from_fn(self.rows.len(), self.model.dof(), |i, j| {
            self.jac[(self.rows[i], j)]
        });
        let s = linalg::singular_values(&sel)?;
        let w = s.iter().product::<f64>();
        let (smax, smin) = (
            s.first().copied().unwrap_or(0.0),
            s.last().copied().unwrap_or(0.0),
        );
        Ok((w, if smax > 0.0 { smin / smax } else { 0.0 }))
    }

    /// Golden-section search of the inverse condition on the segment `a + t (b - a)`, t in [0, 1].
    fn refine(&mut self, data: &mut Data, a: &[f64], b: &[f64]) -> Result<(Vec<f64>, f64)> {
        let at = |t: f64| -> Vec<f64> { a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect() };
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let (mut lo, mut hi) = (0.0, 1.0);
        let mut t1 = hi - g * (hi - lo);
        let mut t2 = lo + g * (hi - lo);
        let mut f1 = self.eval(data, &at(t1))?.1;
        let mut f2 = self.eval(data, &at(t2))?.1;
        for _ in 0..80 {
            if f1 <= f2 {
                hi = t2;
                t2 = t1;
                f2 = f1;
                t1 = hi - g * (hi - lo);
                f1 = self.eval(data, &at(t1))?.1;
            } else {
                lo = t1;
                t1 = t2;
                f1 = f2;
                t2 = lo + g * (hi - lo);
                f2 = self.eval(data, &at(t2))?.1;
            }
        }
        let t = if f1 <= f2 { t1 } else { t2 };
        Ok((at(t), f1.min(f2)))
    }
}

/// Manipulability scan over a grid of one or two joints (the others fixed at `q0`), on rows
/// `axes` of frame `frame`'s world Jacobian. `ranges` defaults to [`default_range`]; `grid`
/// points per joint (at least 3). `progress(done, total)` is called after each grid row; an
/// error it returns stops the scan and is returned (the Python binding's callback exceptions
/// and Ctrl-C).
///
/// Loci: along every grid line (the one line, or each row and each column of a 2-D grid) each
/// local minimum of `sigma_min / sigma_max` is refined by golden-section search between its
/// neighbours and kept when it falls to [`LOCUS_TOL`]; grid points already singular are kept too.
///
/// The same as [`manipulability_scan_with`] with the grid spelled out.
///
/// # Errors
/// As [`manipulability_scan_with`].
#[allow(clippy::too_many_arguments)] // public signature kept; a wrapper of manipulability_scan_with
pub fn manipulability_scan(
    model: &Model,
    data: &mut Data,
    q0: &[f64],
    frame: usize,
    axes: &Axes,
    joints: &[usize],
    ranges: Option<&[(f64, f64)]>,
    grid: usize,
    progress: &mut dyn FnMut(usize, usize) -> Result<()>,
) -> Result<ScanResult> {
    let grid = ScanGrid {
        joints,
        ranges,
        points: grid,
    };
    manipulability_scan_with(model, data, q0, frame, axes, &grid, progress)
}

/// The grid of a [`manipulability_scan_with`]: one or two joints, their ranges and the number
/// of points per joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScanGrid<'a> {
    /// One or two distinct joint indices.
    pub joints: &'a [usize],
    /// `(low, high)` per joint; `None` for [`default_range`].
    pub ranges: Option<&'a [(f64, f64)]>,
    /// Points per joint, 3..=4096.
    pub points: usize,
}

/// [`manipulability_scan`] on a [`ScanGrid`].
///
/// # Errors
/// [`Error::InvalidParameter`] for a frame index out of range, bad axes, joints, ranges or
/// grid size, [`Error::SizeMismatch`] / [`Error::NonFinite`] for a bad `q0`, and the
/// error `progress` returns.
///
/// # Example
/// ```
/// use denavit::algorithm::singularity::{manipulability_scan_with, Axes, ScanGrid};
/// let model = denavit::models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
/// let mut data = denavit::Data::new(&model);
/// let tool = model.frame_or_ee(None).unwrap();
/// let grid = ScanGrid { joints: &[1], ranges: Some(&[(-3.0, 3.0)]), points: 61 };
/// let s = manipulability_scan_with(&model, &mut data, &[0.0, 0.0], tool, &Axes::Position, &grid, &mut |_, _| Ok(())).unwrap();
/// // the elbow singularity q2 = 0 (arm stretched) is found on the line
/// assert!(!s.loci.is_empty());
/// ```
pub fn manipulability_scan_with(
    model: &Model,
    data: &mut Data,
    q0: &[f64],
    frame: usize,
    axes: &Axes,
    grid: &ScanGrid<'_>,
    progress: &mut dyn FnMut(usize, usize) -> Result<()>,
) -> Result<ScanResult> {
    let ScanGrid {
        joints,
        ranges,
        points: grid,
    } = *grid;
    check_frame(model, frame)?;
    axes.check_rows()?;
    model.check_q("q", q0)?;
    if joints.is_empty()
        || joints.len() > 2
        || joints.iter().any(|&j| j >= model.dof())
        || (joints.len() == 2 && joints[0] == joints[1])
    {
        return Err(Error::InvalidParameter {
            what: "joints".into(),
            message: format!(
                "{joints:?}: give one or two distinct joint indices below {}",
                model.dof()
            ),
        });
    }
    if !(3..=4096).contains(&grid) {
        return Err(Error::InvalidParameter {
            what: "grid".into(),
            message: format!("{grid} must be in 3..=4096"),
        });
    }
    let ranges: Vec<(f64, f64)> = match ranges {
        Some(r) => {
            if r.len() != joints.len()
                || r.iter()
                    .any(|(a, b)| !(a.is_finite() && b.is_finite() && a < b))
            {
                return Err(Error::InvalidParameter {
                    what: "ranges".into(),
                    message: format!(
                        "{r:?}: one finite (low, high) with low < high per scanned joint"
                    ),
                });
            }
            r.to_vec()
        }
        None => joints.iter().map(|&j| default_range(model, j)).collect(),
    };
    let values: Vec<Vec<f64>> = ranges
        .iter()
        .map(|(a, b)| {
            (0..grid)
                .map(|k| a + (b - a) * k as f64 / (grid - 1) as f64)
                .collect()
        })
        .collect();
    let mut ev = Evaluator {
        model,
        frame,
        rows: axes.rows(),
        q: q0.to_vec(),
        joints: joints.to_vec(),
        jac: Matrix6xX::zeros(model.dof()),
    };
    let two = joints.len() == 2;
    let nrows = if two { grid } else { 1 };
    let mut w = vec![0.0; nrows * grid];
    let mut ic = vec![0.0; nrows * grid];
    for a in 0..nrows {
        for b in 0..grid {
            let x: Vec<f64> = if two {
                vec![values[0][a], values[1][b]]
            } else {
                vec![values[0][b]]
            };
            let (m, c) = ev.eval(data, &x)?;
            w[a * grid + b] = m;
            ic[a * grid + b] = c;
        }
        progress(a + 1, nrows)?;
    }
    let point = |a: usize, b: usize| -> Vec<f64> {
        if two {
            vec![values[0][a], values[1][b]]
        } else {
            vec![values[0][b]]
        }
    };
    let mut loci: Vec<Vec<f64>> = Vec::new();
    // Lines: (list of grid indices (a, b)) along rows and (2-D) columns.
    let mut lines: Vec<Vec<(usize, usize)>> = (0..nrows)
        .map(|a| (0..grid).map(|b| (a, b)).collect())
        .collect();
    if two {
        lines.extend((0..grid).map(|b| (0..grid).map(|a| (a, b)).collect::<Vec<_>>()));
    }
    for line in &lines {
        for k in 0..line.len() {
            let (a, b) = line[k];
            let f = ic[a * grid + b];
            if f <= LOCUS_TOL {
                loci.push(point(a, b));
                continue;
            }
            if k == 0 || k + 1 == line.len() {
                continue;
            }
            let (pa, pb) = line[k - 1];
            let (na, nb) = line[k + 1];
            if f <= ic[pa * grid + pb] && f < ic[na * grid + nb] {
                let (x, fx) = ev.refine(data, &point(pa, pb), &point(na, nb))?;
                if fx <= LOCUS_TOL {
                    loci.push(x);
                }
            }
        }
    }
    Ok(ScanResult {
        joints: joints.to_vec(),
        values,
        manipulability: w,
        inverse_condition: ic,
        loci,
    })
}
