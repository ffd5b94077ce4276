//! Rigid transforms stored as a rotation matrix and a translation.

use super::{Force, Inertia, InertiaMatrix, Motion, SpatialInertia};
use nalgebra::{Matrix3, Matrix4, Matrix6, Rotation3, Unit, Vector3};

/// A rigid transform `a_from_b`: `p_a = rot * p_b + trans`.
///
/// Stored as a 3x3 rotation matrix and a translation (composition is 36 multiplications, cheaper
/// than going through quaternions in the kinematic loops).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SE3 {
    /// Rotation part (orthonormal, determinant +1).
    pub rot: Matrix3<f64>,
    /// Translation part: the origin of frame `b` expressed in frame `a`.
    pub trans: Vector3<f64>,
}

impl Default for SE3 {
    fn default() -> Self {
        Self::identity()
    }
}

impl SE3 {
    /// The identity transform.
    #[inline]
    pub fn identity() -> Self {
        Self {
            rot: Matrix3::identity(),
            trans: Vector3::zeros(),
        }
    }

    /// A transform from its parts.
    #[inline]
    pub fn new(rot: Matrix3<f64>, trans: Vector3<f64>) -> Self {
        Self { rot, trans }
    }

    /// A pure translation.
    #[inline]
    pub fn translation(x: f64, y: f64, z: f64) -> Self {
        Self {
            rot: Matrix3::identity(),
            trans: Vector3::new(x, y, z),
        }
    }

    /// A pure rotation about the unit `axis` by `angle` radians.
    pub fn rotation(axis: &Unit<Vector3<f64>>, angle: f64) -> Self {
        Self {
            rot: *Rotation3::from_axis_angle(axis, angle).matrix(),
            trans: Vector3::zeros(),
        }
    }

    /// Rotation about x by `angle`.
    #[inline]
    pub fn rot_x(angle: f64) -> Self {
        let (s, c) = angle.sin_cos();
        Self {
            rot: Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c),
            trans: Vector3::zeros(),
        }
    }

    /// Rotation about y by `angle`.
    #[inline]
    pub fn rot_y(angle: f64) -> Self {
        let (s, c) = angle.sin_cos();
        Self {
            rot: Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c),
            trans: Vector3::zeros(),
        }
    }

    /// Rotation about z by `angle`.
    #[inline]
    pub fn rot_z(angle: f64) -> Self {
        let (s, c) = angle.sin_cos();
        Self {
            rot: Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
            trans: Vector3::zeros(),
        }
    }

    /// Roll-pitch-yaw (URDF convention): `R = Rz(yaw) Ry(pitch) Rx(roll)`.
    pub fn from_rpy_xyz(rpy: [f64; 3], xyz: [f64; 3]) -> Self {
        let r = Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]);
        Self {
            rot: *r.matrix(),
            trans: Vector3::new(xyz[0], xyz[1], xyz[2]),
        }
    }

    /// The 4x4 homogeneous matrix.
    pub fn to_homogeneous(&self) -> Matrix4<f64> {
        let mut m = Matrix4::identity();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rot);
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.trans);
        m
    }

    /// From a 4x4 homogeneous matrix; the caller vouches that the top-left block is a rotation.
    pub fn from_homogeneous(m: &Matrix4<f64>) -> Self {
        Self {
            rot: m.fixed_view::<3, 3>(0, 0).into_owned(),
            trans: m.fixed_view::<3, 1>(0, 3).into_owned(),
        }
    }

    /// The inverse transform `b_from_a`.
    #[inline]
    pub fn inverse(&self) -> Self {
        let rt = self.rot.transpose();
        Self {
            rot: rt,
            trans: -(rt * self.trans),
        }
    }

    /// Composition `self * other` (`a_from_b * b_from_c = a_from_c`).
    #[inline]
    pub fn mul(&self, other: &SE3) -> SE3 {
        SE3 {
            rot: mat3_mul(&self.rot, &other.rot),
            trans: mat3_vec(&self.rot, &other.trans) + self.trans,
        }
    }

    /// `self.inverse() * other` without forming the inverse.
    #[inline]
    pub fn inv_mul(&self, other: &SE3) -> SE3 {
        let rt = self.rot.transpose();
        SE3 {
            rot: rt * other.rot,
            trans: rt * (other.trans - self.trans),
        }
    }

    /// Maps a point given in frame `b` to frame `a`.
    #[inline]
    pub fn act_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rot * p + self.trans
    }

    /// Motion in `b` coordinates to `a` coordinates: `w_a = R w`, `v_a = R v + p x w_a`.
    #[inline]
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let w = self.rot * m.angular;
        Motion {
            linear: self.rot * m.linear + self.trans.cross(&w),
            angular: w,
        }
    }

    /// Motion in `a` coordinates to `b` coordinates (the inverse action).
    #[inline]
    pub fn act_inv_motion(&self, m: &Motion) -> Motion {
        let rt = self.rot.transpose();
        Motion {
            linear: rt * (m.linear - self.trans.cross(&m.angular)),
            angular: rt * m.angular,
        }
    }

    /// Force in `b` coordinates to `a` coordinates: `f_a = R f`, `n_a = R n + p x f_a`.
    #[inline]
    pub fn act_force(&self, f: &Force) -> Force {
        let lin = self.rot * f.linear;
        Force {
            linear: lin,
            angular: self.rot * f.angular + self.trans.cross(&lin),
        }
    }

    /// Force in `a` coordinates to `b` coordinates (the inverse action).
    #[inline]
    pub fn act_inv_force(&self, f: &Force) -> Force {
        let rt = self.rot.transpose();
        Force {
            linear: rt * f.linear,
            angular: rt * (f.angular - self.trans.cross(&f.linear)),
        }
    }

    /// Inertia expressed in `b` to the same inertia expressed in `a`.
    #[inline]
    pub fn act_inertia(&self, i: &Inertia) -> Inertia {
        Inertia {
            mass: i.mass,
            com: self.act_point(&i.com),
            inertia_com: self.rot * i.inertia_com * self.rot.transpose(),
        }
    }

    /// A [`SpatialInertia`] about `b`'s origin to the same inertia about `a`'s origin, in `a`'s
    /// axes: `m` kept, `g = R h`, `h_a = g + m p`,
    /// `I_a = R I_o R^T + m ((p.p) 1 - p p^T) - (g p^T + p g^T) + 2 (p.g) 1`
    /// (symmetric: the upper triangle is computed, about 75 multiplications).
    #[inline(always)]
    pub fn act_spatial_inertia(&self, i: &SpatialInertia) -> SpatialInertia {
        let r = &self.rot;
        let p = &self.trans;
        let m = i.mass;
        let g = r * i.h;
        // T = R I (rows), then (T R^T)_jk = T_j . R_k on the upper triangle
        let t = r * i.rot;
        let dot = |j: usize, k: usize| {
            t[(j, 0)] * r[(k, 0)] + t[(j, 1)] * r[(k, 1)] + t[(j, 2)] * r[(k, 2)]
        };
        let mp = p * m;
        let diag = p.dot(&mp) + 2.0 * p.dot(&g);
        let a = |j: usize, k: usize| dot(j, k) - mp[j] * p[k] - g[j] * p[k] - p[j] * g[k];
        let (a00, a01, a02) = (a(0, 0) + diag, a(0, 1), a(0, 2));
        let (a11, a12, a22) = (a(1, 1) + diag, a(1, 2), a(2, 2) + diag);
        SpatialInertia {
            mass: m,
            h: g + mp,
            rot: Matrix3::new(a00, a01, a02, a01, a11, a12, a02, a12, a22),
        }
    }

    /// An [`Inertia`] (mass, centre of mass, inertia about it) in `b` to a [`SpatialInertia`]
    /// about `a`'s origin in `a`'s axes: the centre moved, `c = R c_b + p`, the central inertia
    /// rotated, `Ic = R Ic_b R^T` (upper triangle), then about the origin, `h = m c`,
    /// `I_o = Ic + m ((c.c) 1 - c c^T)`: 66 multiplications, against 97 for
    /// [`Inertia::about_origin`] followed by [`SE3::act_spatial_inertia`] (the same inertia to
    /// rounding).
    #[inline(always)]
    pub fn act_inertia_about_origin(&self, i: &Inertia) -> SpatialInertia {
        let c = mat3_vec(&self.rot, &i.com) + self.trans;
        let ic = rotate_symmetric(&self.rot, &i.inertia_com);
        let m = i.mass;
        let h = c * m;
        let cc = c.dot(&h);
        let e = |j: usize, k: usize| ic[(j, k)] - h[j] * c[k];
        let (a00, a01, a02) = (e(0, 0) + cc, e(0, 1), e(0, 2));
        let (a11, a12, a22) = (e(1, 1) + cc, e(1, 2), e(2, 2) + cc);
        SpatialInertia {
            mass: m,
            h,
            rot: Matrix3::new(a00, a01, a02, a01, a11, a12, a02, a12, a22),
        }
    }

    /// An [`InertiaMatrix`] `M` in `b` expressed in `a`: `X* M X*^T` with the force transform
    /// `X* = [[R, 0], [[p] R, R]]`. The blocks are rotated (`R a R^T`, `R c R^T` on their upper
    /// triangles), then shifted by `P = [p]` with cross products instead of skew-matrix
    /// products: `b' - a' P` (rows `a'_i x p`), `c' + P b' - b'^T P - P a' P` (about 200
    /// multiplications instead of 432 for two 6x6 products).
    #[inline]
    pub fn act_inertia_blocks(&self, m: &InertiaMatrix) -> InertiaMatrix {
        let r = &self.rot;
        let p = &self.trans;
        let a = rotate_symmetric(r, &m.a);
        let b = mat3_mul(&mat3_mul(r, &m.b), &r.transpose());
        let c = rotate_symmetric(r, &m.c);
        // a P: row i is (a e_i) x p (a symmetric)
        let ap = Matrix3::from_rows(&[
            a.column(0).cross(p).transpose(),
            a.column(1).cross(p).transpose(),
            a.column(2).cross(p).transpose(),
        ]);
        // P b: column j is p x (b e_j); P (a P): column j is p x (a P e_j)
        let pb = Matrix3::from_columns(&[
            p.cross(&b.column(0)),
            p.cross(&b.column(1)),
            p.cross(&b.column(2)),
        ]);
        let pap = Matrix3::from_columns(&[
            p.cross(&ap.column(0)),
            p.cross(&ap.column(1)),
            p.cross(&ap.column(2)),
        ]);
        InertiaMatrix {
            a,
            b: b - ap,
            c: c + pb + pb.transpose() - pap,
        }
    }

    /// A 6x6 inertia-like matrix `M` (motion `[v; w]` in `b` to force in `b`, symmetric) expressed
    /// in `a`: `X* M X*^T` with the force transform `X* = [[R, 0], [[p] R, R]]`, computed in 3x3
    /// blocks (`[[A, B], [B^T, C]]` rotated, then shifted by `[p]`): about 290 multiplications
    /// instead of 432 for the two 6x6 products. Used for articulated inertias (ABA).
    #[inline]
    pub fn act_inertia_matrix(&self, m: &Matrix6<f64>) -> Matrix6<f64> {
        let r = &self.rot;
        let rt = r.transpose();
        let a = r * m.fixed_view::<3, 3>(0, 0) * rt;
        let b = r * m.fixed_view::<3, 3>(0, 3) * rt;
        let c = r * m.fixed_view::<3, 3>(3, 3) * rt;
        let p = super::skew(&self.trans);
        // T J T^T with T = [[1, 0], [P, 1]], P^T = -P
        let top_right = b - a * p;
        let pb = p * b;
        let bottom_right = c + pb + pb.transpose() - p * a * p;
        let mut out = Matrix6::zeros();
        out.fixed_view_mut::<3, 3>(0, 0).copy_from(&a);
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&top_right);
        out.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&top_right.transpose());
        out.fixed_view_mut::<3, 3>(3, 3).copy_from(&bottom_right);
        out
    }

    /// Whether two transforms agree to `tol` in every entry.
    pub fn approx_eq(&self, other: &SE3, tol: f64) -> bool {
        (self.rot - other.rot).amax() <= tol && (self.trans - other.trans).amax() <= tol
    }
}

/// The sparsity of a fixed transform's rotation, found once when a model is made, so that
/// products by a placement skip what is exactly zero or one (as Pinocchio's joint types do for
/// the joint transforms; Pinocchio multiplies frame placements in full).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum RotShape {
    /// Exactly the identity.
    Identity,
    /// A rotation about `e_K` with exact zeros and one: row and column `K` are `e_K`
    /// (`AboutX` is K = 0, and so on).
    AboutX,
    /// About `e_y` (K = 1).
    AboutY,
    /// About `e_z` (K = 2).
    AboutZ,
    /// Any other rotation.
    General,
}

/// The shape of a fixed transform `b` (a joint or frame placement): its rotation's
/// [`RotShape`] and whether its translation is exactly zero. [`Se3Shape::left_mul`] is `a * b`
/// without the products by those zeros and ones: equal to [`SE3::mul`] bit for bit, except
/// that a zero may come out with the other sign (`x + 0 * y` for `x = -0`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Se3Shape {
    /// The rotation's shape.
    pub rot: RotShape,
    /// Whether the translation is exactly zero.
    pub zero_trans: bool,
}

impl Se3Shape {
    /// The shape of `b`, read entry by entry (exact comparisons: a rotation by `pi / 2` read
    /// from a URDF holds `6e-17`s where the zeros would be, and stays [`RotShape::General`] or
    /// [`RotShape::AboutX`] as its zeros say).
    pub fn of(b: &SE3) -> Se3Shape {
        let r = &b.rot;
        let about = |k: usize| {
            (0..3).all(|j| j == k || (r[(k, j)] == 0.0 && r[(j, k)] == 0.0)) && r[(k, k)] == 1.0
        };
        let rot = if *r == Matrix3::identity() {
            RotShape::Identity
        } else if about(0) {
            RotShape::AboutX
        } else if about(1) {
            RotShape::AboutY
        } else if about(2) {
            RotShape::AboutZ
        } else {
            RotShape::General
        };
        Se3Shape {
            rot,
            zero_trans: b.trans == Vector3::zeros(),
        }
    }

    /// Whether `b` is exactly the identity (a product by it is a copy).
    #[inline(always)]
    pub fn is_identity(&self) -> bool {
        self.rot == RotShape::Identity && self.zero_trans
    }

    /// `a * b` for a `b` of this shape (see [`Se3Shape`]).
    #[inline(always)]
    pub fn left_mul(&self, a: &SE3, b: &SE3) -> SE3 {
        SE3 {
            rot: self.rot.left_mul(&a.rot, &b.rot),
            trans: if self.zero_trans {
                a.trans
            } else {
                mat3_vec(&a.rot, &b.trans) + a.trans
            },
        }
    }
}

impl RotShape {
    /// `a * b` for a rotation `b` of this shape (equal to [`mat3_mul`] to the sign of a zero).
    #[inline(always)]
    pub fn left_mul(&self, a: &Matrix3<f64>, b: &Matrix3<f64>) -> Matrix3<f64> {
        match self {
            RotShape::Identity => *a,
            RotShape::AboutX => mat3_mul_about::<0>(a, b),
            RotShape::AboutY => mat3_mul_about::<1>(a, b),
            RotShape::AboutZ => mat3_mul_about::<2>(a, b),
            RotShape::General => mat3_mul(a, b),
        }
    }
}

/// `a * b` for a `b` whose row and column `K` are `e_K`: column `K` of `a` is kept, the other
/// two columns are sums of two products, taken in [`mat3_mul`]'s order (ascending index), so
/// that the result is [`mat3_mul`]'s to the sign of a zero.
#[inline(always)]
fn mat3_mul_about<const K: usize>(a: &Matrix3<f64>, b: &Matrix3<f64>) -> Matrix3<f64> {
    let (lo, hi) = ((K + 1) % 3, (K + 2) % 3);
    let (lo, hi) = (lo.min(hi), lo.max(hi));
    let (al, ah) = (a.column(lo).into_owned(), a.column(hi).into_owned());
    let mut out = *a;
    out.set_column(lo, &(al * b[(lo, lo)] + ah * b[(hi, lo)]));
    out.set_column(hi, &(al * b[(lo, hi)] + ah * b[(hi, hi)]));
    out
}

/// `a * b` for 3x3 matrices, written out (column-major storage; LLVM schedules the 27
/// products better than nalgebra's generic product loop).
#[inline(always)]
pub(crate) fn mat3_mul(a: &Matrix3<f64>, b: &Matrix3<f64>) -> Matrix3<f64> {
    let a = a.as_slice();
    let b = b.as_slice();
    let mut out = [0.0; 9];
    for c in 0..3 {
        let (b0, b1, b2) = (b[3 * c], b[3 * c + 1], b[3 * c + 2]);
        for r in 0..3 {
            out[3 * c + r] = a[r] * b0 + a[3 + r] * b1 + a[6 + r] * b2;
        }
    }
    Matrix3::from_column_slice(&out)
}

/// `r s r^T` for a symmetric `s`: `t = r s`, then the upper triangle of `t r^T` mirrored.
#[inline(always)]
pub(crate) fn rotate_symmetric(r: &Matrix3<f64>, s: &Matrix3<f64>) -> Matrix3<f64> {
    let t = mat3_mul(r, s);
    let e =
        |j: usize, k: usize| t[(j, 0)] * r[(k, 0)] + t[(j, 1)] * r[(k, 1)] + t[(j, 2)] * r[(k, 2)];
    let (e00, e01, e02, e11, e12, e22) = (e(0, 0), e(0, 1), e(0, 2), e(1, 1), e(1, 2), e(2, 2));
    Matrix3::new(e00, e01, e02, e01, e11, e12, e02, e12, e22)
}

/// `a * v` for a 3x3 matrix, written out.
#[inline(always)]
pub(crate) fn mat3_vec(a: &Matrix3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    let a = a.as_slice();
    Vector3::new(
        a[0] * v.x + a[3] * v.y + a[6] * v.z,
        a[1] * v.x + a[4] * v.y + a[7] * v.z,
        a[2] * v.x + a[5] * v.y + a[8] * v.z,
    )
}

impl std::ops::Mul for SE3 {
    type Output = SE3;
    #[inline]
    fn mul(self, rhs: SE3) -> SE3 {
        SE3::mul(&self, &rhs)
    }
}

impl std::ops::Mul<&SE3> for &SE3 {
    type Output = SE3;
    #[inline]
    fn mul(self, rhs: &SE3) -> SE3 {
        SE3::mul(self, rhs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `==` entry by entry (`-0 == 0`).
    fn same(a: &SE3, b: &SE3) -> bool {
        a.rot == b.rot && a.trans == b.trans
    }

    #[test]
    fn shapes_are_read_from_exact_entries() {
        let t = Vector3::new(0.1, 0.0, -0.3);
        let shape = |x: SE3| Se3Shape::of(&x);
        let rpy = |r: [f64; 3]| SE3::from_rpy_xyz(r, [0.0; 3]);
        let half = std::f64::consts::FRAC_PI_2;
        assert!(shape(SE3::identity()).is_identity());
        let tr = shape(SE3::translation(t.x, t.y, t.z));
        assert_eq!((tr.rot, tr.zero_trans), (RotShape::Identity, false));
        assert!(!tr.is_identity());
        assert_eq!(shape(SE3::rot_x(0.4)).rot, RotShape::AboutX);
        assert_eq!(shape(SE3::rot_y(-2.0)).rot, RotShape::AboutY);
        assert_eq!(shape(SE3::rot_z(3.0)).rot, RotShape::AboutZ);
        assert!(shape(SE3::rot_z(3.0)).zero_trans);
        // URDF rpy of pi/2 about x: 6e-17 on the diagonal, exact zeros in row and column 0
        assert_eq!(shape(rpy([half, 0.0, 0.0])).rot, RotShape::AboutX);
        assert_eq!(shape(rpy([0.3, 0.2, 0.1])).rot, RotShape::General);
        let mut near = SE3::identity();
        near.rot[(0, 1)] = 1e-300;
        // row and column 2 are still e_z: a (degenerate) rotation about z
        assert_eq!(shape(near).rot, RotShape::AboutZ);
        near.rot[(2, 0)] = 1e-300;
        assert_eq!(shape(near).rot, RotShape::General);
        near = SE3::rot_x(0.3);
        near.rot[(1, 0)] = -1e-300;
        assert_eq!(shape(near).rot, RotShape::General);
        near.trans.z = 1e-300;
        assert!(!shape(near).zero_trans);
    }

    /// [`Se3Shape::left_mul`] is the dense product, bit for bit up to the sign of a zero, for
    /// every shape and for left factors with zeros, negative zeros and huge entries.
    #[test]
    fn left_mul_by_a_shape_is_the_dense_product() {
        let a_all = [
            SE3::from_rpy_xyz([0.4, -1.2, 2.0], [0.3, -0.5, 0.7]),
            SE3::from_rpy_xyz([0.0, 1.0, 0.0], [-0.0, 0.0, 1e200]),
            SE3::rot_y(-0.0),
        ];
        let half = std::f64::consts::FRAC_PI_2;
        let t = [0.2, -0.1, 0.0];
        let bs = [
            SE3::identity(),
            SE3::translation(0.0, 0.3, 0.0),
            SE3::rot_x(0.7),
            SE3::rot_y(-2.5),
            SE3::rot_z(1.1),
            SE3::new(SE3::rot_x(0.7).rot, Vector3::from(t)),
            SE3::new(SE3::rot_y(3.0).rot, Vector3::from(t)),
            SE3::new(SE3::rot_z(-1.0).rot, Vector3::from(t)),
            SE3::from_rpy_xyz([half, 0.0, 0.0], t),
            SE3::from_rpy_xyz([0.0, -half, 0.0], t),
            SE3::from_rpy_xyz([0.0, 0.0, half], [0.0; 3]),
            SE3::from_rpy_xyz([0.3, 0.2, 0.1], t),
        ];
        let mut seen = std::collections::HashSet::new();
        for a in &a_all {
            for b in &bs {
                let shape = Se3Shape::of(b);
                seen.insert(format!("{:?}{}", shape.rot, shape.zero_trans));
                let want = a * b;
                assert!(same(&shape.left_mul(a, b), &want), "{shape:?} {b:?}");
            }
        }
        assert_eq!(seen.len(), 9, "{seen:?}");
    }

    #[test]
    fn act_inertia_about_origin_is_the_moved_inertia() {
        let x = SE3::from_rpy_xyz([0.4, -1.2, 2.0], [0.3, -0.5, 0.7]);
        let i = Inertia::new(
            2.5,
            Vector3::new(0.1, -0.3, 0.2),
            Matrix3::new(0.4, 0.01, -0.02, 0.01, 0.3, 0.03, -0.02, 0.03, 0.2),
        );
        let want = x.act_inertia(&i).to_matrix();
        let got = x.act_inertia_about_origin(&i);
        assert!((got.to_matrix() - want).amax() < 1e-14);
        let old = x.act_spatial_inertia(&i.about_origin()).to_matrix();
        assert!((got.to_matrix() - old).amax() < 1e-14);
        assert_eq!(got.rot, got.rot.transpose());
    }

    #[test]
    fn act_inertia_matrix_is_the_congruence_by_the_force_transform() {
        let x = SE3::from_rpy_xyz([0.4, -1.2, 2.0], [0.3, -0.5, 0.7]);
        let mut m = Matrix6::from_fn(|i, j| ((i * 7 + j * 3) % 11) as f64 - 4.0);
        m = m + m.transpose();
        let mut xf = Matrix6::zeros();
        xf.fixed_view_mut::<3, 3>(0, 0).copy_from(&x.rot);
        xf.fixed_view_mut::<3, 3>(3, 3).copy_from(&x.rot);
        xf.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(super::super::skew(&x.trans) * x.rot));
        let want = xf * m * xf.transpose();
        assert!((x.act_inertia_matrix(&m) - want).amax() < 1e-12);
        let blocks = InertiaMatrix {
            a: m.fixed_view::<3, 3>(0, 0).into_owned(),
            b: m.fixed_view::<3, 3>(0, 3).into_owned(),
            c: m.fixed_view::<3, 3>(3, 3).into_owned(),
        };
        assert!((x.act_inertia_blocks(&blocks).to_matrix() - want).amax() < 1e-12);
    }
}
