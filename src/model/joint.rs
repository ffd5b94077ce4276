//! One-degree-of-freedom joints: revolute (and URDF continuous) and prismatic.
//!
//! [`JointType`] is what a user declares (revolute or prismatic, about or along a unit axis);
//! [`Joint`] is the kind the model resolves once, when it is built, as Pinocchio's joint types
//! (`RX`, `RY`, `RZ`, `RevoluteUnaligned`, `PX`, ...): a joint about or along `+-x`, `+-y` or `+-z`
//! has a motion subspace with one non-zero entry, so `S qdot` sets one number, `S^T f` reads
//! one, `IA S` is a column and the joint transform mixes two columns of a rotation. The
//! algorithms call [`Joint`]'s methods and read like the book for every joint; the shortcuts live
//! here. [`Joint::unaligned`] gives the general kernel for any axis, which the tests compare the
//! typed ones against.

use crate::spatial::{Force, InertiaMatrix, Motion, RotShape, SE3};
use nalgebra::{Matrix3, Vector3};

/// The type of a 1-DOF joint. The joint moves along or about its unit axis, given in its frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum JointType {
    /// Rotation about the axis by `q` radians (URDF `revolute` and `continuous`).
    Revolute,
    /// Translation along the axis by `q` metres.
    Prismatic,
}

impl JointType {
    /// Lower-case name, as in URDF and in Python (`"revolute"`, `"prismatic"`).
    pub fn as_str(&self) -> &'static str {
        match self {
            JointType::Revolute => "revolute",
            JointType::Prismatic => "prismatic",
        }
    }

    /// `joint_from_child` for joint value `q`: the motion the joint adds.
    #[inline]
    pub fn transform(&self, axis: &Vector3<f64>, q: f64) -> SE3 {
        match self {
            JointType::Revolute => SE3 {
                rot: axis_angle(axis, q),
                trans: Vector3::zeros(),
            },
            JointType::Prismatic => SE3 {
                rot: Matrix3::identity(),
                trans: axis * q,
            },
        }
    }

    /// `placement * transform(axis, q)` without forming the joint transform: for an axis along
    /// `+-x`, `+-y` or `+-z` a revolute joint only mixes two columns of the placement's rotation
    /// (12 multiplications instead of 27 + 36), a prismatic joint adds one scaled column.
    #[inline(always)]
    pub fn compose_after(&self, placement: &SE3, axis: &Vector3<f64>, q: f64) -> SE3 {
        let r = &placement.rot;
        match self {
            JointType::Revolute => {
                let (s, c) = sin_cos(q);
                let (k, sign) = match unit_axis(axis) {
                    Some(ks) => ks,
                    None => {
                        return SE3 {
                            rot: r * axis_angle(axis, q),
                            trans: placement.trans,
                        }
                    }
                };
                let s = sign * s;
                // columns (a, b) of R mix as R Rk(q): x -> (1, 2), y -> (2, 0), z -> (0, 1);
                // one arm per axis keeps the column indices constant
                let mix = |ia: usize, ib: usize| {
                    let ca = r.column(ia).into_owned();
                    let cb = r.column(ib).into_owned();
                    let mut rot = *r;
                    rot.set_column(ia, &(ca * c + cb * s));
                    rot.set_column(ib, &(cb * c - ca * s));
                    rot
                };
                let rot = match k {
                    0 => mix(1, 2),
                    1 => mix(2, 0),
                    _ => mix(0, 1),
                };
                SE3 {
                    rot,
                    trans: placement.trans,
                }
            }
            JointType::Prismatic => match unit_axis(axis) {
                Some((k, sign)) => SE3 {
                    rot: *r,
                    trans: placement.trans + r.column(k) * (sign * q),
                },
                None => SE3 {
                    rot: *r,
                    trans: placement.trans + r * (axis * q),
                },
            },
        }
    }

    /// The motion subspace expressed by `x = a_from_joint`: `x.act_motion(S)` without the
    /// products by zeros (a revolute joint about `+-e_k` takes `+-` column `k` of the rotation
    /// and one cross product: `[p x w; w]`).
    #[inline(always)]
    pub fn subspace_in(&self, x: &SE3, axis: &Vector3<f64>) -> Motion {
        let dir = rotate_axis(&x.rot, axis);
        match self {
            JointType::Revolute => Motion {
                linear: x.trans.cross(&dir),
                angular: dir,
            },
            JointType::Prismatic => Motion {
                linear: dir,
                angular: Vector3::zeros(),
            },
        }
    }

    /// The motion subspace `S` (the joint's twist per unit velocity, in its frame).
    #[inline]
    pub fn motion_subspace(&self, axis: &Vector3<f64>) -> Motion {
        match self {
            JointType::Revolute => Motion {
                linear: Vector3::zeros(),
                angular: *axis,
            },
            JointType::Prismatic => Motion {
                linear: *axis,
                angular: Vector3::zeros(),
            },
        }
    }
}

/// A joint as the algorithms see it: its type and axis resolved once, when the model is built
/// ([`Joint::new`]). The `f64` of an aligned kind is the axis' sign (`+1.0` or `-1.0`): the axis
/// is `sign * e_x` etc. An unaligned kind carries its unit axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Joint {
    /// Revolute about `sign * x`.
    RevoluteX(f64),
    /// Revolute about `sign * y`.
    RevoluteY(f64),
    /// Revolute about `sign * z`.
    RevoluteZ(f64),
    /// Revolute about a general unit axis.
    RevoluteUnaligned(Vector3<f64>),
    /// Prismatic along `sign * x`.
    PrismaticX(f64),
    /// Prismatic along `sign * y`.
    PrismaticY(f64),
    /// Prismatic along `sign * z`.
    PrismaticZ(f64),
    /// Prismatic along a general unit axis.
    PrismaticUnaligned(Vector3<f64>),
}

/// Dispatch on the joint kind: `$rev::<K>(sign, ..)` / `$pri::<K>(sign, ..)` for the aligned
/// kinds (K = 0, 1, 2 a compile-time axis index) and `$gen(type, axis, ..)` for the unaligned.
macro_rules! dispatch {
    ($self:expr, $rev:ident, $pri:ident, $gen:ident, ($($arg:expr),*)) => {
        match *$self {
            Joint::RevoluteX(s) => $rev::<0>(s, $($arg),*),
            Joint::RevoluteY(s) => $rev::<1>(s, $($arg),*),
            Joint::RevoluteZ(s) => $rev::<2>(s, $($arg),*),
            Joint::PrismaticX(s) => $pri::<0>(s, $($arg),*),
            Joint::PrismaticY(s) => $pri::<1>(s, $($arg),*),
            Joint::PrismaticZ(s) => $pri::<2>(s, $($arg),*),
            Joint::RevoluteUnaligned(a) => $gen(JointType::Revolute, &a, $($arg),*),
            Joint::PrismaticUnaligned(a) => $gen(JointType::Prismatic, &a, $($arg),*),
        }
    };
}

impl Joint {
    /// The kind of a `joint_type` joint about or along the unit `axis`: aligned when `axis` is
    /// exactly `+-e_x`, `+-e_y` or `+-e_z`, unaligned otherwise.
    pub fn new(joint_type: JointType, axis: &Vector3<f64>) -> Joint {
        match (joint_type, unit_axis(axis)) {
            (JointType::Revolute, Some((0, s))) => Joint::RevoluteX(s),
            (JointType::Revolute, Some((1, s))) => Joint::RevoluteY(s),
            (JointType::Revolute, Some((_, s))) => Joint::RevoluteZ(s),
            (JointType::Prismatic, Some((0, s))) => Joint::PrismaticX(s),
            (JointType::Prismatic, Some((1, s))) => Joint::PrismaticY(s),
            (JointType::Prismatic, Some((_, s))) => Joint::PrismaticZ(s),
            _ => Joint::unaligned(joint_type, axis),
        }
    }

    /// The general (unaligned) kind for any axis, even a coordinate one: the reference the typed
    /// kernels are tested against.
    pub fn unaligned(joint_type: JointType, axis: &Vector3<f64>) -> Joint {
        match joint_type {
            JointType::Revolute => Joint::RevoluteUnaligned(*axis),
            JointType::Prismatic => Joint::PrismaticUnaligned(*axis),
        }
    }

    /// Revolute or prismatic.
    #[inline]
    pub fn joint_type(&self) -> JointType {
        match self {
            Joint::RevoluteX(_)
            | Joint::RevoluteY(_)
            | Joint::RevoluteZ(_)
            | Joint::RevoluteUnaligned(_) => JointType::Revolute,
            _ => JointType::Prismatic,
        }
    }

    /// The unit axis in the joint's frame.
    #[inline]
    pub fn axis(&self) -> Vector3<f64> {
        let e = |k: usize, s: f64| {
            let mut a = Vector3::zeros();
            a[k] = s;
            a
        };
        match *self {
            Joint::RevoluteX(s) | Joint::PrismaticX(s) => e(0, s),
            Joint::RevoluteY(s) | Joint::PrismaticY(s) => e(1, s),
            Joint::RevoluteZ(s) | Joint::PrismaticZ(s) => e(2, s),
            Joint::RevoluteUnaligned(a) | Joint::PrismaticUnaligned(a) => a,
        }
    }

    /// Whether the axis is a signed coordinate axis (the typed kernels apply).
    #[inline]
    pub fn is_aligned(&self) -> bool {
        !matches!(
            self,
            Joint::RevoluteUnaligned(_) | Joint::PrismaticUnaligned(_)
        )
    }

    /// `joint_from_child` for joint value `q`: the motion the joint adds.
    #[inline]
    pub fn transform(&self, q: f64) -> SE3 {
        self.joint_type().transform(&self.axis(), q)
    }

    /// `placement * transform(q)` without forming the joint transform: an aligned revolute joint
    /// mixes two columns of the placement's rotation (12 multiplications instead of 27 + 36), an
    /// aligned prismatic joint adds one scaled column.
    #[inline(always)]
    pub fn compose_after(&self, placement: &SE3, q: f64) -> SE3 {
        self.compose_after_with(placement, q, || sin_cos(q))
    }

    /// [`Joint::compose_after`] with `(sin q, cos q)` given (from [`sin_cos4`], which the
    /// kinematics passes evaluate for four joints at a time); a prismatic joint ignores them.
    #[inline(always)]
    pub(crate) fn compose_after_sc(&self, placement: &SE3, q: f64, s: f64, c: f64) -> SE3 {
        self.compose_after_with(placement, q, || (s, c))
    }

    /// [`Joint::compose_after`] with `sc() = (sin q, cos q)`, called by the revolute kinds only.
    #[inline(always)]
    fn compose_after_with(&self, x: &SE3, q: f64, sc: impl FnOnce() -> (f64, f64)) -> SE3 {
        #[inline(always)]
        fn rev<const K: usize>(
            sign: f64,
            x: &SE3,
            _q: f64,
            sc: impl FnOnce() -> (f64, f64),
        ) -> SE3 {
            let (s, c) = sc();
            SE3 {
                rot: mix_columns::<K>(&x.rot, sign * s, c),
                trans: x.trans,
            }
        }
        #[inline(always)]
        fn pri<const K: usize>(
            sign: f64,
            x: &SE3,
            q: f64,
            _sc: impl FnOnce() -> (f64, f64),
        ) -> SE3 {
            SE3 {
                rot: x.rot,
                trans: x.trans + x.rot.column(K) * (sign * q),
            }
        }
        #[inline(always)]
        fn gen(
            t: JointType,
            a: &Vector3<f64>,
            x: &SE3,
            q: f64,
            sc: impl FnOnce() -> (f64, f64),
        ) -> SE3 {
            match t {
                JointType::Revolute => {
                    let (s, c) = sc();
                    SE3 {
                        rot: x.rot * axis_angle_sc(a, s, c),
                        trans: x.trans,
                    }
                }
                JointType::Prismatic => SE3 {
                    rot: x.rot,
                    trans: x.trans + x.rot * (a * q),
                },
            }
        }
        dispatch!(self, rev, pri, gen, (x, q, sc))
    }

    /// The [`RotShape`] of `placement * transform(q)`'s rotation for every `q`, given the
    /// placement's: a prismatic joint keeps the placement's, a revolute joint about `e_K` on an
    /// identity placement (or on one about the same `e_K`) is a rotation about `e_K`, anything
    /// else is general. What [`Joint::compose_after`] leaves exactly zero and one, so that
    /// `world_from_parent * parent_from_joint` can skip those products.
    pub(crate) fn local_rot_shape(&self, placement: RotShape) -> RotShape {
        let about = |k: RotShape| match placement {
            RotShape::Identity => k,
            p if p == k => k,
            _ => RotShape::General,
        };
        match self {
            Joint::RevoluteX(_) => about(RotShape::AboutX),
            Joint::RevoluteY(_) => about(RotShape::AboutY),
            Joint::RevoluteZ(_) => about(RotShape::AboutZ),
            Joint::RevoluteUnaligned(_) => RotShape::General,
            _ => placement,
        }
    }

    /// The motion subspace `S` (the joint's twist per unit velocity, in its frame).
    #[inline(always)]
    pub fn motion_subspace(&self) -> Motion {
        self.motion(1.0)
    }

    /// `S x`: the joint's twist at velocity `x` (or its acceleration term at `x = qddot`).
    #[inline(always)]
    pub fn motion(&self, x: f64) -> Motion {
        self.add_motion(&Motion::zero(), x)
    }

    /// `m + S x`, touching one entry of `m` for an aligned joint.
    #[inline(always)]
    pub fn add_motion(&self, m: &Motion, x: f64) -> Motion {
        #[inline(always)]
        fn rev<const K: usize>(sign: f64, m: &Motion, x: f64) -> Motion {
            let mut m = *m;
            m.angular[K] += sign * x;
            m
        }
        #[inline(always)]
        fn pri<const K: usize>(sign: f64, m: &Motion, x: f64) -> Motion {
            let mut m = *m;
            m.linear[K] += sign * x;
            m
        }
        #[inline(always)]
        fn gen(t: JointType, a: &Vector3<f64>, m: &Motion, x: f64) -> Motion {
            let mut m = *m;
            match t {
                JointType::Revolute => m.angular += a * x,
                JointType::Prismatic => m.linear += a * x,
            }
            m
        }
        dispatch!(self, rev, pri, gen, (m, x))
    }

    /// `S^T f`: the joint-space component of a force (one entry for an aligned joint).
    #[inline(always)]
    pub fn project(&self, f: &Force) -> f64 {
        #[inline(always)]
        fn rev<const K: usize>(sign: f64, f: &Force) -> f64 {
            sign * f.angular[K]
        }
        #[inline(always)]
        fn pri<const K: usize>(sign: f64, f: &Force) -> f64 {
            sign * f.linear[K]
        }
        #[inline(always)]
        fn gen(t: JointType, a: &Vector3<f64>, f: &Force) -> f64 {
            match t {
                JointType::Revolute => a.dot(&f.angular),
                JointType::Prismatic => a.dot(&f.linear),
            }
        }
        dispatch!(self, rev, pri, gen, (f))
    }

    /// `v x (S x)`: the velocity-product term of a body moving at `v` whose joint moves at `x`
    /// (two multiplications per non-zero entry for an aligned joint).
    #[inline(always)]
    pub fn cross_motion(&self, v: &Motion, x: f64) -> Motion {
        // a x (s e_K) = s (a_{K+2} e_{K+1} - a_{K+1} e_{K+2})
        #[inline(always)]
        fn cross_e<const K: usize>(a: &Vector3<f64>, s: f64) -> Vector3<f64> {
            let (i1, i2) = ((K + 1) % 3, (K + 2) % 3);
            let mut out = Vector3::zeros();
            out[i1] = s * a[i2];
            out[i2] = -s * a[i1];
            out
        }
        #[inline(always)]
        fn rev<const K: usize>(sign: f64, v: &Motion, x: f64) -> Motion {
            let s = sign * x;
            Motion {
                linear: cross_e::<K>(&v.linear, s),
                angular: cross_e::<K>(&v.angular, s),
            }
        }
        #[inline(always)]
        fn pri<const K: usize>(sign: f64, v: &Motion, x: f64) -> Motion {
            Motion {
                linear: cross_e::<K>(&v.angular, sign * x),
                angular: Vector3::zeros(),
            }
        }
        #[inline(always)]
        fn gen(t: JointType, a: &Vector3<f64>, v: &Motion, x: f64) -> Motion {
            v.cross(&t.motion_subspace(a)) * x
        }
        dispatch!(self, rev, pri, gen, (v, x))
    }

    /// `IA S`: the force a unit joint velocity meets through the inertia `ia` (a signed column
    /// for an aligned joint).
    #[inline(always)]
    pub fn inertia_times(&self, ia: &InertiaMatrix) -> Force {
        #[inline(always)]
        fn rev<const K: usize>(sign: f64, ia: &InertiaMatrix) -> Force {
            Force {
                linear: ia.b.column(K) * sign,
                angular: ia.c.column(K) * sign,
            }
        }
        #[inline(always)]
        fn pri<const K: usize>(sign: f64, ia: &InertiaMatrix) -> Force {
            Force {
                linear: ia.a.column(K) * sign,
                angular: ia.b.row(K).transpose() * sign,
            }
        }
        #[inline(always)]
        fn gen(t: JointType, a: &Vector3<f64>, ia: &InertiaMatrix) -> Force {
            ia.mul_motion(&t.motion_subspace(a))
        }
        dispatch!(self, rev, pri, gen, (ia))
    }

    /// The joint's axis direction in the axes of `rot` (`rot * axis`: a signed column for an
    /// aligned joint).
    #[inline(always)]
    pub fn direction_in(&self, rot: &Matrix3<f64>) -> Vector3<f64> {
        #[inline(always)]
        fn col<const K: usize>(sign: f64, rot: &Matrix3<f64>) -> Vector3<f64> {
            rot.column(K) * sign
        }
        #[inline(always)]
        fn gen(_: JointType, a: &Vector3<f64>, rot: &Matrix3<f64>) -> Vector3<f64> {
            rot * a
        }
        dispatch!(self, col, col, gen, (rot))
    }

    /// The motion subspace expressed by `x = a_from_joint`: `x.act_motion(S)` without the
    /// products by zeros (`[p x w; w]` for a revolute joint, `[R a; 0]` for a prismatic one).
    #[inline(always)]
    pub fn subspace_in(&self, x: &SE3) -> Motion {
        let dir = self.direction_in(&x.rot);
        match self.joint_type() {
            JointType::Revolute => Motion {
                linear: x.trans.cross(&dir),
                angular: dir,
            },
            JointType::Prismatic => Motion {
                linear: dir,
                angular: Vector3::zeros(),
            },
        }
    }
}

/// `(sin q, cos q)` in one libm call where glibc offers `sincos` (Rust's `f64::sin_cos` makes
/// two calls, `sin` and `cos`: about 6% of a Talos CRBA under perf), else `f64::sin_cos`.
#[inline]
pub(crate) fn sin_cos(q: f64) -> (f64, f64) {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        extern "C" {
            fn sincos(x: f64, s: *mut f64, c: *mut f64);
        }
        let (mut s, mut c) = (0.0, 0.0);
        // SAFETY: glibc's sincos writes one f64 through each pointer, both valid locals.
        unsafe { sincos(q, &mut s, &mut c) };
        (s, c)
    }
    #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
    {
        q.sin_cos()
    }
}

// sin_cos4 keeps fdlibm's published constants digit for digit (the reduction constants of
// e_rem_pio2.c and the minimax coefficients of k_sin.c and k_cos.c, in the branch-free
// arrangement of musl's __sin/__cos), which carry this notice: "Copyright (C) 1993 by Sun
// Microsystems, Inc. All rights reserved. Developed at SunSoft, a Sun Microsystems, Inc.
// business. Permission to use, copy, modify, and distribute this software is freely granted,
// provided that this notice is preserved."

#[allow(clippy::excessive_precision)]
const PIO2_1: f64 = 1.570_796_326_734_125_614_17; // 0x3FF921FB_54400000
#[allow(clippy::excessive_precision)]
const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11; // 0x3DD0B461_1A600000
#[allow(clippy::excessive_precision)]
const PIO2_3: f64 = 2.022_266_248_711_166_455_80e-21; // 0x3BA3198A_2E000000
#[allow(clippy::excessive_precision)]
const PIO2_3T: f64 = 8.478_427_660_368_899_569_97e-32;
#[allow(clippy::excessive_precision)]
const S1: f64 = -1.666_666_666_666_663_243_48e-1;
#[allow(clippy::excessive_precision)]
const S2: f64 = 8.333_333_333_322_489_461_24e-3;
#[allow(clippy::excessive_precision)]
const S3: f64 = -1.984_126_982_985_794_931_34e-4;
#[allow(clippy::excessive_precision)]
const S4: f64 = 2.755_731_370_707_006_767_89e-6;
#[allow(clippy::excessive_precision)]
const S5: f64 = -2.505_076_025_340_686_341_95e-8;
#[allow(clippy::excessive_precision)]
const S6: f64 = 1.589_690_995_211_550_102_21e-10;
#[allow(clippy::excessive_precision)]
const C1: f64 = 4.166_666_666_666_660_190_37e-2;
#[allow(clippy::excessive_precision)]
const C2: f64 = -1.388_888_888_887_410_957_49e-3;
#[allow(clippy::excessive_precision)]
const C3: f64 = 2.480_158_728_947_672_941_78e-5;
#[allow(clippy::excessive_precision)]
const C4: f64 = -2.755_731_435_139_066_330_35e-7;
#[allow(clippy::excessive_precision)]
const C5: f64 = 2.087_572_321_298_174_827_90e-9;
#[allow(clippy::excessive_precision)]
const C6: f64 = -1.135_964_755_778_819_482_65e-11;
// 1.5 * 2^52: adding it rounds to an integer held in the low mantissa bits
const MAGIC: f64 = 6_755_399_441_055_744.0;

/// `x = a + b` exactly as `hi + lo` (Knuth's two-sum, no condition on the sizes).
#[inline(always)]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `(sin x, cos x)` of four values in one branch-free pass, written lane by lane so that the
/// AVX2 copies of the kinematics kernels evaluate it as 4-wide vectors: the reduction by
/// `pi / 2` in three 33-bit pieces of fdlibm's `pio2` (each product with the quadrant exact for
/// `|x| <= 1e5`, the differences in two-sums, so that arguments next to a multiple of `pi / 2`
/// keep their digits), then fdlibm's minimax kernels on `[-pi / 4, pi / 4]` with the tail of
/// the reduced argument. Lanes with `|x| > 1e5` or a non-finite `x` go to libm ([`sin_cos`]).
#[inline(always)]
pub(crate) fn sin_cos4(x: [f64; 4]) -> ([f64; 4], [f64; 4]) {
    #[cfg(target_arch = "x86_64")]
    if crate::algorithm::kinematics::has_avx2() {
        // SAFETY: the CPU supports AVX2 (checked just above).
        return unsafe { sin_cos4_avx2(x) };
    }
    sin_cos4_scalar(x)
}

/// [`sin_cos4`] lane by lane (CPUs without AVX2).
#[inline(always)]
fn sin_cos4_scalar(x: [f64; 4]) -> ([f64; 4], [f64; 4]) {
    let (mut sin, mut cos) = ([0.0; 4], [0.0; 4]);
    for l in 0..4 {
        let xl = x[l];
        let k = xl * std::f64::consts::FRAC_2_PI + MAGIC;
        let n = k.to_bits();
        let f = k - MAGIC;
        let t1 = xl - f * PIO2_1; // exact: f * PIO2_1 has at most 17 + 33 bits, Sterbenz
        let (h, e1) = two_sum(t1, -(f * PIO2_2));
        let (h2, e2) = two_sum(h, -(f * PIO2_3));
        let lo = (e1 + e2) - f * PIO2_3T;
        let y0 = h2 + lo;
        let yy0 = lo - (y0 - h2);
        // f = 0: the argument as it is (keeps the sign of -0)
        let (y, yy) = if f == 0.0 { (xl, 0.0) } else { (y0, yy0) };
        let z = y * y;
        let w = z * z;
        let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
        let v = z * y;
        let sk = y - ((z * (0.5 * yy - v * r) - yy) - v * S1);
        let rc = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
        let hz = 0.5 * z;
        let wc = 1.0 - hz;
        let ck = wc + (((1.0 - wc) - hz) + (z * rc - y * yy));
        let odd = n & 1 == 1;
        let (a, b) = if odd { (ck, sk) } else { (sk, ck) };
        sin[l] = f64::from_bits(a.to_bits() ^ ((n & 2) << 62));
        cos[l] = f64::from_bits(b.to_bits() ^ ((n.wrapping_add(1) & 2) << 62));
    }
    for l in 0..4 {
        // huge, infinite or NaN: libm
        if x[l].abs() > 1e5 || x[l].is_nan() {
            (sin[l], cos[l]) = sin_cos(x[l]);
        }
    }
    (sin, cos)
}

/// [`sin_cos4`] in AVX2 vectors, operation for operation the scalar lanes (no FMA).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn sin_cos4_avx2(x: [f64; 4]) -> ([f64; 4], [f64; 4]) {
    use std::arch::x86_64::*;
    let c = |v: f64| _mm256_set1_pd(v);
    let (add, sub, mul) = (
        |a, b| _mm256_add_pd(a, b),
        |a, b| _mm256_sub_pd(a, b),
        |a, b| _mm256_mul_pd(a, b),
    );
    let two_sum = |a, b| {
        let s = add(a, b);
        let bb = sub(s, a);
        (s, add(sub(a, sub(s, bb)), sub(b, bb)))
    };
    // SAFETY: reads four f64 from a [f64; 4]
    let xv = unsafe { _mm256_loadu_pd(x.as_ptr()) };
    let k = add(mul(xv, c(std::f64::consts::FRAC_2_PI)), c(MAGIC));
    let n = _mm256_castpd_si256(k);
    let f = sub(k, c(MAGIC));
    let t1 = sub(xv, mul(f, c(PIO2_1)));
    let (h, e1) = two_sum(t1, sub(c(0.0), mul(f, c(PIO2_2))));
    let (h2, e2) = two_sum(h, sub(c(0.0), mul(f, c(PIO2_3))));
    let lo = sub(add(e1, e2), mul(f, c(PIO2_3T)));
    let y0 = add(h2, lo);
    let yy0 = sub(lo, sub(y0, h2));
    let zero_f = _mm256_cmp_pd::<_CMP_EQ_OQ>(f, c(0.0));
    let y = _mm256_blendv_pd(y0, xv, zero_f);
    let yy = _mm256_blendv_pd(yy0, c(0.0), zero_f);
    let z = mul(y, y);
    let w = mul(z, z);
    let r = add(
        add(c(S2), mul(z, add(c(S3), mul(z, c(S4))))),
        mul(mul(z, w), add(c(S5), mul(z, c(S6)))),
    );
    let v = mul(z, y);
    let sk = sub(
        y,
        sub(
            sub(mul(z, sub(mul(c(0.5), yy), mul(v, r))), yy),
            mul(v, c(S1)),
        ),
    );
    let rc = add(
        mul(z, add(c(C1), mul(z, add(c(C2), mul(z, c(C3)))))),
        mul(mul(w, w), add(c(C4), mul(z, add(c(C5), mul(z, c(C6)))))),
    );
    let hz = mul(c(0.5), z);
    let wc = sub(c(1.0), hz);
    let ck = add(
        wc,
        add(sub(sub(c(1.0), wc), hz), sub(mul(z, rc), mul(y, yy))),
    );
    let one = _mm256_set1_epi64x(1);
    let two = _mm256_set1_epi64x(2);
    let odd = _mm256_castsi256_pd(_mm256_cmpeq_epi64(_mm256_and_si256(n, one), one));
    let a = _mm256_blendv_pd(sk, ck, odd);
    let b = _mm256_blendv_pd(ck, sk, odd);
    let sa = _mm256_slli_epi64::<62>(_mm256_and_si256(n, two));
    let sb = _mm256_slli_epi64::<62>(_mm256_and_si256(_mm256_add_epi64(n, one), two));
    let sin = _mm256_xor_pd(a, _mm256_castsi256_pd(sa));
    let cos = _mm256_xor_pd(b, _mm256_castsi256_pd(sb));
    let (mut so, mut co) = ([0.0; 4], [0.0; 4]);
    // SAFETY: writes four f64 into each [f64; 4]
    unsafe {
        _mm256_storeu_pd(so.as_mut_ptr(), sin);
        _mm256_storeu_pd(co.as_mut_ptr(), cos);
    }
    let abs = _mm256_andnot_pd(c(-0.0), xv);
    let ok = _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_LE_OQ>(abs, c(1e5)));
    if ok != 0b1111 {
        for l in 0..4 {
            // huge, infinite or NaN: libm
            if x[l].abs() > 1e5 || x[l].is_nan() {
                (so[l], co[l]) = sin_cos(x[l]);
            }
        }
    }
    (so, co)
}

/// `r * Rk(q)` for a rotation about `e_K` given by `(s, c) = (sin q, cos q)`: columns
/// `(a, b)` of `r` mix, x -> (1, 2), y -> (2, 0), z -> (0, 1); column `K` is kept.
#[inline(always)]
fn mix_columns<const K: usize>(r: &Matrix3<f64>, s: f64, c: f64) -> Matrix3<f64> {
    let (ia, ib) = ((K + 1) % 3, (K + 2) % 3);
    let ca = r.column(ia).into_owned();
    let cb = r.column(ib).into_owned();
    let mut rot = *r;
    rot.set_column(ia, &(ca * c + cb * s));
    rot.set_column(ib, &(cb * c - ca * s));
    rot
}

/// `rot * axis`, a column copy for a coordinate axis.
#[inline]
pub(crate) fn rotate_axis(rot: &Matrix3<f64>, axis: &Vector3<f64>) -> Vector3<f64> {
    match unit_axis(axis) {
        Some((k, sign)) => rot.column(k) * sign,
        None => rot * axis,
    }
}

/// `Some((k, sign))` when `a == sign * e_k` exactly, `None` for a general axis.
#[inline]
pub(crate) fn unit_axis(a: &Vector3<f64>) -> Option<(usize, f64)> {
    match (a.x, a.y, a.z) {
        (x, y, z) if y == 0.0 && z == 0.0 && x.abs() == 1.0 => Some((0, x)),
        (x, y, z) if x == 0.0 && z == 0.0 && y.abs() == 1.0 => Some((1, y)),
        (x, y, z) if x == 0.0 && y == 0.0 && z.abs() == 1.0 => Some((2, z)),
        _ => None,
    }
}

/// Rodrigues' formula for a unit axis; exact zeros for the coordinate axes keep DH chains clean.
#[inline]
pub(crate) fn axis_angle(a: &Vector3<f64>, q: f64) -> Matrix3<f64> {
    let (s, c) = q.sin_cos();
    axis_angle_sc(a, s, c)
}

/// [`axis_angle`] from `(sin q, cos q)`.
#[inline]
pub(crate) fn axis_angle_sc(a: &Vector3<f64>, s: f64, c: f64) -> Matrix3<f64> {
    let t = 1.0 - c;
    let (x, y, z) = (a.x, a.y, a.z);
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Every signed coordinate axis and one general unit axis: each kind a joint resolves to.
    fn test_axes() -> [Vector3<f64>; 7] {
        [
            Vector3::x(),
            Vector3::y(),
            Vector3::z(),
            -Vector3::x(),
            -Vector3::y(),
            -Vector3::z(),
            Vector3::new(0.48, -0.6, 0.64),
        ]
    }

    #[test]
    fn sin_cos_matches_std() {
        for q in [-1e8, -3.0, -0.5, 0.0, 1e-300, 0.7, 2.0, 7.5, 1e12] {
            let (s, c) = sin_cos(q);
            assert!(
                (s - q.sin()).abs() <= 1e-15 && (c - q.cos()).abs() <= 1e-15,
                "{q}"
            );
        }
    }

    /// Distance in units in the last place (same sign: ordered bit patterns).
    fn ulps(a: f64, b: f64) -> u64 {
        if a == b {
            return 0;
        }
        let key = |x: f64| {
            let i = x.to_bits() as i64;
            if i < 0 {
                i64::MIN - i
            } else {
                i
            }
        };
        key(a).abs_diff(key(b))
    }

    #[test]
    fn sin_cos4_is_within_an_ulp_or_two_of_libm() {
        let mut xs: Vec<f64> = Vec::new();
        // dense grid over [-40, 40], and a coarser one out to 2e5 (past the libm fallback)
        xs.extend((-400_000..=400_000).map(|k| k as f64 * 1e-4 + 1.234e-7));
        xs.extend((-20_000..=20_000).map(|k| k as f64 * 10.000_37));
        // next to multiples of pi/2, where the reduction cancels
        for k in -70_000i64..=70_000 {
            let m = k as f64 * std::f64::consts::FRAC_PI_2;
            let mut x = m;
            for _ in 0..3 {
                xs.push(x);
                x = f64::from_bits(x.to_bits() + 1);
            }
            xs.push(f64::from_bits(m.to_bits().wrapping_sub(1)));
        }
        xs.extend([
            0.0,
            -0.0,
            1e-300,
            -1e-300,
            5e-324,
            1e5,
            -1e5,
            1e300,
            f64::MAX,
            f64::MIN,
        ]);
        xs.extend([f64::INFINITY, f64::NEG_INFINITY, f64::NAN]);
        let mut worst = (0, 0.0);
        for chunk in xs.chunks(4) {
            let mut x = [0.3; 4];
            x[..chunk.len()].copy_from_slice(chunk);
            let (s, c) = sin_cos4(x);
            let (s1, c1) = sin_cos4_scalar(x);
            assert_eq!(
                (s.map(f64::to_bits), c.map(f64::to_bits)),
                (s1.map(f64::to_bits), c1.map(f64::to_bits))
            );
            for l in 0..4 {
                let (s0, c0) = sin_cos(x[l]);
                if x[l].is_nan() {
                    assert!(s[l].is_nan() && c[l].is_nan());
                    continue;
                }
                if !x[l].is_finite() {
                    assert!(s[l].is_nan() && c[l].is_nan(), "{}", x[l]);
                    continue;
                }
                let d = ulps(s[l], s0).max(ulps(c[l], c0));
                if d > worst.0 {
                    worst = (d, x[l]);
                }
                assert_eq!(
                    s[l].to_bits() >> 63,
                    s0.to_bits() >> 63,
                    "sign of sin {}",
                    x[l]
                );
            }
        }
        assert!(worst.0 <= 2, "{} ulp at {:e}", worst.0, worst.1);
        eprintln!("sin_cos4: worst {} ulp at {:e}", worst.0, worst.1);
    }

    #[test]
    fn subspace_in_is_the_transformed_subspace() {
        let x = SE3::from_rpy_xyz([0.3, -0.7, 1.1], [0.1, -0.2, 0.3]);
        for jt in [JointType::Revolute, JointType::Prismatic] {
            for a in [Vector3::y(), -Vector3::z(), Vector3::new(0.48, -0.6, 0.64)] {
                let want = x.act_motion(&jt.motion_subspace(&a)).to_vector();
                assert!((jt.subspace_in(&x, &a).to_vector() - want).amax() < 1e-15);
            }
        }
    }

    #[test]
    fn compose_after_equals_the_product_for_every_axis_kind() {
        let placement = SE3::from_rpy_xyz([0.3, -0.7, 1.1], [0.1, -0.2, 0.3]);
        let axes = test_axes();
        for jt in [JointType::Revolute, JointType::Prismatic] {
            for a in &axes {
                for q in [-2.1, 0.0, 0.4, 3.0, 1e6] {
                    let fast = jt.compose_after(&placement, a, q);
                    let slow = placement * jt.transform(a, q);
                    assert!(fast.approx_eq(&slow, 1e-14), "{jt:?} about {a:?} at {q}");
                }
            }
        }
    }

    /// [`Joint::local_rot_shape`] is what `compose_after` leaves: for every joint kind and
    /// placement shape, the local rotation at any `q` has the predicted shape's exact zeros and
    /// ones, and `compose_after` is `compose_after_sc` with libm's sin and cos.
    #[test]
    fn local_rotation_shapes_hold_at_every_angle() {
        use crate::spatial::Se3Shape;
        let axes = test_axes();
        let t = Vector3::new(0.1, -0.0, 0.3);
        let placements = [
            SE3::new(Matrix3::identity(), t),
            SE3::rot_x(0.4),
            SE3::new(SE3::rot_y(-1.3).rot, t),
            SE3::rot_z(2.9),
            SE3::from_rpy_xyz([0.3, -0.7, 1.1], [0.1, -0.2, 0.3]),
        ];
        let mut seen = std::collections::HashSet::new();
        for jt in [JointType::Revolute, JointType::Prismatic] {
            for a in &axes {
                for j in [Joint::new(jt, a), Joint::unaligned(jt, a)] {
                    for x in &placements {
                        let want = j.local_rot_shape(Se3Shape::of(x).rot);
                        seen.insert(format!("{want:?}"));
                        for q in [-2.1, 0.0, 0.4, 3.0, 1e6] {
                            let (s, c) = sin_cos(q);
                            let local = j.compose_after_sc(x, q, s, c);
                            assert_eq!(j.compose_after(x, q), local);
                            // the predicted exact zeros and ones (General promises none)
                            let r = &local.rot;
                            let about = |k: usize| {
                                r[(k, k)] == 1.0
                                    && (0..3)
                                        .all(|i| i == k || (r[(k, i)] == 0.0 && r[(i, k)] == 0.0))
                            };
                            let holds = match want {
                                RotShape::Identity => *r == Matrix3::identity(),
                                RotShape::AboutX => about(0),
                                RotShape::AboutY => about(1),
                                RotShape::AboutZ => about(2),
                                RotShape::General => true,
                            };
                            assert!(holds, "{want:?}: {j:?} on {x:?} at {q}");
                        }
                    }
                }
            }
        }
        assert_eq!(seen.len(), 5, "{seen:?}");
    }

    /// Every typed method equals the general (unaligned) kernel and the dense definition, for
    /// every signed coordinate axis and a general one, both joint types.
    #[test]
    fn typed_joint_methods_equal_the_unaligned_ones() {
        let x = SE3::from_rpy_xyz([0.3, -0.7, 1.1], [0.1, -0.2, 0.3]);
        let v = Motion::new(Vector3::new(0.3, -1.2, 0.7), Vector3::new(-0.4, 0.9, 1.6));
        let f = Force::new(Vector3::new(1.5, -0.2, 0.8), Vector3::new(0.6, 1.1, -2.3));
        let si = crate::spatial::Inertia::new(
            2.0,
            Vector3::new(0.1, -0.3, 0.2),
            Matrix3::new(0.5, 0.01, -0.02, 0.01, 0.4, 0.03, -0.02, 0.03, 0.3),
        );
        let ia = InertiaMatrix::from_inertia(&si.about_origin());
        let axes = test_axes();
        let close = |a: nalgebra::Vector6<f64>, b: nalgebra::Vector6<f64>| (a - b).amax() < 1e-14;
        for jt in [JointType::Revolute, JointType::Prismatic] {
            for (k, a) in axes.iter().enumerate() {
                let typed = Joint::new(jt, a);
                let gen = Joint::unaligned(jt, a);
                assert_eq!(typed.is_aligned(), k < 6, "{typed:?}");
                assert!(!gen.is_aligned());
                assert_eq!(typed.joint_type(), jt);
                assert_eq!(typed.axis(), *a);
                let s = jt.motion_subspace(a);
                for j in [typed, gen] {
                    for q in [-2.1, 0.0, 0.4, 3.0] {
                        let want = x * jt.transform(a, q);
                        assert!(j.compose_after(&x, q).approx_eq(&want, 1e-14), "{j:?} {q}");
                        assert!(j.transform(q).approx_eq(&jt.transform(a, q), 1e-14));
                        assert!(close(j.motion(q).to_vector(), (s * q).to_vector()));
                        assert!(close(
                            j.add_motion(&v, q).to_vector(),
                            (v + s * q).to_vector()
                        ));
                        let want = v.cross(&(s * q)).to_vector();
                        assert!(close(j.cross_motion(&v, q).to_vector(), want), "{j:?}");
                    }
                    assert!((j.project(&f) - s.dot(&f)).abs() < 1e-14);
                    let want = ia.to_matrix() * s.to_vector();
                    assert!(close(j.inertia_times(&ia).to_vector(), want), "{j:?}");
                    assert!((j.direction_in(&x.rot) - x.rot * a).amax() < 1e-15);
                    let want = x.act_motion(&s).to_vector();
                    assert!(close(j.subspace_in(&x).to_vector(), want));
                    assert!(close(j.motion_subspace().to_vector(), s.to_vector()));
                }
            }
        }
    }
}
