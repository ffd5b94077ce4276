//! The Coriolis factor of a rigid body in world coordinates, in 12 numbers: the building block
//! of the Coriolis matrix algorithm (`crate::algorithm::coriolis`, which sums `B`) and, doubled,
//! of the RNEA / ABA derivatives (`crate::algorithm::derivatives`, which sums `2B`, its
//! "velocity factor"). `Data` keeps one per body for each.

use super::{skew, Force, Motion, SpatialInertia};
use nalgebra::{Matrix3, Matrix6, Vector3};

/// The Coriolis factor `B = 1/2 (v x* I - I v x + (I v) x-bar)` of one body (or the sum over a
/// subtree) in world coordinates, or a multiple of it, as the 6x6 `[[0, -[f]], [0, w]]` on
/// `[v; w]` in 12 numbers.
///
/// For a body with inertia `I = [[m 1, -[c]], [[c], I_o]]` about the world origin (`c` the
/// first moment) moving with `V = [v; w]` and momentum `h = I V = [p; n]`, expanding the three
/// products gives `B = [[0, -[p]], [0, 1/2 W]]` with
/// `W = -[n] + A + A^T - v c^T - c v^T + 2 (c . v) 1`, `A = [w] I_o` (the `m [w]` and `m [v]`
/// terms cancel). [`CoriolisFactor::of_body`] gives `B` (`f = p`, `w = W / 2`);
/// [`CoriolisFactor::doubled`] gives the velocity factor `2B` (`f = 2p`, `w = W`), with which
/// the body force `F = I A + V x* I V` changes as `dF = I dA + 2B dV`. Sums over bodies are
/// sums of `f` and `w`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CoriolisFactor {
    /// The upper-right block is `-[f]`: the linear momentum for `B` (twice it for `2B`), summed
    /// over the subtree, world axes.
    pub f: Vector3<f64>,
    /// The lower-right block (summed).
    pub w: Matrix3<f64>,
}

impl CoriolisFactor {
    /// The Coriolis factor `B` of a body with world inertia `i` moving with world velocity `v`.
    #[inline]
    pub fn of_body(i: &SpatialInertia, v: &Motion) -> Self {
        let mut b = Self::doubled(i, v, &i.mul_motion(v));
        // halving is exact: B is 2B to the last bit
        b.f *= 0.5;
        b.w *= 0.5;
        b
    }

    /// The velocity factor `2B` of one body with world inertia `i`, velocity `v` and momentum
    /// `h = i v` (the RNEA derivatives' `B_i = V x* I - I [V x] + (. x* h)`).
    #[inline(always)]
    pub fn doubled(i: &SpatialInertia, v: &Motion, h: &Force) -> Self {
        let (lv, w, c, io) = (&v.linear, &v.angular, &i.h, &i.rot);
        // A = [w] I_o column by column: w x (I_o e_k)
        let a0 = w.cross(&Vector3::new(io[(0, 0)], io[(1, 0)], io[(2, 0)]));
        let a1 = w.cross(&Vector3::new(io[(0, 1)], io[(1, 1)], io[(2, 1)]));
        let a2 = w.cross(&Vector3::new(io[(0, 2)], io[(1, 2)], io[(2, 2)]));
        let d = 2.0 * c.dot(lv);
        let n = &h.angular;
        // symmetric part S = A + A^T - v c^T - c v^T + d 1, then W = S - [n]
        let s00 = 2.0 * (a0.x - lv.x * c.x) + d;
        let s11 = 2.0 * (a1.y - lv.y * c.y) + d;
        let s22 = 2.0 * (a2.z - lv.z * c.z) + d;
        let s01 = a1.x + a0.y - lv.x * c.y - c.x * lv.y;
        let s02 = a2.x + a0.z - lv.x * c.z - c.x * lv.z;
        let s12 = a2.y + a1.z - lv.y * c.z - c.y * lv.z;
        Self {
            f: h.linear * 2.0,
            #[rustfmt::skip]
            w: Matrix3::new(
                s00, s01 + n.z, s02 - n.y,
                s01 - n.z, s11, s12 + n.x,
                s02 + n.y, s12 - n.x, s22,
            ),
        }
    }

    /// `B m` for a motion `m = [a; b]`: `[-f x b; w b]`.
    #[inline(always)]
    pub fn mul_motion(&self, m: &Motion) -> Force {
        Force {
            linear: -self.f.cross(&m.angular),
            angular: self.w * m.angular,
        }
    }

    /// `B^T m`: `[0; f x a + w^T b]`.
    #[inline(always)]
    pub fn tr_mul_motion(&self, m: &Motion) -> Force {
        Force {
            linear: Vector3::zeros(),
            angular: self.tr_mul_motion_angular(m),
        }
    }

    /// The angular part of `B^T m`, `f x a + w^T b` (its linear part is zero).
    #[inline(always)]
    pub fn tr_mul_motion_angular(&self, m: &Motion) -> Vector3<f64> {
        self.f.cross(&m.linear) + self.w.tr_mul(&m.angular)
    }

    /// The 6x6 matrix `[[0, -[f]], [0, w]]` on `[v; w]`.
    pub fn to_matrix(&self) -> Matrix6<f64> {
        let mut out = Matrix6::zeros();
        out.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(-skew(&self.f)));
        out.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.w);
        out
    }
}

impl std::ops::AddAssign for CoriolisFactor {
    #[inline(always)]
    fn add_assign(&mut self, o: CoriolisFactor) {
        self.f += o.f;
        self.w += o.w;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::{Inertia, SE3};

    /// `B = 1/2 (crf(v) I - I crm(v) + (I v) x-bar)` with full 6x6 products.
    fn factor_6x6(i: &Matrix6<f64>, v: &Motion) -> Matrix6<f64> {
        let (w, lv) = (skew(&v.angular), skew(&v.linear));
        let mut crm = Matrix6::zeros();
        crm.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
        crm.fixed_view_mut::<3, 3>(0, 3).copy_from(&lv);
        crm.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
        let h = i * v.to_vector();
        let f = skew(&Vector3::new(h[0], h[1], h[2]));
        let n = skew(&Vector3::new(h[3], h[4], h[5]));
        let mut bar = Matrix6::zeros();
        bar.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-f));
        bar.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-f));
        bar.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-n));
        (-(crm.transpose() * i) - i * crm + bar) * 0.5
    }

    #[test]
    fn compact_coriolis_factor_equals_the_6x6_products() {
        let body = Inertia::new(
            1.7,
            Vector3::new(0.2, -0.1, 0.4),
            Matrix3::new(0.3, 0.02, -0.01, 0.02, 0.25, 0.04, -0.01, 0.04, 0.15),
        );
        let x = SE3::from_rpy_xyz([0.5, -0.3, 1.9], [0.4, 0.7, -0.2]);
        let i = x.act_spatial_inertia(&body.about_origin());
        let v = Motion::new(Vector3::new(0.3, -1.2, 0.8), Vector3::new(-0.6, 0.9, 1.4));
        let b = CoriolisFactor::of_body(&i, &v);
        let want = factor_6x6(&i.to_matrix(), &v);
        assert!((b.to_matrix() - want).amax() < 1e-13);
        let m = Motion::new(Vector3::new(0.1, 0.5, -0.7), Vector3::new(0.9, -0.4, 0.2));
        let bm = b.mul_motion(&m).to_vector();
        let btm = b.tr_mul_motion(&m).to_vector();
        assert!((bm - want * m.to_vector()).amax() < 1e-13);
        assert!((btm - want.transpose() * m.to_vector()).amax() < 1e-13);
    }
}
