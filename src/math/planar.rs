//! Spatial algebra restricted to motion in a coordinate plane of the world, selected
//! at compile time by a `const PLANE: usize` parameter next to the general forms of
//! [`super::spatial`], so the recursive algorithms are written once for both.
//! `PLANE` is the index n of the plane's normal axis (0, 1 or 2: the y–z, z–x or
//! x–y plane), or [`SPATIAL`] for the general 3-D forms; (i, j) = (n + 1, n + 2)
//! mod 3 are the in-plane axes, in the cyclic order that keeps ×'s signs.
//!
//! A planar motion vector has ω = ω_n e_n and v_O in the plane (v_n = 0): it is what
//! a revolute joint about ±e_n or a prismatic joint along an axis in the plane
//! produces when every joint frame is turned about e_n only
//! ([`crate::model::Model::plane`]). Sums and motion cross products of planar
//! motions are planar, so velocities and accelerations come out exact. Forces are
//! read only through their power on a planar motion (S_iᵀ f = ω_n n_n + v_i f_i +
//! v_j f_j), which sees their in-plane part (n_n, f_i, f_j) alone. The in-plane part
//! of I a, of v ×* f and of a weight depends on the in-plane part of its operands
//! only. So the planar forms compute just that part and leave the out-of-plane
//! components (n_i, n_j, f_n) zero: a force they return is the in-plane part of the
//! wrench, enough for M, S and Q^A, not for out-of-plane reaction moments. (The same
//! sparsity of the motion subspace that Featherstone 2008, §4.5, exploits for joints
//! about a coordinate axis.)
//!
//! Every planar form does the general form's arithmetic on the in-plane components,
//! without the products with exact zeros: each of its sums has the general sum's
//! nonzero terms, at most two of them or in the same order, so on planar operands
//! the results are the same to the last bit (the test below checks it in all three
//! planes on random planar vectors and general inertias and forces), and a planar
//! model gets the same M, S and Q^A by either form.

use super::spatial::{rotate_symmetric, Force, Inertia, Motion};
use super::{cross, Mat3, Vec3};

/// The `PLANE` of the general 3-D forms.
pub const SPATIAL: usize = 3;

/// (i, j, n) of plane `PLANE` (< 3): the in-plane axes in cyclic order and the normal.
#[inline(always)]
const fn axes<const PLANE: usize>() -> (usize, usize, usize) {
    ((PLANE + 1) % 3, (PLANE + 2) % 3, PLANE)
}

/// Evaluate `$body` with the const `$P` bound to the plane normal of `$plane` (an
/// `Option<usize>`, [`crate::model::Model::plane`]) or to [`SPATIAL`]: one
/// monomorphised copy of the body per plane.
macro_rules! in_plane {
    ($plane:expr, $P:ident => $body:expr) => {
        match $plane {
            Some(0) => {
                const $P: usize = 0;
                $body
            }
            Some(1) => {
                const $P: usize = 1;
                $body
            }
            Some(2) => {
                const $P: usize = 2;
                $body
            }
            _ => {
                const $P: usize = $crate::math::planar::SPATIAL;
                $body
            }
        }
    };
}
pub(crate) use in_plane;

impl Motion {
    /// `self + s · other`; in a plane, of the in-plane components only.
    #[inline(always)]
    pub fn add_scaled_in<const PLANE: usize>(&self, other: &Motion, s: f64) -> Motion {
        if PLANE >= SPATIAL {
            return self.add_scaled(other, s);
        }
        let (i, j, n) = axes::<PLANE>();
        let mut out = Motion::ZERO;
        out.w[n] = self.w[n] + other.w[n] * s;
        out.v[i] = self.v[i] + other.v[i] * s;
        out.v[j] = self.v[j] + other.v[j] * s;
        out
    }

    /// `self + other`; in a plane, of the in-plane components only.
    #[inline(always)]
    pub fn plus_in<const PLANE: usize>(&self, other: &Motion) -> Motion {
        self.add_scaled_in::<PLANE>(other, 1.0)
    }

    /// The motion cross product `self ×ₘ m` (Featherstone 2008, Eq. 2.31); in a
    /// plane, of two planar motions (a planar motion, ω × ω = 0).
    #[inline(always)]
    pub fn cross_motion_in<const PLANE: usize>(&self, m: &Motion) -> Motion {
        if PLANE >= SPATIAL {
            return self.cross_motion(m);
        }
        let (i, j, n) = axes::<PLANE>();
        let (w, mw) = (self.w[n], m.w[n]);
        let mut out = Motion::ZERO;
        out.v[i] = self.v[j] * mw - w * m.v[j];
        out.v[j] = w * m.v[i] - self.v[i] * mw;
        out
    }

    /// The force cross product `self ×* f` (Featherstone 2008, Eq. 2.32); in a
    /// plane, the in-plane part for a planar `self`: (v_i f_j − v_j f_i, −ω_n f_j,
    /// ω_n f_i).
    #[inline(always)]
    pub fn cross_force_in<const PLANE: usize>(&self, f: &Force) -> Force {
        if PLANE >= SPATIAL {
            return self.cross_force(f);
        }
        let (i, j, n) = axes::<PLANE>();
        let w = self.w[n];
        let mut out = Force::ZERO;
        out.n[n] = self.v[i] * f.f[j] - self.v[j] * f.f[i];
        out.f[i] = -w * f.f[j];
        out.f[j] = w * f.f[i];
        out
    }

    /// The power `selfᵀ f`; in a plane, for a planar `self` (three products).
    #[inline(always)]
    pub fn dot_force_in<const PLANE: usize>(&self, f: &Force) -> f64 {
        if PLANE >= SPATIAL {
            return self.dot_force(f);
        }
        let (i, j, n) = axes::<PLANE>();
        self.w[n] * f.n[n] + (self.v[i] * f.f[i] + self.v[j] * f.f[j])
    }

    /// The velocity v_O + ω × p of the body point at `p` ([`Motion::point_velocity`]);
    /// in a plane, of a planar motion: (v_i − ω_n p_j, v_j + ω_n p_i, 0).
    #[inline(always)]
    pub fn point_velocity_in<const PLANE: usize>(&self, p: &Vec3<f64>) -> Vec3<f64> {
        if PLANE >= SPATIAL {
            return self.point_velocity(p);
        }
        let (i, j, n) = axes::<PLANE>();
        let w = self.w[n];
        let mut out = [0.0; 3];
        out[i] = self.v[i] - w * p[j];
        out[j] = self.v[j] + w * p[i];
        out
    }

    /// ω × u, the rate of a body-fixed direction `u`; in a plane, of a planar
    /// motion: (−ω_n u_j, ω_n u_i, 0).
    #[inline(always)]
    pub fn turn_in<const PLANE: usize>(&self, u: &Vec3<f64>) -> Vec3<f64> {
        if PLANE >= SPATIAL {
            return cross(&self.w, u);
        }
        let (i, j, n) = axes::<PLANE>();
        let w = self.w[n];
        let mut out = [0.0; 3];
        out[i] = -w * u[j];
        out[j] = w * u[i];
        out
    }
}

impl Force {
    /// `self + other`; in a plane, of the in-plane parts only.
    #[inline(always)]
    pub fn plus_in<const PLANE: usize>(&self, other: &Force) -> Force {
        if PLANE >= SPATIAL {
            return *self + *other;
        }
        let (i, j, n) = axes::<PLANE>();
        let mut out = Force::ZERO;
        out.n[n] = self.n[n] + other.n[n];
        out.f[i] = self.f[i] + other.f[i];
        out.f[j] = self.f[j] + other.f[j];
        out
    }
}

impl Inertia {
    /// The momentum `I a` (Featherstone 2008, Eq. 2.63); in a plane, its in-plane
    /// part for a planar `a`: (Ī_nn ω_n + h_i v_j − h_j v_i, m v_i − h_j ω_n,
    /// m v_j + h_i ω_n).
    #[inline(always)]
    pub fn apply_in<const PLANE: usize>(&self, a: &Motion) -> Force {
        if PLANE >= SPATIAL {
            return self.apply(a);
        }
        let (i, j, n) = axes::<PLANE>();
        let (h, w) = (&self.h, a.w[n]);
        let mut out = Force::ZERO;
        out.n[n] = self.ibar[n][n] * w + (h[i] * a.v[j] - h[j] * a.v[i]);
        out.f[i] = self.m * a.v[i] - h[j] * w;
        out.f[j] = self.m * a.v[j] + h[i] * w;
        out
    }

    /// The weight wrench `(h × g, m g)`; in a plane, its in-plane part (a component
    /// of g along the normal does no work on planar motions).
    #[inline(always)]
    pub fn weight_in<const PLANE: usize>(&self, g: &Vec3<f64>) -> Force {
        if PLANE >= SPATIAL {
            return self.weight(g);
        }
        let (i, j, n) = axes::<PLANE>();
        let mut out = Force::ZERO;
        out.n[n] = self.h[i] * g[j] - self.h[j] * g[i];
        out.f[i] = self.m * g[i];
        out.f[j] = self.m * g[j];
        out
    }

    /// `self += other`; in a plane, of the parameters planar motions read only
    /// (m, h_i, h_j, Ī_nn), for composite inertias that are scratch.
    #[inline(always)]
    pub fn accumulate_in<const PLANE: usize>(&mut self, other: &Inertia) {
        if PLANE >= SPATIAL {
            return self.accumulate(other);
        }
        let (i, j, n) = axes::<PLANE>();
        self.m += other.m;
        self.h[i] += other.h[i];
        self.h[j] += other.h[j];
        self.ibar[n][n] += other.ibar[n][n];
    }
}

/// R I Rᵀ for a symmetric I ([`rotate_symmetric`]); in a plane, for a rotation about
/// the normal (r_nn one, the other entries of row and column n zero, as every body
/// rotation of a planar model has them exactly): the whole tensor, in a third of the
/// products. Each entry is the general form's dot product of a row of R I with a row
/// of R (the lower-indexed row of R I for an off-diagonal entry, as there).
#[inline(always)]
pub fn rotate_symmetric_in<const PLANE: usize>(r: &Mat3<f64>, i3: &Mat3<f64>) -> Mat3<f64> {
    if PLANE >= SPATIAL {
        return rotate_symmetric(r, i3);
    }
    let (i, j, n) = axes::<PLANE>();
    // I read from its upper triangle, as the general form does
    let at = |a: usize, b: usize| i3[a.min(b)][a.max(b)];
    // rows i and j of R I: (R I)_pk = r_pi I_ik + r_pj I_jk
    let ri = |p: usize, k: usize| r[p][i] * at(i, k) + r[p][j] * at(j, k);
    let (ti, tj) = (
        [ri(i, 0), ri(i, 1), ri(i, 2)],
        [ri(j, 0), ri(j, 1), ri(j, 2)],
    );
    // (R I Rᵀ)_pq = (R I)_p · r_q over the in-plane k
    let dot = |t: &Vec3<f64>, q: usize| t[i] * r[q][i] + t[j] * r[q][j];
    let (lo, hi) = (i.min(j), i.max(j));
    let t_lo = if lo == i { &ti } else { &tj };
    let mut out = [[0.0; 3]; 3];
    out[i][i] = dot(&ti, i);
    out[j][j] = dot(&tj, j);
    out[lo][hi] = dot(t_lo, hi);
    out[hi][lo] = out[lo][hi];
    out[i][n] = ti[n];
    out[n][i] = ti[n];
    out[j][n] = tj[n];
    out[n][j] = tj[n];
    out[n][n] = i3[n][n];
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::axis_angle;

    /// Deterministic values in [−1, 1).
    fn values(seed: u64, n: usize) -> Vec<f64> {
        let mut rng = crate::testing::Lcg(
            seed.wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407),
        );
        rng.vec(n, 1.0)
    }

    /// A planar motion in plane `n` from three values (ω_n, v_i, v_j).
    fn planar_motion(n: usize, v: &[f64]) -> Motion {
        let (i, j) = ((n + 1) % 3, (n + 2) % 3);
        let mut m = Motion::ZERO;
        m.w[n] = v[0];
        m.v[i] = v[1];
        m.v[j] = v[2];
        m
    }

    /// The same number to the last bit (either sign of zero).
    fn close(a: f64, b: f64, what: &str) {
        assert!(a == b, "{what}: {a:e} vs {b:e}");
    }

    fn close3(a: &Vec3<f64>, b: &Vec3<f64>, what: &str) {
        for r in 0..3 {
            close(a[r], b[r], what);
        }
    }

    /// The planar forms of plane `P` against the general ones on random operands.
    fn check_plane<const P: usize>() {
        let (i, j, n) = axes::<P>();
        for seed in 0..50 {
            let x = values(seed + 100 * P as u64, 32);
            let (a, b) = (planar_motion(n, &x[0..3]), planar_motion(n, &x[3..6]));
            let f = Force {
                n: [x[6], x[7], x[8]],
                f: [x[9], x[10], x[11]],
            };
            let ic = [
                [2.0 + x[12], x[13], x[14]],
                [x[13], 2.0 + x[15], x[16]],
                [x[14], x[16], 2.0 + x[17]],
            ];
            let inertia = Inertia::from_body(1.5 + x[18], &[x[19], x[20], x[21]], &ic);
            let g = [x[22], x[23], x[24]];
            let in_plane = |p: &Force, q: &Force, what: &str| {
                close(p.n[n], q.n[n], what);
                close(p.f[i], q.f[i], what);
                close(p.f[j], q.f[j], what);
                assert_eq!([p.n[i], p.n[j], p.f[n]], [0.0; 3], "{what}");
            };
            let (m, c) = (a.cross_motion_in::<P>(&b), a.cross_motion(&b));
            close3(&m.w, &c.w, "×ₘ");
            close3(&m.v, &c.v, "×ₘ");
            in_plane(&a.cross_force_in::<P>(&f), &a.cross_force(&f), "×*");
            in_plane(&inertia.apply_in::<P>(&a), &inertia.apply(&a), "I a");
            in_plane(&inertia.weight_in::<P>(&g), &inertia.weight(&g), "weight");
            in_plane(&f.plus_in::<P>(&f), &(f + f), "f + f");
            close(a.dot_force_in::<P>(&f), a.dot_force(&f), "power");
            let p = [x[27], x[28], x[29]];
            close3(
                &a.point_velocity_in::<P>(&p),
                &a.point_velocity(&p),
                "v + ω × p",
            );
            close3(&a.turn_in::<P>(&p), &cross(&a.w, &p), "ω × u");
            let (s, t) = (a.add_scaled_in::<P>(&b, x[25]), a.add_scaled(&b, x[25]));
            close3(&s.w, &t.w, "a + s b");
            close3(&s.v, &t.v, "a + s b");
            let mut acc = inertia;
            acc.accumulate_in::<P>(&inertia);
            close(acc.ibar[n][n], 2.0 * inertia.ibar[n][n], "accumulate");
            close(acc.h[j], 2.0 * inertia.h[j], "accumulate");
            // a rotation about e_n with exact zeros off the plane
            let mut axis = [0.0; 3];
            axis[n] = if seed % 2 == 0 { 1.0 } else { -1.0 };
            let mut r = axis_angle(&axis, 3.0 * x[26]);
            for k in [i, j] {
                r[n][k] = 0.0;
                r[k][n] = 0.0;
            }
            r[n][n] = 1.0;
            let (p, q) = (rotate_symmetric_in::<P>(&r, &ic), rotate_symmetric(&r, &ic));
            for row in 0..3 {
                close3(&p[row], &q[row], "R I Rᵀ");
            }
        }
    }

    /// The in-plane parts of the planar forms equal the general forms on planar
    /// motions to the last bit, in each of the three coordinate planes, for general
    /// (3-D) inertias and forces, and the out-of-plane parts of the planar results
    /// are zero.
    #[test]
    fn planar_forms_equal_the_general_ones_in_the_plane() {
        check_plane::<0>();
        check_plane::<1>();
        check_plane::<2>();
    }
}
