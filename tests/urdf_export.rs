//! URDF export: DH -> URDF -> denavit and URDF -> denavit -> URDF -> denavit give the same
//! kinematics (every frame both models have) and the same bodies (spatial inertias in the same
//! joint frames, hence the same dynamics); roll-pitch-yaw extraction is exact near gimbal lock.

use denavit::algorithm::{forward_kinematics, update_frames};
use denavit::model::urdf;
use denavit::model::urdf_export::rpy_from_matrix;
use denavit::{models, Data, Model, SE3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, PI};

fn frames(model: &Model, q: &[f64]) -> Vec<(String, SE3)> {
    let mut d = Data::new(model);
    forward_kinematics(model, &mut d, q).unwrap();
    update_frames(model, &mut d);
    model
        .frames()
        .iter()
        .map(|f| f.name.clone())
        .zip(d.world_from_frame.iter().copied())
        .collect()
}

/// Same joints, same tree, same bodies; every common frame at the same place for random q.
fn assert_same(a: &Model, b: &Model, tol: f64) {
    assert_eq!(a.joint_names(), b.joint_names());
    assert_eq!(a.joint_types(), b.joint_types());
    assert_eq!(a.parents(), b.parents());
    for j in 0..a.dof() {
        assert!(
            (a.joint_axes()[j] - b.joint_axes()[j]).amax() < tol,
            "axis {j}"
        );
        assert!(
            a.joint_placements()[j].approx_eq(&b.joint_placements()[j], tol),
            "placement {j}"
        );
        let (ia, ib) = (a.inertias()[j].to_matrix(), b.inertias()[j].to_matrix());
        assert!(
            (ia - ib).amax() < tol * (1.0 + ia.amax()),
            "inertia of body {j}: {ia} vs {ib}"
        );
        for (x, y) in [
            (a.lower_limits()[j], b.lower_limits()[j]),
            (a.upper_limits()[j], b.upper_limits()[j]),
        ] {
            assert!(x == y || (x - y).abs() < tol, "limits of {j}: {x} vs {y}");
        }
        assert_eq!(a.velocity_limits()[j], b.velocity_limits()[j]);
        assert_eq!(a.effort_limits()[j], b.effort_limits()[j]);
    }
    assert_eq!(
        a.frames()[a.end_effector()].name,
        b.frames()[b.end_effector()].name,
        "end effector"
    );
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for _ in 0..20 {
        let q: Vec<f64> = (0..a.dof()).map(|_| rng.random_range(-PI..PI)).collect();
        let fa = frames(a, &q);
        let fb = frames(b, &q);
        let mut common = 0;
        for (name, ta) in &fa {
            if let Some((_, tb)) = fb.iter().find(|(n, _)| n == name) {
                assert!(ta.approx_eq(tb, tol), "frame {name}: {:?} vs {:?}", ta, tb);
                common += 1;
            }
        }
        assert_eq!(
            common,
            a.nframes(),
            "every frame of the original is in the copy"
        );
    }
}

#[test]
fn dh_robots_round_trip() {
    for m in [
        models::cartesian().unwrap(),
        models::elbow_spherical_wrist(0.4, 0.4, 0.35, 0.1).unwrap(),
        models::stanford().unwrap(),
        models::ur5().unwrap(),
        models::planar_2r(1.0, 0.7, 2.0, 1.0).unwrap(),
    ] {
        let xml = m.to_urdf().unwrap();
        let back = urdf::from_str(&xml).unwrap_or_else(|e| panic!("{}: {e}\n{xml}", m.name()));
        assert_eq!(back.name(), m.name());
        assert_same(&m, &back, 1e-13);
        assert!((back.total_mass() - m.total_mass()).abs() < 1e-12);
        // And once more: URDF -> denavit -> URDF is a fixed point of the text.
        let again = back.to_urdf().unwrap();
        let back2 = urdf::from_str(&again).unwrap();
        assert_same(&back, &back2, 1e-13);
    }
}

#[test]
fn dh_with_base_tool_and_modified_convention_round_trips() {
    use denavit::{DhConvention, DhLink, DhTable};
    use nalgebra::Matrix3;
    let mut t = DhTable::new(
        DhConvention::Modified,
        vec![
            DhLink::revolute(0.0, 0.0, 0.3, 0.1).with_inertia(
                1.0,
                [0.01, 0.02, 0.1],
                Matrix3::from_diagonal_element(0.01),
            ),
            DhLink::revolute(0.2, -FRAC_PI_2, 0.0, 0.0)
                .with_limits(-2.0, 2.0)
                .with_inertia(
                    2.0,
                    [0.1, 0.0, 0.0],
                    Matrix3::new(0.02, 0.001, 0.0, 0.001, 0.03, 0.002, 0.0, 0.002, 0.04),
                ),
            DhLink::prismatic(0.1, FRAC_PI_2, 0.05, 0.3)
                .with_limits(0.0, 0.5)
                .with_inertia(0.5, [0.0, 0.0, -0.1], Matrix3::from_diagonal_element(0.002)),
        ],
    );
    t.base = SE3::from_rpy_xyz([0.1, -0.2, 0.3], [0.5, -0.4, 1.0]);
    t.tool = SE3::from_rpy_xyz([0.0, FRAC_PI_2, 0.0], [0.0, 0.0, 0.12]);
    let m = t.to_model("mdh").unwrap();
    let xml = m.to_urdf().unwrap();
    assert!(
        xml.contains("<link name=\"world\"/>"),
        "a non-identity base needs a world root"
    );
    assert!(
        xml.contains("type=\"continuous\""),
        "unlimited revolute joint is continuous"
    );
    let back = urdf::from_str(&xml).unwrap();
    assert_same(&m, &back, 1e-13);
}

#[test]
fn puma_is_written_as_published_and_flagged_as_not_physical() {
    let m = models::puma560().unwrap();
    let xml = m.to_urdf().unwrap();
    assert!(xml.contains("zero mass with non-zero rotational inertia"));
    assert!(xml.contains("triangle inequality"));
    // The default reader takes it (with warnings) and gives the same model back ...
    let back = urdf::from_str(&xml).unwrap();
    assert_same(&m, &back, 1e-13);
    assert!(
        back.warnings()
            .iter()
            .any(|w| w.to_string().contains("joint1_body")),
        "{:?}",
        back.warnings()
    );
    // ... a strict reader refuses it and names the link.
    let strict = urdf::UrdfOptions {
        strict_inertia: true,
        ..Default::default()
    };
    let err = urdf::from_str_with(&xml, strict).unwrap_err().to_string();
    assert!(err.contains("joint1_body"), "{err}");
}

const TREE: &str = r#"<?xml version="1.0"?>
<robot name="tree &amp; co">
  <link name="base_link">
    <inertial><origin xyz="0 0 0.1"/><mass value="5"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <link name="torso">
    <inertial><origin xyz="0.01 0.02 0.3" rpy="0.3 -0.2 0.9"/><mass value="3"/><inertia ixx="0.05" ixy="0.001" ixz="-0.002" iyy="0.06" iyz="0.003" izz="0.04"/></inertial>
  </link>
  <link name="camera"/>
  <link name="arm_l"><inertial><origin xyz="0.2 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
  <link name="hand_l"><inertial><origin xyz="0 0 0.05" rpy="1.5707963267948966 0 0"/><mass value="0.4"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.0015"/></inertial></link>
  <link name="arm_r"><inertial><origin xyz="0.2 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
  <link name="slider"><inertial><origin xyz="0 0 0"/><mass value="0.2"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <joint name="waist" type="continuous">
    <parent link="base_link"/><child link="torso"/><origin xyz="0 0 0.5" rpy="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit effort="100" velocity="2"/>
  </joint>
  <joint name="cam_mount" type="fixed">
    <parent link="torso"/><child link="camera"/><origin xyz="0.1 0 0.6" rpy="0 1.5707963267948966 0.4"/>
  </joint>
  <joint name="shoulder_l" type="revolute">
    <parent link="torso"/><child link="arm_l"/><origin xyz="0 0.2 0.5" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0.6 0.8"/>
    <limit lower="-1.5" upper="2.5" effort="50" velocity="3"/>
  </joint>
  <joint name="wrist_l" type="revolute">
    <parent link="arm_l"/><child link="hand_l"/><origin xyz="0.4 0 0" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="5"/>
  </joint>
  <joint name="shoulder_r" type="revolute">
    <parent link="torso"/><child link="arm_r"/><origin xyz="0 -0.2 0.5" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="2.5" effort="50" velocity="3"/>
    <mimic joint="shoulder_l" multiplier="-1" offset="0.1"/>
  </joint>
  <joint name="telescope" type="prismatic">
    <parent link="arm_r"/><child link="slider"/><origin xyz="0.4 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.3" effort="20" velocity="0.5"/>
  </joint>
</robot>"#;

#[test]
fn branching_urdf_round_trips_with_names_mimic_and_limits() {
    let m = urdf::from_str(TREE).unwrap();
    let xml = m.to_urdf().unwrap();
    let back = urdf::from_str(&xml).unwrap_or_else(|e| panic!("{e}\n{xml}"));
    assert_eq!(back.name(), "tree & co");
    assert_same(&m, &back, 1e-13);
    assert_eq!(back.mimics(), m.mimics());
    assert!((back.world_inertia().to_matrix() - m.world_inertia().to_matrix()).amax() < 1e-13);
    // Link names survive (moving links are their joint frames; no invented names).
    assert_eq!(back.frame_names(), m.frame_names());
    assert!(!xml.contains("_body"), "{xml}");
    assert!(xml.contains("type=\"continuous\""));
}

#[test]
fn rpy_is_exact_near_and_at_gimbal_lock() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut pitches = vec![
        FRAC_PI_2,
        -FRAC_PI_2,
        FRAC_PI_2 - 1e-9,
        -FRAC_PI_2 + 1e-12,
        FRAC_PI_2 + 1e-7,
        0.0,
        PI,
    ];
    pitches.extend((0..200).map(|_| rng.random_range(-PI..PI)));
    for p in pitches {
        let r = SE3::from_rpy_xyz(
            [rng.random_range(-PI..PI), p, rng.random_range(-PI..PI)],
            [0.0; 3],
        )
        .rot;
        let rpy = rpy_from_matrix(&r);
        let back = SE3::from_rpy_xyz(rpy, [0.0; 3]).rot;
        assert!(
            (back - r).amax() < 2e-15,
            "pitch {p}: {:e}",
            (back - r).amax()
        );
        assert!(rpy[1].abs() <= FRAC_PI_2 + 1e-15);
    }
    // DH rotations are products of coordinate rotations: exact angles come out.
    let r = (SE3::rot_z(0.5) * SE3::rot_x(FRAC_PI_2)).rot;
    let [roll, pitch, yaw] = rpy_from_matrix(&r);
    assert!((roll - FRAC_PI_2).abs() < 1e-15 && pitch.abs() < 1e-15 && (yaw - 0.5).abs() < 1e-15);
}

/// The dynamics themselves: D(q) (CRBA) and RNEA torques at random (q, qdot, qddot) agree to
/// 1e-12 between every robot and its URDF copy (gravity carried over: URDF has none).
#[test]
fn round_trip_keeps_the_dynamics() {
    use denavit::algorithm::{crba, rnea};
    let tree = urdf::from_str(TREE).unwrap();
    for m in [
        models::cartesian().unwrap(),
        models::elbow_spherical_wrist(0.4, 0.4, 0.35, 0.1).unwrap(),
        models::puma560().unwrap(),
        models::stanford().unwrap(),
        models::ur5().unwrap(),
        models::planar_2r(1.0, 0.7, 2.0, 1.0).unwrap(),
        tree,
    ] {
        let mut back = urdf::from_str(&m.to_urdf().unwrap()).unwrap();
        back.set_gravity(m.gravity()).unwrap();
        let (mut da, mut db) = (Data::new(&m), Data::new(&back));
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let n = m.dof();
        for _ in 0..10 {
            let mut r = |s: f64| -> Vec<f64> { (0..n).map(|_| rng.random_range(-s..s)).collect() };
            let (q, v, a) = (r(PI), r(2.0), r(5.0));
            let ma = crba(&m, &mut da, &q).unwrap().clone();
            let mb = crba(&back, &mut db, &q).unwrap().clone();
            assert!(
                (&ma - &mb).amax() < 1e-12 * (1.0 + ma.amax()),
                "{}: D {ma} vs {mb}",
                m.name()
            );
            let ta = rnea(&m, &mut da, &q, &v, &a).unwrap().clone();
            let tb = rnea(&back, &mut db, &q, &v, &a).unwrap().clone();
            assert!(
                (&ta - &tb).amax() < 1e-12 * (1.0 + ta.amax()),
                "{}: tau {ta} vs {tb}",
                m.name()
            );
        }
    }
}
