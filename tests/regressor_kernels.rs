//! The fast joint-torque regressor and Christoffel kernels against the generic ones they
//! replaced, kept here as references: the regressor as each body's 10 local columns `Phi_j`
//! moved to world axes by ten force transforms, then one dot product per ancestor axis; the
//! Christoffel symbols as the dense n^3 combination of the analytic `dD/dq`. Agreement to
//! 1e-12 (relative) on random branching trees (prismatic joints, general axes), the DH
//! library, the URDF fixture and the example-robot-data robots (UR5, Panda, Talos) when found,
//! each also on the general (unaligned) joint kernels.

use denavit::algorithm::{self as alg, coriolis as lag, regressor};
use denavit::spatial::{Force, Motion};
use denavit::{models, Data, Model};
use nalgebra::{DMatrix, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

mod common;
use common::rvec;

/// Random trees (chains, branching, many roots), the DH library, the URDF fixture and the
/// example-robot-data robots, each with its typed joints and on the general kernels.
fn models_under_test() -> Vec<Model> {
    let mut v = vec![
        models::ur5().unwrap(),
        models::puma560().unwrap(),
        models::stanford().unwrap(),
        models::planar_2r(0.7, 0.5, 1.3, 0.8).unwrap(),
    ];
    for (seed, n) in [(1, 1), (2, 4), (3, 9), (4, 15), (5, 24), (6, 33)] {
        v.push(common::random_tree(seed, n, &common::TreeShape::GENERAL));
    }
    let chain = common::TreeShape {
        chain: Some(0.8),
        ..common::TreeShape::GENERAL
    };
    v.push(common::random_tree(7, 20, &chain));
    v.push(common::branching_urdf());
    v.extend(common::erd_robots());
    let unaligned: Vec<Model> = v.iter().map(|m| m.with_unaligned_joints()).collect();
    v.extend(unaligned);
    v
}

/// The previous body regressor: `f = Phi(v, a) pi` as ten local force columns.
fn body_regressor(v: &Motion, a: &Motion) -> [Force; 10] {
    let (vl, w) = (&v.linear, &v.angular);
    let (al, aw) = (&a.linear, &a.angular);
    let z = Vector3::zeros();
    let acc = al + w.cross(vl);
    let mut phi = [Force::zero(); 10];
    phi[0] = Force::new(acc, z);
    for k in 0..3 {
        let e = Vector3::ith(k, 1.0);
        phi[1 + k] = Force::new(aw.cross(&e) + w.cross(&w.cross(&e)), e.cross(&acc));
    }
    let basis = [(0, 0), (0, 1), (1, 1), (0, 2), (1, 2), (2, 2)];
    for (c, &(r, s)) in basis.iter().enumerate() {
        let apply = |x: &Vector3<f64>| {
            let mut y = Vector3::zeros();
            y[r] += x[s];
            if r != s {
                y[s] += x[r];
            }
            y
        };
        phi[4 + c] = Force::new(z, apply(aw) + w.cross(&apply(w)));
    }
    phi
}

/// The previous regressor kernel (the generic path): local velocities and accelerations with
/// the joints' motion subspaces, local columns, ten force transforms per body.
fn reference_regressor(model: &Model, q: &[f64], v: &[f64], a: &[f64]) -> DMatrix<f64> {
    let mut data = Data::new(model);
    alg::kinematics::forward_kinematics_unchecked(model, &mut data, q);
    let n = model.dof();
    let a_base = Motion::new(-model.gravity(), Vector3::zeros());
    let (mut vs, mut as_) = (vec![Motion::zero(); n], vec![Motion::zero(); n]);
    for i in 0..n {
        let s = model.joint_types()[i].motion_subspace(&model.joint_axes()[i]);
        let x = &data.parent_from_joint[i];
        let (v_parent, a_parent) = match model.parents()[i] {
            Some(p) => (vs[p], as_[p]),
            None => (Motion::zero(), a_base),
        };
        let vj = s * v[i];
        let vi = x.act_inv_motion(&v_parent) + vj;
        as_[i] = x.act_inv_motion(&a_parent) + s * a[i] + vi.cross(&vj);
        vs[i] = vi;
    }
    let mut y = DMatrix::zeros(n, 10 * n);
    for j in 0..n {
        let mut phi = body_regressor(&vs[j], &as_[j]);
        let x = &data.world_from_joint[j];
        for f in phi.iter_mut() {
            *f = x.act_force(f);
        }
        let mut i = Some(j);
        while let Some(ii) = i {
            let s = model.joint_types()[ii]
                .subspace_in(&data.world_from_joint[ii], &model.joint_axes()[ii]);
            for (c, f) in phi.iter().enumerate() {
                y[(ii, 10 * j + c)] = s.dot(f);
            }
            i = model.parents()[ii];
        }
    }
    y
}

/// The previous Christoffel combination: every one of the n^3 entries from `dD/dq`.
fn reference_christoffel(n: usize, dd: &[f64]) -> Vec<f64> {
    let nn = n * n;
    let mut c = vec![0.0; n * nn];
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                c[i * nn + j * n + k] = 0.5
                    * (dd[i * nn + k * n + j] + dd[j * nn + k * n + i] - dd[k * nn + i * n + j]);
            }
        }
    }
    c
}

fn assert_close(what: &str, got: &[f64], want: &[f64]) {
    assert_eq!(got.len(), want.len(), "{what}: sizes");
    for (e, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= 1e-12 * (1.0 + w.abs()),
            "{what}: entry {e}: {g} against {w}"
        );
    }
}

#[test]
fn regressor_matches_the_generic_kernel() {
    let mut rng = ChaCha8Rng::seed_from_u64(18);
    let mut checked = 0;
    for m in models_under_test() {
        let n = m.dof();
        let mut data = Data::new(&m);
        // the same Data across configurations: nothing may be left from the previous call
        for _ in 0..4 {
            let (q, v, a) = (
                rvec(&mut rng, n, 2.0),
                rvec(&mut rng, n, 3.0),
                rvec(&mut rng, n, 5.0),
            );
            let want = reference_regressor(&m, &q, &v, &a);
            let got = regressor::regressor(&m, &mut data, &q, &v, &a).unwrap();
            assert_eq!((got.nrows(), got.ncols()), (n, 10 * n));
            assert_close(
                &format!("regressor, {n} joints"),
                got.as_slice(),
                want.as_slice(),
            );
            checked += 1;
        }
    }
    assert!(checked >= 4 * 24);
}

#[test]
fn christoffel_matches_the_dense_combination() {
    let mut rng = ChaCha8Rng::seed_from_u64(19);
    for m in models_under_test() {
        let n = m.dof();
        let mut data = Data::new(&m);
        for _ in 0..3 {
            let q = rvec(&mut rng, n, 2.0);
            let dd = lag::mass_matrix_derivative(&m, &mut data, &q)
                .unwrap()
                .to_vec();
            let want = reference_christoffel(n, &dd);
            // stale values in the buffer must not survive (the kernel writes only the non-zeros
            // after one fill)
            data.christoffel.iter_mut().for_each(|x| *x = f64::NAN);
            let got = lag::christoffel(&m, &mut data, &q).unwrap().to_vec();
            assert_close(&format!("christoffel, {n} joints"), &got, &want);
            // christoffel leaves the same dD/dq behind
            assert_close("dD/dq after christoffel", &data.mass_matrix_derivative, &dd);
        }
    }
}
