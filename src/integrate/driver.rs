//! The driver: integrate over an interval and record on a fixed grid.

use super::fixed_step::LAND_TOL;
use super::{
    invalid, IntegrateError, Integrator, InvalidParameter, ObserverError, OdeSystem, Stats,
};

/// The recording instants `t0 + k·record_dt` (k ≥ 1) up to `t_end`, the last one being
/// `t_end` exactly.
#[derive(Debug, Clone)]
struct RecordGrid {
    t0: f64,
    dt: f64,
    t_end: f64,
    n_full: u64,
    k: u64,
    extra: bool,
}

impl RecordGrid {
    fn new(t0: f64, t_end: f64, dt: f64) -> Result<Self, InvalidParameter> {
        let ratio = (t_end - t0) / dt;
        if ratio.is_nan() || ratio > 1e12 {
            return Err(invalid(
                "record_dt",
                dt,
                "gives more than 1e12 recording instants",
            ));
        }
        let n_full = (ratio + LAND_TOL).floor() as u64;
        let last = t0 + n_full as f64 * dt;
        Ok(Self {
            t0,
            dt,
            t_end,
            n_full,
            k: 0,
            extra: t_end - last > LAND_TOL * dt,
        })
    }

    fn next_time(&mut self) -> Option<f64> {
        if self.k < self.n_full {
            self.k += 1;
            if self.k == self.n_full && !self.extra {
                Some(self.t_end)
            } else {
                Some(self.t0 + self.k as f64 * self.dt)
            }
        } else if self.extra {
            self.extra = false;
            Some(self.t_end)
        } else {
            None
        }
    }
}

fn observe<S, E, F>(
    observer: &mut F,
    sys: &mut S,
    t: f64,
    x: &[f64],
) -> Result<(), IntegrateError<E>>
where
    S: ?Sized,
    E: std::error::Error + 'static,
    F: FnMut(&mut S, f64, &[f64]) -> Result<(), ObserverError>,
{
    observer(sys, t, x).map_err(|source| IntegrateError::Observer { t, source })
}

/// Integrates `sys` from `(t0, x0)` to `t_end` with `integ` (re-initialised here),
/// calling `observer(t, x)` at exactly `t0, t0 + record_dt, t0 + 2·record_dt, …` and at
/// `t_end` (which is also recorded when `t_end − t0` is not a multiple of `record_dt`).
/// The recorded times are computed as `t0 + k·record_dt`, so they do not drift.
///
/// * Fixed-step integrators ([`IntegratorState::fixed_step`](crate::integrate::IntegratorState::fixed_step) is `Some(dt)`): `record_dt`
///   must be an integer multiple of `dt` (within `1e-9` relative); steps land exactly
///   on the recording instants, and the last step is shortened if `t_end − t0` is not a
///   multiple of `dt`.
/// * Adaptive integrators take their own steps towards `t_end`; recording instants
///   inside a step are filled from the dense output, so the recording rate is
///   independent of the step sizes.
///
/// After every accepted step [`Integrator::apply_after_step`] runs the system's
/// [`OdeSystem::after_step`] hook. Recording instants strictly inside a step are taken
/// from the step's own trajectory (before the hook); an instant that coincides with the
/// end of a step sees the state after the hook.
///
/// Returns the integrator's [`Stats`].
///
/// # Errors
/// * [`IntegrateError::InvalidParameter`]: non-finite `t0`/`t_end`, `t_end < t0`,
///   `record_dt` not finite and positive, or more than 1e12 recording instants;
/// * [`IntegrateError::RecordIntervalNotMultiple`] (fixed-step integrators);
/// * everything [`Integrator::init`], [`Integrator::step`] and
///   [`Integrator::apply_after_step`] can return, such as [`IntegrateError::System`]
///   with the time of the failing evaluation;
/// * [`IntegrateError::Observer`] with the recording time if the observer fails.
pub fn integrate<S, I, F>(
    sys: &mut S,
    integ: &mut I,
    t0: f64,
    x0: &[f64],
    t_end: f64,
    record_dt: f64,
    mut observer: F,
) -> Result<Stats, IntegrateError<S::Error>>
where
    S: OdeSystem + ?Sized,
    I: Integrator<S> + ?Sized,
    F: FnMut(f64, &[f64]) -> Result<(), ObserverError>,
{
    integrate_with(sys, integ, t0, x0, t_end, record_dt, |_, t, x| {
        observer(t, x)
    })
}

/// As [`integrate`], but the observer also receives the system, so that it can map
/// the state to physical quantities with the system's current mode (e.g. the chart
/// of an operational-space formulation): `observer(sys, t, x)`.
pub fn integrate_with<S, I, F>(
    sys: &mut S,
    integ: &mut I,
    t0: f64,
    x0: &[f64],
    t_end: f64,
    record_dt: f64,
    mut observer: F,
) -> Result<Stats, IntegrateError<S::Error>>
where
    S: OdeSystem + ?Sized,
    I: Integrator<S> + ?Sized,
    F: FnMut(&mut S, f64, &[f64]) -> Result<(), ObserverError>,
{
    if !t0.is_finite() {
        return Err(invalid("t0", t0, "must be finite").into());
    }
    if !(t_end.is_finite() && t_end >= t0) {
        return Err(invalid("t_end", t_end, "must be finite and not less than t0").into());
    }
    if !(record_dt.is_finite() && record_dt > 0.0) {
        return Err(invalid("record_dt", record_dt, "must be finite and positive").into());
    }
    if let Some(dt) = integ.fixed_step() {
        let m = (record_dt / dt).round();
        if m < 1.0 || (record_dt - m * dt).abs() > LAND_TOL * record_dt {
            return Err(IntegrateError::RecordIntervalNotMultiple { record_dt, dt });
        }
    }
    let mut grid = RecordGrid::new(t0, t_end, record_dt)?;
    integ.init(sys, t0, x0)?;
    observe(&mut observer, sys, t0, integ.state())?;
    if integ.fixed_step().is_some() {
        while let Some(tg) = grid.next_time() {
            while integ.t() < tg {
                integ.step(sys, tg)?;
                integ.apply_after_step(sys)?;
            }
            observe(&mut observer, sys, tg, integ.state())?;
        }
    } else {
        let mut next = grid.next_time();
        while integ.t() < t_end {
            integ.step(sys, t_end)?;
            let t_cur = integ.t();
            while let Some(tg) = next {
                if tg >= t_cur {
                    break;
                }
                let x = integ.dense_output(tg)?;
                observe(&mut observer, sys, tg, x)?;
                next = grid.next_time();
            }
            integ.apply_after_step(sys)?;
            if next == Some(t_cur) {
                observe(&mut observer, sys, t_cur, integ.state())?;
                next = grid.next_time();
            }
        }
    }
    Ok(integ.stats())
}
