//! Joint actuators: the command path from a controller's command to the torque the plant
//! applies. [`TorqueActuator`] takes a torque; [`RateServo`] takes a joint rate (the Galil
//! DMC1000 rate servo of Chiu & Lee). Coulomb and viscous friction stay in the plant's joints,
//! which integrate them implicitly.

use crate::bounds::Bounds;
use crate::error::DeviceError;

const DEVICE: &str = "torque_actuator";
const SERVO: &str = "rate_servo";
/// Tolerance on clock instants, in periods (as the F/T sensor's clock).
const CLOCK_EPS: f64 = 1e-9;

/// An actuator turns a command into the effort the plant applies.
pub trait Actuator {
    /// The effort applied over the next step of `dt_s` for `command` at joint state (q, q̇).
    fn apply(&mut self, command: f64, q: f64, qd: f64, dt_s: f64) -> f64;
    /// Whether the last command was clipped at the limit.
    fn saturated(&self) -> bool;
    /// Clears the internal state (lag) and the saturation flag.
    fn reset(&mut self);
}

/// Settings of a torque-mode amplifier (`[actuators]` of a scene); `Default` is ideal: no lag,
/// no ripple.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AmplifierConfig {
    /// `lag_time_constant_s`: first-order amplifier lag time constant, s, 0…10 (0 = none).
    pub lag_time_constant_s: f64,
    /// `ripple_fraction`: relative torque ripple amplitude a in τ·(1 + a·sin(p·q)), 0…1 (0).
    pub ripple_fraction: f64,
    /// `ripple_cycles_per_rev`: ripple cycles per revolution p, ≥ 0 (0).
    pub ripple_cycles_per_rev: f64,
}

impl AmplifierConfig {
    /// Checks every field against its range (the only range checks of the amplifier).
    pub fn validate(&self) -> Result<(), DeviceError> {
        Bounds::NON_NEGATIVE.at_most(10.0).check(
            DEVICE,
            "lag_time_constant_s",
            self.lag_time_constant_s,
        )?;
        Bounds::UNIT.check(DEVICE, "ripple_fraction", self.ripple_fraction)?;
        Bounds::NON_NEGATIVE.at_most(1e4).check(
            DEVICE,
            "ripple_cycles_per_rev",
            self.ripple_cycles_per_rev,
        )?;
        Ok(())
    }
}

/// Saturation → first-order lag (exact discretisation) → position-dependent ripple.
#[derive(Debug, Clone, PartialEq)]
pub struct TorqueActuator {
    config: AmplifierConfig,
    effort_limit: f64,
    state: f64,
    saturated: bool,
}

impl TorqueActuator {
    /// The amplifier `config` of a joint whose command limit is `effort_limit` (N·m or N; the
    /// `to320s()` check of Fig. 3; +∞: a URDF joint without an effort attribute is unlimited).
    pub fn new(config: AmplifierConfig, effort_limit: f64) -> Result<Self, DeviceError> {
        if effort_limit.is_nan() || effort_limit <= 0.0 {
            return Err(DeviceError::invalid(
                DEVICE,
                "effort_limit",
                effort_limit,
                "must be > 0 (or +inf for no limit)",
            ));
        }
        config.validate()?;
        Ok(Self {
            config,
            effort_limit,
            state: 0.0,
            saturated: false,
        })
    }
}

impl Actuator for TorqueActuator {
    /// y ← u + (y − u)·exp(−dt/τ) after clipping u at ±limit; returns y·(1 + a·sin(p·q)).
    fn apply(&mut self, command: f64, q: f64, _qd: f64, dt_s: f64) -> f64 {
        let limit = self.effort_limit;
        let u = command.clamp(-limit, limit);
        self.saturated = command.abs() > limit;
        let tau = self.config.lag_time_constant_s;
        self.state = if tau > 0.0 {
            u + (self.state - u) * (-dt_s / tau).exp()
        } else {
            u
        };
        let c = &self.config;
        self.state * (1.0 + c.ripple_fraction * (c.ripple_cycles_per_rev * q).sin())
    }

    fn saturated(&self) -> bool {
        self.saturated
    }

    fn reset(&mut self) {
        self.state = 0.0;
        self.saturated = false;
    }
}

/// Settings of a rate servo: a digital PID on the joint-rate error that commands a motor
/// current, then a current limit, the motor's torque constant and a gearhead.
///
/// Mapping to Chiu & Lee, Fig. 4 and Fig. 8: the DMC1000 filter G(s) = K_0·s (only the rate
/// gain non-zero) acting on the position error of a rate command is, on the rate error
/// ω_c − ω, the proportional gain `kp_a_s_rad` here (the paper's K_0 times its DAC/amplifier
/// gains K_d·K_a, folded into one figure in A per rad/s). `ki_a_rad` and `kd_a_s2_rad` are the
/// other two PID terms, 0 in the paper's configuration. With G = K_t·N·η the output torque per
/// amp and J the inertia at the joint, the free beam obeys J·q̈ + G·K_p·q̇ = G·K_p·ω_c: the
/// mass–damper of eq. 16 / Fig. 8 with the rate command acting as the force. Its equivalent
/// mass and damping (per unit of force G·K_p·ω_c) are m = J / (G·K_p) and b = 1, so the
/// identified pair (m_r, b_r) = (0.0028, 0.154) fixes only their ratio, the time constant
/// m_r / b_r = 18.2 ms; matching it on the beam rig (J = 0.040 kg·m², G = 1.35 N·m/A) would
/// take K_p = J·b_r / (G·m_r) ≈ 1.63 A·s/rad. The defaults follow the parameter sheet instead
/// (§3.3: 20 Hz rate loop, K_p = J·2π·20 / G ≈ 3.72 A·s/rad).
///
/// When the joint stands still (the beam pressed on the block), the servo outputs the constant
/// torque G·K_p·ω_c whatever the environment: the paper's open-loop force command. See
/// [`RateServo::rate_for_force`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RateServoConfig {
    /// Proportional (rate) gain K_p, A per rad/s of rate error.
    pub kp_a_s_rad: f64,
    /// Integral gain K_i, A per rad of integrated rate error (0 in the paper).
    pub ki_a_rad: f64,
    /// Derivative gain K_d, A per rad/s² of rate-error derivative (0 in the paper).
    pub kd_a_s2_rad: f64,
    /// Servo sample rate, Hz (1000: T_s = 1 ms); the output is held between samples.
    pub servo_rate_hz: f64,
    /// Amplifier current limit, A (3 A peak).
    pub current_limit_a: f64,
    /// Motor torque constant K_t, N·m/A (0.06).
    pub torque_constant_nm_a: f64,
    /// Gear ratio N (30).
    pub gear_ratio: f64,
    /// Gearhead efficiency η, 0…1 (0.75); applied in both directions.
    pub efficiency: f64,
    /// Speed-command limit, rad/s (3): commands beyond it are clipped.
    pub max_rate_rad_s: f64,
}

impl RateServoConfig {
    /// Checks every field against its range, the only range checks of the servo: every gain
    /// and limit finite, K_p > 0 (the standstill torque is K_p's), K_i, K_d ≥ 0, 0 < η ≤ 1.
    pub fn validate(&self) -> Result<(), DeviceError> {
        let positive = |max: f64| Bounds::POSITIVE.at_most(max);
        positive(1e6).check(SERVO, "kp_a_s_rad", self.kp_a_s_rad)?;
        Bounds::NON_NEGATIVE
            .at_most(1e9)
            .check(SERVO, "ki_a_rad", self.ki_a_rad)?;
        Bounds::NON_NEGATIVE
            .at_most(1e3)
            .check(SERVO, "kd_a_s2_rad", self.kd_a_s2_rad)?;
        positive(1e6).check(SERVO, "servo_rate_hz", self.servo_rate_hz)?;
        positive(1e4).check(SERVO, "current_limit_a", self.current_limit_a)?;
        positive(1e3).check(SERVO, "torque_constant_nm_a", self.torque_constant_nm_a)?;
        positive(1e5).check(SERVO, "gear_ratio", self.gear_ratio)?;
        positive(1.0).check(SERVO, "efficiency", self.efficiency)?;
        positive(1e4).check(SERVO, "max_rate_rad_s", self.max_rate_rad_s)?;
        Ok(())
    }

    /// Inertia about the beam rig's pivot, kg·m² (sheet §3.3, the reflected rotor included).
    pub const BEAM_RIG_INERTIA_KG_M2: f64 = 0.040;
    /// Rate-loop bandwidth of the sheet (§3.3), Hz.
    pub const BEAM_RIG_BANDWIDTH_HZ: f64 = 20.0;

    /// Output torque per amp at the joint, G = K_t·N·η, N·m/A.
    pub fn torque_per_amp(&self) -> f64 {
        self.torque_constant_nm_a * self.gear_ratio * self.efficiency
    }

    /// The proportional gain that gives a first-order rate loop of `bandwidth_hz` on a joint
    /// of inertia `inertia_kg_m2`: K_p = J·2π·f / G, A·s/rad.
    pub fn kp_for_bandwidth(&self, inertia_kg_m2: f64, bandwidth_hz: f64) -> f64 {
        inertia_kg_m2 * std::f64::consts::TAU * bandwidth_hz / self.torque_per_amp()
    }

    /// Closed-loop time constant J / (G·K_p) of the proportional rate loop on inertia J, s
    /// (continuous time; the 1 ms hold shortens it slightly, see the tests).
    pub fn time_constant_s(&self, inertia_kg_m2: f64) -> f64 {
        inertia_kg_m2 / (self.torque_per_amp() * self.kp_a_s_rad)
    }
}

impl Default for RateServoConfig {
    /// The sheet's motor (§3.3) with K_p for 20 Hz on the 0.040 kg·m² beam (≈ 3.72 A·s/rad).
    fn default() -> Self {
        let mut c = Self {
            kp_a_s_rad: 1.0,
            ki_a_rad: 0.0,
            kd_a_s2_rad: 0.0,
            servo_rate_hz: 1000.0,
            current_limit_a: 3.0,
            torque_constant_nm_a: 0.06,
            gear_ratio: 30.0,
            efficiency: 0.75,
            max_rate_rad_s: 3.0,
        };
        c.kp_a_s_rad =
            c.kp_for_bandwidth(Self::BEAM_RIG_INERTIA_KG_M2, Self::BEAM_RIG_BANDWIDTH_HZ);
        c
    }
}

/// The rate servo: on its own clock (instants n·T_s from t = 0, counted in whole physics steps
/// so the phase stays exact) it samples the joint rate, computes
/// i = K_p·e + K_i·∫e + K_d·ė with e = ω_c − ω (ω_c clipped at the speed-command limit), clips
/// i at the current limit (the integral stops growing while clipped) and holds τ = G·i until
/// the next instant.
#[derive(Debug, Clone, PartialEq)]
pub struct RateServo {
    config: RateServoConfig,
    period_s: f64,
    torque_per_amp: f64,
    /// Physics steps taken at `dt_s`, and the time before them.
    steps: u64,
    dt_s: f64,
    base_s: f64,
    next_index: u64,
    integral: f64,
    last_error: Option<f64>,
    current_a: f64,
    output_nm: f64,
    saturated: bool,
}

impl RateServo {
    /// Validates the configuration (see [`RateServoConfig::validate`]).
    pub fn new(config: RateServoConfig) -> Result<Self, DeviceError> {
        config.validate()?;
        Ok(Self::at_rest(config))
    }

    /// The servo of a checked `config`, before its first sample.
    fn at_rest(config: RateServoConfig) -> Self {
        Self {
            period_s: 1.0 / config.servo_rate_hz,
            torque_per_amp: config.torque_per_amp(),
            config,
            steps: 0,
            dt_s: 0.0,
            base_s: 0.0,
            next_index: 0,
            integral: 0.0,
            last_error: None,
            current_a: 0.0,
            output_nm: 0.0,
            saturated: false,
        }
    }

    /// The configuration.
    pub fn config(&self) -> &RateServoConfig {
        &self.config
    }

    /// The motor current held since the last servo instant, A.
    pub fn current_a(&self) -> f64 {
        self.current_a
    }

    /// The joint torque at standstill for rate command `rate_rad_s`: G·K_p·ω_c, N·m (before the
    /// current limit).
    pub fn stall_torque(&self, rate_rad_s: f64) -> f64 {
        self.torque_per_amp * self.config.kp_a_s_rad * rate_rad_s
    }

    /// The calibration "f_d in newtons": the rate command that, at standstill against a
    /// surface `lever_m` from the joint axis (L = 0.40 m on the beam rig), presses with
    /// `force_n`: ω_c = F·L / (K_t·N·η·K_p), rad/s. Valid while ω_c stays within the speed
    /// limit and K_p·ω_c within the current limit (F ≤ 10.1 N at 0.40 m with the defaults).
    pub fn rate_for_force(&self, force_n: f64, lever_m: f64) -> f64 {
        force_n * lever_m / (self.torque_per_amp * self.config.kp_a_s_rad)
    }

    /// The inverse of [`RateServo::rate_for_force`]: F = G·K_p·ω_c / L, N.
    pub fn force_for_rate(&self, rate_rad_s: f64, lever_m: f64) -> f64 {
        self.stall_torque(rate_rad_s) / lever_m
    }

    /// One servo sample: PID on the rate error, current limit, torque.
    fn sample(&mut self, command: f64, qd: f64) {
        let max_rate = self.config.max_rate_rad_s;
        let rate = command.clamp(-max_rate, max_rate);
        let clipped_rate = command.abs() > max_rate;
        let c = &self.config;
        let error = rate - qd;
        let derivative = self
            .last_error
            .map_or(0.0, |last| (error - last) / self.period_s);
        self.last_error = Some(error);
        let integral = self.integral + error * self.period_s;
        let raw = c.kp_a_s_rad * error + c.ki_a_rad * integral + c.kd_a_s2_rad * derivative;
        let limit = c.current_limit_a;
        let current = raw.clamp(-limit, limit);
        let clipped_current = raw.abs() > limit;
        // Conditional integration: no wind-up while the current is clipped.
        if !clipped_current {
            self.integral = integral;
        }
        self.current_a = current;
        self.output_nm = self.torque_per_amp * current;
        self.saturated = clipped_rate || clipped_current;
    }
}

impl Actuator for RateServo {
    /// `command` is the joint rate, rad/s. Samples at the first physics step that starts at or
    /// after each servo instant, then holds the torque.
    fn apply(&mut self, command: f64, _q: f64, qd: f64, dt_s: f64) -> f64 {
        if dt_s != self.dt_s {
            self.base_s += self.steps as f64 * self.dt_s;
            self.steps = 0;
            self.dt_s = dt_s;
        }
        let time_s = self.base_s + self.steps as f64 * self.dt_s;
        let periods = time_s / self.period_s + CLOCK_EPS;
        if periods >= self.next_index as f64 {
            self.sample(command, qd);
            self.next_index = periods.floor() as u64 + 1;
        }
        self.steps += 1;
        self.output_nm
    }

    fn saturated(&self) -> bool {
        self.saturated
    }

    fn reset(&mut self) {
        *self = Self::at_rest(self.config);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn actuator(limit: f64, tau: f64, ripple: f64) -> TorqueActuator {
        let config = AmplifierConfig {
            lag_time_constant_s: tau,
            ripple_fraction: ripple,
            ripple_cycles_per_rev: 8.0,
        };
        TorqueActuator::new(config, limit).expect("valid")
    }

    #[test]
    fn saturates_at_the_limit() {
        let mut a = actuator(15.0, 0.0, 0.0);
        assert_eq!(a.apply(40.0, 0.0, 0.0, 1e-3), 15.0);
        assert!(a.saturated());
        assert_eq!(a.apply(-40.0, 0.0, 0.0, 1e-3), -15.0);
        assert_eq!(a.apply(10.0, 0.0, 0.0, 1e-3), 10.0);
        assert!(!a.saturated());
    }

    #[test]
    fn lag_reaches_63_percent_at_tau() {
        // τ = 5 ms; 1 − e⁻¹ at t = τ to 1e-12, for a fine and a coarse step alike (exact).
        for steps in [5, 50, 500] {
            let mut a = actuator(100.0, 5e-3, 0.0);
            let dt = 5e-3 / f64::from(steps);
            let y = (0..steps).fold(0.0, |_, _| a.apply(1.0, 0.0, 0.0, dt));
            assert!(
                (y - (1.0 - (-1.0f64).exp())).abs() < 1e-12,
                "{steps} steps: {y}"
            );
        }
        let mut a = actuator(100.0, 5e-3, 0.0);
        a.apply(1.0, 0.0, 0.0, 1e-3);
        a.reset();
        assert_eq!(a.apply(0.0, 0.0, 0.0, 1e-3), 0.0);
    }

    #[test]
    fn ripple_amplitude() {
        // a = 0.05, p = 8: max over a turn is 1.05·u and min 0.95·u within 1e-5 (sampling).
        let mut a = actuator(100.0, 0.0, 0.05);
        let ys: Vec<f64> = (0..10_000)
            .map(|i| {
                a.apply(
                    10.0,
                    std::f64::consts::TAU * f64::from(i) / 10_000.0,
                    0.0,
                    1e-3,
                )
            })
            .collect();
        let max = ys.iter().copied().fold(f64::MIN, f64::max);
        let min = ys.iter().copied().fold(f64::MAX, f64::min);
        assert!(
            (max - 10.5).abs() < 1e-5 && (min - 9.5).abs() < 1e-5,
            "{min}..{max}"
        );
    }

    fn servo() -> RateServo {
        RateServo::new(RateServoConfig::default()).expect("valid")
    }

    #[test]
    fn default_gain_gives_the_sheet_bandwidth() {
        let c = RateServoConfig::default();
        assert!((c.torque_per_amp() - 1.35).abs() < 1e-12);
        // K_p = 0.040·2π·20 / 1.35 = 3.7234 A·s/rad; τ = 1/(2π·20) = 7.96 ms.
        assert!((c.kp_a_s_rad - 3.7234).abs() < 1e-4, "{}", c.kp_a_s_rad);
        let tau = c.time_constant_s(RateServoConfig::BEAM_RIG_INERTIA_KG_M2);
        assert!((tau - 1.0 / (std::f64::consts::TAU * 20.0)).abs() < 1e-12);
    }

    #[test]
    fn standstill_gives_a_constant_torque_proportional_to_the_rate_command() {
        for rate in [0.1, 0.25, 0.5] {
            let mut s = servo();
            let expected = 1.35 * s.config().kp_a_s_rad * rate;
            for _ in 0..2000 {
                let tau = s.apply(rate, 0.0, 0.0, 1e-4);
                assert!((tau - expected).abs() < 1e-12, "{rate}: {tau}");
            }
            assert!((s.stall_torque(rate) - expected).abs() < 1e-12);
            assert!(!s.saturated());
        }
    }

    #[test]
    fn rate_for_force_inverts_the_standstill_calibration() {
        // F = K_t·N·η·K_p·ω_c / L at L = 0.40 m: 4 N needs ω_c = 4·0.4/(1.35·3.7234) = 0.3183.
        let mut s = servo();
        for force in [0.5, 4.0, 9.0] {
            let rate = s.rate_for_force(force, 0.40);
            assert!((s.force_for_rate(rate, 0.40) - force).abs() < 1e-12);
            s.reset();
            let tau = s.apply(rate, 0.0, 0.0, 1e-4);
            assert!(
                (tau / 0.40 - force).abs() < 1e-12,
                "{force}: {}",
                tau / 0.40
            );
        }
        // With the default K_p = 0.040·2π·20/1.35 this is 1.6/(0.04·2π·20) = 1/π exactly.
        let rate = s.rate_for_force(4.0, 0.40);
        assert!((rate - std::f64::consts::FRAC_1_PI).abs() < 1e-12, "{rate}");
    }

    /// Free inertia J under the servo, explicit physics steps of `dt`: the rate after each step.
    fn free_response(j: f64, command: f64, dt: f64, steps: usize) -> Vec<f64> {
        let mut s = servo();
        let mut w = 0.0;
        (0..steps)
            .map(|_| {
                let tau = s.apply(command, 0.0, w, dt);
                w += tau / j * dt;
                w
            })
            .collect()
    }

    #[test]
    fn free_motion_is_a_first_order_rate_response_at_the_implied_bandwidth() {
        // J = 0.040 kg·m², ω_c = 0.5 rad/s (no current clipping: K_p·0.5 = 1.86 A).
        // Continuous τ = J/(G·K_p) = 7.96 ms; with the 1 ms hold the discrete pole is
        // 1 − T_s/τ, i.e. an equivalent τ_d = −T_s / ln(1 − T_s/τ) = 7.46 ms. Measured: the
        // time to 63.2 % within 0.2 ms of τ_d, and within 10 % of the continuous τ.
        let (j, dt) = (RateServoConfig::BEAM_RIG_INERTIA_KG_M2, 1e-5);
        let w = free_response(j, 0.5, dt, 20_000);
        let tau_c = RateServoConfig::default().time_constant_s(j);
        let tau_d = -1e-3 / (1.0 - 1e-3 / tau_c).ln();
        let k = w.iter().position(|&v| v >= 0.5 * (1.0 - (-1.0f64).exp()));
        let t63 = k.map_or(f64::INFINITY, |k| (k + 1) as f64 * dt);
        assert!((t63 - tau_d).abs() < 2e-4, "t63 {t63} vs τ_d {tau_d}");
        assert!((t63 - tau_c).abs() < 0.1 * tau_c, "t63 {t63} vs τ {tau_c}");
        // Settles on the command with no steady error (no load torque).
        let last = w.last().copied().unwrap_or(0.0);
        assert!((last - 0.5).abs() < 1e-6, "{last}");
    }

    #[test]
    fn current_and_speed_limits() {
        // 3 rad/s at standstill asks K_p·3 = 11.2 A: clipped to 3 A → 4.05 N·m.
        let mut s = servo();
        let tau = s.apply(3.0, 0.0, 0.0, 1e-3);
        assert!((tau - 4.05).abs() < 1e-12 && s.saturated(), "{tau}");
        assert_eq!(s.current_a(), 3.0);
        let tau = s.apply(-3.0, 0.0, 0.0, 1e-3);
        assert!((tau + 4.05).abs() < 1e-12, "{tau}");
        // Speed limit: 10 rad/s running at 2.9 rad/s acts as 3 rad/s (0.1·K_p, not clipped).
        let mut s = servo();
        let tau = s.apply(10.0, 0.0, 2.9, 1e-3);
        assert!((tau - 1.35 * s.config().kp_a_s_rad * 0.1).abs() < 1e-12);
        assert!(s.saturated());
        let tau = s.apply(0.5, 0.0, 0.4, 1e-3);
        assert!(!s.saturated() && tau > 0.0);
    }

    #[test]
    fn output_is_held_between_servo_instants_with_an_exact_phase() {
        // 0.1 ms physics steps: the output changes only every 10th step, whatever ω does.
        let mut s = servo();
        let mut outputs = Vec::new();
        for k in 0..100 {
            outputs.push(s.apply(0.5, 0.0, 0.001 * f64::from(k), 1e-4));
        }
        for (k, pair) in outputs.windows(2).enumerate() {
            let changed = pair[0] != pair[1];
            assert_eq!(changed, (k + 1) % 10 == 0, "step {}", k + 1);
        }
        // 0.3 ms steps (not a divisor of 1 ms): one sample per servo period over 1 s, no drift.
        let mut s = servo();
        let mut samples = 0;
        let mut last = f64::NAN;
        for k in 0..3334u32 {
            let tau = s.apply(0.5, 0.0, 1e-6 * f64::from(k), 3e-4);
            if tau != last {
                samples += 1;
                last = tau;
            }
        }
        // t = 0 … 0.9999 s: instants 0 … 999 ms, each at the first step at or after it.
        assert_eq!(samples, 1000);
    }

    #[test]
    fn integral_and_derivative_terms() {
        // K_i = 100 A/rad: at standstill the current grows by K_i·ω_c·T_s each sample.
        let mut s = RateServo::new(RateServoConfig {
            ki_a_rad: 100.0,
            ..RateServoConfig::default()
        })
        .expect("valid");
        let i0 = {
            s.apply(0.1, 0.0, 0.0, 1e-3);
            s.current_a()
        };
        s.apply(0.1, 0.0, 0.0, 1e-3);
        assert!((s.current_a() - i0 - 100.0 * 0.1 * 1e-3).abs() < 1e-12);
        // K_d: a rate-error step of 0.1 rad/s adds K_d·0.1/T_s once.
        let mut s = RateServo::new(RateServoConfig {
            kd_a_s2_rad: 1e-3,
            ..RateServoConfig::default()
        })
        .expect("valid");
        s.apply(0.0, 0.0, 0.0, 1e-3);
        s.apply(0.1, 0.0, 0.0, 1e-3);
        let kp = s.config().kp_a_s_rad;
        assert!((s.current_a() - (kp * 0.1 + 1e-3 * 0.1 / 1e-3)).abs() < 1e-12);
    }

    #[test]
    fn rejects_bad_servo_settings() {
        for bad in [
            RateServoConfig {
                kp_a_s_rad: 0.0,
                ..RateServoConfig::default()
            },
            RateServoConfig {
                efficiency: 1.5,
                ..RateServoConfig::default()
            },
            RateServoConfig {
                servo_rate_hz: f64::NAN,
                ..RateServoConfig::default()
            },
            RateServoConfig {
                ki_a_rad: -1.0,
                ..RateServoConfig::default()
            },
        ] {
            assert!(RateServo::new(bad).is_err(), "{bad:?}");
        }
    }
}
