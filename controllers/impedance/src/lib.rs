//! impedance: second-order impedance control (Volpe & Khosla, *Computational considerations
//! in the implementation of force control strategies*, §3, eq. 7–22).
//!
//! One law, the impedance relation `M ẍ − C Δẋ − K Δx = f` (eq. 10) with `f = −f_m`, solved for
//! the commanded Cartesian acceleration (eq. 16),
//!
//! `ẍ_u = M⁻¹[(C Δẋ + K Δx) − f_m]`,  `Δx = x_c − F(θ_m)` (eq. 11), `Δẋ = ẋ_c − J θ̇_m` (eq. 12),
//!
//! and resolved into joint torques as `mode` says:
//!
//! - `"dynamics"` (eq. 20, routine `impct`): computed torque with the inverse Jacobian,
//!   `τ = D J⁻¹(ẍ_u − J̇θ̇) + h + g + Jᵀ f_m`, J the 6×6 Jacobian of `robot.tool_link` (LU; a
//!   singular J is an error), J̇θ̇ and `D u + h + g` from the model services;
//! - `"steady_state"` (eq. 22, routine `imp`): velocities neglected and the inertia constant,
//!   `τ = Jᵀ Λ M⁻¹[(C Δẋ + K Δx) − f_m] + Jᵀ f_m + g`, with a constant diagonal `Λ`
//!   (`lambda_kg`, `lambda_rot_kg_m2`), so that `Λ M⁻¹`, `Λ M⁻¹ C` and `Λ M⁻¹ K` are the
//!   diagonal gains of the paper.
//!
//! `M`, `C`, `K` are diagonal, per world axis: `m_kg`, `c_n_s_m`, `k_n_m` (x y z) and
//! `m_rot_kg_m2`, `c_rot_nm_s_rad`, `k_rot_nm_rad` (rotations; a scalar applies to all three).
//! The commanded pose `x_c` is the tool pose measured at tick 0 with its position replaced by
//! the reference channels `x_m`, `y_m`, `z_m`; `ẋ_c` comes from `xd_m_s`, `yd_m_s`, `zd_m_s` or
//! by backward differences (see [`signals::CartesianSetpoint`]); the orientation is held. `f_m`
//! is the sensor wrench (the robot's push on the tool) rotated to the world with the sensor
//! pose measured at θ_m, its moment taken about the tool point; `use_force = false` sets
//! `f_m = 0`, and both modes then reduce to position control: `"dynamics"` to resolved
//! acceleration control (eq. 26 without feedforward, `K_v = M⁻¹C`, `K_p = M⁻¹K`),
//! `"steady_state"` to Cartesian PD (eq. 25, `K_v = Λ M⁻¹ C`, `K_p = Λ M⁻¹ K`). θ̇_m is the
//! host's `qd_est` when the scene enables `[sensors.velocity]`, else this plugin's eq. 27
//! differencing (`velocity_window`).
//!
//! Log channels: `MezP_tool_x|y|z` (m, measured tool position), `RefP_tool_x|y|z` (m,
//! commanded), `MezXVel_tool_x|y|z` (m/s), `pos_err` (m, `|x_c − x_m|`), `MezForc` (N, the
//! measured force along −z, i.e. pushing down). Parameters: [`config::PARAMS`] and
//! `controllers/README.md`.
#![forbid(unsafe_code)]

pub mod config;
pub mod law;
pub use task_space::{cartesian, settings, signals};

use forcelab_sdk::{
    export_controller, Channel, Controller, ControllerError, CreateContext, Model, ParamSpec,
    StepInput, StepOutput, StepStatus,
};
use task_space::setup::{model_services, requirement, tool_link};
const PLUGIN: &str = "impedance";
const SERVICES: &str = "link_pose, jacobian, jdot_qdot, gravity, inverse_dynamics";

use crate::config::Config;
use crate::law::{Core, Links};

/// The impedance controller: the host's model services and the [`Core`] they drive.
pub struct Impedance {
    model: Model,
    core: Core,
    routine: &'static str,
}

/// The links and the services the controller cannot run without.
fn requirements(
    ctx: &CreateContext<'_>,
    use_force: bool,
) -> Result<(Links, Model), ControllerError> {
    let tool = tool_link(ctx, PLUGIN)?;
    let sensor = ctx.robot().sensor_link;
    if use_force && sensor.is_none() {
        return Err(requirement(
            PLUGIN,
            "a force/torque sensor for use_force = true: add `[robot.sensor]` to the scene, or set use_force = false",
        ));
    }
    let model = model_services(ctx, PLUGIN, SERVICES)?;
    Ok((Links { tool, sensor }, model))
}

impl Controller for Impedance {
    const PARAMS: Option<&'static [ParamSpec]> = Some(config::PARAMS);

    fn create(ctx: &mut CreateContext<'_>) -> Result<Self, ControllerError> {
        let n = ctx.robot().n_joints();
        let cfg = Config::read(ctx.params(), n)?;
        ctx.params().finish()?;
        let (links, model) = requirements(ctx, cfg.use_force)?;
        let routine = cfg.mode.routine();
        Ok(Self {
            model,
            core: Core::new(cfg, n, ctx.control_period_s(), links, ctx.reference_names()),
            routine,
        })
    }

    fn channels(&self) -> Vec<Channel> {
        law::channels()
            .into_iter()
            .map(|(name, unit)| Channel::new(name, unit))
            .collect()
    }

    fn routines(&self) -> Vec<String> {
        vec![self.routine.to_owned()]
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

export_controller!(Impedance);

#[cfg(test)]
use task_space::fake;
#[cfg(test)]
mod tests;
