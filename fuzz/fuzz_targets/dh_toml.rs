//! DH table (toml) -> Model: Ok or Err, never a panic; a model that loads evaluates FK.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok((table, _)) = denavit::DhTable::from_toml_str(text) {
            if let Ok(model) = table.to_model("fuzz") {
                let mut d = denavit::Data::new(&model);
                let q = vec![0.3; model.dof()];
                let _ = denavit::algorithm::forward_kinematics(&model, &mut d, &q);
                let _ = table.a_matrices(&q);
            }
        }
    }
});
