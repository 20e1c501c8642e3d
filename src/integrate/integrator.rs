//! The stepping interface every integrator implements, and its counters.

use super::{DenseOutputError, IntegrateError, OdeSystem};

/// Counters of an integration run (since the last [`Integrator::init`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Stats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected step attempts (adaptive integrators only).
    pub rejected: usize,
    /// Evaluations of [`OdeSystem::rhs`].
    pub rhs_evals: usize,
    /// Size of the last accepted step (0 before the first one).
    pub last_h: f64,
    /// Number of times [`OdeSystem::after_step`] reported a change.
    pub hook_changes: usize,
}
/// The state of an integrator that does not depend on the system type.
pub trait IntegratorState {
    /// State dimension the integrator was created for.
    fn dim(&self) -> usize;
    /// Current time.
    fn t(&self) -> f64;
    /// Time at the start of the last accepted step (equals [`t`](Self::t) before the
    /// first step).
    fn t_prev(&self) -> f64;
    /// Current state (after the `after_step` hook, if it was applied).
    fn state(&self) -> &[f64];
    /// Counters since the last `init`.
    fn stats(&self) -> Stats;
    /// `Some(dt)` for fixed-step integrators, `None` for adaptive ones.
    fn fixed_step(&self) -> Option<f64>;
    /// Whether `init` has been called.
    fn is_initialized(&self) -> bool;
    /// Forgets cached derivatives (FSAL stage) and dense output beyond the current
    /// instant. Call it when the system's right-hand side changed discontinuously
    /// outside of the `after_step` hook (e.g. a new piecewise-constant control input).
    fn invalidate_cache(&mut self);
    /// State at time `t` of the last step, written into an internal buffer.
    ///
    /// [`DormandPrince54`](crate::integrate::DormandPrince54) interpolates anywhere in `[t_prev, t]` with its 4th-order
    /// continuous extension (after a state-changing `after_step` hook only `t` itself
    /// is available). Fixed-step integrators only answer for `t` itself.
    fn dense_output(&mut self, t: f64) -> Result<&[f64], DenseOutputError>;
}

/// Stepping interface, generic over the system so that [`PaperScheme`](crate::integrate::PaperScheme) can require a
/// [`SecondOrderSystem`](crate::integrate::SecondOrderSystem).
///
/// Manual use: `init`, then repeatedly `step` followed by `apply_after_step` (or
/// [`step_with_hook`](Self::step_with_hook)); [`integrate`](crate::integrate::integrate) does this for you.
pub trait Integrator<S: OdeSystem + ?Sized>: IntegratorState {
    /// Sets time and state (copied) and resets the counters and step-size history.
    fn init(&mut self, sys: &mut S, t0: f64, x0: &[f64]) -> Result<(), IntegrateError<S::Error>>;

    /// Takes one accepted step, never going beyond `t_max` (which must exceed
    /// [`t`](IntegratorState::t); the step ending there lands on it exactly). Does not
    /// call the `after_step` hook.
    fn step(&mut self, sys: &mut S, t_max: f64) -> Result<(), IntegrateError<S::Error>>;

    /// Calls [`OdeSystem::after_step`] on the current state; if it reports a change,
    /// drops cached derivatives and the dense output of the last step. Returns what the
    /// hook returned.
    fn apply_after_step(&mut self, sys: &mut S) -> Result<bool, IntegrateError<S::Error>>;

    /// [`step`](Self::step) followed by [`apply_after_step`](Self::apply_after_step).
    fn step_with_hook(&mut self, sys: &mut S, t_max: f64) -> Result<(), IntegrateError<S::Error>> {
        self.step(sys, t_max)?;
        self.apply_after_step(sys).map(|_| ())
    }
}
