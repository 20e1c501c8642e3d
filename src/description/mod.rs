//! What the user writes: the model format ([`spec`]), the expressions inside it
//! ([`expr`]) and URDF with `compound` extension elements ([`urdf`]).
//! Scenario files are read in [`crate::simulation::scenario`].

pub mod expr;
pub mod input;
pub mod spec;
pub mod urdf;
