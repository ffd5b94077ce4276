//! Spatial algebra: rigid transforms, motion and force vectors, rigid-body inertia.
//!
//! **Ordering, stated once for the whole crate:** every 6-vector is `[linear; angular]`.
//! A [`Motion`] is `[v; w]` (velocity of the frame's origin, angular velocity), a [`Force`] is
//! `[f; n]` (force, moment about the frame's origin), and every 6 x n Jacobian has its linear rows
//! 0..3 on top of its angular rows 3..6, as in the course notes and in Pinocchio.
//!
//! Transforms are named by the frames they connect: `a_from_b` maps coordinates in frame `b` to
//! coordinates in frame `a`, so `world_from_link = world_from_parent * parent_from_link` reads
//! left to right. What does not live here: anything that knows about joints or models.

mod coriolis_factor;
mod inertia;
mod motion;
mod se3;
mod so3;

pub use coriolis_factor::CoriolisFactor;
pub use inertia::{Inertia, InertiaMatrix, SpatialInertia};
pub use motion::{Force, Motion};
pub use se3::SE3;
pub(crate) use se3::{mat3_vec, RotShape, Se3Shape};
pub use so3::log3;

use nalgebra::{Matrix3, Vector3};

/// The skew-symmetric matrix `[x]` with `[x] y = x.cross(y)`.
#[inline]
pub fn skew(x: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -x.z, x.y, x.z, 0.0, -x.x, -x.y, x.x, 0.0)
}
