//! Spatial algebra restricted to motion in the world x–y plane, selected at compile
//! time by a `const PLANAR: bool` parameter next to the general forms of
//! [`super::spatial`], so the recursive algorithms are written once for both.
//!
//! A planar motion vector has ω = (0, 0, ω_z) and v_O = (v_x, v_y, 0): it is what a
//! revolute joint about z or a prismatic joint along an axis in the plane produces
//! when every joint frame is turned about z only ([`crate::model::Model::planar`]).
//! Sums and motion cross products of planar motions are planar, so velocities and
//! accelerations come out exact. Forces are read only through their power on a
//! planar motion (S_iᵀ f = ω_z n_z + v_x f_x + v_y f_y), which sees their in-plane
//! part (n_z, f_x, f_y) alone. The in-plane part of I a, of v ×* f and of a weight
//! depends on the in-plane part of its operands only. So the planar forms compute
//! just that part and leave the out-of-plane components (n_x, n_y, f_z) zero: a
//! force they return is the in-plane part of the wrench, enough for M, S and Q^A,
//! not for out-of-plane reaction moments. (The same sparsity of the motion subspace
//! that Featherstone 2008, §4.5, exploits for joints about a coordinate axis.)
//!
//! Every planar form does the general form's arithmetic on the in-plane components
//! in the same order, without the products with exact zeros: on planar operands the
//! results are the same to the last bit (the test below checks it on random planar
//! vectors and general inertias and forces), so a planar model gets the same M, S
//! and Q^A by either form.

use super::spatial::{rotate_symmetric, Force, Inertia, Motion};
use super::{cross, Mat3, Vec3};

impl Motion {
    /// `self + s · other`; with `PLANAR`, of the in-plane components only.
    #[inline(always)]
    pub fn add_scaled_in<const PLANAR: bool>(&self, other: &Motion, s: f64) -> Motion {
        if !PLANAR {
            return self.add_scaled(other, s);
        }
        Motion {
            w: [0.0, 0.0, self.w[2] + other.w[2] * s],
            v: [self.v[0] + other.v[0] * s, self.v[1] + other.v[1] * s, 0.0],
        }
    }

    /// `self + other`; with `PLANAR`, of the in-plane components only.
    #[inline(always)]
    pub fn plus_in<const PLANAR: bool>(&self, other: &Motion) -> Motion {
        self.add_scaled_in::<PLANAR>(other, 1.0)
    }

    /// The motion cross product `self ×ₘ m` (Featherstone 2008, Eq. 2.31); with
    /// `PLANAR`, of two planar motions (a planar motion, ω × ω = 0).
    #[inline(always)]
    pub fn cross_motion_in<const PLANAR: bool>(&self, m: &Motion) -> Motion {
        if !PLANAR {
            return self.cross_motion(m);
        }
        let (w, mw) = (self.w[2], m.w[2]);
        Motion {
            w: [0.0; 3],
            v: [
                self.v[1] * mw - w * m.v[1],
                w * m.v[0] - self.v[0] * mw,
                0.0,
            ],
        }
    }

    /// The force cross product `self ×* f` (Featherstone 2008, Eq. 2.32); with
    /// `PLANAR`, the in-plane part for a planar `self`: (v_x f_y − v_y f_x,
    /// −ω_z f_y, ω_z f_x).
    #[inline(always)]
    pub fn cross_force_in<const PLANAR: bool>(&self, f: &Force) -> Force {
        if !PLANAR {
            return self.cross_force(f);
        }
        let w = self.w[2];
        Force {
            n: [0.0, 0.0, self.v[0] * f.f[1] - self.v[1] * f.f[0]],
            f: [-w * f.f[1], w * f.f[0], 0.0],
        }
    }

    /// The power `selfᵀ f`; with `PLANAR`, for a planar `self` (three products).
    #[inline(always)]
    pub fn dot_force_in<const PLANAR: bool>(&self, f: &Force) -> f64 {
        if !PLANAR {
            return self.dot_force(f);
        }
        self.w[2] * f.n[2] + (self.v[0] * f.f[0] + self.v[1] * f.f[1])
    }
}

impl Motion {
    /// The velocity v_O + ω × p of the body point at `p` ([`Motion::point_velocity`]);
    /// with `PLANAR`, of a planar motion: (v_x − ω_z p_y, v_y + ω_z p_x, 0).
    #[inline(always)]
    pub fn point_velocity_in<const PLANAR: bool>(&self, p: &Vec3<f64>) -> Vec3<f64> {
        if !PLANAR {
            return self.point_velocity(p);
        }
        let w = self.w[2];
        [self.v[0] - w * p[1], self.v[1] + w * p[0], 0.0]
    }

    /// ω × u, the rate of a body-fixed direction `u`; with `PLANAR`, of a planar
    /// motion: (−ω_z u_y, ω_z u_x, 0).
    #[inline(always)]
    pub fn turn_in<const PLANAR: bool>(&self, u: &Vec3<f64>) -> Vec3<f64> {
        if !PLANAR {
            return cross(&self.w, u);
        }
        let w = self.w[2];
        [-w * u[1], w * u[0], 0.0]
    }
}

impl Force {
    /// `self + other`; with `PLANAR`, of the in-plane parts only.
    #[inline(always)]
    pub fn plus_in<const PLANAR: bool>(&self, other: &Force) -> Force {
        if !PLANAR {
            return *self + *other;
        }
        Force {
            n: [0.0, 0.0, self.n[2] + other.n[2]],
            f: [self.f[0] + other.f[0], self.f[1] + other.f[1], 0.0],
        }
    }
}

impl Inertia {
    /// The momentum `I a` (Featherstone 2008, Eq. 2.63); with `PLANAR`, its in-plane
    /// part for a planar `a`: (Ī_zz ω_z + h_x v_y − h_y v_x, m v_x − h_y ω_z,
    /// m v_y + h_x ω_z).
    #[inline(always)]
    pub fn apply_in<const PLANAR: bool>(&self, a: &Motion) -> Force {
        if !PLANAR {
            return self.apply(a);
        }
        let (h, w) = (&self.h, a.w[2]);
        Force {
            n: [
                0.0,
                0.0,
                self.ibar[2][2] * w + (h[0] * a.v[1] - h[1] * a.v[0]),
            ],
            f: [self.m * a.v[0] - h[1] * w, self.m * a.v[1] + h[0] * w, 0.0],
        }
    }

    /// The weight wrench `(h × g, m g)`; with `PLANAR`, its in-plane part (a
    /// component of g along z does no work on planar motions).
    #[inline(always)]
    pub fn weight_in<const PLANAR: bool>(&self, g: &Vec3<f64>) -> Force {
        if !PLANAR {
            return self.weight(g);
        }
        Force {
            n: [0.0, 0.0, self.h[0] * g[1] - self.h[1] * g[0]],
            f: [self.m * g[0], self.m * g[1], 0.0],
        }
    }

    /// `self += other`; with `PLANAR`, of the parameters planar motions read only
    /// (m, h_x, h_y, Ī_zz), for composite inertias that are scratch.
    #[inline(always)]
    pub fn accumulate_in<const PLANAR: bool>(&mut self, other: &Inertia) {
        if !PLANAR {
            return self.accumulate(other);
        }
        self.m += other.m;
        self.h[0] += other.h[0];
        self.h[1] += other.h[1];
        self.ibar[2][2] += other.ibar[2][2];
    }
}

/// R I Rᵀ for a symmetric I ([`rotate_symmetric`]); with `PLANAR`, for a rotation
/// about z (the entries r_02, r_12, r_20, r_21 zero and r_22 one, as every body
/// rotation of a planar model has them exactly): the whole tensor, in a quarter of
/// the products.
#[inline(always)]
pub fn rotate_symmetric_in<const PLANAR: bool>(r: &Mat3<f64>, i: &Mat3<f64>) -> Mat3<f64> {
    if !PLANAR {
        return rotate_symmetric(r, i);
    }
    let ([r00, r01, _], [r10, r11, _]) = (r[0], r[1]);
    let (a, b, d) = (i[0][0], i[1][1], i[0][1]);
    let (e, f) = (i[0][2], i[1][2]);
    // the first two rows of R I, then their products with the rows of R
    let (t00, t01, t02) = (r00 * a + r01 * d, r00 * d + r01 * b, r00 * e + r01 * f);
    let (t10, t11, t12) = (r10 * a + r11 * d, r10 * d + r11 * b, r10 * e + r11 * f);
    let xx = t00 * r00 + t01 * r01;
    let yy = t10 * r10 + t11 * r11;
    let xy = t00 * r10 + t01 * r11;
    [[xx, xy, t02], [xy, yy, t12], [t02, t12, i[2][2]]]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic values in [−1, 1).
    fn values(seed: u64, n: usize) -> Vec<f64> {
        let mut x = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (0..n)
            .map(|_| {
                x = x
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((x >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
            })
            .collect()
    }

    fn planar_motion(v: &[f64]) -> Motion {
        Motion {
            w: [0.0, 0.0, v[0]],
            v: [v[1], v[2], 0.0],
        }
    }

    /// The same number to the last bit (either sign of zero).
    fn close(a: f64, b: f64, what: &str) {
        assert!(a == b, "{what}: {a:e} vs {b:e}");
    }

    /// The in-plane parts of the planar forms equal the general forms on planar
    /// motions to the last bit, for general (3-D) inertias and forces, and the
    /// out-of-plane parts of the planar results are zero.
    #[test]
    fn planar_forms_equal_the_general_ones_in_the_plane() {
        for seed in 0..50 {
            let x = values(seed, 32);
            let (a, b) = (planar_motion(&x[0..3]), planar_motion(&x[3..6]));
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
                close(p.n[2], q.n[2], what);
                close(p.f[0], q.f[0], what);
                close(p.f[1], q.f[1], what);
                assert_eq!([p.n[0], p.n[1], p.f[2]], [0.0; 3], "{what}");
            };
            let (m, n) = (a.cross_motion_in::<true>(&b), a.cross_motion(&b));
            for r in 0..3 {
                close(m.w[r], n.w[r], "×ₘ");
                close(m.v[r], n.v[r], "×ₘ");
            }
            in_plane(&a.cross_force_in::<true>(&f), &a.cross_force(&f), "×*");
            in_plane(&inertia.apply_in::<true>(&a), &inertia.apply(&a), "I a");
            in_plane(
                &inertia.weight_in::<true>(&g),
                &inertia.weight(&g),
                "weight",
            );
            in_plane(&f.plus_in::<true>(&f), &(f + f), "f + f");
            close(a.dot_force_in::<true>(&f), a.dot_force(&f), "power");
            let p = [x[27], x[28], x[29]];
            let (u, w) = (a.point_velocity_in::<true>(&p), a.point_velocity(&p));
            let (t, c) = (a.turn_in::<true>(&p), cross(&a.w, &p));
            for r in 0..3 {
                close(u[r], w[r], "v + ω × p");
                close(t[r], c[r], "ω × u");
            }
            let s = a.add_scaled_in::<true>(&b, x[25]);
            let t = a.add_scaled(&b, x[25]);
            for r in 0..3 {
                close(s.w[r], t.w[r], "a + s b");
                close(s.v[r], t.v[r], "a + s b");
            }
            let mut acc = inertia;
            acc.accumulate_in::<true>(&inertia);
            close(acc.ibar[2][2], 2.0 * inertia.ibar[2][2], "accumulate");
            close(acc.h[1], 2.0 * inertia.h[1], "accumulate");
            let (sn, cs) = (3.0 * x[26]).sin_cos();
            let r = [[cs, -sn, 0.0], [sn, cs, 0.0], [0.0, 0.0, 1.0]];
            let (p, q) = (
                rotate_symmetric_in::<true>(&r, &ic),
                rotate_symmetric(&r, &ic),
            );
            for i in 0..3 {
                for j in 0..3 {
                    close(p[i][j], q[i][j], "R I Rᵀ");
                }
            }
        }
    }
}
