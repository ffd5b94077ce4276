//! Every solution of a general 6R chain (no axes meeting or parallel in a way a family uses) by
//! the Raghavan-Roth elimination in the form of Manocha and Canny ("Efficient inverse
//! kinematics for general 6R manipulators", 1994), written on the chain's lines instead of a
//! DH table.
//!
//! With `G = T M^-1` the loop is `E_1 ... E_6 = G`. Joint 6 fixes its own axis (a point `p_6` and
//! the direction `h_6`), so `E_3 E_4 E_5 (p_6, h_6) = E_2^-1 E_1^-1 G (p_6, h_6)`. Measured from a
//! point on axis 3 (so `E_3` is a pure rotation), the point `p` and direction `l` of either side
//! give 14 functions: `p`, `l`, `p . p`, `p . l`, `p x l` and `(p . p) l - 2 (p . l) p`. Each is,
//! by the vector identities behind the Raghavan-Roth equations (`a x (b x c)` expansions; they
//! hold for any points on the axes, no common normals needed), a linear combination of the
//! products `{1, cos, sin}` of joints 3, 4, 5 on the left (27 monomials) and of joints 1, 2 on
//! the right (9 monomials). The coefficients are found numerically: each side is evaluated on a
//! 3 x 3 (x 3) grid of angles and the exact interpolation on `{1, cos, sin}` (a discrete
//! Fourier transform on three equally spaced angles) read off, so there is no symbolic
//! derivation. The right side's 8 non-constant monomials are eliminated from the 14 equations
//! (the 6 rows of the orthogonal complement of their 14 x 8 matrix, from a Householder QR),
//! leaving 6 equations in joints 3, 4, 5. Half-angle substitution `x_i = tan(phi_i / 2)` for
//! joints 4 and 5 and the 6 equations multiplied by `x_4` give a 12 x 12 matrix polynomial
//! `M(x_3) = M_2 x_3^2 + M_1 x_3 + M_0` acting on the monomials `x_4^i x_5^j` (`i <= 3`,
//! `j <= 2`); its determinant (degree 24, with the spurious factor `(1 + x_3^2)^4`) vanishes at
//! every solution's `x_3`. The eigenvalues of the 24 x 24 companion matrix give `x_3` (all of
//! them, real ones kept with a tolerant imaginary-part threshold), the null vector of `M(x_3)`
//! gives `x_4`, `x_5`, the 14 equations then give `cos`, `sin` of joints 1 and 2 by least
//! squares, and joint 6 is subproblem 1 on the orientation. [`super::ik_all`] Newton-polishes,
//! drops candidates that do not converge to the target and removes duplicates.
//!
//! Angles `phi_i = q_i - OFFSET_i` are shifted by fixed irrational offsets so that the
//! half-angle singularity `phi = pi` falls on no special configuration (`q = 0`, `pi / 2`); the
//! pencil is solved in `x_3` or in `1 / x_3`, whichever leading matrix is better conditioned.

use super::families::Raw;
use super::geometry::Chain;
use super::subproblems::{rot, sp1};
use crate::spatial::SE3;
use nalgebra::{Complex, Matrix3, SMatrix, SVector, Vector3};
use std::f64::consts::PI;

type M14 = SMatrix<f64, 14, 14>;
type M12 = SMatrix<f64, 12, 12>;
type M24 = SMatrix<f64, 24, 24>;

/// Offsets of joints 1-5 in the parametrisation (rad).
const OFFSET: [f64; 5] = [0.0, 0.0, 0.414_213_562, -0.732_050_808, 0.236_067_977];

/// The three sample angles (equally spaced) of the interpolation on `{1, cos, sin}`.
const SAMPLES: [f64; 3] = [0.0, 2.0 * PI / 3.0, 4.0 * PI / 3.0];

/// Coefficients on `{1, cos, sin}` of `f` sampled at [`SAMPLES`]: `f = c0 + c1 cos + c2 sin`.
#[inline]
fn interp(f: [f64; 3]) -> [f64; 3] {
    let c0 = (f[0] + f[1] + f[2]) / 3.0;
    let mut c1 = 0.0;
    let mut c2 = 0.0;
    for (k, a) in SAMPLES.iter().enumerate() {
        c1 += f[k] * a.cos();
        c2 += f[k] * a.sin();
    }
    [c0, 2.0 * c1 / 3.0, 2.0 * c2 / 3.0]
}

/// The 14 functions of a point `p` and a unit direction `l`.
#[inline]
fn fourteen(p: &Vector3<f64>, l: &Vector3<f64>) -> [f64; 14] {
    let pp = p.dot(p);
    let pl = p.dot(l);
    let x = p.cross(l);
    let v = l * pp - p * (2.0 * pl);
    [
        p.x, p.y, p.z, l.x, l.y, l.z, pp, pl, x.x, x.y, x.z, v.x, v.y, v.z,
    ]
}

/// The chain scaled to unit size and moved so that a point of axis 3 is the origin.
struct Lines {
    h: [Vector3<f64>; 6],
    p: [Vector3<f64>; 6],
}

impl Lines {
    fn new(c: &Chain) -> Lines {
        let s = c.scale;
        let o = c.p[2];
        let mut p = [Vector3::zeros(); 6];
        for i in 0..6 {
            p[i] = (c.p[i] - o) / s;
        }
        Lines { h: c.h, p }
    }

    /// `E_i(q) x`.
    #[inline]
    fn mv(&self, r: &Matrix3<f64>, i: usize, x: &Vector3<f64>) -> Vector3<f64> {
        self.p[i] + r * (x - self.p[i])
    }

    /// The left side's 14 functions at joints 3, 4, 5 = `q`.
    fn left(&self, q: [f64; 3]) -> [f64; 14] {
        let r3 = rot(&self.h[2], q[0]);
        let r4 = rot(&self.h[3], q[1]);
        let r5 = rot(&self.h[4], q[2]);
        let x = self.mv(&r3, 2, &self.mv(&r4, 3, &self.mv(&r5, 4, &self.p[5])));
        let l = r3 * (r4 * (r5 * self.h[5]));
        fourteen(&x, &l)
    }

    /// The right side's 14 functions at joints 1, 2 = `q`, for `gp = G p_6` (scaled, from the
    /// origin) and `gl = R_G h_6`.
    fn right(&self, q: [f64; 2], gp: &Vector3<f64>, gl: &Vector3<f64>) -> [f64; 14] {
        let r1 = rot(&self.h[0], -q[0]);
        let r2 = rot(&self.h[1], -q[1]);
        let x = self.mv(&r2, 1, &self.mv(&r1, 0, gp));
        let l = r2 * (r1 * gl);
        fourteen(&x, &l)
    }

    /// `P` (14 x 27): the left side on the monomials `m3[a] m4[b] m5[c]` (column `9a + 3b + c`)
    /// of `{1, cos, sin}` of `phi_3, phi_4, phi_5`.
    fn left_coefficients(&self) -> Box<[[f64; 27]; 14]> {
        // values on the grid, then the interpolation along each of the three angles
        let mut v = Box::new([[0.0; 27]; 14]);
        for a in 0..3 {
            for b in 0..3 {
                for c in 0..3 {
                    let f = self.left([
                        OFFSET[2] + SAMPLES[a],
                        OFFSET[3] + SAMPLES[b],
                        OFFSET[4] + SAMPLES[c],
                    ]);
                    for k in 0..14 {
                        v[k][9 * a + 3 * b + c] = f[k];
                    }
                }
            }
        }
        for row in v.iter_mut() {
            for stride in [1usize, 3, 9] {
                for base in 0..27 {
                    if (base / stride) % 3 != 0 {
                        continue;
                    }
                    let c = interp([row[base], row[base + stride], row[base + 2 * stride]]);
                    row[base] = c[0];
                    row[base + stride] = c[1];
                    row[base + 2 * stride] = c[2];
                }
            }
        }
        v
    }

    /// `Q` (14 x 9): the right side on `m1[a] m2[b]` (column `3a + b`).
    fn right_coefficients(&self, gp: &Vector3<f64>, gl: &Vector3<f64>) -> [[f64; 9]; 14] {
        let mut v = [[0.0; 9]; 14];
        for a in 0..3 {
            for b in 0..3 {
                let f = self.right([OFFSET[0] + SAMPLES[a], OFFSET[1] + SAMPLES[b]], gp, gl);
                for k in 0..14 {
                    v[k][3 * a + b] = f[k];
                }
            }
        }
        for row in v.iter_mut() {
            for stride in [1usize, 3] {
                for base in 0..9 {
                    if (base / stride) % 3 != 0 {
                        continue;
                    }
                    let c = interp([row[base], row[base + stride], row[base + 2 * stride]]);
                    row[base] = c[0];
                    row[base + stride] = c[1];
                    row[base + 2 * stride] = c[2];
                }
            }
        }
        v
    }
}

/// `{1, cos, sin}` times `(1 + x^2)` as polynomials in `x = tan(phi / 2)` (coefficients of
/// `x^0, x^1, x^2`).
const H: [[f64; 3]; 3] = [[1.0, 0.0, 1.0], [1.0, 0.0, -1.0], [0.0, 2.0, 0.0]];

/// Whether the elimination works on this chain: the right side's 8 monomials independent, the
/// pencil regular, and the configuration that made each of a few sample targets among the
/// candidates (the rank conditions are geometric: a failure on the sample targets means a
/// special geometry the elimination does not cover from this end).
pub fn applicable(c: &Chain) -> bool {
    [
        [0.3, -0.7, 1.1, 0.4, -1.3, 0.9],
        [-1.2, 0.5, -0.4, 2.0, 0.7, -0.2],
    ]
    .iter()
    .all(|q| {
        let t = c.fk(q);
        let mut raw = Raw::default();
        solve(c, &t, &mut raw)
            && raw.q.iter().any(|x| {
                (0..6).all(|i| {
                    let d = (x[i] - q[i]).rem_euclid(2.0 * PI);
                    d.min(2.0 * PI - d) < 1e-6
                })
            })
    })
}

/// Candidates for `target` on the general 6R chain `c` (pushed to `raw.q`); `false` when the
/// elimination degenerates for this chain (a special geometry) and nothing was pushed.
pub fn solve(c: &Chain, target: &SE3, raw: &mut Raw) -> bool {
    let lines = Lines::new(c);
    let s = c.scale;
    let o = c.p[2];
    // G = T M^-1 applied to axis 6
    let rg = target.rot * c.m.rot.transpose();
    let gp_world = target.trans + rg * (c.p[5] - c.m.trans);
    let gp = (gp_world - o) / s;
    let gl = rg * c.h[5];
    let pm = lines.left_coefficients();
    let qm = lines.right_coefficients(&gp, &gl);
    // the right side's non-constant monomials (columns 1..9) and their complement
    let mut a = M14::zeros();
    for k in 0..14 {
        for j in 0..8 {
            a[(k, j)] = qm[k][j + 1];
        }
    }
    let qr = a.qr();
    let r = qr.r();
    let qf = qr.q();
    let rmax = (0..8).map(|i| r[(i, i)].abs()).fold(0.0, f64::max);
    if (0..8).any(|i| r[(i, i)].abs() <= 1e-9 * rmax.max(1e-300)) {
        return false;
    }
    // the 6 equations in joints 3, 4, 5: (N P) with the constant moved to the left
    let mut red = [[0.0; 27]; 6];
    for (e, row) in red.iter_mut().enumerate() {
        for k in 0..14 {
            let n = qf[(k, 8 + e)];
            if n == 0.0 {
                continue;
            }
            for (col, x) in row.iter_mut().enumerate() {
                *x += n * pm[k][col];
            }
            row[0] -= n * qm[k][0];
        }
    }
    // M_d (d = power of x3): rows e + 6 k (k: times x4^k), columns 3 i4 + j5
    let mut md = [M12::zeros(); 3];
    for (e, row) in red.iter().enumerate() {
        for (col, coef) in row.iter().enumerate() {
            if *coef == 0.0 {
                continue;
            }
            let (ia, ib, ic) = (col / 9, (col / 3) % 3, col % 3);
            for d in 0..3 {
                let c3 = coef * H[ia][d];
                if c3 == 0.0 {
                    continue;
                }
                for i4 in 0..3 {
                    let c4 = c3 * H[ib][i4];
                    if c4 == 0.0 {
                        continue;
                    }
                    for j5 in 0..3 {
                        let c5 = c4 * H[ic][j5];
                        if c5 == 0.0 {
                            continue;
                        }
                        for k in 0..2 {
                            md[d][(e + 6 * k, 3 * (i4 + k) + j5)] += c5;
                        }
                    }
                }
            }
        }
    }
    // the better conditioned end of the pencil leads: x3, or y = 1 / x3 (1-norm condition
    // estimates from the inverses)
    let norm1 = |m: &M12| {
        (0..12)
            .map(|j| m.column(j).iter().map(|x| x.abs()).sum::<f64>())
            .fold(0.0, f64::max)
    };
    let rcond = |m: &M12| match m.try_inverse() {
        Some(inv) => {
            let d = norm1(m) * norm1(&inv);
            (
                if d.is_finite() && d > 0.0 {
                    1.0 / d
                } else {
                    0.0
                },
                Some(inv),
            )
        }
        None => (0.0, None),
    };
    let (c2, i2) = rcond(&md[2]);
    let (reciprocal, cbest, inv) = if c2 >= 1e-6 {
        (false, c2, i2)
    } else {
        let (c0, i0) = rcond(&md[0]);
        if c0 > c2 {
            (true, c0, i0)
        } else {
            (false, c2, i2)
        }
    };
    if cbest < 1e-13 {
        return false;
    }
    let Some(inv) = inv else {
        return false;
    };
    let (mid, low) = if reciprocal {
        (md[1], md[2])
    } else {
        (md[1], md[0])
    };
    let mut comp = M24::zeros();
    for i in 0..12 {
        comp[(i, 12 + i)] = 1.0;
    }
    let b0 = -(inv * low);
    let b1 = -(inv * mid);
    comp.view_mut((12, 0), (12, 12)).copy_from(&b0);
    comp.view_mut((12, 12), (12, 12)).copy_from(&b1);
    let Some(schur) = nalgebra::Schur::try_new(comp, 1e-14, 2000) else {
        return false;
    };
    let eig: SVector<Complex<f64>, 24> = schur.complex_eigenvalues();
    let mut phis: Vec<f64> = Vec::with_capacity(24);
    for z in eig.iter() {
        if z.im.abs() > 1e-4 * (1.0 + z.re.abs()) {
            continue;
        }
        let x = z.re;
        // phi3 = 2 atan(x3) with x3 = x or 1 / x
        let phi = if reciprocal {
            2.0 * 1.0_f64.atan2(x)
        } else {
            2.0 * x.atan()
        };
        if !phis.iter().any(|p| (p - phi).abs() < 1e-12) {
            phis.push(phi);
        }
    }
    for phi3 in phis {
        let x3 = (0.5 * phi3).tan();
        let m = if x3.abs() <= 1.0 {
            md[2] * (x3 * x3) + md[1] * x3 + md[0]
        } else {
            // scaled by 1 / x3^2 to stay finite near phi3 = pi
            let y = 1.0 / x3;
            md[2] + md[1] * y + md[0] * (y * y)
        };
        // the null vector by two steps of inverse iteration (M is singular at the root up to
        // rounding), the SVD where the LU breaks down
        let mut vec = SVector::<f64, 12>::from_fn(|i, _| 1.0 + 0.1 * i as f64);
        let lu = m.lu();
        let mut ok = true;
        for _ in 0..2 {
            match lu.solve(&vec) {
                Some(x) if x.iter().all(|v| v.is_finite()) && x.norm() > 0.0 => {
                    vec = x / x.norm();
                }
                _ => {
                    ok = false;
                    break;
                }
            }
        }
        if !ok {
            let svd = m.svd(false, true);
            let Some(vt) = svd.v_t else { continue };
            let imin = svd
                .singular_values
                .iter()
                .enumerate()
                .fold(
                    (0, f64::INFINITY),
                    |a, (i, s)| if *s < a.1 { (i, *s) } else { a },
                )
                .0;
            vec = vt.row(imin).transpose();
        }
        let v = |i: usize, j: usize| vec[3 * i + j];
        let mut best4 = (0, 0, -1.0);
        for i in 0..3 {
            for j in 0..3 {
                let w = v(i, j).powi(2) + v(i + 1, j).powi(2);
                if w > best4.2 {
                    best4 = (i, j, w);
                }
            }
        }
        let mut best5 = (0, 0, -1.0);
        for i in 0..4 {
            for j in 0..2 {
                let w = v(i, j).powi(2) + v(i, j + 1).powi(2);
                if w > best5.2 {
                    best5 = (i, j, w);
                }
            }
        }
        let phi4 = 2.0 * v(best4.0 + 1, best4.1).atan2(v(best4.0, best4.1));
        let phi5 = 2.0 * v(best5.0, best5.1 + 1).atan2(v(best5.0, best5.1));
        let q3 = OFFSET[2] + phi3;
        let q4 = OFFSET[3] + phi4;
        let q5 = OFFSET[4] + phi5;
        // cos, sin of joints 1, 2 from the 14 equations by least squares
        let f = lines.left([q3, q4, q5]);
        let mut rhs = SVector::<f64, 14>::zeros();
        for k in 0..14 {
            rhs[k] = f[k] - qm[k][0];
        }
        let y = qf.transpose() * rhs;
        let mut x = SVector::<f64, 8>::zeros();
        for i in (0..8).rev() {
            let mut acc = y[i];
            for j in i + 1..8 {
                acc -= r[(i, j)] * x[j];
            }
            x[i] = acc / r[(i, i)];
        }
        // column 3a + b - 1: cos1 (a = 1, b = 0) -> 2, sin1 -> 5, cos2 (0, 1) -> 0, sin2 -> 1
        let q1 = OFFSET[0] + x[5].atan2(x[2]);
        let q2 = OFFSET[1] + x[1].atan2(x[0]);
        // joint 6 from the orientation: R6 = (R1 ... R5)^T R_G
        let r15 = rot(&c.h[0], q1)
            * rot(&c.h[1], q2)
            * rot(&c.h[2], q3)
            * rot(&c.h[3], q4)
            * rot(&c.h[4], q5);
        let r6 = r15.transpose() * rg;
        let pv = super::families::perpendicular(&c.h[5]);
        let (q6, _) = sp1(&pv, &(r6 * pv), &c.h[5]);
        raw.q.push([q1, q2, q3, q4, q5, q6]);
    }
    true
}
