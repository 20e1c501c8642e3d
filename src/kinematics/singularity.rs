//! The regular set C (Eq. 4.10), singularity classification, and path following
//! with detection of the approach to a singular set (§4.1.2–4.1.4).
//!
//! A configuration is regular when Φ_q has full row rank, Ω_q = [Φ_q; r_q] is
//! nonsingular (the inputs determine the configuration: no *input* or actuator
//! singularity) and Λ_q = [Φ_q; s_q] has rank k − (n − m) (no *task* singularity).
//! Along a path the smallest singular value of the matrix that path depends on is
//! monitored — Ω_q for forward kinematics ([`forward_path`], input singularities),
//! Λ_q for inverse kinematics ([`inverse_path`], task singularities) — and the path
//! stops with an error before Newton diverges or jumps branches. A suspected branch
//! jump (a Newton correction much larger than the predicted step) is reported the
//! same way. Constraint singularities (Φ_q losing rank) are classified by
//! [`regularity`] at a configuration.

use crate::analysis::check::min_singular_value;
use crate::error::{Error, Result};
use crate::kinematics::forward_kinematics::ForwardKinematics;
use crate::model::data::Data;
use crate::model::Model;
use nalgebra::DMatrix;

/// Which condition of Eq. (4.10) fails.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SingularityKind {
    /// Φ_q loses row rank: the constraints are dependent (a constraint singularity).
    Constraint,
    /// Ω_q is singular: the inputs do not determine the configuration (|Ω_q| = 0).
    Input,
    /// Λ_q loses rank: the outputs are dependent on the manifold (a task singularity).
    Task,
}

impl SingularityKind {
    /// A description for messages.
    pub fn describe(self) -> &'static str {
        match self {
            SingularityKind::Constraint => "Φ_q loses rank (dependent constraints)",
            SingularityKind::Input => {
                "Ω_q = [Φ_q; r_q] is singular (the inputs do not determine the configuration)"
            }
            SingularityKind::Task => {
                "Λ_q = [Φ_q; s_q] loses rank (the outputs are dependent: task singularity)"
            }
        }
    }
}

/// Regularity of one configuration.
#[derive(Debug, Clone)]
pub struct Regularity {
    /// σ_min(Φ_q).
    pub sigma_phi_q: f64,
    /// σ_min(Ω_q).
    pub sigma_omega_q: f64,
    /// σ_min(Λ_q) (the (k − n + m)-th singular value).
    pub sigma_lambda_q: f64,
    /// |Φ(q)|.
    pub residual: f64,
    /// Failing conditions at the tolerance used.
    pub failing: Vec<SingularityKind>,
}

impl Regularity {
    /// Whether q lies in the regular set C at the tolerance used.
    pub fn is_regular(&self) -> bool {
        self.failing.is_empty()
    }
}

/// Classify configuration q: a singular value below `tol` fails its condition.
pub fn regularity(model: &Model, q: &[f64], tol: f64) -> Regularity {
    let mut d = Data::new(model);
    d.update_jacobians(model, q);
    let (k, nc, m) = (model.nq(), model.nc(), model.nz());
    let mut om = DMatrix::zeros(k, k);
    d.omega_q_into(&mut om);
    let mut la = DMatrix::zeros(nc + m, k);
    d.lambda_q_into(&mut la);
    let sp = min_singular_value(&d.phi_q);
    let so = min_singular_value(&om);
    let sl = min_singular_value(&la);
    let mut failing = Vec::new();
    if sp < tol {
        failing.push(SingularityKind::Constraint);
    }
    if so < tol {
        failing.push(SingularityKind::Input);
    }
    if sl < tol {
        failing.push(SingularityKind::Task);
    }
    Regularity {
        sigma_phi_q: sp,
        sigma_omega_q: so,
        sigma_lambda_q: sl,
        residual: d.phi.norm(),
        failing,
    }
}

/// Singular-set monitoring along a path.
#[derive(Debug, Clone, Copy)]
pub struct PathGuard {
    /// Stop when a monitored smallest singular value falls below this fraction of
    /// its value at the start of the path.
    pub relative: f64,
    /// ... or below this absolute value.
    pub absolute: f64,
    /// Stop when Newton's correction exceeds this multiple of the predicted step
    /// (a sign of a jump to another branch).
    pub max_correction_ratio: f64,
}

impl Default for PathGuard {
    fn default() -> Self {
        PathGuard {
            relative: 0.05,
            absolute: 1e-6,
            max_correction_ratio: 0.5,
        }
    }
}

/// The approach to a singular set, detected along a path.
pub fn singular_approach_error(
    model: &Model,
    what: &str,
    kind: SingularityKind,
    step: usize,
    sigma: f64,
    sigma0: f64,
    q: &[f64],
) -> Error {
    Error::numerical(
        what,
        format!(
            "approaching a singular configuration at path step {step}: {} — smallest singular value {sigma:.3e} (it was {sigma0:.3e} at the start of the path); stopped before Newton diverges or jumps to another assembly branch",
            kind.describe()
        ),
        model.named_configuration(q),
        Some("this configuration is on the boundary of a singularity-free assembly component (Eq. 4.10); reroute the path or choose other inputs/outputs".into()),
    )
}

/// Follow forward kinematics q = f(y) along a sequence of inputs from the assembled
/// configuration `q0`, with the tangent predictor q ← q + f'(y)Δy and singular-set
/// monitoring of Ω_q. Returns the configurations (one per y).
pub fn forward_path(
    model: &Model,
    q0: &[f64],
    ys: &[Vec<f64>],
    guard: &PathGuard,
) -> Result<Vec<Vec<f64>>> {
    let k = model.nq();
    let n = model.ny();
    let mut fk = ForwardKinematics::new(model, q0);
    let mut out = Vec::with_capacity(ys.len());
    let mut om = DMatrix::zeros(k, k);
    let mut fp = DMatrix::zeros(k, n);
    let mut sigma0 = None;
    let mut y_prev: Option<Vec<f64>> = None;
    for (step, y) in ys.iter().enumerate() {
        // predictor
        let mut predicted = fk.q.clone();
        if let Some(yp) = &y_prev {
            fk.f_prime_into(model, &mut fp)?;
            let dy = nalgebra::DVector::from_iterator(n, y.iter().zip(yp).map(|(a, b)| a - b));
            predicted += &fp * &dy;
            let pred_len = (&predicted - &fk.q).norm();
            let last_good = fk.q.clone();
            fk.q.copy_from(&predicted);
            if let Err(e) = fk.solve(model, y) {
                let s = min_singular_value(&om);
                let s0 = sigma0.unwrap_or(s);
                // Newton failed: if Ω_q was degrading, this is the fold of a singular set.
                return Err(if s < 0.5 * s0 {
                    singular_approach_error(
                        model,
                        "forward kinematics",
                        SingularityKind::Input,
                        step,
                        s,
                        s0,
                        last_good.as_slice(),
                    )
                } else {
                    e
                });
            }
            let corr = (&fk.q - &predicted).norm();
            if corr > guard.max_correction_ratio * pred_len.max(1e-300) && corr > 1e-8 {
                fk.data.omega_q_into(&mut om);
                let s = min_singular_value(&om);
                return Err(singular_approach_error(
                    model,
                    "forward kinematics",
                    SingularityKind::Input,
                    step,
                    s,
                    sigma0.unwrap_or(s),
                    fk.q.as_slice(),
                ));
            }
        } else {
            fk.solve(model, y)?;
        }
        fk.data.omega_q_into(&mut om);
        let s = min_singular_value(&om);
        let s0 = *sigma0.get_or_insert(s);
        if s < guard.relative * s0 || s < guard.absolute {
            return Err(singular_approach_error(
                model,
                "forward kinematics",
                SingularityKind::Input,
                step,
                s,
                s0,
                fk.q.as_slice(),
            ));
        }
        out.push(fk.q.iter().copied().collect());
        y_prev = Some(y.clone());
    }
    Ok(out)
}

/// Follow inverse kinematics q = g(z, v) along a sequence of operational
/// coordinates (z and v on the first chart, v = V₀ᵀq) from the assembled `q0`,
/// monitoring the smallest singular value of Λ_q = [Φ_q; s_q] (task singularities:
/// the outputs become dependent, e.g. a four-bar's rocker at its extreme).
/// Returns the configurations.
pub fn inverse_path(
    model: &Model,
    q0: &[f64],
    zs: &[Vec<f64>],
    vs: &[Vec<f64>],
    guard: &PathGuard,
) -> Result<Vec<Vec<f64>>> {
    let chart = crate::kinematics::chart::Chart::new(model, q0)?;
    let mut ev = crate::kinematics::chart::ChartEvaluator::new(model, &chart);
    let (k, nc, m) = (model.nq(), model.nc(), model.nz());
    let mut la = DMatrix::zeros(nc + m, k);
    let mut sigma0 = None;
    let mut out = Vec::with_capacity(zs.len());
    for (step, (z, v)) in zs.iter().zip(vs).enumerate() {
        let last_good: Vec<f64> = ev.q.iter().copied().collect();
        if let Err(e) = ev.solve(model, &chart, z, v) {
            let s = min_singular_value(&la);
            let s0 = sigma0.unwrap_or(s);
            return Err(if s < 0.5 * s0 {
                singular_approach_error(
                    model,
                    "inverse kinematics",
                    SingularityKind::Task,
                    step,
                    s,
                    s0,
                    &last_good,
                )
            } else {
                e
            });
        }
        ev.data.lambda_q_into(&mut la);
        let s = min_singular_value(&la);
        let s0 = *sigma0.get_or_insert(s);
        if s < guard.relative * s0 || s < guard.absolute {
            return Err(singular_approach_error(
                model,
                "inverse kinematics",
                SingularityKind::Task,
                step,
                s,
                s0,
                ev.q.as_slice(),
            ));
        }
        out.push(ev.q.iter().copied().collect());
    }
    Ok(out)
}
