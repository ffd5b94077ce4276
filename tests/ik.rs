//! Inverse kinematics: closed forms (every solution, counts, singular and unreachable targets)
//! and the numeric solver (round trips with limits, statuses), all checked by forward kinematics.

use denavit::algorithm::ik_closed::{
    closed_form_solver, ik_closed_form, ClosedFormSolver, ClosedFormStatus, ClosedFormTarget,
};
use denavit::algorithm::{forward_kinematics, frame_placement};
use denavit::{models, Data, DhConvention, DhLink, DhTable, Model, SE3};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, PI};

fn fk(model: &Model, q: &[f64]) -> SE3 {
    let mut d = Data::new(model);
    forward_kinematics(model, &mut d, q).unwrap();
    frame_placement(model, &d, model.end_effector())
}

/// Position error (m) and rotation angle (rad) between two poses, computed independently of the
/// crate: the angle from the quaternion-free formula `acos((tr(R^T R') - 1) / 2)` is inaccurate
/// near zero, so use `asin(|vee(R^T R' - R'^T R)| / 2)` for small angles.
fn pose_error(a: &SE3, b: &SE3) -> (f64, f64) {
    let r = a.rot.transpose() * b.rot;
    let v = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    );
    let c = 0.5 * (r.trace() - 1.0);
    let ang = if c > 0.0 {
        (0.5 * v.norm()).min(1.0).asin()
    } else {
        PI - (0.5 * v.norm()).min(1.0).asin()
    };
    ((a.trans - b.trans).norm(), ang)
}

fn random_q(model: &Model, rng: &mut ChaCha8Rng) -> Vec<f64> {
    (0..model.dof())
        .map(|i| {
            let (lo, hi) = (
                model.lower_limits()[i].max(-PI),
                model.upper_limits()[i].min(PI),
            );
            rng.random_range(lo..hi)
        })
        .collect()
}

fn ang_dist(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d)
}

fn contains(sols: &[Vec<f64>], q: &[f64], tol: f64) -> bool {
    sols.iter()
        .any(|s| s.iter().zip(q).all(|(a, b)| ang_dist(*a, *b) < tol))
}

fn solve(model: &Model, t: &SE3) -> denavit::algorithm::ik_closed::ClosedFormResult {
    let mut d = Data::new(model);
    ik_closed_form(
        model,
        &mut d,
        &ClosedFormTarget::Pose(*t),
        model.end_effector(),
    )
    .unwrap()
}

/// Every solution reproduces the target to 1e-9, contains the generating q, and is finite.
fn check_all_solutions(
    model: &Model,
    q: &[f64],
    t: &SE3,
    r: &denavit::algorithm::ik_closed::ClosedFormResult,
) {
    assert!(
        !r.solutions.is_empty(),
        "{}: no solution for q = {q:?}",
        model.name()
    );
    for s in &r.solutions {
        assert!(s.iter().all(|x| x.is_finite()));
        let (ep, eo) = pose_error(&fk(model, s), t);
        assert!(
            ep < 1e-9 && eo < 1e-9,
            "{}: solution {s:?} misses by {ep:e} m, {eo:e} rad",
            model.name()
        );
    }
    assert!(
        contains(&r.solutions, q, 1e-6),
        "{}: q = {q:?} not among {:?}",
        model.name(),
        r.solutions
    );
    assert_eq!(r.within_limits.len(), r.solutions.len());
    for (s, w) in r.solutions.iter().zip(&r.within_limits) {
        let inside = s
            .iter()
            .enumerate()
            .all(|(i, x)| *x >= model.lower_limits()[i] && *x <= model.upper_limits()[i]);
        assert_eq!(inside, *w);
    }
}

#[test]
fn solver_detected_from_geometry() {
    assert_eq!(
        closed_form_solver(&models::puma560().unwrap()).unwrap(),
        ClosedFormSolver::SphericalWrist
    );
    assert_eq!(
        closed_form_solver(&models::elbow_spherical_wrist(0.4, 0.4, 0.35, 0.1).unwrap()).unwrap(),
        ClosedFormSolver::SphericalWrist
    );
    assert_eq!(
        closed_form_solver(&models::ur5().unwrap()).unwrap(),
        ClosedFormSolver::UrFamily
    );
    assert_eq!(
        closed_form_solver(&models::planar_2r(1.0, 0.5, 1.0, 1.0).unwrap()).unwrap(),
        ClosedFormSolver::Planar2R
    );
    assert_eq!(
        closed_form_solver(&models::cartesian().unwrap()).unwrap(),
        ClosedFormSolver::Cartesian
    );
    // The Stanford arm has a prismatic joint 3: no closed form here, and the error says so.
    let e = closed_form_solver(&models::stanford().unwrap())
        .unwrap_err()
        .to_string();
    assert!(e.contains("closed-form") && e.contains("numeric"), "{e}");
    // A UR5 renamed "puma560" is still a UR; a Puma with an offset wrist (a_5 != 0) has no closed form.
    let mut ur = models::ur5().unwrap().into_parts();
    ur.name = "puma560".into();
    let ur = Model::from_parts(ur).unwrap();
    assert_eq!(closed_form_solver(&ur).unwrap(), ClosedFormSolver::UrFamily);
    let mut dh = models::puma560().unwrap().dh().unwrap().clone();
    dh.links[4].a = 0.05;
    assert!(closed_form_solver(&dh.to_model("offset_wrist").unwrap()).is_err());
}

#[test]
fn puma560_eight_solutions_reproduce_target() {
    let model = models::puma560().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for _ in 0..200 {
        let q = random_q(&model, &mut rng);
        let t = fk(&model, &q);
        let r = solve(&model, &t);
        assert_eq!(r.status, ClosedFormStatus::Ok, "{q:?}: {}", r.detail);
        // The two shoulders give the same planar distance (a_1 = 0), so every branch reaches.
        assert_eq!(r.solutions.len(), 8, "q = {q:?}");
        check_all_solutions(&model, &q, &t, &r);
    }
}

#[test]
fn notes_elbow_arm_solutions_reproduce_target() {
    let model = models::elbow_spherical_wrist(0.4, 0.4, 0.35, 0.1).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    for _ in 0..200 {
        let q = random_q(&model, &mut rng);
        let t = fk(&model, &q);
        let r = solve(&model, &t);
        assert_eq!(r.status, ClosedFormStatus::Ok, "{q:?}: {}", r.detail);
        assert_eq!(r.solutions.len(), 8, "q = {q:?}");
        check_all_solutions(&model, &q, &t, &r);
    }
}

#[test]
fn ur5_solutions_reproduce_target_and_generic_count_is_eight() {
    let model = models::ur5().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut eights = 0;
    for _ in 0..300 {
        let q = random_q(&model, &mut rng);
        let t = fk(&model, &q);
        let r = solve(&model, &t);
        assert_eq!(r.status, ClosedFormStatus::Ok, "{q:?}: {}", r.detail);
        assert!(
            r.solutions.len() <= 8 && r.solutions.len() % 2 == 0,
            "{}",
            r.solutions.len()
        );
        eights += usize::from(r.solutions.len() == 8);
        check_all_solutions(&model, &q, &t, &r);
    }
    assert!(eights > 100, "only {eights} of 300 targets had 8 solutions");
    // A compact, generic target well inside the workspace has all 8.
    let q = [0.3, -1.2, 1.4, -0.9, 1.1, 0.4];
    let t = fk(&model, &q);
    let r = solve(&model, &t);
    assert_eq!(r.solutions.len(), 8);
    check_all_solutions(&model, &q, &t, &r);
}

#[test]
fn planar_2r_both_elbows() {
    let model = models::planar_2r(1.0, 0.7, 1.0, 1.0).unwrap();
    let mut d = Data::new(&model);
    for q in [[0.3, 0.9], [-1.0, -2.0], [2.5, 0.4]] {
        let t = fk(&model, &q);
        let r = ik_closed_form(
            &model,
            &mut d,
            &ClosedFormTarget::Position(t.trans),
            model.end_effector(),
        )
        .unwrap();
        assert_eq!(r.status, ClosedFormStatus::Ok);
        assert_eq!(r.solutions.len(), 2);
        // One elbow up, one elbow down: q2 of opposite signs and equal magnitude.
        assert!((r.solutions[0][1] + r.solutions[1][1]).abs() < 1e-12);
        assert!(contains(&r.solutions, &q, 1e-9));
        for s in &r.solutions {
            assert!((fk(&model, s).trans - t.trans).norm() < 1e-12);
        }
        // The full pose selects exactly one of the two (the orientation is theta1 + theta2).
        let r = solve(&model, &t);
        assert_eq!(r.solutions.len(), 1);
        assert!(contains(&r.solutions, &q, 1e-9));
    }
    // Stretched: the branches coincide; beyond reach and inside the inner circle: none.
    let r = ik_closed_form(
        &model,
        &mut d,
        &ClosedFormTarget::Position(Vector3::new(0.0, 1.7, 0.0)),
        model.end_effector(),
    )
    .unwrap();
    assert_eq!(r.status, ClosedFormStatus::Singular);
    assert_eq!(r.solutions.len(), 1);
    for p in [
        Vector3::new(1.8, 0.0, 0.0),
        Vector3::new(0.2, 0.0, 0.0),
        Vector3::new(1.0, 0.0, 0.5),
    ] {
        let r = ik_closed_form(
            &model,
            &mut d,
            &ClosedFormTarget::Position(p),
            model.end_effector(),
        )
        .unwrap();
        assert_eq!(r.status, ClosedFormStatus::Unreachable, "{p}");
        assert!(r.solutions.is_empty());
    }
}

#[test]
fn planar_2r_equal_links_at_base_is_a_family() {
    let model = models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
    let mut d = Data::new(&model);
    let r = ik_closed_form(
        &model,
        &mut d,
        &ClosedFormTarget::Position(Vector3::zeros()),
        model.end_effector(),
    )
    .unwrap();
    assert_eq!(r.status, ClosedFormStatus::Singular);
    let free = r.free.unwrap();
    assert_eq!(free.free_joint(), 0);
    assert!(free.to_string().contains("q1 is free"), "{free}");
    assert!(fk(&model, &r.solutions[0]).trans.norm() < 1e-12);
}

#[test]
fn cartesian_arm_is_linear() {
    let model = models::cartesian().unwrap();
    let mut d = Data::new(&model);
    let q = [0.2, 0.5, 0.9];
    let t = fk(&model, &q);
    let r = solve(&model, &t);
    assert_eq!(r.status, ClosedFormStatus::Ok);
    assert_eq!(r.solutions.len(), 1);
    assert!(r.solutions[0]
        .iter()
        .zip(q)
        .all(|(a, b)| (a - b).abs() < 1e-12));
    assert!(r.within_limits[0]);
    // Outside the 0..1 m travel: a solution, flagged outside the limits.
    let r = ik_closed_form(
        &model,
        &mut d,
        &ClosedFormTarget::Position(Vector3::new(2.0, 0.5, 0.5)),
        model.end_effector(),
    )
    .unwrap();
    assert_eq!(r.solutions.len(), 1);
    assert!(!r.within_limits[0]);
    // A rotated target: the PPP arm's orientation is fixed, so no solution.
    let rotated = SE3::rot_z(0.3) * t;
    let r = solve(&model, &rotated);
    assert_eq!(r.status, ClosedFormStatus::Unreachable);
}

#[test]
fn wrist_singularity_reports_the_family() {
    for model in [
        models::puma560().unwrap(),
        models::elbow_spherical_wrist(0.4, 0.4, 0.35, 0.1).unwrap(),
    ] {
        let q = [0.4, 0.7, -0.5, 0.3, 0.0, 0.2];
        let t = fk(&model, &q);
        let r = solve(&model, &t);
        assert_eq!(r.status, ClosedFormStatus::Singular, "{}", model.name());
        let free = r.free.unwrap();
        // alpha_4 = -alpha_5 for both arms: Rx(alpha_4) Rx(alpha_5) = I, so the sum is fixed.
        let denavit::algorithm::ik_closed::FreeCombination::Wrist { sum, value, .. } = free else {
            panic!("{free:?}")
        };
        // the determined combination, as data: q4 + q6 of a returned solution (the
        // representative's branch)
        assert!(
            sum && r
                .solutions
                .iter()
                .any(|s| wrap_angle(value - s[3] - s[5]).abs() < 1e-9),
            "{free:?}"
        );
        assert!(free.to_string().contains("q4 + q6"), "{free}");
        assert!(!r.solutions.is_empty());
        for s in &r.solutions {
            let (ep, eo) = pose_error(&fk(&model, s), &t);
            assert!(ep < 1e-9 && eo < 1e-9, "{s:?}");
        }
        // The family: any q4 with q4 + q6 kept is also a solution.
        let arm_branch = r
            .solutions
            .iter()
            .find(|s| {
                s[..3]
                    .iter()
                    .zip(&q[..3])
                    .all(|(a, b)| ang_dist(*a, *b) < 1e-6)
            })
            .unwrap();
        let mut other = arm_branch.clone();
        other[3] += 0.8;
        other[5] -= 0.8;
        let (ep, eo) = pose_error(&fk(&model, &other), &t);
        assert!(ep < 1e-9 && eo < 1e-9);
        assert!(ang_dist(arm_branch[3] + arm_branch[5], q[3] + q[5]) < 1e-9);
    }
}

#[test]
fn ur5_wrist_singularity() {
    let model = models::ur5().unwrap();
    let q = [0.4, -1.1, 1.2, -0.5, 0.0, 0.7];
    let t = fk(&model, &q);
    let r = solve(&model, &t);
    assert_eq!(r.status, ClosedFormStatus::Singular);
    let free = r.free.unwrap();
    assert_eq!(free.free_joint(), 5);
    assert!(free.to_string().contains("q6 is free"), "{free}");
    for s in &r.solutions {
        assert!(s.iter().all(|x| x.is_finite()));
        let (ep, eo) = pose_error(&fk(&model, s), &t);
        assert!(ep < 1e-9 && eo < 1e-9, "{s:?}: {ep} {eo}");
    }
}

#[test]
fn unreachable_targets_have_no_solution() {
    for model in [
        models::puma560().unwrap(),
        models::ur5().unwrap(),
        models::elbow_spherical_wrist(0.4, 0.4, 0.35, 0.1).unwrap(),
    ] {
        for p in [
            Vector3::new(3.0, 0.0, 0.5),
            Vector3::new(0.0, 0.0, 5.0),
            Vector3::new(-2.0, 1.5, -1.0),
        ] {
            let t = SE3::new(SE3::rot_y(0.4).rot, p);
            let r = solve(&model, &t);
            assert_eq!(
                r.status,
                ClosedFormStatus::Unreachable,
                "{} {p}",
                model.name()
            );
            assert!(r.solutions.is_empty());
            assert!(!r.detail.is_empty());
        }
    }
    // Puma's shoulder offset: a wrist centre on joint 1's axis cannot be reached.
    let model = models::puma560().unwrap();
    let t = SE3::new(SE3::rot_x(PI).rot, Vector3::new(0.0, 0.0, 0.3));
    assert_eq!(solve(&model, &t).status, ClosedFormStatus::Unreachable);
}

#[test]
fn tool_and_base_transforms_are_honoured() {
    let mut dh: DhTable = models::puma560().unwrap().dh().unwrap().clone();
    dh.base = SE3::from_rpy_xyz([0.1, -0.2, 0.3], [0.5, -0.2, 0.8]);
    dh.tool = SE3::from_rpy_xyz([0.0, FRAC_PI_2, 0.2], [0.0, 0.02, 0.1]);
    let model = dh.to_model("puma_on_a_table").unwrap();
    let q = [0.3, 0.8, -1.1, 0.6, -0.7, 1.9];
    let t = fk(&model, &q);
    let r = solve(&model, &t);
    assert_eq!(r.solutions.len(), 8);
    check_all_solutions(&model, &q, &t, &r);
}

#[test]
fn a_custom_ur_like_table_with_offsets() {
    // A UR10-like arm with a theta offset and a nonzero d2, built by hand: the solver relies on
    // the geometry only.
    let links = vec![
        DhLink::revolute(0.0, FRAC_PI_2, 0.1273, 0.2),
        DhLink::revolute(-0.612, 0.0, 0.05, 0.0),
        DhLink::revolute(-0.5723, 0.0, 0.0, -0.1),
        DhLink::revolute(0.0, FRAC_PI_2, 0.163941, 0.0),
        DhLink::revolute(0.0, -FRAC_PI_2, 0.1157, 0.0),
        DhLink::revolute(0.0, 0.0, 0.0922, 0.3),
    ];
    let model = DhTable::new(DhConvention::Standard, links)
        .to_model("ur10ish")
        .unwrap();
    assert_eq!(
        closed_form_solver(&model).unwrap(),
        ClosedFormSolver::UrFamily
    );
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for _ in 0..50 {
        let q: Vec<f64> = (0..6).map(|_| rng.random_range(-PI..PI)).collect();
        let t = fk(&model, &q);
        let r = solve(&model, &t);
        check_all_solutions(&model, &q, &t, &r);
    }
}

// ---------------------------------------------------------------------------------------------
// Numeric IK
// ---------------------------------------------------------------------------------------------

use denavit::algorithm::ik::{
    check_batch, ik, ik_batch, ik_batch_from, log3, IkAxes, IkOptions, IkStatus,
};

/// A 7-DOF redundant arm (iiwa-like DH: alternating +-90 deg twists, offsets on joints 1, 3, 5, 7)
/// with +-170 / +-120 deg limits.
fn seven_dof() -> Model {
    let deg = PI / 180.0;
    let alpha = [
        -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2, FRAC_PI_2, 0.0,
    ];
    let d = [0.34, 0.0, 0.4, 0.0, 0.4, 0.0, 0.126];
    let lim = [170.0, 120.0, 170.0, 120.0, 170.0, 120.0, 175.0];
    let links = (0..7)
        .map(|i| {
            DhLink::revolute(0.0, alpha[i], d[i], 0.0).with_limits(-lim[i] * deg, lim[i] * deg)
        })
        .collect();
    DhTable::new(DhConvention::Standard, links)
        .to_model("iiwa_dh")
        .unwrap()
}

fn limited_random_q(model: &Model, rng: &mut ChaCha8Rng) -> Vec<f64> {
    (0..model.dof())
        .map(|i| {
            rng.random_range(
                model.lower_limits()[i].max(-2.0 * PI)..model.upper_limits()[i].min(2.0 * PI),
            )
        })
        .collect()
}

fn inside_limits(model: &Model, q: &[f64]) -> bool {
    q.iter()
        .enumerate()
        .all(|(i, x)| *x >= model.lower_limits()[i] && *x <= model.upper_limits()[i])
}

#[test]
fn round_trips_with_limits_several_robots() {
    let robots = [
        models::puma560().unwrap(),
        models::ur5().unwrap(),
        models::elbow_spherical_wrist(0.4, 0.4, 0.35, 0.1).unwrap(),
        seven_dof(),
        models::stanford().unwrap(),
    ];
    for model in &robots {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut data = Data::new(model);
        let opt = IkOptions {
            seed: 5,
            ..IkOptions::default()
        };
        for _ in 0..25 {
            let q = limited_random_q(model, &mut rng);
            let t = fk(model, &q);
            let r = ik(model, &mut data, &t, None, model.end_effector(), &opt).unwrap();
            assert_eq!(
                r.report.status,
                IkStatus::Converged,
                "{}: q = {q:?}, {:?}",
                model.name(),
                r.report
            );
            assert!(r.report.success());
            let (ep, eo) = pose_error(&fk(model, &r.q), &t);
            assert!(ep < 1e-9 && eo < 1e-9, "{}: {ep:e} {eo:e}", model.name());
            assert!((ep - r.report.position_error).abs() < 1e-12);
            assert!(
                inside_limits(model, &r.q),
                "{}: {:?} outside limits",
                model.name(),
                r.q
            );
        }
    }
}

#[test]
fn batch_matches_single_solves_and_is_reproducible() {
    let model = models::puma560().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let targets: Vec<SE3> = (0..16)
        .map(|_| fk(&model, &limited_random_q(&model, &mut rng)))
        .collect();
    let opt = IkOptions {
        seed: 3,
        ..IkOptions::default()
    };
    let a = ik_batch(&model, &targets, None, model.end_effector(), &opt).unwrap();
    let b = ik_batch(&model, &targets, None, model.end_effector(), &opt).unwrap();
    assert_eq!(a, b);
    for (r, t) in a.iter().zip(&targets) {
        assert!(r.report.success());
        let (ep, eo) = pose_error(&fk(&model, &r.q), t);
        assert!(ep < 1e-9 && eo < 1e-9);
    }
    // A different seed changes the random starts (so, in general, the branch found).
    let c = ik_batch(
        &model,
        &targets,
        None,
        model.end_effector(),
        &IkOptions {
            seed: 4,
            ..opt.clone()
        },
    )
    .unwrap();
    assert!(a.iter().zip(&c).any(|(x, y)| x.q != y.q));
    // q0 rows: starting at the answer converges at once.
    let starts: Vec<f64> = a.iter().flat_map(|r| r.q.clone()).collect();
    let d = ik_batch(&model, &targets, Some(&starts), model.end_effector(), &opt).unwrap();
    assert!(d
        .iter()
        .all(|r| r.report.iterations <= 1 && r.report.attempts == 1));
}

#[test]
fn a_batch_solved_in_slices_equals_one_batch() {
    // What the Python binding does to report progress: consecutive slices, each keeping its
    // targets' global indices (their random streams), give exactly the one-call results.
    let model = models::puma560().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let targets: Vec<SE3> = (0..11)
        .map(|_| fk(&model, &limited_random_q(&model, &mut rng)))
        .collect();
    let opt = IkOptions {
        restarts: 4,
        ..IkOptions::default()
    };
    let whole = ik_batch(&model, &targets, None, model.end_effector(), &opt).unwrap();
    let mut sliced = Vec::new();
    for a in (0..targets.len()).step_by(4) {
        let b = (a + 4).min(targets.len());
        let part = &targets[a..b];
        sliced.extend(ik_batch_from(&model, part, None, model.end_effector(), &opt, a).unwrap());
    }
    assert_eq!(whole, sliced);
    // without the offset the streams differ, and so (in general) do the random restarts
    let shifted = ik_batch(&model, &targets[4..], None, model.end_effector(), &opt).unwrap();
    assert!(shifted.iter().zip(&whole[4..]).any(|(x, y)| x != y));

    // check_batch names the bad row before anything is solved
    let mut bad = targets.clone();
    bad[7].rot[(0, 0)] *= 2.0;
    let e = check_batch(&model, &bad, None, model.end_effector(), &opt).unwrap_err();
    assert!(e.to_string().contains("row 7"), "{e}");
    let q0 = vec![0.0; 6 * targets.len()];
    assert!(check_batch(&model, &targets, Some(&q0), model.end_effector(), &opt).unwrap());
    assert!(!check_batch(&model, &targets, Some(&q0[..6]), model.end_effector(), &opt).unwrap());
    assert!(check_batch(&model, &targets, Some(&q0[..7]), model.end_effector(), &opt).is_err());
}

#[test]
fn position_only_and_row_selection() {
    let model = models::puma560().unwrap();
    let mut data = Data::new(&model);
    let q = [0.2, 0.6, -0.4, 0.1, 0.8, 0.3];
    let t = fk(&model, &q);
    // Any orientation: only the position is asked for.
    let goal = SE3::new(SE3::rot_x(2.0).rot, t.trans);
    let r = ik(
        &model,
        &mut data,
        &goal,
        None,
        model.end_effector(),
        &IkOptions {
            axes: IkAxes::Position,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(r.report.success());
    assert!((fk(&model, &r.q).trans - t.trans).norm() < 1e-9);
    // Rows x and z only.
    let r = ik(
        &model,
        &mut data,
        &goal,
        None,
        model.end_effector(),
        &IkOptions {
            axes: IkAxes::Rows(vec![0, 2]),
            ..Default::default()
        },
    )
    .unwrap();
    assert!(r.report.success());
    let p = fk(&model, &r.q).trans;
    assert!((p.x - t.trans.x).abs() < 1e-9 && (p.z - t.trans.z).abs() < 1e-9);
    // Orientation only.
    let r = ik(
        &model,
        &mut data,
        &goal,
        None,
        model.end_effector(),
        &IkOptions {
            axes: IkAxes::Orientation,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(r.report.success());
    assert!(pose_error(&fk(&model, &r.q), &goal).1 < 1e-9);
    assert!(IkOptions {
        axes: IkAxes::Rows(vec![7]),
        ..Default::default()
    }
    .check()
    .is_err());
    assert!(IkOptions {
        axes: IkAxes::Rows(vec![]),
        ..Default::default()
    }
    .check()
    .is_err());
}

#[test]
fn unreachable_targets_are_never_a_success() {
    let opt = IkOptions {
        restarts: 5,
        ..IkOptions::default()
    };
    // Beyond the reach bound.
    for model in [
        models::puma560().unwrap(),
        models::ur5().unwrap(),
        seven_dof(),
    ] {
        let mut data = Data::new(&model);
        let t = SE3::translation(3.0, 1.0, 0.5);
        let r = ik(&model, &mut data, &t, None, model.end_effector(), &opt).unwrap();
        assert_eq!(r.report.status, IkStatus::Unreachable, "{}", model.name());
        assert!(!r.report.success());
        assert!(r.q.iter().all(|x| x.is_finite()));
        assert!(r.report.position_error.is_finite() && r.report.position_error > 1.0);
        assert!(inside_limits(&model, &r.q));
    }
    // Within the reach bound but not reachable: a planar 2R arm asked for a point off its plane,
    // and for a point inside its inner circle. The best least-squares pose is returned.
    let model = models::planar_2r(1.0, 0.5, 1.0, 1.0).unwrap();
    let mut data = Data::new(&model);
    for p in [Vector3::new(1.0, 0.5, 0.3), Vector3::new(0.2, 0.0, 0.0)] {
        let r = ik(
            &model,
            &mut data,
            &SE3::translation(p.x, p.y, p.z),
            None,
            model.end_effector(),
            &IkOptions {
                axes: IkAxes::Position,
                ..opt.clone()
            },
        )
        .unwrap();
        assert_eq!(
            r.report.status,
            IkStatus::Unreachable,
            "{p}: {:?}",
            r.report
        );
        let expected = if p.z != 0.0 { p.z } else { 0.3 };
        assert!(
            (r.report.position_error - expected).abs() < 1e-6,
            "{p}: {:?}",
            r.report
        );
    }
    // The PPP arm behind its joint limits (0..1 m): unreachable, and the best pose is at the limit.
    let model = models::cartesian().unwrap();
    let mut data = Data::new(&model);
    let r = ik(
        &model,
        &mut data,
        &SE3::translation(0.5, 0.5, 1.5),
        None,
        model.end_effector(),
        &IkOptions {
            axes: IkAxes::Position,
            ..opt.clone()
        },
    )
    .unwrap();
    assert_eq!(r.report.status, IkStatus::Unreachable, "{:?}", r.report);
    assert!((r.q[0] - 1.0).abs() < 1e-9 && (r.report.position_error - 0.5).abs() < 1e-9);
}

#[test]
fn a_singular_target_is_reached_or_reported() {
    // Exactly stretched 2R: reachable only through the singular configuration q2 = 0.
    let model = models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
    let mut data = Data::new(&model);
    let t = SE3::translation(0.0, 2.0, 0.0);
    let r = ik(
        &model,
        &mut data,
        &t,
        None,
        model.end_effector(),
        &IkOptions {
            axes: IkAxes::Position,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(r.q.iter().all(|x| x.is_finite()));
    match r.report.status {
        IkStatus::Converged => assert!(r.report.position_error <= 1e-10),
        IkStatus::Singular => assert!(r.report.position_error < 1e-6),
        s => panic!("stretched arm gave {s:?}: {:?}", r.report),
    }
    // Just beyond the stretched arm: unreachable (by the reach bound), never singular or success.
    let r = ik(
        &model,
        &mut data,
        &SE3::translation(0.0, 2.0 + 1e-4, 0.0),
        None,
        model.end_effector(),
        &IkOptions {
            axes: IkAxes::Position,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(r.report.status, IkStatus::Unreachable);
    assert!((r.report.position_error - 1e-4).abs() < 1e-8);
    // A 6R target at a wrist singularity (q5 = 0) is still solved to tolerance.
    let model = models::puma560().unwrap();
    let mut data = Data::new(&model);
    let t = fk(&model, &[0.3, 0.7, -0.6, 0.0, 0.0, 0.0]);
    let r = ik(
        &model,
        &mut data,
        &t,
        None,
        model.end_effector(),
        &IkOptions::default(),
    )
    .unwrap();
    assert!(r.report.success(), "{:?}", r.report);
}

#[test]
fn bad_inputs_are_errors() {
    let model = models::puma560().unwrap();
    let mut data = Data::new(&model);
    let t = SE3::translation(0.4, 0.1, 0.3);
    assert!(ik(
        &model,
        &mut data,
        &t,
        Some(&[0.0; 5]),
        model.end_effector(),
        &IkOptions::default()
    )
    .is_err());
    assert!(ik(
        &model,
        &mut data,
        &t,
        Some(&[f64::NAN; 6]),
        model.end_effector(),
        &IkOptions::default()
    )
    .is_err());
    assert!(ik(&model, &mut data, &t, None, 999, &IkOptions::default()).is_err());
    assert!(ik(
        &model,
        &mut data,
        &SE3::translation(f64::NAN, 0.0, 0.0),
        None,
        model.end_effector(),
        &IkOptions::default()
    )
    .is_err());
    let mut skew = t;
    skew.rot[(0, 1)] = 0.5;
    assert!(ik(
        &model,
        &mut data,
        &skew,
        None,
        model.end_effector(),
        &IkOptions::default()
    )
    .is_err());
    assert!(ik(
        &model,
        &mut data,
        &t,
        None,
        model.end_effector(),
        &IkOptions {
            position_tolerance: 0.0,
            ..Default::default()
        }
    )
    .is_err());
    assert!(ik(
        &model,
        &mut data,
        &t,
        None,
        model.end_effector(),
        &IkOptions {
            max_iterations: 0,
            ..Default::default()
        }
    )
    .is_err());
}

#[test]
fn log3_is_the_inverse_of_exp() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    for k in 0..200 {
        let axis = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        )
        .normalize();
        // Include tiny angles and angles within 1e-6 of pi.
        let angle = match k % 4 {
            0 => rng.random_range(0.0..1e-6),
            1 => PI - rng.random_range(0.0..1e-6),
            _ => rng.random_range(0.0..PI),
        };
        let r = SE3::rotation(&nalgebra::Unit::new_normalize(axis), angle).rot;
        let w = log3(&r);
        assert!(
            (w - axis * angle).norm() < 1e-7
                || (angle > PI - 1e-6 && (w + axis * angle).norm() < 1e-7),
            "{k}: {w} vs {}",
            axis * angle
        );
    }
}

/// An angle wrapped to `(-pi, pi]`.
fn wrap_angle(x: f64) -> f64 {
    let y = x.rem_euclid(2.0 * std::f64::consts::PI);
    if y > std::f64::consts::PI {
        y - 2.0 * std::f64::consts::PI
    } else {
        y
    }
}
