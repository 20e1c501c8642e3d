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
//! M̃ = Lᵀ L (once)      Y = M̃⁻¹ Φ_qᵀ      C = Φ_q Y (nc × nc, SPD)
//! q̈₀ = M̃⁻¹ f̃      λ = C⁻¹ (Φ_q q̈₀ − g)      q̈ = q̈₀ − Y λ
//! ```
//!
//! then one step of iterative refinement with the same factors (the augmentation
//! costs digits when M is large against Φ_q, and an ill-conditioned M some too;
//! refinement gives them back for O(k²)).
//! ρ = max_i M_ii / max_j (Φ_qᵀΦ_q)_jj makes the added term as large as the inertia,
//! so the scaling holds for a 40 kg and a 40 t machine alike.
//!
//! Without constraints (an open tree, nc = 0) nothing is augmented and M itself is
//! factored, by the branch-sparse LᵀL factorisation of Featherstone, Rigid Body
//! Dynamics Algorithms (2008), §6.5: with the coordinates of the joint tree, M_ij is
//! zero unless one of i, j is an ancestor of the other, and the factor L keeps that
//! pattern (no fill-in), so factor and solves cost O(Σ depth²) instead of O(k³) and
//! O(k²). Each coordinate's ancestor list is computed once ([`ConstrainedSolve::for_model`]).
//! A matrix with no tree structure (M̃ with constraints) is the same factorisation
//! with every lower index an ancestor.
//!
//! Small constrained systems (k + nc ≤ [`SMALL_KKT`], the loader and the
//! four-bar) skip all this. Where the model's inputs partition the coordinates
//! (n = k − nc of them, as in forward kinematics) and the dependent block
//! Φ_q[:, D] is well conditioned, the n × n reduced system Tᵀ M T of coordinate
//! partitioning is solved by Cholesky (`partitioned.rs`; Wehage & Haug 1982).
//! This is for the reduced formulations, which need q̈ alone
//! ([`ConstrainedSolve::use_partition`]). Otherwise, or when that declines, the
//! augmented matrix itself is eliminated
//! with partial pivoting on flat storage (`small_kkt.rs`), which costs less than
//! forming M̃, Y and C at that size and needs no definiteness of M either. If its
//! pivot test fails, the structured solve below is tried next.
//!
//! Models whose every coordinate is that of one revolute or prismatic joint
//! (no actuator lengths, no Euler parameters) have M positive definite, and above
//! `small_limit` [`ConstrainedSolve::solve_tree`] applies M⁻¹ by the
//! articulated-body factorisation ([`super::aba`]) instead of factoring a matrix:
//! Y = M⁻¹Φ_qᵀ, C = Φ_q Y, λ = C⁻¹(Φ_q M⁻¹ f − g), x = M⁻¹ f − Y λ, refined with an
//! O(k) residual from the tree; O(k · nc + nc³) in all, and M itself is not needed.
//!
//! Should a factorisation fail (M̃ not numerically positive definite, or a
//! non-finite entry), the solve falls back to the LU factorisation of the full
//! augmented matrix, so that every problem the dense solve accepted is still
//! solved, and the LU's error is the one reported otherwise.

use super::aba::Articulated;
use super::partitioned::Partitioned;
use super::small_kkt::SmallKkt;
use super::Dynamics;
use crate::math::linalg::{
    cholesky_factor_in_place, cholesky_solve_in_place, LinalgError, LuWorkspace,
    DEFAULT_PIVOT_TOLERANCE,
};
use crate::model::Model;
use nalgebra::{DMatrix, DVector};

/// The sparsity of a factored matrix.
#[derive(Debug, Clone)]
enum Pattern {
    /// Dense: Cholesky L Lᵀ, column-major, L in the lower triangle. `divide`: the
    /// solves divide by L_ii as the LU oracle does (M of an unconstrained chain,
    /// where the two then agree to 1e-12 even at cond M ≈ 1e4, 16 links), instead
    /// of multiplying by 1 / L_ii (faster: a division's latency chains the solves).
    Dense {
        /// Divide instead of multiplying by the reciprocal.
        divide: bool,
    },
    /// A joint tree: entry (i, j) is zero unless j is an ancestor of i or i of j.
    /// Branch-sparse LᵀL factorisation (Featherstone 2008, §6.5, Table 6.3), in
    /// place and row-major: row i holds L_ij for j = i and the ancestors of i.
    Tree {
        /// Coordinates in an order where every ancestor comes before its descendants.
        order: Vec<usize>,
        /// Ancestors of coordinate i, nearest first: `anc[start[i]..start[i + 1]]`.
        anc: Vec<usize>,
        start: Vec<usize>,
    },
}

/// A preallocated factorisation of a symmetric positive definite n × n matrix,
/// written into `l` (the full matrix, or at least its lower triangle: entries
/// (i, j), j ≤ i, at `l[j n + i]`; M symmetric, so its column-major storage will
/// do) and factored in place.
#[derive(Debug, Clone)]
struct Factor {
    n: usize,
    pattern: Pattern,
    l: Vec<f64>,
    /// 1 / L_ii.
    inv: Vec<f64>,
}

impl Factor {
    fn dense(n: usize, divide: bool) -> Self {
        Factor {
            n,
            pattern: Pattern::Dense { divide },
            l: vec![0.0; n * n],
            inv: vec![0.0; n],
        }
    }

    /// `order` lists every index with ancestors first; `ancestors[i]` nearest first.
    fn tree(order: Vec<usize>, ancestors: &[Vec<usize>]) -> Self {
        let n = order.len();
        let mut start = Vec::with_capacity(n + 1);
        let mut anc = Vec::new();
        for a in ancestors {
            start.push(anc.len());
            anc.extend_from_slice(a);
        }
        start.push(anc.len());
        Factor {
            n,
            pattern: Pattern::Tree { order, anc, start },
            l: vec![0.0; n * n],
            inv: vec![0.0; n],
        }
    }

    /// Factor in place. A reduced diagonal element ≤ `threshold`, ≤ 0 or not
    /// finite is an error (so is any non-finite entry: it reaches a pivot).
    fn factor(&mut self, threshold: f64) -> Result<(), LinalgError> {
        let n = self.n;
        let check = |index: usize, d: f64| {
            if d <= threshold || d <= 0.0 || !d.is_finite() {
                Err(LinalgError::NotPositiveDefinite {
                    index,
                    value: d,
                    threshold,
                })
            } else {
                Ok(d.sqrt())
            }
        };
        let l = &mut self.l;
        let Pattern::Tree { order, anc, start } = &self.pattern else {
            return cholesky_factor_in_place(l, n, threshold, Some(&mut self.inv));
        };
        // Leaves first: L_cc = √M_cc, L_ci = M_ci / L_cc for the ancestors i, and
        // M_ij −= L_ci L_cj for the ancestors i of c and j = i or j an ancestor of i.
        for &c in order.iter().rev() {
            let anc = &anc[start[c]..start[c + 1]];
            let s = check(c, l[c * n + c])?;
            let (head, tail) = l.split_at_mut(c * n);
            let row_c = &mut tail[..n];
            row_c[c] = s;
            let inv = 1.0 / s;
            self.inv[c] = inv;
            for &i in anc {
                row_c[i] *= inv;
            }
            for (a, &i) in anc.iter().enumerate() {
                let lci = row_c[i];
                let row_i = &mut head[i * n..(i + 1) * n];
                row_i[i] -= lci * lci;
                // the ancestors of i are those of c after i
                for &j in &anc[a + 1..] {
                    row_i[j] -= lci * row_c[j];
                }
            }
        }
        Ok(())
    }

    /// b ← A⁻¹ b after a successful [`Factor::factor`].
    fn solve(&self, b: &mut [f64]) {
        let n = self.n;
        let (l, inv) = (&self.l, &self.inv);
        let Pattern::Tree { order, anc, start } = &self.pattern else {
            let divide = matches!(self.pattern, Pattern::Dense { divide: true });
            cholesky_solve_in_place(l, n, (!divide).then_some(&inv[..]), b);
            return;
        };
        // Lᵀ y = b, leaves first; then L x = y, root first.
        for &c in order.iter().rev() {
            let row = &l[c * n..(c + 1) * n];
            let y = b[c] * inv[c];
            b[c] = y;
            for &i in &anc[start[c]..start[c + 1]] {
                b[i] -= row[i] * y;
            }
        }
        for &c in order {
            let row = &l[c * n..(c + 1) * n];
            let mut v = b[c];
            for &i in &anc[start[c]..start[c + 1]] {
                v -= row[i] * b[i];
            }
            b[c] = v * inv[c];
        }
    }
}

/// The ancestor lists (nearest first) and a parents-first order of the coordinates
/// of the joint tree, or `None` when some coordinate is not the coordinate of exactly
/// one joint (actuator lengths: M is singular then and constraints are present).
fn joint_tree(model: &Model) -> Option<(Vec<usize>, Vec<Vec<usize>>)> {
    let k = model.nq();
    let mut seen = vec![false; k];
    let mut order = Vec::with_capacity(k);
    let mut ancestors = vec![Vec::new(); k];
    for j in &model.joints {
        // the ancestor coordinates of the joint: parent joints' coordinates upward
        let mut up = Vec::new();
        let mut body = j.parent.0;
        while let Some(pj) = model.bodies[body].parent_joint {
            let pj = &model.joints[pj.0];
            up.extend(pj.coords.iter().rev().map(|c| c.0));
            body = pj.parent.0;
        }
        for (d, c) in j.coords.iter().enumerate() {
            if c.0 >= k || seen[c.0] {
                return None;
            }
            seen[c.0] = true;
            order.push(c.0);
            let mut a: Vec<usize> = j.coords[..d].iter().rev().map(|c| c.0).collect();
            a.extend_from_slice(&up);
            ancestors[c.0] = a;
        }
    }
    // A chain (every pair of coordinates on one path) has nothing to exploit.
    let branched = ancestors.iter().enumerate().any(|(i, a)| {
        let pos = order.iter().position(|&c| c == i).unwrap_or(0);
        a.len() < pos
    });
    (order.len() == k && branched).then_some((order, ancestors))
}

/// Y = A⁻¹Φ_qᵀ into `y` (k × nc, column-major; `solve` applies A⁻¹ in place: the
/// factor of M̃ or the articulated-body factorisation of M), then the Schur
/// complement C = Φ_q Y (nc × nc, SPD) into `fc`, factored. `ps` is Φ_q column-major.
fn schur_complement(
    ps: &[f64],
    k: usize,
    nc: usize,
    y: &mut [f64],
    fc: &mut Factor,
    mut solve: impl FnMut(&mut [f64]),
) -> Result<(), LinalgError> {
    for a in 0..nc {
        let ya = &mut y[a * k..(a + 1) * k];
        for (i, v) in ya.iter_mut().enumerate() {
            *v = ps[i * nc + a];
        }
        solve(ya);
    }
    for a in 0..nc {
        for b in 0..=a {
            let yb = &y[b * k..(b + 1) * k];
            let v: f64 = (0..k).map(|i| ps[i * nc + a] * yb[i]).sum();
            fc.l[b * nc + a] = v;
        }
    }
    let max_c = (0..nc).fold(0.0_f64, |a, i| a.max(fc.l[i * nc + i]));
    fc.factor(DEFAULT_PIVOT_TOLERANCE * max_c)
}

/// Preallocated workspace of the constrained solve (see the module docs).
#[derive(Debug, Clone)]
pub struct ConstrainedSolve {
    k: usize,
    nc: usize,
    /// The factor of M̃ (or of M when nc = 0).
    fm: Factor,
    /// The factor of the Schur complement C.
    fc: Factor,
    /// Y = M̃⁻¹Φ_qᵀ, column-major k × nc.
    y: Vec<f64>,
    res: Vec<f64>,
    res_c: Vec<f64>,
    dx: Vec<f64>,
    dl: Vec<f64>,
    rho: f64,
    kkt: DMatrix<f64>,
    lu: LuWorkspace,
    kkt_rhs: DVector<f64>,
    /// Whether the last solve fell back to the LU of the augmented matrix.
    pub used_fallback: bool,
    /// One step of iterative refinement after the solve (default on: it gives
    /// back the digits the augmentation costs; the reduced formulations, which
    /// need 1e-10, not 1e-12, switch it off).
    pub refinement: bool,
    /// Compute the multipliers λ (default true). The reduced formulations, which
    /// read q̈ alone, switch it off: the coordinate-partitioned solve then leaves
    /// `lambda` unspecified (the others give it at no extra cost).
    pub multipliers: bool,
    /// Constrained systems with k + nc up to this size are solved by partial
    /// pivoting on the augmented matrix ([`SMALL_KKT`] by default; 0 forces the
    /// structured solve, as the tests do to check it on small machines). Up to
    /// this size [`ConstrainedSolve::solve_tree`] also keeps to the matrix paths
    /// (with nc = 0 too: the Cholesky of M), above it the articulated-body solve
    /// runs where the model qualifies.
    pub small_limit: usize,
    small: SmallKkt,
    /// The coordinate-partitioned solve of small systems, for models whose inputs
    /// partition the coordinates ([`ConstrainedSolve::for_model`]).
    partitioned: Option<Partitioned>,
    /// Try the coordinate-partitioned solve first on small systems where the model
    /// allows it (`partitioned.rs`). Off by default: its q̈ equals the elimination's
    /// to rounding, but λ, from the dependent rows Aᵀλ = f_D − (M q̈)_D, loses digits
    /// when the multipliers are small against M q̈ (the excavator: |λ| ≈ 50 against
    /// entries of M q̈ near 1e4, 4e-12 relative to the LU's λ), so the Baumgarte DAE,
    /// whose multipliers are a result, keeps the elimination. The reduced
    /// formulations, which need q̈ alone, turn it on.
    pub use_partition: bool,
    /// Whether the last solve was the coordinate-partitioned one.
    pub used_partition: bool,
    /// The articulated-body factorisation of M⁻¹ ([`super::aba`]), for models whose
    /// every coordinate is that of one revolute or prismatic joint.
    articulated: Option<Articulated>,
    /// Whether the last [`ConstrainedSolve::solve_tree`] went through the
    /// articulated-body factorisation (not the matrix paths).
    pub used_articulated: bool,
}

/// The default [`ConstrainedSolve::small_limit`]: up to this size (k + nc) the
/// elimination on the augmented matrix is cheaper than the structured solve
/// (measured with `compound bench`: the loader, k + nc = 9, and the four-bar, 5).
pub const SMALL_KKT: usize = 12;

impl ConstrainedSolve {
    /// For k coordinates and nc constraints, with no tree structure (M factored as
    /// a dense matrix).
    pub fn new(k: usize, nc: usize) -> Self {
        Self::with_factor(k, nc, Factor::dense(k, nc == 0))
    }

    /// For `model`: without constraints M is factored along the joint tree
    /// (branch-sparse LᵀL); with constraints as [`ConstrainedSolve::new`].
    pub fn for_model(model: &Model) -> Self {
        let (k, nc) = (model.nq(), model.nc());
        let fm = match joint_tree(model) {
            Some((order, anc)) if nc == 0 => Factor::tree(order, &anc),
            _ => Factor::dense(k, nc == 0),
        };
        let mut s = Self::with_factor(k, nc, fm);
        s.articulated = Articulated::for_model(model);
        s.partitioned = Partitioned::for_model(model);
        s
    }

    fn with_factor(k: usize, nc: usize, fm: Factor) -> Self {
        ConstrainedSolve {
            k,
            nc,
            fm,
            fc: Factor::dense(nc, false),
            y: vec![0.0; k * nc],
            res: vec![0.0; k],
            res_c: vec![0.0; nc],
            dx: vec![0.0; k],
            dl: vec![0.0; nc],
            rho: 0.0,
            kkt: DMatrix::zeros(k + nc, k + nc),
            lu: LuWorkspace::new(k + nc),
            kkt_rhs: DVector::zeros(k + nc),
            used_fallback: false,
            refinement: true,
            multipliers: true,
            small_limit: SMALL_KKT,
            small: SmallKkt::new(k, nc),
            partitioned: None,
            use_partition: false,
            used_partition: false,
            articulated: None,
            used_articulated: false,
        }
    }

    /// Whether [`ConstrainedSolve::solve_tree`] reads M (the model does not
    /// qualify for the articulated-body solve, or the small-system elimination
    /// applies): then assemble it beforehand; otherwise only S, Q^A and the tree are
    /// needed (and M is assembled on demand should the articulated path fail).
    pub fn reads_mass_matrix(&self) -> bool {
        self.articulated.is_none() || self.small_path()
    }

    /// Up to `small_limit` (k + nc) the matrix paths are cheaper than the
    /// articulated-body solve also without constraints (measured with `compound
    /// bench`: 8-link chain, Panda k = 9, UR5 k = 6, 10–14 % slower on the
    /// articulated path; 16 links 10 % faster).
    fn small_path(&self) -> bool {
        self.k + self.nc <= self.small_limit
    }

    /// As [`ConstrainedSolve::solve`], with M given by the spatial tree of
    /// `dynamics` (up to date at q, with S and Q^A): the articulated-body
    /// factorisation (Featherstone 2008, §7.3) when the model qualifies and the
    /// system is not small, with
    ///
    /// ```text
    /// Y = M⁻¹ Φ_qᵀ (nc solves)   C = Φ_q Y   λ = C⁻¹ (Φ_q M⁻¹ f − g)   x = M⁻¹ f − Y λ
    /// ```
    ///
    /// and the refinement step with M x by the tree, all O(k · nc + nc³); M positive
    /// definite needs no augmentation. Otherwise, or when a D of the factorisation
    /// or C fails its check, M is assembled in `dynamics`
    /// ([`Dynamics::ensure_mass_matrix`]) and [`ConstrainedSolve::solve`] runs.
    #[allow(clippy::too_many_arguments)]
    pub fn solve_tree(
        &mut self,
        model: &Model,
        dynamics: &mut Dynamics,
        phi_q: &DMatrix<f64>,
        f: &DVector<f64>,
        g: &DVector<f64>,
        x: &mut [f64],
        lambda: &mut DVector<f64>,
    ) -> Result<(), LinalgError> {
        self.used_articulated = false;
        if !self.reads_mass_matrix() && dynamics.tree_is_current() {
            self.check_shapes(&dynamics.m, phi_q, f, g, x, lambda)?;
            if let Some(mut art) = self.articulated.take() {
                let done = self.articulated_solve(&mut art, dynamics, phi_q, f, g, x, lambda);
                self.articulated = Some(art);
                if done {
                    self.used_fallback = false;
                    self.used_articulated = true;
                    return Ok(());
                }
            }
        }
        dynamics.ensure_mass_matrix(model);
        self.solve(&dynamics.m, phi_q, f, g, x, lambda)
    }

    /// The articulated-body path with `art` (taken out of `self`): false when its
    /// factorisation or that of C fails (the caller falls back).
    #[allow(clippy::too_many_arguments)]
    fn articulated_solve(
        &mut self,
        art: &mut Articulated,
        dynamics: &Dynamics,
        phi_q: &DMatrix<f64>,
        f: &DVector<f64>,
        g: &DVector<f64>,
        x: &mut [f64],
        lambda: &mut DVector<f64>,
    ) -> bool {
        let tree = &dynamics.tree;
        if art.factor(tree).is_err() {
            return false;
        }
        let (k, nc) = (self.k, self.nc);
        if nc > 0 {
            let ps = phi_q.as_slice();
            if schur_complement(ps, k, nc, &mut self.y, &mut self.fc, |v| art.solve(v)).is_err() {
                return false;
            }
        }
        let (f, g) = (f.as_slice(), g.as_slice());
        let lambda = lambda.as_mut_slice();
        self.apply_articulated(art, phi_q, f, g, x, lambda);
        if self.refinement {
            art.mass_times(tree, x, &mut self.res);
            self.refine(phi_q, f, g, x, lambda, |s, r, rc, dx, dl| {
                s.apply_articulated(art, phi_q, r, rc, dx, dl)
            });
        }
        true
    }

    /// With the articulated factors and those of C: x and λ for (f, g).
    fn apply_articulated(
        &mut self,
        art: &mut Articulated,
        phi_q: &DMatrix<f64>,
        f: &[f64],
        g: &[f64],
        x: &mut [f64],
        lambda: &mut [f64],
    ) {
        let nc = self.nc;
        x.copy_from_slice(f);
        art.solve(x);
        if nc == 0 {
            return;
        }
        self.schur_back_substitution(phi_q, g, x, lambda);
    }

    /// With x = A⁻¹ f̃ in `x` (A = M̃ or M, `y` = A⁻¹Φ_qᵀ and C factored):
    /// λ = C⁻¹(Φ_q x − g), then x ← x − Y λ.
    fn schur_back_substitution(
        &self,
        phi_q: &DMatrix<f64>,
        g: &[f64],
        x: &mut [f64],
        lambda: &mut [f64],
    ) {
        let (k, nc) = (self.k, self.nc);
        let ps = phi_q.as_slice();
        for (a, l) in lambda.iter_mut().enumerate() {
            *l = (0..k).map(|i| ps[i * nc + a] * x[i]).sum::<f64>() - g[a];
        }
        self.fc.solve(lambda);
        for (i, xi) in x.iter_mut().enumerate() {
            *xi -= (0..nc).map(|a| self.y[a * k + i] * lambda[a]).sum::<f64>();
        }
    }

    /// Solve [M Φᵀ; Φ 0] [x; λ] = [f; g]: x into `x` (length k), λ into `lambda`.
    /// M must be symmetric (a mass matrix); only that is read of it.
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
        self.check_shapes(m, phi_q, f, g, x, lambda)?;
        self.used_fallback = false;
        self.used_partition = false;
        let small = self.nc > 0 && self.k + self.nc <= self.small_limit;
        if let Some(p) = self
            .partitioned
            .as_ref()
            .filter(|_| small && self.use_partition)
        {
            let (ms, ps) = (m.as_slice(), phi_q.as_slice());
            let lambda = self.multipliers.then_some(lambda.as_mut_slice());
            if p.solve((ms, ps), (f.as_slice(), g.as_slice()), x, lambda) {
                self.used_partition = true;
                return Ok(());
            }
        }
        if small
            && self
                .small
                .solve(m, phi_q, f, g, x, lambda.as_mut_slice())
                .is_ok()
        {
            return Ok(());
        }
        if self.factor(m, phi_q).is_ok() {
            let (f, g) = (f.as_slice(), g.as_slice());
            self.apply(phi_q, f, g, x, lambda.as_mut_slice());
            if self.refinement {
                self.mass_times_matrix(m, x);
                self.refine(phi_q, f, g, x, lambda.as_mut_slice(), |s, r, rc, dx, dl| {
                    s.apply(phi_q, r, rc, dx, dl)
                });
            }
            return Ok(());
        }
        self.used_fallback = true;
        self.solve_dense(m, phi_q, f, g, x, lambda)
    }

    fn check_shapes(
        &self,
        m: &DMatrix<f64>,
        phi_q: &DMatrix<f64>,
        f: &DVector<f64>,
        g: &DVector<f64>,
        x: &[f64],
        lambda: &DVector<f64>,
    ) -> Result<(), LinalgError> {
        let (k, nc) = (self.k, self.nc);
        let dim = |operand, expected: (usize, usize), found: (usize, usize)| {
            if expected == found {
                Ok(())
            } else {
                Err(LinalgError::Dimension {
                    op: "ConstrainedSolve::solve",
                    operand,
                    expected,
                    found,
                })
            }
        };
        dim("m", (k, k), m.shape())?;
        dim("phi_q", (nc, k), phi_q.shape())?;
        dim("f", (k, 1), f.shape())?;
        dim("g", (nc, 1), g.shape())?;
        dim("x", (k, 1), (x.len(), 1))?;
        dim("lambda", (nc, 1), lambda.shape())
    }

    /// Factor M̃ = M + ρΦ_qᵀΦ_q, Y = M̃⁻¹Φ_qᵀ and C = Φ_q Y.
    fn factor(&mut self, m: &DMatrix<f64>, phi_q: &DMatrix<f64>) -> Result<(), LinalgError> {
        let (k, nc) = (self.k, self.nc);
        let (ms, ps) = (m.as_slice(), phi_q.as_slice());
        let max_m = (0..k).fold(0.0_f64, |a, i| a.max(ms[i * k + i]));
        let threshold = DEFAULT_PIVOT_TOLERANCE * max_m;
        if nc == 0 {
            // M symmetric: its column-major storage is its row-major storage.
            self.fm.l.copy_from_slice(ms);
            return self.fm.factor(threshold);
        }
        let max_p = ps
            .chunks_exact(nc)
            .fold(0.0_f64, |a, col| a.max(col.iter().map(|v| v * v).sum()));
        self.rho = if max_p > 0.0 {
            max_m.max(1e-300) / max_p
        } else {
            0.0
        };
        // the lower triangle of M̃, column-major
        let l = &mut self.fm.l;
        for j in 0..k {
            let pj = &ps[j * nc..(j + 1) * nc];
            for i in j..k {
                let pi = &ps[i * nc..(i + 1) * nc];
                let mut v = ms[j * k + i];
                for (a, b) in pi.iter().zip(pj) {
                    v += self.rho * a * b;
                }
                l[j * k + i] = v;
            }
        }
        let max_aug = (0..k).fold(0.0_f64, |a, i| a.max(self.fm.l[i * k + i]));
        self.fm.factor(DEFAULT_PIVOT_TOLERANCE * max_aug)?;
        let fm = &self.fm;
        schur_complement(ps, k, nc, &mut self.y, &mut self.fc, |v| fm.solve(v))
    }

    /// With the factors of [`ConstrainedSolve::factor`]: x and λ for the
    /// right-hand side (f, g).
    fn apply(
        &mut self,
        phi_q: &DMatrix<f64>,
        f: &[f64],
        g: &[f64],
        x: &mut [f64],
        lambda: &mut [f64],
    ) {
        let nc = self.nc;
        if nc == 0 {
            x.copy_from_slice(f);
            self.fm.solve(x);
            return;
        }
        let ps = phi_q.as_slice();
        for (j, r) in x.iter_mut().enumerate() {
            let mut v = f[j];
            for (p, g) in ps[j * nc..(j + 1) * nc].iter().zip(g) {
                v += self.rho * p * g;
            }
            *r = v;
        }
        self.fm.solve(x);
        self.schur_back_substitution(phi_q, g, x, lambda);
    }

    /// One step of iterative refinement, with M x already in `self.res`: the
    /// residuals r1 = f − M x − Φᵀλ, r2 = g − Φ x, solved by `apply` with the same
    /// factors (matrix or articulated) and added.
    fn refine(
        &mut self,
        phi_q: &DMatrix<f64>,
        f: &[f64],
        g: &[f64],
        x: &mut [f64],
        lambda: &mut [f64],
        mut apply: impl FnMut(&mut Self, &[f64], &[f64], &mut [f64], &mut [f64]),
    ) {
        let (k, nc) = (self.k, self.nc);
        let ps = phi_q.as_slice();
        for i in 0..k {
            let mut v = f[i] - self.res[i];
            for (p, l) in ps[i * nc..(i + 1) * nc].iter().zip(lambda.iter()) {
                v -= p * l;
            }
            self.res[i] = v;
        }
        for r in 0..nc {
            self.res_c[r] = g[r] - (0..k).map(|j| ps[j * nc + r] * x[j]).sum::<f64>();
        }
        let (res, res_c) = (
            std::mem::take(&mut self.res),
            std::mem::take(&mut self.res_c),
        );
        let (mut dx, mut dl) = (std::mem::take(&mut self.dx), std::mem::take(&mut self.dl));
        apply(self, &res, &res_c, &mut dx, &mut dl);
        for (xi, d) in x.iter_mut().zip(&dx) {
            *xi += d;
        }
        for (l, d) in lambda.iter_mut().zip(&dl) {
            *l += d;
        }
        (self.res, self.res_c, self.dx, self.dl) = (res, res_c, dx, dl);
    }

    /// M x into `self.res` (M column-major, symmetric: read by rows).
    fn mass_times_matrix(&mut self, m: &DMatrix<f64>, x: &[f64]) {
        let k = self.k;
        for (i, col) in m.as_slice().chunks_exact(k.max(1)).enumerate().take(k) {
            self.res[i] = col.iter().zip(x).map(|(a, b)| a * b).sum();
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
