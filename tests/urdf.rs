//! URDF loading: tree structure, frames, joint types, limits, inertia merging, mimic, errors;
//! and DH table files.

use denavit::algorithm::{forward_kinematics, update_frames};
use denavit::model::{dh::DhTable, urdf};
use denavit::{Data, Error, JointType, SE3};
use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use std::path::Path;

fn fixture(name: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/data")
            .join(name),
    )
    .unwrap()
}

fn pose(xyz: [f64; 3], rpy: [f64; 3]) -> SE3 {
    SE3::new(
        *Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]).matrix(),
        Vector3::from(xyz),
    )
}

fn rot(axis: [f64; 3], angle: f64) -> SE3 {
    SE3::rotation(&Unit::new_normalize(Vector3::from(axis)), angle)
}

#[test]
fn branching_tree_structure_and_fk() {
    let m = urdf::from_str(&fixture("urdf/branching.urdf")).unwrap();
    assert_eq!(
        m.joint_names(),
        [
            "torso_yaw",
            "left_shoulder",
            "left_elbow",
            "right_shoulder",
            "right_slide"
        ]
    );
    assert_eq!(m.parents(), [None, Some(0), Some(1), Some(0), Some(3)]);
    assert_eq!(m.joint_types()[4], JointType::Prismatic);
    assert!(
        m.lower_limits()[1].is_infinite() && m.upper_limits()[1].is_infinite(),
        "continuous joint is unlimited"
    );
    assert_eq!((m.lower_limits()[4], m.upper_limits()[4]), (0.0, 0.3));
    assert_eq!(m.velocity_limits()[0], 3.0);
    assert_eq!(m.effort_limits()[0], 50.0);
    assert_eq!(m.mimics().len(), 1);
    assert_eq!(
        (
            m.mimics()[0].joint,
            m.mimics()[0].mimicked,
            m.mimics()[0].multiplier,
            m.mimics()[0].offset
        ),
        (2, 1, 0.5, 0.1)
    );
    let names = m.frame_names();
    for l in [
        "world_base",
        "torso",
        "left_upper",
        "left_lower",
        "right_upper",
        "right_slider",
        "sensor",
    ] {
        assert!(names.contains(&l.to_string()), "{l}");
    }

    // FK by hand: compose URDF origins and joint motions explicitly.
    let q = [0.3, -0.7, 0.4, 1.1, 0.2];
    let mut d = Data::new(&m);
    forward_kinematics(&m, &mut d, &q).unwrap();
    update_frames(&m, &mut d);
    let get = |n: &str| d.world_from_frame[m.frame_index(n).unwrap()];
    let torso = pose([0.0, 0.0, 0.1], [0.0; 3]) * rot([0.0, 0.0, 1.0], q[0]);
    let lu = torso * pose([0.0, 0.2, 0.4], [0.0, 0.5, 0.0]) * rot([0.0, 1.0, 0.0], q[1]);
    let ll = lu * pose([0.2, 0.0, 0.0], [0.0; 3]) * rot([1.0, 1.0, 0.0], q[2]);
    let ru = torso * pose([0.0, -0.2, 0.4], [0.0, -0.5, 0.2]) * rot([0.0, 1.0, 0.0], q[3]);
    let rs = ru * pose([0.2 + q[4], 0.0, 0.0], [0.0; 3]);
    let sensor = torso * pose([0.05, 0.0, 0.5], [0.0, 0.0, 1.0]);
    for (n, e) in [
        ("torso", torso),
        ("left_upper", lu),
        ("left_lower", ll),
        ("right_upper", ru),
        ("right_slider", rs),
        ("sensor", sensor),
    ] {
        assert!(get(n).approx_eq(&e, 1e-12), "{n}: {:?} vs {:?}", get(n), e);
    }
    assert!(get("world_base").approx_eq(&SE3::identity(), 0.0));
}

#[test]
fn inertias_merge_fixed_links_and_rotate_inertial_origins() {
    let m = urdf::from_str(&fixture("urdf/branching.urdf")).unwrap();
    // Torso body = torso link (rotated inertial origin) + sensor welded by a fixed joint.
    let r = *Rotation3::from_euler_angles(0.3, 0.0, 0.0).matrix();
    let torso_ic = r * Matrix3::from_diagonal(&Vector3::new(0.02, 0.03, 0.04)) * r.transpose();
    let torso_c = Vector3::new(0.0, 0.0, 0.2);
    let s_place = pose([0.05, 0.0, 0.5], [0.0, 0.0, 1.0]);
    let s_c = s_place.act_point(&Vector3::new(0.0, 0.01, 0.0));
    let s_ic = s_place.rot * Matrix3::identity() * 1e-4 * s_place.rot.transpose();
    let mass = 2.0 + 0.2;
    let c = (torso_c * 2.0 + s_c * 0.2) / mass;
    // Parallel-axis theorem written out: I = sum(Ic_k + m_k (|r|^2 1 - r r^T)).
    let pa =
        |m: f64, r: Vector3<f64>| m * (Matrix3::identity() * r.norm_squared() - r * r.transpose());
    let ic = torso_ic + s_ic + pa(2.0, torso_c - c) + pa(0.2, s_c - c);
    let got = m.inertias()[0];
    assert!((got.mass - mass).abs() < 1e-14);
    assert!((got.com - c).amax() < 1e-14);
    assert!((got.inertia_com - ic).amax() < 1e-14);
    // The root link is welded to the world and kept apart.
    assert_eq!(m.world_inertia().mass, 5.0);
    assert!((m.total_mass() - (2.2 + 1.0 + 0.5 + 1.0 + 0.3)).abs() < 1e-12);
}

fn wrap(body: &str) -> String {
    format!("<robot name='t'><link name='a'/><link name='b'/><link name='c'/>{body}</robot>")
}

fn joint(name: &str, kind: &str, parent: &str, child: &str) -> String {
    format!("<joint name='{name}' type='{kind}'><parent link='{parent}'/><child link='{child}'/><axis xyz='0 0 1'/><limit lower='-1' upper='1' effort='1' velocity='1'/></joint>")
}

#[test]
fn malformed_urdfs_are_named_errors() {
    let cases: Vec<(String, &str)> = vec![
        ("<robot name='t'><link name='a'>".into(), "document"),
        (wrap(&(joint("j1", "revolute", "a", "b") + &joint("j2", "floating", "b", "c"))), "floating"),
        (wrap(&(joint("j1", "revolute", "a", "b") + &joint("j2", "planar", "b", "c"))), "planar"),
        (wrap(&(joint("j1", "revolute", "a", "b") + &joint("j1", "revolute", "b", "c"))), "defined twice"),
        (wrap(&(joint("j1", "revolute", "a", "b") + &joint("j2", "revolute", "b", "zz"))), "child link 'zz' does not exist"),
        (wrap(&(joint("j1", "revolute", "a", "b") + &joint("j2", "revolute", "a", "b"))), "already the child"),
        (wrap(&joint("j1", "revolute", "a", "a")), "both its parent and its child"),
        (wrap(&joint("j1", "revolute", "a", "b")), "2 root links"),
        (wrap(&(joint("j1", "revolute", "a", "b") + &joint("j2", "revolute", "b", "c") + &joint("j3", "revolute", "c", "b"))), "already the child"),
        ("<robot name='t'><link name='a'/><link name='a'/></robot>".into(), "defined twice"),
        (
            "<robot name='t'><link name='a'><inertial><mass value='-1'/><inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial></link></robot>".into(),
            "negative",
        ),
    ];
    for (xml, needle) in cases {
        match urdf::from_str(&xml) {
            Err(e @ (Error::Urdf { .. } | Error::UnsupportedJoint { .. })) => {
                assert!(e.to_string().contains(needle), "{needle}: {e}")
            }
            other => panic!("expected an error containing '{needle}', got {other:?}"),
        }
    }
    // A cycle with no root at all.
    let cyc = "<robot name='t'><link name='a'/><link name='b'/>".to_string()
        + &joint("j1", "revolute", "a", "b")
        + &joint("j2", "revolute", "b", "a")
        + "</robot>";
    assert!(urdf::from_str(&cyc)
        .unwrap_err()
        .to_string()
        .contains("cycle"));
}

#[test]
fn inconsistent_inertia_is_a_warning_or_a_strict_error() {
    let xml = "<robot name='t'><link name='a'/><link name='b'><inertial><mass value='1'/>\
               <inertia ixx='1' ixy='0' ixz='0' iyy='0.1' iyz='0' izz='0.1'/></inertial></link>"
        .to_string()
        + &joint("j", "revolute", "a", "b")
        + "</robot>";
    let m = urdf::from_str(&xml).unwrap();
    assert!(
        m.warnings()
            .iter()
            .map(|w| w.to_string())
            .any(|w| w.contains("triangle inequality") && w.contains("link 'b'")),
        "{:?}",
        m.warnings()
    );
    let strict = urdf::from_str_with(
        &xml,
        urdf::UrdfOptions {
            strict_inertia: true,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(
        strict.to_string().contains("triangle inequality"),
        "{strict}"
    );
}

#[test]
fn dh_files_in_toml_and_json_agree() {
    let (t1, meta1) = DhTable::from_toml_str(&fixture("dh/puma_like.toml")).unwrap();
    let (t2, meta2) = DhTable::from_json_str(&fixture("dh/puma_like.json")).unwrap();
    assert_eq!(meta1.name.as_deref(), Some("puma_like"));
    assert_eq!(meta1, meta2);
    assert_eq!(t1.links.len(), 3);
    for (a, b) in t1.links.iter().zip(&t2.links) {
        assert!((a.alpha - b.alpha).abs() < 1e-15 && (a.a - b.a).abs() < 1e-15 && a.mass == b.mass);
        assert_eq!(a.limits.is_some(), b.limits.is_some());
    }
    assert!((t1.links[0].limits.unwrap().1 - 160f64.to_radians()).abs() < 1e-15);
    assert_eq!(t1.links[1].inertia[(1, 1)], 0.524);
    assert!((t1.tool.trans.z - 0.1).abs() < 1e-15);
}

#[test]
fn bad_dh_files_are_named_errors() {
    let cases = [
        (
            "[[link]]\na=0\nalpha=0\nd=0\ntheta=0\n",
            "angle_unit is required",
        ),
        (
            "angle_unit='grad'\n[[link]]\na=0\nalpha=0\nd=0\ntheta=0\n",
            "grad",
        ),
        ("angle_unit='deg'\n", "no [[link]]"),
        (
            "angle_unit='deg'\n[[link]]\na=0\nalpha=0\nd=0\ntheta=0\njoint='spherical'\n",
            "spherical",
        ),
        (
            "angle_unit='deg'\n[[link]]\na=0\nalpha=0\nd=0\ntheta=0\nalhpa=3\n",
            "alhpa",
        ),
        ("angle_unit='deg'\n[[link]]\na=0\nalpha=0\nd=0\n", "theta"),
        (
            "angle_unit='deg'\nconvention='weird'\n[[link]]\na=0\nalpha=0\nd=0\ntheta=0\n",
            "weird",
        ),
        (
            "angle_unit='deg'\n[[link]]\na=0\nalpha=0\nd=0\ntheta=0\ninertia=[1,2]\n",
            "inertia needs 6",
        ),
        ("this is not toml =", "TOML"),
    ];
    for (text, needle) in cases {
        match DhTable::from_toml_str(text) {
            Err(e @ Error::DhTable { .. }) => {
                assert!(e.to_string().contains(needle), "{needle}: {e}")
            }
            other => panic!("expected DH error with '{needle}', got {other:?}"),
        }
    }
    let (t, _) =
        DhTable::from_toml_str("angle_unit='rad'\n[[link]]\na=0\nalpha=0\nd=0\ntheta=0\nmass=-1\n")
            .unwrap();
    assert!(matches!(
        t.to_model("x"),
        Err(Error::InvalidParameter { .. })
    ));
}

#[test]
fn default_end_effector_is_on_the_deepest_joint() {
    // The world-fixed sensor-like link comes last in the document but must not be chosen.
    let xml = "<robot name='t'><link name='a'/><link name='b'/><link name='c'/><link name='tip'/><link name='stand'/>".to_string()
        + &joint("j1", "revolute", "a", "b")
        + &joint("j2", "revolute", "b", "c")
        + "<joint name='f' type='fixed'><parent link='c'/><child link='tip'/></joint>"
        + "<joint name='g' type='fixed'><parent link='a'/><child link='stand'/></joint></robot>";
    let m = urdf::from_str(&xml).unwrap();
    assert_eq!(m.frames()[m.end_effector()].name, "tip");
    let b = urdf::from_str(&fixture("urdf/branching.urdf")).unwrap();
    // left_elbow and right_slide are both at depth 3: ties go to the last frame added.
    assert_eq!(b.frames()[b.end_effector()].name, "right_slider");
}
