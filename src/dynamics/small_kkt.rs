//! The augmented (KKT) system [M Φ_qᵀ; Φ_q 0] [x; λ] = [f; g] of a small machine,
//! solved by Gaussian elimination with partial pivoting on flat row-major storage
//! (Golub & Van Loan, *Matrix Computations*, 4th ed., Alg. 3.4.1).
//!
//! For k + nc up to about a dozen this is cheaper than the structured solve of
//! [`super::constrained`] (no augmentation ρΦ_qᵀΦ_q, Schur complement or
//! refinement step), and it needs no positive definiteness of M: a singular M (the
//! loader's massless cylinder) with a regular constrained problem is solved as is.
//! Partial pivoting is backward stable here; the result equals the dense LU oracle
//! [`super::constrained::ConstrainedSolve::solve_dense`] to rounding.

use crate::math::linalg::{LinalgError, DEFAULT_PIVOT_TOLERANCE};
use nalgebra::{DMatrix, DVector};

/// Preallocated storage for one size (k coordinates, nc constraints).
#[derive(Debug, Clone)]
pub(crate) struct SmallKkt {
    k: usize,
    nc: usize,
    /// The augmented matrix, row-major (k + nc)².
    a: Vec<f64>,
    /// The right-hand side, then the solution.
    b: Vec<f64>,
}

impl SmallKkt {
    /// For k coordinates and nc constraints.
    pub(crate) fn new(k: usize, nc: usize) -> Self {
        let n = k + nc;
        SmallKkt {
            k,
            nc,
            a: vec![0.0; n * n],
            b: vec![0.0; n],
        }
    }

    /// Fill the augmented matrix and right-hand side from M (k × k), Φ_q (nc × k),
    /// f and g.
    fn fill(&mut self, m: &DMatrix<f64>, phi_q: &DMatrix<f64>, f: &DVector<f64>, g: &DVector<f64>) {
        let (k, nc) = (self.k, self.nc);
        let n = k + nc;
        let (ms, ps) = (m.as_slice(), phi_q.as_slice());
        for i in 0..k {
            let row = &mut self.a[i * n..(i + 1) * n];
            for j in 0..k {
                row[j] = ms[j * k + i];
            }
            row[k..].copy_from_slice(&ps[i * nc..(i + 1) * nc]);
            self.b[i] = f[i];
        }
        for r in 0..nc {
            let row = &mut self.a[(k + r) * n..(k + r + 1) * n];
            for j in 0..k {
                row[j] = ps[j * nc + r];
            }
            row[k..].fill(0.0);
            self.b[k + r] = g[r];
        }
    }

    /// x and λ: elimination with row interchanges, then back substitution. Fails,
    /// as the dense LU does, when a pivot is below the relative threshold
    /// [`DEFAULT_PIVOT_TOLERANCE`] × max |a_ij|.
    pub(crate) fn solve(
        &mut self,
        m: &DMatrix<f64>,
        phi_q: &DMatrix<f64>,
        f: &DVector<f64>,
        g: &DVector<f64>,
        x: &mut [f64],
        lambda: &mut [f64],
    ) -> Result<(), LinalgError> {
        self.fill(m, phi_q, f, g);
        let n = self.k + self.nc;
        let (a, b) = (&mut self.a, &mut self.b);
        let threshold = DEFAULT_PIVOT_TOLERANCE * a.iter().fold(0.0_f64, |s, v| s.max(v.abs()));
        for c in 0..n {
            let p = (c..n)
                .max_by(|&i, &j| a[i * n + c].abs().total_cmp(&a[j * n + c].abs()))
                .unwrap_or(c);
            let pivot = a[p * n + c];
            if pivot.is_nan() || pivot.abs() <= threshold {
                return Err(LinalgError::Singular {
                    pivot_index: c,
                    pivot,
                    threshold,
                });
            }
            if p != c {
                for j in 0..n {
                    a.swap(c * n + j, p * n + j);
                }
                b.swap(c, p);
            }
            let inv = 1.0 / pivot;
            for i in (c + 1)..n {
                let factor = a[i * n + c] * inv;
                if factor != 0.0 {
                    for j in (c + 1)..n {
                        a[i * n + j] -= factor * a[c * n + j];
                    }
                    b[i] -= factor * b[c];
                }
            }
        }
        for c in (0..n).rev() {
            let mut s = b[c];
            for j in (c + 1)..n {
                s -= a[c * n + j] * b[j];
            }
            b[c] = s / a[c * n + c];
        }
        x.copy_from_slice(&b[..self.k]);
        lambda.copy_from_slice(&b[self.k..]);
        Ok(())
    }
}
