//! Code generation (`compound::codegen`, `compound codegen`): the recorded graph of
//! every supported model evaluates to the generic engine's Φ, Φ_q, Φ_q q̇, Φ'', s,
//! s_q, s_q q̇, s'', M, S and Q^A (the derivative passes and the recursive
//! algorithms: an independent evaluation) to 1e-12 at random states; the
//! generated loader shipped with the benches is current and equals the graph;
//! the Baumgarte DAE with compiled terms gives the generic accelerations; terms of
//! another model, unsupported joints and bad names are refused.

mod common;
use common::*;
use compound::codegen::{self, CompiledTerms, Interpreted};
use compound::dynamics::forces::{ForceElement, Forces};
use compound::dynamics::Dynamics;
use compound::formulation::{BaumgarteSystem, InputSpaceSystem, OperationalSpaceSystem};
use compound::integrate::OdeSystem;
use compound::{Data, Model};
use std::sync::Arc;

#[path = "../benches/generated/material_loader.rs"]
mod material_loader;

/// The terms by the generic engine.
fn generic(model: &Model, q: &[f64], qd: &[f64]) -> (Data, Dynamics) {
    let mut d = Data::new(model);
    let mut dy = Dynamics::new(model);
    dy.update(model, &mut d, q, qd);
    (d, dy)
}

/// The terms by `terms`.
fn compiled(model: &Model, terms: &dyn CompiledTerms, q: &[f64], qd: &[f64]) -> (Data, Dynamics) {
    let mut d = Data::new(model);
    let mut dy = Dynamics::new(model);
    codegen::evaluate_into(model, terms, (q, qd), true, &mut d, &mut dy).unwrap();
    (d, dy)
}

/// Every field of the two evaluations, with its name.
fn fields<'a>(d: &'a Data, dy: &'a Dynamics) -> [(&'static str, &'a [f64]); 12] {
    [
        ("Φ", d.phi.as_slice()),
        ("Φ_q", d.phi_q.as_slice()),
        ("Φ_q q̇", d.phi_d.as_slice()),
        ("Φ''", d.phi_dd.as_slice()),
        ("r", d.r.as_slice()),
        ("s", d.s.as_slice()),
        ("s_q", d.s_q.as_slice()),
        ("s_q q̇", d.s_d.as_slice()),
        ("s''", d.s_dd.as_slice()),
        ("M", dy.m.as_slice()),
        ("S", dy.velocity_product.as_slice()),
        ("Q^A", dy.qa.as_slice()),
    ]
}

/// The worst relative difference over the fields (each field scaled by its own
/// largest entry, at least 1), and its field.
fn worst(a: (&Data, &Dynamics), b: (&Data, &Dynamics)) -> (f64, &'static str) {
    let mut w = (0.0, "");
    for ((name, x), (_, y)) in fields(a.0, a.1).into_iter().zip(fields(b.0, b.1)) {
        let e = rel_max_diff(x, y);
        assert!(e.is_finite(), "{name}: not finite");
        if e > w.0 {
            w = (e, name);
        }
    }
    w
}

fn random_state(model: &Model, rng: &mut Lcg) -> (Vec<f64>, Vec<f64>) {
    let q = model
        .q_guess
        .iter()
        .map(|v| v + rng.range(-0.3, 0.3))
        .collect();
    let qd = (0..model.nq()).map(|_| rng.range(-1.0, 1.0)).collect();
    (q, qd)
}

fn models() -> Vec<(String, Model)> {
    let mut v = shipped_models_loaded();
    for n in ["fourbar.urdf", "chain8_closed.urdf", "chain16_open.urdf"] {
        v.push((n.into(), bench_model(n)));
    }
    v
}

#[test]
fn recorded_terms_equal_the_generic_evaluation_on_every_supported_model() {
    let mut rng = Lcg(0xC0DE);
    let mut checked = 0;
    for (name, model) in models() {
        let spherical = model
            .joints
            .iter()
            .any(|j| j.kind == compound::model::JointKind::Spherical);
        let terms = match Interpreted::new(&model) {
            Ok(t) => t,
            Err(e) => {
                assert!(spherical, "{name}: {e}");
                assert!(e.to_string().contains("spherical"), "{name}: {e}");
                continue;
            }
        };
        assert!(!spherical, "{name}: a spherical joint was recorded");
        for trial in 0..4 {
            let (q, qd) = random_state(&model, &mut rng);
            let (gd, gdy) = generic(&model, &q, &qd);
            let (cd, cdy) = compiled(&model, &terms, &q, &qd);
            let (e, field) = worst((&cd, &cdy), (&gd, &gdy));
            assert!(e <= 1e-12, "{name} #{trial}: {field} differs by {e:e}");
        }
        checked += 1;
    }
    assert!(checked >= 8, "only {checked} models recorded");
}

/// A sign error in a recorded term is caught: Q^A with gravity reversed differs.
#[test]
fn the_comparison_sees_a_reversed_gravity() {
    let model = load("material_loader.yaml");
    let mut flipped = model.clone();
    flipped.gravity = flipped.gravity.map(|g| -g);
    let terms = Interpreted::new(&flipped).unwrap();
    let (q, qd) = random_state(&model, &mut Lcg(7));
    let (e, field) = worst(
        compiled(&model, &terms, &q, &qd).pair(),
        generic(&model, &q, &qd).pair(),
    );
    assert!(e > 0.1 && field == "Q^A", "{field}: {e}");
}

trait Pair {
    fn pair(&self) -> (&Data, &Dynamics);
}

impl Pair for (Data, Dynamics) {
    fn pair(&self) -> (&Data, &Dynamics) {
        (&self.0, &self.1)
    }
}

#[test]
fn the_shipped_generated_loader_is_current_and_equals_the_graph() {
    let model = load("material_loader.yaml");
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/benches/generated/material_loader.rs"
    );
    let shipped = std::fs::read_to_string(path).unwrap();
    let generated = codegen::generate(&model, "MaterialLoader").unwrap();
    let fresh = generated.source;
    assert!(
        shipped == fresh,
        "{path} is stale: regenerate it with `compound codegen models/material_loader.yaml --out benches/generated/material_loader.rs`"
    );
    let gen = material_loader::MaterialLoader;
    assert_eq!(gen.fingerprint(), codegen::fingerprint(&model).unwrap());
    assert_eq!(gen.fingerprint(), generated.fingerprint);
    let graph = Interpreted::new(&model).unwrap();
    let mut rng = Lcg(0x10AD);
    for trial in 0..8 {
        let (q, qd) = random_state(&model, &mut rng);
        let (a, b) = (
            compiled(&model, &gen, &q, &qd),
            compiled(&model, &graph, &q, &qd),
        );
        let (e, field) = worst(a.pair(), b.pair());
        // the same operations in the same order; sin_cos against sin and cos
        assert!(e <= 1e-15, "#{trial}: {field} differs by {e:e}");
    }
}

#[test]
fn baumgarte_with_compiled_terms_gives_the_generic_accelerations() {
    let model = load("material_loader.yaml");
    let forces = limits_and_damping(&model);
    let mut fast = BaumgarteSystem::new(&model, &forces);
    fast.use_compiled_terms(Arc::new(material_loader::MaterialLoader))
        .unwrap();
    let mut generic = BaumgarteSystem::new(&model, &forces);
    let mut rng = Lcg(0xBA0);
    let k = model.nq();
    for trial in 0..8 {
        let (q, qd) = random_state(&model, &mut rng);
        let (mut a, mut b) = (vec![0.0; k], vec![0.0; k]);
        fast.acceleration(0.0, &q, &qd, &mut a).unwrap();
        generic.acceleration(0.0, &q, &qd, &mut b).unwrap();
        assert!(fast.used_compiled_terms() && !generic.used_compiled_terms());
        // what the generated code does not give is NaN, not stale
        assert!(fast.data.com[2][0].is_nan() && fast.data.jv[(6, 3)].is_nan());
        let e = rel_max_diff(&a, &b);
        assert!(e <= 1e-10, "#{trial}: q̈ differs by {e:e}\n{a:?}\n{b:?}");
        let e = rel_max_diff(fast.lambda.as_slice(), generic.lambda.as_slice());
        assert!(e <= 1e-10, "#{trial}: λ differs by {e:e}");
    }
}

#[test]
fn terms_of_another_model_unsupported_joints_and_bad_names_are_refused() {
    let four_bar = bench_model("fourbar.urdf");
    let forces = Forces::default();
    let gen = Arc::new(material_loader::MaterialLoader);
    let mut sys = BaumgarteSystem::new(&four_bar, &forces);
    let e = sys.use_compiled_terms(gen.clone()).unwrap_err().to_string();
    assert!(e.contains("not generated from model"), "{e}");
    // the same dimensions, another mass: another fingerprint
    let loader = load("material_loader.yaml");
    let mut heavier = loader.clone();
    heavier.bodies[3].mass *= 2.0;
    assert_ne!(
        codegen::fingerprint(&heavier).unwrap(),
        codegen::fingerprint(&loader).unwrap()
    );
    let mut sys = BaumgarteSystem::new(&heavier, &forces);
    assert!(sys.use_compiled_terms(gen.clone()).is_err());
    let mut d = Data::new(&heavier);
    assert!(d.use_compiled_terms(&heavier, gen.clone()).is_err());
    // proximity forces read the body Jacobians, which the generated code does not give
    let proximity = Forces {
        elements: vec![ForceElement::Proximity],
    };
    let mut sys = BaumgarteSystem::new(&loader, &proximity);
    let e = sys.use_compiled_terms(gen.clone()).unwrap_err().to_string();
    assert!(e.contains("proximity"), "{e}");
    let mut is = InputSpaceSystem::new(&loader, &proximity, &loader.q_guess);
    assert!(is.use_compiled_terms(gen.clone()).is_err());
    let e = codegen::generate(&loader, "9lives")
        .unwrap_err()
        .to_string();
    assert!(e.contains("not a Rust type name"), "{e}");
    // a model name cannot break out of the header comments
    let mut odd = loader.clone();
    odd.name = "two\nlines */ fn x() {}".into();
    let text = codegen::generate(&odd, "Odd").unwrap().source;
    assert!(
        text.lines()
            .take(5)
            .all(|l| l.is_empty() || l.starts_with("//")),
        "{text:.400}"
    );
}

/// The input-space and operational-space right-hand sides with compiled terms
/// equal the generic ones to 1e-10 (relative to the largest entry) at random
/// consistent states, through chart transitions (the terms stay with the
/// tracker's new evaluator).
#[test]
fn reduced_formulations_with_compiled_terms_give_the_generic_right_hand_sides() {
    let model = load("material_loader.yaml");
    let forces = limits_and_damping(&model);
    let gen = Arc::new(material_loader::MaterialLoader);
    let q0 = model.q_guess.clone();
    let mut is_fast = InputSpaceSystem::new(&model, &forces, &q0);
    is_fast.use_compiled_terms(gen.clone()).unwrap();
    let mut is_generic = InputSpaceSystem::new(&model, &forces, &q0);
    let mut os_fast = OperationalSpaceSystem::new(&model, &forces, &q0).unwrap();
    os_fast.use_compiled_terms(gen.clone()).unwrap();
    let mut os_generic = OperationalSpaceSystem::new(&model, &forces, &q0).unwrap();
    let mut rng = Lcg(0x15);
    let n = model.ny();
    for trial in 0..6 {
        let yd: Vec<f64> = (0..n).map(|_| rng.range(-0.5, 0.5)).collect();
        let qd = compound::formulation::qdot_from_input_velocity(&model, &q0, &yd).unwrap();
        let x = is_generic.initial_state(&q0, &qd);
        let (mut a, mut b) = (vec![0.0; 2 * n], vec![0.0; 2 * n]);
        is_fast.rhs(0.0, &x, &mut a).unwrap();
        is_generic.rhs(0.0, &x, &mut b).unwrap();
        let e = rel_max_diff(&a, &b);
        assert!(e <= 1e-10, "input space #{trial}: {e:e}\n{a:?}\n{b:?}");
        let x = os_generic.initial_state(&q0, &qd);
        os_fast.rhs(0.0, &x, &mut a).unwrap();
        os_generic.rhs(0.0, &x, &mut b).unwrap();
        let e = rel_max_diff(&a, &b);
        assert!(
            e <= 1e-10,
            "operational space #{trial}: {e:e}\n{a:?}\n{b:?}"
        );
        // a new chart at a nearby configuration: the compiled terms go with it
        let mut q1 = q0.clone();
        q1[0] += 0.01 * (trial as f64 + 1.0);
        for sys in [&mut os_fast, &mut os_generic] {
            sys.tracker
                .transition_at(
                    &model,
                    &q1,
                    compound::kinematics::chart::TransitionReason::Distance,
                )
                .unwrap();
        }
        assert!(os_fast.tracker.eval.data.compiled_terms().is_some());
        let x = os_generic.initial_state(&q1, &qd);
        os_fast.rhs(0.0, &x, &mut a).unwrap();
        os_generic.rhs(0.0, &x, &mut b).unwrap();
        let e = rel_max_diff(&a, &b);
        assert!(
            e <= 1e-10,
            "operational space after a transition #{trial}: {e:e}"
        );
    }
}

/// After a compiled pass, what the generated code does not give is NaN, never a
/// stale value; a generic pass with body Jacobians afterwards gives them equal to
/// a fresh `Data`'s (its structural zeros restored).
#[test]
fn data_with_compiled_terms_marks_what_it_does_not_evaluate() {
    let model = load("material_loader.yaml");
    let mut d = Data::new(&model);
    d.use_compiled_terms(&model, Arc::new(material_loader::MaterialLoader))
        .unwrap();
    let (q, qd) = random_state(&model, &mut Lcg(3));
    d.update_jacobians(&model, &q);
    d.update_kinematic_jacobians(&model, &q);
    d.update_second_order(&model, &q, &qd);
    assert!(d.com[1][0].is_nan() && d.jv[(3, 0)].is_nan() && d.rot[2][0][0].is_nan());
    assert!(d.jv_dot_a[2][0].is_nan());
    let mut fresh = Data::new(&model);
    fresh.update_jacobians(&model, &q);
    d.update_jacobians(&model, &q);
    assert_eq!(d.jv, fresh.jv);
    assert_eq!(d.jw, fresh.jw);
    assert_eq!(d.com, fresh.com);
    assert!(rel_max_diff(d.phi_q.as_slice(), fresh.phi_q.as_slice()) == 0.0);
}

/// The buffers of one evaluation of generated terms (the fields of
/// [`codegen::TermsOut`], NaN until written).
struct Buffers(Vec<Vec<f64>>);

impl Buffers {
    fn new(model: &Model) -> Buffers {
        let (k, nc, m) = (model.nq(), model.nc(), model.nz());
        let lens = [nc, nc * k, nc, nc, m, m * k, m, m, k * k, k, k];
        Buffers(lens.iter().map(|&n| vec![f64::NAN; n]).collect())
    }

    fn out(&mut self) -> codegen::TermsOut<'_> {
        let [phi, phi_q, phi_d, phi_dd, s, s_q, s_d, s_dd, m, velocity_product, qa] =
            &mut self.0[..]
        else {
            unreachable!("eleven fields")
        };
        codegen::TermsOut {
            phi,
            phi_q,
            phi_d,
            phi_dd,
            s,
            s_q,
            s_d,
            s_dd,
            m,
            velocity_product,
            qa,
        }
    }
}

/// The generated loader's velocity pass after its position pass (which keeps the
/// sines and cosines of Φ) gives every field bit for bit as the full evaluation,
/// at random states; `Data` takes that path only after a position pass at the
/// same q: its second-order pass at another q, or after the outputs setting
/// changed, equals a fresh evaluation there.
#[test]
fn the_velocity_pass_after_the_position_pass_equals_the_full_evaluation() {
    let model = load("material_loader.yaml");
    let gen = material_loader::MaterialLoader;
    assert_eq!(gen.kept_len(), 4, "sin and cos of q4 and q7");
    let mut rng = Lcg(0x5E1);
    for trial in 0..8 {
        let (q, qd) = random_state(&model, &mut rng);
        let mut full = Buffers::new(&model);
        gen.evaluate(&q, &qd, true, &mut full.out());
        let mut split = Buffers::new(&model);
        let mut kept = vec![f64::NAN; gen.kept_len()];
        gen.evaluate_position_keeping(&q, true, &mut split.out(), &mut kept);
        gen.evaluate_velocity(&q, &qd, true, &mut split.out(), &kept);
        for (f, (a, b)) in full.0.iter().zip(&split.0).enumerate() {
            let (a, b): (Vec<u64>, Vec<u64>) = (
                a.iter().map(|x| x.to_bits()).collect(),
                b.iter().map(|x| x.to_bits()).collect(),
            );
            assert_eq!(a, b, "#{trial}: field {f}");
        }
    }
    // through Data: after the position pass at q1, the second-order pass at q1
    // (the kept path), at q2 (not), and at q1 after the outputs setting changed
    let terms: Arc<dyn CompiledTerms> = Arc::new(gen);
    let (q1, qd) = random_state(&model, &mut rng);
    let (q2, _) = random_state(&model, &mut rng);
    let fresh = |q: &[f64], outputs: bool| {
        let mut d = Data::new(&model);
        d.set_output_rows(outputs);
        d.use_compiled_terms(&model, terms.clone()).unwrap();
        d.update_second_order(&model, q, &qd);
        d
    };
    let same = |a: &Data, b: &Data, what: &str| {
        for (x, y, name) in [
            (&a.phi, &b.phi, "Φ"),
            (&a.phi_dd, &b.phi_dd, "Φ''"),
            (&a.s, &b.s, "s"),
            (&a.s_dd, &b.s_dd, "s''"),
        ] {
            assert_eq!(x, y, "{what}: {name}");
        }
        assert_eq!(a.phi_q, b.phi_q, "{what}: Φ_q");
        assert_eq!(a.s_q, b.s_q, "{what}: s_q");
    };
    let mut d = Data::new(&model);
    d.use_compiled_terms(&model, terms.clone()).unwrap();
    d.update_values(&model, &q1);
    d.update_second_order(&model, &q1, &qd);
    same(&d, &fresh(&q1, true), "at the q of the position pass");
    d.update_values(&model, &q1);
    d.update_second_order(&model, &q2, &qd);
    same(&d, &fresh(&q2, true), "at another q");
    d.set_output_rows(false);
    d.update_values(&model, &q1);
    d.set_output_rows(true);
    d.update_second_order(&model, &q1, &qd);
    same(&d, &fresh(&q1, true), "after the outputs setting changed");
}
