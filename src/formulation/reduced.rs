//! The reduced equations of motion Tᵀ M T ẍ = Tᵀ (S + Q^A + P − M c) shared by the
//! input-space and operational-space ODEs.

use crate::dynamics::Dynamics;
use crate::math::linalg::{CholeskyWorkspace, LinalgError};
use nalgebra::{DMatrix, DVector};

/// The reduced equations of motion shared by the input-space (4.23) and
/// operational-space (4.35) ODEs: with T the k × n velocity map (f' or H) and c the
/// velocity-product acceleration (K or E), q̇ = T ẋ, q̈ = T ẍ + c and
/// Tᵀ M T ẍ = Tᵀ (S + Q^A + P − M c). Preallocated scratch; no allocation.
#[derive(Debug, Clone)]
pub(crate) struct ReducedEquations {
    g: DVector<f64>,
    mt: DMatrix<f64>,
    mbar: DMatrix<f64>,
    pub(crate) rhs: DVector<f64>,
    chol: CholeskyWorkspace,
}

impl ReducedEquations {
    pub(crate) fn new(k: usize, n: usize) -> Self {
        ReducedEquations {
            g: DVector::zeros(k),
            mt: DMatrix::zeros(k, n),
            mbar: DMatrix::zeros(n, n),
            rhs: DVector::zeros(n),
            chol: CholeskyWorkspace::new(n),
        }
    }

    /// Solve for ẍ (left in `self.rhs`); the factorisation's error if Tᵀ M T is not
    /// positive definite.
    pub(crate) fn solve(
        &mut self,
        dynamics: &Dynamics,
        p: &DVector<f64>,
        t: &DMatrix<f64>,
        c: &DVector<f64>,
    ) -> Result<(), LinalgError> {
        let (k, n) = t.shape();
        for i in 0..k {
            let mut mc = 0.0;
            for j in 0..k {
                mc += dynamics.m[(i, j)] * c[j];
            }
            self.g[i] = dynamics.velocity_product[i] + dynamics.qa[i] + p[i] - mc;
        }
        for i in 0..k {
            for col in 0..n {
                let mut v = 0.0;
                for j in 0..k {
                    v += dynamics.m[(i, j)] * t[(j, col)];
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
        self.chol.factor(&self.mbar)?;
        self.chol.solve_in_place(self.rhs.as_mut_slice())
    }
}
