//! Reports on a model and on a run: the `check` report at q0 ([`check`]) and the
//! performance metrics of §5.3 ([`metrics`]).

pub mod check;
pub mod metrics;
