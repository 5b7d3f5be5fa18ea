//! The deterministic pseudo-random generator of the randomized tests (a 64-bit linear
//! congruential generator, Knuth's MMIX constants): the same seed gives the same case on
//! every machine. Each test file uses a part of it.
#![allow(dead_code)]

/// A linear congruential generator; the field is its state (the seed).
pub struct Lcg(pub u64);

impl Lcg {
    /// Uniform in [−1, 1).
    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        0.5 * (self.next() + 1.0)
    }

    /// Uniform in 0..k (k ≥ 1).
    pub fn below(&mut self, k: usize) -> usize {
        ((self.unit() * k as f64) as usize).min(k - 1)
    }
}
