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

use crate::dynamics::forces::Forces;
use crate::dynamics::{potential_energy, Dynamics};
use crate::error::{Error, Result};
use crate::integrate::{OdeSystem, SecondOrderSystem};
use crate::kinematics::chart::ChartTracker;
use crate::kinematics::forward_kinematics::ForwardKinematics;
use crate::math::linalg::{CholeskyWorkspace, LuWorkspace};
use crate::model::data::Data;
use crate::model::Model;
use nalgebra::{DMatrix, DVector};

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

fn force_err(e: crate::dynamics::forces::ForceError, model: &Model, q: &[f64]) -> Error {
    Error::numerical(
        "force evaluation",
        e.to_string(),
        model.named_configuration(q),
        None,
    )
}

// ---------------------------------------------------------------------------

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
    /// Kinematic data of the last evaluation.
    pub data: Data,
    /// Dynamics terms of the last evaluation.
    pub dynamics: Dynamics,
    /// Generalized applied force P of the last evaluation.
    pub p: DVector<f64>,
    /// Constraint multipliers λ of the last evaluation.
    pub lambda: DVector<f64>,
    /// A controller whose force P^q is added to the applied forces.
    pub controller: Option<Box<dyn crate::control::Controller + 'a>>,
    /// The controller's P^q at the last evaluation.
    pub control: DVector<f64>,
    kkt: DMatrix<f64>,
    rhs: DVector<f64>,
    lu: LuWorkspace,
    jjt: DMatrix<f64>,
    lu_c: LuWorkspace,
    tmp_c: DVector<f64>,
    corr: DVector<f64>,
    qbuf: DVector<f64>,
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
            kkt: DMatrix::zeros(k + nc, k + nc),
            rhs: DVector::zeros(k + nc),
            lu: LuWorkspace::new(k + nc),
            jjt: DMatrix::zeros(nc, nc),
            lu_c: LuWorkspace::new(nc),
            tmp_c: DVector::zeros(nc),
            corr: DVector::zeros(k),
            qbuf: DVector::zeros(k),
        }
    }

    /// Initial state [q0; q̇0].
    pub fn initial_state(&self, q0: &[f64], qdot0: &[f64]) -> Vec<f64> {
        q0.iter().chain(qdot0).copied().collect()
    }

    /// q̈ at (t, q, q̇) into `qdd`.
    pub fn acceleration(&mut self, t: f64, q: &[f64], qd: &[f64], qdd: &mut [f64]) -> Result<()> {
        let (k, nc) = (self.model.nq(), self.model.nc());
        let model = self.model;
        self.data.update_jacobians(model, q);
        self.data.update_second_order(model, q, qd);
        self.dynamics.assemble(model, &self.data, qd);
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
        self.kkt.fill(0.0);
        for i in 0..k {
            for j in 0..k {
                self.kkt[(i, j)] = self.dynamics.m[(i, j)];
            }
            self.rhs[i] = self.dynamics.s[i] + self.dynamics.qa[i] + self.p[i];
        }
        for r in 0..nc {
            for j in 0..k {
                let v = self.data.phi_q[(r, j)];
                self.kkt[(k + r, j)] = v;
                self.kkt[(j, k + r)] = v;
            }
            self.rhs[k + r] = -(self.data.phi_dd[r]
                + self.alpha * self.data.phi[r]
                + self.beta * self.data.phi_d[r]);
        }
        if self.lu.factor(&self.kkt).is_err()
            || self.lu.solve_in_place(self.rhs.as_mut_slice()).is_err()
        {
            return Err(Error::numerical(
                "Baumgarte DAE",
                format!("the augmented matrix [M Φ_qᵀ; Φ_q 0] is singular at t = {t}: M is not positive definite on ker Φ_q or Φ_q has lost rank"),
                model.named_configuration(q),
                Some("check masses and inertias of all bodies, and that the configuration is not a constraint singularity".into()),
            ));
        }
        qdd.copy_from_slice(&self.rhs.as_slice()[..k]);
        for r in 0..nc {
            self.lambda[r] = self.rhs[k + r];
        }
        Ok(())
    }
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
        if self.lu_c.factor(&self.jjt).is_err()
            || self.lu_c.solve_in_place(self.tmp_c.as_mut_slice()).is_err()
        {
            return Err(Error::numerical(
                "projection",
                "Φ_q Φ_qᵀ is singular",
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

/// The reduced equations of motion shared by the input-space (4.23) and
/// operational-space (4.35) ODEs: with T the k × n velocity map (f' or H) and c the
/// velocity-product acceleration (K or E), q̇ = T ẋ, q̈ = T ẍ + c and
/// Tᵀ M T ẍ = Tᵀ (S + Q^A + P − M c). Preallocated scratch; no allocation.
#[derive(Debug, Clone)]
struct ReducedEquations {
    g: DVector<f64>,
    mt: DMatrix<f64>,
    mbar: DMatrix<f64>,
    rhs: DVector<f64>,
    chol: CholeskyWorkspace,
}

impl ReducedEquations {
    fn new(k: usize, n: usize) -> Self {
        ReducedEquations {
            g: DVector::zeros(k),
            mt: DMatrix::zeros(k, n),
            mbar: DMatrix::zeros(n, n),
            rhs: DVector::zeros(n),
            chol: CholeskyWorkspace::new(n),
        }
    }

    /// Solve for ẍ (left in `self.rhs`); false if Tᵀ M T is not positive definite.
    fn solve(
        &mut self,
        dy: &Dynamics,
        p: &DVector<f64>,
        t: &DMatrix<f64>,
        c: &DVector<f64>,
    ) -> bool {
        let (k, n) = t.shape();
        for i in 0..k {
            let mut mc = 0.0;
            for j in 0..k {
                mc += dy.m[(i, j)] * c[j];
            }
            self.g[i] = dy.s[i] + dy.qa[i] + p[i] - mc;
        }
        for i in 0..k {
            for col in 0..n {
                let mut v = 0.0;
                for j in 0..k {
                    v += dy.m[(i, j)] * t[(j, col)];
                }
                self.mt[(i, col)] = v;
            }
        }
        for a in 0..n {
            let mut r = 0.0;
            for i in 0..k {
                r += t[(i, a)] * self.g[i];
            }
            self.rhs[a] = r;
            for b in 0..n {
                let mut v = 0.0;
                for i in 0..k {
                    v += t[(i, a)] * self.mt[(i, b)];
                }
                self.mbar[(a, b)] = v;
            }
        }
        self.chol.factor(&self.mbar).is_ok()
            && self.chol.solve_in_place(self.rhs.as_mut_slice()).is_ok()
    }
}

// ---------------------------------------------------------------------------

/// The input-space ODE (4.23): f'ᵀMf' ÿ + f'ᵀ(MK − S − Q^A − P) = 0, q = f(y).
#[derive(Debug, Clone)]
pub struct InputSpaceSystem<'a> {
    model: &'a Model,
    forces: &'a Forces,
    /// Forward kinematics solver (warm-started).
    pub fk: ForwardKinematics,
    /// Dynamics terms of the last evaluation.
    pub dynamics: Dynamics,
    /// Generalized applied force P of the last evaluation.
    pub p: DVector<f64>,
    fp: DMatrix<f64>,
    qdot: DVector<f64>,
    kterm: DVector<f64>,
    reduced: ReducedEquations,
}

impl<'a> InputSpaceSystem<'a> {
    /// Warm-started at the assembled configuration `q0`.
    pub fn new(model: &'a Model, forces: &'a Forces, q0: &[f64]) -> Self {
        let (k, n) = (model.nq(), model.ny());
        InputSpaceSystem {
            model,
            forces,
            fk: ForwardKinematics::new(model, q0),
            dynamics: Dynamics::new(model),
            p: DVector::zeros(k),
            fp: DMatrix::zeros(k, n),
            qdot: DVector::zeros(k),
            kterm: DVector::zeros(k),
            reduced: ReducedEquations::new(k, n),
        }
    }

    /// Initial state [y0; ẏ0] from (q0, q̇0).
    pub fn initial_state(&self, q0: &[f64], qdot0: &[f64]) -> Vec<f64> {
        let y: Vec<f64> = self.model.inputs.iter().map(|c| q0[c.0]).collect();
        let yd: Vec<f64> = self.model.inputs.iter().map(|c| qdot0[c.0]).collect();
        y.into_iter().chain(yd).collect()
    }

    fn kinematics(&mut self, x: &[f64]) -> Result<()> {
        let n = self.model.ny();
        let (y, yd) = x.split_at(n);
        self.fk.solve(self.model, y)?;
        self.fk.f_prime_into(self.model, &mut self.fp)?;
        self.fk
            .k_term_into(self.model, yd, &mut self.qdot, &mut self.kterm)
    }
}

impl OdeSystem for InputSpaceSystem<'_> {
    type Error = Error;
    fn dim(&self) -> usize {
        2 * self.model.ny()
    }
    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<()> {
        let n = self.model.ny();
        let model = self.model;
        self.kinematics(x)?;
        self.dynamics
            .assemble(model, &self.fk.data, self.qdot.as_slice());
        self.forces
            .generalized(
                model,
                t,
                self.fk.q.as_slice(),
                self.qdot.as_slice(),
                &self.fk.data,
                &self.dynamics,
                &mut self.p,
            )
            .map_err(|e| force_err(e, model, self.fk.q.as_slice()))?;
        if !self
            .reduced
            .solve(&self.dynamics, &self.p, &self.fp, &self.kterm)
        {
            return Err(Error::numerical(
                "input-space ODE",
                format!("f'ᵀ M f' is not positive definite at t = {t}"),
                model.named_configuration(self.fk.q.as_slice()),
                None,
            ));
        }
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

// ---------------------------------------------------------------------------

/// The operational-space ODE (4.35) in w = (z, v):
/// HᵀMH ẅ + Hᵀ(ME − S − Q^A − P) = 0, on charts with transitions.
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
        let (k, n) = (model.nq(), model.ny());
        Ok(OperationalSpaceSystem {
            model,
            forces,
            tracker: ChartTracker::new(model, q0)?,
            dynamics: Dynamics::new(model),
            p: DVector::zeros(k),
            reduced: ReducedEquations::new(k, n),
        })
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
        tr.eval.compute_h(self.model, &tr.chart);
        tr.eval.compute_e(self.model, wd);
        Ok(())
    }
}

impl OdeSystem for OperationalSpaceSystem<'_> {
    type Error = Error;
    fn dim(&self) -> usize {
        2 * self.model.ny()
    }
    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<()> {
        let n = self.model.ny();
        let model = self.model;
        self.kinematics(x)?;
        let ev = &self.tracker.eval;
        self.dynamics.assemble(model, &ev.data, ev.qdot.as_slice());
        self.forces
            .generalized(
                model,
                t,
                ev.q.as_slice(),
                ev.qdot.as_slice(),
                &ev.data,
                &self.dynamics,
                &mut self.p,
            )
            .map_err(|e| force_err(e, model, ev.q.as_slice()))?;
        let ev = &self.tracker.eval;
        if !self.reduced.solve(&self.dynamics, &self.p, &ev.h, &ev.e) {
            return Err(Error::numerical(
                "operational-space ODE",
                format!("HᵀMH is not positive definite at t = {t}"),
                model.named_configuration(ev.q.as_slice()),
                None,
            ));
        }
        dxdt[..n].copy_from_slice(&x[n..]);
        dxdt[n..].copy_from_slice(self.reduced.rhs.as_slice());
        Ok(())
    }

    /// Chart transitions (Fig. 4.3): when the tracker's policy trips at the accepted
    /// state, switch to a chart centred at the current configuration and re-express
    /// v = v̄_new, v̇ = V_newᵀ q̇ (z and ż are unchanged).
    fn after_step(&mut self, _t: f64, x: &mut [f64]) -> Result<bool> {
        let (m, n) = (self.model.nz(), self.model.ny());
        // The policy is checked on the evaluator's last state (the step's final
        // stage, close to the accepted one); only a transition re-solves at x.
        let Some(reason) = self.tracker.check_policy() else {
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
