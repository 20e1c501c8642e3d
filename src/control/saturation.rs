//! Actuator saturation of a controller's command by the declared hydraulic limits
//! (docs/format.md "Hydraulic saturation", docs/equations.md "Actuator
//! saturation").
//!
//! For each hydraulic actuator with limits, the commanded generalized force P (N
//! for a cylinder, N m for a motor) at the rate ℓ̇ (m/s, rad/s) is scaled by the
//! clamp ratio r = min(r_p, r_Q) ∈ (0, 1]:
//!
//! - pressure (relief valve): r_p = min(1, p_max A / |P|) with A the area of the
//!   chamber that carries P (cap area when extending, annulus when retracting,
//!   V_g / 2π for a motor), so |r P| ≤ p_max A;
//! - flow (pump / valve): when the actuator moves faster than its flow-limited
//!   rate ℓ̇_max = Q_max / A(ℓ̇) and P drives it in that direction (P ℓ̇ > 0),
//!   r_Q = ℓ̇_max / |ℓ̇|: the valve passes at most Q_max, so the hydraulic power
//!   it delivers is capped at p Q_max, i.e. |r P ℓ̇| ≤ |P| ℓ̇_max. Otherwise r_Q = 1.
//!
//! r is a continuous function of the state and of P (r_Q → 1 as |ℓ̇| → ℓ̇_max,
//! and the scaled force r P → 0 as P ℓ̇ → 0), so a fixed-step or adaptive ODE
//! integrator sees a deterministic, Lipschitz right-hand side. The per-step path
//! allocates nothing.

use super::{ControlState, Controller};
use crate::dynamics::Dynamics;
use crate::error::Result;
use crate::hydraulics::Hydraulic;
use crate::model::data::Data;
use crate::model::Model;
use nalgebra::DVector;

/// The clamp ratio r ∈ (0, 1] of a commanded force `force` at rate `rate` for the
/// actuator `h` (module docs). 1 when nothing limits it.
pub fn clamp_ratio(h: &Hydraulic, force: f64, rate: f64) -> f64 {
    let mut r: f64 = 1.0;
    if let Some(fmax) = h.force_limit(force) {
        if force.abs() > fmax {
            r = fmax / force.abs();
        }
    }
    if let Some(vmax) = h.rate_limit(rate) {
        if force * rate > 0.0 && rate.abs() > vmax {
            r = r.min(vmax / rate.abs());
        }
    }
    r
}

/// A controller whose command is limited by the hydraulic actuators' pressure and
/// flow limits.
pub struct Saturated<'a> {
    inner: Box<dyn Controller + 'a>,
    limited: Vec<Hydraulic>,
    ratio: Vec<f64>,
}

impl<'a> Saturated<'a> {
    /// Wrap `inner`; the actuators of `model` with a pressure or flow limit are
    /// enforced.
    pub fn new(model: &Model, inner: Box<dyn Controller + 'a>) -> Self {
        let limited = model
            .hydraulics
            .iter()
            .filter(|h| h.pressure_limit.is_some() || h.flow_limit.is_some())
            .cloned()
            .collect();
        Saturated {
            inner,
            limited,
            ratio: vec![1.0; model.nq()],
        }
    }

    /// Whether any actuator of `model` declares a limit (wrapping is then useful).
    pub fn applies_to(model: &Model) -> bool {
        model
            .hydraulics
            .iter()
            .any(|h| h.pressure_limit.is_some() || h.flow_limit.is_some())
    }
}

impl Controller for Saturated<'_> {
    fn control(
        &mut self,
        model: &Model,
        t: f64,
        q: &[f64],
        qdot: &[f64],
        data: &Data,
        dynamics: &Dynamics,
        out: &mut DVector<f64>,
    ) -> Result<()> {
        self.inner.control(model, t, q, qdot, data, dynamics, out)?;
        for h in &self.limited {
            let c = h.coord.0;
            let r = clamp_ratio(h, out[c], qdot[c]);
            self.ratio[c] = r;
            if r < 1.0 {
                out[c] *= r;
            }
        }
        Ok(())
    }

    fn after_step(&mut self, model: &Model, q: &[f64]) -> Result<bool> {
        self.inner.after_step(model, q)
    }

    fn state(&self) -> &ControlState {
        self.inner.state()
    }

    fn name(&self) -> &'static str {
        self.inner.name()
    }

    fn clamp_ratios(&self) -> &[f64] {
        &self.ratio
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydraulics::tests::cyl;

    #[test]
    fn pressure_clamp_by_chamber_area() {
        let h = cyl();
        let cap = std::f64::consts::PI * 0.01 / 4.0;
        let ann = std::f64::consts::PI * (0.01 - 0.0036) / 4.0;
        // 2 × the cap-side limit, at rest: halved.
        let f = 2.0 * 30e6 * cap;
        assert!((clamp_ratio(&h, f, 0.0) - 0.5).abs() < 1e-15);
        // Retracting 3 × the annulus limit: a third (the annulus, not the cap).
        let f = -3.0 * 30e6 * ann;
        assert!((clamp_ratio(&h, f, 0.0) - 1.0 / 3.0).abs() < 1e-15);
        // Below the limit: untouched.
        assert_eq!(clamp_ratio(&h, 0.9 * 30e6 * cap, 0.0), 1.0);
    }

    #[test]
    fn flow_clamp_only_when_driving_beyond_the_flow_limited_rate() {
        let h = cyl();
        let cap = std::f64::consts::PI * 0.01 / 4.0;
        let vmax = 2e-3 / cap; // 0.2546 m/s extending
                               // Driving outward at 2 vmax: half the force.
        assert!((clamp_ratio(&h, 1e3, 2.0 * vmax) - 0.5).abs() < 1e-12);
        // Braking (force against the motion): no flow clamp.
        assert_eq!(clamp_ratio(&h, -1e3, 2.0 * vmax), 1.0);
        // Below the flow-limited rate: none.
        assert_eq!(clamp_ratio(&h, 1e3, 0.99 * vmax), 1.0);
        // Continuous at the rate limit.
        assert!((clamp_ratio(&h, 1e3, vmax * (1.0 + 1e-9)) - 1.0).abs() < 1e-8);
        // Both: the smaller ratio.
        let f = 4.0 * 30e6 * cap;
        assert!((clamp_ratio(&h, f, 2.0 * vmax) - 0.25).abs() < 1e-12);
    }
}
