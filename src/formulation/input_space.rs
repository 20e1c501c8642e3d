//! The input-space ODE (4.23) in y with q = f(y), solved through the constrained
//! system (`src/formulation/reduced.rs`).

use super::reduced::ReducedEquations;
use super::{Formulation, FormulationKind};
use crate::codegen::CompiledTerms;
use crate::dynamics::forces::Forces;
use crate::dynamics::Dynamics;
use crate::error::{Error, Result};
use crate::integrate::{OdeSystem, SecondOrderSystem};
use crate::kinematics::forward_kinematics::ForwardKinematics;
use crate::model::Model;
use nalgebra::DVector;
use std::sync::Arc;

/// The input-space ODE (4.23): f'ᵀMf' ÿ + f'ᵀ(MK − S − Q^A − P) = 0, q = f(y), with
/// ÿ = r_q q̈ + r''[q̇, q̇] from q̈ of the constrained system (`src/formulation/reduced.rs`).
#[derive(Debug, Clone)]
pub struct InputSpaceSystem<'a> {
    model: &'a Model,
    forces: &'a Forces,
    /// Forward kinematics solver (warm-started). Its data holds Φ, r and their
    /// derivatives at the last evaluation; s and its derivatives only when a task
    /// force reads them (otherwise they are not evaluated, [`crate::Data::set_output_rows`]).
    pub fk: ForwardKinematics,
    /// Dynamics terms of the last evaluation.
    pub dynamics: Dynamics,
    /// Generalized applied force P of the last evaluation.
    pub p: DVector<f64>,
    qdot: DVector<f64>,
    reduced: ReducedEquations,
}

impl<'a> InputSpaceSystem<'a> {
    /// Warm-started at the assembled configuration `q0`.
    pub fn new(model: &'a Model, forces: &'a Forces, q0: &[f64]) -> Self {
        let k = model.nq();
        let mut fk = ForwardKinematics::new(model, q0);
        fk.opts.body_jacobians = super::needs_body_jacobians(forces);
        // the ODE reads Φ, r and their derivatives; s only for task forces
        fk.data
            .set_output_rows(super::forces_read_output_rows(forces));
        InputSpaceSystem {
            model,
            forces,
            fk,
            dynamics: Dynamics::new(model),
            p: DVector::zeros(k),
            qdot: DVector::zeros(k),
            reduced: ReducedEquations::new(model, forces),
        }
    }

    /// Evaluate the kinematic and dynamics terms with code generated for this
    /// model (`compound codegen`, [`crate::codegen`], [`crate::Data::use_compiled_terms`])
    /// instead of the derivative passes and the recursive dynamics: the same
    /// numbers to rounding.
    ///
    /// # Errors
    /// Terms generated from another model, and forces that read the body
    /// Jacobians (proximity), which the generated code does not give.
    pub fn use_compiled_terms(&mut self, terms: Arc<dyn CompiledTerms>) -> Result<()> {
        super::refuse_compiled_with_body_jacobians(self.forces, "input-space ODE")?;
        self.fk.data.use_compiled_terms(self.model, terms)
    }

    /// Initial state [y0; ẏ0] from (q0, q̇0).
    pub fn initial_state(&self, q0: &[f64], qdot0: &[f64]) -> Vec<f64> {
        let y: Vec<f64> = self.model.inputs.iter().map(|c| q0[c.0]).collect();
        let yd: Vec<f64> = self.model.inputs.iter().map(|c| qdot0[c.0]).collect();
        y.into_iter().chain(yd).collect()
    }

    /// q = f(y), q̇ and the second-order pass along it (K is not needed).
    fn kinematics(&mut self, x: &[f64]) -> Result<()> {
        let n = self.model.ny();
        let (y, yd) = x.split_at(n);
        self.fk.solve(self.model, y)?;
        self.fk.qdot_into(self.model, yd, &mut self.qdot)
    }
}

impl OdeSystem for InputSpaceSystem<'_> {
    type Error = Error;
    fn dim(&self) -> usize {
        2 * self.model.ny()
    }
    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<()> {
        let n = self.model.ny();
        self.kinematics(x)?;
        let data = &self.fk.data;
        self.reduced.accelerations(
            (self.model, self.forces, t),
            data,
            self.qdot.as_slice(),
            &mut self.dynamics,
            &mut self.p,
            ("input-space ODE", "f'ᵀ M f'"),
        )?;
        self.reduced.map_inputs(self.model, &data.r_dd);
        dxdt[..n].copy_from_slice(&x[n..]);
        dxdt[n..].copy_from_slice(self.reduced.rhs.as_slice());
        Ok(())
    }
}

impl SecondOrderSystem for InputSpaceSystem<'_> {
    fn n_pos(&self) -> usize {
        self.model.ny()
    }
}

impl Formulation for InputSpaceSystem<'_> {
    fn kind(&self) -> FormulationKind {
        FormulationKind::InputSpace
    }
    fn configuration(&mut self, x: &[f64], q: &mut [f64], qdot: &mut [f64]) -> Result<()> {
        self.kinematics(x)?;
        q.copy_from_slice(self.fk.q.as_slice());
        qdot.copy_from_slice(self.qdot.as_slice());
        Ok(())
    }
    fn model(&self) -> &Model {
        self.model
    }
}

/// q̇0 = f'(y0) ẏ0 at the assembled configuration q0 (inputs' velocities given).
pub fn qdot_from_input_velocity(model: &Model, q0: &[f64], ydot0: &[f64]) -> Result<Vec<f64>> {
    let mut fk = ForwardKinematics::new(model, q0);
    let y0: Vec<f64> = model.inputs.iter().map(|c| q0[c.0]).collect();
    fk.solve(model, &y0)?;
    let mut qd = DVector::zeros(model.nq());
    let mut kt = DVector::zeros(model.nq());
    fk.k_term_into(model, ydot0, &mut qd, &mut kt)?;
    Ok(qd.iter().copied().collect())
}
