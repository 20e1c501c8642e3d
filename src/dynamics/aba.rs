//! The articulated-body factorisation of M⁻¹ (Featherstone, Rigid Body Dynamics
//! Algorithms, 2008, §7.3, Table 7.1), in the ground coordinates of [`super::tree`]
//! (every spatial vector in one frame, so no transforms appear).
//!
//! Factor once per q, leaves first: with Iᴬ_b = I_b plus the articulated
//! contributions of b's children, for the column S of b's joint
//!
//! ```text
//! U = Iᴬ_b S      D = Sᵀ U      Iᴬ_parent += Iᴬ_b − U Uᵀ / D
//! ```
//!
//! (a fixed joint passes Iᴬ_b on whole). Then M⁻¹ τ costs O(N): the inward pass of
//! the articulated bias forces with q̇ = 0 and no gravity, u = τ − Sᵀ pᴬ_b,
//! pᴬ_parent += pᴬ_b + U u / D, and the outward pass of the accelerations,
//! q̈ = (u − Uᵀ a_parent) / D, a_b = a_parent + S q̈. This replaces the O(N²) fill
//! of M and its O(N³) factorisation for a chain (whose M is dense).
//!
//! It applies when every coordinate is the coordinate of exactly one revolute or
//! prismatic joint (fixed joints anywhere): not to actuator lengths (no inertia, M
//! singular) nor to spherical joints in Euler parameters (four coordinates, three
//! degrees of freedom). [`Articulated::for_model`] says `None` for those.
//!
//! Every D is checked: not finite, ≤ 0, or ≤ [`DEFAULT_PIVOT_TOLERANCE`] × max D
//! (a body carrying next to no inertia, e.g. a massless leaf) is an error, so the
//! caller falls back to the matrix solve.
//!
//! [`Articulated::mass_times`] gives M x in O(N) by the same tree (an RNEA with q̈ =
//! x, no velocity, no gravity), for the residual of iterative refinement.

use super::tree::SpatialTree;
use crate::math::linalg::{LinalgError, DEFAULT_PIVOT_TOLERANCE};
use crate::math::spatial::{Force, Inertia, Motion};
use crate::model::{JointKind, Model};

/// A 6-vector in the layout (ω, v) for motions and (n, f) for forces.
type Vec6 = [f64; 6];
/// A symmetric 6 × 6 articulated inertia mapping (ω, v) to (n, f).
type Mat6 = [[f64; 6]; 6];

/// One joint of the tree, in the model's (parents first) order.
#[derive(Debug, Clone, Copy)]
enum Step {
    /// A revolute or prismatic joint: its coordinate, child and parent body.
    Single { c: usize, b: usize, p: usize },
    /// A fixed joint: child and parent body.
    Fixed { b: usize, p: usize },
}

/// The preallocated articulated-body factorisation of M(q)⁻¹ for one model.
#[derive(Debug, Clone)]
pub struct Articulated {
    steps: Vec<Step>,
    /// Articulated inertia per body.
    ia: Vec<Mat6>,
    /// U = Iᴬ S per coordinate.
    u: Vec<Vec6>,
    /// D = Sᵀ Iᴬ S per coordinate.
    d: Vec<f64>,
    /// 1 / D per coordinate (the passes multiply: a division's latency would
    /// chain along a serial chain).
    dinv: Vec<f64>,
    /// The joint column S per coordinate, as of the last factorisation.
    s: Vec<Vec6>,
    /// Per body: articulated bias force (solve) or force (M x).
    bias: Vec<Vec6>,
    /// Per body: spatial acceleration.
    acc: Vec<Vec6>,
    /// u = τ − Sᵀ pᴬ per coordinate.
    uu: Vec<f64>,
}

#[inline]
fn motion6(m: &Motion) -> Vec6 {
    [m.w[0], m.w[1], m.w[2], m.v[0], m.v[1], m.v[2]]
}

#[inline]
fn dot6(a: &Vec6, b: &Vec6) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] + a[4] * b[4] + a[5] * b[5]
}

#[inline]
fn mat6_vec(a: &Mat6, x: &Vec6) -> Vec6 {
    std::array::from_fn(|i| dot6(&a[i], x))
}

/// The 6 × 6 form of a rigid-body inertia: [[Ī, [h]×], [[h]×ᵀ, m 1]]
/// (n = Ī ω + h × v, f = m v − h × ω, as [`Inertia::apply`]).
fn mat6(i: &Inertia) -> Mat6 {
    let h = i.h;
    let hx = [[0.0, -h[2], h[1]], [h[2], 0.0, -h[0]], [-h[1], h[0], 0.0]];
    let mut a = [[0.0; 6]; 6];
    for r in 0..3 {
        for c in 0..3 {
            a[r][c] = i.ibar[r][c];
            a[r][c + 3] = hx[r][c];
            a[r + 3][c] = hx[c][r];
        }
        a[r + 3][r + 3] = i.m;
    }
    a
}

impl Articulated {
    /// For `model`, or `None` when some coordinate is not the coordinate of exactly
    /// one revolute or prismatic joint (actuator lengths, spherical joints) or a
    /// joint comes before its parent's joint.
    pub fn for_model(model: &Model) -> Option<Self> {
        let (k, nb) = (model.nq(), model.bodies.len());
        let mut seen = vec![false; k];
        let mut placed = vec![false; nb];
        placed[0] = true;
        let mut steps = Vec::with_capacity(model.joints.len());
        for j in &model.joints {
            let (p, b) = (j.parent.0, j.child.0);
            if p >= nb || b >= nb || !placed[p] || placed[b] {
                return None;
            }
            placed[b] = true;
            match j.kind {
                JointKind::Revolute { .. } | JointKind::Prismatic { .. } => {
                    let [c] = j.coords[..] else { return None };
                    if c.0 >= k || seen[c.0] {
                        return None;
                    }
                    seen[c.0] = true;
                    steps.push(Step::Single { c: c.0, b, p });
                }
                JointKind::Fixed if j.coords.is_empty() => steps.push(Step::Fixed { b, p }),
                _ => return None,
            }
        }
        if seen.iter().any(|s| !s) {
            return None;
        }
        Some(Articulated {
            steps,
            ia: vec![[[0.0; 6]; 6]; nb],
            u: vec![[0.0; 6]; k],
            d: vec![0.0; k],
            dinv: vec![0.0; k],
            s: vec![[0.0; 6]; k],
            bias: vec![[0.0; 6]; nb],
            acc: vec![[0.0; 6]; nb],
            uu: vec![0.0; k],
        })
    }

    /// The articulated inertias at the q of `tree` (its columns and inertias up to
    /// date). An error names the coordinate whose D failed the check (module docs).
    pub fn factor(&mut self, tree: &SpatialTree) -> Result<(), LinalgError> {
        for (ia, i) in self.ia.iter_mut().zip(&tree.inertia) {
            *ia = mat6(i);
        }
        let mut max_d = 0.0_f64;
        for &step in self.steps.iter().rev() {
            match step {
                Step::Single { c, b, p } => {
                    let s = motion6(&tree.columns[c]);
                    let u = mat6_vec(&self.ia[b], &s);
                    let d = dot6(&s, &u);
                    if !(d > 0.0 && d.is_finite()) {
                        return Err(LinalgError::NotPositiveDefinite {
                            index: c,
                            value: d,
                            threshold: 0.0,
                        });
                    }
                    max_d = max_d.max(d);
                    let inv = 1.0 / d;
                    self.u[c] = u;
                    self.d[c] = d;
                    self.dinv[c] = inv;
                    self.s[c] = s;
                    if p != 0 {
                        let child = self.ia[b];
                        let parent = &mut self.ia[p];
                        for r in 0..6 {
                            let ur = u[r] * inv;
                            for col in 0..6 {
                                parent[r][col] += child[r][col] - ur * u[col];
                            }
                        }
                    }
                }
                Step::Fixed { b, p } => {
                    if p != 0 {
                        let child = self.ia[b];
                        for (pr, cr) in self.ia[p].iter_mut().zip(&child) {
                            for (x, y) in pr.iter_mut().zip(cr) {
                                *x += y;
                            }
                        }
                    }
                }
            }
        }
        let threshold = DEFAULT_PIVOT_TOLERANCE * max_d;
        match self.d.iter().position(|&d| d <= threshold) {
            Some(index) => Err(LinalgError::NotPositiveDefinite {
                index,
                value: self.d[index],
                threshold,
            }),
            None => Ok(()),
        }
    }

    /// x ← M⁻¹ x after a successful [`Articulated::factor`] (at the q of the tree
    /// it was given).
    pub fn solve(&mut self, x: &mut [f64]) {
        self.bias.fill([0.0; 6]);
        for &step in self.steps.iter().rev() {
            match step {
                Step::Single { c, b, p } => {
                    let pb = self.bias[b];
                    let u = x[c] - dot6(&self.s[c], &pb);
                    self.uu[c] = u;
                    let w = u * self.dinv[c];
                    let uc = &self.u[c];
                    let pp = &mut self.bias[p];
                    for r in 0..6 {
                        pp[r] += pb[r] + uc[r] * w;
                    }
                }
                Step::Fixed { b, p } => {
                    let pb = self.bias[b];
                    for (x, y) in self.bias[p].iter_mut().zip(&pb) {
                        *x += y;
                    }
                }
            }
        }
        self.acc[0] = [0.0; 6];
        for &step in &self.steps {
            match step {
                Step::Single { c, b, p } => {
                    let ap = self.acc[p];
                    let qdd = (self.uu[c] - dot6(&self.u[c], &ap)) * self.dinv[c];
                    x[c] = qdd;
                    let s = &self.s[c];
                    self.acc[b] = std::array::from_fn(|r| ap[r] + s[r] * qdd);
                }
                Step::Fixed { b, p } => self.acc[b] = self.acc[p],
            }
        }
    }

    /// `out` = M x at the q of `tree`, in O(N): accelerations a_b = a_parent + S x
    /// outward, forces I_b a_b summed inward, τ = Sᵀ f (no factorisation needed).
    pub fn mass_times(&mut self, tree: &SpatialTree, x: &[f64], out: &mut [f64]) {
        self.acc[0] = [0.0; 6];
        for &step in &self.steps {
            let (b, a) = match step {
                Step::Single { c, b, p } => {
                    let s = motion6(&tree.columns[c]);
                    let ap = self.acc[p];
                    (b, std::array::from_fn(|r| ap[r] + s[r] * x[c]))
                }
                Step::Fixed { b, p } => (b, self.acc[p]),
            };
            self.acc[b] = a;
            let m = Motion {
                w: [a[0], a[1], a[2]],
                v: [a[3], a[4], a[5]],
            };
            let f: Force = tree.inertia[b].apply(&m);
            self.bias[b] = [f.n[0], f.n[1], f.n[2], f.f[0], f.f[1], f.f[2]];
        }
        for &step in self.steps.iter().rev() {
            let (b, p) = match step {
                Step::Single { c, b, p } => {
                    out[c] = dot6(&motion6(&tree.columns[c]), &self.bias[b]);
                    (b, p)
                }
                Step::Fixed { b, p } => (b, p),
            };
            let fb = self.bias[b];
            for (x, y) in self.bias[p].iter_mut().zip(&fb) {
                *x += y;
            }
        }
    }
}
