//! The constrained solve of the Baumgarte DAE: [M Φ_qᵀ; Φ_q 0] [q̈; λ] = [f; g]
//! without a dense LU of the augmented matrix.
//!
//! M may be singular (the rows of actuator lengths such as the loader's q3 are
//! zero, an Euler-parameter block has no radial inertia) while the constrained
//! problem is regular: M positive definite on ker Φ_q and Φ_q of full row rank.
//! Then M̃ = M + ρ Φ_qᵀ Φ_q is positive definite for every ρ > 0, and because
//! Φ_q q̈ = g, the system with M̃ and f̃ = f + ρ Φ_qᵀ g has the same solution
//! (augmented-Lagrangian form; Golub & Greif, "On solving block-structured
//! indefinite linear systems", SIAM J. Sci. Comput. 24(6), 2003, §2). So:
//!
//! ```text
//! M̃ = L Lᵀ (Cholesky, once)      Y = M̃⁻¹ Φ_qᵀ      C = Φ_q Y (nc × nc, SPD)
//! q̈₀ = M̃⁻¹ f̃      λ = C⁻¹ (Φ_q q̈₀ − g)      q̈ = q̈₀ − Y λ
//! ```
//!
//! ρ = max_i M_ii / max_j (Φ_qᵀΦ_q)_jj makes the added term as large as the inertia,
//! so the scaling holds for a 40 kg and a 40 t machine alike. Should either
//! Cholesky factorisation fail (M̃ not numerically positive definite), the solve
//! falls back to the LU factorisation of the full augmented matrix, so that
//! every problem the dense solve accepted is still solved.

use crate::math::linalg::{CholeskyWorkspace, LinalgError, LuWorkspace};
use nalgebra::{DMatrix, DVector};

/// Preallocated workspace of the constrained solve (see the module docs).
#[derive(Debug, Clone)]
pub struct ConstrainedSolve {
    m_aug: DMatrix<f64>,
    chol: CholeskyWorkspace,
    y: DMatrix<f64>,
    schur: DMatrix<f64>,
    chol_c: CholeskyWorkspace,
    rhs: DVector<f64>,
    res: DVector<f64>,
    res_c: DVector<f64>,
    dx: DVector<f64>,
    dl: DVector<f64>,
    rho: f64,
    kkt: DMatrix<f64>,
    lu: LuWorkspace,
    kkt_rhs: DVector<f64>,
    /// Whether the last solve fell back to the LU of the augmented matrix.
    pub used_fallback: bool,
}

impl ConstrainedSolve {
    /// For k coordinates and nc constraints.
    pub fn new(k: usize, nc: usize) -> Self {
        ConstrainedSolve {
            m_aug: DMatrix::zeros(k, k),
            chol: CholeskyWorkspace::new(k),
            y: DMatrix::zeros(k, nc),
            schur: DMatrix::zeros(nc, nc),
            chol_c: CholeskyWorkspace::new(nc),
            rhs: DVector::zeros(k),
            res: DVector::zeros(k),
            res_c: DVector::zeros(nc),
            dx: DVector::zeros(k),
            dl: DVector::zeros(nc),
            rho: 0.0,
            kkt: DMatrix::zeros(k + nc, k + nc),
            lu: LuWorkspace::new(k + nc),
            kkt_rhs: DVector::zeros(k + nc),
            used_fallback: false,
        }
    }

    /// Solve [M Φᵀ; Φ 0] [x; λ] = [f; g]: x into `x` (length k), λ into `lambda`.
    /// The error is that of the LU of the augmented matrix when it is singular.
    pub fn solve(
        &mut self,
        m: &DMatrix<f64>,
        phi_q: &DMatrix<f64>,
        f: &DVector<f64>,
        g: &DVector<f64>,
        x: &mut [f64],
        lambda: &mut DVector<f64>,
    ) -> Result<(), LinalgError> {
        self.used_fallback = false;
        if self.solve_augmented(m, phi_q, f, g, x, lambda).is_ok() {
            return Ok(());
        }
        self.used_fallback = true;
        self.solve_dense(m, phi_q, f, g, x, lambda)
    }

    /// The augmented-Lagrangian Cholesky / Schur-complement path: factor, solve,
    /// then one step of iterative refinement with the same factors (the
    /// augmentation costs digits when M is large against Φ_q; refinement gives them
    /// back for O(k²) work).
    fn solve_augmented(
        &mut self,
        m: &DMatrix<f64>,
        phi_q: &DMatrix<f64>,
        f: &DVector<f64>,
        g: &DVector<f64>,
        x: &mut [f64],
        lambda: &mut DVector<f64>,
    ) -> Result<(), LinalgError> {
        self.factor_augmented(m, phi_q)?;
        self.apply(phi_q, f.as_slice(), g.as_slice(), x, lambda.as_mut_slice());
        let (nc, k) = phi_q.shape();
        // residuals r1 = f − M x − Φᵀλ, r2 = g − Φ x
        for i in 0..k {
            let mut v = f[i];
            for j in 0..k {
                v -= m[(i, j)] * x[j];
            }
            for r in 0..nc {
                v -= phi_q[(r, i)] * lambda[r];
            }
            self.res[i] = v;
        }
        for r in 0..nc {
            self.res_c[r] = g[r] - (0..k).map(|j| phi_q[(r, j)] * x[j]).sum::<f64>();
        }
        let (res, res_c) = (
            std::mem::take(&mut self.res),
            std::mem::take(&mut self.res_c),
        );
        let (mut dx, mut dl) = (std::mem::take(&mut self.dx), std::mem::take(&mut self.dl));
        self.apply(
            phi_q,
            res.as_slice(),
            res_c.as_slice(),
            dx.as_mut_slice(),
            dl.as_mut_slice(),
        );
        for (xi, d) in x.iter_mut().zip(dx.iter()) {
            *xi += d;
        }
        for (l, d) in lambda.iter_mut().zip(dl.iter()) {
            *l += d;
        }
        (self.res, self.res_c, self.dx, self.dl) = (res, res_c, dx, dl);
        Ok(())
    }

    /// Factor M̃ = M + ρΦ_qᵀΦ_q, Y = M̃⁻¹Φ_qᵀ and C = Φ_q Y.
    fn factor_augmented(
        &mut self,
        m: &DMatrix<f64>,
        phi_q: &DMatrix<f64>,
    ) -> Result<(), LinalgError> {
        let (nc, k) = phi_q.shape();
        let max_m = (0..k).fold(0.0_f64, |a, i| a.max(m[(i, i)]));
        let max_p = (0..k).fold(0.0_f64, |a, j| {
            a.max((0..nc).map(|r| phi_q[(r, j)] * phi_q[(r, j)]).sum::<f64>())
        });
        self.rho = if max_p > 0.0 {
            max_m.max(1e-300) / max_p
        } else {
            0.0
        };
        for j in 0..k {
            for i in j..k {
                let mut v = m[(i, j)];
                for r in 0..nc {
                    v += self.rho * phi_q[(r, i)] * phi_q[(r, j)];
                }
                self.m_aug[(i, j)] = v;
                self.m_aug[(j, i)] = v;
            }
        }
        self.chol.factor(&self.m_aug)?;
        if nc == 0 {
            return Ok(());
        }
        self.y.tr_copy_from(phi_q);
        self.chol.solve_matrix_in_place(&mut self.y)?;
        for a in 0..nc {
            for b in 0..=a {
                let v = (0..k).map(|i| phi_q[(a, i)] * self.y[(i, b)]).sum();
                self.schur[(a, b)] = v;
                self.schur[(b, a)] = v;
            }
        }
        self.chol_c.factor(&self.schur)
    }

    /// With the factors of [`ConstrainedSolve::factor_augmented`]: x and λ for the
    /// right-hand side (f, g).
    fn apply(
        &mut self,
        phi_q: &DMatrix<f64>,
        f: &[f64],
        g: &[f64],
        x: &mut [f64],
        lambda: &mut [f64],
    ) {
        let (nc, k) = phi_q.shape();
        for j in 0..k {
            let mut v = f[j];
            for r in 0..nc {
                v += self.rho * phi_q[(r, j)] * g[r];
            }
            self.rhs[j] = v;
        }
        self.chol.solve_factored(self.rhs.as_mut_slice());
        for a in 0..nc {
            lambda[a] = (0..k).map(|i| phi_q[(a, i)] * self.rhs[i]).sum::<f64>() - g[a];
        }
        if nc > 0 {
            self.chol_c.solve_factored(lambda);
        }
        for (i, xi) in x.iter_mut().enumerate() {
            *xi = self.rhs[i] - (0..nc).map(|a| self.y[(i, a)] * lambda[a]).sum::<f64>();
        }
    }

    /// The dense LU of the augmented matrix (fallback, and the test oracle).
    pub fn solve_dense(
        &mut self,
        m: &DMatrix<f64>,
        phi_q: &DMatrix<f64>,
        f: &DVector<f64>,
        g: &DVector<f64>,
        x: &mut [f64],
        lambda: &mut DVector<f64>,
    ) -> Result<(), LinalgError> {
        let (nc, k) = phi_q.shape();
        self.kkt.fill(0.0);
        self.kkt.view_mut((0, 0), (k, k)).copy_from(m);
        for r in 0..nc {
            for j in 0..k {
                let v = phi_q[(r, j)];
                self.kkt[(k + r, j)] = v;
                self.kkt[(j, k + r)] = v;
            }
            self.kkt_rhs[k + r] = g[r];
        }
        self.kkt_rhs.rows_mut(0, k).copy_from(f);
        self.lu.factor(&self.kkt)?;
        self.lu.solve_in_place(self.kkt_rhs.as_mut_slice())?;
        x.copy_from_slice(&self.kkt_rhs.as_slice()[..k]);
        for r in 0..nc {
            lambda[r] = self.kkt_rhs[k + r];
        }
        Ok(())
    }
}
