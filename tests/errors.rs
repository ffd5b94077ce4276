//! The Rust side of the bad-input catalogue: each case checks the exact `Error` variant and
//! that its message names the problem. URDF and DH fixtures are shared with
//! tests/python/test_errors.py (tests/data/urdf/{bad,odd}, tests/data/dh/bad).

use denavit::algorithm::{aba, crba, forward_kinematics, frame_jacobian, rnea, Reference};
use denavit::model::urdf::{self, UrdfOptions};
use denavit::{models, Data, DhLink, DhTable, Error, Model, ModelBuilder};
use nalgebra::{Matrix3, Matrix6xX, Vector3};

fn data_path(rel: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(rel)
}

fn bad_urdf(name: &str) -> Error {
    let path = data_path(&format!("urdf/bad/{name}.urdf"));
    match urdf::from_file(&path) {
        Ok(_) => panic!("{name} loaded"),
        Err(e) => e,
    }
}

fn is_urdf(e: &Error) -> bool {
    matches!(e, Error::Urdf { .. })
}

#[test]
fn urdf_catalogue() {
    let cases: &[(&str, fn(&Error) -> bool, &str)] = &[
        ("malformed_xml", is_urdf, "document"),
        ("not_xml", is_urdf, "document"),
        ("no_links", is_urdf, "has no links"),
        (
            "missing_parent_link",
            is_urdf,
            "parent link 'ghost' does not exist",
        ),
        (
            "missing_child_link",
            is_urdf,
            "child link 'ghost' does not exist",
        ),
        ("duplicate_link", is_urdf, "link 'base': is defined twice"),
        ("duplicate_joint", is_urdf, "joint 'j1': is defined twice"),
        ("cycle", is_urdf, "cycle"),
        ("two_parents", is_urdf, "already the child of joint 'j1'"),
        ("two_roots", is_urdf, "2 root links (base, other)"),
        ("self_parent", is_urdf, "both its parent and its child"),
        (
            "floating_joint",
            |e| matches!(e, Error::UnsupportedJoint { name, kind } if name == "free" && kind == "floating"),
            "floating",
        ),
        (
            "planar_joint",
            |e| matches!(e, Error::UnsupportedJoint { kind, .. } if kind == "planar"),
            "planar",
        ),
        (
            "spherical_joint",
            |e| matches!(e, Error::UnsupportedJoint { kind, .. } if kind == "spherical"),
            "spherical",
        ),
        ("negative_mass", is_urdf, "mass -1 is negative"),
        ("nan_mass", is_urdf, "mass has a non-finite number"),
        ("huge_mass", is_urdf, "mass has a huge number"),
        ("nan_inertia", is_urdf, "inertia has a non-finite number"),
        (
            "nan_origin",
            is_urdf,
            "origin xyz has a non-finite number (NaN)",
        ),
        (
            "inf_origin",
            is_urdf,
            "origin xyz has a non-finite number (inf)",
        ),
        ("huge_origin", is_urdf, "origin xyz has a huge number"),
        ("nan_rpy", is_urdf, "origin rpy has a non-finite number"),
        ("zero_axis", is_urdf, "is not a direction"),
        ("nan_axis", is_urdf, "is not a direction"),
        ("reversed_limits", is_urdf, "limit lower 1 exceeds upper -1"),
        ("nan_limit", is_urdf, "is NaN"),
        (
            "negative_velocity",
            is_urdf,
            "limit velocity -2 must be a non-negative number",
        ),
        ("nan_effort", is_urdf, "limit effort NaN"),
        (
            "mimic_missing",
            is_urdf,
            "names joint 'ghost', which does not exist",
        ),
        ("mimic_self", is_urdf, "cannot mimic itself"),
        ("mimic_cycle", is_urdf, "mimic relations form a cycle"),
        ("mimic_nan_multiplier", is_urdf, "multiplier NaN"),
        ("deep_nesting", is_urdf, "nested more than 128 deep"),
        ("not_psd_body", is_urdf, "body moved by joint 'j1'"),
    ];
    for (name, kind, msg) in cases {
        let e = bad_urdf(name);
        assert!(kind(&e), "{name}: wrong variant {e:?}");
        assert!(
            e.to_string().contains(msg),
            "{name}: '{e}' does not contain '{msg}'"
        );
    }
    assert!(matches!(
        urdf::from_file(&data_path("urdf/bad/nope.urdf")),
        Err(Error::Io { path, .. }) if path.ends_with("nope.urdf")
    ));
}

#[test]
fn urdf_acceptances() {
    let odd = |n: &str| urdf::from_file(&data_path(&format!("urdf/odd/{n}.urdf"))).unwrap();
    let strict = |n: &str| {
        let opts = UrdfOptions {
            strict_inertia: true,
            ..Default::default()
        };
        urdf::from_file_with(&data_path(&format!("urdf/odd/{n}.urdf")), opts).unwrap_err()
    };
    for (name, note) in [
        ("zero_mass_with_inertia", "zero mass"),
        ("not_psd_inertia", "not positive semi-definite"),
        ("triangle_inequality", "triangle inequality"),
    ] {
        let m = odd(name);
        assert!(
            m.warnings().iter().any(|w| w.to_string().contains(note)),
            "{name}: {:?}",
            m.warnings()
        );
        let e = strict(name);
        assert!(
            matches!(e, Error::Urdf { .. }) && e.to_string().contains(note),
            "{e}"
        );
    }
    assert_eq!(odd("single_link").dof(), 0);
    assert_eq!(odd("only_fixed").dof(), 0);
    assert!(odd("mimic_on_fixed").mimics().is_empty());
    assert_eq!(odd("unknown_elements").joint_names(), vec!["j1"]);
    // A zero-dof model evaluates.
    let m = odd("single_link");
    let mut d = Data::new(&m);
    forward_kinematics(&m, &mut d, &[]).unwrap();
}

#[test]
fn a_2000_link_chain_loads_and_evaluates() {
    let mut xml = String::from("<robot name='chain'><link name='l0'/>");
    for i in 1..=2000 {
        xml += &format!(
            "<link name='l{i}'><inertial><mass value='1'/><inertia ixx='0.01' iyy='0.01' izz='0.01' ixy='0' ixz='0' iyz='0'/></inertial></link>\
             <joint name='j{i}' type='revolute'><parent link='l{}'/><child link='l{i}'/><origin xyz='0 0 0.01'/><axis xyz='0 1 0'/></joint>",
            i - 1
        );
    }
    xml += "</robot>";
    let m = urdf::from_str(&xml).unwrap();
    assert_eq!(m.dof(), 2000);
    let mut d = Data::new(&m);
    forward_kinematics(&m, &mut d, &vec![0.0; 2000]).unwrap();
    assert!((d.world_from_joint[1999].trans.z - 20.0).abs() < 1e-9);
    // The n^3 Christoffel buffers are not allocated up front (64 GB here).
    assert!(d.christoffel.is_empty());
}

#[test]
fn dh_file_catalogue() {
    let cases: &[(&str, bool, &str)] = &[
        // (file, is DhTable (else InvalidParameter), message)
        ("syntax.toml", true, "TOML parse error"),
        ("syntax.json", true, "JSON: trailing comma"),
        ("no_angle_unit.toml", true, "angle_unit is required"),
        ("bad_angle_unit.toml", true, "angle_unit 'grad'"),
        ("misspelt_key.toml", true, "unknown field `alpah`"),
        ("no_links.toml", true, "no [[link]] rows"),
        ("bad_joint.toml", true, "joint 'ball'"),
        ("inertia_count.toml", true, "inertia needs 6"),
        ("nan_a.toml", true, "a = NaN is not finite"),
        ("huge_d.toml", true, "d = 1e300 is huge"),
        (
            "negative_velocity.toml",
            true,
            "velocity_limit = -1 must be positive",
        ),
        ("bad_convention.toml", true, "unknown convention 'sideways'"),
        ("missing_field.json", true, "missing field `theta`"),
        ("wrong_type.json", true, "invalid type: string"),
        ("nan_base.toml", true, "base transform"),
        ("negative_mass.json", false, "mass -2 is negative"),
        ("reversed_limits.toml", false, "limits of joint 'joint1'"),
        ("not_psd.toml", false, "body moved by joint 'joint1'"),
    ];
    for (file, is_table, msg) in cases {
        let e = DhTable::from_file(&data_path(&format!("dh/bad/{file}")))
            .and_then(|(t, _)| t.to_model("x"))
            .unwrap_err();
        let ok_kind = if *is_table {
            matches!(e, Error::DhTable { .. })
        } else {
            matches!(e, Error::InvalidParameter { .. })
        };
        assert!(ok_kind, "{file}: wrong variant {e:?}");
        assert!(e.to_string().contains(msg), "{file}: '{e}' lacks '{msg}'");
    }
}

#[test]
fn dh_table_in_code_catalogue() {
    let t = |links: Vec<DhLink>| DhTable::new(denavit::DhConvention::Standard, links).to_model("x");
    assert!(matches!(t(vec![]), Err(Error::DhTable { message }) if message.contains("no links")));
    let e = t(vec![DhLink::revolute(f64::NAN, 0.0, 0.0, 0.0)]).unwrap_err();
    assert!(e.to_string().contains("a = NaN is not finite"), "{e}");
    let e = t(vec![DhLink::revolute(0.0, 0.0, 1e10, 0.0)]).unwrap_err();
    assert!(e.to_string().contains("d = 1e10 is huge"), "{e}");
    let mut l = DhLink::revolute(1.0, 0.0, 0.0, 0.0);
    l.velocity_limit = Some(-1.0);
    assert!(
        matches!(t(vec![l]), Err(Error::DhTable { message }) if message.contains("velocity_limit = -1"))
    );
    let l = DhLink::revolute(1.0, 0.0, 0.0, 0.0).with_limits(f64::NAN, 1.0);
    assert!(
        matches!(t(vec![l]), Err(Error::InvalidParameter { what, .. }) if what.contains("joint1"))
    );
    let l = DhLink::revolute(1.0, 0.0, 0.0, 0.0).with_inertia(
        1.0,
        [0.0; 3],
        Matrix3::new(1.0, 2.0, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0, 1.0),
    );
    let e = t(vec![l]).unwrap_err();
    assert!(
        matches!(e, Error::InvalidParameter { .. })
            && e.to_string().contains("positive semi-definite"),
        "{e}"
    );
}

fn puma() -> Model {
    models::puma560().unwrap()
}

#[test]
fn algorithm_input_catalogue() {
    let m = puma();
    let mut d = Data::new(&m);
    let z = [0.0; 6];
    // Sizes.
    let e = forward_kinematics(&m, &mut d, &[0.0; 5]).unwrap_err();
    assert_eq!(
        e,
        Error::SizeMismatch {
            what: "q".into(),
            expected: 6,
            got: 5
        }
    );
    assert!(e.to_string().contains("expected 6 elements, got 5"));
    let e = rnea(&m, &mut d, &z, &[0.0; 7], &z).unwrap_err();
    assert!(
        matches!(e, Error::SizeMismatch { ref what, expected: 6, got: 7 } if what == "v"),
        "{e:?}"
    );
    let e = aba(&m, &mut d, &z, &z, &[0.0; 2]).unwrap_err();
    assert!(
        matches!(e, Error::SizeMismatch { ref what, .. } if what == "tau"),
        "{e:?}"
    );
    // Finiteness, with the index.
    let e = crba(&m, &mut d, &[0.0, 0.0, f64::INFINITY, 0.0, 0.0, 0.0]).unwrap_err();
    assert!(matches!(e, Error::NonFinite { index: 2, .. }), "{e:?}");
    assert!(e.to_string().contains("element 2 is not finite (inf)"));
    let e = rnea(&m, &mut d, &z, &z, &[f64::NAN; 6]).unwrap_err();
    assert!(
        matches!(e, Error::NonFinite { ref what, index: 0, .. } if what == "a"),
        "{e:?}"
    );
    // Jacobian output buffer of the wrong size.
    let mut j = Matrix6xX::zeros(5);
    let e = frame_jacobian(&m, &mut d, &z, m.end_effector(), Reference::World, &mut j).unwrap_err();
    assert!(e.to_string().contains("jacobian"), "{e}");
    let mut j = Matrix6xX::zeros(6);
    let e = frame_jacobian(&m, &mut d, &z, 999, Reference::World, &mut j).unwrap_err();
    assert!(e.to_string().contains("999"), "{e}");
    // Names, with close matches.
    let e = m.frame_index("lnk3").unwrap_err();
    assert!(
        matches!(&e, Error::UnknownFrame { suggestions, .. } if suggestions.first().map(String::as_str) == Some("link3")),
        "{e:?}"
    );
    let e = m.joint_index("joint7").unwrap_err();
    assert!(
        e.to_string()
            .contains("unknown joint 'joint7' (did you mean: joint1"),
        "{e}"
    );
    let mut m2 = m.clone();
    assert!(matches!(
        m2.set_gravity(Vector3::new(0.0, f64::NAN, 0.0)),
        Err(Error::NonFinite { index: 1, .. })
    ));
}

#[test]
fn numerical_catalogue() {
    // A prismatic coordinate of 1e308 twice overflows: an error, not an infinite pose.
    let t = DhTable::new(
        denavit::DhConvention::Standard,
        vec![
            DhLink::prismatic(0.0, 0.0, 0.0, 0.0),
            DhLink::prismatic(0.0, 0.0, 0.0, 0.0),
        ],
    );
    let m = t.to_model("pp").unwrap();
    let mut d = Data::new(&m);
    let e = forward_kinematics(&m, &mut d, &[1e308, 1e308]).unwrap_err();
    assert!(
        matches!(e, Error::Numerical { .. }) && e.to_string().contains("overflowed"),
        "{e}"
    );
    // Huge revolute angles are fine.
    let p = puma();
    let mut d = Data::new(&p);
    forward_kinematics(&p, &mut d, &[1e300, -1e300, 1e200, 1e100, 1e50, 1e20]).unwrap();
    assert!(d
        .world_from_joint
        .iter()
        .all(|t| t.trans.iter().all(|x| x.is_finite())));
    // A massless chain has a singular mass matrix: ABA says so instead of returning NaN.
    let t = DhTable::new(
        denavit::DhConvention::Standard,
        vec![
            DhLink::revolute(1.0, 0.0, 0.0, 0.0),
            DhLink::revolute(1.0, 0.0, 0.0, 0.0),
        ],
    );
    let m = t.to_model("massless").unwrap();
    let mut d = Data::new(&m);
    let e = aba(&m, &mut d, &[0.0; 2], &[0.0; 2], &[1.0; 2]).unwrap_err();
    assert!(matches!(e, Error::NotPositiveDefinite { .. }), "{e:?}");
    // The error of a batch row says which row.
    let e = Error::Numerical {
        what: "x".into(),
        message: "y".into(),
    }
    .in_row(3);
    assert_eq!(e.to_string(), "numerical failure in row 3: x: y");
}

#[test]
fn builder_catalogue() {
    let mut b = ModelBuilder::new("b");
    let e = b
        .add_joint(
            "j",
            Some(0),
            denavit::SE3::identity(),
            denavit::JointType::Revolute,
            Vector3::z(),
            None,
        )
        .unwrap_err();
    assert!(e.to_string().contains("not an earlier joint"), "{e}");
    let e = b
        .add_joint(
            "j",
            None,
            denavit::SE3::identity(),
            denavit::JointType::Revolute,
            Vector3::zeros(),
            None,
        )
        .unwrap_err();
    assert!(e.to_string().contains("no direction"), "{e}");
    let e = b
        .add_joint(
            "j",
            None,
            denavit::SE3::identity(),
            denavit::JointType::Revolute,
            Vector3::z(),
            Some((1.0, 0.0)),
        )
        .unwrap_err();
    assert!(e.to_string().contains("lower 1, upper 0"), "{e}");
    let mut d = Data::new(&puma());
    assert!(d.ensure_cubic(usize::MAX / 2).is_err());
}
