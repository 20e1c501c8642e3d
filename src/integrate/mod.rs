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

mod any;
mod common;
mod dormand_prince;
mod driver;
mod error;
mod fixed_step;
mod integrator;
mod paper_scheme;
mod rk4;
mod system;
#[cfg(test)]
mod test_systems;
#[cfg(test)]
mod tests;

pub use any::AnyIntegrator;
pub use dormand_prince::{DormandPrince54, Dp54Options};
pub use driver::{integrate, integrate_with};
use error::invalid;
pub use error::{DenseOutputError, IntegrateError, InvalidParameter, ObserverError};
pub use integrator::{Integrator, IntegratorState, Stats};
pub use paper_scheme::PaperScheme;
pub use rk4::Rk4;
pub use system::{OdeSystem, SecondOrderSystem};
