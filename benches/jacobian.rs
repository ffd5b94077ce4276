//! Jacobian and SVD benchmarks (criterion): frame Jacobians and singularity reports on the UR5
//! and the Puma 560, and the nalgebra vs faer full SVD at growing sizes to find the crossover
//! that `denavit::linalg::FAER_SVD_CROSSOVER` records (see ARCHITECTURE.md).
//! Run with `cargo bench --bench jacobian`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use denavit::algorithm::singularity::{singularity, Axes};
use denavit::algorithm::{frame_jacobian, Reference};
use denavit::{linalg, models, Data};
use nalgebra::{DMatrix, Matrix6xX};
use std::hint::black_box;
use std::time::Duration;

fn matrix(r: usize, c: usize) -> DMatrix<f64> {
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    DMatrix::from_fn(r, c, |_, _| {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    })
}

fn jacobians(c: &mut Criterion) {
    for model in [models::ur5().unwrap(), models::puma560().unwrap()] {
        let mut data = Data::new(&model);
        let mut j = Matrix6xX::zeros(model.dof());
        let q = [0.3, -0.7, 1.1, 0.4, 0.9, -0.2];
        for r in [Reference::World, Reference::Local, Reference::Spatial] {
            c.bench_function(
                &format!("frame_jacobian/{}/{}", model.name(), r.as_str()),
                |b| {
                    b.iter(|| {
                        frame_jacobian(
                            &model,
                            &mut data,
                            black_box(&q),
                            model.end_effector(),
                            r,
                            &mut j,
                        )
                        .unwrap()
                    })
                },
            );
        }
        c.bench_function(&format!("singularity_report/{}", model.name()), |b| {
            b.iter(|| {
                singularity(
                    &model,
                    &mut data,
                    black_box(&q),
                    model.end_effector(),
                    &Axes::All,
                    None,
                )
                .unwrap()
            })
        });
    }
}

/// Full SVD (U and V) of 6 x n (one frame Jacobian of an n-joint tree) and of n x n (stacked
/// multi-frame Jacobians), nalgebra vs faer.
fn svd_crossover(c: &mut Criterion) {
    for (shape, sizes) in [
        ("6xn", [6usize, 12, 18, 24, 36, 48, 72, 96]),
        ("nxn", [6, 12, 18, 24, 36, 48, 72, 96]),
    ] {
        let mut g = c.benchmark_group(format!("svd_full/{shape}"));
        for n in sizes {
            let a = if shape == "6xn" {
                matrix(6, n)
            } else {
                matrix(n, n)
            };
            g.bench_with_input(BenchmarkId::new("nalgebra", n), &a, |b, a| {
                b.iter(|| linalg::svd_full_nalgebra(black_box(a)).unwrap())
            });
            g.bench_with_input(BenchmarkId::new("faer", n), &a, |b, a| {
                b.iter(|| linalg::svd_full_faer(black_box(a)).unwrap())
            });
        }
        g.finish();
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(Duration::from_millis(600)).warm_up_time(Duration::from_millis(200)).sample_size(20);
    targets = jacobians, svd_crossover
}
criterion_main!(benches);
