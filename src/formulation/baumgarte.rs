//! The Baumgarte-stabilised DAE plant in q (§5.1), solved through the augmented
//! (KKT) matrix [M Φ_qᵀ; Φ_q 0].

use super::{force_err, Formulation, FormulationKind};
use super::{forces_read_mass_matrix, forces_read_output_rows, needs_body_jacobians};
use crate::codegen::CompiledTerms;
use crate::dynamics::constrained::ConstrainedSolve;
use crate::dynamics::forces::Forces;
use crate::dynamics::Dynamics;
use crate::error::{Error, Result};
use crate::integrate::{OdeSystem, SecondOrderSystem};
use crate::math::linalg::LuWorkspace;
use crate::model::data::Data;
use crate::model::Model;
use nalgebra::{DMatrix, DVector};
use std::sync::Arc;

/// The Baumgarte-stabilised DAE plant in q (§5.1).
pub struct BaumgarteSystem<'a> {
    model: &'a Model,
    forces: &'a Forces,
    /// α (default 100).
    pub alpha: f64,
    /// β (default 20).
    pub beta: f64,
    /// Project q and q̇ back onto Φ = 0, Φ_q q̇ = 0 after each accepted step.
    pub project: bool,
    /// Kinematic data of the last evaluation: Φ, r and their derivatives always; s
    /// and its derivatives only when the controller or a task force reads them
    /// (otherwise they are not evaluated, [`Data::set_output_rows`]).
    pub data: Data,
    /// Dynamics terms of the last evaluation. On the articulated-body path its M is
    /// not assembled (all NaN; [`Dynamics::ensure_mass_matrix`] gives it).
    pub dynamics: Dynamics,
    /// Generalized applied force P of the last evaluation.
    pub p: DVector<f64>,
    /// Constraint multipliers λ of the last evaluation.
    pub lambda: DVector<f64>,
    /// A controller whose force P^q is added to the applied forces.
    pub controller: Option<Box<dyn crate::control::Controller + 'a>>,
    /// The controller's P^q at the last evaluation.
    pub control: DVector<f64>,
    solver: ConstrainedSolve,
    rhs: DVector<f64>,
    rhs_c: DVector<f64>,
    jjt: DMatrix<f64>,
    lu_c: LuWorkspace,
    tmp_c: DVector<f64>,
    corr: DVector<f64>,
    qbuf: DVector<f64>,
    body_jacobians: bool,
    /// A controller or force element reads M (so it is assembled before them).
    needs_mass_matrix: bool,
    /// A force element reads s_q (so the passes evaluate s).
    forces_read_output_rows: bool,
    /// Generated terms of the model ([`BaumgarteSystem::use_compiled_terms`]).
    compiled: Option<Arc<dyn CompiledTerms>>,
    /// Whether the last evaluation used them.
    used_compiled: bool,
}

impl<'a> BaumgarteSystem<'a> {
    /// With α = 100, β = 20 and no projection.
    pub fn new(model: &'a Model, forces: &'a Forces) -> Self {
        let (k, nc) = (model.nq(), model.nc());
        BaumgarteSystem {
            model,
            forces,
            alpha: 100.0,
            beta: 20.0,
            project: false,
            data: Data::new(model),
            dynamics: Dynamics::new(model),
            p: DVector::zeros(k),
            lambda: DVector::zeros(nc),
            controller: None,
            control: DVector::zeros(k),
            solver: ConstrainedSolve::for_model(model),
            rhs: DVector::zeros(k),
            rhs_c: DVector::zeros(nc),
            jjt: DMatrix::zeros(nc, nc),
            lu_c: LuWorkspace::new(nc),
            tmp_c: DVector::zeros(nc),
            corr: DVector::zeros(k),
            qbuf: DVector::zeros(k),
            body_jacobians: needs_body_jacobians(forces),
            needs_mass_matrix: forces_read_mass_matrix(forces),
            forces_read_output_rows: forces_read_output_rows(forces),
            compiled: None,
            used_compiled: false,
        }
    }

    /// Evaluate Φ, its derivatives, M, S and Q^A (and s with its derivatives) with
    /// code generated for this model (`compound codegen`, [`crate::codegen`])
    /// instead of the derivative passes and the recursive dynamics: the same
    /// numbers to rounding, in one straight-line call. Used on every evaluation
    /// without a controller (a controller may read more of [`Data`] than the
    /// generated code gives: with one the generic evaluation runs;
    /// [`BaumgarteSystem::used_compiled_terms`] says which ran).
    ///
    /// # Errors
    /// Terms generated from another model (fingerprint or dimensions), and forces
    /// that read the body Jacobians (proximity), which the generated code does not
    /// give.
    pub fn use_compiled_terms(&mut self, terms: Arc<dyn CompiledTerms>) -> Result<()> {
        crate::codegen::check_terms(self.model, &*terms)?;
        super::refuse_compiled_with_body_jacobians(self.forces, "Baumgarte DAE")?;
        self.compiled = Some(terms);
        Ok(())
    }

    /// Whether the last [`BaumgarteSystem::acceleration`] evaluated the terms with
    /// the compiled code ([`BaumgarteSystem::use_compiled_terms`]).
    pub fn used_compiled_terms(&self) -> bool {
        self.used_compiled
    }

    /// Initial state [q0; q̇0].
    pub fn initial_state(&self, q0: &[f64], qdot0: &[f64]) -> Vec<f64> {
        q0.iter().chain(qdot0).copied().collect()
    }

    /// The constrained solve (to choose its path, e.g. `small_limit`).
    pub fn solver_mut(&mut self) -> &mut ConstrainedSolve {
        &mut self.solver
    }

    /// Whether the last [`BaumgarteSystem::acceleration`] solved through the
    /// articulated-body factorisation of M⁻¹ ([`crate::dynamics::aba`]).
    pub fn used_articulated(&self) -> bool {
        self.solver.used_articulated
    }

    /// Whether the last [`BaumgarteSystem::acceleration`] fell back to the dense LU
    /// of the augmented matrix (the structured solve's Cholesky failed).
    pub fn used_dense_fallback(&self) -> bool {
        self.solver.used_fallback
    }

    /// q̈ at (t, q, q̇) into `qdd`.
    pub fn acceleration(&mut self, t: f64, q: &[f64], qd: &[f64], qdd: &mut [f64]) -> Result<()> {
        let model = self.model;
        // taken out while the terms are evaluated into `self` (put back below)
        let compiled = match self.controller {
            None => self.compiled.take(),
            Some(_) => None,
        };
        self.used_compiled = compiled.is_some();
        let evaluated = match &compiled {
            Some(terms) => {
                // s only for task forces (there is no controller on this path)
                let outputs = self.forces_read_output_rows;
                let (data, dynamics) = (&mut self.data, &mut self.dynamics);
                crate::codegen::evaluate_into(model, &**terms, (q, qd), outputs, data, dynamics)
            }
            None => {
                self.generic_terms(q, qd);
                Ok(())
            }
        };
        if compiled.is_some() {
            self.compiled = compiled;
        }
        evaluated?;
        self.forces_and_solve(t, q, qd, qdd)
    }

    /// Φ, r, s and their derivatives into [`BaumgarteSystem::data`], M, S, Q^A
    /// into [`BaumgarteSystem::dynamics`], by the passes and recursive algorithms.
    fn generic_terms(&mut self, q: &[f64], qd: &[f64]) {
        let nc = self.model.nc();
        let model = self.model;
        // The recursive dynamics needs no body Jacobians; only proximity forces do.
        // Without constraints, controller or force elements (an open tree under
        // gravity) nothing reads Φ, r, s or their derivatives: M, S and Q^A suffice.
        let controlled = self.controller.is_some();
        let constrained_or_driven = nc > 0 || controlled || !self.forces.elements.is_empty();
        // Only a controller and task forces read s; the DAE itself reads Φ and its
        // derivatives (and input forces r_q, always current).
        self.data
            .set_output_rows(controlled || self.forces_read_output_rows);
        if self.body_jacobians {
            self.data.update_jacobians(model, q);
        } else if constrained_or_driven {
            self.data.update_kinematic_jacobians(model, q);
        }
        if constrained_or_driven {
            self.data.update_second_order(model, q, qd);
        }
        // M is read by controllers, kinetic damping and the matrix solves; the
        // articulated-body solve needs only the tree (M stays NaN, never stale).
        let mass = controlled || self.needs_mass_matrix || self.solver.reads_mass_matrix();
        match (self.body_jacobians || constrained_or_driven, mass) {
            // Reuses the poses, joint columns and body velocities of those passes.
            (true, true) => self.dynamics.assemble(model, &self.data, qd),
            (true, false) => self.dynamics.assemble_terms(model, &self.data, qd),
            (false, true) => self.dynamics.assemble_at(model, q, qd),
            (false, false) => self.dynamics.assemble_terms_at(model, q, qd),
        }
    }

    /// From the terms: the applied and control forces, then q̈ and λ of the
    /// augmented system.
    fn forces_and_solve(&mut self, t: f64, q: &[f64], qd: &[f64], qdd: &mut [f64]) -> Result<()> {
        let model = self.model;
        self.forces
            .generalized(model, t, q, qd, &self.data, &self.dynamics, &mut self.p)
            .map_err(|e| force_err(e, model, q))?;
        if let Some(c) = self.controller.as_mut() {
            c.control(
                model,
                t,
                q,
                qd,
                &self.data,
                &self.dynamics,
                &mut self.control,
            )?;
            self.p += &self.control;
        }
        let (s, qa, p) = (&self.dynamics.velocity_product, &self.dynamics.qa, &self.p);
        for (i, f) in self.rhs.as_mut_slice().iter_mut().enumerate() {
            *f = s[i] + qa[i] + p[i];
        }
        let d = &self.data;
        let (phi, phi_d, phi_dd) = (d.phi.as_slice(), d.phi_d.as_slice(), d.phi_dd.as_slice());
        let (alpha, beta) = (self.alpha, self.beta);
        for (r, g) in self.rhs_c.as_mut_slice().iter_mut().enumerate() {
            *g = -(phi_dd[r] + alpha * phi[r] + beta * phi_d[r]);
        }
        if let Some(msg) = non_finite_force(model, &self.dynamics, &self.p, &self.rhs_c) {
            return Err(Error::numerical(
                "Baumgarte DAE",
                format!("{msg} at t = {t}"),
                model.named_configuration(q),
                Some("a force element or the controller produced it (a limit spring far beyond its limit, a force expression that blows up), or the state itself diverged: reduce the step or check the forces".into()),
            ));
        }
        // after compiled terms the tree is not current: the matrix path runs
        let solved = self.solver.solve_tree(
            model,
            &mut self.dynamics,
            &self.data.phi_q,
            &self.rhs,
            &self.rhs_c,
            qdd,
            &mut self.lambda,
        );
        if let Err(e) = solved {
            return Err(Error::numerical(
                "Baumgarte DAE",
                format!("the augmented matrix [M Φ_qᵀ; Φ_q 0] is singular at t = {t} ({e}): M is not positive definite on ker Φ_q or Φ_q has lost rank"),
                model.named_configuration(q),
                Some("check masses and inertias of all bodies, and that the configuration is not a constraint singularity".into()),
            ));
        }
        Ok(())
    }
}

/// The first non-finite or enormous (|x| > 1e150, beyond which the solve loses
/// every digit) term of the right-hand side, named: the force on a coordinate
/// (velocity-product S, gravity Q^A, applied P) or a constraint's velocity term.
fn non_finite_force(
    model: &Model,
    dynamics: &Dynamics,
    p: &DVector<f64>,
    rhs_c: &DVector<f64>,
) -> Option<String> {
    // |v| above this is called enormous (it would overflow the solve's products)
    const ENORMOUS: f64 = 1e150;
    let bad = |v: f64| !v.is_finite() || v.abs() > ENORMOUS;
    // One branch-free scan first (NaN fails `<=`); the diagnosis only on a hit.
    let terms = [&dynamics.velocity_product, &dynamics.qa, p, rhs_c];
    let all_fine = terms.iter().all(|t| {
        t.as_slice()
            .iter()
            .fold(true, |ok, v| ok & (v.abs() <= ENORMOUS))
    });
    if all_fine {
        return None;
    }
    for (i, c) in model.coordinates.iter().enumerate() {
        for (what, v) in [
            ("the velocity-product force S", dynamics.velocity_product[i]),
            ("gravity Q^A", dynamics.qa[i]),
            ("the applied force P", p[i]),
        ] {
            if bad(v) {
                return Some(format!(
                    "{what} on coordinate '{}' is {} ({v:e})",
                    c.name,
                    if v.is_finite() {
                        "enormous"
                    } else {
                        "not finite"
                    }
                ));
            }
        }
    }
    if let Some(r) = rhs_c.iter().position(|&v| bad(v)) {
        return Some(format!(
            "the constraint acceleration term −(Φ''[q̇, q̇] + αΦ + βΦ_q q̇) of row {r} is {:e} (the velocities diverged?)",
            rhs_c[r]
        ));
    }
    None
}

impl BaumgarteSystem<'_> {
    /// `corr` = Φ_qᵀ(Φ_qΦ_qᵀ)⁻¹ `tmp_c`: the minimum-norm correction that removes the
    /// constraint violation `tmp_c` (Φ_q from `data`).
    fn min_norm_correction(&mut self) -> Result<()> {
        let (k, nc) = (self.model.nq(), self.model.nc());
        for a in 0..nc {
            for b in 0..nc {
                self.jjt[(a, b)] = (0..k)
                    .map(|j| self.data.phi_q[(a, j)] * self.data.phi_q[(b, j)])
                    .sum();
            }
        }
        let solved = self
            .lu_c
            .factor(&self.jjt)
            .and_then(|()| self.lu_c.solve_in_place(self.tmp_c.as_mut_slice()));
        if let Err(e) = solved {
            return Err(Error::numerical(
                "projection",
                format!("Φ_q Φ_qᵀ is singular ({e})"),
                self.model.named_configuration(self.qbuf.as_slice()),
                None,
            ));
        }
        for j in 0..k {
            self.corr[j] = (0..nc)
                .map(|a| self.data.phi_q[(a, j)] * self.tmp_c[a])
                .sum();
        }
        Ok(())
    }
}

impl OdeSystem for BaumgarteSystem<'_> {
    type Error = Error;
    fn dim(&self) -> usize {
        2 * self.model.nq()
    }
    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<()> {
        let k = self.model.nq();
        let (q, qd) = x.split_at(k);
        dxdt[..k].copy_from_slice(qd);
        let (_, qdd) = dxdt.split_at_mut(k);
        self.acceleration(t, q, qd, qdd)
    }
    fn after_step(&mut self, _t: f64, x: &mut [f64]) -> Result<bool> {
        let mut changed = false;
        if let Some(c) = self.controller.as_mut() {
            changed = c.after_step(self.model, &x[..self.model.nq()])?;
        }
        if !self.project || self.model.nc() == 0 {
            return Ok(changed);
        }
        let k = self.model.nq();
        let model = self.model;
        // Positions: Gauss–Newton steps q ← q − Φ_qᵀ(Φ_qΦ_qᵀ)⁻¹Φ.
        self.qbuf.copy_from_slice(&x[..k]);
        for _ in 0..5 {
            self.data.update_jacobians(model, self.qbuf.as_slice());
            if self.data.phi.norm() < 1e-14 {
                break;
            }
            self.tmp_c.copy_from(&self.data.phi);
            self.min_norm_correction()?;
            for j in 0..k {
                self.qbuf[j] -= self.corr[j];
            }
        }
        x[..k].copy_from_slice(self.qbuf.as_slice());
        // Velocities: q̇ ← q̇ − Φ_qᵀ(Φ_qΦ_qᵀ)⁻¹Φ_q q̇ (Jacobian at the new q).
        self.data.update_jacobians(model, self.qbuf.as_slice());
        for a in 0..self.model.nc() {
            self.tmp_c[a] = (0..k).map(|j| self.data.phi_q[(a, j)] * x[k + j]).sum();
        }
        self.min_norm_correction()?;
        for j in 0..k {
            x[k + j] -= self.corr[j];
        }
        Ok(true)
    }
}

impl SecondOrderSystem for BaumgarteSystem<'_> {
    fn n_pos(&self) -> usize {
        self.model.nq()
    }
}

impl Formulation for BaumgarteSystem<'_> {
    fn kind(&self) -> FormulationKind {
        FormulationKind::Baumgarte
    }
    fn configuration(&mut self, x: &[f64], q: &mut [f64], qdot: &mut [f64]) -> Result<()> {
        let k = self.model.nq();
        q.copy_from_slice(&x[..k]);
        qdot.copy_from_slice(&x[k..]);
        Ok(())
    }
    fn model(&self) -> &Model {
        self.model
    }
}
