//! Extended operational space control (paper §5.2.2, Eq. 4.35, and §5.4):
//! P^y = (Hᵀr_qᵀ)⁻¹[HᵀMH P* + Hᵀ(ME − S − Q^A)], with
//! P* = [kp(z_d − z) + kd(ż_d − ż) + z̈_d; (self-motion tracking) + (null-space terms)].

use super::null_space::{null_space_force, NullSpaceForm, NullSpaceTerms};
use super::{mm, reference::Reference, task_command, ControlState, Controller, Gains};
use crate::dynamics::Dynamics;
use crate::error::{Error, Result};
use crate::kinematics::chart::Chart;
use crate::math::linalg::{CholeskyWorkspace, LuWorkspace};
use crate::model::data::Data;
use crate::model::Model;
use nalgebra::{DMatrix, DVector};

/// Self-motion reference v_d(t) for extended control (§5.4), in the coordinates of
/// the controller's first chart, v₀ = V₀ᵀ q.
pub struct SelfMotionReference {
    /// v_d(t) (dimension n − m).
    pub reference: Box<dyn Reference>,
    /// Gains for the self-motion error.
    pub gains: Gains,
}

/// Extended operational space control (§5.2.2, Eq. 4.35).
///
/// The controller keeps a chart (U, V) and evaluates B = (Λ_q(q)U)⁻¹, H and E at the
/// plant's q directly. It switches to a chart centred at the current configuration
/// when cond(Λ_q U) exceeds `max_condition_ratio` times its base value. A
/// self-motion reference is defined on the first chart (v₀ = V₀ᵀ q); on later
/// charts the commanded v̈ is converted: V₀ᵀD v̈ = a₀ − V₀ᵀH_z z̈ − V₀ᵀE.
///
/// The null-space terms enter P*_v in the form of [`NullSpaceTerms::form`]: the
/// paper's Vᵀ(P^j − c M q̇), or (default) M_v⁻¹Dᵀ(P^j − c M q̇) with the
/// self-motion inertia M_v = DᵀMD; in the default form the damping is left out
/// when a self-motion reference is tracked (its kd damps the self-motion).
pub struct ExtendedOsc {
    /// Task reference z_d(t).
    pub reference: Box<dyn Reference>,
    /// Gains.
    pub gains: Gains,
    /// Null-space terms (mapped on the self-motion coordinates).
    pub null_space: NullSpaceTerms,
    /// Optional self-motion tracking.
    pub self_motion: Option<SelfMotionReference>,
    /// Chart switch threshold.
    pub max_condition_ratio: f64,
    chart: Chart,
    v0_mat: DMatrix<f64>,
    st: ControlState,
    ws: EoscWorkspace,
    condition: f64,
    base_condition: f64,
}

/// Preallocated matrices and vectors of one evaluation (named after the paper).
struct EoscWorkspace {
    /// z̈_d(t).
    zdd_d: Vec<f64>,
    /// v_d, v̇_d, v̈_d.
    v_d: Vec<f64>,
    vdot_d: Vec<f64>,
    vdd_d: Vec<f64>,
    /// Λ_q (p × k).
    lam_q: DMatrix<f64>,
    /// Λ_q V (p × nv).
    lam_q_v: DMatrix<f64>,
    /// Λ_q U (p × p).
    lam_q_u: DMatrix<f64>,
    /// B = (Λ_q U)⁻¹ (Eq. 4.26).
    b: DMatrix<f64>,
    /// U B (k × p).
    ub: DMatrix<f64>,
    /// H = [H_z  D] (k × n, Eq. 4.28).
    h: DMatrix<f64>,
    /// M H.
    mh: DMatrix<f64>,
    /// HᵀMH (the operational-space inertia).
    hmh: DMatrix<f64>,
    /// M_v = DᵀMD (the self-motion inertia, nv × nv).
    m_v: DMatrix<f64>,
    /// (r_q H)ᵀ (n × n).
    rq_h_t: DMatrix<f64>,
    /// V₀ᵀD (nv × nv).
    v0t_d: DMatrix<f64>,
    lu_p: LuWorkspace,
    lu_n: LuWorkspace,
    lu_v: LuWorkspace,
    chol_n: CholeskyWorkspace,
    chol_v: CholeskyWorkspace,
    /// E (k).
    e: DVector<f64>,
    /// P* (n).
    p_star: DVector<f64>,
    /// right-hand side, then P^y (n).
    rhs: DVector<f64>,
    /// P_o (k).
    p_o: DVector<f64>,
    /// [Φ̇_q q̇; ṡ_q q̇] (p).
    lam_dd: DVector<f64>,
    /// ME − S − Q^A (k).
    g: DVector<f64>,
    /// e_iᵀ H (HᵀMH)⁻¹ Hᵀ e_i per coordinate (k).
    mobility: Vec<f64>,
    /// n-vector scratch.
    n_buf: DVector<f64>,
    /// nv-vector scratch.
    nv_buf: DVector<f64>,
}

impl EoscWorkspace {
    fn new(k: usize, p: usize, n: usize, m: usize, nv: usize) -> Self {
        EoscWorkspace {
            zdd_d: vec![0.0; m],
            v_d: vec![0.0; nv],
            vdot_d: vec![0.0; nv],
            vdd_d: vec![0.0; nv],
            lam_q: DMatrix::zeros(p, k),
            lam_q_v: DMatrix::zeros(p, nv),
            lam_q_u: DMatrix::zeros(p, p),
            b: DMatrix::zeros(p, p),
            ub: DMatrix::zeros(k, p),
            h: DMatrix::zeros(k, n),
            mh: DMatrix::zeros(k, n),
            hmh: DMatrix::zeros(n, n),
            m_v: DMatrix::zeros(nv, nv),
            rq_h_t: DMatrix::zeros(n, n),
            v0t_d: DMatrix::zeros(nv, nv),
            lu_p: LuWorkspace::new(p),
            lu_n: LuWorkspace::new(n),
            lu_v: LuWorkspace::new(nv),
            chol_n: CholeskyWorkspace::new(n),
            chol_v: CholeskyWorkspace::new(nv),
            e: DVector::zeros(k),
            p_star: DVector::zeros(n),
            rhs: DVector::zeros(n),
            p_o: DVector::zeros(k),
            lam_dd: DVector::zeros(p),
            g: DVector::zeros(k),
            mobility: vec![0.0; k],
            n_buf: DVector::zeros(n),
            nv_buf: DVector::zeros(nv),
        }
    }

    /// B = (Λ_q U)⁻¹ at q (Eq. 4.26), H = [U B_z, V − U B (Λ_q V)] (Eq. 4.28) and
    /// E = −U B [Φ̇_q q̇; ṡ_q q̇] (docs/equations.md). Returns cond(Λ_q U) (Frobenius
    /// estimate).
    fn chart_maps(&mut self, model: &Model, chart: &Chart, q: &[f64], d: &Data) -> Result<f64> {
        let (k, nc, m, nv) = (model.nq(), model.nc(), model.nz(), model.nv());
        let p = nc + m;
        d.lambda_q_into(&mut self.lam_q);
        mm(&self.lam_q, &chart.u_mat, &mut self.lam_q_u);
        let inverted = self
            .lu_p
            .factor(&self.lam_q_u)
            .and_then(|()| self.lu_p.inverse_into(&mut self.b));
        if let Err(e) = inverted {
            return Err(Error::numerical(
                "controller",
                format!(
                    "Λ_q U is singular ({e}): the controller's chart no longer covers the configuration"
                ),
                model.named_configuration(q),
                None,
            ));
        }
        let condition = self.lam_q_u.norm() * self.b.norm() / p.max(1) as f64;
        mm(&chart.u_mat, &self.b, &mut self.ub);
        mm(&self.lam_q, &chart.v_mat, &mut self.lam_q_v);
        for i in 0..k {
            for c in 0..m {
                self.h[(i, c)] = self.ub[(i, nc + c)];
            }
            for c in 0..nv {
                let lv: f64 = (0..p).map(|r| self.ub[(i, r)] * self.lam_q_v[(r, c)]).sum();
                self.h[(i, m + c)] = chart.v_mat[(i, c)] - lv;
            }
        }
        for r in 0..nc {
            self.lam_dd[r] = d.phi_dd[r];
        }
        for r in 0..m {
            self.lam_dd[nc + r] = d.s_dd[r];
        }
        for i in 0..k {
            self.e[i] = -(0..p)
                .map(|r| self.ub[(i, r)] * self.lam_dd[r])
                .sum::<f64>();
        }
        Ok(condition)
    }

    /// M H, HᵀMH and g = ME − S − Q^A (the terms of Eq. 4.35).
    fn operational_inertia(&mut self, model: &Model, dynamics: &Dynamics) {
        let (k, n) = (model.nq(), model.ny());
        for i in 0..k {
            let me: f64 = (0..k).map(|j| dynamics.m[(i, j)] * self.e[j]).sum();
            self.g[i] = me - dynamics.velocity_product[i] - dynamics.qa[i];
            for c in 0..n {
                self.mh[(i, c)] = (0..k).map(|j| dynamics.m[(i, j)] * self.h[(j, c)]).sum();
            }
        }
        for a in 0..n {
            for b in 0..n {
                self.hmh[(a, b)] = (0..k).map(|i| self.h[(i, a)] * self.mh[(i, b)]).sum();
            }
        }
    }

    /// e_iᵀ H (HᵀMH)⁻¹ Hᵀ e_i (= e_iᵀ Θ M⁻¹ e_i) for every limited coordinate i.
    fn mobility_of_limited(
        &mut self,
        model: &Model,
        terms: &NullSpaceTerms,
        q: &[f64],
    ) -> Result<()> {
        let n = model.ny();
        if self.chol_n.factor(&self.hmh).is_err() {
            return Err(Error::numerical(
                "controller",
                "HᵀMH is not positive definite: a self-motion or task direction moves no mass",
                model.named_configuration(q),
                None,
            ));
        }
        for s in &terms.limits {
            for a in 0..n {
                self.n_buf[a] = self.h[(s.coord, a)];
            }
            self.chol_n.solve_factored(self.n_buf.as_mut_slice());
            self.mobility[s.coord] = (0..n).map(|a| self.h[(s.coord, a)] * self.n_buf[a]).sum();
        }
        Ok(())
    }

    /// P*_v from the null-space terms: Vᵀ P_o (paper form) or M_v⁻¹ Dᵀ P_o (default).
    #[allow(clippy::too_many_arguments)]
    fn self_motion_null_space(
        &mut self,
        model: &Model,
        chart: &Chart,
        terms: &NullSpaceTerms,
        tracked: bool,
        q: &[f64],
        qdot: &[f64],
        dynamics: &Dynamics,
    ) -> Result<()> {
        let (k, m, nv) = (model.nq(), model.nz(), model.nv());
        match terms.form {
            NullSpaceForm::Paper => {
                null_space_force(terms, q, qdot, &dynamics.m, true, |_| 1.0, &mut self.p_o);
                for c in 0..nv {
                    self.p_star[m + c] = (0..k).map(|j| chart.v_mat[(j, c)] * self.p_o[j]).sum();
                }
            }
            NullSpaceForm::Consistent => {
                self.mobility_of_limited(model, terms, q)?;
                let mob = &self.mobility;
                null_space_force(
                    terms,
                    q,
                    qdot,
                    &dynamics.m,
                    !tracked,
                    |i| mob[i],
                    &mut self.p_o,
                );
                for a in 0..nv {
                    for b in 0..nv {
                        self.m_v[(a, b)] = self.hmh[(m + a, m + b)];
                    }
                    self.nv_buf[a] = (0..k).map(|j| self.h[(j, m + a)] * self.p_o[j]).sum();
                }
                if nv > 0
                    && (self.chol_v.factor(&self.m_v).is_err()
                        || self
                            .chol_v
                            .solve_in_place(self.nv_buf.as_mut_slice())
                            .is_err())
                {
                    return Err(Error::numerical(
                        "controller",
                        "the self-motion inertia DᵀMD is not positive definite",
                        model.named_configuration(q),
                        None,
                    ));
                }
                for c in 0..nv {
                    self.p_star[m + c] = self.nv_buf[c];
                }
            }
        }
        Ok(())
    }

    /// Adds the self-motion tracking command to P*_v (§5.4): a₀ = kp(v_d − v₀) +
    /// kd(v̇_d − v̇₀) + v̈_d on the first chart (v₀ = V₀ᵀq), converted to the current
    /// chart by (V₀ᵀD) v̈ = a₀ − V₀ᵀH_z z̈ − V₀ᵀE.
    #[allow(clippy::too_many_arguments)]
    fn self_motion_tracking(
        &mut self,
        model: &Model,
        sm: &SelfMotionReference,
        v0_mat: &DMatrix<f64>,
        st: &mut ControlState,
        t: f64,
        q: &[f64],
        qdot: &[f64],
    ) -> Result<()> {
        let (k, m, nv) = (model.nq(), model.nz(), model.nv());
        sm.reference
            .eval(t, &mut self.v_d, &mut self.vdot_d, &mut self.vdd_d);
        for c in 0..nv {
            st.v_d[c] = self.v_d[c];
            let v0dot: f64 = (0..k).map(|j| v0_mat[(j, c)] * qdot[j]).sum();
            let v0e: f64 = (0..k).map(|j| v0_mat[(j, c)] * self.e[j]).sum();
            let hz: f64 = (0..m)
                .map(|a| {
                    (0..k).map(|j| v0_mat[(j, c)] * self.h[(j, a)]).sum::<f64>() * self.p_star[a]
                })
                .sum();
            self.nv_buf[c] = sm.gains.kp * (self.v_d[c] - st.v0[c])
                + sm.gains.kd * (self.vdot_d[c] - v0dot)
                + self.vdd_d[c]
                - hz
                - v0e;
            for c2 in 0..nv {
                self.v0t_d[(c, c2)] = (0..k).map(|j| v0_mat[(j, c)] * self.h[(j, m + c2)]).sum();
            }
        }
        if self
            .lu_v
            .factor_solve(&self.v0t_d, self.nv_buf.as_mut_slice())
            .is_err()
        {
            return Err(Error::numerical(
                "controller",
                "the self-motion coordinates of the first chart are singular here (V₀ᵀD)",
                model.named_configuration(q),
                None,
            ));
        }
        for c in 0..nv {
            self.p_star[m + c] += self.nv_buf[c];
        }
        Ok(())
    }

    /// Eq. 4.35: solve (r_q H)ᵀ P^y = HᵀMH P* + Hᵀ(ME − S − Q^A) and scatter P^y
    /// onto the input coordinates of `out`.
    fn input_force(&mut self, model: &Model, q: &[f64], out: &mut DVector<f64>) -> Result<()> {
        let (k, n) = (model.nq(), model.ny());
        for a in 0..n {
            let hg: f64 = (0..k).map(|i| self.h[(i, a)] * self.g[i]).sum();
            self.rhs[a] = (0..n)
                .map(|b| self.hmh[(a, b)] * self.p_star[b])
                .sum::<f64>()
                + hg;
            // (r_q H)ᵀ[a, i] = (r_q H)[i, a] = H[input_i, a]
            for (i, c) in model.inputs.iter().enumerate() {
                self.rq_h_t[(a, i)] = self.h[(c.0, a)];
            }
        }
        if self
            .lu_n
            .factor_solve(&self.rq_h_t, self.rhs.as_mut_slice())
            .is_err()
        {
            return Err(Error::numerical(
                "controller",
                "Hᵀ r_qᵀ is singular: the inputs do not move the operational coordinates",
                model.named_configuration(q),
                None,
            ));
        }
        out.fill(0.0);
        for (i, c) in model.inputs.iter().enumerate() {
            out[c.0] = self.rhs[i];
        }
        Ok(())
    }
}

impl ExtendedOsc {
    /// For `model` with a chart at the assembled configuration `q0`.
    pub fn new(
        model: &Model,
        q0: &[f64],
        reference: Box<dyn Reference>,
        gains: Gains,
        null_space: NullSpaceTerms,
        self_motion: Option<SelfMotionReference>,
    ) -> Result<Self> {
        let (k, nc, m, n, nv) = (model.nq(), model.nc(), model.nz(), model.ny(), model.nv());
        super::check_dim(
            "the reference",
            reference.dim(),
            m,
            format!("the model has m = {m} outputs"),
        )?;
        if let Some(sm) = &self_motion {
            super::check_dim(
                "the self-motion reference",
                sm.reference.dim(),
                nv,
                format!("n − m = {nv}"),
            )?;
        }
        let chart = Chart::new(model, q0)?;
        let base_condition = chart.base_condition;
        Ok(ExtendedOsc {
            reference,
            gains,
            null_space,
            self_motion,
            max_condition_ratio: 4.0,
            v0_mat: chart.v_mat.clone(),
            chart,
            st: ControlState {
                z_d: vec![0.0; m],
                zdot_d: vec![0.0; m],
                z: vec![0.0; m],
                p_star: vec![0.0; n],
                v_d: vec![0.0; nv],
                v0: vec![0.0; nv],
                chart_transitions: 0,
            },
            ws: EoscWorkspace::new(k, nc + m, n, m, nv),
            condition: base_condition,
            base_condition,
        })
    }

    /// The chart the controller currently uses.
    pub fn chart(&self) -> &Chart {
        &self.chart
    }

    /// H(q) (after the last evaluation).
    pub fn h(&self) -> &DMatrix<f64> {
        &self.ws.h
    }
}

impl Controller for ExtendedOsc {
    fn name(&self) -> &'static str {
        "extended_osc"
    }
    fn state(&self) -> &ControlState {
        &self.st
    }
    fn after_step(&mut self, model: &Model, q: &[f64]) -> Result<bool> {
        if self.condition > self.max_condition_ratio * self.base_condition {
            self.chart = Chart::new(model, q)?;
            self.base_condition = self.chart.base_condition;
            self.condition = self.base_condition;
            self.st.chart_transitions += 1;
            return Ok(true);
        }
        Ok(false)
    }
    fn control(
        &mut self,
        model: &Model,
        t: f64,
        q: &[f64],
        qdot: &[f64],
        d: &Data,
        dynamics: &Dynamics,
        out: &mut DVector<f64>,
    ) -> Result<()> {
        let (k, n, nv) = (model.nq(), model.ny(), model.nv());
        let ws = &mut self.ws;
        self.condition = ws.chart_maps(model, &self.chart, q, d)?;
        ws.operational_inertia(model, dynamics);
        self.reference
            .eval(t, &mut self.st.z_d, &mut self.st.zdot_d, &mut ws.zdd_d);
        task_command(
            &self.gains,
            d,
            qdot,
            &self.st.z_d,
            &self.st.zdot_d,
            &ws.zdd_d,
            &mut self.st.z,
            ws.p_star.as_mut_slice(),
        );
        let tracked = self.self_motion.is_some();
        ws.self_motion_null_space(
            model,
            &self.chart,
            &self.null_space,
            tracked,
            q,
            qdot,
            dynamics,
        )?;
        for c in 0..nv {
            self.st.v0[c] = (0..k).map(|j| self.v0_mat[(j, c)] * q[j]).sum();
        }
        if let Some(sm) = &self.self_motion {
            ws.self_motion_tracking(model, sm, &self.v0_mat, &mut self.st, t, q, qdot)?;
        }
        ws.input_force(model, q, out)?;
        self.st.p_star[..n].copy_from_slice(&ws.p_star.as_slice()[..n]);
        Ok(())
    }
}
