//! Untrusted pickle bytes -> Model: Ok (a valid model that evaluates) or Err, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(model) = denavit::Model::from_bytes(data) {
        let mut d = denavit::Data::new(&model);
        let q = vec![0.3; model.dof()];
        let _ = denavit::algorithm::forward_kinematics(&model, &mut d, &q);
        denavit::algorithm::update_frames(&model, &mut d);
    }
});
