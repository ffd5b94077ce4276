//! Untrusted pickle bytes -> Model: Ok (a valid model that evaluates) or Err, never a panic.
//! Inputs that start like model bytes (`DNVT`) go in as they are (the header and checksum
//! checks); any other input is taken as the encoded body and given a valid header and checksum,
//! so the decoder and `Model::validate` see the mutations (the seeds are whole `to_bytes`
//! outputs, the first 9 bytes of which the fuzzer learns to drop).
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let bytes = if data.starts_with(b"DNVT") {
        data.to_vec()
    } else {
        denavit::Model::bytes_from_body(data)
    };
    if let Ok(model) = denavit::Model::from_bytes(&bytes) {
        let mut d = denavit::Data::new(&model);
        let q = vec![0.3; model.dof()];
        let _ = denavit::algorithm::forward_kinematics(&model, &mut d, &q);
        denavit::algorithm::update_frames(&model, &mut d);
    }
});
