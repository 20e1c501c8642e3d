//! The paper's §5.3 metrics of a controlled run (`metrics.json`).

use super::{Run, Scenario};
use crate::error::{Error, Result};

/// The metrics of §5.3 for a controlled run: kinetic energy and power means,
/// tracking error (RMS and max, positions and angles separately), time beyond a
/// structural limit, peak forces, sample entropy of each q_i over the whole run
/// (SampEn(2, 0.2σ) on 1000 equally spaced samples, as in the paper) and its
/// cumulative curve on prefixes 100, 200, …, 1000.
pub fn compute_metrics(scn: &Scenario, run: &Run) -> Result<serde_json::Value> {
    use crate::analysis::metrics::*;
    let merr = |e: MetricsError| Error::numerical("metrics", e.to_string(), vec![], None);
    let tr = &run.trajectory;
    let Some(c) = &run.control else {
        return Ok(serde_json::Value::Null);
    };
    let model = &scn.model;
    let names = model.coordinate_names();
    let mut te = RunningMean::new();
    let mut pm = RunningMean::new();
    let mask: Vec<bool> = model.outputs.iter().map(|o| o.is_angle).collect();
    let mut track = TrackingError::new(mask).map_err(merr)?;
    let lo: Vec<f64> = model
        .coordinates
        .iter()
        .map(|c| c.limits.map_or(f64::NEG_INFINITY, |l| l.0))
        .collect();
    let hi: Vec<f64> = model
        .coordinates
        .iter()
        .map(|c| c.limits.map_or(f64::INFINITY, |l| l.1))
        .collect();
    let mut lim = LimitTime::new(lo, hi).map_err(merr)?;
    let mut peak = PeakTracker::new(model.nq()).map_err(merr)?;
    let mut err = vec![0.0; model.nz()];
    for i in 0..tr.t.len() {
        let t = tr.t[i];
        te.push(t, tr.kinetic[i]).map_err(merr)?;
        pm.push(t, c.power[i]).map_err(merr)?;
        for j in 0..model.nz() {
            err[j] = c.z[i][j] - c.z_d[i][j];
        }
        track.push(t, &err).map_err(merr)?;
        lim.push(t, &tr.q[i]).map_err(merr)?;
        peak.push(&c.p[i]).map_err(merr)?;
    }
    let ts = track.summary();
    let mut sampen = serde_json::Map::new();
    let mut cumulative = serde_json::Map::new();
    let mut at_limit = serde_json::Map::new();
    let mut peaks = serde_json::Map::new();
    for (i, n) in names.iter().enumerate() {
        let x: Vec<f64> = tr.q.iter().map(|q| q[i]).collect();
        let xs = resample_uniform(&tr.t, &x, 1000).map_err(merr)?;
        sampen.insert(n.clone(), sample_entropy_default(&xs).ok().into());
        let cum = cumulative_sample_entropy(&xs, 2, 0.2, 100, 100)
            .map(|v| {
                v.into_iter()
                    .map(|(len, r)| serde_json::json!([len, r.ok()]))
                    .collect::<Vec<_>>()
            })
            .unwrap_or_default();
        cumulative.insert(n.clone(), cum.into());
        if model.coordinates[i].limits.is_some() {
            at_limit.insert(n.clone(), lim.time_beyond()[i].into());
        }
        peaks.insert(n.clone(), peak.peaks()[i].into());
    }
    Ok(serde_json::json!({
        "controller": c.controller,
        "scenario": scn.name,
        "duration": tr.t.last(),
        "kinetic_energy_mean": te.mean(),
        "power_mean": pm.mean(),
        "energy_input": pm.integral(),
        "tracking_error_rms": {"position": ts.as_ref().map(|s| s.position_rms_time_weighted), "angle": ts.as_ref().map(|s| s.angle_rms_time_weighted)},
        "tracking_error_max": {"position": ts.as_ref().map(|s| s.position_max), "angle": ts.as_ref().map(|s| s.angle_max)},
        "time_at_limit": at_limit,
        "time_at_any_limit": lim.any_time_beyond(),
        "sample_entropy": sampen,
        "cumulative_sample_entropy": cumulative,
        "peak_force": peaks,
        "controller_chart_transitions": c.chart_transitions,
        "hydraulics": crate::hydraulics::record::hydraulic_metrics(model, &tr.t, &c.p, &tr.qdot, &c.clamp),
    }))
}
