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

/// Every shipped model, YAML and URDF, loaded and sorted by file name (at least 7).
pub fn shipped_models_loaded() -> Vec<(String, Model)> {
    let mut v: Vec<(String, Model)> = std::fs::read_dir(model_path(""))
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".yaml") || n.ends_with(".urdf"))
        .map(|n| (n.clone(), load(&n)))
        .collect();
    v.sort_by(|a, b| a.0.cmp(&b.0));
    assert!(
        v.len() >= 7,
        "shipped models: {:?}",
        v.iter().map(|m| &m.0).collect::<Vec<_>>()
    );
    v
}

/// A model of `benches/data/` (the peer-comparison chains and four-bar).
pub fn bench_model(name: &str) -> Model {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("benches/data")
        .join(name);
    compound::load_model(&p).unwrap_or_else(|e| panic!("{name}: {e}"))
}
