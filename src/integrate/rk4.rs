//! The classical fourth-order Runge–Kutta method (Hairer, Nørsett & Wanner 1993, §II.1,
//! Table 1.2).

use super::common::{axpy_into, eval, run_hook};
use super::fixed_step::{fixed_state_impl, FixedCore};
use super::{
    DenseOutputError, IntegrateError, Integrator, IntegratorState, InvalidParameter, OdeSystem,
    Stats,
};

/// Classical fixed-step 4th-order Runge–Kutta method (4 `rhs` evaluations per step).
///
/// The last step before a target time may be shortened to land on it.
#[derive(Debug, Clone)]
pub struct Rk4 {
    core: FixedCore,
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    tmp: Vec<f64>,
}

impl Rk4 {
    /// Creates the method for state dimension `dim` and step `dt`.
    ///
    /// # Errors
    /// `dt` not finite and positive.
    pub fn new(dim: usize, dt: f64) -> Result<Self, InvalidParameter> {
        Ok(Self {
            core: FixedCore::new(dim, dt)?,
            k1: vec![0.0; dim],
            k2: vec![0.0; dim],
            k3: vec![0.0; dim],
            k4: vec![0.0; dim],
            tmp: vec![0.0; dim],
        })
    }

    /// The fixed step.
    pub fn dt(&self) -> f64 {
        self.core.dt
    }
}

fixed_state_impl!(Rk4);

impl<S: OdeSystem + ?Sized> Integrator<S> for Rk4 {
    fn init(&mut self, sys: &mut S, t0: f64, x0: &[f64]) -> Result<(), IntegrateError<S::Error>> {
        self.core.init(sys, t0, x0)
    }

    fn step(&mut self, sys: &mut S, t_max: f64) -> Result<(), IntegrateError<S::Error>> {
        let (h, lands) = self.core.begin_step(sys, t_max)?;
        let t = self.core.t;
        let t_end = if lands { t_max } else { t + h };
        let c = &mut self.core;
        eval(sys, &mut c.stats, t, &c.x, &mut self.k1)?;
        axpy_into(&mut self.tmp, &c.x, 0.5 * h, &self.k1);
        eval(sys, &mut c.stats, t + 0.5 * h, &self.tmp, &mut self.k2)?;
        axpy_into(&mut self.tmp, &c.x, 0.5 * h, &self.k2);
        eval(sys, &mut c.stats, t + 0.5 * h, &self.tmp, &mut self.k3)?;
        axpy_into(&mut self.tmp, &c.x, h, &self.k3);
        eval(sys, &mut c.stats, t_end, &self.tmp, &mut self.k4)?;
        let h6 = h / 6.0;
        for i in 0..c.x.len() {
            c.x[i] += h6 * (self.k1[i] + 2.0 * (self.k2[i] + self.k3[i]) + self.k4[i]);
        }
        c.end_step(h, lands, t_max)
    }

    fn apply_after_step(&mut self, sys: &mut S) -> Result<bool, IntegrateError<S::Error>> {
        if !self.core.initialized {
            return Err(IntegrateError::NotInitialized);
        }
        run_hook(sys, &mut self.core.stats, self.core.t, &mut self.core.x)
    }
}
#[cfg(test)]
mod tests {
    use super::super::test_systems::*;
    use super::super::*;

    #[test]
    fn rk4_fourth_order() {
        let mut sys = Oscillator { omega: 1.0 };
        let t = 5.0;
        let exact = sys.exact(t);
        let errs: Vec<f64> = [0.1, 0.05, 0.025]
            .iter()
            .map(|&dt| {
                let (x, _) = final_state(&mut sys, &mut Rk4::new(2, dt).unwrap(), &[1.0, 0.0], t);
                err2(&x, &exact)
            })
            .collect();
        for w in errs.windows(2) {
            let p = order(w[0], w[1], 2.0);
            println!("RK4 observed order {p:.3}");
            assert!((p - 4.0).abs() < 0.15, "order {p}");
        }
    }
}
