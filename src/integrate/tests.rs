//! Tests of behaviour shared by all integrators through the driver: accuracy on
//! closed-form solutions, error propagation, the hook, the recording grid, arguments.

use super::test_systems::*;
use super::*;

#[test]
fn exponential_decay_matches_closed_form() {
    let mut sys = Decay { lambda: 1.5 };
    let exact = (-1.5f64 * 2.0).exp();
    let (x, st) = final_state(&mut sys, &mut Rk4::new(1, 0.01).unwrap(), &[1.0], 2.0);
    assert!((x[0] - exact).abs() < 1e-9, "rk4 {}", x[0] - exact);
    assert_eq!(st.steps, 200);
    assert_eq!(st.rhs_evals, 800);
    let mut dp = DormandPrince54::new(1, Dp54Options::with_tolerances(1e-10, 1e-12)).unwrap();
    let (x, st) = final_state(&mut sys, &mut dp, &[1.0], 2.0);
    assert!((x[0] - exact).abs() < 1e-10, "dp54 {}", x[0] - exact);
    assert!(st.steps > 5 && st.steps < 200, "{st:?}");
}

#[test]
fn harmonic_oscillator_matches_closed_form() {
    let mut sys = Oscillator { omega: 2.0 };
    let t = 3.0;
    let exact = sys.exact(t);
    let (x, _) = final_state(&mut sys, &mut Rk4::new(2, 1e-3).unwrap(), &[1.0, 0.0], t);
    assert!(err2(&x, &exact) < 1e-10, "rk4 {}", err2(&x, &exact));
    let mut dp = DormandPrince54::new(2, Dp54Options::with_tolerances(1e-10, 1e-10)).unwrap();
    let (x, _) = final_state(&mut sys, &mut dp, &[1.0, 0.0], t);
    assert!(err2(&x, &exact) < 1e-8, "dp54 {}", err2(&x, &exact));
    let (x, _) = final_state(
        &mut sys,
        &mut PaperScheme::new(2, 1e-5).unwrap(),
        &[1.0, 0.0],
        t,
    );
    assert!(err2(&x, &exact) < 1e-3, "paper {}", err2(&x, &exact));
}

/// Fails when evaluated at t > t_fail.
struct Failing {
    inner: Oscillator,
    t_fail: f64,
}
impl OdeSystem for Failing {
    type Error = Fail;
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), Fail> {
        if t > self.t_fail {
            return Err(Fail(t));
        }
        self.inner.rhs(t, x, dxdt)
    }
}
impl SecondOrderSystem for Failing {
    fn n_pos(&self) -> usize {
        1
    }
}

#[test]
fn rhs_errors_propagate_with_time() {
    let integrators: Vec<AnyIntegrator> = vec![
        PaperScheme::new(2, 0.01).unwrap().into(),
        Rk4::new(2, 0.01).unwrap().into(),
        DormandPrince54::new(2, Dp54Options::default())
            .unwrap()
            .into(),
    ];
    for mut integ in integrators {
        let mut sys = Failing {
            inner: Oscillator { omega: 1.0 },
            t_fail: 0.5,
        };
        let err = integrate(&mut sys, &mut integ, 0.0, &[1.0, 0.0], 1.0, 0.1, |_, _| {
            Ok(())
        })
        .unwrap_err();
        match &err {
            IntegrateError::System { t, source } => {
                assert!(*t > 0.5 && *t < 0.75, "t = {t}");
                assert_eq!(source.0, *t);
            }
            other => panic!("unexpected {other:?}"),
        }
        let msg = err.to_string();
        assert!(msg.contains("t = 0.5"), "{msg}");
        assert!(std::error::Error::source(&err).is_some());
        // The paper scheme evaluates at the start of a step only.
        assert!(integ.t() <= 0.51 + 1e-12);
    }
}

/// Returns NaN derivatives from t >= 1 on.
struct NanAfter;
impl OdeSystem for NanAfter {
    type Error = Fail;
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, t: f64, _x: &[f64], dxdt: &mut [f64]) -> Result<(), Fail> {
        dxdt[0] = if t >= 1.0 { f64::NAN } else { 1.0 };
        Ok(())
    }
}

#[test]
fn non_finite_state_is_an_error() {
    let err = integrate(
        &mut NanAfter,
        &mut Rk4::new(1, 0.1).unwrap(),
        0.0,
        &[0.0],
        2.0,
        0.1,
        |_, _| Ok(()),
    )
    .unwrap_err();
    match err {
        IntegrateError::NonFiniteState { t, index: 0, value } => {
            assert!(value.is_nan());
            assert!((t - 1.0).abs() < 1e-9, "t = {t}");
        }
        other => panic!("{other:?}"),
    }
    let mut dp = DormandPrince54::new(1, Dp54Options::default()).unwrap();
    let err = integrate(&mut NanAfter, &mut dp, 0.0, &[0.0], 2.0, 0.1, |_, x| {
        assert!(x[0].is_finite());
        Ok(())
    })
    .unwrap_err();
    match err {
        IntegrateError::StepSizeTooSmall { t, err_norm, .. } => {
            assert!((t - 1.0).abs() < 1e-6, "t = {t}");
            assert!(err_norm.is_nan());
        }
        IntegrateError::NonFiniteDerivative { t, .. } => {
            assert!((1.0..1.0 + 1e-6).contains(&t))
        }
        other => panic!("{other:?}"),
    }
    // Non-finite initial state.
    let err = integrate(
        &mut Decay { lambda: 1.0 },
        &mut Rk4::new(1, 0.1).unwrap(),
        0.0,
        &[f64::INFINITY],
        1.0,
        0.1,
        |_, _| Ok(()),
    )
    .unwrap_err();
    assert!(matches!(err, IntegrateError::NonFiniteState { t, .. } if t == 0.0));
}

/// Rotation on the unit circle with a hook projecting back onto it.
struct Circle {
    hook_calls: usize,
    last_hook_t: f64,
}
impl OdeSystem for Circle {
    type Error = Fail;
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), Fail> {
        dxdt[0] = -x[1];
        dxdt[1] = x[0];
        Ok(())
    }
    fn after_step(&mut self, t: f64, x: &mut [f64]) -> Result<bool, Fail> {
        self.hook_calls += 1;
        assert!(t > self.last_hook_t);
        self.last_hook_t = t;
        let r = x[0].hypot(x[1]);
        x[0] /= r;
        x[1] /= r;
        Ok(true)
    }
}

/// Runs `Circle`; with `fixed`, every recording instant ends a step and so must see
/// the projected state.
fn check_hook<I: Integrator<Circle>>(mut integ: I, fixed: bool) {
    let mut sys = Circle {
        hook_calls: 0,
        last_hook_t: -1.0,
    };
    let st = integrate(&mut sys, &mut integ, 0.0, &[1.0, 0.0], 6.0, 0.6, |_, x| {
        if fixed && (x[0].hypot(x[1]) - 1.0).abs() > 1e-15 {
            return Err("off the circle".into());
        }
        Ok(())
    })
    .unwrap();
    assert_eq!(sys.hook_calls, st.steps);
    assert_eq!(st.hook_changes, st.steps);
    assert!((sys.last_hook_t - 6.0).abs() < 1e-12);
    let x = integ.state();
    assert!((x[0].hypot(x[1]) - 1.0).abs() < 1e-15);
    assert!((x[0] - 6.0f64.cos()).abs() < 0.05);
}

#[test]
fn after_step_hook_is_applied() {
    check_hook(Rk4::new(2, 0.3).unwrap(), true);
    check_hook(
        DormandPrince54::new(2, Dp54Options::with_tolerances(1e-3, 1e-3)).unwrap(),
        false,
    );
}

#[test]
fn record_grid_is_exact() {
    let mut sys = Oscillator { omega: 1.0 };
    for (t_end, expected_last) in [(1.3, 1.3), (1.32, 1.32)] {
        let mut integs: Vec<AnyIntegrator> = vec![
            Rk4::new(2, 0.01).unwrap().into(),
            PaperScheme::new(2, 0.01).unwrap().into(),
            DormandPrince54::new(2, Dp54Options::default())
                .unwrap()
                .into(),
        ];
        for integ in &mut integs {
            let mut times = Vec::new();
            integrate(&mut sys, integ, 0.3, &[1.0, 0.0], t_end, 0.05, |t, _| {
                times.push(t);
                Ok(())
            })
            .unwrap();
            let n_full = 20;
            assert_eq!(
                times.len(),
                if t_end == 1.3 { n_full + 1 } else { n_full + 2 }
            );
            for (k, &t) in times.iter().enumerate().take(n_full) {
                assert_eq!(t, 0.3 + k as f64 * 0.05);
            }
            assert_eq!(*times.last().unwrap(), expected_last);
            assert_eq!(integ.t(), t_end);
        }
    }
    // Zero-length run records t0 only.
    let mut n = 0;
    integrate(
        &mut sys,
        &mut Rk4::new(2, 0.1).unwrap(),
        1.0,
        &[1.0, 0.0],
        1.0,
        0.1,
        |t, _| {
            assert_eq!(t, 1.0);
            n += 1;
            Ok(())
        },
    )
    .unwrap();
    assert_eq!(n, 1);
}

#[test]
fn invalid_arguments_are_reported() {
    let mut sys = Oscillator { omega: 1.0 };
    let ok = |_: f64, _: &[f64]| Ok(());
    let mut rk = Rk4::new(2, 0.01).unwrap();
    let e = integrate(&mut sys, &mut rk, 0.0, &[1.0, 0.0], 1.0, 0.015, ok).unwrap_err();
    assert!(matches!(
        e,
        IntegrateError::RecordIntervalNotMultiple { .. }
    ));
    assert!(e.to_string().contains("multiple"), "{e}");
    let e = integrate(&mut sys, &mut rk, 0.0, &[1.0, 0.0], 1.0, 0.005, ok).unwrap_err();
    assert!(matches!(
        e,
        IntegrateError::RecordIntervalNotMultiple { .. }
    ));
    // 0.03 / 0.01 is not exactly 3 in floating point, but within tolerance.
    integrate(&mut sys, &mut rk, 0.0, &[1.0, 0.0], 0.3, 0.03, ok).unwrap();
    let e = integrate(&mut sys, &mut rk, 1.0, &[1.0, 0.0], 0.5, 0.1, ok).unwrap_err();
    assert!(matches!(e, IntegrateError::InvalidParameter(p) if p.name == "t_end"));
    let e = integrate(&mut sys, &mut rk, 0.0, &[1.0, 0.0], 1.0, 0.0, ok).unwrap_err();
    assert!(matches!(e, IntegrateError::InvalidParameter(p) if p.name == "record_dt"));
    let e = integrate(&mut sys, &mut rk, 0.0, &[1.0], 1.0, 0.1, ok).unwrap_err();
    assert!(matches!(
        e,
        IntegrateError::Dimension {
            expected: 2,
            found: 1,
            ..
        }
    ));
    let mut rk3 = Rk4::new(3, 0.01).unwrap();
    let e = integrate(&mut sys, &mut rk3, 0.0, &[1.0, 0.0, 0.0], 1.0, 0.1, ok).unwrap_err();
    assert!(matches!(e, IntegrateError::Dimension { .. }));
    assert!(Rk4::new(2, 0.0).is_err());
    assert!(Rk4::new(2, f64::NAN).is_err());
    assert!(PaperScheme::new(3, 0.1).is_err());
    let bad = [
        Dp54Options::with_tolerances(-1.0, 1.0),
        Dp54Options::with_tolerances(0.0, 0.0),
        Dp54Options {
            fac_min: 2.0,
            ..Default::default()
        },
        Dp54Options {
            h_init: Some(0.0),
            ..Default::default()
        },
        Dp54Options {
            h_max: f64::NAN,
            ..Default::default()
        },
        Dp54Options {
            max_steps: 0,
            ..Default::default()
        },
    ];
    for o in bad {
        assert!(DormandPrince54::new(2, o).is_err());
    }
    // Stepping before init / backwards.
    assert!(matches!(
        Integrator::<Oscillator>::step(&mut Rk4::new(2, 0.1).unwrap(), &mut sys, 1.0),
        Err(IntegrateError::NotInitialized)
    ));
    let mut dp = DormandPrince54::new(2, Dp54Options::default()).unwrap();
    Integrator::<Oscillator>::init(&mut dp, &mut sys, 0.0, &[1.0, 0.0]).unwrap();
    assert!(matches!(
        dp.step(&mut sys, 0.0),
        Err(IntegrateError::InvalidParameter(_))
    ));
    assert!(dp.step(&mut sys, f64::NAN).is_err());
}

#[test]
fn observer_errors_propagate() {
    let mut sys = Oscillator { omega: 1.0 };
    let e = integrate(
        &mut sys,
        &mut DormandPrince54::new(2, Dp54Options::default()).unwrap(),
        0.0,
        &[1.0, 0.0],
        1.0,
        0.1,
        |t, _| {
            if t > 0.45 {
                Err(format!("disk full at {t}").into())
            } else {
                Ok(())
            }
        },
    )
    .unwrap_err();
    match &e {
        IntegrateError::Observer { t, source } => {
            assert!((t - 0.5).abs() < 1e-12);
            assert!(source.to_string().contains("disk full"));
        }
        other => panic!("{other:?}"),
    }
}
