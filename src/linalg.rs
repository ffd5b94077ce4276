//! Dense linear algebra beyond nalgebra's small fixed-size routines: the full singular value
//! decomposition `A = U diag(s) V^T` (U m x m, V n x n, s descending) used by the singularity
//! analysis, and the small in-place Cholesky factorisation of the IK solver's normal equations
//! ([`cholesky_in_place`], [`cholesky_solve`]). The only module that talks to faer.
//!
//! Small matrices (the usual 6 x 6 arm Jacobian) go to nalgebra (its fixed-size `Matrix6` SVD
//! for 6 x 6); wide ones (m < n, a frame Jacobian of a tree) with `n >=`
//! [`FAER_WIDE_CROSSOVER`] and the others with `max(m, n) >=` [`FAER_SVD_CROSSOVER`] go to faer,
//! which is faster there (measured by `benches/jacobian.rs`, recorded in docs/DECISIONS.md, "SVD crossover"). The
//! wide threshold is low because nalgebra needs a second, n x n decomposition for the full `V`.

use crate::error::{Error, Result};
use nalgebra::{DMatrix, DVector, Matrix6};

/// Whether every value is finite. `x * 0.0` is (signed) zero for a finite `x` and NaN for an
/// infinity or a NaN, so the sum over eight independent lanes is zero exactly when all are
/// finite: the compiler turns this into packed multiplies and adds (about 0.3 instructions per
/// value), where `fold(true, |a, x| a & x.is_finite())` took 4.5 (callgrind, 176 values of a
/// UR5's frame poses: 785 instructions per call). Every result check of the bindings and the
/// batches goes through it.
#[inline]
pub(crate) fn all_finite(xs: &[f64]) -> bool {
    let mut acc = [0.0f64; 8];
    let mut chunks = xs.chunks_exact(8);
    for c in &mut chunks {
        for k in 0..8 {
            acc[k] += c[k] * 0.0;
        }
    }
    let mut s = 0.0;
    for x in chunks.remainder() {
        s += x * 0.0;
    }
    for a in acc {
        s += a;
    }
    s == 0.0
}

/// From this many rows or columns on, [`svd_full`] of a square or tall matrix (and
/// [`singular_values`] of any) uses faer instead of nalgebra (the measured n x n crossover of
/// `benches/jacobian.rs`; see docs/DECISIONS.md, "SVD crossover").
pub const FAER_SVD_CROSSOVER: usize = 48;

/// From this many columns on, [`svd_full`] of a wide matrix (m < n) uses faer (the measured
/// 6 x n crossover of `benches/jacobian.rs`).
pub const FAER_WIDE_CROSSOVER: usize = 12;

/// Whether [`svd_full`] uses faer for an m x n matrix.
pub fn uses_faer(m: usize, n: usize) -> bool {
    if m < n {
        n >= FAER_WIDE_CROSSOVER
    } else {
        m.max(n) >= FAER_SVD_CROSSOVER
    }
}

/// A full SVD `A = U diag(s) V^T` of an m x n matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct FullSvd {
    /// The `min(m, n)` singular values, descending, non-negative.
    pub singular_values: Vec<f64>,
    /// (m x m) orthogonal; column `i < min(m, n)` belongs to `singular_values[i]`, the columns
    /// from the numerical rank on span the left null space.
    pub u: DMatrix<f64>,
    /// (n x n) orthogonal; column `i < min(m, n)` belongs to `singular_values[i]`, the columns
    /// from the numerical rank on span the null space.
    pub v: DMatrix<f64>,
}

fn not_converged(m: usize, n: usize) -> Error {
    Error::Numerical {
        what: format!("SVD of a {m} x {n} matrix"),
        message: "did not converge".into(),
    }
}

/// Full SVD of `a`, by nalgebra or faer as [`uses_faer`] decides. For `m != n` with nalgebra,
/// `U` and `V` come from two decompositions and a pair `(u_i, v_i)` may differ in sign; their
/// null-space columns are exact either way.
///
/// # Errors
/// [`Error::NonFinite`] for a non-finite entry, [`Error::Numerical`] if the iteration does not
/// converge.
///
/// # Example
/// ```
/// let a = nalgebra::DMatrix::from_row_slice(2, 3, &[1.0, 0.0, 0.0, 0.0, 2.0, 0.0]);
/// let svd = denavit::linalg::svd_full(&a).unwrap();
/// assert_eq!((svd.u.shape(), svd.v.shape()), ((2, 2), (3, 3)));
/// let s = &svd.singular_values;
/// assert!((s[0] - 2.0).abs() < 1e-12 && (s[1] - 1.0).abs() < 1e-12);
/// ```
pub fn svd_full(a: &DMatrix<f64>) -> Result<FullSvd> {
    if uses_faer(a.nrows(), a.ncols()) {
        svd_full_faer(a)
    } else {
        svd_full_nalgebra(a)
    }
}

fn check(a: &DMatrix<f64>) -> Result<()> {
    crate::error::check_finite("matrix", a.as_slice())
}

/// [`check`], then the SVD of an empty matrix (no values, identity `U` and `V`) if `a` is one.
fn checked_or_empty(a: &DMatrix<f64>) -> Result<Option<FullSvd>> {
    check(a)?;
    let (m, n) = a.shape();
    Ok((m == 0 || n == 0).then(|| FullSvd {
        singular_values: vec![],
        u: DMatrix::identity(m, m),
        v: DMatrix::identity(n, n),
    }))
}

/// Sort an SVD's values descending and permute the matching columns of `u` and/or `v`.
fn sorted(
    s: &[f64],
    u: Option<DMatrix<f64>>,
    v: Option<DMatrix<f64>>,
) -> (Vec<f64>, Option<DMatrix<f64>>, Option<DMatrix<f64>>) {
    let mut idx: Vec<usize> = (0..s.len()).collect();
    idx.sort_by(|&i, &j| s[j].total_cmp(&s[i]));
    let vals = idx.iter().map(|&i| s[i]).collect();
    let perm = |m: DMatrix<f64>| {
        let mut out = m.clone();
        for (k, &i) in idx.iter().enumerate() {
            out.set_column(k, &m.column(i));
        }
        out
    };
    (vals, u.map(perm), v.map(perm))
}

/// Thin SVD by nalgebra: (values descending, U m x k, V n x k), k = min(m, n).
fn thin(a: &DMatrix<f64>) -> Result<(Vec<f64>, DMatrix<f64>, DMatrix<f64>)> {
    let (m, n) = a.shape();
    if m == 6 && n == 6 {
        // The fixed-size path for the common 6 x 6 Jacobian.
        let f = Matrix6::from_iterator(a.iter().copied());
        let svd = f
            .try_svd(true, true, 5.0 * f64::EPSILON, 0)
            .ok_or_else(|| not_converged(m, n))?;
        let (u, vt) = (
            svd.u.ok_or_else(|| not_converged(m, n))?,
            svd.v_t.ok_or_else(|| not_converged(m, n))?,
        );
        let u = DMatrix::from_iterator(6, 6, u.iter().copied());
        let v = DMatrix::from_iterator(6, 6, vt.transpose().iter().copied());
        let (s, u, v) = sorted(svd.singular_values.as_slice(), Some(u), Some(v));
        return Ok((
            s,
            u.unwrap_or(DMatrix::zeros(0, 0)),
            v.unwrap_or(DMatrix::zeros(0, 0)),
        ));
    }
    let svd = a
        .clone()
        .try_svd(true, true, 5.0 * f64::EPSILON, 0)
        .ok_or_else(|| not_converged(m, n))?;
    let (u, vt) = (
        svd.u.ok_or_else(|| not_converged(m, n))?,
        svd.v_t.ok_or_else(|| not_converged(m, n))?,
    );
    let (s, u, v) = sorted(
        svd.singular_values.as_slice(),
        Some(u),
        Some(vt.transpose()),
    );
    Ok((
        s,
        u.unwrap_or(DMatrix::zeros(0, 0)),
        v.unwrap_or(DMatrix::zeros(0, 0)),
    ))
}

/// [`svd_full`] by nalgebra at any size. A wide matrix (m < n) gets its full `V` from the SVD of
/// `[A; 0]` (n x n, same right singular vectors), a tall one its full `U` from `[A 0]`.
///
/// # Errors
/// As [`svd_full`].
pub fn svd_full_nalgebra(a: &DMatrix<f64>) -> Result<FullSvd> {
    if let Some(empty) = checked_or_empty(a)? {
        return Ok(empty);
    }
    let (m, n) = a.shape();
    let (s, u, v) = thin(a)?;
    if m == n {
        return Ok(FullSvd {
            singular_values: s,
            u,
            v,
        });
    }
    if m < n {
        let mut p = DMatrix::zeros(n, n);
        p.view_mut((0, 0), (m, n)).copy_from(a);
        let (_, _, vfull) = thin(&p)?;
        Ok(FullSvd {
            singular_values: s,
            u,
            v: vfull,
        })
    } else {
        let mut p = DMatrix::zeros(m, m);
        p.view_mut((0, 0), (m, n)).copy_from(a);
        let (_, ufull, _) = thin(&p)?;
        Ok(FullSvd {
            singular_values: s,
            u: ufull,
            v,
        })
    }
}

/// [`svd_full`] by faer at any size (one decomposition; values already descending).
///
/// # Errors
/// As [`svd_full`].
pub fn svd_full_faer(a: &DMatrix<f64>) -> Result<FullSvd> {
    if let Some(empty) = checked_or_empty(a)? {
        return Ok(empty);
    }
    let (m, n) = a.shape();
    let fa = faer::Mat::<f64>::from_fn(m, n, |i, j| a[(i, j)]);
    let svd = fa.svd().map_err(|_| not_converged(m, n))?;
    let (fu, fv, fs) = (svd.U(), svd.V(), svd.S());
    let k = m.min(n);
    let sv = fs.column_vector();
    let s: Vec<f64> = (0..k).map(|i| sv[i]).collect();
    let u = DMatrix::from_fn(m, m, |i, j| fu[(i, j)]);
    let v = DMatrix::from_fn(n, n, |i, j| fv[(i, j)]);
    // faer documents a non-increasing order; keep the contract even if that ever changes.
    if s.windows(2).all(|w| w[0] >= w[1]) {
        return Ok(FullSvd {
            singular_values: s,
            u,
            v,
        });
    }
    let (s2, u2, v2) = sorted(
        &s,
        Some(u.columns(0, k).into_owned()),
        Some(v.columns(0, k).into_owned()),
    );
    let (mut u, mut v) = (u, v);
    if let (Some(u2), Some(v2)) = (u2, v2) {
        u.columns_mut(0, k).copy_from(&u2);
        v.columns_mut(0, k).copy_from(&v2);
    }
    Ok(FullSvd {
        singular_values: s2,
        u,
        v,
    })
}

/// Singular values only (descending), by nalgebra below [`FAER_SVD_CROSSOVER`], else faer.
///
/// # Errors
/// [`Error::NonFinite`] for a non-finite entry, [`Error::Numerical`] if the iteration does not
/// converge.
///
/// # Example
/// ```
/// let a = nalgebra::DMatrix::from_row_slice(2, 2, &[3.0, 0.0, 0.0, -4.0]);
/// let s = denavit::linalg::singular_values(&a).unwrap();
/// assert!((s[0] - 4.0).abs() < 1e-12 && (s[1] - 3.0).abs() < 1e-12);
/// ```
pub fn singular_values(a: &DMatrix<f64>) -> Result<Vec<f64>> {
    check(a)?;
    let (m, n) = a.shape();
    if m.max(n) >= FAER_SVD_CROSSOVER {
        let fa = faer::Mat::<f64>::from_fn(m, n, |i, j| a[(i, j)]);
        let mut s = fa.singular_values().map_err(|_| not_converged(m, n))?;
        s.sort_by(|x, y| y.total_cmp(x));
        return Ok(s);
    }
    let svd = a
        .clone()
        .try_svd(false, false, 5.0 * f64::EPSILON, 0)
        .ok_or_else(|| not_converged(m, n))?;
    let mut s: Vec<f64> = svd.singular_values.iter().copied().collect();
    s.sort_by(|x, y| y.total_cmp(x));
    Ok(s)
}

/// A QR decomposition with column pivoting `A P = Q R` of an m x n matrix, with `Q^T b` for one
/// right-hand side (least squares and rank-revealing; the regressor's base parameters).
#[derive(Debug, Clone, PartialEq)]
pub struct ColPivQr {
    /// (n) the pivot order: column `j` of `A P` is column `perm[j]` of `A`.
    pub perm: Vec<usize>,
    /// (min(m, n) x n) the upper-trapezoidal `R`, `|R_jj|` non-increasing.
    pub r: DMatrix<f64>,
    /// (min(m, n)) the first entries of `Q^T b`.
    pub qtb: Vec<f64>,
}

/// Column-pivoted QR of `a` (m x n) by faer, with `Q^T b` for `b` (m).
///
/// # Errors
/// [`Error::NonFinite`] for a non-finite entry of `a` or `b`, [`Error::SizeMismatch`] when `b`
/// does not have m entries.
pub fn col_piv_qr(a: &DMatrix<f64>, b: &[f64]) -> Result<ColPivQr> {
    check(a)?;
    let (m, n) = a.shape();
    if b.len() != m {
        return Err(Error::SizeMismatch {
            what: "right-hand side of the QR".into(),
            expected: m,
            got: b.len(),
        });
    }
    if let Some(k) = b.iter().position(|x| !x.is_finite()) {
        return Err(Error::NonFinite {
            what: "right-hand side of the QR".into(),
            index: k,
            value: b[k],
        });
    }
    let k = m.min(n);
    if k == 0 {
        return Ok(ColPivQr {
            perm: (0..n).collect(),
            r: DMatrix::zeros(k, n),
            qtb: vec![],
        });
    }
    let fa = faer::Mat::<f64>::from_fn(m, n, |i, j| a[(i, j)]);
    let qr = fa.col_piv_qr();
    let r = qr.thin_R();
    let q = qr.compute_thin_Q();
    let perm = qr.P().arrays().0.to_vec();
    Ok(ColPivQr {
        perm,
        r: DMatrix::from_fn(k, n, |i, j| if i <= j { r[(i, j)] } else { 0.0 }),
        qtb: (0..k)
            .map(|j| (0..m).map(|i| q[(i, j)] * b[i]).sum())
            .collect(),
    })
}

/// Cholesky of `a` (n x n, symmetric positive definite) in place, lower triangle. `false` when
/// not positive definite (the upper triangle is left as it was). No allocation: for the small
/// n x n normal equations of the IK solver, where faer would cost more than it saves.
///
/// # Example
/// ```
/// use denavit::linalg::{cholesky_in_place, cholesky_solve};
/// use nalgebra::{DMatrix, DVector};
/// let a = DMatrix::from_row_slice(2, 2, &[4.0, 2.0, 2.0, 3.0]);
/// let mut l = a.clone();
/// assert!(cholesky_in_place(&mut l));
/// let mut x = DVector::from_vec(vec![2.0, 1.0]);
/// cholesky_solve(&l, &mut x);
/// assert!((&a * &x - DVector::from_vec(vec![2.0, 1.0])).norm() < 1e-12);
/// ```
pub fn cholesky_in_place(a: &mut DMatrix<f64>) -> bool {
    let n = a.nrows();
    for j in 0..n {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= a[(j, k)] * a[(j, k)];
        }
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let d = d.sqrt();
        a[(j, j)] = d;
        for i in j + 1..n {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= a[(i, k)] * a[(j, k)];
            }
            a[(i, j)] = s / d;
        }
    }
    true
}

/// Solve `L L^T x = b` in place in `b`, `l` the factor [`cholesky_in_place`] left in its lower
/// triangle.
pub fn cholesky_solve(l: &DMatrix<f64>, b: &mut DVector<f64>) {
    let n = l.nrows();
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[(i, k)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= l[(k, i)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
}

#[cfg(test)]
mod finite_tests {
    use super::all_finite;

    #[test]
    fn all_finite_finds_every_non_finite_value_in_every_lane_and_the_tail() {
        assert!(all_finite(&[]));
        assert!(all_finite(&[
            -0.0,
            0.0,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            5e-324
        ]));
        for len in [1usize, 7, 8, 9, 16, 17, 176] {
            let ok: Vec<f64> = (0..len).map(|k| (k as f64 - 3.0) * 1e300).collect();
            assert!(all_finite(&ok), "len {len}");
            for at in 0..len {
                for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                    let mut v = ok.clone();
                    v[at] = bad;
                    assert!(!all_finite(&v), "len {len}, {bad} at {at}");
                }
            }
        }
    }
}
