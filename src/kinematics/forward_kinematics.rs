//! Forward kinematics q = f(y) (Eqs. 4.4–4.7): Newton on Ω(q, y) = [Φ(q); r(q) − y] = 0,
//! warm-started from the last solution, with f'(y) = Ω_q⁻¹[0; I] (Eq. 4.20) and the
//! acceleration term K(y, ẏ) = −Ω_q⁻¹[Φ''[q̇, q̇]; r''[q̇, q̇]] (docs/equations.md, Eq. 4.22).

use crate::error::{Error, Result};
use crate::math::linalg::LuWorkspace;
use crate::model::data::Data;
use crate::model::Model;
use nalgebra::{DMatrix, DVector};

/// Options of forward kinematics.
#[derive(Debug, Clone, Copy)]
pub struct ForwardOptions {
    /// Converged when |Ω| ≤ tol.
    pub tol: f64,
    /// Maximum Newton iterations.
    pub max_iter: usize,
    /// Smallest acceptable |pivot| / max |Ω_q| in the LU of Ω_q: below it the
    /// configuration is reported as singular (|Ω_q| = 0, Eq. 4.10).
    pub singular_tol: f64,
    /// Fill the body Jacobians J_v, J_ω of [`ForwardKinematics::data`] (default
    /// true). Only proximity forces read them; the input-space ODE switches them
    /// off when its forces do not.
    pub body_jacobians: bool,
}

impl Default for ForwardOptions {
    fn default() -> Self {
        ForwardOptions {
            tol: 1e-12,
            max_iter: 25,
            singular_tol: 1e-9,
            body_jacobians: true,
        }
    }
}

/// Preallocated solver for q = f(y).
#[derive(Debug, Clone)]
pub struct ForwardKinematics {
    /// Options.
    pub opts: ForwardOptions,
    /// Kinematic data at the last solution (Jacobians up to date).
    pub data: Data,
    /// Current configuration (the warm start of the next solve).
    pub q: DVector<f64>,
    omega_q: DMatrix<f64>,
    lu: LuWorkspace,
    rhs: DVector<f64>,
    /// Newton iterations of the last solve.
    pub last_iterations: usize,
}

impl ForwardKinematics {
    /// A solver warm-started at `q0`.
    pub fn new(model: &Model, q0: &[f64]) -> Self {
        let k = model.nq();
        let mut lu = LuWorkspace::new(k);
        let _ = lu.set_tolerance(ForwardOptions::default().singular_tol);
        ForwardKinematics {
            opts: ForwardOptions::default(),
            data: Data::new(model),
            q: DVector::from_column_slice(q0),
            omega_q: DMatrix::zeros(k, k),
            lu,
            rhs: DVector::zeros(k),
            last_iterations: 0,
        }
    }

    fn singular_error(&self, model: &Model, what: &str) -> Error {
        Error::numerical(
            "forward kinematics",
            format!("Ω_q = [Φ_q; r_q] is singular ({what}): the inputs do not determine the configuration here (the configuration is not in the regular set C, Eq. 4.10)"),
            model.named_configuration(self.q.as_slice()),
            Some("keep the inputs away from this configuration (e.g. a cylinder aligned with the link it drives); see `compound::kinematics::singularity::regularity`".into()),
        )
    }

    /// Solve Ω(q, y) = 0 from the current warm start. On success `self.q` is f(y)
    /// and `self.data` holds Jacobians at it (Φ_q, r_q, s_q, and the body
    /// Jacobians if [`ForwardOptions::body_jacobians`]); returns the Newton iterations used.
    pub fn solve(&mut self, model: &Model, y: &[f64]) -> Result<usize> {
        if self.lu.tolerance() != self.opts.singular_tol {
            self.lu.set_tolerance(self.opts.singular_tol).map_err(|e| {
                Error::numerical(
                    "forward kinematics",
                    e.to_string(),
                    vec![],
                    Some("singular_tol must be positive and finite".into()),
                )
            })?;
        }
        let nc = model.nc();
        let n = model.ny();
        for it in 0..=self.opts.max_iter {
            if self.opts.body_jacobians {
                self.data.update_jacobians(model, self.q.as_slice());
            } else {
                self.data
                    .update_kinematic_jacobians(model, self.q.as_slice());
            }
            for i in 0..nc {
                self.rhs[i] = -self.data.phi[i];
            }
            for i in 0..n {
                self.rhs[nc + i] = y[i] - self.data.r[i];
            }
            let res = self.rhs.norm();
            if !res.is_finite() {
                return Err(Error::numerical(
                    "forward kinematics",
                    "the residual is not finite",
                    model.named_configuration(self.q.as_slice()),
                    None,
                ));
            }
            self.data.omega_q_into(&mut self.omega_q);
            if self.lu.factor(&self.omega_q).is_err() {
                return Err(self.singular_error(model, "LU pivot below tolerance"));
            }
            if res <= self.opts.tol {
                self.last_iterations = it;
                return Ok(it);
            }
            if it == self.opts.max_iter {
                break;
            }
            if self.lu.solve_in_place(self.rhs.as_mut_slice()).is_err() {
                return Err(self.singular_error(model, "solve failed"));
            }
            self.q += &self.rhs;
        }
        Err(Error::numerical(
            "forward kinematics",
            format!("Newton did not converge in {} iterations for y = {:?}", self.opts.max_iter, y),
            model.named_configuration(self.q.as_slice()),
            Some("the input may be unreachable, or the step from the last solution too large: take smaller steps in y".into()),
        ))
    }

    /// f'(y) = Ω_q⁻¹ [0; I_n] (k × n) at the last solution, into `out`.
    pub fn f_prime_into(&self, model: &Model, out: &mut DMatrix<f64>) -> Result<()> {
        let nc = model.nc();
        out.fill(0.0);
        for i in 0..model.ny() {
            out[(nc + i, i)] = 1.0;
        }
        self.lu
            .solve_matrix_in_place(out)
            .map_err(|_| self.singular_error(model, "f'(y)"))
    }

    /// K(y, ẏ) = −Ω_q⁻¹ [Φ''[q̇, q̇]; r''[q̇, q̇]] with q̇ = f'(y) ẏ (docs/equations.md), into `out`;
    /// `qdot` receives q̇. Uses the factorisation of the last solve.
    pub fn k_term_into(
        &mut self,
        model: &Model,
        ydot: &[f64],
        qdot: &mut DVector<f64>,
        out: &mut DVector<f64>,
    ) -> Result<()> {
        let nc = model.nc();
        qdot.fill(0.0);
        for i in 0..model.ny() {
            qdot[nc + i] = ydot[i];
        }
        self.lu
            .solve_in_place(qdot.as_mut_slice())
            .map_err(|_| self.singular_error(model, "q̇"))?;
        self.data
            .update_second_order(model, self.q.as_slice(), qdot.as_slice());
        for i in 0..nc {
            out[i] = -self.data.phi_dd[i];
        }
        for i in 0..model.ny() {
            out[nc + i] = -self.data.r_dd[i];
        }
        self.lu
            .solve_in_place(out.as_mut_slice())
            .map_err(|_| self.singular_error(model, "K"))
    }
}
