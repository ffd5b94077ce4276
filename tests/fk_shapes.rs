//! Forward kinematics with the placement shapes the model finds when it is built (identity,
//! translation-only, rotations about a coordinate axis, general; zero translations), against
//! the plain product `world_from_parent * placement * joint(q)` formed with dense matrices.
//!
//! Two checks per model and configuration: every joint and frame pose within 1e-14 of that
//! reference, and the shortcuts equal to the dense product of what the pass itself stored, with
//! `==` (bit for bit up to the sign of a zero): `world_from_joint[i] ==
//! world_from_joint[parent] * parent_from_joint[i]` and `world_from_frame[k] ==
//! world_from_joint[j] * placement_k`.

mod common;

use denavit::algorithm::kinematics::{
    forward_kinematics_support_unchecked, forward_kinematics_unchecked,
};
use denavit::algorithm::{
    forward_kinematics, frame_placement, frame_poses_row_major, update_frames,
};
use denavit::{
    models, Data, DhConvention, DhLink, DhTable, FrameKind, JointType, Model, ModelBuilder, SE3,
};
use nalgebra::{Unit, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A placement of one of the shapes the kinematics specialises, exact zeros and ones where the
/// shape has them (`SE3::rot_x` etc. build them so).
fn rand_placement(rng: &mut ChaCha8Rng) -> SE3 {
    let t = Vector3::new(
        rng.random_range(-0.5..0.5),
        rng.random_range(-0.5..0.5),
        rng.random_range(-0.5..0.5),
    );
    let a = rng.random_range(-3.0..3.0);
    let mut x = match rng.random_range(0..6) {
        0 => SE3::identity(),
        1 => SE3::rot_x(a),
        2 => SE3::rot_y(a),
        3 => SE3::rot_z(a),
        4 => SE3::rotation(&Unit::new_normalize(common::rand_unit(rng)), a),
        // a URDF-like rotation by pi/2: 6e-17 where the zeros would be
        _ => SE3::from_rpy_xyz([std::f64::consts::FRAC_PI_2, 0.0, 0.0], [0.0; 3]),
    };
    if rng.random_bool(0.6) {
        x.trans = t;
    }
    // some translations along one axis only, as URDF offsets often are
    if rng.random_bool(0.2) {
        x.trans = Vector3::new(0.0, t.y, 0.0);
    }
    x
}

/// A random tree whose joint and frame placements draw every shape, revolute and prismatic
/// joints about coordinate and general axes, frames on joints and on the world.
fn shaped_tree(seed: u64, n: usize) -> Model {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut b = ModelBuilder::new("shaped");
    for i in 0..n {
        let parent = if i == 0 || rng.random_bool(0.1) {
            None
        } else {
            Some(rng.random_range(0..i))
        };
        let jt = if rng.random_bool(0.3) {
            JointType::Prismatic
        } else {
            JointType::Revolute
        };
        let axis = match rng.random_range(0..7) {
            0 => Vector3::x(),
            1 => -Vector3::y(),
            2 => Vector3::z(),
            3 => -Vector3::x(),
            4 => Vector3::y(),
            5 => -Vector3::z(),
            _ => common::rand_unit(&mut rng),
        };
        let placement = rand_placement(&mut rng);
        let j = b
            .add_joint(&format!("j{i}"), parent, placement, jt, axis, None)
            .unwrap();
        b.add_inertia(j, common::rand_inertia(&mut rng));
        for k in 0..rng.random_range(0..3) {
            let p = rand_placement(&mut rng);
            b.add_frame(&format!("f{i}_{k}"), Some(j), p, FrameKind::Link)
                .unwrap();
        }
    }
    let p = rand_placement(&mut ChaCha8Rng::seed_from_u64(seed + 1000));
    b.add_frame("on_world", None, p, FrameKind::Link).unwrap();
    b.build().unwrap()
}

fn random_dh(seed: u64, conv: DhConvention) -> Model {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = rng.random_range(2..9);
    let links: Vec<DhLink> = (0..n)
        .map(|_| {
            // alpha of 0 and +-pi/2 as in real arms, and general ones
            let al = [
                0.0,
                std::f64::consts::FRAC_PI_2,
                -std::f64::consts::FRAC_PI_2,
                0.7,
            ][rng.random_range(0..4)];
            let a = if rng.random_bool(0.5) {
                0.0
            } else {
                rng.random_range(-1.0..1.0)
            };
            let d = rng.random_range(-1.0..1.0);
            let th = rng.random_range(-3.0..3.0);
            if rng.random_bool(0.3) {
                DhLink::prismatic(a, al, d, th)
            } else {
                DhLink::revolute(a, al, d, th)
            }
        })
        .collect();
    let mut table = DhTable::new(conv, links);
    table.tool = SE3::translation(0.0, 0.0, 0.1);
    table.to_model("dh").unwrap()
}

fn models_under_test() -> Vec<Model> {
    let mut v = vec![
        models::ur5().unwrap(),
        models::puma560().unwrap(),
        models::stanford().unwrap(),
        models::cartesian().unwrap(),
    ];
    for seed in 0..12 {
        v.push(shaped_tree(seed, 3 + 2 * seed as usize));
        v.push(random_dh(seed, DhConvention::Standard));
        v.push(random_dh(seed + 100, DhConvention::Modified));
    }
    let shape = common::TreeShape {
        link_offset: [0.1, 0.0, -0.2],
        ..common::TreeShape::GENERAL
    };
    v.push(common::random_tree(5, 20, &shape));
    v.push(common::branching_urdf());
    v.extend(common::erd_robots());
    v
}

/// `world_from_joint` of every joint by dense products of `placement * transform(q)`.
fn reference_fk(m: &Model, q: &[f64]) -> Vec<SE3> {
    let mut w: Vec<SE3> = Vec::new();
    for i in 0..m.dof() {
        let local =
            m.joint_placements()[i] * m.joint_types()[i].transform(&m.joint_axes()[i], q[i]);
        let world = match m.parents()[i] {
            Some(p) => w[p] * local,
            None => local,
        };
        w.push(world);
    }
    w
}

fn assert_near(what: &str, got: &SE3, want: &SE3) {
    assert!(got.approx_eq(want, 1e-14), "{what}: {got:?} vs {want:?}");
}

/// `==` entry by entry (so `-0 == 0`): the shortcuts are the dense product to the sign of a zero.
fn assert_same(what: &str, got: &SE3, want: &SE3) {
    assert!(
        got.rot == want.rot && got.trans == want.trans,
        "{what}: {got:?} vs {want:?}"
    );
}

#[test]
fn shaped_placements_give_the_dense_product() {
    let models = models_under_test();
    assert!(models.len() >= 40);
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let (mut joints, mut frames) = (0, 0);
    for m in &models {
        let mut d = Data::new(m);
        for _ in 0..4 {
            let q: Vec<f64> = (0..m.dof()).map(|_| rng.random_range(-3.0..3.0)).collect();
            forward_kinematics(m, &mut d, &q).unwrap();
            update_frames(m, &mut d);
            let want = reference_fk(m, &q);
            for i in 0..m.dof() {
                let what = format!("{} joint {i}", m.name());
                assert_near(&what, &d.world_from_joint[i], &want[i]);
                let local = m.joint_placements()[i]
                    * m.joint_types()[i].transform(&m.joint_axes()[i], q[i]);
                assert_near(&what, &d.parent_from_joint[i], &local);
                let dense = match m.parents()[i] {
                    Some(p) => d.world_from_joint[p] * d.parent_from_joint[i],
                    None => d.parent_from_joint[i],
                };
                assert_same(&what, &d.world_from_joint[i], &dense);
                joints += 1;
            }
            for (k, f) in m.frames().iter().enumerate() {
                let what = format!("{} frame {}", m.name(), f.name);
                let (dense, want) = match f.parent {
                    Some(j) => (d.world_from_joint[j] * f.placement, want[j] * f.placement),
                    None => (f.placement, f.placement),
                };
                assert_same(&what, &d.world_from_frame[k], &dense);
                assert_same(&what, &frame_placement(m, &d, k), &dense);
                assert_near(&what, &d.world_from_frame[k], &want);
                frames += 1;
            }
        }
    }
    eprintln!("{joints} joint poses and {frames} frame poses checked");
}

/// The support pass (used by the frame Jacobian) computes the same poses as the full pass.
#[test]
fn support_kinematics_equal_the_full_pass() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for m in &models_under_test() {
        let q: Vec<f64> = (0..m.dof()).map(|_| rng.random_range(-3.0..3.0)).collect();
        let mut full = Data::new(m);
        forward_kinematics(m, &mut full, &q).unwrap();
        for j in 0..m.dof() {
            let mut d = Data::new(m);
            forward_kinematics_support_unchecked(m, &mut d, &q, j);
            let mut k = Some(j);
            while let Some(i) = k {
                assert_eq!(d.world_from_joint[i], full.world_from_joint[i]);
                assert_eq!(d.parent_from_joint[i], full.parent_from_joint[i]);
                k = m.parents()[i];
            }
        }
    }
}

/// `frame_poses_row_major` (Python's `fk_frames` kernel) writes what `update_frames` stores,
/// bit for bit, as row-major 4x4 matrices with the bottom row `0 0 0 1`, and reports every
/// translation finite.
#[test]
fn row_major_frame_poses_equal_update_frames() {
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    for m in &models_under_test() {
        let mut d = Data::new(m);
        let mut out = vec![f64::NAN; 16 * m.nframes()];
        for _ in 0..3 {
            let q: Vec<f64> = (0..m.dof()).map(|_| rng.random_range(-3.0..3.0)).collect();
            forward_kinematics(m, &mut d, &q).unwrap();
            assert!(frame_poses_row_major(m, &d, &mut out).unwrap());
            update_frames(m, &mut d);
            for (k, t) in d.world_from_frame.iter().enumerate() {
                let o = &out[16 * k..16 * (k + 1)];
                for r in 0..3 {
                    for c in 0..3 {
                        assert_eq!(
                            o[4 * r + c].to_bits(),
                            t.rot[(r, c)].to_bits(),
                            "{} frame {k}",
                            m.name()
                        );
                    }
                    assert_eq!(
                        o[4 * r + 3].to_bits(),
                        t.trans[r].to_bits(),
                        "{} frame {k}",
                        m.name()
                    );
                }
                assert_eq!(&o[12..], &[0.0, 0.0, 0.0, 1.0]);
            }
        }
    }
}

/// A pose that overflows (two finite but huge slides along one axis add up to infinity) is
/// reported, and a wrong output length is a `SizeMismatch`, not a panic.
#[test]
fn row_major_frame_poses_report_overflow_and_wrong_sizes() {
    let mut b = ModelBuilder::new("slides");
    let (z, id) = (Vector3::z(), SE3::identity());
    let s0 = b
        .add_joint("s0", None, id, JointType::Prismatic, z, None)
        .unwrap();
    let s1 = b
        .add_joint("s1", Some(s0), id, JointType::Prismatic, z, None)
        .unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    b.add_inertia(s0, common::rand_inertia(&mut rng));
    b.add_inertia(s1, common::rand_inertia(&mut rng));
    b.add_frame(
        "tip",
        Some(s1),
        SE3::translation(0.0, 0.0, 0.1),
        FrameKind::Link,
    )
    .unwrap();
    let m = b.build().unwrap();
    let tip = m.frame_names().iter().position(|n| n == "tip").unwrap();
    let mut d = Data::new(&m);
    let mut out = vec![0.0; 16 * m.nframes()];
    forward_kinematics(&m, &mut d, &[1.0, 2.0]).unwrap();
    assert!(frame_poses_row_major(&m, &d, &mut out).unwrap());
    assert_eq!(out[16 * tip + 11], 3.1);
    forward_kinematics_unchecked(&m, &mut d, &[1.7e308, 1.7e308]);
    assert!(!frame_poses_row_major(&m, &d, &mut out).unwrap());
    assert_eq!(out[16 * tip + 11], f64::INFINITY);
    for len in [0, 16 * m.nframes() - 1, 16 * m.nframes() + 16] {
        let mut o = vec![0.0; len];
        match frame_poses_row_major(&m, &d, &mut o) {
            Err(denavit::Error::SizeMismatch { expected, got, .. }) => {
                assert_eq!((expected, got), (16 * m.nframes(), len))
            }
            r => panic!("length {len}: {r:?}"),
        }
    }
}
