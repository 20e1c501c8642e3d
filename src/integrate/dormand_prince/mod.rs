//! Adaptive Dormand–Prince 5(4) with dense output (Dormand & Prince 1980; Hairer,
//! Nørsett & Wanner 1993, §II.4–§II.6, code DOPRI5).

mod options;
mod step;
mod tableau;
#[cfg(test)]
mod tests;

pub use options::Dp54Options;

use super::common::{axpy_into, check_dim, check_init_args, check_t_max, eval, run_hook};
use super::{
    DenseOutputError, IntegrateError, Integrator, IntegratorState, InvalidParameter, OdeSystem,
    Stats,
};

/// Adaptive explicit Runge–Kutta 5(4) of Dormand & Prince with FSAL, Hairer's mixed
/// error norm and PI step-size control, and 4th-order dense output.
///
/// The scaled error of a step is
/// `err = sqrt(1/n Σ_i (e_i / (atol + rtol · max(|x_i|, |x_new_i|)))²)`, and the step is
/// accepted when `err ≤ 1`. The new step is
/// `h · clamp(safety · err^(−0.2 + 0.75 β) · err_prev^β, fac_min, fac_max)`,
/// never larger than `h` right after a rejection and never above `h_max`.
/// A trial step producing non-finite values counts as rejected (factor `fac_min`), so
/// a system that keeps returning NaN ends in [`IntegrateError::StepSizeTooSmall`] with
/// `err_norm = NaN`; a NaN derivative at an accepted state is
/// [`IntegrateError::NonFiniteDerivative`]. The FSAL stage is reused unless
/// [`IntegratorState::invalidate_cache`] or a state-changing hook dropped it.
///
/// Global error of the 5th-order solution is 5th order in the step size (the test
/// `dp54_fifth_order` measures it with the step fixed by `h_max`).
#[derive(Debug, Clone)]
pub struct DormandPrince54 {
    opts: Dp54Options,
    t: f64,
    t_prev: f64,
    x: Vec<f64>,
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    k5: Vec<f64>,
    k6: Vec<f64>,
    k7: Vec<f64>,
    y: Vec<f64>,
    y_new: Vec<f64>,
    /// Dense output coefficients of the last step (`r1` = state at its start).
    r1: Vec<f64>,
    r2: Vec<f64>,
    r3: Vec<f64>,
    r4: Vec<f64>,
    r5: Vec<f64>,
    out: Vec<f64>,
    /// Proposed size of the next step (`None` before the first step).
    h_next: Option<f64>,
    h_last: f64,
    err_prev: f64,
    last_trial_err: f64,
    attempts: usize,
    k1_valid: bool,
    dense_valid: bool,
    initialized: bool,
    stats: Stats,
}

impl DormandPrince54 {
    /// Creates the integrator for state dimension `dim`.
    ///
    /// # Errors
    /// An option out of range (negative tolerances, `fac_min > 1`, ...).
    pub fn new(dim: usize, opts: Dp54Options) -> Result<Self, InvalidParameter> {
        opts.validate()?;
        let v = || vec![0.0; dim];
        Ok(Self {
            opts,
            t: 0.0,
            t_prev: 0.0,
            x: v(),
            k1: v(),
            k2: v(),
            k3: v(),
            k4: v(),
            k5: v(),
            k6: v(),
            k7: v(),
            y: v(),
            y_new: v(),
            r1: v(),
            r2: v(),
            r3: v(),
            r4: v(),
            r5: v(),
            out: v(),
            h_next: None,
            h_last: 0.0,
            err_prev: 1e-4,
            last_trial_err: 0.0,
            attempts: 0,
            k1_valid: false,
            dense_valid: false,
            initialized: false,
            stats: Stats::default(),
        })
    }

    /// The options in use.
    pub fn options(&self) -> &Dp54Options {
        &self.opts
    }

    /// Replaces the options (takes effect at the next step; the step-size history is
    /// kept unless `h_init` changes, which restarts from it).
    ///
    /// # Errors
    /// An option out of range; the old options are kept then.
    pub fn set_options(&mut self, opts: Dp54Options) -> Result<(), InvalidParameter> {
        opts.validate()?;
        if opts.h_init != self.opts.h_init {
            self.h_next = None;
        }
        self.opts = opts;
        Ok(())
    }

    /// Size proposed for the next step (`None` before the first step after `init`).
    pub fn next_step_size(&self) -> Option<f64> {
        self.h_next
    }

    /// Hairer's weighted RMS norm of `v` with weights from `x`.
    fn norm(&self, v: &[f64], x: &[f64]) -> f64 {
        let n = v.len();
        if n == 0 {
            return 0.0;
        }
        let (rtol, atol) = (self.opts.rtol, self.opts.atol);
        let s: f64 = v
            .iter()
            .zip(x)
            .map(|(&vi, &xi)| {
                let q = vi / (atol + rtol * xi.abs());
                q * q
            })
            .sum();
        (s / n as f64).sqrt()
    }

    /// Hairer's starting step (HINIT), using `k1 = f(t, x)`; 1 extra rhs evaluation.
    fn initial_step<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
    ) -> Result<f64, IntegrateError<S::Error>> {
        let d0 = self.norm(&self.x, &self.x);
        let d1 = self.norm(&self.k1, &self.x);
        let mut h0 = if d0 < 1e-10 || d1 < 1e-10 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        h0 = h0.min(self.opts.h_max);
        axpy_into(&mut self.y, &self.x, h0, &self.k1);
        eval(sys, &mut self.stats, self.t + h0, &self.y, &mut self.k2)?;
        for i in 0..self.x.len() {
            self.y[i] = self.k2[i] - self.k1[i];
        }
        let d2 = self.norm(&self.y, &self.x) / h0;
        let dmax = d1.max(d2);
        let h1 = if !dmax.is_finite() {
            h0 * 1e-3
        } else if dmax <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / dmax).powf(0.2)
        };
        Ok((100.0 * h0).min(h1).min(self.opts.h_max))
    }
}

impl IntegratorState for DormandPrince54 {
    fn dim(&self) -> usize {
        self.x.len()
    }
    fn t(&self) -> f64 {
        self.t
    }
    fn t_prev(&self) -> f64 {
        self.t_prev
    }
    fn state(&self) -> &[f64] {
        &self.x
    }
    fn stats(&self) -> Stats {
        self.stats
    }
    fn fixed_step(&self) -> Option<f64> {
        None
    }
    fn is_initialized(&self) -> bool {
        self.initialized
    }
    fn invalidate_cache(&mut self) {
        self.k1_valid = false;
        self.dense_valid = false;
    }
    fn dense_output(&mut self, t: f64) -> Result<&[f64], DenseOutputError> {
        if t == self.t {
            self.out.copy_from_slice(&self.x);
            return Ok(&self.out);
        }
        let h = self.h_last;
        // Tolerate rounding in t: a few ulps of t or 1e-12 of the step.
        let slack = (1e-12 * h).max(4.0 * f64::EPSILON * self.t.abs());
        let inside = t >= self.t_prev - slack && t <= self.t + slack;
        if !(self.dense_valid && inside) {
            return Err(DenseOutputError {
                t,
                t_prev: self.t_prev,
                t_cur: self.t,
                available: if self.dense_valid {
                    "[t_prev, t_cur]"
                } else {
                    "t_cur only (no step taken yet, or the after_step hook changed the state)"
                },
            });
        }
        let theta = ((t - self.t_prev) / h).clamp(0.0, 1.0);
        let theta1 = 1.0 - theta;
        for i in 0..self.out.len() {
            self.out[i] = self.r1[i]
                + theta
                    * (self.r2[i]
                        + theta1 * (self.r3[i] + theta * (self.r4[i] + theta1 * self.r5[i])));
        }
        Ok(&self.out)
    }
}

impl<S: OdeSystem + ?Sized> Integrator<S> for DormandPrince54 {
    fn init(&mut self, sys: &mut S, t0: f64, x0: &[f64]) -> Result<(), IntegrateError<S::Error>> {
        check_init_args(sys, self.x.len(), t0, x0)?;
        self.x.copy_from_slice(x0);
        self.t = t0;
        self.t_prev = t0;
        self.h_next = None;
        self.h_last = 0.0;
        self.err_prev = 1e-4;
        self.attempts = 0;
        self.k1_valid = false;
        self.dense_valid = false;
        self.stats = Stats::default();
        self.initialized = true;
        Ok(())
    }

    fn step(&mut self, sys: &mut S, t_max: f64) -> Result<(), IntegrateError<S::Error>> {
        if !self.initialized {
            return Err(IntegrateError::NotInitialized);
        }
        check_dim("system dimension", self.x.len(), sys.dim())?;
        check_t_max(self.t, t_max)?;
        self.first_stage(sys)?;
        let mut h = self.proposed_step(sys)?;
        let mut rejected_last = false;
        loop {
            if self.attempts >= self.opts.max_steps {
                return Err(IntegrateError::TooManySteps {
                    t: self.t,
                    max_steps: self.opts.max_steps,
                });
            }
            let trial = self.trial_size(h, t_max, rejected_last)?;
            self.attempts += 1;
            self.stages(sys, trial)?;
            let err = self.error_norm(trial.h);
            self.last_trial_err = err;
            if err <= 1.0 {
                self.accept(trial, err, rejected_last);
                return Ok(());
            }
            self.stats.rejected += 1;
            if trial.h <= trial.h_min {
                return Err(IntegrateError::StepSizeTooSmall {
                    t: self.t,
                    h: trial.h,
                    h_min: trial.h_min,
                    err_norm: err,
                });
            }
            rejected_last = true;
            h = self.rejected_step_size(trial.h, err);
        }
    }

    fn apply_after_step(&mut self, sys: &mut S) -> Result<bool, IntegrateError<S::Error>> {
        if !self.initialized {
            return Err(IntegrateError::NotInitialized);
        }
        let changed = run_hook(sys, &mut self.stats, self.t, &mut self.x)?;
        if changed {
            self.invalidate_cache();
        }
        Ok(changed)
    }
}
