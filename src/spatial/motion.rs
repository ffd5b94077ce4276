//! Spatial motion (twists) and force (wrenches) vectors, `[linear; angular]`.

use nalgebra::{Vector3, Vector6};

/// A spatial motion vector (twist) `[v; w]`: `v` the velocity of the point at the frame's origin,
/// `w` the angular velocity, both in the frame's axes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion {
    /// Linear part `v`.
    pub linear: Vector3<f64>,
    /// Angular part `w`.
    pub angular: Vector3<f64>,
}

/// A spatial force vector (wrench) `[f; n]`: the force and the moment about the frame's origin.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Force {
    /// Linear part `f`.
    pub linear: Vector3<f64>,
    /// Angular part `n` (moment about the origin).
    pub angular: Vector3<f64>,
}

macro_rules! six_vector {
    ($t:ident) => {
        impl $t {
            /// The zero vector.
            #[inline]
            pub fn zero() -> Self {
                Self {
                    linear: Vector3::zeros(),
                    angular: Vector3::zeros(),
                }
            }
            /// From its linear and angular parts.
            #[inline]
            pub fn new(linear: Vector3<f64>, angular: Vector3<f64>) -> Self {
                Self { linear, angular }
            }
            /// As a 6-vector `[linear; angular]`.
            #[inline]
            pub fn to_vector(&self) -> Vector6<f64> {
                Vector6::new(
                    self.linear.x,
                    self.linear.y,
                    self.linear.z,
                    self.angular.x,
                    self.angular.y,
                    self.angular.z,
                )
            }
            /// From a 6-vector `[linear; angular]`.
            #[inline]
            pub fn from_vector(v: &Vector6<f64>) -> Self {
                Self {
                    linear: Vector3::new(v[0], v[1], v[2]),
                    angular: Vector3::new(v[3], v[4], v[5]),
                }
            }
        }
        impl std::ops::Add for $t {
            type Output = $t;
            #[inline]
            fn add(self, o: $t) -> $t {
                $t {
                    linear: self.linear + o.linear,
                    angular: self.angular + o.angular,
                }
            }
        }
        impl std::ops::Sub for $t {
            type Output = $t;
            #[inline]
            fn sub(self, o: $t) -> $t {
                $t {
                    linear: self.linear - o.linear,
                    angular: self.angular - o.angular,
                }
            }
        }
        impl std::ops::AddAssign for $t {
            #[inline]
            fn add_assign(&mut self, o: $t) {
                self.linear += o.linear;
                self.angular += o.angular;
            }
        }
        impl std::ops::SubAssign for $t {
            #[inline]
            fn sub_assign(&mut self, o: $t) {
                self.linear -= o.linear;
                self.angular -= o.angular;
            }
        }
        impl std::ops::Neg for $t {
            type Output = $t;
            #[inline]
            fn neg(self) -> $t {
                $t {
                    linear: -self.linear,
                    angular: -self.angular,
                }
            }
        }
        impl std::ops::Mul<f64> for $t {
            type Output = $t;
            #[inline]
            fn mul(self, s: f64) -> $t {
                $t {
                    linear: self.linear * s,
                    angular: self.angular * s,
                }
            }
        }
    };
}
six_vector!(Motion);
six_vector!(Force);

impl Motion {
    /// Spatial cross product of motions `self x m` (the derivative of `m` in a frame moving with
    /// `self`): `[w x v_m + v x w_m; w x w_m]`.
    #[inline]
    pub fn cross(&self, m: &Motion) -> Motion {
        Motion {
            linear: self.angular.cross(&m.linear) + self.linear.cross(&m.angular),
            angular: self.angular.cross(&m.angular),
        }
    }

    /// Spatial cross product with a force `self x* f`: `[w x f; w x n + v x f]`.
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            linear: self.angular.cross(&f.linear),
            angular: self.angular.cross(&f.angular) + self.linear.cross(&f.linear),
        }
    }

    /// The power pairing `m . f = v . f + w . n`.
    #[inline]
    pub fn dot(&self, f: &Force) -> f64 {
        self.linear.dot(&f.linear) + self.angular.dot(&f.angular)
    }
}
