//! The beam rig's strain-gauge electronics (Chiu & Lee; parameter sheet §3.3): a bridge
//! amplifier with a 20 Hz low-pass, then a 12-bit ADC over ±10 N (4.9 mN per count). The sheet
//! assumes the low-pass is the anti-aliasing filter of the 55.6 Hz sampler.
//!
//! The chain, per reading:
//!
//! 1. [`LowPass`]: the analog filter, run at the physics rate on the force the bridge sees
//!    (one component of the compliant sensor joint's wrench), held constant over each physics
//!    step. It is discretised *exactly* for that piecewise-constant input (zero-order-hold
//!    state-space discretisation, A_d = e^{A·dt}, B_d = A⁻¹(A_d − I)B, in closed form), so its
//!    samples are those of the continuous filter: DC gain exactly 1, the −3 dB point and the
//!    step response of the analog Butterworth filter (no bilinear frequency warping).
//! 2. Noise: a Gaussian draw of standard deviation `noise_n` per conversion, from the device's
//!    own ChaCha stream ([`crate::rng::device_rng`]), added to the filter output.
//! 3. [`Adc`]: the sampler converts at the control tick: the value is rounded to the nearest
//!    count of `range_n / 2^(bits−1)` and clipped to the two's-complement codes
//!    −2^(bits−1) … 2^(bits−1) − 1 (−10 N … +9.995 N for the sheet); a clipped conversion is a
//!    saturation and is counted.
//!
//! Nothing allocates after construction.

use crate::bounds::Bounds;
use crate::error::{positive, DeviceError};
use crate::rng::device_rng;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use std::f64::consts::{FRAC_1_SQRT_2, TAU};

const DEVICE: &str = "strain_gauge";

/// The electronics' settings; `Default` is the parameter sheet's (§3.3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrainGaugeConfig {
    /// Cut-off (−3 dB) frequency of the bridge amplifier's low-pass, Hz (20).
    pub lowpass_hz: f64,
    /// Order of the low-pass: 1 (single pole) or 2 (Butterworth, ζ = 1/√2) (2).
    pub lowpass_order: u32,
    /// ADC resolution, bits (12).
    pub adc_bits: u32,
    /// The ADC spans ±`range_n`, N (10).
    pub range_n: f64,
    /// Standard deviation of the Gaussian noise added before the ADC, N (0).
    pub noise_n: f64,
    /// The wrench component the bridge reads: 0/1/2 = the sensor frame's x/y/z force (1: the
    /// beam's swing direction).
    pub axis: usize,
}

impl StrainGaugeConfig {
    /// Checks every field against its range (the only range checks of this device; the scene
    /// reader reports a failure at the key of the same name).
    pub fn validate(&self) -> Result<(), DeviceError> {
        Bounds::POSITIVE
            .at_most(1e5)
            .check(DEVICE, "lowpass_hz", self.lowpass_hz)?;
        Bounds::integers(1, 2).check(DEVICE, "lowpass_order", f64::from(self.lowpass_order))?;
        Bounds::integers(4, 24).check(DEVICE, "adc_bits", f64::from(self.adc_bits))?;
        Bounds::POSITIVE
            .at_most(1e6)
            .check(DEVICE, "range_n", self.range_n)?;
        Bounds::NON_NEGATIVE
            .at_most(1e6)
            .check(DEVICE, "noise_n", self.noise_n)?;
        Bounds::integers(0, 2).check(DEVICE, "axis", self.axis as f64)?;
        Ok(())
    }
}

impl Default for StrainGaugeConfig {
    fn default() -> Self {
        Self {
            lowpass_hz: 20.0,
            lowpass_order: 2,
            adc_bits: 12,
            range_n: 10.0,
            noise_n: 0.0,
            axis: 1,
        }
    }
}

/// A first- or second-order (Butterworth) analog low-pass with unit DC gain, discretised
/// exactly for an input held constant over each step of `dt_s`.
///
/// State x = [y, ẏ]: order 1 is ẏ = ω(u − y) (the second state stays 0); order 2 is
/// ÿ + 2ζω·ẏ + ω²·y = ω²·u with ζ = 1/√2, ω = 2π·`cutoff_hz`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LowPass {
    ad: [[f64; 2]; 2],
    bd: [f64; 2],
    x: [f64; 2],
    settled: bool,
}

impl LowPass {
    /// The filter of `order` (1 or 2) with cut-off `cutoff_hz` for steps of `dt_s`; the state
    /// starts at rest at 0 (see [`LowPass::settle`]).
    pub fn new(cutoff_hz: f64, order: u32, dt_s: f64) -> Result<Self, DeviceError> {
        positive(DEVICE, "lowpass_hz", cutoff_hz)?;
        positive(DEVICE, "physics_dt_s", dt_s)?;
        let w = TAU * cutoff_hz;
        let (ad, bd) = match order {
            1 => {
                let e = (-w * dt_s).exp();
                ([[e, 0.0], [0.0, 0.0]], [1.0 - e, 0.0])
            }
            2 => {
                // e^{A·h} for A = [[0, 1], [−ω², −2ζω]]: poles −σ ± jω_d.
                let sigma = FRAC_1_SQRT_2 * w;
                let wd = FRAC_1_SQRT_2 * w;
                let decay = (-sigma * dt_s).exp();
                let (s, c) = (wd * dt_s).sin_cos();
                let a01 = decay * s / wd;
                let ad = [
                    [decay * (c + sigma / wd * s), a01],
                    [-w * w * a01, decay * (c - sigma / wd * s)],
                ];
                // B_d = A⁻¹(A_d − I)B: the states' step response over one step.
                let bd = [1.0 - ad[0][0], w * w * a01];
                (ad, bd)
            }
            _ => {
                return Err(DeviceError::invalid(
                    DEVICE,
                    "lowpass_order",
                    f64::from(order),
                    "must be 1 or 2",
                ))
            }
        };
        Ok(Self {
            ad,
            bd,
            x: [0.0; 2],
            settled: false,
        })
    }

    /// Puts the filter in steady state on input `u` (output `u`, at rest).
    pub fn settle(&mut self, u: f64) {
        self.x = [u, 0.0];
        self.settled = true;
    }

    /// Whether [`LowPass::settle`] or [`LowPass::step`] has been called.
    pub fn is_settled(&self) -> bool {
        self.settled
    }

    /// Advances one step with input `u` held over it; returns the output at its end.
    pub fn step(&mut self, u: f64) -> f64 {
        let [x0, x1] = self.x;
        self.x = [
            self.ad[0][0] * x0 + self.ad[0][1] * x1 + self.bd[0] * u,
            self.ad[1][0] * x0 + self.ad[1][1] * x1 + self.bd[1] * u,
        ];
        self.settled = true;
        self.x[0]
    }

    /// The current output.
    pub fn output(&self) -> f64 {
        self.x[0]
    }
}

/// One ADC conversion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdcReading {
    /// The reading, N: a whole number of counts.
    pub value_n: f64,
    /// The code, counts (−2^(bits−1) … 2^(bits−1) − 1).
    pub code: i64,
    /// The input lay beyond the codes and was clipped.
    pub saturated: bool,
}

/// A bipolar ADC over ±`range_n` with two's-complement codes; counts its saturations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Adc {
    count_n: f64,
    half_codes: f64,
    saturations: u64,
}

impl Adc {
    /// An ADC of `bits` (2…32) over ±`range_n` (N, > 0).
    pub fn new(bits: u32, range_n: f64) -> Result<Self, DeviceError> {
        if !(2..=32).contains(&bits) {
            return Err(DeviceError::invalid(
                DEVICE,
                "adc_bits",
                f64::from(bits),
                "must be in 2..=32",
            ));
        }
        positive(DEVICE, "range_n", range_n)?;
        let half_codes = 2f64.powi(bits as i32 - 1);
        Ok(Self {
            count_n: range_n / half_codes,
            half_codes,
            saturations: 0,
        })
    }

    /// One count, N (`range_n / 2^(bits−1)`).
    pub fn count_n(&self) -> f64 {
        self.count_n
    }

    /// Converts `value_n`: the nearest count, clipped to the codes (a clip is counted). A NaN
    /// input reads as the bottom code and counts as a saturation.
    pub fn convert(&mut self, value_n: f64) -> AdcReading {
        let raw = (value_n / self.count_n).round();
        let code = if raw.is_nan() {
            -self.half_codes
        } else {
            raw.clamp(-self.half_codes, self.half_codes - 1.0)
        };
        let saturated = code != raw;
        self.saturations += u64::from(saturated);
        AdcReading {
            value_n: code * self.count_n,
            code: code as i64,
            saturated,
        }
    }

    /// Conversions clipped so far.
    pub fn saturations(&self) -> u64 {
        self.saturations
    }
}

/// The bridge amplifier, its low-pass, the noise and the ADC of one gauge bridge.
#[derive(Debug, Clone)]
pub struct StrainGauge {
    config: StrainGaugeConfig,
    filter: LowPass,
    adc: Adc,
    rng: ChaCha8Rng,
}

impl StrainGauge {
    /// The electronics for physics steps of `physics_dt_s`; the noise comes from stream
    /// `device` of scene seed `seed`.
    pub fn new(
        config: StrainGaugeConfig,
        physics_dt_s: f64,
        seed: u64,
        device: &str,
    ) -> Result<Self, DeviceError> {
        config.validate()?;
        Ok(Self {
            filter: LowPass::new(config.lowpass_hz, config.lowpass_order, physics_dt_s)?,
            adc: Adc::new(config.adc_bits, config.range_n)?,
            rng: device_rng(seed, device),
            config,
        })
    }

    /// Settles the analog filter on the bridge force `force_n` (the rig powered long before
    /// the run starts); the first [`StrainGauge::step`] does it on its own input otherwise.
    pub fn settle(&mut self, force_n: f64) {
        self.filter.settle(force_n);
    }

    /// Whether the analog filter has a state yet (settled or stepped).
    pub fn is_settled(&self) -> bool {
        self.filter.is_settled()
    }

    /// One physics step of the analog electronics with the bridge force `force_n`, N.
    pub fn step(&mut self, force_n: f64) {
        if !self.filter.is_settled() {
            self.filter.settle(force_n);
        }
        self.filter.step(force_n);
    }

    /// The analog output now (the filtered force before noise and ADC), N.
    pub fn analog_n(&self) -> f64 {
        self.filter.output()
    }

    /// One conversion of the sampler: filter output + noise, quantised and clipped.
    pub fn convert(&mut self) -> AdcReading {
        let mut v = self.filter.output();
        if self.config.noise_n > 0.0 {
            v += self.config.noise_n * self.rng.sample::<f64, _>(StandardNormal);
        }
        self.adc.convert(v)
    }

    /// One ADC count, N.
    pub fn count_n(&self) -> f64 {
        self.adc.count_n()
    }

    /// Conversions clipped at the ADC's range so far.
    pub fn saturations(&self) -> u64 {
        self.adc.saturations()
    }

    /// The configuration.
    pub fn config(&self) -> &StrainGaugeConfig {
        &self.config
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The physics step of the beam scenes, s.
    const DT: f64 = 1e-4;

    fn filter(order: u32) -> LowPass {
        LowPass::new(20.0, order, DT).unwrap_or_else(|e| panic!("{e}"))
    }

    /// Steady-state amplitude of the filter's response to a unit sine at `f_hz`: after 2 s of
    /// settling, the least-squares fit of sin and cos over a whole number of periods.
    fn gain_at(order: u32, f_hz: f64) -> f64 {
        let mut lp = filter(order);
        let w = TAU * f_hz;
        let settle = (2.0 / DT) as usize;
        let periods = (f_hz.ceil() as usize).max(1) * 2;
        let n = ((periods as f64 / f_hz) / DT).round() as usize;
        let (mut s, mut c) = (0.0, 0.0);
        for k in 0..settle + n {
            // Input held over the step that ends at t = (k + 1)·dt: its midpoint value, so
            // the hold's half-step delay does not enter the fitted phase.
            let t_mid = (k as f64 + 0.5) * DT;
            let y = lp.step((w * t_mid).sin());
            if k >= settle {
                let t = (k + 1) as f64 * DT;
                s += y * (w * t).sin();
                c += y * (w * t).cos();
            }
        }
        2.0 * (s * s + c * c).sqrt() / n as f64
    }

    #[test]
    fn dc_gain_is_one_for_both_orders() {
        for order in [1, 2] {
            let mut lp = filter(order);
            let mut y = 0.0;
            for _ in 0..20_000 {
                y = lp.step(3.7);
            }
            assert!((y - 3.7).abs() < 1e-9, "order {order}: {y}");
            // Settled on a value, the output stays there.
            let mut lp = filter(order);
            lp.settle(-2.5);
            assert!(lp.is_settled());
            assert!((lp.step(-2.5) + 2.5).abs() < 1e-12);
        }
    }

    #[test]
    fn minus_3_db_at_the_cutoff_within_one_percent() {
        for order in [1, 2] {
            let g = gain_at(order, 20.0);
            let rel = g / FRAC_1_SQRT_2 - 1.0;
            println!("order {order}: |H(20 Hz)| = {g:.5} ({:+.3} %)", 100.0 * rel);
            assert!(rel.abs() < 0.01, "order {order}: gain {g}");
        }
        // The Butterworth magnitude 1/√(1 + (f/fc)^(2n)) at the beam's 107 Hz gauge mode.
        for (order, predicted) in [(1, 0.1838), (2, 0.03492)] {
            let g = gain_at(order, 107.0);
            println!("order {order}: |H(107 Hz)| = {g:.5} (predicted {predicted})");
            assert!((g / predicted - 1.0).abs() < 0.01, "order {order}: {g}");
        }
    }

    #[test]
    fn second_order_step_overshoots_like_butterworth() {
        // ζ = 1/√2: overshoot e^{−πζ/√(1−ζ²)} = e^{−π} = 4.32 % at t = π/ω_d.
        let mut lp = filter(2);
        let (mut peak, mut k_peak) = (0.0, 0);
        for k in 0..10_000 {
            let y = lp.step(1.0);
            if y > peak {
                (peak, k_peak) = (y, k + 1);
            }
        }
        let overshoot = peak - 1.0;
        let expected = (-std::f64::consts::PI).exp();
        let t_peak = std::f64::consts::PI / (FRAC_1_SQRT_2 * TAU * 20.0);
        println!(
            "overshoot {:.4} % at {:.2} ms (analytic {:.4} % at {:.2} ms)",
            100.0 * overshoot,
            1e3 * k_peak as f64 * DT,
            100.0 * expected,
            1e3 * t_peak
        );
        assert!((overshoot - expected).abs() < 1e-4, "{overshoot}");
        assert!((k_peak as f64 * DT - t_peak).abs() <= DT);
        // The first-order filter does not overshoot and reaches 63 % at τ = 1/ω.
        let mut lp = filter(1);
        let tau_steps = (1.0 / (TAU * 20.0) / DT).round() as usize;
        let mut y = 0.0;
        for k in 0..10_000 {
            y = lp.step(1.0);
            assert!(y <= 1.0);
            if k + 1 == tau_steps {
                assert!((y - (1.0 - (-1.0f64).exp())).abs() < 2e-3, "{y}");
            }
        }
        assert!((y - 1.0).abs() < 1e-9);
    }

    #[test]
    fn rejects_bad_filters() {
        let e = LowPass::new(20.0, 3, DT).expect_err("order 3");
        assert!(e.to_string().contains("lowpass_order = 3"), "{e}");
        let e = LowPass::new(0.0, 2, DT).expect_err("0 Hz");
        assert!(e.to_string().contains("lowpass_hz = 0"), "{e}");
        let e = Adc::new(1, 10.0).expect_err("1 bit");
        assert!(e.to_string().contains("adc_bits = 1"), "{e}");
        let e = Adc::new(12, -1.0).expect_err("negative range");
        assert!(e.to_string().contains("range_n = -1"), "{e}");
        let bad = StrainGaugeConfig {
            noise_n: -0.1,
            ..StrainGaugeConfig::default()
        };
        let e = StrainGauge::new(bad, DT, 0, "g").expect_err("negative noise");
        assert!(e.to_string().contains("noise_n = -0.1"), "{e}");
    }

    #[test]
    fn adc_counts_clips_and_counts_saturations() {
        let mut adc = Adc::new(12, 10.0).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(adc.count_n(), 10.0 / 2048.0);
        assert!((adc.count_n() - 4.88e-3).abs() < 1e-5, "the sheet's 4.9 mN");
        // Nearest count: the beam's rate-tap press, 1.35 N·m/A · 3.7234 A·s/rad · 0.5 rad/s / 0.4 m.
        let press_n = 1.35 * 3.7234 * 0.5 / 0.4;
        let r = adc.convert(press_n);
        assert_eq!(r.code, 1287);
        assert!((r.value_n - press_n).abs() <= adc.count_n() / 2.0);
        assert!(!r.saturated);
        assert_eq!(adc.convert(-0.001).code, 0);
        assert_eq!(adc.convert(0.003).code, 1);
        // Top and bottom codes without clipping.
        assert_eq!(adc.convert(9.99).code, 2046);
        assert_eq!(adc.convert(-10.0).code, -2048);
        assert_eq!(adc.saturations(), 0);
        // Clipped: the top code is 2047 counts = 9.995 N, the bottom −2048 = −10 N.
        let r = adc.convert(25.0);
        assert_eq!((r.code, r.saturated), (2047, true));
        assert_eq!(r.value_n, 2047.0 * 10.0 / 2048.0);
        let r = adc.convert(-10.01);
        assert_eq!((r.code, r.value_n, r.saturated), (-2048, -10.0, true));
        assert!(adc.convert(f64::NAN).saturated);
        assert!(adc.convert(f64::INFINITY).saturated);
        assert_eq!(adc.saturations(), 4);
        // Every reading is a whole number of counts.
        for i in 0..1000 {
            let v = -12.0 + 0.0247 * f64::from(i);
            let r = adc.convert(v);
            assert_eq!(r.value_n, r.code as f64 * adc.count_n());
        }
    }

    fn readings(seed: u64, noise_n: f64) -> Vec<f64> {
        let config = StrainGaugeConfig {
            noise_n,
            ..StrainGaugeConfig::default()
        };
        let mut g =
            StrainGauge::new(config, DT, seed, "strain_gauge").unwrap_or_else(|e| panic!("{e}"));
        (0..2000)
            .map(|k| {
                g.step(2.0 + (0.3 * f64::from(k)).sin());
                g.convert().value_n
            })
            .collect()
    }

    #[test]
    fn noise_is_deterministic_from_the_seed() {
        assert_eq!(readings(7, 0.05), readings(7, 0.05));
        assert_ne!(readings(7, 0.05), readings(8, 0.05));
        // The noise has the configured std (±10 % over 20 000 conversions of a constant).
        let config = StrainGaugeConfig {
            noise_n: 0.05,
            ..StrainGaugeConfig::default()
        };
        let mut g =
            StrainGauge::new(config, DT, 3, "strain_gauge").unwrap_or_else(|e| panic!("{e}"));
        g.settle(1.0);
        let x: Vec<f64> = (0..20_000)
            .map(|_| {
                g.step(1.0);
                g.convert().value_n
            })
            .collect();
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let std = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / x.len() as f64).sqrt();
        assert!((mean - 1.0).abs() < 2e-3, "mean {mean}");
        assert!((std / 0.05 - 1.0).abs() < 0.1, "std {std}");
        // Without noise the same input gives the same readings whatever the seed.
        assert_eq!(readings(7, 0.0), readings(8, 0.0));
    }

    #[test]
    fn the_first_step_settles_and_the_gauge_clips_at_its_range() {
        let mut g = StrainGauge::new(StrainGaugeConfig::default(), DT, 0, "g")
            .unwrap_or_else(|e| panic!("{e}"));
        assert!(!g.is_settled());
        g.step(4.0);
        assert!((g.analog_n() - 4.0).abs() < 1e-12);
        // A 30 N plateau longer than the filter's settling saturates every conversion.
        for _ in 0..2000 {
            g.step(30.0);
        }
        let r = g.convert();
        assert!(r.saturated && r.value_n < 10.0 && r.value_n > 10.0 - 2.0 * g.count_n());
        assert_eq!(g.saturations(), 1);
    }
}
