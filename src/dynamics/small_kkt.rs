//! The augmented (KKT) system [M Φ_qᵀ; Φ_q 0] [x; λ] = [f; g] of a small machine,
//! solved by Gaussian elimination with partial pivoting (Golub & Van Loan, *Matrix
//! Computations*, 4th ed., Alg. 3.4.1) on a stack array of the exact size.
//!
//! For k + nc up to about a dozen this is cheaper than the structured solve of
//! [`super::constrained`] (no augmentation ρΦ_qᵀΦ_q, Schur complement or
//! refinement step), and it needs no positive definiteness of M: a singular M (the
//! loader's massless cylinder) with a regular constrained problem is solved as is.
//! Partial pivoting is backward stable here; the result equals the dense LU oracle
//! [`super::constrained::ConstrainedSolve::solve_dense`] to rounding.
//!
//! When no diagonal entry of M is negative the elimination is structured first
//! ([`eliminate_structured`]): the coordinates with inertia in the natural order,
//! without row interchanges (with their block of M positive definite the pivots
//! are those of its Cholesky factorisation: as stable as Cholesky, and no pivot
//! search on the critical path); then, if every coordinate has inertia, the
//! constraints in the natural order too (the pivots of the Schur complement
//! −Φ_q M⁻¹ Φ_qᵀ), else the massless coordinates, moved behind the others by a
//! symmetric permutation, together with the constraints, with partial pivoting.
//! A pivot of the wrong sign or near zero sends the system to the pivoted kernel.
//! The flat kernel of the larger sizes is the pivoted one only.
//!
//! The matrix is symmetric, and the natural-order phases interchange no rows: they
//! are the LDLᵀ factorisation (symmetric quasi-definite when every coordinate has
//! inertia: Vanderbei, "Symmetric quasidefinite matrices", SIAM J. Optim. 5(1),
//! 1995; Golub & Van Loan §4.1–4.2), so only the upper triangle of the trailing
//! matrix is updated (half the multiply-adds of the LU), row by row with a
//! compile-time start per row; the upper triangle then holds U = D Lᵀ for the
//! same back substitution. With massless coordinates the trailing block (those
//! and the constraints) is copied into full storage before its pivoted
//! elimination. M must therefore be symmetric: on these phases the strictly
//! upper triangle of M (the lower one of the augmented matrix) is not read, so an
//! asymmetric M is not detected, and the answer is that of a symmetric matrix
//! made of parts of it.
//!
//! The size n = k + nc is dispatched once per call to a const-generic kernel
//! ([`eliminate`]), so the loops along a row have compile-time trip counts and no
//! index is bounds-checked; sizes above [`MAX_FIXED`] use the same elimination on a flat
//! heap buffer allocated at construction.

use crate::math::linalg::{copy_small, LinalgError, DEFAULT_PIVOT_TOLERANCE};
use nalgebra::{DMatrix, DVector};

/// The largest n = k + nc with a fixed-size kernel.
const MAX_FIXED: usize = 12;

/// One system's size (k coordinates, nc constraints), with flat storage for the
/// sizes without a fixed-size kernel.
#[derive(Debug, Clone)]
pub(crate) struct SmallKkt {
    k: usize,
    nc: usize,
    /// The augmented matrix, row-major (k + nc)², when k + nc > [`MAX_FIXED`].
    a: Vec<f64>,
    /// The right-hand side, then the solution, when k + nc > [`MAX_FIXED`].
    b: Vec<f64>,
}

/// The inputs of one solve, read in place.
struct Kkt<'a> {
    k: usize,
    nc: usize,
    m: &'a [f64],
    phi_q: &'a [f64],
    f: &'a [f64],
    g: &'a [f64],
}

impl Kkt<'_> {
    /// Row-major augmented matrix and right-hand side into `a` (n × n, n = k + nc)
    /// and `b`; M (symmetric) and Φ_q are column-major (nalgebra).
    #[inline(always)]
    fn fill(&self, a: &mut [f64], b: &mut [f64]) {
        let (k, nc) = (self.k, self.nc);
        let n = k + nc;
        let (a, b) = (&mut a[..n * n], &mut b[..n]);
        let (ms, ps) = (&self.m[..k * k], &self.phi_q[..nc * k]);
        for i in 0..k {
            let row = &mut a[i * n..(i + 1) * n];
            // M is symmetric: its column i is its row i, read contiguously
            let (rm, rp) = row.split_at_mut(k);
            copy_small(rm, &ms[i * k..(i + 1) * k]);
            copy_small(rp, &ps[i * nc..(i + 1) * nc]);
        }
        for r in 0..nc {
            let row = &mut a[(k + r) * n..(k + r + 1) * n];
            for j in 0..k {
                row[j] = ps[j * nc + r];
            }
            row[k..].fill(0.0);
        }
        b[..k].copy_from_slice(&self.f[..k]);
        b[k..].copy_from_slice(&self.g[..nc]);
    }

    /// Fill, eliminate in an N × N stack array and write x and λ.
    #[inline(always)]
    fn solve_fixed<const N: usize>(
        &self,
        x: &mut [f64],
        lambda: &mut [f64],
    ) -> Result<(), LinalgError> {
        let mut a = [[0.0; N]; N];
        let mut b = [0.0; N];
        self.fill(a.as_flattened_mut(), &mut b);
        // Coordinates with inertia (M_ii > 0) are eliminated first, in the natural
        // order; massless ones (M_ii = 0, a cylinder length) are moved behind them
        // and eliminated with the constraints, with row interchanges. A negative or
        // NaN diagonal, or a pivot that declines, sends the system to the pivoted
        // kernel from the start.
        let k = self.k;
        let m_ii = |i: usize| self.m[i * k + i];
        let (mut moves, mut n_moves) = ([(0, 0); N], 0);
        let structured = (0..k).all(|i| m_ii(i) >= 0.0) && {
            (moves, n_moves) = move_massless_behind(&mut a, &mut b, k, m_ii);
            eliminate_structured::<N>(&mut a, &mut b, k - n_moves, k)
        };
        if !structured {
            n_moves = 0;
            self.fill(a.as_flattened_mut(), &mut b);
            eliminate::<N>(&mut a, &mut b)?;
        }
        // undo the moves on the solution, last first
        for &(i, j) in moves[..n_moves].iter().rev() {
            b.swap(i, j);
        }
        x.copy_from_slice(&b[..k]);
        lambda.copy_from_slice(&b[k..]);
        Ok(())
    }
}

/// Move the massless coordinates among the first `k` (`m_ii(i) == 0`) behind the
/// massive ones by symmetric swaps, each with the last massive coordinate behind
/// it: returns the swaps made, in order, and their number (the number of massless
/// coordinates).
#[inline(always)]
fn move_massless_behind<const N: usize>(
    a: &mut [[f64; N]; N],
    b: &mut [f64; N],
    k: usize,
    m_ii: impl Fn(usize) -> f64,
) -> ([(usize, usize); N], usize) {
    let (mut moves, mut n) = ([(0, 0); N], 0);
    for i in (0..k).rev() {
        if m_ii(i) == 0.0 {
            let slot = k - 1 - n;
            if i != slot {
                swap_symmetric(a, b, i, slot);
            }
            moves[n] = (i, slot);
            n += 1;
        }
    }
    (moves, n)
}

/// Swap coordinates `i` and `j` of the system (rows and columns of `a`, entries
/// of `b`): a symmetric permutation.
#[inline(always)]
fn swap_symmetric<const N: usize>(a: &mut [[f64; N]; N], b: &mut [f64; N], i: usize, j: usize) {
    a.swap(i, j);
    for row in a.iter_mut() {
        row.swap(i, j);
    }
    b.swap(i, j);
}

/// Gaussian elimination with partial pivoting, then back substitution: `b` becomes
/// the solution. Fails, as the dense LU does, when a pivot is NaN or below the
/// relative threshold [`DEFAULT_PIVOT_TOLERANCE`] × max |a_ij|. Among rows of equal
/// |a_ic| the last is the pivot (the rule of the flat kernel, [`eliminate_flat`]).
#[inline(always)]
fn eliminate<const N: usize>(a: &mut [[f64; N]; N], b: &mut [f64; N]) -> Result<(), LinalgError> {
    let threshold = DEFAULT_PIVOT_TOLERANCE * max_abs(a);
    // 1 / pivot per column: the back substitution multiplies (a division's latency
    // would chain it)
    let mut inv_pivot = [0.0; N];
    eliminate_pivoted(a, b, 0, threshold, &mut inv_pivot)?;
    back_substitute(a, b, &inv_pivot);
    Ok(())
}

/// Columns `start..N` with partial pivoting, 1 / pivot of each into `inv_pivot`;
/// fails at the first pivot that is NaN or within `threshold` of zero.
#[inline(always)]
fn eliminate_pivoted<const N: usize>(
    a: &mut [[f64; N]; N],
    b: &mut [f64; N],
    start: usize,
    threshold: f64,
    inv_pivot: &mut [f64; N],
) -> Result<(), LinalgError> {
    for c in start..N {
        let p = pivot_row(a, c);
        let pivot = a[p][c];
        if pivot.is_nan() || pivot.abs() <= threshold {
            return Err(LinalgError::Singular {
                pivot_index: c,
                pivot,
                threshold,
            });
        }
        inv_pivot[c] = eliminate_column(a, b, c, p);
    }
    Ok(())
}

/// The structured elimination of a KKT matrix whose first `massive` coordinates
/// have a positive definite block of M and whose others (up to `k`) are massless:
/// the first `massive` columns in the natural order, without row interchanges
/// (their pivots are those of the Cholesky factorisation of that block: as
/// stable as Cholesky, and no pivot search on the critical path); then, when every
/// coordinate has inertia, the constraint columns in the natural order as well
/// (the pivots of the Schur complement −Φ_q M⁻¹ Φ_qᵀ, negative definite when Φ_q
/// has full rank: the range-space method of Nocedal & Wright, *Numerical
/// Optimization*, 2nd ed., §16.2), else the trailing block of the massless
/// coordinates and the constraints with partial pivoting.
///
/// The natural-order columns are the LDLᵀ factorisation of the symmetric matrix
/// (symmetric quasi-definite when every coordinate has inertia: Vanderbei,
/// SIAM J. Optim. 5(1), 1995; Golub & Van Loan, 4th ed., §4.1–4.2), computed on
/// the upper triangle only ([`Pivots::row`]), half the operations of the LU; the
/// upper triangle is then U = D Lᵀ, which the back substitution reads as it reads
/// the U of the LU. The trailing block is copied into full storage first
/// ([`mirror_upper`]). `a` must be symmetric: its strictly lower triangle is not
/// read (except in the trailing block after the copy, and by the fallback).
///
/// Returns false, with `a` and `b` overwritten, as soon as a pivot is not of the
/// expected sign or is within [`DEFAULT_PIVOT_TOLERANCE`] × max |a_ij| (over the
/// upper triangle, [`max_abs_upper`]) of zero (or NaN); the caller then refills
/// and eliminates with row interchanges throughout ([`eliminate`]).
#[inline(always)]
fn eliminate_structured<const N: usize>(
    a: &mut [[f64; N]; N],
    b: &mut [f64; N],
    massive: usize,
    k: usize,
) -> bool {
    let threshold = DEFAULT_PIVOT_TOLERANCE * max_abs_upper(a);
    let natural = if massive == k { N } else { massive };
    let mut inv_pivot = [0.0; N];
    // the rows in order, each with a compile-time start of its upper part (one
    // call per row of the largest kernel)
    const _: () = assert!(MAX_FIXED == 12);
    let sym = Pivots {
        natural,
        massive,
        threshold,
    };
    let ok = sym.row::<N, 0>(a, b, &mut inv_pivot)
        && sym.row::<N, 1>(a, b, &mut inv_pivot)
        && sym.row::<N, 2>(a, b, &mut inv_pivot)
        && sym.row::<N, 3>(a, b, &mut inv_pivot)
        && sym.row::<N, 4>(a, b, &mut inv_pivot)
        && sym.row::<N, 5>(a, b, &mut inv_pivot)
        && sym.row::<N, 6>(a, b, &mut inv_pivot)
        && sym.row::<N, 7>(a, b, &mut inv_pivot)
        && sym.row::<N, 8>(a, b, &mut inv_pivot)
        && sym.row::<N, 9>(a, b, &mut inv_pivot)
        && sym.row::<N, 10>(a, b, &mut inv_pivot)
        && sym.row::<N, 11>(a, b, &mut inv_pivot);
    if !ok {
        return false;
    }
    if natural < N {
        mirror_upper(a, natural);
        if eliminate_pivoted(a, b, natural, threshold, &mut inv_pivot).is_err() {
            return false;
        }
    }
    back_substitute(a, b, &inv_pivot);
    true
}

/// The pivots of the symmetric phase of [`eliminate_structured`]: the first
/// `natural` columns, the first `massive` of them positive, the others negative.
struct Pivots {
    natural: usize,
    massive: usize,
    threshold: f64,
}

impl Pivots {
    /// Row I (nothing when I ≥ N) of the symmetric (LDLᵀ) elimination on the
    /// upper triangle: the earlier pivot rows c < min(I, natural), final, applied
    /// to its upper part (with l = a_cI / d_c, a_Ij −= l a_cj for j ≥ I and
    /// b_I −= l b_c), then, when I < natural, its pivot d_I = a_II checked and
    /// 1 / d_I into `inv_pivot`. False when the pivot declines. The strictly
    /// lower triangle is neither read nor written.
    #[inline(always)]
    fn row<const N: usize, const I: usize>(
        &self,
        a: &mut [[f64; N]; N],
        b: &mut [f64; N],
        inv_pivot: &mut [f64; N],
    ) -> bool {
        if I >= N {
            return true;
        }
        let (top, rest) = a.split_at_mut(I);
        let row = &mut rest[0];
        let (b_top, b_rest) = b.split_at_mut(I);
        let mut bi = b_rest[0];
        for c in 0..I.min(self.natural) {
            let u = &top[c];
            let l = u[I] * inv_pivot[c];
            if l != 0.0 {
                for j in I..N {
                    row[j] -= l * u[j];
                }
                bi -= l * b_top[c];
            }
        }
        b_rest[0] = bi;
        if I < self.natural {
            let pivot = row[I];
            // M's pivots positive, the Schur complement's negative (NaN fails both)
            let ok = if I < self.massive {
                pivot > self.threshold
            } else {
                -pivot > self.threshold
            };
            if !ok {
                return false;
            }
            inv_pivot[I] = 1.0 / pivot;
        }
        true
    }
}

/// The trailing block from `start` on into full storage: its strictly lower
/// triangle from its upper one (a_ji = a_ij, start ≤ i < j).
#[inline(always)]
fn mirror_upper<const N: usize>(a: &mut [[f64; N]; N], start: usize) {
    for i in start..N {
        for j in (i + 1)..N {
            a[j][i] = a[i][j];
        }
    }
}

/// max |a_ij| (`>` skips NaN as `f64::max` does, and compiles to a plain maximum).
#[inline(always)]
fn max_abs<const N: usize>(a: &[[f64; N]; N]) -> f64 {
    let mut amax = 0.0_f64;
    for row in a.iter() {
        for v in row {
            let v = v.abs();
            if v > amax {
                amax = v;
            }
        }
    }
    amax
}

/// max |a_ij| over the upper triangle j ≥ i, as [`max_abs`].
#[inline(always)]
fn max_abs_upper<const N: usize>(a: &[[f64; N]; N]) -> f64 {
    let mut amax = 0.0_f64;
    for (i, row) in a.iter().enumerate() {
        for v in &row[i..] {
            let v = v.abs();
            if v > amax {
                amax = v;
            }
        }
    }
    amax
}

/// The partial-pivoting row of column `c`: the largest |a_ic|, i ≥ c, the last
/// among equals, NaN above every number (the order of `total_cmp`).
#[inline(always)]
fn pivot_row<const N: usize>(a: &[[f64; N]; N], c: usize) -> usize {
    let (mut p, mut best) = (c, a[c][c].abs());
    for (i, row) in a.iter().enumerate().skip(c + 1) {
        let v = row[c].abs();
        if v >= best || v.is_nan() {
            (p, best) = (i, v);
        }
    }
    p
}

/// Eliminate column `c` below the pivot in row `p` (swapped into row `c` first);
/// returns 1 / pivot.
#[inline(always)]
fn eliminate_column<const N: usize>(
    a: &mut [[f64; N]; N],
    b: &mut [f64; N],
    c: usize,
    p: usize,
) -> f64 {
    if p != c {
        a.swap(c, p);
        b.swap(c, p);
    }
    let inv = 1.0 / a[c][c];
    let (top, rest) = a.split_at_mut(c + 1);
    let pivot_row = &top[c];
    let (b_top, b_rest) = b.split_at_mut(c + 1);
    let bc = b_top[c];
    for (row, bi) in rest.iter_mut().zip(b_rest.iter_mut()) {
        let factor = row[c] * inv;
        if factor != 0.0 {
            // The whole row, a loop of fixed length N: the entries left of c are
            // never read again (the back substitution reads the upper triangle),
            // and those right of c get the same operations as a loop from c + 1.
            for (v, &p) in row.iter_mut().zip(pivot_row) {
                *v -= factor * p;
            }
            *bi -= factor * bc;
        }
    }
    inv
}

/// x = U⁻¹ b in place, U the upper triangle of `a` with the diagonal given by its
/// reciprocals `inv_pivot`.
#[inline(always)]
fn back_substitute<const N: usize>(a: &[[f64; N]; N], b: &mut [f64; N], inv_pivot: &[f64; N]) {
    for c in (0..N).rev() {
        let mut s = b[c];
        for j in (c + 1)..N {
            s -= a[c][j] * b[j];
        }
        b[c] = s * inv_pivot[c];
    }
}

/// [`eliminate`] on flat row-major storage of any size n.
fn eliminate_flat(n: usize, a: &mut [f64], b: &mut [f64]) -> Result<(), LinalgError> {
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
        // the diagonal keeps 1 / pivot for the back substitution ([`eliminate`]
        // keeps the same reciprocals in an array)
        a[c * n + c] = inv;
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
        b[c] = s * a[c * n + c];
    }
    Ok(())
}

impl SmallKkt {
    /// For k coordinates and nc constraints.
    pub(crate) fn new(k: usize, nc: usize) -> Self {
        let n = k + nc;
        let flat = if n > MAX_FIXED { n } else { 0 };
        SmallKkt {
            k,
            nc,
            a: vec![0.0; flat * flat],
            b: vec![0.0; flat],
        }
    }

    /// x and λ (M symmetric): elimination in the natural order when M's diagonal is
    /// positive, else (or when that declines) with row interchanges, then back
    /// substitution. Fails, as the dense LU does, when a pivot is below the
    /// relative threshold [`DEFAULT_PIVOT_TOLERANCE`] × max |a_ij|. M must be
    /// symmetric: the natural-order (LDLᵀ) phases read one triangle of it only
    /// (its lower one when no coordinate is massless), an asymmetric M is not
    /// detected.
    pub(crate) fn solve(
        &mut self,
        m: &DMatrix<f64>,
        phi_q: &DMatrix<f64>,
        f: &DVector<f64>,
        g: &DVector<f64>,
        x: &mut [f64],
        lambda: &mut [f64],
    ) -> Result<(), LinalgError> {
        let sys = Kkt {
            k: self.k,
            nc: self.nc,
            m: m.as_slice(),
            phi_q: phi_q.as_slice(),
            f: f.as_slice(),
            g: g.as_slice(),
        };
        match self.k + self.nc {
            0 => Ok(()),
            1 => sys.solve_fixed::<1>(x, lambda),
            2 => sys.solve_fixed::<2>(x, lambda),
            3 => sys.solve_fixed::<3>(x, lambda),
            4 => sys.solve_fixed::<4>(x, lambda),
            5 => sys.solve_fixed::<5>(x, lambda),
            6 => sys.solve_fixed::<6>(x, lambda),
            7 => sys.solve_fixed::<7>(x, lambda),
            8 => sys.solve_fixed::<8>(x, lambda),
            9 => sys.solve_fixed::<9>(x, lambda),
            10 => sys.solve_fixed::<10>(x, lambda),
            11 => sys.solve_fixed::<11>(x, lambda),
            12 => sys.solve_fixed::<12>(x, lambda),
            n => {
                sys.fill(&mut self.a, &mut self.b);
                eliminate_flat(n, &mut self.a, &mut self.b)?;
                x.copy_from_slice(&self.b[..self.k]);
                lambda.copy_from_slice(&self.b[self.k..]);
                Ok(())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every fixed-size kernel against the flat kernel on the same nonsymmetric,
    /// pivoting-heavy systems: equal to the last bit (same operations in the same
    /// order), and A x = b to 1e-12.
    #[test]
    fn fixed_kernels_equal_the_flat_elimination() {
        fn check<const N: usize>() {
            let mut seed = 0x9e37_79b9_7f4a_7c15_u64 ^ N as u64;
            let mut rnd = || {
                seed ^= seed << 13;
                seed ^= seed >> 7;
                seed ^= seed << 17;
                (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            };
            let a0: [[f64; N]; N] = std::array::from_fn(|_| std::array::from_fn(|_| rnd()));
            let b0: [f64; N] = std::array::from_fn(|_| rnd());
            let (mut a, mut b) = (a0, b0);
            eliminate::<N>(&mut a, &mut b).expect("regular");
            let mut af: Vec<f64> = a0.iter().flatten().copied().collect();
            let mut bf = b0.to_vec();
            eliminate_flat(N, &mut af, &mut bf).expect("regular");
            assert_eq!(b.to_vec(), bf, "n = {N}");
            for i in 0..N {
                let r: f64 = (0..N).map(|j| a0[i][j] * b[j]).sum::<f64>() - b0[i];
                assert!(r.abs() < 1e-12, "n = {N}: residual {r:e}");
            }
            // a zero column is singular at its index in both kernels
            let mut z = a0;
            for row in z.iter_mut() {
                row[N - 1] = 0.0;
            }
            let mut bz = b0;
            let e = eliminate::<N>(&mut z, &mut bz).unwrap_err();
            assert!(
                matches!(e, LinalgError::Singular { pivot_index, .. } if pivot_index == N - 1),
                "{e:?}"
            );
            // a NaN below the diagonal of the first column is taken as the pivot
            // (`total_cmp` order) and reported, by both kernels
            if N > 1 {
                let mut w = a0;
                w[N - 1][0] = f64::NAN;
                let (mut bw, mut wf, mut bwf) = (b0, w.concat(), b0.to_vec());
                for e in [
                    eliminate::<N>(&mut w, &mut bw).unwrap_err(),
                    eliminate_flat(N, &mut wf, &mut bwf).unwrap_err(),
                ] {
                    assert!(
                        matches!(e, LinalgError::Singular { pivot_index: 0, pivot, .. } if pivot.is_nan()),
                        "{e:?}"
                    );
                }
            }
        }
        check::<1>();
        check::<2>();
        check::<3>();
        check::<5>();
        check::<9>();
        check::<12>();
    }

    /// A KKT matrix [M Φᵀ; Φ 0] of size N with k coordinates: M = B Bᵀ + δ I
    /// (positive definite for δ > 0), Φ random (full rank almost surely).
    fn kkt<const N: usize>(k: usize, delta: f64, seed: u64) -> ([[f64; N]; N], [f64; N]) {
        let mut seed = seed;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let bm: Vec<f64> = (0..k * k).map(|_| rnd()).collect();
        let mut a = [[0.0; N]; N];
        for i in 0..k {
            for j in 0..k {
                a[i][j] = (0..k).map(|l| bm[i * k + l] * bm[j * k + l]).sum::<f64>();
            }
            a[i][i] += delta;
        }
        for r in k..N {
            for j in 0..k {
                let v = rnd();
                a[r][j] = v;
                a[j][r] = v;
            }
        }
        (a, std::array::from_fn(|_| rnd()))
    }

    /// The natural-order elimination of a KKT matrix with M positive definite
    /// equals the pivoted elimination to 1e-12 relative (two backward-stable
    /// solves of well-conditioned systems) and solves A x = b to 1e-12; it declines
    /// an indefinite M, a rank-deficient Φ and a NaN, and the pivoted kernel then
    /// solves the regular ones.
    #[test]
    fn natural_order_elimination_of_definite_systems() {
        fn check<const N: usize>(k: usize) {
            for seed in 1..20u64 {
                let (a0, b0) = kkt::<N>(k, 0.5, seed * 7919 + N as u64);
                let (mut a, mut b) = (a0, b0);
                assert!(
                    eliminate_structured::<N>(&mut a, &mut b, k, k),
                    "n = {N}, k = {k}"
                );
                let (mut ap, mut bp) = (a0, b0);
                eliminate::<N>(&mut ap, &mut bp).expect("regular");
                let scale = bp.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                for i in 0..N {
                    assert!(
                        (b[i] - bp[i]).abs() <= 1e-12 * scale,
                        "n = {N}: {b:?} vs {bp:?}"
                    );
                    let r: f64 = (0..N).map(|j| a0[i][j] * b[j]).sum::<f64>() - b0[i];
                    assert!(r.abs() < 1e-12, "n = {N}: residual {r:e}");
                }
            }
            // indefinite M: a negative eigenvalue direction on the diagonal
            let (mut a, mut b) = kkt::<N>(k, 0.5, 99);
            a[0][0] = -1.0;
            assert!(!eliminate_structured::<N>(&mut a, &mut b, k, k));
            // rank-deficient Φ (two equal rows): the Schur complement is singular
            if N - k >= 2 {
                let (mut a, mut b) = kkt::<N>(k, 0.5, 98);
                for j in 0..k {
                    a[k + 1][j] = a[k][j];
                    a[j][k + 1] = a[j][k];
                }
                assert!(!eliminate_structured::<N>(&mut a, &mut b, k, k));
            }
            let (mut a, mut b) = kkt::<N>(k, 0.5, 97);
            a[k - 1][k - 1] = f64::NAN;
            assert!(!eliminate_structured::<N>(&mut a, &mut b, k, k));
        }
        check::<3>(2);
        check::<5>(3);
        check::<9>(7);
        check::<12>(8);
    }

    /// Massless coordinates anywhere among the k (zero rows and columns of M, M
    /// positive definite on the others, constraints that make the problem
    /// regular): the structured elimination accepts the permuted system, and
    /// `SmallKkt::solve` equals the pivoted kernel on the original one to 1e-12.
    #[test]
    fn massless_coordinates_are_moved_behind_and_pivoted_with_the_constraints() {
        fn check<const N: usize>(k: usize, massless: &[usize]) {
            for seed in 1..12u64 {
                let (mut a0, b0) = kkt::<N>(k, 0.5, seed * 104_729 + N as u64);
                for &i in massless {
                    for j in 0..k {
                        a0[i][j] = 0.0;
                        a0[j][i] = 0.0;
                    }
                }
                let (mut ap, mut bp) = (a0, b0);
                eliminate::<N>(&mut ap, &mut bp).expect("regular");
                // structured path on the permuted system
                let (mut a, mut b) = (a0, b0);
                let (_, moved) = move_massless_behind(&mut a, &mut b, k, |i| a0[i][i]);
                assert_eq!(moved, massless.len(), "n = {N}");
                assert!(
                    eliminate_structured::<N>(&mut a, &mut b, k - moved, k),
                    "n = {N}"
                );
                // through SmallKkt (column-major M and Φ_q)
                let m = DMatrix::from_fn(k, k, |i, j| a0[i][j]);
                let phi_q = DMatrix::from_fn(N - k, k, |r, j| a0[k + r][j]);
                let f = DVector::from_fn(k, |i, _| b0[i]);
                let g = DVector::from_fn(N - k, |r, _| b0[k + r]);
                let (mut x, mut lambda) = (vec![0.0; k], vec![0.0; N - k]);
                SmallKkt::new(k, N - k)
                    .solve(&m, &phi_q, &f, &g, &mut x, &mut lambda)
                    .expect("regular");
                let got: Vec<f64> = x.iter().chain(&lambda).copied().collect();
                let scale = bp.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                for i in 0..N {
                    let e = (got[i] - bp[i]).abs();
                    assert!(
                        e <= 1e-12 * scale,
                        "n = {N}, {massless:?}: {got:?} vs {bp:?}"
                    );
                }
            }
        }
        check::<5>(3, &[0]);
        check::<9>(7, &[2]);
        check::<9>(7, &[1, 5]);
        check::<12>(9, &[0, 4, 8]);
    }

    /// `SmallKkt::solve` with a massless coordinate (a zero row and column of M,
    /// the loader's cylinder length) in the middle, moved behind and pivoted with
    /// the constraint: x and λ satisfy both block rows to 1e-12, and λ is the
    /// exact 0.5 the massless row forces.
    #[test]
    fn massless_coordinate_gives_the_exact_solution() {
        let (k, nc) = (3, 1);
        // M = diag(2, 0, 1); the constraint q0 + q1 + q2 = g makes it regular
        let m = DMatrix::from_row_slice(k, k, &[2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
        let phi_q = DMatrix::from_row_slice(nc, k, &[1.0, 1.0, 1.0]);
        let f = DVector::from_vec(vec![1.0, 0.5, -2.0]);
        let g = DVector::from_vec(vec![0.25]);
        let (mut x, mut lambda) = (vec![0.0; k], vec![0.0; nc]);
        SmallKkt::new(k, nc)
            .solve(&m, &phi_q, &f, &g, &mut x, &mut lambda)
            .expect("regular");
        // second row: 0 · x1 + λ = 0.5, so λ = 0.5 exactly
        assert!((lambda[0] - 0.5).abs() < 1e-12, "{lambda:?}");
        for i in 0..k {
            let r = m[(i, i)] * x[i] + lambda[0] - f[i];
            assert!(r.abs() < 1e-12, "row {i}: {r:e}");
        }
        assert!((x.iter().sum::<f64>() - g[0]).abs() < 1e-12, "{x:?}");
    }

    /// The symmetric (LDLᵀ) phases read the upper triangle only: garbage in the
    /// strictly lower triangle of a symmetric KKT matrix (definite, or with
    /// massless coordinates moved behind) leaves the structured result unchanged
    /// to the last bit, while the pivoted LU, which reads it, gives another answer
    /// (so the test would fail for a full-matrix kernel); the result equals the
    /// pivoted elimination of the symmetric matrix to 1e-12 relative.
    #[test]
    fn symmetric_phases_read_the_upper_triangle_only() {
        fn check<const N: usize>(k: usize, massless: &[usize]) {
            for seed in 1..8u64 {
                let (mut a0, b0) = kkt::<N>(k, 0.5, seed * 6_151 + N as u64);
                for &i in massless {
                    for j in 0..k {
                        a0[i][j] = 0.0;
                        a0[j][i] = 0.0;
                    }
                }
                let (mut b0, diag) = (b0, std::array::from_fn::<f64, N, _>(|i| a0[i][i]));
                let (_, moved) = move_massless_behind(&mut a0, &mut b0, k, |i| diag[i]);
                assert_eq!(moved, massless.len());
                let mut garbage = a0;
                for i in 0..N {
                    for j in 0..i {
                        garbage[i][j] = 3.0 + (i * N + j) as f64 * (seed as f64 + 0.5);
                    }
                }
                let (mut a, mut b) = (a0, b0);
                assert!(eliminate_structured::<N>(&mut a, &mut b, k - moved, k));
                let (mut ag, mut bg) = (garbage, b0);
                assert!(eliminate_structured::<N>(&mut ag, &mut bg, k - moved, k));
                assert_eq!(b, bg, "n = {N}, {massless:?}");
                let (mut ap, mut bp) = (a0, b0);
                eliminate::<N>(&mut ap, &mut bp).expect("regular");
                let scale = bp.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                for i in 0..N {
                    assert!((b[i] - bp[i]).abs() <= 1e-12 * scale, "{b:?} vs {bp:?}");
                }
                let (mut al, mut bl) = (garbage, b0);
                if eliminate::<N>(&mut al, &mut bl).is_ok() {
                    let d = (0..N).fold(0.0f64, |m, i| m.max((bl[i] - bp[i]).abs()));
                    assert!(
                        d > 1e-6 * scale,
                        "n = {N}: the LU ignored the lower triangle"
                    );
                }
            }
        }
        check::<3>(2, &[]);
        check::<5>(3, &[]);
        check::<9>(7, &[]);
        check::<12>(8, &[]);
        check::<5>(3, &[0]);
        check::<9>(7, &[2]);
        check::<12>(9, &[0, 4, 8]);
    }

    /// Through `SmallKkt::solve` with every coordinate massive: an M whose
    /// strictly upper triangle is garbage gives, to the last bit, the solution of
    /// the symmetric M with its lower triangle (the documented contract: M must be
    /// symmetric, one triangle is read), and that solves the symmetric system to
    /// 1e-12.
    #[test]
    fn small_kkt_reads_the_lower_triangle_of_m() {
        const N: usize = 9;
        let k = 7;
        let (a0, b0) = kkt::<N>(k, 0.5, 4_242);
        let m = DMatrix::from_fn(k, k, |i, j| a0[i][j]);
        let m_upper_garbage = DMatrix::from_fn(k, k, |i, j| if i < j { -7.0 } else { a0[i][j] });
        let phi_q = DMatrix::from_fn(N - k, k, |r, j| a0[k + r][j]);
        let f = DVector::from_fn(k, |i, _| b0[i]);
        let g = DVector::from_fn(N - k, |r, _| b0[k + r]);
        let mut kkt_solve = SmallKkt::new(k, N - k);
        let solve = |s: &mut SmallKkt, m: &DMatrix<f64>| {
            let (mut x, mut lambda) = (vec![0.0; k], vec![0.0; N - k]);
            s.solve(m, &phi_q, &f, &g, &mut x, &mut lambda)
                .expect("regular");
            x.into_iter().chain(lambda).collect::<Vec<f64>>()
        };
        let sym = solve(&mut kkt_solve, &m);
        assert_eq!(solve(&mut kkt_solve, &m_upper_garbage), sym);
        for i in 0..N {
            let r: f64 = (0..N).map(|j| a0[i][j] * sym[j]).sum::<f64>() - b0[i];
            assert!(r.abs() < 1e-12, "row {i}: residual {r:e}");
        }
    }
}
