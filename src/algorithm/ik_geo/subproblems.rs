//! The Paden-Kahan subproblems as in IK-Geo (Elias and Wen): each finds the angles of one or
//! two rotations about unit axes through the origin, returning every solution and flags for the
//! least-squares (no exact solution) and continuum (every angle solves it) cases.
//!
//! `rot(k, theta) p = p_par + cos(theta) p_perp + sin(theta) k x p` (Rodrigues), with
//! `p_par = (k . p) k` and `p_perp = p - p_par`. Lengths are the caller's: the tolerances here
//! are relative to the sizes of the vectors handed in.

// sin_cos and atan2 keep fdlibm's published constants digit for digit
// (the reduction constants and minimax coefficients of fdlibm's k_sin.c, k_cos.c and s_atan.c,
// which carry this notice: "Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
// Developed at SunSoft, a Sun Microsystems, Inc. business. Permission to use, copy, modify, and
// distribute this software is freely granted, provided that this notice is preserved.")
#![allow(clippy::excessive_precision)]

use nalgebra::{Matrix3, Vector3};

/// Relative tolerance below which a quantity counts as zero (degenerate subproblem).
pub const SP_TOL: f64 = 1e-9;
/// Relative margin within which `|cos| = 1` counts as a double root (coinciding branches).
pub const TANGENT_TOL: f64 = 1e-9;
/// Relative margin beyond reach within which the least-squares angle is still returned (a
/// geometry idealised from rounded URDF numbers may miss a reachable target by this much).
pub const LS_KEEP: f64 = 1e-5;

/// `(sin x, cos x)` in one evaluation: Cody-Waite reduction by `pi / 2` and fdlibm's minimax
/// kernels on `[-pi / 4, pi / 4]` (within a few ulp of `f64::sin_cos`, about twice as fast since
/// the reduction and the branch are shared; the verification FK of every candidate spends its
/// time here). `|x| > 1e5` and non-finite `x` go to the standard library.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() > 1e5 || !x.is_finite() {
        return x.sin_cos();
    }
    const PIO2_1: f64 = 1.570_796_326_734_125_614_17;
    const PIO2_1T: f64 = 6.077_100_506_506_192_249_32e-11;
    // round to nearest by the 1.5 * 2^52 trick (`f64::round` is a libm call without SSE4.1;
    // ties go to even, which the reduction does not mind since |x| <= 1e5)
    const MAGIC: f64 = 6_755_399_441_055_744.0;
    let k = (x * std::f64::consts::FRAC_2_PI + MAGIC) - MAGIC;
    let y = (x - k * PIO2_1) - k * PIO2_1T;
    let z = y * y;
    let sn = y + y
        * z
        * (-1.666_666_666_666_663_243_48e-1
            + z * (8.333_333_333_322_489_461_24e-3
                + z * (-1.984_126_982_985_794_931_34e-4
                    + z * (2.755_731_370_707_006_767_89e-6
                        + z * (-2.505_076_025_340_686_341_95e-8
                            + z * 1.589_690_995_211_550_102_21e-10)))));
    let r = z
        * (4.166_666_666_666_660_190_37e-2
            + z * (-1.388_888_888_887_410_957_49e-3
                + z * (2.480_158_728_947_672_941_78e-5
                    + z * (-2.755_731_435_139_066_330_35e-7
                        + z * (2.087_572_321_298_174_827_90e-9
                            + z * -1.135_964_755_778_819_482_65e-11)))));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let cs = w + (((1.0 - w) - hz) + z * r);
    match (k as i64).rem_euclid(4) {
        0 => (sn, cs),
        1 => (cs, -sn),
        2 => (-sn, -cs),
        _ => (-cs, sn),
    }
}

/// `atan(t)` for `t` in `[0, 1]` (fdlibm's reduction and minimax polynomial, within 1 ulp).
#[inline]
fn atan01(t: f64) -> f64 {
    // fdlibm's high parts of atan(1/2) and atan(1) = pi/4 (the low parts in ATANLO), not PI
    #[allow(clippy::approx_constant)]
    const ATANHI: [f64; 2] = [
        4.636_476_090_008_060_935_15e-1,
        7.853_981_633_974_482_789_99e-1,
    ];
    const ATANLO: [f64; 2] = [
        2.269_877_745_296_168_709_24e-17,
        3.061_616_997_868_383_017_93e-17,
    ];
    const AT: [f64; 11] = [
        3.333_333_333_333_293_180_27e-1,
        -1.999_999_999_987_648_324_76e-1,
        1.428_571_427_250_346_637_11e-1,
        -1.111_111_040_546_235_578_80e-1,
        9.090_887_133_436_506_561_96e-2,
        -7.691_876_205_044_829_994_95e-2,
        6.661_073_137_387_531_206_69e-2,
        -5.833_570_133_790_573_486_45e-2,
        4.976_877_994_615_932_360_17e-2,
        -3.653_157_274_421_691_552_70e-2,
        1.628_582_011_536_578_236_23e-2,
    ];
    let (x, id) = if t < 0.4375 {
        if t < 7.450_580_596_923_828e-9 {
            return t;
        }
        (t, None)
    } else if t < 0.6875 {
        ((2.0 * t - 1.0) / (2.0 + t), Some(0))
    } else {
        ((t - 1.0) / (t + 1.0), Some(1))
    };
    let z = x * x;
    let w = z * z;
    let s1 = z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10])))));
    let s2 = w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9]))));
    match id {
        None => x - x * (s1 + s2),
        Some(i) => ATANHI[i] - ((x * (s1 + s2) - ATANLO[i]) - x),
    }
}

/// `atan2(y, x)` by octant reduction to [`atan01`] (within 2 ulp of `f64::atan2`, about half
/// its cost; the subproblems call it a score of times per target). Zeros, infinities and NaN go
/// to the standard library.
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    if !(x.is_finite() && y.is_finite()) || (x == 0.0 && y == 0.0) {
        return y.atan2(x);
    }
    // fdlibm's split of pi/2 and pi into high and low parts (the sums carry more than one f64)
    #[allow(clippy::approx_constant)]
    const PIO2_HI: f64 = 1.570_796_326_794_896_558;
    const PIO2_LO: f64 = 6.123_233_995_736_766_036e-17;
    #[allow(clippy::approx_constant)]
    const PI_HI: f64 = 3.141_592_653_589_793_116;
    const PI_LO: f64 = 1.224_646_799_147_353_207e-16;
    let (ax, ay) = (x.abs(), y.abs());
    let mut r = if ay > ax {
        (PIO2_HI - atan01(ax / ay)) + PIO2_LO
    } else {
        atan01(ay / ax)
    };
    if x < 0.0 {
        r = (PI_HI - r) + PI_LO;
    }
    if y.is_sign_negative() {
        -r
    } else {
        r
    }
}

/// `rot(k, theta)`: the rotation by `theta` about the unit axis `k` (Rodrigues).
#[inline]
pub fn rot(k: &Vector3<f64>, theta: f64) -> Matrix3<f64> {
    let (s, c) = sin_cos(theta);
    let t = 1.0 - c;
    let (x, y, z) = (k.x, k.y, k.z);
    Matrix3::new(
        t * x * x + c,
        t * x * y - s * z,
        t * x * z + s * y,
        t * x * y + s * z,
        t * y * y + c,
        t * y * z - s * x,
        t * x * z - s * y,
        t * y * z + s * x,
        t * z * z + c,
    )
}

/// At most two angles, inline (the subproblems run several times per target: no heap).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Roots {
    v: [f64; 2],
    n: usize,
}

impl Roots {
    /// No angle.
    pub const NONE: Roots = Roots { v: [0.0; 2], n: 0 };
    /// One angle.
    pub fn one(a: f64) -> Roots {
        Roots { v: [a, 0.0], n: 1 }
    }
    /// Two angles.
    pub fn two(a: f64, b: f64) -> Roots {
        Roots { v: [a, b], n: 2 }
    }
}

impl std::ops::Deref for Roots {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        &self.v[..self.n]
    }
}

impl IntoIterator for Roots {
    type Item = f64;
    type IntoIter = std::iter::Take<std::array::IntoIter<f64, 2>>;
    fn into_iter(self) -> Self::IntoIter {
        self.v.into_iter().take(self.n)
    }
}

impl<'a> IntoIterator for &'a Roots {
    type Item = &'a f64;
    type IntoIter = std::slice::Iter<'a, f64>;
    fn into_iter(self) -> Self::IntoIter {
        self.v[..self.n].iter()
    }
}

/// What a subproblem found besides its angles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SpFlags {
    /// No exact solution: the angles returned minimise the residual.
    pub least_squares: bool,
    /// Every angle solves it (the angle is free; one representative, 0, is returned).
    pub continuum: bool,
    /// Two solutions coincide (a double root), returned once.
    pub tangent: bool,
}

/// Subproblem 1: `theta` with `rot(k, theta) p1 = p2` (least squares when `|p1_perp| != |p2_perp|`
/// or the axial parts differ).
pub fn sp1(p1: &Vector3<f64>, p2: &Vector3<f64>, k: &Vector3<f64>) -> (f64, SpFlags) {
    let kp1 = k.dot(p1);
    let kp2 = k.dot(p2);
    let y = k.dot(&p1.cross(p2));
    let x = p1.dot(p2) - kp1 * kp2;
    let mut f = SpFlags::default();
    let scale = p1.norm() * p2.norm();
    if (x * x + y * y).sqrt() <= SP_TOL * scale.max(f64::MIN_POSITIVE) {
        f.continuum = true;
        return (0.0, f);
    }
    let n1 = (p1.norm_squared() - kp1 * kp1).max(0.0).sqrt();
    let n2 = (p2.norm_squared() - kp2 * kp2).max(0.0).sqrt();
    let size = p1.norm().max(p2.norm());
    if (n1 - n2).abs() > 1e-7 * size || (kp1 - kp2).abs() > 1e-7 * size {
        f.least_squares = true;
    }
    (atan2(y, x), f)
}

/// `rot(k, theta) v` without forming the matrix (Rodrigues on the vector).
#[inline]
pub fn rot_vec(k: &Vector3<f64>, theta: f64, v: &Vector3<f64>) -> Vector3<f64> {
    let (s, c) = sin_cos(theta);
    v * c + k.cross(v) * s + k * (k.dot(v) * (1.0 - c))
}

/// The angle of subproblem 1 alone (no flags, no norms): for callers that know `p1` and `p2`
/// are off the axis `k` and do not need the least-squares test.
#[inline]
pub fn sp1_angle(p1: &Vector3<f64>, p2: &Vector3<f64>, k: &Vector3<f64>) -> f64 {
    let y = k.dot(&p1.cross(p2));
    let x = p1.dot(p2) - k.dot(p1) * k.dot(p2);
    atan2(y, x)
}

/// Subproblem 4: every `theta` with `h . rot(k, theta) p = d` (at most 2).
pub fn sp4(h: &Vector3<f64>, p: &Vector3<f64>, k: &Vector3<f64>, d: f64) -> (Roots, SpFlags) {
    let kp = k.dot(p);
    let a = h.dot(&(p - k * kp));
    let b = h.dot(&k.cross(p));
    let c = h.dot(k) * kp;
    let mut f = SpFlags::default();
    let r = (a * a + b * b).sqrt();
    let rhs = d - c;
    let scale = h.norm() * p.norm();
    if r <= SP_TOL * scale.max(f64::MIN_POSITIVE) {
        f.continuum = true;
        if rhs.abs() > 1e-7 * scale.max(d.abs()) {
            f.least_squares = true;
        }
        return (Roots::one(0.0), f);
    }
    let phi = atan2(b, a);
    let x = rhs / r;
    if x.abs() > 1.0 + TANGENT_TOL {
        f.least_squares = true;
        // far beyond reach: no candidate (Newton from a least-squares point would only fail)
        if x.abs() > 1.0 + LS_KEEP {
            return (Roots::NONE, f);
        }
        return (
            Roots::one(if x > 0.0 {
                phi
            } else {
                phi + std::f64::consts::PI
            }),
            f,
        );
    }
    if x.abs() >= 1.0 - TANGENT_TOL {
        f.tangent = true;
        return (
            Roots::one(if x > 0.0 {
                phi
            } else {
                phi + std::f64::consts::PI
            }),
            f,
        );
    }
    let t = x.acos();
    (Roots::two(phi + t, phi - t), f)
}

/// Subproblem 3: every `theta` with `|rot(k, theta) p1 - p2| = d` (at most 2), as subproblem 4
/// on `p2 . rot(k, theta) p1 = (|p1|^2 + |p2|^2 - d^2) / 2`.
pub fn sp3(p1: &Vector3<f64>, p2: &Vector3<f64>, k: &Vector3<f64>, d: f64) -> (Roots, SpFlags) {
    sp4(
        p2,
        p1,
        k,
        0.5 * (p1.norm_squared() + p2.norm_squared() - d * d),
    )
}

/// Subproblem 2: every `(theta1, theta2)` with `rot(k1, theta1) p1 = rot(k2, theta2) p2`
/// (at most 2; `k1` and `k2` not parallel). The common image `x` satisfies `k1 . x = k1 . p1`,
/// `k2 . x = k2 . p2` and `|x| = |p1|`.
pub fn sp2(
    p1: &Vector3<f64>,
    p2: &Vector3<f64>,
    k1: &Vector3<f64>,
    k2: &Vector3<f64>,
) -> (Vec<(f64, f64)>, SpFlags) {
    let mut f = SpFlags::default();
    let n = k1.cross(k2);
    let n2 = n.norm_squared();
    let size = p1.norm().max(p2.norm());
    if n2 <= SP_TOL * SP_TOL {
        f.continuum = true;
        return (Vec::new(), f);
    }
    let c12 = k1.dot(k2);
    let (b1, b2) = (k1.dot(p1), k2.dot(p2));
    // x = alpha k1 + beta k2 + gamma n with k1.x = b1, k2.x = b2
    let alpha = (b1 - c12 * b2) / n2;
    let beta = (b2 - c12 * b1) / n2;
    let x0 = k1 * alpha + k2 * beta;
    let r2 = p1.norm() * p2.norm();
    if (p1.norm() - p2.norm()).abs() > 1e-7 * size {
        f.least_squares = true;
    }
    let g2 = (r2 - x0.norm_squared()) / n2;
    let gammas: Vec<f64> = if g2 < -2.0 * TANGENT_TOL * r2.max(f64::MIN_POSITIVE) / n2 {
        f.least_squares = true;
        if g2 < -2.0 * LS_KEEP * r2 / n2 {
            return (Vec::new(), f);
        }
        vec![0.0]
    } else if g2 <= 2.0 * TANGENT_TOL * r2 / n2 {
        f.tangent = true;
        vec![0.0]
    } else {
        let g = g2.sqrt();
        vec![g, -g]
    };
    let sols = gammas
        .into_iter()
        .map(|g| {
            let x = x0 + n * g;
            (sp1(p1, &x, k1).0, sp1(p2, &x, k2).0)
        })
        .collect();
    (sols, f)
}

/// Every real root of the quartic `c[0] t^4 + c[1] t^3 + c[2] t^2 + c[3] t + c[4] = 0` (lower
/// degree when leading coefficients vanish), from the companion matrix's eigenvalues, each
/// refined by Newton steps.
pub fn real_roots(c: &[f64; 5]) -> Vec<f64> {
    let scale = c.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if scale == 0.0 {
        return Vec::new();
    }
    let mut lead = 0;
    while lead < 4 && c[lead].abs() <= 1e-14 * scale {
        lead += 1;
    }
    let deg = 4 - lead;
    let a: Vec<f64> = c[lead..].iter().map(|x| x / c[lead]).collect();
    let mut roots = Vec::new();
    match deg {
        0 => {}
        1 => roots.push(-a[1]),
        2 => {
            let disc = a[1] * a[1] - 4.0 * a[2];
            if disc >= -1e-12 * (a[1] * a[1]).max(a[2].abs()) {
                let s = disc.max(0.0).sqrt();
                let q = -0.5 * (a[1] + a[1].signum() * s);
                if q != 0.0 {
                    roots.push(q);
                    roots.push(a[2] / q);
                } else {
                    roots.push(0.0);
                }
            }
        }
        _ => {
            let mut m = nalgebra::DMatrix::<f64>::zeros(deg, deg);
            for j in 0..deg {
                m[(0, j)] = -a[j + 1];
            }
            for i in 1..deg {
                m[(i, i - 1)] = 1.0;
            }
            let ev = m.complex_eigenvalues();
            let mag = ev.iter().fold(1.0f64, |s, z| s.max(z.norm()));
            for z in ev.iter() {
                if z.im.abs() <= 1e-6 * mag {
                    roots.push(z.re);
                }
            }
        }
    }
    let poly = |t: f64| {
        let mut v = 0.0;
        let mut dv = 0.0;
        for x in &a {
            dv = dv * t + v;
            v = v * t + x;
        }
        (v, dv)
    };
    for r in roots.iter_mut() {
        for _ in 0..4 {
            let (v, dv) = poly(*r);
            if dv == 0.0 {
                break;
            }
            let step = v / dv;
            *r -= step;
            if step.abs() <= 1e-16 * r.abs().max(1.0) {
                break;
            }
        }
    }
    roots
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator (xorshift) for random instances.
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        }
        fn vec(&mut self) -> Vector3<f64> {
            Vector3::new(self.next(), self.next(), self.next())
        }
        fn unit(&mut self) -> Vector3<f64> {
            self.vec().normalize()
        }
    }

    fn ang_close(a: f64, b: f64) -> bool {
        let d = (a - b).rem_euclid(2.0 * std::f64::consts::PI);
        // near-double roots lose half the digits (the square root of a small discriminant)
        d.min(2.0 * std::f64::consts::PI - d) < 1e-6
    }

    #[test]
    fn sp1_random() {
        let mut r = Rng(7);
        for _ in 0..200 {
            let (k, p1, th) = (r.unit(), r.vec(), 3.0 * r.next());
            let p2 = rot(&k, th) * p1;
            let (t, f) = sp1(&p1, &p2, &k);
            assert!(ang_close(t, th) && !f.least_squares, "{t} {th}");
        }
    }

    #[test]
    fn sp2_random_contains_generator() {
        let mut r = Rng(11);
        for _ in 0..200 {
            let (k1, k2, p2) = (r.unit(), r.unit(), r.vec());
            let (t1, t2) = (3.0 * r.next(), 3.0 * r.next());
            let x = rot(&k2, t2) * p2;
            let p1 = rot(&k1, -t1) * x;
            let (sols, f) = sp2(&p1, &p2, &k1, &k2);
            assert!(!f.least_squares);
            for (a, b) in &sols {
                assert!((rot(&k1, *a) * p1 - rot(&k2, *b) * p2).norm() < 1e-9);
            }
            assert!(
                sols.iter()
                    .any(|(a, b)| ang_close(*a, t1) && ang_close(*b, t2)),
                "{sols:?} {t1} {t2} {f:?}"
            );
        }
    }

    #[test]
    fn sp3_sp4_random_contain_generator() {
        let mut r = Rng(5);
        for _ in 0..200 {
            let (k, p1, p2, th) = (r.unit(), r.vec(), r.vec(), 3.0 * r.next());
            let d = (rot(&k, th) * p1 - p2).norm();
            let (s3, f3) = sp3(&p1, &p2, &k, d);
            assert!(!f3.least_squares);
            for t in &s3 {
                assert!(((rot(&k, *t) * p1 - p2).norm() - d).abs() < 1e-9);
            }
            assert!(s3.iter().any(|t| ang_close(*t, th)));
            let h = r.unit();
            let d4 = h.dot(&(rot(&k, th) * p1));
            let (s4, _) = sp4(&h, &p1, &k, d4);
            for t in &s4 {
                assert!((h.dot(&(rot(&k, *t) * p1)) - d4).abs() < 1e-9);
            }
            assert!(s4.iter().any(|t| ang_close(*t, th)));
        }
    }

    #[test]
    fn sp4_unreachable_and_continuum_flags() {
        let k = Vector3::z();
        let p = Vector3::new(1.0, 0.0, 0.0);
        let (_, f) = sp4(&Vector3::x(), &p, &k, 2.0);
        assert!(f.least_squares);
        let (_, f) = sp4(&Vector3::z(), &p, &k, 0.0);
        assert!(f.continuum && !f.least_squares);
        let (s, f) = sp4(&Vector3::x(), &p, &k, 1.0);
        assert!(f.tangent && s.len() == 1);
    }

    #[test]
    fn quartic_roots() {
        // (t - 1)(t + 2)(t - 0.5)(t^2 + 1) has degree 5: use (t-1)(t+2)(t-0.5)(t-3)
        let r = [1.0, -2.5, -4.0, 8.5, -3.0];
        let mut got = real_roots(&r);
        got.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let want = [-2.0, 0.5, 1.0, 3.0];
        assert_eq!(got.len(), 4);
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-12);
        }
    }
}
