//! ODE integrators for the simulation loop.
//!
//! A system implements [`OdeSystem`] (`dx/dt = f(t, x)` on a flat `f64` state), and
//! second-order (mechanical) systems with state `x = [p; v]` additionally implement
//! [`SecondOrderSystem`]. Three integrators are provided, each a struct that owns all of
//! its stage vectors, allocated once by its constructor:
//!
//! | integrator | systems | step | order (global) | rhs evals / step |
//! |---|---|---|---|---|
//! | [`PaperScheme`] | [`SecondOrderSystem`] | fixed | 1 | 1 |
//! | [`Rk4`] | any [`OdeSystem`] | fixed | 4 | 4 |
//! | [`DormandPrince54`] | any [`OdeSystem`] | adaptive, dense output | 5 | 6 (FSAL) |
//!
//! [`AnyIntegrator`] wraps the three for run-time selection (e.g. from a scenario file).
//!
//! The driver [`integrate`] runs from `t0` to `t_end` and calls an observer at exactly
//! `t0, t0 + record_dt, t0 + 2 record_dt, …, t_end`, whatever the step sizes:
//! fixed-step integrators land on the recording grid (`record_dt` must be a multiple of
//! `dt`), the adaptive one interpolates with its dense output.
//!
//! After every accepted step the system's [`OdeSystem::after_step`] hook may modify the
//! state (project positions onto a constraint manifold, switch a coordinate chart, ...);
//! when it reports a change, integrators drop every cached derivative.
//!
//! # Allocation
//! [`Integrator::init`], [`Integrator::step`], [`Integrator::apply_after_step`] and
//! [`IntegratorState::dense_output`] never allocate (unless the system itself does).
//! [`integrate`] allocates nothing either.
//!
//! # Errors
//! Nothing here panics on bad input or lets a NaN through silently: failures of the
//! system are returned as [`IntegrateError::System`] with the time of the failing
//! evaluation, a non-finite state as [`IntegrateError::NonFiniteState`], and so on.

use thiserror::Error;

/// Error type an observer passed to [`integrate`] may return. Any `std::error::Error +
/// Send + Sync` converts into it with `?` or `.into()`.
pub type ObserverError = Box<dyn std::error::Error + Send + Sync + 'static>;

/// A first-order system `dx/dt = f(t, x)`.
pub trait OdeSystem {
    /// The error the system's evaluations can fail with.
    type Error: std::error::Error + Send + Sync + 'static;

    /// State dimension.
    fn dim(&self) -> usize;

    /// Writes `f(t, x)` into `dxdt` (both slices have length [`dim`](Self::dim)).
    ///
    /// `dxdt` holds arbitrary values on entry; every entry must be written.
    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), Self::Error>;

    /// Hook called after each accepted step with the new time and state. It may modify
    /// the state in place (e.g. project positions back onto the constraint manifold or
    /// switch coordinate chart) or change the system's own mode.
    ///
    /// Return `Ok(true)` whenever the state was changed *or* the right-hand side is no
    /// longer the function used for the step just taken (a chart switch or a new
    /// control input); integrators then discard cached derivatives (FSAL stage) and
    /// their dense output beyond the current instant. The default does nothing.
    fn after_step(&mut self, t: f64, x: &mut [f64]) -> Result<bool, Self::Error> {
        let _ = (t, x);
        Ok(false)
    }
}

/// A second-order system whose state is `x = [p; v]` with `p` and `v` of length
/// [`n_pos`](Self::n_pos), so that [`OdeSystem::dim`] `== 2 * n_pos`, and whose
/// [`OdeSystem::rhs`] writes `[v; a(t, p, v)]`.
pub trait SecondOrderSystem: OdeSystem {
    /// Number of position (and of velocity) coordinates.
    fn n_pos(&self) -> usize;
}

impl<S: OdeSystem + ?Sized> OdeSystem for &mut S {
    type Error = S::Error;
    fn dim(&self) -> usize {
        (**self).dim()
    }
    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), Self::Error> {
        (**self).rhs(t, x, dxdt)
    }
    fn after_step(&mut self, t: f64, x: &mut [f64]) -> Result<bool, Self::Error> {
        (**self).after_step(t, x)
    }
}

impl<S: SecondOrderSystem + ?Sized> SecondOrderSystem for &mut S {
    fn n_pos(&self) -> usize {
        (**self).n_pos()
    }
}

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

/// An invalid parameter of an integrator or of [`integrate`].
#[derive(Debug, Clone, PartialEq, Error)]
#[error("invalid parameter {name} = {value}: {reason}")]
pub struct InvalidParameter {
    /// Parameter name.
    pub name: &'static str,
    /// Offending value.
    pub value: f64,
    /// What the value should satisfy.
    pub reason: &'static str,
}

fn invalid(name: &'static str, value: f64, reason: &'static str) -> InvalidParameter {
    InvalidParameter {
        name,
        value,
        reason,
    }
}

/// Dense output requested where it is not available.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("dense output requested at t = {t}, but only {available} is available (last step [{t_prev}, {t_cur}])")]
pub struct DenseOutputError {
    /// Requested time.
    pub t: f64,
    /// Start of the last step.
    pub t_prev: f64,
    /// Current time (end of the last step).
    pub t_cur: f64,
    /// What could have been asked for instead.
    pub available: &'static str,
}

/// Errors of the integrators and of [`integrate`]; `E` is the system's error type.
#[derive(Debug, Error)]
pub enum IntegrateError<E: std::error::Error + 'static> {
    /// The system's `rhs` or `after_step` failed.
    #[error("system evaluation failed at t = {t}: {source}")]
    System {
        /// Time of the failing evaluation (a stage time for `rhs`).
        t: f64,
        /// The system's error.
        #[source]
        source: E,
    },
    /// The observer returned an error.
    #[error("observer failed at t = {t}: {source}")]
    Observer {
        /// Recording time at which the observer failed.
        t: f64,
        /// The observer's error.
        #[source]
        source: ObserverError,
    },
    /// The state became (or was given as) NaN or infinite.
    #[error("non-finite state at t = {t}: x[{index}] = {value}")]
    NonFiniteState {
        /// Time of the offending state.
        t: f64,
        /// First non-finite component.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The system returned a non-finite derivative at an accepted state.
    #[error("non-finite derivative at t = {t}: dx/dt[{index}] = {value}")]
    NonFiniteDerivative {
        /// Time of the evaluation.
        t: f64,
        /// First non-finite component.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// A step of the minimum size was rejected (or the step underflowed).
    #[error("step size too small at t = {t}: a step of h = {h:e} (minimum {h_min:e}) was rejected with scaled error estimate {err_norm} (> 1 fails; NaN means the trial step produced non-finite values)")]
    StepSizeTooSmall {
        /// Time at which the step was attempted.
        t: f64,
        /// The rejected step size.
        h: f64,
        /// The effective minimum (`max(h_min, 10 ε |t|)`).
        h_min: f64,
        /// Scaled error norm of the rejected attempt (≤ 1 would have been accepted).
        err_norm: f64,
    },
    /// The adaptive integrator needed more step attempts than allowed.
    #[error("more than {max_steps} step attempts (accepted + rejected) since init, at t = {t}")]
    TooManySteps {
        /// Time reached.
        t: f64,
        /// The configured limit.
        max_steps: usize,
    },
    /// A slice or the system has the wrong dimension.
    #[error("dimension mismatch: {what} is {found}, expected {expected}")]
    Dimension {
        /// What has the wrong size.
        what: &'static str,
        /// Expected size.
        expected: usize,
        /// Actual size.
        found: usize,
    },
    /// A second-order system whose dimension is not `2 * n_pos`.
    #[error("second-order system must have dim = 2 * n_pos, but dim = {dim} and n_pos = {n_pos}")]
    SecondOrderLayout {
        /// [`OdeSystem::dim`].
        dim: usize,
        /// [`SecondOrderSystem::n_pos`].
        n_pos: usize,
    },
    /// The recording interval is not an integer multiple of the fixed step.
    #[error("record_dt = {record_dt} is not an integer multiple of the integrator step dt = {dt} (within 1e-9 relative)")]
    RecordIntervalNotMultiple {
        /// Requested recording interval.
        record_dt: f64,
        /// Fixed step of the integrator.
        dt: f64,
    },
    /// `step` was called before `init`.
    #[error("integrator used before init")]
    NotInitialized,
    /// An invalid parameter.
    #[error(transparent)]
    InvalidParameter(#[from] InvalidParameter),
    /// Dense output outside the last step.
    #[error(transparent)]
    DenseOutput(#[from] DenseOutputError),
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
    /// [`DormandPrince54`] interpolates anywhere in `[t_prev, t]` with its 4th-order
    /// continuous extension (after a state-changing `after_step` hook only `t` itself
    /// is available). Fixed-step integrators only answer for `t` itself.
    fn dense_output(&mut self, t: f64) -> Result<&[f64], DenseOutputError>;
}

/// Stepping interface, generic over the system so that [`PaperScheme`] can require a
/// [`SecondOrderSystem`].
///
/// Manual use: `init`, then repeatedly `step` followed by `apply_after_step` (or
/// [`step_with_hook`](Self::step_with_hook)); [`integrate`] does this for you.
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

// ---------------------------------------------------------------------------
// Shared helpers
// ---------------------------------------------------------------------------

fn first_non_finite(x: &[f64]) -> Option<(usize, f64)> {
    x.iter()
        .enumerate()
        .find(|(_, v)| !v.is_finite())
        .map(|(i, &v)| (i, v))
}

fn check_state<E: std::error::Error>(t: f64, x: &[f64]) -> Result<(), IntegrateError<E>> {
    match first_non_finite(x) {
        Some((index, value)) => Err(IntegrateError::NonFiniteState { t, index, value }),
        None => Ok(()),
    }
}

fn eval<S: OdeSystem + ?Sized>(
    sys: &mut S,
    stats: &mut Stats,
    t: f64,
    x: &[f64],
    dxdt: &mut [f64],
) -> Result<(), IntegrateError<S::Error>> {
    stats.rhs_evals += 1;
    sys.rhs(t, x, dxdt)
        .map_err(|source| IntegrateError::System { t, source })
}

fn check_dim<E: std::error::Error>(
    what: &'static str,
    expected: usize,
    found: usize,
) -> Result<(), IntegrateError<E>> {
    if expected == found {
        Ok(())
    } else {
        Err(IntegrateError::Dimension {
            what,
            expected,
            found,
        })
    }
}

fn check_init_args<S: OdeSystem + ?Sized>(
    sys: &S,
    dim: usize,
    t0: f64,
    x0: &[f64],
) -> Result<(), IntegrateError<S::Error>> {
    check_dim("system dimension", dim, sys.dim())?;
    check_dim("initial state length", dim, x0.len())?;
    if !t0.is_finite() {
        return Err(invalid("t0", t0, "must be finite").into());
    }
    check_state(t0, x0)
}

fn check_t_max<E: std::error::Error>(t: f64, t_max: f64) -> Result<(), IntegrateError<E>> {
    // Also rejects NaN.
    if t_max > t {
        Ok(())
    } else {
        Err(invalid("t_max", t_max, "must be greater than the current time").into())
    }
}

/// Runs the hook, checks the result, counts changes.
fn run_hook<S: OdeSystem + ?Sized>(
    sys: &mut S,
    stats: &mut Stats,
    t: f64,
    x: &mut [f64],
) -> Result<bool, IntegrateError<S::Error>> {
    let changed = sys
        .after_step(t, x)
        .map_err(|source| IntegrateError::System { t, source })?;
    if changed {
        stats.hook_changes += 1;
        check_state(t, x)?;
    }
    Ok(changed)
}

/// Relative tolerance with which steps land on a target time.
const LAND_TOL: f64 = 1e-9;

/// Fixed-step clock: the step to take from `t` towards `t_max` and whether it lands
/// on `t_max` exactly.
fn fixed_h(t: f64, dt: f64, t_max: f64) -> (f64, bool) {
    let rem = t_max - t;
    if rem <= dt * (1.0 + LAND_TOL) {
        (rem, true)
    } else {
        (dt, false)
    }
}

fn check_dt(dt: f64) -> Result<f64, InvalidParameter> {
    if dt.is_finite() && dt > 0.0 {
        Ok(dt)
    } else {
        Err(invalid("dt", dt, "must be finite and positive"))
    }
}

/// Common bookkeeping of the fixed-step integrators.
#[derive(Debug, Clone)]
struct FixedCore {
    dt: f64,
    t: f64,
    t_prev: f64,
    x: Vec<f64>,
    out: Vec<f64>,
    stats: Stats,
    initialized: bool,
}

impl FixedCore {
    fn new(dim: usize, dt: f64) -> Result<Self, InvalidParameter> {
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

    fn init<S: OdeSystem + ?Sized>(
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
    fn begin_step<S: OdeSystem + ?Sized>(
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

    fn end_step<E: std::error::Error>(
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

    fn dense_output(&mut self, t: f64) -> Result<&[f64], DenseOutputError> {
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

// ---------------------------------------------------------------------------
// Paper scheme
// ---------------------------------------------------------------------------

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
/// [`Rk4`] or [`DormandPrince54`] for accuracy.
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

// ---------------------------------------------------------------------------
// RK4
// ---------------------------------------------------------------------------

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

fn axpy_into(out: &mut [f64], x: &[f64], a: f64, k: &[f64]) {
    for ((o, &xi), &ki) in out.iter_mut().zip(x).zip(k) {
        *o = xi + a * ki;
    }
}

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

// ---------------------------------------------------------------------------
// Dormand–Prince 5(4)
// ---------------------------------------------------------------------------

/// Options of [`DormandPrince54`]. Defaults follow Hairer's `DOPRI5`.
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
    /// [`IntegrateError::StepSizeTooSmall`].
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

    fn validate(&self) -> Result<(), InvalidParameter> {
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

// Dormand–Prince 5(4) coefficients (Hairer, Nørsett & Wanner, DOPRI5).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output (Shampine's 4th-order continuous extension as in DOPRI5's CONTD5).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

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

    // Indexed loops keep the Butcher-tableau formulas readable.
    #[allow(clippy::needless_range_loop)]
    fn step(&mut self, sys: &mut S, t_max: f64) -> Result<(), IntegrateError<S::Error>> {
        if !self.initialized {
            return Err(IntegrateError::NotInitialized);
        }
        check_dim("system dimension", self.x.len(), sys.dim())?;
        check_t_max(self.t, t_max)?;
        let t = self.t;
        if !self.k1_valid {
            eval(sys, &mut self.stats, t, &self.x, &mut self.k1)?;
            if let Some((index, value)) = first_non_finite(&self.k1) {
                return Err(IntegrateError::NonFiniteDerivative { t, index, value });
            }
            self.k1_valid = true;
        }
        let mut h = match self.h_next {
            Some(h) => h,
            None => match self.opts.h_init {
                Some(h) => h,
                None => self.initial_step(sys)?,
            },
        };
        let o = self.opts.clone();
        let n = self.x.len();
        let expo1 = 0.2 - o.beta * 0.75;
        let mut rejected_last = false;
        loop {
            if self.attempts >= o.max_steps {
                return Err(IntegrateError::TooManySteps {
                    t,
                    max_steps: o.max_steps,
                });
            }
            let h_min_eff = o.h_min.max(10.0 * f64::EPSILON * t.abs());
            h = h.min(o.h_max).max(h_min_eff);
            let mut lands = false;
            if t + 1.01 * h >= t_max {
                h = t_max - t;
                lands = true;
            }
            if h <= 0.0 || t + h == t {
                return Err(IntegrateError::StepSizeTooSmall {
                    t,
                    h,
                    h_min: h_min_eff,
                    err_norm: if rejected_last {
                        self.last_trial_err
                    } else {
                        0.0
                    },
                });
            }
            self.attempts += 1;
            let t_new = if lands { t_max } else { t + h };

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
                    + h * (A51 * self.k1[i]
                        + A52 * self.k2[i]
                        + A53 * self.k3[i]
                        + A54 * self.k4[i]);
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
            eval(sys, &mut self.stats, t_new, &self.y, &mut self.k6)?;
            for i in 0..n {
                self.y_new[i] = x[i]
                    + h * (A71 * self.k1[i]
                        + A73 * self.k3[i]
                        + A74 * self.k4[i]
                        + A75 * self.k5[i]
                        + A76 * self.k6[i]);
            }
            eval(sys, &mut self.stats, t_new, &self.y_new, &mut self.k7)?;

            // Error estimate, Hairer's mixed norm.
            let mut s = 0.0;
            for i in 0..n {
                let e = h
                    * (E1 * self.k1[i]
                        + E3 * self.k3[i]
                        + E4 * self.k4[i]
                        + E5 * self.k5[i]
                        + E6 * self.k6[i]
                        + E7 * self.k7[i]);
                let sk = o.atol + o.rtol * x[i].abs().max(self.y_new[i].abs());
                let q = e / sk;
                s += q * q;
            }
            let mut err = if n == 0 { 0.0 } else { (s / n as f64).sqrt() };
            if first_non_finite(&self.y_new).is_some() {
                err = f64::NAN;
            }
            self.last_trial_err = err;

            if err <= 1.0 {
                // Accept. PI controller for the next step.
                let fac11 = err.powf(expo1);
                let fac = (fac11 / self.err_prev.powf(o.beta)) / o.safety;
                let fac = fac.clamp(1.0 / o.fac_max, 1.0 / o.fac_min);
                let mut h_new = h / fac;
                if rejected_last {
                    h_new = h_new.min(h);
                }
                self.err_prev = err.max(1e-4);
                // Dense output coefficients.
                for i in 0..n {
                    let ydiff = self.y_new[i] - x[i];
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
                self.r1.copy_from_slice(&self.x);
                std::mem::swap(&mut self.x, &mut self.y_new);
                std::mem::swap(&mut self.k1, &mut self.k7);
                self.k1_valid = true;
                self.dense_valid = true;
                self.t_prev = t;
                self.t = t_new;
                self.h_last = h;
                self.h_next = Some(h_new.min(o.h_max));
                self.stats.steps += 1;
                self.stats.last_h = h;
                return Ok(());
            }
            // Reject.
            self.stats.rejected += 1;
            if h <= h_min_eff {
                return Err(IntegrateError::StepSizeTooSmall {
                    t,
                    h,
                    h_min: h_min_eff,
                    err_norm: err,
                });
            }
            rejected_last = true;
            let shrink = if err.is_finite() {
                (err.powf(expo1) / o.safety).min(1.0 / o.fac_min)
            } else {
                1.0 / o.fac_min
            };
            h /= shrink;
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

// ---------------------------------------------------------------------------
// Run-time selection
// ---------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------
// Driver
// ---------------------------------------------------------------------------

/// The recording instants `t0 + k·record_dt` (k ≥ 1) up to `t_end`, the last one being
/// `t_end` exactly.
#[derive(Debug, Clone)]
struct RecordGrid {
    t0: f64,
    dt: f64,
    t_end: f64,
    n_full: u64,
    k: u64,
    extra: bool,
}

impl RecordGrid {
    fn new(t0: f64, t_end: f64, dt: f64) -> Result<Self, InvalidParameter> {
        let ratio = (t_end - t0) / dt;
        if ratio.is_nan() || ratio > 1e12 {
            return Err(invalid(
                "record_dt",
                dt,
                "gives more than 1e12 recording instants",
            ));
        }
        let n_full = (ratio + LAND_TOL).floor() as u64;
        let last = t0 + n_full as f64 * dt;
        Ok(Self {
            t0,
            dt,
            t_end,
            n_full,
            k: 0,
            extra: t_end - last > LAND_TOL * dt,
        })
    }

    fn next_time(&mut self) -> Option<f64> {
        if self.k < self.n_full {
            self.k += 1;
            if self.k == self.n_full && !self.extra {
                Some(self.t_end)
            } else {
                Some(self.t0 + self.k as f64 * self.dt)
            }
        } else if self.extra {
            self.extra = false;
            Some(self.t_end)
        } else {
            None
        }
    }
}

fn observe<S, E, F>(
    observer: &mut F,
    sys: &mut S,
    t: f64,
    x: &[f64],
) -> Result<(), IntegrateError<E>>
where
    S: ?Sized,
    E: std::error::Error + 'static,
    F: FnMut(&mut S, f64, &[f64]) -> Result<(), ObserverError>,
{
    observer(sys, t, x).map_err(|source| IntegrateError::Observer { t, source })
}

/// Integrates `sys` from `(t0, x0)` to `t_end` with `integ` (re-initialised here),
/// calling `observer(t, x)` at exactly `t0, t0 + record_dt, t0 + 2·record_dt, …` and at
/// `t_end` (which is also recorded when `t_end − t0` is not a multiple of `record_dt`).
/// The recorded times are computed as `t0 + k·record_dt`, so they do not drift.
///
/// * Fixed-step integrators ([`IntegratorState::fixed_step`] is `Some(dt)`): `record_dt`
///   must be an integer multiple of `dt` (within `1e-9` relative); steps land exactly
///   on the recording instants, and the last step is shortened if `t_end − t0` is not a
///   multiple of `dt`.
/// * Adaptive integrators take their own steps towards `t_end`; recording instants
///   inside a step are filled from the dense output, so the recording rate is
///   independent of the step sizes.
///
/// After every accepted step [`Integrator::apply_after_step`] runs the system's
/// [`OdeSystem::after_step`] hook. Recording instants strictly inside a step are taken
/// from the step's own trajectory (before the hook); an instant that coincides with the
/// end of a step sees the state after the hook.
///
/// Returns the integrator's [`Stats`].
///
/// # Errors
/// * [`IntegrateError::InvalidParameter`]: non-finite `t0`/`t_end`, `t_end < t0`,
///   `record_dt` not finite and positive, or more than 1e12 recording instants;
/// * [`IntegrateError::RecordIntervalNotMultiple`] (fixed-step integrators);
/// * everything [`Integrator::init`], [`Integrator::step`] and
///   [`Integrator::apply_after_step`] can return, such as [`IntegrateError::System`]
///   with the time of the failing evaluation;
/// * [`IntegrateError::Observer`] with the recording time if the observer fails.
pub fn integrate<S, I, F>(
    sys: &mut S,
    integ: &mut I,
    t0: f64,
    x0: &[f64],
    t_end: f64,
    record_dt: f64,
    mut observer: F,
) -> Result<Stats, IntegrateError<S::Error>>
where
    S: OdeSystem + ?Sized,
    I: Integrator<S> + ?Sized,
    F: FnMut(f64, &[f64]) -> Result<(), ObserverError>,
{
    integrate_with(sys, integ, t0, x0, t_end, record_dt, |_, t, x| {
        observer(t, x)
    })
}

/// As [`integrate`], but the observer also receives the system, so that it can map
/// the state to physical quantities with the system's current mode (e.g. the chart
/// of an operational-space formulation): `observer(sys, t, x)`.
pub fn integrate_with<S, I, F>(
    sys: &mut S,
    integ: &mut I,
    t0: f64,
    x0: &[f64],
    t_end: f64,
    record_dt: f64,
    mut observer: F,
) -> Result<Stats, IntegrateError<S::Error>>
where
    S: OdeSystem + ?Sized,
    I: Integrator<S> + ?Sized,
    F: FnMut(&mut S, f64, &[f64]) -> Result<(), ObserverError>,
{
    if !t0.is_finite() {
        return Err(invalid("t0", t0, "must be finite").into());
    }
    if !(t_end.is_finite() && t_end >= t0) {
        return Err(invalid("t_end", t_end, "must be finite and not less than t0").into());
    }
    if !(record_dt.is_finite() && record_dt > 0.0) {
        return Err(invalid("record_dt", record_dt, "must be finite and positive").into());
    }
    if let Some(dt) = integ.fixed_step() {
        let m = (record_dt / dt).round();
        if m < 1.0 || (record_dt - m * dt).abs() > LAND_TOL * record_dt {
            return Err(IntegrateError::RecordIntervalNotMultiple { record_dt, dt });
        }
    }
    let mut grid = RecordGrid::new(t0, t_end, record_dt)?;
    integ.init(sys, t0, x0)?;
    observe(&mut observer, sys, t0, integ.state())?;
    if integ.fixed_step().is_some() {
        while let Some(tg) = grid.next_time() {
            while integ.t() < tg {
                integ.step(sys, tg)?;
                integ.apply_after_step(sys)?;
            }
            observe(&mut observer, sys, tg, integ.state())?;
        }
    } else {
        let mut next = grid.next_time();
        while integ.t() < t_end {
            integ.step(sys, t_end)?;
            let t_cur = integ.t();
            while let Some(tg) = next {
                if tg >= t_cur {
                    break;
                }
                let x = integ.dense_output(tg)?;
                observe(&mut observer, sys, tg, x)?;
                next = grid.next_time();
            }
            integ.apply_after_step(sys)?;
            if next == Some(t_cur) {
                observe(&mut observer, sys, t_cur, integ.state())?;
                next = grid.next_time();
            }
        }
    }
    Ok(integ.stats())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[derive(Debug, Error)]
    #[error("test system failure at t = {0}")]
    struct Fail(f64);

    /// x' = -λ x.
    struct Decay {
        lambda: f64,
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
    struct Oscillator {
        omega: f64,
    }
    impl Oscillator {
        /// Exact state for p(0) = 1, v(0) = 0.
        fn exact(&self, t: f64) -> [f64; 2] {
            let w = self.omega;
            [(w * t).cos(), -w * (w * t).sin()]
        }
        fn energy(&self, x: &[f64]) -> f64 {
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
    struct Pendulum;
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
    fn final_state<S: OdeSystem, I: Integrator<S>>(
        sys: &mut S,
        integ: &mut I,
        x0: &[f64],
        t_end: f64,
    ) -> (Vec<f64>, Stats) {
        let stats = integrate(sys, integ, 0.0, x0, t_end, t_end, |_, _| Ok(())).unwrap();
        (integ.state().to_vec(), stats)
    }

    fn err2(a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y) * (x - y))
            .sum::<f64>()
            .sqrt()
    }

    fn order(e_coarse: f64, e_fine: f64, refinement: f64) -> f64 {
        (e_coarse / e_fine).ln() / refinement.ln()
    }

    #[test]
    fn exponential_decay_matches_closed_form() {
        let mut sys = Decay { lambda: 1.5 };
        let exact = (-1.5f64 * 2.0).exp();
        let (x, st) = final_state(&mut sys, &mut Rk4::new(1, 0.01).unwrap(), &[1.0], 2.0);
        assert!((x[0] - exact).abs() < 1e-9, "rk4 {}", x[0] - exact);
        assert_eq!(st.steps, 200);
        assert_eq!(st.rhs_evals, 800);
        let mut dp = DormandPrince54::new(1, Dp54Options::with_tolerances(1e-10, 1e-12)).unwrap();
        let (x, st) = final_state(&mut sys, &mut dp, &[1.0], 2.0);
        assert!((x[0] - exact).abs() < 1e-10, "dp54 {}", x[0] - exact);
        assert!(st.steps > 5 && st.steps < 200, "{st:?}");
    }

    #[test]
    fn harmonic_oscillator_matches_closed_form() {
        let mut sys = Oscillator { omega: 2.0 };
        let t = 3.0;
        let exact = sys.exact(t);
        let (x, _) = final_state(&mut sys, &mut Rk4::new(2, 1e-3).unwrap(), &[1.0, 0.0], t);
        assert!(err2(&x, &exact) < 1e-10, "rk4 {}", err2(&x, &exact));
        let mut dp = DormandPrince54::new(2, Dp54Options::with_tolerances(1e-10, 1e-10)).unwrap();
        let (x, _) = final_state(&mut sys, &mut dp, &[1.0, 0.0], t);
        assert!(err2(&x, &exact) < 1e-8, "dp54 {}", err2(&x, &exact));
        let (x, _) = final_state(
            &mut sys,
            &mut PaperScheme::new(2, 1e-5).unwrap(),
            &[1.0, 0.0],
            t,
        );
        assert!(err2(&x, &exact) < 1e-3, "paper {}", err2(&x, &exact));
    }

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

    #[test]
    fn dp54_fifth_order() {
        // Step fixed through h_init = h_max with tolerances so loose that every step is
        // accepted: the global error of the propagated 5th-order solution.
        let mut sys = Oscillator { omega: 1.0 };
        let t = 5.0;
        let exact = sys.exact(t);
        let errs: Vec<f64> = [0.25, 0.125, 0.0625]
            .iter()
            .map(|&h| {
                let opts = Dp54Options {
                    h_init: Some(h),
                    h_max: h,
                    ..Dp54Options::with_tolerances(1.0, 1.0)
                };
                let mut dp = DormandPrince54::new(2, opts).unwrap();
                let (x, st) = final_state(&mut sys, &mut dp, &[1.0, 0.0], t);
                assert_eq!(st.rejected, 0);
                assert_eq!(st.steps, (t / h).round() as usize);
                err2(&x, &exact)
            })
            .collect();
        for w in errs.windows(2) {
            let p = order(w[0], w[1], 2.0);
            println!("DP54 fixed-step observed order {p:.3}");
            assert!((p - 5.0).abs() < 0.2, "order {p}");
        }
        // Adaptive: error against number of steps when tightening the tolerance.
        let mut runs = Vec::new();
        for tol in [1e-6, 1e-8, 1e-10] {
            let mut dp = DormandPrince54::new(2, Dp54Options::with_tolerances(tol, tol)).unwrap();
            let mut sysp = Pendulum;
            let (x, st) = final_state(&mut sysp, &mut dp, &[1.0, 0.0], 2.0);
            runs.push((x, st.steps as f64, tol));
        }
        // Reference: much tighter tolerance.
        let mut dp = DormandPrince54::new(2, Dp54Options::with_tolerances(1e-13, 1e-13)).unwrap();
        let (xref, _) = final_state(&mut Pendulum, &mut dp, &[1.0, 0.0], 2.0);
        for w in runs.windows(2) {
            let (e0, e1) = (err2(&w[0].0, &xref), err2(&w[1].0, &xref));
            let p = order(e0, e1, w[1].1 / w[0].1);
            println!(
                "DP54 adaptive tol {:e} -> {:e}: steps {} -> {}, error {e0:.2e} -> {e1:.2e}, order vs steps {p:.2}",
                w[0].2, w[1].2, w[0].1, w[1].1
            );
            assert!(p > 4.0 && p < 6.5, "order {p}");
            // Tolerance proportionality: error shrinks roughly like the tolerance.
            assert!(e1 < e0 / 20.0);
        }
    }

    /// Relative energy drift of the ω = 2π oscillator over 10 periods, maximum over
    /// the recording instants (every 0.05, mostly from dense output) and the final step.
    fn energy_drift(tol: f64) -> (f64, Stats) {
        let osc = Oscillator { omega: 2.0 * PI };
        let mut sys = Oscillator { omega: 2.0 * PI };
        let e0 = osc.energy(&[1.0, 0.0]);
        let mut dp = DormandPrince54::new(2, Dp54Options::with_tolerances(tol, tol)).unwrap();
        let mut max_drift: f64 = 0.0;
        let mut records = 0;
        let st = integrate(&mut sys, &mut dp, 0.0, &[1.0, 0.0], 10.0, 0.05, |_, x| {
            max_drift = max_drift.max((osc.energy(x) - e0).abs() / e0);
            records += 1;
            Ok(())
        })
        .unwrap();
        assert_eq!(records, 201);
        let final_drift = (osc.energy(dp.state()) - e0).abs() / e0;
        (max_drift.max(final_drift), st)
    }

    #[test]
    fn dp54_energy_conservation() {
        // A correct DP5(4) drifts by a few times 1e-9 at rtol = atol = 1e-10 over 10
        // periods (scipy's RK45: 3.3e-9 on the same problem), and the drift is
        // proportional to the tolerance: < 1e-9 needs rtol = atol = 1e-11.
        let (d10, st10) = energy_drift(1e-10);
        let (d11, st11) = energy_drift(1e-11);
        println!("DP54 energy drift over 10 periods: tol 1e-10 -> {d10:.2e} ({st10:?}); tol 1e-11 -> {d11:.2e} ({st11:?})");
        assert!(d10 < 5e-9, "{d10}");
        assert!(d11 < 1e-9, "{d11}");
        assert!(d11 < d10 / 3.0);
    }

    #[test]
    fn dp54_dense_output_between_steps() {
        let mut sys = Oscillator { omega: 1.0 };
        let mut dp = DormandPrince54::new(2, Dp54Options::with_tolerances(1e-8, 1e-8)).unwrap();
        let mut max_err: f64 = 0.0;
        let mut times = Vec::new();
        let st = integrate(&mut sys, &mut dp, 0.0, &[1.0, 0.0], 10.0, 1e-3, |t, x| {
            let osc = Oscillator { omega: 1.0 };
            max_err = max_err.max(err2(x, &osc.exact(t)));
            times.push(t);
            Ok(())
        })
        .unwrap();
        println!(
            "dense output: max error {max_err:.2e} over {} records, {st:?}",
            times.len()
        );
        assert_eq!(times.len(), 10_001);
        assert!(st.steps * 20 < times.len(), "steps {}", st.steps);
        assert!(max_err < 1e-7, "{max_err}");
        for (k, &t) in times.iter().enumerate() {
            if k + 1 == times.len() {
                assert_eq!(t, 10.0);
            } else {
                assert_eq!(t, k as f64 * 1e-3);
            }
        }
        // Direct query inside and outside the last step.
        let mut dp = DormandPrince54::new(2, Dp54Options::with_tolerances(1e-9, 1e-9)).unwrap();
        Integrator::<Oscillator>::init(&mut dp, &mut sys, 0.0, &[1.0, 0.0]).unwrap();
        assert!(dp.dense_output(0.1).is_err());
        dp.step(&mut sys, 100.0).unwrap();
        let (a, b) = (dp.t_prev(), dp.t());
        assert!(b > a);
        let tm = 0.5 * (a + b);
        let y = dp.dense_output(tm).unwrap().to_vec();
        assert!(err2(&y, &sys.exact(tm)) < 1e-8);
        assert_eq!(dp.dense_output(a).unwrap(), &[1.0, 0.0]);
        let e = dp.dense_output(b + 1.0).unwrap_err();
        assert!(e.to_string().contains("dense output requested"), "{e}");
    }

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

    /// Fails when evaluated at t > t_fail.
    struct Failing {
        inner: Oscillator,
        t_fail: f64,
    }
    impl OdeSystem for Failing {
        type Error = Fail;
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), Fail> {
            if t > self.t_fail {
                return Err(Fail(t));
            }
            self.inner.rhs(t, x, dxdt)
        }
    }
    impl SecondOrderSystem for Failing {
        fn n_pos(&self) -> usize {
            1
        }
    }

    #[test]
    fn rhs_errors_propagate_with_time() {
        let integrators: Vec<AnyIntegrator> = vec![
            PaperScheme::new(2, 0.01).unwrap().into(),
            Rk4::new(2, 0.01).unwrap().into(),
            DormandPrince54::new(2, Dp54Options::default())
                .unwrap()
                .into(),
        ];
        for mut integ in integrators {
            let mut sys = Failing {
                inner: Oscillator { omega: 1.0 },
                t_fail: 0.5,
            };
            let err = integrate(&mut sys, &mut integ, 0.0, &[1.0, 0.0], 1.0, 0.1, |_, _| {
                Ok(())
            })
            .unwrap_err();
            match &err {
                IntegrateError::System { t, source } => {
                    assert!(*t > 0.5 && *t < 0.75, "t = {t}");
                    assert_eq!(source.0, *t);
                }
                other => panic!("unexpected {other:?}"),
            }
            let msg = err.to_string();
            assert!(msg.contains("t = 0.5"), "{msg}");
            assert!(std::error::Error::source(&err).is_some());
            // The paper scheme evaluates at the start of a step only.
            assert!(integ.t() <= 0.51 + 1e-12);
        }
    }

    /// Returns NaN derivatives from t >= 1 on.
    struct NanAfter;
    impl OdeSystem for NanAfter {
        type Error = Fail;
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, t: f64, _x: &[f64], dxdt: &mut [f64]) -> Result<(), Fail> {
            dxdt[0] = if t >= 1.0 { f64::NAN } else { 1.0 };
            Ok(())
        }
    }

    #[test]
    fn non_finite_state_is_an_error() {
        let err = integrate(
            &mut NanAfter,
            &mut Rk4::new(1, 0.1).unwrap(),
            0.0,
            &[0.0],
            2.0,
            0.1,
            |_, _| Ok(()),
        )
        .unwrap_err();
        match err {
            IntegrateError::NonFiniteState { t, index: 0, value } => {
                assert!(value.is_nan());
                assert!((t - 1.0).abs() < 1e-9, "t = {t}");
            }
            other => panic!("{other:?}"),
        }
        let mut dp = DormandPrince54::new(1, Dp54Options::default()).unwrap();
        let err = integrate(&mut NanAfter, &mut dp, 0.0, &[0.0], 2.0, 0.1, |_, x| {
            assert!(x[0].is_finite());
            Ok(())
        })
        .unwrap_err();
        match err {
            IntegrateError::StepSizeTooSmall { t, err_norm, .. } => {
                assert!((t - 1.0).abs() < 1e-6, "t = {t}");
                assert!(err_norm.is_nan());
            }
            IntegrateError::NonFiniteDerivative { t, .. } => {
                assert!((1.0..1.0 + 1e-6).contains(&t))
            }
            other => panic!("{other:?}"),
        }
        // Non-finite initial state.
        let err = integrate(
            &mut Decay { lambda: 1.0 },
            &mut Rk4::new(1, 0.1).unwrap(),
            0.0,
            &[f64::INFINITY],
            1.0,
            0.1,
            |_, _| Ok(()),
        )
        .unwrap_err();
        assert!(matches!(err, IntegrateError::NonFiniteState { t, .. } if t == 0.0));
    }

    /// Rotation on the unit circle with a hook projecting back onto it.
    struct Circle {
        hook_calls: usize,
        last_hook_t: f64,
    }
    impl OdeSystem for Circle {
        type Error = Fail;
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), Fail> {
            dxdt[0] = -x[1];
            dxdt[1] = x[0];
            Ok(())
        }
        fn after_step(&mut self, t: f64, x: &mut [f64]) -> Result<bool, Fail> {
            self.hook_calls += 1;
            assert!(t > self.last_hook_t);
            self.last_hook_t = t;
            let r = x[0].hypot(x[1]);
            x[0] /= r;
            x[1] /= r;
            Ok(true)
        }
    }

    /// Runs `Circle`; with `fixed`, every recording instant ends a step and so must see
    /// the projected state.
    fn check_hook<I: Integrator<Circle>>(mut integ: I, fixed: bool) {
        let mut sys = Circle {
            hook_calls: 0,
            last_hook_t: -1.0,
        };
        let st = integrate(&mut sys, &mut integ, 0.0, &[1.0, 0.0], 6.0, 0.6, |_, x| {
            if fixed && (x[0].hypot(x[1]) - 1.0).abs() > 1e-15 {
                return Err("off the circle".into());
            }
            Ok(())
        })
        .unwrap();
        assert_eq!(sys.hook_calls, st.steps);
        assert_eq!(st.hook_changes, st.steps);
        assert!((sys.last_hook_t - 6.0).abs() < 1e-12);
        let x = integ.state();
        assert!((x[0].hypot(x[1]) - 1.0).abs() < 1e-15);
        assert!((x[0] - 6.0f64.cos()).abs() < 0.05);
    }

    #[test]
    fn after_step_hook_is_applied() {
        check_hook(Rk4::new(2, 0.3).unwrap(), true);
        check_hook(
            DormandPrince54::new(2, Dp54Options::with_tolerances(1e-3, 1e-3)).unwrap(),
            false,
        );
    }

    /// x' = c, with a hook that switches c once the step ends past 0.5.
    struct Switch {
        c: f64,
        switched_at: Option<f64>,
        report: bool,
    }
    impl OdeSystem for Switch {
        type Error = Fail;
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, _t: f64, _x: &[f64], dxdt: &mut [f64]) -> Result<(), Fail> {
            dxdt[0] = self.c;
            Ok(())
        }
        fn after_step(&mut self, t: f64, _x: &mut [f64]) -> Result<bool, Fail> {
            if self.switched_at.is_none() && t >= 0.5 {
                self.switched_at = Some(t);
                self.c = -2.0;
                return Ok(self.report);
            }
            Ok(false)
        }
    }

    #[test]
    fn hook_change_discards_fsal_stage() {
        let run = |report: bool| {
            let mut sys = Switch {
                c: 1.0,
                switched_at: None,
                report,
            };
            let opts = Dp54Options {
                h_init: Some(0.3),
                h_max: 0.3,
                ..Dp54Options::default()
            };
            let mut dp = DormandPrince54::new(1, opts).unwrap();
            let st = integrate(&mut sys, &mut dp, 0.0, &[0.0], 2.0, 0.25, |_, _| Ok(())).unwrap();
            let ts = sys.switched_at.unwrap();
            (dp.state()[0], ts + -2.0 * (2.0 - ts), st)
        };
        let (x, exact, st) = run(true);
        assert!((x - exact).abs() < 1e-12, "{x} vs {exact}");
        assert_eq!(st.hook_changes, 1);
        // 1 initial evaluation + 6 per attempt + 1 re-evaluation after the change.
        assert_eq!(st.rhs_evals, 1 + 6 * (st.steps + st.rejected) + 1);
        assert_eq!(st.rejected, 0);
        // Not reporting the change leaves the stale FSAL stage in use: the error
        // estimate sees the inconsistency and the step is rejected (repeatedly).
        let (_, _, stale) = run(false);
        assert!(stale.rejected > 0, "{stale:?}");
    }

    #[test]
    fn record_grid_is_exact() {
        let mut sys = Oscillator { omega: 1.0 };
        for (t_end, expected_last) in [(1.3, 1.3), (1.32, 1.32)] {
            let mut integs: Vec<AnyIntegrator> = vec![
                Rk4::new(2, 0.01).unwrap().into(),
                PaperScheme::new(2, 0.01).unwrap().into(),
                DormandPrince54::new(2, Dp54Options::default())
                    .unwrap()
                    .into(),
            ];
            for integ in &mut integs {
                let mut times = Vec::new();
                integrate(&mut sys, integ, 0.3, &[1.0, 0.0], t_end, 0.05, |t, _| {
                    times.push(t);
                    Ok(())
                })
                .unwrap();
                let n_full = 20;
                assert_eq!(
                    times.len(),
                    if t_end == 1.3 { n_full + 1 } else { n_full + 2 }
                );
                for (k, &t) in times.iter().enumerate().take(n_full) {
                    assert_eq!(t, 0.3 + k as f64 * 0.05);
                }
                assert_eq!(*times.last().unwrap(), expected_last);
                assert_eq!(integ.t(), t_end);
            }
        }
        // Zero-length run records t0 only.
        let mut n = 0;
        integrate(
            &mut sys,
            &mut Rk4::new(2, 0.1).unwrap(),
            1.0,
            &[1.0, 0.0],
            1.0,
            0.1,
            |t, _| {
                assert_eq!(t, 1.0);
                n += 1;
                Ok(())
            },
        )
        .unwrap();
        assert_eq!(n, 1);
    }

    #[test]
    fn invalid_arguments_are_reported() {
        let mut sys = Oscillator { omega: 1.0 };
        let ok = |_: f64, _: &[f64]| Ok(());
        let mut rk = Rk4::new(2, 0.01).unwrap();
        let e = integrate(&mut sys, &mut rk, 0.0, &[1.0, 0.0], 1.0, 0.015, ok).unwrap_err();
        assert!(matches!(
            e,
            IntegrateError::RecordIntervalNotMultiple { .. }
        ));
        assert!(e.to_string().contains("multiple"), "{e}");
        let e = integrate(&mut sys, &mut rk, 0.0, &[1.0, 0.0], 1.0, 0.005, ok).unwrap_err();
        assert!(matches!(
            e,
            IntegrateError::RecordIntervalNotMultiple { .. }
        ));
        // 0.03 / 0.01 is not exactly 3 in floating point, but within tolerance.
        integrate(&mut sys, &mut rk, 0.0, &[1.0, 0.0], 0.3, 0.03, ok).unwrap();
        let e = integrate(&mut sys, &mut rk, 1.0, &[1.0, 0.0], 0.5, 0.1, ok).unwrap_err();
        assert!(matches!(e, IntegrateError::InvalidParameter(p) if p.name == "t_end"));
        let e = integrate(&mut sys, &mut rk, 0.0, &[1.0, 0.0], 1.0, 0.0, ok).unwrap_err();
        assert!(matches!(e, IntegrateError::InvalidParameter(p) if p.name == "record_dt"));
        let e = integrate(&mut sys, &mut rk, 0.0, &[1.0], 1.0, 0.1, ok).unwrap_err();
        assert!(matches!(
            e,
            IntegrateError::Dimension {
                expected: 2,
                found: 1,
                ..
            }
        ));
        let mut rk3 = Rk4::new(3, 0.01).unwrap();
        let e = integrate(&mut sys, &mut rk3, 0.0, &[1.0, 0.0, 0.0], 1.0, 0.1, ok).unwrap_err();
        assert!(matches!(e, IntegrateError::Dimension { .. }));
        assert!(Rk4::new(2, 0.0).is_err());
        assert!(Rk4::new(2, f64::NAN).is_err());
        assert!(PaperScheme::new(3, 0.1).is_err());
        let bad = [
            Dp54Options::with_tolerances(-1.0, 1.0),
            Dp54Options::with_tolerances(0.0, 0.0),
            Dp54Options {
                fac_min: 2.0,
                ..Default::default()
            },
            Dp54Options {
                h_init: Some(0.0),
                ..Default::default()
            },
            Dp54Options {
                h_max: f64::NAN,
                ..Default::default()
            },
            Dp54Options {
                max_steps: 0,
                ..Default::default()
            },
        ];
        for o in bad {
            assert!(DormandPrince54::new(2, o).is_err());
        }
        // Stepping before init / backwards.
        assert!(matches!(
            Integrator::<Oscillator>::step(&mut Rk4::new(2, 0.1).unwrap(), &mut sys, 1.0),
            Err(IntegrateError::NotInitialized)
        ));
        let mut dp = DormandPrince54::new(2, Dp54Options::default()).unwrap();
        Integrator::<Oscillator>::init(&mut dp, &mut sys, 0.0, &[1.0, 0.0]).unwrap();
        assert!(matches!(
            dp.step(&mut sys, 0.0),
            Err(IntegrateError::InvalidParameter(_))
        ));
        assert!(dp.step(&mut sys, f64::NAN).is_err());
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

    #[test]
    fn observer_errors_propagate() {
        let mut sys = Oscillator { omega: 1.0 };
        let e = integrate(
            &mut sys,
            &mut DormandPrince54::new(2, Dp54Options::default()).unwrap(),
            0.0,
            &[1.0, 0.0],
            1.0,
            0.1,
            |t, _| {
                if t > 0.45 {
                    Err(format!("disk full at {t}").into())
                } else {
                    Ok(())
                }
            },
        )
        .unwrap_err();
        match &e {
            IntegrateError::Observer { t, source } => {
                assert!((t - 0.5).abs() < 1e-12);
                assert!(source.to_string().contains("disk full"));
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn step_limits_are_enforced() {
        let mut sys = Oscillator { omega: 1.0 };
        let opts = Dp54Options {
            max_steps: 10,
            ..Dp54Options::with_tolerances(1e-10, 1e-10)
        };
        let e = integrate(
            &mut sys,
            &mut DormandPrince54::new(2, opts).unwrap(),
            0.0,
            &[1.0, 0.0],
            100.0,
            1.0,
            |_, _| Ok(()),
        )
        .unwrap_err();
        assert!(
            matches!(e, IntegrateError::TooManySteps { max_steps: 10, .. }),
            "{e}"
        );
        let opts = Dp54Options {
            h_min: 0.5,
            ..Dp54Options::with_tolerances(1e-12, 1e-12)
        };
        let e = integrate(
            &mut sys,
            &mut DormandPrince54::new(2, opts).unwrap(),
            0.0,
            &[1.0, 0.0],
            10.0,
            1.0,
            |_, _| Ok(()),
        )
        .unwrap_err();
        match e {
            IntegrateError::StepSizeTooSmall {
                h, h_min, err_norm, ..
            } => {
                assert!(h <= h_min && h_min == 0.5);
                assert!(err_norm > 1.0);
            }
            other => panic!("{other:?}"),
        }
    }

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
