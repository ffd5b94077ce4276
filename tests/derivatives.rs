//! Analytic dynamics derivatives and the joint-torque regressor against independent references:
//! central finite differences of the RNEA and the ABA (the derivatives), the RNEA itself
//! (`Y pi = tau`), and identification from noiseless torques (prediction on fresh states), on
//! DH robots (Puma 560, Stanford with a prismatic joint, a modified-DH arm with a prismatic
//! joint), the UR5 and random branching trees.

use denavit::algorithm::{self, derivatives, regressor};
use denavit::model::JointType;
use denavit::{models, Data, DhConvention, DhLink, DhTable, Inertia, Model, SE3};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::FRAC_PI_2;

mod common;
use common::{rand_inertia, rand_rotation, rvec};

/// A random branching tree of `n` joints (a quarter prismatic, some on the world), random
/// placements, axes, inertias and gravity direction.
fn random_tree(seed: u64, n: usize) -> Model {
    common::random_tree(seed, n, &common::TreeShape::GENERAL)
}

/// A 4-joint modified-DH (Craig) arm with a prismatic third joint and a base transform.
fn modified_dh_arm() -> Model {
    let inertia = |m: f64, c: [f64; 3], d: f64| {
        (
            m,
            c,
            Matrix3::new(
                d,
                0.1 * d,
                0.0,
                0.1 * d,
                1.5 * d,
                0.2 * d,
                0.0,
                0.2 * d,
                2.0 * d,
            ),
        )
    };
    let links = [
        DhLink::revolute(0.0, 0.0, 0.3, 0.1),
        DhLink::revolute(0.2, -FRAC_PI_2, 0.0, 0.0),
        DhLink::prismatic(0.1, FRAC_PI_2, 0.05, 0.3).with_limits(0.0, 0.5),
        DhLink::revolute(0.05, -FRAC_PI_2, 0.1, 0.0),
    ];
    let params = [
        inertia(1.0, [0.01, 0.02, 0.1], 0.01),
        inertia(2.0, [0.1, 0.0, 0.0], 0.02),
        inertia(0.5, [0.0, 0.0, -0.1], 0.002),
        inertia(0.3, [0.02, 0.01, 0.03], 0.001),
    ];
    let links = links
        .into_iter()
        .zip(params)
        .map(|(l, (m, c, i))| l.with_inertia(m, c, i))
        .collect();
    let mut t = DhTable::new(DhConvention::Modified, links);
    t.base = SE3::from_rpy_xyz([0.1, -0.2, 0.3], [0.5, -0.4, 1.0]);
    t.to_model("mdh").unwrap()
}

fn test_models() -> Vec<Model> {
    let mut v = vec![
        models::puma560().unwrap(),
        models::stanford().unwrap(),
        modified_dh_arm(),
        models::ur5().unwrap(),
    ];
    for (seed, n) in [(1, 3), (2, 7), (3, 12)] {
        v.push(random_tree(seed, n));
    }
    v
}

fn config(m: &Model, rng: &mut ChaCha8Rng) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = m.dof();
    let mut q = rvec(rng, n, 2.0);
    for i in 0..n {
        if m.joint_types()[i] == JointType::Prismatic
            && m.lower_limits()[i].is_finite()
            && m.upper_limits()[i].is_finite()
        {
            q[i] = rng.random_range(m.lower_limits()[i]..m.upper_limits()[i]);
        }
    }
    (q, rvec(rng, n, 1.5), rvec(rng, n, 3.0))
}

/// Central differences (step h, fourth order) of `f` (n outputs) along each input coordinate of
/// `x`: the n x n matrix `df_i/dx_k`.
fn central_differences(x: &[f64], mut f: impl FnMut(&[f64]) -> Vec<f64>) -> DMatrix<f64> {
    let n = x.len();
    let h = 1e-4;
    let mut out = DMatrix::zeros(f(x).len(), n);
    let mut xp = x.to_vec();
    for k in 0..n {
        let mut at = |d: f64| {
            xp[k] = x[k] + d;
            let r = f(&xp);
            xp[k] = x[k];
            DVector::from_vec(r)
        };
        let d = (at(-2.0 * h) - at(2.0 * h) + (at(h) - at(-h)) * 8.0) / (12.0 * h);
        out.set_column(k, &d);
    }
    out
}

fn rnea(m: &Model, q: &[f64], v: &[f64], a: &[f64]) -> Vec<f64> {
    let mut d = Data::new(m);
    algorithm::rnea(m, &mut d, q, v, a)
        .unwrap()
        .as_slice()
        .to_vec()
}

fn aba(m: &Model, q: &[f64], v: &[f64], tau: &[f64]) -> Vec<f64> {
    let mut d = Data::new(m);
    algorithm::aba(m, &mut d, q, v, tau)
        .unwrap()
        .as_slice()
        .to_vec()
}

fn assert_close(what: &str, got: &DMatrix<f64>, want: &DMatrix<f64>, tol: f64) {
    let err = (got - want).amax();
    let scale = 1.0 + want.amax();
    assert!(
        err <= tol * scale,
        "{what}: error {err:e} (scale {scale:e})\ngot {got}\nwant {want}"
    );
}

#[test]
fn rnea_derivatives_equal_central_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for m in test_models() {
        let mut data = Data::new(&m);
        for _ in 0..3 {
            let (q, v, a) = config(&m, &mut rng);
            derivatives::rnea_derivatives(&m, &mut data, &q, &v, &a).unwrap();
            let dd = &data.derivatives;
            let fq = central_differences(&q, |x| rnea(&m, x, &v, &a));
            let fv = central_differences(&v, |x| rnea(&m, &q, x, &a));
            let fa = central_differences(&a, |x| rnea(&m, &q, &v, x));
            assert_close(&format!("{} dtau/dq", m.name()), &dd.dtau_dq, &fq, 1e-7);
            assert_close(&format!("{} dtau/dv", m.name()), &dd.dtau_dv, &fv, 1e-7);
            assert_close(&format!("{} dtau/da", m.name()), &dd.dtau_da, &fa, 1e-7);
            let mut d2 = Data::new(&m);
            let mass = algorithm::crba(&m, &mut d2, &q).unwrap();
            assert_close("dtau/da = D", &dd.dtau_da, mass, 1e-13);
            let tau = DMatrix::from_column_slice(m.dof(), 1, &rnea(&m, &q, &v, &a));
            let got = DMatrix::from_column_slice(m.dof(), 1, data.tau.as_slice());
            assert_close("tau", &got, &tau, 1e-12);
        }
    }
}

#[test]
fn aba_derivatives_equal_central_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    for m in test_models() {
        let mut data = Data::new(&m);
        for _ in 0..3 {
            let (q, v, tau) = config(&m, &mut rng);
            derivatives::aba_derivatives(&m, &mut data, &q, &v, &tau).unwrap();
            let dd = &data.derivatives;
            let fq = central_differences(&q, |x| aba(&m, x, &v, &tau));
            let fv = central_differences(&v, |x| aba(&m, &q, x, &tau));
            let ft = central_differences(&tau, |x| aba(&m, &q, &v, x));
            assert_close(&format!("{} dqdd/dq", m.name()), &dd.ddq_dq, &fq, 1e-6);
            assert_close(&format!("{} dqdd/dv", m.name()), &dd.ddq_dv, &fv, 1e-6);
            assert_close(&format!("{} dqdd/dtau", m.name()), &dd.ddq_dtau, &ft, 1e-6);
            let mut d2 = Data::new(&m);
            let minv = algorithm::crba(&m, &mut d2, &q)
                .unwrap()
                .clone()
                .try_inverse()
                .unwrap();
            assert_close("dqdd/dtau = D^-1", &dd.ddq_dtau, &minv, 1e-10);
        }
    }
}

#[test]
fn batches_equal_single_calls() {
    let m = random_tree(5, 6);
    let n = m.dof();
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let rows = 5;
    let (q, v, a) = (
        rvec(&mut rng, rows * n, 2.0),
        rvec(&mut rng, rows * n, 1.0),
        rvec(&mut rng, rows * n, 1.0),
    );
    let mut out = vec![0.0; rows * 3 * n * n];
    derivatives::rnea_derivatives_batch(&m, &q, &v, &a, &mut out).unwrap();
    let mut fout = vec![0.0; rows * 3 * n * n];
    derivatives::aba_derivatives_batch(&m, &q, &v, &a, &mut fout).unwrap();
    let mut yout = vec![0.0; rows * 10 * n * n];
    regressor::regressor_batch(&m, &q, &v, &a, &mut yout).unwrap();
    let mut d = Data::new(&m);
    for r in 0..rows {
        let s = r * n..(r + 1) * n;
        let mut want = vec![0.0; 3 * n * n];
        derivatives::rnea_derivatives(&m, &mut d, &q[s.clone()], &v[s.clone()], &a[s.clone()])
            .unwrap();
        let dd = &d.derivatives;
        derivatives::write_row_major3(n, [&dd.dtau_dq, &dd.dtau_dv, &dd.dtau_da], &mut want);
        assert_eq!(&out[r * 3 * n * n..(r + 1) * 3 * n * n], &want[..]);
        derivatives::aba_derivatives(&m, &mut d, &q[s.clone()], &v[s.clone()], &a[s.clone()])
            .unwrap();
        let dd = &d.derivatives;
        derivatives::write_row_major3(n, [&dd.ddq_dq, &dd.ddq_dv, &dd.ddq_dtau], &mut want);
        assert_eq!(&fout[r * 3 * n * n..(r + 1) * 3 * n * n], &want[..]);
        let y = regressor::regressor(&m, &mut d, &q[s.clone()], &v[s.clone()], &a[s]).unwrap();
        for i in 0..n {
            for c in 0..10 * n {
                assert_eq!(yout[r * 10 * n * n + i * 10 * n + c], y[(i, c)]);
            }
        }
    }
}

#[test]
fn derivative_inputs_are_checked() {
    let m = models::ur5().unwrap();
    let mut d = Data::new(&m);
    let z = [0.0; 6];
    assert!(derivatives::rnea_derivatives(&m, &mut d, &z[..5], &z, &z).is_err());
    assert!(derivatives::aba_derivatives(&m, &mut d, &z, &[f64::NAN; 6], &z).is_err());
    assert!(regressor::regressor(&m, &mut d, &z, &z, &[1.0; 7]).is_err());
    // a massless arm has a singular D: an error, not NaN
    let massless = models::planar_2r(1.0, 1.0, 0.0, 0.0).unwrap();
    let mut d = Data::new(&massless);
    let e = derivatives::aba_derivatives(&massless, &mut d, &[0.0; 2], &[0.0; 2], &[0.0; 2]);
    assert!(
        matches!(e, Err(denavit::Error::NotPositiveDefinite { .. })),
        "{e:?}"
    );
}

#[test]
fn regressor_times_parameters_is_the_rnea() {
    let mut rng = ChaCha8Rng::seed_from_u64(10);
    for m in test_models() {
        let pi = DVector::from_vec(regressor::inertial_parameters(&m));
        assert_eq!(pi.len(), 10 * m.dof());
        let mut d = Data::new(&m);
        for _ in 0..3 {
            let (q, v, a) = config(&m, &mut rng);
            let y = regressor::regressor(&m, &mut d, &q, &v, &a)
                .unwrap()
                .clone();
            let tau = DMatrix::from_column_slice(m.dof(), 1, &rnea(&m, &q, &v, &a));
            let ypi = DMatrix::from_column_slice(m.dof(), 1, (&y * &pi).as_slice());
            assert_close(&format!("{} Y pi", m.name()), &ypi, &tau, 1e-12);
            // each body's block is the torque that body alone causes (its parameters only)
            for j in 0..m.dof() {
                let mut pj = DVector::zeros(pi.len());
                pj.rows_mut(10 * j, 10).copy_from(&pi.rows(10 * j, 10));
                let mut pj_parts = m.clone().into_parts();
                for (k, inertia) in pj_parts.inertias.iter_mut().enumerate() {
                    if k != j {
                        *inertia = Inertia::zero();
                    }
                }
                let mj = Model::from_parts(pj_parts).unwrap();
                let tj = DMatrix::from_column_slice(m.dof(), 1, &rnea(&mj, &q, &v, &a));
                let yj = DMatrix::from_column_slice(m.dof(), 1, (&y * &pj).as_slice());
                assert_close("one body", &yj, &tj, 1e-12);
            }
        }
    }
}

#[test]
fn identification_from_noiseless_data_predicts_fresh_states() {
    for m in [
        models::ur5().unwrap(),
        models::puma560().unwrap(),
        modified_dh_arm(),
        random_tree(11, 5),
    ] {
        let n = m.dof();
        let mut rng = ChaCha8Rng::seed_from_u64(12);
        let samples = 60;
        let (mut q, mut v, mut a, mut tau) = (vec![], vec![], vec![], vec![]);
        for _ in 0..samples {
            let (qs, vs, as_) = config(&m, &mut rng);
            tau.extend(rnea(&m, &qs, &vs, &as_));
            q.extend(qs);
            v.extend(vs);
            a.extend(as_);
        }
        let id = regressor::identify(&m, &q, &v, &a, &tau, 1e-8).unwrap();
        assert!(id.residual < 1e-9, "{}: residual {}", m.name(), id.residual);
        assert!(id.base_parameters.len() < 10 * n);
        // beta = E pi for the true parameters
        let pi = DVector::from_vec(regressor::inertial_parameters(&m));
        let beta = &id.base_map * &pi;
        for (k, b) in id.base_parameters.iter().enumerate() {
            assert!(
                (b - beta[k]).abs() <= 1e-7 * (1.0 + beta[k].abs()),
                "{}: beta {k}: {b} vs {}",
                m.name(),
                beta[k]
            );
        }
        let mut d = Data::new(&m);
        let mut pred = vec![0.0; n];
        for _ in 0..10 {
            let (qs, vs, as_) = config(&m, &mut rng);
            id.predict(&m, &mut d, &qs, &vs, &as_, &mut pred).unwrap();
            let want = rnea(&m, &qs, &vs, &as_);
            let scale = 1.0 + want.iter().fold(0.0f64, |x, y| x.max(y.abs()));
            for k in 0..n {
                assert!(
                    (pred[k] - want[k]).abs() <= 1e-8 * scale,
                    "{}: {pred:?} vs {want:?}",
                    m.name()
                );
            }
            // Y = Y_b E on the fresh state too
            let y = regressor::regressor(&m, &mut d, &qs, &vs, &as_)
                .unwrap()
                .clone();
            let yb = DMatrix::from_fn(n, id.base_indices.len(), |r, c| y[(r, id.base_indices[c])]);
            assert!((&yb * &id.base_map - &y).amax() <= 1e-8 * (1.0 + y.amax()));
        }
    }
}

/// The 12-number velocity factor acts as `B m = V x* (I m) - I (V x m) + m x* (I V)`, and its
/// transpose as the 6x6's, on random bodies and motions.
#[test]
fn velocity_factor_is_the_force_derivative_along_the_velocity() {
    use denavit::spatial::{Motion, SpatialInertia};
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..20 {
        let x = SE3::new(
            rand_rotation(&mut rng),
            Vector3::from_vec(rvec(&mut rng, 3, 1.5)),
        );
        let i: SpatialInertia = x.act_spatial_inertia(&rand_inertia(&mut rng).about_origin());
        let mot = |rng: &mut ChaCha8Rng| {
            Motion::new(
                Vector3::from_vec(rvec(rng, 3, 2.0)),
                Vector3::from_vec(rvec(rng, 3, 2.0)),
            )
        };
        let (v, m) = (mot(&mut rng), mot(&mut rng));
        let h = i.mul_motion(&v);
        let b = derivatives::VelocityFactor::doubled(&i, &v, &h);
        let want =
            v.cross_force(&i.mul_motion(&m)) - i.mul_motion(&v.cross(&m)) + m.cross_force(&h);
        let got = b.mul_motion(&m);
        assert!(
            (got.to_vector() - want.to_vector()).amax() < 1e-12 * (1.0 + want.to_vector().amax())
        );
        let dense = b.to_matrix();
        assert!(
            (dense * m.to_vector() - want.to_vector()).amax()
                < 1e-12 * (1.0 + want.to_vector().amax())
        );
        let t = dense.transpose() * m.to_vector();
        assert_eq!(t.fixed_rows::<3>(0).amax(), 0.0);
        assert!(
            (b.tr_mul_motion_angular(&m) - t.fixed_rows::<3>(3)).amax() < 1e-12 * (1.0 + t.amax())
        );
    }
}

/// The row-major `_into` kernels (the Python bindings' path) give exactly the matrices of the
/// `Data` ones, on chains, trees and robots with actuators.
#[test]
fn into_kernels_equal_the_data_ones() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    for m in test_models() {
        let n = m.dof();
        let (q, v, a) = config(&m, &mut rng);
        let mut d = Data::new(&m);
        let mut e = Data::new(&m);
        e.ensure_derivatives(n).unwrap();
        let mut want = vec![0.0; 3 * n * n];
        let mut got = vec![0.0; 3 * n * n];
        derivatives::rnea_derivatives(&m, &mut d, &q, &v, &a).unwrap();
        let dd = &d.derivatives;
        derivatives::write_row_major3(n, [&dd.dtau_dq, &dd.dtau_dv, &dd.dtau_da], &mut want);
        {
            let (g0, rest) = got.split_at_mut(n * n);
            let (g1, g2) = rest.split_at_mut(n * n);
            derivatives::rnea_derivatives_into(&m, &mut e, &q, &v, &a, [g0, g1, g2]);
        }
        assert_eq!(got, want, "{} inverse", m.name());
        assert_eq!(e.tau, d.tau, "{} torques", m.name());
        derivatives::aba_derivatives(&m, &mut d, &q, &v, &a).unwrap();
        let dd = &d.derivatives;
        derivatives::write_row_major3(n, [&dd.ddq_dq, &dd.ddq_dv, &dd.ddq_dtau], &mut want);
        got.fill(f64::NAN); // every entry is written
        {
            let (g0, rest) = got.split_at_mut(n * n);
            let (g1, g2) = rest.split_at_mut(n * n);
            derivatives::aba_derivatives_into(&m, &mut e, &q, &v, &a, [g0, g1, g2]).unwrap();
        }
        assert_eq!(got, want, "{} forward", m.name());
        // D^-1 is exactly symmetric and inverts dtau_da = D + diag(armature)
        let inv = DMatrix::from_row_slice(n, n, &got[2 * n * n..]);
        assert_eq!(inv, inv.transpose());
        let eye = &inv * &d.derivatives.dtau_da;
        assert!(
            (eye - DMatrix::identity(n, n)).amax() < 1e-9,
            "{}",
            m.name()
        );
    }
}

/// `for_each_row3` (batched bindings): each output row equals the single call, a shared input
/// row is broadcast, a failing row is named.
#[test]
fn three_output_batches_equal_single_calls() {
    let m = random_tree(5, 6);
    let n = m.dof();
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let rows = 70; // more than one rayon chunk
    let (q, v) = (rvec(&mut rng, rows * n, 2.0), rvec(&mut rng, rows * n, 1.0));
    let a = rvec(&mut rng, n, 1.0); // shared by every row
    let mut outs = vec![vec![0.0; rows * n * n]; 3];
    {
        let [o0, o1, o2] = &mut outs[..] else {
            unreachable!()
        };
        derivatives::for_each_row3(
            &m,
            &[(&q, n), (&v, n), (&a, n)],
            [o0, o1, o2],
            n * n,
            |m, d, i, o| {
                d.ensure_derivatives(m.dof())?;
                derivatives::aba_derivatives_into(m, d, i[0], i[1], i[2], o)
            },
        )
        .unwrap();
    }
    let mut d = Data::new(&m);
    let mut want = vec![0.0; 3 * n * n];
    for r in 0..rows {
        let s = r * n..(r + 1) * n;
        derivatives::aba_derivatives(&m, &mut d, &q[s.clone()], &v[s], &a).unwrap();
        let dd = &d.derivatives;
        derivatives::write_row_major3(n, [&dd.ddq_dq, &dd.ddq_dv, &dd.ddq_dtau], &mut want);
        for k in 0..3 {
            assert_eq!(
                &outs[k][r * n * n..(r + 1) * n * n],
                &want[k * n * n..(k + 1) * n * n]
            );
        }
    }
    let [o0, o1, o2] = &mut outs[..] else {
        unreachable!()
    };
    let e = derivatives::for_each_row3(
        &m,
        &[(&q, n), (&v, n), (&a, n)],
        [o0, o1, o2],
        n * n,
        |_, _, i, _| {
            if i[0] == &q[40 * n..41 * n] {
                Err(denavit::Error::Numerical {
                    what: "test".into(),
                    message: "row 40 fails".into(),
                })
            } else {
                Ok(())
            }
        },
    );
    let e = format!("{:?}", e.unwrap_err());
    assert!(e.contains("row 40: test"), "{e}");
}
