//! Batches with several configurations per vector (`algorithm::simd`) against the
//! one-configuration-per-call batch, same rows, same pool: batched RNEA and the end-effector
//! pose on the UR5, the Puma 560 and, when example-robot-data is installed, Panda and Talos.
//! Run with `cargo bench --bench simd` (time per batch of `ROWS` rows; divide by `ROWS` for the
//! time per configuration).

use criterion::{criterion_group, criterion_main, Criterion};
use denavit::algorithm::simd::{self, Path};
use denavit::model::urdf;
use denavit::{models, Model};
use std::hint::black_box;
use std::path::PathBuf;

const ROWS: usize = 4096;

fn robots() -> Vec<Model> {
    let mut v = vec![models::ur5().unwrap(), models::puma560().unwrap()];
    let root = std::env::var("DENAVIT_ROBOTS").map(PathBuf::from).unwrap_or_else(|_| {
        PathBuf::from("/work/venv/lib/python3.11/site-packages/cmeel.prefix/share/example-robot-data/robots")
    });
    for rel in [
        "panda_description/urdf/panda.urdf",
        "talos_data/robots/talos_reduced.urdf",
    ] {
        if let Ok(xml) = std::fs::read_to_string(root.join(rel)) {
            v.push(urdf::from_str(&xml).unwrap());
        }
    }
    v
}

fn rows(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
    (0..ROWS * n)
        .map(|_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let mut paths = vec![Path::Scalar, Path::Portable];
    if Path::Avx2.available() {
        paths.push(Path::Avx2);
    }
    for m in robots() {
        let n = m.dof();
        let (q, v, a) = (rows(n, 1), rows(n, 2), rows(n, 3));
        let mut tau = vec![0.0; ROWS * n];
        let mut poses = vec![0.0; ROWS * 16];
        let ee = m.end_effector();
        for &p in &paths {
            c.bench_function(&format!("rnea_rows {} {ROWS} {p:?}", m.name()), |b| {
                b.iter(|| {
                    simd::rnea_rows(&m, &[(&q, n), (&v, n), (&a, n)], &mut tau, p).unwrap();
                    black_box(&tau);
                })
            });
            c.bench_function(&format!("frame_pose_rows {} {ROWS} {p:?}", m.name()), |b| {
                b.iter(|| {
                    simd::frame_pose_rows(&m, &q, ee, &mut poses, p).unwrap();
                    black_box(&poses);
                })
            });
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).warm_up_time(std::time::Duration::from_millis(300)).measurement_time(std::time::Duration::from_secs(1));
    targets = bench
}
criterion_main!(benches);
