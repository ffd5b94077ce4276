//! A lossless binary encoding of a [`Model`] (what Python's pickle uses), and the check that a
//! decoded model keeps every invariant the algorithms rely on.
//!
//! Format: the 4 bytes `DNVT`, a format version byte, the CRC-32 (IEEE 802.3, little-endian) of
//! the rest, then the model in [postcard](https://docs.rs/postcard) (serde, little-endian IEEE
//! doubles, so `+-inf` limits and every bit of every number survive). Bytes from elsewhere are
//! untrusted: the checksum catches accidental damage (every single-bit flip, every burst up to
//! 32 bits), decoding never panics, and [`Model::validate`] refuses a model whose indices or sizes
//! disagree (the unchecked algorithm kernels index by them) or that is not physical (placements
//! that are not rotations, moving inertias that are not positive semi-definite), whoever made it.

use super::{Model, ModelParts};
use crate::error::{Error, Result};

const MAGIC: &[u8; 4] = b"DNVT";
/// Bump when `Model` (or anything in it) changes shape; old bytes are then refused by name.
/// Version 2 added the checksum and the actuator fields (armature, friction); version 3 encodes
/// [`ModelParts`] (no `children`, derived from `parents`) with typed warnings.
const VERSION: u8 = 3;

/// CRC-32 (IEEE 802.3 polynomial, reflected; the checksum of zip, PNG and Ethernet).
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = (crc >> 1) ^ (0xEDB8_8320 & (crc & 1).wrapping_neg());
        }
    }
    !crc
}

fn bad(message: impl Into<String>) -> Error {
    Error::InvalidParameter {
        what: "model bytes".into(),
        message: message.into(),
    }
}

impl ModelParts {
    /// The parts as the bytes of a model, unchecked: [`Model::from_bytes`] validates them (so
    /// the bytes of inconsistent parts are refused there).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when the parts cannot be encoded.
    pub fn to_bytes(&self) -> Result<Vec<u8>> {
        let body = postcard::to_allocvec(self).map_err(|e| bad(format!("cannot encode: {e}")))?;
        Ok(Model::bytes_from_body(&body))
    }
}

impl Model {
    /// The model as bytes (`DNVT`, version, postcard); [`Model::from_bytes`] gives it back equal
    /// bit for bit.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when the model cannot be encoded.
    ///
    /// # Example
    /// ```
    /// let m = denavit::models::puma560().unwrap();
    /// let back = denavit::Model::from_bytes(&m.to_bytes().unwrap()).unwrap();
    /// assert_eq!(back, m);
    /// ```
    pub fn to_bytes(&self) -> Result<Vec<u8>> {
        let mut out = Vec::with_capacity(1024);
        out.extend_from_slice(MAGIC);
        out.push(VERSION);
        let body = postcard::to_allocvec(self).map_err(|e| bad(format!("cannot encode: {e}")))?;
        out.extend_from_slice(&crc32(&body).to_le_bytes());
        out.extend_from_slice(&body);
        Ok(out)
    }

    /// The bytes [`Model::from_bytes`] reads for an encoded `body` (postcard of a `Model`): the
    /// header and the checksum put in front. For fuzzing the decoder and [`Model::validate`]
    /// behind the checksum, which random bytes almost never pass.
    #[doc(hidden)]
    pub fn bytes_from_body(body: &[u8]) -> Vec<u8> {
        let mut out = Vec::with_capacity(body.len() + 9);
        out.extend_from_slice(MAGIC);
        out.push(VERSION);
        out.extend_from_slice(&crc32(body).to_le_bytes());
        out.extend_from_slice(body);
        out
    }

    /// A model from [`Model::to_bytes`] output, checked with [`Model::validate`]. Refused with
    /// [`Error::InvalidParameter`]: another format or version, truncated or corrupt bytes, and
    /// inconsistent contents.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for another format or version, truncated, damaged (checksum) or
    /// corrupt bytes; the errors of [`Model::validate`] for inconsistent contents.
    ///
    /// # Example
    /// ```
    /// let m = denavit::models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
    /// let mut bytes = m.to_bytes().unwrap();
    /// assert_eq!(denavit::Model::from_bytes(&bytes).unwrap(), m);
    /// let last = bytes.len() - 1;
    /// bytes[last] ^= 1; // one flipped bit is refused by the checksum
    /// assert!(denavit::Model::from_bytes(&bytes).is_err());
    /// ```
    pub fn from_bytes(bytes: &[u8]) -> Result<Model> {
        let Some(rest) = bytes.strip_prefix(MAGIC) else {
            return Err(bad("not a denavit model (missing the DNVT header)"));
        };
        match rest.split_first() {
            Some((&VERSION, rest)) => {
                let Some((sum, body)) = rest.split_first_chunk::<4>() else {
                    return Err(bad("truncated in the header"));
                };
                if u32::from_le_bytes(*sum) != crc32(body) {
                    return Err(bad(
                        "checksum mismatch: the bytes were damaged or changed after to_bytes",
                    ));
                }
                let (parts, tail): (ModelParts, &[u8]) =
                    postcard::take_from_bytes(body).map_err(|e| bad(format!("corrupt: {e}")))?;
                if !tail.is_empty() {
                    return Err(bad(format!("{} trailing bytes", tail.len())));
                }
                // the same door as every model: validate, then resolve the typed joints
                Model::from_parts(parts)
            }
            Some((v, _)) => Err(bad(format!(
                "format version {v}, this denavit reads version {VERSION} (bytes from another denavit release: rebuild the model from its URDF or DH table)"
            ))),
            None => Err(bad("truncated after the header")),
        }
    }

    /// Check the invariants the algorithms index by: every per-joint vector has `dof` entries,
    /// `parents[i] < i` and `children` agrees with `parents`, frames and the end effector point at
    /// existing joints and frames, mimics at existing joints, axes are unit, limits ordered, every
    /// number finite where it must be. [`crate::ModelBuilder::build`] guarantees all of this; a
    /// model assembled by hand or decoded from bytes may not.
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] for a per-joint vector of the wrong length,
    /// [`Error::InvalidParameter`] naming any other broken invariant.
    ///
    /// # Example
    /// ```
    /// let m = denavit::models::ur5().unwrap();
    /// assert!(m.validate().is_ok());
    /// ```
    pub fn validate(&self) -> Result<()> {
        let n = self.dof();
        let sizes = [
            ("joint_types", self.joint_types.len()),
            ("joint_axes", self.joint_axes.len()),
            ("parents", self.parents.len()),
            ("joint_placements", self.joint_placements.len()),
            ("inertias", self.inertias.len()),
            ("lower_limits", self.lower_limits.len()),
            ("upper_limits", self.upper_limits.len()),
            ("velocity_limits", self.velocity_limits.len()),
            ("effort_limits", self.effort_limits.len()),
            ("armature", self.armature.len()),
            ("viscous_friction", self.viscous_friction.len()),
            ("coulomb_friction", self.coulomb_friction.len()),
            ("children", self.children.len()),
        ];
        for (what, len) in sizes {
            if len != n {
                return Err(Error::SizeMismatch {
                    what: what.into(),
                    expected: n,
                    got: len,
                });
            }
        }
        let mut children = vec![Vec::new(); n];
        for (i, p) in self.parents.iter().enumerate() {
            if let Some(p) = *p {
                if p >= i {
                    return Err(bad(format!(
                        "joint {i} has parent {p}, not an earlier joint"
                    )));
                }
                children[p].push(i);
            }
        }
        if children != self.children {
            return Err(bad("children do not match parents"));
        }
        for (i, a) in self.joint_axes.iter().enumerate() {
            if !a.iter().all(|x| x.is_finite()) || (a.norm() - 1.0).abs() > 1e-9 {
                return Err(bad(format!("axis of joint {i} is not a unit vector")));
            }
        }
        for i in 0..n {
            let (lo, hi) = (self.lower_limits[i], self.upper_limits[i]);
            if lo.is_nan() || hi.is_nan() || lo > hi {
                return Err(bad(format!("limits of joint {i} are not ordered")));
            }
            if self.velocity_limits[i].is_nan() || self.effort_limits[i].is_nan() {
                return Err(bad(format!("velocity/effort limit of joint {i} is NaN")));
            }
        }
        for i in 0..n {
            let what = format!("actuator of joint {i}");
            super::check_actuator_value(&what, self.armature[i])?;
            super::check_actuator_value(&what, self.viscous_friction[i])?;
            super::check_coulomb(&what, self.coulomb_friction[i])?;
            let (lo, hi) = (self.lower_limits[i], self.upper_limits[i]);
            if lo == f64::INFINITY || hi == f64::NEG_INFINITY {
                return Err(bad(format!("limits of joint {i} hold no value")));
            }
        }
        let se3_finite = |t: &crate::SE3| t.rot.iter().chain(t.trans.iter()).all(|x| x.is_finite());
        // A rigid placement: R^T R = I and det R = +1, to rounding (composed placements drift).
        let rigid = |t: &crate::SE3| {
            let r = &t.rot;
            (r.transpose() * r - nalgebra::Matrix3::identity()).amax() <= 1e-6
                && (r.determinant() - 1.0).abs() <= 1e-6
        };
        // As the builder: a moving body's rotational inertia is symmetric positive semi-definite.
        let physical = |i: &crate::Inertia| {
            let ic = i.inertia_com;
            let scale = ic.amax();
            scale == 0.0
                || ((ic - ic.transpose()).amax() <= 1e-9 * scale
                    && ic
                        .symmetric_eigenvalues()
                        .iter()
                        .all(|&e| e >= -1e-9 * scale))
        };
        let inertia_finite = |i: &crate::Inertia| {
            i.mass.is_finite()
                && i.mass >= 0.0
                && i.com
                    .iter()
                    .chain(i.inertia_com.iter())
                    .all(|x| x.is_finite())
        };
        if !self.joint_placements.iter().all(se3_finite) {
            return Err(bad("a joint placement is not finite"));
        }
        if !self.inertias.iter().all(inertia_finite) || !inertia_finite(&self.world_inertia) {
            return Err(bad("an inertia is not finite or has negative mass"));
        }
        if let Some(i) = self.joint_placements.iter().position(|t| !rigid(t)) {
            return Err(bad(format!(
                "the placement of joint {i} is not a rotation (R^T R != I or det R != 1)"
            )));
        }
        if let Some(i) = self.inertias.iter().position(|x| !physical(x)) {
            return Err(bad(format!(
                "the inertia of the body moved by joint {i} is not symmetric positive semi-definite"
            )));
        }
        if self.frames.is_empty() || self.end_effector >= self.frames.len() {
            return Err(bad("the end effector is not a frame"));
        }
        for f in &self.frames {
            if f.parent.is_some_and(|j| j >= n) || !se3_finite(&f.placement) || !rigid(&f.placement)
            {
                return Err(bad(format!(
                    "frame '{}' is attached to a missing joint, or its placement is not finite or not a rotation",
                    f.name
                )));
            }
        }
        for m in &self.mimics {
            if m.joint >= n || m.mimicked >= n {
                return Err(bad("a mimic names a missing joint"));
            }
        }
        if !self.gravity.iter().all(|x| x.is_finite()) {
            return Err(bad("gravity is not finite"));
        }
        if let Some(t) = &self.dh {
            if t.links.len() != n {
                return Err(bad("the DH table does not have one row per joint"));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    /// A model encodes as its parts (the derived `children` and typed joints are skipped), so
    /// `from_bytes` can decode the parts and send them through `Model::from_parts`.
    #[test]
    fn a_model_encodes_as_its_parts() {
        let m = crate::models::puma560().unwrap();
        let whole = postcard::to_allocvec(&m).unwrap();
        let parts = postcard::to_allocvec(&m.clone().into_parts()).unwrap();
        assert_eq!(whole, parts);
        assert_eq!(
            m.to_bytes().unwrap(),
            m.clone().into_parts().to_bytes().unwrap()
        );
    }
}
