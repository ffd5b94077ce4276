//! The lane kernels of `algorithm::simd` (several configurations per vector) against the scalar
//! kernels they batch: batched RNEA and frame poses equal the single calls to 1e-14 (relative)
//! on random trees (every joint kind, branching parents), the built-in robots, the URDF fixture
//! and, when example-robot-data is installed, UR5, Panda and Talos; on both lane paths
//! (portable, and AVX2 where the CPU has it), for ragged row counts, broadcast inputs and rows
//! that fail (the same error as the one-configuration-per-call batch).

use denavit::algorithm::batch::{self, RowOp};
use denavit::algorithm::simd::{self, Path};
use denavit::algorithm::{self, rnea};
use denavit::model::{FrameKind, Joint, JointType, ModelBuilder};
use denavit::{models, Data, Error, Inertia, Model, SE3};
use nalgebra::{Matrix3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

mod common;

/// Every model compared: the library robots, random trees (and the same trees forced onto the
/// unaligned kernels), one with every joint kind and actuators, the URDF fixture and the
/// example-robot-data robots when found.
fn models_under_test() -> Vec<Model> {
    let mut v = vec![
        models::ur5().unwrap(),
        models::puma560().unwrap(),
        models::stanford().unwrap(),
        models::planar_2r(0.7, 0.5, 1.3, 0.8).unwrap(),
        every_kind(),
    ];
    for (seed, n) in [(1, 4), (2, 9), (3, 15), (4, 24)] {
        let t = common::random_tree(seed, n, &common::TreeShape::MIXED_AXES);
        v.push(t.with_unaligned_joints());
        v.push(t);
    }
    v.push(common::branching_urdf());
    v.extend(common::erd_robots());
    v
}

/// A tree with each of the eight joint kinds (both signs of the aligned axes), branching
/// parents, armature and friction.
fn every_kind() -> Model {
    let g = Vector3::new(0.48, -0.6, 0.64);
    let joints: [(JointType, Vector3<f64>, Option<usize>); 11] = [
        (JointType::Revolute, Vector3::z(), None),
        (JointType::Revolute, Vector3::x(), Some(0)),
        (JointType::Revolute, -Vector3::y(), Some(1)),
        (JointType::Prismatic, Vector3::x(), Some(1)),
        (JointType::Prismatic, -Vector3::y(), Some(3)),
        (JointType::Prismatic, Vector3::z(), Some(4)),
        (JointType::Revolute, g, Some(2)),
        (JointType::Prismatic, g, Some(6)),
        (JointType::Revolute, Vector3::y(), Some(0)),
        (JointType::Revolute, -Vector3::z(), Some(8)),
        (JointType::Prismatic, -Vector3::x(), None),
    ];
    let mut b = ModelBuilder::new("every_kind");
    for (i, (jt, axis, parent)) in joints.iter().enumerate() {
        let placement =
            SE3::from_rpy_xyz([0.3 * i as f64, -0.2, 0.1], [0.1, -0.05 * i as f64, 0.2]);
        let j = b
            .add_joint(&format!("j{i}"), *parent, placement, *jt, *axis, None)
            .unwrap();
        let ic = Matrix3::new(0.5, 0.01, -0.02, 0.01, 0.4, 0.03, -0.02, 0.03, 0.3);
        b.add_inertia(
            j,
            Inertia::new(1.0 + 0.1 * i as f64, Vector3::new(0.1, -0.2, 0.05), ic),
        );
        b.add_frame(
            &format!("l{i}"),
            Some(j),
            SE3::from_rpy_xyz([0.1, 0.2, 0.3], [0.0, 0.1, 0.2]),
            FrameKind::Link,
        )
        .unwrap();
    }
    let mut m = b.build().unwrap();
    let n = m.dof();
    m.set_armature(&(0..n).map(|i| 0.01 * i as f64).collect::<Vec<_>>())
        .unwrap();
    m.set_viscous_friction(&(0..n).map(|i| 0.2 + 0.1 * i as f64).collect::<Vec<_>>())
        .unwrap();
    m.set_coulomb_friction(&vec![[0.3, -0.25]; n]).unwrap();
    let kinds: Vec<String> = m
        .joints()
        .iter()
        .map(|j| format!("{:?}", j).split('(').next().unwrap().to_string())
        .collect();
    for k in [
        "RevoluteX",
        "RevoluteY",
        "RevoluteZ",
        "RevoluteUnaligned",
        "PrismaticX",
        "PrismaticY",
        "PrismaticZ",
        "PrismaticUnaligned",
    ] {
        assert!(kinds.iter().any(|s| s == k), "{k} missing from {kinds:?}");
    }
    assert!(m
        .joints()
        .iter()
        .any(|j| matches!(j, Joint::RevoluteY(s) if *s < 0.0)));
    m
}

/// Equal errors (by their debug form: a NaN value compares unequal to itself).
fn assert_same(got: &Error, want: &Error) {
    assert_eq!(format!("{got:?}"), format!("{want:?}"));
}

fn lane_paths() -> Vec<Path> {
    let mut p = vec![Path::Portable];
    if Path::Avx2.available() {
        p.push(Path::Avx2);
    } else {
        eprintln!("no AVX2 on this CPU: the AVX2 lane path is not tested here");
    }
    p
}

fn assert_close(what: &str, got: &[f64], want: &[f64]) {
    assert_eq!(got.len(), want.len(), "{what}");
    let scale = want.iter().fold(1.0f64, |s, x| s.max(x.abs()));
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= 1e-14 * scale,
            "{what}[{k}]: lanes {g}, scalar {w} (scale {scale})"
        );
    }
}

fn random_rows(rng: &mut ChaCha8Rng, rows: usize, n: usize, s: f64) -> Vec<f64> {
    (0..rows * n).map(|_| rng.random_range(-s..s)).collect()
}

/// Ragged and chunk-crossing row counts.
const ROWS: [usize; 7] = [1, 3, 4, 5, 17, 64, 261];

#[test]
fn batched_rnea_equals_single_calls() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for m in models_under_test() {
        let n = m.dof();
        let mut d = Data::new(&m);
        for rows in ROWS {
            let (q, v, a) = (
                random_rows(&mut rng, rows, n, 3.0),
                random_rows(&mut rng, rows, n, 2.0),
                random_rows(&mut rng, rows, n, 5.0),
            );
            let mut want = vec![0.0; rows * n];
            for r in 0..rows {
                let s = r * n..(r + 1) * n;
                let t =
                    rnea::rnea(&m, &mut d, &q[s.clone()], &v[s.clone()], &a[s.clone()]).unwrap();
                want[s].copy_from_slice(t.as_slice());
            }
            for path in lane_paths() {
                let mut got = vec![f64::NAN; rows * n];
                simd::rnea_rows(&m, &[(&q, n), (&v, n), (&a, n)], &mut got, path).unwrap();
                assert_close(
                    &format!("{} rnea {rows} rows {path:?}", m.name()),
                    &got,
                    &want,
                );
            }
            // the public batch (whatever path this CPU takes)
            let mut got = vec![f64::NAN; rows * n];
            rnea::rnea_batch(&m, &q, &v, &a, &mut got).unwrap();
            assert_close(&format!("{} rnea_batch {rows}", m.name()), &got, &want);
        }
    }
}

/// An operation whose lane kernel and row kernel give different numbers, to see which one
/// [`batch::run`] took: the lane kernel writes 2 (or answers `None` when `q[0]` is negative),
/// the row kernel 1.
struct Marked;

impl RowOp for Marked {
    const INPUTS: &'static [&'static str] = &["q"];
    fn shape(_: usize) -> batch::Shape {
        batch::Shape::new([1])
    }
    fn kernel(_: &Model, _: &mut Data, _: &[&[f64]], out: &mut [f64]) -> Result<(), Error> {
        out[0] = 1.0;
        Ok(())
    }
    fn lanes(_: &Model, ins: &[&[f64]], out: &mut [f64]) -> Option<Result<(), Error>> {
        (ins[0][0] >= 0.0).then(|| {
            out.fill(2.0);
            Ok(())
        })
    }
}

/// [`batch::run`] takes an operation's lane kernel ([`RowOp::lanes`]) when it answers, its row
/// kernel otherwise; RNEA's answers exactly where [`Path::auto`] has lanes, and the public
/// batch gives its result bit for bit; operations without one answer `None`.
#[test]
fn the_public_batch_takes_the_lane_kernel() {
    let ur5 = models::ur5().unwrap();
    let mut out = vec![0.0; 3];
    batch::run::<Marked>(&ur5, &[&[0.1; 18]], &mut out).unwrap();
    assert_eq!(out, [2.0; 3]);
    batch::run::<Marked>(&ur5, &[&[-0.1; 18]], &mut out).unwrap();
    assert_eq!(out, [1.0; 3]);

    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let path = Path::auto();
    for m in models_under_test() {
        let n = m.dof();
        let rows = 17;
        let q = random_rows(&mut rng, rows, n, 3.0);
        let v = random_rows(&mut rng, rows, n, 2.0);
        let a = random_rows(&mut rng, rows, n, 5.0);
        let mut lanes = vec![f64::NAN; rows * n];
        let r = <batch::Rnea as RowOp>::lanes(&m, &[&q, &v, &a], &mut lanes);
        if path == Path::Scalar {
            assert!(r.is_none(), "{}: lanes on the scalar path", m.name());
            continue;
        }
        r.expect("RNEA has a lane kernel").unwrap();
        let mut got = vec![f64::NAN; rows * n];
        rnea::rnea_batch(&m, &q, &v, &a, &mut got).unwrap();
        assert_eq!(
            got.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            lanes.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            "{}: rnea_batch differs from the lane kernel",
            m.name()
        );
    }
    let mut out = vec![0.0; 2 * 36];
    assert!(<batch::Crba as RowOp>::lanes(&ur5, &[&[0.1; 12]], &mut out).is_none());
}

#[test]
fn batched_rnea_broadcasts_shared_rows() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    for m in [
        every_kind(),
        common::random_tree(9, 12, &common::TreeShape::MIXED_AXES),
    ] {
        let n = m.dof();
        let rows = 13;
        let q = random_rows(&mut rng, rows, n, 3.0);
        let v1 = random_rows(&mut rng, 1, n, 2.0);
        let a1 = random_rows(&mut rng, 1, n, 5.0);
        let v: Vec<f64> = (0..rows).flat_map(|_| v1.clone()).collect();
        let a: Vec<f64> = (0..rows).flat_map(|_| a1.clone()).collect();
        let mut want = vec![0.0; rows * n];
        simd::rnea_rows(&m, &[(&q, n), (&v, n), (&a, n)], &mut want, Path::Scalar).unwrap();
        for path in lane_paths() {
            let mut got = vec![0.0; rows * n];
            simd::rnea_rows(&m, &[(&q, n), (&v1, n), (&a1, n)], &mut got, path).unwrap();
            assert_close(&format!("{} broadcast {path:?}", m.name()), &got, &want);
            // one shared q too
            let q1 = &q[..n];
            let mut got = vec![0.0; rows * n];
            simd::rnea_rows(&m, &[(q1, n), (&v, n), (&a, n)], &mut got, path).unwrap();
            let mut want1 = vec![0.0; rows * n];
            simd::rnea_rows(&m, &[(q1, n), (&v, n), (&a, n)], &mut want1, Path::Scalar).unwrap();
            assert_close("shared q", &got, &want1);
        }
    }
}

#[test]
fn failing_rows_give_the_scalar_batch_error() {
    let m = every_kind();
    let n = m.dof();
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let rows = 17;
    let q = random_rows(&mut rng, rows, n, 3.0);
    let v = random_rows(&mut rng, rows, n, 2.0);
    let mut a = random_rows(&mut rng, rows, n, 5.0);
    a[9 * n + 2] = f64::NAN; // row 9, inside the third lane group
    a[14 * n] = f64::INFINITY;
    let mut out = vec![0.0; rows * n];
    let want =
        simd::rnea_rows(&m, &[(&q, n), (&v, n), (&a, n)], &mut out, Path::Scalar).unwrap_err();
    assert!(
        matches!(&want, Error::NonFinite { what, index: 2, .. } if what.contains("row 9")),
        "{want:?}"
    );
    for path in lane_paths() {
        let got = simd::rnea_rows(&m, &[(&q, n), (&v, n), (&a, n)], &mut out, path).unwrap_err();
        assert_same(&got, &want);
    }
    // a NaN in the ragged tail (row 16) and in a shared row
    let mut q2 = q.clone();
    q2[16 * n + 1] = f64::NAN;
    let want =
        simd::rnea_rows(&m, &[(&q2, n), (&v, n), (&v, n)], &mut out, Path::Scalar).unwrap_err();
    let mut bad = v[..n].to_vec();
    bad[0] = f64::NAN;
    let want_shared =
        simd::rnea_rows(&m, &[(&q, n), (&bad, n), (&v, n)], &mut out, Path::Scalar).unwrap_err();
    for path in lane_paths() {
        let got = simd::rnea_rows(&m, &[(&q2, n), (&v, n), (&v, n)], &mut out, path).unwrap_err();
        assert_same(&got, &want);
        let got = simd::rnea_rows(&m, &[(&q, n), (&bad, n), (&v, n)], &mut out, path).unwrap_err();
        assert_same(&got, &want_shared);
    }
    // wrong sizes: the same SizeMismatch as the generic batch
    let short = &a[..a.len() - 1];
    let want =
        simd::rnea_rows(&m, &[(&q, n), (&v, n), (short, n)], &mut out, Path::Scalar).unwrap_err();
    assert!(matches!(want, Error::SizeMismatch { .. }));
    for path in lane_paths() {
        let got = simd::rnea_rows(&m, &[(&q, n), (&v, n), (short, n)], &mut out, path).unwrap_err();
        assert_same(&got, &want);
    }
}

/// The pose of `frame` by single calls, 16 row-major values per row.
fn frame_rows_single(m: &Model, q: &[f64], frame: usize) -> Vec<f64> {
    let n = m.dof();
    let mut d = Data::new(m);
    let rows = q.len() / n.max(1);
    let mut out = Vec::new();
    for r in 0..rows {
        algorithm::forward_kinematics(m, &mut d, &q[r * n..(r + 1) * n]).unwrap();
        let t = algorithm::frame_placement(m, &d, frame).to_homogeneous();
        for i in 0..4 {
            for j in 0..4 {
                out.push(t[(i, j)]);
            }
        }
    }
    out
}

#[test]
fn batched_frame_poses_equal_single_calls() {
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    for m in models_under_test() {
        let n = m.dof();
        let nf = m.frames().len();
        // the end effector, the first and the last frame, and one in the middle
        let mut frames = vec![m.end_effector(), 0, nf - 1, nf / 2];
        frames.dedup();
        for rows in ROWS {
            let q = random_rows(&mut rng, rows, n, 3.0);
            for &f in &frames {
                let want = frame_rows_single(&m, &q, f);
                for path in [Path::Scalar].into_iter().chain(lane_paths()) {
                    let mut got = vec![f64::NAN; rows * 16];
                    simd::frame_pose_rows(&m, &q, f, &mut got, path).unwrap();
                    assert_close(
                        &format!("{} frame {f} {rows} rows {path:?}", m.name()),
                        &got,
                        &want,
                    );
                }
            }
        }
    }
}

#[test]
fn frame_pose_errors_match_the_scalar_batch() {
    // a prismatic chain overflows for huge finite q
    let m = every_kind();
    let n = m.dof();
    let f = m.frames().iter().position(|fr| fr.name == "l5").unwrap();
    let rows = 9;
    let mut q = vec![0.1; rows * n];
    for k in 3..6 {
        q[6 * n + k] = 1e308; // row 6: joints 3, 4, 5 are prismatic on the frame's support
    }
    let mut out = vec![0.0; rows * 16];
    let want = simd::frame_pose_rows(&m, &q, f, &mut out, Path::Scalar).unwrap_err();
    assert!(
        matches!(&want, Error::Numerical { what, .. } if what.contains("row 6")),
        "{want:?}"
    );
    let mut qn = vec![0.1; rows * n];
    qn[2 * n + 1] = f64::NAN;
    let want_nan = simd::frame_pose_rows(&m, &qn, f, &mut out, Path::Scalar).unwrap_err();
    assert!(matches!(&want_nan, Error::NonFinite { what, .. } if what.contains("row 2")));
    for path in lane_paths() {
        assert_same(
            &simd::frame_pose_rows(&m, &q, f, &mut out, path).unwrap_err(),
            &want,
        );
        let got = simd::frame_pose_rows(&m, &qn, f, &mut out, path).unwrap_err();
        assert_same(&got, &want_nan);
        let e = simd::frame_pose_rows(&m, &q, m.frames().len(), &mut out, path).unwrap_err();
        assert!(matches!(e, Error::InvalidParameter { .. }));
        let e = simd::frame_pose_rows(&m, &q[1..], f, &mut out, path).unwrap_err();
        assert!(matches!(e, Error::SizeMismatch { .. }));
    }
}
