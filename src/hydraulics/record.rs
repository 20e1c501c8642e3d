//! Per-actuator hydraulic quantities of a recorded run: `trajectory.csv` columns
//! (pressure, flow, hydraulic power per actuator) and the metrics (peak pressure,
//! time at the pressure limit, peak flow, time at the flow limit, hydraulic energy).

use crate::model::Model;

/// Per actuator: `peak_pressure` (Pa), `time_at_pressure_limit` (s, samples at or
/// above the limit, each standing for its recording interval), `peak_flow`
/// (m³/s), `time_at_flow_limit` (s), `energy` (J, ∫ max(P q̇, 0) dt by the
/// trapezoidal rule: the energy the hydraulics delivered), `time_saturated` (s,
/// samples whose clamp ratio in `clamp` is below 1, see
/// [`crate::control::saturation`]; 0 when the run was not saturated).
pub fn hydraulic_metrics(
    model: &Model,
    t: &[f64],
    p: &[Vec<f64>],
    qdot: &[Vec<f64>],
    clamp: &[Vec<f64>],
) -> serde_json::Value {
    let mut out = serde_json::Map::new();
    let n = t.len().min(p.len()).min(qdot.len());
    let dt = |i: usize| interval(&t[..n], i);
    for h in &model.hydraulics {
        let c = h.coord.0;
        let (mut peak_p, mut peak_q, mut t_p, mut t_q, mut energy, mut t_s) =
            (0.0f64, 0.0f64, 0.0, 0.0, 0.0, 0.0);
        for i in 0..n {
            if clamp
                .get(i)
                .and_then(|r| r.get(c))
                .is_some_and(|&r| r < 1.0)
            {
                t_s += dt(i);
            }
            let (pr, q) = (h.pressure(p[i][c]).0, h.flow(qdot[i][c]));
            peak_p = peak_p.max(pr);
            peak_q = peak_q.max(q);
            if h.pressure_limit.is_some_and(|l| pr >= l) {
                t_p += dt(i);
            }
            if h.flow_limit.is_some_and(|l| q >= l) {
                t_q += dt(i);
            }
            if i + 1 < n {
                let w0 = super::hydraulic_power(p[i][c], qdot[i][c]).max(0.0);
                let w1 = super::hydraulic_power(p[i + 1][c], qdot[i + 1][c]).max(0.0);
                energy += 0.5 * (w0 + w1) * (t[i + 1] - t[i]);
            }
        }
        out.insert(
            model.coordinates[c].name.clone(),
            serde_json::json!({
                "peak_pressure": peak_p,
                "pressure_limit": h.pressure_limit,
                "time_at_pressure_limit": t_p,
                "peak_flow": peak_q,
                "flow_limit": h.flow_limit,
                "time_at_flow_limit": t_q,
                "energy": energy,
                "time_saturated": t_s,
            }),
        );
    }
    serde_json::Value::Object(out)
}

/// Per hydraulic actuator, the time (s) its command was clamped by saturation
/// (`summary.json`'s `time_saturated`; the same figure as in
/// [`hydraulic_metrics`]).
pub fn time_saturated(model: &Model, t: &[f64], clamp: &[Vec<f64>]) -> serde_json::Value {
    let mut out = serde_json::Map::new();
    for h in &model.hydraulics {
        let c = h.coord.0;
        let mut ts = 0.0;
        for i in 0..t.len().min(clamp.len()) {
            if clamp[i].get(c).is_some_and(|&r| r < 1.0) {
                ts += interval(t, i);
            }
        }
        out.insert(model.coordinates[c].name.clone(), serde_json::json!(ts));
    }
    serde_json::Value::Object(out)
}

/// The recording interval sample `i` stands for: t[i+1] − t[i], the last one the
/// interval before it.
fn interval(t: &[f64], i: usize) -> f64 {
    let n = t.len();
    if n < 2 {
        0.0
    } else if i + 1 < n {
        t[i + 1] - t[i]
    } else {
        t[i] - t[i - 1]
    }
}
