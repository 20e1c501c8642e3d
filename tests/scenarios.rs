//! Shipped scenarios: settings converged (halving the step or tightening the
//! tolerance tenfold changes no recorded q by more than 1e-7), outputs written,
//! scenario-file errors located; the four-bar conserves energy.

mod common;
use common::*;
use compound::dynamics::forces::Forces;
use compound::formulation::FormulationKind;
use compound::simulation::scenario::{
    compile_scenario, load_scenario, write_outputs, ScenarioSpec,
};
use compound::simulation::{simulate, IntegratorSpec, SimulationOptions};
use std::path::PathBuf;

fn scenario_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(name)
}

#[test]
fn shipped_scenarios_are_converged_in_every_formulation() {
    for name in ["loader_conservative.yaml", "loader_free_fall.yaml"] {
        for f in [
            FormulationKind::Baumgarte,
            FormulationKind::InputSpace,
            FormulationKind::OperationalSpace,
        ] {
            let mut scn =
                load_scenario(scenario_path(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
            scn.options.formulation = f;
            let run = scn
                .run(&mut |_| {})
                .unwrap_or_else(|e| panic!("{name} {f:?}: {e}"));
            let (_, d) = run.convergence.expect("convergence check is on by default");
            eprintln!("{name} {f:?}: refined-run max |Δq| = {d:.3e}");
            assert!(d < 1e-7, "{name} {f:?}: not converged, max |Δq| = {d:e}");
        }
    }
}

#[test]
fn outputs_have_the_documented_columns() {
    let mut scn = load_scenario(scenario_path("loader_conservative.yaml")).unwrap();
    scn.convergence_check = false;
    let run = scn.run(&mut |_| {}).unwrap();
    let dir = std::env::temp_dir().join(format!("compound_test_out_{}", std::process::id()));
    write_outputs(&scn, &run, &dir).unwrap();
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    let expect = "t,q1,q2,q3,q4,q5,q6,q7,q1_dot,q2_dot,q3_dot,q4_dot,q5_dot,q6_dot,q7_dot,kinetic_energy,potential_energy,constraint_residual";
    assert_eq!(header, expect);
    assert_eq!(csv.lines().count(), 1 + 101, "0.5 s at 5 ms: 101 rows");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    for key in [
        "steps",
        "rejected_steps",
        "chart_transitions",
        "max_constraint_residual",
        "energy_drift",
        "wall_time_s",
    ] {
        assert!(
            summary.get(key).is_some(),
            "summary.json lacks {key}: {summary}"
        );
    }
    assert!(summary["energy_drift"].as_f64().unwrap() < 1e-9);
    // the initial velocity of scenario 1 reached the inputs
    let row1: Vec<f64> = csv
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    let ydot = [row1[8], row1[9], row1[10], row1[12], row1[13]];
    for (a, b) in ydot.iter().zip([0.3, 0.5, -0.4, 0.2, 0.1]) {
        assert!((a - b).abs() < 1e-12, "ẏ(0) = {ydot:?}");
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn four_bar_released_under_gravity_conserves_energy() {
    let model = load("four_bar.yaml");
    let forces = Forces::default();
    let q0 = compound::kinematics::assembly::assemble_initial(&model)
        .unwrap()
        .0;
    let o = SimulationOptions {
        formulation: FormulationKind::Baumgarte,
        integrator: IntegratorSpec::Dopri54 {
            rtol: 1e-11,
            atol: 1e-11,
            h_max: None,
        },
        duration: 3.0,
        record_dt: 0.01,
        alpha: 100.0,
        beta: 20.0,
        project: false,
    };
    let tr = simulate(
        &model,
        &forces,
        &q0,
        &vec![0.0; model.nq()],
        &o,
        &mut |_| {},
    )
    .unwrap();
    let drift = tr.energy_drift();
    let tmax = tr.kinetic.iter().copied().fold(0.0, f64::max);
    eprintln!(
        "four-bar: energy drift {drift:.3e} over 3 s (max T = {tmax:.3} J), {} steps",
        tr.stats.steps
    );
    assert!(
        tmax > 0.01,
        "the four-bar must actually swing (max T = {tmax})"
    );
    assert!(drift < 1e-9, "four-bar energy drift {drift:e}");
}

fn scenario_err(text: &str) -> String {
    let (spec, src): (ScenarioSpec, _) = match compound::compile::parse_yaml(text, "scn.yaml") {
        Ok(x) => x,
        Err(e) => return e.to_string(),
    };
    let base = scenario_path("");
    match compile_scenario(&spec, &src, &base) {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => e.to_string(),
    }
}

const BASE: &str =
    "model: ../models/material_loader.yaml\nduration: 1.0\nintegrator: {method: rk4, dt: 1.0e-3}\n";

/// Asserts that `e` names `what` and the location `scn.yaml:line:column`.
fn assert_located(e: &str, what: &str, line: usize, column: usize) {
    let at = format!("scn.yaml:{line}:{column}");
    assert!(
        e.contains(what) && e.contains(&at),
        "expected '{what}' at {at} in:\n{e}"
    );
}

#[test]
fn scenario_errors_are_located() {
    let e = scenario_err(&format!("{BASE}durration: 2\n"));
    assert_located(&e, "unknown field `durration`", 4, 1);
    let e = scenario_err(
        "model: ../models/nope.yaml\nduration: 1.0\nintegrator: {method: rk4, dt: 1.0e-3}\n",
    );
    assert_located(&e, "not found", 1, 8);
    let e = scenario_err(&format!(
        "{BASE}forces:\n  - {{type: viscous, coordinate: q44, c: 1}}\n"
    ));
    assert_located(&e, "unknown coordinate 'q44'", 5, 33);
    assert!(e.contains("did you mean 'q4'"), "{e}");
    let e = scenario_err(&format!("{BASE}record: {{dt: 0.0015}}\n"));
    assert_located(&e, "0.0015 is not a multiple of dt = 0.001", 3, 13);
    let e = scenario_err(&format!(
        "{BASE}forces:\n  - {{type: input, input: q1, value: \"sin(w*t)\"}}\n"
    ));
    assert_located(&e, "cannot be evaluated", 5, 37);
    assert!(e.contains("unknown parameter 'w'"), "{e}");
    let e = scenario_err(&format!(
        "{BASE}forces:\n  - {{type: input, input: q4, value: 1}}\n"
    ));
    assert_located(&e, "'q4' is not an input", 5, 26);
    let e = scenario_err(&format!(
        "{BASE}forces:\n  - {{type: kinetic_damping, c: 1, coordinate: q1}}\n"
    ));
    assert_located(&e, "field `coordinate` does not apply", 5, 12);
    let e = scenario_err("model: ../models/material_loader.yaml\nduration: 1.0\nintegrator: {method: euler, dt: 1.0e-3}\n");
    assert_located(&e, "unknown variant `euler`", 3, 14);
    let e = scenario_err(&format!("{BASE}initial: {{ydot: [1, 2]}}\n"));
    assert_located(&e, "`ydot` needs 5 numbers but has 2", 4, 17);
    let e = scenario_err(&format!(
        "{BASE}forces:\n  - {{type: task, output: x_B3, value: 1}}\n"
    ));
    assert_located(&e, "unknown output 'x_B3'", 5, 26);
    assert!(e.contains("did you mean 'x_B2'"), "{e}");
}

#[test]
fn controlled_scenarios_write_metrics() {
    for name in [
        "loader_tracking_osc.yaml",
        "loader_tracking_eos.yaml",
        "loader_selfmotion_eos.yaml",
    ] {
        let mut scn = load_scenario(scenario_path(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        scn.convergence_check = false;
        scn.options.duration = 2.0;
        let run = scn
            .run(&mut |_| {})
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let dir = std::env::temp_dir().join(format!("compound_ctl_{}_{name}", std::process::id()));
        write_outputs(&scn, &run, &dir).unwrap();
        let m: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("metrics.json")).unwrap())
                .unwrap();
        for key in [
            "kinetic_energy_mean",
            "power_mean",
            "tracking_error_rms",
            "tracking_error_max",
            "time_at_limit",
            "sample_entropy",
            "cumulative_sample_entropy",
            "peak_force",
        ] {
            assert!(m.get(key).is_some(), "{name}: metrics.json lacks {key}");
        }
        assert!(m["sample_entropy"].as_object().unwrap().contains_key("q4"));
        // The task is tracked: position error below 2 mm, angle below 5 mrad.
        let ep = m["tracking_error_max"]["position"].as_f64().unwrap();
        let ea = m["tracking_error_max"]["angle"].as_f64().unwrap();
        assert!(
            ep < 2e-3 && ea < 5e-3,
            "{name}: max tracking error {ep} m, {ea} rad"
        );
        let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
        let header = csv.lines().next().unwrap();
        for col in ["z_x_B2", "z_x_B2_d", "z_q7_d", "P_q1", "P_q4", "power"] {
            assert!(
                header.split(',').any(|c| c == col),
                "{name}: no column {col} in {header}"
            );
        }
        if name.contains("selfmotion") {
            assert!(header.contains(",v1,v1_d,v2,v2_d"), "{header}");
        }
        let _ = std::fs::remove_dir_all(dir);
    }
}

#[test]
fn proximity_limit_keeps_the_bucket_off_the_carriage() {
    // scenarios/loader_proximity.yaml swings the boom down over the carriage. With
    // the model's proximity pair (bucket–carriage, 5 cm margin) acting in the plant
    // there is no contact; without it the bucket enters the carriage.
    let mut scn = load_scenario(scenario_path("loader_proximity.yaml")).unwrap();
    scn.convergence_check = false;
    let with = scn.run(&mut |_| {}).unwrap().trajectory;
    let mut without = scn.clone();
    without
        .forces
        .elements
        .retain(|e| !matches!(e, compound::dynamics::forces::ForceElement::Proximity));
    assert_eq!(without.forces.elements.len() + 1, scn.forces.elements.len());
    let free = without.run(&mut |_| {}).unwrap().trajectory;
    let model = &scn.model;
    let (a, b) = (model.proximity[0].a, model.proximity[0].b);
    let min_distance = |tr: &compound::simulation::Trajectory| {
        tr.q.iter()
            .map(|q| {
                compound::dynamics::proximity::proximity_at(model, q, a, b)
                    .map_or(f64::INFINITY, |p| p.distance)
            })
            .fold(f64::INFINITY, f64::min)
    };
    let (d_with, d_free) = (min_distance(&with), min_distance(&free));
    eprintln!("closest bucket–carriage distance: {d_with:.4} m with the proximity limit, {d_free:.4} m without");
    assert!(
        d_with > 0.0 && d_with < model.proximity[0].margin,
        "with the limit: {d_with}"
    );
    assert!(
        d_free < -0.05,
        "without the limit the bucket must enter the carriage: {d_free}"
    );
    assert!(
        compound::dynamics::proximity::check_collisions(model, &with.t, &with.q)
            .unwrap()
            .is_none()
    );
    let c = compound::dynamics::proximity::check_collisions(model, &free.t, &free.q)
        .unwrap()
        .expect("a collision without the limit");
    assert!(c.t > 0.5 && c.t < 1.5, "first contact at t = {}", c.t);
}

#[test]
fn sinusoid_task_reference_in_a_scenario() {
    let text = format!(
        "{BASE}forces:\n  - {{type: joint_limits}}\ncontroller:\n  type: extended_osc\n  reference:\n    type: sinusoid\n    terms:\n      - [{{amplitude: 0.05, period: 2}}]\n      - [{{amplitude: 0.03, period: 2, phase: 1.5707963267948966}}]\n      - []\n"
    );
    let (spec, src): (ScenarioSpec, _) = compound::compile::parse_yaml(&text, "scn.yaml").unwrap();
    let mut scn = compile_scenario(&spec, &src, &scenario_path("")).unwrap();
    scn.convergence_check = false;
    let run = scn.run(&mut |_| {}).unwrap();
    let c = run.control.unwrap();
    // offsets default to z(q0) = (2.5, 2.0, 0); at t = 0.5 s the x reference is 2.5 + 0.05 sin(π/2)
    let i = run
        .trajectory
        .t
        .iter()
        .position(|t| (t - 0.5).abs() < 1e-9)
        .unwrap();
    assert!((c.z_d[i][0] - 2.55).abs() < 1e-12, "{:?}", c.z_d[i]);
    // The task error obeys ë + kd ė + kp e = 0 (default kp = 100, kd = 20: critically
    // damped, ω = 10 rad/s). x starts on its reference, so its error stays at round-off;
    // y starts 0.03 m off (phase π/2) and decays as e(t) = −0.03 (1 + ωt) e^(−ωt).
    let omega = 10.0;
    for (k, &t) in run.trajectory.t.iter().enumerate() {
        let (z, d) = (&c.z[k], &c.z_d[k]);
        assert!(
            (z[0] - d[0]).abs() < 1e-9,
            "x error {} at t = {t}",
            z[0] - d[0]
        );
        let e_y = -0.03 * (1.0 + omega * t) * (-omega * t).exp();
        assert!(
            (z[1] - d[1] - e_y).abs() < 1e-6,
            "y error {} at t = {t}, closed form {e_y}",
            z[1] - d[1]
        );
        assert!(
            (z[2] - d[2]).abs() < 1e-9,
            "q7 error {} at t = {t}",
            z[2] - d[2]
        );
    }
    let last = run.trajectory.t.len() - 1;
    assert!((c.z[last][1] - c.z_d[last][1]).abs() < 5e-5);
    let e = scenario_err(&format!("{BASE}controller:\n  type: extended_osc\n  reference:\n    type: sinusoid\n    times: [0, 1]\n"));
    assert_located(&e, "a sinusoid reference needs `terms`", 7, 11);
}
