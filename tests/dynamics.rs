//! Rigid-body dynamics (RNEA, CRBA, ABA, Christoffel symbols, Coriolis matrix, energies) against
//! physical identities on random branching trees and the built-in robots, against finite
//! differences, and against the planar 2R arm's closed form derived here.

use denavit::algorithm::{self, lagrange, rnea};
use denavit::model::JointType;
use denavit::{models, Data, Error, Force, Model, Motion};
use nalgebra::{DMatrix, DVector, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

mod common;
use common::rvec;

/// Counts heap allocations per thread, to check that the algorithms allocate nothing per call.
struct CountingAllocator;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        System.realloc(ptr, layout, new_size)
    }
}

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

/// A random branching tree of `n` joints (a quarter prismatic, some on the world), random
/// placements, axes, inertias and gravity direction.
fn random_tree(seed: u64, n: usize) -> Model {
    common::random_tree(seed, n, &common::TreeShape::GENERAL)
}

/// The models every identity is checked on.
fn test_models() -> Vec<Model> {
    let mut v = vec![
        models::ur5().unwrap(),
        models::puma560().unwrap(),
        models::stanford().unwrap(),
        models::planar_2r(0.7, 0.5, 1.3, 0.8).unwrap(),
        models::elbow_spherical_wrist(0.4, 0.45, 0.3, 0.12).unwrap(),
    ];
    for (seed, n) in [(1, 3), (2, 7), (3, 12), (4, 12)] {
        v.push(random_tree(seed, n));
    }
    v
}

/// Relative closeness `|a - b| <= tol (1 + max|b|)`.
fn close(a: &DMatrix<f64>, b: &DMatrix<f64>, tol: f64) -> bool {
    (a - b).amax() <= tol * (1.0 + b.amax())
}

fn mass_matrix(m: &Model, q: &[f64]) -> DMatrix<f64> {
    let mut d = Data::new(m);
    algorithm::crba(m, &mut d, q).unwrap().clone()
}

fn coriolis(m: &Model, q: &[f64], v: &[f64]) -> DMatrix<f64> {
    let mut d = Data::new(m);
    algorithm::coriolis_matrix(m, &mut d, q, v).unwrap().clone()
}

fn col(x: &[f64]) -> DMatrix<f64> {
    DMatrix::from_column_slice(x.len(), 1, x)
}

fn config(m: &Model, rng: &mut ChaCha8Rng) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = m.dof();
    let mut q = rvec(rng, n, 2.0);
    // Keep the Stanford arm's prismatic joint inside its stroke.
    for i in 0..n {
        if m.lower_limits()[i].is_finite()
            && m.upper_limits()[i].is_finite()
            && m.joint_types()[i] == JointType::Prismatic
        {
            q[i] = rng.random_range(m.lower_limits()[i]..m.upper_limits()[i]);
        }
    }
    (q, rvec(rng, n, 1.5), rvec(rng, n, 3.0))
}

#[test]
fn rnea_equals_d_a_plus_c_v_plus_g() {
    let mut rng = ChaCha8Rng::seed_from_u64(10);
    for m in test_models() {
        let mut data = Data::new(&m);
        for _ in 0..5 {
            let (q, v, a) = config(&m, &mut rng);
            let tau = col(algorithm::rnea(&m, &mut data, &q, &v, &a)
                .unwrap()
                .as_slice());
            let g = col(algorithm::gravity_torques(&m, &mut data, &q)
                .unwrap()
                .as_slice());
            let h = col(algorithm::nonlinear_effects(&m, &mut data, &q, &v)
                .unwrap()
                .as_slice());
            let dm = mass_matrix(&m, &q);
            let c = coriolis(&m, &q, &v);
            let rhs = &dm * col(&a) + &c * col(&v) + &g;
            assert!(close(&tau, &rhs, 1e-10), "{}: {tau} vs {rhs}", m.name());
            assert!(close(&h, &(&c * col(&v) + &g), 1e-10), "{}", m.name());
        }
    }
}

#[test]
fn aba_inverts_rnea_and_matches_d_inverse() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for m in test_models() {
        let mut data = Data::new(&m);
        for _ in 0..5 {
            let (q, v, a) = config(&m, &mut rng);
            let tau = algorithm::rnea(&m, &mut data, &q, &v, &a).unwrap().clone();
            let ddq = col(algorithm::aba(&m, &mut data, &q, &v, tau.as_slice())
                .unwrap()
                .as_slice());
            let scale = mass_matrix(&m, &q).cholesky().unwrap().inverse().amax()
                * mass_matrix(&m, &q).amax();
            assert!(
                close(&ddq, &col(&a), 1e-10 * scale),
                "{}: {ddq} vs {:?}",
                m.name(),
                a
            );
        }
    }
}

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    for m in test_models() {
        for _ in 0..5 {
            let (q, _, _) = config(&m, &mut rng);
            let d = mass_matrix(&m, &q);
            assert_eq!(d, d.transpose(), "{}", m.name());
            assert!(
                d.clone().cholesky().is_some(),
                "{}: D not positive definite",
                m.name()
            );
        }
    }
}

#[test]
fn mass_matrix_is_hessian_of_kinetic_energy() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    for m in test_models() {
        let mut data = Data::new(&m);
        let (q, v, _) = config(&m, &mut rng);
        let t = algorithm::kinetic_energy(&m, &mut data, &q, &v).unwrap();
        let d = mass_matrix(&m, &q);
        let vt = col(&v);
        let expect = 0.5 * (vt.transpose() * &d * &vt)[(0, 0)];
        assert!(
            (t - expect).abs() <= 1e-12 * (1.0 + expect.abs()),
            "{}: {t} vs {expect}",
            m.name()
        );
    }
}

#[test]
fn ddot_equals_c_plus_c_transpose() {
    // Ddot along v by central differences of the CRBA; C + C^T must match, so Ddot - 2C is skew.
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    let h = 1e-5;
    for m in test_models() {
        for _ in 0..3 {
            let (q, v, _) = config(&m, &mut rng);
            let qp: Vec<f64> = q.iter().zip(&v).map(|(q, v)| q + h * v).collect();
            let qm: Vec<f64> = q.iter().zip(&v).map(|(q, v)| q - h * v).collect();
            let ddot = (mass_matrix(&m, &qp) - mass_matrix(&m, &qm)) / (2.0 * h);
            let c = coriolis(&m, &q, &v);
            assert!(
                close(&(&c + c.transpose()), &ddot, 1e-7),
                "{}: {} vs {ddot}",
                m.name(),
                &c + c.transpose()
            );
            let n_skew = &ddot - 2.0 * &c;
            assert!(close(
                &(&n_skew + n_skew.transpose()),
                &DMatrix::zeros(m.dof(), m.dof()),
                1e-7 * (1.0 + ddot.amax())
            ));
        }
    }
}

#[test]
fn christoffel_symbols_match_finite_differences_and_coriolis() {
    let mut rng = ChaCha8Rng::seed_from_u64(15);
    let h = 1e-5;
    for m in test_models() {
        let n = m.dof();
        let mut data = Data::new(&m);
        let (q, v, _) = config(&m, &mut rng);
        // dD/dq_i by central differences.
        let mut dd = vec![DMatrix::zeros(n, n); n];
        for (i, ddi) in dd.iter_mut().enumerate() {
            let mut qp = q.clone();
            let mut qm = q.clone();
            qp[i] += h;
            qm[i] -= h;
            *ddi = (mass_matrix(&m, &qp) - mass_matrix(&m, &qm)) / (2.0 * h);
        }
        let scale = 1.0 + dd.iter().map(|x| x.amax()).fold(0.0, f64::max);
        let analytic = lagrange::mass_matrix_derivative(&m, &mut data, &q)
            .unwrap()
            .to_vec();
        let c = algorithm::christoffel(&m, &mut data, &q).unwrap().to_vec();
        let at = |i: usize, j: usize, k: usize| i * n * n + j * n + k;
        for i in 0..n {
            for j in 0..n {
                for k in 0..n {
                    assert!(
                        (analytic[at(i, j, k)] - dd[i][(j, k)]).abs() < 1e-7 * scale,
                        "{} dD",
                        m.name()
                    );
                    let fd = 0.5 * (dd[i][(k, j)] + dd[j][(k, i)] - dd[k][(i, j)]);
                    assert!(
                        (c[at(i, j, k)] - fd).abs() < 1e-7 * scale,
                        "{}: c[{i}][{j}][{k}] {} vs {fd}",
                        m.name(),
                        c[at(i, j, k)]
                    );
                    assert_eq!(c[at(i, j, k)], c[at(j, i, k)], "c_ijk == c_jik");
                }
            }
        }
        // C_kj = sum_i c_ijk v_i.
        let cm = coriolis(&m, &q, &v);
        let from_c = DMatrix::from_fn(n, n, |k, j| (0..n).map(|i| c[at(i, j, k)] * v[i]).sum());
        assert!(close(&cm, &from_c, 1e-11), "{}: {cm} vs {from_c}", m.name());
    }
}

#[test]
fn gravity_is_gradient_of_potential_energy() {
    let mut rng = ChaCha8Rng::seed_from_u64(16);
    let h = 1e-6;
    for m in test_models() {
        let mut data = Data::new(&m);
        let (q, _, _) = config(&m, &mut rng);
        let g = algorithm::gravity_torques(&m, &mut data, &q)
            .unwrap()
            .clone();
        for i in 0..m.dof() {
            let mut qp = q.clone();
            let mut qm = q.clone();
            qp[i] += h;
            qm[i] -= h;
            let fd = (algorithm::potential_energy(&m, &mut data, &qp).unwrap()
                - algorithm::potential_energy(&m, &mut data, &qm).unwrap())
                / (2.0 * h);
            assert!(
                (g[i] - fd).abs() < 1e-6 * (1.0 + g.amax()),
                "{}: g[{i}] {} vs {fd}",
                m.name(),
                g[i]
            );
        }
    }
}

#[test]
fn potential_energy_and_centre_of_mass_agree() {
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    for m in test_models() {
        let mut data = Data::new(&m);
        let (q, _, _) = config(&m, &mut rng);
        let com = algorithm::center_of_mass(&m, &mut data, &q).unwrap();
        let v = algorithm::potential_energy(&m, &mut data, &q).unwrap();
        let expect = -m.total_mass() * m.gravity().dot(&com);
        assert!((v - expect).abs() < 1e-10 * (1.0 + v.abs()), "{}", m.name());
    }
}

#[test]
fn energy_balance_power_equals_tau_dot_v() {
    // d/dt (T + V) = tau . qdot along a motion: checks RNEA, energies and their consistency.
    let mut rng = ChaCha8Rng::seed_from_u64(18);
    let h = 1e-5;
    for m in test_models() {
        let mut data = Data::new(&m);
        let (q, v, a) = config(&m, &mut rng);
        let e = |data: &mut Data, t: f64| {
            let qt: Vec<f64> = (0..m.dof())
                .map(|i| q[i] + v[i] * t + 0.5 * a[i] * t * t)
                .collect();
            let vt: Vec<f64> = (0..m.dof()).map(|i| v[i] + a[i] * t).collect();
            algorithm::kinetic_energy(&m, data, &qt, &vt).unwrap()
                + algorithm::potential_energy(&m, data, &qt).unwrap()
        };
        let de = (e(&mut data, h) - e(&mut data, -h)) / (2.0 * h);
        let tau = algorithm::rnea(&m, &mut data, &q, &v, &a).unwrap();
        let p: f64 = tau.iter().zip(&v).map(|(t, v)| t * v).sum();
        assert!(
            (de - p).abs() < 1e-6 * (1.0 + p.abs()),
            "{}: {de} vs {p}",
            m.name()
        );
    }
}

#[test]
fn external_wrenches_enter_through_the_body_jacobian_transpose() {
    let mut rng = ChaCha8Rng::seed_from_u64(19);
    for m in test_models() {
        let n = m.dof();
        let mut data = Data::new(&m);
        let (q, v, a) = config(&m, &mut rng);
        let f_ext: Vec<Force> = (0..n)
            .map(|_| {
                Force::new(
                    Vector3::from_vec(rvec(&mut rng, 3, 5.0)),
                    Vector3::from_vec(rvec(&mut rng, 3, 2.0)),
                )
            })
            .collect();
        let tau0 = algorithm::rnea(&m, &mut data, &q, &v, &a).unwrap().clone();
        let tau = algorithm::rnea_with_external(&m, &mut data, &q, &v, &a, &f_ext)
            .unwrap()
            .clone();
        // Body Jacobian of body b, column j (j an ancestor of b): joint j's axis seen in frame b.
        algorithm::forward_kinematics(&m, &mut data, &q).unwrap();
        let mut expect = tau0.clone();
        for b in 0..n {
            for j in m.support(b) {
                let s_world = data.world_from_joint[j]
                    .act_motion(&m.joint_types()[j].motion_subspace(&m.joint_axes()[j]));
                let s_b: Motion = data.world_from_joint[b].act_inv_motion(&s_world);
                expect[j] -= s_b.dot(&f_ext[b]);
            }
        }
        assert!(
            (&tau - &expect).amax() < 1e-10 * (1.0 + tau.amax()),
            "{}",
            m.name()
        );
        let ddq =
            algorithm::aba_with_external(&m, &mut data, &q, &v, tau.as_slice(), &f_ext).unwrap();
        let scale =
            mass_matrix(&m, &q).cholesky().unwrap().inverse().amax() * mass_matrix(&m, &q).amax();
        assert!(
            (ddq - DVector::from_row_slice(&a)).amax() < 1e-10 * scale * (1.0 + 3.0),
            "{}",
            m.name()
        );
    }
}

#[test]
fn batches_equal_single_calls() {
    let m = random_tree(5, 8);
    let n = m.dof();
    let mut rng = ChaCha8Rng::seed_from_u64(20);
    let rows = 300;
    let q = rvec(&mut rng, rows * n, 2.0);
    let v = rvec(&mut rng, rows * n, 1.0);
    let a = rvec(&mut rng, rows * n, 1.0);
    let mut tau = vec![0.0; rows * n];
    let mut ddq = vec![0.0; rows * n];
    let mut dm = vec![0.0; rows * n * n];
    rnea::rnea_batch(&m, &q, &v, &a, &mut tau).unwrap();
    algorithm::aba::aba_batch(&m, &q, &v, &tau, &mut ddq).unwrap();
    algorithm::crba::crba_batch(&m, &q, &mut dm).unwrap();
    let mut data = Data::new(&m);
    for r in [0, 17, 299] {
        let s = r * n..(r + 1) * n;
        let t =
            algorithm::rnea(&m, &mut data, &q[s.clone()], &v[s.clone()], &a[s.clone()]).unwrap();
        assert_eq!(t.as_slice(), &tau[s.clone()]);
        let d = mass_matrix(&m, &q[s.clone()]);
        assert_eq!(
            DMatrix::from_row_slice(n, n, &dm[r * n * n..(r + 1) * n * n]),
            d
        );
        for k in s {
            assert!((ddq[k] - a[k]).abs() < 1e-8);
        }
    }
    let mut short = vec![0.0; 3];
    assert!(matches!(
        rnea::rnea_batch(&m, &q, &v, &a, &mut short),
        Err(Error::SizeMismatch { .. })
    ));
}

#[test]
fn inputs_are_checked() {
    let m = models::ur5().unwrap();
    let mut d = Data::new(&m);
    let z = [0.0; 6];
    assert!(matches!(
        algorithm::rnea(&m, &mut d, &[0.0; 5], &z, &z),
        Err(Error::SizeMismatch {
            expected: 6,
            got: 5,
            ..
        })
    ));
    let mut bad = z;
    bad[3] = f64::NAN;
    assert!(matches!(
        algorithm::rnea(&m, &mut d, &z, &bad, &z),
        Err(Error::NonFinite { index: 3, .. })
    ));
    assert!(matches!(
        algorithm::aba(&m, &mut d, &z, &z, &bad),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        algorithm::crba(&m, &mut d, &bad),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        algorithm::coriolis_matrix(&m, &mut d, &z, &[0.0; 7]),
        Err(Error::SizeMismatch { .. })
    ));
    assert!(matches!(
        algorithm::christoffel(&m, &mut d, &bad),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        algorithm::kinetic_energy(&m, &mut d, &z, &bad),
        Err(Error::NonFinite { .. })
    ));
    let f = vec![Force::zero(); 5];
    assert!(matches!(
        algorithm::rnea_with_external(&m, &mut d, &z, &z, &z, &f),
        Err(Error::SizeMismatch { .. })
    ));
    let mut f = vec![Force::zero(); 6];
    f[2].angular.y = f64::INFINITY;
    assert!(matches!(
        algorithm::rnea_with_external(&m, &mut d, &z, &z, &z, &f),
        Err(Error::NonFinite { .. })
    ));
}

#[test]
fn massless_chain_is_not_positive_definite_in_forward_dynamics() {
    // The Puma's link 1 has only a rotor inertia; a chain whose last link has no mass at all
    // leaves D(q) singular, and ABA must say so instead of returning NaN.
    let m = models::planar_2r(1.0, 1.0, 1.0, 0.0).unwrap();
    let mut d = Data::new(&m);
    let r = algorithm::aba(&m, &mut d, &[0.1, 0.2], &[0.0; 2], &[1.0, 0.0]);
    assert!(matches!(r, Err(Error::NotPositiveDefinite { .. })), "{r:?}");
    // The inverse-dynamics side still works, and the massless mass matrix is singular.
    assert!(algorithm::rnea(&m, &mut d, &[0.1, 0.2], &[0.0; 2], &[1.0, 0.0]).is_ok());
    assert!(mass_matrix(&m, &[0.1, 0.2]).cholesky().is_none());
    let empty = models::planar_2r(1.0, 1.0, 0.0, 0.0).unwrap();
    assert!(matches!(
        algorithm::center_of_mass(&empty, &mut Data::new(&empty), &[0.0; 2]),
        Err(Error::Numerical { .. })
    ));
}

/// The planar 2R elbow arm in a vertical plane (gravity along -y), uniform rods: derived here by
/// hand. Centres of mass at l_i / 2; with lc_i = l_i / 2 and I_i = m_i l_i^2 / 12 about them,
/// p_c1 = lc1 (c1, s1), p_c2 = l1 (c1, s1) + lc2 (c12, s12), so
/// T = 1/2 m1 lc1^2 q1'^2 + 1/2 I1 q1'^2 + 1/2 m2 |p_c2'|^2 + 1/2 I2 (q1' + q2')^2 gives
/// D11 = m1 lc1^2 + I1 + I2 + m2 (l1^2 + lc2^2 + 2 l1 lc2 c2),
/// D12 = I2 + m2 (lc2^2 + l1 lc2 c2), D22 = I2 + m2 lc2^2.
/// Only D11 and D12 depend on q (on q2): dD11/dq2 = 2 h, dD12/dq2 = h with h = -m2 l1 lc2 s2,
/// so c_ijk = 1/2 (dD_kj/dq_i + dD_ki/dq_j - dD_ij/dq_k) (1-based) gives
/// c121 = c211 = h, c221 = h, c112 = -h, and c111 = c122 = c212 = c222 = 0.
/// V = g (m1 lc1 s1 + m2 (l1 s1 + lc2 s12)) gives phi1 = g ((m1 lc1 + m2 l1) c1 + m2 lc2 c12),
/// phi2 = g m2 lc2 c12.
#[test]
fn planar_2r_matches_closed_form() {
    let (l1, l2, m1, m2, g) = (0.7, 0.5, 1.3, 0.8, 9.81);
    let m = models::planar_2r(l1, l2, m1, m2).unwrap();
    let mut data = Data::new(&m);
    let (lc1, lc2) = (l1 / 2.0, l2 / 2.0);
    let (i1, i2) = (m1 * l1 * l1 / 12.0, m2 * l2 * l2 / 12.0);
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    for _ in 0..20 {
        let q = rvec(&mut rng, 2, 3.0);
        let v = rvec(&mut rng, 2, 2.0);
        let (c1, s1, c2, s2, c12) = (
            q[0].cos(),
            q[0].sin(),
            q[1].cos(),
            q[1].sin(),
            (q[0] + q[1]).cos(),
        );
        let d11 = m1 * lc1 * lc1 + i1 + i2 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2);
        let d12 = i2 + m2 * (lc2 * lc2 + l1 * lc2 * c2);
        let d22 = i2 + m2 * lc2 * lc2;
        let d = DMatrix::from_row_slice(2, 2, &[d11, d12, d12, d22]);
        assert!((mass_matrix(&m, &q) - &d).amax() < 1e-12);
        let h = -m2 * l1 * lc2 * s2;
        // expect[i][j][k] (0-based) = c_{i+1, j+1, k+1}.
        let mut expect = [[[0.0; 2]; 2]; 2];
        expect[0][1][0] = h;
        expect[1][0][0] = h;
        expect[1][1][0] = h;
        expect[0][0][1] = -h;
        let c = algorithm::christoffel(&m, &mut data, &q).unwrap();
        for i in 0..2 {
            for j in 0..2 {
                for k in 0..2 {
                    assert!(
                        (c[i * 4 + j * 2 + k] - expect[i][j][k]).abs() < 1e-12,
                        "c[{i}][{j}][{k}]"
                    );
                }
            }
        }
        let phi = [
            g * ((m1 * lc1 + m2 * l1) * c1 + m2 * lc2 * c12),
            g * m2 * lc2 * c12,
        ];
        let gq = algorithm::gravity_torques(&m, &mut data, &q).unwrap();
        assert!((gq[0] - phi[0]).abs() < 1e-12 && (gq[1] - phi[1]).abs() < 1e-12);
        let v_pot = g * (m1 * lc1 * s1 + m2 * (l1 * s1 + lc2 * (q[0] + q[1]).sin()));
        assert!((algorithm::potential_energy(&m, &mut data, &q).unwrap() - v_pot).abs() < 1e-12);
        // C from the closed-form symbols: C_kj = sum_i c_ijk v_i.
        let cm = coriolis(&m, &q, &v);
        let expect_c =
            DMatrix::from_row_slice(2, 2, &[h * v[1], h * (v[0] + v[1]), -h * v[0], 0.0]);
        assert!((cm - expect_c).amax() < 1e-12);
    }
}

#[test]
fn algorithms_do_not_allocate_per_call() {
    let m = random_tree(6, 10);
    let mut data = Data::new(&m);
    let mut rng = ChaCha8Rng::seed_from_u64(22);
    let (q, v, a) = config(&m, &mut rng);
    let f_ext = vec![Force::zero(); m.dof()];
    let run = |data: &mut Data| {
        algorithm::rnea(&m, data, &q, &v, &a).unwrap();
        algorithm::rnea_with_external(&m, data, &q, &v, &a, &f_ext).unwrap();
        algorithm::nonlinear_effects(&m, data, &q, &v).unwrap();
        algorithm::gravity_torques(&m, data, &q).unwrap();
        algorithm::crba(&m, data, &q).unwrap();
        algorithm::aba(&m, data, &q, &v, &a).unwrap();
        algorithm::coriolis_matrix(&m, data, &q, &v).unwrap();
        lagrange::mass_matrix_derivative(&m, data, &q).unwrap();
        algorithm::christoffel(&m, data, &q).unwrap();
        algorithm::kinetic_energy(&m, data, &q, &v).unwrap();
        algorithm::potential_energy(&m, data, &q).unwrap();
        algorithm::center_of_mass(&m, data, &q).unwrap();
    };
    run(&mut data); // sizes the lazy n^3 buffers
    let before = allocations();
    run(&mut data);
    assert_eq!(
        allocations() - before,
        0,
        "an algorithm allocated on the heap"
    );
}
