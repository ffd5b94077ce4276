//! The typed joints ([`denavit::model::Joint`], resolved when a model is built) against the
//! general kernel: every algorithm that reads the joints gives the same numbers, to 1e-14
//! relative, on a model and on the same model forced onto the unaligned path
//! ([`Model::with_unaligned_joints`]): random trees mixing aligned and general axes, the built-in
//! DH robots, the URDF fixtures and, when example-robot-data is installed, UR5, Panda and Talos.
//! Also: the builder resolves the kinds, and the model keeps its invariants by construction.

use denavit::algorithm::{self, jacobian::Reference};
use denavit::model::{urdf, Joint, JointType, ModelBuilder, ModelWarning};
use denavit::{models, Data, Force, Inertia, Model, SE3};
use nalgebra::{DMatrix, Matrix3, Matrix6xX, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

mod common;

/// The models compared: random trees, the DH library, the URDF fixtures and (when found) the
/// example-robot-data URDFs.
fn models_under_test() -> Vec<Model> {
    let mut v = vec![
        models::ur5().unwrap(),
        models::puma560().unwrap(),
        models::stanford().unwrap(),
        models::planar_2r(0.7, 0.5, 1.3, 0.8).unwrap(),
    ];
    for (seed, n) in [(1, 4), (2, 9), (3, 15), (4, 24), (5, 40)] {
        v.push(common::random_tree(seed, n, &common::TreeShape::MIXED_AXES));
    }
    v.push(common::branching_urdf());
    v.extend(common::erd_robots());
    v
}

fn assert_close(what: &str, got: &[f64], want: &[f64]) {
    assert_eq!(got.len(), want.len(), "{what}");
    let scale = want.iter().fold(1.0f64, |s, x| s.max(x.abs()));
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= 1e-14 * scale,
            "{what}[{k}]: typed {g}, unaligned {w} (scale {scale})"
        );
    }
}

fn flat_poses(t: &[SE3]) -> Vec<f64> {
    t.iter()
        .flat_map(|x| {
            x.rot
                .iter()
                .chain(x.trans.iter())
                .copied()
                .collect::<Vec<_>>()
        })
        .collect()
}

#[test]
fn typed_and_unaligned_kernels_agree_on_every_algorithm() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for typed in models_under_test() {
        let gen = typed.with_unaligned_joints();
        assert!(gen.joints().iter().all(|j| !j.is_aligned()));
        let n = typed.dof();
        let name = typed.name().to_string();
        let (mut dt, mut dg) = (Data::new(&typed), Data::new(&gen));
        for trial in 0..3 {
            let mut r = |s: f64| -> Vec<f64> { (0..n).map(|_| rng.random_range(-s..s)).collect() };
            let (q, v, a, tau) = (r(3.0), r(2.0), r(5.0), r(10.0));
            let fext: Vec<Force> = (0..n)
                .map(|_| {
                    Force::new(
                        Vector3::new(r(1.0)[0], 0.5, -0.2) * 3.0,
                        Vector3::new(0.1, r(1.0)[0], 0.3),
                    )
                })
                .collect();
            let w = |s: &str| format!("{name} trial {trial}: {s}");
            algorithm::forward_kinematics(&typed, &mut dt, &q).unwrap();
            algorithm::forward_kinematics(&gen, &mut dg, &q).unwrap();
            algorithm::update_frames(&typed, &mut dt);
            algorithm::update_frames(&gen, &mut dg);
            assert_close(
                &w("fk"),
                &flat_poses(&dt.world_from_joint),
                &flat_poses(&dg.world_from_joint),
            );
            assert_close(
                &w("frames"),
                &flat_poses(&dt.world_from_frame),
                &flat_poses(&dg.world_from_frame),
            );

            let t1 = algorithm::rnea(&typed, &mut dt, &q, &v, &a)
                .unwrap()
                .clone();
            let t2 = algorithm::rnea(&gen, &mut dg, &q, &v, &a).unwrap().clone();
            assert_close(&w("rnea"), t1.as_slice(), t2.as_slice());
            let t1 = algorithm::rnea::rnea_with_external(&typed, &mut dt, &q, &v, &a, &fext)
                .unwrap()
                .clone();
            let t2 = algorithm::rnea::rnea_with_external(&gen, &mut dg, &q, &v, &a, &fext)
                .unwrap()
                .clone();
            assert_close(&w("rnea f_ext"), t1.as_slice(), t2.as_slice());

            let m1 = algorithm::crba(&typed, &mut dt, &q).unwrap().clone();
            let m2 = algorithm::crba(&gen, &mut dg, &q).unwrap().clone();
            assert_close(&w("crba"), m1.as_slice(), m2.as_slice());

            let a1 = algorithm::aba(&typed, &mut dt, &q, &v, &tau)
                .unwrap()
                .clone();
            let a2 = algorithm::aba(&gen, &mut dg, &q, &v, &tau).unwrap().clone();
            assert_close(&w("aba"), a1.as_slice(), a2.as_slice());
            let a1 = algorithm::aba::aba_with_external(&typed, &mut dt, &q, &v, &tau, &fext)
                .unwrap()
                .clone();
            let a2 = algorithm::aba::aba_with_external(&gen, &mut dg, &q, &v, &tau, &fext)
                .unwrap()
                .clone();
            assert_close(&w("aba f_ext"), a1.as_slice(), a2.as_slice());

            for frame in [typed.end_effector(), typed.nframes() - 1, 0] {
                for reference in [Reference::World, Reference::Local, Reference::Spatial] {
                    let (mut j1, mut j2) = (Matrix6xX::zeros(n), Matrix6xX::zeros(n));
                    algorithm::jacobian::frame_jacobian_at_unchecked(
                        &typed, &mut dt, &q, frame, reference, &mut j1,
                    );
                    algorithm::jacobian::frame_jacobian_at_unchecked(
                        &gen, &mut dg, &q, frame, reference, &mut j2,
                    );
                    assert_close(
                        &w(&format!("jacobian {frame} {reference:?}")),
                        j1.as_slice(),
                        j2.as_slice(),
                    );
                }
            }
        }
    }
}

#[test]
fn the_builder_resolves_joint_kinds() {
    // DH arms turn about their z axes: every joint is typed
    let ur5 = models::ur5().unwrap();
    assert!(ur5
        .joints()
        .iter()
        .all(|j| matches!(j, Joint::RevoluteZ(s) if *s == 1.0)));
    let stanford = models::stanford().unwrap();
    assert!(matches!(stanford.joints()[2], Joint::PrismaticZ(_)));
    let mut b = ModelBuilder::new("kinds");
    let axes = [
        (JointType::Revolute, Vector3::new(0.0, -2.0, 0.0)), // normalised to -y: aligned
        (JointType::Prismatic, Vector3::new(1.0, 1.0, 0.0)),
        (JointType::Revolute, Vector3::new(0.0, 0.0, 1.0)),
        (JointType::Prismatic, Vector3::new(-1.0, 0.0, 0.0)),
    ];
    let mut parent = None;
    for (i, (t, a)) in axes.iter().enumerate() {
        let j = b
            .add_joint(&format!("j{i}"), parent, SE3::identity(), *t, *a, None)
            .unwrap();
        b.add_inertia(j, Inertia::new(1.0, Vector3::x(), Matrix3::identity()));
        parent = Some(j);
    }
    let m = b.build().unwrap();
    assert_eq!(m.joints()[0], Joint::RevoluteY(-1.0));
    let s = std::f64::consts::FRAC_1_SQRT_2;
    match m.joints()[1] {
        Joint::PrismaticUnaligned(a) => assert!((a - Vector3::new(s, s, 0.0)).amax() < 1e-15),
        other => panic!("{other:?}"),
    }
    assert_eq!(m.joints()[2], Joint::RevoluteZ(1.0));
    assert_eq!(m.joints()[3], Joint::PrismaticX(-1.0));
    // the typed joints survive the bytes (they are resolved again on the way back)
    let back = Model::from_bytes(&m.to_bytes().unwrap()).unwrap();
    assert_eq!(back.joints(), m.joints());
    assert_eq!(back, m);
    // and the parts
    let again = Model::from_parts(m.clone().into_parts()).unwrap();
    assert_eq!(again, m);
    assert_eq!(again.children(), m.children());
}

#[test]
fn from_parts_refuses_what_the_kernels_cannot_index() {
    let m = models::puma560().unwrap();
    type Edit = Box<dyn Fn(&mut denavit::model::ModelParts)>;
    let cases: Vec<(&str, Edit)> = vec![
        ("parent", Box::new(|p| p.parents[2] = Some(4))),
        (
            "joint_axes",
            Box::new(|p| {
                p.joint_axes.pop();
            }),
        ),
        (
            "unit",
            Box::new(|p| p.joint_axes[1] = Vector3::new(0.0, 0.0, 2.0)),
        ),
        ("end effector", Box::new(|p| p.end_effector = 99)),
        ("frame", Box::new(|p| p.frames[3].parent = Some(17))),
        (
            "ordered",
            Box::new(|p| {
                p.lower_limits[0] = 2.0;
                p.upper_limits[0] = 1.0;
            }),
        ),
        (
            "mimic",
            Box::new(|p| {
                p.mimics.push(denavit::model::Mimic {
                    joint: 9,
                    mimicked: 0,
                    multiplier: 1.0,
                    offset: 0.0,
                })
            }),
        ),
    ];
    for (needle, edit) in cases {
        let mut p = m.clone().into_parts();
        edit(&mut p);
        let e = Model::from_parts(p.clone()).unwrap_err().to_string();
        assert!(e.contains(needle), "{needle}: {e}");
        // the bytes of such parts are refused by the same check
        let e2 = Model::from_bytes(&p.to_bytes().unwrap())
            .unwrap_err()
            .to_string();
        assert_eq!(e, e2);
    }
}

#[test]
fn warnings_are_typed_and_read_as_before() {
    let xml = r#"<robot name='w'>
      <link name='a'/>
      <link name='b'><inertial><mass value='1'/><inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='5'/></inertial></link>
      <joint name='j' type='revolute'><parent link='a'/><child link='b'/><axis xyz='0 0 2'/>
        <limit lower='-1' upper='1' effort='1' velocity='1'/></joint>
    </robot>"#;
    let m = urdf::from_str(xml).unwrap();
    let axis = m
        .warnings()
        .iter()
        .find_map(|w| match w {
            ModelWarning::AxisNormalised { axis, norm, .. } => Some((*axis, *norm)),
            _ => None,
        })
        .expect("an axis warning");
    assert_eq!(axis, ([0.0, 0.0, 2.0], 2.0));
    let text: Vec<String> = m.warnings().iter().map(|w| w.to_string()).collect();
    assert!(
        text.iter().any(|t| t.contains(
            "axis [0.0, 0.0, 2.0] is not a unit vector (norm 2); normalised to [0.0, 0.0, 1.0]"
        )),
        "{text:?}"
    );
    assert!(m
        .warnings()
        .iter()
        .any(|w| matches!(w, ModelWarning::InconsistentInertia { issue, .. } if issue.contains("triangle"))));
    // and they survive the bytes
    let back = Model::from_bytes(&m.to_bytes().unwrap()).unwrap();
    assert_eq!(back.warnings(), m.warnings());
    let mut b = ModelBuilder::new("note");
    b.warn("a note".into());
    assert_eq!(
        b.build().unwrap().warnings(),
        &[ModelWarning::Note("a note".into())]
    );
}

#[test]
fn crba_of_the_unaligned_path_is_symmetric_positive_definite() {
    // guards the comparison above against both paths being wrong the same way: the unaligned
    // kernel is the textbook one, checked here against M = sum J^T I J on a random tree
    let m = common::random_tree(11, 8, &common::TreeShape::MIXED_AXES).with_unaligned_joints();
    let n = m.dof();
    let mut d = Data::new(&m);
    let q: Vec<f64> = (0..n).map(|i| 0.3 * i as f64 - 1.0).collect();
    let mass = algorithm::crba(&m, &mut d, &q).unwrap().clone();
    // kinetic energy of each body from its own twist, v = 1 on one joint at a time
    let mut want = DMatrix::zeros(n, n);
    for i in 0..n {
        for k in 0..n {
            let mut ei = vec![0.0; n];
            let mut ek = vec![0.0; n];
            ei[i] = 1.0;
            ek[k] = 1.0;
            let mut e = vec![0.0; n];
            for (x, (a, b)) in e.iter_mut().zip(ei.iter().zip(&ek)) {
                *x = a + b;
            }
            let ke = |v: &[f64], d: &mut Data| {
                algorithm::rnea(&m, d, &q, v, &vec![0.0; n]).unwrap();
                (0..n)
                    .map(|b| m.inertias()[b].kinetic_energy(&d.v[b]))
                    .sum::<f64>()
            };
            // polarisation: v_i^T M v_k = T(e_i + e_k) - T(e_i) - T(e_k)
            want[(i, k)] = ke(&e, &mut d) - ke(&ei, &mut d) - ke(&ek, &mut d);
        }
    }
    assert!(
        (&mass - &want).amax() < 1e-12 * (1.0 + want.amax()),
        "{mass} vs {want}"
    );
}

/// The RNEA as it stood before issue 18's second round (world poses from the full forward
/// kinematics, the root's parent motion moved like any other): the same primitives in the same
/// order, so the kernel must agree exactly.
fn rnea_reference(m: &Model, q: &[f64], v: &[f64], a: &[f64]) -> Vec<f64> {
    let n = m.dof();
    let x: Vec<SE3> = (0..n)
        .map(|i| m.joints()[i].compose_after(&m.joint_placements()[i], q[i]))
        .collect();
    let a_base = denavit::Motion::new(-m.gravity(), Vector3::zeros());
    let (mut vs, mut acc, mut fs) = (vec![], vec![], vec![]);
    for i in 0..n {
        let j = &m.joints()[i];
        let (vp, ap) = match m.parents()[i] {
            Some(p) => (vs[p], acc[p]),
            None => (denavit::Motion::zero(), a_base),
        };
        let vi = j.add_motion(&x[i].act_inv_motion(&vp), v[i]);
        let ai = j.add_motion(&x[i].act_inv_motion(&ap), a[i]) + j.cross_motion(&vi, v[i]);
        let ine = &m.inertias()[i];
        fs.push(ine.mul_motion(&ai) + vi.cross_force(&ine.mul_motion(&vi)));
        vs.push(vi);
        acc.push(ai);
    }
    let mut tau = vec![0.0; n];
    for i in (0..n).rev() {
        let c = m.coulomb_friction()[i];
        let coulomb = if v[i] > 0.0 {
            c[0]
        } else if v[i] < 0.0 {
            c[1]
        } else {
            0.0
        };
        let act = m.armature()[i] * a[i] + (m.viscous_friction()[i] * v[i] + coulomb);
        tau[i] = m.joints()[i].project(&fs[i]) + act;
        if let Some(p) = m.parents()[i] {
            let fp = x[i].act_force(&fs[i]);
            fs[p] += fp;
        }
    }
    tau
}

/// The world-frame CRBA as it stood before issue 18's second round.
fn crba_reference(m: &Model, q: &[f64]) -> Vec<f64> {
    let n = m.dof();
    let mut d = Data::new(m);
    algorithm::forward_kinematics(m, &mut d, q).unwrap();
    let s: Vec<_> = (0..n)
        .map(|i| m.joints()[i].subspace_in(&d.world_from_joint[i]))
        .collect();
    let mut y: Vec<_> = (0..n)
        .map(|i| d.world_from_joint[i].act_spatial_inertia(&m.inertias()[i].about_origin()))
        .collect();
    for i in (0..n).rev() {
        if let Some(p) = m.parents()[i] {
            let yi = y[i];
            y[p] += yi;
        }
    }
    let mut out = vec![0.0; n * n];
    for i in (0..n).rev() {
        let f = y[i].mul_motion(&s[i]);
        out[i * n + i] = s[i].dot(&f) + m.armature()[i];
        let mut j = m.parents()[i];
        while let Some(k) = j {
            out[k * n + i] = s[k].dot(&f);
            out[i * n + k] = out[k * n + i];
            j = m.parents()[k];
        }
    }
    out
}

/// The ABA as it stood before issue 18's second round (no actuators: the models compared here
/// have none, see the assertion at the call).
fn aba_reference(m: &Model, q: &[f64], v: &[f64], tau: &[f64]) -> Vec<f64> {
    use denavit::spatial::InertiaMatrix;
    use denavit::Motion;
    let n = m.dof();
    let x: Vec<SE3> = (0..n)
        .map(|i| m.joints()[i].compose_after(&m.joint_placements()[i], q[i]))
        .collect();
    let a_base = Motion::new(-m.gravity(), Vector3::zeros());
    let (mut vs, mut c, mut ia, mut pa) = (vec![], vec![], vec![], vec![]);
    for i in 0..n {
        let j = &m.joints()[i];
        let vp = match m.parents()[i] {
            Some(p) => x[i].act_inv_motion(&vs[p]),
            None => Motion::zero(),
        };
        let vi = j.add_motion(&vp, v[i]);
        let ine = m.inertias()[i].about_origin();
        c.push(j.cross_motion(&vi, v[i]));
        ia.push(InertiaMatrix::from_inertia(&ine));
        pa.push(vi.cross_force(&ine.mul_motion(&vi)));
        vs.push(vi);
    }
    let (mut u_vec, mut d, mut u) = (vec![Force::zero(); n], vec![0.0; n], vec![0.0; n]);
    for i in (0..n).rev() {
        let j = &m.joints()[i];
        u_vec[i] = j.inertia_times(&ia[i]);
        d[i] = j.project(&u_vec[i]);
        u[i] = tau[i] - j.project(&pa[i]);
        if let Some(p) = m.parents()[i] {
            let dinv = 1.0 / d[i];
            let ia_a = ia[i].rank1_sub(&u_vec[i], dinv);
            let pa_a =
                pa[i] + ia[i].mul_motion(&c[i]) + u_vec[i] * ((u[i] - c[i].dot(&u_vec[i])) * dinv);
            let (ip, fp) = (x[i].act_inertia_blocks(&ia_a), x[i].act_force(&pa_a));
            ia[p] += ip;
            pa[p] += fp;
        }
    }
    let mut acc: Vec<Motion> = vec![];
    let mut qdd = vec![0.0; n];
    for i in 0..n {
        let ap = match m.parents()[i] {
            Some(p) => acc[p],
            None => a_base,
        };
        let a1 = x[i].act_inv_motion(&ap) + c[i];
        qdd[i] = (u[i] - u_vec[i].to_vector().dot(&a1.to_vector())) / d[i];
        acc.push(m.joints()[i].add_motion(&a1, qdd[i]));
    }
    qdd
}

/// The kernels of issue 18's second round (local kinematics in the RNEA and ABA, the root's
/// parent motion without products by zeros, AVX2 copies where the CPU has AVX2) against the
/// algorithms as they stood: the frames to the last bit (the same operations in the same order;
/// only signed zeros may differ, and `==` equates them), the RNEA and FK to 1e-14 (their sin/cos
/// come from `sin_cos4`, within an ulp of libm's), the CRBA (each body's
/// inertia now moved to world coordinates in its (m, c, Ic) form) and the ABA to 1e-14.
#[test]
fn kernels_equal_their_reference_forms() {
    let mut rng = ChaCha8Rng::seed_from_u64(18);
    for m in models_under_test() {
        let n = m.dof();
        let mut d = Data::new(&m);
        for trial in 0..3 {
            let mut r = |s: f64| -> Vec<f64> { (0..n).map(|_| rng.random_range(-s..s)).collect() };
            let (q, v, a, tau) = (r(3.0), r(2.0), r(5.0), r(10.0));
            let what = format!("{} trial {trial}", m.name());
            let got = algorithm::rnea(&m, &mut d, &q, &v, &a).unwrap().clone();
            // 1e-14, no longer to the bit: the kinematics passes take sin/cos from
            // `sin_cos4` (within 1 ulp of the libm `sincos` the reference forms call)
            assert_close(
                &format!("rnea {what}"),
                got.as_slice(),
                &rnea_reference(&m, &q, &v, &a),
            );
            let got = algorithm::crba(&m, &mut d, &q).unwrap().clone();
            assert_close(
                &format!("crba {what}"),
                got.as_slice(),
                &crba_reference(&m, &q),
            );
            if !m.has_actuators() {
                let got = algorithm::aba(&m, &mut d, &q, &v, &tau).unwrap().clone();
                assert_close(
                    &format!("aba {what}"),
                    got.as_slice(),
                    &aba_reference(&m, &q, &v, &tau),
                );
            }
            // the world poses and frames of the dispatched FK: the plain products
            algorithm::forward_kinematics(&m, &mut d, &q).unwrap();
            algorithm::update_frames(&m, &mut d);
            for (i, &qi) in q.iter().enumerate() {
                let lmi = m.joints()[i].compose_after(&m.joint_placements()[i], qi);
                let want = match m.parents()[i] {
                    Some(p) => d.world_from_joint[p] * lmi,
                    None => lmi,
                };
                assert_close(
                    &format!("fk {what} joint {i}"),
                    &flat_poses(&d.world_from_joint[i..=i]),
                    &flat_poses(&[want]),
                );
            }
            for (k, f) in m.frames().iter().enumerate() {
                let want = match f.parent {
                    Some(j) => d.world_from_joint[j] * f.placement,
                    None => f.placement,
                };
                assert_eq!(d.world_from_frame[k], want, "frame {k} {what}");
            }
        }
    }
}
