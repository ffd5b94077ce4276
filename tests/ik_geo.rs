//! Closed-form IK from the geometry (`ik_geo::ik_all`) on many arms, each checked against
//! forward kinematics, against the configuration that made the target, and against a dense
//! numeric multistart (`ik::ik` from hundreds of random starts finds nothing `ik_all` missed).

use denavit::algorithm::ik::{ik, IkOptions, IkStatus};
use denavit::algorithm::ik_closed::ClosedFormStatus;
use denavit::algorithm::ik_geo::{ik_all, IkAllOptions, IkAllResult};
use denavit::algorithm::{forward_kinematics, frame_placement};
use denavit::{models, Data, DhConvention, DhLink, DhTable, JointType, Model, SE3};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, PI};

fn fk(model: &Model, q: &[f64], frame: usize) -> SE3 {
    let mut d = Data::new(model);
    forward_kinematics(model, &mut d, q).unwrap();
    frame_placement(model, &d, frame)
}

/// `ik_all` at the model's end effector with the default options.
fn solve(model: &Model, data: &mut Data, target: &SE3) -> IkAllResult {
    ik_all(
        model,
        data,
        target,
        model.end_effector(),
        &IkAllOptions::default(),
    )
    .unwrap()
}

/// Position error and rotation angle, from `asin(|vee(R^T R' - R'^T R)| / 2)` (accurate near 0).
fn pose_error(a: &SE3, b: &SE3) -> (f64, f64) {
    let r = a.rot.transpose() * b.rot;
    let v = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    );
    let c = 0.5 * (r.trace() - 1.0);
    let s = (0.5 * v.norm()).min(1.0).asin();
    ((a.trans - b.trans).norm(), if c > 0.0 { s } else { PI - s })
}

fn dist(model: &Model, a: &[f64], b: &[f64]) -> f64 {
    (0..model.dof())
        .map(|i| {
            let d = a[i] - b[i];
            if model.joint_types()[i] == JointType::Revolute {
                let d = d.rem_euclid(2.0 * PI);
                d.min(2.0 * PI - d)
            } else {
                d.abs()
            }
        })
        .fold(0.0, f64::max)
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

/// The checks of the issue on `targets` random reachable targets: every solution reproduces
/// the target to 1e-9, the generating `q0` is among them, and `starts` numeric solves from
/// random starts converge only to solutions in the set. Returns the solution counts.
fn check_arm(model: &Model, solver: &str, targets: usize, starts: usize, seed: u64) -> Vec<usize> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut data = Data::new(model);
    let frame = model.end_effector();
    let mut counts = Vec::new();
    for _ in 0..targets {
        let q0 = random_q(model, &mut rng);
        let t = fk(model, &q0, frame);
        let r = solve(model, &mut data, &t);
        assert_eq!(r.solver, solver);
        assert_eq!(
            r.status,
            ClosedFormStatus::Ok,
            "{} at {q0:?}: {}",
            model.name(),
            r.detail
        );
        for s in &r.solutions {
            let (ep, er) = pose_error(&fk(model, s, frame), &t);
            assert!(ep < 1e-9 && er < 1e-9, "{}: {ep:e} {er:e}", model.name());
        }
        assert!(
            r.solutions.iter().any(|s| dist(model, s, &q0) < 1e-7),
            "{}: q0 {q0:?} not among {:?}",
            model.name(),
            r.solutions
        );
        let opts = IkOptions {
            respect_limits: false,
            restarts: 0,
            max_iterations: 200,
            ..IkOptions::default()
        };
        for _ in 0..starts {
            let qs = random_q(model, &mut rng);
            let n = ik(model, &mut data, &t, Some(&qs), frame, &opts).unwrap();
            if n.report.status == IkStatus::Converged
                && n.report.position_error < 1e-10
                && n.report.orientation_error < 1e-10
            {
                assert!(
                    r.solutions.iter().any(|s| dist(model, s, &n.q) < 1e-5),
                    "{}: numeric solution {:?} missed by ik_all ({} solutions)",
                    model.name(),
                    n.q,
                    r.solutions.len()
                );
            }
        }
        counts.push(r.solutions.len());
    }
    counts
}

fn std_dh(rows: &[(f64, f64, f64, f64)], name: &str) -> Model {
    let links = rows
        .iter()
        .map(|&(a, alpha, d, theta)| {
            DhLink::revolute(a, alpha, d, theta).with_limits(-2.0 * PI, 2.0 * PI)
        })
        .collect();
    DhTable::new(DhConvention::Standard, links)
        .to_model(name)
        .unwrap()
}

/// The KUKA KR5 (alpha2 = pi): the MATLAB Toolbox's mdl_KR5, rows (a, alpha, d, theta).
fn kr5() -> Model {
    std_dh(
        &[
            (0.18, -FRAC_PI_2, 0.4, 0.0),
            (0.6, PI, 0.0, 0.0),
            (0.12, FRAC_PI_2, 0.0, 0.0),
            (0.0, FRAC_PI_2, -0.62, 0.0),
            (0.0, -FRAC_PI_2, 0.0, 0.0),
            (0.0, PI, -0.115, 0.0),
        ],
        "kr5",
    )
}

#[test]
fn puma560_standard_dh() {
    let c = check_arm(&models::puma560().unwrap(), "spherical_wrist", 6, 150, 1);
    assert!(c.iter().all(|k| *k == 8), "{c:?}");
}

#[test]
fn puma560_modified_dh_craig() {
    // Craig's table (a_{i-1}, alpha_{i-1}, d_i)
    let rows = [
        (0.0, 0.0, 0.0),
        (0.0, -FRAC_PI_2, 0.0),
        (0.4318, 0.0, 0.15005),
        (0.0203, -FRAC_PI_2, 0.4318),
        (0.0, FRAC_PI_2, 0.0),
        (0.0, -FRAC_PI_2, 0.0),
    ];
    let links = rows
        .iter()
        .map(|&(a, alpha, d)| DhLink::revolute(a, alpha, d, 0.0).with_limits(-PI, PI))
        .collect();
    let m = DhTable::new(DhConvention::Modified, links)
        .to_model("puma_craig")
        .unwrap();
    let c = check_arm(&m, "spherical_wrist", 5, 150, 2);
    assert!(c.iter().all(|k| *k == 8), "{c:?}");
}

#[test]
fn kr5_alpha2_pi() {
    let m = kr5();
    let c = check_arm(&m, "spherical_wrist", 5, 150, 3);
    // with a shoulder offset one shoulder branch may miss the elbow's reach: 4 or 8
    assert!(
        c.iter().all(|k| *k == 8 || *k == 4) && c.contains(&8),
        "{c:?}"
    );
}

#[test]
fn stanford_rrprrr() {
    let m = models::stanford().unwrap();
    check_arm(&m, "spherical_wrist", 6, 150, 4);
}

#[test]
fn notes_elbow_arm() {
    let m = models::elbow_spherical_wrist(0.4, 0.4, 0.35, 0.1).unwrap();
    check_arm(&m, "spherical_wrist", 5, 150, 5);
}

fn ur(d1: f64, a2: f64, a3: f64, d4: f64, d5: f64, d6: f64) -> Model {
    std_dh(
        &[
            (0.0, FRAC_PI_2, d1, 0.0),
            (a2, 0.0, 0.0, 0.0),
            (a3, 0.0, 0.0, 0.0),
            (0.0, FRAC_PI_2, d4, 0.0),
            (0.0, -FRAC_PI_2, d5, 0.0),
            (0.0, 0.0, d6, 0.0),
        ],
        "ur",
    )
}

#[test]
fn ur_family_three_parallel() {
    for (i, m) in [
        models::ur5().unwrap(),
        ur(0.1519, -0.24365, -0.21325, 0.11235, 0.08535, 0.0819),
        ur(0.1273, -0.612, -0.5723, 0.163941, 0.1157, 0.0922),
    ]
    .iter()
    .enumerate()
    {
        let c = check_arm(m, "three_parallel", 5, 150, 10 + i as u64);
        // q1 (2) x q5 (2) x elbow (2, where the planar two-link reaches)
        assert!(
            c.iter().all(|k| k % 2 == 0 && *k <= 8) && c.contains(&8),
            "{c:?}"
        );
    }
}

#[test]
fn random_spherical_wrist_arms() {
    // random shoulders of each closed-form kind, then a spherical wrist
    let mut rng = ChaCha8Rng::seed_from_u64(77);
    for k in 0..12 {
        let mut r = |s: f64| rng.random_range(-s..s);
        let a1 = if k % 3 == 1 { 0.0 } else { r(0.3) };
        let alpha2 = if k % 3 == 0 { 0.0 } else { r(3.0) };
        let rows = [
            (a1, r(3.0), r(0.4), r(1.0)),
            (0.3 + r(0.2), alpha2, r(0.3), r(1.0)),
            (r(0.2), r(3.0), r(0.3), r(1.0)),
            (0.0, r(3.0), 0.3 + r(0.1), r(1.0)),
            (0.0, r(3.0), 0.0, r(1.0)),
            (r(0.1), r(3.0), r(0.2), r(1.0)),
        ];
        let m = std_dh(&rows, "random_wrist");
        if k % 3 == 2 {
            // neither 2 || 3 nor 1 meeting 2 (a1 != 0, alpha2 random): only the other cases solve it
            continue;
        }
        check_arm(&m, "spherical_wrist", 3, 100, 100 + k);
    }
}

#[test]
fn wrist_at_the_base_by_reversal() {
    // a reversed Puma-like chain built by hand: a spherical joint at the base, then 2 || 3
    let rows = [
        (0.0, -FRAC_PI_2, 0.3, 0.0),
        (0.0, FRAC_PI_2, 0.0, 0.0),
        (0.0, -FRAC_PI_2, 0.15, 0.0),
        (0.4, 0.0, 0.1, 0.0),
        (0.35, FRAC_PI_2, 0.0, 0.0),
        (0.1, 0.0, 0.05, 0.0),
    ];
    let m = std_dh(&rows, "wrist_base");
    check_arm(&m, "spherical_wrist", 5, 100, 55);
}

#[test]
fn singular_and_unreachable_targets() {
    let mut data;
    // Puma wrist singularity q5 = 0: q4 + q6 fixed, as data
    let p = models::puma560().unwrap();
    data = Data::new(&p);
    let q = [0.4, 0.7, -0.5, 0.3, 0.0, 0.2];
    let t = fk(&p, &q, p.end_effector());
    let r = solve(&p, &mut data, &t);
    assert_eq!(r.status, ClosedFormStatus::Singular);
    let f = r.free.clone().unwrap();
    assert_eq!(
        (f.kind, f.joints.clone(), f.combination.as_str()),
        ("wrist", vec![3, 5], "q4 + q6")
    );
    assert!((f.value.unwrap() - 0.5).abs() < 1e-9);
    // the family is exact: q4 + s, q6 - s reproduces the target
    let on_family: Vec<_> = r
        .solutions
        .iter()
        .filter(|s| s[4].sin().abs() < 1e-9)
        .collect();
    assert!(!on_family.is_empty());
    for s in on_family {
        let mut x = s.clone();
        x[3] += 0.7;
        x[5] -= 0.7;
        let (ep, er) = pose_error(&fk(&p, &x, p.end_effector()), &t);
        assert!(ep < 1e-9 && er < 1e-9);
    }
    // UR5 wrist q5 = 0: joints 2, 3, 4, 6 parallel; the family moves q2, q3, q4, q6
    let u = models::ur5().unwrap();
    data = Data::new(&u);
    let t = fk(&u, &[0.4, -1.1, 1.2, -0.5, 0.0, 0.7], u.end_effector());
    let r = solve(&u, &mut data, &t);
    assert_eq!(r.status, ClosedFormStatus::Singular, "{}", r.detail);
    let f = r.free.clone().unwrap();
    assert_eq!(f.kind, "wrist");
    assert!(
        f.joints.contains(&5) && !f.joints.contains(&0) && !f.joints.contains(&4),
        "{f:?}"
    );
    // elbow stretched (q3 = 0 on the Puma is not stretched: a3 and d4 offset); UR elbow q3 = 0
    let q0 = [0.4, -1.1, 0.0, -0.5, 0.9, 0.7];
    let t = fk(&u, &q0, u.end_effector());
    let r = solve(&u, &mut data, &t);
    assert_eq!(r.status, ClosedFormStatus::Singular, "{}", r.detail);
    // the other branches do not reach the stretched elbow's distance: q0 alone, reported once
    assert!(r.free.is_none() && r.solutions.iter().any(|s| dist(&u, s, &q0) < 1e-7));
    assert!(r.solutions.iter().filter(|s| s[2].abs() < 1e-6).count() == 1);
    // unreachable
    let far = SE3::translation(2.0, 2.0, 2.0);
    let r = solve(&u, &mut data, &far);
    assert_eq!(r.status, ClosedFormStatus::Unreachable);
    assert!(r.solutions.is_empty() && !r.detail.is_empty());
    data = Data::new(&p);
    let r = solve(&p, &mut data, &far);
    assert_eq!(r.status, ClosedFormStatus::Unreachable);
}

/// `ik_all` finds the same solution set (to 1e-8) on `m` and on `m` read back from its URDF,
/// for `targets` random reachable targets drawn from `rng`; both by `solver` when given.
fn same_set_as_urdf(m: &Model, rng: &mut ChaCha8Rng, targets: usize, solver: Option<&str>) {
    let u = denavit::model::urdf::from_str(&m.to_urdf().unwrap()).unwrap();
    let (mut d1, mut d2) = (Data::new(m), Data::new(&u));
    for _ in 0..targets {
        let q0 = random_q(m, rng);
        let t = fk(m, &q0, m.end_effector());
        let tu = fk(&u, &q0, u.end_effector());
        let a = solve(m, &mut d1, &t);
        let b = solve(&u, &mut d2, &tu);
        if let Some(s) = solver {
            assert_eq!((a.solver, b.solver), (s, s), "{}", m.name());
        }
        assert_eq!(a.solutions.len(), b.solutions.len(), "{}", m.name());
        for s in &a.solutions {
            assert!(
                b.solutions.iter().any(|x| dist(m, x, s) < 1e-8),
                "{}",
                m.name()
            );
        }
    }
}

#[test]
fn same_set_from_dh_and_from_urdf() {
    for m in [
        models::puma560().unwrap(),
        models::ur5().unwrap(),
        models::stanford().unwrap(),
    ] {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        same_set_as_urdf(&m, &mut rng, 4, None);
    }
}

fn random_general_6r(rng: &mut ChaCha8Rng) -> Vec<(f64, f64, f64, f64)> {
    (0..6)
        .map(|_| {
            (
                rng.random_range(0.1..0.5),
                rng.random_range(0.3..2.8) * if rng.random_bool(0.5) { 1.0 } else { -1.0 },
                rng.random_range(-0.3..0.3),
                rng.random_range(-1.0..1.0),
            )
        })
        .collect()
}

#[test]
fn general_6r_random_dh() {
    let mut rng = ChaCha8Rng::seed_from_u64(600);
    let mut all = Vec::new();
    for k in 0..6 {
        let rows = random_general_6r(&mut rng);
        let m = std_dh(&rows, "general");
        let c = check_arm(&m, "general_6r", 4, 300, 600 + k);
        assert!(
            c.iter().all(|n| *n % 2 == 0 && *n <= 16 && *n >= 2),
            "{c:?}"
        );
        all.extend(c);
    }
    eprintln!("general 6R counts {all:?}");
    // far outside the workspace: unreachable, with a reason
    let m = std_dh(&random_general_6r(&mut rng), "general");
    let mut data = Data::new(&m);
    let far = SE3::translation(5.0, 0.0, 1.0);
    let r = solve(&m, &mut data, &far);
    assert_eq!(
        (r.solver, r.status),
        ("general_6r", ClosedFormStatus::Unreachable)
    );
    assert!(r.solutions.is_empty() && !r.detail.is_empty());
}

#[test]
fn general_6r_same_set_from_urdf() {
    let mut rng = ChaCha8Rng::seed_from_u64(610);
    for _ in 0..3 {
        let m = std_dh(&random_general_6r(&mut rng), "general");
        same_set_as_urdf(&m, &mut rng, 3, Some("general_6r"));
    }
}

#[test]
fn general_6r_pairs_meeting_or_parallel_without_a_family() {
    // one pair of successive axes meeting (a2 = 0: axes 2, 3) or parallel (alpha1 = 0: axes 1,
    // 2), nothing else special: no family applies, the elimination does
    // (a5 = 0: axes 5 and 6 meet, a wrist that is not spherical); `solver` names the structure
    let mut rng = ChaCha8Rng::seed_from_u64(620);
    for k in 0..4 {
        let mut rows = random_general_6r(&mut rng);
        let name = match k % 3 {
            0 => {
                rows[1].0 = 0.0;
                "two_intersecting"
            }
            1 => {
                rows[0].1 = 0.0;
                "two_parallel"
            }
            _ => {
                rows[4].0 = 0.0;
                "two_intersecting"
            }
        };
        let m = std_dh(&rows, "pair");
        let c = check_arm(&m, name, 3, 250, 620 + k);
        assert!(c.iter().all(|n| *n % 2 == 0 && *n <= 16), "{c:?}");
        eprintln!("pair case {k}: counts {c:?}");
    }
}

#[test]
fn general_6r_on_special_arms_cross_check() {
    use denavit::algorithm::ik_geo::families::Family;
    use denavit::algorithm::ik_geo::geometry::Chain;
    use denavit::algorithm::ik_geo::{general, ik_all_on};
    let mut rng = ChaCha8Rng::seed_from_u64(630);
    for m in [models::puma560().unwrap(), models::ur5().unwrap(), kr5()] {
        let mut data = Data::new(&m);
        let chain = Chain::extract(&m, &mut data, m.end_effector(), &[], None).unwrap();
        let ok = general::applicable(&chain);
        eprintln!("{}: general 6R applicable {ok}", m.name());
        if !ok {
            continue;
        }
        for _ in 0..3 {
            let q0 = random_q(&m, &mut rng);
            let t = fk(&m, &q0, m.end_effector());
            let a = solve(&m, &mut data, &t);
            let g = ik_all_on(&m, &chain, Family::General6R, &t).unwrap();
            assert_eq!(a.solutions.len(), g.solutions.len(), "{}", m.name());
            for s in &a.solutions {
                assert!(g.solutions.iter().any(|x| dist(&m, x, s) < 1e-8));
            }
        }
    }
}

#[test]
fn fast_sin_cos_matches_the_standard_library() {
    use denavit::algorithm::ik_geo::subproblems::sin_cos;
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut worst = 0.0_f64;
    for i in 0..200_000 {
        let x: f64 = match i % 3 {
            0 => rng.random_range(-7.0..7.0),
            1 => rng.random_range(-1e3..1e3),
            _ => rng.random_range(-1e-3..1e-3),
        };
        let (s, c) = sin_cos(x);
        let (s0, c0) = x.sin_cos();
        worst = worst.max((s - s0).abs()).max((c - c0).abs());
    }
    // odd multiples of pi / 4 sit on the rounding ties of the reduction; 99_999 near its end
    for x in [
        0.0,
        PI,
        -PI,
        FRAC_PI_2,
        2.0 * PI,
        0.75 * PI,
        -0.75 * PI,
        1.25 * PI,
        -99_999.0,
        99_999.0,
        1e6,
        f64::NAN,
    ] {
        let (s, c) = sin_cos(x);
        let (s0, c0) = x.sin_cos();
        assert!(
            (s - s0).abs() <= 4e-16 || (s.is_nan() && s0.is_nan()),
            "{x}"
        );
        assert!(
            (c - c0).abs() <= 4e-16 || (c.is_nan() && c0.is_nan()),
            "{x}"
        );
    }
    assert!(worst < 4e-16, "{worst:e}");
}

/// The chain's FK (the local form: a rotation about z, then a fixed product, per joint) against
/// the product of the joint motions about the lines, on revolute and prismatic chains and on
/// reversed chains; and the vector Rodrigues and angle-only subproblem 1 against the matrix
/// forms.
#[test]
fn chain_fk_local_form_matches_the_product_of_joint_motions() {
    use denavit::algorithm::ik_geo::geometry::Chain;
    use denavit::algorithm::ik_geo::subproblems::{rot, rot_vec, sp1, sp1_angle};
    let mut rng = ChaCha8Rng::seed_from_u64(77);
    let gen = random_general_6r(&mut rng);
    for m in [
        models::puma560().unwrap(),
        models::ur5().unwrap(),
        models::stanford().unwrap(),
        std_dh(&gen, "general"),
    ] {
        let mut data = Data::new(&m);
        let c = Chain::extract(&m, &mut data, m.end_effector(), &[], None).unwrap();
        for chain in [c.clone(), c.reversed()] {
            for _ in 0..50 {
                let q: [f64; 6] = std::array::from_fn(|_| rng.random_range(-4.0..4.0));
                let b = chain.fk_product(&q);
                for a in [chain.fk(&q), chain.fk_portable(&q)] {
                    assert!((a.rot - b.rot).amax() < 1e-14, "{}", m.name());
                    assert!((a.trans - b.trans).amax() < 1e-14 * chain.scale.max(1.0));
                }
            }
        }
        // the chain's FK is the model's FK of the chain joints
        for _ in 0..10 {
            let q: [f64; 6] = std::array::from_fn(|_| rng.random_range(-2.0..2.0));
            let mut full = vec![0.0; m.dof()];
            for (k, j) in c.joints.iter().enumerate() {
                full[*j] = q[k];
            }
            let (ep, er) = pose_error(&c.fk(&q), &fk(&m, &full, m.end_effector()));
            assert!(ep < 1e-12 && er < 1e-12, "{}", m.name());
        }
    }
    for _ in 0..1000 {
        let k = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        )
        .normalize();
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let th = rng.random_range(-7.0..7.0);
        assert!((rot_vec(&k, th, &v) - rot(&k, th) * v).amax() < 1e-15);
        let w = rot(&k, th) * v;
        let d = sp1_angle(&v, &w, &k) - sp1(&v, &w, &k).0;
        assert!(d.abs() < 1e-12, "{d}");
    }
}

#[test]
fn fast_atan2_matches_the_standard_library() {
    use denavit::algorithm::ik_geo::subproblems::atan2;
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let mut worst = 0.0_f64;
    for i in 0..300_000 {
        let (y, x): (f64, f64) = match i % 4 {
            0 => (rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)),
            1 => (rng.random_range(-1e6..1e6), rng.random_range(-1e-6..1e-6)),
            2 => (rng.random_range(-1e-9..1e-9), rng.random_range(-3.0..3.0)),
            _ => {
                // near the reduction's breakpoints |y / x| = 7/16, 11/16, 1
                let t = [0.4375, 0.6875, 1.0][i % 3] * (1.0 + rng.random_range(-1e-12..1e-12));
                let x = rng.random_range(-2.0..2.0);
                (t * x * if rng.random_bool(0.5) { 1.0 } else { -1.0 }, x)
            }
        };
        let (a, b) = (atan2(y, x), y.atan2(x));
        worst = worst.max((a - b).abs() / (b.abs() * f64::EPSILON).max(f64::MIN_POSITIVE));
    }
    assert!(worst <= 2.0, "{worst} ulp");
    for (y, x) in [
        (0.0, 0.0),
        (-0.0, 0.0),
        (0.0, -0.0),
        (-0.0, -0.0),
        (0.0, -1.0),
        (-0.0, -1.0),
        (0.0, 1.0),
        (-0.0, 1.0),
        (1.0, 0.0),
        (1.0, -0.0),
        (-1.0, 0.0),
        (1.0, 1.0),
        (-1.0, -1.0),
        (1e-300, 1e300),
        (1e300, 1e-300),
        (f64::INFINITY, 1.0),
        (1.0, f64::NEG_INFINITY),
        (f64::NAN, 1.0),
    ] {
        let (a, b) = (atan2(y, x), y.atan2(x));
        assert!(
            (a - b).abs() <= 2.0 * f64::EPSILON * b.abs()
                && a.is_sign_negative() == b.is_sign_negative()
                || (a.is_nan() && b.is_nan()),
            "atan2({y}, {x}) = {a}, std {b}"
        );
    }
}
