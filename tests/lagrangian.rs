//! Lagrangian systems, the planar elbow arrangements, coupling analysis and simulation.
//!
//! Every closed form here is derived in this file from the geometry (centre-of-mass positions
//! and link angular rates), not copied from the notes or from the crate's source.

use denavit::lagrangian::coupling::{analyze, CouplingOptions};
use denavit::lagrangian::simulate::{
    dopri5, no_torque, rk4, AdaptiveOptions, ComputedTorque, JointTrajectory, Plant,
};
use denavit::lagrangian::{Christoffel, Drive, DualScalar, LagrangianSystem, PlanarElbow};
use denavit::Error;
use nalgebra::{DMatrix, DVector};

const G: f64 = 9.81;

/// A point on the plane for each link's centre of mass, and which joint rates turn each link.
type ComFn = Box<dyn Fn(&[f64]) -> Vec<[f64; 2]>>;

struct Geometry {
    m: Vec<f64>,
    inertia: Vec<f64>,
    /// r_ci(q) for each link.
    com: ComFn,
    /// omega_i = w[i] . qd.
    w: Vec<[f64; 2]>,
}

/// Fourth-order central difference of f along coordinate j (step 1e-3: error ~1e-13 here).
fn d4(f: &dyn Fn(&[f64]) -> Vec<f64>, q: &[f64], j: usize) -> Vec<f64> {
    let h = 1e-3;
    let at = |s: f64| {
        let mut x = q.to_vec();
        x[j] += s * h;
        f(&x)
    };
    let (a, b, c, d) = (at(-2.0), at(-1.0), at(1.0), at(2.0));
    (0..a.len())
        .map(|i| (a[i] - 8.0 * b[i] + 8.0 * c[i] - d[i]) / (12.0 * h))
        .collect()
}

impl Geometry {
    /// D = sum_i m_i Jv_i^T Jv_i + I_i w_i w_i^T with Jv by differencing r_ci.
    fn mass_matrix(&self, q: &[f64]) -> DMatrix<f64> {
        let mut d = DMatrix::zeros(2, 2);
        let flat = |x: &[f64]| {
            (self.com)(x)
                .iter()
                .flat_map(|p| [p[0], p[1]])
                .collect::<Vec<_>>()
        };
        let cols: Vec<Vec<f64>> = (0..2).map(|j| d4(&flat, q, j)).collect();
        for i in 0..self.m.len() {
            for a in 0..2 {
                for b in 0..2 {
                    let jv = |c: usize, axis: usize| cols[c][2 * i + axis];
                    d[(a, b)] += self.m[i] * (jv(a, 0) * jv(b, 0) + jv(a, 1) * jv(b, 1))
                        + self.inertia[i] * self.w[i][a] * self.w[i][b];
                }
            }
        }
        d
    }
    /// V = g sum m_i y_ci.
    fn potential(&self, q: &[f64]) -> f64 {
        (self.com)(q)
            .iter()
            .zip(&self.m)
            .map(|(p, m)| m * G * p[1])
            .sum()
    }
}

fn u(a: f64) -> [f64; 2] {
    [a.cos(), a.sin()]
}

fn geometry(arm: &PlanarElbow) -> Geometry {
    let (l, lc) = (arm.lengths().to_vec(), arm.com_distances().to_vec());
    let add = |a: [f64; 2], s: f64, b: [f64; 2]| [a[0] + s * b[0], a[1] + s * b[1]];
    let o = [0.0, 0.0];
    let (com, w): (ComFn, Vec<[f64; 2]>) = match arm.drive() {
        Drive::Direct => (
            Box::new(move |q: &[f64]| {
                vec![
                    add(o, lc[0], u(q[0])),
                    add(add(o, l[0], u(q[0])), lc[1], u(q[0] + q[1])),
                ]
            }),
            vec![[1.0, 0.0], [1.0, 1.0]],
        ),
        Drive::Remote => (
            Box::new(move |q: &[f64]| {
                vec![
                    add(o, lc[0], u(q[0])),
                    add(add(o, l[0], u(q[0])), lc[1], u(q[1])),
                ]
            }),
            vec![[1.0, 0.0], [0.0, 1.0]],
        ),
        Drive::Parallelogram => (
            Box::new(move |q: &[f64]| {
                // A = elbow (end of link 1), B = end of the crank (link 2), C = B + l3 u(q1):
                // the coupler (link 3) parallel to link 1; link 4 pivots at A, its rear end at C,
                // its tool side pointing along u(q2 + pi).
                let a = add(o, l[0], u(q[0]));
                let b = add(o, l[1], u(q[1]));
                vec![
                    add(o, lc[0], u(q[0])),
                    add(o, lc[1], u(q[1])),
                    add(b, lc[2], u(q[0])),
                    add(a, lc[3], u(q[1] + std::f64::consts::PI)),
                ]
            }),
            vec![[1.0, 0.0], [0.0, 1.0], [1.0, 0.0], [0.0, 1.0]],
        ),
    };
    Geometry {
        m: arm.masses().to_vec(),
        inertia: arm.inertias().to_vec(),
        com,
        w,
    }
}

fn sample_qs() -> Vec<[f64; 2]> {
    vec![[0.0, 0.0], [0.3, -1.2], [2.1, 0.7], [-2.5, 3.0], [1.0, 1.0]]
}

fn arms() -> Vec<PlanarElbow> {
    vec![
        PlanarElbow::new(
            Drive::Direct,
            &[1.3, 0.8],
            &[0.9, 0.7],
            &[0.4, 0.3],
            &[0.05, 0.03],
            G,
        )
        .unwrap(),
        PlanarElbow::new(
            Drive::Remote,
            &[1.3, 0.8],
            &[0.9, 0.7],
            &[0.4, 0.3],
            &[0.05, 0.03],
            G,
        )
        .unwrap(),
        PlanarElbow::new(
            Drive::Parallelogram,
            &[1.3, 0.4, 0.6, 0.9],
            &[0.9, 0.3, 0.9, 0.8],
            &[0.4, 0.15, 0.45, 0.2],
            &[0.05, 0.01, 0.04, 0.06],
            G,
        )
        .unwrap(),
    ]
}

/// c_ijk and phi_k of each drive, derived by hand from D and V below (0-based indices).
/// Direct: d11 = a + 2 h c2, d12 = b + h c2, d22 = const, h = m2 l1 lc2: the only q-dependence
/// is through q2, d d11/dq2 = -2 h s2, d d12/dq2 = -h s2, so
/// c_{1,1,1} (0-based (0,1,0)) = c_(1,0,0) = 1/2 d d11/dq2 = -h s2, c_(1,1,0) = d d12/dq2 = -h s2,
/// c_(0,0,1) = d d21/dq1 - 1/2 d d11/dq2 = h s2, all others 0.
/// Remote and parallelogram: d12 = e cos(q2 - q1), everything else constant:
/// c_(1,1,0) = d d12/dq2 = -e sin(q2 - q1), c_(0,0,1) = d d21/dq1 = e sin(q2 - q1), others 0,
/// with e = m2 l1 lc2 (remote) or m3 l2 lc3 - m4 l1 lc4 (parallelogram).
fn expected_christoffel(arm: &PlanarElbow, q: &[f64]) -> Christoffel {
    let (m, l, lc) = (arm.masses(), arm.lengths(), arm.com_distances());
    let mut c = Christoffel::zeros(2);
    match arm.drive() {
        Drive::Direct => {
            let hs = m[1] * l[0] * lc[1] * q[1].sin();
            c.set(0, 1, 0, -hs);
            c.set(1, 0, 0, -hs);
            c.set(1, 1, 0, -hs);
            c.set(0, 0, 1, hs);
        }
        Drive::Remote | Drive::Parallelogram => {
            let e = if arm.drive() == Drive::Remote {
                m[1] * l[0] * lc[1]
            } else {
                m[2] * l[1] * lc[2] - m[3] * l[0] * lc[3]
            };
            let s = (q[1] - q[0]).sin();
            c.set(1, 1, 0, -e * s);
            c.set(0, 0, 1, e * s);
        }
    }
    c
}

/// phi = dV/dq with V = g sum m_i y_ci, by hand.
fn expected_phi(arm: &PlanarElbow, q: &[f64]) -> [f64; 2] {
    let (m, l, lc) = (arm.masses(), arm.lengths(), arm.com_distances());
    let (c1, c2) = (q[0].cos(), q[1].cos());
    match arm.drive() {
        Drive::Direct => {
            let c12 = (q[0] + q[1]).cos();
            [
                G * ((m[0] * lc[0] + m[1] * l[0]) * c1 + m[1] * lc[1] * c12),
                G * m[1] * lc[1] * c12,
            ]
        }
        Drive::Remote => [G * (m[0] * lc[0] + m[1] * l[0]) * c1, G * m[1] * lc[1] * c2],
        Drive::Parallelogram => [
            G * (m[0] * lc[0] + m[2] * lc[2] + m[3] * l[0]) * c1,
            G * (m[1] * lc[1] + m[2] * l[1] - m[3] * lc[3]) * c2,
        ],
    }
}

#[test]
fn mass_matrix_matches_geometry() {
    for arm in arms() {
        let geo = geometry(&arm);
        for q in sample_qs() {
            let d = arm.try_mass_matrix(&q).unwrap();
            let expected = geo.mass_matrix(&q);
            assert!(
                (&d - &expected).amax() < 1e-10,
                "{:?} at {q:?}: {d} vs {expected}",
                arm.drive()
            );
            assert!((d[(0, 1)] - d[(1, 0)]).abs() == 0.0);
            let v = arm.potential_energy(&q).unwrap();
            assert!((v - geo.potential(&q)).abs() < 1e-12, "{:?} V", arm.drive());
        }
    }
}

#[test]
fn christoffel_and_phi_match_hand_derivation() {
    for arm in arms() {
        for q in sample_qs() {
            let c = arm.christoffel(&q).unwrap();
            let e = expected_christoffel(&arm, &q);
            for (a, b) in c.as_slice().iter().zip(e.as_slice()) {
                assert!(
                    (a - b).abs() < 1e-13,
                    "{:?} at {q:?}: {:?} vs {:?}",
                    arm.drive(),
                    c.as_slice(),
                    e.as_slice()
                );
            }
            let g = arm.gravity_torques(&q).unwrap();
            let p = expected_phi(&arm, &q);
            assert!(
                (g[0] - p[0]).abs() < 1e-12 && (g[1] - p[1]).abs() < 1e-12,
                "{:?} phi",
                arm.drive()
            );
            // and phi against differences of the geometric potential
            let geo = geometry(&arm);
            let fd = |j| d4(&|x: &[f64]| vec![geo.potential(x)], &q, j)[0];
            assert!((g[0] - fd(0)).abs() < 1e-9 && (g[1] - fd(1)).abs() < 1e-9);
        }
    }
}

#[test]
fn christoffel_identities() {
    // c_ijk = c_jik, Ddot - 2C skew-symmetric with Ddot = sum_i dD/dq_i qd_i from differences.
    let qd = [0.7, -1.3];
    for arm in arms() {
        for q in sample_qs() {
            let c = arm.christoffel(&q).unwrap();
            for i in 0..2 {
                for j in 0..2 {
                    for k in 0..2 {
                        assert_eq!(c.get(i, j, k), c.get(j, i, k));
                    }
                }
            }
            let dd = |x: &[f64]| arm.mass_matrix::<f64>(x).as_slice().to_vec();
            let ddot: Vec<f64> = (0..4)
                .map(|e| (0..2).map(|i| d4(&dd, &q, i)[e] * qd[i]).sum())
                .collect();
            let ddot = DMatrix::from_column_slice(2, 2, &ddot);
            let cm = arm.coriolis_matrix(&q, &qd).unwrap();
            let s = &ddot - 2.0 * &cm;
            assert!((&s + s.transpose()).amax() < 1e-9, "{:?}", arm.drive());
        }
    }
}

/// The direct-drive arm typed in by a user from its D and V (relative angles).
struct UserDirect {
    m: [f64; 2],
    l: [f64; 2],
    lc: [f64; 2],
    i: [f64; 2],
}

impl LagrangianSystem for UserDirect {
    fn dof(&self) -> usize {
        2
    }
    fn mass_matrix<D: DualScalar>(&self, q: &[D]) -> DMatrix<D> {
        let (m, l, lc, i) = (self.m, self.l, self.lc, self.i);
        // Written from K = 1/2 m1 |v_c1|^2 + 1/2 m2 |v_c2|^2 + 1/2 I1 qd1^2 + 1/2 I2 (qd1 + qd2)^2.
        let c2 = q[1].cos();
        let d22 = D::from(m[1] * lc[1] * lc[1] + i[1]);
        let d12 = d22 + c2 * (m[1] * l[0] * lc[1]);
        let d11 = d12 * 2.0 - d22 + D::from(m[0] * lc[0] * lc[0] + m[1] * l[0] * l[0] + i[0]);
        DMatrix::from_row_slice(2, 2, &[d11, d12, d12, d22])
    }
    fn potential<D: DualScalar>(&self, q: &[D]) -> D {
        let y1 = q[0].sin() * self.lc[0];
        let y2 = q[0].sin() * self.l[0] + (q[0] + q[1]).sin() * self.lc[1];
        (y1 * self.m[0] + y2 * self.m[1]) * G
    }
}

#[test]
fn user_system_equals_builtin_direct() {
    let user = UserDirect {
        m: [1.3, 0.8],
        l: [0.9, 0.7],
        lc: [0.4, 0.3],
        i: [0.05, 0.03],
    };
    let arm = &arms()[0];
    let (qd, qdd) = ([0.4, -0.9], [1.5, 0.2]);
    for q in sample_qs() {
        let a = user.inverse_dynamics(&q, &qd, &qdd).unwrap();
        let b = arm.inverse_dynamics(&q, &qd, &qdd).unwrap();
        assert!((&a - &b).amax() < 1e-12);
        let fa = user.forward_dynamics(&q, &qd, a.as_slice()).unwrap();
        assert!((fa - DVector::from_column_slice(&qdd)).amax() < 1e-12);
        assert!(
            (user.kinetic_energy(&q, &qd).unwrap() - arm.kinetic_energy(&q, &qd).unwrap()).abs()
                < 1e-12
        );
        assert!(
            (user.potential_energy(&q).unwrap() - arm.potential_energy(&q).unwrap()).abs() < 1e-12
        );
    }
}

#[test]
fn coupling_of_the_three_drives() {
    let opts = CouplingOptions::default();
    let [direct, remote, para] =
        [Drive::Direct, Drive::Remote, Drive::Parallelogram].map(PlanarElbow::default_arm);

    let c = direct.coupling(&opts).unwrap();
    assert!(
        c.has_coriolis
            && c.has_centrifugal
            && !c.decoupled
            && !c.inertia_diagonal
            && !c.inertia_constant
    );
    assert_eq!(
        c.nonzero_christoffel,
        vec![(0, 0, 1), (0, 1, 0), (1, 0, 0), (1, 1, 0)]
    );
    assert_eq!(c.coriolis_in_equation, vec![true, false]);
    assert_eq!(c.centrifugal_in_equation, vec![true, true]);
    assert!(
        c.gravity_coupled
            && c.gravity_coupling.contains(&(1, 0))
            && c.gravity_coupling.contains(&(0, 1))
    );
    assert_eq!(c.decoupling_condition, None);

    let c = remote.coupling(&opts).unwrap();
    assert!(
        !c.has_coriolis,
        "the remote drive has no Coriolis term: {c}"
    );
    assert!(c.has_centrifugal && !c.decoupled && !c.inertia_diagonal);
    assert_eq!(c.nonzero_christoffel, vec![(0, 0, 1), (1, 1, 0)]);
    assert!(
        !c.gravity_coupled,
        "phi_k of the remote drive depends on q_k only"
    );

    let c = para.coupling(&opts).unwrap();
    assert!(c.decoupling_condition.unwrap().abs() < 1e-15);
    assert!(
        c.decoupled
            && !c.has_coriolis
            && !c.has_centrifugal
            && c.inertia_diagonal
            && c.inertia_constant
            && !c.gravity_coupled,
        "{c}"
    );
    assert!(c.nonzero_christoffel.is_empty());
}

#[test]
fn parallelogram_decoupled_exactly_when_condition_holds() {
    let opts = CouplingOptions::default();
    let base = PlanarElbow::default_arm(Drive::Parallelogram);
    let (m, l, lc, i) = (
        base.masses().to_vec(),
        base.lengths().to_vec(),
        base.com_distances().to_vec(),
        base.inertias().to_vec(),
    );
    // Off the condition by a little and by a lot: coupled (centrifugal terms, D not diagonal).
    for m4 in [0.999, 1.01, 3.0, 0.0] {
        let mut mm = m.clone();
        mm[3] = m4;
        let arm = PlanarElbow::new(Drive::Parallelogram, &mm, &l, &lc, &i, G).unwrap();
        let value = arm.decoupling_condition().unwrap();
        assert!((value - (mm[2] * l[1] * lc[2] - mm[3] * l[0] * lc[3])).abs() < 1e-15);
        let c = arm.coupling(&opts).unwrap();
        assert!(
            !c.decoupled && c.has_centrifugal && !c.has_coriolis && !c.inertia_diagonal,
            "m4 = {m4}: {c}"
        );
        assert!(!c.gravity_coupled && !c.inertia_constant);
        // every suggested parameter change restores decoupling
        // with m4 = 0 the lc4 change is impossible (its divisor m4 l1 is 0)
        assert_eq!(
            c.balancing.len(),
            if m4 == 0.0 { 3 } else { 4 },
            "{:?}",
            c.balancing
        );
        for (name, v) in &c.balancing {
            let (mut m2, mut lc2) = (mm.clone(), lc.clone());
            match name.as_str() {
                "lc4" => lc2[3] = *v,
                "m4" => m2[3] = *v,
                "lc3" => lc2[2] = *v,
                "m3" => m2[2] = *v,
                other => panic!("unexpected {other}"),
            }
            let fixed = PlanarElbow::new(Drive::Parallelogram, &m2, &l, &lc2, &i, G).unwrap();
            assert!(fixed.decoupling_condition().unwrap().abs() < 1e-14);
            assert!(fixed.coupling(&opts).unwrap().decoupled, "{name} = {v}");
        }
    }
}

#[test]
fn coupling_of_a_user_system() {
    let user = UserDirect {
        m: [1.3, 0.8],
        l: [0.9, 0.7],
        lc: [0.4, 0.3],
        i: [0.05, 0.03],
    };
    let a = analyze(&user, &CouplingOptions::default()).unwrap();
    let b = arms()[0].coupling(&CouplingOptions::default()).unwrap();
    assert_eq!(a, b);
}

#[test]
fn holding_torque_is_gravity() {
    for arm in arms() {
        let q0 = [0.4, -0.8];
        let g = arm.gravity_torques(&q0).unwrap();
        let id = arm.inverse_dynamics(&q0, &[0.0, 0.0], &[0.0, 0.0]).unwrap();
        assert!((&id - &g).amax() < 1e-14);
        let hold = g.as_slice().to_vec();
        let mut plant = arm.clone();
        let out = rk4(
            &mut plant,
            &mut |_, _, _, tau: &mut [f64]| {
                tau.copy_from_slice(&hold);
                Ok(())
            },
            &q0,
            &[0.0, 0.0],
            0.0,
            1.0,
            1e-2,
        )
        .unwrap();
        for s in 0..out.len() {
            let q = out.q_at(s);
            assert!(
                (q[0] - q0[0]).abs() < 1e-12 && (q[1] - q0[1]).abs() < 1e-12,
                "{:?} drifted: {q:?}",
                arm.drive()
            );
        }
    }
}

/// Free motion from rest far from equilibrium: K + V is conserved. Stated tolerances:
/// RK4 with dt = 1e-3 over 3 s: |E - E0| <= 1e-7 * E_scale; Dormand-Prince with rtol = 1e-10:
/// |E - E0| <= 1e-7 * E_scale, where E_scale = max |V| along the motion.
#[test]
fn energy_is_conserved_without_torque() {
    for arm in arms() {
        let (q0, v0) = ([0.2, 1.1], [1.5, -2.0]);
        let mut plant = arm.clone();
        let a = rk4(&mut plant, &mut no_torque, &q0, &v0, 0.0, 3.0, 1e-3).unwrap();
        let opts = AdaptiveOptions {
            rtol: 1e-10,
            atol: 1e-12,
            ..Default::default()
        };
        let b = dopri5(&mut plant, &mut no_torque, &q0, &v0, 0.0, 3.0, &opts).unwrap();
        assert_eq!(*b.t.last().unwrap(), 3.0);
        for out in [&a, &b] {
            let scale = out
                .t
                .iter()
                .enumerate()
                .map(|(s, _)| arm.potential_energy(out.q_at(s)).unwrap().abs())
                .fold(1.0, f64::max);
            let drift = out
                .energy
                .iter()
                .map(|e| (e - out.energy[0]).abs())
                .fold(0.0, f64::max);
            assert!(
                drift <= 1e-7 * scale,
                "{:?}: drift {drift:e} (scale {scale})",
                arm.drive()
            );
        }
        assert!(
            b.len() < a.len() / 2,
            "adaptive should take fewer steps: {} vs {}",
            b.len(),
            a.len()
        );
        // the two integrators agree on the final state
        let (qa, qb) = (a.q_at(a.len() - 1), b.q_at(b.len() - 1));
        assert!(
            (qa[0] - qb[0]).abs() < 1e-6 && (qa[1] - qb[1]).abs() < 1e-6,
            "{qa:?} vs {qb:?}"
        );
    }
}

/// D = m, V = 1/2 k q^2: q(t) = A cos(w t) + (v0 / w) sin(w t), w = sqrt(k / m).
struct Spring;
impl LagrangianSystem for Spring {
    fn dof(&self) -> usize {
        1
    }
    fn mass_matrix<D: DualScalar>(&self, _q: &[D]) -> DMatrix<D> {
        DMatrix::from_element(1, 1, D::from(2.0))
    }
    fn potential<D: DualScalar>(&self, q: &[D]) -> D {
        q[0] * q[0] * 4.0
    }
}

#[test]
fn integrators_meet_their_order() {
    let w = 2.0f64; // k = 8, m = 2
    let exact = |t: f64| 0.5 * (w * t).cos() + (1.0 / w) * (w * t).sin();
    let err = |dt: f64| {
        let out = rk4(&mut Spring, &mut no_torque, &[0.5], &[1.0], 0.0, 2.0, dt).unwrap();
        (0..out.len())
            .map(|s| (out.q_at(s)[0] - exact(out.t[s])).abs())
            .fold(0.0, f64::max)
    };
    let (e1, e2) = (err(0.02), err(0.01));
    assert!((e1 / e2 - 16.0).abs() < 1.5, "RK4 order: ratio {}", e1 / e2);
    for rtol in [1e-6, 1e-9] {
        let opts = AdaptiveOptions {
            rtol,
            atol: rtol * 1e-2,
            ..Default::default()
        };
        let out = dopri5(&mut Spring, &mut no_torque, &[0.5], &[1.0], 0.0, 2.0, &opts).unwrap();
        let max_err = (0..out.len())
            .map(|s| (out.q_at(s)[0] - exact(out.t[s])).abs())
            .fold(0.0, f64::max);
        assert!(
            max_err < 100.0 * rtol,
            "dopri5 rtol {rtol}: error {max_err:e}"
        );
    }
}

#[test]
fn trajectories_meet_their_boundary_conditions() {
    let (q0, q1) = ([0.1, -0.4], [1.2, 0.9]);
    let (v0, v1, a0, a1) = ([0.3, -0.2], [0.0, 0.5], [1.0, 0.0], [-0.5, 2.0]);
    let cubic = JointTrajectory::cubic_with_velocities(&q0, &q1, &v0, &v1, 0.5, 2.0).unwrap();
    let quintic =
        JointTrajectory::quintic_with_boundary(&q0, &q1, &v0, &v1, &a0, &a1, 0.5, 2.0).unwrap();
    let eval = |tr: &JointTrajectory, t: f64| {
        let (mut q, mut v, mut a) = ([0.0; 2], [0.0; 2], [0.0; 2]);
        tr.evaluate(t, &mut q, &mut v, &mut a);
        (q, v, a)
    };
    for tr in [&cubic, &quintic] {
        let (qs, vs, _) = eval(tr, 0.5);
        let (qe, ve, _) = eval(tr, 2.0);
        for i in 0..2 {
            assert!((qs[i] - q0[i]).abs() < 1e-14 && (qe[i] - q1[i]).abs() < 1e-13);
            assert!((vs[i] - v0[i]).abs() < 1e-14 && (ve[i] - v1[i]).abs() < 1e-12);
        }
        // velocity and acceleration are the derivatives of position
        for t in [0.7, 1.3, 1.9] {
            let h = 1e-5;
            let (_, v, a) = eval(tr, t);
            let (qp, vp, _) = eval(tr, t + h);
            let (qm, vm, _) = eval(tr, t - h);
            for i in 0..2 {
                assert!(((qp[i] - qm[i]) / (2.0 * h) - v[i]).abs() < 1e-8);
                assert!(((vp[i] - vm[i]) / (2.0 * h) - a[i]).abs() < 1e-7);
            }
        }
    }
    let (_, _, as_) = eval(&quintic, 0.5);
    let (_, _, ae) = eval(&quintic, 2.0);
    for i in 0..2 {
        assert!((as_[i] - a0[i]).abs() < 1e-12 && (ae[i] - a1[i]).abs() < 1e-10);
    }
    assert!(JointTrajectory::cubic(&q0, &q1, 1.0, 1.0).is_err());
    assert!(JointTrajectory::cubic(&q0, &[1.0], 0.0, 1.0).is_err());
}

#[test]
fn computed_torque_tracks_with_exact_and_wrong_model() {
    let motion = JointTrajectory::quintic(&[0.0, 0.0], &[1.2, -0.8], 0.0, 1.0).unwrap();
    for arm in arms() {
        // exact model: tracks to integration error
        let mut ctrl =
            ComputedTorque::new(arm.clone(), motion.clone(), &[100.0; 2], &[20.0; 2]).unwrap();
        let mut plant = arm.clone();
        let out = rk4(
            &mut plant,
            &mut |t, q, qd, tau| ctrl.torque(t, q, qd, tau),
            &[0.0, 0.0],
            &[0.0, 0.0],
            0.0,
            2.0,
            2e-3,
        )
        .unwrap();
        let (mut qr, mut vr, mut ar) = ([0.0; 2], [0.0; 2], [0.0; 2]);
        let mut worst = 0.0f64;
        for s in 0..out.len() {
            motion.evaluate(out.t[s], &mut qr, &mut vr, &mut ar);
            worst = worst
                .max((out.q_at(s)[0] - qr[0]).abs())
                .max((out.q_at(s)[1] - qr[1]).abs());
        }
        assert!(worst < 1e-8, "{:?}: tracking error {worst:e}", arm.drive());
        // a model with 30% heavier links: no integral action, so a steady offset remains (the
        // gravity error over Kp), but the error stays bounded
        let wrong_m: Vec<f64> = arm.masses().iter().map(|m| 1.3 * m).collect();
        let wrong = PlanarElbow::new(
            arm.drive(),
            &wrong_m,
            arm.lengths(),
            arm.com_distances(),
            arm.inertias(),
            G,
        )
        .unwrap();
        let mut ctrl = ComputedTorque::new(wrong, motion.clone(), &[100.0; 2], &[20.0; 2]).unwrap();
        let out = rk4(
            &mut plant,
            &mut |t, q, qd, tau| ctrl.torque(t, q, qd, tau),
            &[0.0, 0.0],
            &[0.0, 0.0],
            0.0,
            3.0,
            2e-3,
        )
        .unwrap();
        let mut worst = 0.0f64;
        for s in 0..out.len() {
            motion.evaluate(out.t[s], &mut qr, &mut vr, &mut ar);
            worst = worst
                .max((out.q_at(s)[0] - qr[0]).abs())
                .max((out.q_at(s)[1] - qr[1]).abs());
        }
        assert!(
            worst > 1e-6 && worst < 0.1,
            "{:?}: mismatch error {worst}",
            arm.drive()
        );
    }
}

#[test]
fn bad_inputs_are_errors() {
    let arm = PlanarElbow::default_arm(Drive::Direct);
    assert!(matches!(
        arm.try_mass_matrix(&[0.0]),
        Err(Error::SizeMismatch { .. })
    ));
    assert!(matches!(
        arm.gravity_torques(&[f64::NAN, 0.0]),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        arm.forward_dynamics(&[0.0, 0.0], &[0.0, 0.0], &[1.0]),
        Err(Error::SizeMismatch { .. })
    ));
    assert!(
        PlanarElbow::new(Drive::Direct, &[1.0; 4], &[1.0; 2], &[0.5; 2], &[0.1; 2], G).is_err()
    );
    assert!(PlanarElbow::new(
        Drive::Direct,
        &[-1.0, 1.0],
        &[1.0; 2],
        &[0.5; 2],
        &[0.1; 2],
        G
    )
    .is_err());
    assert!(PlanarElbow::new(
        Drive::Direct,
        &[0.0, 0.0],
        &[1.0; 2],
        &[0.5; 2],
        &[0.0; 2],
        G
    )
    .is_err());
    // the coupler must be as long as link 1
    assert!(PlanarElbow::new(
        Drive::Parallelogram,
        &[1.0; 4],
        &[1.0, 0.5, 0.9, 1.0],
        &[0.5; 4],
        &[0.1; 4],
        G
    )
    .is_err());
    assert!(Drive::parse("five-bar").is_ok() && Drive::parse("diagonal").is_err());
    let mut plant = arm.clone();
    let nan_torque = |_: f64, _: &[f64], _: &[f64], tau: &mut [f64]| {
        tau.fill(f64::NAN);
        Ok(())
    };
    assert!(rk4(
        &mut plant,
        &mut { nan_torque },
        &[0.0, 0.0],
        &[0.0, 0.0],
        0.0,
        1.0,
        0.1
    )
    .is_err());
    assert!(rk4(
        &mut plant,
        &mut no_torque,
        &[0.0, 0.0],
        &[0.0, 0.0],
        0.0,
        1.0,
        0.0
    )
    .is_err());
    assert!(dopri5(
        &mut plant,
        &mut no_torque,
        &[0.0, 0.0],
        &[0.0, 0.0],
        1.0,
        0.0,
        &AdaptiveOptions::default()
    )
    .is_err());
    assert!(CouplingOptions {
        samples: 0,
        ..Default::default()
    }
    .points(2)
    .is_err());
    assert_eq!(plant.coordinates(), 2);
}

#[test]
fn drive_comparison_uses_the_same_link_motion() {
    use denavit::lagrangian::planar_elbow::{compare_drives, default_motion};
    let motion = default_motion().unwrap();
    let arms: Vec<PlanarElbow> = Drive::ALL
        .iter()
        .map(|&d| PlanarElbow::default_arm(d))
        .collect();
    let out = compare_drives(&arms, &motion, 201).unwrap();
    assert_eq!(out.len(), 3);
    // the link angles are the same for all three: direct q2 = theta2 - theta1, parallelogram
    // crank = theta2 - pi
    for s in [0, 57, 200] {
        let (d, r, p) = (out[0].q[s], out[1].q[s], out[2].q[s]);
        assert!((d[0] - r[0]).abs() < 1e-15 && (d[0] + d[1] - r[1]).abs() < 1e-14);
        assert!((p[1] + std::f64::consts::PI - r[1]).abs() < 1e-14);
    }
    // at rest at both ends the torque holds the arm against gravity
    for o in &out {
        let arm = arms.iter().find(|a| a.drive() == o.drive).unwrap();
        let g = arm.gravity_torques(&o.q[0]).unwrap();
        assert!((o.tau[0][0] - g[0]).abs() < 1e-12 && (o.tau[0][1] - g[1]).abs() < 1e-12);
        for k in 0..2 {
            assert!(o.rms[k] <= o.peak[k] && o.rms[k] > 0.0);
        }
    }
    // the default parallelogram is decoupled: D stays diagonal along the motion
    let p = &out[2];
    let arm = &arms[2];
    let d = arm.try_mass_matrix(&p.q[50]).unwrap();
    assert!(d[(0, 1)].abs() < 1e-15);
    assert!(
        p.interaction_peak[0] < 1e-12 && p.interaction_peak[1] < 1e-12,
        "{:?}",
        p.interaction_peak
    );
    assert!(out[0].interaction_peak[0] > 1.0 && out[1].interaction_peak[0] > 1.0);
    // virtual work: with q_direct = (theta1, theta2 - theta1) and q_remote = theta, the same
    // motion of the same two links needs tau_remote = (tau_d1 - tau_d2, tau_d2)
    for s in 0..201 {
        let (d, r) = (out[0].tau[s], out[1].tau[s]);
        assert!(
            (r[0] - (d[0] - d[1])).abs() < 1e-10 && (r[1] - d[1]).abs() < 1e-10,
            "{d:?} vs {r:?}"
        );
    }
}

/// The built-in `planar_2r` Robot is the direct-drive arm with uniform rods (relative angles,
/// lc = l/2, I = m l^2/12, gravity along -y, V = 0 at y = 0): all three must agree.
#[test]
fn direct_drive_equals_robot_planar_2r() {
    use denavit::algorithm;
    use denavit::lagrangian::coupling::analyze_model;
    use denavit::lagrangian::simulate::ModelPlant;
    let (m, l) = ([1.3, 0.8], [0.9, 0.7]);
    let lc = [l[0] / 2.0, l[1] / 2.0];
    let i = [m[0] * l[0] * l[0] / 12.0, m[1] * l[1] * l[1] / 12.0];
    let model = denavit::models::planar_2r(l[0], l[1], m[0], m[1]).unwrap();
    let mut data = denavit::Data::new(&model);
    let arm = PlanarElbow::new(Drive::Direct, &m, &l, &lc, &i, G).unwrap();
    let user = UserDirect { m, l, lc, i };
    let (qd, qdd) = ([0.4, -0.9], [1.5, 0.2]);
    for q in sample_qs() {
        let d = algorithm::crba(&model, &mut data, &q).unwrap().clone();
        assert!((d - arm.try_mass_matrix(&q).unwrap()).amax() < 1e-12);
        let c = algorithm::christoffel(&model, &mut data, &q)
            .unwrap()
            .to_vec();
        for (a, b) in c.iter().zip(arm.christoffel(&q).unwrap().as_slice()) {
            assert!((a - b).abs() < 1e-12, "{c:?}");
        }
        let g = algorithm::gravity_torques(&model, &mut data, &q)
            .unwrap()
            .clone();
        assert!((g - user.gravity_torques(&q).unwrap()).amax() < 1e-12);
        let tau = algorithm::rnea(&model, &mut data, &q, &qd, &qdd)
            .unwrap()
            .clone();
        assert!((&tau - user.inverse_dynamics(&q, &qd, &qdd).unwrap()).amax() < 1e-12);
        assert!((&tau - arm.inverse_dynamics(&q, &qd, &qdd).unwrap()).amax() < 1e-12);
        let a = algorithm::aba(&model, &mut data, &q, &qd, tau.as_slice())
            .unwrap()
            .clone();
        assert!((a - user.forward_dynamics(&q, &qd, tau.as_slice()).unwrap()).amax() < 1e-11);
        let k = algorithm::kinetic_energy(&model, &mut data, &q, &qd).unwrap();
        assert!((k - user.kinetic_energy(&q, &qd).unwrap()).abs() < 1e-12);
        let v = algorithm::potential_energy(&model, &mut data, &q).unwrap();
        assert!((v - user.potential_energy(&q).unwrap()).abs() < 1e-12);
    }
    // the same coupling analysis
    let a = analyze_model(&model, &CouplingOptions::default()).unwrap();
    let b = arm.coupling(&CouplingOptions::default()).unwrap();
    assert_eq!(
        (a.nonzero_christoffel, a.has_coriolis, a.has_centrifugal),
        (b.nonzero_christoffel, b.has_coriolis, b.has_centrifugal)
    );
    assert_eq!(
        (a.inertia_diagonal, a.gravity_coupling, a.decoupled),
        (b.inertia_diagonal, b.gravity_coupling, b.decoupled)
    );
    // the same simulated motion, and energy conserved by the Robot plant too
    let (q0, v0) = ([0.2, 1.1], [1.5, -2.0]);
    let mut robot = ModelPlant::new(&model);
    let ra = rk4(&mut robot, &mut no_torque, &q0, &v0, 0.0, 1.0, 1e-3).unwrap();
    let mut plant = arm.clone();
    let rb = rk4(&mut plant, &mut no_torque, &q0, &v0, 0.0, 1.0, 1e-3).unwrap();
    for s in 0..ra.len() {
        assert!(
            (ra.q_at(s)[0] - rb.q_at(s)[0]).abs() < 1e-9
                && (ra.q_at(s)[1] - rb.q_at(s)[1]).abs() < 1e-9
        );
        assert!((ra.energy[s] - ra.energy[0]).abs() < 1e-7 * 20.0);
    }
}
