//! Reports on a model and on a run: the `check` report at q0 ([`check`]) with the
//! static holding forces ([`static_forces`]) and the self-motion basis in words
//! ([`self_motion_words`]), and the performance metrics of §5.3 ([`metrics`]).

pub mod check;
pub mod metrics;
pub mod self_motion_words;
pub mod static_forces;
