//! Recursive Newton-Euler algorithm (RNEA): inverse dynamics
//! `tau = D(q) qddot + C(q, qdot) qdot + g(q) + tau_act(qdot, qddot) - sum_i J_i^T f_ext_i`, and
//! its special cases [`nonlinear_effects`] (`C qdot + g + F(qdot)`, friction included) and
//! [`gravity_torques`] (`g`). `tau_act = armature qddot + F(qdot)` are the actuator terms of
//! [`super::actuator`] (zero unless the model has them); `D(q)` here is the rigid-body one.
//!
//! Featherstone's two passes in local joint frames (as Pinocchio): a forward pass over joints
//! `0..n` propagates body velocities `v_i` and accelerations `a_i` (gravity enters as the base
//! accelerating at `-g`) and forms each body's net force `f_i = I_i a_i + v_i x* I_i v_i - f_ext_i`;
//! a backward pass `n..0` projects `tau_i = S_i^T f_i` and adds `f_i` to its parent.
//! What does not live here: the mass matrix (`crba`), forward dynamics (`aba`), the Coriolis
//! matrix and energies (`lagrange`).

use super::actuator::actuator_torque;
use super::kinematics::local_kinematics_unchecked;
use crate::data::Data;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::spatial::{Force, Motion};
use nalgebra::{DVector, Vector3};

/// RNEA inverse dynamics `tau = D(q) qddot + C(q, qdot) qdot + g(q) + tau_act` (n each;
/// `tau_act` the actuator terms, see [`super::actuator`]); the result is
/// `data.tau`. Also fills `data.v`, `data.a` (gravity included) and `data.f` (joint frames).
/// Checks that `q`, `v`, `a` have `dof` finite entries.
///
/// # Errors
/// [`Error::SizeMismatch`] when `q`, `v` or `a` is not of length `dof`, [`Error::NonFinite`] for a
/// NaN or infinite entry.
///
/// # Example
/// ```
/// // Link 1 is a uniform 1 kg, 1 m rod and link 2 is massless; gravity acts along -y.
/// let model = denavit::models::planar_2r(1.0, 1.0, 1.0, 0.0).unwrap();
/// let mut data = denavit::Data::new(&model);
/// let tau = denavit::algorithm::rnea(&model, &mut data, &[0.0, 0.0], &[0.0; 2], &[0.0; 2]).unwrap();
/// // Holding a horizontal uniform rod (m = 1, l = 1) costs m g l / 2 at the shoulder.
/// assert!((tau[0] - 9.81 * 0.5).abs() < 1e-12);
/// ```
pub fn rnea<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<&'a DVector<f64>> {
    check_qva(model, q, v, a)?;
    rnea_unchecked(model, data, q, Some(v), Some(a), None);
    Ok(&data.tau)
}

/// RNEA with external wrenches: `f_ext[i]` acts on joint `i`'s body, given in joint `i`'s frame
/// (`[force; moment about the joint origin]`, as Pinocchio's `fext`). Returns `data.tau` (n):
/// `D qddot + C qdot + g - sum_i J_i^T f_ext_i`.
///
/// # Errors
/// [`Error::SizeMismatch`] when `q`, `v` or `a` is not of length `dof`, [`Error::NonFinite`] for a
/// NaN or infinite entry; [`Error::SizeMismatch`] when `f_ext` does not have one wrench per joint.
pub fn rnea_with_external<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    f_ext: &[Force],
) -> Result<&'a DVector<f64>> {
    check_qva(model, q, v, a)?;
    check_external(model, f_ext)?;
    rnea_unchecked(model, data, q, Some(v), Some(a), Some(f_ext));
    Ok(&data.tau)
}

/// Nonlinear effects `h(q, qdot) = C(q, qdot) qdot + g(q) + F(qdot)` (n; `F` the joint
/// friction, zero unless the model has it) by the RNEA with `qddot = 0`;
/// the result is `data.tau`.
///
/// # Errors
/// [`Error::SizeMismatch`] / [`Error::NonFinite`] for a bad `q` or `v`.
pub fn nonlinear_effects<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<&'a DVector<f64>> {
    model.check_q("q", q)?;
    model.check_q("v", v)?;
    rnea_unchecked(model, data, q, Some(v), None, None);
    Ok(&data.tau)
}

/// Generalised gravity `g(q) = dV/dq` (n) by the RNEA with `qdot = qddot = 0`; the result is
/// `data.tau`.
///
/// # Errors
/// [`Error::SizeMismatch`] / [`Error::NonFinite`] for a bad `q`.
///
/// # Example
/// ```
/// let model = denavit::models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
/// let mut data = denavit::Data::new(&model);
/// let g = denavit::algorithm::gravity_torques(&model, &mut data, &[0.0, 0.0]).unwrap().clone();
/// let b = denavit::algorithm::rnea(&model, &mut data, &[0.0, 0.0], &[0.0, 0.0], &[0.0, 0.0]).unwrap();
/// assert_eq!(g.as_slice(), b.as_slice()); // g(q) = rnea(q, 0, 0)
/// ```
pub fn gravity_torques<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a DVector<f64>> {
    model.check_q("q", q)?;
    rnea_unchecked(model, data, q, None, None, None);
    Ok(&data.tau)
}

/// The RNEA without input checks; `None` for `v` or `a` means zero, `f_ext` (n wrenches, joint
/// frames) is optional. Writes `data.tau`, `data.v`, `data.a`, `data.f` and the joint transforms
/// `data.parent_from_joint`; the world poses `data.world_from_joint` are not computed (the passes
/// run in local joint frames; call [`super::forward_kinematics`] for the poses).
pub fn rnea_unchecked(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: Option<&[f64]>,
    a: Option<&[f64]>,
    f_ext: Option<&[Force]>,
) {
    #[cfg(target_arch = "x86_64")]
    if avx::available() {
        // SAFETY: the CPU has AVX2 (checked just above).
        return unsafe { avx::rnea(model, data, q, v, a, f_ext) };
    }
    rnea_body(model, data, q, v, a, f_ext);
}

/// The portable RNEA (local kinematics, then [`rnea_passes`]); the reference the AVX2 passes
/// are tested against (`tests/joints.rs`). Same contract as [`rnea_unchecked`].
#[doc(hidden)]
pub fn rnea_portable_unchecked(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: Option<&[f64]>,
    a: Option<&[f64]>,
    f_ext: Option<&[Force]>,
) {
    rnea_body(model, data, q, v, a, f_ext);
}

#[inline(always)]
fn rnea_body(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: Option<&[f64]>,
    a: Option<&[f64]>,
    f_ext: Option<&[Force]>,
) {
    local_kinematics_unchecked(model, data, q);
    rnea_passes(model, data, v, a, f_ext);
}

/// The RNEA's two passes with the kinematics already at `q` (`data.parent_from_joint`).
#[inline(always)]
pub(crate) fn rnea_passes(
    model: &Model,
    data: &mut Data,
    v: Option<&[f64]>,
    a: Option<&[f64]>,
    f_ext: Option<&[Force]>,
) {
    let n = model.dof();
    // The base accelerates upwards at -g: every body then feels gravity through its inertia.
    let a_base = Motion::new(-model.gravity, Vector3::zeros());
    // Forward pass: velocities, accelerations, net body forces.
    for i in 0..n {
        let joint = &model.joints[i];
        let parent_from_joint = &data.parent_from_joint[i];
        let qd = v.map_or(0.0, |v| v[i]);
        let qdd = a.map_or(0.0, |a| a[i]);
        // X v_parent and X a_parent; a root moves with the base (v = 0, a = -g): no products
        // by the zeros
        let (v_parent, a_parent) = match model.parents[i] {
            Some(p) => (
                parent_from_joint.act_inv_motion(&data.v[p]),
                parent_from_joint.act_inv_motion(&data.a[p]),
            ),
            None => (
                Motion::zero(),
                Motion::new(
                    parent_from_joint.rot.tr_mul(&a_base.linear),
                    Vector3::zeros(),
                ),
            ),
        };
        // v_i = X v_parent + S qd,  a_i = X a_parent + S qdd + v_i x (S qd)
        let vi = joint.add_motion(&v_parent, qd);
        let ai = joint.add_motion(&a_parent, qdd) + joint.cross_motion(&vi, qd);
        let inertia = &model.inertias[i];
        let mut fi = inertia.mul_motion(&ai) + vi.cross_force(&inertia.mul_motion(&vi));
        if let Some(fe) = f_ext {
            fi -= fe[i];
        }
        data.v[i] = vi;
        data.a[i] = ai;
        data.f[i] = fi;
    }
    // Backward pass: project on the joint axes (plus the joint's actuator torque), pass the
    // force to the parent.
    for i in (0..n).rev() {
        let (qd, qdd) = (v.map_or(0.0, |v| v[i]), a.map_or(0.0, |a| a[i]));
        data.tau[i] = model.joints[i].project(&data.f[i]) + actuator_torque(model, i, qd, qdd);
        if let Some(p) = model.parents[i] {
            let f_parent = data.parent_from_joint[i].act_force(&data.f[i]);
            data.f[p] += f_parent;
        }
    }
}

/// Moved to [`batch`](super::batch), declared once with the Python binding (see
/// [`super::batch::rnea_batch`]).
pub use super::batch::rnea_batch;

pub(crate) fn check_qva(model: &Model, q: &[f64], v: &[f64], a: &[f64]) -> Result<()> {
    model.check_q("q", q)?;
    model.check_q("v", v)?;
    model.check_q("a", a)
}

pub(crate) fn check_external(model: &Model, f_ext: &[Force]) -> Result<()> {
    if f_ext.len() != model.dof() {
        return Err(Error::SizeMismatch {
            what: "f_ext (one wrench per joint)".into(),
            expected: model.dof(),
            got: f_ext.len(),
        });
    }
    for (i, f) in f_ext.iter().enumerate() {
        let f = f.to_vector();
        if let Some(k) = f.iter().position(|x| !x.is_finite()) {
            return Err(Error::NonFinite {
                what: format!("f_ext[{i}]"),
                index: k,
                value: f[k],
            });
        }
    }
    Ok(())
}

/// The RNEA's two passes in AVX2 registers: each 3-vector one `__m256d` `[x, y, z, 0]`
/// (the fourth lane stays zero: loads are masked, and every shuffle keeps lane 3 in lane 3),
/// cross products as `(a * b.yzx - a.yzx * b).yzx` (three permutes), rotations by columns
/// (`R u`) or by rows (`R^T u`, the rows from one 3x3 transpose per joint), a chain's parent
/// velocity, acceleration and child force carried in registers from the previous joint (no
/// store-to-load round trip on the dependency chain; branches go through `Data`). Every
/// product and sum is the one [`rnea_passes`] forms, in the same order and without FMA, so the
/// result is the portable kernel's bit for bit (and the SIMD batches' lanes still equal single
/// calls): `tests/rnea_kernels.rs`.
#[cfg(target_arch = "x86_64")]
mod avx {
    use super::actuator_torque;
    use crate::algorithm::kinematics::local_kinematics_unchecked;
    use crate::data::Data;
    use crate::model::{Joint, JointType, Model};
    use crate::spatial::{Force, Inertia, SE3};
    use std::arch::x86_64::*;

    type V = __m256d;

    /// Whether the CPU runs AVX2 (cached by the standard library).
    #[inline(always)]
    pub(super) fn available() -> bool {
        crate::algorithm::kinematics::has_avx2()
    }

    /// `[p[0], p[1], p[2], 0]`, reading nothing past `p[2]`.
    #[inline(always)]
    unsafe fn ld3(p: *const f64) -> V {
        _mm256_maskload_pd(p, _mm256_setr_epi64x(-1, -1, -1, 0))
    }

    /// Writes lanes 0..3 to `p[0..3]`.
    #[inline(always)]
    unsafe fn st3(p: *mut f64, v: V) {
        _mm_storeu_pd(p, _mm256_castpd256_pd128(v));
        _mm_store_sd(p.add(2), _mm256_extractf128_pd(v, 1));
    }

    #[inline(always)]
    unsafe fn yzx(v: V) -> V {
        _mm256_permute4x64_pd(v, 0b11_00_10_01)
    }

    /// `a x b`.
    #[inline(always)]
    unsafe fn cross(a: V, b: V) -> V {
        yzx(_mm256_sub_pd(
            _mm256_mul_pd(a, yzx(b)),
            _mm256_mul_pd(yzx(a), b),
        ))
    }

    /// `c0 u_x + c1 u_y + c2 u_z` (`R u` for the columns of `R`, `R^T u` for its rows).
    #[inline(always)]
    unsafe fn comb(c: &[V; 3], u: V) -> V {
        let x = _mm256_permute4x64_pd(u, 0b00_00_00_00);
        let y = _mm256_permute4x64_pd(u, 0b01_01_01_01);
        let z = _mm256_permute4x64_pd(u, 0b10_10_10_10);
        let xy = _mm256_add_pd(_mm256_mul_pd(c[0], x), _mm256_mul_pd(c[1], y));
        _mm256_add_pd(xy, _mm256_mul_pd(c[2], z))
    }

    /// The columns of a column-major 3x3.
    #[inline(always)]
    unsafe fn cols(p: *const f64) -> [V; 3] {
        [ld3(p), ld3(p.add(3)), ld3(p.add(6))]
    }

    /// The rows of the matrix whose columns are `c` (lane 3 zero).
    #[inline(always)]
    unsafe fn transpose(c: &[V; 3]) -> [V; 3] {
        let z = _mm256_setzero_pd();
        let t0 = _mm256_unpacklo_pd(c[0], c[1]); // c0x c1x c0z c1z
        let t1 = _mm256_unpackhi_pd(c[0], c[1]); // c0y c1y 0 0
        let t2 = _mm256_unpacklo_pd(c[2], z); // c2x 0 c2z 0
        let t3 = _mm256_unpackhi_pd(c[2], z); // c2y 0 0 0
        [
            _mm256_permute2f128_pd(t0, t2, 0x20),
            _mm256_permute2f128_pd(t1, t3, 0x20),
            _mm256_permute2f128_pd(t0, t2, 0x31),
        ]
    }

    /// `I v = [m (v - c x w); Ic w + c x h_lin]` for a body inertia (mass, com, Ic columns).
    #[inline(always)]
    unsafe fn inertia_mul(m: V, c: V, ic: &[V; 3], vl: V, va: V) -> (V, V) {
        let lin = _mm256_mul_pd(m, _mm256_sub_pd(vl, cross(c, va)));
        (lin, _mm256_add_pd(comb(ic, va), cross(c, lin)))
    }

    /// The joint's axis `[x, y, z, 0]` and whether it turns.
    #[inline(always)]
    unsafe fn axis(j: &Joint) -> (V, bool) {
        let z = 0.0;
        match *j {
            Joint::RevoluteX(s) => (_mm256_setr_pd(s, z, z, z), true),
            Joint::RevoluteY(s) => (_mm256_setr_pd(z, s, z, z), true),
            Joint::RevoluteZ(s) => (_mm256_setr_pd(z, z, s, z), true),
            Joint::PrismaticX(s) => (_mm256_setr_pd(s, z, z, z), false),
            Joint::PrismaticY(s) => (_mm256_setr_pd(z, s, z, z), false),
            Joint::PrismaticZ(s) => (_mm256_setr_pd(z, z, s, z), false),
            Joint::RevoluteUnaligned(a) => (_mm256_setr_pd(a.x, a.y, a.z, z), true),
            Joint::PrismaticUnaligned(a) => (_mm256_setr_pd(a.x, a.y, a.z, z), false),
        }
    }

    #[inline(always)]
    unsafe fn se3(x: &SE3) -> ([V; 3], V) {
        (cols(x.rot.as_ptr()), ld3(x.trans.as_ptr()))
    }

    #[inline(always)]
    unsafe fn body(i: &Inertia) -> (V, V, [V; 3]) {
        (
            _mm256_set1_pd(i.mass),
            ld3(i.com.as_ptr()),
            cols(i.inertia_com.as_ptr()),
        )
    }

    /// [`super::rnea_unchecked`] on AVX2.
    #[target_feature(enable = "avx2")]
    pub(super) unsafe fn rnea(
        model: &Model,
        data: &mut Data,
        q: &[f64],
        v: Option<&[f64]>,
        a: Option<&[f64]>,
        f_ext: Option<&[Force]>,
    ) {
        local_kinematics_unchecked(model, data, q);
        let n = model.dof();
        let parents = &model.parents[..n];
        let joints = &model.joints[..n];
        let inertias = &model.inertias[..n];
        let x = &data.parent_from_joint[..n];
        // `x[i]`, or 0 for `None` (a closure, `map_or`, would not be inlined here)
        #[inline(always)]
        fn at(x: Option<&[f64]>, i: usize) -> f64 {
            match x {
                Some(x) => x[i],
                None => 0.0,
            }
        }
        let (dv, da, df) = (&mut data.v[..n], &mut data.a[..n], &mut data.f[..n]);
        let zero = _mm256_setzero_pd();
        let g = ld3(model.gravity.as_ptr());
        let a_base = _mm256_sub_pd(zero, g);
        // the previous joint's velocity and acceleration, in registers
        let (mut pvl, mut pva, mut pal, mut paa) = (zero, zero, zero, zero);
        for i in 0..n {
            let qd = _mm256_set1_pd(at(v, i));
            let qdd = _mm256_set1_pd(at(a, i));
            let (vl, va, al, aa) = match parents[i] {
                Some(p) if p + 1 == i => (pvl, pva, pal, paa),
                Some(p) => (
                    ld3(dv[p].linear.as_ptr()),
                    ld3(dv[p].angular.as_ptr()),
                    ld3(da[p].linear.as_ptr()),
                    ld3(da[p].angular.as_ptr()),
                ),
                None => (zero, zero, a_base, zero),
            };
            // X v_parent, X a_parent: R^T (lin - t x ang), R^T ang
            let (c, t) = se3(&x[i]);
            let r = transpose(&c);
            let mut vl = comb(&r, _mm256_sub_pd(vl, cross(t, va)));
            let mut va = comb(&r, va);
            let mut al = comb(&r, _mm256_sub_pd(al, cross(t, aa)));
            let mut aa = comb(&r, aa);
            // + S qd, + S qdd + v x S qd (v x S = v_parent x S)
            let (s, revolute) = axis(&joints[i]);
            let sqd = _mm256_mul_pd(s, qd);
            let sqdd = _mm256_mul_pd(s, qdd);
            // v_i x (S qd), v_i = X v_parent + S qd: as `Joint::cross_motion`, `u x (s qd)`
            // for a coordinate axis and `(u x s) qd` for a general one
            let aligned = joints[i].is_aligned();
            #[inline(always)]
            unsafe fn times_s(aligned: bool, u: V, s: V, sqd: V, qd: V) -> V {
                if aligned {
                    cross(u, sqd)
                } else {
                    _mm256_mul_pd(cross(u, s), qd)
                }
            }
            if revolute {
                va = _mm256_add_pd(va, sqd);
                al = _mm256_add_pd(al, times_s(aligned, vl, s, sqd, qd));
                aa = _mm256_add_pd(_mm256_add_pd(aa, sqdd), times_s(aligned, va, s, sqd, qd));
            } else {
                vl = _mm256_add_pd(vl, sqd);
                al = _mm256_add_pd(_mm256_add_pd(al, sqdd), times_s(aligned, va, s, sqd, qd));
            }
            // f = I a + v x* (I v)
            let (m, com, ic) = body(&inertias[i]);
            let (hl, ha) = inertia_mul(m, com, &ic, vl, va);
            let (fl, fa) = inertia_mul(m, com, &ic, al, aa);
            let mut fl = _mm256_add_pd(fl, cross(va, hl));
            let mut fa = _mm256_add_pd(fa, _mm256_add_pd(cross(va, ha), cross(vl, hl)));
            if let Some(fe) = f_ext {
                fl = _mm256_sub_pd(fl, ld3(fe[i].linear.as_ptr()));
                fa = _mm256_sub_pd(fa, ld3(fe[i].angular.as_ptr()));
            }
            st3(dv[i].linear.as_mut_ptr(), vl);
            st3(dv[i].angular.as_mut_ptr(), va);
            st3(da[i].linear.as_mut_ptr(), al);
            st3(da[i].angular.as_mut_ptr(), aa);
            st3(df[i].linear.as_mut_ptr(), fl);
            st3(df[i].angular.as_mut_ptr(), fa);
            (pvl, pva, pal, paa) = (vl, va, al, aa);
        }
        // Backward pass: a chain's child force is carried in registers, a branch's goes
        // through `data.f[parent]`.
        let (mut cl, mut ca) = (zero, zero);
        for i in (0..n).rev() {
            let mut fl = ld3(df[i].linear.as_ptr());
            let mut fa = ld3(df[i].angular.as_ptr());
            if i + 1 < n && parents[i + 1] == Some(i) {
                fl = _mm256_add_pd(fl, cl);
                fa = _mm256_add_pd(fa, ca);
                st3(df[i].linear.as_mut_ptr(), fl);
                st3(df[i].angular.as_mut_ptr(), fa);
            }
            let (qd, qdd) = (at(v, i), at(a, i));
            let tau = match joints[i].joint_type() {
                JointType::Revolute => project(&joints[i], fa),
                JointType::Prismatic => project(&joints[i], fl),
            };
            data.tau[i] = tau + actuator_torque(model, i, qd, qdd);
            if let Some(p) = parents[i] {
                // X^* f: R f_lin, R n + t x (R f_lin)
                let (c, t) = se3(&x[i]);
                let pl = comb(&c, fl);
                let pa = _mm256_add_pd(comb(&c, fa), cross(t, pl));
                if p + 1 == i {
                    (cl, ca) = (pl, pa);
                } else {
                    let ql = _mm256_add_pd(ld3(df[p].linear.as_ptr()), pl);
                    let qa = _mm256_add_pd(ld3(df[p].angular.as_ptr()), pa);
                    st3(df[p].linear.as_mut_ptr(), ql);
                    st3(df[p].angular.as_mut_ptr(), qa);
                }
            }
        }
    }

    /// `S^T f` from the part of the force the joint sees (`n` for a revolute, `f` for a
    /// prismatic joint): one lane for an aligned joint.
    #[inline(always)]
    unsafe fn project(j: &Joint, f: V) -> f64 {
        let lo = _mm256_castpd256_pd128(f);
        match *j {
            Joint::RevoluteX(s) | Joint::PrismaticX(s) => s * _mm_cvtsd_f64(lo),
            Joint::RevoluteY(s) | Joint::PrismaticY(s) => {
                s * _mm_cvtsd_f64(_mm_unpackhi_pd(lo, lo))
            }
            Joint::RevoluteZ(s) | Joint::PrismaticZ(s) => {
                s * _mm_cvtsd_f64(_mm256_extractf128_pd(f, 1))
            }
            Joint::RevoluteUnaligned(a) | Joint::PrismaticUnaligned(a) => {
                let mut w = [0.0; 4];
                _mm256_storeu_pd(w.as_mut_ptr(), f);
                a.x * w[0] + a.y * w[1] + a.z * w[2]
            }
        }
    }
}
