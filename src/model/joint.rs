//! One-degree-of-freedom joints: revolute (and URDF continuous) and prismatic.

use crate::spatial::{Motion, SE3};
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
        let general = Vector3::new(0.48, -0.6, 0.64);
        let axes = [
            Vector3::x(),
            Vector3::y(),
            Vector3::z(),
            -Vector3::x(),
            -Vector3::y(),
            -Vector3::z(),
            general,
        ];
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
}
