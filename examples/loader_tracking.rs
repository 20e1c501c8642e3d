//! The paper's §5.2 comparison through the library API: the loader's bucket tracks
//! a spline through five waypoints under traditional and extended operational space
//! control, on the same Baumgarte plant with structural limits.
//!
//!     cargo run --release --example loader_tracking
use compound::control::reference::CubicSpline;
use compound::control::{
    Controller, ExtendedOsc, Gains, NullSpaceForm, NullSpaceTerms, TraditionalOsc,
};
use compound::dynamics::forces::Forces;
use compound::formulation::FormulationKind;
use compound::simulation::{simulate_controlled, IntegratorSpec, SimulationOptions};

fn main() -> compound::Result<()> {
    let model = compound::load_model("models/material_loader.yaml")?;
    let (q0, _) = compound::kinematics::assembly::assemble_initial(&model)?;
    // Structural limits in the plant: exponential springs K = 100 N, δ = 0.01.
    let plant = Forces {
        elements: vec![Forces::limits_from_model(&model, 100.0, 0.01)],
    };
    let times = [0.0, 2.0, 4.0, 6.0, 8.0];
    let waypoints = vec![
        vec![2.5, 2.0, 0.0],
        vec![3.1, 1.6, 0.3],
        vec![2.9, 0.9, 0.5],
        vec![2.2, 1.3, -0.2],
        vec![2.5, 2.0, 0.0],
    ];
    let reference = || {
        CubicSpline::new(&times, &waypoints)
            .map(Box::new)
            .expect("valid waypoints")
    };
    // Controller-side limit avoidance 5 cm inside the structural limits, and −10 M q̇.
    let null_space = NullSpaceTerms::avoidance_from_model(&model, 0.05, 100.0, 0.01, 10.0)
        .with_form(NullSpaceForm::Paper);
    let opts = SimulationOptions {
        formulation: FormulationKind::Baumgarte,
        integrator: IntegratorSpec::Rk4 { dt: 2e-4 },
        duration: 8.0,
        record_dt: 0.008,
        alpha: 100.0,
        beta: 20.0,
        project: false,
    };
    let controllers: Vec<Box<dyn Controller>> = vec![
        Box::new(TraditionalOsc::new(
            &model,
            reference(),
            Gains::default(),
            null_space.clone(),
        )?),
        Box::new(ExtendedOsc::new(
            &model,
            &q0,
            reference(),
            Gains::default(),
            null_space,
            None,
        )?),
    ];
    println!(
        "{:<16} {:>12} {:>12} {:>16}",
        "controller", "mean T (J)", "mean P (W)", "max |e_pos| (m)"
    );
    for ctrl in controllers {
        let name = ctrl.name();
        let (traj, rec) = simulate_controlled(
            &model,
            &plant,
            ctrl,
            false,
            &q0,
            &vec![0.0; model.nq()],
            &opts,
            &mut |_| {},
        )?;
        let n = traj.t.len() as f64;
        let mean_t = traj.kinetic.iter().sum::<f64>() / n;
        let mean_p = rec.power.iter().sum::<f64>() / n;
        let max_e = rec
            .z
            .iter()
            .zip(&rec.z_d)
            .map(|(z, d)| ((z[0] - d[0]).powi(2) + (z[1] - d[1]).powi(2)).sqrt())
            .fold(0.0, f64::max);
        println!("{name:<16} {mean_t:>12.4} {mean_p:>12.3} {max_e:>16.2e}");
    }
    Ok(())
}
