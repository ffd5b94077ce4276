//! Singularity reports on the known singular families, derived here from the geometry (points
//! and axes from forward kinematics, never from the Jacobian under test), plus search and scans.

use denavit::algorithm::singularity::{
    find_singularity, manipulability, manipulability_scan, singularity, spherical_wrist, Axes,
    SearchOptions, SingularityKind, SingularityReport,
};
use denavit::algorithm::{forward_kinematics, frame_jacobian, Reference};
use denavit::{linalg, models, Data, Model};
use nalgebra::{DMatrix, Matrix6xX, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, PI};

fn report(model: &Model, q: &[f64], axes: &Axes) -> SingularityReport {
    let mut d = Data::new(model);
    singularity(model, &mut d, q, model.end_effector(), axes, None).unwrap()
}

/// Origin and z axis of joint `j` (DH frame j-1 for DH models) in world coordinates.
fn joint_line(model: &Model, q: &[f64], j: usize) -> (Vector3<f64>, Vector3<f64>) {
    let mut d = Data::new(model);
    forward_kinematics(model, &mut d, q).unwrap();
    let t = d.world_from_joint[j];
    (t.trans, t.rot * model.joint_axes()[j])
}

/// A root of `f` on [lo, hi] by sign change on a fine grid, then bisection.
fn root(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    let n = 2000;
    let x = |k: usize| lo + (hi - lo) * k as f64 / n as f64;
    for k in 0..n {
        let (mut a, mut b) = (x(k), x(k + 1));
        if f(a) == 0.0 {
            return a;
        }
        if f(a).signum() != f(b).signum() {
            for _ in 0..200 {
                let m = 0.5 * (a + b);
                if f(a).signum() == f(m).signum() {
                    a = m;
                } else {
                    b = m;
                }
            }
            return 0.5 * (a + b);
        }
    }
    panic!("no root");
}

fn assert_finite(r: &SingularityReport) {
    assert!(r.singular_values.iter().all(|x| x.is_finite()));
    assert!(r.manipulability.is_finite() && !r.condition_number.is_nan() && r.tol.is_finite());
    assert!(r.lost_directions.iter().all(|x| x.is_finite()));
    assert!(r.self_motions.iter().all(|x| x.is_finite()));
}

fn is_left_null(r: &SingularityReport) {
    for c in r.lost_directions.column_iter() {
        assert!((c.norm() - 1.0).abs() < 1e-12);
        let res = r.jacobian.transpose() * c;
        assert!(
            res.amax() <= 10.0 * r.tol.max(1e-14),
            "lost direction is not a left null vector: {res}"
        );
    }
    for c in r.self_motions.column_iter() {
        assert!((&r.jacobian * c).amax() <= 10.0 * r.tol.max(1e-14));
    }
}

fn notes_arm() -> Model {
    models::elbow_spherical_wrist(0.4, 0.4, 0.35, 0.1).unwrap()
}

#[test]
fn spherical_wrists_are_detected_from_geometry() {
    for (m, expect) in [
        (notes_arm(), true),
        (models::puma560().unwrap(), true),
        (models::stanford().unwrap(), true),
        (models::ur5().unwrap(), false),
        (models::cartesian().unwrap(), false),
    ] {
        let mut d = Data::new(&m);
        forward_kinematics(&m, &mut d, &vec![0.3; m.dof()]).unwrap();
        let w = spherical_wrist(&m, &d, m.end_effector());
        assert_eq!(w.is_some(), expect, "{}", m.name());
        if let Some(w) = w {
            // The centre is on every wrist axis.
            for j in w.wrist {
                let (o, z) = joint_line(&m, &vec![0.3; m.dof()], j);
                let dv = w.centre - o;
                assert!((dv - z * z.dot(&dv)).norm() < 1e-12);
            }
        }
    }
}

#[test]
fn notes_arm_wrist_singularity_at_q5_zero() {
    let m = notes_arm();
    let q = [0.3, 0.7, -1.1, 0.4, 0.0, -0.6];
    let r = report(&m, &q, &Axes::All);
    assert!(r.is_singular && r.rank == 5, "{r}");
    assert_eq!(r.kind, SingularityKind::Wrist, "{r}");
    is_left_null(&r);
    assert_finite(&r);
    // Axes 4 and 6 coincide: turning joint 4 and joint 6 oppositely does not move the tool.
    assert_eq!(r.self_motions.ncols(), 1);
    let s = r.self_motions.column(0);
    let expect = [0.0, 0.0, 0.0, 1.0, 0.0, -1.0].map(|x| x / 2f64.sqrt());
    let sign = if s[3] > 0.0 { 1.0 } else { -1.0 };
    for k in 0..6 {
        assert!((sign * s[k] - expect[k]).abs() < 1e-9, "{s}");
    }
    assert!(format!("{r}").contains("wrist"));
    assert_eq!(r.notes.len(), 1);
    assert!(
        matches!(
            r.notes[0],
            denavit::algorithm::singularity::SingularityNote::Wrist { joints: [3, 5], .. }
        ),
        "{:?}",
        r.notes[0]
    );
    assert!(
        r.notes[0]
            .to_string()
            .contains("joints 4 and 6 (q[3], q[5]) are aligned"),
        "{}",
        r.notes[0]
    );
}

#[test]
fn notes_arm_elbow_singularity_when_stretched_or_folded() {
    let m = notes_arm();
    for q3 in [0.0, PI] {
        let q = [0.3, 0.5, q3, 0.4, 0.9, -0.6];
        let r = report(&m, &q, &Axes::All);
        assert!(r.is_singular && r.rank == 5, "{r}");
        assert_eq!(r.kind, SingularityKind::Elbow, "q3 = {q3}: {r}");
        assert!(r.notes[0]
            .to_string()
            .starts_with("elbow: the arm is stretched or folded"));
        assert_eq!(r.notes[0].as_str(), "elbow");
        is_left_null(&r);
    }
}

#[test]
fn notes_arm_shoulder_singularity_with_wrist_centre_on_axis_1() {
    let (a2, a3): (f64, f64) = (0.4, 0.35);
    let m = notes_arm();
    // With q3 = pi/2 the wrist centre's distance from axis 1 is a2 cos q2 + a3 cos(q2 + q3)
    // = a2 cos q2 - a3 sin q2, zero at tan q2 = a2 / a3.
    let q2 = a2.atan2(a3);
    let q = [0.3, q2, FRAC_PI_2, 0.4, 0.9, -0.6];
    let w = {
        let mut d = Data::new(&m);
        forward_kinematics(&m, &mut d, &q).unwrap();
        spherical_wrist(&m, &d, m.end_effector()).unwrap().centre
    };
    assert!(
        w.x.hypot(w.y) < 1e-12,
        "wrist centre {w} should be on the z0 axis"
    );
    let r = report(&m, &q, &Axes::All);
    assert!(r.is_singular && r.rank == 5, "{r}");
    assert_eq!(r.kind, SingularityKind::Shoulder, "{r}");
    is_left_null(&r);
}

#[test]
fn puma_wrist_elbow_and_shoulder() {
    let m = models::puma560().unwrap();
    // Wrist: theta5 = 0.
    let r = report(&m, &[0.2, 0.4, -0.3, 0.5, 0.0, 0.7], &Axes::All);
    assert!(
        r.is_singular && r.rank == 5 && r.kind == SingularityKind::Wrist,
        "{r}"
    );

    // Elbow: shoulder axis point o2, elbow axis point o3 and wrist centre w collinear seen
    // along the (parallel) axes 2 and 3: ((w - o2) x (w - o3)) . z2 = 0.
    let wc = |q: &[f64]| {
        let mut d = Data::new(&m);
        forward_kinematics(&m, &mut d, q).unwrap();
        spherical_wrist(&m, &d, m.end_effector()).unwrap().centre
    };
    let elbow = |q3: f64| {
        let q = [0.2, 0.4, q3, 0.5, 0.8, 0.7];
        let (o2, z2) = joint_line(&m, &q, 1);
        let (o3, _) = joint_line(&m, &q, 2);
        let w = wc(&q);
        (w - o2).cross(&(w - o3)).dot(&z2)
    };
    let q3 = root(elbow, -3.0, 0.0);
    // Not the naive q3 = -pi/2 of an arm without the a3 = 0.0203 m offset.
    assert!((q3 + FRAC_PI_2).abs() > 0.01);
    let r = report(&m, &[0.2, 0.4, q3, 0.5, 0.8, 0.7], &Axes::All);
    assert!(
        r.is_singular && r.rank == 5 && r.kind == SingularityKind::Elbow,
        "q3 = {q3}: {r}"
    );
    is_left_null(&r);

    // Shoulder: with the shoulder offset d3 = 0.15005 the wrist centre can never reach axis 1;
    // the arm block loses rank when the wrist centre lies in the plane through axis 1 spanned
    // by z1 and z2: (w - o1) . (z1 x z2) = 0.
    let shoulder = |q2: f64| {
        let q = [0.2, q2, 0.3, 0.5, 0.8, 0.7];
        let (o1, z1) = joint_line(&m, &q, 0);
        let (_, z2) = joint_line(&m, &q, 1);
        (wc(&q) - o1).dot(&z1.cross(&z2))
    };
    let q2 = root(shoulder, 0.0, PI);
    let q = [0.2, q2, 0.3, 0.5, 0.8, 0.7];
    let w = wc(&q);
    let (o1, z1) = joint_line(&m, &q, 0);
    let dist = ((w - o1) - z1 * z1.dot(&(w - o1))).norm();
    assert!(
        (dist - 0.15005).abs() < 1e-9,
        "distance of the wrist centre from axis 1: {dist}"
    );
    let r = report(&m, &q, &Axes::All);
    assert!(
        r.is_singular && r.rank == 5 && r.kind == SingularityKind::Shoulder,
        "q2 = {q2}: {r}"
    );
    is_left_null(&r);
    // A little away from it: full rank.
    let r = report(&m, &[0.2, q2 + 0.05, 0.3, 0.5, 0.8, 0.7], &Axes::All);
    assert!(!r.is_singular && r.kind == SingularityKind::None, "{r}");
}

#[test]
fn stanford_wrist_singularity() {
    let m = models::stanford().unwrap();
    let r = report(&m, &[0.2, 0.4, 0.6, 0.5, 0.0, 0.7], &Axes::All);
    assert!(
        r.is_singular && r.rank == 5 && r.kind == SingularityKind::Wrist,
        "{r}"
    );
}

#[test]
fn planar_2r_loses_the_radial_direction_at_q2_zero_and_pi() {
    let (l1, l2) = (1.0, 0.7);
    let m = models::planar_2r(l1, l2, 1.0, 1.0).unwrap();
    for q1 in [0.0, 0.4, -2.0] {
        for q2 in [0.0, PI, -PI] {
            for axes in [Axes::Rows(vec![0, 1]), Axes::Position] {
                let r = report(&m, &[q1, q2], &axes);
                assert!(r.is_singular && r.rank == 1, "{r}");
                assert_eq!(r.kind, SingularityKind::Translational);
                assert_eq!(r.lost_directions.ncols(), 1);
                // Radial: along the tip position (l1 + l2 cos q2) [cos q1, sin q1].
                let u = r.lost_directions.column(0);
                let radial = [q1.cos(), q1.sin()];
                assert!(
                    (u[0].abs() - radial[0].abs()).abs() < 1e-9
                        && (u[1].abs() - radial[1].abs()).abs() < 1e-9,
                    "{u}"
                );
                assert!(
                    (u[0] * radial[1] - u[1] * radial[0]).abs() < 1e-9,
                    "not radial: {u}"
                );
                if axes == Axes::Position {
                    assert!(u[2].abs() < 1e-12);
                }
                assert!(r.lost_descriptions[0].starts_with("translation along"));
                // Self-motion: joint 2 against joint 1 keeping the tip still.
                let s = r.self_motions.column(0);
                let tip = l1 + l2 * q2.cos();
                assert!(
                    (s[0] * (l2 * q2.cos()) + s[1] * tip).abs() < 1e-9
                        || (s[0] * tip + s[1] * l2 * q2.cos()).abs() < 1e-9
                );
                assert_finite(&r);
            }
        }
        // With all six rows a planar arm is not singular there: vz, wx, wy are never available
        // (structural), and the rest has rank 2.
        let r = report(&m, &[q1, 0.0], &Axes::All);
        assert!(!r.is_singular && r.rank == 2, "{r}");
    }
    // Away from the singularity: full rank.
    let r = report(&m, &[0.3, 1.0], &Axes::Rows(vec![0, 1]));
    assert!(!r.is_singular && r.rank == 2 && r.kind == SingularityKind::None);
}

#[test]
fn ppp_arm_is_never_singular_in_position() {
    let m = models::cartesian().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..50 {
        let q: Vec<f64> = (0..3).map(|_| rng.random_range(0.0..1.0)).collect();
        let r = report(&m, &q, &Axes::Position);
        assert!(!r.is_singular && r.rank == 3 && r.kind == SingularityKind::None);
        for s in &r.singular_values {
            assert!((s - 1.0).abs() < 1e-12);
        }
        assert!((r.manipulability - 1.0).abs() < 1e-12 && (r.condition_number - 1.0).abs() < 1e-12);
    }
}

#[test]
fn generic_configurations_are_full_rank() {
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    for m in [
        notes_arm(),
        models::puma560().unwrap(),
        models::stanford().unwrap(),
        models::ur5().unwrap(),
    ] {
        for _ in 0..20 {
            let q: Vec<f64> = (0..6)
                .map(|i| {
                    rng.random_range(m.lower_limits()[i].max(-3.0)..m.upper_limits()[i].min(3.0))
                })
                .collect();
            let r = report(&m, &q, &Axes::All);
            // A random configuration is singular with probability 0; require a clear margin.
            if r.singular_values[5] > 1e-4 {
                assert!(
                    !r.is_singular && r.rank == 6 && r.kind == SingularityKind::None,
                    "{}: {r}",
                    m.name()
                );
                assert_eq!(r.lost_directions.ncols(), 0);
                assert_eq!(r.self_motions.ncols(), 0);
            }
            // Singular values descending, manipulability = sqrt(det(J J^T)).
            assert!(r.singular_values.windows(2).all(|w| w[0] >= w[1]));
            let det = (&r.jacobian * r.jacobian.transpose()).determinant();
            assert!((r.manipulability - det.sqrt()).abs() < 1e-9 * (1.0 + r.manipulability));
            let mut d = Data::new(&m);
            let w = manipulability(&m, &mut d, &q, m.end_effector(), &Axes::All).unwrap();
            assert!((w - r.manipulability).abs() < 1e-9 * (1.0 + w));
        }
    }
}

#[test]
fn no_nan_anywhere_near_singularities() {
    let m = models::puma560().unwrap();
    for e in [0.0, 1e-16, -1e-16, 1e-12, 1e-9, 1e-7, 1e-5, 1e-3] {
        for q in [
            [0.2, 0.4, -0.3, 0.5, e, 0.7],
            [0.0, 0.0, -FRAC_PI_2 + e, 0.0, e, 0.0],
        ] {
            let r = report(&m, &q, &Axes::All);
            assert_finite(&r);
            assert!(r.rank >= 4);
            if e.abs() <= 1e-12 {
                assert!(r.is_singular, "{r}");
            }
            if e.abs() >= 1e-5 && q[2] == -0.3 {
                assert!(!r.is_singular, "{r}");
            }
        }
    }
    let p = models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
    for e in [0.0, 1e-300, 1e-15, 1e-10] {
        let r = report(&p, &[0.0, e], &Axes::Rows(vec![0, 1]));
        assert_finite(&r);
    }
}

#[test]
fn explicit_tolerance_and_bad_axes() {
    let m = models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
    let mut d = Data::new(&m);
    // sigma_min at q2 = 1e-3 is about 0.5e-3 * ...: a loose tolerance calls it singular.
    let r = singularity(
        &m,
        &mut d,
        &[0.0, 1e-3],
        m.end_effector(),
        &Axes::Rows(vec![0, 1]),
        Some(1e-2),
    )
    .unwrap();
    assert!(r.is_singular && r.tol == 1e-2);
    let r = singularity(
        &m,
        &mut d,
        &[0.0, 1e-3],
        m.end_effector(),
        &Axes::Rows(vec![0, 1]),
        None,
    )
    .unwrap();
    // The default tolerance is relative to the unit-free singular values.
    assert!(!r.is_singular && (r.tol - 1e-8 * r.unit_free_singular_values[0]).abs() < 1e-20);
    assert!(singularity(
        &m,
        &mut d,
        &[0.0, 0.1],
        m.end_effector(),
        &Axes::All,
        Some(-1.0)
    )
    .is_err());
    assert!(singularity(
        &m,
        &mut d,
        &[0.0, 0.1],
        m.end_effector(),
        &Axes::All,
        Some(f64::NAN)
    )
    .is_err());
    assert!(Axes::from_rows(&[0, 7]).is_err());
    assert!(Axes::from_rows(&[1, 1]).is_err());
    assert!(Axes::from_rows(&[]).is_err());
    assert!(Axes::parse("sideways").is_err());
    assert_eq!(Axes::parse("position").unwrap().rows(), vec![0, 1, 2]);
}

#[test]
fn search_finds_a_nearby_singularity() {
    let m = models::puma560().unwrap();
    let mut d = Data::new(&m);
    let res = find_singularity(
        &m,
        &mut d,
        &[0.2, 0.4, -0.3, 0.5, 0.3, 0.7],
        m.end_effector(),
        &Axes::All,
        &SearchOptions::default(),
    )
    .unwrap();
    assert!(res.converged, "{}", res.report);
    assert!(res.report.is_singular && res.sigma_min < 1e-9);
    for (i, x) in res.q.iter().enumerate() {
        assert!(*x >= m.lower_limits()[i] && *x <= m.upper_limits()[i]);
    }
    let p = models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
    let mut d = Data::new(&p);
    let res = find_singularity(
        &p,
        &mut d,
        &[0.3, 0.5],
        p.end_effector(),
        &Axes::Rows(vec![0, 1]),
        &SearchOptions::default(),
    )
    .unwrap();
    assert!(res.converged);
    assert!(res.q[1].abs() < 1e-8, "{:?}", res.q);
    assert_eq!(res.report.kind, SingularityKind::Translational);
    // The PPP arm has no singularity to find.
    let c = models::cartesian().unwrap();
    let mut d = Data::new(&c);
    let res = find_singularity(
        &c,
        &mut d,
        &[0.5, 0.5, 0.5],
        c.end_effector(),
        &Axes::Position,
        &SearchOptions::default(),
    )
    .unwrap();
    assert!(!res.converged && !res.report.is_singular);
}

#[test]
fn scans_return_the_map_and_the_loci() {
    let p = models::planar_2r(1.0, 0.8, 1.0, 1.0).unwrap();
    let mut d = Data::new(&p);
    let mut calls = 0;
    let s = manipulability_scan(
        &p,
        &mut d,
        &[0.2, 0.0],
        p.end_effector(),
        &Axes::Rows(vec![0, 1]),
        &[1],
        Some(&[(-PI, PI)]),
        40,
        &mut |_, _| {
            calls += 1;
            Ok(())
        },
    )
    .unwrap();
    assert_eq!(calls, 1);
    assert_eq!(s.manipulability.len(), 40);
    // Manipulability of the planar 2R position rows: l1 l2 |sin q2|.
    for (k, x) in s.values[0].iter().enumerate() {
        assert!((s.manipulability[k] - 0.8 * x.sin().abs()).abs() < 1e-12);
    }
    let has = |v: f64| s.loci.iter().any(|l| (l[0] - v).abs() < 1e-8);
    assert!(has(0.0) && has(PI) && has(-PI), "{:?}", s.loci);
    assert!(
        s.loci
            .iter()
            .all(|l| l[0].abs() < 1e-8 || (l[0].abs() - PI).abs() < 1e-8),
        "{:?}",
        s.loci
    );

    // 2-D: Puma joints 5 and 3 (indices 4 and 2): the wrist locus q5 = 0 and the elbow locus.
    let m = models::puma560().unwrap();
    let mut d = Data::new(&m);
    let mut rows_done = Vec::new();
    let s = manipulability_scan(
        &m,
        &mut d,
        &[0.2, 0.4, 0.0, 0.5, 0.0, 0.7],
        m.end_effector(),
        &Axes::All,
        &[4, 2],
        Some(&[(-1.0, 1.0), (-3.0, 0.5)]),
        15,
        &mut |a, n| {
            rows_done.push((a, n));
            Ok(())
        },
    )
    .unwrap();
    assert_eq!(rows_done.len(), 15);
    assert_eq!(rows_done[14], (15, 15));
    assert_eq!(s.manipulability.len(), 225);
    assert!(
        s.loci.iter().any(|l| l[0].abs() < 1e-8),
        "wrist locus missing: {:?}",
        s.loci
    );
    let mut dd = Data::new(&m);
    for l in &s.loci {
        let r = singularity(
            &m,
            &mut dd,
            &[0.2, 0.4, l[1], 0.5, l[0], 0.7],
            m.end_effector(),
            &Axes::All,
            Some(1e-6),
        )
        .unwrap();
        assert!(r.is_singular, "locus point {l:?} is not singular: {r}");
    }
    assert!(
        s.loci.iter().any(|l| l[0].abs() > 0.1),
        "elbow locus missing: {:?}",
        s.loci
    );
    assert!(manipulability_scan(
        &m,
        &mut d,
        &[0.0; 6],
        m.end_effector(),
        &Axes::All,
        &[1, 1],
        None,
        10,
        &mut |_, _| Ok(())
    )
    .is_err());
    assert!(manipulability_scan(
        &m,
        &mut d,
        &[0.0; 6],
        m.end_effector(),
        &Axes::All,
        &[9],
        None,
        10,
        &mut |_, _| Ok(())
    )
    .is_err());
    assert!(manipulability_scan(
        &m,
        &mut d,
        &[0.0; 6],
        m.end_effector(),
        &Axes::All,
        &[1],
        None,
        1,
        &mut |_, _| Ok(())
    )
    .is_err());
}

#[test]
fn faer_and_nalgebra_svds_agree() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for (r, c) in [(6, 6), (3, 7), (6, 2), (6, 30), (30, 40), (2, 2)] {
        let a = DMatrix::from_fn(r, c, |_, _| rng.random_range(-1.0..1.0));
        let x = linalg::svd_full_nalgebra(&a).unwrap();
        let y = linalg::svd_full_faer(&a).unwrap();
        for s in [&x, &y] {
            assert!(s.singular_values.windows(2).all(|w| w[0] >= w[1]));
            assert_eq!(
                (s.u.nrows(), s.u.ncols(), s.v.nrows(), s.v.ncols()),
                (r, r, c, c)
            );
            assert!((s.u.transpose() * &s.u - DMatrix::identity(r, r)).amax() < 1e-12);
            assert!((s.v.transpose() * &s.v - DMatrix::identity(c, c)).amax() < 1e-12);
            let k = r.min(c);
            // Null-space columns really are null.
            if c > k {
                assert!((&a * s.v.columns(k, c - k)).amax() < 1e-12);
            }
            if r > k {
                assert!((a.transpose() * s.u.columns(k, r - k)).amax() < 1e-12);
            }
        }
        for (p, q) in x.singular_values.iter().zip(&y.singular_values) {
            assert!((p - q).abs() < 1e-12);
        }
        assert_eq!(linalg::singular_values(&a).unwrap().len(), r.min(c));
    }
    // Rank-deficient 2 x 2 (the planar arm at q2 = pi): U must stay orthogonal.
    let a = DMatrix::from_row_slice(
        2,
        2,
        &[
            -0.11682550269259512,
            0.2725928396160554,
            0.2763182982008656,
            -0.6447426958020195,
        ],
    );
    for s in [
        linalg::svd_full_nalgebra(&a).unwrap(),
        linalg::svd_full_faer(&a).unwrap(),
    ] {
        assert!(
            (s.u.transpose() * &s.u - DMatrix::identity(2, 2)).amax() < 1e-12,
            "{}",
            s.u
        );
        assert!((a.transpose() * s.u.column(1)).amax() < 1e-12);
    }
    // A rank-deficient wide matrix: the null space has dimension n - rank.
    let mut a = DMatrix::from_fn(3, 5, |_, _| rng.random_range(-1.0..1.0));
    let row0 = a.row(0).into_owned();
    a.set_row(2, &(row0 * 2.0));
    let x = linalg::svd_full_nalgebra(&a).unwrap();
    assert!(x.singular_values[2] < 1e-14);
    assert!((&a * x.v.columns(2, 3)).amax() < 1e-12);
}

#[test]
fn jacobian_in_report_is_the_world_jacobian() {
    let m = models::ur5().unwrap();
    let q = [0.1, -0.5, 0.9, 0.2, 0.4, -0.3];
    let r = report(&m, &q, &Axes::Rows(vec![0, 2, 4]));
    let mut d = Data::new(&m);
    let mut j = Matrix6xX::zeros(6);
    frame_jacobian(&m, &mut d, &q, m.end_effector(), Reference::World, &mut j).unwrap();
    for (i, &row) in [0usize, 2, 4].iter().enumerate() {
        for c in 0..6 {
            assert_eq!(r.jacobian[(i, c)], j[(row, c)]);
        }
    }
}
