//! [`Jet`]: a first-order dual number with a fixed number of directions, stored
//! flat (`re` and `[f64; N]`), used for the chunked forward-mode Jacobian pass.
//!
//! num-dual's `DualSVec64<N>` computes the same values (the tests check the two
//! against each other); this type keeps the derivative part unconditionally
//! present and fuses the product rule into one loop, which the compiler
//! vectorises. It implements only what [`crate::math::Real`] needs.

use crate::math::Real;
use std::ops::{Add, AddAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// `re + Σ eps[i] εᵢ` with εᵢ εⱼ = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jet<const N: usize> {
    /// Value.
    pub re: f64,
    /// Directional derivatives.
    pub eps: [f64; N],
}

impl<const N: usize> Jet<N> {
    /// A constant.
    #[inline]
    pub fn constant(re: f64) -> Self {
        Jet { re, eps: [0.0; N] }
    }

    /// A variable seeded in direction `i`.
    #[inline]
    pub fn variable(re: f64, i: usize) -> Self {
        let mut eps = [0.0; N];
        eps[i] = 1.0;
        Jet { re, eps }
    }

    /// Chain rule: f(self) with f = f0, f' = f1.
    #[inline]
    fn chain(self, f0: f64, f1: f64) -> Self {
        let mut eps = self.eps;
        for e in &mut eps {
            *e *= f1;
        }
        Jet { re: f0, eps }
    }
}

impl<const N: usize> Add for Jet<N> {
    type Output = Self;
    #[inline]
    fn add(mut self, o: Self) -> Self {
        self.re += o.re;
        for i in 0..N {
            self.eps[i] += o.eps[i];
        }
        self
    }
}

impl<const N: usize> Sub for Jet<N> {
    type Output = Self;
    #[inline]
    fn sub(mut self, o: Self) -> Self {
        self.re -= o.re;
        for i in 0..N {
            self.eps[i] -= o.eps[i];
        }
        self
    }
}

impl<const N: usize> Mul for Jet<N> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        let mut eps = [0.0; N];
        for i in 0..N {
            eps[i] = self.eps[i] * o.re + o.eps[i] * self.re;
        }
        Jet {
            re: self.re * o.re,
            eps,
        }
    }
}

impl<const N: usize> Neg for Jet<N> {
    type Output = Self;
    #[inline]
    fn neg(mut self) -> Self {
        self.re = -self.re;
        for e in &mut self.eps {
            *e = -*e;
        }
        self
    }
}

impl<const N: usize> Add<f64> for Jet<N> {
    type Output = Self;
    #[inline]
    fn add(mut self, o: f64) -> Self {
        self.re += o;
        self
    }
}

impl<const N: usize> Sub<f64> for Jet<N> {
    type Output = Self;
    #[inline]
    fn sub(mut self, o: f64) -> Self {
        self.re -= o;
        self
    }
}

impl<const N: usize> Mul<f64> for Jet<N> {
    type Output = Self;
    #[inline]
    fn mul(mut self, o: f64) -> Self {
        self.re *= o;
        for e in &mut self.eps {
            *e *= o;
        }
        self
    }
}

impl<const N: usize> AddAssign for Jet<N> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl<const N: usize> SubAssign for Jet<N> {
    #[inline]
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}

impl<const N: usize> MulAssign for Jet<N> {
    #[inline]
    fn mul_assign(&mut self, o: Self) {
        *self = *self * o;
    }
}

impl<const N: usize> Real for Jet<N> {
    #[inline]
    fn cst(x: f64) -> Self {
        Jet::constant(x)
    }
    #[inline]
    fn value(&self) -> f64 {
        self.re
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.re.sin_cos();
        (self.chain(s, c), self.chain(c, -s))
    }
    #[inline]
    fn sqrt(self) -> Self {
        let r = self.re.sqrt();
        self.chain(r, 0.5 / r)
    }
    #[inline]
    fn atan2(self, x: Self) -> Self {
        // d atan2(y, x) = (x dy − y dx) / (x² + y²)
        let d = self.re * self.re + x.re * x.re;
        let mut eps = [0.0; N];
        for (i, e) in eps.iter_mut().enumerate() {
            *e = (x.re * self.eps[i] - self.re * x.eps[i]) / d;
        }
        Jet {
            re: self.re.atan2(x.re),
            eps,
        }
    }
}
