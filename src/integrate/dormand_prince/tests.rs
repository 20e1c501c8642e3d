use super::super::test_systems::*;
use super::super::*;
use std::f64::consts::PI;

#[test]
fn dp54_fifth_order() {
    // Step fixed through h_init = h_max with tolerances so loose that every step is
    // accepted: the global error of the propagated 5th-order solution.
    let mut sys = Oscillator { omega: 1.0 };
    let t = 5.0;
    let exact = sys.exact(t);
    let errs: Vec<f64> = [0.25, 0.125, 0.0625]
        .iter()
        .map(|&h| {
            let opts = Dp54Options {
                h_init: Some(h),
                h_max: h,
                ..Dp54Options::with_tolerances(1.0, 1.0)
            };
            let mut dp = DormandPrince54::new(2, opts).unwrap();
            let (x, st) = final_state(&mut sys, &mut dp, &[1.0, 0.0], t);
            assert_eq!(st.rejected, 0);
            assert_eq!(st.steps, (t / h).round() as usize);
            err2(&x, &exact)
        })
        .collect();
    for w in errs.windows(2) {
        let p = order(w[0], w[1], 2.0);
        println!("DP54 fixed-step observed order {p:.3}");
        assert!((p - 5.0).abs() < 0.2, "order {p}");
    }
    // Adaptive: error against number of steps when tightening the tolerance.
    let mut runs = Vec::new();
    for tol in [1e-6, 1e-8, 1e-10] {
        let mut dp = DormandPrince54::new(2, Dp54Options::with_tolerances(tol, tol)).unwrap();
        let mut sysp = Pendulum;
        let (x, st) = final_state(&mut sysp, &mut dp, &[1.0, 0.0], 2.0);
        runs.push((x, st.steps as f64, tol));
    }
    // Reference: much tighter tolerance.
    let mut dp = DormandPrince54::new(2, Dp54Options::with_tolerances(1e-13, 1e-13)).unwrap();
    let (xref, _) = final_state(&mut Pendulum, &mut dp, &[1.0, 0.0], 2.0);
    for w in runs.windows(2) {
        let (e0, e1) = (err2(&w[0].0, &xref), err2(&w[1].0, &xref));
        let p = order(e0, e1, w[1].1 / w[0].1);
        println!(
            "DP54 adaptive tol {:e} -> {:e}: steps {} -> {}, error {e0:.2e} -> {e1:.2e}, order vs steps {p:.2}",
            w[0].2, w[1].2, w[0].1, w[1].1
        );
        assert!(p > 4.0 && p < 6.5, "order {p}");
        // Tolerance proportionality: error shrinks roughly like the tolerance.
        assert!(e1 < e0 / 20.0);
    }
}

/// Relative energy drift of the ω = 2π oscillator over 10 periods, maximum over
/// the recording instants (every 0.05, mostly from dense output) and the final step.
fn energy_drift(tol: f64) -> (f64, Stats) {
    let osc = Oscillator { omega: 2.0 * PI };
    let mut sys = Oscillator { omega: 2.0 * PI };
    let e0 = osc.energy(&[1.0, 0.0]);
    let mut dp = DormandPrince54::new(2, Dp54Options::with_tolerances(tol, tol)).unwrap();
    let mut max_drift: f64 = 0.0;
    let mut records = 0;
    let st = integrate(&mut sys, &mut dp, 0.0, &[1.0, 0.0], 10.0, 0.05, |_, x| {
        max_drift = max_drift.max((osc.energy(x) - e0).abs() / e0);
        records += 1;
        Ok(())
    })
    .unwrap();
    assert_eq!(records, 201);
    let final_drift = (osc.energy(dp.state()) - e0).abs() / e0;
    (max_drift.max(final_drift), st)
}

#[test]
fn dp54_energy_conservation() {
    // A correct DP5(4) drifts by a few times 1e-9 at rtol = atol = 1e-10 over 10
    // periods (scipy's RK45: 3.3e-9 on the same problem), and the drift is
    // proportional to the tolerance: < 1e-9 needs rtol = atol = 1e-11.
    let (d10, st10) = energy_drift(1e-10);
    let (d11, st11) = energy_drift(1e-11);
    println!("DP54 energy drift over 10 periods: tol 1e-10 -> {d10:.2e} ({st10:?}); tol 1e-11 -> {d11:.2e} ({st11:?})");
    assert!(d10 < 5e-9, "{d10}");
    assert!(d11 < 1e-9, "{d11}");
    assert!(d11 < d10 / 3.0);
}

#[test]
fn dp54_dense_output_between_steps() {
    let mut sys = Oscillator { omega: 1.0 };
    let mut dp = DormandPrince54::new(2, Dp54Options::with_tolerances(1e-8, 1e-8)).unwrap();
    let mut max_err: f64 = 0.0;
    let mut times = Vec::new();
    let st = integrate(&mut sys, &mut dp, 0.0, &[1.0, 0.0], 10.0, 1e-3, |t, x| {
        let osc = Oscillator { omega: 1.0 };
        max_err = max_err.max(err2(x, &osc.exact(t)));
        times.push(t);
        Ok(())
    })
    .unwrap();
    println!(
        "dense output: max error {max_err:.2e} over {} records, {st:?}",
        times.len()
    );
    assert_eq!(times.len(), 10_001);
    assert!(st.steps * 20 < times.len(), "steps {}", st.steps);
    assert!(max_err < 1e-7, "{max_err}");
    for (k, &t) in times.iter().enumerate() {
        if k + 1 == times.len() {
            assert_eq!(t, 10.0);
        } else {
            assert_eq!(t, k as f64 * 1e-3);
        }
    }
    // Direct query inside and outside the last step.
    let mut dp = DormandPrince54::new(2, Dp54Options::with_tolerances(1e-9, 1e-9)).unwrap();
    Integrator::<Oscillator>::init(&mut dp, &mut sys, 0.0, &[1.0, 0.0]).unwrap();
    assert!(dp.dense_output(0.1).is_err());
    dp.step(&mut sys, 100.0).unwrap();
    let (a, b) = (dp.t_prev(), dp.t());
    assert!(b > a);
    let tm = 0.5 * (a + b);
    let y = dp.dense_output(tm).unwrap().to_vec();
    assert!(err2(&y, &sys.exact(tm)) < 1e-8);
    assert_eq!(dp.dense_output(a).unwrap(), &[1.0, 0.0]);
    let e = dp.dense_output(b + 1.0).unwrap_err();
    assert!(e.to_string().contains("dense output requested"), "{e}");
}

/// x' = c, with a hook that switches c once the step ends past 0.5.
struct Switch {
    c: f64,
    switched_at: Option<f64>,
    report: bool,
}
impl OdeSystem for Switch {
    type Error = Fail;
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, _t: f64, _x: &[f64], dxdt: &mut [f64]) -> Result<(), Fail> {
        dxdt[0] = self.c;
        Ok(())
    }
    fn after_step(&mut self, t: f64, _x: &mut [f64]) -> Result<bool, Fail> {
        if self.switched_at.is_none() && t >= 0.5 {
            self.switched_at = Some(t);
            self.c = -2.0;
            return Ok(self.report);
        }
        Ok(false)
    }
}

#[test]
fn hook_change_discards_fsal_stage() {
    let run = |report: bool| {
        let mut sys = Switch {
            c: 1.0,
            switched_at: None,
            report,
        };
        let opts = Dp54Options {
            h_init: Some(0.3),
            h_max: 0.3,
            ..Dp54Options::default()
        };
        let mut dp = DormandPrince54::new(1, opts).unwrap();
        let st = integrate(&mut sys, &mut dp, 0.0, &[0.0], 2.0, 0.25, |_, _| Ok(())).unwrap();
        let ts = sys.switched_at.unwrap();
        (dp.state()[0], ts + -2.0 * (2.0 - ts), st)
    };
    let (x, exact, st) = run(true);
    assert!((x - exact).abs() < 1e-12, "{x} vs {exact}");
    assert_eq!(st.hook_changes, 1);
    // 1 initial evaluation + 6 per attempt + 1 re-evaluation after the change.
    assert_eq!(st.rhs_evals, 1 + 6 * (st.steps + st.rejected) + 1);
    assert_eq!(st.rejected, 0);
    // Not reporting the change leaves the stale FSAL stage in use: the error
    // estimate sees the inconsistency and the step is rejected (repeatedly).
    let (_, _, stale) = run(false);
    assert!(stale.rejected > 0, "{stale:?}");
}

#[test]
fn step_limits_are_enforced() {
    let mut sys = Oscillator { omega: 1.0 };
    let opts = Dp54Options {
        max_steps: 10,
        ..Dp54Options::with_tolerances(1e-10, 1e-10)
    };
    let e = integrate(
        &mut sys,
        &mut DormandPrince54::new(2, opts).unwrap(),
        0.0,
        &[1.0, 0.0],
        100.0,
        1.0,
        |_, _| Ok(()),
    )
    .unwrap_err();
    assert!(
        matches!(e, IntegrateError::TooManySteps { max_steps: 10, .. }),
        "{e}"
    );
    let opts = Dp54Options {
        h_min: 0.5,
        ..Dp54Options::with_tolerances(1e-12, 1e-12)
    };
    let e = integrate(
        &mut sys,
        &mut DormandPrince54::new(2, opts).unwrap(),
        0.0,
        &[1.0, 0.0],
        10.0,
        1.0,
        |_, _| Ok(()),
    )
    .unwrap_err();
    match e {
        IntegrateError::StepSizeTooSmall {
            h, h_min, err_norm, ..
        } => {
            assert!(h <= h_min && h_min == 0.5);
            assert!(err_norm > 1.0);
        }
        other => panic!("{other:?}"),
    }
}
