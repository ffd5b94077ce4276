//! The dispatched RNEA (`rnea_unchecked`: the AVX2 + FMA passes where the CPU has them) against
//! the portable kernel (`rnea_portable_unchecked`, the scalar passes of `rnea_passes`): the
//! torques and every buffer the RNEA fills (`data.v`, `data.a`, `data.f`) agree bit for bit
//! (the AVX2 passes form the same products and sums in the same order, without FMA), with and without velocities, accelerations and external wrenches, on random trees
//! (chains, branches, several roots, prismatic joints, aligned and general axes, actuator
//! terms), the DH library (Puma 560, Stanford with its prismatic joint) and, when
//! example-robot-data is installed, the UR5, Panda and Talos URDFs.

use denavit::algorithm::rnea::{rnea_portable_unchecked, rnea_unchecked};
use denavit::{models, Data, Force, Model};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

mod common;

/// A signed coordinate axis (the typed kernels) two times in three, else a general unit axis.
fn mixed_axis(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    if rng.random_range(0.0..1.0) < 0.67 {
        let mut a = Vector3::zeros();
        a[rng.random_range(0..3)] = if rng.random_range(0.0..1.0) < 0.5 {
            -1.0
        } else {
            1.0
        };
        a
    } else {
        common::rand_unit(rng)
    }
}

fn models_under_test() -> Vec<Model> {
    let mut v = vec![
        models::ur5().unwrap(),
        models::puma560().unwrap(),
        models::stanford().unwrap(),
        models::planar_2r(0.7, 0.5, 1.3, 0.8).unwrap(),
    ];
    for (seed, n, chain) in [(1, 5, 0.9), (2, 12, 0.6), (3, 30, 0.3), (4, 40, 0.0)] {
        let shape = common::TreeShape {
            root: 0.1,
            chain: Some(chain),
            prismatic: 0.3,
            unit: common::rand_unit,
            axis: mixed_axis,
            inertia: common::rand_inertia,
            link_offset: [0.0; 3],
        };
        v.push(common::random_tree(seed, n, &shape));
    }
    v.push(common::random_tree(5, 16, &common::TreeShape::GENERAL));
    // actuator terms on a tree
    let mut act = common::random_tree(6, 9, &common::TreeShape::GENERAL);
    let n = act.dof();
    act.set_armature(&vec![0.05; n]).unwrap();
    act.set_viscous_friction(&vec![0.3; n]).unwrap();
    act.set_coulomb_friction(&vec![[0.2, -0.1]; n]).unwrap();
    v.push(act);
    v.extend(common::erd_robots());
    v
}

/// Equal value for value (`==`: a zero's sign may differ, as `0 * -x` against a skipped term).
fn assert_close(what: &str, got: &[f64], want: &[f64]) {
    assert_eq!(got.len(), want.len(), "{what}");
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(g == w, "{what}[{k}]: dispatched {g}, portable {w}");
    }
}

/// Everything the RNEA writes, flattened: tau, then v, a and f of every joint.
fn outputs(d: &Data) -> (Vec<f64>, Vec<f64>) {
    let mut bufs = Vec::new();
    for i in 0..d.tau.len() {
        bufs.extend(d.v[i].to_vector().iter());
        bufs.extend(d.a[i].to_vector().iter());
        bufs.extend(d.f[i].to_vector().iter());
    }
    (d.tau.as_slice().to_vec(), bufs)
}

#[test]
fn dispatched_rnea_equals_the_portable_kernel() {
    let mut rng = ChaCha8Rng::seed_from_u64(1818);
    let mut compared = 0;
    for m in models_under_test() {
        let n = m.dof();
        let (mut d1, mut d2) = (Data::new(&m), Data::new(&m));
        for trial in 0..4 {
            let mut r = |s: f64| -> Vec<f64> { (0..n).map(|_| rng.random_range(-s..s)).collect() };
            let (q, v, a) = (r(3.0), r(2.0), r(5.0));
            let (fl, fa) = (r(4.0), r(2.0));
            let fext: Vec<Force> = (0..n)
                .map(|i| {
                    Force::new(
                        Vector3::new(fl[i], -fa[i], 0.5 * fl[i]),
                        Vector3::new(fa[i], 0.3 * fl[i], -fa[i]),
                    )
                })
                .collect();
            let cases: [(Option<&[f64]>, Option<&[f64]>, Option<&[Force]>); 4] = [
                (Some(&v), Some(&a), None),
                (Some(&v), Some(&a), Some(&fext)),
                (Some(&v), None, None),
                (None, None, None),
            ];
            for (k, (vv, aa, fe)) in cases.into_iter().enumerate() {
                let what = format!("{} trial {trial} case {k}", m.name());
                rnea_unchecked(&m, &mut d1, &q, vv, aa, fe);
                rnea_portable_unchecked(&m, &mut d2, &q, vv, aa, fe);
                let (t1, b1) = outputs(&d1);
                let (t2, b2) = outputs(&d2);
                assert_close(&format!("tau {what}"), &t1, &t2);
                assert_close(&format!("v, a, f {what}"), &b1, &b2);
                compared += 1;
            }
        }
    }
    assert!(compared >= 4 * 4 * 10, "{compared} comparisons");
}
