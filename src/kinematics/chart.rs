//! Charts of the multi-valued inverse kinematics q = g(z, v) (§4.1.5).
//!
//! A [`Chart`] is built at a base configuration q̄ on the manifold (Eq. 4.11):
//! U = Λ_q(q̄)ᵀ, V an orthonormal basis of ker Λ_q(q̄) from an SVD, v̄ = Vᵀq̄, ū = 0, so
//! q = q̄ + V(v − v̄) − U u (Eq. 4.12) and v = v̄ + Vᵀ(q − q̄) exactly (Eq. 4.17 as
//! corrected in docs/equations.md). A [`ChartEvaluator`] holds the warm-started state and the
//! preallocated scratch of the per-step evaluations: u = h(z, v) by Newton (Eq. 4.39),
//! B(q, z) = (Λ_q U)⁻¹ by the Newton–Schulz update (Eq. 4.38), H(w) (Eq. 4.28) and
//! E(w, ẇ) (docs/equations.md). [`ChartTracker`] replaces charts along a trajectory (Fig. 4.3).
//! The matrix products of the per-step evaluations have every dimension a
//! compile-time constant for k ≤ 10 (`chart_kernels.rs`).

use super::chart_kernels::{ChartKernels, QdotOperands, StartOperands};
use crate::error::{Error, Result};
use crate::math::linalg::{mat_mul_into, null_space, LuWorkspace};
use crate::model::data::Data;
use crate::model::Model;
use nalgebra::{DMatrix, DVector};

/// A chart of operational coordinates w = (z, v) at a base configuration.
#[derive(Debug, Clone)]
pub struct Chart {
    /// Base configuration q̄ (Φ(q̄) = 0).
    pub q_bar: DVector<f64>,
    /// z̄ = s(q̄).
    pub z_bar: DVector<f64>,
    /// v̄ = Vᵀ q̄.
    pub v_bar: DVector<f64>,
    /// U = Λ_q(q̄)ᵀ (k × (k − n + m)), Eq. (4.11).
    pub u_mat: DMatrix<f64>,
    /// V: orthonormal basis of ker Λ_q(q̄) (k × (n − m)), Eq. (4.11).
    pub v_mat: DMatrix<f64>,
    /// B(q̄, z̄) = (UᵀU)⁻¹.
    pub b_bar: DMatrix<f64>,
    /// Singular values of Λ_q(q̄), descending (the last n − m are ~0).
    pub singular_values: Vec<f64>,
    /// Condition number of Λ_q(q̄) U at the base (for the transition criterion).
    pub base_condition: f64,
    /// ‖U‖_F = ‖Λ_q(q̄)‖_F: the scale of Λ_q q̇ in the a-posteriori check of q̇
    /// ([`ChartEvaluator::compute_qdot`]).
    pub u_norm: f64,
}

impl Chart {
    /// Build a chart at `q_bar`, which must satisfy Φ(q̄) = 0 (to about 1e-9) and where
    /// Λ_q must have full rank k − (n − m) (the inverse-kinematics condition of
    /// Eq. 4.10). Ω_q is not checked: a chart is valid at an input singularity.
    pub fn new(model: &Model, q_bar: &[f64]) -> Result<Chart> {
        let (k, nc, m, nv) = (model.nq(), model.nc(), model.nz(), model.nv());
        let p = nc + m;
        let mut d = Data::new(model);
        d.update_jacobians(model, q_bar);
        if d.phi.norm() > 1e-9 {
            return Err(Error::numerical(
                "chart",
                format!(
                    "the base configuration is not assembled: |Φ| = {:.3e}",
                    d.phi.norm()
                ),
                model.named_configuration(q_bar),
                Some(
                    "assemble the configuration first (compound::kinematics::assembly::assemble)"
                        .into(),
                ),
            ));
        }
        let mut lam_q = DMatrix::zeros(p, k);
        d.lambda_q_into(&mut lam_q);
        let ns = null_space(&lam_q, nv).map_err(|e| {
            Error::numerical(
                "chart",
                e.to_string(),
                model.named_configuration(q_bar),
                None,
            )
        })?;
        let sv = ns.singular_values.clone();
        let smallest_retained = ns.smallest_retained();
        let largest = sv.first().copied().unwrap_or(1.0);
        if smallest_retained.is_nan() || smallest_retained <= 1e-8 * largest.max(1.0) {
            return Err(Error::numerical(
                "chart",
                format!(
                    "Λ_q = [Φ_q; s_q] has rank below k − (n − m) = {p} at the base (smallest retained singular value {smallest_retained:.3e}): the configuration is a task or constraint singularity, outside the regular set C (Eq. 4.10)"
                ),
                model.named_configuration(q_bar),
                Some("build the chart at a regular configuration; move the task away from the workspace boundary".into()),
            ));
        }
        let u_mat = lam_q.transpose();
        let v_mat = ns.basis;
        let utu = u_mat.transpose() * &u_mat;
        let b_bar = utu.clone().try_inverse().ok_or_else(|| {
            Error::numerical(
                "chart",
                "UᵀU is singular",
                model.named_configuration(q_bar),
                None,
            )
        })?;
        let q_bar_v = DVector::from_column_slice(q_bar);
        let v_bar = v_mat.transpose() * &q_bar_v;
        let kernels = ChartKernels::new(k, p, nc);
        let base_condition = kernels.condition(utu.as_slice(), b_bar.as_slice());
        let u_norm = u_mat.norm();
        Ok(Chart {
            q_bar: q_bar_v,
            z_bar: d.s.clone(),
            v_bar,
            u_mat,
            v_mat,
            b_bar,
            singular_values: sv,
            base_condition,
            u_norm,
        })
    }

    /// v = v̄ + Vᵀ(q − q̄) (Eq. 4.17, corrected).
    pub fn v_of_q(&self, q: &[f64]) -> DVector<f64> {
        let dq = DVector::from_column_slice(q) - &self.q_bar;
        &self.v_bar + self.v_mat.transpose() * dq
    }

    /// The left inverse H⁻ᴸ = [s_q; Vᵀ] (n × k) at the configuration of `data` (docs/equations.md).
    pub fn h_left_inverse(&self, data: &Data) -> DMatrix<f64> {
        let (m, k) = data.s_q.shape();
        let nv = self.v_mat.ncols();
        let mut out = DMatrix::zeros(m + nv, k);
        out.rows_mut(0, m).copy_from(&data.s_q);
        out.rows_mut(m, nv).copy_from(&self.v_mat.transpose());
        out
    }
}

/// The most refinements of q̇ in [`ChartEvaluator::compute_qdot`] before B is
/// brought to `btol` instead (with ‖I − Λ_q U B‖ ≤ 10⁻³, three reach 10⁻¹²).
pub const QDOT_REFINEMENTS: usize = 3;

/// Tolerances and limits of chart evaluations.
#[derive(Debug, Clone, Copy)]
pub struct ChartOptions {
    /// utol of Eq. (4.39): converged when |Λ(q, z)| ≤ utol.
    pub utol: f64,
    /// Btol of Eq. (4.38): converged when ‖Λ_q U B − I‖_F ≤ Btol.
    pub btol: f64,
    /// Maximum u-iterations per evaluation.
    pub max_u_iter: usize,
    /// Maximum Newton–Schulz iterations per evaluation.
    pub max_b_iter: usize,
    /// Use the tangent predictor u ← u + B(Λ_q V Δv − [0; Δz]) (from Eq. 4.27, with
    /// V Δv the change of the base point) before iterating.
    pub predictor: bool,
    /// Bring B to `btol` at every solution by Newton–Schulz (Eq. 4.38; default
    /// true). Off, a solve leaves B as the chord iteration used it, and B is
    /// brought to `btol` only where it is read: [`ChartEvaluator::compute_h`],
    /// [`ChartEvaluator::refresh_b`] and the transition policy
    /// ([`ChartTracker::check_policy`]); [`ChartEvaluator::compute_qdot`] then
    /// checks q̇ a posteriori instead and refines it with B. The operational-space
    /// ODE switches it off: it reads B only through q̇.
    pub b_at_solution: bool,
    /// Fill the body Jacobians J_v, J_ω of [`ChartEvaluator::data`] at the solution
    /// (default true). Only proximity forces read them; the operational-space
    /// ODE switches them off when its forces do not.
    pub body_jacobians: bool,
}

impl Default for ChartOptions {
    fn default() -> Self {
        ChartOptions {
            utol: 1e-12,
            btol: 1e-12,
            max_u_iter: 30,
            max_b_iter: 8,
            predictor: true,
            b_at_solution: true,
            body_jacobians: true,
        }
    }
}

/// Warm-started evaluation state and scratch for one chart (no allocation per call).
#[derive(Debug, Clone)]
pub struct ChartEvaluator {
    /// Options.
    pub opts: ChartOptions,
    /// Kinematic data at q (Jacobians up to date after [`ChartEvaluator::solve`]).
    pub data: Data,
    /// u = h(z, v).
    pub u: DVector<f64>,
    /// B(q, z).
    pub b: DMatrix<f64>,
    /// q(w) (Eq. 4.15).
    pub q: DVector<f64>,
    /// z of the last evaluation.
    pub z: DVector<f64>,
    /// v of the last evaluation.
    pub v: DVector<f64>,
    /// H(w) (k × n), Eq. (4.28), after [`ChartEvaluator::compute_h`].
    pub h: DMatrix<f64>,
    /// E(w, ẇ) after [`ChartEvaluator::compute_e`].
    pub e: DVector<f64>,
    /// q̇ = H ẇ after [`ChartEvaluator::compute_e`].
    pub qdot: DVector<f64>,
    /// u-iterations (updates of u) of the last solve.
    pub last_u_iterations: usize,
    /// Newton–Schulz iterations of the last solve.
    pub last_b_iterations: usize,
    /// The base point q̄ + V (v − v̄) of the last solution (the predictor's
    /// Δbase = V Δv is measured from it).
    base: DVector<f64>,
    lam: DVector<f64>,
    /// Λ_q = [Φ_q; s_q] at the last solution (the predictor's, q̇'s and its check's).
    lam_q: DMatrix<f64>,
    /// Λ_q V, formed for H only ([`ChartEvaluator::compute_h`]).
    lam_q_v: DMatrix<f64>,
    p: DMatrix<f64>,
    /// Scratch: P B − I of the Newton–Schulz step.
    pb_minus_i: DMatrix<f64>,
    /// Scratch: B (P B − I).
    b_correction: DMatrix<f64>,
    ub: DMatrix<f64>,
    ubv: DMatrix<f64>,
    u_saved: DVector<f64>,
    /// B before the solve changed it (valid when `b_saved_now`).
    b_saved: DMatrix<f64>,
    /// B has been saved in this solve (it is copied only when the solve changes it).
    b_saved_now: bool,
    /// ‖P B − I‖_F ≤ btol was established at the current q (or B is P⁻¹ from the
    /// direct inverse), with P = Λ_q U current: set by the Newton–Schulz pass at
    /// the solution ([`ChartOptions::b_at_solution`]) or [`ChartEvaluator::refresh_b`].
    b_current: bool,
    /// Refinements of q̇ by [`ChartEvaluator::compute_qdot`] so far (for tests).
    qdot_refinements: usize,
    du: DVector<f64>,
    tmp_p: DVector<f64>,
    /// Scratch: v − v̄ for the base point where a failed solve restores the last
    /// good one (a solve's own start is the fused kernel, `ChartKernels::start`).
    dv: DVector<f64>,
    lu: LuWorkspace,
    /// The products of the evaluations, fixed-size for the chart's (k, p).
    kernels: ChartKernels,
    valid: bool,
    /// H and E hold numbers (else NaN after [`ChartEvaluator::compute_qdot`]).
    h_current: bool,
}

impl ChartEvaluator {
    /// A fresh evaluator at the chart's base point.
    pub fn new(model: &Model, chart: &Chart) -> Self {
        let (k, nc, m, nv) = (model.nq(), model.nc(), model.nz(), model.nv());
        let p = nc + m;
        let mut e = ChartEvaluator {
            opts: ChartOptions::default(),
            data: Data::new(model),
            u: DVector::zeros(p),
            b: chart.b_bar.clone(),
            q: chart.q_bar.clone(),
            z: chart.z_bar.clone(),
            v: chart.v_bar.clone(),
            h: DMatrix::zeros(k, m + nv),
            e: DVector::zeros(k),
            qdot: DVector::zeros(k),
            last_u_iterations: 0,
            last_b_iterations: 0,
            base: DVector::zeros(k),
            lam: DVector::zeros(p),
            lam_q: DMatrix::zeros(p, k),
            lam_q_v: DMatrix::zeros(p, nv),
            p: DMatrix::zeros(p, p),
            pb_minus_i: DMatrix::zeros(p, p),
            b_correction: DMatrix::zeros(p, p),
            ub: DMatrix::zeros(k, p),
            ubv: DMatrix::zeros(k, nv),
            u_saved: DVector::zeros(p),
            b_saved: DMatrix::zeros(p, p),
            b_saved_now: false,
            b_current: false,
            qdot_refinements: 0,
            du: DVector::zeros(p),
            tmp_p: DVector::zeros(p),
            dv: DVector::zeros(nv),
            lu: LuWorkspace::new(p),
            kernels: ChartKernels::new(k, p, nc),
            valid: false,
            h_current: true,
        };
        e.reset(model, chart);
        e
    }

    /// Restart at the chart's base point (after a transition). The evaluations
    /// that follow must be on this chart.
    pub fn reset(&mut self, model: &Model, chart: &Chart) {
        self.u.fill(0.0);
        self.b.copy_from(&chart.b_bar);
        self.q.copy_from(&chart.q_bar);
        self.z.copy_from(&chart.z_bar);
        self.v.copy_from(&chart.v_bar);
        // the base point of v = v̄ (the predictor's last base)
        self.base.copy_from(&chart.q_bar);
        self.data.update_jacobians(model, chart.q_bar.as_slice());
        self.update_p(chart);
        self.b_current = false;
        self.valid = true;
    }

    /// ‖P‖_F ‖B‖_F / p, a cheap estimate of the condition of P = Λ_q U given
    /// B ≈ P⁻¹ (≥ 1), at the last successful solve (or the chart's base point after
    /// [`ChartEvaluator::reset`]): the conditioning criterion of [`TransitionPolicy`].
    /// With [`ChartOptions::b_at_solution`] off, P and B are those of the last
    /// [`ChartEvaluator::refresh_b`] (which [`ChartTracker::check_policy`] runs).
    pub fn condition(&self) -> f64 {
        self.kernels.condition(self.p.as_slice(), self.b.as_slice())
    }

    fn lambda_residual(&mut self, model: &Model, z: &[f64]) -> f64 {
        self.data.update_values(model, self.q.as_slice());
        let (phi, s) = (self.data.phi.as_slice(), self.data.s.as_slice());
        self.kernels.lambda(phi, s, z, self.lam.as_mut_slice())
    }

    fn set_q_from_u(&mut self, chart: &Chart) {
        // q = base − U u, base = q̄ + V(v − v̄)
        let (q, base, u) = (
            self.q.as_mut_slice(),
            self.base.as_slice(),
            self.u.as_slice(),
        );
        q.copy_from_slice(base);
        self.kernels.u_x(chart.u_mat.as_slice(), u, -1.0, q);
    }

    /// Λ_q = [Φ_q; s_q] at the Jacobians of `self.data`.
    fn stack_lam_q(&mut self) {
        let (phi_q, s_q) = (&self.data.phi_q, &self.data.s_q);
        let lam_q = self.lam_q.as_mut_slice();
        self.kernels.stack(phi_q.as_slice(), s_q.as_slice(), lam_q);
    }

    /// Λ_q = [Φ_q; s_q] and P = Λ_q U at the Jacobians of `self.data`.
    fn update_p(&mut self, chart: &Chart) {
        self.stack_lam_q();
        let (lam_q, u) = (self.lam_q.as_slice(), chart.u_mat.as_slice());
        self.kernels.lam_u(lam_q, u, self.p.as_mut_slice());
    }

    /// Λ_q V at the stacked Λ_q (of [`Self::update_p`], or of a reset).
    fn update_lam_q_v(&mut self, chart: &Chart) {
        let (lam_q, v) = (self.lam_q.as_slice(), chart.v_mat.as_slice());
        self.kernels.lam_v(lam_q, v, self.lam_q_v.as_mut_slice());
    }

    /// base = q̄ + V (v − v̄), with `self.dv` = v − v̄.
    fn set_base(&mut self, chart: &Chart) {
        let base = self.base.as_mut_slice();
        base.copy_from_slice(chart.q_bar.as_slice());
        let (v, dv) = (chart.v_mat.as_slice(), self.dv.as_slice());
        self.kernels.v_x(v, dv, 1.0, base);
    }

    /// Newton–Schulz (Eq. 4.38) for B at the current Λ_q; falls back to a direct
    /// inverse when the iteration cannot contract. Returns iterations.
    fn update_b(&mut self, model: &Model, chart: &Chart) -> Result<usize> {
        let kernels = self.kernels;
        self.update_p(chart);
        let mut it = 0;
        loop {
            // P B − I
            let (pm, b) = (self.p.as_slice(), self.b.as_slice());
            let r = kernels.residual(pm, b, self.pb_minus_i.as_mut_slice());
            if r <= self.opts.btol {
                break;
            }
            self.save_b();
            if r >= 0.5 || it >= self.opts.max_b_iter {
                // Not contracting fast enough: invert directly.
                let inverted = self
                    .lu
                    .factor(&self.p)
                    .and_then(|()| self.lu.inverse_into(&mut self.b));
                if let Err(e) = inverted {
                    return Err(self.singular(
                        model,
                        &format!(
                            "Λ_q U is singular ({e}): the configuration has left the chart's domain"
                        ),
                    ));
                }
                it += 1;
                break;
            }
            // B ← 2B − B (P B) = B − B (P B − I)
            let (b, r) = (self.b.as_slice(), self.pb_minus_i.as_slice());
            kernels.square(b, r, self.b_correction.as_mut_slice());
            let correction = self.b_correction.as_slice();
            for (bij, &cij) in self.b.as_mut_slice().iter_mut().zip(correction) {
                *bij -= cij;
            }
            it += 1;
        }
        Ok(it)
    }

    /// Keep B for a failed solve to restore, once per solve, before it changes.
    fn save_b(&mut self) {
        if !self.b_saved_now {
            self.b_saved.copy_from_slice(self.b.as_slice());
            self.b_saved_now = true;
        }
    }

    fn singular(&self, model: &Model, msg: &str) -> Error {
        Error::numerical("inverse kinematics", msg.to_string(), model.named_configuration(self.q.as_slice()), Some("a chart transition is needed (ChartTracker does this), or the task approaches a singular configuration".into()))
    }

    /// Evaluate q = g(z, v) on `chart`: u = h(z, v) by Newton (Eq. 4.39) warm-started
    /// from the previous call, then B(q, z) by Newton–Schulz (Eq. 4.38) at the
    /// solution. On return `self.q` is q(w) and `self.data` holds its Jacobians.
    pub fn solve(&mut self, model: &Model, chart: &Chart, z: &[f64], v: &[f64]) -> Result<usize> {
        // On failure, restore the warm start so that the next call starts from the
        // last good solution.
        self.u_saved.copy_from_slice(self.u.as_slice());
        self.b_saved_now = false;
        let r = self.solve_inner(model, chart, z, v);
        if r.is_err() {
            self.u.copy_from_slice(self.u_saved.as_slice());
            if self.b_saved_now {
                self.b.copy_from_slice(self.b_saved.as_slice());
            }
            self.set_q_from_u_at(chart);
            // the Jacobians and P of the last good solution again (P is not saved)
            self.update_jacobians(model);
            self.update_p(chart);
            self.valid = true;
        }
        r
    }

    fn set_q_from_u_at(&mut self, chart: &Chart) {
        // q at the restored (z, v): base from the last good v.
        for ((d, &vj), &vbj) in self.dv.iter_mut().zip(&self.v).zip(&chart.v_bar) {
            *d = vj - vbj;
        }
        self.set_base(chart);
        self.set_q_from_u(chart);
    }

    fn solve_inner(&mut self, model: &Model, chart: &Chart, z: &[f64], v: &[f64]) -> Result<usize> {
        // base = q̄ + V (v − v̄); the predictor u += B (Λ_q Δbase − [0; Δz]) (from
        // Eq. 4.27, Δbase = V Δv); q = base − U u
        let predict = self.opts.predictor && self.valid;
        let ops = StartOperands {
            q_bar: chart.q_bar.as_slice(),
            v_bar: chart.v_bar.as_slice(),
            v_mat: chart.v_mat.as_slice(),
            u_mat: chart.u_mat.as_slice(),
            lam_q: self.lam_q.as_slice(),
            b: self.b.as_slice(),
            z,
            v,
            z_last: self.z.as_slice(),
        };
        let out = [
            self.tmp_p.as_mut_slice(),
            self.base.as_mut_slice(),
            self.u.as_mut_slice(),
            self.q.as_mut_slice(),
        ];
        self.kernels.start(&ops, predict, out);
        let mut iters = 0;
        let mut refreshed = false;
        let mut prev = f64::INFINITY;
        loop {
            if iters > 0 {
                self.set_q_from_u(chart);
            }
            let res = self.lambda_residual(model, z);
            if !res.is_finite() {
                self.valid = false;
                return Err(self.singular(model, "the residual of Λ(q, z) is not finite"));
            }
            if res <= self.opts.utol {
                break;
            }
            if iters >= self.opts.max_u_iter {
                self.valid = false;
                return Err(Error::numerical(
                    "inverse kinematics",
                    format!("u = h(z, v) did not converge in {iters} iterations: |Λ| = {res:.3e} (utol {:.1e})", self.opts.utol),
                    model.named_configuration(self.q.as_slice()),
                    Some("the step in w is too large for this chart, or the task is near a singularity: take smaller steps or let ChartTracker switch charts".into()),
                ));
            }
            if res > 0.5 * prev && !refreshed {
                // Chord iteration contracting poorly: refresh B at the current q.
                self.update_jacobians(model);
                self.update_b(model, chart)?;
                refreshed = true;
            } else if res > prev {
                self.valid = false;
                return Err(self.singular(model, "Newton on u = h(z, v) diverges"));
            }
            prev = res;
            // u ← u + B Λ (Eq. 4.39)
            let du = self.du.as_mut_slice();
            du.fill(0.0);
            self.kernels
                .b_x(self.b.as_slice(), self.lam.as_slice(), 1.0, du);
            for (u, &d) in self.u.as_mut_slice().iter_mut().zip(du.iter()) {
                *u += d;
            }
            iters += 1;
        }
        // Jacobians at the solution; B by Newton–Schulz (Eq. 4.38), or left for
        // the a-posteriori check of q̇ (ChartOptions::b_at_solution)
        // (b_current changes only on success: a failed solve restores the B it
        // describes)
        self.update_jacobians(model);
        if self.opts.b_at_solution {
            self.last_b_iterations = self.update_b(model, chart)?;
            self.b_current = true;
        } else {
            self.stack_lam_q();
            self.last_b_iterations = 0;
            self.b_current = false;
        }
        self.z.copy_from_slice(z);
        self.v.copy_from_slice(v);
        self.last_u_iterations = iters;
        self.valid = true;
        Ok(iters)
    }

    /// Φ_q, s_q (and the body Jacobians if [`ChartOptions::body_jacobians`]) at q.
    fn update_jacobians(&mut self, model: &Model) {
        if self.opts.body_jacobians {
            self.data.update_jacobians(model, self.q.as_slice());
        } else {
            self.data
                .update_kinematic_jacobians(model, self.q.as_slice());
        }
    }

    /// Bring B to `btol` at the last solution by Newton–Schulz (Eq. 4.38), unless
    /// it is there already (always, with [`ChartOptions::b_at_solution`] on);
    /// returns the Newton–Schulz iterations, which are also added to
    /// `last_b_iterations`. If Λ_q U is singular the error names the
    /// configuration and B is left as it was.
    pub fn refresh_b(&mut self, model: &Model, chart: &Chart) -> Result<usize> {
        if self.b_current {
            return Ok(0);
        }
        self.b_saved_now = false;
        match self.update_b(model, chart) {
            Ok(it) => {
                self.b_current = true;
                self.last_b_iterations += it;
                Ok(it)
            }
            Err(e) => {
                if self.b_saved_now {
                    self.b.copy_from_slice(self.b_saved.as_slice());
                }
                Err(e)
            }
        }
    }

    /// H(w) = [U B [0; I_m], (I − U B Λ_q) V] (k × n), Eq. (4.28), at the last
    /// solve, with B brought to `btol` first ([`ChartEvaluator::refresh_b`], whose
    /// error it returns).
    pub fn compute_h(&mut self, model: &Model, chart: &Chart) -> Result<()> {
        self.refresh_b(model, chart)?;
        let (nc, m, nv) = (model.nc(), model.nz(), model.nv());
        self.h_current = true;
        mat_mul_into(&chart.u_mat, &self.b, &mut self.ub);
        self.h.columns_mut(0, m).copy_from(&self.ub.columns(nc, m));
        // D = V − U B (Λ_q V)
        self.update_lam_q_v(chart);
        mat_mul_into(&self.ub, &self.lam_q_v, &mut self.ubv);
        for j in 0..nv {
            for i in 0..self.h.nrows() {
                self.h[(i, m + j)] = chart.v_mat[(i, j)] - self.ubv[(i, j)];
            }
        }
        Ok(())
    }

    /// q̇ = H ẇ (Eq. 4.28) at the last solve without forming H, and the
    /// second-order pass of [`ChartEvaluator::data`] along it: with ẇ = (ż, v̇),
    /// H ẇ = U B [0; ż] + (I − U B Λ_q) V v̇ = V v̇ − U B (Λ_q (V v̇) − [0; ż]), four
    /// matrix–vector products (with V, Λ_q of the solve, B and U) instead of the
    /// matrix products U B (k p²) and U B Λ_q V (k p (n − m)). This is what the
    /// operational-space ODE needs (its q̈ comes from the constrained system, not
    /// from E); [`ChartEvaluator::compute_h`] and [`ChartEvaluator::compute_e`] give
    /// H and E, which are NaN after this call until computed again (never those of
    /// an earlier state).
    ///
    /// Where the solve left B unchecked ([`ChartOptions::b_at_solution`] off), q̇ is
    /// checked instead: q̇ solves Λ_q q̇ = [0; ż] with Vᵀ q̇ = v̇, and it is accepted
    /// when the residual ρ = Λ_q q̇ − [0; ż] has ‖ρ‖ ≤ btol (‖t‖ + ‖U‖_F ‖q̇‖),
    /// t = Λ_q (V v̇) − [0; ż] (a normwise relative residual of 1e-12 by default:
    /// what ‖Λ_q U B − I‖_F ≤ btol gives, to rounding). Otherwise it is refined,
    /// q̇ ← q̇ − U B ρ (iterative refinement; each pass multiplies ρ by
    /// I − Λ_q U B), at most [`QDOT_REFINEMENTS`] times, and if ρ is still too large,
    /// B is brought to `btol` ([`ChartEvaluator::refresh_b`], whose error this
    /// returns) and q̇ computed again.
    pub fn compute_qdot(&mut self, model: &Model, chart: &Chart, wdot: &[f64]) -> Result<()> {
        let m = model.nz();
        let (zd, vd) = wdot.split_at(m);
        let t_norm = self.qdot_with_b(chart, zd, vd);
        if !self.b_current && !self.qdot_checked(chart, zd, t_norm) {
            self.refresh_b(model, chart)?;
            self.qdot_with_b(chart, zd, vd);
        }
        if self.h_current {
            self.h.fill(f64::NAN);
            self.e.fill(f64::NAN);
            self.h_current = false;
        }
        self.data
            .update_second_order(model, self.q.as_slice(), self.qdot.as_slice());
        Ok(())
    }

    /// ẅ = [s_q q̈ + s''[q̇, q̇]; Vᵀ q̈] into `out` (n) for the accelerations `qdd` at
    /// the last solve and [`ChartEvaluator::compute_qdot`] (z = s(q), and v = v̄ +
    /// Vᵀ (q − q̄) on `chart`): the chart accelerations of the operational-space
    /// ODE (4.35) from the q̈ of the constrained system, in one fused product.
    pub(crate) fn w_ddot(&self, chart: &Chart, qdd: &[f64], out: &mut [f64]) {
        let d = &self.data;
        let (s_q, s_dd) = (d.s_q.as_slice(), d.s_dd.as_slice());
        self.kernels
            .w_ddot(s_q, chart.v_mat.as_slice(), qdd, s_dd, out);
    }

    /// q̇ = V v̇ − U B t with t = Λ_q (V v̇) − [0; ż] (in `tmp_p`, δ = B t in `du`);
    /// returns ‖t‖.
    fn qdot_with_b(&mut self, chart: &Chart, zd: &[f64], vd: &[f64]) -> f64 {
        let ops = QdotOperands {
            lam_q: self.lam_q.as_slice(),
            b: self.b.as_slice(),
            u: chart.u_mat.as_slice(),
            v: chart.v_mat.as_slice(),
            zd,
            vd,
        };
        let scratch = (self.tmp_p.as_mut_slice(), self.du.as_mut_slice());
        self.kernels.qdot(&ops, scratch, self.qdot.as_mut_slice())
    }

    /// The a-posteriori check of q̇ and its refinement ([`Self::compute_qdot`]):
    /// true when q̇ passes, at once or after at most [`QDOT_REFINEMENTS`] passes.
    fn qdot_checked(&mut self, chart: &Chart, zd: &[f64], t_norm: f64) -> bool {
        let kernels = self.kernels;
        for pass in 0..=QDOT_REFINEMENTS {
            // ρ = Λ_q q̇ − [0; ż]
            let (lam_q, qdot) = (self.lam_q.as_slice(), self.qdot.as_slice());
            let rho = self.tmp_p.as_mut_slice();
            let (rho_norm, qdot_norm) = kernels.qdot_residual(lam_q, qdot, zd, rho);
            if rho_norm <= self.opts.btol * (t_norm + chart.u_norm * qdot_norm) {
                return true;
            }
            if pass == QDOT_REFINEMENTS {
                break;
            }
            // q̇ ← q̇ − U (B ρ)
            let (b, u, rho) = (
                self.b.as_slice(),
                chart.u_mat.as_slice(),
                self.tmp_p.as_slice(),
            );
            kernels.qdot_refine(b, u, rho, self.du.as_mut_slice(), self.qdot.as_mut_slice());
            self.qdot_refinements += 1;
        }
        false
    }

    /// q̇ = H ẇ and E(w, ẇ) = −U B [Φ''(q)[q̇, q̇]; s''(q)[q̇, q̇]] (docs/equations.md), at the last
    /// solve; requires [`ChartEvaluator::compute_h`] first.
    pub fn compute_e(&mut self, model: &Model, wdot: &[f64]) {
        let nc = model.nc();
        self.qdot.fill(0.0);
        let k = self.qdot.len();
        if k > 0 {
            // column by column (contiguous), each entry's sum in the order of j
            for (col, &wj) in self.h.as_slice().chunks_exact(k).zip(wdot) {
                for (qi, &hij) in self.qdot.iter_mut().zip(col) {
                    *qi += hij * wj;
                }
            }
        }
        self.data
            .update_second_order(model, self.q.as_slice(), self.qdot.as_slice());
        for i in 0..nc {
            self.tmp_p[i] = self.data.phi_dd[i];
        }
        for i in 0..model.nz() {
            self.tmp_p[nc + i] = self.data.s_dd[i];
        }
        self.e.gemv(-1.0, &self.ub, &self.tmp_p, 0.0);
    }
}

/// When a [`ChartTracker`] replaces its chart (Fig. 4.3). A criterion is checked
/// after every successful evaluation; any one tripping triggers a transition to a
/// chart centred at the current configuration.
#[derive(Debug, Clone, Copy)]
pub struct TransitionPolicy {
    /// Conditioning: cond(Λ_q U) / cond at the base exceeds this ratio.
    pub max_condition_ratio: f64,
    /// Newton: an evaluation needed more than this many u-iterations.
    pub max_iterations: usize,
    /// Distance: |q − q̄| exceeds this (Euclidean, in the model's units).
    pub max_distance: f64,
}

impl Default for TransitionPolicy {
    fn default() -> Self {
        TransitionPolicy {
            max_condition_ratio: 4.0,
            max_iterations: 6,
            max_distance: 0.4,
        }
    }
}

/// Why a transition happened.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TransitionReason {
    /// Conditioning criterion.
    Conditioning,
    /// Iteration criterion.
    Iterations,
    /// Distance criterion.
    Distance,
    /// The evaluation failed on the old chart and succeeded on a new one.
    Failure,
}

/// A chart with its evaluator, replaced along a trajectory when the policy trips.
#[derive(Debug, Clone)]
pub struct ChartTracker {
    /// Current chart.
    pub chart: Chart,
    /// Its evaluator.
    pub eval: ChartEvaluator,
    /// Transition policy.
    pub policy: TransitionPolicy,
    /// Number of transitions so far.
    pub transitions: usize,
    /// Reasons of the transitions, in order.
    pub reasons: Vec<TransitionReason>,
}

impl ChartTracker {
    /// Start with a chart at `q0` (assembled).
    pub fn new(model: &Model, q0: &[f64]) -> Result<Self> {
        let chart = Chart::new(model, q0)?;
        let eval = ChartEvaluator::new(model, &chart);
        Ok(ChartTracker {
            chart,
            eval,
            policy: TransitionPolicy::default(),
            transitions: 0,
            reasons: Vec::new(),
        })
    }

    /// Replace the chart by one centred at configuration `q` (assembled). z is kept
    /// (the new z̄ is s(q)); v is re-expressed as v̄ of the new chart.
    pub fn transition_at(
        &mut self,
        model: &Model,
        q: &[f64],
        reason: TransitionReason,
    ) -> Result<()> {
        let opts = self.eval.opts;
        let compiled = self.eval.data.compiled_terms().cloned();
        self.chart = Chart::new(model, q)?;
        self.eval = ChartEvaluator::new(model, &self.chart);
        self.eval.opts = opts;
        if let Some(terms) = compiled {
            // the same model: the terms stay
            self.eval.data.keep_compiled_terms(terms);
        }
        self.transitions += 1;
        self.reasons.push(reason);
        Ok(())
    }

    /// Which criterion, if any, trips at the current state. B is brought to `btol`
    /// first ([`ChartEvaluator::refresh_b`]: a no-op with
    /// [`ChartOptions::b_at_solution`] on), so that the condition estimate is that
    /// of the current configuration; its error is returned.
    pub fn check_policy(&mut self, model: &Model) -> Result<Option<TransitionReason>> {
        self.eval.refresh_b(model, &self.chart)?;
        Ok(
            if self.eval.condition() > self.policy.max_condition_ratio * self.chart.base_condition {
                Some(TransitionReason::Conditioning)
            } else if self.eval.last_u_iterations > self.policy.max_iterations {
                Some(TransitionReason::Iterations)
            } else if self.distance_from_base() > self.policy.max_distance {
                Some(TransitionReason::Distance)
            } else {
                None
            },
        )
    }

    /// |q − q̄| (Euclidean) of the evaluator's q, without a temporary vector (the
    /// policy runs after every accepted step).
    fn distance_from_base(&self) -> f64 {
        let (q, q_bar) = (self.eval.q.as_slice(), self.chart.q_bar.as_slice());
        q.iter()
            .zip(q_bar)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt()
    }

    /// v and v̇ of configuration (q, q̇) on the current chart: v = v̄ + Vᵀ(q − q̄), v̇ = Vᵀq̇.
    pub fn reexpress(&self, q: &[f64], qdot: &[f64]) -> (DVector<f64>, DVector<f64>) {
        let v = self.chart.v_of_q(q);
        let vd = self.chart.v_mat.transpose() * DVector::from_column_slice(qdot);
        (v, vd)
    }

    /// After a successful evaluation, switch charts if the policy trips. Returns the
    /// reason if a transition happened.
    pub fn maybe_transition(&mut self, model: &Model) -> Result<Option<TransitionReason>> {
        if let Some(r) = self.check_policy(model)? {
            let q = self.eval.q.clone();
            self.transition_at(model, q.as_slice(), r)?;
            return Ok(Some(r));
        }
        Ok(None)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shipped loader and a chart at its assembled initial configuration.
    fn loader_chart() -> (Model, Chart) {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/models/material_loader.yaml");
        let model = crate::load_model(path).unwrap();
        let q0 = crate::kinematics::assembly::assemble_initial(&model)
            .unwrap()
            .0;
        let chart = Chart::new(&model, &q0).unwrap();
        (model, chart)
    }

    /// (z, v) at time t of a smooth path from the chart's base point.
    fn path_point(chart: &Chart, t: f64) -> (Vec<f64>, Vec<f64>) {
        let z = (0..chart.z_bar.len())
            .map(|i| chart.z_bar[i] + 0.3 * t * (1.0 + i as f64).sin())
            .collect();
        let v = (0..chart.v_bar.len())
            .map(|i| chart.v_bar[i] - 0.2 * t * (2.0 + i as f64).cos())
            .collect();
        (z, v)
    }

    /// The evaluator with the fixed-size kernels (the loader, k = 7) and with the
    /// run-time-sized ones of larger machines gives the same numbers along a path
    /// that takes chord iterations and Newton–Schulz steps: q, B, q̇ and the
    /// condition estimate compare equal (the two sum in the same order).
    #[test]
    fn fixed_and_general_kernels_give_the_same_evaluations() {
        let (model, chart) = loader_chart();
        let mut fixed = ChartEvaluator::new(&model, &chart);
        let mut general = ChartEvaluator::new(&model, &chart);
        general.kernels = ChartKernels::general(chart.u_mat.ncols(), model.nc());
        assert!(fixed.kernels.is_fixed() && !general.kernels.is_fixed());
        let (m, nv) = (model.nz(), model.nv());
        let (mut u_iters, mut b_iters) = (0, 0);
        for step in 1..=20 {
            let t = 0.02 * step as f64;
            let (z, v) = path_point(&chart, t);
            let wdot: Vec<f64> = (0..m + nv).map(|i| 0.1 * (i as f64 + t).cos()).collect();
            for ev in [&mut fixed, &mut general] {
                ev.solve(&model, &chart, &z, &v).unwrap();
                ev.compute_qdot(&model, &chart, &wdot).unwrap();
            }
            u_iters += fixed.last_u_iterations;
            b_iters += fixed.last_b_iterations;
            assert_eq!(fixed.q, general.q, "q at step {step}");
            assert_eq!(fixed.b, general.b, "B at step {step}");
            assert_eq!(fixed.qdot, general.qdot, "q̇ at step {step}");
            assert_eq!(
                fixed.condition(),
                general.condition(),
                "condition at step {step}"
            );
        }
        assert!(
            u_iters > 0 && b_iters > 0,
            "the path must iterate ({u_iters}, {b_iters})"
        );
    }

    /// With Newton–Schulz left out of the solves ([`ChartOptions::b_at_solution`]
    /// off), q and q̇ equal those of the default evaluator along a path of small
    /// steps (where refinement of q̇ suffices) and large ones (where B is
    /// refreshed), q̇ satisfies Λ_q q̇ = [0; ż] and Vᵀ q̇ = v̇, and H (which brings
    /// B to btol first) equals the default's; fewer Newton–Schulz updates run.
    #[test]
    fn qdot_checked_a_posteriori_equals_the_newton_schulz_path() {
        let (model, chart) = loader_chart();
        let mut ns = ChartEvaluator::new(&model, &chart);
        let mut post = ChartEvaluator::new(&model, &chart);
        post.opts.b_at_solution = false;
        let (m, nv, nc) = (model.nz(), model.nv(), model.nc());
        let (mut b_ns, mut b_post, mut refreshed) = (0, 0, 0);
        let mut t = 0.0;
        for step in 1..=40 {
            // 20 steps of 2 ms, then 20 of 20 ms
            t += if step <= 20 { 0.002 } else { 0.02 };
            let (z, v) = path_point(&chart, t);
            let wdot: Vec<f64> = (0..m + nv).map(|i| 0.5 * (i as f64 + t).cos()).collect();
            for ev in [&mut ns, &mut post] {
                ev.solve(&model, &chart, &z, &v).unwrap();
            }
            assert_eq!(post.last_b_iterations, 0, "no Newton–Schulz in the solve");
            for ev in [&mut ns, &mut post] {
                ev.compute_qdot(&model, &chart, &wdot).unwrap();
            }
            b_ns += ns.last_b_iterations;
            b_post += post.last_b_iterations;
            refreshed += usize::from(post.last_b_iterations > 0);
            let dq = (&post.q - &ns.q).amax();
            assert!(dq <= 1e-12, "q at step {step}: {dq:.2e}");
            let dqd = (&post.qdot - &ns.qdot).amax() / ns.qdot.amax();
            assert!(dqd <= 1e-11, "q̇ at step {step}: {dqd:.2e}");
            // Λ_q q̇ = [0; ż] to btol of its scale, Vᵀ q̇ = v̇
            let d = &post.data;
            let mut rho = DVector::zeros(nc + m);
            rho.rows_mut(0, nc).copy_from(&(&d.phi_q * &post.qdot));
            let zd = DVector::from_column_slice(&wdot[..m]);
            rho.rows_mut(nc, m).copy_from(&(&d.s_q * &post.qdot - zd));
            let scale =
                chart.u_norm * post.qdot.norm() + wdot.iter().map(|x| x * x).sum::<f64>().sqrt();
            assert!(
                rho.norm() <= 1e-12 * scale,
                "Λ_q q̇ − [0; ż] at step {step}: {:.2e}",
                rho.norm()
            );
            let vd = chart.v_mat.transpose() * &post.qdot;
            for (a, b) in vd.iter().zip(&wdot[m..]) {
                assert!((a - b).abs() <= 1e-13, "Vᵀ q̇ at step {step}: {a} vs {b}");
            }
            let dphi = (&post.data.phi_dd - &ns.data.phi_dd).amax();
            assert!(
                dphi <= 1e-10 * (1.0 + ns.data.phi_dd.amax()),
                "Φ'' at step {step}"
            );
        }
        assert!(post.qdot_refinements > 0, "the small steps refine q̇");
        assert!(refreshed > 0, "the large steps refresh B");
        assert!(b_post < b_ns, "Newton–Schulz updates: {b_post} vs {b_ns}");
        ns.compute_h(&model, &chart).unwrap();
        post.compute_h(&model, &chart).unwrap();
        let dh = (&post.h - &ns.h).amax();
        assert!(dh <= 1e-12 * ns.h.amax(), "H: {dh:.2e}");
    }
}
