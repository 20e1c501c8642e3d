//! # compound
//!
//! Kinematics, dynamics and control of redundant non-serial ("compound")
//! manipulators — the closed-loop, cylinder-driven machines of earth moving,
//! material handling and construction — after E. J. Haug and V. De Sapio,
//! *Extended Operational Space Kinematics, Dynamics, and Control of Redundant
//! Non-Serial Compound Robotic Manipulators* (2025).
//!
//! A model is described in YAML ([`description::spec`], `docs/format.md`), compiled into an
//! immutable [`Model`] ([`compile()`]), and evaluated into a preallocated [`Data`]:
//! constraints Φ(q), inputs y = r(q), outputs z = s(q), their Jacobians and second
//! directional derivatives, all from one generic implementation ([`kinematics::maps`])
//! differentiated with dual numbers.
//!
//! ```
//! use compound::{load_model, Data};
//! let model = load_model(concat!(env!("CARGO_MANIFEST_DIR"), "/models/material_loader.yaml")).unwrap();
//! assert_eq!((model.nq(), model.ny(), model.nz(), model.nv()), (7, 5, 3, 2));
//! let mut data = Data::new(&model);
//! data.update_jacobians(&model, &model.q_guess);
//! assert!(data.phi.norm() < 1e-12);
//! ```
#![warn(missing_docs)]

pub mod analysis;
pub mod codegen;
pub mod compile;
pub mod control;
pub mod description;
pub mod dynamics;
pub mod error;
pub mod formulation;
pub mod hydraulics;
pub mod integrate;
pub mod kinematics;
pub mod math;
pub mod model;
pub mod plot;
pub mod simulation;
#[doc(hidden)]
pub mod testing;
pub mod view;

pub use compile::{compile, compile_str, load_model, parse_model};
pub use error::{Error, Result};
pub use model::data::Data;
pub use model::Model;
