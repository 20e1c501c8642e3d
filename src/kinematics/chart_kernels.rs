//! The matrix products of a chart evaluation (§4.1.5), with every dimension a
//! compile-time constant on small machines.
//!
//! One evaluation of q = g(z, v) multiplies the same few shapes every time: with
//! Λ_q = [Φ_q; s_q] (p × k), U (k × p), V (k × (k − p)) and B (p × p),
//! - P = Λ_q U and P B (the Newton–Schulz check and step, Eq. 4.38), and Λ_q V
//!   (for H, Eq. 4.28);
//! - U u, V δv, B Λ and Λ_q δq (the base point, the chord step of Eq. 4.39, the
//!   predictor's tangent step of Eq. 4.27 and q̇ = H ẇ of Eq. 4.28), and Λ_q q̇
//!   (the residual of q̇ where it is checked a posteriori);
//! - the residual Λ = [Φ; s − z] of each Newton iteration, and ẅ = [s_q q̈ + s'';
//!   Vᵀ q̈] of the operational-space ODE.
//!
//! The start of a solve (base point, predictor and first q), q̇ and its check are
//! fused into one kernel each: at the loader's size the loops and slices between
//! separate small products cost as much as the products.
//!
//! For k ≤ [`MAX_FIXED_K`] a [`ChartKernels`] holds these products compiled for
//! the model's (k, p): every loop has a constant length, so each product is
//! straight-line code with no bounds checks (on the loader, k = 7 and p = 5, the
//! products of one right-hand side take about a third of the instructions of the
//! same loops with run-time lengths). Larger machines get the run-time-sized
//! products of `math/linalg.rs`. Both sum every entry in the same order (over the
//! inner index, ascending) and leave out the same terms (those of the exact zeros
//! of U and B, as `mat_mul_slices` does), so they give the same bits.

use crate::math::linalg::{mat_mul_slices, mat_vec_add, stack_rows_into};

/// The kernel `$fixed::<$pre…, NC>` for the run-time nc (NC ≤ p, up to 10), else
/// `$general`: the fixed-size kernels that split Λ_q's rows into Φ_q's nc and the
/// outputs' p − nc (the other kernels have only k and p fixed).
macro_rules! by_nc {
    ($nc:expr, $p:expr, $fixed:ident::<$($pre:ident),*>, $general:expr) => {
        by_nc!(@arms ($nc, $p, $general) $fixed [$($pre),*] 1 2 3 4 5 6 7 8 9 10)
    };
    (@arms ($nc:expr, $p:expr, $general:expr) $fixed:ident $pre:tt $($lit:literal)*) => {
        match $nc {
            0 => by_nc!(@one $fixed $pre 0),
            $($lit if $lit <= $p => by_nc!(@one $fixed $pre $lit),)*
            _ => $general,
        }
    };
    (@one $fixed:ident [$($pre:ident),*] $lit:literal) => {
        $fixed::<$($pre,)* $lit>
    };
}

/// The largest coordinate count k with fixed-size chart kernels (p ≤ k).
pub(crate) const MAX_FIXED_K: usize = 10;

/// `out ← a b` for column-major `a` (rows × inner) and `b` (inner × cols); the
/// last argument is the row count (used by the run-time-sized products).
type Product = fn(&[f64], &[f64], &mut [f64], usize);

/// `out ← out + scale · a x` for a column-major `a` (`out.len()` × `x.len()`).
type MatVec = fn(&[f64], &[f64], f64, &mut [f64]);

/// `out ← a b − I` for p × p matrices, and ‖a b − I‖_F.
type Residual = fn(&[f64], &[f64], &mut [f64], usize) -> f64;

/// ‖a‖_F of a p × p matrix.
type Norm = fn(&[f64]) -> f64;

/// `out ← [a; b]` (p × k) for a (nc × k) and b ((p − nc) × k); the last argument is (nc, p).
type Stack = fn(&[f64], &[f64], &mut [f64], (usize, usize));

/// The operands of q̇ = V v̇ − U B (Λ_q (V v̇) − [0; ż]) (Eq. 4.28 without H).
pub(crate) struct QdotOperands<'a> {
    /// Λ_q (p × k).
    pub(crate) lam_q: &'a [f64],
    /// B (p × p).
    pub(crate) b: &'a [f64],
    /// U (k × p).
    pub(crate) u: &'a [f64],
    /// V (k × (k − p)).
    pub(crate) v: &'a [f64],
    /// ż (p − nc).
    pub(crate) zd: &'a [f64],
    /// v̇ (k − p).
    pub(crate) vd: &'a [f64],
}

/// q̇ of [`QdotOperands`] into the last argument, with t = Λ_q (V v̇) − [0; ż] and
/// δ = B t into the first two; returns ‖t‖₂.
type Qdot = fn(&QdotOperands<'_>, usize, (&mut [f64], &mut [f64]), &mut [f64]) -> f64;

/// ρ = Λ_q q̇ − [0; ż] (p) for Λ_q, q̇, ż and nc; returns (‖ρ‖₂, ‖q̇‖₂).
type QdotResidual = fn(&[f64], &[f64], &[f64], usize, &mut [f64]) -> (f64, f64);

/// c = B ρ and q̇ ← q̇ − U c for B, U, ρ (one refinement of q̇).
type QdotRefine = fn(&[f64], &[f64], &[f64], &mut [f64], &mut [f64]);

/// The operands of the start of a solve of q = g(z, v) (Eq. 4.27 and 4.39).
pub(crate) struct StartOperands<'a> {
    /// The chart's base point q̄ (k).
    pub(crate) q_bar: &'a [f64],
    /// v̄ (k − p).
    pub(crate) v_bar: &'a [f64],
    /// V (k × (k − p)).
    pub(crate) v_mat: &'a [f64],
    /// U (k × p).
    pub(crate) u_mat: &'a [f64],
    /// Λ_q at the last solution (p × k).
    pub(crate) lam_q: &'a [f64],
    /// B (p × p).
    pub(crate) b: &'a [f64],
    /// z of the solve.
    pub(crate) z: &'a [f64],
    /// v of the solve.
    pub(crate) v: &'a [f64],
    /// z of the last solution.
    pub(crate) z_last: &'a [f64],
}

/// The start of a solve: base = q̄ + V (v − v̄); if the bool is set, the predictor
/// u ← u + B t with t = Λ_q (base − base_last) − [0; z − z_last] (Eq. 4.27: base −
/// base_last = V (v − v_last), to rounding; `t` into the first slice); then q =
/// base − U u. The slices are (t, base, u, q), base holding base_last (the base
/// point of the last solution) on entry; nc is the usize.
type Start = fn(&StartOperands<'_>, usize, bool, [&mut [f64]; 4]);

/// Λ = [Φ; s − z] (p) into the last argument for Φ (nc), s and z (p − nc);
/// returns ‖Λ‖₂ (the squares summed in index order).
type Lambda = fn(&[f64], &[f64], &[f64], &mut [f64]) -> f64;

/// ẅ = [s_q q̈ + s''[q̇, q̇]; Vᵀ q̈] (p − nc + k − p) into the last argument, for s_q
/// ((p − nc) × k), V (k × (k − p)), q̈ and s''[q̇, q̇].
type WDdot = fn(&[f64], &[f64], &[f64], &[f64], &mut [f64]);

/// The products of one chart's evaluations, for its (k, p).
#[derive(Clone, Copy)]
pub(crate) struct ChartKernels {
    /// p: the rows of Λ_q.
    p: usize,
    /// nc: the rows of Λ_q that are Φ_q's.
    nc: usize,
    /// Λ_q U (p × k by k × p).
    lam_u: Product,
    /// Λ_q V (p × k by k × (k − p)).
    lam_v: Product,
    /// B (P B − I) (p × p by p × p).
    square: Product,
    /// P B − I and its norm (Eq. 4.38's test).
    residual: Residual,
    /// ‖·‖_F of p × p matrices.
    norm: Norm,
    /// Λ_q = [Φ_q; s_q].
    stack: Stack,
    /// U u (k × p).
    u_x: MatVec,
    /// V δv (k × (k − p)).
    v_x: MatVec,
    /// B t (p × p).
    b_x: MatVec,
    /// q̇ = V v̇ − U B t.
    qdot: Qdot,
    /// Λ_q q̇ − [0; ż].
    qdot_residual: QdotResidual,
    /// q̇ ← q̇ − U B ρ.
    qdot_refine: QdotRefine,
    /// ẅ from q̈.
    w_ddot: WDdot,
    /// The start of a solve (base point, predictor, first q).
    start: Start,
    /// The residual Λ of a Newton iteration.
    lambda: Lambda,
    /// The products have constant dimensions.
    fixed: bool,
}

impl std::fmt::Debug for ChartKernels {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ChartKernels")
            .field("p", &self.p)
            .field("fixed", &self.fixed)
            .finish()
    }
}

impl ChartKernels {
    /// The kernels for k coordinates and p = nc + m rows of Λ_q (nc ≤ p of them
    /// Φ_q's): fixed-size ones for 1 ≤ p ≤ k ≤ [`MAX_FIXED_K`], the run-time-sized
    /// ones otherwise.
    pub(crate) fn new(k: usize, p: usize, nc: usize) -> Self {
        if k > MAX_FIXED_K || nc > p {
            return Self::general(p, nc);
        }
        macro_rules! table {
            ($(($k:literal; $($p:literal, $nv:literal);*)),*) => {
                match (k, p) {
                    $($(($k, $p) => return Self::fixed::<$k, $p, $nv>(nc),)*)*
                    _ => {}
                }
            };
        }
        table!(
            (1; 1, 0),
            (2; 1, 1; 2, 0),
            (3; 1, 2; 2, 1; 3, 0),
            (4; 1, 3; 2, 2; 3, 1; 4, 0),
            (5; 1, 4; 2, 3; 3, 2; 4, 1; 5, 0),
            (6; 1, 5; 2, 4; 3, 3; 4, 2; 5, 1; 6, 0),
            (7; 1, 6; 2, 5; 3, 4; 4, 3; 5, 2; 6, 1; 7, 0),
            (8; 1, 7; 2, 6; 3, 5; 4, 4; 5, 3; 6, 2; 7, 1; 8, 0),
            (9; 1, 8; 2, 7; 3, 6; 4, 5; 5, 4; 6, 3; 7, 2; 8, 1; 9, 0),
            (10; 1, 9; 2, 8; 3, 7; 4, 6; 5, 5; 6, 4; 7, 3; 8, 2; 9, 1; 10, 0)
        );
        Self::general(p, nc)
    }

    /// The run-time-sized products of `math/linalg.rs`.
    pub(crate) fn general(p: usize, nc: usize) -> Self {
        ChartKernels {
            p,
            nc,
            lam_u: mat_mul_slices,
            lam_v: mat_mul_slices,
            square: mat_mul_slices,
            residual: residual_general,
            norm: frobenius,
            stack: stack_general,
            u_x: mat_vec_add,
            v_x: mat_vec_add,
            b_x: mat_vec_add,
            qdot: qdot_general,
            qdot_residual: qdot_residual_general,
            qdot_refine: qdot_refine_general,
            w_ddot: w_ddot_general,
            start: start_general,
            lambda: lambda_general,
            fixed: false,
        }
    }

    fn fixed<const K: usize, const P: usize, const NV: usize>(nc: usize) -> Self {
        ChartKernels {
            p: P,
            nc,
            lam_u: product::<P, K, P, true>,
            lam_v: product::<P, K, NV, false>,
            square: product::<P, P, P, true>,
            residual: residual_fixed::<P>,
            norm: frobenius_fixed::<P>,
            stack: stack_for::<K, P>(nc),
            u_x: mat_vec::<K, P>,
            v_x: mat_vec::<K, NV>,
            b_x: mat_vec::<P, P>,
            qdot: qdot_fixed::<K, P, NV>,
            qdot_residual: qdot_residual_fixed::<K, P>,
            qdot_refine: qdot_refine_fixed::<K, P>,
            w_ddot: w_ddot_for::<K, P, NV>(nc),
            start: start_fixed::<K, P, NV>,
            lambda: lambda_for::<P>(nc),
            fixed: true,
        }
    }

    /// Whether the products have constant dimensions.
    #[cfg(test)]
    pub(crate) fn is_fixed(&self) -> bool {
        self.fixed
    }

    /// `p_out ← Λ_q U` (p × p).
    #[inline]
    pub(crate) fn lam_u(&self, lam_q: &[f64], u: &[f64], p_out: &mut [f64]) {
        (self.lam_u)(lam_q, u, p_out, self.p);
    }

    /// `out ← Λ_q V` (p × (k − p)).
    #[inline]
    pub(crate) fn lam_v(&self, lam_q: &[f64], v: &[f64], out: &mut [f64]) {
        (self.lam_v)(lam_q, v, out, self.p);
    }

    /// `out ← a b` for p × p matrices.
    #[inline]
    pub(crate) fn square(&self, a: &[f64], b: &[f64], out: &mut [f64]) {
        (self.square)(a, b, out, self.p);
    }

    /// `out ← P B − I` (p × p), and ‖P B − I‖_F.
    #[inline]
    pub(crate) fn residual(&self, p: &[f64], b: &[f64], out: &mut [f64]) -> f64 {
        (self.residual)(p, b, out, self.p)
    }

    /// ‖a‖_F of a p × p matrix (its entries squared and summed in storage order).
    #[inline]
    pub(crate) fn norm(&self, a: &[f64]) -> f64 {
        (self.norm)(a)
    }

    /// `lam_q ← [Φ_q; s_q]` (p × k) from Φ_q (nc × k) and s_q ((p − nc) × k), nc
    /// that of [`ChartKernels::new`].
    #[inline]
    pub(crate) fn stack(&self, phi_q: &[f64], s_q: &[f64], lam_q: &mut [f64]) {
        (self.stack)(phi_q, s_q, lam_q, (self.nc, self.p));
    }

    /// ‖P‖_F ‖B‖_F / p: a cheap condition estimate of P given B ≈ P⁻¹ (≥ 1), for
    /// p × p matrices `p` and `b`.
    pub(crate) fn condition(&self, p: &[f64], b: &[f64]) -> f64 {
        self.norm(p) * self.norm(b) / self.p.max(1) as f64
    }

    /// `out ← out + scale · U x` (k).
    #[inline]
    pub(crate) fn u_x(&self, u: &[f64], x: &[f64], scale: f64, out: &mut [f64]) {
        (self.u_x)(u, x, scale, out);
    }

    /// `out ← out + scale · V x` (k).
    #[inline]
    pub(crate) fn v_x(&self, v: &[f64], x: &[f64], scale: f64, out: &mut [f64]) {
        (self.v_x)(v, x, scale, out);
    }

    /// `out ← out + scale · B x` (p).
    #[inline]
    pub(crate) fn b_x(&self, b: &[f64], x: &[f64], scale: f64, out: &mut [f64]) {
        (self.b_x)(b, x, scale, out);
    }

    /// q̇ = V v̇ − U δ with δ = B t, t = Λ_q (V v̇) − [0; ż] (`scratch` = (t, δ), p
    /// each); returns ‖t‖₂.
    #[inline]
    pub(crate) fn qdot(
        &self,
        o: &QdotOperands<'_>,
        scratch: (&mut [f64], &mut [f64]),
        qdot: &mut [f64],
    ) -> f64 {
        (self.qdot)(o, self.nc, scratch, qdot)
    }

    /// ρ = Λ_q q̇ − [0; ż] into `rho`; returns (‖ρ‖₂, ‖q̇‖₂).
    #[inline]
    pub(crate) fn qdot_residual(
        &self,
        lam_q: &[f64],
        qdot: &[f64],
        zd: &[f64],
        rho: &mut [f64],
    ) -> (f64, f64) {
        (self.qdot_residual)(lam_q, qdot, zd, self.nc, rho)
    }

    /// c = B ρ, q̇ ← q̇ − U c.
    #[inline]
    pub(crate) fn qdot_refine(
        &self,
        b: &[f64],
        u: &[f64],
        rho: &[f64],
        c: &mut [f64],
        qdot: &mut [f64],
    ) {
        (self.qdot_refine)(b, u, rho, c, qdot);
    }

    /// The start of a solve ([`Start`]): base = q̄ + V (v − v̄), the predictor
    /// u ← u + B (Λ_q (base − base_last) − [0; z − z_last]) if `predict`, and q =
    /// base − U u; `base` holds base_last on entry, `t` receives the predictor's t.
    #[inline]
    pub(crate) fn start(
        &self,
        o: &StartOperands<'_>,
        predict: bool,
        [t, base, u, q]: [&mut [f64]; 4],
    ) {
        (self.start)(o, self.nc, predict, [t, base, u, q]);
    }

    /// Λ = [Φ; s − z] into `lam`; returns ‖Λ‖₂.
    #[inline]
    pub(crate) fn lambda(&self, phi: &[f64], s: &[f64], z: &[f64], lam: &mut [f64]) -> f64 {
        (self.lambda)(phi, s, z, lam)
    }

    /// ẅ = [s_q q̈ + s''[q̇, q̇]; Vᵀ q̈] into `out` (n = k − nc): the accelerations of
    /// the chart coordinates w = (z, v) from q̈ (z̈ = s_q q̈ + s'', v̈ = Vᵀ q̈, from
    /// v = v̄ + Vᵀ (q − q̄)).
    #[inline]
    pub(crate) fn w_ddot(
        &self,
        s_q: &[f64],
        v: &[f64],
        qdd: &[f64],
        s_dd: &[f64],
        out: &mut [f64],
    ) {
        (self.w_ddot)(s_q, v, qdd, s_dd, out);
    }
}

/// `out ← a b`, a: M × K, b: K × N, column-major, each entry summed over the inner
/// index in ascending order, as `mat_mul_slices`. With `SKIP_ZEROS` the terms of
/// the zero entries of `b` are left out (as `mat_mul_slices` does): U = Λ_q(q̄)ᵀ
/// has the structural zeros of Λ_q (23 of 35 entries on the loader), and B (and
/// P B − I) the block structure of P = Λ_q U, whose off-block entries are exact
/// zeros. V has none, and Λ_q V is formed without the test.
fn product<const M: usize, const K: usize, const N: usize, const SKIP_ZEROS: bool>(
    a: &[f64],
    b: &[f64],
    out: &mut [f64],
    _rows: usize,
) {
    let (a, b, out) = (&a[..M * K], &b[..K * N], &mut out[..M * N]);
    for j in 0..N {
        let mut col = [0.0; M];
        for l in 0..K {
            let blj = b[j * K + l];
            if SKIP_ZEROS && blj == 0.0 {
                continue;
            }
            for i in 0..M {
                col[i] += a[l * M + i] * blj;
            }
        }
        out[j * M..(j + 1) * M].copy_from_slice(&col);
    }
}

/// ‖a‖_F over the storage of a p × p matrix: the squares summed in four
/// interleaved partial sums (entry e into sum e mod 4), added as (s0 + s1) + (s2 +
/// s3), which shortens the chain of dependent additions fourfold.
fn frobenius(a: &[f64]) -> f64 {
    let mut sums = [0.0; 4];
    let mut chunks = a.chunks_exact(4);
    for c in &mut chunks {
        for (s, v) in sums.iter_mut().zip(c) {
            *s += v * v;
        }
    }
    for (s, v) in sums.iter_mut().zip(chunks.remainder()) {
        *s += v * v;
    }
    ((sums[0] + sums[1]) + (sums[2] + sums[3])).sqrt()
}

/// [`frobenius`] for P × P (the same sums in the same order).
fn frobenius_fixed<const P: usize>(a: &[f64]) -> f64 {
    let a = &a[..P * P];
    let mut sums = [0.0; 4];
    for (e, v) in a.iter().enumerate() {
        sums[e % 4] += v * v;
    }
    ((sums[0] + sums[1]) + (sums[2] + sums[3])).sqrt()
}

/// [a; b] column by column, a with `nc` rows and `out` with p (run-time sizes).
fn stack_general(a: &[f64], b: &[f64], out: &mut [f64], (nc, p): (usize, usize)) {
    stack_rows_into(a, b, out, (nc, p - nc));
}

/// The stacking for K columns and P rows, `nc` of them a's: fixed-size for
/// nc ≤ P (every model), else the run-time-sized one.
fn stack_for<const K: usize, const P: usize>(nc: usize) -> Stack {
    by_nc!(nc, P, stack_fixed::<K, P>, stack_general)
}

/// [a; b] for K columns and P rows, NC ≤ P of them a's: every loop of constant
/// length.
fn stack_fixed<const K: usize, const P: usize, const NC: usize>(
    a: &[f64],
    b: &[f64],
    out: &mut [f64],
    _: (usize, usize),
) {
    let m = P.saturating_sub(NC);
    let (a, b, out) = (&a[..NC * K], &b[..m * K], &mut out[..P * K]);
    for j in 0..K {
        for i in 0..NC {
            out[j * P + i] = a[j * NC + i];
        }
        for i in 0..m {
            out[j * P + NC + i] = b[j * m + i];
        }
    }
}

/// `out ← a b − I` and its norm (run-time size p).
fn residual_general(a: &[f64], b: &[f64], out: &mut [f64], p: usize) -> f64 {
    mat_mul_slices(a, b, out, p);
    for i in 0..p {
        out[i * p + i] -= 1.0;
    }
    frobenius(out)
}

/// `out ← a b − I` and its norm (P × P).
fn residual_fixed<const P: usize>(a: &[f64], b: &[f64], out: &mut [f64], _p: usize) -> f64 {
    product::<P, P, P, true>(a, b, out, P);
    let out = &mut out[..P * P];
    for i in 0..P {
        out[i * P + i] -= 1.0;
    }
    frobenius_fixed::<P>(out)
}

/// `out ← out + scale · a x`, a: M × N column-major, each entry's sum in the order
/// of the columns (as `mat_vec_add`).
#[inline(always)]
fn mat_vec<const M: usize, const N: usize>(a: &[f64], x: &[f64], scale: f64, out: &mut [f64]) {
    let (a, x) = (&a[..M * N], &x[..N]);
    let out: &mut [f64; M] = (&mut out[..M]).try_into().expect("length M");
    let mut acc = *out;
    for j in 0..N {
        let s = scale * x[j];
        for i in 0..M {
            acc[i] += a[j * M + i] * s;
        }
    }
    *out = acc;
}

/// ‖x‖₂, the squares summed in index order.
#[inline(always)]
fn norm2(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// [0; −ż] into `t` (nc zeros, then −ż).
#[inline(always)]
fn zero_then_neg(t: &mut [f64], zd: &[f64], nc: usize) {
    t[..nc].fill(0.0);
    for (ti, &z) in t[nc..].iter_mut().zip(zd) {
        *ti = 0.0 - z;
    }
}

/// [`Qdot`] with run-time sizes.
fn qdot_general(
    o: &QdotOperands<'_>,
    nc: usize,
    (t, delta): (&mut [f64], &mut [f64]),
    qdot: &mut [f64],
) -> f64 {
    qdot.fill(0.0);
    mat_vec_add(o.v, o.vd, 1.0, qdot);
    zero_then_neg(t, o.zd, nc);
    mat_vec_add(o.lam_q, qdot, 1.0, t);
    delta.fill(0.0);
    mat_vec_add(o.b, t, 1.0, delta);
    mat_vec_add(o.u, delta, -1.0, qdot);
    norm2(t)
}

/// [`Qdot`] for K coordinates, P rows and NV = K − P: the same sums in the same
/// order as [`qdot_general`], on arrays (no fills, copies or calls between the
/// products).
fn qdot_fixed<const K: usize, const P: usize, const NV: usize>(
    o: &QdotOperands<'_>,
    nc: usize,
    (t, delta): (&mut [f64], &mut [f64]),
    qdot: &mut [f64],
) -> f64 {
    let mut qd = [0.0; K];
    mat_vec::<K, NV>(o.v, o.vd, 1.0, &mut qd);
    let mut tt = [0.0; P];
    zero_then_neg(&mut tt, o.zd, nc);
    mat_vec::<P, K>(o.lam_q, &qd, 1.0, &mut tt);
    let mut d = [0.0; P];
    mat_vec::<P, P>(o.b, &tt, 1.0, &mut d);
    mat_vec::<K, P>(o.u, &d, -1.0, &mut qd);
    t[..P].copy_from_slice(&tt);
    delta[..P].copy_from_slice(&d);
    qdot[..K].copy_from_slice(&qd);
    norm2(&tt)
}

/// [`QdotResidual`] with run-time sizes.
fn qdot_residual_general(
    lam_q: &[f64],
    qdot: &[f64],
    zd: &[f64],
    nc: usize,
    rho: &mut [f64],
) -> (f64, f64) {
    zero_then_neg(rho, zd, nc);
    mat_vec_add(lam_q, qdot, 1.0, rho);
    (norm2(rho), norm2(qdot))
}

/// [`QdotResidual`] for K coordinates and P rows (the sums of the general one).
fn qdot_residual_fixed<const K: usize, const P: usize>(
    lam_q: &[f64],
    qdot: &[f64],
    zd: &[f64],
    nc: usize,
    rho: &mut [f64],
) -> (f64, f64) {
    let mut r = [0.0; P];
    zero_then_neg(&mut r, zd, nc);
    mat_vec::<P, K>(lam_q, qdot, 1.0, &mut r);
    rho[..P].copy_from_slice(&r);
    (norm2(&r), norm2(&qdot[..K]))
}

/// [`QdotRefine`] with run-time sizes.
fn qdot_refine_general(b: &[f64], u: &[f64], rho: &[f64], c: &mut [f64], qdot: &mut [f64]) {
    c.fill(0.0);
    mat_vec_add(b, rho, 1.0, c);
    mat_vec_add(u, c, -1.0, qdot);
}

/// [`QdotRefine`] for K coordinates and P rows.
fn qdot_refine_fixed<const K: usize, const P: usize>(
    b: &[f64],
    u: &[f64],
    rho: &[f64],
    c: &mut [f64],
    qdot: &mut [f64],
) {
    let mut cc = [0.0; P];
    mat_vec::<P, P>(b, rho, 1.0, &mut cc);
    mat_vec::<K, P>(u, &cc, -1.0, qdot);
    c[..P].copy_from_slice(&cc);
}

/// [`Start`] with run-time sizes: the sums of [`start_fixed`] in the same order
/// (the base point entry by entry, so that base_last is read before it is
/// replaced).
fn start_general(
    o: &StartOperands<'_>,
    nc: usize,
    predict: bool,
    [t, base, u, q]: [&mut [f64]; 4],
) {
    let (k, p) = (base.len(), t.len());
    if predict {
        t[..nc].fill(0.0);
        for ((ti, &zi), &zl) in t[nc..].iter_mut().zip(o.z).zip(o.z_last) {
            *ti = -(zi - zl);
        }
    }
    // entry by entry (the sums of the column-by-column product: each entry's in
    // the order of the columns), so that base_last is read before it is replaced
    for c in 0..k {
        let mut b = o.q_bar[c];
        for (j, (&vj, &vbj)) in o.v.iter().zip(o.v_bar).enumerate() {
            b += o.v_mat[j * k + c] * (vj - vbj);
        }
        let d = b - base[c];
        base[c] = b;
        if predict {
            for (ti, &a) in t.iter_mut().zip(&o.lam_q[c * p..(c + 1) * p]) {
                *ti += a * d;
            }
        }
    }
    if predict {
        for (c, &tc) in t.iter().enumerate() {
            for (ui, &a) in u.iter_mut().zip(&o.b[c * p..(c + 1) * p]) {
                *ui += a * tc;
            }
        }
    }
    q.copy_from_slice(base);
    for (c, &uc) in u.iter().enumerate() {
        let s = -uc;
        for (qi, &a) in q.iter_mut().zip(&o.u_mat[c * k..(c + 1) * k]) {
            *qi += a * s;
        }
    }
}

/// [`Start`] for K coordinates, P rows of Λ_q and NV = K − P, on arrays: every
/// product column by column, each entry's sum in the order of the columns.
fn start_fixed<const K: usize, const P: usize, const NV: usize>(
    o: &StartOperands<'_>,
    nc: usize,
    predict: bool,
    [t, base, u, q]: [&mut [f64]; 4],
) {
    let (v, v_bar, v_mat) = (&o.v[..NV], &o.v_bar[..NV], &o.v_mat[..K * NV]);
    let base_last: [f64; K] = std::array::from_fn(|i| base[i]);
    let mut bs: [f64; K] = std::array::from_fn(|i| o.q_bar[i]);
    for c in 0..NV {
        let d = v[c] - v_bar[c];
        for i in 0..K {
            bs[i] += v_mat[c * K + i] * d;
        }
    }
    let mut uu: [f64; P] = std::array::from_fn(|i| u[i]);
    if predict {
        let (lam_q, b) = (&o.lam_q[..P * K], &o.b[..P * P]);
        let (z, z_last) = (&o.z[..P - nc], &o.z_last[..P - nc]);
        let mut tt = [0.0; P];
        for i in nc..P {
            tt[i] = -(z[i - nc] - z_last[i - nc]);
        }
        for c in 0..K {
            let d = bs[c] - base_last[c];
            for i in 0..P {
                tt[i] += lam_q[c * P + i] * d;
            }
        }
        for c in 0..P {
            for i in 0..P {
                uu[i] += b[c * P + i] * tt[c];
            }
        }
        t[..P].copy_from_slice(&tt);
        u[..P].copy_from_slice(&uu);
    }
    let u_mat = &o.u_mat[..K * P];
    let mut qq = bs;
    for c in 0..P {
        let s = -uu[c];
        for i in 0..K {
            qq[i] += u_mat[c * K + i] * s;
        }
    }
    base[..K].copy_from_slice(&bs);
    q[..K].copy_from_slice(&qq);
}

/// [`Lambda`] with run-time sizes.
fn lambda_general(phi: &[f64], s: &[f64], z: &[f64], lam: &mut [f64]) -> f64 {
    let (lam_phi, lam_s) = lam.split_at_mut(phi.len());
    lam_phi.copy_from_slice(phi);
    for ((l, &si), &zi) in lam_s.iter_mut().zip(s).zip(z) {
        *l = si - zi;
    }
    norm2(lam)
}

/// The Λ kernel for P rows: fixed-size for nc ≤ P, else the run-time-sized one.
fn lambda_for<const P: usize>(nc: usize) -> Lambda {
    by_nc!(nc, P, lambda_fixed::<P>, lambda_general)
}

/// [`Lambda`] for P rows, NC of them Φ's (the sums of [`lambda_general`]).
fn lambda_fixed<const P: usize, const NC: usize>(
    phi: &[f64],
    s: &[f64],
    z: &[f64],
    lam: &mut [f64],
) -> f64 {
    let m = P.saturating_sub(NC);
    let (phi, s, z) = (&phi[..NC.min(P)], &s[..m], &z[..m]);
    let mut l = [0.0; P];
    l[..NC.min(P)].copy_from_slice(phi);
    for i in 0..m {
        l[NC + i] = s[i] - z[i];
    }
    lam[..P].copy_from_slice(&l);
    norm2(&l)
}

/// [`WDdot`] with run-time sizes: z̈_i = (Σ_j (s_q)_ij q̈_j) + s''_i, each sum over j
/// in ascending order from +0, and v̈_c = Σ_j V_jc q̈_j (a column of V, contiguous).
fn w_ddot_general(s_q: &[f64], v: &[f64], qdd: &[f64], s_dd: &[f64], out: &mut [f64]) {
    let (k, m) = (qdd.len(), s_dd.len());
    if k == 0 {
        return;
    }
    let (zdd, vdd) = out.split_at_mut(m);
    zdd.fill(0.0);
    for (col, &a) in s_q[..m * k].chunks_exact(m.max(1)).zip(qdd) {
        for (o, &sij) in zdd.iter_mut().zip(col) {
            *o += sij * a;
        }
    }
    for (o, &c) in zdd.iter_mut().zip(s_dd) {
        *o += c;
    }
    for (o, col) in vdd.iter_mut().zip(v.chunks_exact(k)) {
        let mut s = 0.0;
        for (&vj, &a) in col.iter().zip(qdd) {
            s += vj * a;
        }
        *o = s;
    }
}

/// The ẅ kernel for K coordinates, P rows of Λ_q and NV = K − P: fixed-size
/// for nc ≤ P (every model), else the run-time-sized one.
fn w_ddot_for<const K: usize, const P: usize, const NV: usize>(nc: usize) -> WDdot {
    by_nc!(nc, P, w_ddot_fixed::<K, P, NV>, w_ddot_general)
}

/// [`WDdot`] for K coordinates, P = NC + m rows and NV = K − P: the sums of
/// [`w_ddot_general`] in the same order, every loop of constant length.
fn w_ddot_fixed<const K: usize, const P: usize, const NV: usize, const NC: usize>(
    s_q: &[f64],
    v: &[f64],
    qdd: &[f64],
    s_dd: &[f64],
    out: &mut [f64],
) {
    let m = P.saturating_sub(NC);
    let (s_q, v, qdd, s_dd) = (&s_q[..m * K], &v[..K * NV], &qdd[..K], &s_dd[..m]);
    let out = &mut out[..m + NV];
    let mut acc = [0.0; P];
    for j in 0..K {
        for i in 0..m {
            acc[i] += s_q[j * m + i] * qdd[j];
        }
    }
    for i in 0..m {
        out[i] = acc[i] + s_dd[i];
    }
    for c in 0..NV {
        let mut s = 0.0;
        for j in 0..K {
            s += v[c * K + j] * qdd[j];
        }
        out[m + c] = s;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn data(len: usize, seed: u64) -> Vec<f64> {
        crate::testing::Lcg(seed).vec(len, 1.0)
    }

    /// The start of a solve, Λ and ẅ for one shape: the fixed kernels give the bits
    /// of the run-time-sized ones, and both those of the separate products (the
    /// base point, the predictor's t and u, q = base − U u; [Φ; s − z] and its
    /// norm; s_q q̈ + s'' and Vᵀ q̈ summed in the order of j).
    fn check_start_lambda_and_w_ddot(
        (fixed, general): (&ChartKernels, &ChartKernels),
        (k, p, nc): (usize, usize, usize),
        seed: u64,
    ) {
        let (nv, m) = (k - p, p - nc);
        let (u, v, lam_q, b) = (
            data(k * p, seed + 20),
            data(k * nv, seed + 21),
            data(p * k, seed + 22),
            data(p * p, seed + 23),
        );
        let (q_bar, v_bar, vv, base_last) = (
            data(k, seed + 24),
            data(nv, seed + 25),
            data(nv, seed + 26),
            data(k, seed + 27),
        );
        let (z, z_last, u0) = (data(m, seed + 28), data(m, seed + 29), data(p, seed + 30));
        let ops = StartOperands {
            q_bar: &q_bar,
            v_bar: &v_bar,
            v_mat: &v,
            u_mat: &u,
            lam_q: &lam_q,
            b: &b,
            z: &z,
            v: &vv,
            z_last: &z_last,
        };
        for predict in [false, true] {
            let run = |c: &ChartKernels| {
                let (mut t, mut base, mut uu, mut q) =
                    (vec![9.0; p], base_last.clone(), u0.clone(), vec![9.0; k]);
                c.start(&ops, predict, [&mut t, &mut base, &mut uu, &mut q]);
                (t, base, uu, q)
            };
            let (f, g) = (run(fixed), run(general));
            assert_eq!(f, g, "start, k = {k}, p = {p}, predict = {predict}");
            let mut base = q_bar.clone();
            let dv: Vec<f64> = vv.iter().zip(&v_bar).map(|(a, b)| a - b).collect();
            general.v_x(&v, &dv, 1.0, &mut base);
            assert_eq!(f.1, base, "base, k = {k}, p = {p}");
            let mut uu = u0.clone();
            if predict {
                let mut t = vec![0.0; p];
                for (ti, (zi, zl)) in t[nc..].iter_mut().zip(z.iter().zip(&z_last)) {
                    *ti = -(zi - zl);
                }
                let step: Vec<f64> = base.iter().zip(&base_last).map(|(a, b)| a - b).collect();
                crate::math::linalg::mat_vec_add(&lam_q, &step, 1.0, &mut t);
                assert_eq!(f.0, t, "t, k = {k}, p = {p}");
                general.b_x(&b, &t, 1.0, &mut uu);
            } else {
                assert!(
                    f.0.iter().all(|&x| x == 9.0),
                    "t written without the predictor"
                );
            }
            assert_eq!(f.2, uu, "u, k = {k}, p = {p}, predict = {predict}");
            let mut q = base;
            general.u_x(&u, &uu, -1.0, &mut q);
            assert_eq!(f.3, q, "q, k = {k}, p = {p}, predict = {predict}");
        }
        // Λ = [Φ; s − z]
        let (phi, s) = (data(nc, seed + 31), data(m, seed + 32));
        let (mut lf, mut lg) = (vec![9.0; p], vec![9.0; p]);
        let (nf, ng) = (
            fixed.lambda(&phi, &s, &z, &mut lf),
            general.lambda(&phi, &s, &z, &mut lg),
        );
        assert_eq!((nf, &lf), (ng, &lg), "Λ, k = {k}, p = {p}, nc = {nc}");
        let expect: Vec<f64> = phi
            .iter()
            .copied()
            .chain(s.iter().zip(&z).map(|(a, b)| a - b))
            .collect();
        assert_eq!(lf, expect, "Λ, k = {k}, p = {p}, nc = {nc}");
        assert_eq!(nf, expect.iter().map(|x| x * x).sum::<f64>().sqrt());
        // ẅ = [s_q q̈ + s''; Vᵀ q̈]
        let (s_q, qdd, s_dd) = (
            data(m * k, seed + 33),
            data(k, seed + 34),
            data(m, seed + 35),
        );
        let (mut wf, mut wg) = (vec![9.0; m + nv], vec![9.0; m + nv]);
        fixed.w_ddot(&s_q, &v, &qdd, &s_dd, &mut wf);
        general.w_ddot(&s_q, &v, &qdd, &s_dd, &mut wg);
        assert_eq!(wf, wg, "ẅ, k = {k}, p = {p}, nc = {nc}");
        let mut expect = vec![0.0; m + nv];
        for i in 0..m {
            let mut acc = 0.0;
            for j in 0..k {
                acc += s_q[j * m + i] * qdd[j];
            }
            expect[i] = acc + s_dd[i];
        }
        for c in 0..nv {
            expect[m + c] = (0..k).fold(0.0, |acc, j| acc + v[c * k + j] * qdd[j]);
        }
        assert_eq!(wf, expect, "ẅ, k = {k}, p = {p}, nc = {nc}");
    }

    /// Every fixed shape gives the same bits as the run-time-sized products, with
    /// zeros (±0) in U and B so that the skipping paths run, and every (k, p, nc)
    /// up to the limit has fixed kernels.
    #[test]
    fn fixed_kernels_equal_the_general_products() {
        for k in 1..=MAX_FIXED_K {
            for p in 1..=k {
                let nv = k - p;
                let nc = p / 2;
                let (fixed, general) = (ChartKernels::new(k, p, nc), ChartKernels::general(p, nc));
                assert!(fixed.is_fixed(), "k = {k}, p = {p}");
                let seed = (k * 16 + p) as u64;
                let (lam, mut u, v, mut b) = (
                    data(p * k, seed),
                    data(k * p, seed + 1),
                    data(k * nv, seed + 2),
                    data(p * p, seed + 3),
                );
                // zeros in the factors whose zeros are skipped (U and B)
                for (e, x) in u.iter_mut().enumerate().filter(|(e, _)| e % 3 == 1) {
                    *x = if e % 2 == 0 { 0.0 } else { -0.0 };
                }
                for x in b.iter_mut().skip(1).step_by(4) {
                    *x = 0.0;
                }
                let pair = |f: &dyn Fn(&ChartKernels, &mut [f64]), len: usize| {
                    let (mut x, mut y) = (data(len, seed + 4), data(len, seed + 4));
                    f(&fixed, &mut x);
                    f(&general, &mut y);
                    assert_eq!(x, y, "k = {k}, p = {p}");
                };
                pair(&|c, o| c.lam_u(&lam, &u, o), p * p);
                pair(&|c, o| c.lam_v(&lam, &v, o), p * nv);
                pair(&|c, o| c.square(&b, &lam[..p * p], o), p * p);
                let (mut x, mut y) = (vec![0.0; p * p], vec![0.0; p * p]);
                let (rx, ry) = (
                    fixed.residual(&b, &lam[..p * p], &mut x),
                    general.residual(&b, &lam[..p * p], &mut y),
                );
                assert_eq!((rx, &x), (ry, &y), "k = {k}, p = {p}");
                assert_eq!(fixed.norm(&b), general.norm(&b), "k = {k}, p = {p}");
                for nc in 0..=p {
                    let (phi, s) = (data(nc * k, seed + 7), data((p - nc) * k, seed + 8));
                    let (mut x, mut y) = (vec![0.0; p * k], vec![0.0; p * k]);
                    let (fixed, general) =
                        (ChartKernels::new(k, p, nc), ChartKernels::general(p, nc));
                    assert!(fixed.is_fixed(), "k = {k}, p = {p}, nc = {nc}");
                    fixed.stack(&phi, &s, &mut x);
                    general.stack(&phi, &s, &mut y);
                    assert_eq!(x, y, "k = {k}, p = {p}, nc = {nc}");
                    // column j of [Φ_q; s_q] is column j of Φ_q, then of s_q
                    let j = k - 1;
                    assert_eq!(&x[j * p..j * p + nc], &phi[j * nc..(j + 1) * nc]);
                    assert_eq!(
                        &x[j * p + nc..(j + 1) * p],
                        &s[j * (p - nc)..(j + 1) * (p - nc)]
                    );
                }
                let (xp, xv) = (data(p, seed + 5), data(nv, seed + 6));
                pair(&|c, o| c.u_x(&u, &xp, -0.5, o), k);
                pair(&|c, o| c.v_x(&v, &xv, 1.5, o), k);
                pair(&|c, o| c.b_x(&b, &xp, 1.0, o), p);
                // the fused q̇ products, with nc = p / 2 rows of zeros in t and ρ
                let zd = data(p - nc, seed + 14);
                let ops = QdotOperands {
                    lam_q: &lam,
                    b: &b,
                    u: &u,
                    v: &v,
                    zd: &zd,
                    vd: &xv,
                };
                let run = |c: &ChartKernels| {
                    let (mut t, mut d, mut qd) = (vec![9.0; p], vec![9.0; p], vec![9.0; k]);
                    let tn = c.qdot(&ops, (&mut t, &mut d), &mut qd);
                    let qd0 = qd.clone();
                    let mut rho = vec![9.0; p];
                    let norms = c.qdot_residual(&lam, &qd, &zd, &mut rho);
                    let mut cc = vec![9.0; p];
                    c.qdot_refine(&b, &u, &rho, &mut cc, &mut qd);
                    (tn, t, d, qd0, norms, rho, cc, qd)
                };
                let (f, g) = (run(&fixed), run(&general));
                assert_eq!(f, g, "k = {k}, p = {p}");
                // against the separate products: t, δ, q̇, ρ and the refined q̇
                let mut t = vec![0.0; p];
                t[nc..].iter_mut().zip(&zd).for_each(|(ti, z)| *ti = -z);
                let mut v_vd = vec![0.0; k];
                general.v_x(&v, &xv, 1.0, &mut v_vd);
                crate::math::linalg::mat_vec_add(&lam, &v_vd, 1.0, &mut t);
                assert_eq!(f.1, t, "t, k = {k}, p = {p}");
                let mut d = vec![0.0; p];
                general.b_x(&b, &t, 1.0, &mut d);
                assert_eq!(f.2, d, "δ, k = {k}, p = {p}");
                let mut qd = vec![0.0; k];
                general.v_x(&v, &xv, 1.0, &mut qd);
                general.u_x(&u, &d, -1.0, &mut qd);
                assert_eq!(f.3, qd, "q̇, k = {k}, p = {p}");
                let mut rho = vec![0.0; p];
                rho[nc..].iter_mut().zip(&zd).for_each(|(r, z)| *r = -z);
                crate::math::linalg::mat_vec_add(&lam, &qd, 1.0, &mut rho);
                assert_eq!(f.5, rho, "ρ, k = {k}, p = {p}");
                let mut c = vec![0.0; p];
                general.b_x(&b, &rho, 1.0, &mut c);
                general.u_x(&u, &c, -1.0, &mut qd);
                assert_eq!(f.7, qd, "refined q̇, k = {k}, p = {p}");
                check_start_lambda_and_w_ddot((&fixed, &general), (k, p, nc), seed);
            }
        }
        assert!(!ChartKernels::new(MAX_FIXED_K + 1, 3, 1).is_fixed());
    }
}
