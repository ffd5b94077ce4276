//! Computed-torque control of the three planar elbow drives, and the drive comparison.
//!
//! `cargo run --example computed_torque`: each arm tracks the same rest-to-rest quintic of its
//! joint coordinates under `tau = D(q) (qdd_d + Kd e' + Kp e) + C qd + g` (exactly inverted
//! model, then a model with 20 % heavier links), simulated by Dormand-Prince 5(4); then the
//! torques each drive needs for the same motion of the two links.

use denavit::lagrangian::planar_elbow::{compare_drives, default_motion};
use denavit::lagrangian::{Drive, PlanarElbow};
use denavit::simulation::{dopri5, AdaptiveOptions, ComputedTorque, JointTrajectory};

fn main() -> denavit::Result<()> {
    let motion = JointTrajectory::quintic(&[0.0, 0.0], &[1.2, -0.8], 0.0, 1.0)?;
    let opts = AdaptiveOptions {
        rtol: 1e-10,
        atol: 1e-12,
        h_max: 1e-2,
        ..Default::default()
    };
    println!("computed-torque tracking of a 1 s quintic (Kp = 100, Kd = 20), simulated for 1.5 s");
    for drive in Drive::ALL {
        let arm = PlanarElbow::default_arm(drive);
        for (label, scale) in [
            ("exact model", 1.0),
            ("links 20% heavier in the model", 1.2),
        ] {
            let m: Vec<f64> = arm.masses().iter().map(|m| m * scale).collect();
            let model = PlanarElbow::new(
                drive,
                &m,
                arm.lengths(),
                arm.com_distances(),
                arm.inertias(),
                arm.gravity(),
            )?;
            let mut ctrl = ComputedTorque::new(model, motion.clone(), &[100.0; 2], &[20.0; 2])?;
            let mut plant = arm.clone();
            let out = dopri5(
                &mut plant,
                &mut |t, q, qd, tau| ctrl.torque(t, q, qd, tau),
                &[0.0; 2],
                &[0.0; 2],
                0.0,
                1.5,
                &opts,
            )?;
            let (mut qr, mut vr, mut ar) = ([0.0; 2], [0.0; 2], [0.0; 2]);
            let mut worst = 0.0f64;
            for s in 0..out.len() {
                motion.evaluate(out.t[s], &mut qr, &mut vr, &mut ar);
                worst = worst
                    .max((out.q_at(s)[0] - qr[0]).abs())
                    .max((out.q_at(s)[1] - qr[1]).abs());
            }
            println!(
                "  {:<14} {label:<32} max tracking error {worst:.2e} rad ({} steps)",
                drive.name(),
                out.len() - 1
            );
        }
    }

    println!("\nthe same link motion (upper arm -45 -> 90 deg, forearm -90 -> 0 deg in 1 s):");
    println!(
        "  {:<14} {:>5} {:>10} {:>10} {:>12}",
        "drive", "motor", "peak N m", "RMS N m", "interaction"
    );
    let arms: Vec<PlanarElbow> = Drive::ALL
        .iter()
        .map(|&d| PlanarElbow::default_arm(d))
        .collect();
    for d in compare_drives(&arms, &default_motion()?, 501)? {
        for k in 0..2 {
            let name = if k == 0 { d.drive.name() } else { "" };
            println!(
                "  {name:<14} {:>5} {:>10.3} {:>10.3} {:>12.3}",
                k + 1,
                d.peak[k],
                d.rms[k],
                d.interaction_peak[k]
            );
        }
    }
    Ok(())
}
