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

// ---- hardening (issue 10): numbers, streams, files

fn run_cli(args: &[&str]) -> (bool, String, String) {
    let out = compound().args(args).output().unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn huge_step_counts_are_refused_before_allocating() {
    let (ok, _, err) = run_cli(&[
        "fk",
        "models/material_loader.yaml",
        "--y",
        "0.1,2.1,2.3,0.6,1.2",
        "--steps",
        "1000000000",
    ]);
    assert!(!ok && err.contains("outside 1..=100000"), "{err}");
    let tmp = std::env::temp_dir().join(format!("compound_cli_sm_{}.csv", std::process::id()));
    let t = tmp.to_str().unwrap();
    for steps in ["100000", "4294967296"] {
        let (ok, _, err) = run_cli(&[
            "selfmotion",
            "models/material_loader.yaml",
            "--z",
            "1,1,0",
            "--steps",
            steps,
            "--out",
            t,
        ]);
        assert!(!ok && err.contains("more than the limit"), "{steps}: {err}");
        assert!(!tmp.exists());
    }
    let (ok, _, err) = run_cli(&[
        "fk",
        "models/material_loader.yaml",
        "--y",
        "nan,2.1,2.3,0.6,1.2",
    ]);
    assert!(
        !ok && err.contains("value 1 ('nan') is not a finite number"),
        "{err}"
    );
}

#[test]
fn a_full_stdout_or_stderr_is_an_error_not_a_panic() {
    let full = || std::fs::OpenOptions::new().write(true).open("/dev/full");
    let Ok(f) = full() else { return };
    let out = compound()
        .args(["check", "models/four_bar.yaml"])
        .stdout(f)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let out = compound()
        .arg("--help")
        .stdout(full().unwrap())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let out = compound()
        .args(["check", "models/missing.yaml"])
        .stderr(full().unwrap())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let out = compound()
        .arg("--bogus")
        .stderr(full().unwrap())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn selfmotion_streams_and_keeps_to_the_limits_when_asked() {
    // The planar 3R with the wrist limited to [0, 2.6]: its self-motion at the tip
    // of q = (0.4, 0.9, 0.7) bends the wrist both ways.
    let dir = std::env::temp_dir().join(format!("compound_cli_feasible_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let src = std::fs::read_to_string("models/planar_3r.yaml").unwrap();
    let from = "coordinate: q3, limits: [-2.6, 2.6]";
    assert!(src.contains(from));
    let model = dir.join("r3.yaml");
    std::fs::write(
        &model,
        src.replacen(from, "coordinate: q3, limits: [0.0, 2.6]", 1),
    )
    .unwrap();
    let model = model.display().to_string();
    let (ok, out, err) = run_cli(&["fk", "--json", &model, "--y", "0.4,0.9,0.7"]);
    assert!(ok, "{err}");
    let fk: serde_json::Value = serde_json::from_str(&out).unwrap();
    let z = format!("{},{}", fk["z"]["tip_x"], fk["z"]["tip_y"]);
    let all = dir.join("all.csv");
    let feas = dir.join("feasible.csv");
    let args = |p: &std::path::Path| {
        vec![
            "selfmotion".to_string(),
            model.clone(),
            "--z".into(),
            z.clone(),
            "--v-range=-1.5:1.5".into(),
            "--steps".into(),
            "31".into(),
            "--out".into(),
            p.display().to_string(),
        ]
    };
    let a = args(&all);
    let (ok, _, err_all) = run_cli(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(ok, "{err_all}");
    let mut b = args(&feas);
    b.push("--feasible-only".into());
    let (ok, _, err) = run_cli(&b.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(ok, "{err}");
    let rows = |p: &std::path::Path| -> Vec<Vec<f64>> {
        std::fs::read_to_string(p)
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
            .collect()
    };
    let (ra, rf) = (rows(&all), rows(&feas));
    // columns v1, y_q1, y_q2, y_q3, q1, q2, q3
    let inside = |r: &Vec<f64>| {
        r[4].abs() <= std::f64::consts::PI && r[5].abs() <= 2.6 && (0.0..=2.6).contains(&r[6])
    };
    assert!(rf.iter().all(inside));
    assert_eq!(rf.len(), ra.iter().filter(|r| inside(r)).count());
    assert!(
        !rf.is_empty() && rf.len() < ra.len(),
        "{} of {}",
        rf.len(),
        ra.len()
    );
    assert!(
        err_all.contains("outside their limits") && err_all.contains("q3 = -"),
        "{err_all}"
    );
    // ik reports a result outside the limits
    let v_lo = ra.iter().find(|r| !inside(r)).unwrap()[0].to_string();
    let (ok, out, err) = run_cli(&["ik", "--json", &model, "--z", &z, "--v", &v_lo]);
    assert!(ok, "{err}");
    assert!(err.contains("warning: q3 = -"), "{err}");
    let ik: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(ik["within_limits"], false);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn simulate_and_check_name_the_expected_kind_of_file() {
    let (ok, _, err) = run_cli(&["simulate", "models/planar_3r.yaml"]);
    assert!(!ok && err.contains("looks like a model file"), "{err}");
    let (ok, _, err) = run_cli(&["check", "scenarios/loader_free_fall.yaml"]);
    assert!(!ok && err.contains("looks like a scenario file"), "{err}");
    let (ok, _, err) = run_cli(&["check", "/dev/zero"]);
    assert!(!ok && err.contains("not a regular file"), "{err}");
}

#[test]
fn models_without_coordinates_are_reported_not_looped_on() {
    let dir = std::env::temp_dir().join(format!("compound_cli_k0_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let empty = dir.join("empty.yaml");
    std::fs::write(&empty, "").unwrap();
    let e = empty.to_str().unwrap();
    let (ok, out, err) = run_cli(&["check", "--json", e]);
    assert!(ok, "{err}");
    assert!(err.contains("k = 0"), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["k"], 0);
    let (ok, _, err) = run_cli(&["fk", e, "--y", "1"]);
    assert!(!ok && err.contains("k = 0"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// An open tree has no constraint equations: `check` says so, instead of printing
/// the smallest singular value of an empty Φ_q (+∞).
#[test]
fn check_on_an_open_tree_names_the_missing_constraints() {
    let out = compound()
        .args(["check", "tests/data/robots/panda.urdf"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        text.contains("Phi_q(q0): no constraint equations (an open tree)"),
        "{text}"
    );
    assert!(!text.contains("inf"), "{text}");
    assert!(text.contains("min singular value of Omega_q(q0)"), "{text}");
}

/// `compound codegen` writes the generated terms where asked, named after the
/// model; an unsupported model (a spherical joint) or a bad type name writes
/// nothing and exits nonzero with the reason.
#[test]
fn codegen_writes_the_terms_or_nothing() {
    let dir = std::env::temp_dir().join(format!("compound-codegen-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("loader.rs");
    let model = concat!(env!("CARGO_MANIFEST_DIR"), "/models/material_loader.yaml");
    let (ok, stdout, stderr) = run_cli(&["codegen", model, "--out", out.to_str().unwrap()]);
    assert!(ok, "{stderr}");
    assert!(stdout.contains("type MaterialLoader"), "{stdout}");
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("impl compound::codegen::CompiledTerms for MaterialLoader"));
    let shipped = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/benches/generated/material_loader.rs"
    );
    assert_eq!(text, std::fs::read_to_string(shipped).unwrap());
    let spherical = concat!(env!("CARGO_MANIFEST_DIR"), "/models/spatial_loop.yaml");
    let other = dir.join("spatial.rs");
    let (ok, _, stderr) = run_cli(&["codegen", spherical, "--out", other.to_str().unwrap()]);
    assert!(!ok && stderr.contains("spherical"), "{stderr}");
    assert!(
        !other.exists(),
        "nothing is written for an unsupported model"
    );
    let (ok, _, stderr) = run_cli(&[
        "codegen",
        model,
        "--out",
        other.to_str().unwrap(),
        "--name",
        "not a type",
    ]);
    assert!(!ok && stderr.contains("not a Rust type name"), "{stderr}");
    assert!(!other.exists());
    let _ = std::fs::remove_dir_all(&dir);
}
