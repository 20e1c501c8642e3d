//! Spatial (6-D) vector algebra on fixed-size arrays, in ground coordinates
//! (Featherstone, Rigid Body Dynamics Algorithms, 2008, ch. 2; the "spatial vectors
//! in world frame" variant of §2.8): every motion vector is (ω, v_O) with v_O the
//! velocity of the body-fixed point passing through the world origin, every force
//! vector is (n_O, f) with n_O the moment about the world origin. Because all
//! vectors share one frame no coordinate transforms are needed along the tree.

use super::{cross, dot, Mat3, Vec3};

/// A spatial motion vector (velocity, acceleration or a joint motion column).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion {
    /// Angular part ω.
    pub w: Vec3<f64>,
    /// Linear part: velocity of the body point at the world origin.
    pub v: Vec3<f64>,
}

/// A spatial force vector (wrench about the world origin).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Force {
    /// Moment about the world origin.
    pub n: Vec3<f64>,
    /// Resultant force.
    pub f: Vec3<f64>,
}

/// A rigid-body spatial inertia about the world origin in its 10-parameter form:
/// mass m, first moment h = m c (c the centre of mass) and rotational inertia about
/// the origin Ī = `I_c − m [c]×²` (Featherstone 2008, Eq. 2.63). Sums of these are the
/// composite inertias of the CRBA.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Inertia {
    /// Mass.
    pub m: f64,
    /// First moment of mass m c about the origin.
    pub h: Vec3<f64>,
    /// Rotational inertia about the origin (symmetric).
    pub ibar: Mat3<f64>,
}

/// a + b.
#[inline]
pub(crate) fn add3(a: &Vec3<f64>, b: &Vec3<f64>) -> Vec3<f64> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[inline]
fn scale3(a: &Vec3<f64>, s: f64) -> Vec3<f64> {
    [a[0] * s, a[1] * s, a[2] * s]
}

impl Motion {
    /// The zero motion.
    pub const ZERO: Motion = Motion {
        w: [0.0; 3],
        v: [0.0; 3],
    };

    /// A pure rotation with angular velocity `w` about an axis through the point `p`.
    #[inline]
    pub fn rotation_about(w: Vec3<f64>, p: &Vec3<f64>) -> Motion {
        Motion { w, v: cross(p, &w) }
    }

    /// A pure translation with velocity `v`.
    #[inline]
    pub fn translation(v: Vec3<f64>) -> Motion {
        Motion { w: [0.0; 3], v }
    }

    /// v + ω × p: the velocity of the body point at `p` (for an acceleration
    /// (α, a_O) at q̈ = 0: a_O + α × p, the part of that point's acceleration
    /// without the centripetal term ω × ṗ).
    #[inline]
    pub fn point_velocity(&self, p: &Vec3<f64>) -> Vec3<f64> {
        add3(&self.v, &cross(&self.w, p))
    }

    /// self + s · other.
    #[inline]
    pub fn add_scaled(&self, other: &Motion, s: f64) -> Motion {
        Motion {
            w: add3(&self.w, &scale3(&other.w, s)),
            v: add3(&self.v, &scale3(&other.v, s)),
        }
    }

    /// The motion cross product self ×ₘ m (Featherstone 2008, Eq. 2.31).
    #[inline]
    pub fn cross_motion(&self, m: &Motion) -> Motion {
        Motion {
            w: cross(&self.w, &m.w),
            v: add3(&cross(&self.w, &m.v), &cross(&self.v, &m.w)),
        }
    }

    /// The force cross product self ×* f (Featherstone 2008, Eq. 2.32).
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            n: add3(&cross(&self.w, &f.n), &cross(&self.v, &f.f)),
            f: cross(&self.w, &f.f),
        }
    }

    /// The scalar product with a force (power).
    #[inline]
    pub fn dot_force(&self, f: &Force) -> f64 {
        dot(&self.w, &f.n) + dot(&self.v, &f.f)
    }
}

impl Force {
    /// The zero force.
    pub const ZERO: Force = Force {
        n: [0.0; 3],
        f: [0.0; 3],
    };
}

impl std::ops::Add for Motion {
    type Output = Motion;
    #[inline]
    fn add(self, other: Motion) -> Motion {
        Motion {
            w: add3(&self.w, &other.w),
            v: add3(&self.v, &other.v),
        }
    }
}

impl std::ops::Add for Force {
    type Output = Force;
    #[inline]
    fn add(self, other: Force) -> Force {
        Force {
            n: add3(&self.n, &other.n),
            f: add3(&self.f, &other.f),
        }
    }
}

impl Inertia {
    /// The zero inertia.
    pub const ZERO: Inertia = Inertia {
        m: 0.0,
        h: [0.0; 3],
        ibar: [[0.0; 3]; 3],
    };

    /// A body of mass `m`, centre of mass `c` and rotational inertia `ic` about the
    /// centre of mass, all in world coordinates (parallel-axis theorem, Eq. 2.63).
    /// `ic` is read as symmetric (its upper triangle), and Ī is exactly symmetric.
    #[inline]
    pub fn from_body(m: f64, c: &Vec3<f64>, ic: &Mat3<f64>) -> Inertia {
        let h = scale3(c, m);
        // Ī = I_c + m (|c|² 1 − c cᵀ): the diagonal gains m (c_j² + c_k²), an
        // off-diagonal entry −m c_i c_j; the six unique entries, then mirrored.
        let xx = ic[0][0] + (h[1] * c[1] + h[2] * c[2]);
        let yy = ic[1][1] + (h[0] * c[0] + h[2] * c[2]);
        let zz = ic[2][2] + (h[0] * c[0] + h[1] * c[1]);
        let xy = ic[0][1] - h[0] * c[1];
        let xz = ic[0][2] - h[0] * c[2];
        let yz = ic[1][2] - h[1] * c[2];
        Inertia {
            m,
            h,
            ibar: [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]],
        }
    }

    /// I (0, g): the weight of the body under the uniform gravity `g` as a wrench
    /// about the origin (n = h × g, f = m g), [`Inertia::apply`] of a pure
    /// translation without the terms that vanish with ω = 0.
    #[inline]
    pub fn weight(&self, g: &Vec3<f64>) -> Force {
        Force {
            n: cross(&self.h, g),
            f: scale3(g, self.m),
        }
    }

    /// I · a: the momentum of velocity `a`, or the force of acceleration `a`
    /// (n = Ī ω + h × v, f = m v − h × ω; Featherstone 2008, Eq. 2.62).
    #[inline]
    pub fn apply(&self, a: &Motion) -> Force {
        let iw = [
            dot(&self.ibar[0], &a.w),
            dot(&self.ibar[1], &a.w),
            dot(&self.ibar[2], &a.w),
        ];
        let hv = cross(&self.h, &a.v);
        let hw = cross(&self.h, &a.w);
        Force {
            n: add3(&iw, &hv),
            f: [
                self.m * a.v[0] - hw[0],
                self.m * a.v[1] - hw[1],
                self.m * a.v[2] - hw[2],
            ],
        }
    }

    /// self += other (composite inertia).
    #[inline]
    pub fn accumulate(&mut self, other: &Inertia) {
        self.m += other.m;
        self.h = add3(&self.h, &other.h);
        for i in 0..3 {
            for j in 0..3 {
                self.ibar[i][j] += other.ibar[i][j];
            }
        }
    }
}

/// R I Rᵀ for a symmetric I (its upper triangle is read), as a symmetric product:
/// T = R I, then only the six unique entries T Rᵀ (45 multiplications instead of
/// the 54 of two dense products), mirrored, so the result is exactly symmetric.
#[inline]
pub fn rotate_symmetric(r: &Mat3<f64>, i: &Mat3<f64>) -> Mat3<f64> {
    let (a, b, c) = (i[0][0], i[1][1], i[2][2]);
    let (d, e, f) = (i[0][1], i[0][2], i[1][2]);
    let row = |[r0, r1, r2]: Vec3<f64>| {
        [
            r0 * a + r1 * d + r2 * e,
            r0 * d + r1 * b + r2 * f,
            r0 * e + r1 * f + r2 * c,
        ]
    };
    let t = [row(r[0]), row(r[1]), row(r[2])];
    let xx = dot(&t[0], &r[0]);
    let yy = dot(&t[1], &r[1]);
    let zz = dot(&t[2], &r[2]);
    let xy = dot(&t[0], &r[1]);
    let xz = dot(&t[0], &r[2]);
    let yz = dot(&t[1], &r[2]);
    [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A point mass m at c moving with velocity u has momentum m u and angular
    /// momentum c × m u about the origin: I·(ω, v_O) with ω = 0, v_O = u.
    #[test]
    fn point_mass_momentum() {
        let c = [1.0, 2.0, -0.5];
        let i = Inertia::from_body(3.0, &c, &[[0.0; 3]; 3]);
        let u = [0.3, -0.2, 0.7];
        let h = i.apply(&Motion::translation(u));
        let p = scale3(&u, 3.0);
        for a in 0..3 {
            assert!((h.f[a] - p[a]).abs() < 1e-15);
            assert!((h.n[a] - cross(&c, &p)[a]).abs() < 1e-15);
        }
        // a rotation about an axis through c moves nothing of a point mass
        let r = i.apply(&Motion::rotation_about([0.1, 0.4, -0.3], &c));
        for a in 0..3 {
            assert!(r.f[a].abs() < 1e-15 && r.n[a].abs() < 1e-15);
        }
    }

    /// ×* is the dual of ×ₘ: (v ×ₘ m)·f = −m·(v ×* f).
    #[test]
    fn cross_products_are_dual() {
        let v = Motion {
            w: [0.3, -1.0, 0.2],
            v: [1.5, 0.1, -0.7],
        };
        let m = Motion {
            w: [-0.4, 0.6, 0.9],
            v: [0.2, 0.3, -1.1],
        };
        let f = Force {
            n: [0.5, -0.2, 0.8],
            f: [1.0, 0.4, -0.3],
        };
        let lhs = v.cross_motion(&m).dot_force(&f);
        let rhs = -m.dot_force(&v.cross_force(&f));
        assert!((lhs - rhs).abs() < 1e-14, "{lhs} vs {rhs}");
        assert!(lhs.abs() > 0.1);
    }
}
