//! position_control: the position control family of Volpe & Khosla, *Computational
//! considerations in the implementation of force control strategies*, §4 (eq. 23–26), as one
//! parametrised controller. `mode` picks the method:
//!
//! - `"joint_pid"` (eq. 23, routine `pid`, or `pd`/`pdg` without the integral):
//!   `τ = K_θ(θ_c − θ_m) + K_ω(θ̇_c − θ̇_m) + K_i ∫(θ_c − θ_m) dt (+ g)`;
//! - `"computed_torque"` (eq. 24 in eq. 13, routines `pd` + `invdynamics`):
//!   `u = θ̈_c + K_ω(θ̇_c − θ̇_m) + K_θ(θ_c − θ_m)`, `τ = D(θ) u + h + g`;
//! - `"cartesian_pd"` (eq. 25, first-order impedance, routine `xg`, or `x` without gravity):
//!   `τ = Jᵀ(K_v Δẋ + K_p Δx) + g`;
//! - `"resolved_acceleration"` (eq. 26 with eq. 15 and 13, routine `xfct`):
//!   `ẍ_u = ẍ_c + K_v Δẋ + K_p Δx`, `u = J⁻¹(ẍ_u − J̇θ̇)`, `τ = D u + h + g`; the optional
//!   artificial force `f_a` (`artificial_force_n`) adds `ẍ_c = −M_a⁻¹ f_a` (§4.3).
//!
//! Joint references are the channels `q_<joint>` (rad or m), Cartesian ones `x_m`, `y_m`,
//! `z_m` (world, m) with the orientation held at its tick-0 value; where a channel is missing
//! the position measured at tick 0 is held. The feedforward velocities and accelerations of
//! the references are backward differences of the reference channels, one and two ticks deep
//! (`xd_m_s`, `yd_m_s`, `zd_m_s` replace the Cartesian velocity difference where present).
//! J is the geometric Jacobian of `robot.tool_link`; a singular 6×6 J is an error in
//! resolved-acceleration mode. θ̇_m is the host's `qd_est` when the scene enables
//! `[sensors.velocity]`, else this plugin's eq. 27 differencing (`velocity_window`).
//!
//! The Cartesian kinematics, the torque resolutions and the signal helpers come from the
//! `task_space` crate, shared with the `impedance` plugin, so both plugins run the same
//! arithmetic (and impedance with `use_force = false` gives these torques exactly).
//!
//! Log channels: `MezP_tool_x|y|z` (m, measured tool position), `RefP_tool_x|y|z` (m,
//! commanded: `x_c`, or `F(θ_c)` in the joint modes), `MezXVel_tool_x|y|z` (m/s), `pos_err`
//! (m, `|x_c − x_m|`). Parameters: [`config::PARAMS`] and `controllers/README.md`.
#![forbid(unsafe_code)]

pub mod config;
pub mod law;
pub use task_space::{cartesian, settings, signals};

use forcelab_sdk::{
    export_controller, Channel, Controller, ControllerError, CreateContext, Model, ParamSpec,
    StepInput, StepOutput, StepStatus,
};
use task_space::setup::{model_services, tool_link};

use crate::config::Config;
use crate::law::Core;
use crate::signals::TOOL_CHANNELS;

/// The position controller: the host's model services and the [`Core`] they drive.
pub struct PositionControl {
    model: Model,
    core: Core,
    routines: Vec<String>,
}

/// The tool link and the services the controller cannot run without.
fn requirements(ctx: &CreateContext<'_>) -> Result<(usize, Model), ControllerError> {
    const PLUGIN: &str = "position_control";
    let tool = tool_link(ctx, PLUGIN)?;
    let services = "link_pose, jacobian, jdot_qdot, gravity, inverse_dynamics";
    Ok((tool, model_services(ctx, PLUGIN, services)?))
}

impl Controller for PositionControl {
    const PARAMS: Option<&'static [ParamSpec]> = Some(config::PARAMS);

    fn create(ctx: &mut CreateContext<'_>) -> Result<Self, ControllerError> {
        let joints = ctx.robot().joint_names.clone();
        let cfg = Config::read(ctx.params(), joints.len())?;
        ctx.params().finish()?;
        let (tool, model) = requirements(ctx)?;
        let routines = cfg.routines();
        let period_s = ctx.control_period_s();
        Ok(Self {
            model,
            core: Core::new(cfg, &joints, period_s, tool, ctx.reference_names()),
            routines,
        })
    }

    fn channels(&self) -> Vec<Channel> {
        TOOL_CHANNELS
            .iter()
            .map(|(name, unit)| Channel::new(*name, *unit))
            .collect()
    }

    fn routines(&self) -> Vec<String> {
        self.routines.clone()
    }

    fn step(
        &mut self,
        input: &StepInput<'_>,
        output: &mut StepOutput<'_>,
    ) -> Result<StepStatus, ControllerError> {
        self.core.step(&self.model, input, output)
    }

    fn reset(&mut self) -> Result<(), ControllerError> {
        self.core.reset();
        Ok(())
    }
}

export_controller!(PositionControl);

#[cfg(test)]
use task_space::fake;
#[cfg(test)]
mod tests;
