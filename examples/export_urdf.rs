//! Write a built-in robot as URDF: `cargo run --example export_urdf -- puma560 > puma.urdf`.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let name = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "elbow_spherical_wrist".into());
    let model = denavit::models::by_name(&name).ok_or_else(|| {
        format!(
            "unknown robot '{name}' (try one of {:?})",
            denavit::models::NAMES
        )
    })??;
    print!("{}", model.to_urdf()?);
    Ok(())
}
