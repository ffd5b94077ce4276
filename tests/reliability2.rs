//! Reliability, second round (Rust side): lazily sized workspaces, fallible allocation, the
//! checksum and the physical checks of `validate`, and `to_urdf` over hostile names.

use denavit::algorithm::{crba, forward_kinematics};
use denavit::{Data, Error, FrameKind, Inertia, JointType, Model, ModelBuilder, SE3};
use nalgebra::{Matrix3, Vector3};

fn chain(names: &[&str], limits: Option<(f64, f64)>) -> Model {
    let mut b = ModelBuilder::new("chain");
    let mut parent = None;
    for (i, name) in names.iter().enumerate() {
        let kind = if i % 2 == 0 {
            JointType::Revolute
        } else {
            JointType::Prismatic
        };
        let j = b
            .add_joint(
                name,
                parent,
                SE3::from_rpy_xyz([0.1, 0.2 * i as f64, 0.3], [0.1, 0.0, 0.2]),
                kind,
                Vector3::new(0.0, 0.2, 1.0),
                limits,
            )
            .unwrap();
        b.add_inertia(
            j,
            Inertia::new(
                1.0,
                Vector3::new(0.05, 0.0, 0.0),
                Matrix3::from_diagonal(&Vector3::new(0.1, 0.2, 0.25)),
            ),
        );
        b.add_frame(
            &format!("{name} frame"),
            Some(j),
            SE3::identity(),
            FrameKind::Link,
        )
        .unwrap();
        parent = Some(j);
    }
    b.build().unwrap()
}

#[test]
fn large_models_get_their_n_by_n_buffers_on_first_use_only() {
    let names: Vec<String> = (0..1500).map(|i| format!("j{i}")).collect();
    let refs: Vec<&str> = names.iter().map(|s| s.as_str()).collect();
    let m = chain(&refs, None);
    let mut d = Data::new(&m);
    assert_eq!(
        d.mass_matrix.nrows(),
        0,
        "n x n buffers are not allocated up front"
    );
    forward_kinematics(&m, &mut d, &vec![0.1; 1500]).unwrap();
    let dm = crba(&m, &mut d, &vec![0.1; 1500]).unwrap();
    assert_eq!(dm.shape(), (1500, 1500));
    // D is symmetric with a positive diagonal (independent of how it was sized)
    assert!((dm - dm.transpose()).amax() < 1e-12 && (0..1500).all(|i| dm[(i, i)] > 0.0));
    // small models keep the eager sizing
    let small = chain(&["a", "b"], None);
    assert_eq!(Data::new(&small).mass_matrix.shape(), (2, 2));
}

#[test]
fn impossible_allocations_are_errors_with_the_size() {
    let e = denavit::error::try_zeroed::<f64>(usize::MAX / 4, || "test buffer".into()).unwrap_err();
    assert!(
        matches!(
            e,
            Error::OutOfMemory {
                bytes: usize::MAX,
                ..
            }
        ),
        "{e:?}"
    );
    let e = denavit::error::try_zeroed::<f64>(1 << 60, || "test buffer".into()).unwrap_err();
    assert!(
        e.to_string().starts_with("test buffer: cannot allocate"),
        "{e}"
    );
}

#[test]
fn validate_refuses_placements_that_are_not_rotations_and_indefinite_inertias() {
    let good = chain(&["a", "b"], Some((-1.0, 1.0)));
    good.validate().unwrap();
    let mut m = good.clone().into_parts();
    m.joint_placements[1].rot[(0, 0)] *= 1.5;
    assert!(Model::from_parts(m)
        .unwrap_err()
        .to_string()
        .contains("not a rotation"));
    let mut m = good.clone().into_parts();
    m.joint_placements[0].rot = -m.joint_placements[0].rot; // orthogonal, det -1: a reflection
    assert!(Model::from_parts(m)
        .unwrap_err()
        .to_string()
        .contains("not a rotation"));
    let mut m = good.clone().into_parts();
    m.inertias[1].inertia_com[(2, 2)] = -1.0;
    assert!(Model::from_parts(m.clone())
        .unwrap_err()
        .to_string()
        .contains("positive semi-definite"));
    // and the bytes of such a model are refused on the way back
    let bytes = m.to_bytes().unwrap();
    assert!(Model::from_bytes(&bytes).is_err());
    // a flipped bit anywhere after the header fails the checksum
    let mut bytes = good.to_bytes().unwrap();
    let k = bytes.len() / 2;
    bytes[k] ^= 0x10;
    assert!(Model::from_bytes(&bytes)
        .unwrap_err()
        .to_string()
        .contains("checksum"));
}

#[test]
fn to_urdf_round_trips_hostile_names() {
    for name in [
        "x--->",
        "a---b",
        "-",
        "q\"u'o",
        "<&>",
        "]]>",
        "<!--",
        "tab\tnl\ncr\r",
        "ünï ✓",
    ] {
        let second = format!("{name}2");
        let m = chain(&[name, &second], Some((-1.0, 1.5)));
        let xml = m.to_urdf().unwrap();
        let back =
            denavit::model::urdf::from_str(&xml).unwrap_or_else(|e| panic!("{name:?}: {e}\n{xml}"));
        assert_eq!(back.joint_names(), m.joint_names(), "{name:?}");
        assert_eq!(back.lower_limits(), m.lower_limits());
        let q = [0.3, 0.1];
        let (mut d0, mut d1) = (Data::new(&m), Data::new(&back));
        forward_kinematics(&m, &mut d0, &q).unwrap();
        forward_kinematics(&back, &mut d1, &q).unwrap();
        assert!((d0.world_from_joint[1].trans - d1.world_from_joint[1].trans).amax() < 1e-12);
    }
    // a control character cannot be written; a locked joint at 0 is refused, not made unlimited
    assert!(chain(&["bell\u{7}"], None)
        .to_urdf()
        .unwrap_err()
        .to_string()
        .contains("U+0007"));
    // nor a non-character (the urdf_export fuzz target found U+FFFF in a robot name)
    assert!(chain(&["x-\u{FFFF}Y"], None)
        .to_urdf()
        .unwrap_err()
        .to_string()
        .contains("non-character U+FFFF"));
    assert!(chain(&["a"], Some((0.0, 0.0)))
        .to_urdf()
        .unwrap_err()
        .to_string()
        .contains("locked joint"));
}

#[test]
fn empty_joint_ranges_are_refused() {
    for lim in [
        (f64::INFINITY, f64::INFINITY),
        (f64::NEG_INFINITY, f64::NEG_INFINITY),
    ] {
        let mut b = ModelBuilder::new("r");
        let e = b
            .add_joint(
                "j",
                None,
                SE3::identity(),
                JointType::Revolute,
                Vector3::z(),
                Some(lim),
            )
            .unwrap_err();
        assert!(e.to_string().contains("holds no value"), "{e}");
    }
}

/// A two-link arm whose numbers come from DTD entities, in content-free attribute values.
const DTD_ARM: &str = r#"<?xml version="1.0"?>
<!-- an arm whose dimensions are entities -->
<!DOCTYPE robot [
  <!-- lengths, m -->
  <!ENTITY l "0.5">
  <!ENTITY half "0.25">
  <!ENTITY up "0 0 &l;">
  <!ENTITY name "arm &amp; &#34;co&#34;">
  <!ELEMENT robot ANY>
  <!ATTLIST joint type CDATA #REQUIRED>
]>
<robot name="&name;">
  <link name="base"/>
  <link name="upper"><inertial><origin xyz="0 0 &half;"/><mass value="1"/>
    <inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <origin xyz="&up;"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"#;

#[test]
fn a_urdf_with_an_internal_dtd_subset_loads_with_its_entities_expanded() {
    let m = denavit::model::urdf::from_str(DTD_ARM).unwrap();
    assert_eq!(m.name(), "arm & \"co\"");
    assert_eq!(m.dof(), 1);
    // the same robot written out without the DTD
    let plain = DTD_ARM
        .split_once("]>")
        .unwrap()
        .1
        .replace("&name;", "arm &amp; &#34;co&#34;")
        .replace("&half;", "0.25")
        .replace("&up;", "0 0 0.5");
    let want = denavit::model::urdf::from_str(&plain).unwrap();
    assert_eq!(m.joint_placements(), want.joint_placements());
    assert_eq!(m.joint_placements()[0].trans, Vector3::new(0.0, 0.0, 0.5));
    assert_eq!(m.dof(), want.dof());
    // line numbers in messages still count the DTD's lines
    let bad = DTD_ARM.replace(r#"<mass value="1"/>"#, r#"<mass value="&l;x"/>"#);
    let msg = denavit::model::urdf::from_str(&bad)
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("mass value=\"0.5x\"") && msg.contains("(line 14)"),
        "{msg}"
    );
}

#[test]
fn dtd_constructs_that_cannot_be_supported_are_refused_by_name() {
    let robot = r#"<robot name="r"><link name="&x;"/></robot>"#;
    for (subset, needle) in [
        (
            r#"<!ENTITY x SYSTEM "file:///etc/passwd">"#,
            "external entities are never read",
        ),
        (
            r#"<!ENTITY x PUBLIC "-//x" "http://example.com/x">"#,
            "external entities are never read",
        ),
        (r#"<!ENTITY % p "a"> <!ENTITY x "b">"#, "parameter entities"),
        (r#"<!ENTITY x "b"> %p;"#, "parameter entity references"),
        (r#"<!ENTITY x "&x;">"#, "refers to itself"),
        (r#"<!ENTITY x "&y;"> <!ENTITY y "&x;">"#, "refers to itself"),
        (r#"<!ENTITY y "b">"#, "the entity '&x;' is not declared"),
        (r#"<!ENTITY x "a<b">"#, "cannot contain"),
        (
            r#"<!ENTITY x "b"> <!ATTLIST link name CDATA "a">"#,
            "attribute defaults",
        ),
        (r#"<!ENTITY x "b"> junk"#, "unexpected text"),
    ] {
        let xml = format!("<!DOCTYPE robot [ {subset} ]>{robot}");
        let e = denavit::model::urdf::from_str(&xml).unwrap_err();
        let msg = e.to_string();
        assert!(matches!(e, Error::Urdf { .. }), "{subset}: {msg}");
        assert!(
            msg.contains("<!DOCTYPE>") && msg.contains(needle),
            "{subset}: {msg}"
        );
    }
    // an external subset is not read; an entity only it could declare is named as such
    let xml = format!(r#"<!DOCTYPE robot SYSTEM "robot.dtd">{robot}"#);
    let msg = denavit::model::urdf::from_str(&xml)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("'robot.dtd' is never read"), "{msg}");
    let ok = r#"<!DOCTYPE robot SYSTEM "robot.dtd"><robot name="r"><link name="a"/></robot>"#;
    assert_eq!(denavit::model::urdf::from_str(ok).unwrap().name(), "r");
}

#[test]
fn entity_bombs_are_refused_before_they_are_built() {
    // billion laughs: 10^9 copies of "lol" (3 GB) from 1 KB; and a variant that expands to
    // nothing but references (10^9 of them, no bytes)
    for (leaf, needle) in [("lol", "entity bomb"), ("", "entity bomb")] {
        let mut subset = format!(r#"<!ENTITY lol0 "{leaf}">"#);
        for i in 1..10 {
            let refs = format!("&lol{};", i - 1).repeat(10);
            subset += &format!(r#"<!ENTITY lol{i} "{refs}">"#);
        }
        for place in [
            r#"<robot name="&lol9;"><link name="a"/></robot>"#,
            r#"<robot name="r"><link name="a">&lol9;</link></robot>"#,
        ] {
            let xml = format!("<!DOCTYPE robot [{subset}]>{place}");
            let msg = denavit::model::urdf::from_str(&xml)
                .unwrap_err()
                .to_string();
            assert!(msg.contains(needle), "{msg}");
        }
    }
    // a modest amplification is fine: 100 x "0.5" from one entity
    let xml = format!(
        r#"<!DOCTYPE robot [<!ENTITY a "0.5 "><!ENTITY b "{}">]><robot name="&b;"><link name="a"><!-- &c; --></link></robot>"#,
        "&a;".repeat(100)
    );
    assert_eq!(
        denavit::model::urdf::from_str(&xml).unwrap().name(),
        "0.5 ".repeat(100)
    );
}
