//! A synthetic run directory of the material loader for the plot and viewer
//! tests: inputs y(t) moving smoothly, q from forward kinematics (so the
//! machine is consistent), and for controlled runs z, z_d, P, power, v columns
//! and metrics.json.

#![allow(dead_code)]

use std::path::{Path, PathBuf};

pub fn model_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("models/material_loader.yaml")
}

pub fn fresh_dir(tag: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("plot_test_{tag}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A loader run: inputs y(t) moving smoothly, q from forward kinematics.
/// `controlled` adds z, z_d, P, power, v columns and metrics.json; `style`
/// changes the motion and metrics between the two runs of a comparison.
pub fn write_run(dir: &Path, scenario: &str, controlled: bool, style: f64) {
    write_run_sized(dir, scenario, controlled, style, 61, 3.0);
}

/// [`write_run`] with `n` rows over `duration` seconds.
pub fn write_run_sized(
    dir: &Path,
    scenario: &str,
    controlled: bool,
    style: f64,
    n: usize,
    duration: f64,
) {
    let model = compound::load_model(model_path()).unwrap();
    let (q0, _) = compound::analysis::check::initial_configuration(&model).unwrap();
    let y0: Vec<f64> = model.inputs.iter().map(|c| q0[c.0]).collect();
    let ts: Vec<f64> = (0..n)
        .map(|i| duration * i as f64 / (n - 1) as f64)
        .collect();
    let ys: Vec<Vec<f64>> = ts
        .iter()
        .map(|&t| {
            let s = t / duration;
            let w = std::f64::consts::PI * s;
            vec![
                y0[0] + 0.3 * style * w.sin(),
                y0[1] + 0.5 * s,
                y0[2] - 0.35 * s,
                y0[3] + 0.4 * s,
                y0[4] - 0.2 * style * (1.0 - (2.0 * w).cos()) / 2.0,
            ]
        })
        .collect();
    let qs = compound::kinematics::singularity::forward_path(&model, &q0, &ys, &Default::default())
        .unwrap();
    let names = model.coordinate_names();
    let outs: Vec<String> = model.outputs.iter().map(|o| o.name.clone()).collect();
    let mut header = vec!["t".to_string()];
    header.extend(names.iter().cloned());
    header.extend(names.iter().map(|c| format!("{c}_dot")));
    header.extend(["kinetic_energy", "potential_energy", "constraint_residual"].map(String::from));
    if controlled {
        for o in &outs {
            header.push(format!("z_{o}"));
            header.push(format!("z_{o}_d"));
        }
        header.extend(names.iter().map(|c| format!("P_{c}")));
        header.push("power".into());
        header.extend(["v1", "v1_d", "v2", "v2_d"].map(String::from));
    }
    let mut csv = header.join(",") + "\n";
    let mut data = compound::Data::new(&model);
    let dt = ts[1] - ts[0];
    for i in 0..n {
        let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
        let qd: Vec<f64> = (0..model.nq())
            .map(|k| (qs[b][k] - qs[a][k]) / ((b - a) as f64 * dt))
            .collect();
        let ke: f64 = 0.5 * qd.iter().map(|v| 10.0 * v * v).sum::<f64>();
        data.update_values(&model, &qs[i]);
        let mut row: Vec<String> = vec![format!("{:.6}", ts[i])];
        row.extend(qs[i].iter().map(|v| format!("{v:.12e}")));
        row.extend(qd.iter().map(|v| format!("{v:.12e}")));
        row.extend([ke, 300.0 + qs[i][1] * 100.0, 1e-12].map(|v| format!("{v:.12e}")));
        if controlled {
            let t = ts[i];
            for j in 0..outs.len() {
                let z = data.s[j];
                let zd = z + 0.01 * style * (3.0 * t).sin() * (-t).exp();
                row.push(format!("{z:.12e}"));
                row.push(format!("{zd:.12e}"));
            }
            let p: Vec<f64> = (0..model.nq())
                .map(|k| {
                    if model.coordinates[k].is_input {
                        100.0 * style * ((k as f64 + 1.0) * t).sin() + 50.0 * k as f64
                    } else {
                        0.0
                    }
                })
                .collect();
            let power: f64 = p.iter().zip(&qd).map(|(p, v)| (p * v).max(0.0)).sum();
            row.extend(p.iter().map(|v| format!("{v:.12e}")));
            row.push(format!("{power:.12e}"));
            for v in [0.1 * t, 0.1 * t + 0.01, -0.2 * t, -0.2 * t - 0.005] {
                row.push(format!("{v:.12e}"));
            }
        }
        csv.push_str(&row.join(","));
        csv.push('\n');
    }
    std::fs::write(dir.join("trajectory.csv"), csv).unwrap();
    let summary = serde_json::json!({
        "scenario": scenario,
        "model": model_path().display().to_string(),
        "formulation": "operational_space",
        "integrator": {"method": "rk4", "dt": 0.001},
        "duration": duration,
        "max_constraint_residual": 1e-12,
        "steps": 3000,
    });
    std::fs::write(
        dir.join("summary.json"),
        serde_json::to_string_pretty(&summary).unwrap(),
    )
    .unwrap();
    if controlled {
        let mut se = serde_json::Map::new();
        let mut cum = serde_json::Map::new();
        let mut peak = serde_json::Map::new();
        for (k, c) in names.iter().enumerate() {
            let v = 0.05 + 0.02 * k as f64 * style;
            se.insert(
                c.clone(),
                if k == 3 {
                    serde_json::Value::Null
                } else {
                    v.into()
                },
            );
            let curve: Vec<serde_json::Value> = (1..=10)
                .map(|j| {
                    if k == 3 && j < 4 {
                        serde_json::json!([100 * j, null])
                    } else {
                        serde_json::json!([100 * j, v * (1.0 + 0.3 / j as f64)])
                    }
                })
                .collect();
            cum.insert(c.clone(), curve.into());
            peak.insert(c.clone(), (1000.0 * style + k as f64).into());
        }
        let metrics = serde_json::json!({
            "controller": if style > 1.0 { "extended_osc" } else { "traditional_osc" },
            "scenario": scenario,
            "duration": duration,
            "kinetic_energy_mean": 2.0 * style,
            "power_mean": 40.0 * style,
            "tracking_error_rms": {"position": 0.001 * style, "angle": 0.002},
            "tracking_error_max": {"position": 0.004 * style, "angle": null},
            "time_at_limit": {"q1": 0.0, "q2": 0.1 * style, "q3": 0.0, "q5": 0.0, "q6": 0.0},
            "sample_entropy": se,
            "peak_force": peak,
            "cumulative_sample_entropy": cum,
        });
        std::fs::write(
            dir.join("metrics.json"),
            serde_json::to_string_pretty(&metrics).unwrap(),
        )
        .unwrap();
    }
}
