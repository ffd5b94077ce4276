//! URDF text -> Model: must return Ok or Err, never panic, overflow the stack or abort; a model
//! that loads must evaluate forward kinematics without panicking.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(model) = denavit::model::urdf::from_str(text) {
            let mut d = denavit::Data::new(&model);
            let q = vec![0.3; model.dof()];
            let _ = denavit::algorithm::forward_kinematics(&model, &mut d, &q);
            let _ = model.to_bytes().map(|b| denavit::Model::from_bytes(&b).expect("round trip"));
        }
    }
});
