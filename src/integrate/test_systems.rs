//! Small systems with closed-form solutions, shared by the integrators' unit tests.

use super::*;
use thiserror::Error;

#[derive(Debug, Error)]
#[error("test system failure at t = {0}")]
pub(super) struct Fail(pub(super) f64);

/// x' = -λ x.
pub(super) struct Decay {
    pub(super) lambda: f64,
}
impl OdeSystem for Decay {
    type Error = Fail;
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), Fail> {
        dxdt[0] = -self.lambda * x[0];
        Ok(())
    }
}

/// p'' = -ω² p, state [p; v].
pub(super) struct Oscillator {
    pub(super) omega: f64,
}
impl Oscillator {
    /// Exact state for p(0) = 1, v(0) = 0.
    pub(super) fn exact(&self, t: f64) -> [f64; 2] {
        let w = self.omega;
        [(w * t).cos(), -w * (w * t).sin()]
    }
    pub(super) fn energy(&self, x: &[f64]) -> f64 {
        0.5 * (x[1] * x[1] + self.omega * self.omega * x[0] * x[0])
    }
}
impl OdeSystem for Oscillator {
    type Error = Fail;
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), Fail> {
        dxdt[0] = x[1];
        dxdt[1] = -self.omega * self.omega * x[0];
        Ok(())
    }
}
impl SecondOrderSystem for Oscillator {
    fn n_pos(&self) -> usize {
        1
    }
}

/// Nonlinear pendulum θ'' = -(g/l) sin θ.
pub(super) struct Pendulum;
impl OdeSystem for Pendulum {
    type Error = Fail;
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), Fail> {
        dxdt[0] = x[1];
        dxdt[1] = -9.81 * x[0].sin();
        Ok(())
    }
}
impl SecondOrderSystem for Pendulum {
    fn n_pos(&self) -> usize {
        1
    }
}

/// Integrates to `t_end` and returns the final state and stats.
pub(super) fn final_state<S: OdeSystem, I: Integrator<S>>(
    sys: &mut S,
    integ: &mut I,
    x0: &[f64],
    t_end: f64,
) -> (Vec<f64>, Stats) {
    let stats = integrate(sys, integ, 0.0, x0, t_end, t_end, |_, _| Ok(())).unwrap();
    (integ.state().to_vec(), stats)
}

pub(super) fn err2(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

pub(super) fn order(e_coarse: f64, e_fine: f64, refinement: f64) -> f64 {
    (e_coarse / e_fine).ln() / refinement.ln()
}
