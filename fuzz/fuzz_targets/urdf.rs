//! URDF with compound extensions: parse and compile any text.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = compound::description::urdf::compile_urdf_str(text, "fuzz.urdf", None);
    }
});
