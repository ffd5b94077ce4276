//! No heap allocation per call on the workspace path: a counting global allocator (this test
//! binary only) counts the allocations made by the current thread while each algorithm runs on
//! a warmed-up `Data`, and every count must be zero.

use denavit::algorithm as alg;
use denavit::{Data, Model};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ACTIVE: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        bump();
        System.alloc(l)
    }
    unsafe fn alloc_zeroed(&self, l: Layout) -> *mut u8 {
        bump();
        System.alloc_zeroed(l)
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        bump();
        System.realloc(p, l, n)
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        System.dealloc(p, l)
    }
}

fn bump() {
    let _ = ACTIVE.try_with(|a| {
        if a.get() {
            let _ = COUNT.try_with(|c| c.set(c.get() + 1));
        }
    });
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made by `f` on this thread.
fn allocations(f: impl FnOnce()) -> usize {
    COUNT.with(|c| c.set(0));
    ACTIVE.with(|a| a.set(true));
    f();
    ACTIVE.with(|a| a.set(false));
    COUNT.with(|c| c.get())
}

fn models() -> Vec<Model> {
    let mut v = vec![
        denavit::models::ur5().unwrap(),
        denavit::models::puma560_with_motors().unwrap(),
        denavit::models::puma560().unwrap(),
    ];
    // a branching tree with prismatic joints and general axes
    let xml = include_str!("data/alloc_tree.urdf");
    v.push(denavit::model::urdf::from_str(xml).unwrap());
    v
}

fn conf(n: usize, s: f64) -> Vec<f64> {
    (0..n).map(|i| s * (0.3 + 0.17 * i as f64).sin()).collect()
}

#[test]
fn the_counter_sees_allocations() {
    assert!(allocations(|| drop(std::hint::black_box(vec![1.0f64; 8]))) >= 1);
}

#[test]
fn forward_kinematics_does_not_allocate() {
    for m in models() {
        let mut d = Data::new(&m);
        let q = conf(m.dof(), 1.0);
        let mut rows = vec![0.0; 16 * m.nframes()];
        alg::forward_kinematics(&m, &mut d, &q).unwrap();
        let n = allocations(|| {
            alg::forward_kinematics(&m, &mut d, &q).unwrap();
            alg::update_frames(&m, &mut d);
            std::hint::black_box(alg::frame_placement(&m, &d, m.end_effector()));
            assert!(alg::frame_poses_row_major(&m, &d, &mut rows).unwrap());
        });
        assert_eq!(n, 0, "{}: forward kinematics allocated {n} times", m.name());
    }
}

#[test]
fn jacobian_and_dynamics_do_not_allocate() {
    use alg::jacobian::Reference;
    for m in models() {
        let n = m.dof();
        let mut d = Data::new(&m);
        let (q, v, a) = (conf(n, 1.0), conf(n, -0.7), conf(n, 0.4));
        let mut j = nalgebra::Matrix6xX::zeros(n);
        let mut run = |d: &mut Data| {
            for r in [Reference::World, Reference::Local, Reference::Spatial] {
                alg::frame_jacobian(&m, d, &q, m.end_effector(), r, &mut j).unwrap();
            }
            alg::rnea(&m, d, &q, &v, &a).unwrap();
            alg::nonlinear_effects(&m, d, &q, &v).unwrap();
            alg::gravity_torques(&m, d, &q).unwrap();
            alg::crba(&m, d, &q).unwrap();
            alg::aba(&m, d, &q, &v, &a).unwrap();
            alg::lagrange::coriolis_matrix(&m, d, &q, &v).unwrap();
            alg::lagrange::christoffel(&m, d, &q).unwrap();
            alg::rnea_derivatives(&m, d, &q, &v, &a).unwrap();
            alg::aba_derivatives(&m, d, &q, &v, &a).unwrap();
            alg::regressor(&m, d, &q, &v, &a).unwrap();
            let push = alg::wrench::FrameWrench {
                frame: m.end_effector(),
                wrench: denavit::Force::new(
                    nalgebra::Vector3::new(1.0, 2.0, 3.0),
                    nalgebra::Vector3::zeros(),
                ),
            };
            alg::wrench::rnea_with_frame_wrenches(
                &m,
                d,
                &q,
                &v,
                &a,
                &[push],
                Reference::World,
                None,
            )
            .unwrap();
            alg::wrench::aba_with_frame_wrenches(
                &m,
                d,
                &q,
                &v,
                &a,
                &[push],
                Reference::Local,
                None,
            )
            .unwrap();
        };
        run(&mut d);
        let count = allocations(|| run(&mut d));
        assert_eq!(
            count,
            0,
            "{}: the workspace path allocated {count} times",
            m.name()
        );
    }
}
