//! Dynamics of the Puma 560: D(q), g(q), RNEA and ABA agree: `cargo run --example dynamics`.

use denavit::algorithm::{aba, crba, gravity_torques, rnea};
use denavit::{models, Data};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let puma = models::puma560()?;
    let mut data = Data::new(&puma);
    let q = [0.0, 0.5, -0.8, 0.1, 0.4, 0.0];
    let v = [0.2; 6];
    let a = [0.5; 6];
    let d = crba(&puma, &mut data, &q)?.clone();
    println!("D(q) = {d:.4}");
    let g = gravity_torques(&puma, &mut data, &q)?.clone();
    println!("g(q) = {:.4?}", g.as_slice());
    let tau = rnea(&puma, &mut data, &q, &v, &a)?.clone();
    println!("tau = D a + C v + g = {:.4?}", tau.as_slice());
    let back = aba(&puma, &mut data, &q, &v, tau.as_slice())?;
    println!("ABA(q, v, tau) = {:.6?} (= a)", back.as_slice());
    Ok(())
}
