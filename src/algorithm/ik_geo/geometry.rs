//! The kinematic chain from the root to a frame as six lines in space (product of
//! exponentials): `world_from_frame(q) = E_1(q_1) ... E_6(q_6) M`, each `E_i` a rotation about
//! (or a translation along) joint `i`'s axis, the line through `p[i]` with direction `h[i]`,
//! both in the world frame with every chain joint at zero and every other joint at its locked or
//! resting value; `M` is the frame's placement there. Nothing here depends on a DH table, so the
//! same arm given as standard DH, modified DH or URDF yields the same lines.
//!
//! Also here: which axes meet and which are parallel, with tolerances relative to the arm's size
//! (the sum of the distances between successive axis points and the tool), so the unit of
//! length does not matter. The solvers live in [`super::families`].

use super::subproblems::rot;
use crate::algorithm::kinematics::{forward_kinematics_unchecked, frame_placement};
use crate::data::Data;
use crate::error::{Error, Result};
use crate::model::{JointType, Model};
use crate::spatial::SE3;
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// Angle (rad) below which two axes count as parallel; looser than rounding in URDF files
/// (`1.5708` for `pi / 2` is off by `4e-6`). The closed form then solves the idealised geometry
/// and Newton steps on the true chain remove the difference.
pub const ANGLE_TOL: f64 = 2e-5;
/// Distance, relative to [`Chain::scale`], below which two axes count as meeting.
pub const DIST_TOL: f64 = 2e-5;

/// Six joints of a serial chain as lines in the world frame at the reference configuration.
#[derive(Debug, Clone)]
pub struct Chain {
    /// (6) the model's joint index of each chain joint, root first.
    pub joints: [usize; 6],
    /// (6) revolute or prismatic.
    pub kinds: [JointType; 6],
    /// (6) unit axis directions, world frame.
    pub h: [Vector3<f64>; 6],
    /// (6) a point on each axis, world frame.
    pub p: [Vector3<f64>; 6],
    /// `world_from_frame` at the reference configuration.
    pub m: SE3,
    /// (dof) the reference configuration: chain joints 0, locked joints at their values, the
    /// other joints at `q_rest`.
    pub q_ref: Vec<f64>,
    /// The arm's size (m): sum of distances between successive axis points and the tool.
    pub scale: f64,
    /// The same chain as `A_1 Z(q_1) A_2 ... Z(q_6) A_7` (3 x 4 row-major `[R | t]` each), `Z`
    /// the motion about or along the z axis of a frame on each joint's line: what [`Chain::fk`]
    /// multiplies (about half the work of composing six Rodrigues rotations). Set by
    /// [`Chain::extract`] and [`Chain::reversed`]; [`Chain::refresh`] recomputes it after the
    /// lines are edited.
    local: [[[f64; 4]; 4]; 7],
}

/// `E(q) x`: joint motion about or along the line `(h, p)`.
#[inline]
pub fn joint_motion(kind: JointType, h: &Vector3<f64>, p: &Vector3<f64>, q: f64) -> SE3 {
    match kind {
        JointType::Revolute => {
            let r = rot(h, q);
            SE3 {
                rot: r,
                trans: p - r * p,
            }
        }
        JointType::Prismatic => SE3 {
            rot: Matrix3::identity(),
            trans: h * q,
        },
    }
}

impl Chain {
    /// The six-joint chain from the root to `frame`, with `locked` joints (model indices and
    /// values) and every joint off the chain held at `q_rest` (zeros when `None`).
    pub fn extract(
        model: &Model,
        data: &mut Data,
        frame: usize,
        locked: &[(usize, f64)],
        q_rest: Option<&[f64]>,
    ) -> Result<Chain> {
        let n = model.dof();
        let bad = |message: String| Error::InvalidParameter {
            what: "ik_all".into(),
            message,
        };
        if frame >= model.nframes() {
            return Err(bad(format!(
                "frame index {frame} >= {} frames",
                model.nframes()
            )));
        }
        let Some(last) = model.frames[frame].parent else {
            return Err(bad(format!(
                "frame '{}' is fixed to the world: no joint moves it",
                model.frames[frame].name
            )));
        };
        let mut q_ref = match q_rest {
            Some(q) => {
                model.check_q("q_rest", q)?;
                q.to_vec()
            }
            None => vec![0.0; n],
        };
        let support = model.support(last);
        for (j, v) in locked {
            if *j >= n {
                return Err(bad(format!("locked joint index {j} >= {n} joints")));
            }
            if !v.is_finite() {
                return Err(Error::NonFinite {
                    what: format!("locked value of joint '{}'", model.joint_names[*j]),
                    index: 0,
                    value: *v,
                });
            }
            q_ref[*j] = *v;
        }
        let free: Vec<usize> = support
            .iter()
            .copied()
            .filter(|j| !locked.iter().any(|(k, _)| k == j))
            .collect();
        let names = |v: &[usize]| {
            v.iter()
                .map(|j| format!("'{}'", model.joint_names[*j]))
                .collect::<Vec<_>>()
                .join(", ")
        };
        if free.len() > 6 {
            return Err(bad(format!(
                "the chain to frame '{}' has {} joints that are not locked ({}); lock {} of them with locked={{name: value}} so that 6 remain",
                model.frames[frame].name,
                free.len(),
                names(&free),
                free.len() - 6
            )));
        }
        if free.len() < 6 {
            return Err(bad(format!(
                "the chain to frame '{}' has {} free joints ({}); closed-form ik_all needs 6 (or the PPP and planar 2R models)",
                model.frames[frame].name,
                free.len(),
                names(&free)
            )));
        }
        for j in &free {
            q_ref[*j] = 0.0;
        }
        forward_kinematics_unchecked(model, data, &q_ref);
        let m = frame_placement(model, data, frame);
        let mut joints = [0usize; 6];
        let mut kinds = [JointType::Revolute; 6];
        let mut h = [Vector3::zeros(); 6];
        let mut p = [Vector3::zeros(); 6];
        for (k, j) in free.iter().enumerate() {
            let wj = &data.world_from_joint[*j];
            joints[k] = *j;
            kinds[k] = model.joint_types[*j];
            h[k] = (wj.rot * model.joint_axes[*j]).normalize();
            p[k] = wj.trans;
        }
        let mut c = Chain {
            joints,
            kinds,
            h,
            p,
            m,
            q_ref,
            scale: 0.0,
            local: [[[0.0; 4]; 4]; 7],
        };
        c.refresh();
        Ok(c)
    }

    /// Recompute `scale` and the local form [`Chain::fk`] uses from `h`, `p` and `m` (after
    /// editing them).
    pub fn refresh(&mut self) {
        self.scale = self.size();
        // T_i: z along h_i, origin p_i; A_1 = T_1, A_{i+1} = T_i^-1 T_{i+1}, A_7 = T_6^-1 M
        let frames: Vec<SE3> = (0..6)
            .map(|i| {
                let z = self.h[i];
                let x = super::families::perpendicular(&z);
                let y = z.cross(&x);
                SE3 {
                    rot: Matrix3::from_columns(&[x, y, z]),
                    trans: self.p[i],
                }
            })
            .collect();
        // 4 x 4 with the last row [0, 0, 0, 1]: a product row is then four 4-wide
        // multiply-adds, which the compiler vectorises
        let flat = |g: &SE3| {
            let mut a = [[0.0; 4]; 4];
            for (r, row) in a.iter_mut().take(3).enumerate() {
                for (k, v) in row.iter_mut().take(3).enumerate() {
                    *v = g.rot[(r, k)];
                }
                row[3] = g.trans[r];
            }
            a[3][3] = 1.0;
            a
        };
        self.local[0] = flat(&frames[0]);
        for i in 0..5 {
            self.local[i + 1] = flat(&(frames[i].inverse() * frames[i + 1]));
        }
        self.local[6] = flat(&(frames[5].inverse() * self.m));
    }

    fn size(&self) -> f64 {
        let mut s = self.p[0].norm();
        for i in 0..5 {
            s += (self.p[i + 1] - self.p[i]).norm();
        }
        s += (self.m.trans - self.p[5]).norm();
        s.max(1e-300)
    }

    /// The same chain read from the tool back to the base: `world_from_frame^-1 = E'_1(q_6) ...
    /// E'_6(q_1) M^-1` with each line carried into the frame by `M^-1` and its direction flipped
    /// (so that the angles keep their signs). Solution `q'` of the reversed chain is `q` reversed.
    pub fn reversed(&self) -> Chain {
        let minv = self.m.inverse();
        let mut c = self.clone();
        for i in 0..6 {
            let j = 5 - i;
            c.joints[i] = self.joints[j];
            c.kinds[i] = self.kinds[j];
            c.h[i] = -(minv.rot * self.h[j]);
            c.p[i] = minv.act_point(&self.p[j]);
        }
        c.m = minv;
        c.refresh();
        c
    }

    /// `world_from_frame(q)` of the chain (the product of the local form: per joint a rotation
    /// about z, two columns mixed, or a shift along it, then one fixed product). On x86-64 CPUs
    /// with AVX2 and FMA the products run 4 wide with fused multiply-adds (detected at run time).
    pub fn fk(&self, q: &[f64; 6]) -> SE3 {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
            {
                // SAFETY: the CPU has the features the function is compiled for (checked above)
                return unsafe { self.fk_avx2_fma(q) };
            }
        }
        self.fk_body(q)
    }

    /// [`Chain::fk`] without the AVX2 / FMA path (what CPUs without them run; tested against
    /// [`Chain::fk_product`] everywhere).
    pub fn fk_portable(&self, q: &[f64; 6]) -> SE3 {
        self.fk_body(q)
    }

    /// [`Chain::fk`] with AVX2 and FMA: `g` held as four column vectors (rows in lanes 0-2), so
    /// the rotation about z mixes two columns and the product with `A` is twelve fused
    /// multiply-adds of a column by a broadcast entry.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[allow(clippy::needless_range_loop)] // joints indexed in parallel arrays
    unsafe fn fk_avx2_fma(&self, q: &[f64; 6]) -> SE3 {
        use std::arch::x86_64::{
            _mm256_fmadd_pd, _mm256_fmsub_pd, _mm256_mul_pd, _mm256_set1_pd, _mm256_set_pd,
            _mm256_storeu_pd,
        };
        let l = &self.local[0];
        macro_rules! col {
            ($k:expr) => {
                _mm256_set_pd(0.0, l[2][$k], l[1][$k], l[0][$k])
            };
        }
        let (mut c0, mut c1, mut c2, mut c3) = (col!(0), col!(1), col!(2), col!(3));
        for i in 0..6 {
            match self.kinds[i] {
                JointType::Revolute => {
                    let (s, c) = super::subproblems::sin_cos(q[i]);
                    let (vs, vc) = (_mm256_set1_pd(s), _mm256_set1_pd(c));
                    let n0 = _mm256_fmadd_pd(vc, c0, _mm256_mul_pd(vs, c1));
                    let n1 = _mm256_fmsub_pd(vc, c1, _mm256_mul_pd(vs, c0));
                    c0 = n0;
                    c1 = n1;
                }
                JointType::Prismatic => {
                    c3 = _mm256_fmadd_pd(_mm256_set1_pd(q[i]), c2, c3);
                }
            }
            let a = &self.local[i + 1];
            macro_rules! b {
                ($j:expr, $k:expr) => {
                    _mm256_set1_pd(a[$j][$k])
                };
            }
            macro_rules! prod {
                ($k:expr, $last:expr) => {
                    _mm256_fmadd_pd(
                        c0,
                        b!(0, $k),
                        _mm256_fmadd_pd(c1, b!(1, $k), _mm256_fmadd_pd(c2, b!(2, $k), $last)),
                    )
                };
            }
            let n0 = prod!(0, _mm256_set1_pd(0.0));
            let n1 = prod!(1, _mm256_set1_pd(0.0));
            let n2 = prod!(2, _mm256_set1_pd(0.0));
            let n3 = prod!(3, c3);
            c0 = n0;
            c1 = n1;
            c2 = n2;
            c3 = n3;
        }
        let mut o = [[0.0; 4]; 4];
        // SAFETY: each o[k] holds four f64 (unaligned stores)
        unsafe {
            _mm256_storeu_pd(o[0].as_mut_ptr(), c0);
            _mm256_storeu_pd(o[1].as_mut_ptr(), c1);
            _mm256_storeu_pd(o[2].as_mut_ptr(), c2);
            _mm256_storeu_pd(o[3].as_mut_ptr(), c3);
        }
        SE3 {
            rot: Matrix3::new(
                o[0][0], o[1][0], o[2][0], o[0][1], o[1][1], o[2][1], o[0][2], o[1][2], o[2][2],
            ),
            trans: Vector3::new(o[3][0], o[3][1], o[3][2]),
        }
    }

    /// The portable product behind [`Chain::fk`].
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // joints indexed in parallel arrays
    fn fk_body(&self, q: &[f64; 6]) -> SE3 {
        let l = &self.local[0];
        let mut g = [l[0], l[1], l[2]];
        for i in 0..6 {
            match self.kinds[i] {
                JointType::Revolute => {
                    let (s, c) = super::subproblems::sin_cos(q[i]);
                    for row in g.iter_mut() {
                        let (a, b) = (row[0], row[1]);
                        row[0] = c * a + s * b;
                        row[1] = c * b - s * a;
                    }
                }
                JointType::Prismatic => {
                    for row in g.iter_mut() {
                        row[3] += q[i] * row[2];
                    }
                }
            }
            let a = &self.local[i + 1];
            for row in g.iter_mut() {
                let [x, y, z, w] = *row;
                for k in 0..3 {
                    row[k] = x * a[0][k] + y * a[1][k] + z * a[2][k];
                }
                row[3] = x * a[0][3] + y * a[1][3] + z * a[2][3] + w;
            }
        }
        SE3 {
            rot: Matrix3::new(
                g[0][0], g[0][1], g[0][2], g[1][0], g[1][1], g[1][2], g[2][0], g[2][1], g[2][2],
            ),
            trans: Vector3::new(g[0][3], g[1][3], g[2][3]),
        }
    }

    /// `world_from_frame(q)` as the product of the six joint motions (Rodrigues) and `M`: the
    /// reference [`Chain::fk`] is checked against.
    #[allow(clippy::needless_range_loop)] // joints indexed in parallel arrays
    pub fn fk_product(&self, q: &[f64; 6]) -> SE3 {
        let mut g = SE3::identity();
        for i in 0..6 {
            g = g * joint_motion(self.kinds[i], &self.h[i], &self.p[i], q[i]);
        }
        g * self.m
    }

    /// `world_from_frame(q)` and the world-frame Jacobian of the frame origin (rows [linear;
    /// angular], columns the chain joints).
    pub fn fk_jacobian(&self, q: &[f64; 6]) -> (SE3, Matrix6<f64>) {
        let mut g = SE3::identity();
        let mut axes = [(Vector3::zeros(), Vector3::zeros()); 6];
        for i in 0..6 {
            axes[i] = (g.rot * self.h[i], g.act_point(&self.p[i]));
            g = g * joint_motion(self.kinds[i], &self.h[i], &self.p[i], q[i]);
        }
        let t = g * self.m;
        let mut j = Matrix6::zeros();
        for (i, (w, p)) in axes.iter().enumerate() {
            let col = match self.kinds[i] {
                JointType::Revolute => {
                    let v = w.cross(&(t.trans - p));
                    Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
                }
                JointType::Prismatic => Vector6::new(w.x, w.y, w.z, 0.0, 0.0, 0.0),
            };
            j.set_column(i, &col);
        }
        (t, j)
    }

    /// Whether axes `i` and `j` are parallel.
    pub fn parallel(&self, i: usize, j: usize) -> bool {
        self.h[i].cross(&self.h[j]).norm() < ANGLE_TOL
    }

    /// The point where revolute axes `i` and `j` meet (midpoint of the closest points), if they
    /// are not parallel and pass within `DIST_TOL * scale` of each other.
    pub fn intersection(&self, i: usize, j: usize) -> Option<Vector3<f64>> {
        if self.kinds[i] != JointType::Revolute || self.kinds[j] != JointType::Revolute {
            return None;
        }
        closest_points(&self.p[i], &self.h[i], &self.p[j], &self.h[j])
            .filter(|(a, b)| (a - b).norm() < DIST_TOL * self.scale)
            .map(|(a, b)| 0.5 * (a + b))
    }

    /// The common point of revolute axes `i`, `j`, `k` (a spherical joint), if any.
    pub fn common_point(&self, i: usize, j: usize, k: usize) -> Option<Vector3<f64>> {
        let a = self.intersection(i, j)?;
        let b = self.intersection(j, k)?;
        ((a - b).norm() < DIST_TOL * self.scale).then(|| 0.5 * (a + b))
    }
}

/// Closest points of two non-parallel lines `(pa, ha)`, `(pb, hb)`.
pub fn closest_points(
    pa: &Vector3<f64>,
    ha: &Vector3<f64>,
    pb: &Vector3<f64>,
    hb: &Vector3<f64>,
) -> Option<(Vector3<f64>, Vector3<f64>)> {
    let n = ha.cross(hb);
    let n2 = n.norm_squared();
    if n2 < ANGLE_TOL * ANGLE_TOL {
        return None;
    }
    let d = pb - pa;
    let ta = d.cross(hb).dot(&n) / n2;
    let tb = d.cross(ha).dot(&n) / n2;
    Some((pa + ha * ta, pb + hb * tb))
}
