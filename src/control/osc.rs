//! Traditional constrained operational space control (De Sapio, Khatib & Delp 2006;
//! paper §2.2, Eqs. 2.17–2.24, §5.2.1):
//! P^q + Φ_qᵀλ = ΘᵀJᵀ(Γ_c P* + μ_c + p_c) + Φ_qᵀ(α + ρ) + N_cᵀ P_o, with S_p P^q = 0.

use super::null_space::{null_space_force, NullSpaceTerms};
use super::{mm, reference::Reference, sym_inverse, task_command, ControlState, Controller, Gains};
use crate::dynamics::Dynamics;
use crate::error::{Error, Result};
use crate::math::linalg::{CholeskyWorkspace, LuWorkspace};
use crate::model::data::Data;
use crate::model::Model;
use nalgebra::{DMatrix, DVector};

/// Traditional constrained operational space control (§2.2, §5.2.1).
///
/// The formulas need M⁻¹, which does not exist when a coordinate carries no mass
/// (the loader's cylinder length q3). They are evaluated with
/// M̃ = M + ϱ Φ_qᵀΦ_q, which is positive definite when M is positive definite on
/// ker Φ_q and leaves every constrained quantity (ΘM⁻¹, Γ_c, μ_c, p_c, and after the
/// passivity solve P^q itself) unchanged: the added term only shifts the
/// constraint forces.
pub struct TraditionalOsc {
    /// Task reference z_d(t).
    pub reference: Box<dyn Reference>,
    /// Gains.
    pub gains: Gains,
    /// Null-space terms.
    pub null_space: NullSpaceTerms,
    st: ControlState,
    passive: Vec<usize>,
    ws: OscWorkspace,
}

/// Preallocated matrices and vectors of one evaluation (named after the paper).
struct OscWorkspace {
    /// z̈_d(t).
    zdd_d: Vec<f64>,
    /// M̃ = M + ϱ Φ_qᵀΦ_q.
    m_reg: DMatrix<f64>,
    /// M̃⁻¹.
    m_inv: DMatrix<f64>,
    /// G = M̃⁻¹Φ_qᵀ (k × nc).
    m_inv_phi_t: DMatrix<f64>,
    /// G L (k × nc).
    m_inv_phi_t_l: DMatrix<f64>,
    /// L = (Φ_q M̃⁻¹ Φ_qᵀ)⁻¹ (Eq. 2.22).
    l: DMatrix<f64>,
    /// Φ_q M̃⁻¹ Φ_qᵀ.
    phi_m_inv_phi_t: DMatrix<f64>,
    /// Θ = I − G L Φ_q (Eq. 2.18).
    theta: DMatrix<f64>,
    /// Θ M̃⁻¹ (the constrained inverse inertia).
    theta_m_inv: DMatrix<f64>,
    /// Jᵀ = s_qᵀ (k × m).
    j_t: DMatrix<f64>,
    /// Θ M̃⁻¹ Jᵀ (k × m).
    theta_m_inv_j_t: DMatrix<f64>,
    /// Γ_c⁻¹ = J Θ M̃⁻¹ Jᵀ.
    gamma_inv: DMatrix<f64>,
    /// Γ_c (Eq. 2.18).
    gamma: DMatrix<f64>,
    chol_k: CholeskyWorkspace,
    chol_nc: CholeskyWorkspace,
    chol_m: CholeskyWorkspace,
    lu_nc: LuWorkspace,
    /// S_p Φ_qᵀ (passive rows).
    sp_phi_t: DMatrix<f64>,
    /// S + Q^A.
    s_qa: DVector<f64>,
    /// ΘᵀJᵀ-argument: JᵀΓ_c f + P_o − JᵀΓ_cJΘM̃⁻¹P_o.
    force_k: DVector<f64>,
    /// P_o.
    p_o: DVector<f64>,
    /// m-vector scratch (f, then J Θ M̃⁻¹ P_o).
    task_m: DVector<f64>,
    /// Γ_c × task_m.
    gamma_task_m: DVector<f64>,
    /// L Φ̇_q q̇.
    l_phi_dd: DVector<f64>,
    /// G L Φ̇_q q̇.
    g_l_phi_dd: DVector<f64>,
    /// α + ρ (Eqs. 2.23–2.24).
    alpha_rho: DVector<f64>,
    /// Gᵀ(S + Q^A), then the passivity multipliers.
    nc_vec: DVector<f64>,
}

impl OscWorkspace {
    fn new(k: usize, nc: usize, m: usize) -> Self {
        OscWorkspace {
            zdd_d: vec![0.0; m],
            m_reg: DMatrix::zeros(k, k),
            m_inv: DMatrix::zeros(k, k),
            m_inv_phi_t: DMatrix::zeros(k, nc),
            m_inv_phi_t_l: DMatrix::zeros(k, nc),
            l: DMatrix::zeros(nc, nc),
            phi_m_inv_phi_t: DMatrix::zeros(nc, nc),
            theta: DMatrix::zeros(k, k),
            theta_m_inv: DMatrix::zeros(k, k),
            j_t: DMatrix::zeros(k, m),
            theta_m_inv_j_t: DMatrix::zeros(k, m),
            gamma_inv: DMatrix::zeros(m, m),
            gamma: DMatrix::zeros(m, m),
            chol_k: CholeskyWorkspace::new(k),
            chol_nc: CholeskyWorkspace::new(nc),
            chol_m: CholeskyWorkspace::new(m),
            lu_nc: LuWorkspace::new(nc),
            sp_phi_t: DMatrix::zeros(nc, nc),
            s_qa: DVector::zeros(k),
            force_k: DVector::zeros(k),
            p_o: DVector::zeros(k),
            task_m: DVector::zeros(m),
            gamma_task_m: DVector::zeros(m),
            l_phi_dd: DVector::zeros(nc),
            g_l_phi_dd: DVector::zeros(k),
            alpha_rho: DVector::zeros(nc),
            nc_vec: DVector::zeros(nc),
        }
    }

    /// M̃ = M + ϱ Φ_qᵀΦ_q (ϱ = max M_ii) and M̃⁻¹.
    fn regularized_inverse_inertia(
        &mut self,
        model: &Model,
        q: &[f64],
        d: &Data,
        dynamics: &Dynamics,
    ) -> Result<()> {
        let (k, nc) = (model.nq(), model.nc());
        let rho = (0..k)
            .map(|i| dynamics.m[(i, i)])
            .fold(0.0, f64::max)
            .max(1e-12);
        for i in 0..k {
            for j in 0..k {
                let v: f64 = (0..nc).map(|r| d.phi_q[(r, i)] * d.phi_q[(r, j)]).sum();
                self.m_reg[(i, j)] = dynamics.m[(i, j)] + rho * v;
            }
        }
        sym_inverse(
            &mut self.chol_k,
            &self.m_reg,
            &mut self.m_inv,
            "M + ϱΦ_qᵀΦ_q",
            model,
            q,
        )
    }

    /// G = M̃⁻¹Φ_qᵀ, L = (Φ_q M̃⁻¹ Φ_qᵀ)⁻¹ (Eq. 2.22), Θ = I − G L Φ_q and Θ M̃⁻¹
    /// (Eq. 2.18).
    fn constraint_projection(&mut self, model: &Model, q: &[f64], d: &Data) -> Result<()> {
        let (k, nc) = (model.nq(), model.nc());
        for i in 0..k {
            for r in 0..nc {
                self.m_inv_phi_t[(i, r)] =
                    (0..k).map(|j| self.m_inv[(i, j)] * d.phi_q[(r, j)]).sum();
            }
        }
        for a in 0..nc {
            for b in 0..nc {
                self.phi_m_inv_phi_t[(a, b)] = (0..k)
                    .map(|j| d.phi_q[(a, j)] * self.m_inv_phi_t[(j, b)])
                    .sum();
            }
        }
        if nc > 0 {
            sym_inverse(
                &mut self.chol_nc,
                &self.phi_m_inv_phi_t,
                &mut self.l,
                "Φ_q M⁻¹ Φ_qᵀ",
                model,
                q,
            )?;
        }
        mm(&self.m_inv_phi_t, &self.l, &mut self.m_inv_phi_t_l);
        for i in 0..k {
            for j in 0..k {
                let v: f64 = (0..nc)
                    .map(|a| self.m_inv_phi_t_l[(i, a)] * d.phi_q[(a, j)])
                    .sum();
                self.theta[(i, j)] = if i == j { 1.0 } else { 0.0 } - v;
            }
        }
        mm(&self.theta, &self.m_inv, &mut self.theta_m_inv);
        Ok(())
    }

    /// Γ_c = (J Θ M̃⁻¹ Jᵀ)⁻¹ (Eq. 2.18), J = s_q.
    fn task_inertia(&mut self, model: &Model, q: &[f64], d: &Data) -> Result<()> {
        let (k, m) = (model.nq(), model.nz());
        for i in 0..k {
            for a in 0..m {
                self.j_t[(i, a)] = d.s_q[(a, i)];
            }
        }
        mm(&self.theta_m_inv, &self.j_t, &mut self.theta_m_inv_j_t);
        for a in 0..m {
            for b in 0..m {
                self.gamma_inv[(a, b)] = (0..k)
                    .map(|j| d.s_q[(a, j)] * self.theta_m_inv_j_t[(j, b)])
                    .sum();
            }
        }
        sym_inverse(
            &mut self.chol_m,
            &self.gamma_inv,
            &mut self.gamma,
            "J Θ M⁻¹ Jᵀ",
            model,
            q,
        )
    }

    /// Jᵀ Γ_c f into `force_k`, f = P* − JΘM̃⁻¹(S + Q^A) − (J̇q̇ − J G L Φ̇_q q̇), so
    /// that Γ_c f = Γ_c P* + μ_c + p_c (Eqs. 2.19–2.20).
    fn task_force(&mut self, model: &Model, d: &Data, dynamics: &Dynamics, p_star: &[f64]) {
        let (k, nc, m) = (model.nq(), model.nc(), model.nz());
        for i in 0..k {
            self.s_qa[i] = dynamics.velocity_product[i] + dynamics.qa[i];
        }
        for a in 0..nc {
            self.l_phi_dd[a] = (0..nc).map(|b| self.l[(a, b)] * d.phi_dd[b]).sum();
        }
        for j in 0..k {
            self.g_l_phi_dd[j] = (0..nc)
                .map(|b| self.m_inv_phi_t[(j, b)] * self.l_phi_dd[b])
                .sum();
        }
        for a in 0..m {
            // (ΘM̃⁻¹Jᵀ)ᵀ(S + Q^A) = J ΘM̃⁻¹ (S + Q^A) (ΘM̃⁻¹ symmetric).
            let j_tm_s: f64 = (0..k)
                .map(|j| self.theta_m_inv_j_t[(j, a)] * self.s_qa[j])
                .sum();
            let j_gl: f64 = (0..k).map(|j| d.s_q[(a, j)] * self.g_l_phi_dd[j]).sum();
            self.task_m[a] = p_star[a] - j_tm_s - (d.s_dd[a] - j_gl);
        }
        self.gamma_times_task_m(m);
        for i in 0..k {
            self.force_k[i] = (0..m).map(|a| d.s_q[(a, i)] * self.gamma_task_m[a]).sum();
        }
    }

    fn gamma_times_task_m(&mut self, m: usize) {
        for a in 0..m {
            self.gamma_task_m[a] = (0..m).map(|b| self.gamma[(a, b)] * self.task_m[b]).sum();
        }
    }

    /// α + ρ = −L Φ_q M̃⁻¹ (S + Q^A) − L Φ̇_q q̇ (Eqs. 2.23–2.24); Φ_q M̃⁻¹ = Gᵀ.
    fn constraint_multiplier_terms(&mut self, model: &Model) {
        let (k, nc) = (model.nq(), model.nc());
        for a in 0..nc {
            self.nc_vec[a] = (0..k)
                .map(|j| self.m_inv_phi_t[(j, a)] * self.s_qa[j])
                .sum();
        }
        for a in 0..nc {
            self.alpha_rho[a] = -(0..nc)
                .map(|b| self.l[(a, b)] * self.nc_vec[b])
                .sum::<f64>()
                - self.l_phi_dd[a];
        }
    }

    /// Adds P_o − JᵀΓ_cJΘM̃⁻¹P_o to `force_k`, so that Θᵀ `force_k` carries
    /// N_cᵀ P_o (Eq. 2.21).
    fn null_space_projection(
        &mut self,
        model: &Model,
        terms: &NullSpaceTerms,
        q: &[f64],
        qdot: &[f64],
        d: &Data,
        dynamics: &Dynamics,
    ) {
        let (k, m) = (model.nq(), model.nz());
        let tm = &self.theta_m_inv;
        null_space_force(
            terms,
            q,
            qdot,
            &dynamics.m,
            true,
            |i| tm[(i, i)],
            &mut self.p_o,
        );
        for a in 0..m {
            self.task_m[a] = (0..k)
                .map(|j| self.theta_m_inv_j_t[(j, a)] * self.p_o[j])
                .sum();
        }
        self.gamma_times_task_m(m);
        for i in 0..k {
            let jg: f64 = (0..m).map(|a| d.s_q[(a, i)] * self.gamma_task_m[a]).sum();
            self.force_k[i] += self.p_o[i] - jg;
        }
    }

    /// out = Θᵀ force_k + Φ_qᵀ(α + ρ), then the passivity condition S_p P^q = 0:
    /// P^q = rhs − Φ_qᵀλ with (S_pΦ_qᵀ) λ = S_p rhs.
    fn passive_force(
        &mut self,
        model: &Model,
        passive: &[usize],
        q: &[f64],
        d: &Data,
        out: &mut DVector<f64>,
    ) -> Result<()> {
        let (k, nc) = (model.nq(), model.nc());
        for i in 0..k {
            out[i] = (0..k)
                .map(|j| self.theta[(j, i)] * self.force_k[j])
                .sum::<f64>()
                + (0..nc)
                    .map(|a| d.phi_q[(a, i)] * self.alpha_rho[a])
                    .sum::<f64>();
        }
        for (r, &p) in passive.iter().enumerate() {
            for a in 0..nc {
                self.sp_phi_t[(r, a)] = d.phi_q[(a, p)];
            }
            self.nc_vec[r] = out[p];
        }
        if nc > 0 {
            if self
                .lu_nc
                .factor_solve(&self.sp_phi_t, self.nc_vec.as_mut_slice())
                .is_err()
            {
                return Err(Error::numerical(
                    "controller",
                    "the passivity condition cannot be met: S_p Φ_qᵀ is singular (Ω_q singular)",
                    model.named_configuration(q),
                    None,
                ));
            }
            for i in 0..k {
                out[i] -= (0..nc)
                    .map(|a| d.phi_q[(a, i)] * self.nc_vec[a])
                    .sum::<f64>();
            }
        }
        for &p in passive {
            out[p] = 0.0; // exactly zero (round-off)
        }
        Ok(())
    }
}

impl TraditionalOsc {
    /// For `model` tracking `reference` (dimension m).
    pub fn new(
        model: &Model,
        reference: Box<dyn Reference>,
        gains: Gains,
        null_space: NullSpaceTerms,
    ) -> Result<Self> {
        let (k, nc, m) = (model.nq(), model.nc(), model.nz());
        super::check_dim(
            "the reference",
            reference.dim(),
            m,
            format!("the model has m = {m} outputs"),
        )?;
        Ok(TraditionalOsc {
            reference,
            gains,
            null_space,
            st: ControlState {
                z_d: vec![0.0; m],
                zdot_d: vec![0.0; m],
                z: vec![0.0; m],
                p_star: vec![0.0; m],
                ..Default::default()
            },
            passive: model.passive().iter().map(|c| c.0).collect(),
            ws: OscWorkspace::new(k, nc, m),
        })
    }
}

impl Controller for TraditionalOsc {
    fn name(&self) -> &'static str {
        "traditional_osc"
    }
    fn state(&self) -> &ControlState {
        &self.st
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
        let ws = &mut self.ws;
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
            &mut self.st.p_star,
        );
        ws.regularized_inverse_inertia(model, q, d, dynamics)?;
        ws.constraint_projection(model, q, d)?;
        ws.task_inertia(model, q, d)?;
        ws.task_force(model, d, dynamics, &self.st.p_star);
        ws.constraint_multiplier_terms(model);
        ws.null_space_projection(model, &self.null_space, q, qdot, d, dynamics);
        ws.passive_force(model, &self.passive, q, d, out)
    }
}
