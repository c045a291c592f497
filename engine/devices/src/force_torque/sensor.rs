//! The Lord 15/50 sensor itself: a free-running 416 Hz clock that latches eight strain-gauge
//! readings (integer ADC counts with bias and noise) from the true wrench (§6.2, Fig. 5–6).

use super::calibration::{
    calibration_matrix, default_mounting, english_to_si, gauge_matrix, Calibration, GaugeMatrix,
    NM_PER_LBF_IN, N_PER_LBF,
};
use crate::bounds::Bounds;
use crate::error::DeviceError;
use crate::rng::device_rng;
use forcelab_model::Wrench;
use nalgebra::{SMatrix, SVector, UnitQuaternion};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

const DEVICE: &str = "ft_sensor";
/// Tolerance, in periods, for deciding that the clock has reached a sample instant.
const CLOCK_EPS: f64 = 1e-9;
/// Variance of the rounding error of one gauge, counts² (uniform over one count).
const QUANT_VAR: f64 = 1.0 / 12.0;

/// Configuration of the Lord 15/50 wrist sensor; `Default` is the paper's sensor.
#[derive(Debug, Clone, PartialEq)]
pub struct FtSensorConfig {
    /// Sample clock, Hz (416 in the paper).
    pub sample_rate_hz: f64,
    /// Clock phase: first sample instant, s in [0, 1/rate); `None` draws it from the seed.
    pub phase_s: Option<f64>,
    /// Standard deviation of the resulting force noise per axis, N (~0.1 N, §6.2).
    pub force_noise_n: f64,
    /// Standard deviation of the resulting torque noise per axis, N·m; must be at least the floor
    /// that the gauge electronics give for `force_noise_n` (about 0.003 N·m at 0.1 N).
    pub torque_noise_nm: f64,
    /// Offset of each gauge, counts.
    pub gauge_bias: [f64; 8],
    /// ADC counts per gauge unit (a rated single-axis load gives about one gauge unit).
    pub counts_per_gauge_unit: f64,
    /// ADC resolution; readings are signed and clip at ±2^(bits−1).
    pub adc_bits: u32,
    /// Rated force per gauge-frame axis, N (15, 15, 40 lbf).
    pub rated_force_n: [f64; 3],
    /// Rated torque per gauge-frame axis, N·m (50 lbf·in each).
    pub rated_torque_nm: [f64; 3],
    /// Relative error of the host's nominal calibration matrix: each entry of the nominal C is the
    /// true one times (1 + e·n), n standard normal from the seed; 0 = exact.
    pub calibration_error: f64,
    /// Orientation of the gauge frame (z = sensor axis) in the plant's sensor frame.
    pub mounting: UnitQuaternion<f64>,
}

impl Default for FtSensorConfig {
    fn default() -> Self {
        Self {
            sample_rate_hz: 416.0,
            phase_s: None,
            force_noise_n: 0.1,
            // §6.2 gives the force noise only; 0.005 N·m is above the floor the gauges give for
            // 0.1 N (about 0.003 N·m).
            torque_noise_nm: 0.005,
            gauge_bias: [152.0, -87.0, 240.0, 31.0, -164.0, 76.0, -42.0, 195.0],
            counts_per_gauge_unit: 12_000.0,
            adc_bits: 16,
            rated_force_n: [15.0 * N_PER_LBF, 15.0 * N_PER_LBF, 40.0 * N_PER_LBF],
            rated_torque_nm: [50.0 * NM_PER_LBF_IN; 3],
            calibration_error: 0.0,
            mounting: default_mounting(),
        }
    }
}

/// One latched set of eight gauge readings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaugeSample {
    /// Sample instant, s (the sensor's clock instant, or the request time).
    pub time_s: f64,
    /// Gauge readings, integer ADC counts stored as f64.
    pub gauges: [f64; 8],
    /// The true wrench exceeded the rated range, or a gauge clipped at the ADC limit.
    pub saturated: bool,
    /// Clock sample number n (instant phase + n/rate); for requested samples, the request count.
    pub index: u64,
}

/// Per-gauge noise and the torque-subspace noise that together give the configured stds.
#[derive(Debug, Clone, Copy, PartialEq)]
struct NoiseModel {
    /// Analog noise std of each gauge, counts.
    gauge_std: [f64; 8],
    /// Extra torque noise std per gauge-frame torque axis, lbf·in.
    torque_std: [f64; 3],
}

/// The Lord 15/50 sensor with its own clock and random stream.
#[derive(Debug, Clone)]
pub struct FtSensor {
    config: FtSensorConfig,
    /// True gauge matrix scaled to counts per (lbf, lbf·in).
    counts_per_wrench: GaugeMatrix,
    noise: NoiseModel,
    nominal: Calibration,
    phase_s: f64,
    period_s: f64,
    adc_max: f64,
    rng: ChaCha8Rng,
    next_index: u64,
    requests: u64,
    latest: Option<GaugeSample>,
    last_wrench: Wrench,
}

impl FtSensor {
    /// Builds the sensor; `seed` is the scene seed and `device` the name of its random stream.
    pub fn new(config: FtSensorConfig, seed: u64, device: &str) -> Result<Self, DeviceError> {
        config.validate()?;
        let mut rng = device_rng(seed, device);
        let period_s = 1.0 / config.sample_rate_hz;
        let phase_s = match config.phase_s {
            Some(p) => p,
            None => rng.random::<f64>() * period_s,
        };
        let g = gauge_matrix();
        let c = calibration_matrix(&g)?;
        let noise = noise_model(&c, &config)?;
        let nominal = Calibration {
            matrix: perturb(&c, config.calibration_error, &mut rng),
            counts_per_gauge_unit: config.counts_per_gauge_unit,
            mounting: config.mounting,
        };
        Ok(Self {
            counts_per_wrench: g * config.counts_per_gauge_unit,
            adc_max: 2f64.powi(config.adc_bits as i32 - 1),
            noise,
            nominal,
            phase_s,
            period_s,
            rng,
            next_index: 0,
            requests: 0,
            latest: None,
            last_wrench: Wrench::ZERO,
            config,
        })
    }

    /// Call after every physics step with the wrench the robot side applies to the tool side, in
    /// the plant's sensor frame (N, N·m about the gauge centre): latches a sample when the clock
    /// has passed an instant (only the newest if several passed).
    pub fn update(&mut self, time_s: f64, wrench_in_sensor: &Wrench) {
        self.last_wrench = *wrench_in_sensor;
        let Some(n) = self.instant_at_or_before(time_s) else {
            return;
        };
        if n >= self.next_index {
            let instant = self.phase_s + n as f64 * self.period_s;
            let sample = self.latch(instant, n);
            self.latest = Some(sample);
            self.next_index = n + 1;
        }
    }

    /// Takes a sample now from the last wrench given to [`FtSensor::update`] (request mode).
    pub fn sample_now(&mut self, time_s: f64) -> GaugeSample {
        let sample = self.latch(time_s, self.requests);
        self.requests += 1;
        sample
    }

    /// The latest complete clock sample, if any.
    pub fn latest(&self) -> Option<&GaugeSample> {
        self.latest.as_ref()
    }

    /// The host's nominal calibration (the true one perturbed by `calibration_error`).
    pub fn nominal_calibration(&self) -> &Calibration {
        &self.nominal
    }

    /// The clock phase in use, s.
    pub fn phase_s(&self) -> f64 {
        self.phase_s
    }

    /// The configuration.
    pub fn config(&self) -> &FtSensorConfig {
        &self.config
    }

    /// Analog noise std of each gauge, counts (derived from the configured wrench noise).
    pub fn gauge_noise_counts(&self) -> [f64; 8] {
        self.noise.gauge_std
    }

    /// Number of the latest clock instant at or before `time_s`.
    fn instant_at_or_before(&self, time_s: f64) -> Option<u64> {
        let periods = (time_s - self.phase_s) / self.period_s + CLOCK_EPS;
        (periods >= 0.0).then(|| periods.floor() as u64)
    }

    /// Gauges from the last true wrench: G·w + noise + bias, rounded and clipped.
    fn latch(&mut self, time_s: f64, index: u64) -> GaugeSample {
        let w = self.gauge_frame_english(&self.last_wrench);
        let mut over = self.over_rated(&w);
        let mut torque_noise = SVector::<f64, 6>::zeros();
        for (axis, std) in self.noise.torque_std.iter().enumerate() {
            torque_noise[3 + axis] = std * self.rng.sample::<f64, _>(StandardNormal);
        }
        let analog = self.counts_per_wrench * (w + torque_noise);
        let mut gauges = [0.0; 8];
        for (k, out) in gauges.iter_mut().enumerate() {
            let n: f64 = self.rng.sample(StandardNormal);
            let raw = (analog[k] + self.config.gauge_bias[k] + self.noise.gauge_std[k] * n).round();
            let clipped = raw.clamp(-self.adc_max, self.adc_max - 1.0);
            over |= clipped != raw;
            *out = clipped;
        }
        GaugeSample {
            time_s,
            gauges,
            saturated: over,
            index,
        }
    }

    /// The plant-frame SI wrench in the gauge frame, English units.
    fn gauge_frame_english(&self, w: &Wrench) -> SVector<f64, 6> {
        let inv = self.config.mounting.inverse();
        let f = inv * w.force_n;
        let t = inv * w.torque_nm;
        let si = SVector::<f64, 6>::from_column_slice(&[f.x, f.y, f.z, t.x, t.y, t.z]);
        si.component_div(&english_to_si())
    }

    /// Whether an English gauge-frame wrench exceeds the rated range on any axis.
    fn over_rated(&self, w: &SVector<f64, 6>) -> bool {
        let si = w.component_mul(&english_to_si());
        let rated = self
            .config
            .rated_force_n
            .iter()
            .chain(&self.config.rated_torque_nm);
        si.iter().zip(rated).any(|(v, r)| v.abs() > *r)
    }
}

impl FtSensorConfig {
    /// Checks every field against its range, the only range checks of the sensor; the
    /// parameter named in an error is the scene key of `[sensors.force_torque]` where there is
    /// one. Includes the torque-noise floor that the gauge noise for `force_noise_n` gives.
    pub fn validate(&self) -> Result<(), DeviceError> {
        Bounds::POSITIVE
            .at_most(1e5)
            .check(DEVICE, "sample_rate_hz", self.sample_rate_hz)?;
        if let Some(phase_s) = self.phase_s {
            let period_s = 1.0 / self.sample_rate_hz;
            if !(phase_s.is_finite() && (0.0..period_s).contains(&phase_s)) {
                return Err(DeviceError::invalid(
                    DEVICE,
                    "phase_s",
                    phase_s,
                    format!("must be ≥ 0 and < 1/sample_rate_hz = {period_s}"),
                ));
            }
        }
        Bounds::NON_NEGATIVE
            .at_most(1e4)
            .check(DEVICE, "force_noise_n", self.force_noise_n)?;
        Bounds::NON_NEGATIVE
            .at_most(1e3)
            .check(DEVICE, "torque_noise_nm", self.torque_noise_nm)?;
        Bounds::POSITIVE.check(DEVICE, "counts_per_gauge_unit", self.counts_per_gauge_unit)?;
        Bounds::UNIT
            .at_most(0.5)
            .check(DEVICE, "calibration_error", self.calibration_error)?;
        for r in self.rated_force_n.iter().chain(&self.rated_torque_nm) {
            Bounds::POSITIVE.check(DEVICE, "rated_force_n / rated_torque_nm", *r)?;
        }
        for b in &self.gauge_bias {
            Bounds::ANY.check(DEVICE, "gauge_bias", *b)?;
        }
        Bounds::integers(4, 24).check(DEVICE, "adc_bits", f64::from(self.adc_bits))?;
        noise_model(&calibration_matrix(&gauge_matrix())?, self).map(drop)
    }
}

/// Solves for the gauge noise that gives `force_noise_n` on every force axis and
/// `torque_noise_nm` on every torque axis after conversion with the true C.
///
/// Gauges 2k (axial) share one total variance v_a and gauges 2k+1 (tangential) another v_t
/// (counts², rounding included); var(Fᵢ) = Σₖ Mᵢₖ²·vₖ with M = C/counts_per_gauge_unit. The mean
/// of the F_x, F_y equations and the F_z equation fix v_a and v_t; the rounding variance 1/12 is
/// then taken off. The torque noise the gauges give is a floor: the rest is added along G's
/// torque columns, which C maps to torque only.
fn noise_model(c: &SMatrix<f64, 6, 8>, cfg: &FtSensorConfig) -> Result<NoiseModel, DeviceError> {
    let m = c / cfg.counts_per_gauge_unit;
    let family = |row: usize, parity: usize| -> f64 {
        (parity..8).step_by(2).map(|k| m[(row, k)].powi(2)).sum()
    };
    let target = (cfg.force_noise_n / N_PER_LBF).powi(2);
    let a = SMatrix::<f64, 2, 2>::new(
        (family(0, 0) + family(1, 0)) / 2.0,
        (family(0, 1) + family(1, 1)) / 2.0,
        family(2, 0),
        family(2, 1),
    );
    let v = a.try_inverse().ok_or(DeviceError::Singular {
        what: "gauge noise system",
    })? * SVector::<f64, 2>::new(target, target);
    let mut gauge_std = [0.0; 8];
    for (k, s) in gauge_std.iter_mut().enumerate() {
        *s = (v[k % 2] - QUANT_VAR).max(0.0).sqrt();
    }
    let mut torque_std = [0.0; 3];
    let tau_target = (cfg.torque_noise_nm / NM_PER_LBF_IN).powi(2);
    for (axis, s) in torque_std.iter_mut().enumerate() {
        let row = 3 + axis;
        let analog: f64 = (0..8)
            .map(|k| m[(row, k)].powi(2) * gauge_std[k].powi(2))
            .sum();
        let rounding: f64 = (0..8).map(|k| m[(row, k)].powi(2) * QUANT_VAR).sum();
        if tau_target < analog * (1.0 - 1e-9) {
            return Err(DeviceError::invalid(
                DEVICE,
                "torque_noise_nm",
                cfg.torque_noise_nm,
                "must be at least the torque-noise floor that the gauge noise for force_noise_n gives",
            ));
        }
        *s = (tau_target - analog - rounding).max(0.0).sqrt();
    }
    Ok(NoiseModel {
        gauge_std,
        torque_std,
    })
}

/// The nominal calibration: every entry of `c` times (1 + e·n), n standard normal.
fn perturb(c: &SMatrix<f64, 6, 8>, e: f64, rng: &mut ChaCha8Rng) -> SMatrix<f64, 6, 8> {
    if e == 0.0 {
        return *c;
    }
    c.map(|x| x * (1.0 + e * rng.sample::<f64, _>(StandardNormal)))
}
