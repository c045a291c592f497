//! From commands to joint efforts: compute latency (a queue of commands), then per joint the
//! amplifier model (saturation at the URDF effort — the `to320s` check — first-order lag and
//! torque ripple), at every physics step.

use crate::error::RunError;
use forcelab_devices::actuator::{Actuator, TorqueActuator, TorqueActuatorConfig};
use forcelab_devices::latency::{CommandDelay, LatencySpec as DeviceLatency};
use forcelab_model::RobotModel;
use forcelab_plant::Plant;
use forcelab_scene::{LatencySpec, Scene};

/// The actuation chain of a run.
pub struct Actuation {
    actuators: Vec<TorqueActuator>,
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
    /// Builds one amplifier per joint and the command queue.
    pub fn new(scene: &Scene, model: &RobotModel) -> Result<Self, RunError> {
        let spec = &scene.actuators;
        let err = |e| RunError::Device {
            file: scene.path.clone(),
            source: e,
        };
        let actuators = model
            .moving_joints()
            .map(|j| {
                TorqueActuator::new(TorqueActuatorConfig {
                    effort_limit: j.effort_limit,
                    lag_time_constant_s: spec.lag_time_constant_s,
                    ripple_fraction: spec.ripple_fraction,
                    ripple_cycles_per_rev: spec.ripple_cycles_per_rev,
                })
            })
            .collect::<Result<Vec<_>, _>>()
            .map_err(err)?;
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
            limits: model.moving_joints().map(|j| j.effort_limit).collect(),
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

    /// Joint-ticks at which a command exceeded its joint's effort limit.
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
