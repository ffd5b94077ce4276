//! The notes' Jacobian J(q) and its singular values, away from and at the wrist singularity:
//! `cargo run --example jacobian`.

use denavit::algorithm::{frame_jacobian, Reference};
use denavit::{models, Data};
use nalgebra::Matrix6xX;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let arm = models::elbow_spherical_wrist(0.4, 0.4, 0.35, 0.1)?;
    let mut data = Data::new(&arm);
    let mut j = Matrix6xX::zeros(arm.dof());
    for (what, q5) in [("generic", 40.0f64), ("wrist singular (q5 = 0)", 0.0)] {
        let q: Vec<f64> = [30.0f64, 45.0, -60.0, 20.0, q5, 10.0]
            .iter()
            .map(|d| d.to_radians())
            .collect();
        // Rows [v; w]: tool-origin velocity and angular velocity in world axes.
        frame_jacobian(
            &arm,
            &mut data,
            &q,
            arm.end_effector(),
            Reference::World,
            &mut j,
        )?;
        let s = j.clone().svd(false, false).singular_values;
        println!("{what}: J = {j:.3}singular values {:?}", s.as_slice());
    }
    Ok(())
}
