//! Rigid-body inertia: mass, centre of mass and rotational inertia about the centre of mass.

use super::{skew, Force, Motion};
use crate::error::{Error, Result};
use nalgebra::{Matrix3, Matrix6, Vector3};

/// The inertia of a rigid body, expressed in some frame: mass, centre of mass (a point in that
/// frame) and the 3x3 rotational inertia about the centre of mass, in that frame's axes.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Inertia {
    /// Mass in kg.
    pub mass: f64,
    /// Centre of mass in the frame, m.
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, in the frame's axes, kg m^2.
    pub inertia_com: Matrix3<f64>,
}

impl Default for Inertia {
    fn default() -> Self {
        Self::zero()
    }
}

impl Inertia {
    /// A massless body.
    pub fn zero() -> Self {
        Self {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia_com: Matrix3::zeros(),
        }
    }

    /// From its parts, without checks.
    pub fn new(mass: f64, com: Vector3<f64>, inertia_com: Matrix3<f64>) -> Self {
        Self {
            mass,
            com,
            inertia_com,
        }
    }

    /// From its parts, checking what no rigid body can violate: every number finite, mass
    /// non-negative, tensor symmetric (it is symmetrised to round-off). Physical consistency
    /// beyond that is reported by [`Inertia::physical_issues`], not enforced here, because many
    /// published models (Puma 560, Talos, Romeo, Tiago) break it slightly. `what` names the body.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] (naming `what`) for a non-finite number, a negative mass or a
    /// tensor that is not symmetric.
    pub fn try_new(
        mass: f64,
        com: Vector3<f64>,
        inertia_com: Matrix3<f64>,
        what: &str,
    ) -> Result<Self> {
        let bad = |m: String| {
            Err(Error::InvalidParameter {
                what: format!("inertia of {what}"),
                message: m,
            })
        };
        if !mass.is_finite()
            || com.iter().any(|x| !x.is_finite())
            || inertia_com.iter().any(|x| !x.is_finite())
        {
            return bad("mass, centre of mass and inertia must be finite".into());
        }
        if mass < 0.0 {
            return bad(format!("mass {mass} is negative"));
        }
        let scale = inertia_com.amax().max(1e-300);
        if (inertia_com - inertia_com.transpose()).amax() > 1e-9 * scale {
            return bad("inertia tensor is not symmetric".into());
        }
        Ok(Self {
            mass,
            com,
            inertia_com: (inertia_com + inertia_com.transpose()) * 0.5,
        })
    }

    /// [`Inertia::try_new`] that also refuses every [`Inertia::physical_issues`].
    ///
    /// # Errors
    /// As [`Inertia::try_new`], and [`Error::InvalidParameter`] for the first physical issue.
    pub fn try_new_strict(
        mass: f64,
        com: Vector3<f64>,
        inertia_com: Matrix3<f64>,
        what: &str,
    ) -> Result<Self> {
        let i = Self::try_new(mass, com, inertia_com, what)?;
        match i.physical_issues().first() {
            Some(issue) => Err(Error::InvalidParameter {
                what: format!("inertia of {what}"),
                message: issue.clone(),
            }),
            None => Ok(i),
        }
    }

    /// What makes this inertia physically impossible, if anything: rotational inertia without
    /// mass, a tensor that is not positive semi-definite, principal moments that break the
    /// triangle inequality (each to a relative tolerance of 1e-9).
    pub fn physical_issues(&self) -> Vec<String> {
        let mut out = Vec::new();
        let scale = self.inertia_com.amax();
        if scale == 0.0 {
            return out;
        }
        if self.mass == 0.0 {
            out.push("zero mass with non-zero rotational inertia".into());
        }
        let eig = self.inertia_com.symmetric_eigenvalues();
        let tol = 1e-9 * scale;
        if eig.iter().any(|&e| e < -tol) {
            out.push(format!(
                "inertia tensor is not positive semi-definite (eigenvalues {:?})",
                eig.as_slice()
            ));
        }
        let (a, b, c) = (eig[0], eig[1], eig[2]);
        if a + b < c - tol || a + c < b - tol || b + c < a - tol {
            out.push(format!(
                "principal moments {:?} break the triangle inequality",
                eig.as_slice()
            ));
        }
        out
    }

    /// Rotational inertia about the frame's origin: `Ic + m [c]^T [c]`.
    pub fn inertia_origin(&self) -> Matrix3<f64> {
        let s = skew(&self.com);
        self.inertia_com - self.mass * s * s
    }

    /// Momentum `I v` of a body moving with twist `v`: `h = m (v - c x w)`, `n = Ic w + c x h`.
    #[inline(always)]
    pub fn mul_motion(&self, v: &Motion) -> Force {
        let lin = self.mass * (v.linear - self.com.cross(&v.angular));
        Force {
            linear: lin,
            angular: self.inertia_com * v.angular + self.com.cross(&lin),
        }
    }

    /// The sum of two inertias expressed in the same frame.
    pub fn add(&self, o: &Inertia) -> Inertia {
        let m = self.mass + o.mass;
        if m <= 0.0 {
            return Inertia {
                mass: 0.0,
                com: Vector3::zeros(),
                inertia_com: self.inertia_com + o.inertia_com,
            };
        }
        let c = (self.com * self.mass + o.com * o.mass) / m;
        let d1 = skew(&(self.com - c));
        let d2 = skew(&(o.com - c));
        Inertia {
            mass: m,
            com: c,
            inertia_com: self.inertia_com + o.inertia_com - self.mass * d1 * d1 - o.mass * d2 * d2,
        }
    }

    #[inline]
    /// The 6x6 spatial inertia matrix acting on `[v; w]`:
    /// `[[m 1, -m [c]], [m [c], Ic - m [c][c]]]`.
    pub fn to_matrix(&self) -> Matrix6<f64> {
        let s = skew(&self.com);
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * self.mass));
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-self.mass * s));
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&(self.mass * s));
        m.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(self.inertia_com - self.mass * s * s));
        m
    }

    /// Kinetic energy `1/2 v . (I v)` of a body moving with twist `v`.
    #[inline]
    pub fn kinetic_energy(&self, v: &Motion) -> f64 {
        0.5 * v.dot(&self.mul_motion(v))
    }
}

/// A spatial inertia stored about its frame's origin, the form in which inertias of different
/// bodies (expressed in the same frame) add by plain sums: mass `m`, first moment `h = m c` and
/// the rotational inertia about the origin `I_o = Ic + m [c]^T [c]` (symmetric). As a 6x6 on
/// `[v; w]` it is `[[m 1, -[h]], [[h], I_o]]`; 10 numbers instead of 36. Used for composite
/// inertias in world coordinates (CRBA, Coriolis, Christoffel).
// `h` first, then `mass`: with `repr(C)` the vector pairs of `+=` line up with the loads of
// `mul_motion` a little better (store forwarding; measured about 4 % on a UR5 CRBA).
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C)]
pub struct SpatialInertia {
    /// First moment of mass about the origin, `h = m c`, kg m.
    pub h: Vector3<f64>,
    /// Mass `m`, kg.
    pub mass: f64,
    /// Rotational inertia about the origin `I_o`, the frame's axes, kg m^2 (symmetric).
    pub rot: Matrix3<f64>,
}

impl Default for SpatialInertia {
    fn default() -> Self {
        Self::zero()
    }
}

impl SpatialInertia {
    /// No mass.
    #[inline]
    pub fn zero() -> Self {
        Self {
            mass: 0.0,
            h: Vector3::zeros(),
            rot: Matrix3::zeros(),
        }
    }

    /// `I v = [m v - h x w; h x v + I_o w]` for a twist `v = [v; w]` in the same frame.
    #[inline(always)]
    pub fn mul_motion(&self, v: &Motion) -> Force {
        Force {
            linear: self.mass * v.linear - self.h.cross(&v.angular),
            angular: self.h.cross(&v.linear) + self.rot * v.angular,
        }
    }

    /// The 6x6 matrix `[[m 1, -[h]], [[h], I_o]]` acting on `[v; w]`.
    pub fn to_matrix(&self) -> Matrix6<f64> {
        let s = skew(&self.h);
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * self.mass));
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-s));
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&s);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rot);
        m
    }
}

impl std::ops::AddAssign for SpatialInertia {
    #[inline]
    fn add_assign(&mut self, o: SpatialInertia) {
        self.mass += o.mass;
        self.h += o.h;
        self.rot += o.rot;
    }
}

impl std::ops::Add for SpatialInertia {
    type Output = SpatialInertia;
    #[inline]
    fn add(mut self, o: SpatialInertia) -> SpatialInertia {
        self += o;
        self
    }
}

impl Inertia {
    /// The same inertia about the frame's origin: `h = m c`, `I_o = Ic + m ((c.c) 1 - c c^T)`.
    #[inline(always)]
    pub fn about_origin(&self) -> SpatialInertia {
        let c = &self.com;
        let m = self.mass;
        let h = c * m;
        let cc = c.dot(&h);
        let mut rot = self.inertia_com - h * c.transpose();
        rot[(0, 0)] += cc;
        rot[(1, 1)] += cc;
        rot[(2, 2)] += cc;
        SpatialInertia { mass: m, h, rot }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::SE3;

    fn body() -> Inertia {
        Inertia::new(
            2.5,
            Vector3::new(0.1, -0.3, 0.2),
            Matrix3::new(0.4, 0.01, -0.02, 0.01, 0.3, 0.03, -0.02, 0.03, 0.2),
        )
    }

    #[test]
    fn about_origin_has_the_same_matrix() {
        let i = body();
        assert!((i.about_origin().to_matrix() - i.to_matrix()).amax() < 1e-14);
        let v = Motion::new(Vector3::new(0.3, -1.0, 2.0), Vector3::new(-0.7, 0.2, 0.5));
        let a = i.about_origin().mul_motion(&v).to_vector();
        assert!((a - i.to_matrix() * v.to_vector()).amax() < 1e-14);
    }

    #[test]
    fn inertia_matrix_blocks_act_as_the_dense_matrix() {
        let mut i = InertiaMatrix::from_inertia(&body().about_origin());
        i.b[(0, 2)] += 0.3; // no longer a rigid body's: b is a general block
        let dense = i.to_matrix();
        assert!((dense - dense.transpose()).amax() < 1e-15);
        let v = Motion::new(Vector3::new(0.3, -1.0, 2.0), Vector3::new(-0.7, 0.2, 0.5));
        assert!((i.mul_motion(&v).to_vector() - dense * v.to_vector()).amax() < 1e-14);
        for k in 0..6 {
            assert!((i.column(k).to_vector() - dense.column(k)).amax() == 0.0);
        }
        let u = Force::new(Vector3::new(0.1, 0.2, -0.3), Vector3::new(0.5, -0.4, 0.6));
        let want = dense - u.to_vector() * u.to_vector().transpose() * 0.7;
        assert!((i.rank1_sub(&u, 0.7).to_matrix() - want).amax() < 1e-14);
        assert_eq!(i.max_diagonal(), dense.diagonal().max());
    }

    #[test]
    fn transformed_spatial_inertia_is_the_congruence() {
        let x = SE3::from_rpy_xyz([0.4, -1.2, 2.0], [0.3, -0.5, 0.7]);
        let i = body();
        let want = x.act_inertia(&i).to_matrix();
        let got = x.act_spatial_inertia(&i.about_origin()).to_matrix();
        assert!((got - want).amax() < 1e-13);
    }
}

/// A symmetric 6x6 inertia-like matrix on `[v; w]` in 3x3 blocks, `[[a, b], [b^T, c]]` (`a`, `c`
/// symmetric): articulated-body inertias (ABA). The block form lets the transforms and the
/// rank-1 updates of the ABA skip the zero and repeated entries of a general 6x6.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InertiaMatrix {
    /// Top-left block (force from linear velocity), symmetric.
    pub a: Matrix3<f64>,
    /// Top-right block (force from angular velocity); the bottom-left block is `b^T`.
    pub b: Matrix3<f64>,
    /// Bottom-right block (moment from angular velocity), symmetric.
    pub c: Matrix3<f64>,
}

impl Default for InertiaMatrix {
    fn default() -> Self {
        Self::zero()
    }
}

impl InertiaMatrix {
    /// The zero matrix.
    #[inline]
    pub fn zero() -> Self {
        Self {
            a: Matrix3::zeros(),
            b: Matrix3::zeros(),
            c: Matrix3::zeros(),
        }
    }

    /// The matrix of a rigid-body inertia: `[[m 1, -[h]], [[h], I_o]]`.
    #[inline]
    pub fn from_inertia(i: &SpatialInertia) -> Self {
        Self {
            a: Matrix3::from_diagonal_element(i.mass),
            b: -skew(&i.h),
            c: i.rot,
        }
    }

    /// `M m = [a v + b w; b^T v + c w]` for a motion `m = [v; w]`.
    #[inline(always)]
    pub fn mul_motion(&self, m: &Motion) -> Force {
        Force {
            linear: self.a * m.linear + self.b * m.angular,
            angular: self.b.tr_mul(&m.linear) + self.c * m.angular,
        }
    }

    /// Column `k` (0..6) as a force: `M e_k`.
    #[inline]
    pub fn column(&self, k: usize) -> Force {
        if k < 3 {
            Force {
                linear: self.a.column(k).into_owned(),
                angular: self.b.row(k).transpose(),
            }
        } else {
            Force {
                linear: self.b.column(k - 3).into_owned(),
                angular: self.c.column(k - 3).into_owned(),
            }
        }
    }

    /// `M - u u^T s` (a symmetric rank-1 update, `s` a scalar such as `1 / D`).
    #[inline]
    pub fn rank1_sub(&self, u: &Force, s: f64) -> Self {
        let (l, r) = (u.linear * s, u.angular * s);
        Self {
            a: self.a - l * u.linear.transpose(),
            b: self.b - l * u.angular.transpose(),
            c: self.c - r * u.angular.transpose(),
        }
    }

    /// Largest diagonal entry: the largest entry in magnitude for a positive semi-definite
    /// matrix (`|M_ij| <= sqrt(M_ii M_jj)`), a cheap scale for relative tolerances.
    #[inline]
    pub fn max_diagonal(&self) -> f64 {
        let d = |m: &Matrix3<f64>| m[(0, 0)].max(m[(1, 1)]).max(m[(2, 2)]);
        d(&self.a).max(d(&self.c))
    }

    /// The dense 6x6 matrix.
    pub fn to_matrix(&self) -> Matrix6<f64> {
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.a);
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&self.b);
        m.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&self.b.transpose());
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.c);
        m
    }
}

impl std::ops::AddAssign for InertiaMatrix {
    #[inline]
    fn add_assign(&mut self, o: InertiaMatrix) {
        self.a += o.a;
        self.b += o.b;
        self.c += o.c;
    }
}
