//! Checks and evaluation helpers shared by the integrators.

use super::{invalid, IntegrateError, OdeSystem, Stats};

pub(super) fn first_non_finite(x: &[f64]) -> Option<(usize, f64)> {
    x.iter()
        .enumerate()
        .find(|(_, v)| !v.is_finite())
        .map(|(i, &v)| (i, v))
}

pub(super) fn check_state<E: std::error::Error>(
    t: f64,
    x: &[f64],
) -> Result<(), IntegrateError<E>> {
    match first_non_finite(x) {
        Some((index, value)) => Err(IntegrateError::NonFiniteState { t, index, value }),
        None => Ok(()),
    }
}

pub(super) fn eval<S: OdeSystem + ?Sized>(
    sys: &mut S,
    stats: &mut Stats,
    t: f64,
    x: &[f64],
    dxdt: &mut [f64],
) -> Result<(), IntegrateError<S::Error>> {
    stats.rhs_evals += 1;
    sys.rhs(t, x, dxdt)
        .map_err(|source| IntegrateError::System { t, source })
}

pub(super) fn check_dim<E: std::error::Error>(
    what: &'static str,
    expected: usize,
    found: usize,
) -> Result<(), IntegrateError<E>> {
    if expected == found {
        Ok(())
    } else {
        Err(IntegrateError::Dimension {
            what,
            expected,
            found,
        })
    }
}

pub(super) fn check_init_args<S: OdeSystem + ?Sized>(
    sys: &S,
    dim: usize,
    t0: f64,
    x0: &[f64],
) -> Result<(), IntegrateError<S::Error>> {
    check_dim("system dimension", dim, sys.dim())?;
    check_dim("initial state length", dim, x0.len())?;
    if !t0.is_finite() {
        return Err(invalid("t0", t0, "must be finite").into());
    }
    check_state(t0, x0)
}

pub(super) fn check_t_max<E: std::error::Error>(
    t: f64,
    t_max: f64,
) -> Result<(), IntegrateError<E>> {
    // Also rejects NaN.
    if t_max > t {
        Ok(())
    } else {
        Err(invalid("t_max", t_max, "must be greater than the current time").into())
    }
}

/// Runs the hook, checks the result, counts changes.
pub(super) fn run_hook<S: OdeSystem + ?Sized>(
    sys: &mut S,
    stats: &mut Stats,
    t: f64,
    x: &mut [f64],
) -> Result<bool, IntegrateError<S::Error>> {
    let changed = sys
        .after_step(t, x)
        .map_err(|source| IntegrateError::System { t, source })?;
    if changed {
        stats.hook_changes += 1;
        check_state(t, x)?;
    }
    Ok(changed)
}

/// `out = x + a k`.
pub(super) fn axpy_into(out: &mut [f64], x: &[f64], a: f64, k: &[f64]) {
    for ((o, &xi), &ki) in out.iter_mut().zip(x).zip(k) {
        *o = xi + a * ki;
    }
}
