//! Actuator terms (armature, viscous and Coulomb friction) and wrenches at named frames: the
//! Puma 560 with the Toolbox's motors against the rigid model plus the Toolbox's formulas written
//! out here, ABA inverting RNEA with friction, a massless chain made solvable by armature, the
//! DH file keys, URDF `<dynamics>`, serialisation, and `tau = ID - J^T w` against the frame
//! Jacobians.

use denavit::algorithm::wrench::{aba_with_frame_wrenches, rnea_with_frame_wrenches, FrameWrench};
use denavit::algorithm::{self, actuator, Reference};
use denavit::model::{urdf, FrameKind, JointType, ModelBuilder};
use denavit::{models, Data, DhTable, Error, Force, Inertia, Model, SE3};
use nalgebra::{DMatrix, DVector, Matrix3, Matrix6xX, Vector3};

const JM: [f64; 6] = [200e-6, 200e-6, 200e-6, 33e-6, 33e-6, 33e-6];
const G: [f64; 6] = [-62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686];
const B: [f64; 6] = [1.48e-3, 0.817e-3, 1.38e-3, 71.2e-6, 82.6e-6, 36.7e-6];
const TC: [[f64; 2]; 6] = [
    [0.395, -0.435],
    [0.126, -0.071],
    [0.132, -0.105],
    [11.2e-3, -16.9e-3],
    [9.26e-3, -14.5e-3],
    [3.96e-3, -10.5e-3],
];

fn close(a: &[f64], b: &[f64], tol: f64, what: &str) {
    let scale = b.iter().fold(1e-300f64, |m, x| m.max(x.abs()));
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= tol * scale,
            "{what}[{k}]: {x} vs {y} (scale {scale})"
        );
    }
}

/// The Toolbox's friction torque (the negative of its `Link.friction`) for the Puma's joints.
fn toolbox_friction(v: &[f64]) -> Vec<f64> {
    (0..6)
        .map(|i| {
            let c = if v[i] > 0.0 {
                TC[i][0]
            } else if v[i] < 0.0 {
                TC[i][1]
            } else {
                0.0
            };
            B[i] * G[i] * G[i] * v[i] + G[i].abs() * c
        })
        .collect()
}

#[test]
fn puma_with_motors_is_the_rigid_puma_plus_the_toolbox_terms() {
    let rigid = models::puma560().unwrap();
    let motors = models::puma560_with_motors().unwrap();
    let (mut dr, mut dm) = (Data::new(&rigid), Data::new(&motors));
    let q = [0.1, 0.2, -0.3, 0.4, 0.5, 0.6];
    for v in [
        [0.5, -0.3, 0.2, -0.7, 0.1, -0.4],
        [0.0, 1.0, -1.0, 0.0, 2.0, -0.1],
    ] {
        let a = [0.3, 0.1, -0.2, 0.5, -0.4, 0.2];
        let fr = toolbox_friction(&v);
        let base = algorithm::rnea(&rigid, &mut dr, &q, &v, &a)
            .unwrap()
            .clone();
        let expect: Vec<f64> = (0..6)
            .map(|i| base[i] + JM[i] * G[i] * G[i] * a[i] + fr[i])
            .collect();
        let tau = algorithm::rnea(&motors, &mut dm, &q, &v, &a)
            .unwrap()
            .clone();
        close(tau.as_slice(), &expect, 1e-14, "rne");
        let ddq = algorithm::aba(&motors, &mut dm, &q, &v, tau.as_slice()).unwrap();
        close(ddq.as_slice(), &a, 1e-12, "aba(rnea)");
        let h = algorithm::nonlinear_effects(&rigid, &mut dr, &q, &v)
            .unwrap()
            .clone();
        let h_m = algorithm::nonlinear_effects(&motors, &mut dm, &q, &v).unwrap();
        let expect_h: Vec<f64> = (0..6).map(|i| h[i] + fr[i]).collect();
        close(h_m.as_slice(), &expect_h, 1e-14, "nle");
    }
    let m_r = algorithm::crba(&rigid, &mut dr, &q).unwrap().clone();
    let m_m = algorithm::crba(&motors, &mut dm, &q).unwrap().clone();
    let expect = m_r
        + DMatrix::from_diagonal(&DVector::from_iterator(
            6,
            (0..6).map(|i| JM[i] * G[i] * G[i]),
        ));
    close(m_m.as_slice(), expect.as_slice(), 1e-15, "inertia");
    // gravity stays rigid
    let g_r = algorithm::gravity_torques(&rigid, &mut dr, &q)
        .unwrap()
        .clone();
    let g_m = algorithm::gravity_torques(&motors, &mut dm, &q).unwrap();
    close(g_m.as_slice(), g_r.as_slice(), 0.0, "gravity");
}

#[test]
fn actuator_terms_and_their_derivatives() {
    let m = models::puma560_with_motors().unwrap();
    assert!(m.has_actuators() && !models::puma560().unwrap().has_actuators());
    for i in 0..6 {
        assert_eq!(actuator::friction_torque(&m, i, 0.0), 0.0, "no stiction");
        let h = 1e-6;
        let (v, a) = (0.3, -0.2);
        let dv = (actuator::actuator_torque(&m, i, v + h, a)
            - actuator::actuator_torque(&m, i, v - h, a))
            / (2.0 * h);
        let da = (actuator::actuator_torque(&m, i, v, a + h)
            - actuator::actuator_torque(&m, i, v, a - h))
            / (2.0 * h);
        let (mut dtv, mut dta) = (DMatrix::zeros(6, 6), DMatrix::zeros(6, 6));
        actuator::add_actuator_derivatives(&m, &mut dtv, &mut dta);
        assert!((dtv[(i, i)] - dv).abs() < 1e-8 * dv.abs().max(1.0));
        assert!((dta[(i, i)] - da).abs() < 1e-8 * da.abs().max(1.0));
    }
    let mut tau = vec![1.0; 6];
    actuator::add_actuator_torques(&m, Some(&[-1.0; 6]), None, &mut tau);
    for (i, t) in tau.iter().enumerate() {
        let expect = 1.0 - B[i] * G[i] * G[i] + G[i].abs() * TC[i][1];
        assert!((t - expect).abs() < 1e-12);
    }
}

#[test]
fn armature_makes_a_massless_chain_solvable() {
    let mut b = ModelBuilder::new("rotor");
    let j = b
        .add_joint(
            "j",
            None,
            SE3::identity(),
            JointType::Revolute,
            Vector3::z(),
            None,
        )
        .unwrap();
    b.add_frame("tip", Some(j), SE3::identity(), FrameKind::Tool)
        .unwrap();
    let rigid = b.clone().build().unwrap();
    let mut d = Data::new(&rigid);
    assert!(matches!(
        algorithm::aba(&rigid, &mut d, &[0.0], &[0.0], &[1.0]),
        Err(Error::NotPositiveDefinite { .. })
    ));
    b.set_joint_actuator(j, 0.5, 0.2, [0.1, -0.3]).unwrap();
    let m = b.build().unwrap();
    // J qdd + B v + Tc(sign v) = tau: qdd = (1 - 0.2 * 2 - 0.1) / 0.5
    let qdd = algorithm::aba(&m, &mut d, &[0.0], &[2.0], &[1.0]).unwrap()[0];
    assert!((qdd - 1.0).abs() < 1e-15);
}

#[test]
fn actuator_values_are_checked() {
    let mut m = models::ur5().unwrap();
    for bad in [-1.0, 1e12] {
        assert!(matches!(
            m.set_armature(&[bad; 6]),
            Err(Error::InvalidParameter { .. })
        ));
    }
    for bad in [-1.0, f64::NAN, f64::INFINITY, 1e12] {
        assert!(m.set_armature(&[bad; 6]).is_err());
        assert!(m.set_viscous_friction(&[bad; 6]).is_err());
    }
    assert!(matches!(
        m.set_armature(&[0.1; 5]),
        Err(Error::SizeMismatch { .. })
    ));
    assert!(
        m.set_coulomb_friction(&[[0.1, 0.2]; 6]).is_err(),
        "tau_minus > 0"
    );
    assert!(
        m.set_coulomb_friction(&[[-0.1, -0.2]; 6]).is_err(),
        "tau_plus < 0"
    );
    m.set_coulomb_friction(&[[0.1, -0.2]; 6]).unwrap();
    // the bytes keep the actuators, and a decoded model with bad ones is refused
    m.set_armature(&[0.25; 6]).unwrap();
    let back = Model::from_bytes(&m.to_bytes().unwrap()).unwrap();
    assert_eq!(back, m);
    let mut bad = m.clone().into_parts();
    bad.armature[2] = -1.0;
    assert!(Model::from_bytes(&bad.to_bytes().unwrap()).is_err());
    assert!(Model::from_parts(bad.clone()).is_err());
    bad.armature[2] = 0.0;
    bad.armature.pop();
    assert!(Model::from_bytes(&bad.to_bytes().unwrap()).is_err());
    assert!(Model::from_parts(bad).is_err());
}

#[test]
fn dh_file_motor_keys() {
    let toml = r#"
angle_unit = "rad"
[[link]]
a = 1.0
alpha = 0.0
d = 0.0
theta = 0.0
mass = 1.0
com = [-0.5, 0.0, 0.0]
motor_inertia = 2e-4
gear_ratio = -50.0
viscous_friction = 1e-3
coulomb_friction = 0.2
[[link]]
a = 1.0
alpha = 0.0
d = 0.0
theta = 0.0
mass = 1.0
coulomb_friction = [0.3, -0.1]
gear_ratio = 10.0
"#;
    let (t, _) = DhTable::from_toml_str(toml).unwrap();
    let m = t.to_model("two").unwrap();
    assert_eq!(m.armature(), vec![2e-4 * 2500.0, 0.0]);
    assert_eq!(m.viscous_friction(), vec![1e-3 * 2500.0, 0.0]);
    assert_eq!(m.coulomb_friction(), vec![[10.0, -10.0], [3.0, -1.0]]);
    let bad = toml.replace("[0.3, -0.1]", "[0.3, 0.1]");
    let (t, _) = DhTable::from_toml_str(&bad).unwrap();
    assert!(matches!(t.to_model("two"), Err(Error::DhTable { .. })));
}

const URDF: &str = r#"<robot name="r">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0.2 0 0"/><mass value="2"/>
    <inertia ixx="0.01" iyy="0.02" izz="0.03" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0.1 0 0"/><mass value="1"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/>
    <dynamics damping="0.7" friction="0.25"/></joint>
  <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.4 0 0"/><axis xyz="0 0 1"/><dynamics damping="0.1"/></joint>
</robot>"#;

#[test]
fn urdf_dynamics_only_when_asked_and_exported() {
    let plain = urdf::from_str(URDF).unwrap();
    assert!(!plain.has_actuators());
    let opts = urdf::UrdfOptions {
        friction: true,
        ..Default::default()
    };
    let m = urdf::from_str_with(URDF, opts).unwrap();
    assert_eq!(m.viscous_friction(), vec![0.7, 0.1]);
    assert_eq!(m.coulomb_friction(), vec![[0.25, -0.25], [0.0, 0.0]]);
    let (q, v, a) = ([0.3, -0.2], [-1.5, 2.0], [0.4, 0.1]);
    let (mut dp, mut dm) = (Data::new(&plain), Data::new(&m));
    let base = algorithm::rnea(&plain, &mut dp, &q, &v, &a)
        .unwrap()
        .clone();
    let tau = algorithm::rnea(&m, &mut dm, &q, &v, &a).unwrap();
    close(
        tau.as_slice(),
        &[base[0] + 0.7 * -1.5 - 0.25, base[1] + 0.1 * 2.0],
        1e-14,
        "urdf friction",
    );
    let back = urdf::from_str_with(&m.to_urdf().unwrap(), opts).unwrap();
    assert_eq!(back.viscous_friction(), m.viscous_friction());
    assert_eq!(back.coulomb_friction(), m.coulomb_friction());
    let neg = URDF.replace("damping=\"0.7\"", "damping=\"-0.7\"");
    assert!(urdf::from_str(&neg).is_ok());
    assert!(matches!(
        urdf::from_str_with(&neg, opts),
        Err(Error::Urdf { .. })
    ));
}

fn branching() -> Model {
    // a small tree with an off-axis joint and a frame away from its joint
    let mut b = ModelBuilder::new("tree");
    let rot = SE3::rot_x(0.3) * SE3::translation(0.1, 0.2, 0.3);
    let j0 = b
        .add_joint(
            "j0",
            None,
            rot,
            JointType::Revolute,
            Vector3::new(0.0, 0.0, 1.0),
            None,
        )
        .unwrap();
    let j1 = b
        .add_joint(
            "j1",
            Some(j0),
            SE3::translation(0.5, 0.0, 0.0),
            JointType::Revolute,
            Vector3::new(1.0, 1.0, 0.0),
            None,
        )
        .unwrap();
    let j2 = b
        .add_joint(
            "j2",
            Some(j0),
            SE3::rot_y(0.4),
            JointType::Prismatic,
            Vector3::new(0.0, 1.0, 0.0),
            None,
        )
        .unwrap();
    for (j, m) in [(j0, 1.0), (j1, 2.0), (j2, 0.5)] {
        b.add_inertia(
            j,
            Inertia::new(
                m,
                Vector3::new(0.1, -0.05, 0.2),
                Matrix3::from_diagonal(&Vector3::new(0.02, 0.03, 0.04)),
            ),
        );
        b.set_joint_actuator(j, 0.01 * m, 0.3, [0.2, -0.1]).unwrap();
    }
    b.add_frame(
        "tip1",
        Some(j1),
        SE3::rot_z(0.7) * SE3::translation(0.3, -0.1, 0.05),
        FrameKind::Tool,
    )
    .unwrap();
    b.add_frame(
        "tip2",
        Some(j2),
        SE3::translation(0.0, 0.2, 0.1),
        FrameKind::Tool,
    )
    .unwrap();
    b.build().unwrap()
}

#[test]
fn frame_wrenches_are_minus_j_transpose_w() {
    for model in [
        branching(),
        models::puma560_with_motors().unwrap(),
        models::stanford().unwrap(),
    ] {
        let n = model.dof();
        let mut d = Data::new(&model);
        let q: Vec<f64> = (0..n).map(|i| 0.3 + 0.2 * i as f64).collect();
        let v: Vec<f64> = (0..n).map(|i| 0.5 - 0.3 * i as f64).collect();
        let a: Vec<f64> = (0..n).map(|i| -0.2 + 0.1 * i as f64).collect();
        let base = algorithm::rnea(&model, &mut d, &q, &v, &a).unwrap().clone();
        let frames: Vec<usize> = model
            .frames()
            .iter()
            .enumerate()
            .filter(|(_, f)| f.parent.is_some())
            .map(|(k, _)| k)
            .rev()
            .take(2)
            .collect();
        for reference in [Reference::World, Reference::Local, Reference::Spatial] {
            let ws: Vec<FrameWrench> = frames
                .iter()
                .enumerate()
                .map(|(k, &f)| FrameWrench {
                    frame: f,
                    wrench: Force::new(
                        Vector3::new(1.0 + k as f64, -2.0, 3.0),
                        Vector3::new(0.5, 0.2 * k as f64, -0.4),
                    ),
                })
                .collect();
            let mut expect = base.clone();
            let mut j = Matrix6xX::zeros(n);
            for w in &ws {
                algorithm::frame_jacobian(&model, &mut d, &q, w.frame, reference, &mut j).unwrap();
                expect -= j.transpose() * w.wrench.to_vector();
            }
            let tau = rnea_with_frame_wrenches(&model, &mut d, &q, &v, &a, &ws, reference, None)
                .unwrap()
                .clone();
            close(
                tau.as_slice(),
                expect.as_slice(),
                1e-13,
                &format!("{} {reference:?}", model.name()),
            );
            let back = aba_with_frame_wrenches(
                &model,
                &mut d,
                &q,
                &v,
                tau.as_slice(),
                &ws,
                reference,
                None,
            )
            .unwrap();
            close(back.as_slice(), &a, 1e-10, "aba with wrenches");
        }
    }
}

#[test]
fn frame_wrench_errors() {
    let m = models::puma560().unwrap();
    let mut d = Data::new(&m);
    let z = [0.0; 6];
    let w = FrameWrench {
        frame: 99,
        wrench: Force::zero(),
    };
    assert!(
        rnea_with_frame_wrenches(&m, &mut d, &z, &z, &z, &[w], Reference::World, None).is_err()
    );
    let w = FrameWrench {
        frame: m.frame_index("tool").unwrap(),
        wrench: Force::new(Vector3::new(f64::NAN, 0.0, 0.0), Vector3::zeros()),
    };
    assert!(matches!(
        aba_with_frame_wrenches(&m, &mut d, &z, &z, &z, &[w], Reference::World, None),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        m.frame_index("tol"),
        Err(Error::UnknownFrame { .. })
    ));
}
