//! Frame Jacobians, their time derivatives and analytic Jacobians against central finite
//! differences of forward kinematics, on the built-in DH robots and on a branching URDF tree.

use denavit::algorithm::{
    analytic_jacobian, forward_kinematics, frame_jacobian, frame_jacobian_dot, frame_placement,
    EulerConvention, Reference,
};
use denavit::{models, Data, Error, Model};
use nalgebra::{Matrix3, Matrix4, Matrix6xX, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A branching tree with arbitrary (non-unit-coordinate) axes, a prismatic joint, fixed joints
/// and a tool on each branch.
const TREE_URDF: &str = r#"<?xml version="1.0"?>
<robot name="tree">
  <link name="base"/>
  <link name="torso"/>
  <link name="l1"/><link name="l2"/><link name="ltool"/>
  <link name="r1"/><link name="r2"/><link name="r3"/><link name="rtool"/>
  <joint name="waist" type="revolute">
    <parent link="base"/><child link="torso"/>
    <origin xyz="0.1 0 0.3" rpy="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <joint name="l_shoulder" type="revolute">
    <parent link="torso"/><child link="l1"/>
    <origin xyz="0 0.2 0.1" rpy="0.3 -0.2 0.1"/><axis xyz="0.6 0 0.8"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <joint name="l_slide" type="prismatic">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0.3 0 0" rpy="0 0.5 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.5" effort="1" velocity="1"/>
  </joint>
  <joint name="l_fixed" type="fixed">
    <parent link="l2"/><child link="ltool"/><origin xyz="0.05 0.02 0.1" rpy="0.1 0.2 0.3"/>
  </joint>
  <joint name="r_shoulder" type="continuous">
    <parent link="torso"/><child link="r1"/>
    <origin xyz="0 -0.2 0.1" rpy="-0.3 0 0"/><axis xyz="1 0 0"/>
  </joint>
  <joint name="r_elbow" type="revolute">
    <parent link="r1"/><child link="r2"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/><axis xyz="0 0.8 -0.6"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <joint name="r_wrist" type="revolute">
    <parent link="r2"/><child link="r3"/>
    <origin xyz="0.02 0 -0.25" rpy="0.4 0.1 -0.2"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <joint name="r_fixed" type="fixed">
    <parent link="r3"/><child link="rtool"/><origin xyz="0.1 0 0.05" rpy="0 0 0"/>
  </joint>
</robot>"#;

fn tree() -> Model {
    denavit::model::urdf::from_str(TREE_URDF).unwrap()
}

fn robots() -> Vec<Model> {
    vec![
        models::cartesian().unwrap(),
        models::elbow_spherical_wrist(0.4, 0.45, 0.3, 0.12).unwrap(),
        models::puma560().unwrap(),
        models::stanford().unwrap(),
        models::ur5().unwrap(),
        models::planar_2r(1.0, 0.7, 1.0, 1.0).unwrap(),
        tree(),
    ]
}

fn homog(model: &Model, q: &[f64], frame: usize) -> Matrix4<f64> {
    let mut d = Data::new(model);
    forward_kinematics(model, &mut d, q).unwrap();
    frame_placement(model, &d, frame).to_homogeneous()
}

fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    // The skew part of m (m is skew up to O(h^2)).
    0.5 * Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    )
}

/// The twist of `frame` per unit velocity of joint `j`, by central differences of the
/// homogeneous transform T: world = (dp/dt, vee(dR R^T)), local = T^-1 dT, spatial = dT T^-1.
fn fd_column(model: &Model, q: &[f64], frame: usize, j: usize, reference: Reference) -> [f64; 6] {
    let h = 1e-6;
    let mut qp = q.to_vec();
    let mut qm = q.to_vec();
    qp[j] += h;
    qm[j] -= h;
    let dt = (homog(model, &qp, frame) - homog(model, &qm, frame)) / (2.0 * h);
    let t = homog(model, q, frame);
    let tinv = t.try_inverse().unwrap();
    let (v, w) = match reference {
        Reference::World => {
            let r = t.fixed_view::<3, 3>(0, 0).into_owned();
            let dr = dt.fixed_view::<3, 3>(0, 0).into_owned();
            (
                dt.fixed_view::<3, 1>(0, 3).into_owned(),
                vee(&(dr * r.transpose())),
            )
        }
        Reference::Local => {
            let m = tinv * dt;
            (
                m.fixed_view::<3, 1>(0, 3).into_owned(),
                vee(&m.fixed_view::<3, 3>(0, 0).into_owned()),
            )
        }
        Reference::Spatial => {
            let m = dt * tinv;
            (
                m.fixed_view::<3, 1>(0, 3).into_owned(),
                vee(&m.fixed_view::<3, 3>(0, 0).into_owned()),
            )
        }
    };
    [v.x, v.y, v.z, w.x, w.y, w.z]
}

fn random_q(model: &Model, rng: &mut ChaCha8Rng) -> Vec<f64> {
    (0..model.dof())
        .map(|i| {
            let lo = model.lower_limits()[i].max(-3.0);
            let hi = model.upper_limits()[i].min(3.0);
            rng.random_range(lo..hi)
        })
        .collect()
}

const REFS: [Reference; 3] = [Reference::World, Reference::Local, Reference::Spatial];

#[test]
fn every_column_matches_finite_differences_in_all_references() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for model in robots() {
        let mut data = Data::new(&model);
        let mut jac = Matrix6xX::zeros(model.dof());
        for _ in 0..4 {
            let q = random_q(&model, &mut rng);
            for frame in 0..model.nframes() {
                for r in REFS {
                    frame_jacobian(&model, &mut data, &q, frame, r, &mut jac).unwrap();
                    for j in 0..model.dof() {
                        let fd = fd_column(&model, &q, frame, j, r);
                        for row in 0..6 {
                            let err = (jac[(row, j)] - fd[row]).abs();
                            assert!(
                                err < 1e-7,
                                "{} frame {} ({:?}) column {j} row {row}: {} vs FD {} (q = {q:?})",
                                model.name(),
                                model.frames()[frame].name,
                                r,
                                jac[(row, j)],
                                fd[row]
                            );
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn columns_outside_the_support_are_exactly_zero() {
    let model = tree();
    let mut data = Data::new(&model);
    let mut jac = Matrix6xX::zeros(model.dof());
    let q = [0.3, -0.4, 0.2, 0.5, -0.6, 0.7];
    let ltool = model.frame_index("ltool").unwrap();
    let rtool = model.frame_index("rtool").unwrap();
    let left: Vec<usize> = ["waist", "l_shoulder", "l_slide"]
        .iter()
        .map(|n| model.joint_index(n).unwrap())
        .collect();
    for r in REFS {
        frame_jacobian(&model, &mut data, &q, ltool, r, &mut jac).unwrap();
        for j in 0..model.dof() {
            let norm = jac.column(j).norm();
            if left.contains(&j) {
                assert!(norm > 1e-3, "left joint {j} should move ltool");
            } else {
                assert_eq!(norm, 0.0, "right joint {j} cannot move ltool");
            }
        }
        frame_jacobian(&model, &mut data, &q, rtool, r, &mut jac).unwrap();
        for &j in &left[1..] {
            assert_eq!(jac.column(j).norm(), 0.0);
        }
    }
    // A frame on the world (the base link) never moves.
    let base = model.frame_index("base").unwrap();
    frame_jacobian(&model, &mut data, &q, base, Reference::World, &mut jac).unwrap();
    assert_eq!(jac.amax(), 0.0);
}

#[test]
fn jacobian_dot_matches_finite_differences_of_the_jacobian() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    for model in robots() {
        let n = model.dof();
        let mut data = Data::new(&model);
        let (mut jp, mut jm, mut jd) = (
            Matrix6xX::zeros(n),
            Matrix6xX::zeros(n),
            Matrix6xX::zeros(n),
        );
        for _ in 0..4 {
            let q = random_q(&model, &mut rng);
            let qdot: Vec<f64> = (0..n).map(|_| rng.random_range(-1.5..1.5)).collect();
            let h = 1e-6;
            let qp: Vec<f64> = q.iter().zip(&qdot).map(|(a, b)| a + h * b).collect();
            let qm: Vec<f64> = q.iter().zip(&qdot).map(|(a, b)| a - h * b).collect();
            for frame in 0..model.nframes() {
                for r in REFS {
                    frame_jacobian(&model, &mut data, &qp, frame, r, &mut jp).unwrap();
                    frame_jacobian(&model, &mut data, &qm, frame, r, &mut jm).unwrap();
                    frame_jacobian_dot(&model, &mut data, &q, &qdot, frame, r, &mut jd).unwrap();
                    let fd = (&jp - &jm) / (2.0 * h);
                    let err = (&jd - &fd).amax();
                    assert!(
                        err < 1e-7,
                        "{} frame {} {:?}: Jdot error {err:e}\n{jd}\n{fd}",
                        model.name(),
                        model.frames()[frame].name,
                        r
                    );
                }
            }
        }
    }
}

#[test]
fn world_jacobian_times_qdot_is_the_frame_velocity() {
    // p(q + h qdot) - p(q - h qdot) over 2h = J_world qdot: a whole-matrix check on top of the columns.
    let model = models::puma560().unwrap();
    let mut data = Data::new(&model);
    let mut jac = Matrix6xX::zeros(6);
    let q = [0.1, -0.7, 0.4, 1.1, -0.5, 0.9];
    let qdot = nalgebra::DVector::from_vec(vec![0.3, -0.2, 0.5, 1.0, -0.7, 0.4]);
    frame_jacobian(
        &model,
        &mut data,
        &q,
        model.end_effector(),
        Reference::World,
        &mut jac,
    )
    .unwrap();
    let v = &jac * &qdot;
    let h = 1e-6;
    let qp: Vec<f64> = q.iter().zip(qdot.iter()).map(|(a, b)| a + h * b).collect();
    let qm: Vec<f64> = q.iter().zip(qdot.iter()).map(|(a, b)| a - h * b).collect();
    let dp = (homog(&model, &qp, model.end_effector()) - homog(&model, &qm, model.end_effector()))
        / (2.0 * h);
    for k in 0..3 {
        assert!((v[k] - dp[(k, 3)]).abs() < 1e-8);
    }
}

#[test]
fn analytic_jacobian_matches_finite_differences_of_the_angles() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    for conv in [EulerConvention::Rpy, EulerConvention::Zyz] {
        for model in [models::puma560().unwrap(), models::ur5().unwrap(), tree()] {
            let mut data = Data::new(&model);
            let mut ja = Matrix6xX::zeros(model.dof());
            let frame = model.end_effector();
            for _ in 0..5 {
                let q = random_q(&model, &mut rng);
                let phi = analytic_jacobian(&model, &mut data, &q, frame, conv, &mut ja).unwrap();
                let t = homog(&model, &q, frame);
                let r = t.fixed_view::<3, 3>(0, 0).into_owned();
                // The angles reproduce the rotation.
                assert!((conv.rotation(&phi) - r).amax() < 1e-12);
                for j in 0..model.dof() {
                    let h = 1e-6;
                    let mut qp = q.clone();
                    let mut qm = q.clone();
                    qp[j] += h;
                    qm[j] -= h;
                    let rot = |qq: &[f64]| {
                        homog(&model, qq, frame)
                            .fixed_view::<3, 3>(0, 0)
                            .into_owned()
                    };
                    let (ap, am) = (conv.angles(&rot(&qp)), conv.angles(&rot(&qm)));
                    for k in 0..3 {
                        let mut d = ap[k] - am[k];
                        // unwrap across +-pi
                        d -=
                            (d / (2.0 * std::f64::consts::PI)).round() * 2.0 * std::f64::consts::PI;
                        let fd = d / (2.0 * h);
                        assert!(
                            (ja[(3 + k, j)] - fd).abs() < 1e-6,
                            "{} {:?} col {j} angle {k}: {} vs {fd}",
                            model.name(),
                            conv,
                            ja[(3 + k, j)]
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn analytic_jacobian_reports_representation_singularities() {
    // The PPP arm's tool has R = [[0,0,1],[0,-1,0],[1,0,0]] everywhere: pitch = -pi/2 in rpy
    // (R[2][0] = 1), so the rpy rates are undefined; ZYZ has b = pi/2 there and works.
    let model = models::cartesian().unwrap();
    let mut data = Data::new(&model);
    let mut ja = Matrix6xX::zeros(3);
    let err = analytic_jacobian(
        &model,
        &mut data,
        &[0.2, 0.3, 0.4],
        model.end_effector(),
        EulerConvention::Rpy,
        &mut ja,
    );
    match err {
        Err(Error::Numerical { message, .. }) => assert!(message.contains("gimbal"), "{message}"),
        other => panic!("expected a representation singularity error, got {other:?}"),
    }
    let phi = analytic_jacobian(
        &model,
        &mut data,
        &[0.2, 0.3, 0.4],
        model.end_effector(),
        EulerConvention::Zyz,
        &mut ja,
    )
    .unwrap();
    assert!((phi[1] - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    // A translating arm: the angle rows are zero, the position rows are the permutation x=d3, y=d2, z=d1.
    assert!(ja.rows(3, 3).amax() < 1e-15);
    assert!(
        (ja[(0, 2)] - 1.0).abs() < 1e-15
            && (ja[(1, 1)] - 1.0).abs() < 1e-15
            && (ja[(2, 0)] - 1.0).abs() < 1e-15
    );
    // ZYZ is singular at the planar arm (its z axis never tilts: b = 0).
    let planar = models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
    let mut d2 = Data::new(&planar);
    let mut j2 = Matrix6xX::zeros(2);
    assert!(matches!(
        analytic_jacobian(
            &planar,
            &mut d2,
            &[0.3, 0.2],
            planar.end_effector(),
            EulerConvention::Zyz,
            &mut j2
        ),
        Err(Error::Numerical { .. })
    ));
}

#[test]
fn bad_inputs_are_errors_not_panics() {
    let model = models::puma560().unwrap();
    let mut data = Data::new(&model);
    let mut jac = Matrix6xX::zeros(6);
    assert!(matches!(
        frame_jacobian(&model, &mut data, &[0.0; 5], 0, Reference::World, &mut jac),
        Err(Error::SizeMismatch { .. })
    ));
    assert!(matches!(
        frame_jacobian(
            &model,
            &mut data,
            &[0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0],
            0,
            Reference::World,
            &mut jac
        ),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        frame_jacobian(
            &model,
            &mut data,
            &[0.0; 6],
            999,
            Reference::World,
            &mut jac
        ),
        Err(Error::InvalidParameter { .. })
    ));
    let mut small = Matrix6xX::zeros(4);
    assert!(matches!(
        frame_jacobian(
            &model,
            &mut data,
            &[0.0; 6],
            0,
            Reference::World,
            &mut small
        ),
        Err(Error::SizeMismatch { .. })
    ));
    assert!(matches!(
        frame_jacobian_dot(
            &model,
            &mut data,
            &[0.0; 6],
            &[0.0; 3],
            0,
            Reference::World,
            &mut jac
        ),
        Err(Error::SizeMismatch { .. })
    ));
    assert!(Reference::parse("bogus").is_err());
    assert_eq!(
        Reference::parse("LOCAL_WORLD_ALIGNED").unwrap(),
        Reference::World
    );
    assert_eq!(Reference::parse("local").unwrap(), Reference::Local);
    assert_eq!(Reference::parse("spatial").unwrap(), Reference::Spatial);
}
