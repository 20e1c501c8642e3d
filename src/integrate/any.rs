//! Run-time choice among the integrators.

use super::{
    DenseOutputError, DormandPrince54, IntegrateError, Integrator, IntegratorState, PaperScheme,
    Rk4, SecondOrderSystem, Stats,
};

/// Any of the three integrators, for choosing one at run time. Implements
/// [`Integrator`] for every [`SecondOrderSystem`].
// Created once per simulation, so the size difference between variants is irrelevant.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum AnyIntegrator {
    /// [`PaperScheme`].
    Paper(PaperScheme),
    /// [`Rk4`].
    Rk4(Rk4),
    /// [`DormandPrince54`].
    Dp54(DormandPrince54),
}

impl From<PaperScheme> for AnyIntegrator {
    fn from(i: PaperScheme) -> Self {
        Self::Paper(i)
    }
}

impl From<Rk4> for AnyIntegrator {
    fn from(i: Rk4) -> Self {
        Self::Rk4(i)
    }
}

impl From<DormandPrince54> for AnyIntegrator {
    fn from(i: DormandPrince54) -> Self {
        Self::Dp54(i)
    }
}

macro_rules! any_dispatch {
    ($self:expr, $i:ident => $e:expr) => {
        match $self {
            AnyIntegrator::Paper($i) => $e,
            AnyIntegrator::Rk4($i) => $e,
            AnyIntegrator::Dp54($i) => $e,
        }
    };
}

impl IntegratorState for AnyIntegrator {
    fn dim(&self) -> usize {
        any_dispatch!(self, i => i.dim())
    }
    fn t(&self) -> f64 {
        any_dispatch!(self, i => i.t())
    }
    fn t_prev(&self) -> f64 {
        any_dispatch!(self, i => i.t_prev())
    }
    fn state(&self) -> &[f64] {
        any_dispatch!(self, i => i.state())
    }
    fn stats(&self) -> Stats {
        any_dispatch!(self, i => i.stats())
    }
    fn fixed_step(&self) -> Option<f64> {
        any_dispatch!(self, i => i.fixed_step())
    }
    fn is_initialized(&self) -> bool {
        any_dispatch!(self, i => i.is_initialized())
    }
    fn invalidate_cache(&mut self) {
        any_dispatch!(self, i => i.invalidate_cache())
    }
    fn dense_output(&mut self, t: f64) -> Result<&[f64], DenseOutputError> {
        any_dispatch!(self, i => i.dense_output(t))
    }
}

impl<S: SecondOrderSystem + ?Sized> Integrator<S> for AnyIntegrator {
    fn init(&mut self, sys: &mut S, t0: f64, x0: &[f64]) -> Result<(), IntegrateError<S::Error>> {
        any_dispatch!(self, i => i.init(sys, t0, x0))
    }
    fn step(&mut self, sys: &mut S, t_max: f64) -> Result<(), IntegrateError<S::Error>> {
        any_dispatch!(self, i => i.step(sys, t_max))
    }
    fn apply_after_step(&mut self, sys: &mut S) -> Result<bool, IntegrateError<S::Error>> {
        any_dispatch!(self, i => i.apply_after_step(sys))
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_systems::*;
    use super::super::*;

    #[test]
    fn any_integrator_runs_all_schemes() {
        let mut sys = Oscillator { omega: 1.0 };
        let exact = sys.exact(1.0);
        let cases: [(AnyIntegrator, f64); 3] = [
            (PaperScheme::new(2, 1e-4).unwrap().into(), 1e-3),
            (Rk4::new(2, 1e-2).unwrap().into(), 1e-9),
            (
                DormandPrince54::new(2, Dp54Options::with_tolerances(1e-9, 1e-9))
                    .unwrap()
                    .into(),
                1e-8,
            ),
        ];
        for (mut integ, tol) in cases {
            let (x, _) = final_state(&mut sys, &mut integ, &[1.0, 0.0], 1.0);
            assert!(err2(&x, &exact) < tol, "{integ:?}");
        }
    }
}
