//! Property tests (proptest) on random kinematic trees: FK composition, Jacobian vs finite
//! differences, rnea == D a + C v + g, aba(rnea(a)) == a, and the lossless byte round trip.

use denavit::algorithm::{
    aba, coriolis_matrix, crba, forward_kinematics, frame_jacobian, gravity_torques, rnea,
    update_frames, Reference,
};
use denavit::{Data, FrameKind, Inertia, JointType, Model, ModelBuilder, SE3};
use nalgebra::{DVector, Matrix3, Matrix6xX, Vector3};
use proptest::prelude::*;

/// (parent choice in [0, 1), prismatic?, xyz, rpy, axis, mass) per joint.
type JointSpec = (f64, bool, [f64; 3], [f64; 3], [f64; 3], f64);

fn joint_spec() -> impl Strategy<Value = JointSpec> {
    let c = -1.0f64..1.0;
    (
        0.0f64..1.0,
        prop::bool::weighted(0.3),
        [c.clone(), c.clone(), c.clone()],
        [-3.0f64..3.0, -3.0f64..3.0, -3.0f64..3.0],
        [c.clone(), c.clone(), 0.2f64..1.0],
        0.1f64..3.0,
    )
}

fn tree(specs: &[JointSpec]) -> Model {
    let mut b = ModelBuilder::new("random");
    for (i, (pc, prism, xyz, rpy, axis, m)) in specs.iter().enumerate() {
        let parent = if i == 0 {
            None
        } else {
            Some(((pc * i as f64) as usize).min(i - 1))
        };
        let jt = if *prism {
            JointType::Prismatic
        } else {
            JointType::Revolute
        };
        let j = b
            .add_joint(
                &format!("j{i}"),
                parent,
                SE3::from_rpy_xyz(*rpy, *xyz),
                jt,
                Vector3::from(*axis),
                None,
            )
            .unwrap();
        let com = Vector3::new(0.1 * xyz[1], 0.1 * xyz[2], 0.1 * xyz[0]);
        b.add_inertia(
            j,
            Inertia::new(
                *m,
                com,
                Matrix3::from_diagonal(&Vector3::new(0.1, 0.12, 0.15)),
            ),
        );
        b.add_frame(
            &format!("f{i}"),
            Some(j),
            SE3::translation(0.1, 0.2, 0.3),
            FrameKind::Link,
        )
        .unwrap();
    }
    b.build().unwrap()
}

fn arb_case() -> impl Strategy<Value = (Vec<JointSpec>, Vec<f64>, Vec<f64>, Vec<f64>)> {
    prop::collection::vec(joint_spec(), 1..7).prop_flat_map(|specs| {
        let n = specs.len();
        let v = || prop::collection::vec(-1.5f64..1.5, n);
        (Just(specs), v(), v(), v())
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn jacobian_matches_finite_differences((specs, q, _, _) in arb_case()) {
        let m = tree(&specs);
        let n = m.dof();
        let mut d = Data::new(&m);
        let f = m.frames().len() - 1;
        let mut j = Matrix6xX::zeros(n);
        frame_jacobian(&m, &mut d, &q, f, Reference::World, &mut j).unwrap();
        let pos = |d: &mut Data, q: &[f64]| {
            forward_kinematics(&m, d, q).unwrap();
            update_frames(&m, d);
            d.world_from_frame[f].trans
        };
        let h = 1e-6;
        for i in 0..n {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[i] += h;
            qm[i] -= h;
            let dp = (pos(&mut d, &qp) - pos(&mut d, &qm)) / (2.0 * h);
            prop_assert!((j.fixed_view::<3, 1>(0, i) - dp).amax() < 1e-6, "column {i}: {} vs {dp}", j.column(i));
        }
    }

    #[test]
    fn rnea_is_d_a_plus_c_v_plus_g_and_aba_inverts_it((specs, q, v, a) in arb_case()) {
        let m = tree(&specs);
        let mut d = Data::new(&m);
        let tau = rnea(&m, &mut d, &q, &v, &a).unwrap().clone();
        let dm = crba(&m, &mut d, &q).unwrap().clone();
        let c = coriolis_matrix(&m, &mut d, &q, &v).unwrap().clone();
        let g = gravity_torques(&m, &mut d, &q).unwrap().clone();
        let rhs = &dm * DVector::from_column_slice(&a) + &c * DVector::from_column_slice(&v) + g;
        let scale = 1.0 + tau.amax();
        prop_assert!((&tau - &rhs).amax() < 1e-9 * scale, "{tau} vs {rhs}");
        let ddq = aba(&m, &mut d, &q, &v, tau.as_slice()).unwrap();
        let err = (ddq - DVector::from_column_slice(&a)).amax();
        prop_assert!(err < 1e-7 * (1.0 + a.iter().fold(0.0f64, |x, y| x.max(y.abs()))), "aba error {err}");
    }

    #[test]
    fn model_bytes_round_trip_exactly((specs, q, _, _) in arb_case()) {
        let mut p = tree(&specs).into_parts();
        p.lower_limits[0] = f64::NEG_INFINITY;
        let m = Model::from_parts(p).unwrap();
        let back = Model::from_bytes(&m.to_bytes().unwrap()).unwrap();
        prop_assert_eq!(&back, &m);
        let (mut d1, mut d2) = (Data::new(&m), Data::new(&back));
        forward_kinematics(&m, &mut d1, &q).unwrap();
        forward_kinematics(&back, &mut d2, &q).unwrap();
        prop_assert_eq!(d1.world_from_joint, d2.world_from_joint);
    }

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..256)) {
        // with a valid checksum, so the bytes reach the decoder and `validate`
        let mut b = b"DNVT\x03".to_vec();
        b.extend_from_slice(&crc32(&bytes).to_le_bytes());
        b.extend_from_slice(&bytes);
        if let Ok(m) = Model::from_bytes(&b) {
            let mut d = Data::new(&m);
            let _ = forward_kinematics(&m, &mut d, &vec![0.0; m.dof()]);
        }
    }
}

/// CRC-32 (IEEE), written again here from its definition (the model bytes' checksum).
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = 0xFFFF_FFFFu32;
    for &b in bytes {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 == 1 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    crc ^ 0xFFFF_FFFF
}

#[test]
fn crc32_matches_the_standard_check_value() {
    // the CRC-32 check value of "123456789" (every CRC catalogue lists 0xCBF43926)
    assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    let m = denavit::models::puma560().unwrap();
    let bytes = m.to_bytes().unwrap();
    assert_eq!(&bytes[..5], b"DNVT\x03");
    assert_eq!(
        u32::from_le_bytes(bytes[5..9].try_into().unwrap()),
        crc32(&bytes[9..])
    );
}
