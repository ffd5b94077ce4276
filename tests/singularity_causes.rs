//! The geometric causes and kinds of the classic singular families, the unit-free verdict, the
//! generic rank and redundant arms. Singular configurations are derived here from the joint
//! axes as lines (forward kinematics of the joint frames), never from the Jacobian under test.

use denavit::algorithm::forward_kinematics;
use denavit::algorithm::singularity::{
    find_singularity, singularity, Axes, Cause, Relation, SearchOptions, SingularityKind,
    SingularityReport,
};
use denavit::model::dh::{DhConvention, DhLink, DhTable};
use denavit::spatial::SE3;
use denavit::{models, Data, Model};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, PI};

fn report(model: &Model, q: &[f64]) -> SingularityReport {
    let mut d = Data::new(model);
    singularity(model, &mut d, q, model.end_effector(), &Axes::All, None).unwrap()
}

/// Point and unit direction of joint `j`'s axis in world coordinates.
fn line(model: &Model, q: &[f64], j: usize) -> (Vector3<f64>, Vector3<f64>) {
    let mut d = Data::new(model);
    forward_kinematics(model, &mut d, q).unwrap();
    let t = d.world_from_joint[j];
    (t.trans, (t.rot * model.joint_axes()[j]).normalize())
}

/// The point where the axes of joints `a` and `b` meet (closest point of the two lines).
fn meet(model: &Model, q: &[f64], a: usize, b: usize) -> Vector3<f64> {
    let (oa, za) = line(model, q, a);
    let (ob, zb) = line(model, q, b);
    let w = oa - ob;
    let c = za.dot(&zb);
    let (d, e) = (za.dot(&w), zb.dot(&w));
    let s = (c * e - d) / (1.0 - c * c);
    let t = (e - c * d) / (1.0 - c * c);
    let (pa, pb) = (oa + za * s, ob + zb * t);
    assert!((pa - pb).norm() < 1e-12, "axes {a} and {b} do not meet");
    pa
}

/// A root of `f` on [lo, hi] by sign change on a grid, then bisection.
fn root(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    let n = 400;
    let x = |k: usize| lo + (hi - lo) * k as f64 / n as f64;
    for k in 0..n {
        let (mut a, mut b) = (x(k), x(k + 1));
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

fn has<'a>(r: &'a SingularityReport, joints: &[usize], relation: Relation) -> &'a Cause {
    r.causes
        .iter()
        .find(|c| c.joints == joints && c.relation == relation)
        .unwrap_or_else(|| panic!("no {relation:?} cause on {joints:?}:\n{r}"))
}

fn singular(r: &SingularityReport, kind: SingularityKind) {
    assert!(r.is_singular && r.rank == 5 && r.generic_rank == 6, "{r}");
    assert_eq!(r.kind, kind, "{r}");
    assert!(!r.causes.is_empty());
    assert!(format!("{r}").contains("cause: "), "{r}");
}

fn notes_arm() -> Model {
    models::elbow_spherical_wrist(0.4, 0.4, 0.35, 0.1).unwrap()
}

fn iiwa_table() -> DhTable {
    // KUKA LBR iiwa 14 R820 in standard DH as the Robotics Toolbox's LWR4 model with the R820
    // link lengths: a = 0, d = [0.36, 0, 0.42, 0, 0.4, 0, 0.126] m.
    let d = [0.36, 0.0, 0.42, 0.0, 0.4, 0.0, 0.126];
    let alpha = [-1.0, 1.0, 1.0, -1.0, -1.0, 1.0, 0.0];
    let lim = [170.0, 120.0, 170.0, 120.0, 170.0, 120.0, 175.0];
    DhTable::new(
        DhConvention::Standard,
        (0..7)
            .map(|i| {
                DhLink::revolute(0.0, alpha[i] * FRAC_PI_2, d[i], 0.0)
                    .with_limits(-lim[i] * PI / 180.0, lim[i] * PI / 180.0)
            })
            .collect(),
    )
}

#[test]
fn ur5_wrist_elbow_and_shoulder_causes() {
    let m = models::ur5().unwrap();
    // Wrist: q5 = 0 turns axis 6 parallel to axes 2, 3, 4 (always parallel in the UR family).
    for q in [
        [0.3, -1.0, 1.2, 0.4, 0.0, 0.5],
        [-2.0, 0.4, -2.2, 1.3, PI, 0.0],
    ] {
        let r = report(&m, &q);
        singular(&r, SingularityKind::Wrist);
        has(&r, &[1, 2, 3, 5], Relation::Parallel);
        assert_eq!(
            r.causes[0].to_string(),
            "the axes of joints 2, 3, 4 and 6 are parallel"
        );
    }
    // Elbow: q3 = 0 or pi puts the parallel axes 2, 3, 4 in one plane (stretched or folded).
    for q3 in [0.0, PI] {
        let r = report(&m, &[0.3, -1.0, q3, 0.4, 0.9, 0.5]);
        singular(&r, SingularityKind::Elbow);
        has(&r, &[1, 2, 3], Relation::Coplanar);
    }
    // Shoulder: the point where axes 5 and 6 meet lies in the plane of axes 1 and 2 (which
    // meet on axis 1): (p56 - o1) . (z1 x z2) = 0, a root in q2.
    let q_of = |q2: f64| [0.3, q2, 1.1, 0.4, 0.9, 0.5];
    let f = |q2: f64| {
        let q = q_of(q2);
        let p = meet(&m, &q, 4, 5);
        let o = meet(&m, &q, 0, 1);
        let (_, z1) = line(&m, &q, 0);
        let (_, z2) = line(&m, &q, 1);
        (p - o).dot(&z1.cross(&z2))
    };
    let q2 = root(f, -PI, 0.0);
    let r = report(&m, &q_of(q2));
    singular(&r, SingularityKind::Shoulder);
    let c = has(&r, &[0, 1, 2, 3, 4, 5], Relation::PointInPlane);
    assert_eq!(
        (c.point_axes.clone(), c.axes.clone()),
        (vec![4, 5], vec![0, 1])
    );
    assert_eq!(
        c.to_string(),
        "the point where the axes of joints 5 and 6 meet lies in the plane of the axes of joints 1 and 2"
    );
    // Independently: the UR determinant factor a2 c2 + a3 c23 + d5 s234 vanishes there.
    let (a2, a3, d5) = (-0.425, -0.39225, 0.09465);
    let q = q_of(q2);
    let v = a2 * q[1].cos() + a3 * (q[1] + q[2]).cos() + d5 * (q[1] + q[2] + q[3]).sin();
    assert!(v.abs() < 1e-9, "{v}");
}

#[test]
fn spherical_wrist_arms_causes() {
    // The notes' arm: axes 2, 3 and 4 are parallel (alpha2 = alpha3 = 0).
    let m = notes_arm();
    let r = report(&m, &[0.3, 0.7, -1.1, 0.4, 0.0, -0.6]);
    singular(&r, SingularityKind::Wrist);
    has(&r, &[3, 5], Relation::Collinear);
    assert_eq!(
        r.causes[0].to_string(),
        "the axes of joints 4 and 6 are collinear"
    );
    for q3 in [0.0, PI] {
        let r = report(&m, &[0.3, 0.5, q3, 0.4, 0.9, -0.6]);
        singular(&r, SingularityKind::Elbow);
        has(&r, &[1, 2, 3], Relation::Coplanar);
    }
    // Wrist centre on axis 1 (q3 = pi/2: a2 cos q2 - a3 sin q2 = 0).
    let q = [0.3, 0.4f64.atan2(0.35), FRAC_PI_2, 0.4, 0.9, -0.6];
    let r = report(&m, &q);
    singular(&r, SingularityKind::Shoulder);
    let c = has(&r, &[0, 3, 4, 5], Relation::Concurrent);
    let w = meet(&m, &q, 3, 4);
    assert!((c.point.unwrap() - w).norm() < 1e-9);

    // Puma 560: wrist, then elbow and shoulder as in tests/singularity.rs, from the lines.
    let m = models::puma560().unwrap();
    let r = report(&m, &[0.2, 0.4, -0.3, 0.5, 0.0, 0.7]);
    singular(&r, SingularityKind::Wrist);
    has(&r, &[3, 5], Relation::Collinear);
    let elbow = |q3: f64| {
        let q = [0.2, 0.4, q3, 0.5, 0.8, 0.7];
        let w = meet(&m, &q, 3, 4);
        let (o2, z2) = line(&m, &q, 1);
        let (o3, _) = line(&m, &q, 2);
        (w - o2).cross(&(w - o3)).dot(&z2)
    };
    let q3 = root(elbow, -3.0, 0.0);
    let r = report(&m, &[0.2, 0.4, q3, 0.5, 0.8, 0.7]);
    singular(&r, SingularityKind::Elbow);
    let c = has(&r, &[1, 2, 3, 4, 5], Relation::PointInPlane);
    assert_eq!(
        (c.point_axes.clone(), c.axes.clone()),
        (vec![3, 4, 5], vec![1, 2])
    );
    let shoulder = |q2: f64| {
        let q = [0.2, q2, 0.3, 0.5, 0.8, 0.7];
        let w = meet(&m, &q, 3, 4);
        let (o1, z1) = line(&m, &q, 0);
        let (_, z2) = line(&m, &q, 1);
        (w - o1).dot(&z1.cross(&z2))
    };
    let q2 = root(shoulder, -0.7, 3.9);
    let r = report(&m, &[0.2, q2, 0.3, 0.5, 0.8, 0.7]);
    singular(&r, SingularityKind::Shoulder);
    let c = has(&r, &[0, 1, 3, 4, 5], Relation::PointInPlane);
    assert_eq!(
        (c.point_axes.clone(), c.axes.clone()),
        (vec![3, 4, 5], vec![0, 1])
    );

    // Stanford: wrist.
    let m = models::stanford().unwrap();
    let r = report(&m, &[0.2, 0.4, 0.5, 0.5, 0.0, 0.7]);
    singular(&r, SingularityKind::Wrist);
    has(&r, &[3, 5], Relation::Collinear);
}

#[test]
fn stanford_arm_singularity_when_the_arm_points_along_axis_1() {
    // theta2 = 0 turns the prismatic axis (z2) parallel to axis 1 (z0): the wrist centre then
    // moves along z0 by joint 3 only, and joints 1 and 2 both move it along one horizontal line.
    let m = models::stanford().unwrap();
    let q = [0.2, 0.0, 0.5, 0.5, 0.8, 0.7];
    let (_, z0) = line(&m, &q, 0);
    let (_, z2) = line(&m, &q, 2);
    assert!(z0.cross(&z2).norm() < 1e-12);
    let r = report(&m, &q);
    assert!(r.is_singular && r.rank == 5, "{r}");
    assert_eq!(r.kind, SingularityKind::Shoulder, "{r}");
    // The wrist centre is then in the plane of axes 1 and 2 (they meet at the shoulder).
    let c = has(&r, &[0, 1, 3, 4, 5], Relation::PointInPlane);
    assert_eq!(
        (c.point_axes.clone(), c.axes.clone()),
        (vec![3, 4, 5], vec![0, 1])
    );
    let (w, (o1, z1), (_, z2)) = (meet(&m, &q, 3, 4), line(&m, &q, 0), line(&m, &q, 1));
    assert!((w - o1).dot(&z1.cross(&z2)).abs() < 1e-12);
}

#[test]
fn random_configurations_have_no_cause() {
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    let iiwa = iiwa_table().to_model("iiwa").unwrap();
    for m in [
        models::ur5().unwrap(),
        notes_arm(),
        models::puma560().unwrap(),
        models::stanford().unwrap(),
        iiwa,
    ] {
        for _ in 0..20 {
            let q: Vec<f64> = (0..m.dof())
                .map(|j| {
                    let (lo, hi) = (m.lower_limits()[j].max(-PI), m.upper_limits()[j].min(PI));
                    rng.random_range(lo..hi)
                })
                .collect();
            let r = report(&m, &q);
            assert!(!r.is_singular && r.kind == SingularityKind::None, "{r}");
            assert!(r.causes.is_empty() && r.structural_directions.ncols() == 0);
        }
    }
}

/// `table` with every length multiplied by `s` (a, d, prismatic limits, base and tool offsets).
fn scaled(table: &DhTable, s: f64) -> Model {
    let mut t = table.clone();
    for l in &mut t.links {
        l.a *= s;
        l.d *= s;
        if l.joint == denavit::model::JointType::Prismatic {
            l.limits = l.limits.map(|(a, b)| (a * s, b * s));
        }
    }
    t.base = SE3::new(t.base.rot, t.base.trans * s);
    t.tool = SE3::new(t.tool.rot, t.tool.trans * s);
    t.to_model("scaled").unwrap()
}

#[test]
fn the_verdict_does_not_depend_on_the_unit_of_length() {
    let robots: Vec<(DhTable, Vec<f64>, usize, f64)> = vec![
        // (table, singular q, the joint to move off it, its singular value)
        (
            models::ur5().unwrap().dh().unwrap().clone(),
            vec![0.3, -1.0, 1.2, 0.4, 0.0, 0.5],
            4,
            0.0,
        ),
        (
            models::ur5().unwrap().dh().unwrap().clone(),
            vec![0.3, -1.0, 0.0, 0.4, 0.9, 0.5],
            2,
            0.0,
        ),
        (
            models::puma560().unwrap().dh().unwrap().clone(),
            vec![0.2, 0.4, -0.3, 0.5, 0.0, 0.7],
            4,
            0.0,
        ),
        (
            notes_arm().dh().unwrap().clone(),
            vec![0.3, 0.5, PI, 0.4, 0.9, -0.6],
            2,
            PI,
        ),
        (
            models::stanford().unwrap().dh().unwrap().clone(),
            vec![0.2, 0.4, 0.5, 0.5, 0.0, 0.7],
            4,
            0.0,
        ),
        (
            iiwa_table(),
            vec![0.3, 0.5, 0.2, 0.0, -0.4, 0.7, 0.1],
            3,
            0.0,
        ),
    ];
    for (table, q, j, at) in robots {
        for offset in [0.0, 1e-7, 0.8] {
            let mut q = q.clone();
            q[j] = at + offset;
            let verdicts: Vec<_> = [1e-3, 1.0, 1e3]
                .iter()
                .map(|&s| {
                    let m = scaled(&table, s);
                    // Prismatic coordinates are lengths too.
                    let qs: Vec<f64> = q
                        .iter()
                        .enumerate()
                        .map(|(k, x)| {
                            if m.joint_types()[k] == denavit::model::JointType::Prismatic {
                                x * s
                            } else {
                                *x
                            }
                        })
                        .collect();
                    let r = report(&m, &qs);
                    let causes: Vec<_> = r
                        .causes
                        .iter()
                        .map(|c| (c.joints.clone(), c.relation))
                        .collect();
                    (r.rank, r.generic_rank, r.is_singular, r.kind, causes)
                })
                .collect();
            assert!(
                verdicts.iter().all(|v| *v == verdicts[1]),
                "q = {q:?}: {verdicts:?}"
            );
            if offset != 1e-7 {
                assert_eq!(verdicts[1].2, offset == 0.0, "{q:?}");
            }
        }
    }
}

#[test]
fn planar_2r_in_a_rotated_plane_with_all_position_rows() {
    let mut table = models::planar_2r(1.0, 0.7, 1.0, 1.0)
        .unwrap()
        .dh()
        .unwrap()
        .clone();
    let base = SE3::rot_x(0.7).mul(&SE3::rot_z(0.4));
    table.base = SE3::new(base.rot, Vector3::new(0.2, -0.1, 0.3));
    let m = table.to_model("tilted_2r").unwrap();
    let normal = base.rot * Vector3::z();
    let mut d = Data::new(&m);
    for q2 in [0.0, PI] {
        let q = [0.6, q2];
        let r = singularity(&m, &mut d, &q, m.end_effector(), &Axes::Position, None).unwrap();
        assert!(r.is_singular && r.rank == 1 && r.generic_rank == 2, "{r}");
        assert_eq!(r.kind, SingularityKind::Translational);
        // Radial: from the first axis's point towards the frame origin.
        let (o1, _) = line(&m, &q, 0);
        let mut df = Data::new(&m);
        forward_kinematics(&m, &mut df, &q).unwrap();
        let p = denavit::algorithm::frame_placement(&m, &df, m.end_effector()).trans;
        let radial = (p - o1).normalize();
        assert_eq!(r.lost_directions.ncols(), 1);
        assert_eq!(r.structural_directions.ncols(), 1);
        let lost = Vector3::from_column_slice(r.lost_directions.column(0).as_slice());
        let st = Vector3::from_column_slice(r.structural_directions.column(0).as_slice());
        assert!(
            (lost.dot(&radial).abs() - 1.0).abs() < 1e-9,
            "{lost} vs {radial}"
        );
        assert!(
            (st.dot(&normal).abs() - 1.0).abs() < 1e-9,
            "{st} vs {normal}"
        );
        let c = has(&r, &[0, 1], Relation::PointInPlane);
        assert!(c.point_axes.is_empty(), "the frame origin: {c}");
    }
    let r = singularity(
        &m,
        &mut d,
        &[0.6, 0.9],
        m.end_effector(),
        &Axes::Position,
        None,
    )
    .unwrap();
    assert!(!r.is_singular && r.rank == 2 && r.generic_rank == 2, "{r}");
    assert_eq!(r.kind, SingularityKind::None);
    assert_eq!(r.lost_directions.ncols(), 0);
    let st = Vector3::from_column_slice(r.structural_directions.column(0).as_slice());
    assert!((st.dot(&normal).abs() - 1.0).abs() < 1e-9);
}

#[test]
fn iiwa_stretched_upright_has_axes_1_3_5_7_collinear() {
    let m = iiwa_table().to_model("iiwa").unwrap();
    let q = [0.3, 0.0, -0.5, 0.0, 0.9, 0.0, 0.2];
    for j in [2, 4, 6] {
        let (o, z) = line(&m, &q, j);
        let (o0, z0) = line(&m, &q, 0);
        assert!(z.cross(&z0).norm() < 1e-12 && (o - o0).cross(&z0).norm() < 1e-12);
    }
    let r = report(&m, &q);
    // Four columns on one line count once: rank 7 - 3.
    assert!(r.is_singular && r.rank == 4 && r.generic_rank == 6, "{r}");
    has(&r, &[0, 2, 4, 6], Relation::Collinear);
    assert_eq!(r.self_motions.ncols(), 3);
    assert!(format!("{r}").contains("self-motion dimension: 3"), "{r}");
    assert_eq!(
        r.causes[0].to_string(),
        "the axes of joints 1, 3, 5 and 7 are collinear"
    );
    // With q3 = q5 = 0 too the axes 2, 4, 6 are parallel and in one plane (through the common
    // axis): one more column lost.
    let r = report(&m, &[0.3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.2]);
    assert!(r.is_singular && r.rank == 3, "{r}");
    has(&r, &[0, 2, 4, 6], Relation::Collinear);
    has(&r, &[1, 3, 5], Relation::Coplanar);
    // A regular configuration has the one-dimensional self-motion of a 7-joint arm.
    let r = report(&m, &[0.3, 0.5, -0.5, 1.0, 0.9, -0.7, 0.2]);
    assert!(!r.is_singular && r.self_motions.ncols() == 1, "{r}");
}

#[test]
fn search_finds_rank_deficient_configurations_of_a_redundant_arm() {
    let m = iiwa_table().to_model("iiwa").unwrap();
    let mut d = Data::new(&m);
    let mut found = 0;
    for q0 in [
        [0.3, 0.2, -0.5, 0.1, 0.9, -0.2, 0.2],
        // near q2 = q6 = 0 (axes 1, 3 and axes 5, 7 collinear) and near q4 = 0
        [0.1, 0.15, 0.4, 1.2, -0.3, 0.1, 0.0],
        [-0.4, 0.5, 0.2, 0.2, 0.4, 0.8, 0.5],
    ] {
        let res = find_singularity(
            &m,
            &mut d,
            &q0,
            m.end_effector(),
            &Axes::All,
            &SearchOptions::default(),
        )
        .unwrap();
        if res.converged {
            found += 1;
            let r = &res.report;
            assert!(r.rank < 6 && r.generic_rank == 6, "{r}");
            assert!(!r.causes.is_empty(), "{r}");
            // The causes are true of the lines: collinear / parallel ones checked here.
            for c in &r.causes {
                if matches!(c.relation, Relation::Collinear | Relation::Parallel) {
                    let (_, z0) = line(&m, &res.q, c.joints[0]);
                    for &j in &c.joints {
                        assert!(line(&m, &res.q, j).1.cross(&z0).norm() < 1e-6, "{c}");
                    }
                }
            }
        }
    }
    assert_eq!(found, 3);
}

#[test]
fn a_general_arm_gets_a_dependent_cause_and_no_named_kind() {
    // No parallel or intersecting axes: its singularities need all six columns.
    let links = vec![
        DhLink::revolute(0.13, 1.1, 0.31, 0.0),
        DhLink::revolute(0.42, -0.4, 0.05, 0.0),
        DhLink::revolute(0.27, 0.9, -0.12, 0.0),
        DhLink::revolute(0.08, -1.3, 0.22, 0.0),
        DhLink::revolute(0.11, 0.7, 0.09, 0.0),
        DhLink::revolute(0.05, 0.0, 0.1, 0.0),
    ];
    let m = DhTable::new(DhConvention::Standard, links)
        .to_model("general")
        .unwrap();
    let mut d = Data::new(&m);
    let q0 = [0.3, 0.5, -0.4, 0.8, 0.2, 0.1];
    let res = find_singularity(
        &m,
        &mut d,
        &q0,
        m.end_effector(),
        &Axes::All,
        &SearchOptions::default(),
    )
    .unwrap();
    let r = &res.report;
    assert!(res.converged && r.rank == 5, "{r}");
    assert_eq!(r.causes.len(), 1, "{r}");
    has(r, &[0, 1, 2, 3, 4, 5], Relation::Dependent);
    assert_eq!(
        r.causes[0].to_string(),
        "the motions of joints 1, 2, 3, 4, 5 and 6 are linearly dependent"
    );
    assert!(
        matches!(
            r.kind,
            SingularityKind::Translational | SingularityKind::Rotational | SingularityKind::Mixed
        ),
        "{r}"
    );
}
