//! The lane batches allocate per worker and per call, never per row: a counting global
//! allocator (this test binary only, one test, so nothing else allocates meanwhile) counts
//! every allocation on every thread while `simd::rnea_rows` and `simd::frame_pose_rows` run on
//! 16,384 rows; a per-row allocation would count at least 16,384.

use denavit::algorithm::simd::{self, Path};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static COUNT: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        COUNT.fetch_add(1, Ordering::Relaxed);
        System.alloc(l)
    }
    unsafe fn alloc_zeroed(&self, l: Layout) -> *mut u8 {
        COUNT.fetch_add(1, Ordering::Relaxed);
        System.alloc_zeroed(l)
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        COUNT.fetch_add(1, Ordering::Relaxed);
        System.realloc(p, l, n)
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        System.dealloc(p, l)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn lane_batches_do_not_allocate_per_row() {
    let m = denavit::models::puma560_with_motors().unwrap();
    let n = m.dof();
    let rows = 16_384;
    let q: Vec<f64> = (0..rows * n).map(|k| (k as f64 * 0.37).sin()).collect();
    let mut tau = vec![0.0; rows * n];
    let mut poses = vec![0.0; rows * 16];
    let mut paths = vec![Path::Portable];
    if Path::Avx2.available() {
        paths.push(Path::Avx2);
    }
    for p in paths {
        // warm up the pool
        simd::rnea_rows(&m, &[(&q, n), (&q, n), (&q, n)], &mut tau, p).unwrap();
        let before = COUNT.load(Ordering::SeqCst);
        simd::rnea_rows(&m, &[(&q, n), (&q, n), (&q, n)], &mut tau, p).unwrap();
        simd::frame_pose_rows(&m, &q, m.end_effector(), &mut poses, p).unwrap();
        let used = COUNT.load(Ordering::SeqCst) - before;
        eprintln!("{p:?}: {used} allocations");
        // per call: the results of 64 chunks, one workspace per rayon split (a few per thread)
        assert!(
            used < rows / 16,
            "{p:?}: {used} allocations for 2 x {rows} rows"
        );
    }
}
