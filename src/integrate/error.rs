//! Errors of the integrators and of the driver.

use thiserror::Error;

/// Error type an observer passed to [`integrate`](crate::integrate::integrate) may return. Any `std::error::Error +
/// Send + Sync` converts into it with `?` or `.into()`.
pub type ObserverError = Box<dyn std::error::Error + Send + Sync + 'static>;
/// An invalid parameter of an integrator or of [`integrate`](crate::integrate::integrate).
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

pub(super) fn invalid(name: &'static str, value: f64, reason: &'static str) -> InvalidParameter {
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

/// Errors of the integrators and of [`integrate`](crate::integrate::integrate); `E` is the system's error type.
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
        /// [`OdeSystem::dim`](crate::integrate::OdeSystem::dim).
        dim: usize,
        /// [`SecondOrderSystem::n_pos`](crate::integrate::SecondOrderSystem::n_pos).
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
