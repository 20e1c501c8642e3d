//! Three equivalent formulations of the equations of motion behind one interface
//! ([`Formulation`], an [`crate::integrate::SecondOrderSystem`]):
//!
//! - [`BaumgarteSystem`]: the DAE plant in q with Baumgarte stabilisation (§5.1),
//!   M q̈ + Φ_qᵀλ = S + Q^A + P, Φ_q q̈ = −(Φ''[q̇, q̇] + αΦ + βΦ_q q̇), solved through the
//!   augmented (KKT) matrix [M Φ_qᵀ; Φ_q 0]. This is the paper's
//!   q̈ = ΘM⁻¹(S + Q^A + P) − Φ̄_q(Φ''[q̇, q̇] + αΦ + βΦ_q q̇) whenever M⁻¹ exists, and stays
//!   well defined when M is singular but positive definite on ker Φ_q (the loader's
//!   massless cylinder length q3);
//! - [`InputSpaceSystem`]: the input-space ODE (4.23) in y with q = f(y);
//! - [`OperationalSpaceSystem`]: the operational-space ODE (4.35) in w = (z, v) on
//!   charts, with chart transitions during the run.
//!
//! State layout of each: `[positions; velocities]`. No allocation per evaluation.

mod baumgarte;
mod input_space;
mod operational_space;
mod reduced;

pub use baumgarte::BaumgarteSystem;
pub use input_space::{qdot_from_input_velocity, InputSpaceSystem};
pub use operational_space::OperationalSpaceSystem;

use crate::dynamics::forces::Forces;
use crate::dynamics::{potential_energy, Dynamics};
use crate::error::{Error, Result};
use crate::integrate::SecondOrderSystem;
use crate::model::data::Data;
use crate::model::Model;
use nalgebra::DMatrix;

/// Which formulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FormulationKind {
    /// Baumgarte-stabilised DAE in q (§5.1).
    Baumgarte,
    /// Input-space ODE (4.23).
    InputSpace,
    /// Operational-space ODE (4.35) on charts.
    OperationalSpace,
}

impl std::str::FromStr for FormulationKind {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "baumgarte" | "dae" => Ok(FormulationKind::Baumgarte),
            "input_space" | "input" => Ok(FormulationKind::InputSpace),
            "operational_space" | "operational" => Ok(FormulationKind::OperationalSpace),
            _ => Err(format!(
                "unknown formulation '{s}': use baumgarte, input_space or operational_space"
            )),
        }
    }
}

/// The common interface of the formulations.
pub trait Formulation: SecondOrderSystem<Error = Error> {
    /// Which formulation.
    fn kind(&self) -> FormulationKind;
    /// q and q̇ at state x (solving the kinematics where needed).
    fn configuration(&mut self, x: &[f64], q: &mut [f64], qdot: &mut [f64]) -> Result<()>;
    /// Chart transitions so far (operational space only).
    fn chart_transitions(&self) -> usize {
        0
    }
    /// The model.
    fn model(&self) -> &Model;
}

/// Energies and constraint residual at (q, q̇), for recording.
#[derive(Debug, Clone, Copy, Default)]
pub struct Energies {
    /// T = ½ q̇ᵀ M q̇.
    pub kinetic: f64,
    /// Gravity plus limit-spring potential.
    pub potential: f64,
    /// |Φ(q)|.
    pub constraint_residual: f64,
}

/// Evaluates energies with its own scratch (no allocation).
#[derive(Debug, Clone)]
pub struct EnergyMeter {
    data: Data,
    dynamics: Dynamics,
}

impl EnergyMeter {
    /// For `model`.
    pub fn new(model: &Model) -> Self {
        EnergyMeter {
            data: Data::new(model),
            dynamics: Dynamics::new(model),
        }
    }

    /// Energies at (q, q̇).
    pub fn measure(&mut self, model: &Model, forces: &Forces, q: &[f64], qdot: &[f64]) -> Energies {
        self.dynamics.update(model, &mut self.data, q, qdot);
        Energies {
            kinetic: self.dynamics.kinetic_energy(),
            potential: potential_energy(model, &self.data) + forces.potential(model, q, &self.data),
            constraint_residual: self.data.phi.norm(),
        }
    }

    /// The mass matrix of the last measurement.
    pub fn mass_matrix(&self) -> &DMatrix<f64> {
        &self.dynamics.m
    }
}

/// Whether a force element reads the body Jacobians of [`Data`] (proximity forces
/// map their contact forces through point Jacobians).
fn needs_body_jacobians(forces: &Forces) -> bool {
    forces
        .elements
        .iter()
        .any(|e| matches!(e, crate::dynamics::forces::ForceElement::Proximity))
}

/// The error for compiled terms with forces that read the body Jacobians.
fn refuse_compiled_with_body_jacobians(forces: &Forces, formulation: &str) -> Result<()> {
    if needs_body_jacobians(forces) {
        return Err(Error::numerical(
            formulation,
            "proximity forces read the body Jacobians, which compiled terms do not give",
            vec![],
            Some(
                "use the generic evaluation (do not call use_compiled_terms) with proximity forces"
                    .into(),
            ),
        ));
    }
    Ok(())
}

/// Whether a force element reads the outputs' rows of [`Data`] (s_q: task forces;
/// the inputs' r_q is always current, [`Data::set_output_rows`]).
fn forces_read_output_rows(forces: &Forces) -> bool {
    use crate::dynamics::forces::ForceElement;
    forces
        .elements
        .iter()
        .any(|e| matches!(e, ForceElement::Task { .. }))
}

/// Whether a force element reads M from [`Dynamics`] (kinetic damping −c M q̇).
fn forces_read_mass_matrix(forces: &Forces) -> bool {
    forces.elements.iter().any(|e| {
        matches!(
            e,
            crate::dynamics::forces::ForceElement::KineticDamping { .. }
        )
    })
}

fn force_err(e: crate::dynamics::forces::ForceError, model: &Model, q: &[f64]) -> Error {
    Error::numerical(
        "force evaluation",
        e.to_string(),
        model.named_configuration(q),
        None,
    )
}
