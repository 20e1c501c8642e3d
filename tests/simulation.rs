//! Dynamics: the loader's conservative and free-fall scenarios in the three
//! formulations, energy conservation, agreement between formulations, and the
//! convergence order of the paper's integrator.

mod common;
use common::*;
use compound::dynamics::forces::{ForceElement, Forces};
use compound::formulation::{qdot_from_input_velocity, FormulationKind};
use compound::simulation::{simulate, IntegratorSpec, SimulationOptions, Trajectory};
use compound::Model;

const ALL: [FormulationKind; 3] = [
    FormulationKind::Baumgarte,
    FormulationKind::InputSpace,
    FormulationKind::OperationalSpace,
];

fn opts(
    f: FormulationKind,
    integrator: IntegratorSpec,
    duration: f64,
    record_dt: f64,
) -> SimulationOptions {
    SimulationOptions {
        formulation: f,
        integrator,
        duration,
        record_dt,
        alpha: 100.0,
        beta: 20.0,
        project: false,
    }
}

fn run(model: &Model, forces: &Forces, qd0: &[f64], o: &SimulationOptions) -> Trajectory {
    simulate(model, forces, &model.q_guess, qd0, o, &mut |_| {})
        .unwrap_or_else(|e| panic!("{:?}: {e}", o.formulation))
}

#[test]
fn loader_conservative_energy_and_equivalence() {
    // Scenario 1: gravity only, ẏ(0) = (0.3, 0.5, −0.4, 0.2, 0.1), 0.5 s.
    let model = load("material_loader.yaml");
    let forces = Forces::default();
    let qd0 =
        qdot_from_input_velocity(&model, &model.q_guess, &[0.3, 0.5, -0.4, 0.2, 0.1]).unwrap();
    let dp = IntegratorSpec::Dopri54 {
        rtol: 1e-10,
        atol: 1e-10,
        h_max: None,
    };
    let runs: Vec<Trajectory> = ALL
        .iter()
        .map(|&f| run(&model, &forces, &qd0, &opts(f, dp, 0.5, 0.01)))
        .collect();
    for (f, r) in ALL.iter().zip(&runs) {
        let drift = r.energy_drift();
        eprintln!(
            "{f:?}: energy drift {drift:.3e}, steps {}, max |Φ| {:.2e}, transitions {}",
            r.stats.steps,
            r.residual.iter().copied().fold(0.0, f64::max),
            r.chart_transitions
        );
        assert!(drift < 1e-9, "{f:?}: relative energy drift {drift:e}");
    }
    for i in 0..3 {
        for j in i + 1..3 {
            let d = runs[i].max_q_difference(&runs[j]);
            assert!(d < 1e-7, "{:?} vs {:?}: max |Δq| = {d:e}", ALL[i], ALL[j]);
        }
    }
}

fn free_fall_forces(model: &Model) -> Forces {
    Forces {
        elements: vec![
            Forces::limits_from_model(model, 100.0, 0.01),
            ForceElement::KineticDamping { c: 10.0 },
        ],
    }
}

#[test]
fn loader_free_fall_three_formulations_agree() {
    // Scenario 2: gravity, structural limits, −10 M q̇, from rest at q0, 3 s; RK4 at 1e-4.
    let model = load("material_loader.yaml");
    let forces = free_fall_forces(&model);
    let qd0 = vec![0.0; model.nq()];
    let rk = IntegratorSpec::Rk4 { dt: 1e-4 };
    let runs: Vec<Trajectory> = ALL
        .iter()
        .map(|&f| run(&model, &forces, &qd0, &opts(f, rk, 3.0, 0.01)))
        .collect();
    for i in 0..3 {
        for j in i + 1..3 {
            let d = runs[i].max_q_difference(&runs[j]);
            eprintln!("{:?} vs {:?}: {d:.3e}", ALL[i], ALL[j]);
            assert!(d < 1e-5, "{:?} vs {:?}: max |Δq| = {d:e}", ALL[i], ALL[j]);
        }
    }
    // Baumgarte keeps the constraints: |Φ| < 1e-8 throughout.
    let max_res = runs[0].residual.iter().copied().fold(0.0, f64::max);
    assert!(max_res < 1e-8, "Baumgarte max |Φ| = {max_res:e}");
    // The machine actually fell: the lift coordinate q2 moved substantially.
    let q2_end = runs[0].q.last().unwrap()[1];
    assert!((q2_end - 2.0).abs() > 0.1, "q2 = {q2_end}");
}

#[test]
fn paper_scheme_converges_at_first_order() {
    let model = load("material_loader.yaml");
    let forces = free_fall_forces(&model);
    let qd0 = vec![0.0; model.nq()];
    let reference = run(
        &model,
        &forces,
        &qd0,
        &opts(
            FormulationKind::Baumgarte,
            IntegratorSpec::Rk4 { dt: 1e-4 },
            1.0,
            0.05,
        ),
    );
    let err = |dt: f64| {
        run(
            &model,
            &forces,
            &qd0,
            &opts(
                FormulationKind::Baumgarte,
                IntegratorSpec::Paper { dt },
                1.0,
                0.05,
            ),
        )
        .max_q_difference(&reference)
    };
    let (e1, e2, e3) = (err(2e-4), err(1e-4), err(5e-5));
    let (r1, r2) = (e1 / e2, e2 / e3);
    eprintln!("paper scheme errors {e1:.3e} {e2:.3e} {e3:.3e}, ratios {r1:.3} {r2:.3}");
    assert!(
        (1.7..2.3).contains(&r1) && (1.7..2.3).contains(&r2),
        "error ratios {r1}, {r2} (first order: 2)"
    );
}

#[test]
fn baumgarte_projection_keeps_constraints_to_round_off() {
    // With projection after each step, |Φ| stays at round-off and the motion agrees
    // with the unprojected run (whose Baumgarte drift is ~1e-11 here).
    let model = load("material_loader.yaml");
    let forces = free_fall_forces(&model);
    let qd0 = vec![0.0; model.nq()];
    let mut o = opts(
        FormulationKind::Baumgarte,
        IntegratorSpec::Rk4 { dt: 1e-3 },
        1.0,
        0.01,
    );
    let plain = run(&model, &forces, &qd0, &o);
    o.project = true;
    let projected = run(&model, &forces, &qd0, &o);
    let max_res = projected.residual.iter().copied().fold(0.0, f64::max);
    assert!(max_res < 1e-13, "projected max |Φ| = {max_res:e}");
    let d = plain.max_q_difference(&projected);
    assert!(d < 1e-6, "projection changed the motion by {d:e}");
}
