//! Allocation-free dense linear algebra for the small systems solved every time step.
//!
//! Everything here works on [`nalgebra::DMatrix<f64>`] and plain `f64` slices and is
//! aimed at small dense systems (dimension up to a few dozen):
//!
//! * [`LuWorkspace`] — LU factorisation with partial pivoting, solves with `A` and the
//!   inverse.
//! * [`CholeskyWorkspace`] — Cholesky factorisation of symmetric positive definite
//!   matrices (e.g. mass matrices, operational space inertia).
//! * [`mat_mul_into`], a product that writes into a caller-owned output (infallible:
//!   its shapes are fixed at construction).
//! * SVD based diagnostics ([`singular_values`], [`min_singular_value`],
//!   [`null_space`]) — these allocate and are meant for set-up and
//!   diagnostics, not for the per-step hot path.
//!
//! # Allocation
//!
//! The workspaces allocate their storage once in `new`; `factor`, the solves, the
//! inverse and the product helper never touch the heap. The product
//! helper is written as a plain loop on purpose: nalgebra's `gemm` hands matrices
//! larger than 5×5 to `matrixmultiply`, which allocates packing buffers on every call.
//!
//! # Errors instead of panics
//!
//! Every dimension mismatch of a factorisation or solve is reported as
//! [`LinalgError::Dimension`] (checked in release builds too — the checks are O(1));
//! non-finite input is reported as
//! [`LinalgError::NonFinite`] instead of silently producing NaN.

use nalgebra::DMatrix;
use thiserror::Error;

/// Default relative pivot threshold of [`LuWorkspace`] and [`CholeskyWorkspace`].
pub const DEFAULT_PIVOT_TOLERANCE: f64 = 1e-13;

/// Default relative symmetry tolerance of [`CholeskyWorkspace`].
pub const DEFAULT_SYMMETRY_TOLERANCE: f64 = 1e-10;

/// Errors of the linear algebra routines.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LinalgError {
    /// An operand has the wrong shape. Vectors are reported as `(len, 1)`.
    #[error("dimension mismatch in {op}: {operand} should be {expected:?} (rows, cols) but is {found:?}")]
    Dimension {
        /// The operation that was called.
        op: &'static str,
        /// Which operand has the wrong shape.
        operand: &'static str,
        /// Expected shape `(rows, cols)`.
        expected: (usize, usize),
        /// Actual shape `(rows, cols)`.
        found: (usize, usize),
    },
    /// LU factorisation met a pivot that is zero or negligible relative to the largest
    /// absolute entry of the matrix.
    #[error("matrix is singular to working precision: |pivot| = {pivot:e} at elimination step {pivot_index} is below the threshold {threshold:e} (relative tolerance x max|A|)")]
    Singular {
        /// Elimination step (0-based column) at which the pivot was too small.
        pivot_index: usize,
        /// The (largest available) pivot value at that step.
        pivot: f64,
        /// The absolute threshold the pivot was compared with.
        threshold: f64,
    },
    /// Cholesky factorisation met a non-positive (or negligible) diagonal element.
    #[error("matrix is not positive definite: reduced diagonal element {index} is {value:e} (threshold {threshold:e})")]
    NotPositiveDefinite {
        /// Index of the offending diagonal element (0-based).
        index: usize,
        /// The reduced diagonal value `a_jj - Σ l_jk²`.
        value: f64,
        /// The absolute threshold the value was compared with.
        threshold: f64,
    },
    /// A matrix handed to the Cholesky factorisation is not symmetric.
    #[error("matrix is not symmetric: |a[{row},{col}] - a[{col},{row}]| = {asymmetry:e} exceeds {threshold:e}")]
    NotSymmetric {
        /// Row of the offending entry.
        row: usize,
        /// Column of the offending entry.
        col: usize,
        /// Absolute difference between the entry and its transpose partner.
        asymmetry: f64,
        /// The absolute threshold used.
        threshold: f64,
    },
    /// An input contains NaN or an infinity.
    #[error("non-finite value {value} in {op} input {operand} at ({row}, {col})")]
    NonFinite {
        /// The operation that was called.
        op: &'static str,
        /// Which operand is non-finite.
        operand: &'static str,
        /// Row of the first non-finite entry.
        row: usize,
        /// Column of the first non-finite entry (0 for vectors).
        col: usize,
        /// The offending value.
        value: f64,
    },
    /// A solve was requested before a successful factorisation.
    #[error("{op} called on a workspace without a valid factorisation (call factor first; the last factor call failed or none was made)")]
    NotFactored {
        /// The operation that was called.
        op: &'static str,
    },
    /// The requested null-space dimension exceeds the number of columns.
    #[error("null space of dimension {dim} requested for a matrix with only {cols} columns")]
    NullSpaceDimension {
        /// Requested dimension.
        dim: usize,
        /// Number of columns of the matrix.
        cols: usize,
    },
    /// An SVD of an empty matrix was requested.
    #[error("{op} of an empty {rows}x{cols} matrix")]
    Empty {
        /// The operation that was called.
        op: &'static str,
        /// Rows of the matrix.
        rows: usize,
        /// Columns of the matrix.
        cols: usize,
    },
    /// The iterative SVD did not converge.
    #[error("SVD of a {rows}x{cols} matrix did not converge")]
    SvdNoConvergence {
        /// Rows of the matrix.
        rows: usize,
        /// Columns of the matrix.
        cols: usize,
    },
    /// A tolerance parameter is negative or not finite.
    #[error("invalid tolerance {name} = {value}: must be finite and non-negative")]
    InvalidTolerance {
        /// Name of the parameter.
        name: &'static str,
        /// Offending value.
        value: f64,
    },
}

fn check_shape(
    op: &'static str,
    operand: &'static str,
    m: &DMatrix<f64>,
    expected: (usize, usize),
) -> Result<(), LinalgError> {
    if m.shape() != expected {
        return Err(LinalgError::Dimension {
            op,
            operand,
            expected,
            found: m.shape(),
        });
    }
    Ok(())
}

fn check_len(
    op: &'static str,
    operand: &'static str,
    v: &[f64],
    expected: usize,
) -> Result<(), LinalgError> {
    if v.len() != expected {
        return Err(LinalgError::Dimension {
            op,
            operand,
            expected: (expected, 1),
            found: (v.len(), 1),
        });
    }
    Ok(())
}

/// Returns the first non-finite entry of a column-major `rows`-row slice as an error.
fn check_finite(
    op: &'static str,
    operand: &'static str,
    data: &[f64],
    rows: usize,
) -> Result<(), LinalgError> {
    if let Some((i, &value)) = data.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        let rows = rows.max(1);
        return Err(LinalgError::NonFinite {
            op,
            operand,
            row: i % rows,
            col: i / rows,
            value,
        });
    }
    Ok(())
}

/// max |a_ij| of a column-major `rows`-row slice, or its first non-finite entry as
/// the error of [`check_finite`]. Four independent accumulators, so the loop has no
/// chain of dependent `max`es (this is a quarter of a small LU otherwise).
fn max_abs_finite(
    op: &'static str,
    operand: &'static str,
    data: &[f64],
    rows: usize,
) -> Result<f64, LinalgError> {
    let (mut m, mut z) = ([0.0_f64; 4], [0.0_f64; 4]);
    let chunks = data.chunks_exact(4);
    let tail = chunks.remainder();
    for c in chunks {
        for i in 0..4 {
            m[i] = m[i].max(c[i].abs());
            z[i] += c[i] * 0.0; // NaN if c[i] is NaN or ±∞
        }
    }
    for (i, v) in tail.iter().enumerate() {
        m[i] = m[i].max(v.abs());
        z[i] += v * 0.0;
    }
    if (z[0] + z[1] + z[2] + z[3]).is_nan() {
        check_finite(op, operand, data, rows)?;
    }
    Ok(m[0].max(m[1]).max(m[2].max(m[3])))
}

fn check_tolerance(name: &'static str, value: f64) -> Result<f64, LinalgError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(LinalgError::InvalidTolerance { name, value })
    }
}

// ---------------------------------------------------------------------------
// LU
// ---------------------------------------------------------------------------

/// Left-looking column Cholesky `A = L Lᵀ` in place on the lower triangle of the
/// column-major `n × n` slice `l` (Golub & Van Loan, *Matrix Computations*, 4th ed.,
/// Alg. 4.2.1). A reduced diagonal element `d ≤ threshold`, `≤ 0` or not finite is
/// [`LinalgError::NotPositiveDefinite`]. With `inv`, 1 / L_ii is stored there too.
pub(crate) fn cholesky_factor_in_place(
    l: &mut [f64],
    n: usize,
    threshold: f64,
    mut inv: Option<&mut [f64]>,
) -> Result<(), LinalgError> {
    for j in 0..n {
        let (left, right) = l.split_at_mut(j * n);
        let col_j = &mut right[..n];
        for k in 0..j {
            let col_k = &left[k * n..(k + 1) * n];
            let l_jk = col_k[j];
            if l_jk != 0.0 {
                for i in j..n {
                    col_j[i] -= col_k[i] * l_jk;
                }
            }
        }
        let d = col_j[j];
        if d <= threshold || d <= 0.0 || !d.is_finite() {
            return Err(LinalgError::NotPositiveDefinite {
                index: j,
                value: d,
                threshold,
            });
        }
        let s = d.sqrt();
        col_j[j] = s;
        let r = 1.0 / s;
        if let Some(inv) = inv.as_deref_mut() {
            inv[j] = r;
        }
        for v in &mut col_j[(j + 1)..n] {
            *v *= r;
        }
    }
    Ok(())
}

/// `b ← A⁻¹ b` with the factor of [`cholesky_factor_in_place`]: L y = b (column
/// oriented), then Lᵀ x = y (dot-product oriented). Divides by L_ii, or multiplies
/// by the stored reciprocals `inv` when given (faster: a division's latency would
/// chain the substitutions).
pub(crate) fn cholesky_solve_in_place(l: &[f64], n: usize, inv: Option<&[f64]>, b: &mut [f64]) {
    let scale = |v: f64, k: usize, d: f64| match inv {
        Some(inv) => v * inv[k],
        None => v / d,
    };
    for k in 0..n {
        let col = &l[k * n..(k + 1) * n];
        let bk = scale(b[k], k, col[k]);
        b[k] = bk;
        if bk != 0.0 {
            for i in (k + 1)..n {
                b[i] -= col[i] * bk;
            }
        }
    }
    for k in (0..n).rev() {
        let col = &l[k * n..(k + 1) * n];
        let mut s = b[k];
        for i in (k + 1)..n {
            s -= col[i] * b[i];
        }
        b[k] = scale(s, k, col[k]);
    }
}

/// Preallocated LU factorisation `P A = L U` with partial (row) pivoting for an `n × n`
/// matrix.
///
/// Create it once with [`LuWorkspace::new`], then call [`factor`](Self::factor) and the
/// solves every step; none of them allocates.
///
/// ```text
/// let mut lu = LuWorkspace::new(3);
/// lu.factor(&a)?;
/// lu.solve_in_place(&mut b)?; // b now holds A⁻¹ b
/// ```
#[derive(Debug, Clone)]
pub struct LuWorkspace {
    n: usize,
    /// Packed factors, column-major `n × n`: strict lower part is `L` (unit diagonal
    /// implied), upper part including the diagonal is `U`.
    lu: Vec<f64>,
    /// `piv[k]` is the row swapped with row `k` at elimination step `k` (LAPACK style).
    piv: Vec<usize>,
    /// `+1` or `-1`: sign of the row permutation.
    perm_sign: f64,
    rel_tol: f64,
    factored: bool,
}

/// The largest size [`small_size!`] makes a compile-time constant.
const SMALL: usize = 12;

/// Calls `$f` with the dimension `$n` as a constant for n ≤ 12 (so that the
/// `#[inline(always)]` kernels below are compiled once per small size, with their
/// loops unrolled and bounds checks folded away: the 5 × 5 to 12 × 12 systems of the
/// small machines factor several times faster), and with the variable `$n` above.
macro_rules! small_size {
    ($n:expr, |$c:ident| $f:expr) => {
        match $n {
            1 => {
                let $c = 1;
                $f
            }
            2 => {
                let $c = 2;
                $f
            }
            3 => {
                let $c = 3;
                $f
            }
            4 => {
                let $c = 4;
                $f
            }
            5 => {
                let $c = 5;
                $f
            }
            6 => {
                let $c = 6;
                $f
            }
            7 => {
                let $c = 7;
                $f
            }
            8 => {
                let $c = 8;
                $f
            }
            9 => {
                let $c = 9;
                $f
            }
            10 => {
                let $c = 10;
                $f
            }
            11 => {
                let $c = 11;
                $f
            }
            12 => {
                let $c = 12;
                $f
            }
            _ => {
                let $c = $n;
                $f
            }
        }
    };
}

/// `dst ← src` (equal lengths), with the length a compile-time constant up to 12
/// ([`small_size!`]): the copies of a few entries on the per-step path become
/// moves instead of calls of `memcpy`.
#[inline(always)]
pub(crate) fn copy_small(dst: &mut [f64], src: &[f64]) {
    let n = dst.len();
    small_size!(n, |c| dst[..c].copy_from_slice(&src[..c]));
}

/// `out ← [a; b]` column by column for column-major `a` (`na` rows) and `b`
/// (`nb` rows) with the same columns: each column of `out` is a's column followed
/// by b's (copies of a few entries as in [`copy_small`]).
pub(crate) fn stack_rows_into(a: &[f64], b: &[f64], out: &mut [f64], (na, nb): (usize, usize)) {
    if na + nb == 0 {
        return;
    }
    for (j, col) in out.chunks_exact_mut(na + nb).enumerate() {
        let (ca, cb) = col.split_at_mut(na);
        copy_small(ca, &a[j * na..(j + 1) * na]);
        copy_small(cb, &b[j * nb..(j + 1) * nb]);
    }
}

/// `out ← out + scale · A x` for a column-major `A` with `out.len()` rows and
/// `x.len()` columns (`a` its storage), column by column; each entry's sum in the
/// order of the columns, the columns with x_j = 0 skipped. The row count is a
/// compile-time constant up to 12 ([`small_size!`]).
#[inline]
pub(crate) fn mat_vec_add(a: &[f64], x: &[f64], scale: f64, out: &mut [f64]) {
    let m = out.len();
    small_size!(m, |rows| mat_vec_add_kernel(a, x, scale, out, rows));
}

/// `out ← out − c A x` for a symmetric column-major k × k `A` (`a`, `k =
/// out.len()`, symmetric bit for bit, as the CRBA and generated code write M),
/// each entry's sum in the order of j from +0: up to k = 12 as a sum of columns
/// (vectorised across rows, the size a compile-time constant, [`small_size!`]),
/// above as the dot products of the columns (column i is row i), the same
/// numbers.
#[inline]
pub(crate) fn sub_scaled_symmetric_product(a: &[f64], x: &[f64], c: f64, out: &mut [f64]) {
    let k = out.len();
    small_size!(k, |n| sub_scaled_symmetric_kernel(a, x, c, out, n));
}

#[inline(always)]
fn sub_scaled_symmetric_kernel(a: &[f64], x: &[f64], c: f64, out: &mut [f64], k: usize) {
    if k == 0 {
        return;
    }
    if k <= SMALL {
        // Σ_j a_ij x_j as a sum of columns (the same additions in the same order:
        // column i is row i), which vectorises across i where the dot products of
        // the rows cannot (each is one chain of dependent additions)
        let (a, x) = (&a[..k * k], &x[..k]);
        let mut acc = [0.0; SMALL];
        for (j, &xj) in x.iter().enumerate() {
            for i in 0..k {
                acc[i] += a[j * k + i] * xj;
            }
        }
        for (o, &v) in out[..k].iter_mut().zip(&acc) {
            *o -= c * v;
        }
        return;
    }
    let x = &x[..k];
    for (o, row) in out[..k].iter_mut().zip(a[..k * k].chunks_exact(k)) {
        let mut v = 0.0;
        for (aij, xj) in row.iter().zip(x) {
            v += aij * xj;
        }
        *o -= c * v;
    }
}

#[inline(always)]
fn mat_vec_add_kernel(a: &[f64], x: &[f64], scale: f64, out: &mut [f64], m: usize) {
    if m == 0 {
        return;
    }
    let out = &mut out[..m];
    for (col, &xj) in a.chunks_exact(m).zip(x) {
        if xj != 0.0 {
            let s = scale * xj;
            for (o, &v) in out.iter_mut().zip(&col[..m]) {
                *o += v * s;
            }
        }
    }
}

/// `P A = L U` in place on the column-major `n × n` matrix `lu` (partial pivoting,
/// Golub & Van Loan, *Matrix Computations*, 4th ed., Alg. 3.4.1, column oriented);
/// the pivot rows into `piv`. Returns the sign of the permutation, or the first
/// pivot with |pivot| ≤ `threshold` (or zero) as an error.
#[inline(always)]
pub(crate) fn lu_factor_kernel(
    lu: &mut [f64],
    piv: &mut [usize],
    n: usize,
    threshold: f64,
) -> Result<f64, LinalgError> {
    let lu = &mut lu[..n * n];
    let piv = &mut piv[..n];
    let mut sign = 1.0;
    for k in 0..n {
        // Pivot search in column k, rows k..n.
        let col_k = &lu[k * n..(k + 1) * n];
        let mut p = k;
        let mut pmax = col_k[k].abs();
        for (i, v) in col_k.iter().enumerate().skip(k + 1) {
            if v.abs() > pmax {
                pmax = v.abs();
                p = i;
            }
        }
        if pmax <= threshold || pmax == 0.0 {
            return Err(LinalgError::Singular {
                pivot_index: k,
                pivot: col_k[p],
                threshold,
            });
        }
        piv[k] = p;
        if p != k {
            sign = -sign;
            for col in lu.chunks_exact_mut(n) {
                col.swap(k, p);
            }
        }
        let (left, right) = lu.split_at_mut((k + 1) * n);
        let col_k = &mut left[k * n..];
        let inv_pivot = 1.0 / col_k[k];
        for v in &mut col_k[k + 1..] {
            *v *= inv_pivot;
        }
        // Rank-1 update of the trailing block, column by column.
        for col_j in right.chunks_exact_mut(n) {
            let u_kj = col_j[k];
            if u_kj != 0.0 {
                for (x, l) in col_j[k + 1..].iter_mut().zip(&col_k[k + 1..]) {
                    *x -= l * u_kj;
                }
            }
        }
    }
    Ok(sign)
}

/// `b ← A⁻¹ b` with the factors of [`lu_factor_kernel`].
#[inline(always)]
pub(crate) fn lu_solve_kernel(lu: &[f64], piv: &[usize], b: &mut [f64], n: usize) {
    let lu = &lu[..n * n];
    let b = &mut b[..n];
    for (k, &p) in piv[..n].iter().enumerate() {
        if p != k {
            b.swap(k, p);
        }
    }
    // Forward substitution with unit lower triangular L (column oriented).
    for k in 0..n {
        let bk = b[k];
        if bk != 0.0 {
            let col = &lu[k * n..(k + 1) * n];
            for (x, l) in b[k + 1..].iter_mut().zip(&col[k + 1..]) {
                *x -= l * bk;
            }
        }
    }
    // Back substitution with U (column oriented).
    for k in (0..n).rev() {
        let col = &lu[k * n..(k + 1) * n];
        b[k] /= col[k];
        let bk = b[k];
        if bk != 0.0 {
            for (x, u) in b[..k].iter_mut().zip(&col[..k]) {
                *x -= u * bk;
            }
        }
    }
}

impl LuWorkspace {
    /// Allocates a workspace for `n × n` matrices with the default relative pivot
    /// threshold [`DEFAULT_PIVOT_TOLERANCE`].
    pub fn new(n: usize) -> Self {
        Self {
            n,
            lu: vec![0.0; n * n],
            piv: vec![0; n],
            perm_sign: 1.0,
            rel_tol: DEFAULT_PIVOT_TOLERANCE,
            factored: false,
        }
    }

    /// Factors `a` and solves `a x = b` in place: [`LuWorkspace::factor`] then
    /// [`LuWorkspace::solve_in_place`], for a system used once.
    pub fn factor_solve(&mut self, a: &DMatrix<f64>, b: &mut [f64]) -> Result<(), LinalgError> {
        self.factor(a)?;
        self.solve_in_place(b)
    }

    /// Changes the relative pivot threshold (default [`DEFAULT_PIVOT_TOLERANCE`]).
    pub fn set_tolerance(&mut self, rel_tol: f64) -> Result<(), LinalgError> {
        self.rel_tol = check_tolerance("rel_tol", rel_tol)?;
        Ok(())
    }

    /// The relative pivot threshold in use.
    pub fn tolerance(&self) -> f64 {
        self.rel_tol
    }

    /// The matrix dimension `n` this workspace was created for.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// Factors `a` (copied into the workspace; `a` is not modified).
    ///
    /// # Errors
    /// * [`LinalgError::Dimension`] if `a` is not `n × n`,
    /// * [`LinalgError::NonFinite`] if `a` contains NaN or ±∞,
    /// * [`LinalgError::Singular`] if a pivot satisfies `|pivot| <= rel_tol · max|a_ij|`
    ///   (also for the zero matrix).
    ///
    /// After an error the workspace holds no valid factorisation.
    pub fn factor(&mut self, a: &DMatrix<f64>) -> Result<(), LinalgError> {
        const OP: &str = "LuWorkspace::factor";
        self.factored = false;
        let n = self.n;
        check_shape(OP, "a", a, (n, n))?;
        let max_abs = max_abs_finite(OP, "a", a.as_slice(), n)?;
        self.lu.copy_from_slice(a.as_slice());
        let threshold = self.rel_tol * max_abs;
        let sign = small_size!(n, |c| lu_factor_kernel(
            &mut self.lu,
            &mut self.piv,
            c,
            threshold
        ))?;
        self.perm_sign = sign;
        self.factored = true;
        Ok(())
    }

    fn ensure_factored(&self, op: &'static str) -> Result<(), LinalgError> {
        if self.factored {
            Ok(())
        } else {
            Err(LinalgError::NotFactored { op })
        }
    }

    /// Solves `A x = b` for one right-hand side, overwriting `b` with `x`.
    fn solve_slice(&self, b: &mut [f64]) {
        let n = self.n;
        small_size!(n, |c| lu_solve_kernel(&self.lu, &self.piv, b, c));
    }

    /// Solves `A x = b`, overwriting `b` (length `n`) with `x`.
    ///
    /// # Errors
    /// [`LinalgError::NotFactored`] without a successful factorisation,
    /// [`LinalgError::Dimension`] if `b.len() != n`.
    pub fn solve_in_place(&self, b: &mut [f64]) -> Result<(), LinalgError> {
        const OP: &str = "LuWorkspace::solve_in_place";
        self.ensure_factored(OP)?;
        check_len(OP, "b", b, self.n)?;
        self.solve_slice(b);
        Ok(())
    }

    /// Solves `A X = B` for every column of `B` (`n × m`), overwriting `B` with `X`.
    ///
    /// # Errors
    /// [`LinalgError::NotFactored`], or [`LinalgError::Dimension`] if `B` does not have
    /// `n` rows.
    pub fn solve_matrix_in_place(&self, b: &mut DMatrix<f64>) -> Result<(), LinalgError> {
        const OP: &str = "LuWorkspace::solve_matrix_in_place";
        self.ensure_factored(OP)?;
        if b.nrows() != self.n {
            return Err(LinalgError::Dimension {
                op: OP,
                operand: "b",
                expected: (self.n, b.ncols()),
                found: b.shape(),
            });
        }
        if self.n == 0 {
            return Ok(());
        }
        for col in b.as_mut_slice().chunks_exact_mut(self.n) {
            self.solve_slice(col);
        }
        Ok(())
    }

    /// Writes `A⁻¹` into `out` (`n × n`).
    ///
    /// Prefer the solves when only `A⁻¹ b` is needed.
    ///
    /// # Errors
    /// [`LinalgError::NotFactored`], or [`LinalgError::Dimension`] if `out` is not `n × n`.
    pub fn inverse_into(&self, out: &mut DMatrix<f64>) -> Result<(), LinalgError> {
        const OP: &str = "LuWorkspace::inverse_into";
        self.ensure_factored(OP)?;
        check_shape(OP, "out", out, (self.n, self.n))?;
        out.fill_with_identity();
        self.solve_matrix_in_place(out)
    }
}

// ---------------------------------------------------------------------------
// Cholesky
// ---------------------------------------------------------------------------

/// Preallocated Cholesky factorisation `A = L Lᵀ` of a symmetric positive definite
/// `n × n` matrix.
///
/// [`factor`](Self::factor) checks symmetry (relative tolerance
/// [`DEFAULT_SYMMETRY_TOLERANCE`] of `max|a_ij|`, configurable; 0 disables the check)
/// and then reads only the lower triangle.
#[derive(Debug, Clone)]
pub struct CholeskyWorkspace {
    n: usize,
    /// Column-major `n × n`; the lower triangle including the diagonal holds `L`.
    l: Vec<f64>,
    rel_tol: f64,
    sym_tol: f64,
    factored: bool,
}

impl CholeskyWorkspace {
    /// Allocates a workspace for `n × n` matrices with the default thresholds.
    pub fn new(n: usize) -> Self {
        Self {
            n,
            l: vec![0.0; n * n],
            rel_tol: DEFAULT_PIVOT_TOLERANCE,
            sym_tol: DEFAULT_SYMMETRY_TOLERANCE,
            factored: false,
        }
    }

    /// Sets the relative positivity threshold: a reduced diagonal element `d` is
    /// rejected when `d <= rel_tol · max_i a_ii`.
    pub fn set_tolerance(&mut self, rel_tol: f64) -> Result<(), LinalgError> {
        self.rel_tol = check_tolerance("rel_tol", rel_tol)?;
        Ok(())
    }

    /// The matrix dimension `n` this workspace was created for.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// Whether the last call to [`factor`](Self::factor) succeeded.
    pub fn is_factored(&self) -> bool {
        self.factored
    }

    /// Factors the symmetric positive definite matrix `a`.
    ///
    /// # Errors
    /// * [`LinalgError::Dimension`] if `a` is not `n × n`,
    /// * [`LinalgError::NonFinite`] for NaN/∞ entries,
    /// * [`LinalgError::NotSymmetric`] if `|a_ij − a_ji| > sym_tol · max|a|`,
    /// * [`LinalgError::NotPositiveDefinite`] if a reduced diagonal element is
    ///   `<= rel_tol · max_i a_ii` (in particular `<= 0`).
    pub fn factor(&mut self, a: &DMatrix<f64>) -> Result<(), LinalgError> {
        const OP: &str = "CholeskyWorkspace::factor";
        self.factored = false;
        let n = self.n;
        check_shape(OP, "a", a, (n, n))?;
        let src = a.as_slice();
        check_finite(OP, "a", src, n)?;
        if self.sym_tol > 0.0 {
            let max_abs = src.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let threshold = self.sym_tol * max_abs;
            for j in 0..n {
                for i in (j + 1)..n {
                    let asym = (src[j * n + i] - src[i * n + j]).abs();
                    if asym > threshold {
                        return Err(LinalgError::NotSymmetric {
                            row: i,
                            col: j,
                            asymmetry: asym,
                            threshold,
                        });
                    }
                }
            }
        }
        let max_diag = (0..n).fold(0.0_f64, |m, i| m.max(src[i * n + i]));
        let threshold = self.rel_tol * max_diag;
        self.l.copy_from_slice(src);
        cholesky_factor_in_place(&mut self.l, n, threshold, None)?;
        self.factored = true;
        Ok(())
    }

    fn solve_slice(&self, b: &mut [f64]) {
        cholesky_solve_in_place(&self.l, self.n, None, b);
    }

    fn ensure_factored(&self, op: &'static str) -> Result<(), LinalgError> {
        if self.factored {
            Ok(())
        } else {
            Err(LinalgError::NotFactored { op })
        }
    }

    /// Solves `A x = b` in place after a successful [`CholeskyWorkspace::factor`]
    /// (checked by debug assertions only: for hot paths that just factored).
    pub fn solve_factored(&self, b: &mut [f64]) {
        debug_assert!(self.factored && b.len() == self.n);
        self.solve_slice(b);
    }

    /// Solves `A x = b`, overwriting `b` (length `n`) with `x`.
    ///
    /// # Errors
    /// [`LinalgError::NotFactored`], or [`LinalgError::Dimension`] if `b.len() != n`.
    pub fn solve_in_place(&self, b: &mut [f64]) -> Result<(), LinalgError> {
        const OP: &str = "CholeskyWorkspace::solve_in_place";
        self.ensure_factored(OP)?;
        check_len(OP, "b", b, self.n)?;
        self.solve_slice(b);
        Ok(())
    }

    /// Solves `A X = B` column by column, overwriting `B` (`n × m`) with `X`.
    ///
    /// # Errors
    /// [`LinalgError::NotFactored`], or [`LinalgError::Dimension`] if `B` does not have
    /// `n` rows.
    pub fn solve_matrix_in_place(&self, b: &mut DMatrix<f64>) -> Result<(), LinalgError> {
        const OP: &str = "CholeskyWorkspace::solve_matrix_in_place";
        self.ensure_factored(OP)?;
        if b.nrows() != self.n {
            return Err(LinalgError::Dimension {
                op: OP,
                operand: "b",
                expected: (self.n, b.ncols()),
                found: b.shape(),
            });
        }
        if self.n == 0 {
            return Ok(());
        }
        for col in b.as_mut_slice().chunks_exact_mut(self.n) {
            self.solve_slice(col);
        }
        Ok(())
    }

    /// Writes `A⁻¹` into `out` (`n × n`).
    ///
    /// # Errors
    /// [`LinalgError::NotFactored`], or [`LinalgError::Dimension`] if `out` is not `n × n`.
    pub fn inverse_into(&self, out: &mut DMatrix<f64>) -> Result<(), LinalgError> {
        const OP: &str = "CholeskyWorkspace::inverse_into";
        self.ensure_factored(OP)?;
        check_shape(OP, "out", out, (self.n, self.n))?;
        out.fill_with_identity();
        self.solve_matrix_in_place(out)
    }
}

// ---------------------------------------------------------------------------
// Products
// ---------------------------------------------------------------------------

/// `out = a · b` for `a: m × k`, `b: k × n`, `out: m × n`. Allocation-free. The
/// shapes are fixed when the workspaces are made, so a mismatch is a programming
/// error: checked by debug assertions (and by slice bounds in release builds).
pub fn mat_mul_into(a: &DMatrix<f64>, b: &DMatrix<f64>, out: &mut DMatrix<f64>) {
    let (m, k) = a.shape();
    let n = b.ncols();
    debug_assert_eq!(
        b.nrows(),
        k,
        "mat_mul_into: b has {} rows, a has {k} columns",
        b.nrows()
    );
    debug_assert_eq!(out.shape(), (m, n), "mat_mul_into: out shape");
    let (ad, bd) = (a.as_slice(), b.as_slice());
    let od = out.as_mut_slice();
    small_size!(m, |rows| mat_mul_kernel(ad, bd, od, rows, k, n));
}

/// `out = a · b` on column-major slices: `a` is `rows × k` with k = `a.len() / rows`,
/// `out` is `rows × n` with n = `out.len() / rows` (the products of
/// [`mat_mul_into`], for callers that hold the storage).
pub(crate) fn mat_mul_slices(a: &[f64], b: &[f64], out: &mut [f64], rows: usize) {
    if rows == 0 {
        return;
    }
    let (k, n) = (a.len() / rows, out.len() / rows);
    small_size!(rows, |m| mat_mul_kernel(a, b, out, m, k, n));
}

/// The column-oriented product of [`mat_mul_into`] on slices (`m` rows; inlined per
/// small `m` by [`small_size!`], which unrolls the inner axpy).
#[inline(always)]
fn mat_mul_kernel(ad: &[f64], bd: &[f64], od: &mut [f64], m: usize, k: usize, n: usize) {
    if k == 0 {
        od.fill(0.0);
        return;
    }
    if m == 0 {
        return;
    }
    for (out_col, b_col) in od[..m * n].chunks_exact_mut(m).zip(bd.chunks_exact(k)) {
        out_col.fill(0.0);
        for (a_col, &b_pj) in ad[..m * k].chunks_exact(m).zip(&b_col[..k]) {
            if b_pj != 0.0 {
                for (o, &av) in out_col.iter_mut().zip(a_col) {
                    *o += av * b_pj;
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------
// SVD based diagnostics (allocating)
// ---------------------------------------------------------------------------

fn svd_checked(
    op: &'static str,
    a: &DMatrix<f64>,
    compute_v: bool,
) -> Result<nalgebra::SVD<f64, nalgebra::Dyn, nalgebra::Dyn>, LinalgError> {
    let (r, c) = a.shape();
    if r == 0 || c == 0 {
        return Err(LinalgError::Empty {
            op,
            rows: r,
            cols: c,
        });
    }
    check_finite(op, "a", a.as_slice(), r)?;
    let max_niter = 1000 + 200 * (r + c);
    nalgebra::SVD::try_new_unordered(a.clone(), false, compute_v, f64::EPSILON * 5.0, max_niter)
        .ok_or(LinalgError::SvdNoConvergence { rows: r, cols: c })
}

/// Singular values of `a` (`min(rows, cols)` of them), in descending order.
///
/// Allocates; not meant for the per-step hot path.
///
/// # Errors
/// [`LinalgError::Empty`] for an empty matrix, [`LinalgError::NonFinite`] for NaN/∞
/// entries, [`LinalgError::SvdNoConvergence`] if the iteration does not converge.
pub fn singular_values(a: &DMatrix<f64>) -> Result<Vec<f64>, LinalgError> {
    let svd = svd_checked("singular_values", a, false)?;
    let mut s: Vec<f64> = svd.singular_values.iter().copied().collect();
    s.sort_by(|x, y| y.total_cmp(x));
    Ok(s)
}

/// Smallest of the `min(rows, cols)` singular values of `a`.
///
/// For a wide `r × k` Jacobian (`r < k`) this is the distance to rank deficiency of its
/// rows, i.e. the usual singularity measure of a constraint Jacobian. Allocates.
///
/// # Errors
/// As [`singular_values`].
pub fn min_singular_value(a: &DMatrix<f64>) -> Result<f64, LinalgError> {
    let svd = svd_checked("min_singular_value", a, false)?;
    Ok(svd
        .singular_values
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min))
}

/// A null-space basis together with the singular values it was selected from.
#[derive(Debug, Clone, PartialEq)]
pub struct NullSpace {
    /// `k × dim` matrix with orthonormal columns spanning the (numerical) null space.
    pub basis: DMatrix<f64>,
    /// All `k` singular values of `a` padded with zero rows to at least `k × k`,
    /// descending. The basis corresponds to the last `dim` of them.
    pub singular_values: Vec<f64>,
}

impl NullSpace {
    /// Smallest singular value kept out of the basis (`+∞` if the basis is the whole
    /// space). This is the smallest non-zero singular value when the rank is `k − dim`.
    pub fn smallest_retained(&self) -> f64 {
        let k = self.singular_values.len();
        let dim = self.basis.ncols();
        if dim == k {
            f64::INFINITY
        } else {
            self.singular_values[k - dim - 1]
        }
    }
}

/// Orthonormal basis of the null space of the `r × k` matrix `a` assumed to have rank
/// `k − dim`, with the singular values to check the rank gap.
///
/// Uses the full SVD: when `r < k`, `a` is padded with zero rows so that `V` is `k × k`.
/// The basis columns are the right singular vectors of the `dim` smallest singular
/// values, ordered from the largest of those to the smallest. Their signs are whatever
/// the SVD produced (not normalised). Allocates; not for the per-step hot path.
///
/// # Errors
/// [`LinalgError::NullSpaceDimension`] if `dim > k`, [`LinalgError::Empty`] if `a` has no
/// columns, plus the errors of [`singular_values`].
pub fn null_space(a: &DMatrix<f64>, dim: usize) -> Result<NullSpace, LinalgError> {
    const OP: &str = "null_space";
    let (r, k) = a.shape();
    if dim > k {
        return Err(LinalgError::NullSpaceDimension { dim, cols: k });
    }
    if k == 0 {
        return Err(LinalgError::Empty {
            op: OP,
            rows: r,
            cols: k,
        });
    }
    let padded;
    let m = if r < k {
        let mut p = DMatrix::zeros(k, k);
        p.rows_mut(0, r).copy_from(a);
        padded = p;
        &padded
    } else {
        a
    };
    let svd = svd_checked(OP, m, true)?;
    let v_t = svd
        .v_t
        .as_ref()
        .ok_or(LinalgError::SvdNoConvergence { rows: r, cols: k })?;
    let mut order: Vec<usize> = (0..k).collect();
    order.sort_by(|&i, &j| svd.singular_values[j].total_cmp(&svd.singular_values[i]));
    let singular_values: Vec<f64> = order.iter().map(|&i| svd.singular_values[i]).collect();
    let mut basis = DMatrix::zeros(k, dim);
    for (c, &idx) in order[k - dim..].iter().enumerate() {
        for row in 0..k {
            basis[(row, c)] = v_t[(idx, row)];
        }
    }
    Ok(NullSpace {
        basis,
        singular_values,
    })
}

/// Whether `a` and `b` hold the same numbers bit for bit (the test that lets a
/// pass reuse the results of the last one at the same configuration): all
/// entries compared, without an early exit, so the loop vectorises. Unlike `==`
/// it tells −0 from +0 (a reuse missed, never a wrong one) and a NaN equals
/// itself (the results at it are those NaNs again).
pub(crate) fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .fold(0, |acc, (x, y)| acc | (x.to_bits() ^ y.to_bits()))
            == 0
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    use crate::testing::Lcg;

    /// out − c A x for symmetric A, k = 1 … 14 (the column sums up to 12 and the
    /// row dot products above): the bits of Σ_j A_ij x_j summed in the order of j.
    #[test]
    fn sub_scaled_symmetric_product_is_out_minus_c_a_x() {
        let mut rng = Lcg(0x5CA1);
        for k in 1..=14 {
            let g = rng.vec(k * k, 1.0);
            let mut a = vec![0.0; k * k];
            for i in 0..k {
                for j in 0..k {
                    a[j * k + i] = g[j * k + i] + g[i * k + j];
                }
            }
            let (x, out0) = (rng.vec(k, 1.0), rng.vec(k, 1.0));
            let mut out = out0.clone();
            sub_scaled_symmetric_product(&a, &x, 2.5, &mut out);
            for i in 0..k {
                let ax = (0..k).fold(0.0, |s, j| s + a[j * k + i] * x[j]);
                assert_eq!(out[i], out0[i] - 2.5 * ax, "k = {k}, entry {i}");
            }
        }
    }

    /// Random test matrices from the shared test RNG.
    trait RandomMatrices {
        fn matrix(&mut self, r: usize, c: usize) -> DMatrix<f64>;
        fn well_conditioned(&mut self, n: usize) -> DMatrix<f64>;
        fn spd(&mut self, n: usize) -> DMatrix<f64>;
    }
    impl RandomMatrices for Lcg {
        /// Entries uniform in [-1, 1).
        fn matrix(&mut self, r: usize, c: usize) -> DMatrix<f64> {
            DMatrix::from_fn(r, c, |_, _| self.range(-1.0, 1.0))
        }
        /// Random matrix with a dominant diagonal: well conditioned.
        fn well_conditioned(&mut self, n: usize) -> DMatrix<f64> {
            let mut a = self.matrix(n, n);
            for i in 0..n {
                a[(i, i)] += if i % 2 == 0 { n as f64 } else { -(n as f64) };
            }
            a
        }
        fn spd(&mut self, n: usize) -> DMatrix<f64> {
            let b = self.matrix(n, n);
            &b * b.transpose() + DMatrix::identity(n, n) * (n as f64)
        }
    }

    fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .fold(0.0, |m, (x, y)| f64::max(m, (x - y).abs()))
    }

    #[test]
    fn lu_matches_nalgebra() {
        let mut rng = Lcg(1);
        let mut lu = LuWorkspace::new(0);
        // every fixed size of `small_size!` (1 … 12) and the general path above
        for n in (1usize..=13).chain([30]) {
            if lu.dim() != n {
                lu = LuWorkspace::new(n);
            }
            for _ in 0..5 {
                let a = rng.well_conditioned(n);
                let b = rng.matrix(n, 1);
                lu.factor(&a).unwrap();
                let reference = a.clone().lu();
                let x_ref = reference.solve(&b).unwrap();
                let mut x = b.as_slice().to_vec();
                lu.solve_in_place(&mut x).unwrap();
                assert!(max_abs_diff(&x, x_ref.as_slice()) < 1e-12, "n = {n}");

                let bm = rng.matrix(n, 3);
                let mut xm = bm.clone();
                lu.solve_matrix_in_place(&mut xm).unwrap();
                let xm_ref = reference.solve(&bm).unwrap();
                assert!(max_abs_diff(xm.as_slice(), xm_ref.as_slice()) < 1e-12);

                let mut inv = DMatrix::zeros(n, n);
                lu.inverse_into(&mut inv).unwrap();
                let inv_ref = reference.try_inverse().unwrap();
                assert!(max_abs_diff(inv.as_slice(), inv_ref.as_slice()) < 1e-12);
            }
        }
    }

    #[test]
    fn lu_needs_pivoting() {
        // Zero leading entry: fails without row interchanges.
        let a = DMatrix::from_row_slice(3, 3, &[0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0]);
        let mut lu = LuWorkspace::new(3);
        lu.factor(&a).unwrap();
        let mut x = vec![3.0, 2.0, 4.0]; // A·[1,1,1]
        lu.solve_in_place(&mut x).unwrap();
        assert!(max_abs_diff(&x, &[1.0, 1.0, 1.0]) < 1e-14);
    }

    #[test]
    fn lu_detects_singular() {
        let mut lu = LuWorkspace::new(3);
        // Third row = first + second.
        let a = DMatrix::from_row_slice(3, 3, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 5.0, 7.0, 9.0]);
        match lu.factor(&a) {
            Err(LinalgError::Singular { pivot_index, .. }) => assert_eq!(pivot_index, 2),
            other => panic!("expected Singular, got {other:?}"),
        }
        let mut b = vec![1.0; 3];
        assert!(matches!(
            lu.solve_in_place(&mut b),
            Err(LinalgError::NotFactored { .. })
        ));
        assert!(matches!(
            lu.factor(&DMatrix::zeros(3, 3)),
            Err(LinalgError::Singular { pivot_index: 0, .. })
        ));
        // Nearly singular but above a loosened threshold passes, below a tightened fails.
        let mut b = DMatrix::identity(3, 3);
        b[(2, 2)] = 1e-11;
        lu.factor(&b).unwrap();
        lu.set_tolerance(1e-10).unwrap();
        assert!(matches!(lu.factor(&b), Err(LinalgError::Singular { .. })));
        assert!(lu.set_tolerance(-1.0).is_err());
        assert!(lu.set_tolerance(f64::NAN).is_err());
        // Scale invariance: the threshold is relative.
        let mut lu = LuWorkspace::new(3);
        lu.factor(&(DMatrix::identity(3, 3) * 1e-200)).unwrap();
    }

    #[test]
    fn lu_rejects_bad_input() {
        let mut lu = LuWorkspace::new(2);
        assert!(matches!(
            lu.factor(&DMatrix::identity(3, 3)),
            Err(LinalgError::Dimension { .. })
        ));
        let mut a = DMatrix::identity(2, 2);
        a[(1, 0)] = f64::NAN;
        match lu.factor(&a) {
            Err(LinalgError::NonFinite { row, col, .. }) => assert_eq!((row, col), (1, 0)),
            other => panic!("{other:?}"),
        }
        // an infinity in the tail of the four-wide scan of a fixed size (7 × 7: 49
        // entries), and in the general path (13 × 13), is located too
        for (n, (row, col)) in [(7, (6, 6)), (7, (3, 2)), (13, (12, 11))] {
            let mut a = DMatrix::identity(n, n);
            a[(row, col)] = f64::NEG_INFINITY;
            match LuWorkspace::new(n).factor(&a) {
                Err(LinalgError::NonFinite { row: r, col: c, .. }) => {
                    assert_eq!((r, c), (row, col))
                }
                other => panic!("{n}: {other:?}"),
            }
        }
        lu.factor(&DMatrix::identity(2, 2)).unwrap();
        assert!(lu.solve_in_place(&mut [1.0; 3]).is_err());
        assert!(lu.solve_matrix_in_place(&mut DMatrix::zeros(3, 2)).is_err());
        assert!(lu.inverse_into(&mut DMatrix::zeros(2, 3)).is_err());
        let msg = lu.solve_in_place(&mut [1.0; 3]).unwrap_err().to_string();
        assert!(
            msg.contains("solve_in_place") && msg.contains("(2, 1)"),
            "{msg}"
        );
        // Empty system is fine.
        let mut lu0 = LuWorkspace::new(0);
        lu0.factor(&DMatrix::zeros(0, 0)).unwrap();
        lu0.solve_matrix_in_place(&mut DMatrix::zeros(0, 2))
            .unwrap();
    }

    #[test]
    fn cholesky_matches_nalgebra() {
        let mut rng = Lcg(7);
        for n in [1usize, 2, 4, 9, 16, 30] {
            let mut ch = CholeskyWorkspace::new(n);
            for _ in 0..5 {
                let a = rng.spd(n);
                ch.factor(&a).unwrap();
                let reference = a.clone().cholesky().unwrap();
                let b = rng.matrix(n, 1);
                let mut x = b.as_slice().to_vec();
                ch.solve_in_place(&mut x).unwrap();
                let x_ref = reference.solve(&b);
                assert!(max_abs_diff(&x, x_ref.as_slice()) < 1e-12);

                let bm = rng.matrix(n, 4);
                let mut xm = bm.clone();
                ch.solve_matrix_in_place(&mut xm).unwrap();
                let xm_ref = reference.solve(&bm);
                assert!(max_abs_diff(xm.as_slice(), xm_ref.as_slice()) < 1e-12);

                let mut inv = DMatrix::zeros(n, n);
                ch.inverse_into(&mut inv).unwrap();
                assert!(max_abs_diff(inv.as_slice(), reference.inverse().as_slice()) < 1e-12);
            }
        }
    }

    #[test]
    fn cholesky_detects_indefinite_and_asymmetric() {
        let mut ch = CholeskyWorkspace::new(2);
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]); // eigenvalues 3, -1
        match ch.factor(&a) {
            Err(LinalgError::NotPositiveDefinite { index, value, .. }) => {
                assert_eq!(index, 1);
                assert_relative_eq!(value, -3.0, epsilon = 1e-14);
            }
            other => panic!("{other:?}"),
        }
        assert!(ch.solve_in_place(&mut [0.0; 2]).is_err());
        let a = DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, 1.0]);
        assert!(matches!(
            ch.factor(&a),
            Err(LinalgError::NotPositiveDefinite { index: 0, .. })
        ));
        let a = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 0.5, 2.0]);
        assert!(matches!(
            ch.factor(&a),
            Err(LinalgError::NotSymmetric { row: 1, col: 0, .. })
        ));
        let mut semi = DMatrix::from_element(2, 2, 1.0);
        semi[(1, 1)] = 1.0;
        assert!(ch.factor(&semi).is_err());
        assert!(ch.factor(&DMatrix::identity(3, 3)).is_err());
    }

    #[test]
    fn product_matches_nalgebra() {
        let mut rng = Lcg(3);
        // every fixed row count of `small_size!`, the general path, and empty inner
        // or outer dimensions (a k = 0 product is zero)
        for (m, k, n) in (1..=13)
            .map(|m| (m, 4, 9))
            .chain([(7, 0, 3), (0, 3, 2), (20, 5, 1)])
        {
            let a = rng.matrix(m, k);
            let b = rng.matrix(k, n);
            let mut out = DMatrix::from_element(m, n, f64::NAN); // output is overwritten
            mat_mul_into(&a, &b, &mut out);
            assert!(
                max_abs_diff(out.as_slice(), (&a * &b).as_slice()) < 1e-14,
                "{m} × {k} × {n}"
            );
        }
    }

    /// `same_bits`: equal slices, a changed entry anywhere, another length, −0
    /// against +0 (different bits: a reuse missed), and a NaN against itself.
    #[test]
    fn same_bits_compares_every_entry_bit_for_bit() {
        let a = [1.0, -2.5, 3.0, 0.0, 7.0, 1e-300, -4.0];
        assert!(same_bits(&a, &a.clone()));
        for i in 0..a.len() {
            let mut b = a;
            b[i] = f64::from_bits(b[i].to_bits() ^ 1);
            assert!(!same_bits(&a, &b), "entry {i}");
        }
        assert!(!same_bits(&a, &a[..6]));
        assert!(!same_bits(&[0.0], &[-0.0]));
        assert!(same_bits(&[f64::NAN], &[f64::NAN]));
        assert!(same_bits(&[], &[]));
    }

    #[test]
    fn singular_values_and_min() {
        let a = DMatrix::from_row_slice(2, 3, &[3.0, 0.0, 0.0, 0.0, -2.0, 0.0]);
        let s = singular_values(&a).unwrap();
        assert_eq!(s.len(), 2);
        assert_relative_eq!(s[0], 3.0, epsilon = 1e-14);
        assert_relative_eq!(s[1], 2.0, epsilon = 1e-14);
        assert_relative_eq!(min_singular_value(&a).unwrap(), 2.0, epsilon = 1e-14);
        assert!(matches!(
            min_singular_value(&DMatrix::zeros(0, 3)),
            Err(LinalgError::Empty { .. })
        ));
        let mut bad = a.clone();
        bad[(0, 1)] = f64::INFINITY;
        assert!(matches!(
            singular_values(&bad),
            Err(LinalgError::NonFinite { row: 0, col: 1, .. })
        ));
    }

    fn check_null_space(a: &DMatrix<f64>, dim: usize) -> NullSpace {
        let ns = null_space(a, dim).unwrap();
        let k = a.ncols();
        assert_eq!(ns.basis.shape(), (k, dim));
        assert_eq!(ns.singular_values.len(), k);
        let an = a * &ns.basis;
        assert!(an.amax() < 1e-12, "|A N| = {}", an.amax());
        let ntn = ns.basis.transpose() * &ns.basis;
        assert!(max_abs_diff(ntn.as_slice(), DMatrix::identity(dim, dim).as_slice()) < 1e-12);
        ns
    }

    #[test]
    fn null_space_wide_tall_and_rank_deficient() {
        let mut rng = Lcg(11);
        // Wide, full row rank: 4 x 7 -> null space dim 3.
        let a = rng.matrix(4, 7);
        let ns = check_null_space(&a, 3);
        assert!(ns.smallest_retained() > 1e-3);
        // Tall but rank deficient: 8 x 5 of rank 3 -> null space dim 2.
        let b = rng.matrix(8, 3) * rng.matrix(3, 5);
        check_null_space(&b, 2);
        // Wide and rank deficient: 4 x 6 of rank 2 -> null space dim 4.
        let c = rng.matrix(4, 2) * rng.matrix(2, 6);
        check_null_space(&c, 4);
        // Square full rank: dim 0.
        let d = rng.well_conditioned(4);
        check_null_space(&d, 0);
        // A wrong dimension shows in the singular values: too small a null space
        // retains a zero singular value, too large a one discards a non-zero one.
        let ns = null_space(&a, 2).unwrap();
        assert!(ns.smallest_retained() < 1e-12);
        // Whole space.
        let ns = null_space(&DMatrix::zeros(1, 3), 3).unwrap();
        assert_eq!(ns.smallest_retained(), f64::INFINITY);
        // Errors.
        assert!(matches!(
            null_space(&a, 8),
            Err(LinalgError::NullSpaceDimension { dim: 8, cols: 7 })
        ));
        assert!(null_space(&DMatrix::zeros(2, 0), 0).is_err());
    }
}
