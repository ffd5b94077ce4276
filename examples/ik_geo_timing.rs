//! Rough per-stage timing of ik_geo::ik_all on the UR5 and the Puma (not a benchmark).
use denavit::algorithm::ik_geo::{families, geometry::Chain, ik_all, IkAllOptions};
use denavit::algorithm::{forward_kinematics, frame_placement};
use denavit::{models, Data};
use std::time::Instant;

fn main() {
    for m in [models::ur5().unwrap(), models::puma560().unwrap()] {
        let mut d = Data::new(&m);
        let q = [0.3, -1.0, 1.2, -0.4, 0.8, 0.5];
        forward_kinematics(&m, &mut d, &q).unwrap();
        let t = frame_placement(&m, &d, m.end_effector);
        let n = 20000;
        let s = Instant::now();
        for _ in 0..n {
            std::hint::black_box(
                ik_all(&m, &mut d, &t, m.end_effector, &IkAllOptions::default()).unwrap(),
            );
        }
        let total = s.elapsed().as_secs_f64() / n as f64 * 1e6;
        let s = Instant::now();
        for _ in 0..n {
            std::hint::black_box(Chain::extract(&m, &mut d, m.end_effector, &[], None).unwrap());
        }
        let ext = s.elapsed().as_secs_f64() / n as f64 * 1e6;
        let c = Chain::extract(&m, &mut d, m.end_effector, &[], None).unwrap();
        let s = Instant::now();
        for _ in 0..n {
            std::hint::black_box(families::classify(&c));
        }
        let cls = s.elapsed().as_secs_f64() / n as f64 * 1e6;
        let f = families::classify(&c).unwrap();
        let s = Instant::now();
        let mut k = 0;
        for _ in 0..n {
            k = std::hint::black_box(families::solve(&c, f, &t)).q.len();
        }
        let sol = s.elapsed().as_secs_f64() / n as f64 * 1e6;
        println!("{}: total {total:.2} us, extract {ext:.2}, classify {cls:.2}, solve {sol:.2} ({k} candidates)", m.name);
    }
}
