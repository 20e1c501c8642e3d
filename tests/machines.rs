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
    assert!(
        ev_l < 1.5e-3 && ev_h < 1.5e-3,
        "v tracking {ev_l:e} / {ev_h:e}"
    );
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

// ---- The shipped machines: excavator, excavator_tip, forestry_crane ----

use common::load;
use compound::formulation::FormulationKind;
use compound::Data;

/// (file, k, n, m) of the shipped real machines.
const MACHINES: [(&str, usize, usize, usize); 3] = [
    ("excavator.yaml", 8, 4, 4),
    ("excavator_tip.yaml", 8, 4, 3),
    ("forestry_crane.yaml", 7, 4, 3),
];

#[test]
fn machines_assemble_at_q0_with_regular_inputs_and_outputs() {
    for (file, k, n, m) in MACHINES {
        let model = load(file);
        assert_eq!((model.nq(), model.ny(), model.nz()), (k, n, m), "{file}");
        let (q0, _) = compound::kinematics::assembly::assemble_initial(&model).unwrap();
        let mut d = Data::new(&model);
        d.update_jacobians(&model, &q0);
        assert!(d.phi.norm() < 1e-12, "{file}: |Φ(q0)| = {:e}", d.phi.norm());
        // q0 is the file's q0 (every loop closes there: nothing moved).
        for (i, &g) in model.q_guess.iter().enumerate() {
            assert!(
                (q0[i] - g).abs() < 1e-9,
                "{file}: q0[{i}] moved {g} → {}",
                q0[i]
            );
        }
        // Ω_q = [Φ_q; r_q] and Λ_q = [Φ_q; s_q] have full rank at q0.
        let mut omega = nalgebra::DMatrix::zeros(k, k);
        d.omega_q_into(&mut omega);
        let s_min = omega.singular_values().min();
        assert!(s_min > 0.05, "{file}: min σ(Ω_q) = {s_min}");
        let mut lam = nalgebra::DMatrix::zeros(k - n + m, k);
        d.lambda_q_into(&mut lam);
        let s_min = lam.singular_values().min();
        assert!(s_min > 0.05, "{file}: min σ(Λ_q) = {s_min}");
        // Every cylinder starts inside its stroke.
        for c in &model.coordinates {
            if let Some((lo, hi)) = c.limits {
                let v = q0[model.coord(&c.name).unwrap().0];
                assert!(
                    lo < v && v < hi,
                    "{file}: {} = {v} outside [{lo}, {hi}]",
                    c.name
                );
            }
        }
    }
}

#[test]
fn excavator_tip_is_the_excavator_without_the_bucket_angle_output() {
    let strip = |t: &str| -> Vec<String> {
        t.lines()
            .skip_while(|l| l.starts_with('#'))
            .filter(|l| !l.starts_with("name:") && !l.contains("name: bucket_angle, coordinate"))
            .map(String::from)
            .collect()
    };
    let a = strip(&common::text("excavator.yaml"));
    let b = strip(&common::text("excavator_tip.yaml"));
    assert!(a.len() > 50);
    assert_eq!(a, b);
}

#[test]
fn machine_jacobians_match_central_differences() {
    let mut rng = common::Lcg(17);
    for (file, k, _, _) in MACHINES {
        let model = load(file);
        let (q0, _) = compound::kinematics::assembly::assemble_initial(&model).unwrap();
        let mut points = vec![q0.clone()];
        points.push(q0.iter().map(|x| x + rng.range(-0.05, 0.05)).collect());
        let mut d = Data::new(&model);
        let (mut dp, mut dm) = (Data::new(&model), Data::new(&model));
        let h = 1e-6;
        for q in &points {
            d.update_jacobians(&model, q);
            for j in 0..k {
                let (mut qp, mut qm) = (q.clone(), q.clone());
                qp[j] += h;
                qm[j] -= h;
                dp.update_jacobians(&model, &qp);
                dm.update_jacobians(&model, &qm);
                for r in 0..model.nc() {
                    let fd = (dp.phi[r] - dm.phi[r]) / (2.0 * h);
                    let an = d.phi_q[(r, j)];
                    assert!(
                        (fd - an).abs() < 1e-7 * (1.0 + an.abs()),
                        "{file} Φ_q[{r},{j}]: {an} vs {fd}"
                    );
                }
                for r in 0..model.nz() {
                    let fd = (dp.s[r] - dm.s[r]) / (2.0 * h);
                    let an = d.s_q[(r, j)];
                    assert!(
                        (fd - an).abs() < 1e-7 * (1.0 + an.abs()),
                        "{file} s_q[{r},{j}]: {an} vs {fd}"
                    );
                }
            }
        }
    }
}

#[test]
fn machines_conserve_energy_and_the_three_formulations_agree() {
    // Gravity and the stroke-limit springs (conservative), Dormand–Prince 1e-11.
    for name in ["excavator_conservative.yaml", "crane_conservative.yaml"] {
        let mut runs = Vec::new();
        for f in [
            FormulationKind::Baumgarte,
            FormulationKind::InputSpace,
            FormulationKind::OperationalSpace,
        ] {
            let mut scn = scenario(name);
            scn.convergence_check = false;
            scn.options.formulation = f;
            let tr = scn.run(&mut |_| {}).unwrap().trajectory;
            let drift = tr.energy_drift();
            let e0 = tr.kinetic[0] + tr.potential[0];
            eprintln!("{name} {f:?}: relative energy drift {drift:.3e} (E0 = {e0:.1} J)");
            assert!(drift < 1e-9, "{name} {f:?}: energy drift {drift:e}");
            runs.push(tr);
        }
        for i in 0..3 {
            for j in i + 1..3 {
                let d = runs[i].max_q_difference(&runs[j]);
                eprintln!("{name}: formulations {i} vs {j}: max |Δq| = {d:.3e}");
                assert!(
                    d < 1e-7,
                    "{name}: formulations {i} vs {j}: max |Δq| = {d:e}"
                );
            }
        }
        // The machine moved (a run that stands still would prove nothing).
        let moved = runs[0].max_q_difference(&compound::simulation::Trajectory {
            t: runs[0].t.clone(),
            q: vec![runs[0].q[0].clone(); runs[0].q.len()],
            ..Default::default()
        });
        assert!(moved > 0.05, "{name}: max |q − q0| = {moved}");
    }
}

#[test]
fn machines_fall_onto_their_stroke_limits() {
    for (name, cyl, lo) in [
        ("excavator_free_fall.yaml", "boom_cyl", 1.80),
        ("crane_free_fall.yaml", "boom_cyl", 1.40),
    ] {
        let mut scn = scenario(name);
        scn.convergence_check = false;
        let i = scn.model.coord(cyl).unwrap().0;
        let tr = scn.run(&mut |_| {}).unwrap().trajectory;
        let start = tr.q[0][i];
        let min = tr.q.iter().map(|q| q[i]).fold(f64::INFINITY, f64::min);
        eprintln!("{name}: {cyl} from {start:.4} down to {min:.4} (limit {lo})");
        // It fell most of the way to the limit and the spring held it within 10 cm.
        assert!(min < start - 0.5 * (start - lo), "{name}: {cyl} min {min}");
        assert!(
            min > lo - 0.1,
            "{name}: {cyl} went through its limit: {min}"
        );
        let max_res = tr.residual.iter().copied().fold(0.0, f64::max);
        assert!(max_res < 1e-8, "{name}: max |Φ| = {max_res:e}");
    }
}

#[test]
fn machines_track_their_work_cycles() {
    // Dig cycle (excavator, n − m = 1) and log loading (crane) under extended and
    // traditional operational space control with the default controller settings.
    for name in [
        "excavator_dig_eos.yaml",
        "excavator_dig_osc.yaml",
        "crane_log_eos.yaml",
        "crane_log_osc.yaml",
    ] {
        let mut scn = scenario(name);
        scn.convergence_check = false;
        let run = scn.run(&mut |_| {}).unwrap();
        let c = run.control.unwrap();
        let err =
            c.z.iter()
                .zip(&c.z_d)
                .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).abs()))
                .fold(0.0, f64::max);
        let travel = c
            .z_d
            .iter()
            .map(|zd| {
                (0..3)
                    .map(|i| (zd[i] - c.z_d[0][i]).powi(2))
                    .sum::<f64>()
                    .sqrt()
            })
            .fold(0.0, f64::max);
        eprintln!("{name}: max |z − z_d| = {err:.3e} m over a {travel:.2} m path");
        assert!(travel > 2.0, "{name}: the path is {travel} m");
        assert!(err < 2e-3, "{name}: max |z − z_d| = {err:e}");
        let max_res = run.trajectory.residual.iter().copied().fold(0.0, f64::max);
        assert!(max_res < 1e-8, "{name}: max |Φ| = {max_res:e}");
    }
}
