//! The operational-space ODE (4.35) in w = (z, v) on charts, with chart
//! transitions, solved through the constrained system (`src/formulation/reduced.rs`).

use super::reduced::ReducedEquations;
use super::{Formulation, FormulationKind};
use crate::codegen::CompiledTerms;
use crate::dynamics::forces::Forces;
use crate::dynamics::Dynamics;
use crate::error::{Error, Result};
use crate::integrate::{OdeSystem, SecondOrderSystem};
use crate::kinematics::chart::ChartTracker;
use crate::model::data::Data;
use crate::model::Model;
use nalgebra::DVector;
use std::sync::Arc;

/// The operational-space ODE (4.35) in w = (z, v):
/// HᵀMH ẅ + Hᵀ(ME − S − Q^A − P) = 0, on charts with transitions, with
/// ẅ = (s_q q̈ + s''[q̇, q̇], Vᵀ q̈) from q̈ of the constrained system
/// (`src/formulation/reduced.rs`).
#[derive(Debug, Clone)]
pub struct OperationalSpaceSystem<'a> {
    model: &'a Model,
    forces: &'a Forces,
    /// Chart and evaluator.
    pub tracker: ChartTracker,
    /// Dynamics terms of the last evaluation.
    pub dynamics: Dynamics,
    /// Generalized applied force P of the last evaluation.
    pub p: DVector<f64>,
    reduced: ReducedEquations,
}

impl<'a> OperationalSpaceSystem<'a> {
    /// With a chart at the assembled configuration `q0`.
    pub fn new(model: &'a Model, forces: &'a Forces, q0: &[f64]) -> Result<Self> {
        let k = model.nq();
        let mut tracker = ChartTracker::new(model, q0)?;
        tracker.eval.opts.body_jacobians = super::needs_body_jacobians(forces);
        // B is read only through q̇, which compute_qdot checks a posteriori
        tracker.eval.opts.b_at_solution = false;
        Ok(OperationalSpaceSystem {
            model,
            forces,
            tracker,
            dynamics: Dynamics::new(model),
            p: DVector::zeros(k),
            reduced: ReducedEquations::new(model, forces),
        })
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
        super::refuse_compiled_with_body_jacobians(self.forces, "operational-space ODE")?;
        self.tracker.eval.data.use_compiled_terms(self.model, terms)
    }

    /// Initial state [w0; ẇ0] = [s(q0); v̄ + Vᵀ(q0 − q̄); s_q q̇0; Vᵀ q̇0] on the current chart.
    pub fn initial_state(&self, q0: &[f64], qdot0: &[f64]) -> Vec<f64> {
        let mut d = Data::new(self.model);
        d.update_jacobians(self.model, q0);
        let qd = DVector::from_column_slice(qdot0);
        let zd = &d.s_q * &qd;
        let (v, vd) = self.tracker.reexpress(q0, qdot0);
        d.s.iter()
            .chain(v.iter())
            .chain(zd.iter())
            .chain(vd.iter())
            .copied()
            .collect()
    }

    fn kinematics(&mut self, x: &[f64]) -> Result<()> {
        let (m, n) = (self.model.nz(), self.model.ny());
        let (w, wd) = x.split_at(n);
        let tr = &mut self.tracker;
        tr.eval.solve(self.model, &tr.chart, &w[..m], &w[m..])?;
        // q̇ = H ẇ without H; q̈ comes from the constrained system, so E is not needed
        tr.eval.compute_qdot(self.model, &tr.chart, wd)
    }
}

impl OdeSystem for OperationalSpaceSystem<'_> {
    type Error = Error;
    fn dim(&self) -> usize {
        2 * self.model.ny()
    }
    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<()> {
        let n = self.model.ny();
        self.kinematics(x)?;
        let ev = &self.tracker.eval;
        self.reduced.accelerations(
            (self.model, self.forces, t),
            &ev.data,
            ev.qdot.as_slice(),
            &mut self.dynamics,
            &mut self.p,
            ("operational-space ODE", "HᵀMH"),
        )?;
        dxdt[..n].copy_from_slice(&x[n..]);
        ev.w_ddot(&self.tracker.chart, self.reduced.qdd(), &mut dxdt[n..]);
        Ok(())
    }

    /// Chart transitions (Fig. 4.3): when the tracker's policy trips at the accepted
    /// state, switch to a chart centred at the current configuration and re-express
    /// v = v̄_new, v̇ = V_newᵀ q̇ (z and ż are unchanged).
    fn after_step(&mut self, _t: f64, x: &mut [f64]) -> Result<bool> {
        let (m, n) = (self.model.nz(), self.model.ny());
        // The policy is checked on the evaluator's last state (the step's final
        // stage, close to the accepted one); only a transition re-solves at x.
        let Some(reason) = self.tracker.check_policy(self.model)? else {
            return Ok(false);
        };
        self.kinematics(x)?;
        let q = self.tracker.eval.q.clone();
        let qd = self.tracker.eval.qdot.clone();
        self.tracker
            .transition_at(self.model, q.as_slice(), reason)?;
        let (v, vd) = self.tracker.reexpress(q.as_slice(), qd.as_slice());
        for i in 0..n - m {
            x[m + i] = v[i];
            x[n + m + i] = vd[i];
        }
        // Prime the new chart's evaluator at the switched state.
        self.kinematics(x)?;
        Ok(true)
    }
}

impl SecondOrderSystem for OperationalSpaceSystem<'_> {
    fn n_pos(&self) -> usize {
        self.model.ny()
    }
}

impl Formulation for OperationalSpaceSystem<'_> {
    fn kind(&self) -> FormulationKind {
        FormulationKind::OperationalSpace
    }
    fn configuration(&mut self, x: &[f64], q: &mut [f64], qdot: &mut [f64]) -> Result<()> {
        self.kinematics(x)?;
        q.copy_from_slice(self.tracker.eval.q.as_slice());
        qdot.copy_from_slice(self.tracker.eval.qdot.as_slice());
        Ok(())
    }
    fn chart_transitions(&self) -> usize {
        self.tracker.transitions
    }
    fn model(&self) -> &Model {
        self.model
    }
}
