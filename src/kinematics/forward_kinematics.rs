//! Forward kinematics q = f(y) (Eqs. 4.4–4.7): Newton on Ω(q, y) = [Φ(q); r(q) − y] = 0,
//! warm-started from the last solution, with f'(y) = Ω_q⁻¹[0; I] (Eq. 4.20) and the
//! acceleration term K(y, ẏ) = −Ω_q⁻¹[Φ''[q̇, q̇]; r''[q̇, q̇]] (docs/equations.md, Eq. 4.22).
//!
//! The inputs are coordinates (y = q_I, I the input coordinates), so r_q is rows of
//! the identity and Ω_q x = [a; b] splits: x_I = b and A x_D = a − Φ_q[:, I] b, with
//! D the other (dependent) coordinates and A = Φ_q[:, D] the nc × nc block
//! (det Ω_q = ± det A: Ω_q is singular exactly when A is). Ω_q is factored through
//! A alone (`InputPartition`; the partition into independent and dependent
//! coordinates of Wehage & Haug, J. Mech. Des. 104(1), 1982), nc³/3 instead of k³/3.

use crate::error::{Error, Result};
use crate::math::linalg::{copy_small, LinalgError, LuWorkspace};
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
    lu: InputPartition,
    rhs: DVector<f64>,
    /// Newton iterations of the last solve.
    pub last_iterations: usize,
}

impl ForwardKinematics {
    /// A solver warm-started at `q0`.
    pub fn new(model: &Model, q0: &[f64]) -> Self {
        let k = model.nq();
        let mut lu = InputPartition::new(model);
        let _ = lu.lu.set_tolerance(ForwardOptions::default().singular_tol);
        ForwardKinematics {
            opts: ForwardOptions::default(),
            data: Data::new(model),
            q: DVector::from_column_slice(q0),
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
        if self.lu.lu.tolerance() != self.opts.singular_tol {
            self.lu
                .lu
                .set_tolerance(self.opts.singular_tol)
                .map_err(|e| {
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
            if self.lu.factor(&self.data.phi_q).is_err() {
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
        let (k, nc, n) = (model.nq(), model.nc(), model.ny());
        if out.shape() != (k, n) {
            return Err(Error::numerical(
                "forward kinematics",
                format!("f'(y) is {k} × {n}, the matrix given is {:?}", out.shape()),
                vec![],
                None,
            ));
        }
        debug_assert_eq!(self.lu.a.nrows(), nc);
        if k == 0 {
            return Ok(());
        }
        for (j, col) in out.as_mut_slice().chunks_exact_mut(k).enumerate() {
            self.lu
                .f_prime_column(j, col)
                .map_err(|_| self.singular_error(model, "f'(y)"))?;
        }
        Ok(())
    }

    /// q̇ = f'(y) ẏ (Eq. 4.20) into `qdot` at the last solution, and the
    /// second-order pass of [`ForwardKinematics::data`] along it (Φ''[q̇, q̇] and
    /// Φ_q q̇, with M, S and Q^A when the data uses generated terms): what
    /// [`ForwardKinematics::k_term_into`] does before K.
    ///
    /// # Errors
    /// Ω_q singular at the last solution (or no solution yet).
    pub fn qdot_into(
        &mut self,
        model: &Model,
        ydot: &[f64],
        qdot: &mut DVector<f64>,
    ) -> Result<()> {
        self.lu
            .velocity_into(ydot, qdot.as_mut_slice())
            .map_err(|_| self.singular_error(model, "q̇"))?;
        self.data
            .update_second_order(model, self.q.as_slice(), qdot.as_slice());
        Ok(())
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
        self.qdot_into(model, ydot, qdot)?;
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

/// Ω_q = [Φ_q; r_q] for inputs that are coordinates, factored through the block
/// A = Φ_q[:, D] of the dependent coordinates D (module docs).
#[derive(Debug, Clone)]
struct InputPartition {
    /// The input coordinates I, in the order of y.
    inputs: Vec<usize>,
    /// The other coordinates D, increasing (A's columns).
    dependent: Vec<usize>,
    /// A = Φ_q[:, D] (nc × nc), the matrix factored.
    a: DMatrix<f64>,
    /// Φ_q[:, I] at the factorisation (nc × n).
    phi_qi: DMatrix<f64>,
    /// LU of A (pivot threshold: [`ForwardOptions::singular_tol`] × max |A|).
    lu: LuWorkspace,
    /// Scratch: the input rows of a right-hand side.
    y: Vec<f64>,
    /// Whether the inputs are n distinct coordinates and D has nc (else Ω_q is
    /// singular: an input listed twice).
    square: bool,
}

impl InputPartition {
    fn new(model: &Model) -> Self {
        let (nc, n) = (model.nc(), model.ny());
        let (inputs, dependent, square) = model.input_partition();
        let d = dependent.len();
        InputPartition {
            inputs,
            dependent,
            a: DMatrix::zeros(nc, d),
            phi_qi: DMatrix::zeros(nc, n),
            lu: LuWorkspace::new(if square { nc } else { 0 }),
            y: vec![0.0; n],
            square,
        }
    }

    /// Factor Ω_q through A, from Φ_q (nc × k).
    fn factor(&mut self, phi_q: &DMatrix<f64>) -> Result<(), LinalgError> {
        if !self.square {
            return Err(LinalgError::Singular {
                pivot_index: 0,
                pivot: 0.0,
                threshold: 0.0,
            });
        }
        let nc = phi_q.nrows();
        let col = |c: usize| &phi_q.as_slice()[c * nc..(c + 1) * nc];
        // columns as slices (column-major), not strided views: this runs per step
        for (dst, &c) in self
            .a
            .as_mut_slice()
            .chunks_exact_mut(nc.max(1))
            .zip(&self.dependent)
        {
            copy_small(dst, col(c));
        }
        for (dst, &c) in self
            .phi_qi
            .as_mut_slice()
            .chunks_exact_mut(nc.max(1))
            .zip(&self.inputs)
        {
            copy_small(dst, col(c));
        }
        self.lu.factor(&self.a)
    }

    /// Ω_q x = b in place: `b` holds [a; y] (constraint rows, then input rows) and
    /// receives x by coordinate.
    fn solve_in_place(&mut self, b: &mut [f64]) -> Result<(), LinalgError> {
        let nc = self.a.nrows();
        // the input rows are overwritten by the solution: keep y (no allocation:
        // the scratch is taken out and put back)
        let mut y = std::mem::take(&mut self.y);
        y.copy_from_slice(&b[nc..]);
        let solved = self.solve_with_inputs(&y, b);
        self.y = y;
        solved
    }

    /// x = Ω_q⁻¹ [0; ẏ] = f'(y) ẏ into `x` (k entries by coordinate): x_I = ẏ and
    /// A x_D = −Φ_q[:, I] ẏ, [`InputPartition::solve_in_place`] with no constraint
    /// rows and without its scratch copy.
    fn velocity_into(&self, ydot: &[f64], x: &mut [f64]) -> Result<(), LinalgError> {
        let nc = self.a.nrows();
        x[..nc].fill(0.0);
        self.solve_with_inputs(ydot, x)
    }

    /// Ω_q x = [a; y] with a in `x[..nc]` on entry: x_I = y and
    /// A x_D = a − Φ_q[:, I] y, x by coordinate.
    fn solve_with_inputs(&self, y: &[f64], x: &mut [f64]) -> Result<(), LinalgError> {
        let nc = self.a.nrows();
        // a − Φ_q[:, I] y in place in x[..nc] (column-major: one column per input)
        if nc > 0 {
            let a = &mut x[..nc];
            for (col, &yj) in self.phi_qi.as_slice().chunks_exact(nc).zip(y) {
                if yj != 0.0 {
                    for (ai, &p) in a.iter_mut().zip(col) {
                        *ai -= p * yj;
                    }
                }
            }
        }
        self.lu.solve_in_place(&mut x[..nc])?;
        self.scatter_dependent(x);
        for (&c, &yj) in self.inputs.iter().zip(y) {
            x[c] = yj;
        }
        Ok(())
    }

    /// Column j of f'(y) = Ω_q⁻¹[0; I_n] into `col` (k entries): the solve of
    /// [`InputPartition::solve_in_place`] for y = e_j, x_D = −A⁻¹ Φ_q[:, I_j], without
    /// its scratch.
    fn f_prime_column(&self, j: usize, col: &mut [f64]) -> Result<(), LinalgError> {
        let nc = self.a.nrows();
        let p = &self.phi_qi.as_slice()[j * nc..(j + 1) * nc];
        for (x, &pj) in col[..nc].iter_mut().zip(p) {
            *x = 0.0 - pj;
        }
        self.lu.solve_in_place(&mut col[..nc])?;
        self.scatter_dependent(col);
        for &c in &self.inputs {
            col[c] = 0.0;
        }
        col[self.inputs[j]] = 1.0;
        Ok(())
    }

    /// x_D from b[..nc] to the dependent coordinates' places (D increasing: from
    /// the last down, each target at or after its source); the input places are
    /// left for the caller.
    fn scatter_dependent(&self, b: &mut [f64]) {
        for (i, &c) in self.dependent.iter().enumerate().rev() {
            b[c] = b[i];
        }
    }
}
