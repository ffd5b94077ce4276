//! The rotation group's logarithm: a rotation matrix to its rotation vector.

use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

/// `log(R)` as a rotation vector (axis times angle, angle in `[0, pi]`), accurate near 0 and
/// near pi; the inverse of the exponential `exp([w]) = R` for `|w| <= pi`.
///
/// # Example
/// ```
/// use denavit::spatial::log3;
/// let r = nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::z_axis(), 0.5);
/// let w = log3(r.matrix());
/// assert!((w - nalgebra::Vector3::new(0.0, 0.0, 0.5)).norm() < 1e-15);
/// ```
pub fn log3(r: &Matrix3<f64>) -> Vector3<f64> {
    let v = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    );
    let s = 0.5 * v.norm();
    let c = 0.5 * (r.trace() - 1.0);
    let theta = s.atan2(c);
    if theta < 1e-5 {
        // theta / (2 sin theta) = 1/2 (1 + theta^2 / 6 + ...).
        return v * (0.5 * (1.0 + theta * theta / 6.0));
    }
    if theta < PI - 1e-4 {
        return v * (theta / (2.0 * s));
    }
    // Near pi the skew part vanishes: use the symmetric part, sym(R) = c I + (1 - c) a a^T,
    // take the column of a a^T with the largest diagonal, and the sign of the skew part.
    let b = ((r + r.transpose()) * 0.5 - Matrix3::identity() * c) / (1.0 - c);
    let k = (0..3)
        .max_by(|&i, &j| b[(i, i)].total_cmp(&b[(j, j)]))
        .unwrap_or(0);
    let mut a = Vector3::new(b[(0, k)], b[(1, k)], b[(2, k)]) / b[(k, k)].max(1e-300).sqrt();
    let an = a.norm();
    if an > 0.0 {
        a /= an;
    }
    if a.dot(&v) < 0.0 {
        a = -a;
    }
    a * theta
}
