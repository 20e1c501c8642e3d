//! Sweeps: the table equals individual runs with the same overrides, failures stay in
//! their row, the same seed gives the same table, and the CLI writes it.

use compound::compile::overrides::Override;
use compound::simulation::overrides::load_scenario_with;
use compound::simulation::scenario::write_outputs;
use compound::simulation::sweep::{run_sweep, Axis, SweepSpec, VariantResult};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

const SCENARIO: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/scenarios/loader_tracking_eos.yaml"
);

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("compound_sweep_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn spec(out: &Path, axes: Vec<Axis>, random: usize, seed: u64) -> SweepSpec {
    SweepSpec {
        scenario: SCENARIO.into(),
        axes,
        random,
        seed,
        fixed: vec![Override::number("duration", 0.2)],
        out: out.to_path_buf(),
        summary_only: true,
        convergence_check: false,
        jobs: 2,
    }
}

/// The figures of one variant run on its own, as `simulate --set` would.
fn single(overrides: &[Override], dir: &Path) -> BTreeMap<String, f64> {
    let mut scn = load_scenario_with(SCENARIO, overrides).unwrap();
    scn.convergence_check = false;
    let run = scn.run(&mut |_| {}).unwrap();
    write_outputs(&scn, &run, dir).unwrap();
    let mut f = BTreeMap::new();
    for (file, p) in [("summary.json", "summary"), ("metrics.json", "metrics")] {
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join(file)).unwrap()).unwrap();
        compound::simulation::sweep::numeric_leaves(p, &v, &mut f);
    }
    f
}

#[test]
fn sweep_rows_equal_individual_runs() {
    let out = tmp("rows");
    let axes = vec![
        Axis::grid("controller.kp=80,150").unwrap(),
        Axis::grid("controller.kd=15,20").unwrap(),
    ];
    let rows = run_sweep(&spec(&out, axes, 1, 0), &|_, _| {}).unwrap();
    assert_eq!(rows.len(), 4);
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5, "{csv}");
    assert!(
        csv.starts_with("variant,controller.kp,controller.kd,status,"),
        "{csv}"
    );
    for r in &rows {
        let VariantResult {
            values,
            figures,
            error,
            dir,
            ..
        } = r;
        assert!(!dir.join("trajectory.csv").exists(), "summary only");
        assert!(error.is_none(), "{error:?}");
        let mut ov = vec![Override::number("duration", 0.2)];
        ov.extend(values.iter().map(|(k, v)| Override::number(k.clone(), *v)));
        let alone = single(&ov, &out.join(format!("alone_{}", r.index)));
        for (k, v) in figures {
            let a = alone[k];
            assert!(
                (a - v).abs() <= 1e-12 * a.abs().max(1.0),
                "variant {} {k}: sweep {v} vs alone {a}",
                r.index
            );
        }
        assert!(figures.contains_key("metrics.tracking_error_rms.position"));
    }
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn a_failing_variant_has_its_message_in_the_error_column() {
    let out = tmp("fail");
    // record.dt = 0.00031 is not a multiple of the rk4 step 2e-4: that variant is
    // rejected when compiled, the other runs.
    let axes = vec![Axis::grid("record.dt=0.008,0.00031").unwrap()];
    let rows = run_sweep(&spec(&out, axes, 1, 0), &|_, _| {}).unwrap();
    assert!(rows[0].error.is_none(), "{:?}", rows[0].error);
    let e = rows[1].error.as_deref().unwrap();
    assert!(e.contains("not a multiple"), "{e}");
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let last = csv.lines().nth(2).unwrap();
    assert!(
        last.contains(",failed,") && last.contains("not a multiple"),
        "{last}"
    );
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn a_bad_key_stops_the_sweep_before_any_run() {
    let out = tmp("badkey");
    let axes = vec![Axis::grid("controller.kpp=1,2").unwrap()];
    let e = run_sweep(&spec(&out, axes, 1, 0), &|_, _| {})
        .unwrap_err()
        .to_string();
    assert!(e.contains("did you mean 'controller.kp'"), "{e}");
    assert!(!out.join("sweep.csv").exists());
}

#[test]
fn same_seed_same_table_from_the_cli() {
    let exe = env!("CARGO_BIN_EXE_compound");
    let run = |out: &Path, seed: &str| {
        let st = std::process::Command::new(exe)
            .args([
                "sweep",
                SCENARIO,
                "--set",
                "duration=0.1",
                "--uniform",
                "controller.kp=80:150",
            ])
            .args([
                "--random",
                "3",
                "--seed",
                seed,
                "--jobs",
                "2",
                "--summary-only",
            ])
            .args(["--no-convergence-check", "--quiet", "--out"])
            .arg(out)
            .status()
            .unwrap();
        assert!(st.success());
        std::fs::read_to_string(out.join("sweep.csv")).unwrap()
    };
    let (a, b, c) = (tmp("cli_a"), tmp("cli_b"), tmp("cli_c"));
    let (ta, tb, tc) = (run(&a, "5"), run(&b, "5"), run(&c, "6"));
    assert_eq!(ta, tb);
    assert_ne!(ta, tc);
    assert_eq!(ta.lines().count(), 4);
    // `compound plot DIR` on a sweep directory draws each metric against kp.
    let st = std::process::Command::new(exe)
        .args(["plot"])
        .arg(&a)
        .status()
        .unwrap();
    assert!(st.success());
    assert!(a.join("plots/sweep_controller_kp.png").is_file());
    for d in [a, b, c] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

#[test]
fn summary_only_runs_never_write_a_trajectory() {
    use compound::simulation::run_dir::write::{write_outputs_with, WriteOptions};
    let mut scn = load_scenario_with(SCENARIO, &[Override::number("duration", 0.05)]).unwrap();
    scn.convergence_check = false;
    let run = scn.run(&mut |_| {}).unwrap();
    let names = |d: &Path| {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    let (a, b) = (tmp("opts_summary"), tmp("opts_full"));
    write_outputs_with(&scn, &run, &a, WriteOptions { trajectory: false }).unwrap();
    assert_eq!(names(&a), ["metrics.json", "summary.json"]);
    write_outputs_with(&scn, &run, &b, WriteOptions::default()).unwrap();
    assert_eq!(
        names(&b),
        ["metrics.json", "summary.json", "trajectory.csv"]
    );
    // The summary does not depend on whether the trajectory was written.
    let summary = |d: &Path| {
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap())
                .unwrap();
        v.as_object_mut().unwrap().remove("wall_time_s");
        v
    };
    assert_eq!(summary(&a), summary(&b));
    for d in [a, b] {
        std::fs::remove_dir_all(d).unwrap();
    }
}
