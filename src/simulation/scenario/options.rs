//! The run settings of a scenario: duration, recording interval, integrator,
//! Baumgarte parameters and formulation, checked against each other (a step must
//! divide the recording interval; a recording must fit the sample limit).

use super::MAX_SAMPLES;
use crate::compile::{pos, Ctx};
use crate::description::scenario::ScenarioSpec;
use crate::error::{Pos, Result};
use crate::formulation::FormulationKind;
use crate::simulation::{IntegratorSpec, SimulationOptions};

/// Compile the run settings of `spec`.
pub(super) fn compile_options(ctx: &Ctx, spec: &ScenarioSpec) -> Result<SimulationOptions> {
    let duration = ctx.num(&spec.duration, "duration")?;
    if duration <= 0.0 {
        return Err(ctx.err(pos(&spec.duration), "duration", "must be positive", None));
    }
    let record_dt = record_interval(ctx, spec, duration)?;
    let integrator = spec.integrator.value;
    check_integrator(ctx, integrator, pos(&spec.integrator), record_dt)?;
    let (alpha, beta, project) = baumgarte_settings(ctx, spec)?;
    let formulation = spec
        .formulation
        .as_ref()
        .map(|f| f.value)
        .unwrap_or(FormulationKind::Baumgarte);
    Ok(SimulationOptions {
        formulation,
        integrator,
        duration,
        record_dt,
        alpha,
        beta,
        project,
    })
}

/// The recording interval (default 0.01 s), at most the duration and within the
/// sample limit.
fn record_interval(ctx: &Ctx, spec: &ScenarioSpec, duration: f64) -> Result<f64> {
    let record_dt = match spec.record.as_ref().and_then(|r| r.dt.as_ref()) {
        Some(n) => {
            let v = ctx.num(n, "record")?;
            if v <= 0.0 {
                return Err(ctx.err(pos(n), "record", "dt must be positive", None));
            }
            v
        }
        None => 0.01,
    };
    let rp = spec
        .record
        .as_ref()
        .and_then(|r| r.dt.as_ref())
        .map(pos)
        .unwrap_or_else(|| pos(&spec.duration));
    if record_dt > duration {
        return Err(ctx.err(
            rp,
            "record",
            format!(
                "the recording interval {record_dt} s is longer than the duration {duration} s"
            ),
            Some(
                "choose record.dt at most the duration (a few hundred samples per run is typical)"
                    .into(),
            ),
        ));
    }
    let samples = duration / record_dt + 1.0;
    if samples > MAX_SAMPLES {
        return Err(ctx.err(
            rp,
            "record",
            format!("{duration} s recorded every {record_dt} s is {samples:.3e} samples, more than the limit of {MAX_SAMPLES:.0e}"),
            Some(format!("record less often: record.dt ≥ {:.3e} s for this duration", duration / (MAX_SAMPLES - 1.0))),
        ));
    }
    Ok(record_dt)
}

/// A fixed step must be positive and divide the recording interval; adaptive
/// tolerances must be positive and within what double precision can give.
fn check_integrator(ctx: &Ctx, integrator: IntegratorSpec, ip: Pos, record_dt: f64) -> Result<()> {
    match integrator {
        IntegratorSpec::Paper { dt } | IntegratorSpec::Rk4 { dt } => {
            if !(dt > 0.0 && dt.is_finite()) {
                return Err(ctx.err(
                    ip,
                    "integrator",
                    format!("dt must be positive, got {dt}"),
                    None,
                ));
            }
            let m = (record_dt / dt).round();
            if m < 1.0 || (record_dt - m * dt).abs() > 1e-9 * record_dt {
                return Err(ctx.err(
                    ip,
                    "integrator",
                    format!("the recording interval {record_dt} is not a multiple of dt = {dt}"),
                    Some("choose dt so that record.dt / dt is an integer".into()),
                ));
            }
        }
        IntegratorSpec::Dopri54 { rtol, atol, .. } => {
            if !(rtol > 0.0 && atol > 0.0) {
                return Err(ctx.err(ip, "integrator", "rtol and atol must be positive", None));
            }
            if !(1e-14..1.0).contains(&rtol) {
                return Err(ctx.err(
                    ip,
                    "integrator",
                    format!("rtol = {rtol:e} is outside [1e-14, 1): below 1e-14 the step control asks for more than double precision gives"),
                    Some("use rtol between 1e-12 and 1e-3".into()),
                ));
            }
        }
    }
    Ok(())
}

/// Baumgarte's α, β (default 100, 20) and whether to project after each step.
fn baumgarte_settings(ctx: &Ctx, spec: &ScenarioSpec) -> Result<(f64, f64, bool)> {
    let Some(b) = &spec.baumgarte else {
        return Ok((100.0, 20.0, false));
    };
    let or = |n: &Option<crate::description::spec::Num>, d: f64| -> Result<f64> {
        Ok(n.as_ref()
            .map(|n| ctx.num(n, "baumgarte"))
            .transpose()?
            .unwrap_or(d))
    };
    Ok((
        or(&b.alpha, 100.0)?,
        or(&b.beta, 20.0)?,
        b.project.unwrap_or(false),
    ))
}
