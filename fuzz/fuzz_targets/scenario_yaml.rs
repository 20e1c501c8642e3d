//! Scenario YAML: parse and compile any text (model paths are relative to the
//! shipped scenarios, so valid ones load a real model).
#![no_main]
use compound::simulation::scenario::{compile_scenario, ScenarioSpec};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok((spec, src)) = compound::compile::parse_yaml::<ScenarioSpec>(text, "fuzz.yaml") {
            let base = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../scenarios"));
            let _ = compile_scenario(&spec, &src, base);
        }
    }
});
