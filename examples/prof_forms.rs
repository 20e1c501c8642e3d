use compound::dynamics::forces::{ForceElement, Forces};
use compound::formulation::{
    qdot_from_input_velocity, BaumgarteSystem, InputSpaceSystem, OperationalSpaceSystem,
};
use compound::integrate::OdeSystem;
use std::hint::black_box;
use std::sync::Arc;
#[path = "../benches/generated/material_loader.rs"]
mod gen;
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let n: usize = a[2].parse().unwrap();
    let model = compound::load_model("models/material_loader.yaml").unwrap();
    let forces = Forces {
        elements: vec![
            Forces::limits_from_model(&model, 100.0, 0.01),
            ForceElement::KineticDamping { c: 10.0 },
        ],
    };
    let q0 = model.q_guess.clone();
    let qd0 = qdot_from_input_velocity(&model, &q0, &[0.3, 0.5, -0.4, 0.2, 0.1]).unwrap();
    let t = Arc::new(gen::MaterialLoader);
    let mode = a[1].as_str();
    let (mut sys, x): (Box<dyn OdeSystem<Error = compound::Error>>, Vec<f64>) = match mode {
        "b" | "c" => {
            let mut s = BaumgarteSystem::new(&model, &forces);
            if mode == "c" {
                s.use_compiled_terms(t).unwrap();
            }
            let x = s.initial_state(&q0, &qd0);
            (Box::new(s), x)
        }
        "i" | "ci" => {
            let mut s = InputSpaceSystem::new(&model, &forces, &q0);
            if mode == "ci" {
                s.use_compiled_terms(t).unwrap();
            }
            let x = s.initial_state(&q0, &qd0);
            (Box::new(s), x)
        }
        _ => {
            let mut s = OperationalSpaceSystem::new(&model, &forces, &q0).unwrap();
            if mode == "co" {
                s.use_compiled_terms(t).unwrap();
            }
            let x = s.initial_state(&q0, &qd0);
            (Box::new(s), x)
        }
    };
    let mut dx = vec![0.0; x.len()];
    sys.rhs(0.0, &x, &mut dx).unwrap();
    if n == 1 {
        println!("{dx:?}");
    }
    for _ in 0..n {
        sys.rhs(0.0, black_box(&x), &mut dx).unwrap();
    }
    black_box(&dx);
}
