//! Support shared by the unit tests, the integration tests and the benches; not part
//! of the public API.

/// A deterministic pseudo-random generator for tests: a 64-bit linear congruential
/// generator with Knuth's MMIX constants (Knuth, TAOCP vol. 2, §3.3.4), the top 53
/// bits giving a uniform `f64`. The state is the public field, so `Lcg(seed)` seeds it.
#[derive(Debug, Clone)]
pub struct Lcg(pub u64);

impl Lcg {
    /// Uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }

    /// A vector with entries uniform in [-s, s).
    pub fn vec(&mut self, n: usize, s: f64) -> Vec<f64> {
        (0..n).map(|_| self.range(-s, s)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::Lcg;

    /// The first outputs of seed 1 against the recurrence evaluated by hand in u128
    /// arithmetic, and the ranges of the derived samplers.
    #[test]
    fn lcg_follows_the_mmix_recurrence() {
        let (a, c) = (6364136223846793005u128, 1442695040888963407u128);
        let mut s = 1u128;
        let mut rng = Lcg(1);
        for _ in 0..5 {
            s = (a * s + c) % (1u128 << 64);
            let expected = (s >> 11) as f64 / (1u64 << 53) as f64;
            assert_eq!(rng.next_f64(), expected);
        }
        let mut rng = Lcg(42);
        let v = rng.vec(1000, 0.5);
        assert!(v.iter().all(|x| (-0.5..0.5).contains(x)));
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        assert!(mean.abs() < 0.05, "mean {mean}");
        assert!(v.iter().any(|&x| x < -0.45) && v.iter().any(|&x| x > 0.45));
    }
}
