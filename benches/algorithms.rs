//! Criterion benches per algorithm family on the named robots of `benches/common` (UR5,
//! Panda 7 and 9 joints, Talos' 32-joint tree, all read from example-robot-data's package
//! directory, `$DENAVIT_ROBOTS` or this repo's `.venv`; and the Puma 560 from its DH table).
//! Robots whose URDF cannot be found are skipped.
//!
//! `cargo bench --bench algorithms` (all), `cargo bench --bench algorithms -- rnea/talos`.

mod common;

use criterion::{criterion_group, criterion_main, Criterion};
use denavit::algorithm::{self as alg, jacobian::Reference};
use denavit::Data;
use std::hint::black_box;

fn families(c: &mut Criterion) {
    let bots = common::robots(&[]);
    for bot in &bots {
        let m = &bot.model;
        let confs = common::configs(m, 64);
        let mut d = Data::new(m);
        let mut jac = nalgebra::Matrix6xX::zeros(m.dof());
        let mut k = 0usize;
        let mut next = || {
            k = (k + 1) & 63;
            &confs[k]
        };
        let id = |what: &str| format!("{what}/{}", bot.name);
        c.bench_function(&id("fk_all"), |b| {
            b.iter(|| {
                let (q, _, _) = next();
                alg::kinematics::forward_kinematics_unchecked(m, &mut d, black_box(q));
                alg::update_frames(m, &mut d);
            })
        });
        c.bench_function(&id("jacobian"), |b| {
            b.iter(|| {
                let (q, _, _) = next();
                alg::frame_jacobian(
                    m,
                    &mut d,
                    black_box(q),
                    m.end_effector(),
                    Reference::World,
                    &mut jac,
                )
                .unwrap();
            })
        });
        c.bench_function(&id("rnea"), |b| {
            b.iter(|| {
                let (q, v, a) = next();
                alg::rnea::rnea_unchecked(m, &mut d, black_box(q), Some(v), Some(a), None);
            })
        });
        c.bench_function(&id("crba"), |b| {
            b.iter(|| alg::crba::crba_unchecked(m, &mut d, black_box(&next().0)))
        });
        c.bench_function(&id("aba"), |b| {
            b.iter(|| {
                let (q, v, t) = next();
                alg::aba::aba_unchecked(m, &mut d, black_box(q), v, t, None).unwrap();
            })
        });
        c.bench_function(&id("coriolis"), |b| {
            b.iter(|| {
                let (q, v, _) = next();
                alg::lagrange::coriolis_matrix_unchecked(m, &mut d, black_box(q), v);
            })
        });
        c.bench_function(&id("christoffel"), |b| {
            b.iter(|| alg::lagrange::christoffel_unchecked(m, &mut d, black_box(&next().0)))
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).warm_up_time(std::time::Duration::from_millis(300)).measurement_time(std::time::Duration::from_secs(1));
    targets = families
}
criterion_main!(benches);
