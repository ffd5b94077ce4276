//! Spherical wrists: finding one on a frame's support ([`spherical_wrist`]) and the decoupled
//! wrist / elbow / shoulder description of a singular spherical-wrist arm (the wrist block `J22`
//! and the arm block `J11` of `J` at the wrist centre, `det J = det J11 det J22`).
//!
//! What does not live here: the SVD analysis ([`super::analysis`]), the report ([`super::report`]).

use super::report::{SingularityKind, SingularityNote, SphericalWrist};
use super::support_of;
use crate::data::Data;
use crate::model::{JointType, Model};
use nalgebra::{Matrix3, Vector3};

/// The spherical wrist of `frame`'s support at the current forward kinematics, if its support
/// has exactly six joints and the last three are revolute with axes meeting in one point
/// (within 1e-9 of the arm's size).
pub fn spherical_wrist(model: &Model, data: &Data, frame: usize) -> Option<SphericalWrist> {
    let s = support_of(model, frame);
    if s.len() != 6
        || s[3..]
            .iter()
            .any(|&j| model.joint_types[j] != JointType::Revolute)
    {
        return None;
    }
    let mut a = Matrix3::zeros();
    let mut b = Vector3::zeros();
    let mut lines = [(Vector3::zeros(), Vector3::zeros()); 3];
    let mut scale: f64 = 1e-3;
    for (k, &j) in s[3..].iter().enumerate() {
        let t = &data.world_from_joint[j];
        let z = (t.rot * model.joint_axes[j]).normalize();
        let o = t.trans;
        let p = Matrix3::identity() - z * z.transpose();
        a += p;
        b += p * o;
        lines[k] = (o, z);
        scale = scale.max(o.norm());
    }
    for &j in &s[..3] {
        scale = scale.max(data.world_from_joint[j].trans.norm());
    }
    // The three axes must not be parallel (then the normal matrix is rank 1).
    let c = a.try_inverse()? * b;
    let far = lines.iter().any(|(o, z)| {
        let d = c - o;
        (d - z * z.dot(&d)).norm() > 1e-9 * scale
    });
    if far {
        return None;
    }
    Some(SphericalWrist {
        arm: [s[0], s[1], s[2]],
        wrist: [s[3], s[4], s[5]],
        centre: c,
    })
}

fn smallest_singular_value3(m: &Matrix3<f64>) -> (f64, f64) {
    let sv = m.singular_values();
    (sv.max(), sv.min())
}
/// The kinds of a singular spherical-wrist arm, from the arm block `J11` and the wrist block
/// `J22` of `J` at the wrist centre. `rel` is the relative tolerance that made `J` singular.
pub(super) fn decoupled_kinds(
    model: &Model,
    data: &Data,
    frame: usize,
    w: &SphericalWrist,
    rel: f64,
) -> (Vec<SingularityKind>, Vec<SingularityNote>) {
    let _ = frame;
    let axis = |j: usize| {
        let t = &data.world_from_joint[j];
        (t.rot * model.joint_axes[j], t.trans, model.joint_types[j])
    };
    // Arm block: velocity of the wrist centre per unit arm-joint velocity.
    let mut j11 = Matrix3::zeros();
    for (c, &j) in w.arm.iter().enumerate() {
        let (z, o, ty) = axis(j);
        let col = match ty {
            JointType::Revolute => z.cross(&(w.centre - o)),
            JointType::Prismatic => z,
        };
        j11.set_column(c, &col);
    }
    let mut j22 = Matrix3::zeros();
    for (c, &j) in w.wrist.iter().enumerate() {
        j22.set_column(c, &axis(j).0);
    }
    let (amax, amin) = smallest_singular_value3(&j11);
    let (wmax, wmin) = smallest_singular_value3(&j22);
    // A block is singular when its own relative smallest singular value is within a generous
    // factor of the tolerance that made J singular (the blocks are scaled differently from J).
    let slack = (rel * 1e3).max(1e-9);
    let (arel, wrel) = (
        amin / amax.max(f64::MIN_POSITIVE),
        wmin / wmax.max(f64::MIN_POSITIVE),
    );
    let mut kinds = Vec::new();
    let mut notes = Vec::new();
    let left_null = |m: &Matrix3<f64>| -> Vector3<f64> {
        let svd = m.svd(true, false);
        let k = svd.singular_values.imin();
        let mut d: Vector3<f64> = svd
            .u
            .map(|u| u.column(k).into_owned())
            .unwrap_or_else(Vector3::zeros);
        if d[d.iamax()] < 0.0 {
            d = -d;
        }
        d
    };
    let wrist_sing = wrel <= slack;
    let mut arm_sing = arel <= slack;
    if !wrist_sing && !arm_sing {
        // J is singular but neither block clearly: take the closer one.
        arm_sing = arel <= wrel;
    }
    if wrist_sing || (!arm_sing) {
        kinds.push(SingularityKind::Wrist);
        let z: Vec<Vector3<f64>> = w.wrist.iter().map(|&j| axis(j).0.normalize()).collect();
        let (a, b) = [(0, 1), (1, 2), (0, 2)]
            .into_iter()
            .min_by(|p, q| {
                z[p.0]
                    .cross(&z[p.1])
                    .norm()
                    .total_cmp(&z[q.0].cross(&z[q.1]).norm())
            })
            .unwrap_or((0, 2));
        notes.push(SingularityNote::Wrist {
            joints: [w.wrist[a], w.wrist[b]],
            axis: z[a],
            lost: left_null(&j22),
        });
    }
    if arm_sing {
        let m32 = nalgebra::Matrix3x2::from_columns(&[
            j11.column(1).into_owned(),
            j11.column(2).into_owned(),
        ]);
        let sv = m32.singular_values();
        let elbow = sv.min() <= slack * amax.max(f64::MIN_POSITIVE);
        kinds.push(if elbow {
            SingularityKind::Elbow
        } else {
            SingularityKind::Shoulder
        });
        let lost = left_null(&j11);
        notes.push(if elbow {
            SingularityNote::Elbow { lost }
        } else {
            SingularityNote::Shoulder {
                joints: [w.arm[0], w.arm[1]],
                lost,
            }
        });
        if elbow {
            // Also on the shoulder surface? The first column in the span of the other two
            // is then not informative; check whether the wrist centre moves with joint 1 at all.
            if j11.column(0).norm() <= slack * amax.max(f64::MIN_POSITIVE) {
                kinds.push(SingularityKind::Shoulder);
            }
        }
    }
    (kinds, notes)
}
