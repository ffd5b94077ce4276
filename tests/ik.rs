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
    frame_placement(model, &d, model.end_effector)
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
                model.lower_limits[i].max(-PI),
                model.upper_limits[i].min(PI),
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
        model.end_effector,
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
        model.name
    );
    for s in &r.solutions {
        assert!(s.iter().all(|x| x.is_finite()));
        let (ep, eo) = pose_error(&fk(model, s), t);
        assert!(
            ep < 1e-9 && eo < 1e-9,
            "{}: solution {s:?} misses by {ep:e} m, {eo:e} rad",
            model.name
        );
    }
    assert!(
        contains(&r.solutions, q, 1e-6),
        "{}: q = {q:?} not among {:?}",
        model.name,
        r.solutions
    );
    assert_eq!(r.within_limits.len(), r.solutions.len());
    for (s, w) in r.solutions.iter().zip(&r.within_limits) {
        let inside = s
            .iter()
            .enumerate()
            .all(|(i, x)| *x >= model.lower_limits[i] && *x <= model.upper_limits[i]);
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
    let mut ur = models::ur5().unwrap();
    ur.name = "puma560".into();
    assert_eq!(closed_form_solver(&ur).unwrap(), ClosedFormSolver::UrFamily);
    let mut dh = models::puma560().unwrap().dh.unwrap();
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
            model.end_effector,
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
        model.end_effector,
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
            model.end_effector,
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
        model.end_effector,
    )
    .unwrap();
    assert_eq!(r.status, ClosedFormStatus::Singular);
    assert!(r.free.as_deref().unwrap().contains("q1 is free"));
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
        model.end_effector,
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
        assert_eq!(r.status, ClosedFormStatus::Singular, "{}", model.name);
        let free = r.free.clone().unwrap();
        // alpha_4 = -alpha_5 for both arms: Rx(alpha_4) Rx(alpha_5) = I, so the sum is fixed.
        assert!(free.contains("q4 + q6"), "{free}");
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
    assert!(r.free.as_deref().unwrap().contains("q6 is free"));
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
                model.name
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
    let mut dh: DhTable = models::puma560().unwrap().dh.unwrap();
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
