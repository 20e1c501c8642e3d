//! What the user writes: the model format ([`spec`]), the expressions inside it
//! ([`expr`]), URDF with `compound` extension elements ([`urdf`]) and scenario
//! files ([`scenario`]; compiled in [`crate::simulation::scenario`]).

pub mod expr;
pub mod input;
pub mod scenario;
pub mod spec;
pub mod urdf;
