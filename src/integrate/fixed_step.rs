//! Clock and bookkeeping shared by the fixed-step integrators ([`super::PaperScheme`],
//! [`super::Rk4`]).

use super::common::{check_dim, check_init_args, check_state, check_t_max};
use super::{invalid, DenseOutputError, IntegrateError, InvalidParameter, OdeSystem, Stats};

/// Relative tolerance with which steps land on a target time.
pub(super) const LAND_TOL: f64 = 1e-9;

/// Fixed-step clock: the step to take from `t` towards `t_max` and whether it lands
/// on `t_max` exactly.
pub(super) fn fixed_h(t: f64, dt: f64, t_max: f64) -> (f64, bool) {
    let rem = t_max - t;
    if rem <= dt * (1.0 + LAND_TOL) {
        (rem, true)
    } else {
        (dt, false)
    }
}

pub(super) fn check_dt(dt: f64) -> Result<f64, InvalidParameter> {
    if dt.is_finite() && dt > 0.0 {
        Ok(dt)
    } else {
        Err(invalid("dt", dt, "must be finite and positive"))
    }
}

/// Common bookkeeping of the fixed-step integrators.
#[derive(Debug, Clone)]
pub(super) struct FixedCore {
    pub(super) dt: f64,
    pub(super) t: f64,
    pub(super) t_prev: f64,
    pub(super) x: Vec<f64>,
    pub(super) out: Vec<f64>,
    pub(super) stats: Stats,
    pub(super) initialized: bool,
}

impl FixedCore {
    pub(super) fn new(dim: usize, dt: f64) -> Result<Self, InvalidParameter> {
        Ok(Self {
            dt: check_dt(dt)?,
            t: 0.0,
            t_prev: 0.0,
            x: vec![0.0; dim],
            out: vec![0.0; dim],
            stats: Stats::default(),
            initialized: false,
        })
    }

    pub(super) fn init<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &S,
        t0: f64,
        x0: &[f64],
    ) -> Result<(), IntegrateError<S::Error>> {
        check_init_args(sys, self.x.len(), t0, x0)?;
        self.x.copy_from_slice(x0);
        self.t = t0;
        self.t_prev = t0;
        self.stats = Stats::default();
        self.initialized = true;
        Ok(())
    }

    /// Checks before a step; returns `(h, lands)`.
    pub(super) fn begin_step<S: OdeSystem + ?Sized>(
        &self,
        sys: &S,
        t_max: f64,
    ) -> Result<(f64, bool), IntegrateError<S::Error>> {
        if !self.initialized {
            return Err(IntegrateError::NotInitialized);
        }
        check_dim("system dimension", self.x.len(), sys.dim())?;
        check_t_max(self.t, t_max)?;
        Ok(fixed_h(self.t, self.dt, t_max))
    }

    pub(super) fn end_step<E: std::error::Error>(
        &mut self,
        h: f64,
        lands: bool,
        t_max: f64,
    ) -> Result<(), IntegrateError<E>> {
        let t_new = if lands { t_max } else { self.t + h };
        check_state(t_new, &self.x)?;
        self.t_prev = self.t;
        self.t = t_new;
        self.stats.steps += 1;
        self.stats.last_h = h;
        Ok(())
    }

    pub(super) fn dense_output(&mut self, t: f64) -> Result<&[f64], DenseOutputError> {
        if t == self.t {
            self.out.copy_from_slice(&self.x);
            Ok(&self.out)
        } else {
            Err(DenseOutputError {
                t,
                t_prev: self.t_prev,
                t_cur: self.t,
                available: "the current time t_cur (fixed-step integrator without dense output)",
            })
        }
    }
}

macro_rules! fixed_state_impl {
    ($ty:ty) => {
        impl IntegratorState for $ty {
            fn dim(&self) -> usize {
                self.core.x.len()
            }
            fn t(&self) -> f64 {
                self.core.t
            }
            fn t_prev(&self) -> f64 {
                self.core.t_prev
            }
            fn state(&self) -> &[f64] {
                &self.core.x
            }
            fn stats(&self) -> Stats {
                self.core.stats
            }
            fn fixed_step(&self) -> Option<f64> {
                Some(self.core.dt)
            }
            fn is_initialized(&self) -> bool {
                self.core.initialized
            }
            fn invalidate_cache(&mut self) {}
            fn dense_output(&mut self, t: f64) -> Result<&[f64], DenseOutputError> {
                self.core.dense_output(t)
            }
        }
    };
}

pub(super) use fixed_state_impl;
