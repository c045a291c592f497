//! Joint actuators: the command path from a controller's torque to the torque the plant
//! applies. Coulomb and viscous friction stay in the plant's joints, which integrate them
//! implicitly.

use crate::error::{non_negative, DeviceError};

const DEVICE: &str = "torque_actuator";

/// An actuator turns a command into the effort the plant applies.
pub trait Actuator {
    /// The effort applied over the next step of `dt_s` for `command` at joint state (q, q̇).
    fn apply(&mut self, command: f64, q: f64, qd: f64, dt_s: f64) -> f64;
    /// Whether the last command was clipped at the limit.
    fn saturated(&self) -> bool;
    /// Clears the internal state (lag) and the saturation flag.
    fn reset(&mut self);
}

/// Settings of a torque-mode amplifier and motor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueActuatorConfig {
    /// Command limit, N·m (the `to320s()` check of Fig. 3).
    pub effort_limit: f64,
    /// First-order amplifier lag time constant, s; 0 = none.
    pub lag_time_constant_s: f64,
    /// Relative torque ripple amplitude a in τ·(1 + a·sin(p·q)).
    pub ripple_fraction: f64,
    /// Ripple cycles per revolution p.
    pub ripple_cycles_per_rev: f64,
}

/// Saturation → first-order lag (exact discretisation) → position-dependent ripple.
#[derive(Debug, Clone, PartialEq)]
pub struct TorqueActuator {
    config: TorqueActuatorConfig,
    state: f64,
    saturated: bool,
}

impl TorqueActuator {
    /// Validates the configuration.
    pub fn new(config: TorqueActuatorConfig) -> Result<Self, DeviceError> {
        // +∞ is a valid limit: a URDF joint without an effort attribute is unlimited.
        if config.effort_limit.is_nan() || config.effort_limit <= 0.0 {
            return Err(DeviceError::invalid(
                DEVICE,
                "effort_limit",
                config.effort_limit,
                "must be > 0 (or +inf for no limit)",
            ));
        }
        non_negative(DEVICE, "lag_time_constant_s", config.lag_time_constant_s)?;
        non_negative(DEVICE, "ripple_fraction", config.ripple_fraction)?;
        non_negative(
            DEVICE,
            "ripple_cycles_per_rev",
            config.ripple_cycles_per_rev,
        )?;
        Ok(Self {
            config,
            state: 0.0,
            saturated: false,
        })
    }
}

impl Actuator for TorqueActuator {
    /// y ← u + (y − u)·exp(−dt/τ) after clipping u at ±limit; returns y·(1 + a·sin(p·q)).
    fn apply(&mut self, command: f64, q: f64, _qd: f64, dt_s: f64) -> f64 {
        let limit = self.config.effort_limit;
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

#[cfg(test)]
mod tests {
    use super::*;

    fn actuator(limit: f64, tau: f64, ripple: f64) -> TorqueActuator {
        TorqueActuator::new(TorqueActuatorConfig {
            effort_limit: limit,
            lag_time_constant_s: tau,
            ripple_fraction: ripple,
            ripple_cycles_per_rev: 8.0,
        })
        .expect("valid")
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
}
