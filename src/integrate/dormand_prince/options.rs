//! Options (tolerances, step-size limits and controller constants) of
//! [`super::DormandPrince54`].

use super::super::{invalid, InvalidParameter};

/// Options of [`DormandPrince54`](crate::integrate::DormandPrince54). Defaults follow Hairer's `DOPRI5`.
#[derive(Debug, Clone, PartialEq)]
pub struct Dp54Options {
    /// Relative tolerance (default `1e-6`).
    pub rtol: f64,
    /// Absolute tolerance (default `1e-9`).
    pub atol: f64,
    /// First step size; `None` (default) uses Hairer's starting-step heuristic.
    pub h_init: Option<f64>,
    /// Minimum step size (default `0`; the effective minimum is at least `10 ε |t|`).
    /// Proposed steps are raised to it (except a final step landing on `t_max`); a
    /// rejected step of this size ends the integration with
    /// [`IntegrateError::StepSizeTooSmall`](crate::integrate::IntegrateError::StepSizeTooSmall).
    pub h_min: f64,
    /// Maximum step size (default `+∞`).
    pub h_max: f64,
    /// Safety factor on the optimal step (default `0.9`).
    pub safety: f64,
    /// Smallest allowed step-size ratio `h_new / h` (default `0.2`).
    pub fac_min: f64,
    /// Largest allowed step-size ratio `h_new / h` (default `10`).
    pub fac_max: f64,
    /// Lund stabilisation exponent of the PI controller (default `0.04`; `0` gives the
    /// plain elementary controller).
    pub beta: f64,
    /// Maximum number of step attempts (accepted + rejected) since `init`
    /// (default `100_000`).
    pub max_steps: usize,
}

impl Default for Dp54Options {
    fn default() -> Self {
        Self {
            rtol: 1e-6,
            atol: 1e-9,
            h_init: None,
            h_min: 0.0,
            h_max: f64::INFINITY,
            safety: 0.9,
            fac_min: 0.2,
            fac_max: 10.0,
            beta: 0.04,
            max_steps: 100_000,
        }
    }
}

impl Dp54Options {
    /// Options with the given tolerances and all other fields at their defaults.
    pub fn with_tolerances(rtol: f64, atol: f64) -> Self {
        Self {
            rtol,
            atol,
            ..Self::default()
        }
    }

    pub(super) fn validate(&self) -> Result<(), InvalidParameter> {
        let nonneg = |name, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(invalid(name, v, "must be finite and non-negative"))
            }
        };
        nonneg("rtol", self.rtol)?;
        nonneg("atol", self.atol)?;
        if self.rtol == 0.0 && self.atol == 0.0 {
            return Err(invalid("atol", 0.0, "rtol and atol must not both be zero"));
        }
        if let Some(h) = self.h_init {
            if !(h.is_finite() && h > 0.0) {
                return Err(invalid("h_init", h, "must be finite and positive"));
            }
        }
        nonneg("h_min", self.h_min)?;
        if self.h_max.is_nan() || self.h_max <= 0.0 {
            return Err(invalid(
                "h_max",
                self.h_max,
                "must be positive (may be +inf)",
            ));
        }
        if self.h_min > self.h_max {
            return Err(invalid("h_min", self.h_min, "must not exceed h_max"));
        }
        if !(self.safety > 0.0 && self.safety <= 1.0) {
            return Err(invalid("safety", self.safety, "must be in (0, 1]"));
        }
        if !(self.fac_min > 0.0 && self.fac_min <= 1.0) {
            return Err(invalid("fac_min", self.fac_min, "must be in (0, 1]"));
        }
        if !(self.fac_max >= 1.0 && self.fac_max.is_finite()) {
            return Err(invalid("fac_max", self.fac_max, "must be finite and >= 1"));
        }
        if !(0.0..=0.1).contains(&self.beta) {
            return Err(invalid("beta", self.beta, "must be in [0, 0.1]"));
        }
        if self.max_steps == 0 {
            return Err(invalid("max_steps", 0.0, "must be at least 1"));
        }
        Ok(())
    }
}
