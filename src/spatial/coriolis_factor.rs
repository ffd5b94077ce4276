//! The Coriolis factor of a rigid body in world coordinates (the building block of the
//! Coriolis matrix algorithm in `crate::algorithm::coriolis`; `Data` keeps one per body).

use super::{skew, Force, Motion, SpatialInertia};
use nalgebra::{Matrix3, Matrix6, Vector3};

/// The Coriolis factor `B = 1/2 (v x* I - I v x + (I v) x-bar)` of one body (or the sum over a
/// subtree) in world coordinates, in 12 numbers. For a body with inertia `(m, h, I_o)` about
/// the world origin moving with `V = [v; w]` and momentum `I V = [f; n]`, the 6x6 on `[v; w]` is
/// `B = [[0, -[f]], [0, Bw]]` with `Bw = sym - 1/2 [n]` and the symmetric
/// `sym = 1/2 ([w] I_o - I_o [w] - [v][h] - [h][v])` (the blocks follow from expanding the three
/// products: the `m [w]` and `m [v]` terms cancel). Sums over bodies are sums of the parts.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CoriolisFactor {
    /// Linear momentum `f` (summed), world axes.
    pub f: Vector3<f64>,
    /// Angular momentum `n` about the world origin (summed).
    pub n: Vector3<f64>,
    /// The symmetric part `sym` of the lower-right block (summed).
    pub sym: Matrix3<f64>,
}

impl CoriolisFactor {
    /// The factor of a body with world inertia `i` moving with world velocity `v`.
    #[inline]
    pub fn of_body(i: &SpatialInertia, v: &Motion) -> Self {
        let p = i.mul_motion(v);
        let (lv, w, h) = (&v.linear, &v.angular, &i.h);
        // [w] I_o column by column: w x (I_o e_c)
        let io = &i.rot;
        let a = Matrix3::from_columns(&[
            w.cross(&io.column(0).into_owned()),
            w.cross(&io.column(1).into_owned()),
            w.cross(&io.column(2).into_owned()),
        ]);
        // [v][h] + [h][v] = h v^T + v h^T - 2 (v.h) 1
        let vh = h * lv.transpose();
        let mut sym = (a + a.transpose() - vh - vh.transpose()) * 0.5;
        let d = lv.dot(h);
        sym[(0, 0)] += d;
        sym[(1, 1)] += d;
        sym[(2, 2)] += d;
        Self {
            f: p.linear,
            n: p.angular,
            sym,
        }
    }

    /// `B m` for a motion `m = [a; b]`: `[-f x b; sym b - 1/2 n x b]`.
    #[inline]
    pub fn mul_motion(&self, m: &Motion) -> Force {
        Force {
            linear: -self.f.cross(&m.angular),
            angular: self.sym * m.angular - 0.5 * self.n.cross(&m.angular),
        }
    }

    /// `B^T m`: `[0; f x a + sym b + 1/2 n x b]`.
    #[inline]
    pub fn tr_mul_motion(&self, m: &Motion) -> Force {
        Force {
            linear: Vector3::zeros(),
            angular: self.f.cross(&m.linear)
                + self.sym * m.angular
                + 0.5 * self.n.cross(&m.angular),
        }
    }

    /// The 6x6 matrix `[[0, -[f]], [0, sym - 1/2 [n]]]` on `[v; w]`.
    pub fn to_matrix(&self) -> Matrix6<f64> {
        let mut out = Matrix6::zeros();
        out.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(-skew(&self.f)));
        out.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(self.sym - skew(&self.n) * 0.5));
        out
    }
}

impl std::ops::AddAssign for CoriolisFactor {
    #[inline]
    fn add_assign(&mut self, o: CoriolisFactor) {
        self.f += o.f;
        self.n += o.n;
        self.sym += o.sym;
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
