//! The lane kernels: RNEA and forward kinematics of `L` configurations at once, the same
//! arithmetic as `algorithm::rnea::rnea_passes` and `algorithm::kinematics` lane by lane.
//!
//! Each joint kind is a [`LaneJoint`] (`RX`/`RY`/`RZ` and `PX`/`PY`/`PZ` with the axis index a
//! compile-time constant, and the unaligned kinds with their axis); a kernel matches on the
//! model's [`Joint`] once per joint per lane group and runs the step monomorphised for that kind,
//! so the aligned kinds touch one entry where the unaligned ones multiply by the axis.

use super::lanes::{inertia_mul, ForceL, MotionL, PoseL, L, V, V3};
use crate::algorithm::actuator::actuator_torque;
use crate::model::{Joint, Model};
use crate::spatial::SE3;
use nalgebra::Vector3;

/// The per-worker workspace of the lane kernels: one entry per joint, reused for every group.
pub(crate) struct Work {
    /// `parent_from_joint` per joint.
    pub x: Vec<PoseL>,
    /// `world_from_joint` per joint (forward kinematics).
    pub world: Vec<PoseL>,
    pub v: Vec<MotionL>,
    pub a: Vec<MotionL>,
    pub f: Vec<ForceL>,
    /// The group's `q`, `qdot`, `qddot`, transposed: entry `i` holds joint `i` of every lane.
    pub q: Vec<V>,
    pub qd: Vec<V>,
    pub qdd: Vec<V>,
}

impl Work {
    /// A workspace for `model` (fallible: its size grows with the model).
    pub fn new(model: &Model) -> crate::Result<Work> {
        let n = model.dof();
        fn filled<T: Copy>(n: usize, x: T) -> crate::Result<Vec<T>> {
            let mut v = Vec::new();
            v.try_reserve_exact(n)
                .map_err(|_| crate::Error::Numerical {
                    what: "batch workspace".into(),
                    message: format!("memory ran out for {n} joints"),
                })?;
            v.resize(n, x);
            Ok(v)
        }
        let pose = PoseL::splat(&SE3::identity());
        Ok(Work {
            x: filled(n, pose)?,
            world: filled(n, pose)?,
            v: filled(n, MotionL::ZERO)?,
            a: filled(n, MotionL::ZERO)?,
            f: filled(n, ForceL::ZERO)?,
            q: filled(n, V::ZERO)?,
            qd: filled(n, V::ZERO)?,
            qdd: filled(n, V::ZERO)?,
        })
    }
}

const _: () = assert!(L % 4 == 0, "sin_cos_lanes takes four lanes at a time");

/// Every lane's `(sin, cos)` as the single-call kinematics passes take them now, aligned and
/// unaligned joints alike: `model::sin_cos4` (four lanes in one pass; `_std` is no longer used).
#[inline(always)]
fn sin_cos_lanes(q: V, _std: bool) -> (V, V) {
    let (mut s, mut c) = (V::ZERO, V::ZERO);
    for l0 in (0..L).step_by(4) {
        let mut x = [0.0; 4];
        x.copy_from_slice(&q.0[l0..l0 + 4]);
        let (sl, cl) = crate::model::sin_cos4(x);
        s.0[l0..l0 + 4].copy_from_slice(&sl);
        c.0[l0..l0 + 4].copy_from_slice(&cl);
    }
    (s, c)
}

/// One joint kind's operations on lanes (see `model::Joint` for the scalar ones).
trait LaneJoint {
    /// `placement * joint(q)`.
    fn compose(&self, p: &SE3, q: V) -> PoseL;
    /// `m + S x`.
    fn add_motion(&self, m: &mut MotionL, x: V);
    /// `v x (S x)`.
    fn cross_motion(&self, v: &MotionL, x: V) -> MotionL;
    /// `S^T f`.
    fn project(&self, f: &ForceL) -> V;
}

/// Revolute about `sign * e_K`.
struct RevK<const K: usize>(f64);
/// Prismatic along `sign * e_K`.
struct PriK<const K: usize>(f64);
/// Revolute about a unit axis.
struct RevGen(Vector3<f64>);
/// Prismatic along a unit axis.
struct PriGen(Vector3<f64>);

/// `a x (s e_K)`: `s (a_{K+2} e_{K+1} - a_{K+1} e_{K+2})`.
#[inline(always)]
fn cross_e<const K: usize>(a: &V3, s: V) -> V3 {
    let (i1, i2) = ((K + 1) % 3, (K + 2) % 3);
    let mut out = V3::ZERO;
    out.0[i1] = s * a.0[i2];
    out.0[i2] = -s * a.0[i1];
    out
}

impl<const K: usize> LaneJoint for RevK<K> {
    #[inline(always)]
    fn compose(&self, p: &SE3, q: V) -> PoseL {
        let (s, c) = sin_cos_lanes(q, false);
        let s = s * self.0;
        let (ia, ib) = ((K + 1) % 3, (K + 2) % 3);
        let mut x = PoseL::splat(p);
        let ca = x.col(ia);
        let cb = x.col(ib);
        x.set_col(ia, &ca.scale(c).add(&cb.scale(s)));
        x.set_col(ib, &cb.scale(c).sub(&ca.scale(s)));
        x
    }
    #[inline(always)]
    fn add_motion(&self, m: &mut MotionL, x: V) {
        m.ang.0[K] += x * self.0;
    }
    #[inline(always)]
    fn cross_motion(&self, v: &MotionL, x: V) -> MotionL {
        let s = x * self.0;
        MotionL {
            lin: cross_e::<K>(&v.lin, s),
            ang: cross_e::<K>(&v.ang, s),
        }
    }
    #[inline(always)]
    fn project(&self, f: &ForceL) -> V {
        f.ang.0[K] * self.0
    }
}

impl<const K: usize> LaneJoint for PriK<K> {
    #[inline(always)]
    fn compose(&self, p: &SE3, q: V) -> PoseL {
        let mut x = PoseL::splat(p);
        x.trans = x.trans.add(&x.col(K).scale(q * self.0));
        x
    }
    #[inline(always)]
    fn add_motion(&self, m: &mut MotionL, x: V) {
        m.lin.0[K] += x * self.0;
    }
    #[inline(always)]
    fn cross_motion(&self, v: &MotionL, x: V) -> MotionL {
        MotionL {
            lin: cross_e::<K>(&v.ang, x * self.0),
            ang: V3::ZERO,
        }
    }
    #[inline(always)]
    fn project(&self, f: &ForceL) -> V {
        f.lin.0[K] * self.0
    }
}

impl LaneJoint for RevGen {
    #[inline(always)]
    fn compose(&self, p: &SE3, q: V) -> PoseL {
        // R * Rodrigues(a, q), as `model::joint::axis_angle` (std's sin_cos)
        let (s, c) = sin_cos_lanes(q, true);
        let t = V::splat(1.0) - c;
        let (x, y, z) = (self.0.x, self.0.y, self.0.z);
        let m = [
            [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
            [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
            [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
        ];
        let r = &p.rot;
        let mut out = PoseL::splat(p);
        for (i, row) in out.rot.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                *e = m[0][j] * r[(i, 0)] + m[1][j] * r[(i, 1)] + m[2][j] * r[(i, 2)];
            }
        }
        out
    }
    #[inline(always)]
    fn add_motion(&self, m: &mut MotionL, x: V) {
        m.ang = m.ang.add(&V3::splat(&self.0).scale(x));
    }
    #[inline(always)]
    fn cross_motion(&self, v: &MotionL, x: V) -> MotionL {
        // v x S = [v_lin x a; v_ang x a] for S = [0; a]
        let a = V3::splat(&self.0);
        MotionL {
            lin: v.lin.cross(&a).scale(x),
            ang: v.ang.cross(&a).scale(x),
        }
    }
    #[inline(always)]
    fn project(&self, f: &ForceL) -> V {
        let a = &self.0;
        f.ang.0[0] * a.x + f.ang.0[1] * a.y + f.ang.0[2] * a.z
    }
}

impl LaneJoint for PriGen {
    #[inline(always)]
    fn compose(&self, p: &SE3, q: V) -> PoseL {
        let mut x = PoseL::splat(p);
        let d = V3::splat(&self.0).scale(q).mul_c(&p.rot);
        x.trans = x.trans.add(&d);
        x
    }
    #[inline(always)]
    fn add_motion(&self, m: &mut MotionL, x: V) {
        m.lin = m.lin.add(&V3::splat(&self.0).scale(x));
    }
    #[inline(always)]
    fn cross_motion(&self, v: &MotionL, x: V) -> MotionL {
        // v x S = [v_ang x a; 0] for S = [a; 0]
        MotionL {
            lin: v.ang.cross(&V3::splat(&self.0)).scale(x),
            ang: V3::ZERO,
        }
    }
    #[inline(always)]
    fn project(&self, f: &ForceL) -> V {
        let a = &self.0;
        f.lin.0[0] * a.x + f.lin.0[1] * a.y + f.lin.0[2] * a.z
    }
}

/// Run `$body` with `$j` bound to the lane kind of `joint`.
macro_rules! with_kind {
    ($joint:expr, $j:ident => $body:expr) => {
        match *$joint {
            Joint::RevoluteX(s) => {
                let $j = RevK::<0>(s);
                $body
            }
            Joint::RevoluteY(s) => {
                let $j = RevK::<1>(s);
                $body
            }
            Joint::RevoluteZ(s) => {
                let $j = RevK::<2>(s);
                $body
            }
            Joint::PrismaticX(s) => {
                let $j = PriK::<0>(s);
                $body
            }
            Joint::PrismaticY(s) => {
                let $j = PriK::<1>(s);
                $body
            }
            Joint::PrismaticZ(s) => {
                let $j = PriK::<2>(s);
                $body
            }
            Joint::RevoluteUnaligned(a) => {
                let $j = RevGen(a);
                $body
            }
            Joint::PrismaticUnaligned(a) => {
                let $j = PriGen(a);
                $body
            }
        }
    };
}

/// RNEA forward pass step for joint `i` of kind `j`.
#[inline(always)]
fn rnea_forward<J: LaneJoint>(j: &J, model: &Model, w: &mut Work, i: usize, a_base: &MotionL) {
    let x = j.compose(&model.joint_placements[i], w.q[i]);
    let (qd, qdd) = (w.qd[i], w.qdd[i]);
    let (mut vi, mut ai) = match model.parents[i] {
        Some(p) => (x.act_inv_motion(&w.v[p]), x.act_inv_motion(&w.a[p])),
        None => (MotionL::ZERO, x.act_inv_motion(a_base)),
    };
    j.add_motion(&mut vi, qd);
    j.add_motion(&mut ai, qdd);
    let ai = ai.add(&j.cross_motion(&vi, qd));
    let inertia = &model.inertias[i];
    let fi = inertia_mul(inertia, &ai).add(&vi.cross_force(&inertia_mul(inertia, &vi)));
    w.x[i] = x;
    w.v[i] = vi;
    w.a[i] = ai;
    w.f[i] = fi;
}

/// RNEA of the group in `w.q`, `w.qd`, `w.qdd` (no external forces); `tau` holds the `L`
/// output rows (`dof` each, lane `l` at `l * dof`), actuator torques included as `rnea` adds them.
#[inline(always)]
pub(crate) fn rnea_group(model: &Model, w: &mut Work, tau: &mut [f64]) {
    let n = model.dof();
    let g = &model.gravity;
    let a_base = MotionL {
        lin: V3([V::splat(-g.x), V::splat(-g.y), V::splat(-g.z)]),
        ang: V3::ZERO,
    };
    for i in 0..n {
        with_kind!(&model.joints[i], j => rnea_forward(&j, model, w, i, &a_base));
    }
    for i in (0..n).rev() {
        let t = with_kind!(&model.joints[i], j => j.project(&w.f[i]));
        for l in 0..L {
            tau[l * n + i] = t.0[l] + actuator_torque(model, i, w.qd[i].0[l], w.qdd[i].0[l]);
        }
        if let Some(p) = model.parents[i] {
            let fp = w.x[i].act_force(&w.f[i]);
            w.f[p] = w.f[p].add(&fp);
        }
    }
}

/// Forward kinematics of the joints in `chain` (root first, parents before children) for the
/// group in `w.q`: fills `w.world` for those joints.
#[inline(always)]
pub(crate) fn fk_group(model: &Model, w: &mut Work, chain: &[usize]) {
    for &i in chain {
        let x = with_kind!(&model.joints[i], j => j.compose(&model.joint_placements[i], w.q[i]));
        w.world[i] = match model.parents[i] {
            Some(p) => w.world[p].mul(&x),
            None => x,
        };
    }
}

/// `#[target_feature]` copies of the kernels (AVX2 + FMA: four lanes per instruction).
#[cfg(target_arch = "x86_64")]
pub(crate) mod avx2 {
    use super::*;

    /// [`super::rnea_group`] compiled for AVX2.
    ///
    /// # Safety
    /// The CPU must have AVX2 and FMA (`is_x86_feature_detected!`).
    #[target_feature(enable = "avx2,fma")]
    pub unsafe fn rnea_group(model: &Model, w: &mut Work, tau: &mut [f64]) {
        super::rnea_group(model, w, tau)
    }

    /// [`super::fk_group`] compiled for AVX2.
    ///
    /// # Safety
    /// The CPU must have AVX2 and FMA (`is_x86_feature_detected!`).
    #[target_feature(enable = "avx2,fma")]
    pub unsafe fn fk_group(model: &Model, w: &mut Work, chain: &[usize]) {
        super::fk_group(model, w, chain)
    }
}
