//! One-degree-of-freedom joints: revolute (and URDF continuous) and prismatic.

use crate::spatial::{Motion, SE3};
use nalgebra::{Matrix3, Vector3};

/// The type of a 1-DOF joint. The joint moves along or about its unit axis, given in its frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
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
