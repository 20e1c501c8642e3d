//! Real machines: controller defaults independent of the machine's mass scale.

mod common;
use compound::control::NullSpaceForm;
use compound::dynamics::forces::ForceElement;
use compound::simulation::scenario::{load_scenario, Scenario};
use std::path::PathBuf;

fn scenario(name: &str) -> Scenario {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(name);
    load_scenario(&p).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Every mass and inertia, and the plant's structural limit springs, × `factor`:
/// the same machine built `factor` times heavier.
fn scaled(mut scn: Scenario, factor: f64) -> Scenario {
    for b in &mut scn.model.bodies {
        b.mass *= factor;
        for row in &mut b.inertia {
            for x in row {
                *x *= factor;
            }
        }
    }
    for e in &mut scn.forces.elements {
        if let ForceElement::Limits(springs) = e {
            for s in springs {
                s.k *= factor;
            }
        }
    }
    scn
}

/// (max |v₀ − v_d|, max |z − z_d|) of a controlled run.
fn tracking_errors(scn: &Scenario) -> compound::Result<(f64, f64)> {
    let run = scn.run(&mut |_| {})?;
    let c = run.control.unwrap();
    let max_diff = |a: &[Vec<f64>], b: &[Vec<f64>]| {
        a.iter()
            .zip(b)
            .flat_map(|(x, y)| x.iter().zip(y).map(|(p, q)| (p - q).abs()))
            .fold(0.0, f64::max)
    };
    Ok((max_diff(&c.v0, &c.v_d), max_diff(&c.z, &c.z_d)))
}

fn with_form(mut scn: Scenario, form: NullSpaceForm) -> Scenario {
    scn.convergence_check = false;
    scn.options.duration = 4.0;
    scn.controller.as_mut().unwrap().null_space.form = form;
    scn
}

#[test]
fn default_controller_tracks_self_motion_alike_at_40_kg_and_40_t() {
    // The loader (44 kg) and the same loader with every mass × 1000 (44 t) under
    // extended control with self-motion tracking (§5.4, v_d amplitudes 0.15 and
    // 0.10) and the default kinetic damping c = 10 with limit avoidance.
    let base = scenario("loader_selfmotion_eos.yaml");
    let light = with_form(base.clone(), NullSpaceForm::Consistent);
    let heavy = scaled(light.clone(), 1000.0);
    let (ev_l, ez_l) = tracking_errors(&light).unwrap();
    let (ev_h, ez_h) = tracking_errors(&heavy).unwrap();
    eprintln!("default form: 44 kg |v − v_d| = {ev_l:.3e}, |z − z_d| = {ez_l:.3e}; 44 t: {ev_h:.3e}, {ez_h:.3e}");
    // Tracking to 1 % of the self-motion amplitude, at both masses ...
    assert!(ev_l < 1.5e-3 && ev_h < 1.5e-3, "v tracking {ev_l:e} / {ev_h:e}");
    assert!(ez_l < 1e-3 && ez_h < 1e-3, "z tracking {ez_l:e} / {ez_h:e}");
    // ... and the same relative accuracy: the closed loop is mass-scale invariant.
    assert!(
        (ev_h - ev_l).abs() <= 1e-3 * ev_l + 1e-9,
        "self-motion error differs with mass: {ev_l:e} vs {ev_h:e}"
    );
    assert!(
        (ez_h - ez_l).abs() <= 1e-3 * ez_l + 1e-9,
        "task error differs with mass: {ez_l:e} vs {ez_h:e}"
    );
    // The paper's form as printed does depend on the mass (the test can fail).
    let paper_h = scaled(with_form(base, NullSpaceForm::Paper), 1000.0);
    // At 44 t its −c Vᵀ M q̇ is a 10⁴-fold too strong acceleration command: the
    // run diverges (or at least tracks far worse).
    match tracking_errors(&paper_h) {
        Ok((ev_p, _)) => assert!(ev_p > 10.0 * ev_h, "paper form at 44 t: {ev_p:e}"),
        Err(e) => eprintln!("paper form at 44 t fails as expected: {e}"),
    }
}
