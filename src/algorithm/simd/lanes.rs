//! `L` configurations side by side: [`V`] holds one `f64` per configuration (a "lane"), and the
//! spatial types below ([`V3`], [`PoseL`], [`MotionL`], [`ForceL`]) are structure-of-arrays
//! copies of `Vector3`, `SE3`, `Motion`, `Force` made of lanes.
//!
//! Every operation is a plain loop over the `L` lanes, `#[inline(always)]`: compiled inside a
//! `#[target_feature(enable = "avx2,fma")]` function (see `super::kernels`) each loop becomes one
//! 256-bit instruction; compiled for baseline x86-64 it becomes two SSE2 instructions, and on
//! other targets whatever the compiler vectorises. No `mul_add`: without hardware FMA it would
//! be a libm call, and the lanes must round as the scalar kernels do (no fused operations, so a
//! lane gives the same products the scalar code forms).

use crate::spatial::{Inertia, SE3};
use nalgebra::{Matrix3, Vector3};
use std::ops::{Add, AddAssign, Mul, Neg, Sub};

/// Configurations per lane group: four `f64` fill one AVX2 register.
pub const L: usize = 4;

/// One `f64` per configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(32))]
pub struct V(pub [f64; L]);

impl V {
    /// Every lane zero.
    pub const ZERO: V = V([0.0; L]);

    /// The same value in every lane.
    #[inline(always)]
    pub fn splat(x: f64) -> V {
        V([x; L])
    }

    /// Lane-wise `f`.
    #[inline(always)]
    pub fn map(self, f: impl Fn(f64) -> f64) -> V {
        let mut o = [0.0; L];
        for (o, x) in o.iter_mut().zip(self.0) {
            *o = f(x);
        }
        V(o)
    }
}

macro_rules! lane_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for V {
            type Output = V;
            #[inline(always)]
            fn $f(self, o: V) -> V {
                let mut r = [0.0; L];
                for k in 0..L {
                    r[k] = self.0[k] $op o.0[k];
                }
                V(r)
            }
        }
        impl $tr<f64> for V {
            type Output = V;
            #[inline(always)]
            fn $f(self, o: f64) -> V {
                let mut r = [0.0; L];
                for k in 0..L {
                    r[k] = self.0[k] $op o;
                }
                V(r)
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);

impl Mul<V> for f64 {
    type Output = V;
    #[inline(always)]
    fn mul(self, o: V) -> V {
        o * self
    }
}

impl Neg for V {
    type Output = V;
    #[inline(always)]
    fn neg(self) -> V {
        let mut r = [0.0; L];
        for k in 0..L {
            r[k] = -self.0[k];
        }
        V(r)
    }
}

impl AddAssign for V {
    #[inline(always)]
    fn add_assign(&mut self, o: V) {
        for k in 0..L {
            self.0[k] += o.0[k];
        }
    }
}

/// A 3-vector of lanes.
#[derive(Clone, Copy, Debug)]
pub struct V3(pub [V; 3]);

impl V3 {
    pub const ZERO: V3 = V3([V::ZERO; 3]);

    /// A constant vector in every lane.
    #[inline(always)]
    pub fn splat(v: &Vector3<f64>) -> V3 {
        V3([V::splat(v.x), V::splat(v.y), V::splat(v.z)])
    }

    #[inline(always)]
    pub fn add(&self, o: &V3) -> V3 {
        V3([self.0[0] + o.0[0], self.0[1] + o.0[1], self.0[2] + o.0[2]])
    }

    #[inline(always)]
    pub fn sub(&self, o: &V3) -> V3 {
        V3([self.0[0] - o.0[0], self.0[1] - o.0[1], self.0[2] - o.0[2]])
    }

    #[inline(always)]
    pub fn scale(&self, s: V) -> V3 {
        V3([self.0[0] * s, self.0[1] * s, self.0[2] * s])
    }

    #[inline(always)]
    pub fn scale_c(&self, s: f64) -> V3 {
        V3([self.0[0] * s, self.0[1] * s, self.0[2] * s])
    }

    /// `self x o`, component order as nalgebra's `cross`.
    #[inline(always)]
    pub fn cross(&self, o: &V3) -> V3 {
        let (a, b) = (&self.0, &o.0);
        V3([
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ])
    }

    /// `c x self` for a constant `c`.
    #[inline(always)]
    pub fn cross_from_c(&self, c: &Vector3<f64>) -> V3 {
        let b = &self.0;
        V3([
            b[2] * c.y - b[1] * c.z,
            b[0] * c.z - b[2] * c.x,
            b[1] * c.x - b[0] * c.y,
        ])
    }

    /// `m * self` for a constant matrix (nalgebra's summation order: column by column).
    #[inline(always)]
    pub fn mul_c(&self, m: &Matrix3<f64>) -> V3 {
        let v = &self.0;
        let row = |r: usize| v[0] * m[(r, 0)] + v[1] * m[(r, 1)] + v[2] * m[(r, 2)];
        V3([row(0), row(1), row(2)])
    }
}

/// An `SE3` per lane: `rot[r][c]` (row r, column c) and `trans`.
#[derive(Clone, Copy, Debug)]
pub struct PoseL {
    pub rot: [[V; 3]; 3],
    pub trans: V3,
}

impl PoseL {
    /// A constant pose in every lane.
    #[inline(always)]
    pub fn splat(t: &SE3) -> PoseL {
        let mut rot = [[V::ZERO; 3]; 3];
        for (r, row) in rot.iter_mut().enumerate() {
            for (c, x) in row.iter_mut().enumerate() {
                *x = V::splat(t.rot[(r, c)]);
            }
        }
        PoseL {
            rot,
            trans: V3::splat(&t.trans),
        }
    }

    /// Column `c` of the rotation.
    #[inline(always)]
    pub fn col(&self, c: usize) -> V3 {
        V3([self.rot[0][c], self.rot[1][c], self.rot[2][c]])
    }

    #[inline(always)]
    pub fn set_col(&mut self, c: usize, v: &V3) {
        for r in 0..3 {
            self.rot[r][c] = v.0[r];
        }
    }

    /// `R v`.
    #[inline(always)]
    pub fn rotate(&self, v: &V3) -> V3 {
        let (m, v) = (&self.rot, &v.0);
        let row = |r: usize| m[r][0] * v[0] + m[r][1] * v[1] + m[r][2] * v[2];
        V3([row(0), row(1), row(2)])
    }

    /// `R^T v`.
    #[inline(always)]
    pub fn rotate_t(&self, v: &V3) -> V3 {
        let (m, v) = (&self.rot, &v.0);
        let col = |c: usize| m[0][c] * v[0] + m[1][c] * v[1] + m[2][c] * v[2];
        V3([col(0), col(1), col(2)])
    }

    /// `self * o` (compose: rotation `R1 R2`, translation `p1 + R1 p2`).
    #[inline(always)]
    pub fn mul(&self, o: &PoseL) -> PoseL {
        let mut rot = [[V::ZERO; 3]; 3];
        for (r, row) in rot.iter_mut().enumerate() {
            for (c, x) in row.iter_mut().enumerate() {
                *x = self.rot[r][0] * o.rot[0][c]
                    + self.rot[r][1] * o.rot[1][c]
                    + self.rot[r][2] * o.rot[2][c];
            }
        }
        PoseL {
            rot,
            trans: self.trans.add(&self.rotate(&o.trans)),
        }
    }

    /// `self * t` for a constant pose `t`.
    #[inline(always)]
    pub fn mul_c(&self, t: &SE3) -> PoseL {
        let mut rot = [[V::ZERO; 3]; 3];
        for (r, row) in rot.iter_mut().enumerate() {
            for (c, x) in row.iter_mut().enumerate() {
                *x = self.rot[r][0] * t.rot[(0, c)]
                    + self.rot[r][1] * t.rot[(1, c)]
                    + self.rot[r][2] * t.rot[(2, c)];
            }
        }
        PoseL {
            rot,
            trans: self.trans.add(&self.rotate(&V3::splat(&t.trans))),
        }
    }

    /// Lane `l` as an `SE3`.
    #[inline(always)]
    pub fn lane(&self, l: usize) -> SE3 {
        let r = &self.rot;
        SE3 {
            rot: Matrix3::new(
                r[0][0].0[l],
                r[0][1].0[l],
                r[0][2].0[l],
                r[1][0].0[l],
                r[1][1].0[l],
                r[1][2].0[l],
                r[2][0].0[l],
                r[2][1].0[l],
                r[2][2].0[l],
            ),
            trans: Vector3::new(
                self.trans.0[0].0[l],
                self.trans.0[1].0[l],
                self.trans.0[2].0[l],
            ),
        }
    }
}

/// A spatial motion per lane `[linear; angular]`.
#[derive(Clone, Copy, Debug)]
pub struct MotionL {
    pub lin: V3,
    pub ang: V3,
}

/// A spatial force per lane `[force; moment]`.
#[derive(Clone, Copy, Debug)]
pub struct ForceL {
    pub lin: V3,
    pub ang: V3,
}

impl MotionL {
    pub const ZERO: MotionL = MotionL {
        lin: V3::ZERO,
        ang: V3::ZERO,
    };

    #[inline(always)]
    pub fn add(&self, o: &MotionL) -> MotionL {
        MotionL {
            lin: self.lin.add(&o.lin),
            ang: self.ang.add(&o.ang),
        }
    }

    /// `self x* f`: `[w x f; w x n + v x f]`.
    #[inline(always)]
    pub fn cross_force(&self, f: &ForceL) -> ForceL {
        ForceL {
            lin: self.ang.cross(&f.lin),
            ang: self.ang.cross(&f.ang).add(&self.lin.cross(&f.lin)),
        }
    }
}

impl ForceL {
    pub const ZERO: ForceL = ForceL {
        lin: V3::ZERO,
        ang: V3::ZERO,
    };

    #[inline(always)]
    pub fn add(&self, o: &ForceL) -> ForceL {
        ForceL {
            lin: self.lin.add(&o.lin),
            ang: self.ang.add(&o.ang),
        }
    }
}

impl PoseL {
    /// `X^-1 m`: `[R^T (v - p x w); R^T w]`.
    #[inline(always)]
    pub fn act_inv_motion(&self, m: &MotionL) -> MotionL {
        MotionL {
            lin: self.rotate_t(&m.lin.sub(&self.trans.cross(&m.ang))),
            ang: self.rotate_t(&m.ang),
        }
    }

    /// `X f`: `[R f; R n + p x (R f)]`.
    #[inline(always)]
    pub fn act_force(&self, f: &ForceL) -> ForceL {
        let lin = self.rotate(&f.lin);
        ForceL {
            lin,
            ang: self.rotate(&f.ang).add(&self.trans.cross(&lin)),
        }
    }
}

/// `I v` for a constant body inertia: `[m (v - c x w); I_c w + c x f]`.
#[inline(always)]
pub fn inertia_mul(i: &Inertia, v: &MotionL) -> ForceL {
    let lin = v.lin.sub(&v.ang.cross_from_c(&i.com)).scale_c(i.mass);
    ForceL {
        lin,
        ang: v.ang.mul_c(&i.inertia_com).add(&lin.cross_from_c(&i.com)),
    }
}
