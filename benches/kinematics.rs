//! Kinematics benchmarks on the material loader.
//!
//! - f64 pass: Φ(q) and s(q) (with r and body poses);
//! - Jacobian pass: Φ_q, r_q, s_q by chunked forward mode (one 8-direction pass);
//! - one second-order pass Φ''[a,a], s''[a,a] (and body accelerations);
//! - one warm-started chart evaluation (h, B, q, H, E) along a moving task;
//! - Newton iterations per step along the reference scenario 3 trajectory at dt = 1 ms.
//!
//! Before the criterion groups, the bench prints the ratio of the Jacobian pass to
//! the f64 pass measured in the same run (target ≤ 4x) and the iterations per step
//! (target ≤ 2).

use compound::control::reference::{CubicSpline, Reference};
use compound::kinematics::chart::{Chart, ChartEvaluator};
use compound::{load_model, Data};
use criterion::{criterion_group, Criterion};
use std::hint::black_box;
use std::time::Instant;

fn loader() -> compound::Model {
    load_model(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/models/material_loader.yaml"
    ))
    .expect("loader model")
}

fn q_test() -> Vec<f64> {
    vec![0.05, 2.1, 2.3, 0.03, 0.6, 1.15, 0.02]
}

fn time_per_call(mut f: impl FnMut(), n: usize) -> f64 {
    for _ in 0..n / 10 {
        f();
    }
    // Best of 5 batches: robust against other processes on the machine.
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let t = Instant::now();
        for _ in 0..n / 5 {
            f();
        }
        best = best.min(t.elapsed().as_secs_f64() * 1e9 / (n / 5) as f64);
    }
    best
}

/// Scenario 3 of the reference: the task spline through the waypoints.
fn scenario3() -> CubicSpline {
    let times = [0.0, 2.0, 4.0, 6.0, 8.0];
    let vals = vec![
        vec![2.5, 2.0, 0.0],
        vec![3.1, 1.6, 0.3],
        vec![2.9, 0.9, 0.5],
        vec![2.2, 1.3, -0.2],
        vec![2.5, 2.0, 0.0],
    ];
    CubicSpline::new(&times, &vals).expect("spline")
}

/// Track z_d(t) on charts at v = v̄, dt = 1 ms; returns (steps, u-iterations, B-iterations).
fn tracking_iterations() -> (usize, usize, usize) {
    let model = loader();
    let q0 = model.q_guess.clone();
    let mut tr = compound::kinematics::chart::ChartTracker::new(&model, &q0).expect("chart");
    let sp = scenario3();
    let (mut p, mut v, mut a) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    let steps = 8000;
    let (mut ui, mut bi) = (0, 0);
    for i in 1..=steps {
        sp.eval(i as f64 * 1e-3, &mut p, &mut v, &mut a);
        let vv = tr.eval.v.clone();
        tr.eval
            .solve(&model, &tr.chart, &p, vv.as_slice())
            .expect("tracking solve");
        ui += tr.eval.last_u_iterations;
        bi += tr.eval.last_b_iterations;
        tr.maybe_transition(&model).expect("transition");
    }
    (steps, ui, bi)
}

fn report() {
    let model = loader();
    let q = q_test();
    let a = vec![0.3, 0.5, -0.4, 0.1, 0.2, 0.1, -0.2];
    let mut d = Data::new(&model);
    let n = 200_000;
    let t_f64 = time_per_call(|| d.update_values(&model, black_box(&q)), n);
    let t_jac = time_per_call(|| d.update_kinematic_jacobians(&model, black_box(&q)), n);
    let t_jac_b = time_per_call(|| d.update_jacobians(&model, black_box(&q)), n);
    let t_2nd = time_per_call(
        || d.update_second_order(&model, black_box(&q), black_box(&a)),
        n,
    );
    let (steps, ui, bi) = tracking_iterations();
    eprintln!("== loader kinematics, measured in this run");
    eprintln!("f64 pass (Φ, r, s, poses)            {t_f64:8.1} ns");
    eprintln!(
        "Jacobian pass (Φ_q, r_q, s_q)        {t_jac:8.1} ns   ratio to f64: {:.2}x (target ≤ 4x)",
        t_jac / t_f64
    );
    eprintln!(
        "Jacobian pass + body J_v, J_ω        {t_jac_b:8.1} ns   ratio to f64: {:.2}x",
        t_jac_b / t_f64
    );
    eprintln!(
        "second-order pass (Φ'', s'', J̇q̇)    {t_2nd:8.1} ns   ratio to f64: {:.2}x",
        t_2nd / t_f64
    );
    eprintln!(
        "scenario-3 tracking at dt = 1 ms: {:.3} u-iterations/step (target ≤ 2), {:.3} Newton–Schulz iterations/step over {steps} steps",
        ui as f64 / steps as f64,
        bi as f64 / steps as f64
    );
}

fn benches(c: &mut Criterion) {
    let model = loader();
    let q = q_test();
    let a = vec![0.3, 0.5, -0.4, 0.1, 0.2, 0.1, -0.2];
    let mut d = Data::new(&model);
    let mut g = c.benchmark_group("loader_kinematics");
    g.bench_function("f64_phi_s", |b| {
        b.iter(|| d.update_values(&model, black_box(&q)))
    });
    g.bench_function("jacobians_phi_q_s_q", |b| {
        b.iter(|| d.update_kinematic_jacobians(&model, black_box(&q)))
    });
    g.bench_function("jacobians_with_bodies", |b| {
        b.iter(|| d.update_jacobians(&model, black_box(&q)))
    });
    g.bench_function("second_order_pass", |b| {
        b.iter(|| d.update_second_order(&model, black_box(&q), black_box(&a)))
    });
    // One warm-started chart evaluation along a slowly moving task (1 ms steps).
    let chart = Chart::new(&model, &model.q_guess).expect("chart");
    let mut ev = ChartEvaluator::new(&model, &chart);
    let sp = scenario3();
    let (mut p, mut vel, mut acc) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    let vbar: Vec<f64> = chart.v_bar.iter().copied().collect();
    let wdot = [0.1, -0.05, 0.02, 0.01, 0.0];
    let mut t = 0.0;
    g.bench_function("chart_eval_h_B_q_H_E", |b| {
        b.iter(|| {
            t += 1e-3;
            if t > 1.0 {
                t = 0.0;
                ev.reset(&model, &chart);
            }
            sp.eval(t, &mut p, &mut vel, &mut acc);
            ev.solve(&model, &chart, &p, &vbar).expect("solve");
            ev.compute_h(&model, &chart).unwrap();
            ev.compute_e(&model, &wdot);
        })
    });
    g.finish();
}

criterion_group!(group, benches);

fn main() {
    report();
    group();
    Criterion::default().configure_from_args().final_summary();
}
