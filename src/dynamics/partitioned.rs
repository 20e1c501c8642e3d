//! The constrained system [M Φ_qᵀ; Φ_q 0] [q̈; λ] = [f; g] of a small machine by
//! coordinate partitioning (Wehage & Haug, "Generalized coordinate partitioning for
//! dimension reduction in analysis of constrained dynamic systems", J. Mech. Des.
//! 104(1), 1982; the null-space method of Nocedal & Wright, *Numerical
//! Optimization*, 2nd ed., §16.2).
//!
//! The inputs I are the independent coordinates and the others, D, the dependent
//! ones, as in forward kinematics (`kinematics/forward_kinematics.rs`). Where
//! A = Φ_q[:, D] (nc × nc) is regular, every q̈ with Φ_q q̈ = g is
//!
//! ```text
//! q̈ = T q̈_I + c,   T = [I_n; −X] (rows I, then rows D),   X = A⁻¹ Φ_q[:, I],   c = [0; A⁻¹ g]
//! ```
//!
//! and the equations of motion projected onto ker Φ_q = range T are the n × n
//! symmetric system
//!
//! ```text
//! R q̈_I = Tᵀ (f − M c),   R = Tᵀ M T = M_II − Xᵀ M_DI − M_ID X + Xᵀ M_DD X,
//! Aᵀ λ = f_D − (M q̈)_D,
//! ```
//!
//! the last from the dependent rows of M q̈ + Φ_qᵀ λ = f. R is positive definite
//! exactly when M is on ker Φ_q, the regularity of the constrained problem, so a
//! singular M (the loader's massless cylinder length) is solved as is, by the
//! LDLᵀ form of Cholesky (Golub & Van Loan, *Matrix Computations*, 4th ed.,
//! §4.1.2: no square roots; its pivots d_j are the squares of Cholesky's
//! diagonal, and the same positivity test applies). For the loader (k = 7, nc = 2, n = 5) this is about 230
//! multiply-adds, as many as the elimination of the 9 × 9 augmented matrix
//! (`small_kkt.rs`) needs, but on fixed-size blocks, with no pivot search beyond the
//! 2 × 2 block A, no symmetric interchanges and no copy of the augmented matrix:
//! about half the instructions (docs/dynamics.md §1.2.10).
//!
//! The sizes n and nc are compile-time constants (one kernel per pair with
//! n + 2 nc ≤ 12, [`MAX_SIZE`]), so every loop has a fixed trip count. The
//! partition is used only where it is well conditioned: A's LU must pass the
//! relative pivot test [`PARTITION_PIVOT_TOLERANCE`] (near an input singularity
//! the null-space basis T grows like cond A and the reduced system loses digits),
//! and R its positive-definiteness test; otherwise [`Partitioned::solve`] returns false and
//! the caller eliminates the augmented matrix, which needs neither.

use crate::math::linalg::{lu_factor_kernel, DEFAULT_PIVOT_TOLERANCE};
use crate::model::Model;

/// The smallest |pivot| / max |A_ij| of the LU of A = Φ_q[:, D] for which the
/// partitioned solve runs (else the augmented matrix is eliminated).
pub(crate) const PARTITION_PIVOT_TOLERANCE: f64 = 1e-3;

/// The largest n + 2 nc = k + nc with a kernel (that of the small-system solve).
const MAX_SIZE: usize = 12;

/// The partition of one model's coordinates (module docs).
#[derive(Debug, Clone)]
pub(crate) struct Partitioned {
    /// The input coordinates I, in the order of y.
    inputs: Vec<usize>,
    /// The dependent coordinates D, increasing.
    dependent: Vec<usize>,
    /// The offsets in M's column-major storage of the entries the kernel reads, in
    /// its order ([`mass_offsets`]), computed once: each read is then one load, not
    /// the product of two loaded indices.
    m_offsets: Vec<usize>,
}

/// The offsets of the blocks of M the kernel reads, for n inputs and nc dependent
/// coordinates: M_DI (n nc, by input j, then d: M[D_d, I_j]), M_DD (nc², by d, then
/// e: M[D_d, D_e]) and the lower triangle of M_II (n (n + 1) / 2, by column j, then
/// row i ≥ j: M[I_i, I_j]), for k coordinates.
fn mass_offsets(k: usize, inputs: &[usize], dependent: &[usize]) -> Vec<usize> {
    let at = |a: usize, b: usize| b * k + a;
    let di = inputs
        .iter()
        .flat_map(|&i| dependent.iter().map(move |&d| at(d, i)));
    let dd = dependent
        .iter()
        .flat_map(|&d| dependent.iter().map(move |&e| at(d, e)));
    let ii = (0..inputs.len())
        .flat_map(|j| (j..inputs.len()).map(move |i| (i, j)))
        .map(|(i, j)| at(inputs[i], inputs[j]));
    di.chain(dd).chain(ii).collect()
}

/// The inputs of one solve: M (k × k, symmetric) and Φ_q (nc × k) column-major,
/// f, g, and the partition.
struct System<'a> {
    m: &'a [f64],
    phi_q: &'a [f64],
    f: &'a [f64],
    g: &'a [f64],
    inputs: &'a [usize],
    dependent: &'a [usize],
    m_offsets: &'a [usize],
}

impl Partitioned {
    /// For a model whose inputs are n = k − nc distinct coordinates (the partition
    /// of forward kinematics), with 1 ≤ nc and n + 2 nc ≤ [`MAX_SIZE`]; `None`
    /// otherwise.
    pub(crate) fn for_model(model: &Model) -> Option<Self> {
        let (k, nc) = (model.nq(), model.nc());
        let (inputs, dependent, partition) = model.input_partition();
        let sized = nc >= 1 && k + nc <= MAX_SIZE && k > nc;
        (sized && partition).then(|| Partitioned {
            m_offsets: mass_offsets(k, &inputs, &dependent),
            inputs,
            dependent,
        })
    }

    /// q̈ into `x` (k) and, if `lambda` is given, λ into it (nc) for M (k × k,
    /// symmetric) and Φ_q (nc × k), column-major slices, and the right-hand side
    /// (f, g); false, with `x` and `lambda` unspecified, when A or R fails its test.
    pub(crate) fn solve(
        &self,
        (m, phi_q): (&[f64], &[f64]),
        (f, g): (&[f64], &[f64]),
        x: &mut [f64],
        lambda: Option<&mut [f64]>,
    ) -> bool {
        let sys = System {
            m,
            phi_q,
            f,
            g,
            inputs: &self.inputs,
            dependent: &self.dependent,
            m_offsets: &self.m_offsets,
        };
        macro_rules! kernels {
            ($($n:literal, $nc:literal);*) => {
                match (self.inputs.len(), self.dependent.len()) {
                    $(($n, $nc) => sys.solve_fixed::<$n, $nc>(x, lambda),)*
                    _ => false,
                }
            };
        }
        kernels!(1, 1; 2, 1; 3, 1; 4, 1; 5, 1; 6, 1; 7, 1; 8, 1; 9, 1; 10, 1;
                 1, 2; 2, 2; 3, 2; 4, 2; 5, 2; 6, 2; 7, 2; 8, 2;
                 1, 3; 2, 3; 3, 3; 4, 3; 5, 3; 6, 3;
                 1, 4; 2, 4; 3, 4; 4, 4; 1, 5; 2, 5)
    }
}

/// The LU factors of A (nc × nc) by the crate's LU kernel (`math/linalg.rs`):
/// column-major, with LAPACK-style interchanges, and the reciprocals of U's
/// diagonal, so that the N + 2 solves with the same factors multiply where the
/// crate's solve divides (divisions are long-latency; these are on the path of
/// every right-hand side).
struct SmallLu<const C: usize> {
    lu: [[f64; C]; C],
    piv: [usize; C],
    inv_diag: [f64; C],
}

impl<const C: usize> SmallLu<C> {
    /// Factor `a` (its columns); None when an entry is not finite or a pivot is
    /// within [`PARTITION_PIVOT_TOLERANCE`] × max |a_ij| of zero.
    #[inline(always)]
    fn factor(mut a: [[f64; C]; C]) -> Option<Self> {
        let flat = a.as_flattened_mut();
        if flat.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let amax = flat.iter().fold(0.0_f64, |s, v| s.max(v.abs()));
        let mut piv = [0; C];
        lu_factor_kernel(flat, &mut piv, C, PARTITION_PIVOT_TOLERANCE * amax).ok()?;
        let inv_diag = std::array::from_fn(|k| 1.0 / a[k][k]);
        Some(SmallLu {
            lu: a,
            piv,
            inv_diag,
        })
    }

    /// A⁻¹ b: P b, then L (unit lower) and U column by column, as the crate's
    /// `lu_solve_kernel` but with every term kept (no zero tests at this size)
    /// and U's diagonal applied as its reciprocal.
    #[inline(always)]
    fn solve(&self, b: &[f64; C]) -> [f64; C] {
        let (lu, mut x) = (&self.lu, *b);
        for (k, &p) in self.piv.iter().enumerate() {
            x.swap(k, p);
        }
        // (triangles as conditions on constant-length loops, see `ldlt_solve`)
        for k in 0..C {
            for i in 0..C {
                if i > k {
                    x[i] -= lu[k][i] * x[k];
                }
            }
        }
        for k in (0..C).rev() {
            x[k] *= self.inv_diag[k];
            for i in 0..C {
                if i < k {
                    x[i] -= lu[k][i] * x[k];
                }
            }
        }
        x
    }

    /// A⁻ᵀ b: with P A = L U, Aᵀ = Uᵀ Lᵀ P, so Uᵀ w = b (forward), Lᵀ v = w
    /// (backward, unit diagonal) and x = Pᵀ v (the interchanges in reverse order),
    /// U's diagonal applied as its reciprocal.
    #[inline(always)]
    fn solve_transpose(&self, b: &[f64; C]) -> [f64; C] {
        let (lu, mut x) = (&self.lu, *b);
        for k in 0..C {
            let mut v = x[k];
            for i in 0..k {
                v -= lu[k][i] * x[i];
            }
            x[k] = v * self.inv_diag[k];
        }
        for k in (0..C).rev() {
            let mut v = x[k];
            for i in k + 1..C {
                v -= lu[k][i] * x[i];
            }
            x[k] = v;
        }
        for (k, &p) in self.piv.iter().enumerate().rev() {
            x.swap(k, p);
        }
        x
    }
}

impl System<'_> {
    /// The kernel for n = N independent and nc = C dependent coordinates.
    #[inline(always)]
    fn solve_fixed<const N: usize, const C: usize>(
        &self,
        x: &mut [f64],
        lambda: Option<&mut [f64]>,
    ) -> bool {
        let (inp, dep) = (&self.inputs[..N], &self.dependent[..C]);
        // A = Φ_q[:, D], its LU; X = A⁻¹ Φ_q[:, I] by columns; c = A⁻¹ g (the
        // columns of Φ_q as arrays: one check of an index each)
        let (phi_columns, _) = self.phi_q.as_chunks::<C>();
        let mut a = [[0.0; C]; C];
        for (col, &d) in a.iter_mut().zip(dep) {
            *col = phi_columns[d];
        }
        let Some(lu) = SmallLu::factor(a) else {
            return false;
        };
        let mut xm = [[0.0; C]; N];
        for (xj, &i) in xm.iter_mut().zip(inp) {
            *xj = lu.solve(&phi_columns[i]);
        }
        let mut gd = [0.0; C];
        gd.copy_from_slice(&self.g[..C]);
        let c = lu.solve(&gd);
        // V = M_DI (V[j][d] = M[D_d, I_j]), M_DD, and Y = M_DD X − V (Y[j][d])
        let offsets = &self.m_offsets[..N * C + C * C + N * (N + 1) / 2];
        let (o_di, rest) = offsets.split_at(N * C);
        let (o_dd, o_ii) = rest.split_at(C * C);
        let mut v = [[0.0; C]; N];
        for (vj, o) in v.iter_mut().zip(o_di.chunks_exact(C)) {
            for (vjd, &o) in vj.iter_mut().zip(o) {
                *vjd = self.m[o];
            }
        }
        let mut mdd = [[0.0; C]; C];
        for (row, o) in mdd.iter_mut().zip(o_dd.chunks_exact(C)) {
            for (e_val, &o) in row.iter_mut().zip(o) {
                *e_val = self.m[o];
            }
        }
        let mut y = [[0.0; C]; N];
        for j in 0..N {
            for d in 0..C {
                let mut s = 0.0 - v[j][d];
                for e in 0..C {
                    s += mdd[d][e] * xm[j][e];
                }
                y[j][d] = s;
            }
        }
        // R_ij = M[I_i, I_j] − X_jᵀ V_i + X_iᵀ Y_j (lower triangle, i ≥ j)
        // (the triangle as a condition on constant-length loops, as in
        // `ldlt_solve`; o_ii holds column j's rows i ≥ j from j (2N − j + 1) / 2)
        let mut r = [[0.0; N]; N];
        for j in 0..N {
            for i in 0..N {
                if i >= j {
                    let mut s = self.m[o_ii[j * (2 * N - j + 1) / 2 + (i - j)]];
                    for d in 0..C {
                        s += xm[i][d] * y[j][d] - xm[j][d] * v[i][d];
                    }
                    r[i][j] = s;
                }
            }
        }
        // h = f − M c on I and D, b = h_I − Xᵀ h_D
        let mut hd = [0.0; C];
        for (d, h) in hd.iter_mut().enumerate() {
            let mut s = self.f[dep[d]];
            for e in 0..C {
                s -= mdd[d][e] * c[e];
            }
            *h = s;
        }
        let mut b = [0.0; N];
        for (i, bi) in b.iter_mut().enumerate() {
            let mut s = self.f[inp[i]];
            for d in 0..C {
                s -= v[i][d] * c[d] + xm[i][d] * hd[d];
            }
            *bi = s;
        }
        if !ldlt_solve::<N>(&mut r, &mut b) {
            return false;
        }
        // q̈_I = b, q̈_D = c − X b
        let mut xd = c;
        for (j, &bj) in b.iter().enumerate() {
            for d in 0..C {
                xd[d] -= xm[j][d] * bj;
            }
        }
        for (&i, &bi) in inp.iter().zip(&b) {
            x[i] = bi;
        }
        for (&d, &v) in dep.iter().zip(&xd) {
            x[d] = v;
        }
        let Some(lambda) = lambda else {
            return true;
        };
        // Aᵀ λ = f_D − (M q̈)_D = f_D − M_DI q̈_I − M_DD q̈_D
        let mut t = [0.0; C];
        for (d, td) in t.iter_mut().enumerate() {
            let mut s = self.f[dep[d]];
            for j in 0..N {
                s -= v[j][d] * b[j];
            }
            for e in 0..C {
                s -= mdd[d][e] * xd[e];
            }
            *td = s;
        }
        lambda[..C].copy_from_slice(&lu.solve_transpose(&t));
        true
    }
}

/// R b' = b in place by the LDLᵀ factorisation of the lower triangle of `r`
/// (overwritten by L below the diagonal and D on it), on the fixed-size array:
/// the crate's `cholesky_factor_in_place` and `cholesky_solve_in_place`
/// (runtime size, slices), even inlined at this size, cost the loader's
/// input-space right-hand side about 250 instructions more (5 % of it, measured
/// with callgrind), and LDLᵀ keeps the square roots of LLᵀ off the chain of
/// dependent long-latency operations (one reciprocal per column remains); false
/// when a pivot d_j (the square of LLᵀ's diagonal) is within
/// [`DEFAULT_PIVOT_TOLERANCE`] × max R_ii of zero, negative or not finite: the
/// test of the Cholesky factorisation.
#[inline(always)]
fn ldlt_solve<const N: usize>(r: &mut [[f64; N]; N], b: &mut [f64; N]) -> bool {
    let max_d = (0..N).fold(0.0_f64, |s, i| s.max(r[i][i]));
    let threshold = DEFAULT_PIVOT_TOLERANCE * max_d;
    let mut inv = [0.0; N];
    // Every loop runs over 0..N with the triangle as a condition: constant trip
    // counts, so the compiler unrolls the factorisation completely (triangular
    // loops `0..j` it leaves as loops, whose counters cost as much as their sums).
    for j in 0..N {
        // w_p = l_jp d_p; d_j = r_jj − Σ l_jp w_p
        let mut w = [0.0; N];
        let mut d = r[j][j];
        for p in 0..N {
            if p < j {
                w[p] = r[j][p] * r[p][p];
                d -= r[j][p] * w[p];
            }
        }
        // d_j > threshold and finite (NaN fails the first comparison)
        if !(d > threshold && d < f64::INFINITY) {
            return false;
        }
        r[j][j] = d;
        inv[j] = 1.0 / d;
        for i in 0..N {
            if i > j {
                let mut s = r[i][j];
                for p in 0..N {
                    if p < j {
                        s -= r[i][p] * w[p];
                    }
                }
                r[i][j] = s * inv[j];
            }
        }
    }
    // L z = b, D y = z, Lᵀ b' = y
    for i in 0..N {
        let mut s = b[i];
        for p in 0..N {
            if p < i {
                s -= r[i][p] * b[p];
            }
        }
        b[i] = s;
    }
    for i in (0..N).rev() {
        let mut s = b[i] * inv[i];
        for p in 0..N {
            if p > i {
                s -= r[p][i] * b[p];
            }
        }
        b[i] = s;
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::Lcg;
    use nalgebra::DMatrix;

    /// Entries uniform in [-1, 1).
    fn matrix(rng: &mut Lcg, r: usize, c: usize) -> DMatrix<f64> {
        DMatrix::from_fn(r, c, |_, _| rng.range(-1.0, 1.0))
    }

    /// A x = b and Aᵀ x = b by [`SmallLu`] for one size: backward stable (the
    /// residual against |A| |x|); true if the factorisation interchanged rows.
    fn check_small_lu<const C: usize>(rng: &mut Lcg) -> bool {
        let a = matrix(rng, C, C);
        let b = matrix(rng, C, 1);
        let mut cols = [[0.0; C]; C];
        for (j, col) in cols.iter_mut().enumerate() {
            for (i, v) in col.iter_mut().enumerate() {
                *v = a[(i, j)];
            }
        }
        let lu = SmallLu::factor(cols).expect("regular");
        let mut rhs = [0.0; C];
        rhs.copy_from_slice(b.as_slice());
        for (x, at) in [
            (lu.solve(&rhs), a.clone()),
            (lu.solve_transpose(&rhs), a.transpose()),
        ] {
            let x = DMatrix::from_column_slice(C, 1, &x);
            let r = &at * &x - &b;
            let tol = 1e-13 * (a.amax() * x.amax() * C as f64).max(1.0);
            assert!(r.amax() <= tol, "C = {C}: residual {:e}", r.amax());
        }
        lu.piv.iter().enumerate().any(|(k, &p)| p != k)
    }

    /// The LU solves of the partitioned kernel (reciprocal pivots, every term
    /// kept), 1 × 1 to 5 × 5, on matrices whose factorisation interchanges rows; a
    /// wrong permutation, triangle or reciprocal gives residuals of the size of b.
    #[test]
    fn small_lu_solves_and_transpose_solves() {
        let mut rng = Lcg(0x7A5);
        let mut swapped = false;
        for _ in 0..4 {
            swapped |= check_small_lu::<1>(&mut rng);
            swapped |= check_small_lu::<2>(&mut rng);
            swapped |= check_small_lu::<3>(&mut rng);
            swapped |= check_small_lu::<4>(&mut rng);
            swapped |= check_small_lu::<5>(&mut rng);
        }
        assert!(swapped, "no interchange: the permutation was not exercised");
    }

    /// The LDLᵀ solve: R x = b for random symmetric positive definite R = G Gᵀ +
    /// I/2 of sizes 1 to 6, backward stable; an indefinite R (a negative pivot) is
    /// declined.
    #[test]
    fn ldlt_solves_positive_definite_systems() {
        fn one<const N: usize>(rng: &mut Lcg) {
            let g = matrix(rng, N, N);
            let r = &g * g.transpose() + DMatrix::identity(N, N) * 0.5;
            let b = matrix(rng, N, 1);
            let mut rr = [[0.0; N]; N];
            for i in 0..N {
                for j in 0..N {
                    rr[i][j] = r[(i, j)];
                }
            }
            let mut x = [0.0; N];
            x.copy_from_slice(b.as_slice());
            let r_given = rr;
            assert!(ldlt_solve::<N>(&mut rr, &mut x), "N = {N}");
            let xv = DMatrix::from_column_slice(N, 1, &x);
            let res = &r * &xv - &b;
            let tol = 1e-13 * (r.amax() * xv.amax() * N as f64).max(1.0);
            assert!(res.amax() <= tol, "N = {N}: residual {:e}", res.amax());
            // −R is negative definite: the first pivot is negative
            let mut neg = [[0.0; N]; N];
            for i in 0..N {
                for j in 0..N {
                    neg[i][j] = -r[(i, j)];
                }
            }
            assert!(!ldlt_solve::<N>(&mut neg, &mut x.clone()), "N = {N}");
            // a NaN or infinite diagonal entry is declined too
            for bad in [f64::NAN, f64::INFINITY] {
                let mut rb = r_given;
                rb[N - 1][N - 1] = bad;
                assert!(!ldlt_solve::<N>(&mut rb, &mut x.clone()), "N = {N}, {bad}");
            }
        }
        let mut rng = Lcg(0x1D1);
        for _ in 0..4 {
            one::<1>(&mut rng);
            one::<2>(&mut rng);
            one::<3>(&mut rng);
            one::<4>(&mut rng);
            one::<5>(&mut rng);
            one::<6>(&mut rng);
        }
    }
}
