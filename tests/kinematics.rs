//! Forward kinematics against closed forms derived by hand and against explicit A_i products.

use denavit::algorithm::{forward_kinematics, update_frames};
use denavit::{models, Data, DhConvention, DhLink, DhTable, Error, SE3};
use nalgebra::{Matrix3, Matrix4, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn fk(model: &denavit::Model, q: &[f64], frame: &str) -> SE3 {
    let mut d = Data::new(model);
    forward_kinematics(model, &mut d, q).unwrap();
    update_frames(model, &mut d);
    d.world_from_frame[model.frame_index(frame).unwrap()]
}

#[test]
fn ppp_arm_matches_notes_example_5() {
    let m = models::cartesian().unwrap();
    for (d1, d2, d3) in [
        (0.0, 0.0, 0.0),
        (0.3, 0.5, 0.7),
        (1.0, 0.2, 0.9),
        (0.25, 0.75, 0.1),
    ] {
        let t = fk(&m, &[d1, d2, d3], "tool").to_homogeneous();
        #[rustfmt::skip]
        let expect = Matrix4::new(0.0, 0.0, 1.0, d3,
                                  0.0, -1.0, 0.0, d2,
                                  1.0, 0.0, 0.0, d1,
                                  0.0, 0.0, 0.0, 1.0);
        assert!((t - expect).amax() < 1e-12, "{t} vs {expect}");
    }
}

/// T_0^3 of the notes' elbow arm, derived by hand from A_1 A_2 A_3 (see ERRATA: the notes'
/// version has slips): rotation [[c1 c23, -c1 s23, s1], [s1 c23, -s1 s23, -c1], [s23, c23, 0]],
/// position [c1 (a2 c2 + a3 c23), s1 (a2 c2 + a3 c23), d1 + a2 s2 + a3 s23].
#[test]
fn elbow_arm_t03_matches_hand_derivation() {
    let (d1, a2, a3, d6) = (0.4, 0.45, 0.3, 0.12);
    let m = models::elbow_spherical_wrist(d1, a2, a3, d6).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..50 {
        let q: Vec<f64> = (0..6).map(|_| rng.random_range(-3.0..3.0)).collect();
        let t = fk(&m, &q, "link3");
        let (c1, s1) = (q[0].cos(), q[0].sin());
        let (c2, s2) = (q[1].cos(), q[1].sin());
        let (c23, s23) = ((q[1] + q[2]).cos(), (q[1] + q[2]).sin());
        let r = Matrix3::new(
            c1 * c23,
            -c1 * s23,
            s1,
            s1 * c23,
            -s1 * s23,
            -c1,
            s23,
            c23,
            0.0,
        );
        let p = Vector3::new(
            c1 * (a2 * c2 + a3 * c23),
            s1 * (a2 * c2 + a3 * c23),
            d1 + a2 * s2 + a3 * s23,
        );
        assert!((t.rot - r).amax() < 1e-12);
        assert!((t.trans - p).amax() < 1e-12);
        // The wrist centre (frame 4, 5 origins) equals the frame-3 origin: the wrist is spherical.
        assert!((fk(&m, &q, "link5").trans - p).amax() < 1e-12);
        // Tool: wrist centre plus d6 along z6 = z5 ... the approach vector.
        let t6 = fk(&m, &q, "tool");
        assert!((t6.trans - (p + t6.rot.column(2) * d6)).amax() < 1e-12);
    }
}

fn explicit_product(table: &DhTable, q: &[f64]) -> Vec<Matrix4<f64>> {
    // Built from the textbook formulas with plain 4x4 matrices, independent of SE3.
    let mut t = table.base.to_homogeneous();
    let mut out = vec![];
    for (l, &qi) in table.links.iter().zip(q) {
        let (th, d) = match l.joint {
            denavit::JointType::Revolute => (l.theta + qi, l.d),
            denavit::JointType::Prismatic => (l.theta, l.d + qi),
        };
        let (ct, st, ca, sa) = (th.cos(), th.sin(), l.alpha.cos(), l.alpha.sin());
        #[rustfmt::skip]
        let a = match table.convention {
            DhConvention::Standard => Matrix4::new(
                ct, -st * ca, st * sa, l.a * ct,
                st, ct * ca, -ct * sa, l.a * st,
                0.0, sa, ca, d,
                0.0, 0.0, 0.0, 1.0),
            DhConvention::Modified => Matrix4::new(
                ct, -st, 0.0, l.a,
                st * ca, ct * ca, -sa, -sa * d,
                st * sa, ct * sa, ca, ca * d,
                0.0, 0.0, 0.0, 1.0),
        };
        t *= a;
        out.push(t);
    }
    out
}

#[test]
fn random_dh_chains_match_explicit_products() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for trial in 0..40 {
        let n = rng.random_range(1..9);
        let conv = if trial % 2 == 0 {
            DhConvention::Standard
        } else {
            DhConvention::Modified
        };
        let links: Vec<DhLink> = (0..n)
            .map(|_| {
                let (a, al, d, th) = (
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-3.0..3.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-3.0..3.0),
                );
                if rng.random_bool(0.3) {
                    DhLink::prismatic(a, al, d, th)
                } else {
                    DhLink::revolute(a, al, d, th)
                }
            })
            .collect();
        let mut table = DhTable::new(conv, links);
        table.base = SE3::from_rpy_xyz([0.1, -0.2, 0.3], [0.5, -0.1, 0.2]);
        table.tool = SE3::from_rpy_xyz([0.3, 0.2, -0.1], [0.0, 0.05, 0.1]);
        let model = table.to_model("random").unwrap();
        let q: Vec<f64> = (0..n).map(|_| rng.random_range(-3.0..3.0)).collect();
        let expect = explicit_product(&table, &q);
        for (i, e) in expect.iter().enumerate() {
            let got = fk(&model, &q, &format!("link{}", i + 1)).to_homogeneous();
            assert!(
                (got - e).amax() < 1e-12,
                "{conv:?} link{}: {got} vs {e}",
                i + 1
            );
        }
        let tool = fk(&model, &q, "tool").to_homogeneous();
        assert!((tool - expect[n - 1] * table.tool.to_homogeneous()).amax() < 1e-12);
        assert!(
            (fk(&model, &q, "base").to_homogeneous() - table.base.to_homogeneous()).amax() < 1e-15
        );
    }
}

#[test]
fn bad_inputs_are_errors() {
    let m = models::puma560().unwrap();
    let mut d = Data::new(&m);
    assert!(matches!(
        forward_kinematics(&m, &mut d, &[0.0; 5]),
        Err(Error::SizeMismatch {
            expected: 6,
            got: 5,
            ..
        })
    ));
    assert!(matches!(
        forward_kinematics(&m, &mut d, &[0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0]),
        Err(Error::NonFinite { index: 1, .. })
    ));
    match m.frame_index("lnk3") {
        Err(Error::UnknownFrame { suggestions, .. }) => {
            assert!(suggestions.contains(&"link3".to_string()))
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn builtin_models_load() {
    for name in models::NAMES {
        let m = models::by_name(name).unwrap().unwrap();
        assert!(m.dof() >= 2, "{name}");
        assert_eq!(m.frames()[m.end_effector()].name, "tool");
    }
}

#[test]
fn support_kinematics_equals_full_kinematics_on_the_support_of_a_tree() {
    use denavit::algorithm::kinematics::forward_kinematics_support_unchecked;
    let m = denavit::model::urdf::from_str(include_str!("data/alloc_tree.urdf")).unwrap();
    let n = m.dof();
    let q: Vec<f64> = (0..n).map(|i| 0.4 * i as f64 - 0.9).collect();
    let mut full = denavit::Data::new(&m);
    denavit::algorithm::forward_kinematics(&m, &mut full, &q).unwrap();
    for leaf in 0..n {
        let mut d = denavit::Data::new(&m);
        forward_kinematics_support_unchecked(&m, &mut d, &q, leaf);
        for k in 0..n {
            let on_support = m.is_ancestor(k, leaf);
            let same = d.world_from_joint[k].approx_eq(&full.world_from_joint[k], 1e-14)
                && d.parent_from_joint[k].approx_eq(&full.parent_from_joint[k], 1e-14);
            // joints off the support keep Data::new's identity, which is not their pose here
            assert_eq!(same, on_support, "leaf {leaf}, joint {k}");
        }
    }
}
