//! `compound bench MODEL [--state FILE] --json`: one JSON object with the timed
//! quantities, and a q̈ equal to the Baumgarte formulation's at the same state (the
//! command computed the same thing it timed); YAML and URDF models; bad state files
//! are refused with the file and what to do.

mod common;
use common::*;
use compound::dynamics::forces::Forces;
use compound::formulation::BaumgarteSystem;
use std::process::Command;

fn bench(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_compound"))
        .arg("bench")
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn json_parses_and_qddot_equals_the_formulation() {
    let dir = std::env::temp_dir().join(format!("compound_bench_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let state = dir.join("state.json");
    std::fs::write(
        &state,
        r#"{"q": {"q1": 0.1}, "qdot": {"q1": 0.4, "q2": -0.3}}"#,
    )
    .unwrap();
    for name in [
        "material_loader.yaml",
        "material_loader.urdf",
        "four_bar.yaml",
    ] {
        let path = model_path(name);
        let model = load(name);
        let with_state = name.starts_with("material_loader");
        let mut args = vec![path.to_str().unwrap(), "--json", "--batches", "3"];
        if with_state {
            args.extend(["--state", state.to_str().unwrap()]);
        }
        let out = bench(&args);
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["k"], model.nq());
        for key in [
            "terms_us",
            "forward_dynamics_us",
            "baumgarte_rhs_us",
            "input_space_rhs_us",
            "operational_space_rhs_us",
            "chart_us",
        ] {
            let t = &v[key];
            let (med, min) = (t["median"].as_f64(), t["min"].as_f64());
            assert!(
                matches!((med, min), (Some(a), Some(b)) if a >= b && b > 0.0),
                "{name}: {key} = {t}"
            );
        }
        // the same q̈ from the library at the same state
        let (mut q, _) = compound::analysis::check::initial_configuration(&model).unwrap();
        let mut qd = vec![0.0; model.nq()];
        if with_state {
            let i = |n: &str| model.coordinates.iter().position(|c| c.name == n).unwrap();
            q[i("q1")] = 0.1;
            qd[i("q1")] = 0.4;
            qd[i("q2")] = -0.3;
        }
        let forces = Forces::default();
        let mut bs = BaumgarteSystem::new(&model, &forces);
        let mut qdd = vec![0.0; model.nq()];
        bs.acceleration(0.0, &q, &qd, &mut qdd).unwrap();
        for (c, want) in model.coordinates.iter().zip(&qdd) {
            let got = v["qddot"][&c.name].as_f64().unwrap();
            assert!(
                (got - want).abs() <= 1e-12 * want.abs().max(1.0),
                "{name}: q̈ {} = {got} vs {want}",
                c.name
            );
        }
        assert!(qdd.iter().any(|x| x.abs() > 1e-3), "{name}: q̈ = {qdd:?}");
    }
    // bad state files: named, with what to do
    std::fs::write(&state, r#"{"q": {"nope": 1}}"#).unwrap();
    let p = model_path("four_bar.yaml");
    let out = bench(&[p.to_str().unwrap(), "--state", state.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success()
            && err.contains("unknown coordinate 'nope'")
            && err.contains("state.json"),
        "{err}"
    );
    std::fs::write(&state, "{\"q\": [1,\n 2").unwrap();
    let out = bench(&[p.to_str().unwrap(), "--state", state.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("state.json:2:"),
        "{err}"
    );
    std::fs::write(&state, r#"{"qdot": {"th2": "fast"}}"#).unwrap();
    let out = bench(&[p.to_str().unwrap(), "--state", state.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("finite number"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
