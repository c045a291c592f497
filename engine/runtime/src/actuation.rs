//! From commands to joint efforts: compute latency (a queue of commands), then per joint the
//! actuator model at every physics step. With torque commands that is the amplifier
//! (saturation at the URDF effort — the `to320s` check — first-order lag and torque ripple);
//! with `controller.command = "rate"` it is the `[actuators.rate_servo]` rate servo (PID on
//! the rate error at its own clock, current limit, K_t·N·η), which replaces the amplifier.

use crate::error::RunError;
use forcelab_devices::actuator::{Actuator, RateServo, TorqueActuator};
use forcelab_devices::latency::{CommandDelay, LatencySpec};
use forcelab_model::RobotModel;
use forcelab_plant::Plant;
use forcelab_scene::{CommandKind, Scene};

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
        let rate = scene.controller.command == CommandKind::JointRate;
        let servo = scene.actuators.rate_servo.unwrap_or_default();
        let amplifier = scene.actuators.amplifier;
        let actuators = model
            .moving_joints()
            .map(|j| match rate {
                true => RateServo::new(servo).map(JointActuator::Rate),
                false => TorqueActuator::new(amplifier, j.effort_limit).map(JointActuator::Torque),
            })
            .collect::<Result<Vec<_>, _>>()?;
        // The limit a command is counted as saturating against: the joint's effort, or the
        // servo's speed-command limit for rate commands.
        let limits = model
            .moving_joints()
            .map(|j| match rate {
                true => servo.max_rate_rad_s,
                false => j.effort_limit,
            })
            .collect();
        let timing = &scene.timing;
        let (dt_s, period_s) = (timing.physics_dt_s, timing.control_period_s);
        let max_steps = timing
            .latency
            .max_steps(dt_s, period_s, timing.steps_per_tick)?;
        let n = model.dof;
        Ok(Self {
            limits,
            actuators,
            delay: CommandDelay::new(n, max_steps),
            latency: timing.latency,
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
        // The queue caps a wall-time latency at its length (one period).
        let latency = self.latency.steps(self.dt_s, self.period_s, wall_s)?;
        self.delay.push_delayed(step, latency as u64, commands)?;
        Ok(())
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
