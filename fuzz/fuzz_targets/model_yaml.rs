//! Model YAML: parse and compile (with assembly) any text; errors are fine, a panic,
//! abort, hang or runaway allocation is a finding.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(m) = compound::compile_str(text, "fuzz.yaml") {
            let _ = compound::analysis::check::initial_configuration(&m);
        }
    }
});
