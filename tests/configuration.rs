//! Configuration-level kinematics (§4.1): forward kinematics, charts, inverse
//! kinematics with self-motion coordinates, transitions, singularities.

mod common;
use common::*;
use compound::kinematics::assembly::assemble_initial;
use compound::kinematics::chart::{Chart, ChartEvaluator};
use compound::kinematics::forward_kinematics::ForwardKinematics;
use compound::{Data, Model};
use nalgebra::{DMatrix, DVector};

fn q0(model: &Model) -> Vec<f64> {
    assemble_initial(model).unwrap().0
}

/// (z, v) of q on the chart: z = s(q), v = v̄ + Vᵀ(q − q̄).
fn w_of_q(model: &Model, chart: &Chart, q: &[f64]) -> Vec<f64> {
    let mut d = Data::new(model);
    d.update_values(model, q);
    d.s.iter()
        .copied()
        .chain(chart.v_of_q(q).iter().copied())
        .collect()
}

fn y_of_q(model: &Model, q: &[f64]) -> Vec<f64> {
    model.inputs.iter().map(|c| q[c.0]).collect()
}

#[test]
fn round_trips_and_left_inverse() {
    for name in ["material_loader.yaml", "planar_3r.yaml"] {
        let model = load(name);
        let q0 = q0(&model);
        let chart = Chart::new(&model, &q0).unwrap();
        let mut ev = ChartEvaluator::new(&model, &chart);
        let mut fk = ForwardKinematics::new(&model, &q0);
        let (m, nv) = (model.nz(), model.nv());
        let mut rng = Lcg(11);
        for _ in 0..30 {
            // a w near the base
            let dz = rng.vec(m, 0.1);
            let dv = rng.vec(nv, 0.1);
            let z: Vec<f64> = chart.z_bar.iter().zip(&dz).map(|(a, b)| a + b).collect();
            let v: Vec<f64> = chart.v_bar.iter().zip(&dv).map(|(a, b)| a + b).collect();
            ev.solve(&model, &chart, &z, &v).unwrap();
            let q: Vec<f64> = ev.q.iter().copied().collect();
            // y = ψ(w); ψ⁻¹(y) = (s(f(y)), v̄ + Vᵀ(f(y) − q̄))
            let y = y_of_q(&model, &q);
            fk.q.copy_from(&DVector::from_column_slice(&q0));
            fk.solve(&model, &y).unwrap();
            let qf: Vec<f64> = fk.q.iter().copied().collect();
            // f(r(q)) = q
            for (a, b) in qf.iter().zip(&q) {
                assert!((a - b).abs() < 1e-12, "{name}: f(r(q)) ≠ q: {a} vs {b}");
            }
            let w2 = w_of_q(&model, &chart, &qf);
            for (a, b) in w2.iter().zip(z.iter().chain(&v)) {
                assert!((a - b).abs() < 1e-12, "{name}: ψ⁻¹(ψ(w)) ≠ w: {a} vs {b}");
            }
            // H⁻ᴸ H = I
            ev.compute_h(&model, &chart).unwrap();
            let hl = chart.h_left_inverse(&ev.data);
            let i = &hl * &ev.h;
            let err = (i - DMatrix::identity(m + nv, m + nv)).abs().max();
            assert!(err < 1e-12, "{name}: |H⁻ᴸH − I| = {err:e}");
            // Φ_q H = 0: the columns of H are tangent to the constraint manifold
            assert!((&ev.data.phi_q * &ev.h).abs().max() < 1e-12);
        }
    }
}

/// A solve that fails (a non-finite target, a target far outside the chart)
/// returns an error and leaves the evaluator at its last good solution: the same
/// q, B, Jacobians and condition estimate, bit for bit, and the next solve at the
/// last good w converges at once to the same q. After a reset the condition
/// estimate is the chart's base condition.
#[test]
fn a_failed_solve_keeps_the_last_good_solution() {
    let model = load("material_loader.yaml");
    let q0 = q0(&model);
    let chart = Chart::new(&model, &q0).unwrap();
    let mut ev = ChartEvaluator::new(&model, &chart);
    let rel = (ev.condition() - chart.base_condition).abs() / chart.base_condition;
    assert!(
        rel < 1e-12,
        "condition after reset {} vs base {}",
        ev.condition(),
        chart.base_condition
    );
    let z: Vec<f64> = chart.z_bar.iter().map(|a| a + 0.05).collect();
    let v: Vec<f64> = chart.v_bar.iter().map(|a| a - 0.05).collect();
    ev.solve(&model, &chart, &z, &v).unwrap();
    assert!(ev.last_b_iterations >= 1, "the step should move B");
    let (q1, b1, phi_q1, cond1) = (
        ev.q.clone(),
        ev.b.clone(),
        ev.data.phi_q.clone(),
        ev.condition(),
    );
    let mut bad_z = z.clone();
    bad_z[0] = f64::NAN;
    let far_z: Vec<f64> = z.iter().map(|a| a + 40.0).collect();
    for target in [&bad_z, &far_z] {
        let e = ev
            .solve(&model, &chart, target, &v)
            .unwrap_err()
            .to_string();
        assert!(e.contains("inverse kinematics"), "{e}");
        assert_eq!(ev.q, q1, "q after a failed solve");
        assert_eq!(ev.b, b1, "B after a failed solve");
        assert_eq!(ev.data.phi_q, phi_q1, "Φ_q after a failed solve");
        assert_eq!(ev.condition(), cond1, "condition after a failed solve");
    }
    assert_eq!(ev.solve(&model, &chart, &z, &v).unwrap(), 0);
    assert_eq!(ev.q, q1);
}

#[test]
fn velocity_and_acceleration_against_finite_differences() {
    for name in ["material_loader.yaml", "planar_3r.yaml"] {
        let model = load(name);
        let q0 = q0(&model);
        let chart = Chart::new(&model, &q0).unwrap();
        let mut ev = ChartEvaluator::new(&model, &chart);
        // Second differences amplify solve error by 1/h²: solve to round-off.
        ev.opts.utol = 1e-14;
        let n = model.ny();
        // a smooth curve w(t) = w̄ + a sin(ωt + φ)
        let amp: Vec<f64> = (0..n).map(|i| 0.05 + 0.02 * i as f64).collect();
        let om: Vec<f64> = (0..n).map(|i| 1.0 + 0.3 * i as f64).collect();
        let wbar: Vec<f64> = chart
            .z_bar
            .iter()
            .chain(chart.v_bar.iter())
            .copied()
            .collect();
        let w = |t: f64| -> (Vec<f64>, Vec<f64>, Vec<f64>) {
            let p = (0..n)
                .map(|i| wbar[i] + amp[i] * (om[i] * t + i as f64).sin())
                .collect();
            let v = (0..n)
                .map(|i| amp[i] * om[i] * (om[i] * t + i as f64).cos())
                .collect();
            let a = (0..n)
                .map(|i| -amp[i] * om[i] * om[i] * (om[i] * t + i as f64).sin())
                .collect();
            (p, v, a)
        };
        let m = model.nz();
        let q_at = |t: f64, ev: &mut ChartEvaluator| -> DVector<f64> {
            let (p, _, _) = w(t);
            ev.solve(&model, &chart, &p[..m], &p[m..]).unwrap();
            ev.q.clone()
        };
        let h = 2e-3;
        for &t in &[0.3, 1.1, 2.0] {
            let qm = q_at(t - h, &mut ev);
            let qp = q_at(t + h, &mut ev);
            let qc = q_at(t, &mut ev);
            let (_, wd, wdd) = w(t);
            ev.compute_h(&model, &chart).unwrap();
            ev.compute_e(&model, &wd);
            let qdot = &ev.h * DVector::from_column_slice(&wd);
            let qdd = &ev.h * DVector::from_column_slice(&wdd) + &ev.e;
            let fd_v = (&qp - &qm) / (2.0 * h);
            let fd_a = (&qp - 2.0 * &qc + &qm) / (h * h);
            for i in 0..model.nq() {
                assert!(
                    rel_err(qdot[i], fd_v[i]) < 1e-6,
                    "{name} t={t}: q̇[{i}] = {} vs FD {}",
                    qdot[i],
                    fd_v[i]
                );
                assert!(
                    rel_err(qdd[i], fd_a[i]) < 1e-6,
                    "{name} t={t}: q̈[{i}] = {} vs FD {}",
                    qdd[i],
                    fd_a[i]
                );
                assert!((ev.qdot[i] - qdot[i]).abs() < 1e-14);
            }
        }
    }
}

#[test]
fn long_self_motion_sweep_crosses_charts() {
    for (name, dv, steps) in [
        ("material_loader.yaml", vec![0.004, 0.0], 400),
        ("planar_3r.yaml", vec![0.01], 500),
    ] {
        let model = load(name);
        let q0 = q0(&model);
        let mut d = Data::new(&model);
        d.update_values(&model, &q0);
        let z: Vec<f64> = d.s.iter().copied().collect();
        let (pts, tracker) =
            compound::kinematics::selfmotion::sweep(&model, &q0, &z, &dv, steps).unwrap();
        assert!(
            tracker.transitions >= 2,
            "{name}: only {} transitions",
            tracker.transitions
        );
        let mut max_jump: f64 = 0.0;
        let step_len: f64 = dv.iter().map(|x| x * x).sum::<f64>().sqrt();
        for p in &pts {
            assert!(
                p.residual < 1e-12,
                "{name}: |Λ| = {:e} at chart {}",
                p.residual,
                p.chart
            );
        }
        for w in pts.windows(2) {
            let jump: f64 = w[0]
                .q
                .iter()
                .zip(&w[1].q)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt();
            max_jump = max_jump.max(jump);
        }
        // continuity: no step in q is more than a few times the step in v (no branch jumps)
        assert!(
            max_jump < 5.0 * step_len,
            "{name}: max |Δq| = {max_jump} for |Δv| = {step_len}"
        );
        // the walk actually travelled along the manifold
        let travel: f64 = pts[0]
            .q
            .iter()
            .zip(&pts.last().unwrap().q)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(travel > 0.5, "{name}: travelled only {travel}");
    }
}

/// J = dz/dy = s_q f'(y) (m × n) at the last FK solution.
fn task_jacobian(model: &Model, fk: &ForwardKinematics) -> DMatrix<f64> {
    let mut fp = DMatrix::zeros(model.nq(), model.ny());
    fk.f_prime_into(model, &mut fp).unwrap();
    &fk.data.s_q * fp
}

#[test]
fn cyclicity_versus_pseudoinverse_drift() {
    // Drive the loader's bucket around a closed loop in z (v held at v̄), 4 s.
    let model = load("material_loader.yaml");
    let q0 = q0(&model);
    let chart = Chart::new(&model, &q0).unwrap();
    let mut ev = ChartEvaluator::new(&model, &chart);
    let period = 4.0;
    let zloop = |t: f64| -> (Vec<f64>, Vec<f64>) {
        let a = 2.0 * std::f64::consts::PI * t / period;
        let z = vec![
            chart.z_bar[0] + 0.3 * a.sin(),
            chart.z_bar[1] + 0.2 * (1.0 - a.cos()),
            chart.z_bar[2] + 0.15 * (2.0 * a).sin(),
        ];
        let zd = [0.3 * a.cos(), 0.2 * a.sin(), 0.3 * (2.0 * a).cos()]
            .iter()
            .map(|x| x * 2.0 * std::f64::consts::PI / period)
            .collect();
        (z, zd)
    };
    let steps = 4000;
    let vbar: Vec<f64> = chart.v_bar.iter().copied().collect();
    for i in 0..=steps {
        let (z, _) = zloop(period * i as f64 / steps as f64);
        ev.solve(&model, &chart, &z, &vbar).unwrap();
    }
    let y_end = y_of_q(&model, ev.q.as_slice());
    let y0 = y_of_q(&model, &q0);
    let chart_err: f64 = y_end
        .iter()
        .zip(&y0)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        chart_err < 1e-10,
        "chart method: |y(T) − y(0)| = {chart_err:e}"
    );

    // Pseudoinverse rate law ẏ = J⁺ ż (Eq. 2.2 with ẏ⁰ = 0), RK4 on the same loop.
    let mut fk = ForwardKinematics::new(&model, &q0);
    let mut y = DVector::from_column_slice(&y0);
    let rate = |t: f64, y: &DVector<f64>, fk: &mut ForwardKinematics| -> DVector<f64> {
        fk.solve(&model, y.as_slice()).unwrap();
        let j = task_jacobian(&model, fk);
        let (_, zd) = zloop(t);
        j.pseudo_inverse(1e-14).unwrap() * DVector::from_column_slice(&zd)
    };
    let dt = period / steps as f64;
    for i in 0..steps {
        let t = i as f64 * dt;
        let k1 = rate(t, &y, &mut fk);
        let k2 = rate(t + dt / 2.0, &(&y + &k1 * (dt / 2.0)), &mut fk);
        let k3 = rate(t + dt / 2.0, &(&y + &k2 * (dt / 2.0)), &mut fk);
        let k4 = rate(t + dt, &(&y + &k3 * dt), &mut fk);
        y += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
    }
    // The task itself closes (z returns), but the inputs do not: drift in y.
    fk.solve(&model, y.as_slice()).unwrap();
    let z_end: Vec<f64> = fk.data.s.iter().copied().collect();
    let (z0, _) = zloop(0.0);
    let z_err: f64 = z_end
        .iter()
        .zip(&z0)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        z_err < 1e-6,
        "pseudoinverse: task loop should close, |z(T) − z(0)| = {z_err:e}"
    );
    let drift: f64 = y
        .iter()
        .zip(&y0)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    eprintln!("cyclicity: chart |y(T)-y(0)| = {chart_err:.2e}, pseudoinverse drift = {drift:.3e}");
    assert!(
        drift > 1e-3,
        "pseudoinverse drift {drift:e} should be visible"
    );
}

#[test]
fn singularity_detection_loader_cylinder_aligned_with_boom() {
    // Extending the lift cylinder to q3 → q2 + s_A2A3 = 3 turns the boom vertical:
    // A1, A2, A3 collinear, cylinder aligned with the boom; Ω_q is singular there.
    let model = load("material_loader.yaml");
    let q0 = q0(&model);
    let y0 = y_of_q(&model, &q0);
    let ys: Vec<Vec<f64>> = (1..=400)
        .map(|i| {
            let mut y = y0.clone();
            y[2] = y0[2] + (3.0 - y0[2]) * i as f64 / 400.0;
            y
        })
        .collect();
    let e = compound::kinematics::singularity::forward_path(&model, &q0, &ys, &Default::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("approaching a singular configuration") && e.contains("Ω_q"),
        "{e}"
    );
    assert!(
        e.contains("q3 = ") && e.contains("q4 = "),
        "message must give the configuration: {e}"
    );
    // the exact singular configuration is classified
    let mut qs = q0.clone();
    qs[2] = 3.0;
    qs[3] = std::f64::consts::FRAC_PI_2;
    let reg = compound::kinematics::singularity::regularity(&model, &qs, 1e-9);
    assert!(
        reg.failing
            .contains(&compound::kinematics::singularity::SingularityKind::Input),
        "{reg:?}"
    );
    assert!(compound::kinematics::singularity::regularity(&model, &q0, 1e-9).is_regular());
}

#[test]
fn singularity_detection_four_bar_dead_centre() {
    // Crank and coupler collinear (extended): crank 0.712171787126178 rad, rocker at
    // its extreme 1.770028414040068 rad. There Λ_q = [Φ_q; s_q] is singular (the
    // rocker angle cannot be commanded further) while Ω_q stays regular.
    let model = load("four_bar.yaml");
    let q_dead = [0.712171787126178, 0.0, 1.770028414040068];
    let mut d = Data::new(&model);
    d.update_values(&model, &q_dead);
    assert!(
        d.phi.norm() < 1e-12,
        "dead-centre configuration must be assembled: {}",
        d.phi.norm()
    );
    let reg = compound::kinematics::singularity::regularity(&model, &q_dead, 1e-9);
    assert!(
        reg.failing
            .contains(&compound::kinematics::singularity::SingularityKind::Task),
        "{reg:?}"
    );
    assert!(
        !reg.failing
            .contains(&compound::kinematics::singularity::SingularityKind::Input),
        "{reg:?}"
    );
    let e = Chart::new(&model, &q_dead).unwrap_err().to_string();
    assert!(e.contains("rank") && e.contains("singular"), "{e}");
    // Driving the rocker angle towards (and past) its extreme stops with a clear error.
    let q0 = q0(&model);
    d.update_values(&model, &q0);
    let z0 = d.s[0];
    // The rocker angle decreases from q0 to its minimum 1.770028 at the dead centre; aim past it.
    let z_end = 1.770028414040068 - 0.01;
    let zs: Vec<Vec<f64>> = (1..=300)
        .map(|i| vec![z0 + (z_end - z0) * i as f64 / 300.0])
        .collect();
    let vs = vec![vec![]; zs.len()];
    let e = match compound::kinematics::singularity::inverse_path(
        &model,
        &q0,
        &zs,
        &vs,
        &Default::default(),
    ) {
        Ok(p) => panic!(
            "the path through the dead centre must fail; it ended at {:?}",
            p.last()
        ),
        Err(e) => e.to_string(),
    };
    assert!(
        e.contains("approaching a singular configuration") && e.contains("Λ_q"),
        "{e}"
    );
    // ... before reaching the extreme: the reported rocker angle is below it
    let th4: f64 = e
        .split("th4 = ")
        .nth(1)
        .and_then(|s| s.split([',', '\n']).next())
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or_else(|| panic!("no th4 in: {e}"));
    assert!(
        th4 > 1.770028414040068 && th4 < z0,
        "stopped at th4 = {th4}: {e}"
    );
}
