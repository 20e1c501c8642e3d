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

/// The bodies of two models of the same machine (a YAML and its URDF) are the same:
/// names, masses, centres of mass and inertias exactly, shapes exactly except
/// capsules, whose end points may differ by `capsule_tol` (the URDF places a capsule
/// by its centre and a turn of local z).
pub fn assert_same_bodies(u: &Model, y: &Model, capsule_tol: f64, label: &str) {
    use compound::model::Shape;
    assert_eq!(u.bodies.len(), y.bodies.len(), "{label}");
    for (bu, by) in u.bodies.iter().zip(&y.bodies) {
        assert_eq!(bu.name, by.name, "{label}");
        assert_eq!(bu.mass, by.mass, "{label} {}", bu.name);
        assert_eq!(bu.com, by.com, "{label} {}", bu.name);
        assert_eq!(bu.inertia, by.inertia, "{label} {}", bu.name);
        assert_eq!(bu.shapes.len(), by.shapes.len(), "{label} {}", bu.name);
        for (su, sy) in bu.shapes.iter().zip(&by.shapes) {
            match (su, sy) {
                (
                    Shape::Capsule { a, b, radius },
                    Shape::Capsule {
                        a: a2,
                        b: b2,
                        radius: r2,
                    },
                ) => {
                    assert_eq!(radius, r2, "{label} {}", bu.name);
                    for i in 0..3 {
                        assert!(
                            (a[i] - a2[i]).abs() < capsule_tol
                                && (b[i] - b2[i]).abs() < capsule_tol,
                            "{label} {}: capsule {a:?}–{b:?} vs {a2:?}–{b2:?}",
                            bu.name
                        );
                    }
                }
                _ => assert_eq!(su, sy, "{label} {}", bu.name),
            }
        }
    }
}

/// The 1-based line and column (in characters) of the first `needle` in `text`.
pub fn line_col(text: &str, needle: &str) -> (u64, u64) {
    let off = text
        .find(needle)
        .unwrap_or_else(|| panic!("'{needle}' not found"));
    let line = text[..off].matches('\n').count() as u64 + 1;
    let ls = text[..off].rfind('\n').map(|i| i + 1).unwrap_or(0);
    (line, text[ls..off].chars().count() as u64 + 1)
}

/// The shipped URDF `file` with `from` replaced by `to`, compiled as `shown_as`: it
/// must be rejected with a located diagnostic. Returns the message, the diagnostic
/// and the bad text.
pub fn urdf_rejected(
    file: &str,
    shown_as: &str,
    from: &str,
    to: &str,
) -> (String, compound::error::Diagnostic, String) {
    let src = text(file);
    assert!(src.contains(from), "test setup: '{from}' not in {file}");
    let bad = src.replacen(from, to, 1);
    let e = compound::description::urdf::compile_urdf_str(&bad, shown_as, None)
        .expect_err("must be rejected");
    let d = e
        .diagnostic()
        .cloned()
        .unwrap_or_else(|| panic!("expected a located diagnostic, got {e}"));
    (e.to_string(), d, bad)
}

/// The right-hand side (f, g) of the constrained system `sys` solved at its last
/// acceleration, rebuilt from its terms (M assembled first if the articulated-body
/// path left it out), and the dense LU oracle's (q̈, λ) for it: (f, g, q̈, λ).
pub fn baumgarte_oracle(
    model: &Model,
    sys: &mut compound::formulation::BaumgarteSystem,
) -> (
    nalgebra::DVector<f64>,
    nalgebra::DVector<f64>,
    nalgebra::DVector<f64>,
    nalgebra::DVector<f64>,
) {
    let (k, nc) = (model.nq(), model.nc());
    sys.dynamics.ensure_mass_matrix(model);
    let f = &sys.dynamics.velocity_product + &sys.dynamics.qa + &sys.p;
    let g = nalgebra::DVector::from_fn(nc, |r, _| {
        -(sys.data.phi_dd[r] + sys.alpha * sys.data.phi[r] + sys.beta * sys.data.phi_d[r])
    });
    let mut x = vec![0.0; k];
    let mut lam = nalgebra::DVector::zeros(nc);
    compound::dynamics::constrained::ConstrainedSolve::new(k, nc)
        .solve_dense(&sys.dynamics.m, &sys.data.phi_q, &f, &g, &mut x, &mut lam)
        .unwrap_or_else(|e| panic!("{}: the LU oracle: {e}", model.name));
    (f, g, nalgebra::DVector::from_vec(x), lam)
}

/// max |a − b| / max(1, max |b|).
pub fn rel_max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0_f64, |s, (x, y)| s.max((x - y).abs()))
        / b.iter().fold(1.0_f64, |s, v| s.max(v.abs()))
}

/// The bench's forces: limit springs from the model's limits (K = 100, δ = 0.01)
/// and kinetic damping −10 M q̇.
pub fn limits_and_damping(model: &Model) -> compound::dynamics::forces::Forces {
    use compound::dynamics::forces::{ForceElement, Forces};
    Forces {
        elements: vec![
            Forces::limits_from_model(model, 100.0, 0.01),
            ForceElement::KineticDamping { c: 10.0 },
        ],
    }
}
