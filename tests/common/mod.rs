//! Shared test helpers.
#![allow(dead_code)]

use compound::Model;
use std::path::PathBuf;

/// Path of a shipped model.
pub fn model_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("models")
        .join(name)
}

/// Load a shipped model.
pub fn load(name: &str) -> Model {
    compound::load_model(model_path(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Text of a shipped model.
pub fn text(name: &str) -> String {
    std::fs::read_to_string(model_path(name)).unwrap()
}

/// All shipped YAML models.
pub fn shipped_models() -> Vec<String> {
    let mut v: Vec<String> =
        std::fs::read_dir(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("models"))
            .unwrap()
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".yaml"))
            .collect();
    v.sort();
    v
}

/// The one test RNG, shared with the library's unit tests.
#[allow(unused_imports)]
pub use compound::testing::Lcg;

/// max |a - b| / max(1, |b|)
pub fn rel_err(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1.0)
}
