//! Controllers on the plant: applied to the Baumgarte plant, traditional and
//! extended operational space control give z̈ = P* to 1e-9 (and v̈ = P*_v for the
//! extended one); the task error obeys the critically damped 100/20 law.

mod common;
use common::*;
use compound::control::reference::{Reference, Sinusoid, SinusoidComponent};
use compound::control::{
    Controller, ExtendedOsc, Gains, NullSpaceForm, NullSpaceTerms, SelfMotionReference,
    TraditionalOsc,
};
use compound::dynamics::forces::Forces;
use compound::formulation::BaumgarteSystem;
use compound::integrate::{integrate_with, DormandPrince54, Dp54Options};
use compound::kinematics::forward_kinematics::ForwardKinematics;
use compound::{Data, Model};

fn constant(v: &[f64]) -> Box<dyn Reference> {
    Box::new(Sinusoid::new(v.iter().map(|&x| SinusoidComponent::constant(x)).collect()).unwrap())
}

fn wavy(v: &[f64]) -> Box<dyn Reference> {
    Box::new(
        Sinusoid::new(
            v.iter()
                .enumerate()
                .map(|(i, &x)| {
                    SinusoidComponent::single(
                        x,
                        0.05 + 0.01 * i as f64,
                        3.0 + i as f64,
                        0.3 * i as f64,
                    )
                })
                .collect(),
        )
        .unwrap(),
    )
}

/// A random assembled state near q0: q = f(y), q̇ = f'(y) ẏ.
fn random_state(model: &Model, rng: &mut Lcg) -> (Vec<f64>, Vec<f64>) {
    let q0 = compound::kinematics::assembly::assemble_initial(model)
        .unwrap()
        .0;
    let mut fk = ForwardKinematics::new(model, &q0);
    let y: Vec<f64> = model
        .inputs
        .iter()
        .map(|c| q0[c.0] + rng.range(-0.1, 0.1))
        .collect();
    fk.solve(model, &y).unwrap();
    let q: Vec<f64> = fk.q.iter().copied().collect();
    let yd = rng.vec(model.ny(), 0.5);
    let qd = compound::formulation::qdot_from_input_velocity(model, &q, &yd).unwrap();
    (q, qd)
}

/// (z̈, P*, q̈, control force, v₀) of one closed-loop evaluation.
type ClosedLoop = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);
/// (t, z, z_d, v₀, v_d) of one recorded sample.
type Sample = (f64, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);

/// Apply the controller in the plant (no other forces, α = β = 0) and return
/// (z̈, w-space acceleration on a chart V: Vᵀq̈, q̈, control force).
fn closed_loop(
    model: &Model,
    ctrl: Box<dyn Controller + '_>,
    t: f64,
    q: &[f64],
    qd: &[f64],
) -> ClosedLoop {
    let forces = Forces::default();
    let mut plant = BaumgarteSystem::new(model, &forces);
    plant.alpha = 0.0;
    plant.beta = 0.0;
    plant.controller = Some(ctrl);
    let mut qdd = vec![0.0; model.nq()];
    plant.acceleration(t, q, qd, &mut qdd).unwrap();
    let mut d = Data::new(model);
    d.update_jacobians(model, q);
    d.update_second_order(model, q, qd);
    let zdd: Vec<f64> = (0..model.nz())
        .map(|i| (0..model.nq()).map(|j| d.s_q[(i, j)] * qdd[j]).sum::<f64>() + d.s_dd[i])
        .collect();
    let st = plant.controller.as_ref().unwrap().state().clone();
    (
        zdd,
        st.p_star.clone(),
        qdd,
        plant.control.iter().copied().collect(),
        st.v0,
    )
}

#[test]
fn traditional_osc_gives_commanded_task_acceleration() {
    let model = load("material_loader.yaml");
    let mut rng = Lcg(5);
    for _ in 0..20 {
        let (q, qd) = random_state(&model, &mut rng);
        let z0 = [2.6, 1.9, 0.05];
        let ns = NullSpaceTerms {
            limits: vec![],
            kinetic_damping: 10.0,
            form: NullSpaceForm::Paper,
        };
        let ctrl = TraditionalOsc::new(&model, wavy(&z0), Gains::default(), ns).unwrap();
        let (zdd, pstar, _, p, _) = closed_loop(&model, Box::new(ctrl), 0.7, &q, &qd);
        for i in 0..3 {
            assert!(
                (zdd[i] - pstar[i]).abs() < 1e-9 * pstar[i].abs().max(1.0),
                "z̈[{i}] = {} vs P* = {}",
                zdd[i],
                pstar[i]
            );
        }
        // passivity: no force on the passive coordinates q4, q7
        assert_eq!(p[3], 0.0);
        assert_eq!(p[6], 0.0);
        assert!(
            p.iter().any(|x| x.abs() > 1.0),
            "the controller must act: {p:?}"
        );
    }
}

#[test]
fn extended_osc_gives_commanded_task_and_self_motion_acceleration() {
    let model = load("material_loader.yaml");
    let q0 = compound::kinematics::assembly::assemble_initial(&model)
        .unwrap()
        .0;
    let mut rng = Lcg(9);
    for (tracked, form) in [
        (false, NullSpaceForm::Paper),
        (true, NullSpaceForm::Paper),
        (false, NullSpaceForm::Consistent),
        (true, NullSpaceForm::Consistent),
    ] {
        for _ in 0..20 {
            let (q, qd) = random_state(&model, &mut rng);
            let ns = NullSpaceTerms::avoidance_from_model(&model, 0.05, 100.0, 0.05, 10.0)
                .with_form(form);
            let chart = compound::kinematics::chart::Chart::new(&model, &q0).unwrap();
            let vbar: Vec<f64> = chart.v_bar.iter().copied().collect();
            let sm = tracked.then(|| SelfMotionReference {
                reference: wavy(&vbar),
                gains: Gains::default(),
            });
            let ctrl = ExtendedOsc::new(
                &model,
                &q0,
                wavy(&[2.6, 1.9, 0.05]),
                Gains::default(),
                ns,
                sm,
            )
            .unwrap();
            let (zdd, pstar, qdd, p, _) = closed_loop(&model, Box::new(ctrl), 1.3, &q, &qd);
            for i in 0..3 {
                assert!(
                    (zdd[i] - pstar[i]).abs() < 1e-9 * pstar[i].abs().max(1.0),
                    "tracked={tracked}: z̈[{i}] = {} vs P* = {}",
                    zdd[i],
                    pstar[i]
                );
            }
            // v̈ = Vᵀq̈ on the controller's (first) chart equals P*_v
            for c in 0..2 {
                let vdd: f64 = (0..7).map(|j| chart.v_mat[(j, c)] * qdd[j]).sum();
                assert!(
                    (vdd - pstar[3 + c]).abs() < 1e-9 * pstar[3 + c].abs().max(1.0),
                    "tracked={tracked}: v̈[{c}] = {vdd} vs P*_v = {}",
                    pstar[3 + c]
                );
            }
            assert_eq!(p[3], 0.0);
            assert_eq!(p[6], 0.0);
        }
    }
}

/// Simulate the closed loop (plant: Baumgarte, no other forces) for `t_end` and
/// return (t, controller state) samples.
fn simulate_loop(
    model: &Model,
    ctrl: Box<dyn Controller + '_>,
    q0: &[f64],
    qd0: &[f64],
    t_end: f64,
) -> Vec<Sample> {
    let forces = Forces::default();
    let mut plant = BaumgarteSystem::new(model, &forces);
    plant.controller = Some(ctrl);
    let x0 = plant.initial_state(q0, qd0);
    let mut dp =
        DormandPrince54::new(x0.len(), Dp54Options::with_tolerances(1e-11, 1e-11)).unwrap();
    let mut out = Vec::new();
    let k = model.nq();
    let mut qdd = vec![0.0; k];
    integrate_with(
        &mut plant,
        &mut dp,
        0.0,
        &x0,
        t_end,
        0.05,
        |p: &mut BaumgarteSystem, t, x| {
            p.acceleration(t, &x[..k], &x[k..], &mut qdd)?;
            let st = p.controller.as_ref().unwrap().state();
            out.push((
                t,
                st.z.clone(),
                st.z_d.clone(),
                st.v0.clone(),
                st.v_d.clone(),
            ));
            Ok(())
        },
    )
    .unwrap();
    out
}

#[test]
fn task_error_is_critically_damped() {
    // Start at rest at q0 with a constant target offset e0 from z(q0): the error
    // obeys ë + 20ė + 100e = 0, e(t) = e0 (1 + 10t) e^{−10t}.
    let model = load("material_loader.yaml");
    let q0 = compound::kinematics::assembly::assemble_initial(&model)
        .unwrap()
        .0;
    let z0 = [2.5, 2.0, 0.0];
    let e0 = [-0.03, 0.02, 0.01];
    let zd: Vec<f64> = z0.iter().zip(&e0).map(|(a, b)| a - b).collect();
    for which in ["traditional", "extended"] {
        let ns = NullSpaceTerms {
            limits: vec![],
            kinetic_damping: 10.0,
            form: NullSpaceForm::Paper,
        };
        let ctrl: Box<dyn Controller> = if which == "traditional" {
            Box::new(TraditionalOsc::new(&model, constant(&zd), Gains::default(), ns).unwrap())
        } else {
            Box::new(
                ExtendedOsc::new(&model, &q0, constant(&zd), Gains::default(), ns, None).unwrap(),
            )
        };
        let samples = simulate_loop(&model, ctrl, &q0, &[0.0; 7], 1.0);
        for (t, z, zd, _, _) in &samples {
            for i in 0..3 {
                let e = z[i] - zd[i];
                let exact = e0[i] * (1.0 + 10.0 * t) * (-10.0 * t).exp();
                assert!(
                    (e - exact).abs() < 1e-6 * e0[i].abs(),
                    "{which} t = {t}: e[{i}] = {e:e} vs {exact:e}"
                );
            }
        }
    }
}

#[test]
fn self_motion_error_is_critically_damped() {
    let model = load("material_loader.yaml");
    let q0 = compound::kinematics::assembly::assemble_initial(&model)
        .unwrap()
        .0;
    let chart = compound::kinematics::chart::Chart::new(&model, &q0).unwrap();
    let ev0 = [0.02, -0.015];
    let vd: Vec<f64> = chart.v_bar.iter().zip(&ev0).map(|(a, b)| a - b).collect();
    let ns = NullSpaceTerms {
        limits: vec![],
        kinetic_damping: 0.0,
        form: NullSpaceForm::Paper,
    };
    let sm = SelfMotionReference {
        reference: constant(&vd),
        gains: Gains::default(),
    };
    let ctrl = ExtendedOsc::new(
        &model,
        &q0,
        constant(&[2.5, 2.0, 0.0]),
        Gains::default(),
        ns,
        Some(sm),
    )
    .unwrap();
    let samples = simulate_loop(&model, Box::new(ctrl), &q0, &[0.0; 7], 1.0);
    for (t, _, _, v0, vdd) in &samples {
        for c in 0..2 {
            let e = v0[c] - vdd[c];
            let exact = ev0[c] * (1.0 + 10.0 * t) * (-10.0 * t).exp();
            assert!(
                (e - exact).abs() < 1e-6 * ev0[c].abs(),
                "t = {t}: e_v[{c}] = {e:e} vs {exact:e}"
            );
        }
    }
}
