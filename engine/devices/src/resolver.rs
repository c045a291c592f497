//! The joint resolvers of the DD Arm II: 16-bit absolute position per turn with last-bit
//! flicker (Volpe & Khosla §6.1–6.2: 2·(2π/2¹⁶) ≈ 96 µrad typical fluctuation).

use crate::bounds::Bounds;
use crate::error::DeviceError;
use crate::rng::device_rng;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use std::f64::consts::TAU;

const DEVICE: &str = "resolver";

/// Resolver settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResolverConfig {
    /// Counts per turn = 2^bits (16 in the paper).
    pub bits: u32,
    /// Probability that a reading is one count off (either way); 0 disables flicker.
    pub flicker_probability: f64,
}

impl ResolverConfig {
    /// Checks every field against its range: 4 to 32 bits, a probability for the flicker.
    pub fn validate(&self) -> Result<(), DeviceError> {
        Bounds::integers(4, 32).check(DEVICE, "bits", f64::from(self.bits))?;
        Bounds::UNIT.check(DEVICE, "flicker_probability", self.flicker_probability)?;
        Ok(())
    }
}

impl Default for ResolverConfig {
    fn default() -> Self {
        Self {
            bits: 16,
            flicker_probability: 0.0,
        }
    }
}

/// One joint's resolver.
#[derive(Debug, Clone)]
pub struct Resolver {
    step_rad: f64,
    flicker: f64,
    rng: ChaCha8Rng,
}

impl Resolver {
    /// A resolver whose flicker draws come from stream `device` of scene seed `seed`.
    pub fn new(config: ResolverConfig, seed: u64, device: &str) -> Result<Self, DeviceError> {
        config.validate()?;
        Ok(Self {
            step_rad: TAU / 2f64.powi(config.bits as i32),
            flicker: config.flicker_probability,
            rng: device_rng(seed, device),
        })
    }

    /// One count, rad (2π/2^bits).
    pub fn step_rad(&self) -> f64 {
        self.step_rad
    }

    /// The reading for true angle `q_true_rad`: the nearest count (absolute within a turn, kept
    /// continuous over turns), one count off with the flicker probability.
    pub fn measure(&mut self, q_true_rad: f64) -> f64 {
        let mut count = (q_true_rad / self.step_rad).round();
        if self.flicker > 0.0 && self.rng.random_bool(self.flicker) {
            count += if self.rng.random_bool(0.5) { 1.0 } else { -1.0 };
        }
        count * self.step_rad
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn resolver(p: f64) -> Resolver {
        let cfg = ResolverConfig {
            bits: 16,
            flicker_probability: p,
        };
        Resolver::new(cfg, 42, "resolver_j1").expect("valid")
    }

    #[test]
    fn step_is_two_pi_over_65536() {
        let mut r = resolver(0.0);
        assert_eq!(r.step_rad(), TAU / 65536.0);
        // Readings are exact multiples of the step, within half a step of the truth.
        for i in 0..1000 {
            let q = -7.0 + 0.0137 * f64::from(i);
            let m = r.measure(q);
            let counts = m / r.step_rad();
            assert!((counts - counts.round()).abs() < 1e-6, "{counts}");
            assert!((m - q).abs() <= r.step_rad() / 2.0 + 1e-15);
        }
        // Continuous over turns: one step above 2π is 65537 counts, not 1.
        assert_eq!(r.measure(TAU + r.step_rad()), 65537.0 * r.step_rad());
    }

    #[test]
    fn flicker_rate_matches_probability() {
        // 20 000 draws at p = 0.2: std of the rate 0.0028, tolerance ±0.012 (> 4σ).
        let mut r = resolver(0.2);
        let q = 100.0 * r.step_rad();
        let (mut off, mut up) = (0, 0);
        for _ in 0..20_000 {
            let d = ((r.measure(q) - q) / r.step_rad()).round();
            assert!(d.abs() <= 1.0);
            off += usize::from(d != 0.0);
            up += usize::from(d > 0.0);
        }
        let rate = off as f64 / 20_000.0;
        assert!((rate - 0.2).abs() < 0.012, "flicker rate {rate}");
        let up_share = up as f64 / off as f64;
        assert!(
            (up_share - 0.5).abs() < 0.03,
            "share of +1 flickers {up_share}"
        );
    }

    #[test]
    fn rejects_bad_config() {
        let bad = ResolverConfig {
            bits: 16,
            flicker_probability: 1.5,
        };
        let err = Resolver::new(bad, 0, "r").expect_err("p > 1").to_string();
        assert!(err.contains("flicker_probability = 1.5"), "{err}");
    }
}
