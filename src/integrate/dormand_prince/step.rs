//! The sections of one Dormand–Prince 5(4) step: the FSAL first stage, the trial step
//! size, the six further stages, the error estimate, and the step-size controller on
//! acceptance or rejection (Hairer, Nørsett & Wanner 1993, §II.4 and §II.5; the PI
//! controller of DOPRI5, Hairer & Wanner 1996, §IV.2).

use super::super::common::{eval, first_non_finite};
use super::super::{IntegrateError, OdeSystem};
use super::tableau::*;
use super::DormandPrince54;

/// A step size ready to be attempted.
#[derive(Debug, Clone, Copy)]
pub(super) struct Trial {
    /// Step size.
    pub(super) h: f64,
    /// End time of the step (`t_max` exactly when the step lands on it).
    pub(super) t_new: f64,
    /// Effective minimum step `max(h_min, 10 ε |t|)`.
    pub(super) h_min: f64,
}

impl DormandPrince54 {
    /// The first stage `k1 = f(t, x)`, unless it is still valid from the last step
    /// (first same as last).
    pub(super) fn first_stage<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
    ) -> Result<(), IntegrateError<S::Error>> {
        if self.k1_valid {
            return Ok(());
        }
        let t = self.t;
        eval(sys, &mut self.stats, t, &self.x, &mut self.k1)?;
        if let Some((index, value)) = first_non_finite(&self.k1) {
            return Err(IntegrateError::NonFiniteDerivative { t, index, value });
        }
        self.k1_valid = true;
        Ok(())
    }

    /// The step size proposed by the controller, else `h_init`, else Hairer's
    /// starting step.
    pub(super) fn proposed_step<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
    ) -> Result<f64, IntegrateError<S::Error>> {
        match (self.h_next, self.opts.h_init) {
            (Some(h), _) | (None, Some(h)) => Ok(h),
            (None, None) => self.initial_step(sys),
        }
    }

    /// Clamps `h` to `[h_min_eff, h_max]` and stretches or shortens it to land on
    /// `t_max` when within 1 % of it.
    ///
    /// # Errors
    /// [`IntegrateError::StepSizeTooSmall`] when the step would not advance `t`.
    pub(super) fn trial_size<E: std::error::Error>(
        &self,
        h: f64,
        t_max: f64,
        rejected_last: bool,
    ) -> Result<Trial, IntegrateError<E>> {
        let t = self.t;
        let h_min = self.opts.h_min.max(10.0 * f64::EPSILON * t.abs());
        let mut h = h.min(self.opts.h_max).max(h_min);
        let lands = t + 1.01 * h >= t_max;
        if lands {
            h = t_max - t;
        }
        if h <= 0.0 || t + h == t {
            let err_norm = if rejected_last {
                self.last_trial_err
            } else {
                0.0
            };
            return Err(IntegrateError::StepSizeTooSmall {
                t,
                h,
                h_min,
                err_norm,
            });
        }
        let t_new = if lands { t_max } else { t + h };
        Ok(Trial { h, t_new, h_min })
    }

    /// Stages 2 to 7 of the Butcher tableau; leaves the 5th-order solution in `y_new`
    /// and `k7 = f(t_new, y_new)`.
    // Indexed loops keep the Butcher-tableau formulas readable.
    #[allow(clippy::needless_range_loop)]
    pub(super) fn stages<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        trial: Trial,
    ) -> Result<(), IntegrateError<S::Error>> {
        let (t, h, n) = (self.t, trial.h, self.x.len());
        let x = &self.x;
        for i in 0..n {
            self.y[i] = x[i] + h * A21 * self.k1[i];
        }
        eval(sys, &mut self.stats, t + C2 * h, &self.y, &mut self.k2)?;
        for i in 0..n {
            self.y[i] = x[i] + h * (A31 * self.k1[i] + A32 * self.k2[i]);
        }
        eval(sys, &mut self.stats, t + C3 * h, &self.y, &mut self.k3)?;
        for i in 0..n {
            self.y[i] = x[i] + h * (A41 * self.k1[i] + A42 * self.k2[i] + A43 * self.k3[i]);
        }
        eval(sys, &mut self.stats, t + C4 * h, &self.y, &mut self.k4)?;
        for i in 0..n {
            self.y[i] = x[i]
                + h * (A51 * self.k1[i] + A52 * self.k2[i] + A53 * self.k3[i] + A54 * self.k4[i]);
        }
        eval(sys, &mut self.stats, t + C5 * h, &self.y, &mut self.k5)?;
        for i in 0..n {
            self.y[i] = x[i]
                + h * (A61 * self.k1[i]
                    + A62 * self.k2[i]
                    + A63 * self.k3[i]
                    + A64 * self.k4[i]
                    + A65 * self.k5[i]);
        }
        eval(sys, &mut self.stats, trial.t_new, &self.y, &mut self.k6)?;
        for i in 0..n {
            self.y_new[i] = x[i]
                + h * (A71 * self.k1[i]
                    + A73 * self.k3[i]
                    + A74 * self.k4[i]
                    + A75 * self.k5[i]
                    + A76 * self.k6[i]);
        }
        eval(sys, &mut self.stats, trial.t_new, &self.y_new, &mut self.k7)
    }

    /// Hairer's mixed RMS norm of the embedded error estimate `h Σ eᵢ kᵢ`, weighted by
    /// `atol + rtol · max(|x|, |y_new|)` (HNW 1993, Eq. II.4.11); NaN when the trial
    /// solution is not finite, so that the step is rejected.
    // Indexed loops keep the error weights readable.
    #[allow(clippy::needless_range_loop)]
    pub(super) fn error_norm(&self, h: f64) -> f64 {
        let (n, o) = (self.x.len(), &self.opts);
        if first_non_finite(&self.y_new).is_some() {
            return f64::NAN;
        }
        if n == 0 {
            return 0.0;
        }
        let mut s = 0.0;
        for i in 0..n {
            let e = h
                * (E1 * self.k1[i]
                    + E3 * self.k3[i]
                    + E4 * self.k4[i]
                    + E5 * self.k5[i]
                    + E6 * self.k6[i]
                    + E7 * self.k7[i]);
            let sk = o.atol + o.rtol * self.x[i].abs().max(self.y_new[i].abs());
            let q = e / sk;
            s += q * q;
        }
        (s / n as f64).sqrt()
    }

    /// Next step size after an accepted step with scaled error `err ≤ 1`: the PI
    /// controller `h · clamp(safety · err^(−α) · err_prev^β, fac_min, fac_max)` with
    /// `α = 0.2 − 0.75 β`, not above `h` right after a rejection.
    pub(super) fn accepted_step_size(&self, h: f64, err: f64, rejected_last: bool) -> f64 {
        let o = &self.opts;
        let fac11 = err.powf(0.2 - o.beta * 0.75);
        let fac = (fac11 / self.err_prev.powf(o.beta)) / o.safety;
        let fac = fac.clamp(1.0 / o.fac_max, 1.0 / o.fac_min);
        let h_new = h / fac;
        if rejected_last {
            h_new.min(h)
        } else {
            h_new
        }
    }

    /// Step size to retry with after a rejected step with scaled error `err > 1` (or
    /// NaN): the elementary controller, shrinking by at most `fac_min`.
    pub(super) fn rejected_step_size(&self, h: f64, err: f64) -> f64 {
        let o = &self.opts;
        let shrink = if err.is_finite() {
            (err.powf(0.2 - o.beta * 0.75) / o.safety).min(1.0 / o.fac_min)
        } else {
            1.0 / o.fac_min
        };
        h / shrink
    }

    /// Coefficients `r2..r5` of the continuous extension on the step just computed
    /// (HNW 1993, §II.6, as in DOPRI5's CONTD5); `r1` is set on acceptance.
    // Indexed loops keep the dense-output weights readable.
    #[allow(clippy::needless_range_loop)]
    pub(super) fn dense_coefficients(&mut self, h: f64) {
        for i in 0..self.x.len() {
            let ydiff = self.y_new[i] - self.x[i];
            let bspl = h * self.k1[i] - ydiff;
            self.r2[i] = ydiff;
            self.r3[i] = bspl;
            self.r4[i] = ydiff - h * self.k7[i] - bspl;
            self.r5[i] = h
                * (D1 * self.k1[i]
                    + D3 * self.k3[i]
                    + D4 * self.k4[i]
                    + D5 * self.k5[i]
                    + D6 * self.k6[i]
                    + D7 * self.k7[i]);
        }
    }

    /// Accepts the trial step: next step size, dense output, then `x ← y_new` and
    /// `k1 ← k7` (first same as last).
    pub(super) fn accept(&mut self, trial: Trial, err: f64, rejected_last: bool) {
        let h = trial.h;
        let h_new = self.accepted_step_size(h, err, rejected_last);
        self.err_prev = err.max(1e-4);
        self.dense_coefficients(h);
        self.r1.copy_from_slice(&self.x);
        std::mem::swap(&mut self.x, &mut self.y_new);
        std::mem::swap(&mut self.k1, &mut self.k7);
        self.k1_valid = true;
        self.dense_valid = true;
        self.t_prev = self.t;
        self.t = trial.t_new;
        self.h_last = h;
        self.h_next = Some(h_new.min(self.opts.h_max));
        self.stats.steps += 1;
        self.stats.last_h = h;
    }
}
