//! Forward kinematics: `world_from_joint_i = world_from_parent * placement_i * joint_i(q_i)`.
//!
//! One forward pass over joints `0..n` (parents come first), then frames
//! `world_from_frame = world_from_joint * joint_from_frame`.

use crate::data::Data;
use crate::error::Result;
use crate::model::Model;
use crate::spatial::mat3_vec;
use crate::spatial::{RotShape, SE3};

/// Whether this CPU runs AVX2 (checked once by the standard library, then a cached flag): the
/// kernels that pay for it run a copy compiled for AVX2 (VEX three-operand instructions, 256-bit
/// vectors), bit for bit the same arithmetic (no FMA contraction: Rust never fuses `a * b + c`).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn has_avx2() -> bool {
    std::is_x86_feature_detected!("avx2")
}

/// `$name(args)` dispatching to `$body` compiled for AVX2 when the CPU has it
/// ([`has_avx2`]), else to `$body` for the baseline target. `$body` must be `#[inline(always)]`
/// so that each copy is compiled for its target.
macro_rules! avx2_dispatch {
    ($body:ident, $avx:ident, ($($arg:ident: $ty:ty),*) $(-> $ret:ty)?) => {
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2")]
        unsafe fn $avx($($arg: $ty),*) $(-> $ret)? {
            $body($($arg),*)
        }
        #[cfg(target_arch = "x86_64")]
        if $crate::algorithm::kinematics::has_avx2() {
            // SAFETY: the CPU supports AVX2 (checked at run time just above).
            return unsafe { $avx($($arg),*) };
        }
        return $body($($arg),*);
    };
}
pub(crate) use avx2_dispatch;

/// Forward kinematics of every joint: fills `data.parent_from_joint` and `data.world_from_joint`
/// (n each). Checks `q` (dof, finite) and that no pose overflowed ([`crate::Error::Numerical`]).
///
/// # Errors
/// [`Error::SizeMismatch`](crate::Error::SizeMismatch) when `q` is not of length `dof`, [`Error::NonFinite`](crate::Error::NonFinite) for a NaN or infinite entry;
/// [`Error::Numerical`](crate::Error::Numerical) when a pose overflows (finite but huge `q`).
///
/// # Example
/// ```
/// let model = denavit::models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
/// let mut data = denavit::Data::new(&model);
/// denavit::algorithm::forward_kinematics(&model, &mut data, &[0.0, 0.0]).unwrap();
/// denavit::algorithm::update_frames(&model, &mut data);
/// let tip = data.world_from_frame[model.end_effector()];
/// assert!((tip.trans.x - 2.0).abs() < 1e-12);
/// ```
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) -> Result<()> {
    model.check_q("q", q)?;
    forward_kinematics_unchecked(model, data, q);
    // Finite q can still overflow (two prismatic coordinates of 1e308); say so, never return inf.
    let overflowed = data
        .world_from_joint
        .iter()
        .any(|t| t.trans.iter().chain(t.rot.iter()).any(|x| !x.is_finite()));
    if overflowed {
        return Err(crate::Error::Numerical {
            what: "forward kinematics".into(),
            message: "a joint pose overflowed (q is too large for this chain)".into(),
        });
    }
    Ok(())
}

/// [`forward_kinematics`] without the checks on `q` (its length must be `dof`).
#[inline]
pub fn forward_kinematics_unchecked(model: &Model, data: &mut Data, q: &[f64]) {
    avx2_dispatch!(
        forward_kinematics_inline,
        fk_avx2,
        (model: &Model, data: &mut Data, q: &[f64])
    );
}

/// [`forward_kinematics_unchecked`] inlined into the caller (a kernel compiled for its own
/// target, as CRBA's AVX2 copy).
#[inline(always)]
pub(crate) fn forward_kinematics_inline(model: &Model, data: &mut Data, q: &[f64]) {
    let n = model.dof();
    let mut pass = Pass::new(model, data, n);
    let q = &q[..n];
    for i0 in (0..n).step_by(4) {
        let m = (n - i0).min(4);
        let (s, c) = sin_cos_of(|l| q[i0 + l], m);
        for l in 0..m {
            pass.joint(i0 + l, q[i0 + l], s[l], c[l]);
        }
    }
}

/// The model's joint arrays and `data`'s pose arrays, all cut to the `n` joints, so that one
/// bounds check per joint covers them all.
struct Pass<'a> {
    joints: &'a [crate::model::Joint],
    placements: &'a [SE3],
    local_rot: &'a [RotShape],
    parents: &'a [Option<usize>],
    parent_from_joint: &'a mut [SE3],
    world_from_joint: &'a mut [SE3],
}

impl<'a> Pass<'a> {
    #[inline(always)]
    fn new(model: &'a Model, data: &'a mut Data, n: usize) -> Self {
        Pass {
            joints: &model.joints[..n],
            placements: &model.joint_placements[..n],
            local_rot: &model.shapes.local_rot[..n],
            parents: &model.parents[..n],
            parent_from_joint: &mut data.parent_from_joint[..n],
            world_from_joint: &mut data.world_from_joint[..n],
        }
    }

    /// Joint `i`'s `parent_from_joint = placement * joint(q)` and `world_from_joint =
    /// world_from_parent * parent_from_joint`, with `(s, c) = (sin q, cos q)`. The local
    /// rotation's zeros and ones are known when the model is made (`Model::shapes`): on an
    /// identity placement (most URDF joints, a DH joint with `alpha = 0`) a revolute joint's is
    /// a rotation about its axis, so the world rotation is the parent's with two columns mixed
    /// (12 multiplications instead of 27), a prismatic joint's is the identity (a copy). Equal
    /// to the dense product to the sign of a zero.
    #[inline(always)]
    fn joint(&mut self, i: usize, q: f64, s: f64, c: f64) {
        let lmi = self.joints[i].compose_after_sc(&self.placements[i], q, s, c);
        self.parent_from_joint[i] = lmi;
        self.world_from_joint[i] = match self.parents[i] {
            Some(p) => {
                let w = &self.world_from_joint[p];
                SE3 {
                    rot: self.local_rot[i].left_mul(&w.rot, &lmi.rot),
                    trans: mat3_vec(&w.rot, &lmi.trans) + w.trans,
                }
            }
            None => lmi,
        };
    }
}

/// `(sin, cos)` of `m <= 4` joint values `value(0..m)` in one 4-wide pass
/// ([`sin_cos4`](crate::model::sin_cos4); the unused lanes hold 0).
#[inline(always)]
fn sin_cos_of(value: impl Fn(usize) -> f64, m: usize) -> ([f64; 4], [f64; 4]) {
    let mut x = [0.0; 4];
    for (l, xl) in x.iter_mut().enumerate().take(m) {
        *xl = value(l);
    }
    crate::model::sin_cos4(x)
}

/// The joint transforms only: `data.parent_from_joint[i] = placement_i * joint_i(q_i)` for every
/// joint, without the world poses (`data.world_from_joint` is left as it was). The RNEA and the
/// ABA work in local joint frames and need nothing else (as Pinocchio's `rnea` and `aba`, which
/// fill `liMi` but not `oMi`): the six world products of a UR5 are 36 multiplications each.
/// No checks (`q` has `dof` values).
#[inline(always)]
pub fn local_kinematics_unchecked(model: &Model, data: &mut Data, q: &[f64]) {
    let n = model.dof();
    let (joints, placements) = (&model.joints[..n], &model.joint_placements[..n]);
    let (q, out) = (&q[..n], &mut data.parent_from_joint[..n]);
    for i0 in (0..n).step_by(4) {
        let m = (n - i0).min(4);
        let (s, c) = sin_cos_of(|l| q[i0 + l], m);
        for l in 0..m {
            let i = i0 + l;
            out[i] = joints[i].compose_after_sc(&placements[i], q[i], s[l], c[l]);
        }
    }
}

/// Forward kinematics of `joint` and its ancestors only (its support, root first): the rest of
/// `data.parent_from_joint` and `data.world_from_joint` is left as it was. Enough for a frame
/// Jacobian or placement of a frame on `joint` (on a 32-joint humanoid the hand needs 9 of the
/// 32 joints). Uses `data.chain`; no checks (`joint < dof`, `q` has `dof` values).
#[inline]
pub fn forward_kinematics_support_unchecked(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    joint: usize,
) {
    avx2_dispatch!(
        forward_kinematics_support_inline,
        fk_support_avx2,
        (model: &Model, data: &mut Data, q: &[f64], joint: usize)
    );
}

/// [`forward_kinematics_support_unchecked`] inlined into the caller.
#[inline(always)]
pub(crate) fn forward_kinematics_support_inline(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    joint: usize,
) {
    data.chain.clear();
    let mut j = Some(joint);
    while let Some(k) = j {
        data.chain.push(k);
        j = model.parents[k];
    }
    // root first: chain position `len - 1 - k` for k = 0, 1, ...
    // (the dense world product: the shapes' shortcuts, which pay in the full pass, measured
    // 3-8 % slower here on Panda, Puma and Talos)
    let len = data.chain.len();
    for k0 in (0..len).step_by(4) {
        let m = (len - k0).min(4);
        let chain = &data.chain;
        let (s, c) = sin_cos_of(|l| q[chain[len - 1 - k0 - l]], m);
        for l in 0..m {
            let i = data.chain[len - 1 - k0 - l];
            let lmi =
                model.joints[i].compose_after_sc(&model.joint_placements[i], q[i], s[l], c[l]);
            data.parent_from_joint[i] = lmi;
            data.world_from_joint[i] = match model.parents[i] {
                Some(p) => data.world_from_joint[p] * lmi,
                None => lmi,
            };
        }
    }
}

/// Fills `data.world_from_frame` (nframes) from `data.world_from_joint`; call after
/// [`forward_kinematics`].
#[inline]
pub fn update_frames(model: &Model, data: &mut Data) {
    avx2_dispatch!(
        update_frames_inline,
        update_frames_avx2,
        (model: &Model, data: &mut Data)
    );
}

#[inline(always)]
fn update_frames_inline(model: &Model, data: &mut Data) {
    let shapes = &model.shapes.frames[..model.frames.len()];
    let out = &mut data.world_from_frame[..model.frames.len()];
    for ((f, shape), o) in model.frames.iter().zip(shapes).zip(out) {
        *o = match f.parent {
            // URDF link frames usually coincide with their joint frame: a copy, not a product
            Some(j) if shape.is_identity() => data.world_from_joint[j],
            Some(j) => shape.left_mul(&data.world_from_joint[j], &f.placement),
            None => f.placement,
        };
    }
}

/// Every frame's world pose as a row-major homogeneous 4x4 matrix (16 values per frame, in
/// `model.frames` order, bottom row `0 0 0 1`) written into `out`, straight from
/// `data.world_from_joint` (call after [`forward_kinematics`]): [`update_frames`] and the copy
/// into an array in one pass, without storing `data.world_from_frame`. This is the kernel of
/// Python's `fk_frames`, which returns this layout.
///
/// Returns whether every translation is finite. Rotation entries of finite joint values stay
/// within 1 plus rounding (sums of products of sines, cosines and the model's orthonormal
/// rotations), so a pose that overflowed always shows in its translation.
///
/// # Errors
/// [`Error::SizeMismatch`](crate::Error::SizeMismatch) when `out` does not hold exactly
/// `16 * nframes` values.
///
/// # Example
/// ```
/// use denavit::algorithm::{forward_kinematics, frame_poses_row_major};
/// let model = denavit::models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
/// let mut data = denavit::Data::new(&model);
/// forward_kinematics(&model, &mut data, &[std::f64::consts::FRAC_PI_2, 0.0]).unwrap();
/// let mut out = vec![0.0; 16 * model.nframes()];
/// assert!(frame_poses_row_major(&model, &data, &mut out).unwrap());
/// let tip = &out[16 * model.end_effector()..][..16];
/// assert!(tip[3].abs() < 1e-12 && (tip[7] - 2.0).abs() < 1e-12 && tip[15] == 1.0);
/// ```
pub fn frame_poses_row_major(model: &Model, data: &Data, out: &mut [f64]) -> crate::Result<bool> {
    if out.len() != 16 * model.frames.len() {
        return Err(crate::Error::SizeMismatch {
            what: "frame pose output".into(),
            expected: 16 * model.frames.len(),
            got: out.len(),
        });
    }
    Ok(frame_poses_row_major_unchecked(model, data, out))
}

/// [`frame_poses_row_major`] without the length check (`out` must hold `16 * nframes` values;
/// a shorter one leaves the frames past its end unwritten).
pub fn frame_poses_row_major_unchecked(model: &Model, data: &Data, out: &mut [f64]) -> bool {
    avx2_dispatch!(
        frame_poses_inline,
        frame_poses_avx2,
        (model: &Model, data: &Data, out: &mut [f64]) -> bool
    );
}

#[inline(always)]
fn frame_poses_inline(model: &Model, data: &Data, out: &mut [f64]) -> bool {
    let shapes = &model.shapes.frames[..model.frames.len()];
    let mut z = 0.0;
    for ((f, shape), o) in model
        .frames
        .iter()
        .zip(shapes)
        .zip(out.chunks_exact_mut(16))
    {
        let t = match f.parent {
            Some(j) if shape.is_identity() => data.world_from_joint[j],
            Some(j) => shape.left_mul(&data.world_from_joint[j], &f.placement),
            None => f.placement,
        };
        let (r, p) = (&t.rot, &t.trans);
        let Ok(o) = <&mut [f64; 16]>::try_from(o) else {
            continue; // unreachable: chunks_exact(16)
        };
        *o = [
            r[(0, 0)],
            r[(0, 1)],
            r[(0, 2)],
            p.x,
            r[(1, 0)],
            r[(1, 1)],
            r[(1, 2)],
            p.y,
            r[(2, 0)],
            r[(2, 1)],
            r[(2, 2)],
            p.z,
            0.0,
            0.0,
            0.0,
            1.0,
        ];
        // 0 * x is 0 for finite x and NaN otherwise: one comparison at the end
        z += p.x * 0.0 + p.y * 0.0 + p.z * 0.0;
    }
    z == 0.0
}

/// `world_from_frame` of frame `frame` from `data.world_from_joint` (after
/// [`forward_kinematics`]), without touching the other frames.
///
/// # Example
/// ```
/// use denavit::algorithm::{forward_kinematics, frame_placement};
/// let model = denavit::models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
/// let mut data = denavit::Data::new(&model);
/// forward_kinematics(&model, &mut data, &[std::f64::consts::FRAC_PI_2, 0.0]).unwrap();
/// let tip = frame_placement(&model, &data, model.frame_or_ee(None).unwrap());
/// assert!(tip.trans.x.abs() < 1e-12 && (tip.trans.y - 2.0).abs() < 1e-12);
/// ```
#[inline]
pub fn frame_placement(model: &Model, data: &Data, frame: usize) -> SE3 {
    let f = &model.frames[frame];
    match f.parent {
        Some(j) => model.shapes.frames[frame].left_mul(&data.world_from_joint[j], &f.placement),
        None => f.placement,
    }
}
