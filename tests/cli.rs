//! The command-line tool end to end.

use std::process::Command;

fn compound() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_compound"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

#[test]
fn check_json_on_the_loader() {
    let out = compound()
        .args(["check", "--json", "models/material_loader.yaml"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["k"], 7);
    assert_eq!(v["n"], 5);
    assert_eq!(v["m"], 3);
    assert_eq!(v["self_motion_dim"], 2);
    assert_eq!(
        v["coordinates"],
        serde_json::json!(["q1", "q2", "q3", "q4", "q5", "q6", "q7"])
    );
    assert_eq!(
        v["inputs"],
        serde_json::json!(["q1", "q2", "q3", "q5", "q6"])
    );
    assert_eq!(v["outputs"].as_array().unwrap().len(), 3);
    assert!(v["constraint_residual"].as_f64().unwrap() < 1e-12);
    assert!(v["omega_q_min_singular_value"].as_f64().unwrap() > 0.1);
    assert!(v["lambda_q_min_singular_value"].as_f64().unwrap() > 0.1);
}

#[test]
fn check_urdf_and_errors_exit_nonzero() {
    let out = compound()
        .args(["check", "--json", "models/material_loader.urdf"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        (v["k"].as_u64(), v["n"].as_u64(), v["m"].as_u64()),
        (Some(7), Some(5), Some(3))
    );
    let out = compound()
        .args(["check", "models/does_not_exist.yaml"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("does_not_exist.yaml"));
}

#[test]
fn fk_ik_round_trip_through_the_cli() {
    let out = compound()
        .args([
            "fk",
            "--json",
            "models/material_loader.yaml",
            "--y",
            "0.1,2.1,2.3,0.6,1.2",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let fk: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let z = &fk["z"];
    let zs = format!("{},{},{}", z["x_B2"], z["y_B2"], z["q7"]);
    let out = compound()
        .args(["ik", "--json", "models/material_loader.yaml", "--z", &zs])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let ik: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // Same task, a different point of the self-motion manifold (v = v̄). Independent
    // truth from the library: Φ(q_ik) = 0, s(q_ik) = z of fk (all outputs), r(q_ik) =
    // the y ik reports; then fk at that y returns q_ik (all coordinates).
    let m = compound::load_model("models/material_loader.yaml").unwrap();
    let names = m.coordinate_names();
    let get = |v: &serde_json::Value, k: &str| {
        v[k].as_f64()
            .unwrap_or_else(|| panic!("{k} missing in {v}"))
    };
    let q_ik: Vec<f64> = names.iter().map(|n| get(&ik["q"], n)).collect();
    let mut data = compound::Data::new(&m);
    data.update_values(&m, &q_ik);
    assert!(data.phi.norm() < 1e-10, "|Φ(q_ik)| = {:e}", data.phi.norm());
    assert_eq!(m.outputs.len(), 3);
    for (o, s) in m.outputs.iter().zip(data.s.iter()) {
        let z_fk = get(&fk["z"], &o.name);
        assert!(
            (s - z_fk).abs() < 1e-9,
            "{}: s(q_ik) = {s}, fk z = {z_fk}",
            o.name
        );
    }
    let y_names: Vec<&str> = m
        .inputs
        .iter()
        .map(|c| m.coordinates[c.0].name.as_str())
        .collect();
    for (n, r) in y_names.iter().zip(data.r.iter()) {
        assert!((r - get(&ik["y"], n)).abs() < 1e-12, "{n}");
    }
    assert_eq!(ik["v"], ik["v_bar"]);
    let ys = y_names
        .iter()
        .map(|n| get(&ik["y"], n).to_string())
        .collect::<Vec<_>>()
        .join(",");
    let out = compound()
        .args(["fk", "--json", "models/material_loader.yaml", "--y", &ys])
        .output()
        .unwrap();
    assert!(out.status.success());
    let back: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for (n, q) in names.iter().zip(&q_ik) {
        let qb = get(&back["q"], n);
        assert!((qb - q).abs() < 1e-9, "{n}: fk(y_ik) = {qb}, ik = {q}");
    }
    for o in &m.outputs {
        let (zb, z) = (get(&back["z"], &o.name), get(&fk["z"], &o.name));
        assert!((zb - z).abs() < 1e-9, "{}: {zb} vs {z}", o.name);
    }
    // fk itself: its q reproduces the given y and its reported z
    let q_fk: Vec<f64> = names.iter().map(|n| get(&fk["q"], n)).collect();
    data.update_values(&m, &q_fk);
    for (r, y) in data.r.iter().zip([0.1, 2.1, 2.3, 0.6, 1.2]) {
        assert!((r - y).abs() < 1e-12, "r(q_fk) = {r}, y = {y}");
    }
    for (o, s) in m.outputs.iter().zip(data.s.iter()) {
        assert!((s - get(&fk["z"], &o.name)).abs() < 1e-12, "{}", o.name);
    }
    // a singular path is reported with the configuration
    let out = compound()
        .args([
            "fk",
            "models/material_loader.yaml",
            "--y",
            "0,2,3.1,0.5,1.1725",
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("singular") && err.contains("q4 = "), "{err}");
}
