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
    // traditional operational space control with the default controller settings:
    // the law itself (saturation off) to 2 mm, and as shipped (the declared
    // pressure and flow limits enforced) to 2 mm where nothing saturates, 2 cm
    // where the command was clamped (the crane's telescope at its flow limit).
    for name in [
        "excavator_dig_eos.yaml",
        "excavator_dig_osc.yaml",
        "crane_log_eos.yaml",
        "crane_log_osc.yaml",
    ] {
        for saturation in [false, true] {
            let mut scn = scenario(name);
            scn.convergence_check = false;
            scn.controller.as_mut().unwrap().saturation = saturation;
            let run = scn.run(&mut |_| {}).unwrap();
            hydraulic_outputs_agree(&scn, &run);
            let m = compound::simulation::scenario::compute_metrics(&scn, &run).unwrap();
            let saturated: f64 = m["hydraulics"]
                .as_object()
                .unwrap()
                .values()
                .map(|h| h["time_saturated"].as_f64().unwrap())
                .sum();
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
            eprintln!(
                "{name} (saturation {saturation}): max |z − z_d| = {err:.3e} m over a {travel:.2} m path, \
                 {saturated:.2} s saturated"
            );
            assert!(travel > 2.0, "{name}: the path is {travel} m");
            assert!(saturation || saturated == 0.0);
            let tol = if saturated > 0.0 { 2e-2 } else { 2e-3 };
            assert!(err < tol, "{name}: max |z − z_d| = {err:e}");
            let max_res = run.trajectory.residual.iter().copied().fold(0.0, f64::max);
            assert!(max_res < 1e-8, "{name}: max |Φ| = {max_res:e}");
        }
    }
}

#[test]
fn static_cylinder_forces_hold_the_machines_at_rest() {
    use compound::dynamics::forces::{Forces, TimeFunction};
    for (file, _, _, _) in MACHINES {
        let model = load(file);
        let (q0, _) = compound::kinematics::assembly::assemble_initial(&model).unwrap();
        let f = compound::analysis::static_forces::static_input_forces(&model, &q0).unwrap();
        // Applied as constant input forces from rest, they give q̈ = 0.
        let forces = Forces {
            elements: f
                .iter()
                .enumerate()
                .map(|(i, x)| ForceElement::Input {
                    input: i,
                    value: TimeFunction::Constant(x.force),
                })
                .collect(),
        };
        let mut plant = compound::formulation::BaumgarteSystem::new(&model, &forces);
        plant.alpha = 0.0;
        plant.beta = 0.0;
        let mut qdd = vec![0.0; model.nq()];
        plant
            .acceleration(0.0, &q0, &vec![0.0; model.nq()], &mut qdd)
            .unwrap();
        let a = qdd.iter().map(|x| x.abs()).fold(0.0, f64::max);
        assert!(
            a < 1e-9,
            "{file}: held by the static forces, max |q̈| = {a:e}"
        );
        // Without them it falls (so the check above can fail).
        let free = Forces::default();
        let mut plant = compound::formulation::BaumgarteSystem::new(&model, &free);
        plant
            .acceleration(0.0, &q0, &vec![0.0; model.nq()], &mut qdd)
            .unwrap();
        assert!(qdd.iter().any(|x| x.abs() > 0.1), "{file}: {qdd:?}");
        // The boom cylinder pushes (cap side) at a plausible pressure of the class,
        // below the relief setting; nothing holds the vertical swing/slew axis.
        let boom = f.iter().find(|x| x.input == "boom_cyl").unwrap();
        let p = boom.pressure.unwrap();
        eprintln!("{file}: {f:#?}");
        assert!(
            boom.force > 0.0 && p > 2e6 && p < boom.pressure_limit.unwrap(),
            "{file}: {boom:?}"
        );
        assert_eq!(boom.chamber, Some(compound::hydraulics::Chamber::Cap));
        let rot = &f[0];
        assert_eq!(rot.unit, "N m");
        assert!(rot.force.abs() < 1e-6, "{file}: {rot:?}");
    }
}

#[test]
fn self_motion_basis_in_words_moves_no_output() {
    for file in [
        "excavator_tip.yaml",
        "forestry_crane.yaml",
        "material_loader.yaml",
    ] {
        let model = load(file);
        let (q0, _) = compound::kinematics::assembly::assemble_initial(&model).unwrap();
        let dirs =
            compound::analysis::self_motion_words::self_motion_directions(&model, &q0).unwrap();
        assert_eq!(dirs.len(), model.nv(), "{file}");
        let mut d = Data::new(&model);
        d.update_jacobians(&model, &q0);
        let z0 = d.s.clone();
        for (c, moves) in dirs.iter().enumerate() {
            eprintln!(
                "{file}: {}",
                compound::analysis::self_motion_words::describe(c, moves)
            );
            // Along the reported rates z and Φ change only at second order.
            let eps = 1e-4;
            let mut q = q0.clone();
            for m in moves {
                q[model.coord(&m.coordinate).unwrap().0] += eps * m.rate;
            }
            d.update_jacobians(&model, &q);
            let dz = (&d.s - &z0).norm();
            assert!(dz < 1e-6, "{file} v{c}: |Δz| = {dz:e}");
            assert!(d.phi.norm() < 1e-6, "{file} v{c}: |Φ| = {:e}", d.phi.norm());
            // and it is a real motion: unit length (V orthonormal).
            let len: f64 = moves.iter().map(|m| m.rate * m.rate).sum::<f64>().sqrt();
            assert!((len - 1.0).abs() < 1e-3, "{file} v{c}: |V e| = {len}");
        }
    }
}

#[test]
fn bad_hydraulics_entries_are_located_errors() {
    let base = common::text("forestry_crane.yaml");
    for (from, to, says) in [
        (
            "bore: 0.125, rod: 0.07",
            "bore: 0.07, rod: 0.125",
            "rod < bore",
        ),
        (
            "coordinate: boom_cyl, bore",
            "coordinate: boom_cly, bore",
            "no coordinate 'boom_cly'",
        ),
        (
            "coordinate: slew, displacement",
            "coordinate: boom_cyl, displacement",
            "second hydraulic actuator",
        ),
        (
            "coordinate: slew, displacement: 0.006",
            "coordinate: slew, bore: 0.1, displacement: 0.006",
            "either",
        ),
        (
            "pressure_limit: 24.0e6, flow_limit: 3.0e-3}\n  - {coordinate: jib_cyl",
            "pressure_limit: -1, flow_limit: 3.0e-3}\n  - {coordinate: jib_cyl",
            "must be > 0",
        ),
    ] {
        assert!(base.contains(from), "{from}");
        let text = base.replacen(from, to, 1);
        let e = compound::compile_str(&text, "crane.yaml")
            .unwrap_err()
            .to_string();
        assert!(e.contains(says), "{to}: {e}");
        assert!(e.contains("crane.yaml:"), "not located: {e}");
    }
}

/// trajectory.csv's per-actuator pressure and flow columns are P/A and A|q̇| of the
/// recorded force and rate; metrics.json's peaks are the columns' maxima.
fn hydraulic_outputs_agree(scn: &Scenario, run: &compound::simulation::scenario::Run) {
    use compound::simulation::scenario::{compute_metrics, write_outputs};
    let dir = std::env::temp_dir().join(format!(
        "compound_machines_{}_{}",
        scn.name,
        std::process::id()
    ));
    write_outputs(scn, run, &dir).unwrap();
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| {
        header
            .iter()
            .position(|h| *h == n)
            .unwrap_or_else(|| panic!("no column {n}"))
    };
    let (ip, ipr, iq, iqd) = (
        col("P_boom_cyl"),
        col("boom_cyl_pressure"),
        col("boom_cyl_flow"),
        col("boom_cyl_dot"),
    );
    let h = scn
        .model
        .hydraulics
        .iter()
        .find(|h| scn.model.coordinates[h.coord.0].name == "boom_cyl")
        .unwrap();
    let mut peak = 0.0f64;
    for l in lines {
        let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        let (a, _) = h.area(v[ip]);
        assert!(
            (v[ipr] - v[ip].abs() / a).abs() <= 1e-8 * v[ipr].abs() + 1e-6,
            "{l}"
        );
        let (aq, _) = h.area(v[iqd]);
        assert!(
            (v[iq] - aq * v[iqd].abs()).abs() <= 1e-8 * v[iq].abs() + 1e-15,
            "{l}"
        );
        peak = peak.max(v[ipr]);
    }
    let m = compute_metrics(scn, run).unwrap();
    let mp = m["hydraulics"]["boom_cyl"]["peak_pressure"]
        .as_f64()
        .unwrap();
    eprintln!(
        "{}: boom cylinder peak pressure {:.2} MPa, metrics {}",
        scn.name,
        peak / 1e6,
        m["hydraulics"]
    );
    assert!((mp - peak).abs() <= 1e-8 * peak, "{mp} vs {peak}");
    assert!(peak > 1e6, "{}: peak pressure {peak}", scn.name);
    // The rotary motor (swing / slew): Δp = 2π|T| / V_g, Q = V_g|ω| / 2π, and
    // metrics.json's peak Δp and peak flow are the columns' maxima.
    let motor = scn
        .model
        .hydraulics
        .iter()
        .find(|h| matches!(h.kind, compound::hydraulics::HydraulicKind::Motor { .. }))
        .unwrap();
    let mn = &scn.model.coordinates[motor.coord.0].name;
    let compound::hydraulics::HydraulicKind::Motor { displacement } = motor.kind else {
        unreachable!()
    };
    let (it, iw, ipm, iqm) = (
        col(&format!("P_{mn}")),
        col(&format!("{mn}_dot")),
        col(&format!("{mn}_pressure")),
        col(&format!("{mn}_flow")),
    );
    let (mut peak_dp, mut peak_q) = (0.0f64, 0.0f64);
    for l in csv.lines().skip(1) {
        let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        let two_pi = 2.0 * std::f64::consts::PI;
        let dp = two_pi * v[it].abs() / displacement;
        assert!((v[ipm] - dp).abs() <= 1e-8 * dp + 1e-6, "{mn}: {l}");
        let q = displacement * v[iw].abs() / two_pi;
        assert!((v[iqm] - q).abs() <= 1e-8 * q + 1e-15, "{mn}: {l}");
        peak_dp = peak_dp.max(v[ipm]);
        peak_q = peak_q.max(v[iqm]);
    }
    let hm = &m["hydraulics"][mn.as_str()];
    let (mdp, mq) = (
        hm["peak_pressure"].as_f64().unwrap(),
        hm["peak_flow"].as_f64().unwrap(),
    );
    assert!(
        (mdp - peak_dp).abs() <= 1e-8 * peak_dp,
        "{mn}: {mdp} vs {peak_dp}"
    );
    assert!(
        (mq - peak_q).abs() <= 1e-8 * peak_q,
        "{mn}: {mq} vs {peak_q}"
    );
    assert!(
        peak_dp > 1e6 && hm["energy"].as_f64().unwrap() > 0.0,
        "{mn}: {hm}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Boom cylinder of the crane's log-loading run, shortened.
fn crane_boom_run(
    saturation: bool,
    boom_limit: Option<f64>,
) -> (Scenario, compound::simulation::scenario::Run) {
    let mut scn = scenario("crane_log_eos.yaml");
    scn.convergence_check = false;
    scn.options.duration = 3.0;
    scn.controller.as_mut().unwrap().saturation = saturation;
    let boom = scn.model.coord("boom_cyl").unwrap();
    for h in &mut scn.model.hydraulics {
        if h.coord == boom {
            if let Some(l) = boom_limit {
                h.pressure_limit = Some(l);
            }
        }
    }
    let run = scn.run(&mut |_| {}).unwrap();
    (scn, run)
}

#[test]
fn saturation_clamps_the_command_to_pressure_times_area() {
    use compound::simulation::scenario::{compute_metrics, write_outputs};
    // Unlimited law: the boom cylinder's peak pressure.
    let (scn, free) = crane_boom_run(false, None);
    let b = scn.model.coord("boom_cyl").unwrap().0;
    let h = scn
        .model
        .hydraulics
        .iter()
        .find(|h| h.coord.0 == b)
        .unwrap()
        .clone();
    let c_free = free.control.as_ref().unwrap();
    let peak = c_free
        .p
        .iter()
        .map(|p| h.pressure(p[b]).0)
        .fold(0.0, f64::max);
    assert!(peak > 1e6, "{peak}");
    // Saturation off is the old law exactly: the same as a model without limits.
    let mut scn_nolim = scenario("crane_log_eos.yaml");
    scn_nolim.convergence_check = false;
    scn_nolim.options.duration = 3.0;
    for h in &mut scn_nolim.model.hydraulics {
        h.pressure_limit = None;
        h.flow_limit = None;
    }
    let nolim = scn_nolim.run(&mut |_| {}).unwrap();
    assert_eq!(nolim.trajectory.q, free.trajectory.q);
    assert_eq!(nolim.control.as_ref().unwrap().p, c_free.p);
    assert!(c_free.clamp.iter().all(|r| r.is_empty()));
    // A relief setting at 80 % of that peak: the controller demands more than p A.
    let limit = 0.8 * peak;
    let (scn_off, off) = crane_boom_run(false, Some(limit));
    assert_eq!(
        off.control.as_ref().unwrap().p,
        c_free.p,
        "off ignores limits"
    );
    let demanded = c_free
        .p
        .iter()
        .filter(|p| h.pressure(p[b]).0 > limit)
        .count();
    assert!(demanded > 0);
    let _ = scn_off;
    let (scn, run) = crane_boom_run(true, Some(limit));
    let c = run.control.as_ref().unwrap();
    let mut worst = 0.0f64;
    for p in &c.p {
        let (a, _) = h.area(p[b]);
        worst = worst.max(p[b].abs() / (limit * a));
    }
    eprintln!(
        "saturated crane: max |P| / (p_max A) = {worst:.12}, unlimited peak {:.2} MPa",
        peak / 1e6
    );
    assert!(worst <= 1.0 + 1e-9, "{worst}");
    assert!(worst > 1.0 - 1e-3, "reaches the limit: {worst}");
    // Time saturated: > 0, and the trajectory.csv column gives the same figure.
    let m = compute_metrics(&scn, &run).unwrap();
    let ts = m["hydraulics"]["boom_cyl"]["time_saturated"]
        .as_f64()
        .unwrap();
    assert!(ts > 0.05, "{ts}");
    let dir = std::env::temp_dir().join(format!("compound_sat_{}", std::process::id()));
    write_outputs(&scn, &run, &dir).unwrap();
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|x| *x == n).unwrap();
    let (it, ir, ip) = (
        col("t"),
        col("boom_cyl_saturation"),
        col("boom_cyl_pressure"),
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    let mut from_col = 0.0;
    for (i, r) in rows.iter().enumerate() {
        assert!(r[ir] > 0.0 && r[ir] <= 1.0, "{r:?}");
        assert!(r[ip] <= limit * (1.0 + 1e-9), "{} > {limit}", r[ip]);
        if r[ir] < 1.0 {
            from_col += if i + 1 < rows.len() {
                rows[i + 1][it] - r[it]
            } else {
                r[it] - rows[i - 1][it]
            };
        }
    }
    assert!((from_col - ts).abs() < 1e-9, "{from_col} vs {ts}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["time_saturated"]["boom_cyl"].as_f64(), Some(ts));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn scenario_switch_turns_saturation_off() {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let text = std::fs::read_to_string(p.join("crane_log_eos.yaml")).unwrap();
    let dir = std::env::temp_dir().join(format!("compound_satsw_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = text.replace(
        "../models/",
        &format!("{}/", p.parent().unwrap().join("models").display()),
    );
    for (extra, want) in [
        ("", true),
        ("hydraulics: {saturation: false}\n", false),
        ("hydraulics: {saturation: true}\n", true),
    ] {
        let f = dir.join("s.yaml");
        std::fs::write(&f, format!("{text}\n{extra}")).unwrap();
        let scn = load_scenario(&f).unwrap();
        assert_eq!(scn.controller.unwrap().saturation, want, "{extra}");
    }
    std::fs::write(
        dir.join("s.yaml"),
        format!("{text}\nhydraulics: {{saturate: false}}\n"),
    )
    .unwrap();
    let e = load_scenario(dir.join("s.yaml")).unwrap_err().to_string();
    assert!(e.contains("saturate") && e.contains("s.yaml"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn plot_draws_hydraulic_pressure_and_flow_with_limits() {
    use compound::simulation::scenario::write_outputs;
    let mut scn = scenario("crane_log_eos.yaml");
    scn.convergence_check = false;
    scn.options.duration = 0.5;
    let run = scn.run(&mut |_| {}).unwrap();
    let dir = std::env::temp_dir().join(format!("compound_hplot_{}", std::process::id()));
    write_outputs(&scn, &run, &dir).unwrap();
    let files = compound::plot::plot_run(&dir).unwrap();
    for ext in ["png", "svg"] {
        let f = dir.join(format!("plots/hydraulics.{ext}"));
        assert!(files.contains(&f), "{files:?}");
        assert!(
            std::fs::metadata(&f).unwrap().len() > 1000,
            "{}",
            f.display()
        );
    }
    let svg = std::fs::read_to_string(dir.join("plots/hydraulics.svg")).unwrap();
    for t in [
        "boom_cyl pressure",
        "boom_cyl flow",
        "slew (motor): load pressure",
        "extension (cylinder): flow",
        "p [MPa]",
        "Q [L/min]",
        "t [s]",
        "pressure limit 24.0 MPa",
        "flow limit 180 L/min",
    ] {
        assert!(svg.contains(t), "hydraulics.svg lacks '{t}'");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The loader's free-fall scenario with `initial` replaced, written to a temporary file.
fn loader_with_initial(initial: &str, tag: &str) -> compound::Result<Scenario> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("scenarios/loader_free_fall.yaml"))
        .unwrap()
        .replace("../models/", &format!("{}/", root.join("models").display()));
    let dir = std::env::temp_dir().join(format!("compound_pin_{tag}_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("pinned.yaml");
    std::fs::write(&f, format!("{text}\ninitial: {initial}\n")).unwrap();
    let r = load_scenario(&f);
    let _ = std::fs::remove_dir_all(&dir);
    r
}

#[test]
fn scenario_initial_values_on_passive_coordinates_are_pinned_or_refused() {
    // A passive coordinate (the boom angle q4) is kept exactly; the inputs the
    // scenario does not set are solved for, and Φ(q0) = 0.
    let scn = loader_with_initial("{q: {q4: 0.1}}", "ok").unwrap();
    let q4 = scn.model.coord("q4").unwrap().0;
    assert!(!scn.model.inputs.iter().any(|c| c.0 == q4), "q4 is passive");
    assert_eq!(scn.q0[q4], 0.1);
    let mut d = Data::new(&scn.model);
    d.update_values(&scn.model, &scn.q0);
    assert!(d.phi.norm() < 1e-12, "|Φ(q0)| = {:e}", d.phi.norm());
    // Passive and input values together: both kept.
    let scn = loader_with_initial("{q: {q4: 0.1, q1: 0.3}}", "ok2").unwrap();
    let q1 = scn.model.coord("q1").unwrap().0;
    assert_eq!((scn.q0[q4], scn.q0[q1]), (0.1, 0.3));
    // Inputs only: as before (the other inputs keep the model's values).
    let base = loader_with_initial("{q: {q1: 0.3}}", "in").unwrap();
    let q2 = base.model.coord("q2").unwrap().0;
    assert_eq!((base.q0[q1], base.q0[q2]), (0.3, 2.0));
    // Over-determined: six values for five degrees of freedom.
    let e = loader_with_initial(
        "{q: {q1: 0, q2: 2, q3: 2.2, q4: 0.1, q5: 0.5, q6: 1.1}}",
        "over",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("over-determined") && e.contains("5 degrees of freedom"),
        "{e}"
    );
    assert!(e.contains("q4") && e.contains("pinned.yaml:"), "{e}");
    // No solution: the lift cylinder length fixes the boom angle for a given lift.
    let e = loader_with_initial("{q: {q2: 2, q3: 2.2360679775, q4: 0.5}}", "nosol")
        .unwrap_err()
        .to_string();
    assert!(e.contains("no configuration with"), "{e}");
    assert!(
        e.contains("q2") && e.contains("q3") && e.contains("q4"),
        "{e}"
    );
    assert!(e.contains("pinned.yaml:"), "{e}");
}

#[test]
fn default_form_tracks_the_machines_self_motion_and_the_paper_form_does_not() {
    // The tip held at z(q0) and v_d = v(0) − a + a cos(2πt/4) (a = 0.15 on the
    // 20 t excavator, 0.2 on the 1.4 t crane), first 4 s (one period). Measured
    // (docs/results.md): default max |v − v_d| 0.026 / 0.0062 (the limit-avoidance
    // barriers 5 cm inside the strokes cost that much: without them 1.9e-4 / 2e-8),
    // paper form 0.30 / 0.39 (its −c Vᵀ M q̇ is a force added to an acceleration
    // command: on the crane the self-motion hardly moves, max error ≈ 2a).
    // On the excavator the paper form also loses the tip (0.13 m; default 6e-5).
    for (name, travel, ev_max, ez_max, ez_paper_min) in [
        ("excavator_selfmotion_eos.yaml", 0.3, 0.04, 5e-4, Some(0.05)),
        ("crane_selfmotion_eos.yaml", 0.4, 0.01, 1e-6, None),
    ] {
        let base = scenario(name);
        let (ev, ez) =
            tracking_errors(&with_form(base.clone(), NullSpaceForm::Consistent)).unwrap();
        let (ev_p, ez_p) = tracking_errors(&with_form(base, NullSpaceForm::Paper)).unwrap();
        eprintln!(
            "{name}: default max |v − v_d| = {ev:.3e}, |z − z_d| = {ez:.3e}; \
             paper {ev_p:.3e}, {ez_p:.3e} (v_d travel {travel})"
        );
        assert!(ev < ev_max, "{name}: default form max |v − v_d| = {ev:e}");
        assert!(ez < ez_max, "{name}: default form max |z − z_d| = {ez:e}");
        // The paper form misses at least half of the commanded travel.
        assert!(
            ev_p > 0.5 * travel,
            "{name}: paper form max |v − v_d| = {ev_p:e}"
        );
        assert!(ev_p > 5.0 * ev, "{name}: paper {ev_p:e} vs default {ev:e}");
        if let Some(min) = ez_paper_min {
            assert!(ez_p > min, "{name}: paper form max |z − z_d| = {ez_p:e}");
        }
    }
}
