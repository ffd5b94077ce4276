//! Rough per-stage timing of ik_geo on the UR5 (built-in DH and, given a path, a URDF) over
//! random targets (not a benchmark: `cargo run --profile quick --example ik_geo_timing [urdf]`).
use denavit::algorithm::ik_geo::{families, ik_all_family, ik_all_on, IkAllOptions};
use denavit::algorithm::{forward_kinematics, frame_placement};
use denavit::{models, Data, Model};
use std::time::Instant;

fn run(m: &Model, frame: usize) {
    let mut d = Data::new(m);
    let mut targets = Vec::new();
    let mut s = 12345u64;
    for _ in 0..200 {
        let q: Vec<f64> = (0..6)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 6.0
            })
            .collect();
        forward_kinematics(m, &mut d, &q).unwrap();
        targets.push(frame_placement(m, &d, frame));
    }
    let (c, f) = ik_all_family(m, &mut d, frame, &IkAllOptions::default()).unwrap();
    let reps = 50;
    let t0 = Instant::now();
    let mut k = 0;
    for _ in 0..reps {
        for t in &targets {
            k += std::hint::black_box(families::solve(&c, f, t)).q.len();
        }
    }
    let solve = t0.elapsed().as_secs_f64() / (reps * targets.len()) as f64 * 1e6;
    let t0 = Instant::now();
    let mut n = 0;
    for _ in 0..reps {
        for t in &targets {
            n += std::hint::black_box(ik_all_on(m, &c, f, t).unwrap())
                .solutions
                .len();
        }
    }
    let all = t0.elapsed().as_secs_f64() / (reps * targets.len()) as f64 * 1e6;
    println!(
        "{}: solve {solve:.2} us ({:.1} candidates), solve + polish + finish {all:.2} us ({:.1} solutions)",
        m.name(),
        k as f64 / (reps * targets.len()) as f64,
        n as f64 / (reps * targets.len()) as f64
    );
}

fn main() {
    let ur5 = models::ur5().unwrap();
    run(&ur5, ur5.end_effector());
    if let Some(p) = std::env::args().nth(1) {
        let m = denavit::model::urdf::from_file(std::path::Path::new(&p)).unwrap();
        let f = m.frame_index("tool0").unwrap_or(m.end_effector());
        run(&m, f);
    }
}
