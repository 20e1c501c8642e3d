//! Task-space controllers (§5.2–5.4): traditional constrained operational space
//! control (De Sapio, Khatib & Delp 2006; Eqs. 2.17–2.24, §5.2.1; [`osc`]) and
//! extended operational space control (Eq. 4.35, §5.2.2 and §5.4; [`eosc`]), with
//! hydraulic actuator saturation ([`saturation`]) and
//! controller-side joint-limit avoidance and the kinetic-energy term −c M q̇
//! ([`null_space`]).
//!
//! A controller maps the plant state (t, q, q̇) to a generalized force P^q that acts
//! on the actuated coordinates only. It reads the kinematic data and dynamics terms
//! the plant has already evaluated at (q, q̇), so nothing is computed twice.

pub mod eosc;
pub mod null_space;
pub mod osc;
pub mod reference;
pub mod saturation;

pub use eosc::{ExtendedOsc, SelfMotionReference};
pub use null_space::{NullSpaceForm, NullSpaceTerms};
pub use osc::TraditionalOsc;
pub use saturation::Saturated;

use crate::dynamics::Dynamics;
use crate::error::{Error, Result};
use crate::math::linalg::CholeskyWorkspace;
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
    #[allow(clippy::too_many_arguments)]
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
    fn after_step(&mut self, _model: &Model, _q: &[f64]) -> Result<bool> {
        Ok(false)
    }
    /// State of the last evaluation (for recording).
    fn state(&self) -> &ControlState;
    /// Per coordinate, the ratio (0, 1] by which the last command was scaled by
    /// actuator saturation ([`saturation`]); empty when nothing saturates.
    fn clamp_ratios(&self) -> &[f64] {
        &[]
    }
    /// Short name.
    fn name(&self) -> &'static str;
}

/// The task command P* = kp (z_d − z) + kd (ż_d − ż) + z̈_d (paper §5.2), with
/// z = s(q) and ż = s_q q̇; writes z into `z` and P* into the first m entries of
/// `p_star`.
#[allow(clippy::too_many_arguments)]
fn task_command(
    gains: &Gains,
    d: &Data,
    qdot: &[f64],
    z_d: &[f64],
    zdot_d: &[f64],
    zdd_d: &[f64],
    z: &mut [f64],
    p_star: &mut [f64],
) {
    let k = qdot.len();
    for i in 0..z.len() {
        z[i] = d.s[i];
        let zdot: f64 = (0..k).map(|j| d.s_q[(i, j)] * qdot[j]).sum();
        p_star[i] = gains.kp * (z_d[i] - d.s[i]) + gains.kd * (zdot_d[i] - zdot) + zdd_d[i];
    }
}

/// An error unless a reference has the dimension the model needs.
fn check_dim(what: &str, got: usize, want: usize, meaning: String) -> Result<()> {
    if got == want {
        return Ok(());
    }
    Err(Error::numerical(
        "controller",
        format!("{what} has {got} components but {meaning}"),
        vec![],
        None,
    ))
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
    crate::math::linalg::mat_mul_into(a, b, out);
}
