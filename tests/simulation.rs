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

/// ẍ of the reduced equations Tᵀ M T ẍ = Tᵀ (S + Q^A + P − M c), formed and solved
/// densely: the former evaluation of the input-space (T = f', c = K) and
/// operational-space (T = H, c = E) right-hand sides, kept here as their oracle.
fn reduced_oracle(
    model: &Model,
    forces: &Forces,
    data: &compound::Data,
    qdot: &[f64],
    t_map: &nalgebra::DMatrix<f64>,
    c: &nalgebra::DVector<f64>,
) -> (nalgebra::DVector<f64>, nalgebra::DVector<f64>) {
    let mut dy = compound::dynamics::Dynamics::new(model);
    dy.assemble_at(model, data.q.as_slice(), qdot);
    let mut p = nalgebra::DVector::zeros(model.nq());
    forces
        .generalized(model, 0.0, data.q.as_slice(), qdot, data, &dy, &mut p)
        .unwrap();
    let g = &dy.velocity_product + &dy.qa + &p - &dy.m * c;
    let mbar = t_map.transpose() * &dy.m * t_map;
    let xdd = mbar
        .cholesky()
        .expect("TᵀMT")
        .solve(&(t_map.transpose() * g));
    let qdd = t_map * &xdd + c;
    (xdd, qdd)
}

/// The input-space and operational-space right-hand sides (solved through the
/// constrained system) equal the former reduced equations Tᵀ M T ẍ = … to 1e-10,
/// and their q̈ = T ẍ + c equals the Baumgarte q̈ (α = β = 0) to 1e-10, relative to
/// the largest entry (at least 1), on every shipped model at random consistent
/// states with limit springs and kinetic damping applied.
#[test]
fn reduced_formulations_equal_the_reduced_equations_and_the_baumgarte_dae() {
    use compound::formulation::{
        BaumgarteSystem, Formulation, InputSpaceSystem, OperationalSpaceSystem,
    };
    use compound::integrate::OdeSystem;
    use compound::kinematics::forward_kinematics::ForwardKinematics;
    use nalgebra::{DMatrix, DVector};
    let mut rng = Lcg(0x9F3);
    let (mut n_input, mut n_op) = (0, 0);
    let rel = |a: &DVector<f64>, b: &DVector<f64>| (a - b).amax() / b.amax().max(1.0);
    for (name, model) in shipped_models_loaded() {
        let (k, n) = (model.nq(), model.ny());
        let forces = limits_and_damping(&model);
        let (q0, _) = compound::analysis::check::initial_configuration(&model).unwrap();
        let mut is = InputSpaceSystem::new(&model, &forces, &q0);
        let mut bs = BaumgarteSystem::new(&model, &forces);
        (bs.alpha, bs.beta) = (0.0, 0.0);
        let (mut worst_i, mut worst_o, mut worst_b) = (0.0f64, 0.0f64, 0.0f64);
        for trial in 0..4 {
            let y0: Vec<f64> = model.inputs.iter().map(|c| q0[c.0]).collect();
            let mut x: Vec<f64> = y0.iter().map(|v| v + rng.range(-0.03, 0.03)).collect();
            x.extend(rng.vec(n, 0.5));
            let mut dx = vec![0.0; 2 * n];
            if let Err(e) = is.rhs(0.0, &x, &mut dx) {
                panic!("{name} #{trial}: input space: {e}");
            }
            let (mut q, mut qd) = (vec![0.0; k], vec![0.0; k]);
            is.configuration(&x, &mut q, &mut qd).unwrap();
            // the former input-space evaluation
            let mut fk = ForwardKinematics::new(&model, &q);
            fk.solve(&model, &x[..n]).unwrap();
            let mut fp = DMatrix::zeros(k, n);
            fk.f_prime_into(&model, &mut fp).unwrap();
            let (mut qdot, mut kt) = (DVector::zeros(k), DVector::zeros(k));
            fk.k_term_into(&model, &x[n..], &mut qdot, &mut kt).unwrap();
            let (ydd, qdd_i) = reduced_oracle(&model, &forces, &fk.data, qdot.as_slice(), &fp, &kt);
            worst_i = worst_i.max(rel(&DVector::from_column_slice(&dx[n..]), &ydd));
            // the Baumgarte DAE at the same state
            let mut qdd_b = vec![0.0; k];
            bs.acceleration(0.0, &q, qdot.as_slice(), &mut qdd_b)
                .unwrap();
            let qdd_b = DVector::from_vec(qdd_b);
            worst_b = worst_b.max(rel(&qdd_i, &qdd_b));
            assert!(ydd.amax() > 1e-3, "{name}: vacuous");
            n_input += 1;
            // the operational-space form, on a chart at this configuration
            let Ok(mut os) = OperationalSpaceSystem::new(&model, &forces, &q) else {
                continue;
            };
            let xo = os.initial_state(&q, qdot.as_slice());
            let mut dxo = vec![0.0; 2 * n];
            os.rhs(0.0, &xo, &mut dxo)
                .unwrap_or_else(|e| panic!("{name} #{trial}: operational space: {e}"));
            // the rhs forms neither H nor E (q̇ = V v̇ − U B (Λ_q V v̇ − [0; ż])): they
            // are NaN until computed, and H ẇ equals the rhs's q̇
            assert!(os.tracker.eval.h[(0, 0)].is_nan() && os.tracker.eval.e[0].is_nan());
            let qdot_rhs = os.tracker.eval.qdot.clone();
            let tr = &mut os.tracker;
            tr.eval.compute_h(&model, &tr.chart).unwrap();
            tr.eval.compute_e(&model, &xo[n..]);
            let ev = &os.tracker.eval;
            let e_qd = rel(&qdot_rhs, &ev.qdot);
            assert!(
                e_qd <= 1e-12,
                "{name} #{trial}: q̇ without H differs from H ẇ by {e_qd:e}"
            );
            let (wdd, qdd_o) =
                reduced_oracle(&model, &forces, &ev.data, ev.qdot.as_slice(), &ev.h, &ev.e);
            worst_o = worst_o.max(rel(&DVector::from_column_slice(&dxo[n..]), &wdd));
            worst_b = worst_b.max(rel(&qdd_o, &qdd_b));
            n_op += 1;
        }
        eprintln!("{name}: ÿ {worst_i:.1e}, ẅ {worst_o:.1e}, q̈ against Baumgarte {worst_b:.1e}");
        assert!(
            worst_i <= 1e-10 && worst_o <= 1e-10 && worst_b <= 1e-10,
            "{name}: ÿ differs by {worst_i:e}, ẅ by {worst_o:e}, q̈ from Baumgarte by {worst_b:e}"
        );
    }
    assert!(
        n_input >= 28 && n_op >= 20,
        "{n_input} input-space, {n_op} operational-space states"
    );
}
