//! Forward kinematics of the notes' 6-DOF arm: `cargo run --example fk`.

use denavit::algorithm::{forward_kinematics, update_frames};
use denavit::{models, Data};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let arm = models::elbow_spherical_wrist(0.4, 0.4, 0.35, 0.1)?;
    let q: Vec<f64> = [30.0f64, 45.0, -60.0, 20.0, 40.0, 10.0]
        .iter()
        .map(|d| d.to_radians())
        .collect();
    let table = arm.dh().ok_or("not a DH robot")?;
    for (i, a) in table.a_matrices(&q)?.iter().enumerate() {
        println!("A_{} = {:.4}", i + 1, a.to_homogeneous());
    }
    let mut data = Data::new(&arm); // sized once; reuse it for every call
    forward_kinematics(&arm, &mut data, &q)?;
    update_frames(&arm, &mut data);
    let tool = data.world_from_frame[arm.end_effector()];
    println!("T_0^6 = {:.4}", tool.to_homogeneous());
    println!("tool position: {:.4?}", tool.trans.as_slice());
    Ok(())
}
