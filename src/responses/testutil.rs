//! Seeded synthetic noise for the response tests.

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// A seeded generator of standard normal deviates (Box–Muller).
pub(crate) struct Noise(Pcg64);

impl Noise {
    pub(crate) fn new(seed: u64) -> Noise {
        Noise(Pcg64::seed_from_u64(seed))
    }

    /// One N(0, 1) deviate.
    pub(crate) fn normal(&mut self) -> f64 {
        let u1: f64 = 1.0 - self.0.random::<f64>(); // (0, 1]
        let u2: f64 = self.0.random::<f64>();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }

    /// `v` with N(0, sigma²) noise added to every value.
    pub(crate) fn add(&mut self, v: &[f64], sigma: f64) -> Vec<f64> {
        v.iter().map(|x| x + sigma * self.normal()).collect()
    }
}

/// `n` evenly spaced times on \[0, t_end\].
pub(crate) fn times(n: usize, t_end: f64) -> Vec<f64> {
    (0..n).map(|i| t_end * i as f64 / (n - 1) as f64).collect()
}

#[test]
fn noise_has_unit_variance() {
    // 20 000 deviates: the sample mean has SE 0.007, the variance SE 0.01.
    let mut n = Noise::new(1);
    let v: Vec<f64> = (0..20_000).map(|_| n.normal()).collect();
    let m = super::mean(&v);
    let s = super::std_dev(&v);
    assert!(m.abs() < 0.03 && (s - 1.0).abs() < 0.04, "{m} {s}");
}
