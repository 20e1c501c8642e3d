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
    // same task, a different point of the self-motion manifold (v = v̄): z agrees
    assert!((ik["q"]["q7"].as_f64().unwrap() - fk["z"]["q7"].as_f64().unwrap()).abs() < 1e-10);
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
