//! Static input forces that hold a machine against gravity at a configuration:
//! 0 = Q^A(q) + r_qᵀ P^y + Φ_qᵀ λ, i.e. Ω_qᵀ [λ; P^y] = −Q^A with
//! Ω_q = [Φ_q; r_q] (the inverse-dynamics form of the equations of motion at rest,
//! paper Eq. 2.8 with q̇ = q̈ = 0), and the chamber pressures of the hydraulic
//! actuators that carry them.

use crate::dynamics::Dynamics;
use crate::hydraulics::Chamber;
use crate::model::data::Data;
use crate::model::{CoordinateKind, JointKind, Model};
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// The holding force of one input.
#[derive(Debug, Clone, Serialize)]
pub struct StaticForce {
    /// Input coordinate name.
    pub input: String,
    /// Generalized force P^y_i (N, or N m for a rotation); positive extends.
    pub force: f64,
    /// `N` or `N m`.
    pub unit: String,
    /// Load pressure (Pa) if the input is hydraulic.
    pub pressure: Option<f64>,
    /// The chamber that carries it.
    pub chamber: Option<Chamber>,
    /// The actuator's pressure limit (Pa), if given.
    pub pressure_limit: Option<f64>,
}

/// P^y holding `model` at rest at `q` against gravity, or None where Ω_q is
/// singular (the inputs do not hold the configuration).
pub fn static_input_forces(model: &Model, q: &[f64]) -> Option<Vec<StaticForce>> {
    let (k, nc) = (model.nq(), model.nc());
    // Ω_q = [Φ_q; r_q] must be square and non-empty for the static balance.
    if k == 0 || nc + model.ny() != k {
        return None;
    }
    let mut d = Data::new(model);
    let mut dynamics = Dynamics::new(model);
    dynamics.update(model, &mut d, q, &vec![0.0; k]);
    let mut omega = DMatrix::zeros(k, k);
    d.omega_q_into(&mut omega);
    let rhs: DVector<f64> = -&dynamics.qa;
    let x = omega.transpose().lu().solve(&rhs)?;
    if x.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let out = model
        .inputs
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let force = x[nc + i];
            let coord = &model.coordinates[c.0];
            let rotary = matches!(coord.kind, CoordinateKind::Joint { joint, .. }
                if matches!(model.joints[joint.0].kind, JointKind::Revolute { .. }));
            let hyd = model.hydraulics.iter().find(|h| h.coord == *c);
            let pc = hyd.map(|h| h.pressure(force));
            StaticForce {
                input: coord.name.clone(),
                force,
                unit: if rotary { "N m" } else { "N" }.into(),
                pressure: pc.map(|p| p.0),
                chamber: pc.map(|p| p.1),
                pressure_limit: hyd.and_then(|h| h.pressure_limit),
            }
        })
        .collect();
    Some(out)
}
