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
    #[inline]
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
