//! From commands to joint efforts: compute latency (a queue of commands), then per joint the
//! actuator model at every physics step. With torque commands that is the amplifier
//! (saturation at the URDF effort — the `to320s` check — first-order lag and torque ripple);
//! with `controller.command = "rate"` it is the `[actuators.rate_servo]` rate servo (PID on
//! the rate error at its own clock, current limit, K_t·N·η), which replaces the amplifier.

use crate::error::RunError;
use forcelab_devices::actuator::{
    Actuator, RateServo, RateServoConfig, TorqueActuator, TorqueActuatorConfig,
};
use forcelab_devices::latency::{CommandDelay, LatencySpec as DeviceLatency};
use forcelab_model::RobotModel;
use forcelab_plant::Plant;
use forcelab_scene::{CommandKind, LatencySpec, Scene};

/// One joint's actuator: a torque amplifier or a rate servo.
#[derive(Debug, Clone, PartialEq)]
pub enum JointActuator {
    /// Torque commands (`controller.command = "torque"`).
    Torque(TorqueActuator),
    /// Rate commands (`controller.command = "rate"`).
    Rate(RateServo),
}

impl Actuator for JointActuator {
    fn apply(&mut self, command: f64, q: f64, qd: f64, dt_s: f64) -> f64 {
        match self {
            Self::Torque(a) => a.apply(command, q, qd, dt_s),
            Self::Rate(a) => a.apply(command, q, qd, dt_s),
        }
    }

    fn saturated(&self) -> bool {
        match self {
            Self::Torque(a) => a.saturated(),
            Self::Rate(a) => a.saturated(),
        }
    }

    fn reset(&mut self) {
        match self {
            Self::Torque(a) => a.reset(),
            Self::Rate(a) => a.reset(),
        }
    }
}

/// The actuation chain of a run.
pub struct Actuation {
    actuators: Vec<JointActuator>,
    limits: Vec<f64>,
    delay: CommandDelay,
    latency: LatencySpec,
    period_s: f64,
    dt_s: f64,
    applied: Vec<f64>,
    q: Vec<f64>,
    qd: Vec<f64>,
    saturations: u64,
}

impl Actuation {
    /// Builds one actuator per joint (amplifier or rate servo, after `controller.command`)
    /// and the command queue.
    pub fn new(scene: &Scene, model: &RobotModel) -> Result<Self, RunError> {
        let spec = &scene.actuators;
        let err = |e| RunError::Device {
            file: scene.path.clone(),
            source: e,
        };
        let rate = scene.controller.command == CommandKind::JointRate;
        let servo = spec.rate_servo.unwrap_or_default();
        let servo_config = RateServoConfig {
            kp_a_s_rad: servo.kp_a_s_rad,
            ki_a_rad: servo.ki_a_rad,
            kd_a_s2_rad: servo.kd_a_s2_rad,
            servo_rate_hz: servo.servo_rate_hz,
            current_limit_a: servo.current_limit_a,
            torque_constant_nm_a: servo.torque_constant_nm_a,
            gear_ratio: servo.gear_ratio,
            efficiency: servo.efficiency,
            max_rate_rad_s: servo.max_rate_rad_s,
        };
        let actuators = model
            .moving_joints()
            .map(|j| {
                if rate {
                    RateServo::new(servo_config).map(JointActuator::Rate)
                } else {
                    TorqueActuator::new(TorqueActuatorConfig {
                        effort_limit: j.effort_limit,
                        lag_time_constant_s: spec.lag_time_constant_s,
                        ripple_fraction: spec.ripple_fraction,
                        ripple_cycles_per_rev: spec.ripple_cycles_per_rev,
                    })
                    .map(JointActuator::Torque)
                }
            })
            .collect::<Result<Vec<_>, _>>()
            .map_err(err)?;
        // The limit a command is counted as saturating against: the joint's effort, or the
        // servo's speed-command limit for rate commands.
        let limits = model
            .moving_joints()
            .map(|j| {
                if rate {
                    servo.max_rate_rad_s
                } else {
                    j.effort_limit
                }
            })
            .collect();
        let (dt_s, period_s) = (scene.timing.physics_dt_s, scene.timing.control_period_s);
        let max_steps = match scene.timing.latency {
            LatencySpec::None => 0,
            // A measured latency is capped at one period.
            LatencySpec::MeasuredWallTime { .. } => scene.timing.steps_per_tick as usize,
            fixed => device_latency(fixed)
                .map_or(Ok(0), |l| l.steps(dt_s, period_s, 0.0))
                .map_err(err)?,
        };
        let n = model.dof;
        Ok(Self {
            limits,
            actuators,
            delay: CommandDelay::new(n, max_steps),
            latency: scene.timing.latency,
            period_s,
            dt_s,
            applied: vec![0.0; n],
            q: vec![0.0; n],
            qd: vec![0.0; n],
            saturations: 0,
        })
    }

    /// Queues the commands of the tick that starts at physics step `step`; `wall_s` is the
    /// plugin's measured step time (used only by a wall-time latency).
    pub fn command(&mut self, step: u64, commands: &[f64], wall_s: f64) -> Result<(), RunError> {
        for (c, limit) in commands.iter().zip(&self.limits) {
            if c.abs() > *limit {
                self.saturations += 1;
            }
        }
        let latency = match self.latency {
            LatencySpec::None => 0,
            spec => device_latency(spec)
                .map_or(Ok(0), |l| l.steps(self.dt_s, self.period_s, wall_s))
                .unwrap_or(0),
        };
        self.delay
            .push_delayed(step, latency as u64, commands)
            .map_err(|e| RunError::Unsupported(format!("command queue: {e}")))
    }

    /// Sets the plant's joint efforts for physics step `step`.
    pub fn before_step(&mut self, step: u64, plant: &mut Plant) {
        plant.joint_positions(&mut self.q);
        plant.joint_velocities(&mut self.qd);
        let commands = self.delay.current(step);
        for (i, a) in self.actuators.iter_mut().enumerate() {
            self.applied[i] = a.apply(commands[i], self.q[i], self.qd[i], self.dt_s);
        }
        plant.set_joint_efforts(&self.applied);
    }

    /// The efforts applied at the last step.
    pub fn applied(&self) -> &[f64] {
        &self.applied
    }

    /// Joint-ticks at which a command exceeded its joint's effort limit (the speed-command
    /// limit for rate commands).
    pub fn saturations(&self) -> u64 {
        self.saturations
    }
}

fn device_latency(spec: LatencySpec) -> Option<DeviceLatency> {
    match spec {
        LatencySpec::None => None,
        LatencySpec::Fixed { seconds } => Some(DeviceLatency::Fixed { seconds }),
        LatencySpec::FractionOfPeriod { fraction } => {
            Some(DeviceLatency::FractionOfPeriod { fraction })
        }
        LatencySpec::MeasuredWallTime { scale } => Some(DeviceLatency::MeasuredWallTime { scale }),
    }
}
