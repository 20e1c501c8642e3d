//! The paper's explicit second-order integration scheme (paper §5.1; see
//! `docs/equations.md`, "The paper's integration scheme").

use super::common::{eval, run_hook};
use super::fixed_step::{fixed_state_impl, FixedCore};
use super::{
    invalid, DenseOutputError, IntegrateError, Integrator, IntegratorState, InvalidParameter,
    SecondOrderSystem, Stats,
};

/// The explicit second-order scheme of Haug & De Sapio for `x = [p; v]`:
///
/// ```text
/// a       = a(t_i, p_i, v_i)            (second half of rhs)
/// v_{i+1} = v_i + a dt
/// p_{i+1} = p_i + v_i dt + ½ a dt²
/// ```
///
/// One `rhs` evaluation per step; the first half of `dxdt` (`dp/dt`) is ignored since
/// the scheme uses `v` directly. Positions are propagated by a second-order Taylor
/// step but velocities by an explicit Euler step, so the scheme is **first order
/// globally in both positions and velocities**: on the nonlinear pendulum the measured
/// order is ≈ 1.0 for both (error halves when `dt` halves; see the test
/// `paper_scheme_is_first_order`). It is cheap and robust but needs small steps; use
/// [`Rk4`](crate::integrate::Rk4) or [`DormandPrince54`](crate::integrate::DormandPrince54) for accuracy.
///
/// `dt` is fixed; the last step before a target time may be shortened to land on it.
#[derive(Debug, Clone)]
pub struct PaperScheme {
    core: FixedCore,
    f: Vec<f64>,
}

impl PaperScheme {
    /// Creates the scheme for a state of dimension `dim = 2 n_pos` and step `dt`.
    ///
    /// # Errors
    /// `dt` not finite and positive, or `dim` odd.
    pub fn new(dim: usize, dt: f64) -> Result<Self, InvalidParameter> {
        if !dim.is_multiple_of(2) {
            return Err(invalid(
                "dim",
                dim as f64,
                "must be even (state is [positions; velocities])",
            ));
        }
        Ok(Self {
            core: FixedCore::new(dim, dt)?,
            f: vec![0.0; dim],
        })
    }

    /// The fixed step.
    pub fn dt(&self) -> f64 {
        self.core.dt
    }
}

fixed_state_impl!(PaperScheme);

impl<S: SecondOrderSystem + ?Sized> Integrator<S> for PaperScheme {
    fn init(&mut self, sys: &mut S, t0: f64, x0: &[f64]) -> Result<(), IntegrateError<S::Error>> {
        let (dim, n_pos) = (sys.dim(), sys.n_pos());
        if dim != 2 * n_pos {
            return Err(IntegrateError::SecondOrderLayout { dim, n_pos });
        }
        self.core.init(sys, t0, x0)
    }

    fn step(&mut self, sys: &mut S, t_max: f64) -> Result<(), IntegrateError<S::Error>> {
        let (h, lands) = self.core.begin_step(sys, t_max)?;
        let n = self.core.x.len() / 2;
        let t = self.core.t;
        eval(sys, &mut self.core.stats, t, &self.core.x, &mut self.f)?;
        let (p, v) = self.core.x.split_at_mut(n);
        let a = &self.f[n..];
        let half_h2 = 0.5 * h * h;
        for ((pi, vi), &ai) in p.iter_mut().zip(v.iter_mut()).zip(a) {
            *pi += *vi * h + ai * half_h2;
            *vi += ai * h;
        }
        self.core.end_step(h, lands, t_max)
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
    fn paper_scheme_is_first_order() {
        let t = 2.0;
        let x0 = [1.0, 0.0];
        let mut dp = DormandPrince54::new(2, Dp54Options::with_tolerances(1e-13, 1e-13)).unwrap();
        let (xref, _) = final_state(&mut Pendulum, &mut dp, &x0, t);
        let dts = [0.01, 0.005, 0.0025, 0.00125];
        let errs: Vec<(f64, f64)> = dts
            .iter()
            .map(|&dt| {
                let mut ps = PaperScheme::new(2, dt).unwrap();
                let (x, st) = final_state(&mut Pendulum, &mut ps, &x0, t);
                assert_eq!(st.rhs_evals, st.steps);
                ((x[0] - xref[0]).abs(), (x[1] - xref[1]).abs())
            })
            .collect();
        for w in errs.windows(2) {
            let (pp, pv) = (order(w[0].0, w[1].0, 2.0), order(w[0].1, w[1].1, 2.0));
            println!(
                "paper scheme: position error {:.3e} -> {:.3e} (order {pp:.3}), velocity error {:.3e} -> {:.3e} (order {pv:.3})",
                w[0].0, w[1].0, w[0].1, w[1].1
            );
            assert!((pp - 1.0).abs() < 0.1, "position order {pp}");
            assert!((pv - 1.0).abs() < 0.1, "velocity order {pv}");
        }
    }
    /// Same dimension but odd layout for the paper scheme.
    struct BadLayout;
    impl OdeSystem for BadLayout {
        type Error = Fail;
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&mut self, _t: f64, _x: &[f64], dxdt: &mut [f64]) -> Result<(), Fail> {
            dxdt.fill(0.0);
            Ok(())
        }
    }
    impl SecondOrderSystem for BadLayout {
        fn n_pos(&self) -> usize {
            2
        }
    }

    #[test]
    fn paper_scheme_checks_layout() {
        let e = integrate(
            &mut BadLayout,
            &mut PaperScheme::new(2, 0.1).unwrap(),
            0.0,
            &[0.0; 2],
            1.0,
            0.1,
            |_, _| Ok(()),
        )
        .unwrap_err();
        assert!(matches!(
            e,
            IntegrateError::SecondOrderLayout { dim: 2, n_pos: 2 }
        ));
    }
}
