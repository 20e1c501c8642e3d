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

/// A deterministic pseudo-random generator (no external crates in tests).
pub struct Lcg(pub u64);

impl Lcg {
    /// Uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
    /// A vector with entries uniform in [-s, s].
    pub fn vec(&mut self, n: usize, s: f64) -> Vec<f64> {
        (0..n).map(|_| self.range(-s, s)).collect()
    }
}

/// max |a - b| / max(1, |b|)
pub fn rel_err(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1.0)
}
