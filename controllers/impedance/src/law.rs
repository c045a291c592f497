//! One tick of second-order impedance control, on any [`Services`].
//!
//! Both modes share the impedance relation (eq. 10) solved for the Cartesian acceleration,
//! eq. 16: `ẍ_u = M⁻¹[(C Δẋ + K Δx) − f_m]`, with `Δx = x_c − x_m` (eq. 11) and
//! `Δẋ = ẋ_c − J θ̇_m` (eq. 12). Only the resolution into torques differs
//! ([`Resolution`](crate::cartesian::Resolution)): computed torque,
//! `τ = D J⁻¹(ẍ_u − J̇θ̇) + h + g + Jᵀ f_m` (eq. 20), or the steady-state approximation,
//! `τ = Jᵀ(Λ ẍ_u + f_m) + g` (eq. 22, `Λ M⁻¹` diagonal).

use forcelab_sdk::{ControllerError, StepInput, StepOutput, StepStatus};
use nalgebra::Vector6;

use crate::cartesian::{Services, State, Tool};
use crate::config::Config;
use crate::signals::{tool_channels, CartesianSetpoint, JointVelocity, WorldWrench, TOOL_CHANNELS};

/// Names and units of the log channels, in output order: [`TOOL_CHANNELS`], then `MezForc`.
pub fn channels() -> Vec<(&'static str, &'static str)> {
    TOOL_CHANNELS
        .iter()
        .copied()
        .chain(std::iter::once(("MezForc", "N")))
        .collect()
}

/// Eq. 16: `ẍ_u = M⁻¹[(C Δẋ + K Δx) − f_m]`, per axis (diagonal M, C, K).
pub fn impedance_acceleration(
    cfg: &Config,
    dx: &Vector6<f64>,
    dxd: &Vector6<f64>,
    f_m: &Vector6<f64>,
) -> Vector6<f64> {
    (cfg.c.component_mul(dxd) + cfg.k.component_mul(dx) - f_m).component_div(&cfg.m)
}

/// Link indices of the model services.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Links {
    /// `robot.tool_link`: the frame of `x`, `J` and the impedance.
    pub tool: usize,
    /// `robot.sensor_link`, when `use_force` needs it.
    pub sensor: Option<usize>,
}

/// The controller's state and buffers.
#[derive(Debug, Clone)]
pub struct Core {
    cfg: Config,
    links: Links,
    velocity: JointVelocity,
    setpoint: CartesianSetpoint,
    wrench: WorldWrench,
    jacobian: Vec<f64>,
}

impl Core {
    /// A controller for `n` joints at `period_s` over the scene's reference channels.
    pub fn new(cfg: Config, n: usize, period_s: f64, links: Links, references: &[String]) -> Self {
        Self {
            velocity: JointVelocity::new(&cfg.velocity_window, period_s),
            setpoint: CartesianSetpoint::new(references, period_s),
            wrench: WorldWrench::default(),
            jacobian: vec![0.0; 6 * n],
            cfg,
            links,
        }
    }

    /// One control tick: torques into `output.commands()`, channels into `output.channels()`.
    pub fn step(
        &mut self,
        s: &impl Services,
        input: &StepInput<'_>,
        output: &mut StepOutput<'_>,
    ) -> Result<StepStatus, ControllerError> {
        let q = input.q();
        let qd = self.velocity.update(input);
        let tool = Tool::measure(s, self.links.tool, q, qd, &mut self.jacobian)?;
        let target = self.setpoint.update(&tool.pose, input.references());
        // f_m in the world frame at the tool, or zero without `use_force`.
        let f_m = match (self.cfg.use_force, self.links.sensor) {
            (true, Some(sensor)) => self.wrench.update(s, sensor, &tool, input)?,
            _ => Vector6::zeros(),
        };
        let dx = tool.pose.error_to(&target.pose);
        let dxd = target.velocity - tool.twist;
        let a = impedance_acceleration(&self.cfg, &dx, &dxd, &f_m);
        let state = State {
            link: self.links.tool,
            q,
            qd,
            tool: &tool,
        };
        self.cfg
            .resolution()
            .torques(s, &state, &a, &f_m, output.commands())?;
        let values = tool_channels(&tool, &target.pose.position);
        let out = output.channels();
        for (o, v) in out.iter_mut().zip(values.iter().chain([-f_m.z].iter())) {
            *o = *v;
        }
        Ok(StepStatus::Ok)
    }

    /// Back to the just-created state.
    pub fn reset(&mut self) {
        self.velocity.reset();
        self.setpoint.reset();
        self.wrench.reset();
    }
}
