//! Dynamics benchmarks (criterion): RNEA, CRBA, ABA, the Coriolis matrix, Christoffel symbols,
//! gravity, the RNEA/ABA derivatives and the regressor on the UR5, the Puma 560 and a long random branching tree (40 joints).
//! Run with `cargo bench --bench dynamics`.

use criterion::{criterion_group, criterion_main, Criterion};
use denavit::algorithm::{self, lagrange};
use denavit::model::{FrameKind, JointType, ModelBuilder};
use denavit::{models, Data, Inertia, Model, SE3};
use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use std::hint::black_box;

/// A deterministic pseudo-random branching tree: each joint hangs off one of the previous
/// few joints (so the tree is deep and branching), with tilted axes and full inertias.
fn long_tree(n: usize) -> Model {
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut b = ModelBuilder::new("long_tree");
    for i in 0..n {
        let parent = if i == 0 {
            None
        } else {
            Some(i - 1 - ((rnd() * 3.0) as usize).min(i - 1))
        };
        let axis = Vector3::new(rnd() - 0.5, rnd() - 0.5, rnd() + 0.2);
        let rot = Rotation3::from_axis_angle(
            &Unit::new_normalize(Vector3::new(rnd(), rnd() - 0.5, 0.3)),
            2.0 * rnd(),
        );
        let placement = SE3::new(
            *rot.matrix(),
            Vector3::new(0.3 * rnd(), 0.1 * rnd(), 0.2 + 0.1 * rnd()),
        );
        let jt = if i % 7 == 3 {
            JointType::Prismatic
        } else {
            JointType::Revolute
        };
        let j = b
            .add_joint(&format!("j{i}"), parent, placement, jt, axis, None)
            .unwrap();
        let inertia = Matrix3::from_diagonal(&Vector3::new(
            0.05 + 0.02 * rnd(),
            0.05 + 0.02 * rnd(),
            0.05 + 0.02 * rnd(),
        ));
        b.add_inertia(
            j,
            Inertia::new(
                0.5 + rnd(),
                Vector3::new(0.1 * rnd(), 0.0, 0.1),
                rot.matrix() * inertia * rot.matrix().transpose(),
            ),
        );
        b.add_frame(&format!("l{i}"), Some(j), SE3::identity(), FrameKind::Link)
            .unwrap();
    }
    b.build().unwrap()
}

fn bench_model(c: &mut Criterion, model: &Model) {
    let n = model.dof();
    let q: Vec<f64> = (0..n).map(|i| 0.1 + 0.05 * i as f64).collect();
    let v: Vec<f64> = (0..n).map(|i| 0.3 - 0.02 * i as f64).collect();
    let a: Vec<f64> = (0..n).map(|i| -0.2 + 0.03 * i as f64).collect();
    let mut data = Data::new(model);
    let tau = algorithm::rnea(model, &mut data, &q, &v, &a)
        .unwrap()
        .clone();
    let name = &model.name();
    let mut g = c.benchmark_group(format!("{name} ({n} dof)"));
    g.bench_function("rnea", |b| {
        b.iter(|| algorithm::rnea(model, &mut data, black_box(&q), &v, &a).unwrap()[0])
    });
    g.bench_function("gravity_torques", |b| {
        b.iter(|| algorithm::gravity_torques(model, &mut data, black_box(&q)).unwrap()[0])
    });
    g.bench_function("crba", |b| {
        b.iter(|| algorithm::crba(model, &mut data, black_box(&q)).unwrap()[(0, 0)])
    });
    g.bench_function("aba", |b| {
        b.iter(|| algorithm::aba(model, &mut data, black_box(&q), &v, tau.as_slice()).unwrap()[0])
    });
    g.bench_function("coriolis_matrix", |b| {
        b.iter(|| algorithm::coriolis_matrix(model, &mut data, black_box(&q), &v).unwrap()[(0, 0)])
    });
    g.bench_function("mass_matrix_derivative", |b| {
        b.iter(|| lagrange::mass_matrix_derivative(model, &mut data, black_box(&q)).unwrap()[0])
    });
    g.bench_function("christoffel", |b| {
        b.iter(|| algorithm::christoffel(model, &mut data, black_box(&q)).unwrap()[0])
    });
    g.bench_function("rnea_derivatives", |b| {
        b.iter(|| {
            algorithm::rnea_derivatives(model, &mut data, black_box(&q), &v, &a).unwrap();
            data.derivatives.dtau_dq[(0, 0)]
        })
    });
    g.bench_function("aba_derivatives", |b| {
        b.iter(|| {
            algorithm::aba_derivatives(model, &mut data, black_box(&q), &v, tau.as_slice())
                .unwrap();
            data.derivatives.ddq_dq[(0, 0)]
        })
    });
    g.bench_function("regressor", |b| {
        b.iter(|| algorithm::regressor(model, &mut data, black_box(&q), &v, &a).unwrap()[(0, 0)])
    });
    g.finish();
}

fn dynamics(c: &mut Criterion) {
    for model in [
        models::ur5().unwrap(),
        models::puma560().unwrap(),
        long_tree(40),
    ] {
        bench_model(c, &model);
    }
}

criterion_group!(benches, dynamics);
criterion_main!(benches);
