//! Task-space controllers (§5.2–5.4): traditional constrained operational space
//! control (De Sapio, Khatib & Delp 2006; Eqs. 2.17–2.24, §5.2.1) and extended
//! operational space control (Eq. 4.35, §5.2.2 and §5.4), with controller-side
//! joint-limit avoidance and the kinetic-energy term −c M q̇.
//!
//! A controller maps the plant state (t, q, q̇) to a generalized force P^q that acts
//! on the actuated coordinates only. It reads the kinematic data and dynamics terms
//! the plant has already evaluated at (q, q̇), so nothing is computed twice.

pub mod reference;

use crate::control::reference::Reference;
use crate::dynamics::forces::LimitSpring;
use crate::dynamics::Dynamics;
use crate::error::{Error, Result};
use crate::kinematics::chart::Chart;
use crate::math::linalg::{CholeskyWorkspace, LuWorkspace};
use crate::model::data::Data;
use crate::model::Model;
use nalgebra::{DMatrix, DVector};

/// PD gains of P* = kp (z_d − z) + kd (ż_d − ż) + z̈_d (the paper: 100 and 20, a
/// critically damped error with ω = 10 rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    /// Proportional gain (1/s²).
    pub kp: f64,
    /// Derivative gain (1/s).
    pub kd: f64,
}

impl Default for Gains {
    fn default() -> Self {
        Gains {
            kp: 100.0,
            kd: 20.0,
        }
    }
}

/// Controller-side null-space / self-motion terms: P_o = P^j − c M q̇ (§5.2).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NullSpaceTerms {
    /// Joint-limit avoidance springs (controller-side, inside the structural limits).
    pub limits: Vec<LimitSpring>,
    /// Kinetic-energy coefficient c of −c M q̇ (the paper: 10).
    pub kinetic_damping: f64,
}

impl NullSpaceTerms {
    /// Avoidance springs for every limited coordinate of the model, `margin` inside
    /// its structural limits, with scale `k` and length `delta`.
    pub fn avoidance_from_model(
        model: &Model,
        margin: f64,
        k: f64,
        delta: f64,
        kinetic_damping: f64,
    ) -> Self {
        let limits = model
            .coordinates
            .iter()
            .enumerate()
            .filter_map(|(i, c)| {
                c.limits.map(|(lo, hi)| LimitSpring {
                    coord: i,
                    lo: lo + margin,
                    hi: hi - margin,
                    k,
                    delta,
                })
            })
            .collect();
        NullSpaceTerms {
            limits,
            kinetic_damping,
        }
    }

    /// P_o = P^j − c M q̇ into `out`.
    pub fn force(&self, q: &[f64], qdot: &[f64], m: &DMatrix<f64>, out: &mut DVector<f64>) {
        let k = q.len();
        for i in 0..k {
            let mut mq = 0.0;
            for j in 0..k {
                mq += m[(i, j)] * qdot[j];
            }
            out[i] = -self.kinetic_damping * mq;
        }
        for s in &self.limits {
            out[s.coord] += s.force(q[s.coord]);
        }
    }
}

/// What a controller reports about its last evaluation.
#[derive(Debug, Clone, Default)]
pub struct ControlState {
    /// z_d(t).
    pub z_d: Vec<f64>,
    /// ż_d(t).
    pub zdot_d: Vec<f64>,
    /// z(q).
    pub z: Vec<f64>,
    /// P* (task part, and the self-motion part for extended control).
    pub p_star: Vec<f64>,
    /// v_d(t) on the first chart, when self-motion is tracked.
    pub v_d: Vec<f64>,
    /// v = V₀ᵀ q on the first chart.
    pub v0: Vec<f64>,
    /// Chart transitions of the controller's chart.
    pub chart_transitions: usize,
}

/// A controller: (t, q, q̇, kinematic data, dynamics terms) → P^q.
pub trait Controller {
    /// Compute the generalized control force P^q (length k) into `out`. `data` holds
    /// Jacobians at q and the second-order pass along q̇; `dynamics` M, S, Q^A.
    fn control(
        &mut self,
        model: &Model,
        t: f64,
        q: &[f64],
        qdot: &[f64],
        data: &Data,
        dynamics: &Dynamics,
        out: &mut DVector<f64>,
    ) -> Result<()>;
    /// Called after each accepted step; returns true if the control law changed
    /// (e.g. a chart switch), so that integrators drop cached derivatives.
    fn after_step(&mut self, model: &Model, q: &[f64]) -> Result<bool> {
        let _ = (model, q);
        Ok(false)
    }
    /// State of the last evaluation (for recording).
    fn state(&self) -> &ControlState;
    /// Short name.
    fn name(&self) -> &'static str;
}

fn sym_inverse(
    chol: &mut CholeskyWorkspace,
    a: &DMatrix<f64>,
    out: &mut DMatrix<f64>,
    what: &str,
    model: &Model,
    q: &[f64],
) -> Result<()> {
    chol.factor(a)
        .and_then(|_| chol.inverse_into(out))
        .map_err(|e| {
            Error::numerical(
                "controller",
                format!("{what} is not positive definite: {e}"),
                model.named_configuration(q),
                Some("the task or the constraints are singular here".into()),
            )
        })
}

/// out = a · b (dimensions by the operands; out preallocated).
fn mm(a: &DMatrix<f64>, b: &DMatrix<f64>, out: &mut DMatrix<f64>) {
    let _ = crate::math::linalg::mat_mul_into(a, b, out);
}

/// Traditional constrained operational space control (§2.2, §5.2.1):
/// P^q + Φ_qᵀλ = ΘᵀJᵀ(Γ_c P* + μ_c + p_c) + Φ_qᵀ(α + ρ) + N_cᵀ P_o, with S_p P^q = 0.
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
    mreg: DMatrix<f64>,
    minv: DMatrix<f64>,
    g: DMatrix<f64>,
    gl: DMatrix<f64>,
    glv: DVector<f64>,
    l: DMatrix<f64>,
    a_nc: DMatrix<f64>,
    theta: DMatrix<f64>,
    theta_minv: DMatrix<f64>,
    jt: DMatrix<f64>,
    tj: DMatrix<f64>,
    lam_inv: DMatrix<f64>,
    gamma: DMatrix<f64>,
    chol_k: CholeskyWorkspace,
    chol_nc: CholeskyWorkspace,
    chol_m: CholeskyWorkspace,
    lu_nc: LuWorkspace,
    sp_phi: DMatrix<f64>,
    vk: DVector<f64>,
    vk2: DVector<f64>,
    po: DVector<f64>,
    vm: DVector<f64>,
    vm2: DVector<f64>,
    vnc: DVector<f64>,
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
        if reference.dim() != m {
            return Err(Error::numerical(
                "controller",
                format!(
                    "the reference has {} components but the model has m = {m} outputs",
                    reference.dim()
                ),
                vec![],
                None,
            ));
        }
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
            mreg: DMatrix::zeros(k, k),
            minv: DMatrix::zeros(k, k),
            g: DMatrix::zeros(k, nc),
            gl: DMatrix::zeros(k, nc),
            glv: DVector::zeros(k),
            l: DMatrix::zeros(nc, nc),
            a_nc: DMatrix::zeros(nc, nc),
            theta: DMatrix::zeros(k, k),
            theta_minv: DMatrix::zeros(k, k),
            jt: DMatrix::zeros(k, m),
            tj: DMatrix::zeros(k, m),
            lam_inv: DMatrix::zeros(m, m),
            gamma: DMatrix::zeros(m, m),
            chol_k: CholeskyWorkspace::new(k),
            chol_nc: CholeskyWorkspace::new(nc),
            chol_m: CholeskyWorkspace::new(m),
            lu_nc: LuWorkspace::new(nc),
            sp_phi: DMatrix::zeros(nc, nc),
            vk: DVector::zeros(k),
            vk2: DVector::zeros(k),
            po: DVector::zeros(k),
            vm: DVector::zeros(m),
            vm2: DVector::zeros(m),
            vnc: DVector::zeros(nc),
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
        dy: &Dynamics,
        out: &mut DVector<f64>,
    ) -> Result<()> {
        let (k, nc, m) = (model.nq(), model.nc(), model.nz());
        // Reference and P*.
        let mut zdd = [0.0; 16];
        let zdd = &mut zdd[..m.min(16)];
        if m > 16 {
            return Err(Error::numerical(
                "controller",
                "more than 16 task coordinates are not supported",
                vec![],
                None,
            ));
        }
        self.reference
            .eval(t, &mut self.st.z_d, &mut self.st.zdot_d, zdd);
        for i in 0..m {
            self.st.z[i] = d.s[i];
            let zd: f64 = (0..k).map(|j| d.s_q[(i, j)] * qdot[j]).sum();
            self.st.p_star[i] = self.gains.kp * (self.st.z_d[i] - d.s[i])
                + self.gains.kd * (self.st.zdot_d[i] - zd)
                + zdd[i];
        }
        // M̃ = M + ϱ Φ_qᵀΦ_q and its inverse.
        let rho = (0..k).map(|i| dy.m[(i, i)]).fold(0.0, f64::max).max(1e-12);
        for i in 0..k {
            for j in 0..k {
                let mut v = 0.0;
                for r in 0..nc {
                    v += d.phi_q[(r, i)] * d.phi_q[(r, j)];
                }
                self.mreg[(i, j)] = dy.m[(i, j)] + rho * v;
            }
        }
        sym_inverse(
            &mut self.chol_k,
            &self.mreg,
            &mut self.minv,
            "M + ϱΦ_qᵀΦ_q",
            model,
            q,
        )?;
        // G = M⁻¹Φ_qᵀ, L = (Φ_q M⁻¹ Φ_qᵀ)⁻¹ (Eq. 2.22), Θ = I − G L Φ_q (Eq. 2.18).
        for i in 0..k {
            for r in 0..nc {
                self.g[(i, r)] = (0..k).map(|j| self.minv[(i, j)] * d.phi_q[(r, j)]).sum();
            }
        }
        for a in 0..nc {
            for b in 0..nc {
                self.a_nc[(a, b)] = (0..k).map(|j| d.phi_q[(a, j)] * self.g[(j, b)]).sum();
            }
        }
        if nc > 0 {
            sym_inverse(
                &mut self.chol_nc,
                &self.a_nc,
                &mut self.l,
                "Φ_q M⁻¹ Φ_qᵀ",
                model,
                q,
            )?;
        }
        mm(&self.g, &self.l, &mut self.gl); // G L = M⁻¹Φ_qᵀL (k × nc)
        for i in 0..k {
            for j in 0..k {
                let v: f64 = (0..nc).map(|a| self.gl[(i, a)] * d.phi_q[(a, j)]).sum();
                self.theta[(i, j)] = if i == j { 1.0 } else { 0.0 } - v;
            }
        }
        mm(&self.theta, &self.minv, &mut self.theta_minv);
        // Γ_c = (J Θ M⁻¹ Jᵀ)⁻¹ (Eq. 2.18), J = s_q.
        for i in 0..k {
            for a in 0..m {
                self.jt[(i, a)] = d.s_q[(a, i)];
            }
        }
        mm(&self.theta_minv, &self.jt, &mut self.tj); // ΘM⁻¹Jᵀ (k × m)
        for a in 0..m {
            for b in 0..m {
                self.lam_inv[(a, b)] = (0..k).map(|j| d.s_q[(a, j)] * self.tj[(j, b)]).sum();
            }
        }
        sym_inverse(
            &mut self.chol_m,
            &self.lam_inv,
            &mut self.gamma,
            "J Θ M⁻¹ Jᵀ",
            model,
            q,
        )?;
        // f = P* − J ΘM⁻¹ (S + Q^A) − (J̇q̇ − J M⁻¹Φ_qᵀ L Φ̇_q q̇); Γ_c f = Γ_cP* + μ_c + p_c (Eqs. 2.19–2.20).
        for i in 0..k {
            self.vk[i] = dy.s[i] + dy.qa[i];
        }
        // L Φ̇_q q̇ = L Φ''[q̇,q̇]
        for a in 0..nc {
            self.vnc[a] = (0..nc).map(|b| self.l[(a, b)] * d.phi_dd[b]).sum();
        }
        for j in 0..k {
            self.glv[j] = (0..nc).map(|b| self.g[(j, b)] * self.vnc[b]).sum();
        }
        for a in 0..m {
            let jtm: f64 = (0..k).map(|j| self.tj[(j, a)] * self.vk[j]).sum(); // (ΘM⁻¹Jᵀ)ᵀ(S+Q) = JM⁻¹Θᵀ(S+Q)
            let jgl: f64 = (0..k).map(|j| d.s_q[(a, j)] * self.glv[j]).sum();
            self.vm[a] = self.st.p_star[a] - jtm - (d.s_dd[a] - jgl);
        }
        for a in 0..m {
            self.vm2[a] = (0..m).map(|b| self.gamma[(a, b)] * self.vm[b]).sum();
        }
        // rhs = ΘᵀJᵀ(Γ_c f) + Φ_qᵀ(α + ρ) + N_cᵀP_o
        // ΘᵀJᵀ x: first Jᵀx, then Θᵀ.
        for i in 0..k {
            self.vk2[i] = (0..m).map(|a| d.s_q[(a, i)] * self.vm2[a]).sum();
        }
        // α + ρ = −L Φ_q M⁻¹ (S + Q^A) − L Φ̇_q q̇ (Eqs. 2.23–2.24); Φ_q M⁻¹ = Gᵀ.
        let mut ar = [0.0; 32];
        if nc > 32 {
            return Err(Error::numerical(
                "controller",
                "more than 32 constraint equations are not supported",
                vec![],
                None,
            ));
        }
        for a in 0..nc {
            let gs_a: f64 = (0..k).map(|j| self.g[(j, a)] * self.vk[j]).sum();
            ar[a] = gs_a;
        }
        let mut alpha_rho = [0.0; 32];
        for a in 0..nc {
            alpha_rho[a] = -(0..nc).map(|b| self.l[(a, b)] * ar[b]).sum::<f64>() - self.vnc[a];
        }
        // N_cᵀ P_o = Θᵀ (P_o − Jᵀ Γ_c J Θ M⁻¹ P_o) (Eq. 2.21)
        self.null_space.force(q, qdot, &dy.m, &mut self.po);
        for a in 0..m {
            self.vm[a] = (0..k).map(|j| self.tj[(j, a)] * self.po[j]).sum(); // J ΘM⁻¹ P_o (ΘM⁻¹ symmetric)
        }
        for a in 0..m {
            self.vm2[a] = (0..m).map(|b| self.gamma[(a, b)] * self.vm[b]).sum();
        }
        for i in 0..k {
            let jg: f64 = (0..m).map(|a| d.s_q[(a, i)] * self.vm2[a]).sum();
            self.vk2[i] += self.po[i] - jg;
        }
        // apply Θᵀ to (Jᵀ Γ_c f + P_o − JᵀΓ_cJΘM⁻¹P_o)
        for i in 0..k {
            out[i] = (0..k).map(|j| self.theta[(j, i)] * self.vk2[j]).sum();
        }
        for i in 0..k {
            out[i] += (0..nc).map(|a| d.phi_q[(a, i)] * alpha_rho[a]).sum::<f64>();
        }
        // Passivity S_p P^q = 0: P^q = rhs − Φ_qᵀλ with (S_pΦ_qᵀ) λ = S_p rhs.
        for (r, &p) in self.passive.iter().enumerate() {
            for a in 0..nc {
                self.sp_phi[(r, a)] = d.phi_q[(a, p)];
            }
            self.vnc[r] = out[p];
        }
        if nc > 0 {
            if self.lu_nc.factor(&self.sp_phi).is_err()
                || self.lu_nc.solve_in_place(self.vnc.as_mut_slice()).is_err()
            {
                return Err(Error::numerical(
                    "controller",
                    "the passivity condition cannot be met: S_p Φ_qᵀ is singular (Ω_q singular)",
                    model.named_configuration(q),
                    None,
                ));
            }
            for i in 0..k {
                out[i] -= (0..nc).map(|a| d.phi_q[(a, i)] * self.vnc[a]).sum::<f64>();
            }
        }
        for &p in &self.passive {
            out[p] = 0.0; // exactly zero (round-off)
        }
        Ok(())
    }
}

/// Self-motion reference v_d(t) for extended control (§5.4), in the coordinates of
/// the controller's first chart, v₀ = V₀ᵀ q.
pub struct SelfMotionReference {
    /// v_d(t) (dimension n − m).
    pub reference: Box<dyn Reference>,
    /// Gains for the self-motion error.
    pub gains: Gains,
}

/// Extended operational space control (§5.2.2, Eq. 4.35):
/// P^y = (Hᵀr_qᵀ)⁻¹[HᵀMH P* + Hᵀ(ME − S − Q^A)], with
/// P* = [kp(z_d − z) + kd(ż_d − ż) + z̈_d; (self-motion tracking) + Vᵀ(P^j − c M q̇)].
///
/// The controller keeps a chart (U, V) and evaluates B = (Λ_q(q)U)⁻¹, H and E at the
/// plant's q directly. It switches to a chart centred at the current configuration
/// when cond(Λ_q U) exceeds `max_condition_ratio` times its base value. A
/// self-motion reference is defined on the first chart (v₀ = V₀ᵀ q); on later
/// charts the commanded v̈ is converted: V₀ᵀD v̈ = a₀ − V₀ᵀH_z z̈ − V₀ᵀE.
pub struct ExtendedOsc {
    /// Task reference z_d(t).
    pub reference: Box<dyn Reference>,
    /// Gains.
    pub gains: Gains,
    /// Null-space terms (projected on the self-motion coordinates by Vᵀ).
    pub null_space: NullSpaceTerms,
    /// Optional self-motion tracking.
    pub self_motion: Option<SelfMotionReference>,
    /// Chart switch threshold.
    pub max_condition_ratio: f64,
    chart: Chart,
    v0_mat: DMatrix<f64>,
    st: ControlState,
    lam_q: DMatrix<f64>,
    lam_q_v: DMatrix<f64>,
    pm: DMatrix<f64>,
    b: DMatrix<f64>,
    ub: DMatrix<f64>,
    h: DMatrix<f64>,
    mh: DMatrix<f64>,
    hmh: DMatrix<f64>,
    ry: DMatrix<f64>,
    lu_p: LuWorkspace,
    lu_n: LuWorkspace,
    lu_v: LuWorkspace,
    e: DVector<f64>,
    pstar: DVector<f64>,
    rhs: DVector<f64>,
    po: DVector<f64>,
    tmp_p: DVector<f64>,
    g: DVector<f64>,
    vd: DMatrix<f64>,
    vbuf: DVector<f64>,
    condition: f64,
    base_condition: f64,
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
        let p = nc + m;
        if reference.dim() != m {
            return Err(Error::numerical(
                "controller",
                format!(
                    "the reference has {} components but the model has m = {m} outputs",
                    reference.dim()
                ),
                vec![],
                None,
            ));
        }
        if let Some(sm) = &self_motion {
            if sm.reference.dim() != nv {
                return Err(Error::numerical(
                    "controller",
                    format!(
                        "the self-motion reference has {} components but n − m = {nv}",
                        sm.reference.dim()
                    ),
                    vec![],
                    None,
                ));
            }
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
            lam_q: DMatrix::zeros(p, k),
            lam_q_v: DMatrix::zeros(p, nv),
            pm: DMatrix::zeros(p, p),
            b: DMatrix::zeros(p, p),
            ub: DMatrix::zeros(k, p),
            h: DMatrix::zeros(k, n),
            mh: DMatrix::zeros(k, n),
            hmh: DMatrix::zeros(n, n),
            ry: DMatrix::zeros(n, n),
            lu_p: LuWorkspace::new(p),
            lu_n: LuWorkspace::new(n),
            lu_v: LuWorkspace::new(nv),
            e: DVector::zeros(k),
            pstar: DVector::zeros(n),
            rhs: DVector::zeros(n),
            po: DVector::zeros(k),
            tmp_p: DVector::zeros(p),
            g: DVector::zeros(k),
            vd: DMatrix::zeros(nv, nv),
            vbuf: DVector::zeros(nv),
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
        &self.h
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
        dy: &Dynamics,
        out: &mut DVector<f64>,
    ) -> Result<()> {
        let (k, nc, m, n, nv) = (model.nq(), model.nc(), model.nz(), model.ny(), model.nv());
        let p = nc + m;
        let chart = &self.chart;
        // B = (Λ_q U)⁻¹ at q (Eq. 4.26), H (Eq. 4.28), E (docs/equations.md).
        d.lambda_q_into(&mut self.lam_q);
        mm(&self.lam_q, &chart.u_mat, &mut self.pm);
        if self.lu_p.factor(&self.pm).is_err() || self.lu_p.inverse_into(&mut self.b).is_err() {
            return Err(Error::numerical(
                "controller",
                "Λ_q U is singular: the controller's chart no longer covers the configuration",
                model.named_configuration(q),
                None,
            ));
        }
        self.condition = self.pm.norm() * self.b.norm() / p.max(1) as f64;
        mm(&chart.u_mat, &self.b, &mut self.ub);
        // D = V − U B (Λ_q V), with Λ_q V formed once.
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
            self.tmp_p[r] = d.phi_dd[r];
        }
        for r in 0..m {
            self.tmp_p[nc + r] = d.s_dd[r];
        }
        for i in 0..k {
            self.e[i] = -(0..p).map(|r| self.ub[(i, r)] * self.tmp_p[r]).sum::<f64>();
        }
        // P*_z
        let mut zdd = [0.0; 16];
        if m > 16 || nv > 16 {
            return Err(Error::numerical(
                "controller",
                "more than 16 task or self-motion coordinates are not supported",
                vec![],
                None,
            ));
        }
        self.reference
            .eval(t, &mut self.st.z_d, &mut self.st.zdot_d, &mut zdd[..m]);
        for i in 0..m {
            self.st.z[i] = d.s[i];
            let zd: f64 = (0..k).map(|j| d.s_q[(i, j)] * qdot[j]).sum();
            self.pstar[i] = self.gains.kp * (self.st.z_d[i] - d.s[i])
                + self.gains.kd * (self.st.zdot_d[i] - zd)
                + zdd[i];
        }
        // P*_v = (self-motion tracking) + Vᵀ(P^j − c M q̇)
        self.null_space.force(q, qdot, &dy.m, &mut self.po);
        for c in 0..nv {
            self.pstar[m + c] = (0..k).map(|j| chart.v_mat[(j, c)] * self.po[j]).sum();
        }
        for c in 0..nv {
            self.st.v0[c] = (0..k).map(|j| self.v0_mat[(j, c)] * q[j]).sum();
        }
        if let Some(sm) = &self.self_motion {
            let (mut vd, mut vdd, mut vddd) = ([0.0; 16], [0.0; 16], [0.0; 16]);
            sm.reference
                .eval(t, &mut vd[..nv], &mut vdd[..nv], &mut vddd[..nv]);
            // a₀ = kp(v_d − v₀) + kd(v̇_d − v̇₀) + v̈_d on the first chart (v₀ = V₀ᵀq).
            for c in 0..nv {
                self.st.v_d[c] = vd[c];
                let v0dot: f64 = (0..k).map(|j| self.v0_mat[(j, c)] * qdot[j]).sum();
                let v0e: f64 = (0..k).map(|j| self.v0_mat[(j, c)] * self.e[j]).sum();
                let hz: f64 = (0..m)
                    .map(|a| {
                        (0..k)
                            .map(|j| self.v0_mat[(j, c)] * self.h[(j, a)])
                            .sum::<f64>()
                            * self.pstar[a]
                    })
                    .sum();
                self.vbuf[c] = sm.gains.kp * (vd[c] - self.st.v0[c])
                    + sm.gains.kd * (vdd[c] - v0dot)
                    + vddd[c]
                    - hz
                    - v0e;
                for c2 in 0..nv {
                    self.vd[(c, c2)] = (0..k)
                        .map(|j| self.v0_mat[(j, c)] * self.h[(j, m + c2)])
                        .sum();
                }
            }
            // v̈ on the current chart: (V₀ᵀD) v̈ = a₀ − V₀ᵀH_z z̈ − V₀ᵀE
            if self.lu_v.factor(&self.vd).is_err()
                || self.lu_v.solve_in_place(self.vbuf.as_mut_slice()).is_err()
            {
                return Err(Error::numerical(
                    "controller",
                    "the self-motion coordinates of the first chart are singular here (V₀ᵀD)",
                    model.named_configuration(q),
                    None,
                ));
            }
            for c in 0..nv {
                self.pstar[m + c] += self.vbuf[c];
            }
        }
        // P^y: (r_q H)ᵀ P^y = HᵀMH P* + Hᵀ(ME − S − Q^A)
        for i in 0..k {
            let me: f64 = (0..k).map(|j| dy.m[(i, j)] * self.e[j]).sum();
            self.g[i] = me - dy.s[i] - dy.qa[i];
            for c in 0..n {
                self.mh[(i, c)] = (0..k).map(|j| dy.m[(i, j)] * self.h[(j, c)]).sum();
            }
        }
        for a in 0..n {
            for b in 0..n {
                self.hmh[(a, b)] = (0..k).map(|i| self.h[(i, a)] * self.mh[(i, b)]).sum();
            }
        }
        for a in 0..n {
            let hg: f64 = (0..k).map(|i| self.h[(i, a)] * self.g[i]).sum();
            self.rhs[a] = (0..n)
                .map(|b| self.hmh[(a, b)] * self.pstar[b])
                .sum::<f64>()
                + hg;
            // (r_q H)ᵀ[a, i] = (r_q H)[i, a] = H[input_i, a]
            for (i, c) in model.inputs.iter().enumerate() {
                self.ry[(a, i)] = self.h[(c.0, a)];
            }
        }
        if self.lu_n.factor(&self.ry).is_err()
            || self.lu_n.solve_in_place(self.rhs.as_mut_slice()).is_err()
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
        for i in 0..n {
            self.st.p_star[i] = self.pstar[i];
        }
        Ok(())
    }
}
