//! Controller-side null-space / self-motion terms P_o = P^j − c M q̇ (paper §5.2):
//! joint-limit avoidance springs and the kinetic-energy damping, in two forms.
//!
//! * [`NullSpaceForm::Paper`]: exactly as printed. In traditional control P_o is a
//!   force (springs of scale K in N or N m); in extended control the paper adds
//!   Vᵀ(P^j − c M q̇) to the self-motion *acceleration* command P*_v, so that its
//!   effect grows with the machine's mass (force × inertia in the law of Eq. 4.35).
//! * [`NullSpaceForm::Consistent`] (the default): dimensionally consistent. The
//!   damping c is a rate (1/s) and the spring scale K an acceleration (of the
//!   coordinate's unit per s²); a spring on coordinate i acts through the effective
//!   inertia μ_i = 1 / (e_iᵀ Θ M⁻¹ e_i) of that coordinate in the constrained
//!   system, P^j_i = μ_i a^j_i, and in extended control the self-motion part is
//!   mapped through the self-motion inertia M_v = DᵀMD (D = ∂q/∂v, the self-motion
//!   columns of H): P*_v = M_v⁻¹ Dᵀ(P^j − c M q̇). Scaling every mass by any factor
//!   leaves the closed loop unchanged, so the same defaults hold from 40 kg to 40 t.

use crate::dynamics::forces::LimitSpring;
use crate::model::Model;
use nalgebra::{DMatrix, DVector};

/// Which form of the null-space terms a controller applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum NullSpaceForm {
    /// Dimensionally consistent (independent of the machine's mass scale).
    #[default]
    Consistent,
    /// The paper's law as printed (§5.2): forces; Vᵀ(P^j − c M q̇) in P*_v.
    Paper,
}

/// Controller-side null-space / self-motion terms: P_o = P^j − c M q̇ (§5.2).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NullSpaceTerms {
    /// Joint-limit avoidance springs (controller-side, inside the structural limits).
    pub limits: Vec<LimitSpring>,
    /// Kinetic-energy coefficient c of −c M q̇ (the paper: 10; a rate, 1/s).
    pub kinetic_damping: f64,
    /// Form of the terms (default: dimensionally consistent).
    pub form: NullSpaceForm,
}

impl NullSpaceTerms {
    /// Avoidance springs for every limited coordinate of the model, `margin` inside
    /// its structural limits, with scale `k` and length `delta` (default form).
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
            form: NullSpaceForm::default(),
        }
    }

    /// The same terms in another form.
    pub fn with_form(mut self, form: NullSpaceForm) -> Self {
        self.form = form;
        self
    }
}

/// P_o = P^j − c M q̇ into `out` (paper §5.2). `mobility_diag(i)` is e_iᵀ Θ M⁻¹ e_i,
/// the constrained inverse inertia of coordinate i; it is read only in the
/// consistent form, where a spring's acceleration a^j_i becomes the force
/// a^j_i / (e_iᵀ Θ M⁻¹ e_i). With `damp = false` the −c M q̇ term is left out.
pub fn null_space_force(
    terms: &NullSpaceTerms,
    q: &[f64],
    qdot: &[f64],
    m: &DMatrix<f64>,
    damp: bool,
    mobility_diag: impl Fn(usize) -> f64,
    out: &mut DVector<f64>,
) {
    let k = q.len();
    let c = if damp { terms.kinetic_damping } else { 0.0 };
    for i in 0..k {
        let mut mq = 0.0;
        for j in 0..k {
            mq += m[(i, j)] * qdot[j];
        }
        out[i] = -c * mq;
    }
    for s in &terms.limits {
        let f = s.force(q[s.coord]);
        match terms.form {
            NullSpaceForm::Paper => out[s.coord] += f,
            NullSpaceForm::Consistent => {
                let w = mobility_diag(s.coord);
                if w > 0.0 && w.is_finite() && f != 0.0 {
                    out[s.coord] += f / w;
                }
            }
        }
    }
}
